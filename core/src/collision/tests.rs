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
fn the_smooth_box_distance_is_a_lower_bound_within_its_stated_error() {
    let b = tilted();
    let xs = uniform(3 * 4000, 7);
    let mut face_checked = 0;
    for p in xs.chunks(3) {
        let c = Vector3::new(p[0], p[1], p[2]) * 1.2 + b.pose.trans;
        let d = exact_box(&c, &b);
        let s = ball_box(&v3(c.as_slice()), 0.0, &b);
        assert!(s <= d + 1e-12, "{s} above the distance {d} at {c:?}");
        let floor = d.min(KAPPA * d) - BOX_SMOOTHING;
        assert!(s >= floor - 1e-12, "{s} below {floor} (distance {d})");
        // Facing a face (or inside): within the smoothing of the exact distance.
        let local = b.pose.rot.transpose() * (c - b.pose.trans);
        let out = (0..3).filter(|&i| local[i].abs() > b.half[i]).count();
        if out <= 1 {
            face_checked += 1;
            assert!(s >= d - BOX_SMOOTHING - 1e-12, "{s} vs {d}");
        }
    }
    assert!(face_checked > 500, "{face_checked}");
    // Far above the top face the offset is the whole smoothing: a tight test of the sign.
    let top = b.pose.rot * Vector3::new(0.0, 0.0, 0.1 + 0.3) + b.pose.trans;
    let s = ball_box(&v3(top.as_slice()), 0.05, &b);
    assert!((s - (0.3 - 0.05 - BOX_SMOOTHING)).abs() < 1e-9, "{s}");
}

#[test]
fn kappa_is_the_worst_cosine_of_the_26_directions() {
    // Facing a corner far away, the support planes see KAPPA times the distance at worst:
    // probe directions of the positive orthant on a fine grid.
    let b = Cuboid {
        pose: Placement::identity(),
        half: [0.0; 3],
    };
    let mut worst = f64::INFINITY;
    for i in 0..=60 {
        for j in 0..=60 {
            let (th, ph) = (
                std::f64::consts::FRAC_PI_2 * i as f64 / 60.0,
                std::f64::consts::FRAC_PI_2 * j as f64 / 60.0,
            );
            let u = [th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()];
            let s = ball_box(&v3(&u.map(|v| v * 100.0)), 0.0, &b);
            worst = worst.min((s + BOX_SMOOTHING) / 100.0);
        }
    }
    assert!((KAPPA..KAPPA + 2e-3).contains(&worst), "{worst}");
}

#[test]
fn gradients_match_central_differences() {
    let b = tilted();
    for (k, p) in uniform(3 * 20, 3).chunks(3).enumerate() {
        let c: Vec<f64> = (0..3).map(|i| p[i] * 0.8 + b.pose.trans[i]).collect();
        let x = Vec3(std::array::from_fn(|i| dual_variable(c[i], 6, i)));
        let y = Vec3(std::array::from_fn(|i| {
            dual_variable(0.1 * i as f64, 6, 3 + i)
        }));
        let dual_box = ball_box(&x, 0.05, &b);
        let dual_pair = ball_ball(&x, 0.05, &y, 0.02);
        let (gb, gp) = (dual_gradient(&dual_box, 6), dual_gradient(&dual_pair, 6));
        let f = |d: usize, e: f64| {
            let mut c = c.clone();
            let mut o = vec![0.0, 0.1, 0.2];
            if d < 3 {
                c[d] += e;
            } else {
                o[d - 3] += e;
            }
            (
                ball_box(&v3(&c), 0.05, &b),
                ball_ball(&v3(&c), 0.05, &v3(&o), 0.02),
            )
        };
        for d in 0..6 {
            let h = 1e-6;
            let ((bp, pp), (bm, pm)) = (f(d, h), f(d, -h));
            let (fb, fp) = ((bp - bm) / (2.0 * h), (pp - pm) / (2.0 * h));
            assert!(
                (gb[d] - fb).abs() < 1e-6,
                "box point {k} dof {d}: {} vs {fb}",
                gb[d]
            );
            assert!(
                (gp[d] - fp).abs() < 1e-6,
                "pair point {k} dof {d}: {} vs {fp}",
                gp[d]
            );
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
