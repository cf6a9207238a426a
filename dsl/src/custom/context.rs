//! What a custom constraint reads: a narrow [`View`] of one phase at one instant (or one
//! interval, as series) that the runtime builds, or a probe that records the names asked for.

use super::names::{NameKind, Names};
use mcmotion_core::dynamics::{center_of_mass, rpy_of, Kinematics};
use mcmotion_core::spatial::{Force, Vec3};
use mcmotion_core::{Model, Placement, Scalar};
use std::any::{Any, TypeId};
use std::cell::RefCell;
use std::marker::PhantomData;
use std::ops::Range;

/// A contact of the problem as a custom constraint sees it.
#[derive(Clone, Debug)]
pub(crate) struct ContactView<'a> {
    /// Contact name.
    pub name: &'a str,
    /// Robot frame index.
    pub frame: usize,
    /// Surface frame in the world.
    pub surface: &'a Placement,
    /// Its points in [`View::forces`], when it is active in the phase.
    pub points: Option<Range<usize>>,
}

/// Everything of one phase a custom constraint can read, on the scalar `S`.
pub(crate) struct View<'a, S> {
    /// The robot.
    pub model: &'a Model,
    /// Name of the phase.
    pub phase: &'a str,
    /// Coordinates.
    pub q: &'a Vec<S>,
    /// Velocities.
    pub qd: &'a Vec<S>,
    /// Accelerations.
    pub qdd: &'a Vec<S>,
    /// Generalised forces with the contact forces applied.
    pub tau: &'a Vec<S>,
    /// Kinematics of every body.
    pub kin: &'a Kinematics<S>,
    /// Base wrench D2 at the world origin (free-flyer only).
    pub d2: Option<&'a Force<S>>,
    /// Force of every contact point of the phase in its contact frame.
    pub forces: &'a Vec<Vec3<S>>,
    /// Every contact of the problem, in order.
    pub contacts: &'a [ContactView<'a>],
}

impl<S> Clone for View<'_, S> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<S> Copy for View<'_, S> {}

/// `x` as a `U`, if `T` is `U`.
fn same<T: 'static, U: 'static>(x: &T) -> Option<&U> {
    (x as &dyn Any).downcast_ref()
}

impl<'a, S: Scalar> View<'a, S> {
    /// The same view on scalar `U`, if `U` is `S`.
    fn cast<U: Scalar>(self) -> Option<View<'a, U>> {
        Some(View {
            model: self.model,
            phase: self.phase,
            q: same(self.q)?,
            qd: same(self.qd)?,
            qdd: same(self.qdd)?,
            tau: same(self.tau)?,
            kin: same(self.kin)?,
            d2: match self.d2 {
                Some(d) => Some(same(d)?),
                None => None,
            },
            forces: same(self.forces)?,
            contacts: self.contacts,
        })
    }
}

