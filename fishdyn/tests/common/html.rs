//! A strict well-formedness checker for the report's HTML.
//!
//! Why written here: the report's page is produced by one generator
//! (`fishdyn/src/report/document.rs`) in a strict subset of HTML — every attribute value
//! quoted, every non-void element closed explicitly, only the five XML character entities
//! and numeric references. A strict checker can therefore demand more than an HTML5 parser,
//! which by design repairs what it reads (an unclosed `<td>`, a `<ul>` inside a `<p>`) and
//! would accept the very defects this test exists to find. The tokenizing is quick-xml's
//! (already a workspace dependency, for URDF import); what is checked on top is HTML's:
//! which elements exist, which are void, which may contain which, one `<html>` with one
//! `<head>` (holding `<title>`) then one `<body>`, unique `id`s, and every `#fragment` link
//! naming one of them.

use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};
use std::collections::{HashMap, HashSet};

/// Elements with no content and no end tag.
const VOID: &[&str] = &["meta", "img", "br", "hr", "link", "col", "wbr", "source"];

/// Every element the checker knows, with the parents it may appear in (`None`: any parent
/// that allows flow content).
const ELEMENTS: &[(&str, Option<&[&str]>)] = &[
    ("html", Some(&[])),
    ("head", Some(&["html"])),
    ("body", Some(&["html"])),
    ("meta", Some(&["head"])),
    ("title", Some(&["head"])),
    ("style", Some(&["head"])),
    ("main", Some(&["body"])),
    ("nav", None),
    ("h1", None),
    ("h2", None),
    ("h3", None),
    ("h4", None),
    ("p", None),
    ("ul", None),
    ("ol", None),
    ("li", Some(&["ul", "ol"])),
    ("table", None),
    ("caption", Some(&["table"])),
    ("thead", Some(&["table"])),
    ("tbody", Some(&["table"])),
    ("tr", Some(&["thead", "tbody", "table"])),
    ("th", Some(&["tr"])),
    ("td", Some(&["tr"])),
    ("figure", None),
    ("figcaption", Some(&["figure"])),
    ("img", None),
    ("a", None),
    ("code", None),
    ("strong", None),
    ("em", None),
    ("span", None),
    ("br", None),
];

/// Elements that hold phrasing content only: no block may open inside them.
const PHRASING_ONLY: &[&str] = &[
    "p", "h1", "h2", "h3", "h4", "caption", "th", "a", "code", "strong", "em", "span", "title",
];

/// Block elements (flow content that is not phrasing).
const BLOCKS: &[&str] = &[
    "nav", "h1", "h2", "h3", "h4", "p", "ul", "ol", "table", "figure", "main",
];

/// What a well-formed page holds, for further checks.
#[derive(Debug, Default)]
pub struct Page {
    /// Every `id`, in order.
    pub ids: Vec<String>,
    /// Every `href`, in order.
    pub links: Vec<String>,
    /// Every `<img>`'s `src`, in order.
    pub images: Vec<String>,
}

fn check_references(text: &str, at: usize) -> Result<(), String> {
    let mut rest = text;
    while let Some(i) = rest.find('&') {
        let tail = &rest[i + 1..];
        let end = tail
            .find(';')
            .ok_or_else(|| format!("byte {at}: `&` without `;`"))?;
        check_entity(&tail[..end], at)?;
        rest = &tail[end + 1..];
    }
    Ok(())
}

fn check_entity(name: &str, at: usize) -> Result<(), String> {
    let ok = match name.strip_prefix('#') {
        Some(n) => match n.strip_prefix('x') {
            Some(h) => !h.is_empty() && u32::from_str_radix(h, 16).is_ok(),
            None => !n.is_empty() && n.parse::<u32>().is_ok(),
        },
        None => matches!(name, "lt" | "gt" | "amp" | "quot" | "apos"),
    };
    if ok {
        Ok(())
    } else {
        Err(format!("byte {at}: unknown character reference `&{name};`"))
    }
}

fn attributes(e: &BytesStart, at: usize) -> Result<HashMap<String, String>, String> {
    let mut out = HashMap::new();
    for a in e.attributes() {
        let a = a.map_err(|err| format!("byte {at}: bad attribute: {err}"))?;
        let key = String::from_utf8(a.key.as_ref().to_vec())
            .map_err(|_| format!("byte {at}: attribute name is not UTF-8"))?;
        let value = String::from_utf8(a.value.to_vec())
            .map_err(|_| format!("byte {at}: attribute value is not UTF-8"))?;
        check_references(&value, at)?;
        out.insert(key, value);
    }
    Ok(out)
}

