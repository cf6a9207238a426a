//! The viewer's meshes: `package://`, relative and `file://` names resolved by the stated
//! rules through an explicit search path, STL, OBJ and Collada read, scale and budget
//! applied, a missing mesh reported and its body drawn as a rod.

use crate::common;

use mcmotion::report::mesh::{budget_per_mesh, MESH_TRIANGLES};
use mcmotion::report::viewer::{viewer_page, visual_meshes};
use mcmotion::report::MeshSearch;
use mcmotion_core::{BaseKind, Model};
use std::path::{Path, PathBuf};

fn search() -> MeshSearch {
    MeshSearch::new(vec![common::mesh_robot_dir().join("share")])
}

fn urdf() -> std::path::PathBuf {
    common::mesh_robot_dir().join("mesh_robot_description/urdf/mesh_robot.urdf")
}

#[test]
fn names_resolve_by_the_stated_rules() {
    let dir = common::mesh_robot_dir().canonicalize().unwrap();
    let desc = dir.join("mesh_robot_description");
    let u = urdf();
    let s = search();
    // An ancestor of the URDF named like the package.
    assert_eq!(
        s.resolve("package://mesh_robot_description/meshes/base.stl", Some(&u)),
        Ok(desc.join("meshes/base.stl"))
    );
    // Only through the search path.
    assert_eq!(
        s.resolve("package://mesh_parts/forearm.stl", Some(&u)),
        Ok(dir.join("share/mesh_parts/forearm.stl"))
    );
    let none = MeshSearch::new(Vec::new());
    let err = none
        .resolve("package://mesh_parts/forearm.stl", Some(&u))
        .unwrap_err();
    assert!(err.contains("not found"), "{err}");
    // A search entry that is the package itself.
    let itself = MeshSearch::new(vec![dir.join("share/mesh_parts")]);
    assert_eq!(
        itself.resolve("package://mesh_parts/forearm.stl", None),
        Ok(dir.join("share/mesh_parts/forearm.stl"))
    );
    // An ancestor containing the package folder.
    let inside = Path::new(&dir).join("share/x/y.urdf");
    assert_eq!(
        none.resolve("package://mesh_parts/forearm.stl", Some(&inside)),
        Ok(dir.join("share/mesh_parts/forearm.stl"))
    );
    // Relative to the URDF's folder, with and without file://, and absolute file://.
    for name in ["../meshes/hand.obj", "file://../meshes/hand.obj"] {
        assert_eq!(
            none.resolve(name, Some(&u)),
            Ok(desc.join("urdf/../meshes/hand.obj"))
        );
    }
    let abs = format!("file://{}", desc.join("meshes/hand.obj").display());
    assert_eq!(none.resolve(&abs, None), Ok(desc.join("meshes/hand.obj")));
    assert!(none.resolve("package://nopath", Some(&u)).is_err());
}

#[test]
fn meshes_are_read_scaled_and_placed_and_a_missing_one_is_reported() {
    let model = common::mesh_robot();
    let v = visual_meshes(&model, &search());
    let links: Vec<&str> = v.meshes.iter().map(|m| m.link.as_str()).collect();
    assert_eq!(links, ["base", "upper", "forearm", "hand"]);
    assert_eq!(v.warnings.len(), 1, "{:?}", v.warnings);
    assert!(
        v.warnings[0].contains("ghost") && v.warnings[0].contains("missing.stl"),
        "{:?}",
        v.warnings
    );
    let tris = |l: &str| v.meshes.iter().find(|m| m.link == l).unwrap().tris.len() / 3;
    assert_eq!(tris("base"), 12);
    assert_eq!(tris("upper"), 96);
    assert_eq!(tris("hand"), 12, "OBJ quads fanned");
    // The unit cylinder scaled by (0.05, 0.05, 0.4).
    let upper = v.meshes.iter().find(|m| m.link == "upper").unwrap();
    let max = |k: usize| {
        upper
            .verts
            .iter()
            .skip(k)
            .step_by(3)
            .fold(f64::NEG_INFINITY, |a, &b| a.max(b))
    };
    assert!((max(0) - 0.05).abs() < 1e-6 && (max(2) - 0.4).abs() < 1e-6);
    // The base mesh sits 5 cm up in its link (its <origin>).
    let base = v.meshes.iter().find(|m| m.link == "base").unwrap();
    assert!((base.pos[2] - 0.05).abs() < 1e-9, "{:?}", base.pos);
    assert_eq!(base.colour, [0.55, 0.6, 0.7]);
    assert!(budget_per_mesh(4) <= MESH_TRIANGLES);
}

