//! Compile-time checks of a parsed [`Spec`] against the robot model read from its URDF.
//!
//! Every error is spanned at the user's tokens; all errors found are reported together.

mod clearance;

use crate::model::*;
use crate::parse::nearest;
use mcmotion_core::vocabulary::{rules, PoseComponent};
use mcmotion_core::{caps, BaseKind, Model, ModelError};
use proc_macro2::Span;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// What expansion needs from the checks.
pub struct Checked {
    /// Absolute path of the URDF.
    pub urdf: PathBuf,
    /// Number of dofs of the model.
    pub nv: usize,
    /// Dof index of each `initial posture` entry, in order.
    pub initial: Vec<usize>,
    /// The contacts of each phase, with `unchanged` resolved.
    pub phase_contacts: Vec<Vec<String>>,
}

/// Collects errors.
#[derive(Default)]
pub(crate) struct Errors(pub(crate) Vec<syn::Error>);

impl Errors {
    pub(crate) fn at(&mut self, span: Span, msg: impl std::fmt::Display) {
        self.0.push(syn::Error::new(span, msg));
    }
    fn sp(&mut self, sp: Sp, msg: impl std::fmt::Display) {
        self.0.push(sp.error(msg));
    }
    fn finish(self) -> Result<(), syn::Error> {
        let mut it = self.0.into_iter();
        match it.next() {
            None => Ok(()),
            Some(mut first) => {
                for e in it {
                    first.combine(e);
                }
                Err(first)
            }
        }
    }
}

pub(crate) fn unknown(what: &str, name: &Name, names: &[&str]) -> syn::Error {
    let (what, note) = match what {
        "frame" => ("robot frame", " (frames are the URDF's links and joints)"),
        w => (w, ""),
    };
    let near = if names.is_empty() {
        format!("no {what} is defined")
    } else {
        format!("nearest: {}", nearest(&name.value, names))
    };
    syn::Error::new(
        name.span,
        format!("unknown {what} `{}`{note}; {near}", name.value),
    )
}

fn fmt(v: f64) -> String {
    format!("{v:?}")
}

/// `lo <= hi` when both are literals, and literals finite; `what` names the range.
fn check_range(e: &mut Errors, r: &Range, what: &str) {
    for n in [&r.lo, &r.hi].into_iter().flatten() {
        if let Some(v) = n.value().filter(|v| !v.is_finite()) {
            e.sp(
                n.span(),
                format!(
                    "{what}: this number reads as {} (beyond f64's range); leave the side \
                     open instead",
                    fmt(v)
                ),
            );
        }
    }
    if let (Some(lo), Some(hi)) = (
        r.lo.as_ref().and_then(Num::value),
        r.hi.as_ref().and_then(Num::value),
    ) {
        if lo > hi {
            e.sp(
                r.span,
                format!(
                    "empty range for {what}: the lower bound {} is greater than the upper bound {}",
                    fmt(lo),
                    fmt(hi)
                ),
            );
        }
    }
}

pub(crate) fn positive(e: &mut Errors, n: &Num, what: &str) {
    if let Some(v) = n.value() {
        if v <= 0.0 {
            e.sp(n.span(), format!("{what} must be positive, got {}", fmt(v)));
        }
    }
}

pub(crate) fn non_negative(e: &mut Errors, n: &Num, what: &str) {
    if let Some(v) = n.value() {
        if v < 0.0 {
            e.sp(
                n.span(),
                format!("{what} must not be negative, got {}", fmt(v)),
            );
        }
    }
}

/// Names must be unique within a kind.
fn unique<'a>(e: &mut Errors, msg: impl Fn(&str) -> String, names: impl Iterator<Item = &'a Name>) {
    let mut seen = std::collections::HashSet::new();
    for n in names {
        if !seen.insert(n.value.as_str()) {
            e.at(n.span, msg(&n.value));
        }
    }
}

fn duplicate(what: &'static str) -> impl Fn(&str) -> String {
    move |n| format!("duplicate {what} `{n}`")
}

