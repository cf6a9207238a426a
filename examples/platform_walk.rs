//! Paper experiment 2: step onto a 15 cm platform with the right foot and cross it with the
//! left, solved twice: without a bound on the base wrench, and with the paper's band
//! 560 <= F_z <= 580 N (HRP-2 and our model both weigh 58 kg: m g = 569 N). Prints the
//! F_z range of each as a percentage of the static value m g.
//!
//! `cargo run --release --example platform_walk` writes `out/platform_walk/` and
//! `out/platform_walk_band/`. Flags after `--`: those of `mcmotion::cli` (`--quiet`,
//! `--grid`, `--max-iter N`, `--only NAME` for one of the two, ...), and `--clear` for the
//! variant without via points, the feet kept clear of the platform by clearance rows, into
//! `out/platform_walk_clear/` and `out/platform_walk_band_clear/`.

#[path = "common/mod.rs"]
mod common;

use common::{frame, hrp2c, standing};
use mcmotion::problem::{CollisionShape, ConstraintSpec, Duration, Phase, Problem, Scope};

/// Height of the platform of `platform_walk` (m).
pub const PLATFORM_HEIGHT: f64 = 0.15;

/// The `platform_walk` spec (paper experiment 2): the right foot steps onto a 15 cm
/// platform, then the left foot crosses over it to the ground beyond. Via points (frame
/// positions at the end of the first half of each swing) lift the swinging foot clear of
/// the platform's edges, since the model has no collision constraints. With `fz_band`,
/// the base wrench's vertical force stays within that band (the paper's Eq. 16). Like every
/// example, it leaves the interval counts to mcmotion (`mcmotion::nlp::intervals`).
pub fn platform_walk(fz_band: Option<(f64, f64)>) -> Problem {
    let m = hrp2c();
    let q0 = standing(&m);
    let [lx, ly, _] = frame(&m, &q0, "l_sole");
    let [rx, ry, _] = frame(&m, &q0, "r_sole");
    let h = PLATFORM_HEIGHT;
    // Platform 0.25 m deep (x) from x = 0.155 to 0.405, 0.6 m wide.
    let px = 0.28;
    let mut p = mcmotion::motion! {
        name "platform_walk";
        robot "../examples/robots/hrp2c.urdf" with free_flyer;
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        surface platform at ({px}, 0.0, {h}) friction 0.8 extent (0.25, 0.6, {h});
        contact left_foot: l_sole on ground, points rectangle(0.23, 0.14), at ({lx}, {ly}, 0.0);
        contact right_foot: r_sole on ground, points rectangle(0.23, 0.14), at ({rx}, {ry}, 0.0);
        contact right_up: r_sole on platform, points rectangle(0.23, 0.14), at (0.0, {ry}, 0.0);
        contact left_beyond: l_sole on ground, points rectangle(0.23, 0.14),
            at ({px + 0.26}, {ly}, 0.0);
        phase stand: 0.6..2.0 s, contacts [left_foot, right_foot];
        phase lift_right: 0.4..1.5 s, contacts [left_foot];
        phase step_up: 0.4..1.5 s, contacts unchanged;
        phase both: 0.4..2.0 s, contacts [left_foot, right_up];
        phase lift_left: 0.4..1.5 s, contacts [right_up];
        phase cross: 0.4..1.5 s, contacts unchanged;
        phase land: 0.6..2.0 s, contacts [right_up, left_beyond];
        constraint rest at start of stand;
        constraint rest at end of land;
        constraint frame r_sole at end of lift_right = (_, _, {h + 0.08});
        constraint frame l_sole at end of lift_left = ({px}, _, {h + 0.1});
        cost { time: 5.0, torque: 1e-2, jerk: 1e-6 };
    };
    if let Some((lo, hi)) = fz_band {
        p.constrain(mcmotion::problem::ConstraintSpec::Bound {
            quantity: mcmotion::problem::Quantity::BaseWrench(5),
            lower: lo,
            upper: hi,
            scope: mcmotion::problem::Scope::All,
        });
    }
    p.initial_keyframes(q0);
    p
}

/// Clearance of the swinging feet from the platform (m).
pub const FOOT_CLEARANCE: f64 = 0.01;

fn avoid(link: &str, with: &str, min: f64, phases: &[&str]) -> ConstraintSpec {
    ConstraintSpec::Avoid {
        link: link.into(),
        with: with.into(),
        min,
        scope: Scope::phases(phases),
    }
}

/// [`platform_walk`] without via points. Each sole is a capsule along its length (radius 4
/// cm, the whole sole covered), clear of the platform by [`FOOT_CLEARANCE`] while it swings.
/// A swing ends where the foot lands, on the platform or next to it, closer than any
/// clearance: so each swing ends with a short phase without clearance (`put_right`,
/// `put_left`, the foot starting it clear of the platform).
pub fn platform_walk_clear(fz_band: Option<(f64, f64)>) -> Problem {
    let mut p = platform_walk(fz_band);
    p.name = "platform_walk_clear".into();
    p.constraints
        .retain(|c| !matches!(c, ConstraintSpec::FrameAt { .. }));
    let put = |name: &str, contacts: &[&str]| Phase::auto(name, Duration::free(0.2, 1.0), contacts);
    for (after, name, foot) in [
        ("step_up", "put_right", "left_foot"),
        ("cross", "put_left", "right_up"),
    ] {
        let i = p
            .phases
            .iter()
            .position(|ph| ph.name == after)
            .expect("a phase");
        p.phases.insert(i + 1, put(name, &[foot]));
    }
    for sole in ["l_sole", "r_sole"] {
        p.collision(CollisionShape::capsule(
            sole,
            0.04,
            0.15,
            [0.0, 0.0, 0.045],
            [0.0, std::f64::consts::FRAC_PI_2, 0.0],
        ));
    }
    p.constrain(avoid(
        "r_sole",
        "platform",
        FOOT_CLEARANCE,
        &["lift_right", "step_up"],
    ))
    .constrain(avoid(
        "l_sole",
        "platform",
        FOOT_CLEARANCE,
        &["lift_left", "cross"],
    ));
    p
}

#[allow(dead_code)]
fn main() {
    let flags = common::flags(&[("--clear", false)]);
    let mut rows = Vec::new();
    for (band, name) in [
        (None, "platform_walk"),
        (Some((560.0, 580.0)), "platform_walk_band"),
    ] {
        if !flags.wanted(name) {
            continue;
        }
        let (spec, name) = match flags.has("--clear") {
            true => (platform_walk_clear(band), format!("{name}_clear")),
            false => (platform_walk(band), name.to_string()),
        };
        let (p, name) = common::apply(spec, &name, &flags);
        let run = common::run(&p, &name, &flags);
        let model = &run.solution.transcription.resolved.model;
        let (lo, hi) = common::fz_range_percent(&run.record, model);
        rows.push((name, band, lo, hi));
    }
    println!("\nD2 F_z over the motion, in % of the static value m g:");
    for (name, band, lo, hi) in rows {
        let b = band.map_or("none".to_string(), |(l, h)| format!("{l} <= F_z <= {h} N"));
        println!("  {name:22} bound {b:24} F_z from {lo:6.1}% to {hi:6.1}%");
    }
}
