//! Bad `planar_chain!` input is a compile error on the offending tokens with a message a
//! user can act on, and the stub module the macro still emits keeps uses of the module
//! from cascading into further errors (each `.stderr` holds exactly one error).
//!
//! Refresh the expected output after an intended message change with
//! `TRYBUILD=overwrite cargo test -p codegen-macro --test compile_fail`.

#[test]
fn bad_input_is_a_compile_error() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/compile_fail/*.rs");
}
