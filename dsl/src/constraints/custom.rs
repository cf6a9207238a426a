//! User-defined constraint types: one generic function over the scalar, registered with the
//! [`#[mcmotion::constraint]`](crate::constraint) attribute, bounded over phases like the
//! built-in quantities.
//!
//! The function receives a [`Context`] (the interval's Taylor series of `q`, `q'`, `q''`,
//! joint torques, frame poses, the base wrench D2 and the contact forces) and returns the
//! quantity to bound:
//!
//! ```
//! use mcmotion::constraints::Context;
//! use mcmotion::core::Scalar;
//!
//! /// Height of the torso above the mean height of the two soles.
//! #[mcmotion::constraint]
//! fn torso_height<S: Scalar>(ctx: &Context<S>) -> S {
//!     let [l, r] = [ctx.frame_position("l_sole")[2].clone(), ctx.frame_position("r_sole")[2].clone()];
//!     ctx.frame_position("torso")[2].clone() - (l + r) * 0.5
//! }
//!
//! // The attribute keeps the function and adds a registration type of the same name
//! // (`torso_height {}`), which the problem uses with bounds and a scope:
//! use mcmotion::problem::{ConstraintSpec, Scope};
//! let spec = ConstraintSpec::custom(torso_height {}, 0.5, f64::INFINITY, Scope::All);
//! # let _ = spec;
//! ```
//!
//! The optimiser evaluates the function on `Jet<Dual, K>` (Taylor series in the interval's
//! time with exact gradients), so the bound holds over whole intervals through the problem's
//! enclosure, exactly as for the built-in families; the dense verifier evaluates it on `f64`
//! and reports it as [`Family::Custom`], labelled with its name.
//!
//! Names (`ctx.q("l_knee")`, `ctx.frame_position("torso")`, `ctx.force("left")`) are resolved
//! once, when the problem is resolved: the function is called with a probing context whose
//! values are all zero, every name it asks for is looked up, and an unknown one is a
//! [`ProblemError`] listing the nearest valid names. Evaluation then uses the resolved indices.
//! A name asked for only on some values (inside a branch the probe did not take) is looked up
//! when it is first reached; if it is unknown there, the value is NaN and the evaluation fails
//! with a non-finite row instead of panicking.
//!
//! # Scalars
//!
//! Generic methods are not object-safe, so a registered constraint is a
//! [`CustomConstraint`] trait object whose [`evaluate`](CustomConstraint::evaluate) takes an
//! [`AnyContext`], an enum with one variant per scalar the library evaluates on, and returns
//! the matching [`AnyValue`]. Both enums, and the monomorphised calls of every registered
//! function, come from the `scalar_kinds!` list at the bottom of this file: a new scalar is one
//! line there (a plain scalar, or a jet base scalar for every Taylor order 3..=8).

use super::{Continuous, Family};
use crate::interval::quantities::{contact_pose_of, rpy_of, Quantities};
use crate::problem::{ProblemError, Resolved};
use mcmotion_core::dynamics::center_of_mass;
use mcmotion_core::model::nearest;
use mcmotion_core::spatial::Vec3;
use mcmotion_core::{Jet, Model, Scalar};
use num_dual::DualDVec64;
use std::any::{Any, TypeId};
use std::cell::RefCell;
use std::fmt;
use std::marker::PhantomData;

/// A user-defined constraint type: the quantity it computes, on every scalar the library
/// evaluates on. Implemented for every [`ConstraintFn`] (what `#[mcmotion::constraint]`
/// generates); implement it by hand only for a constraint that is not one function.
pub trait CustomConstraint: Send + Sync + 'static {
    /// Name used in reports (the function's name).
    fn name(&self) -> &str;
    /// The quantity at `ctx`, on the scalar of `ctx` (the returned variant must match).
    fn evaluate(&self, ctx: AnyContext<'_, '_>) -> AnyValue;
}

/// A constraint written as one generic function (see the module documentation);
/// `#[mcmotion::constraint]` implements it for the registration type it generates.
pub trait ConstraintFn: Send + Sync + 'static {
    /// Name used in reports.
    const NAME: &'static str;
    /// The quantity at `ctx`.
    fn call<S: Scalar>(ctx: &Context<'_, S>) -> S;
}

impl fmt::Debug for dyn CustomConstraint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "custom constraint `{}`", self.name())
    }
}

