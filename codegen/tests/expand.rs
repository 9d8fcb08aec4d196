//! The library side of `planar_chain!`: error reporting and the operation budget.

use codegen::{BakedValues, Function, ParamMode, Request, emit, expand};
use quote::quote;

fn error_text(tokens: proc_macro2::TokenStream) -> String {
    tokens.to_string()
}

#[test]
fn invalid_geometry_is_reported_with_the_file_and_field() {
    let dir = std::env::temp_dir().join(format!("fishdyn-codegen-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.toml");
    let text = geometry::VCUUV_TOML.replacen("mass = 58.6", "mass = -58.6", 1);
    assert_ne!(text, geometry::VCUUV_TOML, "the fixture edit applies");
    std::fs::write(&path, text).unwrap();
    let lit = path.to_string_lossy().into_owned();
    let out = error_text(expand(quote! { name = fish, geometry = #lit }));
    assert!(out.contains("compile_error"), "{out}");
    assert!(
        out.contains("links[0].mass") && out.contains("must be positive"),
        "{out}"
    );
    // The stub module follows the error.
    assert!(out.contains("pub mod fish"), "{out}");
}

#[test]
fn duplicate_keys_are_rejected() {
    let out = error_text(expand(quote! { name = a, links = 2, links = 3 }));
    assert!(out.contains("duplicate key `links`"), "{out}");
}

#[test]
fn too_many_links_is_an_emit_error() {
    let req = Request {
        module: "x".into(),
        links: 17,
        params: ParamMode::Runtime,
        functions: vec![],
        origin: "test".into(),
    };
    assert!(matches!(emit(&req), Err(codegen::EmitError::Links(17))));
}

/// docs/generator.md §2: in the absolute-angle basis H + c for the VCUUV costs roughly a
/// hundred floating-point operations (SymPy's best CSE output: about 300), with sin and
/// cos once per joint that matters (q2, q3, q4). A regression in the generator shows
/// here before it shows in a benchmark.
#[test]
fn vcuuv_operation_budget() {
    let v = geometry::Vehicle::vcuuv();
    let req = Request {
        module: "vcuuv".into(),
        links: 4,
        params: ParamMode::Baked(BakedValues::from_vehicle(&v)),
        functions: vec![
            Function::Inertia,
            Function::Coriolis,
            Function::ForwardDynamics,
        ],
        origin: "test".into(),
    };
    let e = emit(&req).unwrap();
    let get = |name: &str| e.stats.iter().find(|(f, _)| f == name).unwrap().1;
    let (h, c, fd) = (get("inertia"), get("coriolis"), get("forward_dynamics"));
    let flops = |x: codegen::OpCount| x.add + x.mul + x.div;
    assert!(flops(h) + flops(c) <= 100, "H + c: {h:?} {c:?}");
    assert_eq!(h.trig, 6, "one sin_cos per joint q2..q4");
    assert_eq!(c.trig, 6);
    // Forward dynamics solves M^θ θ̈ = T⁻ᵀ τ − c^θ: no H or c assembly, and the first
    // pivot of M^θ is a baked constant, so 3 divisions for 4 links.
    assert!(flops(fd) <= 130 && fd.div == 3, "forward dynamics: {fd:?}");
}
