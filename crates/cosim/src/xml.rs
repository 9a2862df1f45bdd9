//! A small element tree over quick-xml's reader: the SSD and modelDescription.xml readers walk
//! it and refuse, by name, what they do not understand. Namespaces are dropped (the local
//! names of SSP 1.0 and FMI 2.0 do not collide within one file).

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

/// The largest XML file read: a modelDescription.xml of the largest FMUs is below 1 MB.
pub const MAX_XML_BYTES: usize = 64 << 20;

/// The deepest nesting of elements read: SSP and FMI files nest fewer than ten deep, and a tree
/// of millions of levels would overflow the stack when it is dropped.
pub const MAX_DEPTH: usize = 64;

/// One element: its local name, its attributes in document order, its child elements, and
/// the byte offset of its start tag (for messages).
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    pub name: String,
    pub attributes: Vec<(String, String)>,
    pub children: Vec<Element>,
    pub offset: u64,
}

/// Why an XML file cannot be read, with the byte offset where the reader stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("byte {offset}: {reason}")]
pub struct XmlError {
    pub offset: u64,
    pub reason: String,
}

impl Element {
    pub fn attribute(&self, name: &str) -> Option<&str> {
        self.attributes.iter().find(|(key, _)| key == name).map(|(_, value)| value.as_str())
    }

    pub fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }

    pub fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }
}

fn element(start: &BytesStart, offset: u64) -> Result<Element, XmlError> {
    let name = String::from_utf8_lossy(start.local_name().as_ref()).into_owned();
    let mut attributes = Vec::new();
    for attribute in start.attributes() {
        let attribute = attribute.map_err(|e| XmlError { offset, reason: e.to_string() })?;
        let key = String::from_utf8_lossy(attribute.key.local_name().as_ref()).into_owned();
        let value = attribute.unescape_value().map_err(|e| XmlError { offset, reason: e.to_string() })?;
        attributes.push((key, value.into_owned()));
    }
    Ok(Element { name, attributes, children: Vec::new(), offset })
}

/// Parses a whole document into its root element; text and comments are dropped.
pub fn parse(text: &str) -> Result<Element, XmlError> {
    if text.len() > MAX_XML_BYTES {
        return Err(XmlError { offset: 0, reason: format!("larger than the {MAX_XML_BYTES} bytes read") });
    }
    let mut reader = Reader::from_str(text);
    let mut open: Vec<Element> = Vec::new();
    let mut root = None;
    loop {
        let offset = reader.buffer_position();
        let event =
            reader.read_event().map_err(|e| XmlError { offset: reader.error_position(), reason: e.to_string() })?;
        let closed = match event {
            Event::Start(start) => {
                if open.len() >= MAX_DEPTH {
                    return Err(XmlError {
                        offset,
                        reason: format!("elements nest deeper than the {MAX_DEPTH} levels read"),
                    });
                }
                open.push(element(&start, offset)?);
                None
            }
            Event::Empty(start) => Some(element(&start, offset)?),
            Event::End(_) => open.pop(),
            Event::Eof => break,
            _ => None,
        };
        if let Some(done) = closed {
            match open.last_mut() {
                Some(parent) => parent.children.push(done),
                None if root.is_none() => root = Some(done),
                None => return Err(XmlError { offset, reason: "a second root element".into() }),
            }
        }
    }
    if let Some(unclosed) = open.last() {
        return Err(XmlError { offset: unclosed.offset, reason: format!("<{}> is never closed", unclosed.name) });
    }
    root.ok_or(XmlError { offset: 0, reason: "no root element".into() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elements_attributes_and_children() {
        let root =
            parse(r#"<?xml version="1.0"?><a:r xmlns:a="x" k="v &amp; w"><b n="1"/><!-- c --><b n="2"><c/></b></a:r>"#)
                .unwrap();
        assert_eq!(root.name, "r");
        assert_eq!(root.attribute("k"), Some("v & w"));
        let names: Vec<_> = root.children_named("b").map(|b| b.attribute("n").unwrap()).collect();
        assert_eq!(names, ["1", "2"]);
        assert_eq!(root.children[1].children[0].name, "c");
    }

    #[test]
    fn broken_documents_are_refused_with_an_offset() {
        assert!(parse("<r><b></r>").is_err());
        assert!(parse("<r>").is_err());
        assert!(parse("").is_err());
        assert!(parse("<r/><s/>").is_err());
    }
}
