//! `viewer.html`: a self-contained page that plays a solved motion in 3D.
//!
//! Everything the page needs is inline: the script (a small 2D-canvas renderer with its own
//! perspective projection, flat shading and depth-sorted faces; no WebGL, no network) and
//! the motion as JSON. The world pose of every body at every sample is computed here by
//! forward kinematics, so the page only composes each drawable's fixed placement in its
//! body with the body's pose.
//!
//! What is drawn:
//! - each link's URDF visual primitives (box, cylinder, sphere, capsule) and meshes (STL or
//!   OBJ, found and decimated as [`super::mesh_search`] and [`super::mesh`] say) with their
//!   material colour; a mesh that cannot be found or read is skipped with a warning, and a
//!   body left without any drawable is drawn as a rod from its parent body's origin to its
//!   own;
//! - each environment surface with an extent as a box of that size below its frame
//!   (centred in x and y), and the others as a grid patch in their plane;
//! - every contact point (grey while its contact is inactive), and the force at each
//!   active point as an arrow (the robot's weight m g would be 1 m long).
//!
//! The page plays the motion in a loop on load; it has play/pause, a time slider, a speed
//! choice, orbit (drag), zoom (wheel) and a reset button. It reports in
//! `<div id="status">`: `data-samples` (number of samples in the motion),
//! `data-frames-rendered`, `data-sample` (last sample drawn) with its `data-time`,
//! `data-samples-shown` (distinct samples drawn so far), `data-mesh-faces` (mesh triangles
//! in the last frame drawn) and `data-error` (a script error, if any).
//!
//! Limits: faces are depth-sorted as wholes (painter's algorithm) and the environment is
//! drawn before the robot, so a robot part behind a box can show through it.

pub use super::mesh_visuals::{visual_meshes, MeshShape, VisualMeshes};

use super::mesh_search::MeshSearch;
use crate::atomic::write_atomic;
use crate::error::ReportError;
use crate::record::Motion;
use mcmotion_core::dynamics::forward_kinematics;
use mcmotion_core::model::{Geometry, ShapeRole};
use mcmotion_core::Model;
use nalgebra::{Matrix3, Vector3};
use serde::Serialize;
use std::path::Path;

const TEMPLATE: &str = include_str!("viewer.html");
const DATA_MARK: &str = "\"__MOTION_DATA__\"";
const TITLE_MARK: &str = "__TITLE__";

/// A drawable primitive fixed to a body.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Shape {
    /// Body index (see [`mcmotion_core::Model`]).
    pub body: usize,
    /// URDF link the shape belongs to.
    pub link: String,
    /// `"box"` (size = full x, y, z), `"cylinder"` (radius, length along z),
    /// `"sphere"` (radius) or `"capsule"` (radius, length of the cylinder part along z).
    pub kind: String,
    /// Dimensions (m), as said for `kind`; unused entries are 0.
    pub size: [f64; 3],
    /// Rotation shape -> body, row-major.
    pub rot: [f64; 9],
    /// Shape origin in the body frame (m).
    pub pos: [f64; 3],
    /// RGB colour in 0..1.
    pub colour: [f64; 3],
}

#[derive(Serialize)]
struct SurfaceView {
    name: String,
    rot: [f64; 9],
    pos: [f64; 3],
    extent: Option<[f64; 3]>,
}

#[derive(Serialize)]
struct PhaseView {
    name: String,
    start: f64,
    duration: f64,
    contacts: Vec<String>,
}

#[derive(Serialize)]
struct Scene {
    name: String,
    robot: String,
    status: String,
    bodies: usize,
    times: Vec<f64>,
    phase_of_sample: Vec<usize>,
    phases: Vec<PhaseView>,
    /// Per sample, per body: 9 rotation entries (row-major) then 3 translation entries.
    poses: Vec<Vec<f64>>,
    shapes: Vec<Shape>,
    meshes: Vec<MeshShape>,
    /// `[body, parent body]` rods for bodies without primitives or meshes.
    rods: Vec<[usize; 2]>,
    surfaces: Vec<SurfaceView>,
    contacts: Vec<String>,
    /// Per sample: `[contact, x, y, z, fx, fy, fz, active]` for every contact point (world
    /// position and force; zero force and `active = 0` while its contact is inactive).
    points: Vec<Vec<f64>>,
    /// Metres per newton for the force arrows.
    force_scale: f64,
    /// Bounding box of the motion `[min, max]`.
    bounds: [[f64; 3]; 2],
}

