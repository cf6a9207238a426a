//! A jump in place on Talos's legs (Crocoddyl's legs-only model, 48.7 kg): from half-sitting
//! at rest, a crouch and a push on both feet, 0.15 s with both feet in the air, and a landing
//! on both feet back on the spot, at rest again. In the air the base wrench D2 stays within
//! 10 N and 10 N m of zero (2 % of the weight), so the centre of mass flies a nearly
//! ballistic arc; the contacts' forces fall to within that of zero at the take-off and rise
//! from it at the landing. The contacts are held by the paper's Taylor-coefficient rows
//! (`contact_rows: coefficients`): with the default knot rows the soles' drift band and the
//! knot equalities stall Ipopt at the fast take-off, and at 1 N it does not converge with
//! either (docs/decisions.md, stop 43).
//!
//! `cargo run --release --example talos_jump` writes `out/talos_jump/` and prints the centre
//! of mass's height against half-sitting's at take-off, at the top of the flight and at most
//! over the motion (the flags of `mcmotion::cli` after `--`). It jumps from a deep crouch:
//! the top of its flight is below half-sitting's height, short of issue 34's 5 cm above.

#[path = "common/mod.rs"]
mod common;

use mcmotion::problem::Problem;
use mcmotion_core::dynamics::{center_of_mass, forward_kinematics};
use mcmotion_core::Model;

/// The jump, with the soles where half-sitting puts them.
pub fn talos_jump() -> Problem {
    let m = common::talos_legs();
    let q = common::talos_half_sitting(&m);
    let [lx, ly, _] = common::frame(&m, &q, "left_sole_link");
    let [rx, ry, _] = common::frame(&m, &q, "right_sole_link");
    let mut p = mcmotion::motion! {
        name "talos_jump";
        robot "../examples/robots/talos/talos_reduced.urdf" with free_flyer;
        without [torso_1_joint];
        surface ground at (0.0, 0.0, 0.0) friction 0.7;
        contact left_foot: left_sole_link on ground, points rectangle(0.205, 0.122),
            at ({lx}, {ly}, 0.0);
        contact right_foot: right_sole_link on ground, points rectangle(0.205, 0.122),
            at ({rx}, {ry}, 0.0);
        phase crouch: 0.8 s, contacts [left_foot, right_foot];
        phase push: 0.3 s, contacts unchanged;
        phase air: 0.15 s, contacts [];
        phase land: 0.3 s, contacts [left_foot, right_foot];
        phase recover: 0.8 s, contacts unchanged;
        constraint rest at start of crouch;
        constraint posture at start of crouch {
            leg_left_1_joint: 0.0, leg_left_2_joint: 0.0, leg_left_3_joint: -0.411354,
            leg_left_4_joint: 0.859395, leg_left_5_joint: -0.448041,
            leg_left_6_joint: -0.001708, leg_right_1_joint: 0.0, leg_right_2_joint: 0.0,
            leg_right_3_joint: -0.411354, leg_right_4_joint: 0.859395,
            leg_right_5_joint: -0.448041, leg_right_6_joint: -0.001708,
        };
        constraint rest at end of recover;
        cost { torque: 1e-2, jerk: 1e-6 };
        options { flight_tolerance: 10.0, contact_rows: coefficients };
    };
    p.initial_keyframes(q);
    p
}

/// Height of the centre of mass at posture `q`.
fn com_z(m: &Model, q: &[f64]) -> f64 {
    center_of_mass(m, &forward_kinematics(m, q)).0 .0[2]
}

#[allow(dead_code)]
fn main() {
    let flags = common::flags(&[]);
    let (p, name) = common::apply(talos_jump(), "talos_jump", &flags);
    let run = common::run(&p, &name, &flags);
    let m = &run.solution.transcription.resolved.model;
    let standing = com_z(m, &common::talos_half_sitting(m));
    let samples = &run.record.samples;
    let highest = |phase: Option<usize>| {
        (samples.iter())
            .filter(|s| phase.is_none_or(|j| s.phase == j))
            .map(|s| com_z(m, &s.q))
            .fold(f64::NEG_INFINITY, f64::max)
    };
    // The flight is phase 2; take-off is its first sample.
    let take_off = samples
        .iter()
        .find(|s| s.phase == 2)
        .map(|s| com_z(m, &s.q));
    let (apex, top) = (highest(Some(2)), highest(None));
    println!(
        "\ncentre of mass, against half-sitting's: {:+.1} mm at take-off, {:+.1} mm at the \
         top of the flight, {:+.1} mm at most over the motion",
        1e3 * (take_off.unwrap_or(f64::NAN) - standing),
        1e3 * (apex - standing),
        1e3 * (top - standing)
    );
}