/// Resolves the URDF path against the calling crate's directory.
pub fn urdf_path(robot: &Robot, manifest_dir: &Path) -> PathBuf {
    let p = PathBuf::from(robot.path.value());
    if p.is_absolute() {
        p
    } else {
        manifest_dir.join(p)
    }
}

/// Reads the robot model.
pub fn load(robot: &Robot, manifest_dir: &Path) -> Result<(PathBuf, Model), syn::Error> {
    let path = urdf_path(robot, manifest_dir);
    let shown = robot.path.value();
    let base = match robot.base {
        Base::FreeFlyer => BaseKind::FreeFlyer,
        Base::Fixed => BaseKind::Fixed,
    };
    // From the file rather than its text, so that errors give `path:line:column`.
    let model = Model::from_urdf_file(&path, base).map_err(|err| {
        let msg = match err {
            ModelError::Io { reason, .. } => format!(
                "cannot read the URDF `{shown}` (paths are relative to the directory of the crate's Cargo.toml): {reason}"
            ),
            err => format!("cannot load the URDF `{shown}`: {err}"),
        };
        syn::Error::new(robot.path.span(), msg)
    })?;
    Ok((path, model))
}

/// The model with the spec's `without` subtrees left out, then its `lock` joints welded (at
/// zero here: the names are what is checked; the values apply at run time).
fn reduced(e: &mut Errors, spec: &Spec, mut model: Model) -> Model {
    for n in &spec.without {
        match model.without_subtree(&n.value) {
            Ok(m) => model = m,
            Err(_) => e.0.push(unknown_joint(&model, n)),
        }
    }
    let Some(list) = &spec.lock else {
        return model;
    };
    unique(
        e,
        |n| format!("joint `{n}` is locked twice"),
        list.iter().map(|(n, _)| n),
    );
    let mut known = Vec::new();
    for (n, v) in list {
        // A lock shapes the model the names are checked against: its value must be known
        // here, and a literal cannot be NaN at run time either.
        if let Num::Expr(x) = v {
            e.at(
                syn::spanned::Spanned::span(&**x),
                "a locked joint's value must be a number literal (the model is reduced at compile time)",
            );
        }
        if model.joint_id(&n.value).is_ok() {
            known.push((n.value.as_str(), 0.0));
        } else {
            e.0.push(unknown_joint(&model, n));
        }
    }
    known.sort_by(|a, b| a.0.cmp(b.0));
    known.dedup_by(|a, b| a.0 == b.0);
    model.locked(&known).unwrap_or(model)
}

fn unknown_joint(model: &Model, n: &Name) -> syn::Error {
    let joints: Vec<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
    unknown("moving joint", n, &joints)
}

/// Runs every check, one rule group per function, in the order of the spec's items.
pub fn check(spec: &Spec, manifest_dir: &Path) -> Result<Checked, syn::Error> {
    let Some(robot) = &spec.robot else {
        return Err(syn::Error::new(
            Span::call_site(),
            "missing the robot: add `robot \"path/to/robot.urdf\" with free_flyer;`",
        ));
    };
    let (urdf, model) = load(robot, manifest_dir)?;
    let mut e = Errors::default();
    let model = reduced(&mut e, spec, model);
    let names = Names::new(&model, spec, robot.base);
    surfaces(&mut e, spec);
    let npoints = contacts(&mut e, spec, &names);
    let total_intervals = intervals(&mut e, spec);
    let phase_contacts = phases(&mut e, spec, &names, &npoints);
    for c in &spec.constraints {
        constraint(&mut e, c, &names);
    }
    clearance::check(&mut e, spec, &model, &names);
    cost(&mut e, spec.cost.as_ref());
    if let Some(o) = &spec.options {
        options(&mut e, o, total_intervals);
    }
    if let Some(s) = &spec.solver {
        solver(&mut e, s);
    }
    let initial = match &spec.initial {
        Some(list) => names.dof_list(&mut e, list, "the initial posture"),
        None => vec![],
    };
    e.finish()?;
    Ok(Checked {
        urdf,
        nv: model.nv(),
        initial,
        phase_contacts,
    })
}

