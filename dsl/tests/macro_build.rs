//! `motion!` builds the same `Problem` as the builder API, and it resolves.

use mcmotion::core::{BaseKind, Model};
use mcmotion::enclosure::Enclosure;
use mcmotion::problem::{
    At, Beta, Component, ConstraintSpec, Contact, CostWeights, Duration, InitialGuess, Options,
    Phase, Problem, Quantity, Scope, Surface,
};

const BIPED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../macros/ui/tests/ui/biped.urdf"
);

fn from_macro() -> Problem {
    mcmotion::motion! {
        name "lean on a table";
        robot "../macros/ui/tests/ui/biped.urdf" with free_flyer;
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        surface table at (0.5, 0.0, 0.7) rpy (0.0, 0.0, 0.1) friction 0.5 extent (0.6, 1.0, 0.7);
        contact left_foot: l_sole on ground, points rectangle(0.16, 0.08), at (0.0, 0.1, 0.0);
        contact right_foot: r_sole on ground, points rectangle(0.16, 0.08) centred (0.01, 0.0, 0.0),
            at (0.0, -0.1, 0.0), rpy (0.0, 0.0, -0.05), friction 0.6;
        contact hand: l_hand_tip on table, points [(0.0, 0.0, 0.0), (0.02, 0.0, 0.0)],
            x free(-0.3..0.3), y free(-0.2..), yaw free, z = 0.0;
        phase stand: 0.8 s, 6 intervals, contacts [left_foot, right_foot];
        phase shift: 0.5..2.0 s, 8 intervals, contacts unchanged;
        phase lean: 1.0 s, 8 intervals, contacts [left_foot, right_foot, hand];
        constraint base_wrench.fz in 560.0..580.0 during [shift];
        constraint com.z in 0.5..0.7;
        constraint com.x >= -0.1;
        constraint frame l_hand_tip.yaw <= 1.0 during [lean];
        constraint frame pelvis.z in 0.6..1.0;
        constraint dof knee_l in { -0.1 }..2.0 during [stand, shift];
        constraint rest at start of stand;
        constraint posture at end of shift { knee_l: 0.3, base_z: 0.85 };
        constraint dof elbow_l at end of lean = -0.4;
        constraint frame l_hand_tip.z at end of shift = 1.0;
        constraint frame r_hand_tip at start of lean = (0.2, _, 0.8);
        cost { time: 5.0, torque: 1e-2, jerk: 1e-6 };
        options { order: 5, ne: 2, contact_tolerance: 0.0, enclosure: grid(5), beta: free(0.1..10.0), torque_limits: false, hessian: limited_memory, friction: cone, contact_rows: knots, drift: 0.002, working_set: on, refine: 1, project_start: false, force_continuity: false };
        initial posture { base_z: 0.9, knee_l: 0.2, knee_r: 0.2 };
    }
}

