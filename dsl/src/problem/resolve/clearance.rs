//! Clearance constraints resolved to the pairs of balls (self-collision) and of a ball and a
//! box (environment) they are made of: one term per pair, each its own continuous quantity
//! (see [`mcmotion_core::collision`]); each shape of a link against a box also gets one
//! separating plane per interval, shared by that shape's balls: a plane per shape rather than
//! per link, since a link's shapes together need not be convex (a fork around a post has no
//! plane between it and the post, each prong has one).

use super::{invalid, unknown};
use crate::problem::{finite, CollisionShape, Problem, ProblemError};
use mcmotion_core::collision::{cover, Ball, Cuboid};
use mcmotion_core::model::{Geometry, ShapeRole};
use mcmotion_core::Placement;
use std::collections::BTreeMap;

/// Two link names.
type LinkPair = (String, String);

/// Most clearance terms (ball pairs) of a problem: each is a quantity on every interval of
/// its phases.
pub const MAX_TERMS: usize = 20_000;

/// One `avoid` between two named things, over some phases.
#[derive(Clone, Debug, PartialEq)]
pub struct ClearancePair {
    /// `link / obstacle` or `link / link`.
    pub label: String,
    /// Smallest distance (m).
    pub min: f64,
    /// Phase indices it covers.
    pub phases: Vec<usize>,
}

/// The separating plane of one shape of a link against a box: 6 variables on every interval
/// of its pair's phases ([`mcmotion_core::collision::ball_plane`]), shared by the shape's balls.
#[derive(Clone, Debug, PartialEq)]
pub struct PlaneOwner {
    /// Index in [`Clearances::pairs`].
    pub pair: usize,
    /// The shape's index among its link's covered shapes (the declared ones, else the URDF's
    /// primitives, in order; meshes are not covered).
    pub shape: usize,
    /// The box it separates the shape from.
    pub cuboid: Cuboid,
}

/// What a robot ball must stay clear of.
#[derive(Clone, Debug, PartialEq)]
pub enum Obstruction {
    /// A ball of another body (self-collision): the body and the ball in its frame.
    Ball(usize, Ball),
    /// A box fixed in the world.
    Box(Cuboid),
}

/// One ball pair of a [`ClearancePair`]: the distance of `ball` (on `body`, in the body
/// frame) from `other` is at least the pair's `min`.
#[derive(Clone, Debug, PartialEq)]
pub struct ClearanceTerm {
    /// Index in [`Clearances::pairs`].
    pub pair: usize,
    /// The robot body carrying `ball`.
    pub body: usize,
    /// The ball, in the body frame.
    pub ball: Ball,
    /// What it avoids.
    pub other: Obstruction,
    /// Index of `ball` in its link's cover, and of the other ball in its own (for names).
    pub balls: (usize, Option<usize>),
    /// Against a box: the index of the plane in [`Clearances::planes`] (the ball's shape's).
    pub plane: Option<usize>,
}

/// Every clearance constraint of a problem.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Clearances {
    /// The pairs as stated (self-collision expanded to link pairs).
    pub pairs: Vec<ClearancePair>,
    /// Their ball pairs.
    pub terms: Vec<ClearanceTerm>,
    /// The separating planes: one per shape of a link against a box.
    pub planes: Vec<PlaneOwner>,
}

impl Clearances {
    /// The planes (indices in [`Clearances::planes`]) whose pair covers phase `j`, in order:
    /// the planes of every interval of that phase.
    pub fn planes_in(&self, j: usize) -> Vec<usize> {
        (0..self.planes.len())
            .filter(|&p| self.pairs[self.planes[p].pair].phases.contains(&j))
            .collect()
    }

    /// How reports name plane `p`: `l_foot / platform, shape 0`.
    pub fn plane_label(&self, p: usize) -> String {
        let o = &self.planes[p];
        format!("{}, shape {}", self.pairs[o.pair].label, o.shape)
    }

