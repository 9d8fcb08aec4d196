//! The report's `report.html`, checked two ways:
//!
//! * parsed by the strict checker of `common/html.rs` and found well-formed, with every
//!   figure a PNG that decodes and every contents link naming a section;
//! * opened in a real headless browser (Debian's `chromium`, which `.ci/run` installs):
//!   `tests/browser/check.js` is injected into a copy of the page and reports whether every
//!   figure decoded, every contents link landed on its section, and the console stayed free
//!   of errors. The browser is `FISHDYN_BROWSER` when set, else the first name of
//!   `tests/browser/names` on the PATH (the list `.ci/run` also reads). Without one this part
//!   is skipped with a message written straight to the process's standard error, so that the
//!   harness shows it, unless `FISHDYN_REQUIRE_BROWSER` is set (as `.ci/run` sets it, and
//!   `.ci/run` itself stops when no browser can be installed), when its absence fails the test.

mod common;
#[path = "common/html.rs"]
mod html;

use base64::Engine as _;
use common::{Scratch, fishdyn_ok};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The PNG bytes of a `data:image/png;base64,` URI.
fn png_of(src: &str) -> Vec<u8> {
    let data = src
        .strip_prefix("data:image/png;base64,")
        .unwrap_or_else(|| panic!("not an embedded PNG: {}", &src[..src.len().min(40)]));
    base64::engine::general_purpose::STANDARD
        .decode(data)
        .expect("figure is valid base64")
}

/// The checks on the parsed page: well-formed, every figure a decodable PNG (one per PNG file
/// in the folder), every contents link a section heading.
fn check_parsed(dir: &Path, page_html: &str) {
    let page = html::check(page_html).unwrap_or_else(|e| panic!("report.html: {e}"));
    let pngs = std::fs::read_dir(dir)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "png")
        })
        .count();
    assert!(pngs > 10, "only {pngs} figures written");
    assert_eq!(
        page.images.len(),
        pngs,
        "figures embedded vs PNG files written"
    );
    for (k, src) in page.images.iter().enumerate() {
        let bytes = png_of(src);
        assert_eq!(&bytes[..8], common::PNG_SIGNATURE, "figure {k}");
        let img = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
            .unwrap_or_else(|e| panic!("figure {k} does not decode: {e}"));
        assert!(
            img.width() >= 400 && img.height() >= 300,
            "figure {k} is tiny"
        );
    }
    let contents: Vec<&String> = page.links.iter().filter(|l| l.starts_with('#')).collect();
    assert!(
        contents.len() >= 7,
        "contents list has {} links",
        contents.len()
    );
    assert_eq!(
        contents.len(),
        page.links.len(),
        "a link that leaves the page"
    );
    for link in contents {
        assert!(
            page.ids.iter().any(|id| link[1..] == **id),
            "{link} names no section"
        );
    }
}

/// The names a headless browser may go by, one a line; `.ci/run` reads the same file.
const BROWSER_NAMES: &str = include_str!("browser/names");

/// The browser to run: `FISHDYN_BROWSER` (a path, or a name looked up on the PATH) when set,
/// and then it must exist, else the first of [`BROWSER_NAMES`] on the PATH. `Err` says why
/// there is none.
fn chromium() -> Result<PathBuf, String> {
    let on_path = |name: &str| -> Option<PathBuf> {
        let path = std::env::var_os("PATH")?;
        std::env::split_paths(&path)
            .map(|d| d.join(name))
            .find(|p| p.is_file())
    };
    if let Some(chosen) = std::env::var_os("FISHDYN_BROWSER") {
        let chosen = PathBuf::from(chosen);
        // A browser named explicitly must exist, whether or not the check is required.
        return Ok(if chosen.is_file() {
            chosen
        } else {
            on_path(&chosen.to_string_lossy()).unwrap_or_else(|| {
                panic!(
                    "FISHDYN_BROWSER is `{}`, which is neither a file nor on the PATH",
                    chosen.display()
                )
            })
        });
    }
    let names: Vec<&str> = BROWSER_NAMES.split_whitespace().collect();
    names.iter().find_map(|n| on_path(n)).ok_or_else(|| {
        format!(
            "none of {} is on the PATH (`apt-get install chromium`, or set FISHDYN_BROWSER)",
            names.join(", ")
        )
    })
}

/// Decodes the three escapes a text node gets when the DOM is serialized.
fn text_of(serialized: &str) -> String {
    serialized
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&")
}

/// Opens a copy of `report.html` with `check.js` injected in headless Chromium and returns
/// the verdict the script wrote into the page.
fn browser_verdict(chromium: &Path, dir: &Path, page_html: &str) -> serde_json::Value {
    let script = include_str!("browser/check.js");
    let head = page_html.find("<head>").expect("<head>") + "<head>".len();
    let injected = format!(
        "{}\n<script>{script}</script>{}",
        &page_html[..head],
        &page_html[head..]
    );
    let copy = dir.join("report_browser_check.html");
    std::fs::write(&copy, injected).unwrap();
    let profile = dir.join("chromium-profile");
    let out = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--window-size=1200,900",
            "--virtual-time-budget=20000",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg("--dump-dom")
        .arg(format!("file://{}", copy.display()))
        .output()
        .expect("chromium runs");
    std::fs::remove_file(&copy).unwrap();
    let dom = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let start = "<pre id=\"fishdyn-browser-check\">";
    let Some(i) = dom.rfind(start) else {
        panic!(
            "chromium (status {:?}) printed no verdict; stderr:\n{stderr}",
            out.status.code()
        );
    };
    let rest = &dom[i + start.len()..];
    let json = text_of(&rest[..rest.find("</pre>").expect("</pre>")]);
    let mut verdict: serde_json::Value = serde_json::from_str(&json).expect("verdict is JSON");
    // Console messages the page logged, as Chromium reports them on stderr.
    let console: Vec<String> = stderr
        .lines()
        .filter(|l| l.contains("CONSOLE") && (l.contains("ERROR") || l.contains("Uncaught")))
        .map(str::to_owned)
        .collect();
    verdict["stderr_console_errors"] = serde_json::json!(console);
    verdict
}

