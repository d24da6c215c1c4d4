//! A first pass over the URDF text with an XML reader (quick-xml, the reader urdf-rs itself
//! uses): checks that the text is XML at all, and records for every top-level `<link>` and
//! `<joint>` where its start tag is, the joint's `type`, its `<mimic>` and whether a link has an
//! `<inertial>`. urdf-rs gives the content but no positions; this index lets every error say
//! where the offending element is.

use std::collections::HashMap;

use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};

use super::error::{At, SourcePosition, UrdfError};

/// What the first pass learned about one `<joint>`.
#[derive(Clone, Debug, Default)]
pub(crate) struct JointScan {
    pub(crate) at: Option<SourcePosition>,
    pub(crate) kind: String,
    pub(crate) mimicked: Option<String>,
}

/// What the first pass learned about one `<link>`.
#[derive(Clone, Debug, Default)]
pub(crate) struct LinkScan {
    pub(crate) at: Option<SourcePosition>,
    pub(crate) has_inertial: bool,
}

/// Positions and facts of the top-level elements, by name.
#[derive(Clone, Debug, Default)]
pub(crate) struct SourceIndex {
    pub(crate) links: HashMap<String, LinkScan>,
    pub(crate) joints: HashMap<String, JointScan>,
}

impl SourceIndex {
    /// Where link `name` is declared.
    pub(crate) fn link_at(&self, name: &str) -> At {
        At(self.links.get(name).and_then(|l| l.at))
    }

    /// Where joint `name` is declared.
    pub(crate) fn joint_at(&self, name: &str) -> At {
        At(self.joints.get(name).and_then(|j| j.at))
    }
}

/// Line and column of byte `offset` in `text`.
fn position(text: &str, offset: usize) -> SourcePosition {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    SourcePosition {
        line,
        column: before[line_start..].chars().count() + 1,
    }
}

fn attribute(tag: &BytesStart<'_>, key: &str) -> Option<String> {
    tag.try_get_attribute(key)
        .ok()
        .flatten()
        .and_then(|a| a.unescape_value().ok().map(|v| v.into_owned()))
}

/// Which top-level element the reader is inside.
enum Open {
    Link(String),
    Joint(String),
    Other,
}

/// Scans `text`; `source_name` names it in the error ("the URDF text" or the path).
///
/// # Errors
/// [`UrdfError::NotXml`] when the text is not well-formed XML or has no `<robot>` root.
pub(crate) fn scan(text: &str, source_name: &str) -> Result<SourceIndex, UrdfError> {
    let not_xml = |offset: usize, message: String| UrdfError::NotXml {
        source_name: source_name.to_owned(),
        at: At(Some(position(text, offset))),
        message,
    };
    let mut reader = Reader::from_str(text);
    let mut index = SourceIndex::default();
    let mut depth = 0usize;
    let mut open = Open::Other;
    let mut saw_robot = false;
    loop {
        let start = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
        let event = reader.read_event().map_err(|err| {
            let offset = usize::try_from(reader.error_position()).unwrap_or(start);
            not_xml(offset, err.to_string())
        })?;
        let (tag, empty) = match &event {
            Event::Start(tag) => (tag, false),
            Event::Empty(tag) => (tag, true),
            Event::End(_) => {
                depth = depth.saturating_sub(1);
                if depth == 1 {
                    open = Open::Other;
                }
                continue;
            }
            Event::Eof => break,
            Event::Text(t) if depth == 0 && !t.iter().all(u8::is_ascii_whitespace) => {
                return Err(not_xml(start, "text outside of any element".into()));
            }
            _ => continue,
        };
        let name = tag.name();
        let at = Some(position(text, start));
        match (depth, name.as_ref()) {
            (0, b"robot") => saw_robot = true,
            (0, other) => {
                return Err(not_xml(
                    start,
                    format!(
                        "the root element is <{}>, not <robot>",
                        String::from_utf8_lossy(other)
                    ),
                ));
            }
            (1, b"link") => {
                let link = attribute(tag, "name").unwrap_or_default();
                index.links.entry(link.clone()).or_insert(LinkScan {
                    at,
                    has_inertial: false,
                });
                open = Open::Link(link);
            }
            (1, b"joint") => {
                let joint = attribute(tag, "name").unwrap_or_default();
                index.joints.entry(joint.clone()).or_insert(JointScan {
                    at,
                    kind: attribute(tag, "type").unwrap_or_default(),
                    mimicked: None,
                });
                open = Open::Joint(joint);
            }
            (2, b"inertial") => {
                if let Open::Link(link) = &open {
                    if let Some(l) = index.links.get_mut(link) {
                        l.has_inertial = true;
                    }
                }
            }
            (2, b"mimic") => {
                if let Open::Joint(joint) = &open {
                    if let Some(j) = index.joints.get_mut(joint) {
                        j.mimicked = Some(attribute(tag, "joint").unwrap_or_default());
                    }
                }
            }
            _ => {}
        }
        if empty {
            if depth == 1 {
                open = Open::Other;
            }
        } else {
            depth += 1;
        }
    }
    if !saw_robot {
        return Err(not_xml(0, "no <robot> element".into()));
    }
    Ok(index)
}
