//! Mutation fuzz of the URDF reader: the repo's URDFs with byte flips, inserted markup and
//! non-ASCII text, truncations, duplicated or trailing elements and huge numbers must give
//! `Ok` or `Err`, never a panic; an `Ok` model has only finite numbers and an `Err` starts
//! with its position. 5000 cases by default, `PROPTEST_CASES` for more.

use mcmotion_core::{BaseKind, Inertia, JointKind, Model, ModelError, Placement};
use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::{Config, TestRunner};

fn corpus() -> Vec<String> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut texts = Vec::new();
    for dir in ["tests/data/robots", "examples/robots"] {
        for entry in std::fs::read_dir(root.join(dir)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "urdf") {
                texts.push(std::fs::read_to_string(path).unwrap());
            }
        }
    }
    texts.sort();
    assert!(texts.len() >= 4, "the corpus lost files");
    texts
}

/// Text inserted at a random byte: markup characters, non-ASCII, whole elements.
const INSERTS: &[&str] = &[
    "<",
    ">",
    "\"",
    "'",
    "&",
    "/",
    "=",
    " ",
    "\n",
    "é",
    "日本",
    "\u{1F600}",
    "\u{0}",
    "</robot>",
    "<robot name=\"x\">",
    "<!--",
    "-->",
    "<![CDATA[",
    "]]>",
    "<?",
    "?>",
    "<!DOCTYPE r>",
    "/>",
    "&amp;",
    "&bogus;",
    "&#xD800;",
    "<limit effort=\"1\" velocity=\"1\"/>",
    "<link name=\"é\"/>",
    "<joint name=\"j\" type=\"revolute\">",
    "</joint>",
    "<inertial/>",
    "<origin xyz=\"1 2\"/>",
    "<mimic joint=\"\"/>",
    "<axis/>",
];

/// Values written into a random attribute: huge, tiny, non-finite, malformed.
const VALUES: &[&str] = &[
    "1e308",
    "-1e308",
    "1e400",
    "1e16",
    "-1e16",
    "inf",
    "-inf",
    "NaN",
    "1e-320",
    "0",
    "-0",
    "",
    "1 2",
    "1 2 3 4",
    "0x10",
    "1,5",
    "é",
    "1e308 1e308 1e308",
    "nan nan nan",
    "1e7 0 0",
];

