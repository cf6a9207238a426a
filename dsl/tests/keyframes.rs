//! The keyframe initial guess: static postures at phase boundaries that meet the contacts and
//! frame targets there, with the centre of mass over the shared support, and a start point
//! of the motion problem much closer to feasible than one posture held throughout.

use crate::examples;

use mcmotion::constraints::{Family, KnotRow, RowInfo};
use mcmotion::interval::quantities::contact_pose_of;
use mcmotion::nlp::{MotionNlp, Transcription};
use mcmotion::problem::{Component, DiscreteKind, InitialGuess, Problem};
use mcmotion::solver::Nlp;
use mcmotion_core::dynamics::{center_of_mass, forward_kinematics};

/// Worst violation of the program's kinematic rows (contact poses, floating contacts, frame
/// and posture targets) at its start point: what keyframes are for.
/// Worst violation of the contact and discrete rows at the start point; of the contact rows
/// the poses at the knots only (the velocity rows at a stance's ends and the band measure how
/// the guess moves between keyframes, which neither guess is built for).
fn start_infeasibility(p: &Problem) -> f64 {
    let t = Transcription::new(p.resolve().unwrap()).unwrap();
    let x = t.start.x.clone();
    let mut nlp = MotionNlp::new(t);
    let mut g = vec![0.0; nlp.m()];
    nlp.constraints(&x, true, &mut g).unwrap();
    let counted = |row: &RowInfo| match row.family {
        Family::ContactGeometry | Family::FloatingContact => {
            matches!(
                KnotRow::of(row.index),
                KnotRow::StartPose | KnotRow::EndPose
            )
        }
        Family::Discrete => true,
        _ => false,
    };
    nlp.t
        .plan
        .rows()
        .iter()
        .zip(&g)
        .filter(|(row, _)| counted(row))
        .map(|(row, v)| (v - row.upper).max(row.lower - v).max(0.0))
        .fold(0.0, f64::max)
}

#[test]
fn platform_keyframes_meet_contacts_via_points_and_support() {
    let p = examples::platform_walk(None);
    let r = p.resolve().unwrap();
    let InitialGuess::Keyframes(reference) = &r.initial else {
        panic!("the spec starts from keyframes")
    };
    let spans: Vec<usize> = r.phases.iter().map(|p| p.count()).collect();
    let g = mcmotion::keyframes::guess(&r, reference, &spans);
    let m = &r.model;
    assert_eq!(g.keyframes.len(), r.phases.len() + 1);
    for (b, q) in g.keyframes.iter().enumerate() {
        let kin = forward_kinematics(m, q);
        // Contacts of both phases meeting at boundary b are at their targets.
        let phases = [b.checked_sub(1), (b < r.phases.len()).then_some(b)];
        for j in phases.into_iter().flatten() {
            for &c in &r.phase_contacts[j] {
                let pose = contact_pose_of(m, &kin, &r.contacts[c]);
                for (k, comp) in r.contacts[c].target.iter().enumerate() {
                    if let Component::Fixed(v) = comp {
                        let e = (pose[k] - v).abs();
                        assert!(
                            e < 1e-6,
                            "keyframe {b}: {} component {k} off by {e}",
                            r.contacts[c].name
                        );
                    }
                }
            }
        }
        // Frame targets stated at that instant hold.
        for dc in r
            .discrete
            .iter()
            .filter(|d| d.phase + usize::from(d.end) == b)
        {
            if let DiscreteKind::FrameAt(f, comps) = &dc.kind {
                let p = kin.frame_pose(m, *f).1;
                for (a, v) in comps.iter().enumerate() {
                    if let Some(v) = v {
                        assert!((p.0[a] - v).abs() < 1e-6, "keyframe {b}: {}", dc.label);
                    }
                }
            }
        }
        // The CoM is a soft target: within the inner half of a sole (0.23 x 0.14 m) of it.
        let com = center_of_mass(m, &kin).0;
        let [cx, cy] = g.com_targets[b];
        let (dx, dy) = ((com.0[0] - cx).abs(), (com.0[1] - cy).abs());
        assert!(
            dx < 0.0575 && dy < 0.035,
            "keyframe {b}: CoM ({dx}, {dy}) m from its target"
        );
    }
    // Standing on the right foot alone on the platform (start of lift_left): the CoM target
    // is that foot's centre, 0.28 m ahead and 0.075 m to the right.
    let b = r.phases.iter().position(|p| p.name == "lift_left").unwrap();
    assert!((g.com_targets[b][0] - 0.28).abs() < 1e-9);
    assert!((g.com_targets[b][1] + 0.075).abs() < 1e-3);
}

#[test]
fn keyframes_start_much_closer_to_feasible_than_one_posture() {
    for (name, mut p) in [
        ("platform_walk", examples::platform_walk(None)),
        ("sit", examples::sit()),
    ] {
        let with = start_infeasibility(&p);
        let InitialGuess::Keyframes(q) = p.initial.clone() else {
            panic!("{name} starts from keyframes")
        };
        p.initial_posture(q);
        let without = start_infeasibility(&p);
        eprintln!("{name}: start infeasibility {without:.3e} (posture) -> {with:.3e} (keyframes)");
        assert!(with < 0.2 * without, "{name}: {without} -> {with}");
    }
}

/// Phases of three or more spans start and end their guess with zero velocity and zero
/// acceleration (three control points on each keyframe, before the least-squares fit to the
/// C2 junctions), so a junction asks little of the next phase: on `sit` the start then meets
/// every joint limit (with two control points held, the junction pushed `seated`'s first
/// posture 0.035 rad past a limit).
#[test]
fn guess_phases_end_without_acceleration_and_start_within_joint_limits() {
    // On the counts the claim was measured with (3, 3, 2), not mcmotion's choice.
    let mut p = examples::sit();
    for (ph, n) in p.phases.iter_mut().zip([3, 3, 2]) {
        ph.intervals = Some(n);
    }
    let r = p.resolve().unwrap();
    let InitialGuess::Keyframes(reference) = p.initial.clone() else {
        panic!("sit starts from keyframes")
    };
    let spans: Vec<usize> = r.phases.iter().map(|p| p.count()).collect();
    assert_eq!(spans[0], 3);
    let g = mcmotion::keyframes::guess(&r, &reference, &spans);
    // The first phase has no junction before it: its first three points are the keyframe.
    for i in 0..3 {
        let gap = g.controls[0][i]
            .iter()
            .zip(&g.keyframes[0])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(gap < 1e-9, "control point {i}: {gap}");
    }
    let t = Transcription::new(r).unwrap();
    let x = t.start.x.clone();
    let mut nlp = MotionNlp::new(t);
    let mut g = vec![0.0; nlp.m()];
    nlp.constraints(&x, true, &mut g).unwrap();
    let worst = nlp
        .t
        .plan
        .rows()
        .iter()
        .zip(&g)
        .filter(|(row, _)| row.family == Family::PositionLimit)
        .map(|(row, v)| (v - row.upper).max(row.lower - v))
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(worst <= 0.0, "a joint limit row is over by {worst}");
}
