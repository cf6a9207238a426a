//! Proc-macro DSL of mcmotion. The `motion!` macro arrives with issue 4; the crate exists so
//! the workspace layout is fixed from the start.
