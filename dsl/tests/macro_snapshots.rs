//! A snapshot of what `motion!` builds: a deterministic, human-readable summary of the problem
//! (everything but the robot model, summarised by its name and sizes).

fn summary(p: &mcmotion::problem::Problem) -> String {
    format!(
        "name: {:?}\nrobot: {} ({:?} base, {} dofs: {:?})\nsurfaces: {:#?}\ncontacts: {:#?}\nphases: {:#?}\nconstraints: {:#?}\noptions: {:#?}\ninitial: {:?}\n",
        p.name,
        p.model.name,
        p.model.base,
        p.model.nv(),
        p.model.dof_names(),
        p.surfaces,
        p.contacts,
        p.phases,
        p.constraints,
        p.options,
        p.initial,
    )
}

#[test]
fn macro_problem_summary() {
    let p = mcmotion::motion! {
        name "platform step";
        robot "../tests/data/robots/biped.urdf" with free_flyer;
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        surface platform at (0.35, -0.1, 0.15) friction 0.6 extent (0.4, 0.6, 0.15);
        contact left_foot: l_sole on ground, points rectangle(0.16, 0.08), at (0.0, 0.1, 0.0);
        contact right_foot: r_sole on ground, points rectangle(0.16, 0.08), at (0.0, -0.1, 0.0);
        contact right_up: r_sole on platform, points rectangle(0.16, 0.08),
            x free(-0.1..0.1), y free(-0.1..0.1), yaw free(-0.3..0.3);
        phase stand: 0.8 s, 6 intervals, contacts [left_foot, right_foot];
        phase shift: 0.5..2.0 s, 8 intervals, contacts unchanged;
        phase swing: 0.5..1.5 s, 8 intervals, contacts [left_foot];
        phase land: 1.0 s, 6 intervals, contacts [left_foot, right_up];
        constraint base_wrench.fz in 300.0..400.0 during [shift];
        constraint com.z in 0.5..0.9;
        constraint rest at start of stand;
        constraint posture at end of shift { l_knee: 0.3, r_knee: 0.3 };
        constraint frame r_sole.z at end of swing = 0.25;
        options { order: 4, ne: 2, enclosure: extrema };
        initial posture { base_z: 0.75 };
        solver { max_iter: 200, tol: 1e-8, linear_solver: "mumps" };
    };
    p.resolve().expect("resolves");
    insta::assert_snapshot!(summary(&p));
}
