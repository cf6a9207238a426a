//! The one XML pass: the first top-level `<robot>` element as a small element tree with byte
//! offsets, everything else checked for well-formedness and dropped.
//!
//! As urdfdom does (tinyxml2 parses the whole document, then urdfdom takes the first
//! `<robot>`), content before and after the robot is still read: elements, comments and
//! stray end tags there are ignored, while a syntax error or non-blank text is an error with
//! its position.

use super::Fail;
use quick_xml::errors::{Error, IllFormedError, SyntaxError};
use quick_xml::events::attributes::AttrError;
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

/// Elements nested deeper below `<robot>` than this are never read by URDF (the deepest is
/// `robot/link/visual/geometry/box`), so they are not stored: this bounds the tree's depth
/// whatever the input.
const KEPT_DEPTH: usize = 4;

/// One XML element: its tag name, attributes and kept child elements (text is dropped).
pub(super) struct Element {
    /// Tag name as written (with any namespace prefix).
    pub name: String,
    /// Byte offset of the `<` that opens it.
    pub pos: usize,
    /// Attributes in document order, values unescaped.
    pub attrs: Vec<Attr>,
    /// Child elements in document order.
    pub children: Vec<Element>,
}

/// One attribute of an [`Element`].
pub(super) struct Attr {
    /// Attribute name as written.
    pub name: String,
    /// Unescaped value.
    pub value: String,
    /// Byte offset of the attribute's name.
    pub pos: usize,
}

impl Element {
    /// The value and offset of attribute `name`.
    pub fn attr(&self, name: &str) -> Option<(&str, usize)> {
        self.attrs
            .iter()
            .find(|a| a.name == name)
            .map(|a| (a.value.as_str(), a.pos))
    }

    /// The first child named `name` (tinyxml2's `FirstChildElement`, as urdfdom reads).
    pub fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    /// Every child named `name`.
    pub fn children<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
}

/// Byte offset of `part` in `text`, when `part` is a slice of it.
fn offset_in(text: &str, part: &[u8]) -> Option<usize> {
    let at = (part.as_ptr() as usize).checked_sub(text.as_ptr() as usize)?;
    (at <= text.len()).then_some(at)
}

fn syntax(pos: usize, msg: String) -> Fail {
    Fail {
        pos,
        msg,
        syntax: true,
    }
}

/// Reads the document and returns its first top-level `<robot>` element.
pub(super) fn read_robot(text: &str) -> Result<Element, Fail> {
    let mut reader = Reader::from_str(text);
    // tinyxml2 ignores an end tag at the top level (`</x>` after `</robot>`).
    reader.config_mut().allow_unmatched_ends = true;
    let mut robot: Option<Element> = None;
    // Open elements inside the robot that are being kept (the robot itself first).
    let mut stack: Vec<Element> = Vec::new();
    // Every open element: name and offset, for "not closed" errors.
    let mut open: Vec<(String, usize)> = Vec::new();
    loop {
        let event = reader.read_event().map_err(|e| {
            let pos = usize::try_from(reader.error_position()).unwrap_or(text.len());
            syntax(pos.min(text.len()), describe(&e))
        })?;
        let (tag, empty) = match event {
            Event::Start(tag) => (tag, false),
            Event::Empty(tag) => (tag, true),
            Event::End(_) => {
                close(&mut open, &mut stack, &mut robot);
                continue;
            }
            Event::Eof => break,
            Event::Text(t) if open.is_empty() => {
                // A byte-order mark is not text.
                let rest = t.strip_prefix("\u{feff}".as_bytes()).unwrap_or(&t);
                if let Some(first) = rest.iter().position(|b| !b.is_ascii_whitespace()) {
                    let pos = offset_in(text, &rest[first..]).unwrap_or(0);
                    return Err(syntax(pos, "text outside the <robot> element".to_string()));
                }
                continue;
            }
            Event::GeneralRef(r) if open.is_empty() => {
                let pos = offset_in(text, r.as_ref()).map_or(0, |p| p.saturating_sub(1));
                return Err(syntax(pos, "text outside the <robot> element".to_string()));
            }
            _ => continue,
        };
        let pos = offset_in(text, tag.name().as_ref()).map_or(0, |p| p.saturating_sub(1));
        let name = String::from_utf8_lossy(tag.name().as_ref()).into_owned();
        // Keep the first top-level <robot>, and below it whatever URDF can read: an element
        // whose ancestors are all kept, not too deep.
        let keep = if open.is_empty() {
            robot.is_none() && name == "robot"
        } else {
            !stack.is_empty() && stack.len() == open.len() && open.len() <= KEPT_DEPTH
        };
        // Read the attributes of every element, kept or not: malformed ones are an error
        // anywhere, as in tinyxml2.
        let attrs = attributes(text, &tag, pos)?;
        if keep {
            stack.push(Element {
                attrs,
                name: name.clone(),
                pos,
                children: Vec::new(),
            });
        }
        open.push((name, pos));
        if empty {
            close(&mut open, &mut stack, &mut robot);
        }
    }
    if let Some((name, pos)) = open.last() {
        return Err(syntax(
            text.len(),
            format!(
                "the document ends inside element <{name}> (opened at {}), which is not closed",
                super::line_col(text, *pos)
            ),
        ));
    }
    robot.ok_or_else(|| syntax(0, "no <robot> element".to_string()))
}

