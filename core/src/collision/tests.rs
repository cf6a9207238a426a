//! Unit tests of the collision balls and distances, and their derivatives.

use super::*;
use crate::model::{Geometry, Placement};
use crate::scalar::{dual_gradient, dual_variable};
use crate::spatial::Vec3;
use crate::Jet;
use nalgebra::Vector3;

/// Deterministic pseudo-random numbers in [-1, 1] (LCG).
fn uniform(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            2.0 * ((s >> 11) as f64 / (1u64 << 53) as f64) - 1.0
        })
        .collect()
}

/// A tilted box for the distance tests.
fn tilted() -> Cuboid {
    Cuboid {
        pose: Placement::from_xyz_rpy([0.3, -0.2, 0.5], [0.2, -0.4, 0.9]),
        half: [0.4, 0.25, 0.1],
    }
}

/// The exact signed distance from world point `c` to a box.
fn exact_box(c: &Vector3<f64>, b: &Cuboid) -> f64 {
    let p = b.pose.rot.transpose() * (c - b.pose.trans);
    let q: Vec<f64> = (0..3).map(|i| p[i].abs() - b.half[i]).collect();
    let outside: f64 = q.iter().map(|v| v.max(0.0).powi(2)).sum::<f64>().sqrt();
    outside + q.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v)).min(0.0)
}

fn v3(p: &[f64]) -> Vec3<f64> {
    Vec3([p[0], p[1], p[2]])
}

#[test]
fn ball_ball_is_the_distance_of_the_surfaces() {
    let d = ball_ball(&v3(&[0.0, 0.0, 0.0]), 0.1, &v3(&[0.3, 0.4, 0.0]), 0.15);
    assert!((d - 0.25).abs() < 2e-9);
    let overlap = ball_ball(&v3(&[0.0; 3]), 0.2, &v3(&[0.1, 0.0, 0.0]), 0.2);
    assert!((overlap + 0.3).abs() < 2e-9);
    // Where the centres meet: smooth, a lower bound, and finite derivatives.
    let x = Vec3(std::array::from_fn(|i| dual_variable(0.0, 3, i)));
    let same = ball_ball(&x, 0.1, &Vec3::from_f64(&Vector3::zeros()), 0.1);
    assert!(same.re <= -0.2 && same.re > -0.2 - 2e-9, "{}", same.re);
    assert!(dual_gradient(&same, 3).iter().all(|g| g.is_finite()));
}

#[test]
fn the_box_distance_is_exact_inside_and_facing_faces_edges_and_corners() {
    // An axis-aligned box of half extents (0.4, 0.25, 0.1) at (1, 2, 3): closed forms.
    let b = Cuboid {
        pose: Placement::from_xyz_rpy([1.0, 2.0, 3.0], [0.0; 3]),
        half: [0.4, 0.25, 0.1],
    };
    let at = |p: [f64; 3], r: f64| ball_box(&v3(&[p[0] + 1.0, p[1] + 2.0, p[2] + 3.0]), r, &b);
    // Inside: minus the depth below the nearest face (z: 0.1 - 0.02), less the radius.
    assert!((at([0.1, -0.05, 0.02], 0.0) + 0.08).abs() < 1e-15);
    assert!((at([0.1, -0.05, 0.02], 0.03) + 0.11).abs() < 1e-15);
    // Facing the +x face, 0.3 away; the -y face, 0.05 away.
    assert!((at([0.7, 0.1, -0.05], 0.05) - 0.25).abs() < 1e-15);
    assert!((at([0.0, -0.3, 0.0], 0.0) - 0.05).abs() < 1e-15);
    // Facing the (+x, +z) edge: (0.3, 0.4) off it.
    assert!((at([0.7, 0.0, 0.5], 0.0) - 0.5).abs() < 1e-15);
    // Facing the (-x, +y, -z) corner: (0.2, 0.3, 0.6) off it (sqrt 0.49 = 0.7).
    assert!((at([-0.6, 0.55, -0.7], 0.1) - 0.6).abs() < 1e-15);
    // The same on a tilted box against its own closed form, everywhere around it.
    let t = tilted();
    for p in uniform(3 * 2000, 7).chunks(3) {
        let c = Vector3::new(p[0], p[1], p[2]) * 1.2 + t.pose.trans;
        let d = ball_box(&v3(c.as_slice()), 0.02, &t);
        assert!(
            (d - (exact_box(&c, &t) - 0.02)).abs() < 1e-14,
            "{d} at {c:?}"
        );
    }
}

