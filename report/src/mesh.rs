//! Triangle meshes for the viewer: STL (binary and ASCII) and OBJ reading, Collada through
//! the mesh-loader crate (what the Rust URDF viewer urdf-viz reads it with: node transforms
//! and the document's `<unit>` applied, `<triangles>`, `<polylist>` and `<polygons>`), and
//! decimation by vertex clustering so a page stays small and a 2D canvas can draw it every
//! frame.
//!
//! Budget: at most [`MESH_TRIANGLES`] triangles per mesh and [`PAGE_TRIANGLES`] per page
//! (the page's share is split evenly over its meshes, at least [`MIN_MESH_TRIANGLES`] each).
//! About 60 bytes of JSON per triangle: a full page of meshes adds well under 1 MB.

use std::collections::{HashMap, HashSet};
use std::path::Path;

/// Most triangles kept of one mesh.
pub const MESH_TRIANGLES: usize = 1500;
/// Most triangles kept over all meshes of a page (unless more than
/// `PAGE_TRIANGLES / MIN_MESH_TRIANGLES` meshes each get their minimum).
pub const PAGE_TRIANGLES: usize = 12_000;
/// Fewest triangles a mesh is allowed when the page budget is shared out.
pub const MIN_MESH_TRIANGLES: usize = 24;

/// The triangle budget of each of `meshes` meshes on one page.
pub fn budget_per_mesh(meshes: usize) -> usize {
    (PAGE_TRIANGLES / meshes.max(1)).clamp(MIN_MESH_TRIANGLES, MESH_TRIANGLES)
}

/// An indexed triangle mesh.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions.
    pub vertices: Vec<[f64; 3]>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
}

/// Merges vertices at exactly the same position (STL repeats them per triangle).
#[derive(Default)]
struct Welder {
    index: HashMap<[u64; 3], u32>,
    mesh: TriMesh,
}

impl Welder {
    fn vertex(&mut self, p: [f64; 3]) -> u32 {
        let key = p.map(|c| (c + 0.0).to_bits());
        let next = self.mesh.vertices.len() as u32;
        *self.index.entry(key).or_insert_with(|| {
            self.mesh.vertices.push(p);
            next
        })
    }
    /// Adds a polygon as a triangle fan, dropping degenerate triangles.
    fn polygon(&mut self, pts: &[[f64; 3]]) {
        if pts.iter().flatten().any(|c| !c.is_finite()) {
            return;
        }
        let ids: Vec<u32> = pts.iter().map(|p| self.vertex(*p)).collect();
        for k in 1..ids.len().saturating_sub(1) {
            let t = [ids[0], ids[k], ids[k + 1]];
            if t[0] != t[1] && t[1] != t[2] && t[0] != t[2] {
                self.mesh.triangles.push(t);
            }
        }
    }
}

/// Reads an `.stl`, `.obj` or `.dae` file (by its extension, any case).
pub fn read_mesh(path: &Path) -> Result<TriMesh, String> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mesh = match ext.as_str() {
        "stl" => parse_stl(&bytes),
        "obj" => parse_obj(&String::from_utf8_lossy(&bytes)),
        "dae" => parse_collada(&bytes, path),
        _ => Err(format!(
            "unsupported format `.{ext}` (STL, OBJ and Collada are read)"
        )),
    }
    .map_err(|e| format!("{}: {e}", path.display()))?;
    if mesh.triangles.is_empty() {
        return Err(format!("{}: no triangles", path.display()));
    }
    Ok(mesh)
}

