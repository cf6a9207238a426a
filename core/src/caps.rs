//! Size and magnitude caps on a motion problem, shared by the runtime checks
//! (`mcmotion::problem`) and the `motion!` macro, so that both refuse the same input with the
//! same words.
//!
//! Sizes are capped before anything is allocated: a problem past them would not fit a 24 GiB
//! machine, or would take hours per iteration (the examples use 10 to 60 intervals, Grid(5)
//! to Grid(20), 200 verifier samples). Magnitudes are capped where a larger number makes
//! Ipopt's numbers overflow (a duration of 1e300 s, a weight of 1e300) or a matrix singular
//! (a friction of 1e-300): such values are mistakes, not models.

/// Most knot-span intervals over all phases.
pub const MAX_INTERVALS: usize = 2_000;
/// Most samples per interval of `Grid(k)`.
pub const MAX_GRID_SAMPLES: usize = 256;
/// Most grid sample points over the whole motion (intervals x k).
pub const MAX_GRID_POINTS: usize = 50_000;
/// Most verifier samples per interval.
pub const MAX_VERIFIER_SAMPLES: usize = 10_000;
/// Most verifier sample points over the whole motion (intervals x samples).
pub const MAX_VERIFIER_POINTS: usize = 2_000_000;
/// Longest phase duration (s).
pub const MAX_DURATION: f64 = 1e3;
/// Largest cost weight.
pub const MAX_WEIGHT: f64 = 1e9;
/// Friction coefficients lie in `[MIN_FRICTION, MAX_FRICTION]`.
pub const MIN_FRICTION: f64 = 1e-3;
/// See [`MIN_FRICTION`].
pub const MAX_FRICTION: f64 = 1e3;
/// Largest position (m) or angle (rad) in a target, contact point, surface pose or posture.
pub const MAX_COORDINATE: f64 = 1e4;
/// Largest finite bound of a bound or custom constraint (beyond it, leave the side open).
pub const MAX_BOUND: f64 = 1e12;

/// `Err` with the reason when `total` intervals exceed [`MAX_INTERVALS`].
pub fn intervals(total: usize) -> Result<(), String> {
    if total > MAX_INTERVALS {
        return Err(format!(
            "{total} intervals in all exceed the cap of {MAX_INTERVALS} (memory and time grow \
             linearly with them; split the motion or use fewer, longer intervals)"
        ));
    }
    Ok(())
}

/// `Err` when `Grid(k)` over `total` intervals exceeds [`MAX_GRID_SAMPLES`] or
/// [`MAX_GRID_POINTS`].
pub fn grid(k: usize, total: usize) -> Result<(), String> {
    if k > MAX_GRID_SAMPLES {
        return Err(format!(
            "Grid({k}) exceeds the cap of {MAX_GRID_SAMPLES} samples per interval (every \
             sample is a row per quantity; Bernstein encloses the whole interval instead)"
        ));
    }
    if k.saturating_mul(total) > MAX_GRID_POINTS {
        return Err(format!(
            "Grid({k}) over {total} intervals is {} sample points, above the cap of \
             {MAX_GRID_POINTS}",
            k.saturating_mul(total)
        ));
    }
    Ok(())
}

/// `Err` when `samples` per interval over `total` intervals exceed the verifier's caps.
pub fn verifier(samples: usize, total: usize) -> Result<(), String> {
    if samples > MAX_VERIFIER_SAMPLES {
        return Err(format!(
            "{samples} verifier samples per interval exceed the cap of {MAX_VERIFIER_SAMPLES}"
        ));
    }
    if samples.saturating_mul(total) > MAX_VERIFIER_POINTS {
        return Err(format!(
            "{samples} verifier samples over {total} intervals are {} points, above the cap \
             of {MAX_VERIFIER_POINTS}",
            samples.saturating_mul(total)
        ));
    }
    Ok(())
}

/// `Err` when `|v| > cap` for a finite `v`, naming `what`.
pub fn magnitude(what: &str, v: f64, cap: f64) -> Result<(), String> {
    if v.is_finite() && v.abs() > cap {
        return Err(format!("{what} = {v:e} is beyond the cap of {cap:e}"));
    }
    Ok(())
}

/// `Err` unless `mu` lies in `[MIN_FRICTION, MAX_FRICTION]`.
pub fn friction(what: &str, mu: f64) -> Result<(), String> {
    if !(MIN_FRICTION..=MAX_FRICTION).contains(&mu) {
        return Err(format!(
            "{what}: friction coefficient {mu:e} is outside [{MIN_FRICTION:e}, \
             {MAX_FRICTION:e}] (below it the force-distribution weight 1/mu overflows)"
        ));
    }
    Ok(())
}

/// `Err` when the range `[lower, upper]` constrains nothing (both sides open) or admits no
/// finite value (`inf..inf`, `-inf..-inf`), or a finite side is beyond [`MAX_BOUND`].
pub fn bound(what: &str, lower: f64, upper: f64) -> Result<(), String> {
    if lower == f64::INFINITY || upper == f64::NEG_INFINITY {
        return Err(format!(
            "{what}: the range [{lower}, {upper}] admits no finite value"
        ));
    }
    if lower == f64::NEG_INFINITY && upper == f64::INFINITY {
        return Err(format!("{what}: the range [-inf, inf] constrains nothing"));
    }
    magnitude(&format!("{what}: lower bound"), lower, MAX_BOUND)?;
    magnitude(&format!("{what}: upper bound"), upper, MAX_BOUND)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn caps_refuse_what_they_say_and_accept_the_examples() {
        assert!(intervals(60).is_ok());
        assert!(intervals(MAX_INTERVALS + 1).unwrap_err().contains("2000"));
        assert!(intervals(usize::MAX).is_err());
        assert!(grid(20, 60).is_ok());
        assert!(grid(1_000_000, 1).unwrap_err().contains("Grid(1000000)"));
        assert!(grid(200, 1000)
            .unwrap_err()
            .contains("200000 sample points"));
        assert!(verifier(200, 60).is_ok());
        assert!(verifier(1_000_000_000, 1).is_err());
        assert!(verifier(usize::MAX, usize::MAX).is_err());
        assert!(friction("contact `l`", 0.7).is_ok());
        assert!(friction("contact `l`", 1e-300)
            .unwrap_err()
            .contains("contact `l`"));
        assert!(friction("x", f64::NAN).is_err());
        assert!(bound("com.z", 0.5, f64::INFINITY).is_ok());
        assert!(bound("com.z", f64::INFINITY, f64::INFINITY)
            .unwrap_err()
            .contains("admits no finite value"));
        assert!(bound("com.z", f64::NEG_INFINITY, f64::INFINITY)
            .unwrap_err()
            .contains("constrains nothing"));
        assert!(bound("com.z", 0.0, 1e300)
            .unwrap_err()
            .contains("upper bound"));
        assert!(magnitude("duration", 1e300, MAX_DURATION).is_err());
        assert!(magnitude("duration", 2.0, MAX_DURATION).is_ok());
    }
}