    /// How reports name term `i`: `l_foot / platform, ball 3` or `l_shin / r_shin, balls 1-2`.
    pub fn label(&self, i: usize) -> String {
        let t = &self.terms[i];
        let pair = &self.pairs[t.pair].label;
        match t.balls {
            (a, None) => format!("{pair}, ball {a}"),
            (a, Some(b)) => format!("{pair}, balls {a}-{b}"),
        }
    }
}

/// A link's balls in its body's frame, and the shape each covers (index among the link's).
#[derive(Clone, Debug)]
pub(super) struct LinkBalls {
    body: usize,
    balls: Vec<Ball>,
    shape: Vec<usize>,
}

impl LinkBalls {
    fn new(body: usize) -> LinkBalls {
        LinkBalls {
            body,
            balls: vec![],
            shape: vec![],
        }
    }

    /// Appends the balls of the link's next shape.
    fn push_shape(&mut self, balls: Vec<Ball>) {
        let shape = self.shapes();
        self.shape.extend(std::iter::repeat_n(shape, balls.len()));
        self.balls.extend(balls);
    }

    /// How many shapes have balls.
    fn shapes(&self) -> usize {
        self.shape.last().map_or(0, |s| s + 1)
    }
}

/// The links that have a cover: declared shapes first (they replace the URDF's), else the
/// URDF's collision primitives; and the links whose URDF collisions are all meshes.
pub(super) struct Shapes {
    links: BTreeMap<String, LinkBalls>,
    meshes_only: Vec<String>,
}

impl Shapes {
    /// Checks the declared shapes and covers every link that has one.
    pub(super) fn of(p: &Problem) -> Result<Shapes, ProblemError> {
        let model = &p.model;
        let mut links: BTreeMap<String, LinkBalls> = BTreeMap::new();
        for s in &p.collision_shapes {
            let (body, at) = declared_link(p, s)?;
            let balls = cover(&s.geometry, &at.compose(&s.origin)).ok_or_else(|| {
                invalid(format!("collision shape of `{}`: a mesh cannot be declared; use a sphere, capsule, cylinder or box", s.link))
            })?;
            links
                .entry(s.link.clone())
                .or_insert(LinkBalls::new(body))
                .push_shape(balls);
        }
        let mut meshes_only = Vec::new();
        let mut urdf: BTreeMap<String, LinkBalls> = BTreeMap::new();
        for s in model
            .shapes
            .iter()
            .filter(|s| s.role == ShapeRole::Collision)
        {
            if links.contains_key(&s.link) {
                continue;
            }
            let Ok(f) = model.frame_id(&s.link) else {
                continue;
            };
            let frame = &model.frames[f];
            let entry = urdf
                .entry(s.link.clone())
                .or_insert(LinkBalls::new(frame.body));
            if let Some(b) = cover(&s.geometry, &frame.placement.compose(&s.origin)) {
                entry.push_shape(b);
            }
        }
        for (name, lb) in urdf {
            if lb.balls.is_empty() {
                meshes_only.push(name);
            } else {
                links.insert(name, lb);
            }
        }
        Ok(Shapes { links, meshes_only })
    }

    /// The balls of `link`, or why it has none.
    fn get(&self, p: &Problem, link: &str) -> Result<&LinkBalls, ProblemError> {
        if let Some(l) = self.links.get(link) {
            return Ok(l);
        }
        let f = p.model.frame_id(link)?;
        let how = format!(
            "declare one (`CollisionShape::sphere(\"{link}\", ..)`, `collision {link}: sphere(..)` in motion!)"
        );
        Err(invalid(if self.meshes_only.iter().any(|m| m == link) {
            format!("link `{link}` has only mesh collision shapes, which are not covered; {how}")
        } else if !p.model.frames[f].is_link {
            format!("`{link}` is a joint frame, not a link")
        } else {
            format!("link `{link}` has no collision shape; {how}")
        }))
    }
}