/// Two custom constraints are equal when they have the same name.
impl PartialEq for dyn CustomConstraint {
    fn eq(&self, other: &Self) -> bool {
        self.name() == other.name()
    }
}

/// What kind of name a constraint asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum NameKind {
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
    /// `(contact name, index in Resolved::contacts)`.
    pub contacts: Vec<(String, usize)>,
}

fn find(list: &[(String, usize)], name: &str) -> Option<usize> {
    list.iter().find(|(n, _)| n == name).map(|(_, i)| *i)
}

enum Source<'a, S> {
    Live {
        r: &'a Resolved,
        phase: usize,
        qty: &'a Quantities<S>,
        names: &'a Names,
    },
    Probe {
        model: &'a Model,
        phase: &'a str,
        requests: &'a RefCell<Vec<(NameKind, String)>>,
        _s: PhantomData<S>,
    },
}

/// Everything a custom constraint can read at one instant of one phase, on the scalar `S`:
/// on `Jet<Dual, K>` every value is the Taylor series over the interval with exact gradients,
/// on `f64` the value at one instant (the verifier).
///
/// Positions are in the world frame (m), angles in rad, forces in N, moments in N m. Unknown
/// names do not panic (see the [module documentation](self)).
pub struct Context<'a, S> {
    src: Source<'a, S>,
}

fn zeros<S: Scalar, const N: usize>() -> [S; N] {
    std::array::from_fn(|_| S::zero())
}

fn nans<S: Scalar, const N: usize>() -> [S; N] {
    std::array::from_fn(|_| S::from_f64(f64::NAN))
}

impl<'a, S: Scalar> Context<'a, S> {
    /// The context of phase `phase` at the quantities `qty` (which must carry `q`, `qd` and
    /// `qdd`), with the names of one custom constraint.
    pub(crate) fn new(
        r: &'a Resolved,
        phase: usize,
        qty: &'a Quantities<S>,
        names: &'a Names,
    ) -> Self {
        Context {
            src: Source::Live {
                r,
                phase,
                qty,
                names,
            },
        }
    }