/// Checks `html`; returns its ids, links and image sources, or the first defect found.
pub fn check(html: &str) -> Result<Page, String> {
    let known: HashMap<&str, Option<&[&str]>> = ELEMENTS.iter().copied().collect();
    let mut reader = Reader::from_str(html);
    reader.config_mut().check_end_names = false;
    reader.config_mut().check_comments = true;
    let mut stack: Vec<String> = Vec::new();
    let mut seen_doctype = false;
    let mut counts: HashMap<String, usize> = HashMap::new();
    let mut page = Page::default();
    let mut body_seen_before_head = false;
    loop {
        let at = reader.buffer_position() as usize;
        let event = reader.read_event().map_err(|e| format!("byte {at}: {e}"))?;
        let (name, attrs, void_form) = match &event {
            Event::Eof => break,
            Event::DocType(d) => {
                let text = String::from_utf8_lossy(d.as_ref())
                    .trim()
                    .to_ascii_lowercase();
                if seen_doctype || !stack.is_empty() || !counts.is_empty() || text != "html" {
                    return Err(format!("byte {at}: misplaced or wrong doctype `{text}`"));
                }
                seen_doctype = true;
                continue;
            }
            Event::Text(t) => {
                let text = String::from_utf8_lossy(t.as_ref());
                if stack.is_empty() && !text.trim().is_empty() {
                    return Err(format!("byte {at}: text outside <html>"));
                }
                if text.contains('<') {
                    return Err(format!("byte {at}: unescaped `<` in text"));
                }
                continue;
            }
            Event::GeneralRef(r) => {
                check_entity(&String::from_utf8_lossy(r.as_ref()), at)?;
                continue;
            }
            Event::Comment(_) => continue,
            Event::CData(_) | Event::Decl(_) | Event::PI(_) => {
                return Err(format!("byte {at}: XML construct in HTML"));
            }
            Event::End(e) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                match stack.pop() {
                    Some(open) if open == name => continue,
                    Some(open) => {
                        return Err(format!("byte {at}: </{name}> closes <{open}>"));
                    }
                    None => return Err(format!("byte {at}: </{name}> with nothing open")),
                }
            }
            Event::Start(e) => (
                String::from_utf8_lossy(e.name().as_ref()).into_owned(),
                attributes(e, at)?,
                false,
            ),
            Event::Empty(e) => (
                String::from_utf8_lossy(e.name().as_ref()).into_owned(),
                attributes(e, at)?,
                true,
            ),
        };
        if !seen_doctype {
            return Err(format!("byte {at}: <{name}> before <!DOCTYPE html>"));
        }
        let Some(parents) = known.get(name.as_str()) else {
            return Err(format!("byte {at}: unknown element <{name}>"));
        };
        let parent = stack.last().map(String::as_str);
        match (parents, parent) {
            (Some([]), Some(p)) => return Err(format!("byte {at}: <{name}> inside <{p}>")),
            (Some([]), None) => {}
            (Some(allowed), Some(p)) if !allowed.contains(&p) => {
                return Err(format!("byte {at}: <{name}> inside <{p}>"));
            }
            (Some(_), None) => return Err(format!("byte {at}: <{name}> at top level")),
            (None, None) => return Err(format!("byte {at}: <{name}> at top level")),
            (None, Some(p)) => {
                if matches!(
                    p,
                    "html" | "head" | "ul" | "ol" | "table" | "thead" | "tbody" | "tr"
                ) {
                    return Err(format!("byte {at}: <{name}> inside <{p}>"));
                }
            }
            _ => {}
        }
        if BLOCKS.contains(&name.as_str())
            && let Some(p) = stack
                .iter()
                .rev()
                .find(|p| PHRASING_ONLY.contains(&p.as_str()))
        {
            return Err(format!("byte {at}: block <{name}> inside <{p}>"));
        }
        if name == "body" && !counts.contains_key("head") {
            body_seen_before_head = true;
        }
        *counts.entry(name.clone()).or_default() += 1;
        if let Some(id) = attrs.get("id") {
            page.ids.push(id.clone());
        }
        if name == "a" {
            let href = attrs
                .get("href")
                .ok_or_else(|| format!("byte {at}: <a> without href"))?;
            page.links.push(href.clone());
        }
        if name == "img" {
            let src = attrs
                .get("src")
                .ok_or_else(|| format!("byte {at}: <img> without src"))?;
            if attrs.get("alt").is_none_or(|a| a.is_empty()) {
                return Err(format!("byte {at}: <img> without alt text"));
            }
            page.images.push(src.clone());
        }
        let void = VOID.contains(&name.as_str());
        match (void, void_form) {
            (true, _) => {}
            (false, true) => return Err(format!("byte {at}: <{name}/> is not a void element")),
            (false, false) => stack.push(name),
        }
    }
    if let Some(open) = stack.last() {
        return Err(format!("<{open}> is never closed"));
    }
    for once in ["html", "head", "body", "title"] {
        if counts.get(once) != Some(&1) {
            return Err(format!(
                "{} <{once}> elements, not one",
                counts.get(once).unwrap_or(&0)
            ));
        }
    }
    if body_seen_before_head {
        return Err("<body> before <head>".into());
    }
    let mut unique = HashSet::new();
    for id in &page.ids {
        if !unique.insert(id) {
            return Err(format!("id `{id}` is not unique"));
        }
    }
    for link in &page.links {
        if let Some(fragment) = link.strip_prefix('#')
            && !unique.contains(&fragment.to_owned())
        {
            return Err(format!("link `{link}` names no id"));
        }
    }
    Ok(page)
}
