//! The emitted C against the emitted Rust, function by function, at random states
//! (docs/generator.md §17): bit for bit when both use the same sines and cosines, since
//! the C performs the Rust's operations in the Rust's order. The file's own `sin_cos` is
//! the Rust kernels written in C, so the default build is bit for bit too, and the kernel
//! alone is held to the Rust's bits at angles across its reduction (to ±10⁶ rad); libm (the
//! usual `FISHDYN_SIN_COS`) agrees with the Rust kernels within one ulp. The twins show the
//! comparison catches one changed coefficient, and a C built with the other FMA choice.
//!
//! The Rust side is `codegen::emit` of the same request (what `planar_chain!` expands to,
//! kept equal to the `generated` crate's VCUUV by `generated/tests/snapshot.rs`), compiled
//! by `rustc`; see `c_harness`. Without a C compiler the tests print a loud SKIPPED and
//! pass, unless `FISHDYN_REQUIRE_CC=1` (CI) makes that a failure.

mod c_harness;

use c_harness::{
    Case, Rng, Trig, compiler, differences, forebody, identical, mutate_first_literal,
    random_parameters, run_c,
};
use codegen::{Base, GeneralFunction, ParamMode, Parameters, Request};

fn request(module: &str, links: usize, params: ParamMode, base: Base) -> Request {
    Request::new(module, links, params)
        .with_origin(format!("the test case `{module}`"))
        .with_general(GeneralFunction::ALL)
        .with_base(base)
}

fn vcuuv() -> Parameters {
    Parameters::from_vehicle(&geometry::Vehicle::vcuuv())
}

/// Every line of the C run equals the Rust run's bit for bit; returns the lines compared.
fn assert_identical(case: &Case, params: Option<&Parameters>, states: usize, seed: u64) -> usize {
    let input = case.input(params, states, seed);
    let (rust, trig) = case.rust_run_with_trig(&input);
    let input = case.with_rust_table(&input, &trig);
    let exe = case.build_c("rust_trig", &case.c.source, Trig::Rust, case.rust_fma());
    let (c, _) = run_c(&exe, &input);
    let diff = differences(&c, &rust, identical);
    assert!(
        diff.is_empty(),
        "{}: {} differences from the Rust, first: {:#?}",
        case.request.module,
        diff.len(),
        &diff[..diff.len().min(8)]
    );
    // Every function at every state (and the init and constant lines) was compared.
    let per_state = case.c.functions.len();
    assert!(rust.len() >= per_state * states, "{} lines", rust.len());
    rust.len()
}

#[test]
fn the_vcuuv_in_c_is_the_rust_bit_for_bit() {
    let Some(cc) = compiler() else { return };
    let req = request(
        "vcuuv",
        4,
        ParamMode::Baked(vcuuv()),
        Base::Floating(Some(forebody())),
    );
    let case = Case::new("vcuuv", req, &cc, &[]);
    // All the Rust module's functions: 12 templates, 7 general, the 2 inverse-dynamics
    // and the 2 forward-dynamics derivatives, 2 floating.
    assert_eq!(case.c.functions.len(), 25);
    assert_identical(&case, None, 40, 1);
}

/// A module with loads folded in (docs/generator.md §18): the underwater arm's gravity,
/// buoyancy, damping and Coulomb friction, whose sign helpers (the exact sign and the
/// smooth law's tanh) the C defines operation for operation as the Rust.
#[test]
fn a_module_with_loads_in_c_is_the_rust_bit_for_bit() {
    let Some(cc) = compiler() else { return };
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/underwater_arm/underwater_arm.toml");
    let v = geometry::Vehicle::from_path(&path).unwrap();
    let req = Request::new("arm", 3, ParamMode::Baked(Parameters::from_vehicle(&v)))
        .with_origin("the test case `arm`")
        .with_general([GeneralFunction::Derivatives])
        .with_loads(codegen::Loads::from_vehicle(&v));
    let case = Case::new("arm", req, &cc, &[]);
    // 12 templates, the 2 inverse- and 2 forward-dynamics derivatives, and `gravity`,
    // `gravity_stiffness`, `joint_friction`.
    assert_eq!(case.c.functions.len(), 19);
    assert!(case.c.source.contains("smooth_sign(qd[0])"));
    assert!(case.c.source.contains("coulomb_sign(qd[0])"));
    assert_identical(&case, None, 40, 3);
}

#[test]
fn run_time_modules_in_c_are_the_rust_bit_for_bit() {
    let Some(cc) = compiler() else { return };
    let mut rng = Rng::new(7);
    for links in [1, 3] {
        let req = request(
            &format!("chain{links}"),
            links,
            ParamMode::Runtime,
            Base::Floating(None),
        );
        let case = Case::new(&format!("chain{links}"), req, &cc, &[]);
        assert_eq!(case.c.inits.len(), 2, "Params and FloatingParams");
        let params = random_parameters(links, &mut rng);
        assert_identical(&case, Some(&params), 30, links as u64);
    }
    // Eight links: the templates and the general path's H and c (the regressors of eight
    // links are large; one and three links above have them).
    let mut req = request("chain8", 8, ParamMode::Runtime, Base::Fixed);
    req.general = vec![GeneralFunction::Inertia, GeneralFunction::Coriolis];
    let case = Case::new("chain8", req, &cc, &[]);
    assert_identical(&case, Some(&random_parameters(8, &mut rng)), 20, 8);
}