    /// The same context on scalar `U`, if `U` is `S`.
    fn cast<U: Scalar>(&self) -> Option<Context<'a, U>> {
        let src = match &self.src {
            Source::Live {
                r,
                phase,
                qty,
                names,
            } => Source::Live {
                r,
                phase: *phase,
                qty: (*qty as &dyn Any).downcast_ref::<Quantities<U>>()?,
                names,
            },
            Source::Probe {
                model,
                phase,
                requests,
                ..
            } => {
                if TypeId::of::<S>() != TypeId::of::<U>() {
                    return None;
                }
                Source::Probe {
                    model,
                    phase,
                    requests,
                    _s: PhantomData,
                }
            }
        };
        Some(Context { src })
    }

    fn lookup(&self, kind: NameKind, name: &str) -> Option<usize> {
        match &self.src {
            Source::Live { r, names, .. } => match kind {
                NameKind::Dof => find(&names.dofs, name).or_else(|| r.model.dof_id(name).ok()),
                NameKind::Frame => {
                    find(&names.frames, name).or_else(|| r.model.frame_id(name).ok())
                }
                NameKind::Contact => find(&names.contacts, name)
                    .or_else(|| r.contacts.iter().position(|c| c.name == name)),
            },
            Source::Probe { requests, .. } => {
                requests.borrow_mut().push((kind, name.to_string()));
                None
            }
        }
    }

    fn probing(&self) -> bool {
        matches!(self.src, Source::Probe { .. })
    }

    /// A constant on this scalar (no derivative part).
    pub fn constant(&self, v: f64) -> S {
        S::from_f64(v)
    }

    /// The robot model.
    pub fn model(&self) -> &Model {
        match &self.src {
            Source::Live { r, .. } => &r.model,
            Source::Probe { model, .. } => model,
        }
    }

    /// Name of the phase being evaluated.
    pub fn phase(&self) -> &str {
        match &self.src {
            Source::Live { r, phase, .. } => &r.phases[*phase].name,
            Source::Probe { phase, .. } => phase,
        }
    }

    fn dof_value(&self, dof: &str, pick: impl FnOnce(&Quantities<S>) -> &Vec<S>) -> S {
        let d = self.lookup(NameKind::Dof, dof);
        match (&self.src, d) {
            (Source::Live { qty, .. }, Some(d)) => pick(qty)
                .get(d)
                .cloned()
                .unwrap_or_else(|| S::from_f64(f64::NAN)),
            (Source::Live { .. }, None) => S::from_f64(f64::NAN),
            (Source::Probe { .. }, _) => S::zero(),
        }
    }

    /// Coordinate `dof` (a joint name, or `base_x` .. `base_yaw` for a free-flyer).
    pub fn q(&self, dof: &str) -> S {
        self.dof_value(dof, |q| &q.q)
    }
    /// Velocity of coordinate `dof`.
    pub fn qd(&self, dof: &str) -> S {
        self.dof_value(dof, |q| &q.qd)
    }
    /// Acceleration of coordinate `dof`.
    pub fn qdd(&self, dof: &str) -> S {
        self.dof_value(dof, |q| &q.qdd)
    }
    /// Generalised force of coordinate `dof` with the contact forces applied: the joint
    /// torque (for a base coordinate, the balance residual, zero up to round-off).
    pub fn tau(&self, dof: &str) -> S {
        self.dof_value(dof, |q| &q.tau)
    }

    fn frame<R>(
        &self,
        frame: &str,
        f: impl FnOnce(&Model, &Quantities<S>, usize) -> R,
    ) -> Option<R> {
        let id = self.lookup(NameKind::Frame, frame);
        match (&self.src, id) {
            (Source::Live { r, qty, .. }, Some(id)) => Some(f(&r.model, qty, id)),
            _ => None,
        }
    }

    fn probe_or_nan<const N: usize>(&self, v: Option<[S; N]>) -> [S; N] {
        v.unwrap_or_else(|| if self.probing() { zeros() } else { nans() })
    }

    /// World position of the origin of robot frame `frame` (a URDF link).
    pub fn frame_position(&self, frame: &str) -> [S; 3] {
        let v = self.frame(frame, |m, q, id| q.kin.frame_pose(m, id).1 .0);
        self.probe_or_nan(v)
    }
    /// World orientation of robot frame `frame` as ZYX Euler angles `[roll, pitch, yaw]`.
    pub fn frame_rpy(&self, frame: &str) -> [S; 3] {
        let v = self.frame(frame, |m, q, id| rpy_of(&q.kin.frame_pose(m, id).0));
        self.probe_or_nan(v)
    }
    /// World rotation matrix of robot frame `frame` (rows of the matrix; its columns are the
    /// frame's axes in the world).
    pub fn frame_rotation(&self, frame: &str) -> [[S; 3]; 3] {
        self.frame(frame, |m, q, id| q.kin.frame_pose(m, id).0 .0)
            .unwrap_or_else(|| {
                let z = if self.probing() { 0.0 } else { f64::NAN };
                std::array::from_fn(|_| std::array::from_fn(|_| S::from_f64(z)))
            })
    }
    /// World position of the centre of mass.
    pub fn com(&self) -> [S; 3] {
        match &self.src {
            Source::Live { r, qty, .. } => center_of_mass(&r.model, &qty.kin).0 .0,
            Source::Probe { .. } => zeros(),
        }
    }
    /// Force part of the base wrench D2 at the world origin, world axes (zero with a fixed
    /// base): what the contacts must carry, `m (g + c'')` with `g` pointing down.
    pub fn d2_force(&self) -> [S; 3] {
        match &self.src {
            Source::Live { qty, .. } => qty.d2.as_ref().map(|d| d.f.0.clone()),
            Source::Probe { .. } => None,
        }
        .unwrap_or_else(zeros)
    }
    /// Moment part of the base wrench D2 at the world origin (zero with a fixed base).
    pub fn d2_moment(&self) -> [S; 3] {
        match &self.src {
            Source::Live { qty, .. } => qty.d2.as_ref().map(|d| d.n.0.clone()),
            Source::Probe { .. } => None,
        }
        .unwrap_or_else(zeros)
    }

    /// The points (range in `qty.points`) of contact `contact` in this phase; `Ok(None)` when
    /// the contact is known but not active.
    fn contact_points(&self, contact: &str) -> Result<Option<std::ops::Range<usize>>, ()> {
        let c = self.lookup(NameKind::Contact, contact);
        match (&self.src, c) {
            (Source::Live { r, phase, qty, .. }, Some(c)) => Ok(r.phase_contacts[*phase]
                .iter()
                .position(|&a| a == c)
                .and_then(|slot| qty.slot_points.get(slot).cloned())),
            _ => Err(()),
        }
    }

    /// Total force of contact `contact` in its contact (surface) frame: x, y tangential,
    /// z normal. Zero when the contact is not active in the phase.
    pub fn force(&self, contact: &str) -> [S; 3] {
        match (&self.src, self.contact_points(contact)) {
            (Source::Live { qty, .. }, Ok(Some(pts))) => {
                let mut sum = Vec3::<S>::zeros();
                for f in &qty.forces[pts] {
                    sum = sum.add(f);
                }
                sum.0
            }
            (_, Ok(None)) => zeros(),
            _ => self.probe_or_nan(None),
        }
    }
    /// Force of point `point` of contact `contact` in the contact frame (zero when the
    /// contact is not active; NaN for a point it does not have).
    pub fn point_force(&self, contact: &str, point: usize) -> [S; 3] {
        match (&self.src, self.contact_points(contact)) {
            (Source::Live { qty, .. }, Ok(Some(pts))) => {
                let v = pts.clone().nth(point).map(|i| qty.forces[i].0.clone());
                self.probe_or_nan(v)
            }
            (_, Ok(None)) => zeros(),
            _ => self.probe_or_nan(None),
        }
    }
    /// Pose of contact `contact`'s robot frame in its surface frame: x, y, z, roll, pitch,
    /// yaw (whether or not the contact is active in the phase).
    pub fn contact_pose(&self, contact: &str) -> [S; 6] {
        let c = self.lookup(NameKind::Contact, contact);
        match (&self.src, c) {
            (Source::Live { r, qty, .. }, Some(c)) => {
                contact_pose_of(&r.model, &qty.kin, &r.contacts[c])
            }
            _ => self.probe_or_nan(None),
        }
    }
}

