//! Which top-level `<joint>` elements have a `<limit>` child.
//!
//! urdf-rs fills a missing `<limit>` with zeros (`#[serde(default)]`), which cannot be told
//! apart from an explicit `<limit lower="0" upper="0" effort="0" velocity="0"/>` (the double
//! pendulum has exactly that). This minimal tag scanner answers the one question urdf-rs
//! cannot. It runs only after urdf-rs accepted the document, so it may assume well-formed XML.

use std::collections::HashSet;

/// Names of the `<robot>/<joint>` elements that contain a `<limit>` element.
pub(super) fn joints_with_limit(xml: &str) -> HashSet<String> {
    let mut found = HashSet::new();
    let mut depth = 0usize;
    let mut joint: Option<String> = None;
    let mut rest = xml;
    while let Some(start) = rest.find('<') {
        rest = &rest[start..];
        // Markup that is not an element: skip it whole (it may contain '<' or '>').
        if let Some(skip) = skip_non_element(rest) {
            rest = &rest[skip..];
            continue;
        }
        let Some((tag_len, tag)) = read_tag(rest) else {
            break;
        };
        rest = &rest[tag_len..];
        match tag {
            Tag::Close => {
                depth = depth.saturating_sub(1);
                if depth == 1 {
                    joint = None;
                }
            }
            Tag::Open {
                name,
                joint_name,
                empty,
            } => {
                if depth == 1 && name == "joint" {
                    joint = (!empty).then_some(joint_name).flatten();
                } else if depth == 2 && name == "limit" {
                    if let Some(j) = &joint {
                        found.insert(j.clone());
                    }
                }
                if !empty {
                    depth += 1;
                }
            }
        }
    }
    found
}

/// Length of a comment, CDATA section, processing instruction or doctype at the start of `s`.
fn skip_non_element(s: &str) -> Option<usize> {
    let until = |open: &str, close: &str| {
        s.strip_prefix(open)
            .map(|body| open.len() + body.find(close).map_or(body.len(), |i| i + close.len()))
    };
    until("<!--", "-->")
        .or_else(|| until("<![CDATA[", "]]>"))
        .or_else(|| until("<?", "?>"))
        .or_else(|| {
            // A doctype may hold an internal subset in brackets.
            let body = s.strip_prefix("<!")?;
            let end = match (body.find('['), body.find('>')) {
                (Some(b), Some(g)) if b < g => body[b..].find("]>").map(|i| b + i + 2),
                (_, g) => g.map(|g| g + 1),
            };
            Some(2 + end.unwrap_or(body.len()))
        })
}

enum Tag {
    Close,
    Open {
        name: String,
        joint_name: Option<String>,
        empty: bool,
    },
}

/// Reads one start, empty or end tag at the start of `s`; returns its length and kind.
fn read_tag(s: &str) -> Option<(usize, Tag)> {
    // Find the closing '>' outside quoted attribute values.
    let mut quote: Option<char> = None;
    let mut end = None;
    for (i, c) in s.char_indices().skip(1) {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') => quote = Some(c),
            (None, '>') => {
                end = Some(i);
                break;
            }
            _ => {}
        }
    }
    let end = end?;
    let inner = &s[1..end];
    if inner.starts_with('/') {
        return Some((end + 1, Tag::Close));
    }
    let empty = inner.ends_with('/');
    let inner = inner.strip_suffix('/').unwrap_or(inner);
    let name_len = inner
        .find(|c: char| c.is_whitespace())
        .unwrap_or(inner.len());
    let name = inner[..name_len].to_string();
    let joint_name = attribute(&inner[name_len..], "name");
    Some((
        end + 1,
        Tag::Open {
            name,
            joint_name,
            empty,
        },
    ))
}

/// The unescaped value of attribute `key` in the attribute list `attrs`.
fn attribute(attrs: &str, key: &str) -> Option<String> {
    let mut rest = attrs;
    loop {
        rest = rest.trim_start();
        let eq = rest.find('=')?;
        let k = rest[..eq].trim();
        let after = rest[eq + 1..].trim_start();
        let q = after.chars().next()?;
        let close = after[1..].find(q)?;
        let value = &after[1..1 + close];
        if k == key {
            return Some(unescape(value));
        }
        rest = &after[close + 2..];
    }
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

#[cfg(test)]
mod tests {
    use super::joints_with_limit;

    #[test]
    fn finds_only_top_level_joint_limits() {
        let xml = r#"<?xml version="1.0"?>
<!-- <joint name="commented"><limit/></joint> -->
<robot name="r">
  <joint name="a" type="revolute"><parent link="x"/><limit velocity="1" note='a>b'/></joint>
  <joint name="b&amp;c" type="revolute"><limit velocity="1"/></joint>
  <joint name="no_limit" type="revolute"><parent link="x"/></joint>
  <joint name="empty"/>
  <transmission name="t"><joint name="nested"><limit/></joint></transmission>
  <gazebo><![CDATA[ <joint name="cdata"><limit/></joint> ]]></gazebo>
</robot>"#;
        let mut found: Vec<String> = joints_with_limit(xml).into_iter().collect();
        found.sort();
        assert_eq!(found, ["a", "b&c"]);
    }
}
