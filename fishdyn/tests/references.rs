//! Every reference in the repository resolves inside it.
//!
//! The checker reads the tracked text files (`git ls-files`, or a walk of the tree that
//! skips `target/`, `report/` and `.git/` where git is unavailable) and reports, as
//! `file:line: problem`:
//!
//! 1. a mention of a document outside the repository (the background notes the model
//!    document replaced, or anything under a sibling `shared` directory);
//! 2. a Markdown link, in a `.md` file, to a relative path that is not a tracked file or
//!    directory (resolved from the linking file's directory; code blocks, inline code and
//!    URLs with a scheme are not links to check);
//! 3. a citation `path.md §N` (also `§N.M`, lists `§2, §6` and ranges `§6–§7`, wrapped over a
//!    comment or string continuation) whose file does not exist, from the repository root or
//!    from the citing file's directory, or has no heading numbered `N` (`## N. …`,
//!    `### N.M …`).
//!
//! The checker is a function of the files' contents, so it is also run on a small synthetic
//! repository holding one reference of each bad kind, which it must find, line by line.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::process::Command;

/// The files of a repository, by path relative to its root (`/`-separated).
#[derive(Debug, Default)]
struct Files {
    /// Every file, text or not (a link may point to an image).
    paths: BTreeSet<String>,
    /// The text files and their contents: what is checked.
    texts: BTreeMap<String, String>,
}

impl Files {
    /// Text files only (each also a path).
    fn of_texts(texts: impl IntoIterator<Item = (String, String)>) -> Files {
        let texts: BTreeMap<String, String> = texts.into_iter().collect();
        Files {
            paths: texts.keys().cloned().collect(),
            texts,
        }
    }
}

/// One reference that does not resolve.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
struct Problem {
    /// Path of the file holding the reference.
    file: String,
    /// 1-based line of the reference.
    line: usize,
    /// What is wrong.
    message: String,
}

impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}: {}", self.file, self.line, self.message)
    }
}

/// What a check found: the problems, and how much it looked at (so that a checker that
/// silently finds nothing to check cannot pass).
#[derive(Debug, Default)]
struct Report {
    problems: Vec<Problem>,
    links: usize,
    citations: usize,
}

/// Documents outside the repository that nothing may mention. Built from pieces, so that
/// this file does not mention them itself.
fn forbidden() -> Vec<String> {
    vec![
        ["MODEL", ".md"].concat(),
        ["ENGINE", ".md"].concat(),
        ["..", "/shared"].concat(),
    ]
}

/// Checks every file of `files` (see the module documentation).
fn check(files: &Files) -> Report {
    let headings: BTreeMap<&str, BTreeSet<String>> = files
        .texts
        .iter()
        .filter(|(path, _)| path.ends_with(".md"))
        .map(|(path, text)| (path.as_str(), section_numbers(text)))
        .collect();
    let needles = forbidden();
    let mut report = Report::default();
    for (path, text) in &files.texts {
        for needle in &needles {
            for (at, _) in text.match_indices(needle.as_str()) {
                report.problems.push(Problem {
                    file: path.clone(),
                    line: line_of(text, at),
                    message: format!("mentions `{needle}`, a document outside the repository"),
                });
            }
        }
        if path.ends_with(".md") {
            markdown_links(path, text, files, &mut report);
        }
        citations(path, text, files, &headings, &mut report);
    }
    report.problems.sort();
    report
}

/// 1-based line of byte offset `at`.
fn line_of(text: &str, at: usize) -> usize {
    text[..at].bytes().filter(|&b| b == b'\n').count() + 1
}

/// The directory part of a repository path (`""` at the root).
fn directory(path: &str) -> &str {
    path.rfind('/').map_or("", |i| &path[..i])
}

/// `target` joined to the directory `base`, with `.` and `..` resolved; `None` if it
/// leaves the repository. A target starting with `/` is taken from the root.
fn resolve(base: &str, target: &str) -> Option<String> {
    let mut parts: Vec<&str> = if target.starts_with('/') {
        Vec::new()
    } else {
        base.split('/').filter(|p| !p.is_empty()).collect()
    };
    for part in target.split('/') {
        match part {
            "" | "." => {}
            ".." => {
                parts.pop()?;
            }
            _ => parts.push(part),
        }
    }
    Some(parts.join("/"))
}

/// Whether `path` is a file of `files` or a directory holding one.
fn exists(files: &Files, path: &str) -> bool {
    if path.is_empty() || files.paths.contains(path) {
        return true;
    }
    let prefix = format!("{path}/");
    files
        .paths
        .range(prefix.clone()..)
        .next()
        .is_some_and(|k| k.starts_with(&prefix))
}

