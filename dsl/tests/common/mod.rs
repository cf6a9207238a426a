//! Problems shared by the integration tests.
#![allow(dead_code)]

use mcmotion::problem::{At, ConstraintSpec, Contact, Duration, Phase, Problem, Surface};
use mcmotion_core::dynamics::forward_kinematics;
use mcmotion_core::{BaseKind, Model};
use std::path::PathBuf;

/// `tests/data/` of the repository.
pub fn data() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/data")
}

/// The test biped (16 dofs).
pub fn biped() -> Model {
    Model::from_urdf_file(data().join("robots/biped.urdf"), BaseKind::FreeFlyer).unwrap()
}

/// A crouched standing posture of the biped with both soles flat on z = 0.
pub fn biped_posture(m: &Model) -> Vec<f64> {
    let mut q = vec![0.0; m.nv()];
    for side in ["l", "r"] {
        q[m.dof_id(&format!("{side}_hip_pitch")).unwrap()] = -0.3;
        q[m.dof_id(&format!("{side}_knee")).unwrap()] = 0.6;
        q[m.dof_id(&format!("{side}_ankle_pitch")).unwrap()] = -0.3;
    }
    let kin = forward_kinematics(m, &q);
    let sole = kin.frame_pose(m, m.frame_id("l_sole").unwrap()).1.re();
    q[2] = -sole.z;
    q
}

/// World position of a frame at posture `q`.
pub fn frame_position(m: &Model, q: &[f64], frame: &str) -> [f64; 3] {
    let kin = forward_kinematics(m, q);
    let p = kin.frame_pose(m, m.frame_id(frame).unwrap()).1.re();
    [p.x, p.y, p.z]
}

/// The biped standing on both feet (4 points each) and shifting its torso sideways over
/// the left foot, at rest at both ends.
pub fn biped_weight_shift(intervals: usize) -> Problem {
    let m = biped();
    let q0 = biped_posture(&m);
    let l = frame_position(&m, &q0, "l_sole");
    let r = frame_position(&m, &q0, "r_sole");
    let mut p = Problem::new(m);
    p.named("biped_weight_shift")
        .surface(Surface::ground(0.7))
        .contact(
            Contact::new(
                "left",
                "l_sole",
                "ground",
                Contact::rectangle([0.0; 3], 0.16, 0.08),
            )
            .at([l[0], l[1], 0.0], [0.0; 3]),
        )
        .contact(
            Contact::new(
                "right",
                "r_sole",
                "ground",
                Contact::rectangle([0.0; 3], 0.16, 0.08),
            )
            .at([r[0], r[1], 0.0], [0.0; 3]),
        )
        .phase(Phase::new(
            "shift",
            Duration::free(0.6, 2.0),
            intervals,
            &["left", "right"],
        ))
        .constrain(ConstraintSpec::Rest {
            at: At::Start("shift".into()),
        })
        .constrain(ConstraintSpec::Rest {
            at: At::End("shift".into()),
        })
        .constrain(ConstraintSpec::FrameAt {
            at: At::Start("shift".into()),
            frame: "torso".into(),
            position: [Some(q0[0]), Some(q0[1]), None],
        })
        .constrain(ConstraintSpec::FrameAt {
            at: At::End("shift".into()),
            frame: "torso".into(),
            position: [None, Some(0.6 * l[1]), None],
        })
        .initial_posture(q0);
    p
}

/// Two phases (C2 junction, computed control points) with every constraint family: a
/// floating contact component, bounds on D2, the CoM, a frame orientation and a dof.
pub fn biped_all_families(intervals: usize) -> Problem {
    use mcmotion::problem::{Component, Quantity, Scope};
    let mut p = biped_weight_shift(intervals);
    p.phases[0].duration = Duration::Fixed(0.5);
    p.phase(Phase::new(
        "hold",
        Duration::free(0.4, 1.5),
        intervals,
        &["left", "right"],
    ));
    p.constraints
        .retain(|c| !matches!(c, ConstraintSpec::Rest { at: At::End(_) }));
    p.contacts[1].target[0] = Component::Floating {
        lower: -0.05,
        upper: 0.05,
        init: 0.01,
    };
    let weight = p.model.total_mass() * 9.81;
    let bound = |quantity, lower, upper, scope| ConstraintSpec::Bound {
        quantity,
        lower,
        upper,
        scope,
    };
    p.constrain(bound(
        Quantity::BaseWrench(5),
        0.8 * weight,
        1.2 * weight,
        Scope::Phases(vec!["hold".into()]),
    ))
    .constrain(bound(Quantity::Com(2), 0.3, 0.6, Scope::All))
    .constrain(bound(
        Quantity::FrameOrientation {
            frame: "torso".into(),
            axis: 1,
        },
        -0.3,
        0.3,
        Scope::All,
    ))
    .constrain(bound(
        Quantity::Dof("l_knee".into()),
        0.0,
        1.5,
        Scope::Phases(vec!["shift".into()]),
    ))
    .constrain(ConstraintSpec::Rest {
        at: At::End("hold".into()),
    });
    p
}

