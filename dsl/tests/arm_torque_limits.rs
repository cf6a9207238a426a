//! A fixed-base arm (UR5) moves point to point with a free duration: the time cost pushes the
//! torques to their limits. Bernstein enclosures keep the verified torques within limits over
//! every interval; the same problem with a three-sample grid lets them overshoot between
//! samples.

use crate::common;

use common::arm;
use mcmotion::constraints::Family;
use mcmotion::enclosure::Enclosure;
use mcmotion::solve::{solve, Solution, SolveSettings};

fn torque(sol: &Solution) -> f64 {
    sol.report
        .family(Family::Torque)
        .expect("torques verified")
        .worst
}

#[test]
fn bernstein_holds_torque_limits_everywhere_and_a_grid_does_not() {
    let settings = SolveSettings::default();
    let b = solve(&arm(Enclosure::Bernstein), &settings).unwrap();
    assert!(
        b.succeeded(),
        "Bernstein solve: {:?} {:?}",
        b.status,
        b.worst_rows
    );
    assert!(
        torque(&b) <= 0.0,
        "Bernstein: verified worst torque violation {}",
        torque(&b)
    );
    // The limit is really active: within 5% of the effort limit somewhere.
    assert!(
        torque(&b) > -0.05,
        "torques are not near their limits: {}",
        torque(&b)
    );

    // The paper's mode (extrema of the Taylor polynomial, no margin) solves the same problem.
    let e = solve(&arm(Enclosure::Extrema), &settings).unwrap();
    assert!(e.succeeded(), "Extrema solve: {:?}", e.status);
    assert!(
        torque(&e) < 1e-2,
        "Extrema: verified worst torque violation {}",
        torque(&e)
    );

    let g = solve(&arm(Enclosure::Grid(3)), &settings).unwrap();
    assert!(g.succeeded(), "Grid solve: {:?}", g.status);
    assert!(
        torque(&g) > 1e-4,
        "the grid's verified torque violation between samples: {}",
        torque(&g)
    );
    // Seeing less of each interval, the grid allows a motion at least as fast.
    assert!(g.trajectory.duration() <= b.trajectory.duration() + 1e-9);
}
