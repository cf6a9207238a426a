//! Clearance rows (`avoid`): a grid of samples lets a link through an obstacle between its
//! samples where Bernstein enclosures do not; the self-collision default pairs; bad input.

use crate::common;

use common::pendulum_under_a_beam;
use mcmotion::check::{verify, Verdict};
use mcmotion::constraints::Family;
use mcmotion::enclosure::Enclosure;
use mcmotion::nlp::Transcription;
use mcmotion::problem::{CollisionShape, ConstraintSpec, Obstacle, Problem, Scope};

fn transcription(p: &Problem) -> Transcription {
    Transcription::new(p.resolve().unwrap()).unwrap()
}

/// The smallest margin `value - lower` of the clearance rows at `x`.
fn worst_clearance_row(t: &Transcription, x: &[f64]) -> f64 {
    let g = t.evaluate(x, false).unwrap().g;
    let rows = t.plan.rows();
    let margins: Vec<f64> = rows
        .iter()
        .zip(&g)
        .filter(|(r, _)| r.family == Family::Clearance)
        .map(|(r, v)| v - r.lower)
        .collect();
    assert!(!margins.is_empty(), "no clearance rows");
    margins.into_iter().fold(f64::INFINITY, f64::min)
}

/// The smallest margin of the clearance rows of each interval (phase, interval) at `x`.
fn interval_margins(t: &Transcription, x: &[f64]) -> Vec<((usize, usize), f64)> {
    let g = t.evaluate(x, false).unwrap().g;
    let mut out: Vec<((usize, usize), f64)> = Vec::new();
    for (r, v) in t.plan.rows().iter().zip(&g) {
        if r.family != Family::Clearance {
            continue;
        }
        let at = (r.phase, r.interval.unwrap());
        match out.iter_mut().find(|(a, _)| *a == at) {
            Some((_, m)) => *m = m.min(v - r.lower),
            None => out.push((at, v - r.lower)),
        }
    }
    out
}

/// `x` with each interval's separating plane the best, for that interval's clearance rows, of
/// 720 unit directions in the pendulum's plane (x-z, every half degree) and the 26 support
/// directions: the rows of an interval depend on its own plane only.
fn best_planes(t: &Transcription, x: &[f64]) -> Vec<f64> {
    let mut dirs: Vec<[f64; 3]> = (0..720)
        .map(|i| {
            let a = (i as f64 * 0.5).to_radians();
            [a.cos(), 0.0, a.sin()]
        })
        .collect();
    for i in (0..27).filter(|&i| i != 13) {
        let m = [
            (i / 9) as f64 - 1.0,
            ((i / 3) % 3) as f64 - 1.0,
            (i % 3) as f64 - 1.0,
        ];
        let l = m.iter().map(|v| v * v).sum::<f64>().sqrt();
        dirs.push(m.map(|v| v / l));
    }
    let with = |n: &[f64; 3]| {
        let mut y = x.to_vec();
        for &v in t.layout.planes.iter().flatten().flatten() {
            for i in 0..3 {
                y[v + i] = n[i].max(0.0);
                y[v + 3 + i] = (-n[i]).max(0.0);
            }
        }
        y
    };
    let mut best: Vec<((usize, usize), f64, Vec<f64>)> = Vec::new();
    for n in &dirs {
        let y = with(n);
        for (at, m) in interval_margins(t, &y) {
            let plane: Vec<f64> = t.layout.planes[at.0][at.1]
                .iter()
                .flat_map(|&v| y[v..v + 6].to_vec())
                .collect();
            match best.iter_mut().find(|(a, _, _)| *a == at) {
                Some(b) if b.1 >= m => {}
                Some(b) => *b = (at, m, plane),
                None => best.push((at, m, plane)),
            }
        }
    }
    let mut y = x.to_vec();
    for ((j, k), _, plane) in best {
        for (p, &v) in t.layout.planes[j][k].iter().enumerate() {
            y[v..v + 6].copy_from_slice(&plane[6 * p..6 * p + 6]);
        }
    }
    y
}