pub(super) fn round(v: f64) -> f64 {
    if v.is_finite() {
        (v * 1e4).round() / 1e4
    } else {
        0.0
    }
}

pub(super) fn rot9(r: &Matrix3<f64>) -> [f64; 9] {
    std::array::from_fn(|k| round(r[(k / 3, k % 3)]))
}

pub(super) fn arr3(v: &Vector3<f64>) -> [f64; 3] {
    [round(v.x), round(v.y), round(v.z)]
}

const COLOURS: [[f64; 3]; 4] = [
    [0.55, 0.62, 0.72],
    [0.80, 0.66, 0.40],
    [0.50, 0.70, 0.58],
    [0.72, 0.55, 0.62],
];

/// The model's visual primitives, each placed in its body's frame (meshes: see
/// [`visual_meshes`]). Shapes on links the model does not know (none normally) are skipped.
pub fn visual_shapes(model: &Model) -> Vec<Shape> {
    let mut out = Vec::new();
    for v in model.shapes.iter().filter(|s| s.role == ShapeRole::Visual) {
        let Some(frame) = model.frames.iter().find(|f| f.is_link && f.name == v.link) else {
            continue;
        };
        let (kind, size) = match &v.geometry {
            Geometry::Box { size } => ("box", *size),
            Geometry::Cylinder { radius, length } => ("cylinder", [*radius, *length, 0.0]),
            Geometry::Capsule { radius, length } => ("capsule", [*radius, *length, 0.0]),
            Geometry::Sphere { radius } => ("sphere", [*radius, 0.0, 0.0]),
            Geometry::Mesh { .. } => continue,
        };
        let local = frame.placement.compose(&v.origin);
        let colour = colour_of(v.rgba, frame.body);
        out.push(Shape {
            body: frame.body,
            link: v.link.clone(),
            kind: kind.into(),
            size: size.map(round),
            rot: rot9(&local.rot),
            pos: arr3(&local.trans),
            colour,
        });
    }
    out
}

pub(super) fn colour_of(rgba: Option<[f64; 4]>, body: usize) -> [f64; 3] {
    rgba.map(|c| [c[0], c[1], c[2]])
        .unwrap_or(COLOURS[body % COLOURS.len()])
}