/// The names a spec may refer to: the model's frames and dofs, the spec's own items.
pub(crate) struct Names<'a> {
    base: Base,
    frames: Vec<&'a str>,
    dofs: Vec<String>,
    surfaces: Vec<&'a str>,
    contacts: Vec<&'a str>,
    phases: Vec<&'a str>,
}

impl<'a> Names<'a> {
    fn new(model: &'a Model, spec: &'a Spec, base: Base) -> Self {
        let names = |v: Vec<&'a Name>| v.into_iter().map(|n| n.value.as_str()).collect();
        Names {
            base,
            frames: model.frames.iter().map(|f| f.name.as_str()).collect(),
            dofs: model.dof_names(),
            surfaces: names(spec.surfaces.iter().map(|s| &s.name).collect()),
            contacts: names(spec.contacts.iter().map(|c| &c.name).collect()),
            phases: names(spec.phases.iter().map(|p| &p.name).collect()),
        }
    }
    fn frame_ok(&self, e: &mut Errors, n: &Name) {
        if !self.frames.contains(&n.value.as_str()) {
            e.0.push(unknown("frame", n, &self.frames));
        }
    }
    fn dof_idx(&self, e: &mut Errors, n: &Name) -> Option<usize> {
        let i = self.dofs.iter().position(|d| *d == n.value);
        if i.is_none() {
            let dofs: Vec<&str> = self.dofs.iter().map(String::as_str).collect();
            e.0.push(unknown("dof", n, &dofs));
        }
        i
    }
    fn dof_list(&self, e: &mut Errors, list: &[(Name, Num)], what: &str) -> Vec<usize> {
        unique(
            e,
            |n| format!("dof `{n}` is given twice in {what}"),
            list.iter().map(|(n, _)| n),
        );
        list.iter()
            .filter_map(|(n, _)| self.dof_idx(e, n))
            .collect()
    }
    pub(crate) fn phase_ok(&self, e: &mut Errors, n: &Name) {
        if !self.phases.contains(&n.value.as_str()) {
            e.0.push(unknown("phase", n, &self.phases));
        }
    }
    fn contact_ok(&self, e: &mut Errors, n: &Name) {
        if !self.contacts.contains(&n.value.as_str()) {
            e.0.push(unknown("contact", n, &self.contacts));
        }
    }
}

/// Distinct names, positive frictions, non-negative extents.
fn surfaces(e: &mut Errors, spec: &Spec) {
    unique(
        e,
        duplicate("surface"),
        spec.surfaces.iter().map(|s| &s.name),
    );
    for s in &spec.surfaces {
        positive(e, &s.friction, "a friction coefficient");
        if let Some(x) = &s.extent {
            for n in &x.items {
                non_negative(e, n, "a surface extent");
            }
        }
    }
}

/// Distinct names, then each contact; returns each contact's number of points.
fn contacts<'a>(e: &mut Errors, spec: &'a Spec, names: &Names) -> HashMap<&'a str, usize> {
    unique(
        e,
        duplicate("contact"),
        spec.contacts.iter().map(|c| &c.name),
    );
    spec.contacts
        .iter()
        .map(|c| (c.name.value.as_str(), contact(e, c, names)))
        .collect()
}