/// `max over |n| <= 1` of the plane row, by brute force: the best of 4000 directions on a
/// Fibonacci sphere, then a compass search on the angles down to 1e-10 rad.
fn best_plane_row(c: &Vector3<f64>, r: f64, b: &Cuboid) -> f64 {
    let row = |th: f64, ph: f64| {
        let n = Vector3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
        ball_plane(&v3(c.as_slice()), r, b, &plane_of(&n))
    };
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let mut best = (f64::NEG_INFINITY, 0.0, 0.0);
    for i in 0..4000 {
        let z = 1.0 - 2.0 * (i as f64 + 0.5) / 4000.0;
        let (th, ph) = (z.acos(), golden * i as f64);
        let v = row(th, ph);
        if v > best.0 {
            best = (v, th, ph);
        }
    }
    let mut step = 0.05;
    while step > 1e-10 {
        let (v, th, ph) = best;
        let moves = [(step, 0.0), (-step, 0.0), (0.0, step), (0.0, -step)];
        match moves
            .iter()
            .map(|(a, z)| (row(th + a, ph + z), th + a, ph + z))
            .find(|m| m.0 > v)
        {
            Some(m) => best = m,
            None => step /= 2.0,
        }
    }
    best.0
}

#[test]
fn the_best_separating_plane_is_the_exact_distance_outside_the_box() {
    let b = tilted();
    let mut checked = [0; 4];
    for p in uniform(3 * 300, 13).chunks(3) {
        let c = Vector3::new(p[0], p[1], p[2]) * 1.5 + b.pose.trans;
        let d = exact_box(&c, &b);
        if d <= 0.0 {
            continue;
        }
        let local = b.pose.rot.transpose() * (c - b.pose.trans);
        checked[(0..3).filter(|&i| local[i].abs() > b.half[i]).count()] += 1;
        // The maximum over the plane variables (brute force) is the distance, less the radius.
        let best = best_plane_row(&c, 0.05, &b);
        assert!((best - (d - 0.05)).abs() < 1e-6, "{best} vs {d} at {c:?}");
        // At the nearest-point direction the row is the distance less the radius, exactly.
        let n = nearest_direction(&c, &b).unwrap();
        let at = ball_plane(&v3(c.as_slice()), 0.05, &b, &plane_of(&n));
        assert!((at - (d - 0.05)).abs() < 1e-12, "{at} vs {d}");
        // Any feasible variables (|n| <= 1, n+ and n- overlapping) give at most that.
        let u = uniform(6, (1000.0 * d) as u64);
        let mut plane: [f64; 6] = std::array::from_fn(|i| 0.5 * (u[i] + 1.0));
        let norm = plane_norm(&plane).sqrt();
        if norm > 1.0 {
            plane.iter_mut().for_each(|v| *v /= norm);
        }
        assert!(ball_plane(&v3(c.as_slice()), 0.05, &b, &plane) <= d - 0.05 + 1e-12);
    }
    // Facing faces, edges and corners all occur.
    assert!(checked[1..].iter().all(|&k| k > 10), "{checked:?}");
    // The starting plane of a ball facing the +x face is that face's: the exact distance.
    let c = b.pose.rot * Vector3::new(0.9, 0.05, 0.0) + b.pose.trans;
    let plane = initial_plane(&[(c, 0.05)], &[], &b);
    assert_eq!(plane, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    // Facing an edge, the nearest-point direction beats every support direction.
    let c = b.pose.rot * Vector3::new(0.7, 0.0, 0.5) + b.pose.trans;
    let plane = initial_plane(&[(c, 0.05)], &[c], &b);
    let row = ball_plane(&v3(c.as_slice()), 0.05, &b, &plane);
    assert!((row - (exact_box(&c, &b) - 0.05)).abs() < 1e-12, "{row}");
    assert!((plane_norm(&plane) - 1.0).abs() < 1e-12);
}

#[test]
fn gradients_match_central_differences() {
    // Parameters: the centre (0..3), the other ball's centre (3..6), the plane (6..12).
    let b = tilted();
    let plane0 = [0.6, 0.0, 0.64, 0.0, 0.48, 0.1];
    for (k, p) in uniform(3 * 20, 3).chunks(3).enumerate() {
        let c: Vec<f64> = (0..3).map(|i| p[i] * 0.8 + b.pose.trans[i]).collect();
        let x = Vec3(std::array::from_fn(|i| dual_variable(c[i], 12, i)));
        let y = Vec3(std::array::from_fn(|i| {
            dual_variable(0.1 * i as f64, 12, 3 + i)
        }));
        let plane = std::array::from_fn(|i| dual_variable(plane0[i], 12, 6 + i));
        let dual_box = ball_plane(&x, 0.05, &b, &plane);
        let dual_pair = ball_ball(&x, 0.05, &y, 0.02);
        let dual_norm = plane_norm(&plane);
        let (gb, gp, gn) = (
            dual_gradient(&dual_box, 12),
            dual_gradient(&dual_pair, 12),
            dual_gradient(&dual_norm, 12),
        );
        let f = |d: usize, e: f64| {
            let mut c = c.clone();
            let mut o = vec![0.0, 0.1, 0.2];
            let mut pl = plane0;
            match d {
                0..3 => c[d] += e,
                3..6 => o[d - 3] += e,
                _ => pl[d - 6] += e,
            }
            (
                ball_plane(&v3(&c), 0.05, &b, &pl),
                ball_ball(&v3(&c), 0.05, &v3(&o), 0.02),
                plane_norm(&pl),
            )
        };
        for d in 0..12 {
            let h = 1e-6;
            let ((bp, pp, np), (bm, pm, nm)) = (f(d, h), f(d, -h));
            let fd = [bp - bm, pp - pm, np - nm].map(|v| v / (2.0 * h));
            for (what, g, fd) in [
                ("plane row", &gb, fd[0]),
                ("pair", &gp, fd[1]),
                ("norm", &gn, fd[2]),
            ] {
                assert!(
                    (g[d] - fd).abs() < 1e-6,
                    "{what}, point {k}, parameter {d}: {} vs {fd}",
                    g[d]
                );
            }
        }
    }
}

#[test]
fn jets_are_the_taylor_series_of_the_distance_along_a_path() {
    // A centre crossing from the side of the box to above it: p(t) = p0 + v t + a t^2.
    let b = tilted();
    let p0 = b.pose.rot * Vector3::new(0.45, 0.0, 0.12) + b.pose.trans;
    let v = b.pose.rot * Vector3::new(-0.3, 0.1, 0.2);
    let a = Vector3::new(0.05, -0.1, 0.2);
    let path = |t: f64| p0 + v * t + a * (t * t);
    let jet = Vec3(std::array::from_fn(|i| {
        Jet::<f64, 4>::from_fn(|k| [p0[i], v[i], a[i], 0.0, 0.0][k])
    }));
    // The exact distance (facing an edge here) has the series of its closed form.
    let s = ball_box(&jet, 0.03, &b);
    let f = |t: f64| ball_box(&v3(path(t).as_slice()), 0.03, &b);
    let h = 1e-3;
    let d1 = (f(h) - f(-h)) / (2.0 * h);
    let d2 = (f(h) - 2.0 * f(0.0) + f(-h)) / (h * h);
    assert!((s.coeff(0) - f(0.0)).abs() < 1e-14);
    assert!((s.coeff(1) - d1).abs() < 1e-5, "{} vs {d1}", s.coeff(1));
    assert!(
        (s.coeff(2) - d2 / 2.0).abs() < 1e-3,
        "{} vs {}",
        s.coeff(2),
        d2 / 2.0
    );
    // A plane row is linear in the centre: its series is the path's, exactly (degree 2).
    let n = nearest_direction(&p0, &b).unwrap();
    let plane = plane_of(&n).map(Jet::<f64, 4>::constant);
    let row = ball_plane(&jet, 0.03, &b, &plane);
    let (vl, al) = (b.pose.rot.transpose() * v, b.pose.rot.transpose() * a);
    assert!(
        (row.coeff(0) - f(0.0)).abs() < 1e-14,
        "the nearest plane is exact"
    );
    assert!((row.coeff(1) - n.dot(&vl)).abs() < 1e-14);
    assert!((row.coeff(2) - n.dot(&al)).abs() < 1e-14);
    assert!(*row.coeff(3) == 0.0 && *row.coeff(4) == 0.0);
    let pair = ball_ball(&jet, 0.03, &Vec3::from_f64(&b.pose.trans), 0.0);
    let g = |t: f64| (path(t) - b.pose.trans).norm() - 0.03;
    assert!((pair.coeff(1) - (g(h) - g(-h)) / (2.0 * h)).abs() < 1e-6);
}

/// Whether world point `x` (link frame) lies in some ball of `balls`.
fn covered(balls: &[Ball], x: &Vector3<f64>) -> bool {
    balls
        .iter()
        .any(|b| (x - b.center).norm() <= b.radius + 1e-12)
}

#[test]
fn covers_enclose_their_shapes_within_the_stated_excess() {
    let origin = Placement::from_xyz_rpy([0.1, 0.0, -0.05], [0.3, 0.0, 0.5]);
    let rs = uniform(3 * 3000, 11);
    // Capsule: points within r of the axis segment.
    let (r, l) = (0.05, 0.3);
    let cap = cover(
        &Geometry::Capsule {
            radius: r,
            length: l,
        },
        &origin,
    )
    .unwrap();
    assert!(cap.iter().all(|b| b.radius <= 1.0607 * r));
    let cyl = cover(
        &Geometry::Cylinder {
            radius: r,
            length: l,
        },
        &origin,
    )
    .unwrap();
    assert_eq!(cap, cyl);
    for u in rs.chunks(3) {
        let z = u[2] * (l / 2.0 + r);
        let axis = Vector3::new(0.0, 0.0, z.clamp(-l / 2.0, l / 2.0));
        let off = Vector3::new(u[0], u[1], z) - Vector3::new(0.0, 0.0, axis.z);
        let x = if off.norm() <= r {
            axis + off
        } else {
            axis + off * (r / off.norm())
        };
        assert!(covered(&cap, &(origin.rot * x + origin.trans)), "{x:?}");
    }
    // Box: every point of it, and the corners.
    let size = [0.23, 0.14, 0.03];
    let bx = cover(&Geometry::Box { size }, &origin).unwrap();
    assert!(bx.len() <= 64, "{}", bx.len());
    for u in rs
        .chunks(3)
        .chain([[1.0, 1.0, 1.0], [-1.0, 1.0, -1.0]].iter().map(|c| &c[..]))
    {
        let x = Vector3::new(u[0] * size[0], u[1] * size[1], u[2] * size[2]) / 2.0;
        assert!(covered(&bx, &(origin.rot * x + origin.trans)), "{x:?}");
    }
    let one = cover(&Geometry::Sphere { radius: 0.07 }, &origin).unwrap();
    assert_eq!(one.len(), 1);
    assert!((one[0].center - origin.trans).norm() < 1e-15 && one[0].radius == 0.07);
    let mesh = Geometry::Mesh {
        filename: "a.stl".into(),
        scale: [1.0; 3],
    };
    assert!(cover(&mesh, &origin).is_none());
}
