//! Continuous forces where the stance changes (issue 34): a contact made at a phase's start,
//! or broken at its end, while other contacts carry the robot across the boundary
//! (`Resolved::fades`, decided once per problem), fades in or out with a presence `rho` of
//! the phase fraction `s`: `(1 - (1 - s)^4)^2` rising from 0 at the start, its mirror
//! falling to 0 at the end. Flat at both ends, so a force also
//! leaves and arrives with zero slope; most of the change is within the phase's first (or
//! last) 40 %, so the contact carries its full share over the rest of it.
//!
//! The forces blend the paper's least-norm distributions (Eq. 8-10) over the contact sets
//! the fading contacts allow: `F = sum_S w_S F_S`, `S` running over the subsets of the fading
//! contacts, `F_S` the distribution of D2 over the kept contacts and `S`, `w_S` the product of
//! `rho` over `S` and `1 - rho` over the others. Each `F_S` supplies D2 and the weights sum
//! to one, so `F` supplies D2; a fading contact's force is `rho` times its share (the blend
//! over the sets that hold it), so it is zero where `rho` is; and at a boundary the blend is
//! the one distribution over the contacts carried across, on both sides (the layout shares
//! their betas). A set with too few points to carry a wrench (no kept contact, none of the
//! fading ones) is left out and the weights renormalised.
//!
//! The friction rows bound a fading contact's share, which is its force's direction where
//! `rho` is zero (the cone and the pyramid are invariant to positive scaling): at the
//! breaking instant that is its share in the distribution that still holds it, the row the
//! unblended formulation holds there too. Why a blend and this ramp, with what was measured
//! against the others (a presence as a weight inside one distribution, a smoothstep over the
//! whole phase): docs/decisions.md, stop 40. Over the whole phase as one polynomial: a ramp
//! ending inside an interval would not be one polynomial there, and one ending at an
//! interval's end would change with the interval count. Without a contact carried across (a
//! flight phase next door, or an instant switch) nothing fades: next to a flight phase D2
//! itself is near zero at the boundary.

use super::contact_forces::{distribute, ContactPoint};
use crate::problem::{Resolved, CARRY_POINTS};
use mcmotion_core::spatial::{Force, Vec3};
use mcmotion_core::{Jet, Scalar};
use std::ops::Range;

/// The presence of each slot of phase `j` at the phase fraction `s` (`0` its start, `1` its
/// end), on any scalar: a value, a series in time, a Taylor model; `None` where it is 1.
pub fn presence<T: Scalar>(r: &Resolved, j: usize, s: &T) -> Vec<Option<T>> {
    (r.fades[j].iter())
        .map(|fade| match *fade {
            (false, false) => None,
            (true, false) => Some(rise(s.clone())),
            (false, true) => Some(rise(-s.clone() + 1.0)),
            (true, true) => Some(rise(s.clone()) * rise(-s.clone() + 1.0)),
        })
        .collect()
}

/// Each point's force and share, in the phase's point order.
pub type ForcesAndShares<T> = (Vec<Vec3<T>>, Vec<Vec3<T>>);

/// The forces and shares of every point of a phase whose slots fade as `presence` says
/// (`None` where a slot does not), blended as the module says; `None` if a distribution's
/// Omega is singular.
pub fn blended_forces<T: Scalar>(
    d2: &Force<T>,
    points: &[ContactPoint<T>],
    slot_points: &[Range<usize>],
    presence: &[Option<T>],
) -> Option<ForcesAndShares<T>> {
    let faders: Vec<usize> = (0..presence.len())
        .filter(|&s| presence[s].is_some())
        .collect();
    let factor = |f: usize, inside: bool| {
        let rho = presence[faders[f]].clone().expect("a fading slot");
        if inside {
            rho
        } else {
            -rho + 1.0
        }
    };
    let mut forces = vec![Vec3::<T>::zeros(); points.len()];
    let mut shares = forces.clone();
    let mut total = T::from_f64(0.0);
    let mut dropped = false;
    for mask in 0..1usize << faders.len() {
        let inside = |f: usize| mask & (1 << f) != 0;
        let slots: Vec<usize> = (0..presence.len())
            .filter(|s| faders.iter().position(|f| f == s).is_none_or(inside))
            .collect();
        let count: usize = slots.iter().map(|&s| slot_points[s].len()).sum();
        if count < CARRY_POINTS {
            dropped = true;
            continue;
        }
        // The weight, and for each fader inside the weight without its own `rho`.
        let without = |skip: Option<usize>| {
            (0..faders.len())
                .filter(|&f| Some(f) != skip)
                .fold(T::from_f64(1.0), |w, f| w * factor(f, inside(f)))
        };
        let w = without(None);
        let subset: Vec<ContactPoint<T>> = (slots.iter())
            .flat_map(|&s| points[slot_points[s].clone()].iter().cloned())
            .collect();
        let mut f = distribute(d2, &subset)?.into_iter();
        for &s in &slots {
            let fader = faders.iter().position(|&x| x == s);
            let share_weight = fader.map(|k| without(Some(k)));
            for i in slot_points[s].clone() {
                let fi = f.next().expect("one force per point");
                add_scaled(&mut forces[i], &fi, &w);
                if let Some(sw) = &share_weight {
                    add_scaled(&mut shares[i], &fi, sw);
                }
            }
        }
        total += w;
    }
    for (s, range) in slot_points.iter().enumerate() {
        for i in range.clone() {
            if dropped {
                forces[i] = scaled(&forces[i], &total);
                shares[i] = scaled(&shares[i], &total);
            }
            if presence[s].is_none() {
                shares[i] = forces[i].clone();
            }
        }
    }
    Some((forces, shares))
}