#[test]
fn the_report_html_is_well_formed_and_works_in_a_browser() {
    let dir = Scratch::new("report-html");
    let out = dir.arg("report");
    fishdyn_ok(&dir.0, &["report", "--out", &out]);
    let out = PathBuf::from(out);
    let page_html = std::fs::read_to_string(out.join("report.html")).unwrap();
    check_parsed(&out, &page_html);

    let chromium = match chromium() {
        Ok(path) => path,
        Err(why) => {
            assert!(
                std::env::var_os("FISHDYN_REQUIRE_BROWSER").is_none(),
                "FISHDYN_REQUIRE_BROWSER is set but there is no browser: {why}"
            );
            // Written to the process's standard error, not through `eprintln!`, which the
            // test harness captures and shows only for a failing test: the skip is seen.
            use std::io::Write as _;
            let _ = writeln!(
                std::io::stderr().lock(),
                "SKIPPED the headless-browser check of report.html: {why}; .ci/run requires it"
            );
            return;
        }
    };
    let v = browser_verdict(&chromium, &dir.0, &page_html);
    let figures = v["figures"].as_u64().unwrap();
    assert!(figures > 10, "{v}");
    assert_eq!(
        v["figures_decoded"], figures,
        "figures that did not decode: {v}"
    );
    let links = v["links"].as_u64().unwrap();
    assert!(links >= 7, "{v}");
    assert_eq!(
        v["links_landed"], links,
        "contents links that did not land: {v}"
    );
    assert_eq!(
        v["errors"],
        serde_json::json!([]),
        "errors in the page: {v}"
    );
    assert_eq!(
        v["stderr_console_errors"],
        serde_json::json!([]),
        "console errors: {v}"
    );
}

/// A small page in the report's own form: what the checker must accept.
const GOOD: &str = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
    <title>T &amp; U</title>\n<style>p { margin: 0 }</style>\n</head>\n<body>\n<main>\n\
    <h1>T</h1>\n<nav><ul>\n<li><a href=\"#section-1\">A</a></li>\n</ul></nav>\n\
    <h2 id=\"section-1\">A</h2>\n<p>a &lt; b, <code>x</code> <strong>y</strong></p>\n\
    <table>\n<caption>c</caption>\n<thead><tr><th>h</th></tr></thead>\n\
    <tbody><tr><td>1</td></tr></tbody>\n</table>\n<figure>\n\
    <img alt=\"f\" src=\"data:image/png;base64,AA==\">\n<figcaption>f</figcaption>\n</figure>\n\
    </main>\n</body>\n</html>\n";

#[test]
fn the_checker_accepts_the_reports_form() {
    let page = html::check(GOOD).unwrap();
    assert_eq!(page.ids, ["section-1"]);
    assert_eq!(page.links, ["#section-1"]);
    assert_eq!(page.images.len(), 1);
}

/// The twins: each defect, made in the good page, is found.
#[test]
fn the_checker_finds_each_defect() {
    let cases = [
        ("unclosed cell", "<td>1</td>", "<td>1"),
        ("stray end tag", "</main>", "</div></main>"),
        ("crossed tags", "<strong>y</strong>", "<strong>y</code>"),
        ("list inside a paragraph", "</p>", "<ul><li>x</li></ul></p>"),
        (
            "cell outside a row",
            "<tbody><tr><td>1</td></tr></tbody>",
            "<tbody><td>1</td></tbody>",
        ),
        ("unknown entity", "a &lt; b", "a &nbsp; b"),
        ("bare ampersand", "a &lt; b", "a & b"),
        ("unescaped angle", "a &lt; b", "a < b"),
        ("duplicate id", "<h1>T</h1>", "<h1 id=\"section-1\">T</h1>"),
        (
            "dangling link",
            "href=\"#section-1\"",
            "href=\"#section-9\"",
        ),
        ("unquoted attribute", "lang=\"en\"", "lang=en"),
        ("image without alt", "alt=\"f\" ", ""),
        (
            "void element closed",
            "<meta charset=\"utf-8\">",
            "<meta charset=\"utf-8\"></meta>",
        ),
        ("no doctype", "<!DOCTYPE html>\n", ""),
        ("two bodies", "</body>", "</body><body></body>"),
        ("unknown element", "<main>", "<main><blink>x</blink>"),
        ("never closed", "</html>\n", ""),
    ];
    for (what, from, to) in cases {
        assert!(GOOD.contains(from), "{what}: `{from}` not in the good page");
        let bad = GOOD.replacen(from, to, 1);
        assert!(html::check(&bad).is_err(), "{what}: not found in\n{bad}");
    }
}
