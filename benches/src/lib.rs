//! Criterion benchmarks of mcmotion, kept out of the other crates so that their tests never
//! build criterion. Run them with `cargo bench -p mcmotion-benches --features criterion`
//! (see `README.md` here for the groups and their figures).
#![deny(missing_docs)]
