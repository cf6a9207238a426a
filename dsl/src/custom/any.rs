//! The scalars custom constraints are evaluated on: [`AnyContext`] and [`AnyValue`], one
//! variant per scalar, the monomorphised calls of every [`ConstraintFn`], and
//! [`evaluate_on`], all generated from the `scalar_kinds!` list at the bottom of this file.

use super::{ConstraintFn, Context, CustomConstraint};
use mcmotion_core::{Jet, Scalar};
use num_dual::DualDVec64;
use std::any::Any;

/// `v` as a `T`, if it is one.
fn downcast<V: 'static, T: 'static>(v: V) -> Option<T> {
    let mut slot = Some(v);
    (&mut slot as &mut dyn Any)
        .downcast_mut::<Option<T>>()
        .and_then(Option::take)
}

macro_rules! jet_orders {
    ($($k:ident = $n:literal),* $(,)?) => {
        /// A context on `Jet<S, K>`, one variant per supported Taylor order.
        pub enum JetContext<'c, 'a, S> {
            $(
                #[doc = concat!("Order ", stringify!($n), ".")]
                $k(&'c Context<'a, Jet<S, $n>>),
            )*
        }

        /// A value on `Jet<S, K>`, one variant per supported Taylor order.
        #[derive(Clone, Debug)]
        pub enum JetValue<S> {
            $(
                #[doc = concat!("Order ", stringify!($n), ".")]
                $k(Jet<S, $n>),
            )*
        }

        impl<S: Scalar> JetContext<'_, '_, S> {
            /// Calls `F` on the context's order.
            pub fn call<F: ConstraintFn>(self) -> JetValue<S> {
                match self {
                    $( JetContext::$k(c) => JetValue::$k(F::call(c)), )*
                }
            }
        }

        impl<S: Scalar> JetValue<S> {
            fn take<T: 'static>(self) -> Option<T> {
                match self {
                    $( JetValue::$k(v) => downcast(v), )*
                }
            }
        }

        /// Runs `f` on `ctx` seen as a jet context over `S`, if its scalar is `Jet<S, K>`.
        fn with_jet<S: Scalar, T: Scalar, R>(
            ctx: &Context<'_, T>,
            f: impl FnOnce(JetContext<'_, '_, S>) -> R,
        ) -> Option<R> {
            $(
                if let Some(c) = ctx.cast::<Jet<S, $n>>() {
                    return Some(f(JetContext::$k(&c)));
                }
            )*
            None
        }
    };
}

macro_rules! scalar_kinds {
    (
        plain { $($pv:ident: $pt:ty),* $(,)? }
        jets { $($jv:ident: $jt:ty),* $(,)? }
    ) => {
        /// A context on one of the scalars the library evaluates on.
        pub enum AnyContext<'c, 'a> {
            $(
                #[doc = concat!("On `", stringify!($pt), "`.")]
                $pv(&'c Context<'a, $pt>),
            )*
            $(
                #[doc = concat!("On `Jet<", stringify!($jt), ", K>`.")]
                $jv(JetContext<'c, 'a, $jt>),
            )*
        }

        /// A value on one of the scalars the library evaluates on.
        #[derive(Clone, Debug)]
        #[allow(clippy::large_enum_variant)]
        pub enum AnyValue {
            $(
                #[doc = concat!("On `", stringify!($pt), "`.")]
                $pv($pt),
            )*
            $(
                #[doc = concat!("On `Jet<", stringify!($jt), ", K>`.")]
                $jv(JetValue<$jt>),
            )*
        }

        impl AnyValue {
            /// The value as a `T`, if it is one.
            pub fn take<T: 'static>(self) -> Option<T> {
                match self {
                    $( AnyValue::$pv(v) => downcast(v), )*
                    $( AnyValue::$jv(v) => v.take(), )*
                }
            }
        }

        impl<F: ConstraintFn> CustomConstraint for F {
            fn name(&self) -> &str {
                F::NAME
            }
            fn evaluate(&self, ctx: AnyContext<'_, '_>) -> AnyValue {
                match ctx {
                    $( AnyContext::$pv(c) => AnyValue::$pv(F::call(c)), )*
                    $( AnyContext::$jv(c) => AnyValue::$jv(c.call::<F>()), )*
                }
            }
        }

        /// Evaluates `c` on the scalar of `ctx`; `None` if that scalar is not in the list.
        pub fn evaluate_on<T: Scalar>(c: &dyn CustomConstraint, ctx: &Context<'_, T>) -> Option<T> {
            $(
                if let Some(cc) = ctx.cast::<$pt>() {
                    return c.evaluate(AnyContext::$pv(&cc)).take();
                }
            )*
            $(
                if let Some(v) = with_jet::<$jt, T, _>(ctx, |jc| c.evaluate(AnyContext::$jv(jc))) {
                    return v.take();
                }
            )*
            None
        }
    };
}

jet_orders!(K3 = 3, K4 = 4, K5 = 5, K6 = 6, K7 = 7, K8 = 8);

// Every scalar the library evaluates constraints on: the verifier's `f64`, the proof's Taylor
// models (check/proved.rs), and `Jet<S, K>` for each `S` the interval is evaluated on
// (nlp/eval.rs: plain values and dual gradients; nlp/hessian.rs: the recording scalar of
// second derivatives).
// Adding a scalar is one line here.
scalar_kinds! {
    plain {
        F64: f64,
        Proved: mcmotion_core::rigorous::ProofModel,
    }
    jets {
        JetF64: f64,
        JetDual: DualDVec64,
        JetWinDual: mcmotion_core::dual::WinDual,
        JetTape: mcmotion_core::TVar,
    }
}