/// A free-flyer base, known frame and surface, valid points and friction, targets given
/// once; returns the number of points.
fn contact(e: &mut Errors, c: &Contact, names: &Names) -> usize {
    if names.base == Base::Fixed {
        e.at(
            c.name.span,
            "contacts need a free-flyer base: write `with free_flyer` after the robot path",
        );
    }
    names.frame_ok(e, &c.frame);
    if !names.surfaces.contains(&c.surface.value.as_str()) {
        e.0.push(unknown("surface", &c.surface, &names.surfaces));
    }
    let n = match &c.points {
        Points::Rectangle { lx, ly, .. } => {
            positive(e, lx, "a rectangle side");
            positive(e, ly, "a rectangle side");
            4
        }
        Points::List(v, span) => {
            if v.is_empty() {
                e.at(*span, "a contact needs at least one point");
            }
            v.len()
        }
    };
    if let Some(f) = &c.friction {
        positive(e, f, "a friction coefficient");
    }
    targets(e, c);
    n
}

/// `at`, `rpy` and each pose component given at most once; ordered free ranges.
fn targets(e: &mut Errors, c: &Contact) {
    let (mut at, mut rpy) = (false, false);
    let mut set = [false; 6];
    for t in &c.targets {
        match t {
            Target::At(v) | Target::Rpy(v) => {
                let (flag, word) = match t {
                    Target::At(_) => (&mut at, "at"),
                    _ => (&mut rpy, "rpy"),
                };
                if *flag {
                    e.at(
                        v.span,
                        format!("`{word}` is given twice for contact `{}`", c.name.value),
                    );
                }
                *flag = true;
            }
            Target::Fixed(k, span, _) | Target::Free(k, span, _) => {
                let comp = PoseComponent::NAMES[*k];
                if set[*k] {
                    e.at(
                        *span,
                        format!(
                            "component `{comp}` of contact `{}` is given twice",
                            c.name.value
                        ),
                    );
                }
                set[*k] = true;
                if let Target::Free(_, _, Some(r)) = t {
                    check_range(e, r, &format!("`{comp}` of contact `{}`", c.name.value));
                }
            }
        }
    }
}

/// The interval cap over the given counts, at the phase that crosses it; returns their
/// total (saturated). Counts left to mcmotion are checked when it chooses them.
fn intervals(e: &mut Errors, spec: &Spec) -> usize {
    let mut total = 0usize;
    for (n, span) in spec.phases.iter().filter_map(|p| p.intervals) {
        total = total.saturating_add(n);
        if let Err(msg) = caps::intervals(total) {
            e.at(span, msg);
            break;
        }
    }
    total
}

/// At least one phase, distinct names, then each phase; returns each phase's contacts with
/// `unchanged` resolved.
fn phases(
    e: &mut Errors,
    spec: &Spec,
    names: &Names,
    npoints: &HashMap<&str, usize>,
) -> Vec<Vec<String>> {
    if spec.phases.is_empty() {
        e.at(
            Span::call_site(),
            "the motion has no phase: add `phase NAME: 1.0 s, contacts [..];`",
        );
    }
    unique(e, duplicate("phase"), spec.phases.iter().map(|p| &p.name));
    let mut phase_contacts: Vec<Vec<String>> = Vec::new();
    for (j, p) in spec.phases.iter().enumerate() {
        duration(e, p);
        if let Some((0, span)) = p.intervals {
            e.at(span, "a phase needs at least one interval");
        }
        let prev = j
            .checked_sub(1)
            .map(|i| (&spec.phases[i], &phase_contacts[i]));
        let list = match &p.contacts {
            PhaseContacts::Unchanged(span) => match prev {
                Some((_, c)) => c.clone(),
                None => {
                    e.at(*span, "the first phase has no previous phase to keep the contacts of: list them, `contacts [a, b]`");
                    vec![]
                }
            },
            PhaseContacts::List(list, span) => {
                let end = if j == 0 {
                    Some("starts")
                } else if j + 1 == spec.phases.len() {
                    Some("ends")
                } else {
                    None
                };
                phase_contact_list(e, p, list, (*span, end), prev, names, npoints)
            }
        };
        phase_contacts.push(list);
    }
    phase_contacts
}

