//! The four SVG plots of a (short, bounded) two-phase biped solve: written, SVG, titled, and
//! the torque plot has one curve per joint.

use crate::common;

use mcmotion::output::fz_bounds;
use mcmotion::output::{record, MotionRecord};
use mcmotion::problem::{ConstraintSpec, Duration, Phase, Quantity, Scope};
use mcmotion::report::plots::{self, TORQUE_SERIES_COLOUR};
use mcmotion::report::write_plots;
use mcmotion::solve::{default_solver, solve, SolveSettings};
use mcmotion_core::Model;

/// The weight shift followed by a phase standing on the left foot only, with a bound on
/// the base wrench's F_z; 15 Ipopt iterations at most (a valid motion, not an optimal one).
fn motion() -> (MotionRecord, Model, Option<(f64, f64)>) {
    let mut p = common::biped_weight_shift(3);
    let mg = p.model.total_mass() * 9.81;
    p.phase(Phase::new("stand_left", Duration::Fixed(0.4), 2, &["left"]))
        .constrain(ConstraintSpec::Bound {
            quantity: Quantity::BaseWrench(5),
            lower: 0.5 * mg,
            upper: 1.5 * mg,
            scope: Scope::All,
        });
    let settings = SolveSettings {
        solver: default_solver().max_iter(15),
        progress: false,
    };
    let sol = solve(&p, &settings).expect("solve runs");
    let bounds = fz_bounds(&sol.transcription.resolved);
    let rec = record(&sol, 0.02).expect("record");
    (rec, (*p.model).clone(), bounds)
}

