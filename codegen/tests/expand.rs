//! The library side of `planar_chain!`: error reporting and the operation budget.

use codegen::{Function, ParamMode, Parameters, Request, emit, expand};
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
    let req = Request::new("x", 17, ParamMode::Runtime).with_origin("test");
    assert!(matches!(emit(&req), Err(codegen::EmitError::Links(17))));
}

#[test]
fn a_keyword_or_non_identifier_module_name_is_an_error_not_a_panic() {
    for name in ["fn", "self", "match", "2fast", "a-b", ""] {
        let req = Request::new(name, 2, ParamMode::Runtime).with_origin("test");
        assert!(
            matches!(emit(&req), Err(codegen::EmitError::ModuleName(ref n)) if n == name),
            "{name}"
        );
    }
}

/// docs/generator.md §2: in the absolute-angle basis H + c for the VCUUV costs roughly a
/// hundred floating-point operations (SymPy's best CSE output: about 300), with sin and
/// cos once per joint that matters (q2, q3, q4). The budgets are the counts the generator
/// reaches today (README's table), so a regression shows here before it shows in a
/// benchmark; an improvement should lower them.
#[test]
fn vcuuv_operation_budget() {
    let v = geometry::Vehicle::vcuuv();
    let req = Request::new("vcuuv", 4, ParamMode::Baked(Parameters::from_vehicle(&v)))
        .with_functions([
            Function::Inertia,
            Function::Coriolis,
            Function::InertiaAndCoriolis,
            Function::ForwardDynamics,
            Function::ForwardDynamicsHydro,
        ])
        .with_origin("test");
    let e = emit(&req).unwrap();
    let get = |name: &str| e.stats.iter().find(|(f, _)| f == name).unwrap().1;
    let (h, c, hc) = (get("inertia"), get("coriolis"), get("inertia_and_coriolis"));
    let (fd, fdh) = (get("forward_dynamics"), get("forward_dynamics_hydro"));
    let flops = |x: codegen::OpCount| x.add + x.mul + x.div;
    assert!(flops(h) <= 34, "H: {h:?}");
    assert!(flops(c) <= 49, "c: {c:?}");
    assert!(flops(hc) <= 75, "H + c: {hc:?}");
    assert_eq!(
        (h.trig, c.trig, hc.trig),
        (6, 6, 6),
        "one sin_cos per joint q2..q4"
    );
    // Forward dynamics solves M^θ θ̈ = T⁻ᵀ τ − c^θ: no H or c assembly, and the first
    // pivot of M^θ is a baked constant, so 3 divisions for 4 links.
    assert!(flops(fd) <= 124 && fd.div == 3, "forward dynamics: {fd:?}");
    assert!(
        flops(fdh) <= 194 && fdh.div == 3,
        "forward dynamics + EBT: {fdh:?}"
    );
}

/// `base = floating`: a bad value and a geometry without `[forebody]` are compile errors;
/// baked emission without the forebody's values is an emit error; a floating module has
/// the two functions, reads the heading and the joints but never the position.
#[test]
fn floating_base_inputs_and_emission() {
    let out = error_text(expand(quote! { name = a, links = 2, base = free }));
    assert!(
        out.contains("`base` must be `fixed` or `floating`"),
        "{out}"
    );
    let servo = concat!(env!("CARGO_MANIFEST_DIR"), "/../geometry/servo-robot.toml");
    let out = error_text(expand(
        quote! { name = s, geometry = #servo, base = floating },
    ));
    assert!(out.contains("has no [forebody] table"), "{out}");
    assert!(
        out.contains("fn floating_inertia"),
        "the stub has the floating functions"
    );
    let v = geometry::Vehicle::vcuuv();
    let request = |base| {
        Request::new("vcuuv", 4, ParamMode::Baked(Parameters::from_vehicle(&v)))
            .with_functions([Function::Inertia])
            .with_origin("test")
            .with_base(base)
    };
    assert!(matches!(
        emit(&request(codegen::Base::Floating(None))),
        Err(codegen::EmitError::Parameters(_))
    ));
    let e = emit(&request(codegen::Base::Floating(v.forebody))).unwrap();
    let text = e.tokens.to_string();
    let (start, end) = (
        text.find("pub fn floating_inertia")
            .expect("floating_inertia"),
        text.find("pub fn floating_coriolis")
            .expect("floating_coriolis"),
    );
    let inertia = &text[start..end];
    assert!(
        inertia.starts_with("pub fn floating_inertia (q : & [f64 ; 7]) -> FloatingMatrix"),
        "{inertia}"
    );
    assert!(
        text[end..].starts_with(
            "pub fn floating_coriolis (q : & [f64 ; 7] , qd : & [f64 ; 7]) -> [f64 ; 7]"
        )
    );
    // The heading and joint 1 are read, the position never.
    assert!(
        inertia.contains("q [2]") && inertia.contains("q [3]"),
        "{inertia}"
    );
    assert!(
        !inertia.contains("q [0]") && !inertia.contains("q [1]"),
        "{inertia}"
    );
    // Fixed base: nothing of it.
    let fixed = emit(&request(codegen::Base::Fixed))
        .unwrap()
        .tokens
        .to_string();
    assert!(!fixed.contains("floating"));
}