/// A positive fixed duration, or a free one with both bounds, a positive lower one, ordered.
fn duration(e: &mut Errors, p: &Phase) {
    match &p.duration {
        Duration::Fixed(t) => positive(e, t, "a phase duration"),
        Duration::Free(r) => {
            if r.lo.is_none() || r.hi.is_none() {
                e.sp(r.span, "a free duration needs both bounds: `lo..hi s`");
            }
            if let Some(lo) = &r.lo {
                positive(e, lo, "the lower bound of a phase duration");
            }
            check_range(e, r, &format!("the duration of phase `{}`", p.name.value));
        }
    }
}

/// `contacts [..]`: distinct known contacts, a change from the previous phase, and (on a
/// free-flyer) a stance of at least three points or, between two phases, none (a flight
/// phase). `end` says whether the phase starts or ends the motion.
fn phase_contact_list(
    e: &mut Errors,
    p: &Phase,
    list: &[Name],
    (span, end): (Span, Option<&str>),
    prev: Option<(&Phase, &Vec<String>)>,
    names: &Names,
    npoints: &HashMap<&str, usize>,
) -> Vec<String> {
    let pname = &p.name.value;
    unique(
        e,
        |n| format!("contact `{n}` is listed twice in phase `{pname}`"),
        list.iter(),
    );
    for n in list {
        names.contact_ok(e, n);
    }
    let v: Vec<String> = list.iter().map(|n| n.value.clone()).collect();
    if let Some((prev_phase, prev)) = prev {
        let sorted = |l: &[String]| {
            let mut l = l.to_vec();
            l.sort();
            l.dedup();
            l
        };
        if sorted(prev) == sorted(&v) {
            e.at(span, format!(
                "phase `{pname}` has the same contacts as phase `{}` before it: a new phase adds or breaks a contact; write `contacts unchanged` to keep the stance on purpose",
                prev_phase.name.value
            ));
        }
    }
    if names.base == Base::FreeFlyer {
        stance(e, pname, list, (span, end), npoints);
    }
    v
}

/// A free-flyer phase has contacts, with at least three points together, or none between
/// two phases (a flight phase: a rest in the air at the motion's start or end could not
/// last).
fn stance(
    e: &mut Errors,
    pname: &str,
    list: &[Name],
    (span, end): (Span, Option<&str>),
    npoints: &HashMap<&str, usize>,
) {
    if list.is_empty() {
        if let Some(end) = end {
            e.at(
                span,
                format!("phase `{pname}` has no contact and {end} the motion: a motion starts and ends in contact (a flight phase goes between two phases with contacts); a robot whose base is fixed to the world is `robot \"...\" with fixed_base`"),
            );
        }
        return;
    }
    let total: usize = list
        .iter()
        .filter_map(|n| npoints.get(n.value.as_str()))
        .sum();
    let all_known = list.iter().all(|n| npoints.contains_key(n.value.as_str()));
    if all_known && total < 3 {
        e.at(span, format!(
            "phase `{pname}` has {total} contact point(s): the contacts of a phase need at least 3 non-collinear points together"
        ));
    }
}

/// The range of a bound or custom constraint bounds something, is ordered, and its
/// `during` list names known phases.
fn bound_range(e: &mut Errors, range: &Range, during: &Option<Vec<Name>>, names: &Names) {
    if range.lo.is_none() && range.hi.is_none() {
        e.sp(range.span, "the range `..` bounds nothing");
    }
    check_range(e, range, "a bound");
    if let Some(list) = during {
        if list.is_empty() {
            e.at(Span::call_site(), "`during []` names no phase");
        }
        for n in list {
            names.phase_ok(e, n);
        }
    }
}

