//! Fuzz-style properties of the geometry reader: whatever text it is given — arbitrary
//! bytes, or the built-in `vcuuv.toml` broken by structured edits (a line deleted or
//! duplicated, a number replaced by a random, negative, NaN, infinite, huge, tiny or
//! non-numeric value, a table dropped, a key renamed, the file truncated, random bytes
//! inserted) — [`Vehicle::from_toml_str`] never panics, and returns either a vehicle whose
//! every number is finite, or an error that names the line or the field at fault, on one
//! line, prefixed by the source name.
//!
//! How it can fail: a reader that indexed past the end of a table, unwrapped a missing key,
//! let `inf`/`nan` through to the SI vehicle, or reported an error without a location
//! (e.g. a schema error whose span was dropped) breaks [`check`]; proptest reports the
//! panic or the unlocated message with a shrunk input and persists its seed in
//! `fuzz.proptest-regressions`.

use geometry::{GeometryError, VCUUV_TOML, Vehicle};
use proptest::prelude::*;

/// Source name passed to the reader; every error message must start with it.
const SOURCE: &str = "mutated.toml";

/// The property, for one input text.
fn check(text: &str) -> Result<(), String> {
    match Vehicle::from_toml_str(text, SOURCE) {
        Ok(vehicle) => check_finite(&vehicle),
        Err(e) => check_located(text, &e),
    }
}

/// An accepted file yields only finite SI numbers and the structural invariants the
/// reader promises (at least one link, one cylinder per link, strictly increasing knots).
fn check_finite(v: &Vehicle) -> Result<(), String> {
    let mut numbers = vec![
        v.rho,
        v.gait.frequency,
        v.gait.speed,
        v.gait.c1,
        v.gait.c2,
        v.gait.wavelength,
        v.gait.body_length,
        v.gait.theta0,
        v.gait.psi,
    ];
    for l in &v.links {
        numbers.extend([l.mass, l.inertia, l.length, l.centroid]);
    }
    numbers.extend(&v.depth.x);
    numbers.extend(&v.depth.s);
    if let Some(h) = &v.hydraulics {
        numbers.extend([
            h.system_pressure,
            h.valve_gain,
            h.valve_reference_pressure,
            h.valve_max_current,
        ]);
        for c in &h.cylinders {
            numbers.extend([
                c.proximal.x,
                c.proximal.y,
                c.distal.x,
                c.distal.y,
                c.bore,
                c.rod,
            ]);
        }
        if h.cylinders.len() != v.links.len() {
            return Err(format!(
                "accepted {} cylinders for {} links",
                h.cylinders.len(),
                v.links.len()
            ));
        }
    }
    if let Some(x) = numbers.iter().find(|x| !x.is_finite()) {
        return Err(format!(
            "accepted a vehicle with the non-finite value {x}: {v:?}"
        ));
    }
    if v.links.is_empty() {
        return Err("accepted a vehicle without links".into());
    }
    if v.depth.x.windows(2).any(|w| w[1] <= w[0]) || v.depth.x.len() != v.depth.s.len() {
        return Err(format!("accepted an invalid depth table {:?}", v.depth));
    }
    Ok(())
}

