//! The start moved onto the equality rows (`Options::project_start`): a start that breaks
//! the stance contacts and the discrete constraints comes to Ipopt holding them, changed
//! only in its control points and floating components, and only by what the repair needs.

use crate::common;

use common::biped_all_families;
use mcmotion::constraints::{Family, KnotRow, RowInfo};
use mcmotion::nlp::Transcription;
use mcmotion::problem::Problem;

/// The rows the projection holds: knot contact rows (not the band) and discrete equalities.
fn equality(info: &RowInfo) -> bool {
    match info.family {
        Family::ContactGeometry | Family::FloatingContact => {
            !matches!(KnotRow::of(info.index), KnotRow::Band(_))
        }
        Family::Discrete => true,
        _ => false,
    }
}

/// Largest distance of an equality row from its bounds at the transcription's start, and
/// the number of such rows.
fn worst_equality(t: &Transcription) -> (f64, usize) {
    let g = t.evaluate(&t.start.x, false).unwrap().g;
    let rows = t.plan.rows();
    let mut worst = 0.0f64;
    let mut count = 0;
    for (info, v) in rows.iter().zip(&g) {
        if equality(info) {
            count += 1;
            worst = worst.max(info.lower - v).max(v - info.upper);
        }
    }
    (worst, count)
}

/// The biped with every family, started from its keyframe-free guess jittered by 0.02.
fn jittered(project: bool) -> (Problem, Vec<f64>) {
    let mut p = biped_all_families(2);
    let t = Transcription::new(p.resolve().unwrap()).unwrap();
    let x = t.start.jittered(&t.layout, 3, 0.02);
    p.warm_start(x.clone());
    p.options.project_start = project;
    (p, x)
}

#[test]
fn a_jittered_start_comes_to_ipopt_on_its_contacts_and_discrete_rows() {
    let (off, x) = jittered(false);
    let t = Transcription::new(off.resolve().unwrap()).unwrap();
    assert_eq!(
        t.start.x, x,
        "without the projection the start is the given one"
    );
    assert!(t.projection.is_none());
    let (broken, rows) = worst_equality(&t);
    assert!(rows > 20, "{rows} equality rows");
    assert!(broken > 1e-3, "the jitter breaks the contacts: {broken}");

    let (on, _) = jittered(true);
    let u = Transcription::new(on.resolve().unwrap()).unwrap();
    let p = u.projection.expect("the start was moved");
    // `before` is measured from each row's middle, so it is at least the distance beyond.
    assert!(p.before >= broken, "{p:?} against {broken}");
    // Within Ipopt's constr_viol_tol; what is left sits on rows dependent at first order.
    assert!(p.after <= 1e-6, "{p:?}");
    assert!(p.steps >= 1 && p.steps <= 40, "{p:?}");
    let summary = mcmotion::summary::summary(&u);
    assert!(
        summary.contains("start: moved onto the equality rows"),
        "{summary}"
    );
    let (held, _) = worst_equality(&u);
    assert!(held <= 1e-6, "an equality row is {held} beyond its bounds");

    // Only control points and floating components move, within their bounds, and by about
    // the jitter's size (the least change that repairs the rows, not a new motion).
    let l = &u.layout;
    let mut movable = vec![false; l.n];
    for (_, _, _, v) in l.owned_ctrl() {
        movable[v] = true;
    }
    for v in l.floating.iter().flatten().flatten() {
        movable[*v] = true;
    }
    let mut largest = 0.0f64;
    for v in 0..l.n {
        let (a, b) = (u.start.x[v], x[v]);
        assert!(
            a >= u.start.lower[v] && a <= u.start.upper[v],
            "x[{v}] = {a}"
        );
        if movable[v] {
            largest = largest.max((a - b).abs());
        } else {
            assert_eq!(
                a, b,
                "x[{v}] is neither a control point nor a floating component"
            );
        }
    }
    assert!(largest > 1e-4 && largest < 0.2, "largest change {largest}");
    assert_eq!(largest, p.moved);
}

#[test]
fn a_start_that_holds_its_rows_is_not_moved() {
    let (on, _) = jittered(true);
    let u = Transcription::new(on.resolve().unwrap()).unwrap();
    // The projected start, given again, holds its rows to Ipopt's tolerance: left as it is.
    let mut again = on.clone();
    again.warm_start(u.start.x.clone());
    let w = Transcription::new(again.resolve().unwrap()).unwrap();
    assert!(w.projection.is_none(), "{:?}", w.projection);
    assert_eq!(w.start.x, u.start.x);
}