#[test]
fn a_grid_passes_its_samples_through_the_beam_and_bernstein_does_not() {
    // The straight swing of the initial guess: its upper link meets the beam at the top.
    // Every interval's separating plane is the best there is for its rows (for a Grid(1) row,
    // the sample's nearest-point direction is among the candidates up to half a degree).
    let grid = transcription(&pendulum_under_a_beam(Enclosure::Grid(1), 4));
    let x = best_planes(&grid, &grid.start.x);
    assert!(
        worst_clearance_row(&grid, &x) > 0.0,
        "the one-sample grid sees the beam: {}",
        worst_clearance_row(&grid, &x)
    );
    let report = verify(&grid, &x, 200);
    let c = report
        .family(Family::Clearance)
        .expect("clearance verified");
    assert!(c.worst > 0.01, "the verifier finds no penetration: {c:?}");
    let at = c.at.as_ref().unwrap();
    assert!(at.item.starts_with("link2 / beam"), "{at:?}");
    // At the top, where the grid does not look: the knot t = T / 2.
    let half = grid.start.x[grid.layout.duration[0].unwrap()] / 2.0;
    assert!((at.t - half).abs() < 0.02 * half, "{} vs {half}", at.t);

    // The Bernstein rows enclose each row over its whole interval, knots included, where the
    // link is in the beam whatever the plane: no plane makes them hold.
    let bernstein = transcription(&pendulum_under_a_beam(Enclosure::Bernstein, 4));
    let xb = best_planes(&bernstein, &bernstein.start.x);
    assert_eq!(xb.len(), x.len());
    assert!(
        worst_clearance_row(&bernstein, &xb) < 0.0,
        "the Bernstein rows accept the straight swing: {}",
        worst_clearance_row(&bernstein, &xb)
    );
}

/// The smallest verified distance (m) of the solve's one clearance pair, which the family
/// line gives too.
fn min_distance(s: &mcmotion::solve::Solution, d_min: f64) -> f64 {
    let pairs = &s.report.clearance;
    assert_eq!(pairs.len(), 1);
    assert_eq!(
        (pairs[0].pair.as_str(), pairs[0].min),
        ("link2 / beam", d_min)
    );
    let from_family = d_min - s.report.family(Family::Clearance).unwrap().worst_abs;
    assert!((pairs[0].distance - from_family).abs() < 1e-12);
    pairs[0].distance
}

