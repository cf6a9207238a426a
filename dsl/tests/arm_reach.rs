//! A fixed-base arm written in `motion!` as a new user would: the UR5 from rest to rest, its
//! tool at a point at the end, a torque and jerk cost, every count and option left to the
//! defaults. It is verified and proved on its first solve.

use crate::common;

use mcmotion::solve::{solve, SolveSettings};

#[test]
fn a_ur5_reach_on_the_defaults_is_verified_and_reaches_its_point() {
    let target = [0.4, 0.3, 0.5];
    let [tx, ty, tz] = target;
    let p = mcmotion::motion! {
        name "ur5_reach";
        robot "../tests/data/robots/ur5_robot.urdf" with fixed_base;
        phase go: 1.5 s, contacts [];
        constraint rest at start of go;
        constraint rest at end of go;
        constraint frame tool0 at end of go = ({tx}, {ty}, {tz});
        cost { torque: 1e-2, jerk: 1e-6 };
    };
    let settings = SolveSettings {
        progress: false,
        ..SolveSettings::default()
    };
    let sol = solve(&p, &settings).unwrap();
    assert!(sol.succeeded(), "{:?}: {:?}", sol.status, sol.worst_rows);
    assert!(sol.refinements.is_empty(), "refined: {:?}", sol.refinements);
    assert!(sol.report.holds(), "{:?}", sol.report);
    let end = sol.trajectory.state(1.5);
    let tool = common::frame_position(&p.model, &end.q, "tool0");
    for a in 0..3 {
        assert!((tool[a] - target[a]).abs() < 1e-6, "tool0 at {tool:?}");
    }
    // At rest at both ends, and moving in between.
    for t in [0.0, 1.5] {
        let v = sol.trajectory.state(t).qd;
        assert!(v.iter().all(|x| x.abs() < 1e-6), "velocity at {t}: {v:?}");
    }
    let start = sol.trajectory.state(0.0).q;
    assert!(start.iter().zip(&end.q).any(|(a, b)| (a - b).abs() > 0.1));
}