enum Source<'a, S> {
    Live {
        view: View<'a, S>,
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
/// names do not panic (see the [module documentation](super)).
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
    /// The context of `view`, with the names of one custom constraint.
    pub(crate) fn new(view: View<'a, S>, names: &'a Names) -> Self {
        Context {
            src: Source::Live { view, names },
        }
    }

    /// A probing context: every value zero, every name asked for recorded in `requests`.
    pub(super) fn probe(
        model: &'a Model,
        phase: &'a str,
        requests: &'a RefCell<Vec<(NameKind, String)>>,
    ) -> Self {
        Context {
            src: Source::Probe {
                model,
                phase,
                requests,
                _s: PhantomData,
            },
        }
    }

    /// The same context on scalar `U`, if `U` is `S`.
    pub(super) fn cast<U: Scalar>(&self) -> Option<Context<'a, U>> {
        let src = match &self.src {
            Source::Live { view, names } => Source::Live {
                view: view.cast()?,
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
            Source::Live { view, names } => names.find(kind, name).or_else(|| match kind {
                NameKind::Dof => view.model.dof_id(name).ok(),
                NameKind::Frame => view.model.frame_id(name).ok(),
                NameKind::Contact => view.contacts.iter().position(|c| c.name == name),
            }),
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
            Source::Live { view, .. } => view.model,
            Source::Probe { model, .. } => model,
        }
    }

    /// Name of the phase being evaluated.
    pub fn phase(&self) -> &str {
        match &self.src {
            Source::Live { view, .. } => view.phase,
            Source::Probe { phase, .. } => phase,
        }
    }

    fn dof_value(&self, dof: &str, pick: impl FnOnce(&View<'a, S>) -> &'a Vec<S>) -> S {
        let d = self.lookup(NameKind::Dof, dof);
        match (&self.src, d) {
            (Source::Live { view, .. }, Some(d)) => pick(view)
                .get(d)
                .cloned()
                .unwrap_or_else(|| S::from_f64(f64::NAN)),
            (Source::Live { .. }, None) => S::from_f64(f64::NAN),
            (Source::Probe { .. }, _) => S::zero(),
        }
    }

    /// Coordinate `dof` (a joint name, or `base_x` .. `base_yaw` for a free-flyer).
    pub fn q(&self, dof: &str) -> S {
        self.dof_value(dof, |v| v.q)
    }
    /// Velocity of coordinate `dof`.
    pub fn qd(&self, dof: &str) -> S {
        self.dof_value(dof, |v| v.qd)
    }
    /// Acceleration of coordinate `dof`.
    pub fn qdd(&self, dof: &str) -> S {
        self.dof_value(dof, |v| v.qdd)
    }
    /// Generalised force of coordinate `dof` with the contact forces applied: the joint
    /// torque (for a base coordinate, the balance residual, zero up to round-off).
    pub fn tau(&self, dof: &str) -> S {
        self.dof_value(dof, |v| v.tau)
    }

    fn frame<R>(&self, frame: &str, f: impl FnOnce(&View<'a, S>, usize) -> R) -> Option<R> {
        let id = self.lookup(NameKind::Frame, frame);
        match (&self.src, id) {
            (Source::Live { view, .. }, Some(id)) => Some(f(view, id)),
            _ => None,
        }
    }

    fn probe_or_nan<const N: usize>(&self, v: Option<[S; N]>) -> [S; N] {
        v.unwrap_or_else(|| if self.probing() { zeros() } else { nans() })
    }

    /// World position of the origin of robot frame `frame` (a URDF link).
    pub fn frame_position(&self, frame: &str) -> [S; 3] {
        let v = self.frame(frame, |v, id| v.kin.frame_pose(v.model, id).1 .0);
        self.probe_or_nan(v)
    }
    /// World orientation of robot frame `frame` as ZYX Euler angles `[roll, pitch, yaw]`.
    pub fn frame_rpy(&self, frame: &str) -> [S; 3] {
        let v = self.frame(frame, |v, id| rpy_of(&v.kin.frame_pose(v.model, id).0));
        self.probe_or_nan(v)
    }
    /// World rotation matrix of robot frame `frame` (rows of the matrix; its columns are the
    /// frame's axes in the world).
    pub fn frame_rotation(&self, frame: &str) -> [[S; 3]; 3] {
        self.frame(frame, |v, id| v.kin.frame_pose(v.model, id).0 .0)
            .unwrap_or_else(|| {
                let z = if self.probing() { 0.0 } else { f64::NAN };
                std::array::from_fn(|_| std::array::from_fn(|_| S::from_f64(z)))
            })
    }
    /// World position of the centre of mass.
    pub fn com(&self) -> [S; 3] {
        match &self.src {
            Source::Live { view, .. } => center_of_mass(view.model, view.kin).0 .0,
            Source::Probe { .. } => zeros(),
        }
    }
    /// Force part of the base wrench D2 at the world origin, world axes (zero with a fixed
    /// base): what the contacts must carry, `m (g + c'')` with `g` pointing down.
    pub fn d2_force(&self) -> [S; 3] {
        match &self.src {
            Source::Live { view, .. } => view.d2.map(|d| d.f.0.clone()),
            Source::Probe { .. } => None,
        }
        .unwrap_or_else(zeros)
    }
    /// Moment part of the base wrench D2 at the world origin (zero with a fixed base).
    pub fn d2_moment(&self) -> [S; 3] {
        match &self.src {
            Source::Live { view, .. } => view.d2.map(|d| d.n.0.clone()),
            Source::Probe { .. } => None,
        }
        .unwrap_or_else(zeros)
    }

    /// The points (range in `View::forces`) of contact `contact` in this phase; `Ok(None)`
    /// when the contact is known but not active.
    fn contact_points(&self, contact: &str) -> Result<Option<Range<usize>>, ()> {
        let c = self.lookup(NameKind::Contact, contact);
        match (&self.src, c) {
            (Source::Live { view, .. }, Some(c)) => Ok(view.contacts[c].points.clone()),
            _ => Err(()),
        }
    }

    /// Total force of contact `contact` in its contact (surface) frame: x, y tangential,
    /// z normal. Zero when the contact is not active in the phase.
    pub fn force(&self, contact: &str) -> [S; 3] {
        match (&self.src, self.contact_points(contact)) {
            (Source::Live { view, .. }, Ok(Some(pts))) => {
                let mut sum = Vec3::<S>::zeros();
                for f in &view.forces[pts] {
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
            (Source::Live { view, .. }, Ok(Some(pts))) => {
                let v = pts.clone().nth(point).map(|i| view.forces[i].0.clone());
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
            (Source::Live { view, .. }, Some(c)) => {
                let cv = &view.contacts[c];
                view.kin.frame_pose_in(view.model, cv.frame, cv.surface)
            }
            _ => self.probe_or_nan(None),
        }
    }
}
