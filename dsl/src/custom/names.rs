//! The names a custom constraint uses: asked for once by a probing call, resolved to indices.

use super::{AnyContext, Context, CustomConstraint};
use mcmotion_core::model::nearest;
use mcmotion_core::Model;
use std::cell::RefCell;
use thiserror::Error;

/// What kind of name a constraint asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum NameKind {
    Dof,
    Frame,
    Contact,
}

impl NameKind {
    fn what(self) -> &'static str {
        match self {
            NameKind::Dof => "dof",
            NameKind::Frame => "frame",
            NameKind::Contact => "contact",
        }
    }
}

/// The names a custom constraint uses, resolved to indices (dofs and frames of the model,
/// contacts of the problem).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Names {
    /// `(dof name, dof index)`.
    pub dofs: Vec<(String, usize)>,
    /// `(frame name, frame index)`.
    pub frames: Vec<(String, usize)>,
    /// `(contact name, index in the problem's contacts)`.
    pub contacts: Vec<(String, usize)>,
}

impl Names {
    /// The index resolved for `name` of kind `kind`, if the probe asked for it.
    pub(super) fn find(&self, kind: NameKind, name: &str) -> Option<usize> {
        let list = match kind {
            NameKind::Dof => &self.dofs,
            NameKind::Frame => &self.frames,
            NameKind::Contact => &self.contacts,
        };
        list.iter().find(|(n, _)| n == name).map(|(_, i)| *i)
    }
}

/// A name a custom constraint asks for that the model (dof, frame) or the problem (contact)
/// does not have, with the nearest valid ones.
#[derive(Clone, Debug, Error, PartialEq)]
#[error("unknown {what} `{name}`; nearest: {}", nearest_list(near))]
pub struct NameError {
    /// "dof", "frame" or "contact".
    pub what: &'static str,
    /// The name asked for.
    pub name: String,
    /// Existing names closest to it.
    pub near: Vec<String>,
}

/// `a, b, c`, or `(none)`: how errors list the nearest names.
pub(crate) fn nearest_list(near: &[String]) -> String {
    if near.is_empty() {
        "(none)".to_string()
    } else {
        near.join(", ")
    }
}

/// Calls `c` once with a probing context (the model, phase `phase`, every value zero) and
/// resolves every name it asked for; `contacts` are the problem's contact names.
pub(crate) fn prepare(
    c: &dyn CustomConstraint,
    model: &Model,
    contacts: &[&str],
    phase: &str,
) -> Result<Names, NameError> {
    let requests = RefCell::new(Vec::new());
    let ctx = Context::<f64>::probe(model, phase, &requests);
    let _ = c.evaluate(AnyContext::F64(&ctx));
    let mut asked = requests.into_inner();
    asked.sort();
    asked.dedup();
    let mut names = Names::default();
    let dof_names = model.dof_names();
    for (kind, name) in asked {
        let (found, list, candidates): (Option<usize>, _, Vec<&str>) = match kind {
            NameKind::Dof => (
                dof_names.iter().position(|n| *n == name),
                &mut names.dofs,
                dof_names.iter().map(|s| s.as_str()).collect(),
            ),
            NameKind::Frame => (
                model.frames.iter().position(|f| f.name == name),
                &mut names.frames,
                model.frames.iter().map(|f| f.name.as_str()).collect(),
            ),
            NameKind::Contact => (
                contacts.iter().position(|n| *n == name),
                &mut names.contacts,
                contacts.to_vec(),
            ),
        };
        match found {
            Some(i) => list.push((name, i)),
            None => {
                return Err(NameError {
                    what: kind.what(),
                    near: nearest(&name, candidates.into_iter()),
                    name,
                })
            }
        }
    }
    Ok(names)
}