#[test]
fn a_random_geometry_baked_in_c_is_the_rust_bit_for_bit() {
    let Some(cc) = compiler() else { return };
    let mut rng = Rng::new(2026);
    let params = random_parameters(5, &mut rng);
    let req = request("random5", 5, ParamMode::Baked(params), Base::Fixed);
    let case = Case::new("random5", req, &cc, &[]);
    assert_identical(&case, None, 30, 5);
}

#[test]
fn twins_a_changed_coefficient_or_the_other_fma_choice_is_caught() {
    let Some(cc) = compiler() else { return };
    let req = request("twin", 4, ParamMode::Baked(vcuuv()), Base::Fixed);
    let case = Case::new("twin", req, &cc, &[]);
    let input = case.input(None, 10, 3);
    let rust = case.rust_run(&input);
    // One literal of `twin_inertia` off in its fourth decimal.
    let mutated = mutate_first_literal(&case.c.source, "twin_inertia");
    assert_ne!(mutated, case.c.source);
    let exe = case.build_c("mutated", &mutated, Trig::Rust, case.rust_fma());
    let (c, _) = run_c(&exe, &input);
    let diff = differences(&c, &rust, identical);
    assert!(
        diff.iter().any(|d| d.contains("`inertia`")),
        "the changed coefficient went unnoticed: {diff:?}"
    );
    // Only `inertia` differs from what the unmutated C, built the same way, gives (in the
    // portable build the twin's C and the Rust can differ by an ulp elsewhere too).
    let exe = case.build_c("unmutated", &case.c.source, Trig::Rust, case.rust_fma());
    let (unmutated, _) = run_c(&exe, &input);
    let baseline = differences(&unmutated, &rust, identical);
    assert!(
        diff.iter()
            .filter(|d| !baseline.contains(d))
            .all(|d| d.contains("`inertia`")),
        "{diff:?}"
    );
    // The other FMA choice: the comparison sees whether a*b + c is fused.
    let exe = case.build_c("other_fma", &case.c.source, Trig::Rust, !case.rust_fma());
    let (c, _) = run_c(&exe, &input);
    assert!(
        !differences(&c, &rust, identical).is_empty(),
        "C with the other FMA choice equals the Rust bit for bit: the comparison cannot see fusing"
    );
}

#[test]
fn without_fma_the_c_is_the_portable_rust_bit_for_bit() {
    let Some(cc) = compiler() else { return };
    let req = request("portable", 4, ParamMode::Baked(vcuuv()), Base::Fixed);
    let case = Case::new("portable", req, &cc, &["-C", "target-feature=-fma"]);
    assert!(!case.rust_fma());
    assert_identical(&case, None, 20, 11);
}