/// The exact signed distance from the centre of the top face of `link2`'s URDF box to the
/// beam, smallest over 2000 instants of the motion.
fn link_top_in_beam(s: &mcmotion::solve::Solution) -> f64 {
    let m = &s.transcription.resolved.model;
    let f = &m.frames[m.frame_id("link2").unwrap()];
    let top = f.placement.rot * nalgebra::Vector3::new(0.0, 0.0, 0.2) + f.placement.trans;
    let (centre, half) = (nalgebra::Vector3::new(0.0, 0.0, 0.32), [0.15, 0.02, 0.03]);
    (0..=2000)
        .map(|i| {
            let st = s
                .trajectory
                .state(s.trajectory.duration() * i as f64 / 2000.0);
            let kin = mcmotion::core::dynamics::forward_kinematics(m, &st.q);
            let p = kin.point(f.body, &top).re() - centre;
            let q: Vec<f64> = (0..3).map(|k| p[k].abs() - half[k]).collect();
            let outside = q.iter().map(|v| v.max(0.0).powi(2)).sum::<f64>().sqrt();
            outside + q.iter().fold(f64::NEG_INFINITY, |a, v| a.max(*v)).min(0.0)
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn a_bernstein_solve_clears_the_beam_and_a_grid_solve_goes_through_it() {
    use mcmotion::solve::{solve, SolveSettings};
    let settings = SolveSettings::default();
    let mut out = Vec::new();
    for mode in [
        Enclosure::Bernstein,
        Enclosure::Extrema,
        Enclosure::Grid(1),
        Enclosure::Grid(5),
    ] {
        let s = solve(&pendulum_under_a_beam(mode, 12), &settings).unwrap();
        assert!(s.succeeded(), "{mode:?}: {:?} {:?}", s.status, s.worst_rows);
        let (d, top) = (min_distance(&s, 0.01), link_top_in_beam(&s));
        let row = s.report.clearance[0].row.expect("the rows evaluate");
        eprintln!(
            "{mode:?}: {} rows, {} iterations, swing {:.3} s, smallest distance {d:.5} m \
             (balls), {top:.5} m (top of the link's box, exact), smallest row {row:.5} m",
            s.transcription.plan.m,
            s.iterations,
            s.trajectory.duration()
        );
        out.push((mode, d, s.trajectory.duration(), s.report.worst(), top));
        // The proof bounds the separating-plane rows, which are at most the distance.
        let verdict = s.report.family(Family::Clearance).unwrap().verdict;
        match mode {
            Enclosure::Bernstein => assert_eq!(verdict, Verdict::Proved, "{mode:?}"),
            Enclosure::Grid(1) => assert_eq!(verdict, Verdict::Violated, "{mode:?}"),
            _ => {}
        }
        if mode == Enclosure::Bernstein {
            // The rows hold, and bound the sampled distance from below: the plane is exact
            // facing the beam, so what is left between them is the enclosure's (a few mm).
            assert!(row >= 0.01 - 1e-6 && row <= d, "row {row}, distance {d}");
            assert!(d - row < 5e-3, "row {row}, distance {d}");
        }
    }
    let (_, db, tb, worst, top) = out[0];
    assert!(
        db >= 0.01 && worst <= 1e-9,
        "Bernstein: smallest distance {db}"
    );
    assert!(top >= db, "the balls cover the link: {top} < {db}");
    let (_, dg, tg, _, top) = out[2];
    assert!(dg < 0.0, "Grid(1): smallest distance {dg}, no penetration");
    // Not only the covering balls: the top of the link itself enters the beam.
    assert!(
        top < -0.005,
        "Grid(1): the link's top stays {top} m from the beam"
    );
    // Seeing less of each interval, the one-sample grid allows a faster swing.
    assert!(tg < tb);
}

fn without_avoid(mut p: Problem) -> Problem {
    p.constraints
        .retain(|c| !matches!(c, ConstraintSpec::Avoid { .. }));
    p
}

fn avoid_self(except: &[(&str, &str)]) -> ConstraintSpec {
    ConstraintSpec::AvoidSelf {
        min: 0.0,
        pairs: None,
        except: except
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect(),
        scope: Scope::All,
    }
}

fn pair_labels(p: &Problem) -> Vec<String> {
    let r = p.resolve().unwrap();
    r.clearance.pairs.iter().map(|c| c.label.clone()).collect()
}

#[test]
fn self_collision_takes_every_non_adjacent_pair_with_shapes_less_the_exceptions() {
    // URDF boxes on base_link, link1, link2 (a chain): only the two ends are not adjacent.
    let mut p = without_avoid(pendulum_under_a_beam(Enclosure::Bernstein, 4));
    p.constrain(avoid_self(&[]));
    assert_eq!(pair_labels(&p), ["base_link / link2"]);
    let r = p.resolve().unwrap();
    // One ball for the base's cube, four along link2.
    assert_eq!(r.clearance.terms.len(), 4);
    // A declared sphere on link3 (welded to link2): clear of the base, not of link1 or link2.
    p.collision(CollisionShape::sphere("link3", 0.03, [0.0; 3]));
    assert_eq!(pair_labels(&p), ["base_link / link2", "base_link / link3"]);
    let mut q = without_avoid(pendulum_under_a_beam(Enclosure::Bernstein, 4));
    q.constrain(avoid_self(&[("link2", "base_link")]));
    assert!(pair_labels(&q).is_empty());
}

/// The error message of resolving `p`.
fn error(p: &Problem) -> String {
    p.resolve().unwrap_err().to_string()
}

fn with(c: ConstraintSpec) -> Problem {
    let mut p = without_avoid(pendulum_under_a_beam(Enclosure::Bernstein, 4));
    p.constrain(c);
    p
}

fn avoid(link: &str, obstacle: &str, min: f64) -> ConstraintSpec {
    ConstraintSpec::Avoid {
        link: link.into(),
        with: obstacle.into(),
        min,
        scope: Scope::All,
    }
}

#[test]
fn bad_clearance_input_is_a_clear_error() {
    let e = error(&with(avoid("lnk2", "beam", 0.01)));
    assert!(e.contains("`lnk2`") && e.contains("link2"), "{e}");
    let e = error(&with(avoid("link2", "bem", 0.01)));
    assert!(
        e.contains("obstacle or surface `bem`") && e.contains("beam"),
        "{e}"
    );
    let e = error(&with(avoid("link2", "beam", -0.01)));
    assert!(
        e.contains("avoid link2 / beam: min -0.01 is negative"),
        "{e}"
    );
    let e = error(&with(avoid("joint1", "beam", 0.01)));
    assert!(e.contains("`joint1` is a joint frame"), "{e}");
    let mut p = with(avoid("link2", "ground", 0.01));
    p.surface(mcmotion::problem::Surface::ground(0.8));
    assert!(
        error(&p).contains("surface `ground` has no extent"),
        "{}",
        error(&p)
    );
    let mut p = with(avoid("link2", "beam", 0.01));
    p.obstacle(Obstacle::new("beam", [0.0; 3], [0.0; 3], [0.1; 3]));
    assert!(
        error(&p).contains("duplicate obstacle or surface `beam`"),
        "{}",
        error(&p)
    );
    let mut p = with(avoid("link2", "beam", 0.01));
    p.obstacle(Obstacle::new("slab", [0.0; 3], [0.0; 3], [0.1, 0.0, 0.1]));
    assert!(
        error(&p).contains("obstacle `slab`: size 0 must be positive"),
        "{}",
        error(&p)
    );
    let mut p = with(avoid("link2", "beam", 0.01));
    p.collision(CollisionShape::sphere("link1", -0.02, [0.0; 3]));
    assert!(
        error(&p).contains("collision shape of `link1`: size -0.02"),
        "{}",
        error(&p)
    );
    let e = error(&with(ConstraintSpec::Avoid {
        link: "link2".into(),
        with: "beam".into(),
        min: 0.01,
        scope: Scope::Phases(vec![]),
    }));
    assert!(
        e.contains("avoid link2 with beam: its phase list is empty"),
        "{e}"
    );
    let e = error(&with(ConstraintSpec::AvoidSelf {
        min: 0.0,
        pairs: Some(vec![("link1".into(), "link3".into())]),
        except: vec![],
        scope: Scope::All,
    }));
    assert!(
        e.contains("link `link3` has no collision shape; declare one"),
        "{e}"
    );
}

#[test]
fn mesh_only_and_massless_links_are_named() {
    // The UR5's collisions are all meshes.
    let mut p = common::arm(Enclosure::Bernstein);
    p.obstacle(Obstacle::new("box", [0.5, 0.0, 0.2], [0.0; 3], [0.2; 3]))
        .constrain(avoid("forearm_link", "box", 0.02));
    let e = error(&p);
    assert!(
        e.contains("link `forearm_link` has only mesh collision shapes"),
        "{e}"
    );
    // A declared sphere makes it usable.
    p.collision(CollisionShape::sphere(
        "forearm_link",
        0.06,
        [0.0, 0.0, 0.2],
    ));
    assert_eq!(p.resolve().unwrap().clearance.terms.len(), 1);
    // A moving link without mass.
    let urdf = r#"<robot name="ghost">
      <link name="base"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
      <link name="ghost"/>
      <joint name="j" type="revolute"><parent link="base"/><child link="ghost"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    </robot>"#;
    let model =
        mcmotion::core::Model::from_urdf_str(urdf, mcmotion::core::BaseKind::Fixed).unwrap();
    let mut p = Problem::new(model);
    p.phase(mcmotion::problem::Phase::new(
        "move",
        mcmotion::problem::Duration::Fixed(1.0),
        2,
        &[],
    ))
    .collision(CollisionShape::sphere("ghost", 0.05, [0.0; 3]));
    let e = error(&p);
    assert!(
        e.contains("collision shape of `ghost`: the link has no mass"),
        "{e}"
    );
}

#[test]
fn motion_macro_states_the_same_clearance_as_the_builder() {
    let m = mcmotion::motion! {
        robot "../tests/data/robots/double_pendulum_simple.urdf" with fixed_base;
        obstacle beam at (0.0, 0.0, 0.33) size (0.3, 0.04, 0.06);
        obstacle post at (0.2, 0.0, 0.0) rpy (0.0, 0.0, 0.5) size (0.05, 0.05, { 0.2 * 2.0 });
        collision link3: capsule(0.02, 0.05) at (0.0, 0.0, 0.01) rpy (0.0, 1.0, 0.0);
        phase swing: 0.3..3.0 s, 4 intervals, contacts [];
        avoid link2 with beam min 0.01;
        avoid link3 with post min 0.02 during [swing];
        avoid self except [(link2, base_link)];
        avoid self min 0.005 pairs [(base_link, link3)];
    };
    let mut b = Problem::new((*m.model).clone());
    let pair = |a: &str, b: &str| (a.to_string(), b.to_string());
    b.obstacle(Obstacle::new(
        "beam",
        [0.0, 0.0, 0.33],
        [0.0; 3],
        [0.3, 0.04, 0.06],
    ))
    .obstacle(Obstacle::new(
        "post",
        [0.2, 0.0, 0.0],
        [0.0, 0.0, 0.5],
        [0.05, 0.05, 0.4],
    ))
    .collision(CollisionShape::capsule(
        "link3",
        0.02,
        0.05,
        [0.0, 0.0, 0.01],
        [0.0, 1.0, 0.0],
    ))
    .constrain(avoid("link2", "beam", 0.01))
    .constrain(ConstraintSpec::Avoid {
        link: "link3".into(),
        with: "post".into(),
        min: 0.02,
        scope: Scope::phases(&["swing"]),
    })
    .constrain(ConstraintSpec::AvoidSelf {
        min: mcmotion::problem::SELF_CLEARANCE,
        pairs: None,
        except: vec![pair("link2", "base_link")],
        scope: Scope::All,
    })
    .constrain(ConstraintSpec::AvoidSelf {
        min: 0.005,
        pairs: Some(vec![pair("base_link", "link3")]),
        except: vec![],
        scope: Scope::All,
    });
    assert_eq!(m.obstacles, b.obstacles);
    assert_eq!(m.collision_shapes, b.collision_shapes);
    assert_eq!(m.constraints, b.constraints);
    let r = m.resolve().unwrap();
    let labels: Vec<&str> = r.clearance.pairs.iter().map(|p| p.label.as_str()).collect();
    assert_eq!(
        labels,
        [
            "link2 / beam",
            "link3 / post",
            "base_link / link3",
            "base_link / link3"
        ]
    );
}

#[test]
fn obstacles_are_written_with_the_surfaces_for_the_viewer() {
    use mcmotion::solve::{solve, SolveSettings};
    let sol = solve(
        &pendulum_under_a_beam(Enclosure::Grid(1), 4),
        &SolveSettings::default(),
    )
    .unwrap();
    let rec = mcmotion::output::record(&sol, 0.05).unwrap();
    let beam = rec
        .surfaces
        .iter()
        .find(|s| s.name == "beam")
        .expect("the beam");
    // Its top face's centre, the box below it.
    assert_eq!(beam.translation, [0.0, 0.0, 0.35]);
    assert_eq!(beam.extent, Some([0.3, 0.04, 0.06]));
    // The separating planes, one per interval (link2's one URDF box), named, in the JSON.
    assert_eq!(rec.planes.len(), 4);
    let json = serde_json::to_value(&rec).unwrap();
    let planes = json["planes"].as_array().unwrap();
    assert_eq!(planes[3]["name"], "link2 / beam, shape 0");
    assert_eq!(planes[3]["interval"], 3);
    assert_eq!(planes[3]["phase"], "swing");
}

/// The pendulum held still with `link2` a fork round a post: two prongs (spheres of 1 cm,
/// 8 cm apart along the joint axis, declared as two shapes) 2 cm from either side of a 2 cm
/// box between them, clear by at least 5 mm.
fn fork_round_a_post() -> (Problem, [f64; 3]) {
    use mcmotion::problem::{Duration, Phase};
    let mut p = without_avoid(pendulum_under_a_beam(Enclosure::Bernstein, 4));
    p.constraints.retain(|c| {
        !matches!(
            c,
            ConstraintSpec::Posture { .. } | ConstraintSpec::Rest { .. }
        )
    });
    p.obstacles.clear();
    p.phases.clear();
    p.phase(Phase::new("hold", Duration::Fixed(0.5), 3, &[]));
    let q = [0.3, 0.5];
    common::rest_to_rest(&mut p, "hold", &["joint1", "joint2"], &q, &q);
    let m = &p.model;
    let f = &m.frames[m.frame_id("link2").unwrap()];
    let kin = mcmotion::core::dynamics::forward_kinematics(m, &q);
    let local = nalgebra::Vector3::new(0.0, 0.0, 0.1);
    let post = kin
        .point(f.body, &(f.placement.rot * local + f.placement.trans))
        .re();
    for x in [-0.04, 0.04] {
        p.collision(CollisionShape::sphere("link2", 0.01, [x, 0.0, 0.1]));
    }
    p.obstacle(Obstacle::new(
        "post",
        [post.x, post.y, post.z],
        [0.0; 3],
        [0.02; 3],
    ))
    .constrain(avoid("link2", "post", 0.005));
    (p, [post.x, post.y, post.z])
}

#[test]
fn each_shape_of_a_link_has_its_own_plane_so_a_fork_clears_a_post_between_its_prongs() {
    use mcmotion::solve::{solve, SolveSettings};
    let (p, post) = fork_round_a_post();
    let t = transcription(&p);
    let c = &t.resolved.clearance;
    assert_eq!(c.planes.len(), 2, "{:?}", c.planes);
    assert!(t.layout.planes[0].iter().all(|k| k.len() == 2));
    // The start planes, one per prong, already make every row hold: 2 cm against 5 mm (less
    // the Bernstein margin's floor of 1 mm, the series being constant).
    let start = worst_clearance_row(&t, &t.start.x);
    assert!(start > 0.013 && start <= 0.015 + 1e-12, "{start}");
    // One plane for both prongs could not: its rows for the two sum to -2 (h + r) < 0.
    let prongs: Vec<(nalgebra::Vector3<f64>, f64)> = [-0.04, 0.04]
        .map(|x| (nalgebra::Vector3::new(post[0] + x, post[1], post[2]), 0.01))
        .to_vec();
    let b = mcmotion::core::collision::Cuboid {
        pose: mcmotion::core::Placement::from_xyz_rpy(post, [0.0; 3]),
        half: [0.01; 3],
    };
    let one = mcmotion::core::collision::initial_plane(&prongs, &[], &b);
    let rows: Vec<f64> = prongs
        .iter()
        .map(|(c, r)| {
            mcmotion::core::collision::ball_plane(
                &mcmotion::core::spatial::Vec3::from_f64(c),
                *r,
                &b,
                &one,
            )
        })
        .collect();
    assert!(
        rows.iter().any(|r| *r < 0.0),
        "one plane separates both: {rows:?}"
    );

    let s = solve(&p, &SolveSettings::default()).unwrap();
    assert!(s.succeeded(), "{:?} {:?}", s.status, s.worst_rows);
    let pair = &s.report.clearance[0];
    assert!((pair.distance - 0.02).abs() < 1e-6, "{pair:?}");
    // The planes as written: two per interval, named by shape, facing their prong along the
    // joint axis, the post on one side and the prong's ball its radius and the clearance
    // beyond the other.
    assert_eq!(s.planes.len(), 2 * 3);
    let dot = |n: &[f64; 3], p: &[f64; 3]| (0..3).map(|i| n[i] * p[i]).sum::<f64>();
    for v in &s.planes {
        assert!(v.name.starts_with("link2 / post, shape "), "{}", v.name);
        let x = if v.name.ends_with("shape 0") {
            -1.0
        } else {
            1.0
        };
        assert!((v.normal[0] - x).abs() < 1e-3, "{v:?}");
        let prong = [post[0] + 0.04 * x, post[1], post[2]];
        assert!(dot(&v.normal, &prong) - v.offset >= 0.015 - 1e-9, "{v:?}");
        for i in 0..8 {
            let corner: [f64; 3] =
                std::array::from_fn(|k| post[k] + if i >> k & 1 == 1 { 0.01 } else { -0.01 });
            assert!(dot(&v.normal, &corner) <= v.offset + 1e-12, "{v:?}");
        }
    }
}
