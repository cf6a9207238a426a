//! Every example's spec, for the programs that solve them all (`benchmark`, `robustness`,
//! `solve_times`, `working_set`) and for the test suite (`dsl/tests/example_specs.rs`). Each
//! spec lives in its example's file; this module includes those files.
#![allow(dead_code)]
// Each spec's file loads `common/mod.rs` for itself, so that it also builds alone.
#![allow(clippy::duplicate_mod)]

#[path = "../kick.rs"]
pub mod kick;
#[path = "../platform_walk.rs"]
pub mod platform_walk;
#[path = "../romeo_step.rs"]
pub mod romeo_step;
#[path = "../sit.rs"]
pub mod sit;
#[path = "../table_lean.rs"]
pub mod table_lean;
#[path = "../talos_jump.rs"]
pub mod talos_jump;
#[path = "../talos_reach.rs"]
pub mod talos_reach;
#[path = "../talos_walk.rs"]
pub mod talos_walk;

#[path = "../common/mod.rs"]
pub mod common;

// The specs by name, for the tests (the programs name them through `paper_examples`).
#[allow(unused_imports)]
pub use kick::kick;
#[allow(unused_imports)]
pub use platform_walk::{platform_walk, platform_walk_clear};
#[allow(unused_imports)]
pub use romeo_step::romeo_step;
#[allow(unused_imports)]
pub use sit::sit;
#[allow(unused_imports)]
pub use table_lean::{table_lean, table_lean_clear};
#[allow(unused_imports)]
pub use talos_jump::talos_jump;
#[allow(unused_imports)]
pub use talos_reach::talos_reach;
#[allow(unused_imports)]
pub use talos_walk::talos_walk;

use mcmotion::problem::Problem;

/// Every example with its output name, in the order the tables list them: the paper's, the
/// Talos walk, the Romeo step and the whole Talos's reach (specs for robots the project had
/// not solved, untuned).
pub fn paper_examples() -> Vec<(&'static str, Problem)> {
    vec![
        ("table_lean", table_lean::table_lean()),
        ("platform_walk", platform_walk::platform_walk(None)),
        (
            "platform_walk_band",
            platform_walk::platform_walk(Some((560.0, 580.0))),
        ),
        ("kick", kick::kick(false)),
        ("kick_hand", kick::kick(true)),
        ("sit", sit::sit()),
        ("talos_walk", talos_walk::talos_walk(false)),
        ("talos_walk_legs", talos_walk::talos_walk(true)),
        ("romeo_step", romeo_step::romeo_step()),
        ("talos_reach", talos_reach::talos_reach()),
    ]
}

/// Those of [`paper_examples`], then the jump (`talos_jump`), that `flags` wants (`--only`).
pub fn wanted(flags: &mcmotion::cli::Flags) -> Vec<(&'static str, Problem)> {
    paper_examples()
        .into_iter()
        .chain([("talos_jump", talos_jump::talos_jump())])
        .filter(|(name, _)| flags.wanted(name))
        .collect()
}