/// The lines of a Markdown text outside fenced code blocks, with their 1-based numbers.
fn prose_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    let mut fenced = false;
    text.lines().enumerate().filter_map(move |(i, line)| {
        let trimmed = line.trim_start();
        if trimmed.starts_with("```") || trimmed.starts_with("~~~") {
            fenced = !fenced;
            return None;
        }
        (!fenced).then_some((i + 1, line))
    })
}

/// The section numbers of a Markdown text's headings: `2` for `## 2. Geometry`, `3.2` for
/// `### 3.2 Interpretation …`.
fn section_numbers(text: &str) -> BTreeSet<String> {
    prose_lines(text)
        .filter_map(|(_, line)| {
            let rest = line.trim_start_matches('#');
            let level = line.len() - rest.len();
            if !(1..=6).contains(&level) || !rest.starts_with(' ') {
                return None;
            }
            let token = rest.split_whitespace().next()?;
            let number = token.trim_end_matches('.');
            let numeric = number.starts_with(|c: char| c.is_ascii_digit())
                && number.chars().all(|c| c.is_ascii_digit() || c == '.');
            numeric.then(|| number.to_owned())
        })
        .collect()
}

/// A line with its inline code spans blanked out (their text is not Markdown).
fn without_code_spans(line: &str) -> String {
    let mut out = String::with_capacity(line.len());
    let mut in_code = false;
    for c in line.chars() {
        if c == '`' {
            in_code = !in_code;
            out.push(' ');
        } else {
            out.push(if in_code { ' ' } else { c });
        }
    }
    out
}

/// Checks the relative link targets of a Markdown file: inline `[text](target)` and
/// `![alt](target)`, and reference definitions `[label]: target`.
fn markdown_links(path: &str, text: &str, files: &Files, report: &mut Report) {
    for (line_number, raw) in prose_lines(text) {
        let line = without_code_spans(raw);
        let mut targets: Vec<&str> = line
            .match_indices("](")
            .map(|(at, _)| {
                let rest = &line[at + 2..];
                let end = rest.find([')', ' ']).unwrap_or(rest.len());
                &rest[..end]
            })
            .collect();
        if let Some((_, target)) = line
            .trim_start()
            .strip_prefix('[')
            .and_then(|rest| rest.split_once("]:"))
        {
            targets.extend(target.split_whitespace().next());
        }
        for target in targets {
            let target = target.trim_start_matches('<').trim_end_matches('>');
            let target = target.split(['#', '?']).next().unwrap_or("");
            if target.is_empty() || target.contains("://") || target.starts_with("mailto:") {
                continue;
            }
            report.links += 1;
            let found = resolve(directory(path), target).is_some_and(|p| exists(files, &p));
            if !found {
                report.problems.push(Problem {
                    file: path.to_owned(),
                    line: line_number,
                    message: format!("links to `{target}`, which is not in the repository"),
                });
            }
        }
    }
}

/// Whether `b` may be part of a path in a citation.
fn is_path_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || matches!(b, b'_' | b'.' | b'/' | b'-')
}

/// The section numbers cited right after a `§` at the start of `rest`: `2`, `2, §6`,
/// `6–§7`, `7 and §9`. A bare number is accepted only as the end of a range.
fn cited_sections(rest: &str) -> Vec<String> {
    fn number(s: &str) -> Option<(String, &str)> {
        let end = s
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(s.len());
        let n = s[..end].trim_end_matches('.');
        n.starts_with(|c: char| c.is_ascii_digit())
            .then(|| (n.to_owned(), &s[end..]))
    }
    let Some((first, mut rest)) = rest.strip_prefix('§').and_then(number) else {
        return Vec::new();
    };
    let mut sections = vec![first];
    loop {
        let after = rest.trim_start();
        let (range, tail) = if let Some(t) = after.strip_prefix(['–', '-']) {
            (true, t.trim_start())
        } else if let Some(t) = [",", "and ", "or ", "&"]
            .iter()
            .find_map(|sep| after.strip_prefix(sep))
        {
            (false, t.trim_start())
        } else {
            break;
        };
        let item = match tail.strip_prefix('§') {
            Some(t) => number(t),
            None if range => number(tail),
            None => None,
        };
        match item {
            Some((n, t)) => {
                sections.push(n);
                rest = t;
            }
            None => break,
        }
    }
    sections
}

