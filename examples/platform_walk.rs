//! Paper experiment 2: step onto a 15 cm platform with the right foot and cross it with the
//! left, solved twice: without a bound on the base wrench, and with the paper's band
//! 560 <= F_z <= 580 N (HRP-2 and our model both weigh 58 kg: m g = 569 N). Prints the
//! F_z range of each as a percentage of the static value m g.
//!
//! `cargo run --release --example platform_walk` writes `out/platform_walk/` and
//! `out/platform_walk_band/` (flags after `--`: `--quiet`, `--grid`, `--max-iter N`; `--clear`
//! for the variant without via points, the feet kept clear of the platform by clearance rows,
//! into `out/platform_walk_clear/` and `out/platform_walk_band_clear/`; `--only NAME` solves
//! one of the two).

mod common;

fn main() {
    let args = common::args();
    let mut rows = Vec::new();
    for (band, name) in [
        (None, "platform_walk"),
        (Some((560.0, 580.0)), "platform_walk_band"),
    ] {
        if !args.wanted(name) {
            continue;
        }
        let (spec, name) = match args.clear {
            true => (
                common::clear_specs::platform_walk_clear(band),
                format!("{name}_clear"),
            ),
            false => (common::platform_walk(band), name.to_string()),
        };
        let (p, name) = common::mode(spec, &name, &args);
        let (sol, rec) = common::run(&p, &name, &args);
        let (lo, hi) = common::fz_range_percent(&rec, &sol.transcription.resolved.model);
        rows.push((name, band, lo, hi));
    }
    println!("\nD2 F_z over the motion, in % of the static value m g:");
    for (name, band, lo, hi) in rows {
        let b = band.map_or("none".to_string(), |(l, h)| format!("{l} <= F_z <= {h} N"));
        println!("  {name:22} bound {b:24} F_z from {lo:6.1}% to {hi:6.1}%");
    }
}
