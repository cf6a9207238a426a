//! The exact cubic of one knot span as a linear map of its 4 active control points.
//!
//! Because the knots are uniform, the basis restricted to a span, in normalised local time,
//! depends only on `(n, k)`: the matrices are f64 constants and the duration enters only
//! through powers of `1/h` in [`span_poly_centred`].

use super::ClampedCubic;
use crate::Scalar;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// `B[i][j]`: coefficient of `x^i` (normalised local time) multiplying control point `j` of
/// the span's 4 active ones, so that `q = sum_i sum_j B[i][j] x^i P_{k+j}`.
pub type SpanMatrix = [[f64; 4]; 4];

/// Span matrix (in `u = (t - k h) / h`) of every span of a uniform cubic B-spline whose 6
/// surrounding knots are distinct, i.e. interior spans `2 <= k <= n - 3`.
pub const UNIFORM_SPAN_MATRIX: SpanMatrix = [
    [1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0, 0.0],
    [-0.5, 0.0, 0.5, 0.0],
    [0.5, -1.0, 0.5, 0.0],
    [-1.0 / 6.0, 0.5, -0.5, 1.0 / 6.0],
];

impl ClampedCubic {
    /// Whether span `k` sees only uniformly spaced knots (its matrix is
    /// [`UNIFORM_SPAN_MATRIX`]): the cubic on span `k` depends on knots `k+1 ..= k+6`.
    pub fn is_interior_span(&self, k: usize) -> bool {
        k >= 2 && k + 3 <= self.n_spans
    }

    /// Span matrix of span `k` in `u = (t - k h) / h ∈ [0, 1]`.
    pub fn span_matrix(&self, k: usize) -> SpanMatrix {
        assert!(
            k < self.n_spans,
            "span {k} out of range 0..{}",
            self.n_spans
        );
        if self.is_interior_span(k) {
            UNIFORM_SPAN_MATRIX
        } else {
            self.derive_span_matrix(k)
        }
    }

    /// Span matrix of span `k` in `w = u - 1/2 ∈ [-1/2, 1/2]`, centred at the span midpoint
    /// (smaller, better balanced coefficients for the Taylor expansions built on it).
    pub fn centred_span_matrix(&self, k: usize) -> SpanMatrix {
        centre(&self.span_matrix(k))
    }

    /// The centred matrices of all spans, to compute once per spline structure.
    pub fn centred_span_matrices(&self) -> Vec<SpanMatrix> {
        (0..self.n_spans)
            .map(|k| self.centred_span_matrix(k))
            .collect()
    }

    /// Polynomials of q, q', q'' on span `k` in real local time `s = t - (k + 1/2) h`, from
    /// the full control point vector `ctrl` (length `n + 3`) and the duration.
    pub fn span_poly<S: Scalar>(&self, k: usize, ctrl: &[S], duration: &S) -> SpanPoly<S> {
        self.check_ctrl(ctrl.len());
        let p: &[S; 4] = ctrl[k..k + 4]
            .try_into()
            .expect("a span has 4 active control points");
        span_poly_centred(&self.centred_span_matrix(k), p, &self.width(duration))
    }

    /// Cox-de Boor recursion on polynomials in `u` over the normalised knots, for span `k`.
    pub fn derive_span_matrix(&self, k: usize) -> SpanMatrix {
        self.derive_span_matrix_in(k, |v| v)
    }

    /// [`Self::derive_span_matrix`] in any number type `T` that `lift` maps the (whole)
    /// knots into, e.g. intervals that enclose the exact rationals the f64 matrix rounds.
    pub fn derive_span_matrix_in<T>(&self, k: usize, lift: impl Fn(f64) -> T) -> [[T; 4]; 4]
    where
        T: Copy
            + Add<Output = T>
            + Sub<Output = T>
            + Mul<Output = T>
            + Div<Output = T>
            + Neg<Output = T>,
    {
        assert!(
            k < self.n_spans,
            "span {k} out of range 0..{}",
            self.n_spans
        );
        let tau = |i: usize| self.unit_knot(i);
        let (zero, one) = (lift(0.0), lift(1.0));
        // Normalised time x = x0 + u.
        let x0 = lift(k as f64);
        // nb[j]: N_{k+j, p} as coefficients in u; nb[4] (N_{k+4, p}) stays zero on span k.
        let mut nb = [[zero; 4]; 5];
        nb[3][0] = one; // N_{k+3, 0} is the indicator of span k
        for p in 1..=3 {
            let mut next = [[zero; 4]; 5];
            for j in 3 - p..=3 {
                let i = k + j;
                // Knots are whole numbers: their gaps are exact in f64.
                if tau(i + p) > tau(i) {
                    let d1 = lift(tau(i + p)) - lift(tau(i));
                    let a = (x0 - lift(tau(i))) / d1;
                    add_linear_times(&mut next[j], a, one / d1, &nb[j]);
                }
                if tau(i + p + 1) > tau(i + 1) {
                    let d2 = lift(tau(i + p + 1)) - lift(tau(i + 1));
                    let a = (lift(tau(i + p + 1)) - x0) / d2;
                    add_linear_times(&mut next[j], a, -(one / d2), &nb[j + 1]);
                }
            }
            nb = next;
        }
        std::array::from_fn(|i| std::array::from_fn(|j| nb[j][i]))
    }
}