fn by_hand() -> Problem {
    let model = Model::from_urdf_file(BIPED, BaseKind::FreeFlyer).unwrap();
    let nv = model.nv();
    let dof = |n: &str| model.dof_id(n).unwrap();
    let mut q = vec![0.0; nv];
    q[dof("base_z")] = 0.9;
    q[dof("knee_l")] = 0.2;
    q[dof("knee_r")] = 0.2;
    let mut p = Problem::new(model);
    p.named("lean on a table")
        .surface(Surface::new("ground", [0.0; 3], [0.0; 3], 0.8))
        .surface(
            Surface::new("table", [0.5, 0.0, 0.7], [0.0, 0.0, 0.1], 0.5)
                .with_extent([0.6, 1.0, 0.7]),
        )
        .contact(
            Contact::new(
                "left_foot",
                "l_sole",
                "ground",
                Contact::rectangle([0.0; 3], 0.16, 0.08),
            )
            .at([0.0, 0.1, 0.0], [0.0; 3]),
        )
        .contact(
            Contact::new(
                "right_foot",
                "r_sole",
                "ground",
                Contact::rectangle([0.01, 0.0, 0.0], 0.16, 0.08),
            )
            .at([0.0, -0.1, 0.0], [0.0, 0.0, -0.05])
            .friction(0.6),
        )
        .contact(
            Contact::new(
                "hand",
                "l_hand_tip",
                "table",
                vec![[0.0, 0.0, 0.0].into(), [0.02, 0.0, 0.0].into()],
            )
            .target(0, Component::free(-0.3, 0.3))
            .target(1, Component::free(-0.2, f64::INFINITY))
            .target(5, Component::free(f64::NEG_INFINITY, f64::INFINITY))
            .target(2, Component::Fixed(0.0)),
        )
        .phase(Phase::new(
            "stand",
            Duration::Fixed(0.8),
            6,
            &["left_foot", "right_foot"],
        ))
        .phase(Phase::new(
            "shift",
            Duration::free(0.5, 2.0),
            8,
            &["left_foot", "right_foot"],
        ))
        .phase(Phase::new(
            "lean",
            Duration::Fixed(1.0),
            8,
            &["left_foot", "right_foot", "hand"],
        ));
    let phases = |v: &[&str]| Scope::Phases(v.iter().map(|s| s.to_string()).collect());
    let bound = |quantity, lower, upper, scope| ConstraintSpec::Bound {
        quantity,
        lower,
        upper,
        scope,
    };
    let frame = |f: &str, axis| Quantity::FramePosition {
        frame: f.to_string(),
        axis,
    };
    p.constrain(bound(
        Quantity::BaseWrench(5),
        560.0,
        580.0,
        phases(&["shift"]),
    ))
    .constrain(bound(Quantity::Com(2), 0.5, 0.7, Scope::All))
    .constrain(bound(Quantity::Com(0), -0.1, f64::INFINITY, Scope::All))
    .constrain(bound(
        Quantity::FrameOrientation {
            frame: "l_hand_tip".into(),
            axis: 2,
        },
        f64::NEG_INFINITY,
        1.0,
        phases(&["lean"]),
    ))
    .constrain(bound(frame("pelvis", 2), 0.6, 1.0, Scope::All))
    .constrain(bound(
        Quantity::Dof("knee_l".into()),
        -0.1,
        2.0,
        phases(&["stand", "shift"]),
    ))
    .constrain(ConstraintSpec::Rest {
        at: At::Start("stand".into()),
    })
    .constrain(ConstraintSpec::Posture {
        at: At::End("shift".into()),
        dofs: vec![("knee_l".into(), 0.3), ("base_z".into(), 0.85)],
    })
    .constrain(ConstraintSpec::Posture {
        at: At::End("lean".into()),
        dofs: vec![("elbow_l".into(), -0.4)],
    })
    .constrain(ConstraintSpec::FrameAt {
        at: At::End("shift".into()),
        frame: "l_hand_tip".into(),
        position: [None, None, Some(1.0)],
    })
    .constrain(ConstraintSpec::FrameAt {
        at: At::Start("lean".into()),
        frame: "r_hand_tip".into(),
        position: [Some(0.2), None, Some(0.8)],
    })
    .with_options(Options {
        order: 5,
        contact_tolerance: 0.0,
        ne: 2,
        enclosure: Enclosure::Grid(5),
        beta: Beta::Optimised {
            lower: 0.1,
            upper: 10.0,
        },
        torque_limits: false,
        hessian: mcmotion::problem::Hessian::LimitedMemory,
        friction: mcmotion::problem::Friction::Cone,
        contact_rows: mcmotion::problem::ContactRows::Knots,
        drift: 0.002,
        working_set: mcmotion::problem::WorkingSet::On,
        refine: 1,
        project_start: false,
        force_continuity: false,
        cost: CostWeights {
            a: 5.0,
            b: 1e-2,
            c: 1e-6,
        },
        ..Options::default()
    })
    .initial_posture(q);
    p
}

fn assert_same(a: &Problem, b: &Problem) {
    assert_eq!(a.name, b.name);
    assert_eq!(*a.model, *b.model);
    assert_eq!(a.surfaces, b.surfaces);
    assert_eq!(a.contacts, b.contacts);
    assert_eq!(a.phases, b.phases);
    assert_eq!(a.constraints, b.constraints);
    assert_eq!(a.options, b.options);
    assert_eq!(a.initial, b.initial);
}

#[test]
fn macro_problem_equals_builder_problem() {
    assert_same(&from_macro(), &by_hand());
}

#[test]
fn macro_problem_resolves() {
    let p = from_macro();
    let r = p.resolve().expect("the macro's problem resolves");
    assert_eq!(
        r.phase_contacts,
        vec![vec![0, 1], vec![0, 1], vec![0, 1, 2]]
    );
    assert_eq!(r.bounds.len(), 6);
    assert_eq!(r.discrete.len(), 5);
}

#[test]
fn defaults_when_items_are_left_out() {
    let p = mcmotion::motion! {
        robot "../macros/ui/tests/ui/biped.urdf";
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        contact feet: pelvis on ground, points rectangle(0.3, 0.2);
        phase stand: 1.0 s, 4 intervals, contacts [feet];
    };
    assert_eq!(p.name, "tiny_biped");
    assert_eq!(p.model.base, BaseKind::FreeFlyer);
    assert_eq!(p.options, Options::default());
    assert_eq!(p.initial, InitialGuess::Posture(vec![0.0; p.model.nv()]));
    assert_eq!(p.contacts[0].target, [Component::Fixed(0.0); 6]);
    p.resolve().unwrap();
}