/// The body and the link frame (in the body frame) of a declared shape, after its checks: a
/// known link of a body with mass, finite positive dimensions.
fn declared_link(p: &Problem, s: &CollisionShape) -> Result<(usize, Placement), ProblemError> {
    let model = &p.model;
    let f = model.frame_id(&s.link)?;
    let frame = &model.frames[f];
    let what = || format!("collision shape of `{}`", s.link);
    if !frame.is_link {
        return Err(invalid(format!(
            "{}: `{}` is a joint frame, not a link",
            what(),
            s.link
        )));
    }
    if model.inertia(frame.body).mass <= 0.0 {
        return Err(invalid(format!(
            "{}: the link has no mass (nor does any link welded to it), so it is not a part of \
             the robot that moves; put the shape on the link it belongs to",
            what()
        )));
    }
    let dims: Vec<f64> = match &s.geometry {
        Geometry::Sphere { radius } => vec![*radius],
        Geometry::Capsule { radius, length } | Geometry::Cylinder { radius, length } => {
            if !(finite(what, *length)? >= 0.0) {
                return Err(invalid(format!("{}: negative length {length}", what())));
            }
            vec![*radius]
        }
        Geometry::Box { size } => size.to_vec(),
        Geometry::Mesh { .. } => vec![],
    };
    for d in dims {
        if !(finite(what, d)? > 0.0) {
            return Err(invalid(format!("{}: size {d} must be positive", what())));
        }
    }
    for v in s.origin.rot.iter().chain(s.origin.trans.iter()) {
        finite(what, *v)?;
    }
    Ok((frame.body, frame.placement))
}

/// A finite, non-negative clearance.
fn clearance(what: &str, min: f64) -> Result<f64, ProblemError> {
    if !(finite(|| format!("{what}: min"), min)? >= 0.0) {
        return Err(invalid(format!(
            "{what}: min {min} is negative (a clearance is a distance, at least 0)"
        )));
    }
    Ok(min)
}

/// The box named `with`: an obstacle, or a surface's extent (below its frame).
fn obstruction(p: &Problem, with: &str) -> Result<Cuboid, ProblemError> {
    if let Some(o) = p.obstacles.iter().find(|o| o.name == with) {
        return Ok(Cuboid {
            pose: o.pose,
            half: o.size.map(|v| v / 2.0),
        });
    }
    let Some(s) = p.surfaces.iter().find(|s| s.name == with) else {
        let names: Vec<&str> = (p.obstacles.iter().map(|o| o.name.as_str()))
            .chain(p.surfaces.iter().map(|s| s.name.as_str()))
            .collect();
        return Err(unknown("obstacle or surface", with, &names));
    };
    let e = s.extent.ok_or_else(|| {
        invalid(format!(
            "surface `{with}` has no extent to keep clear of; give it one (`extent (..)`) or \
             declare an obstacle"
        ))
    })?;
    let below = Placement::from_xyz_rpy([0.0, 0.0, -e[2] / 2.0], [0.0; 3]);
    Ok(Cuboid {
        pose: s.pose.compose(&below),
        half: e.map(|v| v / 2.0),
    })
}

/// Checked obstacles: unique names, apart from the surfaces', finite positive sizes.
pub(super) fn obstacles(p: &Problem) -> Result<(), ProblemError> {
    super::unique(
        "obstacle or surface",
        (p.obstacles.iter().map(|o| o.name.as_str()))
            .chain(p.surfaces.iter().map(|s| s.name.as_str())),
    )?;
    for o in &p.obstacles {
        let what = || format!("obstacle `{}`", o.name);
        for v in o.pose.rot.iter().chain(o.pose.trans.iter()) {
            finite(what, *v)?;
        }
        for v in o.size {
            if !(finite(what, v)? > 0.0) {
                return Err(invalid(format!("{}: size {v} must be positive", what())));
            }
        }
    }
    Ok(())
}