#[derive(Clone, Debug)]
enum Mutation {
    FlipByte(Index, u8),
    Insert(Index, usize),
    Truncate(Index),
    Delete(Index, usize),
    /// Copies a slice of the text (elements, tags or halves of them) to another place.
    Duplicate(Index, usize, Index),
    /// Appends a copy of a slice of the text after the end.
    Trailing(Index, usize),
    SetValue(Index, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    // Weighted towards mutations that keep the document readable, so that many cases load.
    prop_oneof![
        1 => (any::<Index>(), 1u8..=255).prop_map(|(i, b)| Mutation::FlipByte(i, b)),
        2 => (any::<Index>(), 0..INSERTS.len()).prop_map(|(i, s)| Mutation::Insert(i, s)),
        1 => any::<Index>().prop_map(Mutation::Truncate),
        1 => (any::<Index>(), 1usize..200).prop_map(|(i, n)| Mutation::Delete(i, n)),
        2 => (any::<Index>(), 1usize..400, any::<Index>())
            .prop_map(|(a, n, b)| Mutation::Duplicate(a, n, b)),
        2 => (any::<Index>(), 1usize..400).prop_map(|(a, n)| Mutation::Trailing(a, n)),
        6 => (any::<Index>(), 0..VALUES.len()).prop_map(|(i, v)| Mutation::SetValue(i, v)),
    ]
}

fn apply(text: &mut Vec<u8>, m: &Mutation) {
    let len = text.len().max(1);
    let slice_of = |text: &[u8], a: &Index, n: usize| {
        let start = a.index(len).min(text.len());
        text[start..(start + n).min(text.len())].to_vec()
    };
    match m {
        Mutation::FlipByte(i, b) => {
            if !text.is_empty() {
                let at = i.index(text.len());
                text[at] ^= b;
            }
        }
        Mutation::Insert(i, s) => {
            let at = i.index(len + 1).min(text.len());
            text.splice(at..at, INSERTS[*s].bytes());
        }
        Mutation::Truncate(i) => text.truncate(i.index(len)),
        Mutation::Delete(i, n) => {
            let at = i.index(len).min(text.len());
            text.drain(at..(at + n).min(text.len()));
        }
        Mutation::Duplicate(a, n, b) => {
            let copy = slice_of(text, a, *n);
            let at = b.index(len + 1).min(text.len());
            text.splice(at..at, copy);
        }
        Mutation::Trailing(a, n) => {
            let copy = slice_of(text, a, *n);
            text.extend(copy);
        }
        Mutation::SetValue(i, v) => {
            // The i-th numeric attribute value (`="-0.5 ..."`), replaced whole.
            let starts: Vec<usize> = text
                .windows(3)
                .enumerate()
                .filter(|(_, w)| w[..2] == *b"=\"" && (w[2].is_ascii_digit() || w[2] == b'-'))
                .map(|(k, _)| k + 2)
                .collect();
            if starts.is_empty() {
                return;
            }
            let start = starts[i.index(starts.len())];
            let end = text[start..]
                .iter()
                .position(|&c| c == b'"')
                .map_or(text.len(), |p| start + p);
            text.splice(start..end, VALUES[*v].bytes());
        }
    }
}

fn finite_placement(p: &Placement) -> bool {
    p.rot.iter().chain(p.trans.iter()).all(|x| x.is_finite())
}

fn finite_inertia(i: &Inertia) -> bool {
    i.mass.is_finite() && i.com.iter().chain(i.rot.iter()).all(|x| x.is_finite())
}

/// Every number of the model is finite, except limits, which may be infinite but not NaN.
fn check_finite(model: &Model) -> Result<(), String> {
    let ok = finite_inertia(&model.root_inertia)
        && model.joints.iter().all(|j| {
            let l = &j.limits;
            finite_placement(&j.placement)
                && finite_inertia(&j.inertia)
                && match j.kind {
                    JointKind::Revolute { axis, .. } | JointKind::Prismatic { axis } => {
                        axis.iter().all(|x| x.is_finite())
                    }
                }
                && [l.lower, l.upper, l.velocity, l.effort]
                    .iter()
                    .all(|x| !x.is_nan())
                && j.mimic
                    .as_ref()
                    .is_none_or(|m| m.multiplier.is_finite() && m.offset.is_finite())
        })
        && model.frames.iter().all(|f| finite_placement(&f.placement))
        && model.shapes.iter().all(|s| finite_placement(&s.origin));
    if ok {
        Ok(())
    } else {
        Err(format!("non-finite number in model `{}`", model.name))
    }
}

/// `<string>:line:column: ` at the start of a reader error.
fn positioned(msg: &str) -> bool {
    let Some(rest) = msg.strip_prefix("<string>:") else {
        return false;
    };
    let mut parts = rest.splitn(3, ':');
    let digits =
        |s: Option<&str>| s.is_some_and(|s| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()));
    digits(parts.next()) && digits(parts.next()) && parts.next().is_some_and(|s| s.starts_with(' '))
}

#[test]
fn mutated_urdfs_never_panic() {
    let corpus = corpus();
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5000);
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    });
    let strategy = (0..corpus.len(), prop::collection::vec(mutation(), 1..4));
    let (ok, err) = (std::cell::Cell::new(0usize), std::cell::Cell::new(0usize));
    runner
        .run(&strategy, |(file, mutations)| {
            let mut bytes = corpus[file].clone().into_bytes();
            for m in &mutations {
                apply(&mut bytes, m);
            }
            let text = String::from_utf8_lossy(&bytes);
            for base in [BaseKind::Fixed, BaseKind::FreeFlyer] {
                match Model::from_urdf_str(&text, base) {
                    Ok(model) => {
                        check_finite(&model).map_err(TestCaseError::fail)?;
                        ok.set(ok.get() + 1);
                    }
                    Err(ModelError::Syntax(msg) | ModelError::Invalid(msg)) => {
                        prop_assert!(positioned(&msg), "error without position: {msg}");
                        err.set(err.get() + 1);
                    }
                    Err(e) => return Err(TestCaseError::fail(format!("unexpected error {e:?}"))),
                }
            }
            Ok(())
        })
        .unwrap();
    let (ok, err) = (ok.get(), err.get());
    println!("{cases} cases: {ok} loads, {err} errors");
    // Both outcomes must occur, or the mutations are too weak (or too strong) to test much.
    assert!(ok > 0 && err > 0, "{ok} loads, {err} errors");
}