#[test]
fn the_page_embeds_the_meshes_and_draws_a_rod_for_the_body_left_bare() {
    let model = common::mesh_robot();
    let rec = common::swing_record(&model, 5);
    let page = viewer_page(&rec, &model, &search()).unwrap();
    assert_eq!(page.warnings.len(), 1);
    let start = page
        .html
        .find("id=\"motion-data\">")
        .map(|i| i + "id=\"motion-data\">".len())
        .unwrap();
    let end = start + page.html[start..].find("</script>").unwrap();
    let d: serde_json::Value = serde_json::from_str(&page.html[start..end]).unwrap();
    assert_eq!(d["meshes"].as_array().unwrap().len(), 4);
    let ghost = model
        .frames
        .iter()
        .find(|f| f.name == "ghost")
        .unwrap()
        .body;
    let rods = d["rods"].as_array().unwrap();
    assert_eq!(rods.len(), 1, "{rods:?}");
    assert_eq!(rods[0][0].as_u64(), Some(ghost as u64));
    // Without the search path the forearm is skipped too, and becomes a rod.
    let bare = viewer_page(&rec, &model, &MeshSearch::new(Vec::new())).unwrap();
    assert_eq!(bare.warnings.len(), 2, "{:?}", bare.warnings);
}

#[test]
fn the_missing_meshes_of_one_package_make_one_warning() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/missing_meshes");
    let model = Model::from_urdf_file(dir.join("missing_meshes.urdf"), BaseKind::Fixed).unwrap();
    let v = visual_meshes(&model, &MeshSearch::new(Vec::new()));
    assert!(v.meshes.is_empty());
    assert_eq!(v.warnings.len(), 1, "{:?}", v.warnings);
    let w = &v.warnings[0];
    assert!(
        w.starts_with(
            "viewer: 3 meshes of package `absent_meshes` not found (links `base`, `arm`, `hand`)"
        ),
        "{w}"
    );
    assert!(
        w.contains("ROS_PACKAGE_PATH") && w.contains("base.dae"),
        "{w}"
    );
}

#[test]
fn a_third_slash_after_package_is_the_same_package() {
    // example-robot-data's talos_full_v2.urdf writes `package:///example-robot-data/...`.
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/missing_meshes");
    let xml = std::fs::read_to_string(dir.join("missing_meshes.urdf"))
        .unwrap()
        .replace("package://", "package:///");
    assert_eq!(xml.matches("package:///").count(), 3);
    let model = Model::from_urdf_str(&xml, BaseKind::Fixed).unwrap();
    let v = visual_meshes(&model, &MeshSearch::new(Vec::new()));
    assert_eq!(v.warnings.len(), 1, "{:?}", v.warnings);
    assert!(
        v.warnings[0].starts_with("viewer: 3 meshes of package `absent_meshes` not found"),
        "{}",
        v.warnings[0]
    );
}

/// A binary STL of a UV sphere (radius 5 cm) with `4 n^2` triangles (some degenerate at the
/// poles).
fn dense_sphere_stl(n: usize) -> Vec<u8> {
    let pt = |i: usize, j: usize| {
        let th = std::f64::consts::PI * i as f64 / n as f64;
        let ph = std::f64::consts::PI * j as f64 / n as f64;
        [th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()].map(|c| (0.05 * c) as f32)
    };
    let mut tris = Vec::new();
    for i in 0..n {
        for j in 0..2 * n {
            tris.push([pt(i, j), pt(i + 1, j), pt(i + 1, j + 1)]);
            tris.push([pt(i, j), pt(i + 1, j + 1), pt(i, j + 1)]);
        }
    }
    let mut out = vec![0u8; 80];
    out.extend((tris.len() as u32).to_le_bytes());
    for t in &tris {
        out.extend([0u8; 12]);
        for c in t.iter().flatten() {
            out.extend(c.to_le_bytes());
        }
        out.extend([0u8; 2]);
    }
    out
}

