//! A small writer over quick-xml for the modelDescriptions: elements with attributes in order,
//! every attribute value escaped by quick-xml.

use crate::error::Error;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

/// An element's attributes, in order; `None` values are left out.
pub(crate) type Attrs<'a> = Vec<(&'a str, Option<String>)>;

pub(crate) struct Xml(pub(crate) Writer<Vec<u8>>);

impl Xml {
    pub(crate) fn event(&mut self, e: Event) {
        // Writing into memory cannot fail.
        self.0.write_event(e).expect("a Vec takes any bytes");
    }

    fn element(tag: &str, attrs: Attrs) -> BytesStart<'static> {
        let mut e = BytesStart::new(tag.to_string());
        for (k, v) in attrs {
            if let Some(v) = v {
                e.push_attribute((k, v.as_str()));
            }
        }
        e
    }

    pub(crate) fn open(&mut self, tag: &str, attrs: Attrs) {
        self.event(Event::Start(Self::element(tag, attrs)));
    }

    pub(crate) fn empty(&mut self, tag: &str, attrs: Attrs) {
        self.event(Event::Empty(Self::element(tag, attrs)));
    }

    pub(crate) fn close(&mut self, tag: &str) {
        self.event(Event::End(BytesEnd::new(tag)));
    }
}

impl Xml {
    /// A document with its XML declaration, indented by two spaces.
    pub(crate) fn document() -> Self {
        let mut x = Xml(Writer::new_with_indent(Vec::new(), b' ', 2));
        x.event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
        x
    }

    /// The text written, with a final newline.
    pub(crate) fn finish(self) -> Result<String, Error> {
        let mut text = String::from_utf8(self.0.into_inner()).map_err(Error::XmlNotUtf8)?;
        text.push('\n');
        Ok(text)
    }
}

/// An attribute value.
pub(crate) fn some(s: impl ToString) -> Option<String> {
    Some(s.to_string())
}
