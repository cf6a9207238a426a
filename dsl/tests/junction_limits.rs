//! Joint limits at a phase junction: a later phase's first position and velocity control
//! points are the previous phase's last ones, so they get no rows of their own
//! (`constraints::joint_limits`). Checked on `platform_walk` (seven phases, free durations)
//! away from its start: the points left without rows equal rows that are kept, and every
//! kept velocity row is the spline's velocity control point.

use crate::common;
use crate::examples;

use mcmotion::constraints::{limit_rows, Family};
use mcmotion::core::bspline::ClampedCubic;
use mcmotion::nlp::Transcription;

#[test]
fn junction_control_points_are_bounded_once() {
    let t = Transcription::new(examples::platform_walk(None).resolve().unwrap()).unwrap();
    let (r, l, plan) = (&t.resolved, &t.layout, &t.plan);
    let x = common::perturbed(&t.start.x, 11);
    let cv = mcmotion::ctrl::evaluate(l, &plan.ctrl_deps, &plan.fixed_durations, &x);
    let rows = limit_rows(r, l, &plan.ctrl_deps, &cv);
    let phases = l.spans.len();
    assert!(phases > 1);
    let base = r.model.base.ndof();
    let mut compared = 0;
    for (i, joint) in r.model.joints.iter().enumerate() {
        let d = base + i;
        let vel: Vec<Vec<f64>> = (0..phases)
            .map(|j| ClampedCubic::new(l.spans[j]).velocity_ctrl(&cv.value[d][j], &cv.durations[j]))
            .collect();
        let row = |family, j, c| {
            rows.iter().find(|lr| {
                (lr.info.family, lr.info.item, lr.info.phase, lr.info.index) == (family, d, j, c)
            })
        };
        for j in 0..phases {
            if j > 0 {
                let p = &cv.value[d];
                assert!((p[j][0] - p[j - 1][p[j - 1].len() - 1]).abs() < 1e-12);
                let (v0, vlast) = (vel[j][0], vel[j - 1][vel[j - 1].len() - 1]);
                assert!(
                    (v0 - vlast).abs() <= 1e-9 * (1.0 + vlast.abs()),
                    "{v0} {vlast}"
                );
                assert!(row(Family::PositionLimit, j, 0).is_none());
                assert!(row(Family::VelocityLimit, j, 0).is_none());
                compared += 1;
            }
            if joint.limits.velocity_limit().is_none() {
                continue;
            }
            // Every other velocity point has its row, with the spline's value.
            for (c, v) in vel[j].iter().enumerate().skip(usize::from(j > 0)) {
                let lr = row(Family::VelocityLimit, j, c).expect("a velocity row");
                assert!(
                    (lr.value - v).abs() <= 1e-9 * (1.0 + v.abs()),
                    "{} {v}",
                    lr.value
                );
            }
        }
    }
    assert_eq!(compared, (phases - 1) * r.model.joints.len());
}
