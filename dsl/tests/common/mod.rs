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
    let posture = |q: &[f64]| {
        names
            .iter()
            .zip(q)
            .map(|(n, v)| (n.to_string(), *v))
            .collect::<Vec<_>>()
    };
    p.named("ur5_point_to_point")
        .with_options(o)
        .phase(Phase::new("move", Duration::free(0.2, 3.0), 5, &[]))
        .constrain(ConstraintSpec::Posture {
            at: At::Start("move".into()),
            dofs: posture(&start),
        })
        .constrain(ConstraintSpec::Posture {
            at: At::End("move".into()),
            dofs: posture(&end),
        })
        .constrain(ConstraintSpec::Rest {
            at: At::Start("move".into()),
        })
        .constrain(ConstraintSpec::Rest {
            at: At::End("move".into()),
        })
        .initial_interpolation(start.clone(), end.clone());
    p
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
        verifier: mcmotion::verify::VerifierReport {
            samples_per_interval: 0,
            families: Vec::new(),
            drift: Vec::new(),
            balance_residual: 0.0,
            cost: 0.0,
            working_set: None,
        },
        worst_rows: Vec::new(),
        samples,
        x: Vec::new(),
    }
}