#[test]
fn with_its_own_sines_the_c_is_the_rust_bit_for_bit() {
    let Some(cc) = compiler() else { return };
    let req = request("own_trig", 4, ParamMode::Baked(vcuuv()), Base::Fixed);
    let case = Case::new("own_trig", req, &cc, &[]);
    let input = case.input(None, 40, 21);
    let rust = case.rust_run(&input);
    // The file's own `sin_cos` (the Rust kernels written in C), no table.
    let exe = case.build_c("own_trig", &case.c.source, Trig::Own, case.rust_fma());
    let (c, libm) = run_c(&exe, &input);
    // libm, the usual FISHDYN_SIN_COS, against the Rust kernels: within one unit in the
    // last place (so a C build that supplies libm's agrees to rounding).
    let mut worst_ulps = 0u64;
    for l in &libm {
        let (mut s, mut co) = ([0.0], [0.0]);
        models::sin_cos::sin_cos_into(&l.values[..1], &mut s, &mut co);
        for (a, b) in [(l.values[1], s[0]), (l.values[2], co[0])] {
            let ulps = (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
            worst_ulps = worst_ulps.max(ulps);
        }
    }
    assert!(
        worst_ulps <= 1,
        "libm and the Rust kernels differ by {worst_ulps} ulps"
    );
    let diff = differences(&c, &rust, |_, a, b| a.to_bits() == b.to_bits());
    assert!(diff.is_empty(), "{diff:#?}");
}

/// The emitted file's `sin_cos` alone against the Rust kernels (`models::sin_cos`), bit for
/// bit, at angles inside ±π/4 (no reduction), in every quadrant out to ±100 rad, at
/// multiples of π/2 and out to ±10⁶ rad (large reduction multiples); at ±10¹⁶ both fall
/// back to their libraries' sines (libm in C, the Rust kernels' own reduction stops at 2⁵¹),
/// which is only checked for agreement to 1e-15.
#[test]
fn the_c_sin_cos_is_the_rust_kernels_bit_for_bit() {
    let Some(cc) = compiler() else { return };
    let req = request("kernel", 4, ParamMode::Baked(vcuuv()), Base::Fixed);
    let case = Case::new("kernel", req, &cc, &[]);
    let exe = sin_cos_program(&case, &cc, &case.c.source, "kernel_main");
    let mut rng = Rng::new(7);
    let mut angles: Vec<f64> = Vec::new();
    for _ in 0..400 {
        angles.push(rng.uniform(-std::f64::consts::FRAC_PI_4, std::f64::consts::FRAC_PI_4));
        angles.push(rng.uniform(-100.0, 100.0));
        angles.push(rng.uniform(-1e6, 1e6));
    }
    for k in -8..=8 {
        angles.push(f64::from(k) * std::f64::consts::FRAC_PI_2);
    }
    angles.extend([
        0.0,
        -0.0,
        std::f64::consts::FRAC_PI_4,
        -std::f64::consts::FRAC_PI_4,
    ]);
    let far = [1e16, -1e16];
    let input: String = angles
        .iter()
        .chain(&far)
        .map(|x| format!("{x:?}\n"))
        .collect();
    let output = c_harness::execute(&exe, &input);
    let lines: Vec<&str> = output.lines().collect();
    assert_eq!(lines.len(), angles.len() + far.len());
    let mut reduced = 0;
    for (x, line) in angles.iter().chain(&far).zip(&lines) {
        let c_side: Vec<f64> = line.split(' ').map(|v| v.parse().unwrap()).collect();
        let (mut s, mut co) = ([0.0], [0.0]);
        models::sin_cos::sin_cos_into(&[*x], &mut s, &mut co);
        if x.abs() < 2f64.powi(51) {
            assert_eq!(
                (c_side[0].to_bits(), c_side[1].to_bits()),
                (s[0].to_bits(), co[0].to_bits()),
                "sin_cos({x:?}): C {c_side:?}, Rust [{:?}, {:?}]",
                s[0],
                co[0]
            );
            reduced += usize::from(x.abs() > std::f64::consts::FRAC_PI_4);
        } else {
            let libm = [x.sin(), x.cos()];
            for (a, b) in c_side.iter().zip(libm) {
                assert!(
                    (a - b).abs() <= 1e-15,
                    "sin_cos({x:?}): C {a} against libm {b}"
                );
            }
        }
    }
    assert!(
        reduced > 800,
        "only {reduced} angles went through the reduction"
    );

    // The twin: the same program on a file whose leading sine coefficient lost its last
    // digits (2e-15 relative) gives other bits at some of the angles (41 of 1222 measured).
    let exact = "-1.66666666666666324348e-01";
    assert!(case.c.source.contains(exact));
    let mutated = case.c.source.replace(exact, "-1.666666666666663e-01");
    let twin = sin_cos_program(&case, &cc, &mutated, "kernel_twin");
    let twin_output = c_harness::execute(&twin, &input);
    let differ = lines
        .iter()
        .zip(twin_output.lines())
        .filter(|(a, b)| **a != *b)
        .count();
    assert!(
        differ > 10,
        "the mutated kernel changed only {differ} results"
    );
}

/// Compiles, under [`c_harness::STRICT`], a program that reads angles and prints the
/// `sin_cos` of `source` (an emitted file of `case`'s module, or a mutation of it) with 17
/// digits, built with this test binary's FMA choice (its kernels are the reference).
fn sin_cos_program(case: &Case, cc: &str, source: &str, name: &str) -> std::path::PathBuf {
    let module = &case.request.module;
    let file = format!("{name}_{module}.c");
    std::fs::write(case.dir.join(&file), source).unwrap();
    let program = format!(
        "#include <stdio.h>\n#include \"{file}\"\n\n\
         int main(void)\n{{\n    double x, s, c;\n    while (scanf(\"%lf\", &x) == 1) {{\n\
         \x20       sin_cos(x, &s, &c);\n        printf(\"%.17g %.17g\\n\", s, c);\n    }}\n\
         \x20   return 0;\n}}\n"
    );
    let main = format!("{name}.c");
    std::fs::write(case.dir.join(&main), program).unwrap();
    let exe = case.dir.join(name);
    let mut cmd = std::process::Command::new(cc);
    cmd.args(c_harness::STRICT).current_dir(&case.dir);
    if !cfg!(target_feature = "fma") {
        cmd.arg("-DFISHDYN_NO_FMA");
    }
    let built = cmd
        .arg("-o")
        .arg(&exe)
        .arg(&main)
        .arg("-lm")
        .status()
        .unwrap();
    assert!(built.success(), "compiling {main}");
    exe
}
