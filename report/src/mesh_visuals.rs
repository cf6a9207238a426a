//! The model's mesh visuals as the viewer embeds them: each file found ([`MeshSearch`]),
//! read once, decimated to the page's budget ([`super::mesh`]), scaled and placed in its
//! body's frame; a mesh that cannot be found or read becomes a warning.

use super::mesh::{budget_per_mesh, decimate, read_mesh, TriMesh};
use super::mesh_search::{package_parts, MeshSearch};
use super::viewer::{arr3, colour_of, rot9, round};
use mcmotion_core::model::{Geometry, ShapeRole};
use mcmotion_core::Model;
use serde::Serialize;
use std::collections::HashMap;
use std::path::PathBuf;

/// A mesh visual fixed to a body, decimated and scaled, ready for the page.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MeshShape {
    /// Body index.
    pub body: usize,
    /// URDF link the mesh belongs to.
    pub link: String,
    /// Rotation mesh -> body, row-major.
    pub rot: [f64; 9],
    /// Mesh origin in the body frame (m).
    pub pos: [f64; 3],
    /// RGB colour in 0..1.
    pub colour: [f64; 3],
    /// Vertex coordinates in the mesh frame, scale applied (m), flat `x, y, z, x, ...`.
    pub verts: Vec<f64>,
    /// Triangles as vertex indices, flat.
    pub tris: Vec<u32>,
}

/// The model's mesh visuals that could be read, and a warning for each that could not.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VisualMeshes {
    /// The meshes, within the page's triangle budget (see [`super::mesh`]).
    pub meshes: Vec<MeshShape>,
    /// One line per skipped mesh: link, file name and why.
    pub warnings: Vec<String>,
}

/// The model's mesh visuals, resolved through `search` (relative to the URDF in
/// `model.source`), each file read once, decimated to [`budget_per_mesh`] of the number of
/// mesh visuals, scaled and placed in its body's frame.
pub fn visual_meshes(model: &Model, search: &MeshSearch) -> VisualMeshes {
    let mesh_visuals: Vec<_> = model
        .shapes
        .iter()
        .filter(|s| s.role == ShapeRole::Visual)
        .filter_map(|s| match &s.geometry {
            Geometry::Mesh { filename, scale } => Some((s, filename, scale)),
            _ => None,
        })
        .collect();
    let budget = budget_per_mesh(mesh_visuals.len());
    let urdf = model.source.path.as_deref();
    let mut cache: HashMap<PathBuf, Result<TriMesh, String>> = HashMap::new();
    let mut out = VisualMeshes::default();
    // Meshes whose file was not found: (package, link, where it was looked for).
    let mut unresolved: Vec<(Option<&str>, String, String)> = Vec::new();
    for (v, filename, scale) in mesh_visuals {
        let Some(frame) = model.frames.iter().find(|f| f.is_link && f.name == v.link) else {
            continue;
        };
        let path = match search.resolve(filename, urdf) {
            Ok(path) => path,
            Err(e) => {
                unresolved.push((
                    package_parts(filename).map(|(pkg, _)| pkg),
                    v.link.clone(),
                    e,
                ));
                continue;
            }
        };
        let mesh = cache
            .entry(path.clone())
            .or_insert_with(|| read_mesh(&path).map(|m| decimate(&m, budget)))
            .clone();
        let mesh = match mesh {
            Ok(m) => m,
            Err(e) => {
                out.warnings
                    .push(format!("viewer: link `{}`: mesh skipped: {e}", v.link));
                continue;
            }
        };
        let local = frame.placement.compose(&v.origin);
        out.meshes.push(MeshShape {
            body: frame.body,
            link: v.link.clone(),
            rot: rot9(&local.rot),
            pos: arr3(&local.trans),
            colour: colour_of(v.rgba, frame.body),
            verts: mesh
                .vertices
                .iter()
                .flat_map(|p| [0, 1, 2].map(|k| round(p[k] * scale[k])))
                .collect(),
            tris: mesh.triangles.iter().flatten().copied().collect(),
        });
    }
    out.warnings.extend(miss_warnings(&unresolved));
    out
}

/// Links named in full in a warning that groups a package's missing meshes.
const NAMED_LINKS: usize = 4;

/// One warning per mesh file not found, except that those of one package (a robot whose mesh
/// package is not installed) make one warning between them, with the first one's search.
fn miss_warnings(unresolved: &[(Option<&str>, String, String)]) -> Vec<String> {
    // By package, in order of first appearance; names that are not `package://` alone.
    let mut groups: Vec<Vec<&(Option<&str>, String, String)>> = Vec::new();
    for miss in unresolved {
        match groups
            .iter_mut()
            .find(|g| miss.0.is_some() && g[0].0 == miss.0)
        {
            Some(g) => g.push(miss),
            None => groups.push(vec![miss]),
        }
    }
    groups
        .into_iter()
        .map(|group| match (group[0].0, group.len()) {
            (Some(p), n) if n > 1 => {
                let links: Vec<&str> = group.iter().map(|m| m.1.as_str()).collect();
                let named = links[..n.min(NAMED_LINKS)].join("`, `");
                let tail = match n.saturating_sub(NAMED_LINKS) {
                    0 => String::new(),
                    more => format!(" and {more} more"),
                };
                format!(
                    "viewer: {n} meshes of package `{p}` not found (links `{named}`{tail}), drawn as rods; set ROS_PACKAGE_PATH to the folder that holds `{p}` (the first: {})",
                    group[0].2
                )
            }
            _ => format!("viewer: link `{}`: mesh skipped: {}", group[0].1, group[0].2),
        })
        .collect()
}