/// Calls `c` once with a probing context and resolves every name it asked for.
pub(crate) fn prepare(
    c: &dyn CustomConstraint,
    model: &Model,
    contacts: &[&str],
    phase: &str,
) -> Result<Names, ProblemError> {
    let requests = RefCell::new(Vec::new());
    let ctx = Context::<f64> {
        src: Source::Probe {
            model,
            phase,
            requests: &requests,
            _s: PhantomData,
        },
    };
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
                return Err(ProblemError::InConstraint {
                    constraint: c.name().to_string(),
                    error: Box::new(ProblemError::Unknown {
                        what: kind.what(),
                        near: nearest(&name, candidates.into_iter()),
                        name,
                    }),
                })
            }
        }
    }
    Ok(names)
}

/// One spec per custom constraint covering phase `j` (item: index in `Resolved::customs`).
pub fn custom_specs(r: &Resolved, j: usize) -> Vec<super::ContinuousSpec> {
    r.customs
        .iter()
        .enumerate()
        .filter(|(_, rc)| rc.phases.contains(&j))
        .map(|(item, rc)| super::ContinuousSpec {
            family: Family::Custom,
            item,
            lower: rc.lower,
            upper: rc.upper,
        })
        .collect()
}

/// Appends the value of every custom constraint covering phase `j`, in [`custom_specs`] order.
pub fn custom_constraints<T: Scalar>(
    r: &Resolved,
    j: usize,
    q: &Quantities<T>,
    out: &mut Vec<Continuous<T>>,
) {
    for spec in custom_specs(r, j) {
        let rc = &r.customs[spec.item];
        let ctx = Context::new(r, j, q, &rc.names);
        let value = evaluate_on(&*rc.constraint, &ctx).unwrap_or_else(|| {
            panic!(
                "custom constraints: the scalar `{}` is not in the `scalar_kinds!` list of mcmotion::constraints::custom",
                std::any::type_name::<T>()
            )
        });
        out.push(spec.with(value));
    }
}

/// `v` as a `T`, if it is one.
fn downcast<V: 'static, T: 'static>(v: V) -> Option<T> {
    let mut slot = Some(v);
    (&mut slot as &mut dyn Any)
        .downcast_mut::<Option<T>>()
        .and_then(Option::take)
}

