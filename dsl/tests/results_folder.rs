//! The one-call results folder: the result table (`Display` of a solution), the folder
//! checked before the solve, written whole and swapped in, no temporary left behind, and
//! stale temporaries of dead processes swept.

use crate::common;

use mcmotion::output::{sweep_stale, write_atomic, OutputDir, ResultsOptions};
use mcmotion::problem::ProblemError;
use mcmotion::report::MeshSearch;
use mcmotion::solve::{default_solver, solve, SolveSettings};
use std::path::{Path, PathBuf};

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mcmotion_results_{tag}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Above Linux's largest possible pid (2^22), so never a live process.
const DEAD_PID: u32 = 4_194_400;

#[test]
fn a_solved_spec_gets_its_table_and_its_whole_folder() {
    let p = common::biped_weight_shift(2);
    let settings = SolveSettings {
        solver: default_solver().max_iter(8),
        progress: false,
    };
    let root = scratch("whole");
    let out = OutputDir::prepare(root.join("run")).expect("writable");
    let sol = solve(&p, &settings).expect("solve runs");

    let text = sol.to_string();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "== biped_weight_shift ==");
    let t = &sol.transcription;
    assert_eq!(
        lines[1],
        format!(
            "variables {}  constraints {}  jacobian non-zeros {}  intervals {}",
            t.layout.n,
            t.plan.m,
            t.plan.nnz,
            t.plan.intervals.len()
        )
    );
    assert!(lines[2].starts_with(&format!(
        "ipopt: {:?} after {} iterations",
        sol.status, sol.iterations
    )));
    // Another test's solve in this process may have held the solve lock: the table says so.
    let waited = lines[3].starts_with("waited ");
    assert_eq!(waited, sol.timing.lock_wait > 0.05, "{}", lines[3]);
    let time = lines[3 + usize::from(waited)];
    assert!(time.starts_with("time: interval jets "), "{time}");
    assert_eq!(
        lines.iter().filter(|l| l.starts_with("phase ")).count(),
        sol.trajectory.phases.len()
    );
    let verifier = lines
        .iter()
        .position(|l| l.starts_with("verifier ("))
        .unwrap();
    assert!(lines.len() > verifier + sol.report.families.len());
    assert!(!text.ends_with('\n'));
    assert!(sol.table("other").to_string().starts_with("== other ==\n"));

    std::fs::write(out.path().join("stale_from_before.txt"), "old").unwrap();
    let options = ResultsOptions {
        dt: 0.02,
        meshes: MeshSearch::new(Vec::new()),
    };
    let written = out.write_with(&sol, &options).expect("written");
    let expected = [
        "base_wrench_fz.svg",
        "contact_forces.svg",
        "friction.svg",
        "motion.json",
        "torques.svg",
        "trajectory.csv",
        "viewer.html",
    ];
    assert_eq!(
        entries(out.path()),
        expected,
        "the old file went with its run"
    );
    assert_eq!(
        entries(&root),
        ["run"],
        "nothing hidden left beside the folder"
    );
    assert_eq!(written.files.len(), expected.len());
    assert!(written.files.iter().all(|f| f.is_file()));
    assert!(written.warnings.is_empty());
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.path().join("motion.json")).unwrap()).unwrap();
    assert_eq!(
        json["samples"].as_array().unwrap().len(),
        written.record.samples.len()
    );
    // The one-call form, onto a folder that does not exist yet.
    let again = sol.write_to(root.join("nested/run2")).expect("written");
    assert_eq!(entries(&again.dir), expected);
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn an_unwritable_folder_is_refused_before_any_solve() {
    let root = scratch("unwritable");
    let file = root.join("a_file");
    std::fs::write(&file, "x").unwrap();
    for bad in [file.join("run"), file.clone()] {
        match OutputDir::prepare(&bad) {
            Err(ProblemError::Io { path, .. }) => assert!(path.contains("a_file"), "{path}"),
            other => panic!("{} accepted: {other:?}", bad.display()),
        }
    }
    let ok = OutputDir::prepare(root.join("fine")).unwrap();
    assert!(ok.path().is_dir());
    assert_eq!(entries(&root), ["a_file", "fine"], "the probe is gone");
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn a_failed_atomic_write_leaves_no_temporary() {
    let root = scratch("atomic");
    // The target is a folder with a file in it: the rename over it fails.
    std::fs::create_dir_all(root.join("motion.json/inside")).unwrap();
    assert!(write_atomic(&root.join("motion.json"), b"{}").is_err());
    assert_eq!(entries(&root), ["motion.json"]);
    // Under a regular file: nothing can be created.
    std::fs::write(root.join("f"), "x").unwrap();
    assert!(write_atomic(&root.join("f/motion.json"), b"{}").is_err());
    assert_eq!(entries(&root), ["f", "motion.json"]);
    write_atomic(&root.join("ok.csv"), b"t\n").unwrap();
    assert_eq!(std::fs::read(root.join("ok.csv")).unwrap(), b"t\n");
    assert_eq!(entries(&root), ["f", "motion.json", "ok.csv"]);
    let _ = std::fs::remove_dir_all(&root);
}

#[cfg(target_os = "linux")]
#[test]
fn stale_temporaries_of_dead_processes_are_swept() {
    let root = scratch("sweep");
    let live = format!(".motion.json~0.{}.tmp", std::process::id());
    let dead_file = format!(".motion.json~0.{DEAD_PID}.tmp");
    let dead_dir = format!(".run~3.{DEAD_PID}.tmp");
    let not_ours = format!(".notes.{DEAD_PID}.txt");
    std::fs::write(root.join(&live), "live").unwrap();
    std::fs::write(root.join(&dead_file), "dead").unwrap();
    std::fs::create_dir_all(root.join(&dead_dir).join("motion.json")).unwrap();
    std::fs::write(root.join(&not_ours), "user").unwrap();

    write_atomic(&root.join("trajectory.csv"), b"t\n").unwrap();
    let mut expected = vec![live.clone(), not_ours.clone(), "trajectory.csv".to_string()];
    expected.sort();
    assert_eq!(entries(&root), expected);

    // The folder writer sweeps the folder it swaps into.
    std::fs::create_dir_all(root.join(&dead_dir)).unwrap();
    let out = OutputDir::prepare(root.join("run")).unwrap();
    out.replace_with(|_| Ok(())).unwrap();
    expected.push("run".into());
    expected.sort();
    assert_eq!(entries(&root), expected);
    assert!(sweep_stale(&root).is_empty(), "the live one stays");
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn a_folder_replaced_by_hand_keeps_only_the_new_run() {
    let root = scratch("by_hand");
    let out = OutputDir::prepare(root.join("run")).unwrap();
    std::fs::write(out.path().join("from_the_old_run.txt"), "old").unwrap();
    out.replace_with(|d| {
        std::fs::write(d.join("new.txt"), "new").map_err(|e| ProblemError::Io {
            path: d.display().to_string(),
            reason: e.to_string(),
        })
    })
    .unwrap();
    assert_eq!(entries(out.path()), ["new.txt"]);
    assert_eq!(entries(&root), ["run"], "no hidden folder left beside it");
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn a_failed_fill_leaves_the_old_run_and_no_temporary() {
    let root = scratch("fail");
    let out = OutputDir::prepare(root.join("run")).unwrap();
    std::fs::write(out.path().join("old.txt"), "old").unwrap();
    let r: Result<(), _> = out.replace_with(|d| {
        std::fs::write(d.join("half.txt"), "half").unwrap();
        Err(ProblemError::Invalid("disk full".into()))
    });
    assert!(matches!(r, Err(ProblemError::Invalid(_))));
    assert_eq!(entries(out.path()), ["old.txt"]);
    assert_eq!(entries(&root), ["run"]);
    let _ = std::fs::remove_dir_all(&root);
}
