//! `fishdyn derive`: the streamed listing is byte for byte what the first implementation
//! wrote (fixtures in `tests/fixtures/derive/`, see its README), `--only` lists exactly
//! the named quantities, and a bad `--only` is one line with exit status 2.

mod common;

use common::{Scratch, assert_flag_error, fishdyn, fishdyn_ok};
use std::path::PathBuf;

fn fixture(name: &str) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/derive")
        .join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn derive(args: &[&str]) -> String {
    let dir = Scratch::new("derive");
    let mut all = vec!["derive"];
    all.extend_from_slice(args);
    fishdyn_ok(&dir.0, &all)
}

fn json(args: &[&str]) -> serde_json::Value {
    let mut all = args.to_vec();
    all.extend(["--format", "json"]);
    serde_json::from_str(&derive(&all)).expect("one JSON object")
}

#[test]
fn symbolic_listings_are_unchanged() {
    for n in ["1", "2", "3"] {
        for format in ["text", "latex", "json"] {
            let out = derive(&["--links", n, "--format", format]);
            assert!(
                out == fixture(&format!("links{n}.{format}")),
                "--links {n} --format {format} differs from its fixture"
            );
        }
    }
}

#[test]
fn numeric_listings_are_unchanged() {
    for format in ["text", "latex", "json"] {
        let out = derive(&["--format", format]);
        assert!(
            out == fixture(&format!("vcuuv.{format}")),
            "the VCUUV's --format {format} differs from its fixture"
        );
    }
}

/// The lines of a full text or LaTeX listing that `--only` keeps: the comment line, the
/// `align*` lines, and the entries of the named quantities (by their line prefixes).
fn kept_lines(full: &str, prefixes: &[&str]) -> String {
    full.lines()
        .filter(|l| {
            l.starts_with('#')
                || l.starts_with('%')
                || l.starts_with(r"\begin")
                || l.starts_with(r"\end")
                || prefixes.iter().any(|p| l.starts_with(p))
        })
        .flat_map(|l| [l, "\n"])
        .collect()
}

#[test]
fn only_keeps_the_named_quantities_of_the_text_and_latex_listings() {
    let text = fixture("links3.text");
    let latex = fixture("links3.latex");
    for only in ["H,c", "c,H", "H, c"] {
        assert_eq!(
            derive(&["--links", "3", "--only", only]),
            kept_lines(&text, &["H[", "c["]),
            "--only {only}"
        );
    }
    assert_eq!(
        derive(&[
            "--links",
            "3",
            "--format",
            "latex",
            "--only",
            "h,Lambda,J_A"
        ]),
        kept_lines(&latex, &["h_{", r"\Lambda_{", r"J_{A}("])
    );
    // Numbers folded in: Ω and E of the VCUUV, nothing else.
    assert_eq!(
        derive(&["--only", "Omega,E"]),
        kept_lines(&fixture("vcuuv.text"), &["Omega[", "E["])
    );
    // Every name at once is the full listing.
    assert_eq!(
        derive(&["--links", "2", "--only", "J_L,J_A,H,h,c,Lambda,Omega,E"]),
        fixture("links2.text")
    );
}

#[test]
fn only_keeps_the_named_keys_of_the_json_listing() {
    let full: serde_json::Value = serde_json::from_str(&fixture("links3.json")).unwrap();
    let part = json(&["--links", "3", "--only", "H,c,J_L"]);
    for key in ["description", "links", "parameters"] {
        assert_eq!(part[key], full[key], "{key}");
    }
    for syntax in ["text", "latex"] {
        let object = part[syntax].as_object().expect("an object");
        let mut keys: Vec<&str> = object.keys().map(String::as_str).collect();
        keys.sort_unstable();
        assert_eq!(keys, ["H", "J_L", "c"], "{syntax}");
        for key in keys {
            assert_eq!(part[syntax][key], full[syntax][key], "{syntax}.{key}");
        }
    }
    let numeric = json(&["--only", "h"]);
    assert_eq!(numeric["parameters"], "numeric");
    let full: serde_json::Value = serde_json::from_str(&fixture("vcuuv.json")).unwrap();
    assert_eq!(numeric["text"]["h"], full["text"]["h"]);
    assert_eq!(numeric["text"].as_object().unwrap().len(), 1);
}

#[test]
fn unknown_only_names_fail_with_one_line_listing_the_valid_names() {
    let dir = Scratch::new("derive-bad");
    for bad in ["H,x", "lambda", "", "H,,c", "J_L J_A"] {
        let out = fishdyn(&dir.0, &["derive", "--links", "2", "--only", bad]);
        assert_flag_error(&out, "--only");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("J_L, J_A, H, h, c, Lambda, Omega, E"),
            "does not list the valid names: {err}"
        );
        assert!(out.stdout.is_empty(), "printed before failing: {bad}");
    }
    let out = fishdyn(&dir.0, &["derive", "--only", "Lambda,Omgea"]);
    assert_flag_error(&out, "`Omgea`");
}
