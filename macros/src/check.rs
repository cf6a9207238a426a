//! Compile-time checks of a parsed [`Spec`] against the robot model read from its URDF.
//!
//! Every error is spanned at the user's tokens; all errors found are reported together.

use crate::model::*;
use crate::parse::nearest;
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
struct Errors(Vec<syn::Error>);

impl Errors {
    fn at(&mut self, span: Span, msg: impl std::fmt::Display) {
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

fn unknown(what: &str, name: &Name, names: &[&str]) -> syn::Error {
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

fn positive(e: &mut Errors, n: &Num, what: &str) {
    if let Some(v) = n.value() {
        if v <= 0.0 {
            e.sp(n.span(), format!("{what} must be positive, got {}", fmt(v)));
        }
    }
}

fn non_negative(e: &mut Errors, n: &Num, what: &str) {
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

/// Runs every check.
pub fn check(spec: &Spec, manifest_dir: &Path) -> Result<Checked, syn::Error> {
    let Some(robot) = &spec.robot else {
        return Err(syn::Error::new(
            Span::call_site(),
            "missing the robot: add `robot \"path/to/robot.urdf\" with free_flyer;`",
        ));
    };
    let (urdf, model) = load(robot, manifest_dir)?;
    let mut e = Errors::default();
    let frames: Vec<&str> = model.frames.iter().map(|f| f.name.as_str()).collect();
    let dof_names = model.dof_names();
    let dofs: Vec<&str> = dof_names.iter().map(String::as_str).collect();
    let frame_ok = |e: &mut Errors, n: &Name| {
        if !frames.contains(&n.value.as_str()) {
            e.0.push(unknown("frame", n, &frames));
        }
    };
    let dof_idx = |e: &mut Errors, n: &Name| -> Option<usize> {
        let i = dofs.iter().position(|d| *d == n.value);
        if i.is_none() {
            e.0.push(unknown("dof", n, &dofs));
        }
        i
    };
    let dof_list = |e: &mut Errors, list: &[(Name, Num)], what: &str| -> Vec<usize> {
        unique(
            e,
            |n| format!("dof `{n}` is given twice in {what}"),
            list.iter().map(|(n, _)| n),
        );
        list.iter().filter_map(|(n, _)| dof_idx(e, n)).collect()
    };

    // Surfaces.
    unique(
        &mut e,
        duplicate("surface"),
        spec.surfaces.iter().map(|s| &s.name),
    );
    for s in &spec.surfaces {
        positive(&mut e, &s.friction, "a friction coefficient");
        if let Some(x) = &s.extent {
            for n in &x.items {
                non_negative(&mut e, n, "a surface extent");
            }
        }
    }
    let surfaces: Vec<&str> = spec
        .surfaces
        .iter()
        .map(|s| s.name.value.as_str())
        .collect();

    // Contacts.
    unique(
        &mut e,
        duplicate("contact"),
        spec.contacts.iter().map(|c| &c.name),
    );
    let mut npoints: HashMap<&str, usize> = HashMap::new();
    for c in &spec.contacts {
        if robot.base == Base::Fixed {
            e.at(
                c.name.span,
                "contacts need a free-flyer base: write `with free_flyer` after the robot path",
            );
        }
        frame_ok(&mut e, &c.frame);
        if !surfaces.contains(&c.surface.value.as_str()) {
            e.0.push(unknown("surface", &c.surface, &surfaces));
        }
        let n = match &c.points {
            Points::Rectangle { lx, ly, .. } => {
                positive(&mut e, lx, "a rectangle side");
                positive(&mut e, ly, "a rectangle side");
                4
            }
            Points::List(v, span) => {
                if v.is_empty() {
                    e.at(*span, "a contact needs at least one point");
                }
                v.len()
            }
        };
        npoints.insert(c.name.value.as_str(), n);
        if let Some(f) = &c.friction {
            positive(&mut e, f, "a friction coefficient");
        }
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
                    if set[*k] {
                        e.at(
                            *span,
                            format!(
                                "component `{}` of contact `{}` is given twice",
                                crate::parse::COMPONENTS[*k],
                                c.name.value
                            ),
                        );
                    }
                    set[*k] = true;
                    if let Target::Free(_, _, Some(r)) = t {
                        check_range(
                            &mut e,
                            r,
                            &format!(
                                "`{}` of contact `{}`",
                                crate::parse::COMPONENTS[*k],
                                c.name.value
                            ),
                        );
                    }
                }
            }
        }
    }
    let contacts: Vec<&str> = spec
        .contacts
        .iter()
        .map(|c| c.name.value.as_str())
        .collect();

    // Phases.
    let mut total_intervals = 0usize;
    for p in &spec.phases {
        total_intervals = total_intervals.saturating_add(p.intervals.0);
        if let Err(msg) = caps::intervals(total_intervals) {
            e.at(p.intervals.1, msg);
            break;
        }
    }
    if spec.phases.is_empty() {
        e.at(
            Span::call_site(),
            "the motion has no phase: add `phase NAME: 1.0 s, 8 intervals, contacts [..];`",
        );
    }
    unique(
        &mut e,
        duplicate("phase"),
        spec.phases.iter().map(|p| &p.name),
    );
    let mut phase_contacts: Vec<Vec<String>> = Vec::new();
    for (j, p) in spec.phases.iter().enumerate() {
        let pname = &p.name.value;
        match &p.duration {
            Duration::Fixed(t) => positive(&mut e, t, "a phase duration"),
            Duration::Free(r) => {
                if r.lo.is_none() || r.hi.is_none() {
                    e.sp(r.span, "a free duration needs both bounds: `lo..hi s`");
                }
                if let Some(lo) = &r.lo {
                    positive(&mut e, lo, "the lower bound of a phase duration");
                }
                check_range(&mut e, r, &format!("the duration of phase `{pname}`"));
            }
        }
        if p.intervals.0 == 0 {
            e.at(p.intervals.1, "a phase needs at least one interval");
        }
        let list: Vec<String> = match &p.contacts {
            PhaseContacts::Unchanged(span) => match phase_contacts.last() {
                Some(prev) => prev.clone(),
                None => {
                    e.at(*span, "the first phase has no previous phase to keep the contacts of: list them, `contacts [a, b]`");
                    vec![]
                }
            },
            PhaseContacts::List(names, span) => {
                unique(
                    &mut e,
                    |n| format!("contact `{n}` is listed twice in phase `{pname}`"),
                    names.iter(),
                );
                for n in names {
                    if !contacts.contains(&n.value.as_str()) {
                        e.0.push(unknown("contact", n, &contacts));
                    }
                }
                let v: Vec<String> = names.iter().map(|n| n.value.clone()).collect();
                if let (Some(prev), Some(prev_phase)) = (
                    phase_contacts.last(),
                    j.checked_sub(1).map(|i| &spec.phases[i]),
                ) {
                    let mut a = prev.clone();
                    let mut b = v.clone();
                    a.sort();
                    b.sort();
                    a.dedup();
                    b.dedup();
                    if a == b {
                        e.at(*span, format!(
                            "phase `{pname}` has the same contacts as phase `{}` before it: a new phase adds or breaks a contact; write `contacts unchanged` to keep the stance on purpose",
                            prev_phase.name.value
                        ));
                    }
                }
                if robot.base == Base::FreeFlyer {
                    if names.is_empty() {
                        e.at(
                            *span,
                            format!(
                                "phase `{pname}` has no contact: flight phases are not supported"
                            ),
                        );
                    } else {
                        let total: usize = names
                            .iter()
                            .filter_map(|n| npoints.get(n.value.as_str()))
                            .sum();
                        let all_known =
                            names.iter().all(|n| npoints.contains_key(n.value.as_str()));
                        if all_known && total < 3 {
                            e.at(*span, format!(
                                "phase `{pname}` has {total} contact point(s): the contacts of a phase need at least 3 non-collinear points together"
                            ));
                        }
                    }
                }
                v
            }
        };
        phase_contacts.push(list);
    }
    let phases: Vec<&str> = spec.phases.iter().map(|p| p.name.value.as_str()).collect();
    let phase_ok = |e: &mut Errors, n: &Name| {
        if !phases.contains(&n.value.as_str()) {
            e.0.push(unknown("phase", n, &phases));
        }
    };

    // Constraints.
    let bound_range = |e: &mut Errors, range: &Range, during: &Option<Vec<Name>>| {
        if range.lo.is_none() && range.hi.is_none() {
            e.sp(range.span, "the range `..` bounds nothing");
        }
        check_range(e, range, "a bound");
        if let Some(list) = during {
            if list.is_empty() {
                e.at(Span::call_site(), "`during []` names no phase");
            }
            for n in list {
                phase_ok(e, n);
            }
        }
    };
    for c in &spec.constraints {
        match c {
            Constraint::Bound {
                quantity,
                quantity_span,
                range,
                during,
            } => {
                match quantity {
                    Quantity::BaseWrench(_) if robot.base == Base::Fixed => {
                        e.sp(
                            *quantity_span,
                            "a base-wrench bound needs a free-flyer base",
                        );
                    }
                    Quantity::FramePosition(f, _) | Quantity::FrameOrientation(f, _) => {
                        frame_ok(&mut e, f)
                    }
                    Quantity::Dof(d) => {
                        dof_idx(&mut e, d);
                    }
                    _ => {}
                }
                bound_range(&mut e, range, during);
            }
            Constraint::Custom { range, during, .. } => bound_range(&mut e, range, during),
            Constraint::Rest(at) => phase_ok(&mut e, &at.phase),
            Constraint::Posture(at, list) => {
                phase_ok(&mut e, &at.phase);
                dof_list(&mut e, list, "a posture");
            }
            Constraint::FrameAt(at, f, _) => {
                phase_ok(&mut e, &at.phase);
                frame_ok(&mut e, f);
            }
            Constraint::DofAt(at, d, _) => {
                phase_ok(&mut e, &at.phase);
                dof_idx(&mut e, d);
            }
        }
    }

    // Cost and options.
    if let Some(c) = &spec.cost {
        for n in [&c.time, &c.torque, &c.jerk].into_iter().flatten() {
            non_negative(&mut e, n, "a cost weight");
        }
    }
    if let Some(o) = &spec.options {
        if let Some((k, s)) = o.order {
            if !(3..=8).contains(&k) {
                e.at(s, format!("the Taylor order must be in 3..=8, got {k}"));
            }
        }
        if let Some((ne, s)) = o.ne {
            let order = o.order.map_or(4, |o| o.0);
            if ne > order {
                e.at(s, format!("`ne` = {ne} exceeds the Taylor order {order}"));
            }
        }
        if let Some(t) = &o.contact_tolerance {
            non_negative(&mut e, t, "the contact tolerance");
        }
        if let Some(Enclosure::Grid(0, s)) = o.enclosure {
            e.at(s, "`grid(k)` needs at least one sample");
        }
        if let Some(Enclosure::Grid(k, s)) = o.enclosure {
            if let Err(msg) = caps::grid(k, total_intervals) {
                e.at(s, msg);
            }
        }
        if let Some((n, s)) = o.verifier_samples {
            if n < 2 {
                e.at(s, "the verifier needs at least 2 samples per interval");
            }
            if let Err(msg) = caps::verifier(n, total_intervals) {
                e.at(s, msg);
            }
        }
        if let Some(Beta::Free(r)) = &o.beta {
            if r.lo.is_none() || r.hi.is_none() {
                e.sp(r.span, "`beta: free(lo..hi)` needs both bounds");
            }
            if let Some(lo) = &r.lo {
                positive(&mut e, lo, "the lower bound of beta");
            }
            check_range(&mut e, r, "beta");
        }
    }
    if let Some(s) = &spec.solver {
        e.at(s.span, "solver options are not supported yet: `motion!` builds a `Problem`, which holds no solver settings; set them on `mcmotion::solver::IpoptSolver` (`.max_iter(..)`, `.tol(..)`, `.print_level(..)`)");
    }
    let initial = match &spec.initial {
        Some(list) => dof_list(&mut e, list, "the initial posture"),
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