/// Ends the innermost open element; a kept one joins its parent (or becomes the robot).
fn close(open: &mut Vec<(String, usize)>, stack: &mut Vec<Element>, robot: &mut Option<Element>) {
    if stack.len() == open.len() {
        if let Some(done) = stack.pop() {
            match stack.last_mut() {
                Some(parent) => parent.children.push(done),
                None => *robot = Some(done),
            }
        }
    }
    open.pop();
}

fn attributes(text: &str, tag: &BytesStart, tag_pos: usize) -> Result<Vec<Attr>, Fail> {
    let mut out = Vec::new();
    for attr in tag.attributes() {
        let attr = attr.map_err(|e| {
            let pos = attr_error_offset(&e).map_or(tag_pos, |p| {
                // Offsets in an attribute error count from the start of the tag's inside.
                offset_in(text, tag.as_ref()).map_or(tag_pos, |start| start + p)
            });
            syntax(
                pos.min(text.len()),
                format!("malformed attribute: {}", attr_words(&e)),
            )
        })?;
        let pos = offset_in(text, attr.key.as_ref()).unwrap_or(tag_pos);
        let name = String::from_utf8_lossy(attr.key.as_ref()).into_owned();
        let value = attr
            .unescape_value()
            .map_err(|e| syntax(pos, format!("attribute `{name}`: {}", describe(&e))))?
            .into_owned();
        out.push(Attr { name, value, pos });
    }
    Ok(out)
}

fn attr_error_offset(e: &AttrError) -> Option<usize> {
    match *e {
        AttrError::ExpectedEq(p)
        | AttrError::ExpectedValue(p)
        | AttrError::UnquotedValue(p)
        | AttrError::ExpectedQuote(p, _)
        | AttrError::Duplicated(p, _) => Some(p),
    }
}

fn attr_words(e: &AttrError) -> &'static str {
    match e {
        AttrError::ExpectedEq(_) => "expected `=` after the attribute name",
        AttrError::ExpectedValue(_) => "expected a quoted value after `=`",
        AttrError::UnquotedValue(_) => "attribute values must be quoted",
        AttrError::ExpectedQuote(..) => "the value's closing quote is missing",
        AttrError::Duplicated(..) => "the same attribute appears twice",
    }
}

/// quick-xml's error in plain words (its own messages name internal tokens).
fn describe(e: &Error) -> String {
    match e {
        Error::Syntax(s) => match s {
            SyntaxError::InvalidBangMarkup => "`<!` starts neither a comment, CDATA nor DOCTYPE",
            SyntaxError::UnclosedPI => "processing instruction `<?` is not closed by `?>`",
            SyntaxError::UnclosedXmlDecl => "XML declaration `<?xml` is not closed by `?>`",
            SyntaxError::UnclosedComment => "comment `<!--` is not closed by `-->`",
            SyntaxError::UnclosedDoctype => "DOCTYPE is not closed by `>`",
            SyntaxError::UnclosedCData => "CDATA section is not closed by `]]>`",
            SyntaxError::UnclosedTag => "tag is not closed by `>`",
            SyntaxError::UnclosedSingleQuotedAttributeValue
            | SyntaxError::UnclosedDoubleQuotedAttributeValue => {
                "attribute value's closing quote is missing"
            }
        }
        .to_string(),
        Error::IllFormed(i) => match i {
            IllFormedError::MissingDeclVersion(_) => "XML declaration has no `version`".to_string(),
            IllFormedError::MissingDoctypeName => "DOCTYPE has no name".to_string(),
            IllFormedError::MissingEndTag(name) => format!("element <{name}> is not closed"),
            IllFormedError::UnmatchedEndTag(name) => {
                format!("end tag </{name}> closes no open element")
            }
            IllFormedError::MismatchedEndTag { expected, found } => {
                format!("end tag </{found}> does not match the open element <{expected}>")
            }
            IllFormedError::DoubleHyphenInComment => "`--` inside a comment".to_string(),
            IllFormedError::UnclosedReference => "`&` is not followed by `name;`".to_string(),
        },
        Error::InvalidAttr(a) => format!("malformed attribute: {}", attr_words(a)),
        Error::Escape(_) => {
            "unknown or malformed character reference (`&...;`); write `&amp;` for `&`".to_string()
        }
        Error::Encoding(_) => "text is not valid UTF-8".to_string(),
        Error::Namespace(_) => "malformed namespace prefix".to_string(),
        Error::Io(io) => format!("read error: {io}"),
    }
}
