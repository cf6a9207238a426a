//! What the URDF reader accepts with a warning is shown with the problem: TIAGo's antenna
//! links have inertias that are not positive semi-definite (example-robot-data 6.0.0).

use mcmotion::problem::{Duration, Phase, Problem};
use mcmotion_core::{BaseKind, Model};
use std::path::PathBuf;

#[test]
fn the_problem_summary_names_every_urdf_warning() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/data/robots/tiago/tiago_no_hand.urdf");
    let model = Model::from_urdf_file(path, BaseKind::Fixed).unwrap();
    assert_eq!(model.source.warnings.len(), 2);
    let mut p = Problem::new(model);
    p.named("tiago_hold")
        .phase(Phase::new("hold", Duration::Fixed(1.0), 2, &[]));
    let s = mcmotion::summary::problem_summary(&p).unwrap();
    let lines: Vec<&str> = s
        .lines()
        .filter(|l| l.starts_with("URDF warning: "))
        .collect();
    assert_eq!(lines.len(), 2, "{s}");
    for (line, link) in lines
        .iter()
        .zip(["base_antenna_left_link", "base_antenna_right_link"])
    {
        assert!(line.contains("tiago_no_hand.urdf:"), "{line}");
        assert!(line.contains(&format!("link `{link}`")), "{line}");
    }
}
