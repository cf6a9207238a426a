//! Compile-fail tests of `motion!`: every compile-time check, with its exact message.

#[test]
fn macro_ui() {
    // trybuild builds the cases from a generated crate elsewhere; URDF paths in them are
    // relative to this package, so tell the macro where that is.
    std::env::set_var("MCMOTION_MACROS_MANIFEST_DIR", env!("CARGO_MANIFEST_DIR"));
    trybuild::TestCases::new().compile_fail("tests/ui/*.rs");
}
