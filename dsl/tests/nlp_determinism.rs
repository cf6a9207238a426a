//! Interval evaluation in parallel gives bitwise the same program values and derivatives as
//! on one thread.

use crate::common;

use mcmotion::nlp::Transcription;

#[test]
fn evaluation_does_not_depend_on_the_thread_count() {
    let t = Transcription::new(common::biped_weight_shift(5).resolve().unwrap()).unwrap();
    let x: Vec<f64> = t
        .start
        .x
        .iter()
        .enumerate()
        .map(|(i, v)| v + 1e-3 * ((i * 7919) % 13) as f64)
        .collect();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| t.evaluate(&x, true).unwrap())
    };
    let one = run(1);
    let two = run(2);
    let four = run(4);
    assert_eq!(one.objective.to_bits(), two.objective.to_bits());
    assert!(one
        .g
        .iter()
        .zip(&two.g)
        .all(|(a, b)| a.to_bits() == b.to_bits()));
    let (j1, j2, j4) = (one.jac.unwrap(), two.jac.unwrap(), four.jac.unwrap());
    assert!(j1.iter().zip(&j2).all(|(a, b)| a.to_bits() == b.to_bits()));
    assert!(j1.iter().zip(&j4).all(|(a, b)| a.to_bits() == b.to_bits()));
    assert!(one
        .grad
        .unwrap()
        .iter()
        .zip(two.grad.unwrap())
        .all(|(a, b)| a.to_bits() == b.to_bits()));
    assert!(j1.iter().any(|v| *v != 0.0));
}