/// Checks every `path.md §N` citation of a file.
fn citations(
    path: &str,
    text: &str,
    files: &Files,
    headings: &BTreeMap<&str, BTreeSet<String>>,
    report: &mut Report,
) {
    let bytes = text.as_bytes();
    for (at, _) in text.match_indices(".md") {
        let end = at + 3;
        if bytes
            .get(end)
            .is_some_and(|&b| b.is_ascii_alphanumeric() || b == b'_')
        {
            continue;
        }
        let start = (0..at)
            .rev()
            .find(|&i| !is_path_byte(bytes[i]))
            .map_or(0, |i| i + 1);
        let cited = &text[start..end];
        if cited.len() <= ".md".len() {
            continue;
        }
        // Between the path and the `§`: spaces, a closing backtick, and what wraps a line in
        // a comment or a string literal (`\`, `//!`, `///`, `#`, `*`).
        let skip = text[end..]
            .find(|c: char| !(c.is_whitespace() || matches!(c, '\\' | '/' | '!' | '#' | '*' | '`')))
            .map_or(text.len(), |i| end + i);
        let sections = cited_sections(&text[skip..]);
        if sections.is_empty() {
            continue;
        }
        report.citations += 1;
        let line = line_of(text, at);
        let target = [resolve("", cited), resolve(directory(path), cited)]
            .into_iter()
            .flatten()
            .find(|p| files.texts.contains_key(p));
        let Some(target) = target else {
            report.problems.push(Problem {
                file: path.to_owned(),
                line,
                message: format!("cites `{cited}`, which is not in the repository"),
            });
            continue;
        };
        let numbers = headings.get(target.as_str());
        for section in sections {
            if !numbers.is_some_and(|n| n.contains(&section)) {
                report.problems.push(Problem {
                    file: path.to_owned(),
                    line,
                    message: format!("cites `{cited}` §{section}, which has no such heading"),
                });
            }
        }
    }
}

/// The repository this test belongs to: its tracked text files.
fn repository() -> Files {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the crate lies inside the workspace");
    let paths = tracked(root).unwrap_or_else(|| {
        let mut paths = Vec::new();
        walk(root, "", &mut paths);
        paths
    });
    let texts = paths
        .iter()
        .filter_map(|p| {
            let bytes = std::fs::read(root.join(p)).ok()?;
            let text = String::from_utf8(bytes).ok()?;
            (!text.contains('\0')).then(|| (p.clone(), text))
        })
        .collect();
    Files {
        paths: paths.into_iter().collect(),
        texts,
    }
}

/// `git ls-files` of `root`, if git is there and `root` is a work tree.
fn tracked(root: &Path) -> Option<Vec<String>> {
    let out = Command::new("git")
        .arg("-C")
        .arg(root)
        .args(["ls-files", "-z"])
        .output()
        .ok()?;
    let list = String::from_utf8(out.stdout).ok()?;
    (out.status.success() && !list.is_empty()).then(|| {
        list.split('\0')
            .filter(|p| !p.is_empty())
            .map(str::to_owned)
            .collect()
    })
}

/// Every file under `dir` (relative path `prefix`), skipping build output and VCS data.
fn walk(dir: &Path, prefix: &str, out: &mut Vec<String>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let rel = if prefix.is_empty() {
            name.clone()
        } else {
            format!("{prefix}/{name}")
        };
        let skipped = name == "target" || name == ".git" || rel == "report";
        match entry.file_type() {
            Ok(t) if t.is_dir() && !skipped => walk(&entry.path(), &rel, out),
            Ok(t) if t.is_file() => out.push(rel),
            _ => {}
        }
    }
}

#[test]
fn every_reference_resolves_inside_the_repository() {
    let files = repository();
    let report = check(&files);
    let listing: Vec<String> = report.problems.iter().map(Problem::to_string).collect();
    assert!(
        listing.is_empty(),
        "{} unresolved references:\n{}",
        listing.len(),
        listing.join("\n")
    );
    // Not vacuous: the repository cites its model document a few hundred times and links
    // its documents from the README.
    assert!(
        report.citations >= 200,
        "only {} citations",
        report.citations
    );
    assert!(report.links >= 5, "only {} links", report.links);
}

#[test]
fn the_model_document_keeps_its_section_numbers() {
    let files = repository();
    let model = section_numbers(&files.texts["docs/model.md"]);
    for n in 1..=11 {
        assert!(model.contains(&n.to_string()), "docs/model.md has no §{n}");
    }
    let generator = section_numbers(&files.texts["docs/generator.md"]);
    for n in 1..=3 {
        assert!(
            generator.contains(&n.to_string()),
            "docs/generator.md has no §{n}"
        );
    }
}

