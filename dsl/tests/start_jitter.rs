//! Jittered starts (`Start::jittered`, used by `examples/robustness.rs`): only owned control
//! points move, by at most the scale, within their bounds, the same on every call.

use crate::common;

use common::biped_all_families;
use mcmotion::nlp::Transcription;

#[test]
fn jitter_moves_control_points_only_within_scale_and_bounds() {
    let t = Transcription::new(biped_all_families(2).resolve().unwrap()).unwrap();
    let (s, l) = (&t.start, &t.layout);
    let mut ctrl = vec![false; l.n];
    for (_, _, _, v) in l.owned_ctrl() {
        ctrl[v] = true;
    }
    assert!(
        ctrl.iter().any(|c| !c),
        "the biped has durations or betas too"
    );
    assert_eq!(s.jittered(l, 0, 0.01), s.x, "seed 0 is the start itself");

    let scale = 0.01;
    let a = s.jittered(l, 1, scale);
    assert_eq!(a, s.jittered(l, 1, scale), "deterministic");
    assert_ne!(a, s.jittered(l, 2, scale), "seeds differ");
    let mut moved = 0;
    let mut largest = 0.0f64;
    for v in 0..l.n {
        let dx = a[v] - s.x[v];
        assert!(
            a[v] >= s.lower[v] && a[v] <= s.upper[v],
            "x[{v}] = {} outside [{}, {}]",
            a[v],
            s.lower[v],
            s.upper[v]
        );
        if ctrl[v] {
            assert!(dx.abs() <= scale + 1e-15, "x[{v}] moved {dx}");
            moved += usize::from(dx != 0.0);
            largest = largest.max(dx.abs());
        } else {
            assert_eq!(dx, 0.0, "x[{v}] is not a control point");
        }
    }
    let owned = ctrl.iter().filter(|c| **c).count();
    // Uniform offsets: nearly every point moves, and the largest offset nears the scale.
    assert!(moved * 10 >= owned * 9, "{moved} of {owned} moved");
    assert!(largest > 0.9 * scale, "largest offset {largest}");
}
