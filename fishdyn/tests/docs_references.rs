//! Every file path and every code item that ARCHITECTURE.md, README.md and docs/*.md name
//! exists in the repository.
//!
//! The rules, kept simple so that a failure is easy to read:
//!
//! 1. Only inline code spans (text between single backticks) are read, outside fenced code
//!    blocks (those hold commands and listings, not references).
//! 2. A span without whitespace that contains `/`, whose first component is a top-level
//!    directory of the repository, and whose last component has an extension (`x.rs`) or is
//!    empty (`benches/reference/`) is a **path**: the file or directory must exist. Braces
//!    expand (`src/{a,b}.rs` is `src/a.rs` and `src/b.rs`); a `*` in the last component must
//!    match at least one entry. A first component that is not a directory of the repository
//!    (`report/report.html`, `results/`) names an output, not a source, and is not checked.
//! 3. A span of identifiers joined by `::` (optionally followed by `!`, an argument list or
//!    generics, which are ignored; `a::{b, c}` expands; a segment ending in `*` stands for
//!    any name it begins, `verify::ebt_*`) is an **item**:
//!    - `std`, `core`, `alloc`, primitive types, `crate`/`self`/`super`/`Self` and the
//!      external crates listed in [`EXTERNAL`] are not checked;
//!    - when the first segment is a workspace crate (`-` read as `_`), every later segment must
//!      be defined in that crate's `.rs` files;
//!    - otherwise (`LinearModel::from_dynamics`, `mechanics::chain`) every segment must be
//!      defined in some workspace crate's `.rs` files.
//! 4. "Defined" is a text scan of the `.rs` files under a crate's directory (snapshots of
//!    emitted code included): the word after `fn`, `struct`, `enum`, `trait`, `const`,
//!    `static`, `type`, `mod`, `union` or `macro_rules!`; every identifier of a `use` line
//!    (re-exports); a line that starts with an identifier followed by `,`, `(`, `{` or `:`
//!    (an enum variant or a struct field); and `name = NAME` of a `planar_chain!` invocation
//!    (the module it emits).
//!
//! The twin at the end runs the same check on a fabricated document with a missing path and
//! a missing item and requires both to be reported.

use std::collections::{HashMap, HashSet};
use std::fs;
use std::path::{Path, PathBuf};

/// Crates outside the workspace whose items the documents may name; not checked.
const EXTERNAL: &[&str] = &[
    "std",
    "core",
    "alloc",
    "nalgebra",
    "syn",
    "quote",
    "proc_macro",
    "proc_macro2",
    "prettyplease",
    "serde",
    "serde_json",
    "clap",
    "rand",
    "rand_chacha",
    "rayon",
    "proptest",
    "criterion",
    "plotters",
    "image",
    "thiserror",
    "csv",
    "toml",
    "urdf_rs",
    "quick_xml",
    "faer",
    "itoa",
    "rustc_hash",
    "approx",
    "indicatif",
    "sympy",
    "mpmath",
    "cc",
];

/// Primitive types and path keywords: not items of the workspace.
const BUILTIN: &[&str] = &[
    "f64", "f32", "u8", "u16", "u32", "u64", "usize", "i8", "i16", "i32", "i64", "isize", "bool",
    "char", "str", "crate", "self", "super", "Self",
];

/// The definitions of the workspace, by crate.
struct Index {
    root: PathBuf,
    /// Workspace crate name (`-` as `_`) → the names its files define.
    crates: HashMap<String, HashSet<String>>,
    /// Every name any crate defines.
    all: HashSet<String>,
}

fn is_ident_start(c: char) -> bool {
    c.is_alphabetic() || c == '_'
}

