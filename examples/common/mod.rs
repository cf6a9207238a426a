//! Shared pieces of the paper examples: the HRP-2-class humanoid, its standing posture, the
//! specs (in the DSL), the solve-and-report routine. The test suite includes this file too
//! (`dsl/tests/example_specs.rs`), so every spec is built and briefly solved by the tests.
#![allow(dead_code)]

use mcmotion::output::write_results;
use mcmotion::problem::Problem;
use mcmotion::report;
use mcmotion::solve::{solve, Solution, SolveSettings};
use mcmotion_core::dynamics::forward_kinematics;
use mcmotion_core::{BaseKind, Model};
use std::path::{Path, PathBuf};

/// Repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The HRP-2-class humanoid (`examples/robots/hrp2c.urdf`, 36 dofs with the free-flyer).
pub fn hrp2c() -> Model {
    Model::from_urdf_file(
        root().join("examples/robots/hrp2c.urdf"),
        BaseKind::FreeFlyer,
    )
    .expect("hrp2c.urdf")
}

/// Standing with knees slightly bent, arms a little apart, soles flat on z = 0.
pub fn standing(m: &Model) -> Vec<f64> {
    let mut q = vec![0.0; m.nv()];
    let mut set = |name: &str, v: f64| q[m.dof_id(name).expect("dof")] = v;
    for leg in ["LLEG", "RLEG"] {
        set(&format!("{leg}_JOINT2"), -0.35);
        set(&format!("{leg}_JOINT3"), 0.7);
        set(&format!("{leg}_JOINT4"), -0.35);
    }
    set("LARM_JOINT1", 0.15);
    set("RARM_JOINT1", -0.15);
    set("LARM_JOINT3", -0.3);
    set("RARM_JOINT3", -0.3);
    let z = frame(m, &q, "l_sole")[2];
    q[2] = -z;
    q
}

/// World position of a frame at posture `q`.
pub fn frame(m: &Model, q: &[f64], name: &str) -> [f64; 3] {
    let kin = forward_kinematics(m, q);
    let p = kin.frame_pose(m, m.frame_id(name).expect("frame")).1.re();
    [p.x, p.y, p.z]
}

/// Solves with progress lines (unless `--quiet`), prints the result table, writes
/// `out/<name>/`, and returns the solution.
pub fn run(p: &Problem, name: &str) -> Solution {
    let quiet = std::env::args().any(|a| a == "--quiet");
    let settings = SolveSettings {
        progress: !quiet,
        ..SolveSettings::default()
    };
    let sol = match solve(p, &settings) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{name}: {e}");
            std::process::exit(2);
        }
    };
    print_table(name, &sol);
    let dir = root().join("out").join(name);
    if let Err(e) = write_all(&dir, &sol) {
        eprintln!("{name}: {e}");
        std::process::exit(3);
    }
    println!(
        "results written to {} (motion.json, trajectory.csv, *.svg, viewer.html)",
        display(&dir)
    );
    sol
}

/// `motion.json`, `trajectory.csv`, the four plots and `viewer.html`.
fn write_all(dir: &Path, sol: &Solution) -> Result<(), mcmotion::problem::ProblemError> {
    let rec = write_results(dir, sol, 0.01)?;
    let r = &sol.transcription.resolved;
    report::write_plots(dir, &rec, &r.model, report::fz_bounds(r))?;
    let urdf = root().join("examples/robots/hrp2c.urdf");
    report::write_viewer(&dir.join("viewer.html"), &rec, &r.model, Some(&urdf))
}

fn display(p: &Path) -> String {
    p.canonicalize()
        .unwrap_or_else(|_| p.to_path_buf())
        .display()
        .to_string()
}

/// The result table every example prints.
pub fn print_table(name: &str, sol: &Solution) {
    let t = &sol.transcription;
    println!("\n== {name} ==");
    println!(
        "variables {}  constraints {}  jacobian non-zeros {}  intervals {}",
        t.layout.n,
        t.plan.m,
        t.plan.nnz,
        t.plan.intervals.len()
    );
    println!(
        "ipopt: {:?} after {} iterations, {:.1} s, objective {:.6}",
        sol.status, sol.iterations, sol.solve_time, sol.objective
    );
    for (j, ph) in sol.trajectory.phases.iter().enumerate() {
        println!(
            "phase {:10} starts {:6.3} s  lasts {:6.3} s",
            t.resolved.phases[j].name, ph.start, ph.duration
        );
    }
    for f in &sol.floating {
        println!(
            "floating {} {} = {:.4} (bounds {} .. {})",
            f.contact, f.component, f.value, f.lower, f.upper
        );
    }
    println!(
        "verifier ({} samples per interval): worst violation per family (<= 0 holds):",
        sol.report.samples_per_interval
    );
    for f in &sol.report.families {
        let at =
            f.at.as_ref()
                .map(|w| format!(" at {} t={:.3}s {}", w.phase, w.t, w.item))
                .unwrap_or_default();
        println!("  {:24} {:>12.3e}{at}", f.family, f.worst);
    }
    for d in &sol.report.drift {
        println!(
            "  drift {:10} in {:10} {:8.3} mm",
            d.contact, d.phase, d.max_mm
        );
    }
    if !sol.worst_rows.is_empty() {
        println!("worst violated rows at the returned point:");
        for v in &sol.worst_rows {
            println!("  {:.3e}  {}", v.amount, v.what);
        }
    }
}

/// The `table_lean` spec (paper experiment 1) in the DSL.
pub fn table_lean() -> Problem {
    let m = hrp2c();
    // Standing with bent knees; the feet stay where they stand.
    let q0 = standing(&m);
    let [lx, ly, _] = frame(&m, &q0, "l_sole");
    let [rx, ry, _] = frame(&m, &q0, "r_sole");
    let z0 = q0[2];
    mcmotion::motion! {
        name "table_lean";
        robot "../examples/robots/hrp2c.urdf" with free_flyer;
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        surface desk at (0.55, 0.1, 0.75) friction 0.6 extent (0.5, 0.8, 0.75);
        contact left_foot: l_sole on ground, points rectangle(0.23, 0.14), at ({lx}, {ly}, 0.0);
        contact right_foot: r_sole on ground, points rectangle(0.23, 0.14), at ({rx}, {ry}, 0.0);
        contact left_hand: l_hand_tip on desk, points rectangle(0.05, 0.04),
            x free(-0.2..0.05), y free(-0.1..0.3), yaw free(-1.0..1.0);
        phase reach: 0.8..2.5 s, 5 intervals, contacts [left_foot, right_foot];
        phase lean: 0.8..2.5 s, 5 intervals, contacts [left_foot, right_foot, left_hand];
        constraint rest at start of reach;
        constraint rest at end of lean;
        constraint frame r_hand_tip at end of lean = (0.75, -0.2, 0.85);
        cost { time: 5.0, torque: 1e-2, jerk: 1e-6 };
        initial posture {
            base_z: {z0},
            LLEG_JOINT2: -0.35, LLEG_JOINT3: 0.7, LLEG_JOINT4: -0.35,
            RLEG_JOINT2: -0.35, RLEG_JOINT3: 0.7, RLEG_JOINT4: -0.35,
            LARM_JOINT1: 0.15, RARM_JOINT1: -0.15, LARM_JOINT3: -0.3, RARM_JOINT3: -0.3,
        };
    }
}
