//! The report as a document: headings, paragraphs, lists, tables and figures, rendered to
//! Markdown (`report.md`, figures linked as files beside it) and to one self-contained HTML
//! page (`report.html`, figures embedded as base64 `data:` URIs, styles inline, no scripts,
//! no link or source that leaves the page: its only links are the contents list's anchors).
//!
//! Text may use two inline marks, written the Markdown way in both outputs: `` `code` `` and
//! `**strong**`. Everything else is literal: HTML special characters are escaped.

use base64::Engine as _;
use std::fmt::Write as _;
use std::path::Path;

pub use crate::table::Table;

/// One block of the document.
#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// A section heading; level 1 is the title, 2 a section, 3 a subsection.
    Heading(u8, String),
    /// A paragraph.
    Paragraph(String),
    /// A bulleted list.
    List(Vec<String>),
    /// A table.
    Table(Table),
    /// A PNG figure written beside the report, with its caption and the CSV files holding its
    /// data (file names relative to the report's folder).
    Figure {
        /// The PNG file name.
        file: String,
        /// What the figure shows, naming the thesis figure it corresponds to.
        caption: String,
        /// The CSV files behind it.
        data: Vec<String>,
    },
}

/// A document under construction.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Document {
    /// The blocks, in order.
    pub blocks: Vec<Block>,
}

impl Document {
    /// Appends a heading.
    pub fn heading(&mut self, level: u8, text: impl Into<String>) {
        self.blocks.push(Block::Heading(level, text.into()));
    }

    /// Appends a paragraph.
    pub fn paragraph(&mut self, text: impl Into<String>) {
        self.blocks.push(Block::Paragraph(text.into()));
    }

    /// Appends a bulleted list.
    pub fn list(&mut self, items: Vec<String>) {
        self.blocks.push(Block::List(items));
    }

    /// Appends a table.
    pub fn table(&mut self, table: Table) {
        self.blocks.push(Block::Table(table));
    }

    /// Appends a figure.
    pub fn figure(&mut self, file: impl Into<String>, caption: impl Into<String>, data: &[&str]) {
        self.blocks.push(Block::Figure {
            file: file.into(),
            caption: caption.into(),
            data: data.iter().map(|d| (*d).to_owned()).collect(),
        });
    }

    /// The document as Markdown; figures are image links to the files beside it.
    pub fn to_markdown(&self) -> String {
        let mut out = String::new();
        for block in &self.blocks {
            match block {
                Block::Heading(level, text) => {
                    let _ = writeln!(out, "{} {text}\n", "#".repeat(usize::from(*level)));
                }
                Block::Paragraph(text) => {
                    let _ = writeln!(out, "{text}\n");
                }
                Block::List(items) => {
                    for item in items {
                        let _ = writeln!(out, "- {item}");
                    }
                    out.push('\n');
                }
                Block::Table(t) => {
                    let _ = writeln!(out, "*{}*\n", t.caption);
                    let cell = |c: &str| c.replace('|', "\\|");
                    let _ = writeln!(
                        out,
                        "| {} |",
                        t.header
                            .iter()
                            .map(|h| cell(h))
                            .collect::<Vec<_>>()
                            .join(" | ")
                    );
                    let _ = writeln!(out, "|{}", "---|".repeat(t.header.len()));
                    for row in &t.rows {
                        let _ = writeln!(
                            out,
                            "| {} |",
                            row.iter().map(|c| cell(c)).collect::<Vec<_>>().join(" | ")
                        );
                    }
                    out.push('\n');
                }
                Block::Figure {
                    file,
                    caption,
                    data,
                } => {
                    let _ = writeln!(out, "![{caption}]({file})\n");
                    let _ = writeln!(out, "*{caption}* Data: {}.\n", code_list(data));
                }
            }
        }
        out
    }

