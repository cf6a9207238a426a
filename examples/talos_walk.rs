//! Crocoddyl's Talos walk (its `SimpleBipedGaitProblem` walking example) in `motion!`: from
//! half-sitting, 0.3 s on both feet, a 1.05 s step of the right foot 0.30 m ahead with 0.1 m
//! of foot clearance, 0.3 s on both feet, a 1.05 s step of the left foot to 0.60 m ahead.
//! Friction 0.7, the real sole rectangle (0.205 x 0.122 m), torque and joint limits from
//! the URDF. The public Talos (`examples/robots/talos`, example-robot-data) with its torso,
//! arms and head locked at their half-sitting values (Pinocchio's reduced model, 90.3 kg);
//! `talos_walk_legs` leaves the upper body out instead, which is the 48.7 kg model Crocoddyl's example
//! walks.
//!
//! `cargo run --release --example talos_walk` solves both and writes `out/talos_walk/` and
//! `out/talos_walk_legs/` (`--only talos_walk` or `--only talos_walk_legs` for one; the
//! common flags after `--`).

mod common;

fn main() {
    let args = common::args();
    for (legs, base) in [(false, "talos_walk"), (true, "talos_walk_legs")] {
        if !args.wanted(base) {
            continue;
        }
        let spec = common::talos_walk(legs);
        println!(
            "{base}: Talos with {} dofs, {:.1} kg",
            spec.model.nv(),
            spec.model.total_mass()
        );
        let (p, name) = common::mode(spec, base, &args);
        common::run(&p, &name, &args);
    }
}
