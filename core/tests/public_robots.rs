//! Loads every URDF under `$MCMOTION_PUBLIC_ROBOTS` (searched recursively) with both base
//! kinds and prints `file | fixed | free-flyer` as a table. Opt-in: run
//! `tests/public_robots.sh`, which installs example-robot-data and sets the variable.
//!
//! A robot that is rejected is reported, not a failure (that is what the table records); the
//! test fails if no URDF is found, if the loader panics, or if a loaded model has a
//! non-finite number.

use mcmotion_core::{BaseKind, Model};
use std::path::{Path, PathBuf};

fn urdfs(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            urdfs(&path, out);
        } else if path.extension().is_some_and(|e| e == "urdf") {
            out.push(path);
        }
    }
}

fn finite(model: &Model) -> bool {
    let inertia_ok = |i: &mcmotion_core::Inertia| {
        i.mass.is_finite()
            && i.com.iter().all(|x| x.is_finite())
            && i.rot.iter().all(|x| x.is_finite())
    };
    inertia_ok(&model.root_inertia)
        && model.joints.iter().all(|j| {
            inertia_ok(&j.inertia)
                && j.placement.trans.iter().all(|x| x.is_finite())
                && j.placement.rot.iter().all(|x| x.is_finite())
        })
        && model.frames.iter().all(|f| {
            f.placement.trans.iter().all(|x| x.is_finite())
                && f.placement.rot.iter().all(|x| x.is_finite())
        })
}

fn outcome(path: &Path, base: BaseKind) -> String {
    match std::panic::catch_unwind(|| Model::from_urdf_file(path, base)) {
        Err(_) => "PANIC".to_string(),
        Ok(Ok(model)) if !finite(&model) => "NON-FINITE".to_string(),
        Ok(Ok(model)) => format!("ok ({} dof)", model.nv()),
        Ok(Err(e)) => e.to_string().replace('|', "\\|"),
    }
}

#[test]
#[ignore = "needs MCMOTION_PUBLIC_ROBOTS=<dir>; run tests/public_robots.sh"]
fn public_robots_load() {
    let dir = std::env::var("MCMOTION_PUBLIC_ROBOTS")
        .expect("set MCMOTION_PUBLIC_ROBOTS to a directory of URDFs (see tests/public_robots.sh)");
    let mut files = Vec::new();
    urdfs(Path::new(&dir), &mut files);
    files.sort();
    assert!(!files.is_empty(), "no .urdf file under {dir}");
    println!("| URDF | fixed base | free-flyer base |");
    println!("|---|---|---|");
    let mut broken = Vec::new();
    let mut loaded = 0;
    for path in &files {
        let name = path
            .strip_prefix(&dir)
            .unwrap_or(path)
            .display()
            .to_string();
        let fixed = outcome(path, BaseKind::Fixed);
        let free = outcome(path, BaseKind::FreeFlyer);
        if fixed.starts_with("ok") {
            loaded += 1;
        }
        for o in [&fixed, &free] {
            if o == "PANIC" || o == "NON-FINITE" {
                broken.push(format!("{name}: {o}"));
            }
        }
        // The error text names the path; the table's first column already does.
        let path_text = path.display().to_string();
        let short = |o: String| o.replace(&format!("{path_text}:"), "line ");
        println!("| {name} | {} | {} |", short(fixed), short(free));
    }
    println!("{loaded} of {} load", files.len());
    assert!(broken.is_empty(), "{broken:?}");
}