/// A repository with one reference of every kind, good and bad; the checker must report
/// exactly the bad ones, at their lines.
#[test]
fn the_checker_finds_every_kind_of_bad_reference() {
    let md = ".md";
    let outside = forbidden();
    let mut files = Files::of_texts([
        (
            format!("docs/a{md}"),
            [
                "# A".to_owned(),
                "## 1. One".to_owned(),
                "## 2. Two".to_owned(),
                "### 2.1 Sub".to_owned(),
                "```".to_owned(),
                "## 3. not a heading, inside a code block".to_owned(),
                format!("[not a link, in a code block](gone{md})"),
                "```".to_owned(),
                format!("[up, resolves](../README{md}) and [a directory](../src)"),
                format!("[dangling](b{md}) and ![image](missing.png), ![a binary file](logo.png)"),
                format!("[reference]: ../nowhere{md}"),
            ]
            .join("\n"),
        ),
        (
            format!("README{md}"),
            [
                format!("[ok](docs/a{md}#1-one) [web](https://example.org/x{md}) [anchor](#top)"),
                format!("`[code span](gone{md})` is not a link"),
                format!("cited: docs/a{md} §2.1, docs/a{md} §1–§2, docs/a{md} §1 and §2."),
                format!("bad section: docs/a{md} §3, and docs/a{md} §2, §2.9"),
                format!("no such file: docs/none{md} §1"),
                format!("no section sign, not a citation: docs/none{md} 4"),
                format!("the old notes: {}", outside[0]),
            ]
            .join("\n"),
        ),
        (
            "src/lib.rs".to_owned(),
            [
                format!("//! wrapped, resolves from the root (docs/a{md}"),
                "//! §2.1).".to_owned(),
                format!("const S: &str = \"docs/a{md} \\"),
                "    §4\";".to_owned(),
                format!("// relative to this file: ../docs/a{md} §1; {}", outside[2]),
            ]
            .join("\n"),
        ),
    ]);
    files.paths.insert("docs/logo.png".to_owned());
    let report = check(&files);
    let found: Vec<String> = report.problems.iter().map(Problem::to_string).collect();
    let expected = [
        format!("README{md}:4: cites `docs/a{md}` §3, which has no such heading"),
        format!("README{md}:4: cites `docs/a{md}` §2.9, which has no such heading"),
        format!("README{md}:5: cites `docs/none{md}`, which is not in the repository"),
        format!(
            "README{md}:7: mentions `{}`, a document outside the repository",
            outside[0]
        ),
        format!("docs/a{md}:10: links to `b{md}`, which is not in the repository"),
        format!("docs/a{md}:10: links to `missing.png`, which is not in the repository"),
        format!("docs/a{md}:11: links to `../nowhere{md}`, which is not in the repository"),
        format!("src/lib.rs:3: cites `docs/a{md}` §4, which has no such heading"),
        format!(
            "src/lib.rs:5: mentions `{}`, a document outside the repository",
            outside[2]
        ),
    ];
    let mut expected: Vec<String> = expected.into_iter().collect();
    let mut sorted = found.clone();
    sorted.sort();
    expected.sort();
    assert_eq!(sorted, expected, "found:\n{}", found.join("\n"));
    // The good references were looked at, not skipped: a link with a fragment, one up, one
    // to a directory, one to a file that is not text; citations of §2.1, §1–§2, §1 and §2,
    // the wrapped §2.1 and the relative §1 (and the three bad links and four bad citations).
    assert_eq!(report.links, 7, "links checked");
    assert_eq!(report.citations, 9, "citations checked");
}

/// The parts the checker is built from, on their own.
#[test]
fn citation_lists_and_paths_parse_as_written() {
    assert_eq!(cited_sections("§2, §6)"), ["2", "6"]);
    assert_eq!(cited_sections("§6–§7"), ["6", "7"]);
    assert_eq!(cited_sections("§4–6, eq 2.14"), ["4", "6"]);
    assert_eq!(cited_sections("§4.3, eq 2.14"), ["4.3"]);
    assert_eq!(cited_sections("§7 and §9"), ["7", "9"]);
    assert_eq!(cited_sections("§1."), ["1"]);
    assert_eq!(cited_sections("§N.M"), Vec::<String>::new());
    assert_eq!(
        resolve("docs", "../README.md").as_deref(),
        Some("README.md")
    );
    assert_eq!(resolve("docs", "./x/../y.md").as_deref(), Some("docs/y.md"));
    assert_eq!(resolve("", "../outside.md"), None);
    assert_eq!(
        resolve("docs", "/geometry/FORMAT.md").as_deref(),
        Some("geometry/FORMAT.md")
    );
    let headings = section_numbers("# T\n## 1. A\n### 1.2 B\n#no\n####### 9. too deep\n## x. y");
    assert_eq!(
        headings,
        ["1", "1.2"].map(String::from).into_iter().collect()
    );
}
