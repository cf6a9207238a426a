//! Shared helpers for integration tests: where the reference data lives.
//!
//! Use from a test crate with `mod support;`.
#![allow(dead_code)] // Each test crate uses a different subset.

use std::io::Write;
use std::path::PathBuf;

/// The repository's own test data (`tests/data/`, always present).
pub fn test_data_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/data")
}

/// The shared Pinocchio reference folder, or `None` (after printing a notice) when it is absent.
///
/// It is `$MCMOTION_REFERENCE_DIR` if set (handy in a git worktree), else
/// `CARGO_MANIFEST_DIR/../../shared/reference` (the `shared` folder next to the checkout).
/// Panics when it is missing and `CI=true`, or when `MCMOTION_REFERENCE_DIR` names a missing
/// folder: there, skipping would hide that the tests did not run.
pub fn shared_reference_dir() -> Option<PathBuf> {
    let explicit = std::env::var_os("MCMOTION_REFERENCE_DIR").map(PathBuf::from);
    let dir = explicit.clone().unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/reference")
    });
    if dir.is_dir() {
        return Some(dir);
    }
    let ci = std::env::var("CI").is_ok_and(|v| v == "true");
    if ci || explicit.is_some() {
        panic!("reference folder {} is missing", dir.display());
    }
    // Straight to stderr: libtest captures `eprintln!`, and the skip should be seen.
    let _ = writeln!(
        std::io::stderr(),
        "NOTICE: skipping, reference folder {} is missing (set MCMOTION_REFERENCE_DIR)",
        dir.display()
    );
    None
}