/// `acc += (a + b u) * poly` for polynomials of degree <= 3 (the top term of `poly` is zero
/// whenever `b` would push it out, since the recursion raises the degree by one per level).
fn add_linear_times<T>(acc: &mut [T; 4], a: T, b: T, poly: &[T; 4])
where
    T: Copy + Add<Output = T> + Mul<Output = T>,
{
    for d in 0..4 {
        acc[d] = acc[d] + a * poly[d];
        if d + 1 < 4 {
            acc[d + 1] = acc[d + 1] + b * poly[d];
        }
    }
}

/// Re-expand a span matrix from `u` to `w = u - 1/2`: `Bc[i] = sum_l B[l] C(l, i) (1/2)^(l-i)`.
fn centre(b: &SpanMatrix) -> SpanMatrix {
    const BINOM: [[f64; 4]; 4] = [
        [1.0, 0.0, 0.0, 0.0],
        [1.0, 1.0, 0.0, 0.0],
        [1.0, 2.0, 1.0, 0.0],
        [1.0, 3.0, 3.0, 1.0],
    ];
    let mut c = [[0.0; 4]; 4];
    for (i, row) in c.iter_mut().enumerate() {
        for (l, bl) in b.iter().enumerate().skip(i) {
            let f = BINOM[l][i] * 0.5f64.powi((l - i) as i32);
            for (v, x) in row.iter_mut().zip(bl) {
                *v += f * x;
            }
        }
    }
    c
}

/// q, q', q'' of one span as polynomials in real local time `s` (coefficient `i` of `s^i`).
#[derive(Clone, Debug, PartialEq)]
pub struct SpanPoly<S> {
    /// Position: cubic.
    pub q: [S; 4],
    /// Velocity: quadratic, `dq[i] = (i + 1) q[i + 1]`.
    pub dq: [S; 3],
    /// Acceleration: linear, `ddq[i] = (i + 1)(i + 2) q[i + 2]`.
    pub ddq: [S; 2],
}

impl<S: Scalar> SpanPoly<S> {
    /// q(s).
    pub fn value(&self, s: &S) -> S {
        horner(&self.q, s)
    }
    /// q'(s).
    pub fn velocity(&self, s: &S) -> S {
        horner(&self.dq, s)
    }
    /// q''(s).
    pub fn acceleration(&self, s: &S) -> S {
        horner(&self.ddq, s)
    }
    /// q''' (constant on the span).
    pub fn jerk(&self) -> S {
        self.q[3].clone() * 6.0
    }
}

/// `sum_i c[i] s^i` by Horner's scheme (zero for an empty slice).
pub fn horner<S: Scalar>(c: &[S], s: &S) -> S {
    let mut it = c.iter().rev();
    let Some(top) = it.next() else {
        return S::zero();
    };
    let mut acc = top.clone();
    for ci in it {
        acc = acc * s + ci;
    }
    acc
}

/// Span polynomials in real local time `s = t - t_mid` from a centred span matrix `bc`, the 4
/// active control points `p` and the span width `h`: `q[i] = (sum_j bc[i][j] p[j]) / h^i`.
///
/// Generic over the scalar so that derivatives with respect to `h` (hence the phase duration)
/// and the control points are exact; only one division by `h` is done.
pub fn span_poly_centred<S: Scalar>(bc: &SpanMatrix, p: &[S; 4], h: &S) -> SpanPoly<S> {
    let inv_h = S::one() / h;
    let mut scale = S::one();
    let q: [S; 4] = std::array::from_fn(|i| {
        let mut a = S::zero();
        for (pj, bij) in p.iter().zip(&bc[i]) {
            if *bij != 0.0 {
                a.add_scaled_assign(pj, *bij);
            }
        }
        let c = a * &scale;
        scale = scale.mul_ref(&inv_h);
        c
    });
    let dq = [q[1].clone(), q[2].clone() * 2.0, q[3].clone() * 3.0];
    let ddq = [q[2].clone() * 2.0, q[3].clone() * 6.0];
    SpanPoly { q, dq, ddq }
}
