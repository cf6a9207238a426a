//! The words of a motion problem shared by the runtime checks (`mcmotion::problem`) and the
//! `motion!` macro: pose components, base-wrench components, and the option rules, so that
//! both name the same things the same way and refuse the same options with the same words.

/// An enum of six named components, with its names and index conversions.
macro_rules! components {
    ($(#[$m:meta])* $ty:ident { $($(#[$vm:meta])* $v:ident = $name:literal,)* }) => {
        $(#[$m])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum $ty {
            $($(#[$vm])* $v,)*
        }

        impl $ty {
            /// Every component, in index order.
            pub const ALL: [$ty; 6] = [$($ty::$v,)*];
            /// Names of the components, in index order.
            pub const NAMES: [&'static str; 6] = [$($name,)*];

            /// Index 0..6, in the order of [`Self::ALL`].
            pub fn index(self) -> usize {
                self as usize
            }
            /// The component of index `k`, if `k < 6`.
            pub fn from_index(k: usize) -> Option<Self> {
                Self::ALL.get(k).copied()
            }
            /// Its name, from [`Self::NAMES`].
            pub fn name(self) -> &'static str {
                Self::NAMES[self.index()]
            }
            /// The component named `name`.
            pub fn from_name(name: &str) -> Option<Self> {
                Self::NAMES.iter().position(|n| *n == name).map(|k| Self::ALL[k])
            }
        }
    };
}

components! {
    /// One of the six pose components of a contact target (or of a frame), in target order.
    PoseComponent {
        /// Position along x.
        X = "x",
        /// Position along y.
        Y = "y",
        /// Position along z.
        Z = "z",
        /// Rotation about x (ZYX Euler angle).
        Roll = "roll",
        /// Rotation about y (ZYX Euler angle).
        Pitch = "pitch",
        /// Rotation about z (ZYX Euler angle).
        Yaw = "yaw",
    }
}

components! {
    /// One of the six components of the base wrench D2 at the world origin, world axes, as
    /// reports name them (`D2[Fz]`).
    WrenchComponent {
        /// Moment about x.
        Mx = "Mx",
        /// Moment about y.
        My = "My",
        /// Moment about z.
        Mz = "Mz",
        /// Force along x.
        Fx = "Fx",
        /// Force along y.
        Fy = "Fy",
        /// Force along z.
        Fz = "Fz",
    }
}

impl WrenchComponent {
    /// Names of the components as the `motion!` grammar spells them (`base_wrench.fz`).
    pub const KEYWORDS: [&'static str; 6] = ["mx", "my", "mz", "fx", "fy", "fz"];

    /// Its keyword in the `motion!` grammar: `mx` .. `fz`.
    pub fn keyword(self) -> &'static str {
        Self::KEYWORDS[self.index()]
    }
    /// The component spelt `keyword` in the `motion!` grammar.
    pub fn from_keyword(keyword: &str) -> Option<Self> {
        Self::KEYWORDS
            .iter()
            .position(|n| *n == keyword)
            .map(|k| Self::ALL[k])
    }
}

/// The option rules, one per function; `Err` holds the reason in the words both crates use.
pub mod rules {
    /// Supported Taylor orders.
    pub const TAYLOR_ORDERS: std::ops::RangeInclusive<usize> = 3..=8;
    /// Fewest verifier samples per interval.
    pub const MIN_VERIFIER_SAMPLES: usize = 2;

    /// The Taylor order lies in [`TAYLOR_ORDERS`].
    pub fn taylor_order(k: usize) -> Result<(), String> {
        if !TAYLOR_ORDERS.contains(&k) {
            return Err(format!("the Taylor order {k} is outside 3..=8"));
        }
        Ok(())
    }

    /// Contact equalities on coefficients `0..=ne` need `ne <= order`.
    pub fn ne(ne: usize, order: usize) -> Result<(), String> {
        if ne > order {
            return Err(format!("`ne` = {ne} exceeds the Taylor order {order}"));
        }
        Ok(())
    }

    /// A grid enclosure samples each interval at least once.
    pub fn grid_samples(k: usize) -> Result<(), String> {
        if k == 0 {
            return Err("the grid enclosure needs at least one sample per interval".into());
        }
        Ok(())
    }

    /// The verifier samples each interval at least [`MIN_VERIFIER_SAMPLES`] times.
    pub fn verifier_samples(n: usize) -> Result<(), String> {
        if n < MIN_VERIFIER_SAMPLES {
            return Err("the verifier needs at least 2 samples per interval".into());
        }
        Ok(())
    }

    /// The lower bound of optimised betas is positive.
    pub fn beta_lower(lo: f64) -> Result<(), String> {
        if lo.is_nan() || lo <= 0.0 {
            return Err(format!(
                "the lower bound of beta must be positive, got {lo:?}"
            ));
        }
        Ok(())
    }

    /// Optimised betas lie in `[lo, hi]`, `0 < lo <= hi < inf`.
    pub fn beta_bounds(lo: f64, hi: f64) -> Result<(), String> {
        beta_lower(lo)?;
        if !(hi >= lo && hi.is_finite()) {
            return Err(format!(
                "beta bounds [{lo:?}, {hi:?}] must be ordered, with a finite upper bound"
            ));
        }
        Ok(())
    }

    /// The contact drift tolerance (m) is positive and finite.
    pub fn contact_drift(b: f64) -> Result<(), String> {
        if !(b.is_finite() && b > 0.0) {
            return Err(format!("the contact drift must be positive, got {b:?}"));
        }
        Ok(())
    }

    /// The flight tolerance (N and N m) is positive.
    pub fn flight_tolerance(t: f64) -> Result<(), String> {
        if !(t.is_finite() && t > 0.0) {
            return Err(format!("the flight tolerance must be positive, got {t:?}"));
        }
        Ok(())
    }

    /// The contact coefficient tolerance is not negative.
    pub fn contact_tolerance(t: f64) -> Result<(), String> {
        if t.is_nan() || t < 0.0 {
            return Err(format!(
                "the contact tolerance must not be negative, got {t:?}"
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::rules::*;
    use super::*;

    #[test]
    fn names_round_trip() {
        for c in PoseComponent::ALL {
            assert_eq!(PoseComponent::from_name(c.name()), Some(c));
            assert_eq!(PoseComponent::from_index(c.index()), Some(c));
        }
        for c in WrenchComponent::ALL {
            assert_eq!(WrenchComponent::from_name(c.name()), Some(c));
            assert_eq!(WrenchComponent::from_keyword(c.keyword()), Some(c));
            assert_eq!(WrenchComponent::from_index(c.index()), Some(c));
        }
        assert_eq!(PoseComponent::Yaw.index(), 5);
        assert_eq!(WrenchComponent::Fz.name(), "Fz");
        assert_eq!(PoseComponent::from_index(6), None);
    }

    #[test]
    fn rules_refuse_what_they_say() {
        assert!(taylor_order(4).is_ok());
        assert!(taylor_order(2).unwrap_err().contains("3..=8"));
        assert!(ne(2, 4).is_ok() && ne(5, 4).is_err());
        assert!(grid_samples(1).is_ok() && grid_samples(0).is_err());
        assert!(verifier_samples(2).is_ok() && verifier_samples(1).is_err());
        assert!(beta_bounds(0.1, 10.0).is_ok());
        assert!(beta_bounds(0.0, 10.0).is_err());
        assert!(beta_bounds(1.0, 0.5).is_err());
        assert!(beta_bounds(1.0, f64::INFINITY).is_err());
        assert!(beta_bounds(f64::NAN, 1.0).is_err());
        assert!(contact_tolerance(0.0).is_ok());
        assert!(contact_tolerance(-1e-3).unwrap_err().contains("-0.001"));
    }
}
