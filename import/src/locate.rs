//! Where each `<link>` and `<joint>` of a URDF starts, and which links declare
//! `<inertial>`: what the parsed [`urdf_rs::Robot`] does not keep.
//!
//! `urdf_rs` parses into plain structs without positions, and gives a link without
//! `<inertial>` a default one of zero mass. Errors must name a line, and a missing
//! `<inertial>` must be told apart from a zero mass, so this one pass over the XML events
//! (quick-xml, the reader `urdf_rs` itself depends on) records both.

use std::collections::HashMap;

use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};

/// The line of `<robot>` and of every top-level `<link>` and `<joint>` (children of `<robot>`; joints
/// inside `<transmission>` are not indexed) and the links with an `<inertial>` child.
#[derive(Debug, Default)]
pub(crate) struct Index {
    robot_line: Option<usize>,
    link_lines: HashMap<String, usize>,
    joint_lines: HashMap<String, usize>,
    with_inertial: Vec<String>,
}

impl Index {
    /// Indexes `text`; `Err` carries the XML reader's message.
    pub(crate) fn new(text: &str) -> Result<Index, String> {
        let mut reader = Reader::from_str(text);
        let mut index = Index::default();
        // Depth of the element being read: `<robot>` is 0, its children 1.
        let mut depth = 0usize;
        // The top-level link whose children are being read.
        let mut open_link: Option<String> = None;
        loop {
            let start = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
            let event = reader
                .read_event()
                .map_err(|e| format!("at byte {start}: {e}"))?;
            match event {
                Event::Start(ref tag) | Event::Empty(ref tag) => {
                    let empty = matches!(event, Event::Empty(_));
                    let local = tag.local_name();
                    let name = local.as_ref();
                    if depth == 0 && name == b"robot" {
                        index.robot_line = Some(line_of(text, start));
                    } else if depth == 1 && (name == b"link" || name == b"joint") {
                        let element_name = attribute(&reader, tag, "name")?.unwrap_or_default();
                        let line = line_of(text, start);
                        let lines = if name == b"link" {
                            &mut index.link_lines
                        } else {
                            &mut index.joint_lines
                        };
                        lines.entry(element_name.clone()).or_insert(line);
                        if name == b"link" && !empty {
                            open_link = Some(element_name);
                        }
                    } else if depth == 2
                        && name == b"inertial"
                        && let Some(link) = &open_link
                    {
                        index.with_inertial.push(link.clone());
                    }
                    if !empty {
                        depth += 1;
                    }
                }
                Event::End(_) => {
                    depth = depth.saturating_sub(1);
                    if depth == 1 {
                        open_link = None;
                    }
                }
                Event::Eof => return Ok(index),
                _ => {}
            }
        }
    }

    /// The line of the `<robot>` start tag.
    pub(crate) fn robot_line(&self) -> Option<usize> {
        self.robot_line
    }

    /// The line of the first `<link>` named `name`.
    pub(crate) fn link_line(&self, name: &str) -> Option<usize> {
        self.link_lines.get(name).copied()
    }

    /// The line of the first top-level `<joint>` named `name`.
    pub(crate) fn joint_line(&self, name: &str) -> Option<usize> {
        self.joint_lines.get(name).copied()
    }

    /// Whether a `<link>` named `name` has an `<inertial>` child.
    pub(crate) fn has_inertial(&self, name: &str) -> bool {
        self.with_inertial.iter().any(|l| l == name)
    }
}

/// The unescaped value of attribute `key` of `tag`.
fn attribute(
    reader: &Reader<&[u8]>,
    tag: &BytesStart<'_>,
    key: &str,
) -> Result<Option<String>, String> {
    let Some(attr) = tag.try_get_attribute(key).map_err(|e| e.to_string())? else {
        return Ok(None);
    };
    attr.decode_and_unescape_value(reader.decoder())
        .map(|v| Some(v.into_owned()))
        .map_err(|e| e.to_string())
}

/// The 1-based line of byte `offset` in `text`, skipping the whitespace that precedes
/// the element (the reader's position is where the previous event ended).
fn line_of(text: &str, offset: usize) -> usize {
    let offset = offset.min(text.len());
    let tag = text[offset..]
        .find(|c: char| !c.is_whitespace())
        .map_or(offset, |skip| offset + skip);
    text.as_bytes()[..tag]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = r#"<?xml version="1.0"?>
<robot name="r">
  <link name="a">
    <inertial><mass value="1"/></inertial>
  </link>
  <link name="b"/>
  <joint name="j" type="revolute">
    <parent link="a"/><child link="b"/>
  </joint>
  <transmission name="t">
    <joint name="j"><hardwareInterface>x</hardwareInterface></joint>
  </transmission>
</robot>
"#;

    #[test]
    fn lines_are_those_of_the_start_tags() {
        let index = Index::new(TEXT).unwrap();
        assert_eq!(index.robot_line(), Some(2));
        assert_eq!(index.link_line("a"), Some(3));
        assert_eq!(index.link_line("b"), Some(6));
        assert_eq!(
            index.joint_line("j"),
            Some(7),
            "not the transmission's <joint>"
        );
        assert_eq!(index.link_line("j"), None);
    }

    #[test]
    fn inertial_presence_is_recorded_per_link() {
        let index = Index::new(TEXT).unwrap();
        assert!(index.has_inertial("a"));
        assert!(!index.has_inertial("b"));
    }

    #[test]
    fn malformed_xml_is_an_error() {
        assert!(Index::new("<robot><link name='a'></robot>").is_err());
    }
}