#[test]
fn dense_meshes_are_decimated_to_the_page_budget() {
    use mcmotion::report::mesh::PAGE_TRIANGLES;
    let dir = std::env::temp_dir().join(format!("mcmotion_dense_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("ball.stl"), dense_sphere_stl(80)).unwrap();
    let links = 10;
    let mut urdf = String::from("<robot name=\"dense\">\n");
    for k in 0..links {
        urdf += &format!(
            "<link name=\"l{k}\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" \
             ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial><visual><geometry>\
             <mesh filename=\"ball.stl\"/></geometry></visual></link>\n"
        );
        if k > 0 {
            urdf += &format!(
                "<joint name=\"j{k}\" type=\"revolute\"><parent link=\"l{}\"/><child \
                 link=\"l{k}\"/><origin xyz=\"0 0 0.1\"/><axis xyz=\"0 1 0\"/><limit \
                 lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n",
                k - 1
            );
        }
    }
    urdf += "</robot>\n";
    std::fs::write(dir.join("dense.urdf"), urdf).unwrap();
    let model = mcmotion_core::Model::from_urdf_file(
        dir.join("dense.urdf"),
        mcmotion_core::BaseKind::Fixed,
    )
    .unwrap();
    let v = visual_meshes(&model, &MeshSearch::new(Vec::new()));
    assert!(v.warnings.is_empty(), "{:?}", v.warnings);
    assert_eq!(v.meshes.len(), links);
    let total: usize = v.meshes.iter().map(|m| m.tris.len() / 3).sum();
    assert!(total <= PAGE_TRIANGLES, "{total} triangles");
    assert!(
        total > PAGE_TRIANGLES / 2,
        "{total} triangles: over-decimated"
    );
    let rec = common::swing_record(&model, 101);
    let page = viewer_page(&rec, &model, &MeshSearch::new(Vec::new())).unwrap();
    assert!(page.html.len() < 2_000_000, "{} bytes", page.html.len());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn collada_meshes_are_read_with_their_units_nodes_and_polylists() {
    let model = common::collada_robot();
    let v = visual_meshes(&model, &MeshSearch::new(vec![]));
    assert!(v.warnings.is_empty(), "{:?}", v.warnings);
    let mesh = |l: &str| v.meshes.iter().find(|m| m.link == l).unwrap();
    let tris = |l: &str| mesh(l).tris.len() / 3;
    assert_eq!(tris("base"), 12, "the cube's <triangles>");
    assert_eq!(
        tris("arm"),
        6,
        "the pyramid's <polylist>, its square fanned"
    );
    assert_eq!(tris("tip"), 6);
    let range = |l: &str, k: usize| {
        let c: Vec<f64> = mesh(l).verts.iter().skip(k).step_by(3).copied().collect();
        let lo = c.iter().fold(f64::INFINITY, |a, &b| a.min(b));
        let hi = c.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
        (lo, hi)
    };
    let near =
        |(lo, hi): (f64, f64), (a, b): (f64, f64)| (lo - a).abs() < 1e-6 && (hi - b).abs() < 1e-6;
    // Centimetres to metres, and the node's 5 cm lift.
    assert!(
        near(range("base", 0), (-0.05, 0.05)),
        "{:?}",
        range("base", 0)
    );
    assert!(near(range("base", 2), (0.0, 0.1)), "{:?}", range("base", 2));
    // The URDF's scale on top of the file's metres.
    assert!(near(range("arm", 2), (0.0, 0.6)), "{:?}", range("arm", 2));
    assert!(near(range("tip", 2), (0.0, 0.3)), "{:?}", range("tip", 2));
    assert_eq!(mesh("base").colour, [0.55, 0.6, 0.7]);
}

#[test]
fn a_broken_collada_file_is_a_warning_naming_it() {
    let dir = std::env::temp_dir().join(format!("mcmotion_dae_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let dae = dir.join("broken.dae");
    std::fs::write(&dae, "<COLLADA><library_geometries><geometry").unwrap();
    let e = mcmotion::report::mesh::read_mesh(&dae).unwrap_err();
    assert!(e.contains("broken.dae") && e.contains("Collada"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