impl Clearances {
    /// `link` clear of the box `with` by `min` over `phases`.
    pub(super) fn avoid(
        &mut self,
        p: &Problem,
        shapes: &Shapes,
        (link, with, min): (&str, &str, f64),
        phases: Vec<usize>,
    ) -> Result<(), ProblemError> {
        let label = format!("{link} / {with}");
        let min = clearance(&format!("avoid {label}"), min)?;
        let lb = shapes.get(p, link)?;
        let b = obstruction(p, with)?;
        let pair = self.push_pair(label, min, phases);
        let first = self.planes.len();
        self.planes.extend((0..lb.shapes()).map(|shape| PlaneOwner {
            pair,
            shape,
            cuboid: b,
        }));
        for (i, ball) in lb.balls.iter().enumerate() {
            self.terms.push(ClearanceTerm {
                pair,
                body: lb.body,
                ball: *ball,
                other: Obstruction::Box(b),
                balls: (i, None),
                plane: Some(first + lb.shape[i]),
            });
        }
        self.capped()
    }

    /// Self-collision over `phases`: the given pairs, or every non-adjacent pair with shapes,
    /// less `except`.
    pub(super) fn avoid_self(
        &mut self,
        p: &Problem,
        shapes: &Shapes,
        (min, pairs, except): (f64, Option<&[LinkPair]>, &[LinkPair]),
        phases: Vec<usize>,
    ) -> Result<(), ProblemError> {
        let min = clearance("avoid self", min)?;
        for (a, b) in except {
            for l in [a, b] {
                p.model.frame_id(l)?;
            }
        }
        let excluded = |a: &str, b: &str| {
            except
                .iter()
                .any(|(x, y)| (x == a && y == b) || (x == b && y == a))
        };
        let chosen: Vec<(String, String)> = match pairs {
            Some(list) => list.to_vec(),
            None => {
                let names: Vec<&String> = shapes.links.keys().collect();
                let mut out = Vec::new();
                for (i, a) in names.iter().enumerate() {
                    for b in &names[i + 1..] {
                        if !adjacent(p, shapes.links[*a].body, shapes.links[*b].body) {
                            out.push(((*a).clone(), (*b).clone()));
                        }
                    }
                }
                out
            }
        };
        for (a, b) in chosen.iter().filter(|(a, b)| !excluded(a, b)) {
            let (la, lb) = (shapes.get(p, a)?, shapes.get(p, b)?);
            if la.body == lb.body {
                return Err(invalid(format!(
                    "avoid self: `{a}` and `{b}` are on one rigid body, their distance cannot change"
                )));
            }
            let pair = self.push_pair(format!("{a} / {b}"), min, phases.clone());
            for (i, ba) in la.balls.iter().enumerate() {
                for (k, bb) in lb.balls.iter().enumerate() {
                    self.terms.push(ClearanceTerm {
                        pair,
                        body: la.body,
                        ball: *ba,
                        other: Obstruction::Ball(lb.body, *bb),
                        balls: (i, Some(k)),
                        plane: None,
                    });
                }
            }
        }
        self.capped()
    }

    fn push_pair(&mut self, label: String, min: f64, phases: Vec<usize>) -> usize {
        self.pairs.push(ClearancePair { label, min, phases });
        self.pairs.len() - 1
    }

    fn capped(&self) -> Result<(), ProblemError> {
        if self.terms.len() > MAX_TERMS {
            return Err(invalid(format!(
                "clearance: {} ball pairs, more than {MAX_TERMS}; name fewer pairs or exclude some",
                self.terms.len()
            )));
        }
        Ok(())
    }
}

/// Whether two bodies are parent and child (or one body) in the kinematic tree.
fn adjacent(p: &Problem, a: usize, b: usize) -> bool {
    a == b || (a > 0 && p.model.parent(a) == b) || (b > 0 && p.model.parent(b) == a)
}