/// The families [`biped_all_families`] exercises (every built-in one).
pub const ALL_FAMILIES: [mcmotion::constraints::Family; 8] = {
    use mcmotion::constraints::Family;
    [
        Family::Torque,
        Family::FrictionCone,
        Family::ContactGeometry,
        Family::FloatingContact,
        Family::Bound,
        Family::Discrete,
        Family::PositionLimit,
        Family::VelocityLimit,
    ]
};

/// The UR5 moving point to point, rest to rest, with a free duration; velocity limits off so
/// the torques are the binding limit.
pub fn arm(mode: mcmotion::enclosure::Enclosure) -> Problem {
    arm_with(mode, 5)
}

/// [`arm`] on `intervals` intervals.
pub fn arm_with(mode: mcmotion::enclosure::Enclosure, intervals: usize) -> Problem {
    let model =
        Model::from_urdf_file(data().join("robots/ur5_robot.urdf"), BaseKind::Fixed).unwrap();
    let mut p = Problem::new(model);
    let mut o = p.options.clone();
    o.enclosure = mode;
    o.velocity_limits = false; // let the torques be the binding limit
    o.cost.b = 0.0; // no torque cost: the motion is as fast as the torque limits allow
    let start = vec![0.0, -1.6, 0.0, 0.0, 0.0, 0.0];
    let end = vec![0.0, 0.0, -1.2, 0.0, 0.0, 0.0];
    let names = [
        "shoulder_pan_joint",
        "shoulder_lift_joint",
        "elbow_joint",
        "wrist_1_joint",
        "wrist_2_joint",
        "wrist_3_joint",
    ];
    p.named("ur5_point_to_point")
        .with_options(o)
        .phase(Phase::new("move", Duration::free(0.2, 3.0), intervals, &[]));
    rest_to_rest(&mut p, "move", &names, &start, &end);
    p
}

/// Phase `phase` of `p` from posture `start` to `end` of the dofs `names`, at rest at both
/// ends, starting from the straight interpolation.
pub fn rest_to_rest(p: &mut Problem, phase: &str, names: &[&str], start: &[f64], end: &[f64]) {
    let posture = |q: &[f64]| {
        names
            .iter()
            .zip(q)
            .map(|(n, v)| (n.to_string(), *v))
            .collect::<Vec<_>>()
    };
    let ends = [
        (At::Start(phase.into()), start),
        (At::End(phase.into()), end),
    ];
    for (at, q) in &ends {
        p.constrain(ConstraintSpec::Posture {
            at: at.clone(),
            dofs: posture(q),
        });
    }
    for (at, _) in ends {
        p.constrain(ConstraintSpec::Rest { at });
    }
    p.initial_interpolation(start.to_vec(), end.to_vec());
}

/// `x` moved by a deterministic pseudo-random offset in [-0.01, 0.01] per entry (seeded LCG):
/// a generic point near the start for derivative checks.
pub fn perturbed(x: &[f64], seed: u64) -> Vec<f64> {
    let mut s = seed;
    x.iter()
        .map(|v| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
            v + 0.02 * u
        })
        .collect()
}

/// `dsl/tests/data/mesh_robot/`: a 4-joint arm whose visuals are all meshes.
pub fn mesh_robot_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/mesh_robot")
}

/// `dsl/tests/data/collada_robot/`: a 2-joint arm whose visuals are Collada meshes.
pub fn collada_robot() -> Model {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/collada_robot");
    Model::from_urdf_file(
        dir.join("collada_robot_description/urdf/collada_robot.urdf"),
        BaseKind::Fixed,
    )
    .unwrap()
}

/// The mesh robot (fixed base).
pub fn mesh_robot() -> Model {
    Model::from_urdf_file(
        mesh_robot_dir().join("mesh_robot_description/urdf/mesh_robot.urdf"),
        BaseKind::Fixed,
    )
    .unwrap()
}

/// A motion record of `model` swinging every joint through `samples` samples over 1 s,
/// without contacts or forces (for the viewer; no solve needed).
pub fn swing_record(model: &Model, samples: usize) -> mcmotion::output::MotionRecord {
    let nv = model.nv();
    let samples = (0..samples)
        .map(|i| {
            let t = i as f64 / (samples.max(2) - 1) as f64;
            let q = (0..nv)
                .map(|k| 0.6 * (std::f64::consts::TAU * t + k as f64).sin())
                .collect();
            still_sample(t, q, vec![0.0; nv])
        })
        .collect();
    synthetic_record(model, "swing", samples)
}