/// Parses a Collada document (`path` resolves the files it names): every geometry its scene
/// instances, placed by its nodes' transforms, in metres by its `<unit>`, welded into one
/// mesh. `<up_axis>` is kept as written, as urdf-viz shows it.
///
/// mesh-loader (0.1.13) scales the vertices by `<unit>` but not its nodes' translations, so
/// a file in centimetres with a `<translate>` comes out with the offset a hundred times too
/// far; the unit is taken out of the document here and applied to the placed vertices.
pub fn parse_collada(bytes: &[u8], path: &Path) -> Result<TriMesh, String> {
    let text = std::str::from_utf8(bytes).map_err(|e| format!("Collada: not UTF-8 text: {e}"))?;
    let (unit, text) = match collada_unit(text)? {
        Some((unit, value)) => (
            unit,
            format!("{}1{}", &text[..value.start], &text[value.end..]),
        ),
        None => (1.0, text.to_string()),
    };
    let scene = mesh_loader::Loader::default()
        .load_collada_from_slice(text.as_bytes(), path)
        .map_err(|e| format!("Collada: {e}"))?;
    let mut w = Welder::default();
    for m in &scene.meshes {
        for face in &m.faces {
            let pts: Option<Vec<[f64; 3]>> = face
                .iter()
                .map(|&i| {
                    m.vertices
                        .get(i as usize)
                        .map(|v| v.map(|c| f64::from(c) * unit))
                })
                .collect();
            let pts = pts.ok_or_else(|| {
                format!(
                    "Collada: mesh `{}`: a face index beyond its vertices",
                    m.name
                )
            })?;
            w.polygon(&pts);
        }
    }
    Ok(w.mesh)
}

/// The document's `<asset><unit meter>` (metres per unit) and where its value is written.
fn collada_unit(text: &str) -> Result<Option<(f64, std::ops::Range<usize>)>, String> {
    let doc = roxmltree::Document::parse(text).map_err(|e| format!("Collada: {e}"))?;
    let unit = (doc.root_element().children())
        .find(|n| n.has_tag_name("asset"))
        .and_then(|a| a.children().find(|n| n.has_tag_name("unit")))
        .and_then(|u| u.attributes().find(|a| a.name() == "meter"));
    let Some(attr) = unit else {
        return Ok(None);
    };
    match attr.value().trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(Some((v, attr.range_value()))),
        _ => Err(format!(
            "Collada: <unit meter=\"{}\"> is not a positive length",
            attr.value()
        )),
    }
}

/// Parses a binary or an ASCII STL. Binary is recognised by its exact size (84 + 50 bytes
/// per triangle), since binary files may start with `solid` too.
pub fn parse_stl(bytes: &[u8]) -> Result<TriMesh, String> {
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if n.checked_mul(50).and_then(|b| b.checked_add(84)) == Some(bytes.len()) {
            return Ok(stl_binary(&bytes[84..]));
        }
    }
    let text = String::from_utf8_lossy(bytes);
    if text.trim_start().starts_with("solid") {
        return stl_ascii(&text);
    }
    Err("neither a binary STL (size does not match its triangle count) nor an ASCII one".into())
}

fn stl_binary(body: &[u8]) -> TriMesh {
    let mut w = Welder::default();
    for rec in body.chunks_exact(50) {
        let f = |k: usize| {
            let o = 12 + 4 * k;
            f32::from_le_bytes([rec[o], rec[o + 1], rec[o + 2], rec[o + 3]]) as f64
        };
        let v: Vec<[f64; 3]> = (0..3)
            .map(|i| [f(3 * i), f(3 * i + 1), f(3 * i + 2)])
            .collect();
        w.polygon(&v);
    }
    w.mesh
}

fn stl_ascii(text: &str) -> Result<TriMesh, String> {
    let mut w = Welder::default();
    let mut facet: Vec<[f64; 3]> = Vec::new();
    let mut tokens = text.split_whitespace();
    while let Some(t) = tokens.next() {
        match t {
            "facet" => facet.clear(),
            "vertex" => {
                let mut p = [0.0; 3];
                for c in &mut p {
                    *c = tokens
                        .next()
                        .and_then(|s| s.parse().ok())
                        .ok_or("ASCII STL: `vertex` needs three numbers")?;
                }
                facet.push(p);
            }
            "endfacet" => w.polygon(&facet),
            _ => {}
        }
    }
    Ok(w.mesh)
}