// Why long: one pass over the samples builds every part of the page's scene (poses,
// contact points, forces, bounds) from the same kinematics.
fn scene(
    rec: &dyn Motion,
    model: &Model,
    shapes: Vec<Shape>,
    meshes: Vec<MeshShape>,
) -> Result<Scene, ReportError> {
    let nb = model.nbodies();
    let mut poses = Vec::with_capacity(rec.samples().len());
    let mut points = Vec::with_capacity(rec.samples().len());
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    let mut grow = |p: &[f64; 3]| {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    };
    let frames: Vec<usize> = rec
        .contacts()
        .iter()
        .map(|c| model.frame_id(&c.frame))
        .collect::<Result<_, _>>()?;
    for s in rec.samples() {
        if s.q.len() != model.nv() {
            return Err(ReportError::Invalid(format!(
                "viewer: a sample has {} coordinates, the model {}",
                s.q.len(),
                model.nv()
            )));
        }
        let kin = forward_kinematics(model, &s.q);
        let mut flat = Vec::with_capacity(12 * nb);
        for b in 0..nb {
            let (r, p) = (kin.rot[b].re(), kin.trans[b].re());
            flat.extend(rot9(&r));
            let p = arr3(&p);
            grow(&p);
            flat.extend(p);
        }
        poses.push(flat);
        let mut pts = Vec::new();
        for (c, (contact, &fid)) in rec.contacts().iter().zip(&frames).enumerate() {
            let (r, o) = kin.frame_pose(model, fid);
            let (r, o) = (r.re(), o.re());
            for (i, p) in contact.points.iter().enumerate() {
                let w = r * Vector3::new(p[0], p[1], p[2]) + o;
                let force = s
                    .forces
                    .iter()
                    .find(|f| f.contact == contact.name && f.point == i);
                let f = force.map(|f| f.world).unwrap_or([0.0; 3]);
                let w = arr3(&w);
                grow(&w);
                pts.push(c as f64);
                pts.extend(w);
                pts.extend(f.map(round));
                pts.push(if force.is_some() { 1.0 } else { 0.0 });
            }
        }
        points.push(pts);
    }
    if !lo[0].is_finite() {
        (lo, hi) = ([-0.5; 3], [0.5; 3]);
    }
    let mut with_shape = vec![false; nb];
    for b in shapes
        .iter()
        .map(|s| s.body)
        .chain(meshes.iter().map(|m| m.body))
    {
        with_shape[b] = true;
    }
    let rods = (1..nb)
        .filter(|&b| !with_shape[b])
        .map(|b| [b, model.parent(b)])
        .collect();
    let weight = model.total_mass() * model.gravity.norm();
    Ok(Scene {
        name: rec.name().to_string(),
        robot: rec.robot().to_string(),
        status: rec.status().to_string(),
        bodies: nb,
        times: rec.samples().iter().map(|s| s.t).collect(),
        phase_of_sample: rec.samples().iter().map(|s| s.phase).collect(),
        phases: rec
            .phases()
            .iter()
            .map(|p| PhaseView {
                name: p.name.clone(),
                start: p.start,
                duration: p.duration,
                contacts: p.contacts.clone(),
            })
            .collect(),
        poses,
        shapes,
        meshes,
        rods,
        surfaces: rec
            .surfaces()
            .iter()
            .map(|s| SurfaceView {
                name: s.name.clone(),
                rot: std::array::from_fn(|k| s.rotation[k / 3][k % 3]),
                pos: s.translation,
                extent: s.extent,
            })
            .collect(),
        contacts: rec.contacts().iter().map(|c| c.name.clone()).collect(),
        points,
        force_scale: if weight > 0.0 { 1.0 / weight } else { 0.01 },
        bounds: [lo, hi],
    })
}

fn escape_html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A viewer page and what it had to leave out.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewerPage {
    /// The self-contained HTML.
    pub html: String,
    /// Meshes skipped (see [`VisualMeshes::warnings`]).
    pub warnings: Vec<String>,
}

/// The viewer page for `rec`, drawing the model's visual primitives (see [`visual_shapes`])
/// and meshes (see [`visual_meshes`]).
pub fn viewer_page(
    rec: &dyn Motion,
    model: &Model,
    search: &MeshSearch,
) -> Result<ViewerPage, ReportError> {
    let meshes = visual_meshes(model, search);
    let scene = scene(rec, model, visual_shapes(model), meshes.meshes)?;
    let json =
        serde_json::to_string(&scene).map_err(|e| ReportError::Invalid(format!("viewer: {e}")))?;
    // Inside <script>, "</" could close the element.
    let json = json.replace("</", "<\\/");
    let title = escape_html(&format!("{} ({})", rec.name(), rec.robot()));
    Ok(ViewerPage {
        html: TEMPLATE
            .replace(TITLE_MARK, &title)
            .replacen(DATA_MARK, &json, 1),
        warnings: meshes.warnings,
    })
}

/// Writes `viewer.html` for `rec` to `path` (atomically); returns the mesh warnings.
pub fn write_viewer(
    path: &Path,
    rec: &dyn Motion,
    model: &Model,
    search: &MeshSearch,
) -> Result<Vec<String>, ReportError> {
    let page = viewer_page(rec, model, search)?;
    write_atomic(path, page.html.as_bytes())?;
    Ok(page.warnings)
}
