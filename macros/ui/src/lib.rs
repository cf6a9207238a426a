//! The compile-fail tests of `motion!` live in `tests/macro_ui.rs`; this crate has no code.
#![deny(missing_docs)]