#[test]
fn four_plots_are_written() {
    let (rec, model, bounds) = motion();
    let mg = model.total_mass() * 9.81;
    assert_eq!(bounds, Some((0.5 * mg, 1.5 * mg)));
    assert_eq!(rec.phases.len(), 2);
    // MCMOTION_REPORT_DIR keeps the plots there for a look.
    let keep = std::env::var_os("MCMOTION_REPORT_DIR").map(std::path::PathBuf::from);
    let dir = keep.clone().unwrap_or_else(|| {
        std::env::temp_dir().join(format!("mcmotion_report_plots_{}", std::process::id()))
    });
    if keep.is_none() {
        let _ = std::fs::remove_dir_all(&dir);
    }
    let paths = write_plots(&dir, &rec, &model, bounds).expect("plots written");
    let names: Vec<String> = paths
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        [
            plots::CONTACT_FORCES,
            plots::BASE_WRENCH_FZ,
            plots::TORQUES,
            plots::FRICTION
        ]
    );
    let read = |name: &str| std::fs::read_to_string(dir.join(name)).expect(name);
    let titles = [
        (plots::CONTACT_FORCES, plots::CONTACT_FORCES_TITLE),
        (plots::BASE_WRENCH_FZ, plots::BASE_WRENCH_FZ_TITLE),
        (plots::TORQUES, plots::TORQUES_TITLE),
        (plots::FRICTION, plots::FRICTION_TITLE),
    ];
    for (name, title) in titles {
        let svg = read(name);
        assert!(svg.contains("<svg"), "{name} is not SVG");
        assert!(svg.trim_end().ends_with("</svg>"), "{name} is not closed");
        assert!(svg.contains(title), "{name} lacks its title `{title}`");
        assert!(
            svg.contains("time (s)") || svg.contains("time in s"),
            "{name} lacks the time axis label"
        );
        // Phase names are marked.
        if name != plots::TORQUES {
            for p in &rec.phases {
                assert!(svg.contains(&p.name), "{name} lacks phase `{}`", p.name);
            }
        }
    }
    // One legend entry per contact; the Fz plot shows m g and both bounds.
    let forces = read(plots::CONTACT_FORCES);
    for c in &rec.contacts {
        assert!(forces.contains(&format!(">{}<", c.name)) || forces.contains(&c.name));
    }
    let fz = read(plots::BASE_WRENCH_FZ);
    assert!(fz.contains("m g ="));
    assert!(fz.contains("lower bound") && fz.contains("upper bound"));
    assert!(read(plots::FRICTION).contains("cone edge"));
    // Torques: one panel (caption) and one curve per joint.
    let torques = read(plots::TORQUES);
    for j in &model.joints {
        assert!(
            torques.contains(&j.name),
            "torques.svg lacks joint `{}`",
            j.name
        );
    }
    let c = TORQUE_SERIES_COLOUR;
    let stroke = format!("stroke=\"#{:02X}{:02X}{:02X}\"", c.0, c.1, c.2);
    let curves = torques
        .split("<polyline")
        .skip(1)
        .filter(|el| el.split("/>").next().unwrap_or("").contains(&stroke))
        .count();
    assert_eq!(curves, model.joints.len(), "one torque curve per joint");
    if keep.is_none() {
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// A made-up motion of hrp2c (30 joints, box and cylinder visuals): every joint swings and
/// its torque follows as a fraction of its limit. No solve.
fn hrp2c_record() -> (MotionRecord, Model) {
    use mcmotion::output::SurfaceRecord;
    let path = common::data().join("../../examples/robots/hrp2c.urdf");
    let model = Model::from_urdf_file(path, mcmotion_core::BaseKind::FreeFlyer).unwrap();
    let nv = model.nv();
    let samples = (0..=50)
        .map(|i| {
            let t = i as f64 * 0.02;
            let mut q = vec![0.0; nv];
            let mut tau = vec![0.0; nv];
            q[2] = 0.75;
            for (k, j) in model.joints.iter().enumerate() {
                let w = (k as f64 * 0.7 + 6.0 * t).sin();
                q[j.idx_v] = 0.3 * w;
                tau[j.idx_v] = w * (0.2 + 0.03 * k as f64) * j.limits.effort_limit().unwrap_or(1.0);
            }
            mcmotion::output::SampleRecord {
                d2: Some([0.0, 0.0, 0.0, 0.0, 0.0, model.total_mass() * 9.81]),
                ..common::still_sample(t, q, tau)
            }
        })
        .collect();
    let mut rec = common::synthetic_record(&model, "hrp2c_wave", samples);
    rec.surfaces = vec![SurfaceRecord {
        name: "block".into(),
        translation: [0.4, 0.0, 0.3],
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        extent: Some([0.3, 0.6, 0.3]),
    }];
    (rec, model)
}

#[test]
fn torque_plot_of_thirty_joints_has_thirty_curves() {
    let (rec, model) = hrp2c_record();
    assert_eq!(model.joints.len(), 30);
    let svg = plots::torques_svg(&rec, &model).unwrap();
    let c = TORQUE_SERIES_COLOUR;
    let stroke = format!("stroke=\"#{:02X}{:02X}{:02X}\"", c.0, c.1, c.2);
    let curves = svg
        .split("<polyline")
        .skip(1)
        .filter(|el| el.split("/>").next().unwrap_or("").contains(&stroke))
        .count();
    assert_eq!(curves, 30);
    for j in &model.joints {
        assert!(svg.contains(&j.name));
    }
    // No contacts and no bound: the other plots still come out.
    let dir = std::env::var_os("MCMOTION_REPORT_DIR")
        .map(|d| std::path::PathBuf::from(d).join("hrp2c"))
        .unwrap_or_else(|| {
            std::env::temp_dir().join(format!("mcmotion_report_hrp2c_{}", std::process::id()))
        });
    let paths = write_plots(&dir, &rec, &model, None).unwrap();
    assert_eq!(paths.len(), 4);
    let none = mcmotion::report::MeshSearch::new(Vec::new());
    mcmotion::report::write_viewer(&dir.join("viewer.html"), &rec, &model, &none).unwrap();
    let shapes = mcmotion::report::viewer::visual_shapes(&model);
    assert!(shapes.iter().any(|s| s.kind == "cylinder"));
    if std::env::var_os("MCMOTION_REPORT_DIR").is_none() {
        let _ = std::fs::remove_dir_all(&dir);
    }
}