    /// The document as one self-contained HTML page titled `title`; every figure is read from
    /// `dir` and embedded.
    ///
    /// # Errors
    ///
    /// The figure file that could not be read, with the IO error.
    pub fn to_html(&self, title: &str, dir: &Path) -> Result<String, (String, std::io::Error)> {
        let mut out = String::new();
        let _ = write!(
            out,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
             <title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<main>\n",
            escape(title)
        );
        // Sections (level-2 headings) get anchors, listed under the title as a contents list;
        // the only links of the page point inside it.
        let sections: Vec<&String> = self
            .blocks
            .iter()
            .filter_map(|b| match b {
                Block::Heading(2, text) => Some(text),
                _ => None,
            })
            .collect();
        let mut section = 0;
        for block in &self.blocks {
            match block {
                Block::Heading(2, text) => {
                    section += 1;
                    let _ = writeln!(out, "<h2 id=\"section-{section}\">{}</h2>", inline(text));
                }
                Block::Heading(level, text) => {
                    let level = (*level).clamp(1, 6);
                    let _ = writeln!(out, "<h{level}>{}</h{level}>", inline(text));
                    if level == 1 && !sections.is_empty() {
                        out.push_str("<nav><ul>\n");
                        for (k, title) in sections.iter().enumerate() {
                            let _ = writeln!(
                                out,
                                "<li><a href=\"#section-{}\">{}</a></li>",
                                k + 1,
                                inline(title)
                            );
                        }
                        out.push_str("</ul></nav>\n");
                    }
                }
                Block::Paragraph(text) => {
                    let _ = writeln!(out, "<p>{}</p>", inline(text));
                }
                Block::List(items) => {
                    out.push_str("<ul>\n");
                    for item in items {
                        let _ = writeln!(out, "<li>{}</li>", inline(item));
                    }
                    out.push_str("</ul>\n");
                }
                Block::Table(t) => {
                    let _ = writeln!(
                        out,
                        "<table>\n<caption>{}</caption>\n<thead><tr>{}</tr></thead>\n<tbody>",
                        inline(&t.caption),
                        t.header
                            .iter()
                            .map(|h| format!("<th>{}</th>", inline(h)))
                            .collect::<String>()
                    );
                    for row in &t.rows {
                        let _ = writeln!(
                            out,
                            "<tr>{}</tr>",
                            row.iter()
                                .map(|c| format!("<td>{}</td>", inline(c)))
                                .collect::<String>()
                        );
                    }
                    out.push_str("</tbody>\n</table>\n");
                }
                Block::Figure {
                    file,
                    caption,
                    data,
                } => {
                    let path = dir.join(file);
                    let png = std::fs::read(&path).map_err(|e| (path.display().to_string(), e))?;
                    let _ = writeln!(
                        out,
                        "<figure>\n<img alt=\"{}\" src=\"data:image/png;base64,{}\">\n\
                         <figcaption>{} <span class=\"files\">File <code>{}</code>; data: {}.</span></figcaption>\n</figure>",
                        escape(caption),
                        base64::engine::general_purpose::STANDARD.encode(png),
                        inline(caption),
                        escape(file),
                        inline(&code_list(data))
                    );
                }
            }
        }
        out.push_str("</main>\n</body>\n</html>\n");
        Ok(out)
    }
}

/// Inline styles of the HTML page (no web fonts, no external sheet).
const STYLE: &str = "body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;line-height:1.45;\
color:#1b1b1b;background:#fff;margin:0}main{max-width:1100px;margin:0 auto;padding:1.5em}\
h1{font-size:1.9em;border-bottom:2px solid #1f4e79}h2{margin-top:2em;border-bottom:1px solid #ccc;\
color:#1f4e79}h3{color:#333}table{border-collapse:collapse;margin:1em 0;font-size:.9em;\
font-variant-numeric:tabular-nums}caption{caption-side:top;text-align:left;font-style:italic;\
padding:.3em 0}th,td{border:1px solid #bbb;padding:.25em .6em;text-align:right}\
th{background:#eef2f7}td:first-child,th:first-child{text-align:left}figure{margin:1.5em 0}\
img{max-width:100%;border:1px solid #ddd}nav ul{columns:2;font-size:.95em}figcaption{font-size:.9em;color:#333}\
.files{color:#666}code{font-family:ui-monospace,Menlo,Consolas,monospace;font-size:.92em;\
background:#f3f3f3;padding:0 .2em}";