/// One constraint: its names known, its range valid.
fn constraint(e: &mut Errors, c: &Constraint, names: &Names) {
    match c {
        Constraint::Bound {
            quantity,
            quantity_span,
            range,
            during,
        } => {
            match quantity {
                Quantity::BaseWrench(_) if names.base == Base::Fixed => {
                    e.sp(
                        *quantity_span,
                        "a base-wrench bound needs a free-flyer base",
                    );
                }
                Quantity::FramePosition(f, _) | Quantity::FrameOrientation(f, _) => {
                    names.frame_ok(e, f)
                }
                Quantity::Dof(d) => {
                    names.dof_idx(e, d);
                }
                _ => {}
            }
            bound_range(e, range, during, names);
        }
        Constraint::Custom { range, during, .. } => bound_range(e, range, during, names),
        Constraint::Rest(at) => names.phase_ok(e, &at.phase),
        Constraint::Posture(at, list) => {
            names.phase_ok(e, &at.phase);
            names.dof_list(e, list, "a posture");
        }
        Constraint::FrameAt(at, f, _) => {
            names.phase_ok(e, &at.phase);
            names.frame_ok(e, f);
        }
        Constraint::DofAt(at, d, _) => {
            names.phase_ok(e, &at.phase);
            names.dof_idx(e, d);
        }
    }
}

/// Non-negative weights.
fn cost(e: &mut Errors, cost: Option<&Cost>) {
    if let Some(c) = cost {
        for n in [&c.time, &c.torque, &c.jerk].into_iter().flatten() {
            non_negative(e, n, "a cost weight");
        }
    }
}

/// Reports a rule's `Err` at `span`.
fn rule(e: &mut Errors, span: Span, r: Result<(), String>) {
    if let Err(msg) = r {
        e.at(span, msg);
    }
}

/// `solver { .. }`: each Ipopt option once, integers in Ipopt's range. Names and values
/// are Ipopt's to check, when the solve sets them (an unknown one ends it with an error).
fn solver(e: &mut Errors, s: &Solver) {
    unique(
        e,
        |n| format!("solver option `{n}` is given twice"),
        s.entries.iter().map(|(n, _)| n),
    );
    for (n, v) in &s.entries {
        if let SolverValue::Int(i) = v {
            if i32::try_from(*i).is_err() {
                e.at(
                    n.span,
                    format!(
                        "solver option `{}` = {i} is out of Ipopt's integer range",
                        n.value
                    ),
                );
            }
        }
    }
}

/// The shared option rules ([`rules`]) and caps, each at the option's tokens.
fn options(e: &mut Errors, o: &Options, total_intervals: usize) {
    if let Some((k, s)) = o.order {
        rule(e, s, rules::taylor_order(k));
    }
    if let Some((ne, s)) = o.ne {
        rule(e, s, rules::ne(ne, o.order.map_or(4, |o| o.0)));
    }
    if let Some(d) = &o.drift {
        if let Err(msg) = d.value().map_or(Ok(()), rules::contact_drift) {
            e.sp(d.span(), msg);
        }
    }
    if let Some(t) = &o.contact_tolerance {
        if let Err(msg) = t.value().map_or(Ok(()), rules::contact_tolerance) {
            e.sp(t.span(), msg);
        }
    }
    if let Some(t) = &o.flight_tolerance {
        if let Err(msg) = t.value().map_or(Ok(()), rules::flight_tolerance) {
            e.sp(t.span(), msg);
        }
    }
    if let Some(Enclosure::Grid(k, s)) = o.enclosure {
        rule(e, s, rules::grid_samples(k));
        rule(e, s, caps::grid(k, total_intervals));
    }
    if let Some((n, s)) = o.verifier_samples {
        rule(e, s, rules::verifier_samples(n));
        rule(e, s, caps::verifier(n, total_intervals));
    }
    if let Some(Beta::Free(r)) = &o.beta {
        beta(e, r);
    }
}

/// `beta: free(lo..hi)`: both bounds, a positive lower one, ordered.
fn beta(e: &mut Errors, r: &Range) {
    if r.lo.is_none() || r.hi.is_none() {
        e.sp(r.span, "`beta: free(lo..hi)` needs both bounds");
    }
    if let Some(lo) = &r.lo {
        if let Err(msg) = lo.value().map_or(Ok(()), rules::beta_lower) {
            e.sp(lo.span(), msg);
        }
    }
    check_range(e, r, "beta");
}