fn is_ident_char(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// The identifiers of `line`, in order.
fn identifiers(line: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, c) in line.char_indices() {
        match (start, is_ident_char(c)) {
            (None, true) if is_ident_start(c) => start = Some(i),
            (Some(s), false) => {
                out.push(&line[s..i]);
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push(&line[s..]);
    }
    out
}

/// The names `source` defines (rule 4).
fn definitions(source: &str, names: &mut HashSet<String>) {
    const KEYWORDS: &[&str] = &[
        "fn",
        "struct",
        "enum",
        "trait",
        "const",
        "static",
        "type",
        "mod",
        "union",
        "macro_rules",
    ];
    let mut in_use = false;
    for line in source.lines() {
        let words = identifiers(line);
        for pair in words.windows(2) {
            if KEYWORDS.contains(&pair[0]) {
                names.insert(pair[1].to_owned());
            }
            if pair[0] == "name" && line.contains("name =") {
                names.insert(pair[1].to_owned());
            }
        }
        let trimmed = line.trim_start();
        let code = trimmed.strip_prefix("pub(crate) ").unwrap_or(trimmed);
        let code = code.strip_prefix("pub ").unwrap_or(code);
        if code.starts_with("use ") || in_use {
            names.extend(words.iter().map(|w| (*w).to_owned()));
            in_use = !line.contains(';');
        }
        let end = code.find(|c: char| !is_ident_char(c)).unwrap_or(code.len());
        if end > 0 && code.starts_with(is_ident_start) {
            let rest = code[end..].trim_start();
            if rest.is_empty() || rest.starts_with([',', '(', '{', ':']) {
                names.insert(code[..end].to_owned());
            }
        }
    }
}

/// Every `.rs` file under `dir`, skipping build output.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let name = entry.file_name();
        if path.is_dir() {
            if name != "target" && name != ".git" {
                rust_files(&path, out);
            }
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

impl Index {
    fn of_workspace(root: &Path) -> Self {
        let manifest = fs::read_to_string(root.join("Cargo.toml")).expect("workspace Cargo.toml");
        let members: Vec<String> = manifest
            .split("members")
            .nth(1)
            .and_then(|s| s.split(']').next())
            .expect("a [workspace] members list")
            .split('"')
            .skip(1)
            .step_by(2)
            .map(str::to_owned)
            .collect();
        let mut crates = HashMap::new();
        let mut all = HashSet::new();
        for member in &members {
            let mut files = Vec::new();
            rust_files(&root.join(member), &mut files);
            let mut names = HashSet::new();
            for f in files {
                definitions(&fs::read_to_string(&f).unwrap_or_default(), &mut names);
            }
            all.extend(names.iter().cloned());
            let name = Path::new(member)
                .file_name()
                .and_then(|n| n.to_str())
                .unwrap_or(member)
                .replace('-', "_");
            crates.insert(name, names);
        }
        Self {
            root: root.to_owned(),
            crates,
            all,
        }
    }

    /// The problems with the references of one document (`name` for the messages).
    fn check(&self, name: &str, text: &str) -> Vec<String> {
        let mut problems = Vec::new();
        let mut fenced = false;
        for (number, line) in text.lines().enumerate() {
            if line.trim_start().starts_with("```") {
                fenced = !fenced;
                continue;
            }
            if fenced {
                continue;
            }
            for span in line.split('`').skip(1).step_by(2) {
                if let Some(problem) = self.check_span(span) {
                    problems.push(format!("{name}:{}: `{span}`: {problem}", number + 1));
                }
            }
        }
        problems
    }

    fn check_span(&self, span: &str) -> Option<String> {
        if span.contains(char::is_whitespace) && !span.contains("::{") {
            return None;
        }
        if span.contains('/') && !span.contains("::") {
            return self.check_path(span);
        }
        if span.contains("::") {
            return self.check_item(span);
        }
        None
    }

    fn check_path(&self, span: &str) -> Option<String> {
        let first = span.split('/').next()?;
        if first.is_empty() || !self.root.join(first).is_dir() {
            return None;
        }
        let last = span.rsplit('/').next()?;
        let has_extension = last
            .rsplit_once('.')
            .is_some_and(|(stem, ext)| !stem.is_empty() && !ext.is_empty());
        if !(has_extension || last.is_empty()) {
            return None;
        }
        let missing: Vec<String> = expand_braces(span)
            .into_iter()
            .filter(|p| !self.path_exists(p))
            .collect();
        (!missing.is_empty()).then(|| format!("no such file: {}", missing.join(", ")))
    }

    fn path_exists(&self, path: &str) -> bool {
        match path.rsplit_once('/') {
            Some((dir, pattern)) if pattern.contains('*') => {
                let (before, after) = pattern.split_once('*').unwrap_or((pattern, ""));
                fs::read_dir(self.root.join(dir)).is_ok_and(|entries| {
                    entries.flatten().any(|e| {
                        let n = e.file_name().to_string_lossy().into_owned();
                        n.len() >= before.len() + after.len()
                            && n.starts_with(before)
                            && n.ends_with(after)
                    })
                })
            }
            _ => self.root.join(path).exists(),
        }
    }

    fn check_item(&self, span: &str) -> Option<String> {
        let mut problems = Vec::new();
        for path in expand_braces(span) {
            // Drop what follows the path: `!`, an argument list, generics, a field list.
            let end = path
                .find(|c: char| !(is_ident_char(c) || c == ':' || c == '*'))
                .unwrap_or(path.len());
            let path = path[..end].trim_end_matches(':');
            let segments: Vec<&str> = path.split("::").collect();
            if segments.len() < 2
                || segments
                    .iter()
                    .any(|s| !s.starts_with(is_ident_start) || s[..s.len() - 1].contains('*'))
            {
                continue;
            }
            let first = segments[0];
            if EXTERNAL.contains(&first) || BUILTIN.contains(&first) {
                continue;
            }
            let (names, rest, place) = match self.crates.get(first) {
                Some(names) => (names, &segments[1..], format!("crate `{first}`")),
                None => (&self.all, &segments[..], "the workspace".to_owned()),
            };
            for s in rest {
                let defined = match s.strip_suffix('*') {
                    Some(prefix) => names.iter().any(|n| n.starts_with(prefix)),
                    None => names.contains(*s),
                };
                if !defined {
                    problems.push(format!("`{s}` is defined nowhere in {place}"));
                }
            }
        }
        (!problems.is_empty()).then(|| problems.join("; "))
    }
}

/// `a{b,c}d` as `abd`, `acd` (nested braces expand innermost first); `, ` inside braces is
/// read as `,`.
fn expand_braces(s: &str) -> Vec<String> {
    let Some(close) = s.find('}') else {
        return vec![s.to_owned()];
    };
    let Some(open) = s[..close].rfind('{') else {
        return vec![s.to_owned()];
    };
    let (head, tail) = (&s[..open], &s[close + 1..]);
    s[open + 1..close]
        .split(',')
        .flat_map(|alt| expand_braces(&format!("{head}{}{tail}", alt.trim())))
        .collect()
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fishdyn sits in the workspace root")
        .to_owned()
}

#[test]
fn every_path_and_item_the_documents_name_exists() {
    let root = root();
    let index = Index::of_workspace(&root);
    let mut documents = vec![root.join("ARCHITECTURE.md"), root.join("README.md")];
    let mut docs: Vec<PathBuf> = fs::read_dir(root.join("docs"))
        .expect("docs/")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    documents.extend(docs);
    let mut problems = Vec::new();
    for doc in &documents {
        let text = fs::read_to_string(doc).expect("a readable document");
        let name = doc.strip_prefix(&root).unwrap_or(doc).display().to_string();
        problems.extend(index.check(&name, &text));
    }
    assert!(
        problems.is_empty(),
        "{} stale references:\n{}",
        problems.len(),
        problems.join("\n")
    );
}

/// The twin: a document naming a file that does not exist and items that are defined nowhere
/// is reported, line by line; the same document with real names is not.
#[test]
fn a_missing_path_or_item_is_reported() {
    let index = Index::of_workspace(&root());
    let fabricated = "\
The sine lives in `codegen/src/sincos_impl.rs` and `models/src/{sin_cos,gone}.rs`.
It is planned by `codegen::plan::HydroTheta` and `Basis::Absolute`.
```
`not/checked.rs` inside a fence
```
";
    let problems = index.check("fabricated.md", fabricated);
    assert_eq!(problems.len(), 4, "{problems:#?}");
    assert!(problems[0].starts_with("fabricated.md:1: `codegen/src/sincos_impl.rs`: no such file"));
    assert!(problems[1].contains("models/src/gone.rs") && !problems[1].contains("sin_cos.rs"));
    assert!(problems[2].starts_with("fabricated.md:2: `codegen::plan::HydroTheta`"));
    assert!(problems[2].contains("`plan` is defined nowhere in crate `codegen`"));
    assert!(problems[3].contains("`Basis` is defined nowhere in the workspace"));
    let real = "\
`models/src/sin_cos_impl.rs`, `control/src/{plant,lqr}.rs`, `benches/reference/`,
`models::HydroTheta`, `Coordinates::Absolute`, `generated::vcuuv::Model`,
`dynamics::integrate::rk4_step`, `symbolic::mechanics::{chain, lagrange}`,
`report/report.html` (an output), `std::f64::consts::PI`, `cargo test -p fishdyn`,
`verify::ebt_*`.
";
    assert_eq!(index.check("real.md", real), Vec::<String>::new());
}