/// `acc += v * w`.
fn add_scaled<T: Scalar>(acc: &mut Vec3<T>, v: &Vec3<T>, w: &T) {
    for (a, x) in acc.0.iter_mut().zip(&v.0) {
        a.add_mul_assign(x, w);
    }
}

/// `v / d`.
fn scaled<T: Scalar>(v: &Vec3<T>, d: &T) -> Vec3<T> {
    Vec3(v.0.clone().map(|x| x / d))
}

/// The phase fraction over interval `k` of a phase of `n` intervals lasting `duration`, as
/// a series in the time from the interval's middle (the jets' variable).
pub fn fraction_series<S: Scalar, const K: usize>(k: usize, n: usize, duration: &S) -> Jet<S, K> {
    Jet::from_fn(|i| match i {
        0 => S::from_f64((k as f64 + 0.5) / n as f64),
        1 => S::from_f64(1.0) / duration,
        _ => S::from_f64(0.0),
    })
}

/// `(1 - (1 - s)^4)^2`: 0 at `s = 0` and 1 at `s = 1`, flat at both ends; 0.47 at a
/// quarter of the phase, 0.88 at half, 0.99 at three quarters.
fn rise<T: Scalar>(s: T) -> T {
    let c = s * -1.0 + 1.0;
    let c2 = c.clone() * &c;
    let a = c2.clone() * &c2 * -1.0 + 1.0;
    a.clone() * &a
}

#[cfg(test)]
mod tests {
    use super::super::contact_forces::total_wrench;
    use super::*;
    use nalgebra::Vector3;

    /// Two feet of four points and a hand of one, on flat ground.
    fn stance() -> (Vec<ContactPoint<f64>>, Vec<Range<usize>>) {
        let mut points = Vec::new();
        for (cx, cy) in [(0.0, 0.1), (0.0, -0.1)] {
            for (dx, dy) in [(0.08, 0.04), (0.08, -0.04), (-0.08, -0.04), (-0.08, 0.04)] {
                points.push((cx + dx, cy + dy, 0.0));
            }
        }
        points.push((0.4, 0.3, 0.7));
        let points = points
            .into_iter()
            .map(|(x, y, z)| ContactPoint {
                p: Vec3::new(x, y, z),
                axes: [Vector3::x(), Vector3::y(), Vector3::z()],
                inv_wt: 1.0 / 125.0,
                inv_wn: 1.0,
            })
            .collect();
        (points, vec![0..4, 4..8, 8..9])
    }

    fn d2() -> Force<f64> {
        Force {
            n: Vec3::new(8.0, -30.0, 2.0),
            f: Vec3::new(4.0, -6.0, 600.0),
        }
    }

    fn close(a: &Vec3<f64>, b: &Vec3<f64>) -> bool {
        (a.re() - b.re()).norm() < 1e-9 * (1.0 + b.re().norm())
    }

    #[test]
    fn the_blend_supplies_the_wrench_and_meets_each_distribution_at_its_ends() {
        let (points, slots) = stance();
        let full = distribute(&d2(), &points).unwrap();
        let without_right: Vec<ContactPoint<f64>> =
            [&points[0..4], &points[8..9]].concat().to_vec();
        let without = distribute(&d2(), &without_right).unwrap();
        for rho in [0.0, 0.3, 1.0] {
            // The right foot fades; the hand fades too, and is at full presence.
            let presence = [None, Some(rho), Some(1.0)];
            let (f, shares) = blended_forces(&d2(), &points, &slots, &presence).unwrap();
            let w = total_wrench(&points, &f);
            assert!((w.n.re() - d2().n.re()).norm() < 1e-9, "rho {rho}");
            assert!((w.f.re() - d2().f.re()).norm() < 1e-9, "rho {rho}");
            for i in 4..8 {
                let expected = Vec3(shares[i].0.map(|v| v * rho));
                assert!(close(&f[i], &expected), "rho {rho} point {i}");
            }
            if rho == 0.0 {
                assert!((4..8).all(|i| f[i].re().norm() == 0.0));
                assert!((0..4).all(|i| close(&f[i], &without[i])));
                assert!(close(&f[8], &without[4]));
                assert!((4..8).all(|i| close(&shares[i], &full[i])));
            }
            if rho == 1.0 {
                assert!((0..9).all(|i| close(&f[i], &full[i])));
            }
        }
    }

    #[test]
    fn sets_too_small_to_carry_are_left_out() {
        let (points, slots) = stance();
        // Both feet fade (one in, one out) and the hand is kept: the sets of the hand alone
        // are left out, and at rho 1 and 0 the blend is the hand with one foot.
        let at = |s: f64| {
            let presence = [Some(rise(s)), Some(rise(1.0 - s)), None];
            blended_forces(&d2(), &points, &slots, &presence).unwrap().0
        };
        let left_hand = distribute(&d2(), &[&points[0..4], &points[8..9]].concat()).unwrap();
        let f = at(1.0);
        assert!((0..4).all(|i| close(&f[i], &left_hand[i])));
        assert!((4..8).all(|i| f[i].re().norm() == 0.0));
        let w = total_wrench(&points, &at(0.4));
        assert!((w.f.re() - d2().f.re()).norm() < 1e-9);
    }

    #[test]
    fn the_rise_meets_its_ends_flat_and_comes_early() {
        assert_eq!(rise(0.0), 0.0);
        assert_eq!(rise(1.0), 1.0);
        assert!((rise(0.5) - 0.87890625).abs() < 1e-15);
        let slope = |s: f64| (rise(s + 1e-6) - rise(s - 1e-6)) / 2e-6;
        assert!(slope(0.0).abs() < 1e-5 && slope(1.0).abs() < 1e-5);
        assert!((0..=100).all(|i| slope(i as f64 / 100.0) >= -1e-9));
    }
}