/// A rejected file gets one line, `SOURCE[:LINE]: [FIELD: ]PROBLEM`, with a line inside the
/// text or a field path (or both).
fn check_located(text: &str, e: &GeometryError) -> Result<(), String> {
    let message = e.to_string();
    if e.line.is_none() && e.field.is_empty() {
        return Err(format!("error names neither a line nor a field: {message}"));
    }
    if let Some(line) = e.line {
        // `line_of` counts newlines before the offset; an error at the very end of a text
        // that ends in a newline is on the (empty) line after it.
        let lines = text.matches('\n').count() + 1;
        if line == 0 || line > lines {
            return Err(format!(
                "line {line} outside the text's {lines} lines: {message}"
            ));
        }
        if !message.starts_with(&format!("{SOURCE}:{line}: ")) {
            return Err(format!(
                "message does not start with the location: {message}"
            ));
        }
    } else if !message.starts_with(&format!("{SOURCE}: {}: ", e.field)) {
        return Err(format!("message does not start with the field: {message}"));
    }
    if message.contains('\n') {
        return Err(format!("message spans several lines: {message:?}"));
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Structured edits of the VCUUV file.

/// What a number in the file is replaced by.
#[derive(Debug, Clone)]
enum Replacement {
    /// Any finite double, in Rust's shortest round-trip form (valid TOML).
    Finite(f64),
    /// The original with a minus sign in front.
    Negated,
    /// Literal TOML text: NaN, infinities, huge, subnormal, out-of-range integers, strings,
    /// booleans, arrays, tables, malformed numbers.
    Literal(&'static str),
}

const LITERALS: &[&str] = &[
    "nan",
    "-nan",
    "inf",
    "+inf",
    "-inf",
    "0",
    "-0.0",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e-320",
    "1e400",
    "9223372036854775807",
    "99999999999999999999",
    "0x7fffffff",
    "1_000.5",
    "\"12.5\"",
    "\"\"",
    "true",
    "[]",
    "[1.0, 2.0]",
    "{}",
    "1979-05-27",
    "1..2",
    "--1",
    "",
];

/// Whole values put in place of a key's value: wrong types, wrong lengths, empty arrays,
/// nested arrays, inline tables.
const VALUES: &[&str] = &[
    "[]",
    "[0.0]",
    "[1.0, 2.0, 3.0]",
    "[[1.0, 2.0]]",
    "[\"a\", \"b\"]",
    "\"\"",
    "\"in\"",
    "\"rod-proximal\"",
    "1.0",
    "-1.0",
    "0",
    "nan",
    "inf",
    "true",
    "{ x = 1.0 }",
    "{}",
];

/// One edit, with indices taken modulo the number of candidates in the text it is applied
/// to (so any `usize` is meaningful and shrinking toward 0 stays meaningful).
#[derive(Debug, Clone)]
enum Edit {
    DeleteLine(usize),
    DuplicateLine(usize),
    ReplaceNumber(usize, Replacement),
    /// Remove one element (and its comma) from an array of numbers.
    DropElement(usize),
    /// Replace the whole value of a `key = value` line.
    ReplaceValue(usize, &'static str),
    DropTable(usize),
    RenameKey(usize, String),
    Truncate(usize),
    Insert(usize, Vec<u8>),
}

fn replacement() -> impl Strategy<Value = Replacement> {
    prop_oneof![
        any::<f64>()
            .prop_filter("finite", |x| x.is_finite())
            .prop_map(Replacement::Finite),
        Just(Replacement::Negated),
        proptest::sample::select(LITERALS).prop_map(Replacement::Literal),
    ]
}

fn edit() -> impl Strategy<Value = Edit> {
    // Number replacements are weighted up: they reach the validation of every field.
    prop_oneof![
        1 => any::<usize>().prop_map(Edit::DeleteLine),
        1 => any::<usize>().prop_map(Edit::DuplicateLine),
        3 => (any::<usize>(), replacement()).prop_map(|(i, r)| Edit::ReplaceNumber(i, r)),
        1 => any::<usize>().prop_map(Edit::DropElement),
        2 => (any::<usize>(), proptest::sample::select(VALUES))
            .prop_map(|(i, v)| Edit::ReplaceValue(i, v)),
        1 => any::<usize>().prop_map(Edit::DropTable),
        1 => (any::<usize>(), "[a-zA-Z_][a-zA-Z0-9_.-]{0,16}")
            .prop_map(|(i, k)| Edit::RenameKey(i, k)),
        1 => any::<usize>().prop_map(Edit::Truncate),
        1 => (any::<usize>(), proptest::collection::vec(any::<u8>(), 1..8))
            .prop_map(|(i, b)| Edit::Insert(i, b)),
    ]
}

/// Byte ranges of the numbers in `text` outside comments and strings: a digit not preceded by
/// an identifier character (so `c1`, `theta0` are keys, not numbers), with a leading sign or
/// point, through the following digits, points, exponents and underscores.
fn numbers(text: &str) -> Vec<std::ops::Range<usize>> {
    let b = text.as_bytes();
    let ident = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    let mut out = Vec::new();
    let (mut i, mut in_string, mut in_comment) = (0, false, false);
    while i < b.len() {
        match b[i] {
            b'\n' => (in_string, in_comment) = (false, false),
            b'"' if !in_comment => in_string = !in_string,
            b'#' if !in_string => in_comment = true,
            _ => {}
        }
        if in_string || in_comment {
            i += 1;
        } else if b[i].is_ascii_digit() && (i == 0 || !ident(b[i - 1])) {
            let mut start = i;
            while start > 0 && matches!(b[start - 1], b'-' | b'+' | b'.') {
                start -= 1;
            }
            let mut end = i;
            while end < b.len()
                && (b[end].is_ascii_digit()
                    || matches!(b[end], b'.' | b'_' | b'e' | b'E')
                    || (matches!(b[end], b'-' | b'+') && matches!(b[end - 1], b'e' | b'E')))
            {
                end += 1;
            }
            out.push(start..end);
            i = end;
        } else {
            i += 1;
        }
    }
    out
}

/// Byte ranges of the lines of `text`, each including its newline.
fn lines(text: &str) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, c) in text.char_indices() {
        if c == '\n' {
            out.push(start..i + 1);
            start = i + 1;
        }
    }
    if start < text.len() {
        out.push(start..text.len());
    }
    out
}

/// The largest char boundary of `text` at or below `at`.
fn boundary(text: &str, mut at: usize) -> usize {
    at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

fn apply(text: &str, edit: &Edit) -> String {
    let lines = lines(text);
    let splice = |range: std::ops::Range<usize>, with: &str| {
        format!("{}{with}{}", &text[..range.start], &text[range.end..])
    };
    match edit {
        Edit::DeleteLine(i) if !lines.is_empty() => splice(lines[i % lines.len()].clone(), ""),
        Edit::DuplicateLine(i) if !lines.is_empty() => {
            let line = lines[i % lines.len()].clone();
            let mut copy = text[line.clone()].to_owned();
            if !copy.ends_with('\n') {
                copy.insert(0, '\n');
            }
            splice(line.end..line.end, &copy)
        }
        Edit::ReplaceNumber(i, with) => {
            let numbers = numbers(text);
            if numbers.is_empty() {
                return text.to_owned();
            }
            let range = numbers[i % numbers.len()].clone();
            let new = match with {
                Replacement::Finite(x) => format!("{x:?}"),
                Replacement::Negated => format!("-{}", &text[range.clone()]),
                Replacement::Literal(s) => (*s).to_owned(),
            };
            splice(range, &new)
        }
        Edit::DropElement(i) => {
            let elements: Vec<std::ops::Range<usize>> = numbers(text)
                .into_iter()
                .filter_map(|r| {
                    if text[r.end..].starts_with(", ") {
                        Some(r.start..r.end + 2)
                    } else if text[..r.start].ends_with(", ") {
                        Some(r.start - 2..r.end)
                    } else {
                        None
                    }
                })
                .collect();
            if elements.is_empty() {
                return text.to_owned();
            }
            splice(elements[i % elements.len()].clone(), "")
        }
        Edit::ReplaceValue(i, value) => {
            let values: Vec<std::ops::Range<usize>> = lines
                .iter()
                .filter_map(|l| {
                    let line = &text[l.clone()];
                    let trimmed = line.trim_start();
                    if trimmed.starts_with('#') || trimmed.starts_with('[') {
                        return None;
                    }
                    let eq = line.find('=')?;
                    let end = line.find('#').unwrap_or(line.len());
                    let rest = &line[eq + 1..end.max(eq + 1)];
                    let start = eq + 1 + (rest.len() - rest.trim_start().len());
                    let stop = eq + 1 + rest.trim_end().len();
                    (stop > start).then(|| l.start + start..l.start + stop)
                })
                .collect();
            if values.is_empty() {
                return text.to_owned();
            }
            splice(values[i % values.len()].clone(), value)
        }
        Edit::DropTable(i) => {
            let headers: Vec<usize> = lines
                .iter()
                .enumerate()
                .filter(|(_, l)| text[(*l).clone()].trim_start().starts_with('['))
                .map(|(k, _)| k)
                .collect();
            if headers.is_empty() {
                return text.to_owned();
            }
            let h = i % headers.len();
            let start = lines[headers[h]].start;
            let end = headers
                .get(h + 1)
                .map_or(text.len(), |&next| lines[next].start);
            splice(start..end, "")
        }
        Edit::RenameKey(i, key) => {
            let keys: Vec<std::ops::Range<usize>> = lines
                .iter()
                .filter_map(|l| {
                    let line = &text[l.clone()];
                    let trimmed = line.trim_start();
                    let eq = line.find('=')?;
                    let indent = line.len() - trimmed.len();
                    let is_key = !trimmed.starts_with('#') && !trimmed.starts_with('[');
                    let name_end = line[..eq].trim_end().len();
                    (is_key && name_end > indent).then(|| l.start + indent..l.start + name_end)
                })
                .collect();
            if keys.is_empty() {
                return text.to_owned();
            }
            splice(keys[i % keys.len()].clone(), key)
        }
        Edit::Truncate(at) => text[..boundary(text, at % (text.len() + 1))].to_owned(),
        Edit::Insert(at, bytes) => {
            let at = boundary(text, at % (text.len() + 1));
            splice(at..at, &String::from_utf8_lossy(bytes))
        }
        _ => text.to_owned(),
    }
}

fn mutated_vcuuv() -> impl Strategy<Value = String> {
    proptest::collection::vec(edit(), 1..=4).prop_map(|edits| {
        edits
            .iter()
            .fold(VCUUV_TOML.to_owned(), |text, e| apply(&text, e))
    })
}

/// Up to 600 arbitrary bytes.
fn bytes() -> impl Strategy<Value = Vec<u8>> {
    proptest::collection::vec(any::<u8>(), 0..600)
}

/// Up to 80 tokens of TOML's punctuation, key-like words, numbers (with exponents), `nan`,
/// `inf`, short strings, brackets, commas, newlines and spaces.
const TOML_LIKE: &str = concat!(
    "(",
    "[a-z_]{1,8}",
    "|\\[{1,2}[a-z.]{0,12}\\]{1,2}",
    "|=",
    "|-?[0-9]{1,3}(\\.[0-9]{1,3})?(e[+-]?[0-9]{1,3})?",
    "|nan|inf",
    "|\"[a-z*^/0-9]{0,6}\"",
    "|\\[|\\]|,|\\n| ",
    "){0,80}"
);

proptest! {
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").map_or(1024, |v| v.parse().expect("PROPTEST_CASES is a number of cases")), ..ProptestConfig::default() })]

    /// Arbitrary bytes (as text, invalid UTF-8 replaced by U+FFFD).
    #[test]
    fn arbitrary_bytes_never_panic_the_reader(bytes in bytes()) {
        let text = String::from_utf8_lossy(&bytes);
        let result = check(&text);
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }

    /// Text built from TOML's own punctuation, keys of the format and numbers, which gets
    /// past the tokenizer far more often than random bytes do.
    #[test]
    fn toml_like_text_never_panics_the_reader(
        text in TOML_LIKE
    ) {
        let result = check(&text);
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }

    /// The VCUUV file with one to four structured edits.
    #[test]
    fn mutated_vcuuv_never_panics_the_reader(text in mutated_vcuuv()) {
        let result = check(&text);
        prop_assert!(result.is_ok(), "{}\n--- text ---\n{text}", result.unwrap_err());
    }
}

/// The edits do what they say (so that the property explores what it claims to), and the
/// unedited file passes the property as `Ok`.
#[test]
fn edits_act_on_the_vcuuv_file() {
    assert!(Vehicle::from_toml_str(VCUUV_TOML, SOURCE).is_ok());
    check(VCUUV_TOML).unwrap();
    let numbers = numbers(VCUUV_TOML);
    // Comments are skipped and `c1`, `c2`, `theta0` are keys: the first number is ρ.
    assert_eq!(&VCUUV_TOML[numbers[0].clone()], "1025.0");
    assert!(numbers.iter().all(|r| !VCUUV_TOML[r.clone()].contains('#')));
    assert!(numbers.iter().any(|r| &VCUUV_TOML[r.clone()] == "-14.98"));
    assert!(
        numbers
            .iter()
            .all(|r| !VCUUV_TOML[r.clone()].starts_with('e'))
    );
    let k = numbers
        .iter()
        .position(|r| &VCUUV_TOML[r.clone()] == "58.6")
        .unwrap();
    let nan = apply(
        VCUUV_TOML,
        &Edit::ReplaceNumber(k, Replacement::Literal("nan")),
    );
    assert!(nan.contains("mass = nan"), "{nan}");
    let e = Vehicle::from_toml_str(&nan, SOURCE).unwrap_err();
    assert_eq!(e.field, "links[0].mass");
    let neg = apply(VCUUV_TOML, &Edit::ReplaceNumber(k, Replacement::Negated));
    assert!(neg.contains("mass = -58.6"));
    let dropped = apply(VCUUV_TOML, &Edit::DropTable(0));
    let header = |text: &str, table: &str| text.lines().any(|l| l.starts_with(table));
    assert!(header(VCUUV_TOML, "[units]"));
    assert!(!header(&dropped, "[units]") && header(&dropped, "[water]"));
    let renamed = apply(VCUUV_TOML, &Edit::RenameKey(0, "nom".into()));
    assert!(renamed.contains("nom = \"VCUUV\""), "{renamed}");
    let e = Vehicle::from_toml_str(&renamed, SOURCE).unwrap_err();
    check_located(&renamed, &e).unwrap();
    assert_eq!(apply("a\nb\n", &Edit::DuplicateLine(1)), "a\nb\nb\n");
    assert_eq!(apply("a\nb", &Edit::DuplicateLine(1)), "a\nb\nb");
    assert_eq!(apply("a\nb\n", &Edit::DeleteLine(0)), "b\n");
    assert_eq!(apply("aé", &Edit::Truncate(2)), "a");
    assert_eq!(
        apply("p = [0.0, 2.3] # 1, 2\n", &Edit::DropElement(1)),
        "p = [0.0] # 1, 2\n"
    );
    assert_eq!(
        apply(
            "a = 1.0  # x = 2\nb = \"s\"\n",
            &Edit::ReplaceValue(0, "[]")
        ),
        "a = []  # x = 2\nb = \"s\"\n"
    );
    assert_eq!(
        apply("a = 1.0\nb = \"s\"\n", &Edit::ReplaceValue(1, "{}")),
        "a = 1.0\nb = {}\n"
    );
}

/// The located-error check itself rejects an unlocated or multi-line message.
#[test]
fn the_location_check_has_teeth() {
    let unlocated = GeometryError {
        source_name: SOURCE.into(),
        line: None,
        field: String::new(),
        problem: geometry::Problem::Syntax("oops".into()),
    };
    assert!(check_located("x", &unlocated).is_err());
    let two_lines = GeometryError {
        line: Some(1),
        problem: geometry::Problem::Syntax("a\nb".into()),
        ..unlocated
    };
    assert!(check_located("x", &two_lines).is_err());
    let beyond = GeometryError {
        line: Some(3),
        problem: geometry::Problem::Syntax("oops".into()),
        ..two_lines
    };
    assert!(check_located("x\n", &beyond).is_err());
}