/// Parses the `v` and `f` lines of a Wavefront OBJ (1-based or negative indices, polygons
/// fanned into triangles); everything else (normals, textures, groups) is ignored.
pub fn parse_obj(text: &str) -> Result<TriMesh, String> {
    let mut verts: Vec<[f64; 3]> = Vec::new();
    let mut w = Welder::default();
    for (line_no, line) in text.lines().enumerate() {
        let mut it = line.split_whitespace();
        let bad = |what: &str| format!("OBJ line {}: {what}", line_no + 1);
        match it.next() {
            Some("v") => {
                let mut p = [0.0; 3];
                for c in &mut p {
                    *c = it
                        .next()
                        .and_then(|s| s.parse().ok())
                        .ok_or_else(|| bad("`v` needs three numbers"))?;
                }
                verts.push(p);
            }
            Some("f") => {
                let mut poly = Vec::new();
                for tok in it {
                    let i: i64 = tok
                        .split('/')
                        .next()
                        .and_then(|s| s.parse().ok())
                        .ok_or_else(|| bad("bad face index"))?;
                    let at = if i < 0 { verts.len() as i64 + i } else { i - 1 };
                    let p = usize::try_from(at)
                        .ok()
                        .and_then(|k| verts.get(k))
                        .ok_or_else(|| bad("face index out of range"))?;
                    poly.push(*p);
                }
                w.polygon(&poly);
            }
            _ => {}
        }
    }
    Ok(w.mesh)
}

