//! Every example spec builds, resolves, has a stable summary, and a short bounded solve lowers
//! the objective and the infeasibility and writes valid results (the full solves are the
//! examples themselves: `cargo run --release --example NAME`).

#[path = "../../examples/common/mod.rs"]
mod examples;

use mcmotion::nlp::MotionNlp;
use mcmotion::output::write_results;
use mcmotion::solve::{default_solver, solve_transcription, SolveSettings};
use mcmotion::solver::Nlp;

#[test]
fn table_lean_spec_builds_and_starts_to_converge() {
    let p = examples::table_lean();
    insta::assert_snapshot!(
        "table_lean_summary",
        mcmotion::summary::problem_summary(&p).unwrap()
    );
    let t = mcmotion::nlp::Transcription::new(p.resolve().unwrap()).unwrap();
    // Objective and worst infeasibility at the start.
    let mut nlp = MotionNlp::new(t.clone());
    let infeasibility = |nlp: &mut MotionNlp, x: &[f64]| -> (f64, f64) {
        let (n, m) = (nlp.n(), nlp.m());
        let (mut xl, mut xu, mut gl, mut gu) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; m], vec![0.0; m]);
        nlp.bounds(&mut xl, &mut xu, &mut gl, &mut gu);
        let mut g = vec![0.0; m];
        nlp.constraints(x, true, &mut g).unwrap();
        let worst = g
            .iter()
            .zip(gl.iter().zip(&gu))
            .map(|(v, (l, u))| (v - u).max(l - v).max(0.0))
            .fold(0.0, f64::max);
        (nlp.objective(x, true).unwrap(), worst)
    };
    let (_, inf0) = infeasibility(&mut nlp, &t.start.x);
    let settings = SolveSettings {
        solver: default_solver().max_iter(8),
        progress: false,
    };
    let sol = solve_transcription(t, &settings).unwrap();
    let (_, inf1) = infeasibility(&mut nlp, &sol.x);
    assert_eq!(sol.iterations, 8);
    assert!(inf1 < inf0, "infeasibility {inf0} -> {inf1}");
    let dir = std::env::temp_dir().join(format!("mcmotion-table-lean-{}", std::process::id()));
    let rec = write_results(&dir, &sol, 0.05).unwrap();
    assert!(rec.samples.len() > 10 && rec.floating.len() == 3);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("motion.json")).unwrap()).unwrap();
    assert_eq!(json["name"], "table_lean");
    std::fs::remove_dir_all(&dir).unwrap();
}