/// A sample at `t` with coordinates `q` and torques `tau`, at rest, without forces.
pub fn still_sample(t: f64, q: Vec<f64>, tau: Vec<f64>) -> mcmotion::output::SampleRecord {
    let nv = q.len();
    mcmotion::output::SampleRecord {
        t,
        phase: 0,
        q,
        qd: vec![0.0; nv],
        qdd: vec![0.0; nv],
        tau,
        d2: None,
        forces: Vec::new(),
    }
}

/// A motion record of `model` made of `samples` (one phase `name` over them, no contacts, no
/// surfaces, no solver data): for the reports, without a solve.
pub fn synthetic_record(
    model: &Model,
    name: &str,
    samples: Vec<mcmotion::output::SampleRecord>,
) -> mcmotion::output::MotionRecord {
    use mcmotion::output::{MotionRecord, PhaseRecord};
    MotionRecord {
        name: name.into(),
        robot: model.name.clone(),
        dof_names: model.dof_names(),
        status: "synthetic".into(),
        interrupted: false,
        timed_out: false,
        iterations: 0,
        solve_time: 0.0,
        timing: Default::default(),
        objective: 0.0,
        variables: 0,
        constraints: 0,
        jacobian_nonzeros: 0,
        intervals: 1,
        enclosure: String::new(),
        phases: vec![PhaseRecord {
            name: name.into(),
            start: 0.0,
            duration: samples.last().map_or(0.0, |s| s.t),
            intervals: 1,
            contacts: Vec::new(),
        }],
        contacts: Vec::new(),
        surfaces: Vec::new(),
        floating: Vec::new(),
        planes: Vec::new(),
        refinements: Vec::new(),
        verifier: mcmotion::check::VerifierReport {
            samples_per_interval: 0,
            sampled_seconds: 0.0,
            proof_seconds: 0.0,
            families: Vec::new(),
            drift: Vec::new(),
            transitions: Vec::new(),
            balance_residual: 0.0,
            cost: 0.0,
            clearance: Vec::new(),
            working_set: None,
            first_working_set: None,
            violations: Vec::new(),
        },
        worst_rows: Vec::new(),
        samples,
        x: Vec::new(),
    }
}

/// The double pendulum (fixed base, two joints about x, box collisions in its URDF) swinging
/// from one side over the top to the other, rest to rest with a free duration, under a beam:
/// the straight swing runs its upper link 1 cm into the beam at the top (the knot between
/// intervals 1 and 2 of 4), where a one-sample grid does not look.
pub fn pendulum_under_a_beam(mode: mcmotion::enclosure::Enclosure, intervals: usize) -> Problem {
    use mcmotion::problem::{Obstacle, Scope};
    let model = Model::from_urdf_file(
        data().join("robots/double_pendulum_simple.urdf"),
        BaseKind::Fixed,
    )
    .unwrap();
    let mut p = Problem::new(model);
    p.options.enclosure = mode;
    p.named("pendulum_under_a_beam")
        .obstacle(Obstacle::new(
            "beam",
            [0.0, 0.0, 0.32],
            [0.0; 3],
            [0.3, 0.04, 0.06],
        ))
        .phase(Phase::new(
            "swing",
            Duration::free(0.3, 3.0),
            intervals,
            &[],
        ))
        .constrain(ConstraintSpec::Avoid {
            link: "link2".into(),
            with: "beam".into(),
            min: 0.01,
            scope: Scope::All,
        });
    rest_to_rest(
        &mut p,
        "swing",
        &["joint1", "joint2"],
        &[-1.2, 0.0],
        &[1.2, 0.0],
    );
    p
}

/// [`biped_weight_shift`] with declared collision shapes (a capsule along each foot, a
/// sphere at each knee), the left foot clear of a box beside it and self-collision between
/// the shapes (less each leg's knee and foot): clearance rows on a free-flyer.
pub fn biped_clearance(intervals: usize) -> Problem {
    use mcmotion::problem::{CollisionShape, Obstacle, Scope};
    let mut p = biped_weight_shift(intervals);
    let q0 = biped_posture(&p.model);
    let l = frame_position(&p.model, &q0, "l_sole");
    let along_x = [0.0, std::f64::consts::FRAC_PI_2, 0.0];
    for side in ["l", "r"] {
        p.collision(CollisionShape::capsule(
            &format!("{side}_foot"),
            0.03,
            0.1,
            [0.0, 0.0, -0.02],
            along_x,
        ))
        .collision(CollisionShape::sphere(
            &format!("{side}_shin"),
            0.05,
            [0.0; 3],
        ));
    }
    p.obstacle(Obstacle::new(
        "crate",
        [l[0] + 0.25, l[1], 0.06],
        [0.0, 0.0, 0.3],
        [0.1, 0.1, 0.12],
    ))
    .constrain(ConstraintSpec::Avoid {
        link: "l_foot".into(),
        with: "crate".into(),
        min: 0.02,
        scope: Scope::All,
    })
    .constrain(ConstraintSpec::AvoidSelf {
        min: 0.01,
        pairs: None,
        except: vec![
            ("l_shin".into(), "l_foot".into()),
            ("r_foot".into(), "r_shin".into()),
        ],
        scope: Scope::All,
    });
    p
}