macro_rules! jet_orders {
    ($($k:ident = $n:literal),* $(,)?) => {
        /// A context on `Jet<S, K>`, one variant per supported Taylor order.
        pub enum JetContext<'c, 'a, S> {
            $(
                #[doc = concat!("Order ", stringify!($n), ".")]
                $k(&'c Context<'a, Jet<S, $n>>),
            )*
        }

        /// A value on `Jet<S, K>`, one variant per supported Taylor order.
        #[derive(Clone, Debug)]
        pub enum JetValue<S> {
            $(
                #[doc = concat!("Order ", stringify!($n), ".")]
                $k(Jet<S, $n>),
            )*
        }

        impl<S: Scalar> JetContext<'_, '_, S> {
            /// Calls `F` on the context's order.
            pub fn call<F: ConstraintFn>(self) -> JetValue<S> {
                match self {
                    $( JetContext::$k(c) => JetValue::$k(F::call(c)), )*
                }
            }
        }

        impl<S: Scalar> JetValue<S> {
            fn take<T: 'static>(self) -> Option<T> {
                match self {
                    $( JetValue::$k(v) => downcast(v), )*
                }
            }
        }

        /// Runs `f` on `ctx` seen as a jet context over `S`, if its scalar is `Jet<S, K>`.
        fn with_jet<S: Scalar, T: Scalar, R>(
            ctx: &Context<'_, T>,
            f: impl FnOnce(JetContext<'_, '_, S>) -> R,
        ) -> Option<R> {
            $(
                if let Some(c) = ctx.cast::<Jet<S, $n>>() {
                    return Some(f(JetContext::$k(&c)));
                }
            )*
            None
        }
    };
}

macro_rules! scalar_kinds {
    (
        plain { $($pv:ident: $pt:ty),* $(,)? }
        jets { $($jv:ident: $jt:ty),* $(,)? }
    ) => {
        /// A context on one of the scalars the library evaluates on.
        pub enum AnyContext<'c, 'a> {
            $(
                #[doc = concat!("On `", stringify!($pt), "`.")]
                $pv(&'c Context<'a, $pt>),
            )*
            $(
                #[doc = concat!("On `Jet<", stringify!($jt), ", K>`.")]
                $jv(JetContext<'c, 'a, $jt>),
            )*
        }

        /// A value on one of the scalars the library evaluates on.
        #[derive(Clone, Debug)]
        #[allow(clippy::large_enum_variant)]
        pub enum AnyValue {
            $(
                #[doc = concat!("On `", stringify!($pt), "`.")]
                $pv($pt),
            )*
            $(
                #[doc = concat!("On `Jet<", stringify!($jt), ", K>`.")]
                $jv(JetValue<$jt>),
            )*
        }

        impl AnyValue {
            /// The value as a `T`, if it is one.
            pub fn take<T: 'static>(self) -> Option<T> {
                match self {
                    $( AnyValue::$pv(v) => downcast(v), )*
                    $( AnyValue::$jv(v) => v.take(), )*
                }
            }
        }

        impl<F: ConstraintFn> CustomConstraint for F {
            fn name(&self) -> &str {
                F::NAME
            }
            fn evaluate(&self, ctx: AnyContext<'_, '_>) -> AnyValue {
                match ctx {
                    $( AnyContext::$pv(c) => AnyValue::$pv(F::call(c)), )*
                    $( AnyContext::$jv(c) => AnyValue::$jv(c.call::<F>()), )*
                }
            }
        }

        /// Evaluates `c` on the scalar of `ctx`; `None` if that scalar is not in the list.
        pub fn evaluate_on<T: Scalar>(c: &dyn CustomConstraint, ctx: &Context<'_, T>) -> Option<T> {
            $(
                if let Some(cc) = ctx.cast::<$pt>() {
                    return c.evaluate(AnyContext::$pv(&cc)).take();
                }
            )*
            $(
                if let Some(v) = with_jet::<$jt, T, _>(ctx, |jc| c.evaluate(AnyContext::$jv(jc))) {
                    return v.take();
                }
            )*
            None
        }
    };
}

jet_orders!(K3 = 3, K4 = 4, K5 = 5, K6 = 6, K7 = 7, K8 = 8);

// Every scalar the library evaluates constraints on: the verifier's `f64`, and `Jet<S, K>`
// for each `S` the interval is evaluated on (nlp/eval.rs: plain values and dual gradients;
// nlp/hessian.rs: the recording scalar of second derivatives).
// Adding a scalar is one line here.
scalar_kinds! {
    plain {
        F64: f64,
    }
    jets {
        JetF64: f64,
        JetDual: DualDVec64,
        JetWinDual: mcmotion_core::dual::WinDual,
        JetTape: mcmotion_core::TVar,
    }
}