/// At most `budget` triangles of `mesh`: unchanged when it has no more, else vertices
/// clustered on ever coarser grids (each cluster becomes its mean vertex; collapsed and
/// repeated triangles dropped) until the count fits. Deterministic.
pub fn decimate(mesh: &TriMesh, budget: usize) -> TriMesh {
    if mesh.triangles.len() <= budget {
        return mesh.clone();
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in &mesh.vertices {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let extent = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    // A surface crosses about n^2 cells of an n^3 grid, each giving ~2 triangles.
    let mut n = ((budget as f64 / 2.0).sqrt() * 1.5).ceil().max(1.0) as usize;
    loop {
        let out = cluster(mesh, lo, extent / n as f64, n);
        if out.triangles.len() <= budget || n == 1 {
            return out;
        }
        n = (n * 4 / 5).min(n - 1).max(1);
    }
}

fn cluster(mesh: &TriMesh, lo: [f64; 3], cell: f64, n: usize) -> TriMesh {
    let key = |p: &[f64; 3]| -> [usize; 3] {
        std::array::from_fn(|k| {
            if cell > 0.0 {
                (((p[k] - lo[k]) / cell).floor().max(0.0) as usize).min(n - 1)
            } else {
                0
            }
        })
    };
    let mut ids: HashMap<[usize; 3], u32> = HashMap::new();
    let mut sums: Vec<([f64; 3], f64)> = Vec::new();
    let map: Vec<u32> = mesh
        .vertices
        .iter()
        .map(|p| {
            let id = *ids.entry(key(p)).or_insert_with(|| {
                sums.push(([0.0; 3], 0.0));
                sums.len() as u32 - 1
            });
            let s = &mut sums[id as usize];
            for (acc, c) in s.0.iter_mut().zip(p) {
                *acc += c;
            }
            s.1 += 1.0;
            id
        })
        .collect();
    let mut seen = HashSet::new();
    let mut triangles = Vec::new();
    for t in &mesh.triangles {
        let t = t.map(|i| map[i as usize]);
        if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
            continue;
        }
        let mut sorted = t;
        sorted.sort_unstable();
        if seen.insert(sorted) {
            triangles.push(t);
        }
    }
    TriMesh {
        vertices: sums.iter().map(|(s, c)| s.map(|v| v / c)).collect(),
        triangles,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A UV sphere of radius 1 with `n` rings and `2n` segments, as an OBJ text.
    fn sphere_obj(n: usize) -> String {
        let mut s = String::from("v 0 0 1\nv 0 0 -1\n");
        for i in 1..n {
            let th = std::f64::consts::PI * i as f64 / n as f64;
            for j in 0..2 * n {
                let ph = std::f64::consts::PI * j as f64 / n as f64;
                s += &format!(
                    "v {} {} {}\n",
                    th.sin() * ph.cos(),
                    th.sin() * ph.sin(),
                    th.cos()
                );
            }
        }
        let at = |i: usize, j: usize| 3 + (i - 1) * 2 * n + j % (2 * n);
        for j in 0..2 * n {
            s += &format!("f 1 {} {}\n", at(1, j), at(1, j + 1));
            s += &format!("f 2 {} {}\n", at(n - 1, j + 1), at(n - 1, j));
            for i in 1..n - 1 {
                s += &format!(
                    "f {} {} {} {}\n",
                    at(i, j),
                    at(i + 1, j),
                    at(i + 1, j + 1),
                    at(i, j + 1)
                );
            }
        }
        s
    }

    #[test]
    fn obj_quads_are_fanned_and_indices_checked() {
        let m = parse_obj(&sphere_obj(8)).unwrap();
        assert_eq!(m.vertices.len(), 2 + 7 * 16);
        assert_eq!(m.triangles.len(), 2 * 16 + 2 * 6 * 16);
        assert!(parse_obj("v 0 0 0\nf 1 2 3\n").is_err());
        let neg = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n").unwrap();
        assert_eq!(neg.triangles, [[0, 1, 2]]);
    }

    #[test]
    fn decimation_meets_the_budget_and_keeps_the_shape() {
        let m = parse_obj(&sphere_obj(60)).unwrap();
        assert!(m.triangles.len() > 7000);
        let d = decimate(&m, 500);
        assert!(d.triangles.len() <= 500, "{}", d.triangles.len());
        assert!(d.triangles.len() > 100, "{}", d.triangles.len());
        for p in &d.vertices {
            let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            assert!((0.8..=1.0 + 1e-9).contains(&r), "vertex at radius {r}");
        }
        assert_eq!(decimate(&m, 500), d, "deterministic");
        assert_eq!(decimate(&d, 500), d, "a mesh within budget is kept");
    }

    #[test]
    fn stl_binary_and_ascii_give_the_same_welded_mesh() {
        let tris = [
            [[0.0f32, 0., 0.], [1., 0., 0.], [0., 1., 0.]],
            [[1., 0., 0.], [1., 1., 0.], [0., 1., 0.]],
        ];
        // A binary header may start with "solid" as well.
        let mut bin = b"solid but binary".to_vec();
        bin.resize(80, 0);
        bin.extend(2u32.to_le_bytes());
        let mut ascii = String::from("solid sq\n");
        for t in &tris {
            bin.extend([0u8; 12]);
            ascii += "facet normal 0 0 1\nouter loop\n";
            for v in t {
                for c in v {
                    bin.extend(c.to_le_bytes());
                }
                ascii += &format!("vertex {} {} {}\n", v[0], v[1], v[2]);
            }
            bin.extend([0u8; 2]);
            ascii += "endloop\nendfacet\n";
        }
        ascii += "endsolid sq\n";
        let a = parse_stl(&bin).unwrap();
        assert_eq!(a.vertices.len(), 4);
        assert_eq!(a.triangles.len(), 2);
        assert_eq!(parse_stl(ascii.as_bytes()).unwrap(), a);
        // Truncated: read as (empty) ASCII because of its header, never as binary garbage.
        assert!(parse_stl(&bin[..100]).is_ok_and(|m| m.triangles.is_empty()));
        assert!(parse_stl(&[1u8; 100]).is_err());
    }

    #[test]
    fn the_page_budget_is_shared() {
        assert_eq!(budget_per_mesh(1), MESH_TRIANGLES);
        assert_eq!(budget_per_mesh(40), PAGE_TRIANGLES / 40);
        assert_eq!(budget_per_mesh(10_000), MIN_MESH_TRIANGLES);
    }
}