/// The Jacobian of rows `rows` of `t` at `x`, and the Hessian of the Lagrangian with
/// multipliers on those rows alone, against central differences of the values and the
/// Jacobian. Where a Hessian column's difference is off, it is taken again on half the step
/// and extrapolated (Richardson): rows whose third derivatives are large (a contact fading
/// in) need it. The Hessian is the double-precision one (`Hessian::Exact`).
pub fn assert_exact_derivatives(t: &mcmotion::nlp::Transcription, x: &[f64], rows: &[usize]) {
    assert_eq!(
        t.resolved.options.hessian,
        mcmotion::problem::Hessian::Exact,
        "the double-precision sweeps"
    );
    let all = t.plan.rows();
    let lambda: Vec<f64> = (0..all.len())
        .map(|r| {
            if rows.contains(&r) {
                1.0 + (r % 7) as f64 * 0.3
            } else {
                0.0
            }
        })
        .collect();
    let n = t.layout.n;
    let jacobian = |x: &[f64]| {
        let e = t.evaluate(x, true).unwrap();
        let mut dense = vec![vec![0.0; n]; all.len()];
        for (&(r, c), v) in t.plan.jacobian_structure().iter().zip(e.jac.unwrap()) {
            dense[r][c] += v;
        }
        (e.g, dense)
    };
    let (_, jac) = jacobian(x);
    let mut hess = vec![vec![0.0; n]; n];
    let values = t.hessian(x, 0.0, &lambda).unwrap();
    for (&(r, c), v) in t.hessian.as_ref().unwrap().structure.iter().zip(&values) {
        hess[r][c] += v;
        if r != c {
            hess[c][r] += v;
        }
    }
    let step = 1e-6;
    // The central difference of the Lagrangian's gradient along column `c`, on step `h`.
    let column = |c: usize, h: f64| {
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[c] += h;
        xm[c] -= h;
        let ((gp, jp), (gm, jm)) = (jacobian(&xp), jacobian(&xm));
        let g: Vec<f64> = rows.iter().map(|&r| (gp[r] - gm[r]) / (2.0 * h)).collect();
        let hc: Vec<f64> = (0..n)
            .map(|i| {
                rows.iter()
                    .map(|&r| lambda[r] * (jp[r][i] - jm[r][i]) / (2.0 * h))
                    .sum()
            })
            .collect();
        (g, hc)
    };
    let off = |fd: &[f64], c: usize| {
        (0..n).find(|&i| (fd[i] - hess[i][c]).abs() > 1e-4 * (1.0 + fd[i].abs()))
    };
    // Columns outside the rows' declared structure: their values must not move (a dependency
    // the jets do not see) and their Hessian column must be zero, which values alone check;
    // the full evaluations with derivatives are spent on the declared columns.
    let declared: std::collections::BTreeSet<usize> = t
        .plan
        .jacobian_structure()
        .iter()
        .filter(|(r, _)| rows.contains(r))
        .map(|&(_, c)| c)
        .collect();
    for c in (0..n).filter(|c| !declared.contains(c)) {
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[c] += step;
        xm[c] -= step;
        let (gp, gm) = (
            t.evaluate(&xp, false).unwrap().g,
            t.evaluate(&xm, false).unwrap().g,
        );
        for &r in rows {
            let fd = (gp[r] - gm[r]) / (2.0 * step);
            assert!(fd.abs() <= 1e-5, "row {r}, column {c} (not declared): {fd}");
        }
        if let Some(i) = (0..n).find(|&i| hess[i][c].abs() > 1e-4) {
            panic!("Hessian ({i}, {c}) (column not declared): {}", hess[i][c]);
        }
    }
    for &c in &declared {
        let (g, mut fd) = column(c, step);
        for (k, &r) in rows.iter().enumerate() {
            assert!(
                (g[k] - jac[r][c]).abs() <= 1e-5 * (1.0 + g[k].abs()),
                "row {r}, column {c}: {} against {}",
                g[k],
                jac[r][c]
            );
        }
        if off(&fd, c).is_some() {
            let half = column(c, 0.5 * step).1;
            fd = (half.iter().zip(&fd))
                .map(|(h, f)| (4.0 * h - f) / 3.0)
                .collect();
        }
        if let Some(i) = off(&fd, c) {
            panic!("Hessian ({i}, {c}): {} against {}", fd[i], hess[i][c]);
        }
    }
}