/// `a`, `b` and `c` as Markdown code spans, comma-separated.
fn code_list(files: &[String]) -> String {
    files
        .iter()
        .map(|f| format!("`{f}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// `text` with `&`, `<`, `>` and `"` escaped for HTML.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

/// `text` escaped, with `` `code` `` spans and `**strong**` runs turned into HTML elements.
/// An unpaired mark is kept literally.
pub fn inline(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while !rest.is_empty() {
        let code = rest.find('`');
        let strong = rest.find("**");
        let next = match (code, strong) {
            (Some(c), Some(s)) if s < c => Some((s, "**")),
            (Some(c), _) => Some((c, "`")),
            (None, Some(s)) => Some((s, "**")),
            (None, None) => None,
        };
        let Some((start, mark)) = next else {
            out.push_str(&escape(rest));
            break;
        };
        let after = &rest[start + mark.len()..];
        let Some(end) = after.find(mark) else {
            out.push_str(&escape(rest));
            break;
        };
        out.push_str(&escape(&rest[..start]));
        let inner = &after[..end];
        if mark == "`" {
            let _ = write!(out, "<code>{}</code>", escape(inner));
        } else {
            let _ = write!(out, "<strong>{}</strong>", inline(inner));
        }
        rest = &after[end + mark.len()..];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inline_marks_become_elements_and_the_rest_is_escaped() {
        assert_eq!(
            inline("a < b & `x<y` is **not** \"z\""),
            "a &lt; b &amp; <code>x&lt;y</code> is <strong>not</strong> &quot;z&quot;"
        );
        // Unpaired marks stay literal.
        assert_eq!(inline("2 ** 3 and a `tick"), "2 ** 3 and a `tick");
    }

    #[test]
    fn markdown_tables_escape_pipes_and_figures_link_their_files() {
        let mut d = Document::default();
        let mut t = Table::new("caption", &["a", "b"]);
        t.row(vec!["|x|".into(), "1".into()]);
        d.table(t);
        d.figure("f.png", "Fig. 1: thing", &["f.csv"]);
        let md = d.to_markdown();
        assert!(md.contains("| \\|x\\| | 1 |"), "{md}");
        assert!(md.contains("![Fig. 1: thing](f.png)"), "{md}");
        assert!(md.contains("`f.csv`"), "{md}");
    }

    #[test]
    fn html_embeds_figures_and_loads_nothing_external() {
        let dir = std::env::temp_dir().join(format!("fishdyn-doc-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("f.png"), [0x89, b'P', b'N', b'G']).unwrap();
        let mut d = Document::default();
        d.heading(1, "T <1>");
        d.figure("f.png", "cap", &["f.csv"]);
        let html = d.to_html("T", &dir).unwrap();
        // base64 of 89 50 4E 47 is "iVBORw==".
        assert!(
            html.contains("src=\"data:image/png;base64,iVBORw==\""),
            "{html}"
        );
        assert!(html.contains("<h1>T &lt;1&gt;</h1>"));
        assert_eq!(html.matches("src=").count(), 1);
        assert!(!html.contains("href="), "no sections, no contents list");
        d.heading(2, "A & B");
        let html = d.to_html("T", &dir).unwrap();
        assert!(
            html.contains("<a href=\"#section-1\">A &amp; B</a>"),
            "{html}"
        );
        assert!(
            html.contains("<h2 id=\"section-1\">A &amp; B</h2>"),
            "{html}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
        let missing = d.to_html("T", Path::new("/nonexistent-fishdyn"));
        assert!(missing.is_err());
    }
}