#[test]
fn the_hessians_precision_is_single_unless_stated() {
    let stated = |exact: bool| {
        let p = if exact {
            mcmotion::motion! {
                robot "../tests/data/robots/double_pendulum_simple.urdf" with fixed_base;
                phase swing: 1.0 s, 2 intervals, contacts [];
                options { hessian: exact };
            }
        } else {
            mcmotion::motion! {
                robot "../tests/data/robots/double_pendulum_simple.urdf" with fixed_base;
                phase swing: 1.0 s, 2 intervals, contacts [];
                options { hessian: single };
            }
        };
        p.options.hessian
    };
    assert_eq!(stated(true), mcmotion::problem::Hessian::Exact);
    assert_eq!(stated(false), mcmotion::problem::Hessian::Single);
    assert_eq!(
        Options::default().hessian,
        mcmotion::problem::Hessian::Single
    );
}

#[test]
fn braced_expressions_and_cost_subset() {
    const MU: f64 = 0.7;
    let half = 0.5;
    let p = mcmotion::motion! {
        robot "../tests/data/robots/ur5_robot.urdf" with free_flyer;
        surface ground at (0.0, 0.0, { -half / 10.0 }) friction { MU };
        contact base: "base_link" on ground, points rectangle({ 2.0 * half * 0.2 }, 0.2);
        phase settle: { half }..{ 4.0 * half } s, 4 intervals, contacts [base];
        cost { torque: 1e-3 };
    };
    assert_eq!(
        p.surfaces[0],
        Surface::new("ground", [0.0, 0.0, -0.05], [0.0; 3], 0.7)
    );
    assert_eq!(p.phases[0].duration, Duration::free(0.5, 2.0));
    assert_eq!(
        p.options.cost,
        CostWeights {
            b: 1e-3,
            ..CostWeights::default()
        }
    );
    p.resolve().unwrap();
}

#[test]
fn fixed_base_without_contacts() {
    let p = mcmotion::motion! {
        robot "../tests/data/robots/double_pendulum_simple.urdf" with fixed_base;
        phase swing: 1.0 s, 4 intervals, contacts [];
        constraint rest at start of swing;
    };
    assert_eq!(p.model.base, BaseKind::Fixed);
    p.resolve().unwrap();
}

#[test]
fn a_flight_phase_between_stances_and_its_tolerance() {
    let p = mcmotion::motion! {
        robot "../tests/data/robots/hopper.urdf" with free_flyer;
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        contact foot: sole on ground, points rectangle(0.2, 0.2);
        phase push: 0.5 s, contacts [foot];
        phase air: 0.2 s, contacts [];
        phase land: 0.5 s, contacts [foot];
        options { flight_tolerance: 0.5 };
    };
    assert_eq!(p.options.flight_tolerance, Some(0.5));
    let r = p.resolve().unwrap();
    assert!(r.phase_contacts[1].is_empty());
    let air: Vec<_> = r.bounds.iter().filter(|b| b.phases == [1]).collect();
    assert_eq!(air.len(), 6);
    assert!(air.iter().all(|b| b.lower == -0.5 && b.upper == 0.5));
}

#[test]
fn initial_keyframes_sets_the_reference_posture() {
    let p = mcmotion::motion! {
        robot "../macros/ui/tests/ui/biped.urdf";
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        contact feet: pelvis on ground, points rectangle(0.3, 0.2);
        phase stand: 1.0 s, 4 intervals, contacts [feet];
        initial keyframes { base_z: 0.4 };
    };
    let mut q = vec![0.0; p.model.nv()];
    q[p.model.dof_id("base_z").unwrap()] = 0.4;
    assert_eq!(p.initial, InitialGuess::Keyframes(q));
}

/// `lock` welds joints at their values and `without` leaves a subtree out, before the names
/// are checked: the problem's model is the reduced one, and its dofs are the others.
#[test]
fn lock_and_without_reduce_the_model() {
    let p = mcmotion::motion! {
        robot "../macros/ui/tests/ui/biped.urdf" with free_flyer;
        without [shoulder_r];
        lock { knee_l: 0.3, elbow_l: -0.4 };
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        contact left_foot: l_sole on ground, points rectangle(0.16, 0.08), at (0.0, 0.1, 0.0);
        contact right_foot: r_sole on ground, points rectangle(0.16, 0.08), at (0.0, -0.1, 0.0);
        phase stand: 0.8 s, contacts [left_foot, right_foot];
        constraint dof knee_r in 0.0..2.0;
        initial posture { base_z: 0.9, knee_r: 0.2 };
    };
    let full = Model::from_urdf_file(BIPED, BaseKind::FreeFlyer).unwrap();
    let reduced = full
        .without_subtree("shoulder_r")
        .unwrap()
        .locked(&[("knee_l", 0.3), ("elbow_l", -0.4)])
        .unwrap();
    assert_eq!(*p.model, {
        let mut r = reduced;
        r.source = p.model.source.clone();
        r
    });
    assert!(p.model.dof_id("knee_l").is_err() && p.model.dof_id("knee_r").is_ok());
    assert!(p.model.frame_id("r_hand_tip").is_err() && p.model.frame_id("l_hand_tip").is_ok());
    assert_eq!(p.phases[0].intervals, None);
    p.resolve().unwrap();
}
