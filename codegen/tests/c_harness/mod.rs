//! Runs the emitted C beside the emitted Rust of the same request on the same inputs.
//!
//! Both sides are programs generated from the C emitter's description of the module
//! ([`codegen::EmittedC`]: every function, its inputs and outputs, every init function and
//! constant), so a function added to the Rust emission is compared without a line here.
//! The Rust side is the standalone file `fishdyn codegen` writes (`render_file` of
//! [`codegen::emit`], the code `planar_chain!` expands to) compiled by `rustc`; the C side
//! is the emitted `.c` included by a small `main`, compiled by the system C compiler with
//! `-std=c99 -O2 -Wall -Wextra -Werror -pedantic -Wshadow -Wconversion`. Each prints every
//! output of every function at every state with 17 significant digits (exact for a
//! double, both ways), and the comparison is bit for bit.
//!
//! The sines and cosines: the Rust module has its own kernels (fdlibm after a Cody–Waite
//! reduction, `models::sin_cos`), and the C file the same kernels written in C. With
//! `trig: Trig::Rust` the C is built with `FISHDYN_SIN_COS` looking the angle up in a table
//! of the Rust kernels' values for the state's joint angles (sent with the state), so every
//! other operation is compared exactly whatever the C's own kernels do; `Trig::Own` leaves
//! the file's own `sin_cos` in place.

#![allow(dead_code)]

use codegen::{ConstantKind, EmittedC, InitArgument, Request, Support};
use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The environment variable that makes a missing C compiler a failure (CI sets it).
pub const REQUIRE: &str = "FISHDYN_REQUIRE_CC";

/// The C compiler (`$CC`, else `cc`, else `gcc`), or `None` with a loud message when there
/// is none and [`REQUIRE`] is not set.
///
/// # Panics
///
/// When there is none and [`REQUIRE`] is `1`.
pub fn compiler() -> Option<String> {
    let candidates: Vec<String> = std::env::var("CC")
        .ok()
        .into_iter()
        .chain(["cc".to_string(), "gcc".to_string()])
        .collect();
    for c in &candidates {
        if Command::new(c)
            .arg("--version")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
        {
            return Some(c.clone());
        }
    }
    if std::env::var(REQUIRE).as_deref() == Ok("1") {
        panic!("no C compiler ({}) and {REQUIRE}=1", candidates.join(", "));
    }
    eprintln!(
        "\n==================== SKIPPED ====================\n\
         no C compiler found (tried {}): the emitted C is NOT tested.\n\
         Install one or set CC; CI sets {REQUIRE}=1 to make this a failure.\n\
         =================================================\n",
        candidates.join(", ")
    );
    None
}

/// The strict flags every emitted file must compile under.
pub const STRICT: [&str; 11] = [
    "-std=c99",
    "-O2",
    "-Wall",
    "-Wextra",
    "-Werror",
    "-pedantic",
    "-Wshadow",
    "-Wconversion",
    "-Wmissing-prototypes",
    "-Wstrict-prototypes",
    "-Wdouble-promotion",
];

/// Where the C gets its sines and cosines.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Trig {
    /// The Rust kernels' values, by table (`FISHDYN_SIN_COS`).
    Rust,
    /// The emitted file's own `sin_cos` (the Rust kernels in C).
    Own,
}

/// A deterministic generator (SplitMix64) for the states and parameters.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

/// A physically valid random chain of `n` links: masses, inertias, lengths and centroids
/// in ranges like the VCUUV's, and the added-mass moments of a linear added-mass
/// distribution m_a(ξ) = a + (b − a) ξ / l on each link (a, b ≥ 0), so that the moments are
/// those of a real distribution and M = Λ + H(0) is positive definite.
pub fn random_parameters(n: usize, rng: &mut Rng) -> codegen::Parameters {
    let mut links = Vec::new();
    let mut moments = Vec::new();
    for _ in 0..n {
        let length = rng.uniform(0.1, 0.6);
        links.push(dynamics::Link {
            mass: rng.uniform(0.5, 8.0),
            inertia: rng.uniform(1e-3, 0.2),
            length,
            centroid: rng.uniform(0.0, length),
            lateral_centroid: 0.0,
        });
        let (a, b) = (rng.uniform(0.0, 20.0), rng.uniform(0.0, 20.0));
        moments.push(dynamics::Moments {
            m0: length * (a + b) / 2.0,
            m1: length * length * (a + 2.0 * b) / 6.0,
            m2: length.powi(3) * (a + 3.0 * b) / 12.0,
            start: a,
            end: b,
        });
    }
    codegen::Parameters::try_new(links, moments, rng.uniform(0.2, 2.0))
        .expect("valid by construction")
}

/// A forebody for the floating-base functions.
pub fn forebody() -> dynamics::Forebody {
    dynamics::Forebody {
        mass: 23.5,
        inertia: 1.75,
        centroid: 0.42,
    }
}

/// The distinct inputs of a module's functions, `(name, shape)`, in a fixed order: each
/// state supplies one value of each, shared by every function that takes it.
fn slots(c: &EmittedC) -> Vec<(String, Vec<usize>)> {
    let mut s: BTreeSet<(String, Vec<usize>)> = BTreeSet::new();
    for f in &c.functions {
        for a in &f.inputs {
            s.insert((a.name.clone(), a.shape.clone()));
        }
    }
    s.into_iter().collect()
}

fn slot_var(name: &str, shape: &[usize]) -> String {
    format!("{name}_{}", shape.iter().product::<usize>())
}

fn len(shape: &[usize]) -> usize {
    shape.iter().product()
}

/// The C `main` around the emitted source.
fn c_harness(c: &EmittedC, module: &str, links: usize) -> String {
    let mut h = String::new();
    h.push_str(
        "#include <stdio.h>\n#include <stdlib.h>\n#include <string.h>\n\n\
         static int table_size;\nstatic double table[64][3];\n\n\
         #ifdef HARNESS_RUST_TRIG\n\
         static void table_sin_cos(double x, double *s, double *c)\n{\n    int i;\n\
         \x20   for (i = 0; i < table_size; ++i) {\n\
         \x20       if (memcmp(&x, &table[i][0], sizeof x) == 0) {\n\
         \x20           *s = table[i][1];\n            *c = table[i][2];\n            return;\n        }\n    }\n\
         \x20   fprintf(stderr, \"sin_cos of %.17g, which is no joint angle of the state\\n\", x);\n\
         \x20   exit(3);\n}\n\n\
         #define FISHDYN_SIN_COS(x, s, c) table_sin_cos(x, s, c)\n#endif\n\n",
    );
    let _ = writeln!(h, "#include \"{module}.c\"\n");
    h.push_str(
        "static double next(void)\n{\n    double v;\n    if (scanf(\"%lf\", &v) != 1) {\n\
         \x20       fprintf(stderr, \"short input\\n\");\n        exit(2);\n    }\n    return v;\n}\n\n\
         static void show(const char *name, const double *v, int count)\n{\n    int i;\n\
         \x20   printf(\"%s\", name);\n    for (i = 0; i < count; ++i) {\n        printf(\" %.17g\", v[i]);\n    }\n\
         \x20   printf(\"\\n\");\n}\n\n\
         static void show_libm(void)\n{\n    int i;\n    for (i = 0; i < table_size; ++i) {\n\
         \x20       printf(\"libm %.17g %.17g %.17g\\n\", table[i][0], sin(table[i][0]), cos(table[i][0]));\n    }\n}\n\n\
         int main(void)\n{\n    int i, k, states;\n",
    );
    let n = links;
    let needs = |a: InitArgument| c.inits.iter().any(|i| i.arguments.contains(&a));
    if needs(InitArgument::Links) {
        let _ = writeln!(h, "    fishdyn_link links[{n}];");
    }
    if needs(InitArgument::Moments) {
        let _ = writeln!(h, "    fishdyn_moments moments[{n}];");
    }
    if needs(InitArgument::Speed) {
        h.push_str("    double speed;\n");
    }
    if needs(InitArgument::Forebody) {
        h.push_str("    fishdyn_forebody forebody;\n");
    }
    for (k, init) in c.inits.iter().enumerate() {
        let _ = writeln!(h, "    {} p{k};", init.ty);
    }
    h.push_str("    int failed = 0;\n    (void)show;\n");
    // Parameters, in a fixed order: links, moments, speed, forebody.
    if needs(InitArgument::Links) {
        let _ = writeln!(
            h,
            "    for (i = 0; i < {n}; ++i) {{\n        links[i].mass = next();\n        links[i].inertia = next();\n        links[i].length = next();\n        links[i].centroid = next();\n    }}"
        );
    }
    if needs(InitArgument::Moments) {
        let _ = writeln!(
            h,
            "    for (i = 0; i < {n}; ++i) {{\n        moments[i].m0 = next();\n        moments[i].m1 = next();\n        moments[i].m2 = next();\n        moments[i].start = next();\n        moments[i].end = next();\n    }}"
        );
    }
    if needs(InitArgument::Speed) {
        h.push_str("    speed = next();\n");
    }
    if needs(InitArgument::Forebody) {
        h.push_str(
            "    forebody.mass = next();\n    forebody.inertia = next();\n    forebody.centroid = next();\n",
        );
    }
    for (k, init) in c.inits.iter().enumerate() {
        let args: Vec<&str> = init
            .arguments
            .iter()
            .map(|a| match a {
                InitArgument::Links => "links",
                InitArgument::Moments => "moments",
                InitArgument::Speed => "speed",
                InitArgument::Forebody => "&forebody",
            })
            .collect();
        let _ = writeln!(
            h,
            "    {{\n        fishdyn_params_error e;\n        const fishdyn_status s = {}(&p{k}, {}, &e);\n        printf(\"init {} %d\\n\", (int)s);\n        if (s != FISHDYN_OK) {{\n            failed = 1;\n        }}\n    }}",
            init.name,
            args.join(", "),
            init.rust_type
        );
    }
    h.push_str("    if (failed) {\n        return 0;\n    }\n");
    for k in &c.constants {
        match k.kind {
            ConstantKind::Numbers(len) => {
                let _ = writeln!(h, "    show(\"const {}\", {}, {len});", k.rust_name, k.name);
            }
            ConstantKind::Number => {
                let _ = writeln!(
                    h,
                    "    {{\n        const double v = {};\n        show(\"const {}\", &v, 1);\n    }}",
                    k.name, k.rust_name
                );
            }
            ConstantKind::Integer | ConstantKind::Strings(_) => {}
        }
    }
    h.push_str("    states = (int)next();\n    for (k = 0; k < states; ++k) {\n");
    for (name, shape) in slots(c) {
        let v = slot_var(&name, &shape);
        if shape.is_empty() {
            let _ = writeln!(h, "        const double {v} = next();");
        } else {
            let _ = writeln!(
                h,
                "        double {v}[{}];\n        for (i = 0; i < {}; ++i) {{\n            {v}[i] = next();\n        }}",
                len(&shape),
                len(&shape)
            );
        }
    }
    h.push_str(
        "        table_size = (int)next();\n        for (i = 0; i < table_size; ++i) {\n            table[i][0] = next();\n            table[i][1] = next();\n            table[i][2] = next();\n        }\n        show_libm();\n",
    );
    for f in &c.functions {
        h.push_str("        {\n");
        for o in &f.outputs {
            let dims: String = o.shape.iter().map(|d| format!("[{d}]")).collect();
            let _ = writeln!(h, "            double {}{dims};", o.name);
        }
        let mut args = Vec::new();
        if let Some(ty) = &f.method_of {
            let k = c
                .inits
                .iter()
                .position(|i| &i.ty == ty)
                .expect("a method of a parameter struct");
            args.push(format!("&p{k}"));
        }
        args.extend(f.inputs.iter().map(|a| slot_var(&a.name, &a.shape)));
        args.extend(f.outputs.iter().map(|o| o.name.clone()));
        let _ = writeln!(h, "            {}({});", f.name, args.join(", "));
        let _ = writeln!(h, "            printf(\"{}\");", f.rust_name);
        for o in &f.outputs {
            let flat = if o.shape.len() == 2 {
                format!("&{}[0][0]", o.name)
            } else {
                o.name.clone()
            };
            let _ = writeln!(
                h,
                "            for (i = 0; i < {}; ++i) {{\n                printf(\" %.17g\", ({flat})[i]);\n            }}",
                len(&o.shape)
            );
        }
        h.push_str("            printf(\"\\n\");\n        }\n");
    }
    h.push_str("    }\n    return 0;\n}\n");
    h
}

/// The Rust `main` around the emitted module (a standalone file, `support` inlined).
fn rust_harness(c: &EmittedC, module: &str, links: usize) -> String {
    let n = links;
    let mut h = String::new();
    h.push_str(
        "#![allow(warnings)]\ninclude!(\"module.rs\");\nuse std::io::Read;\n\
         trait Flat { fn flat(&self, out: &mut Vec<f64>); }\n\
         impl Flat for f64 { fn flat(&self, out: &mut Vec<f64>) { out.push(*self) } }\n\
         impl<const N: usize> Flat for [f64; N] { fn flat(&self, out: &mut Vec<f64>) { out.extend_from_slice(self) } }\n\
         impl<const R: usize, const C: usize> Flat for [[f64; C]; R] { fn flat(&self, out: &mut Vec<f64>) { for r in self { out.extend_from_slice(r) } } }\n\
         impl<A: Flat, B: Flat> Flat for (A, B) { fn flat(&self, out: &mut Vec<f64>) { self.0.flat(out); self.1.flat(out) } }\n\
         impl<A: Flat, B: Flat, C: Flat> Flat for (A, B, C) { fn flat(&self, out: &mut Vec<f64>) { self.0.flat(out); self.1.flat(out); self.2.flat(out) } }\n\
         impl<A: Flat, B: Flat, C: Flat, D: Flat> Flat for (A, B, C, D) { fn flat(&self, out: &mut Vec<f64>) { self.0.flat(out); self.1.flat(out); self.2.flat(out); self.3.flat(out) } }\n\
         fn show(name: &str, v: &impl Flat) { let mut o = Vec::new(); v.flat(&mut o); let mut s = String::from(name); for x in o { s.push_str(&format!(\" {x:?}\")); } println!(\"{s}\"); }\n\
         fn code(e: &fishdyn_dynamics::ParamsError) -> i32 { use fishdyn_dynamics::ParamsError as E; match e { E::Link { .. } => 1, E::Moment { .. } => 2, E::Speed(_) => 3, E::Forebody { .. } => 4, E::MassNotPositiveDefinite => 5, _ => 99 } }\n\
         fn main() {\n\
         \x20   let mut text = String::new();\n    std::io::stdin().read_to_string(&mut text).unwrap();\n\
         \x20   let mut it = text.split_whitespace().map(|t| t.parse::<f64>().expect(\"a number\"));\n\
         \x20   let mut next = move || it.next().expect(\"short input\");\n\
         \x20   println!(\"fma {}\", u8::from(cfg!(all(target_arch = \"x86_64\", target_feature = \"fma\"))));\n",
    );
    let needs = |a: InitArgument| c.inits.iter().any(|i| i.arguments.contains(&a));
    if needs(InitArgument::Links) {
        let _ = writeln!(
            h,
            "    let links: [fishdyn_dynamics::Link; {n}] = core::array::from_fn(|_| fishdyn_dynamics::Link {{ mass: next(), inertia: next(), length: next(), centroid: next(), lateral_centroid: 0.0 }});"
        );
    }
    if needs(InitArgument::Moments) {
        let _ = writeln!(
            h,
            "    let moments: [fishdyn_dynamics::Moments; {n}] = core::array::from_fn(|_| fishdyn_dynamics::Moments {{ m0: next(), m1: next(), m2: next(), start: next(), end: next() }});"
        );
    }
    if needs(InitArgument::Speed) {
        h.push_str("    let speed = next();\n");
    }
    if needs(InitArgument::Forebody) {
        h.push_str("    let forebody = fishdyn_dynamics::Forebody { mass: next(), inertia: next(), centroid: next() };\n");
    }
    h.push_str("    let mut failed = false;\n");
    for (k, init) in c.inits.iter().enumerate() {
        let args: Vec<&str> = init
            .arguments
            .iter()
            .map(|a| match a {
                InitArgument::Links => "&links",
                InitArgument::Moments => "&moments",
                InitArgument::Speed => "speed",
                InitArgument::Forebody => "&forebody",
            })
            .collect();
        let _ = writeln!(
            h,
            "    let p{k} = {module}::{}::new({});\n    println!(\"init {} {{}}\", p{k}.as_ref().map_or_else(code, |_| 0));\n    failed |= p{k}.is_err();",
            init.rust_type,
            args.join(", "),
            init.rust_type
        );
    }
    h.push_str("    if failed { return; }\n");
    for (k, _) in c.inits.iter().enumerate() {
        let _ = writeln!(h, "    let p{k} = p{k}.unwrap();");
    }
    for k in &c.constants {
        if matches!(k.kind, ConstantKind::Numbers(_) | ConstantKind::Number) {
            let _ = writeln!(h, "    show(\"const {0}\", &{module}::{0});", k.rust_name);
        }
    }
    h.push_str("    let states = next() as usize;\n    for _ in 0..states {\n");
    for (name, shape) in slots(c) {
        let v = slot_var(&name, &shape);
        if shape.is_empty() {
            let _ = writeln!(h, "        let {v}: f64 = next();");
        } else {
            let _ = writeln!(
                h,
                "        let {v}: [f64; {}] = core::array::from_fn(|_| next());",
                len(&shape)
            );
        }
    }
    h.push_str("        let table = next() as usize;\n        for _ in 0..3 * table { next(); }\n");
    // The module's own kernels (this build's), for the C side's table.
    for (name, shape) in slots(c) {
        if name == "q" {
            let v = slot_var(&name, &shape);
            let _ = writeln!(
                h,
                "        for x in {v} {{ let [s, c] = harness_trig::of(x); println!(\"trig {{x:?}} {{s:?}} {{c:?}}\"); }}"
            );
        }
    }
    for f in &c.functions {
        let args: Vec<String> = f
            .inputs
            .iter()
            .map(|a| {
                let v = slot_var(&a.name, &a.shape);
                if a.shape.is_empty() {
                    v
                } else {
                    format!("&{v}")
                }
            })
            .collect();
        let call = match &f.method_of {
            Some(ty) => {
                let k = c.inits.iter().position(|i| &i.ty == ty).expect("a struct");
                format!("p{k}.{}({})", f.rust_name, args.join(", "))
            }
            None => format!("{module}::{}({})", f.rust_name, args.join(", ")),
        };
        let _ = writeln!(h, "        show(\"{}\", &{call});", f.rust_name);
    }
    h.push_str("    }\n}\n");
    let _ = writeln!(
        h,
        "mod harness_trig {{\n{}\npub fn of(x: f64) -> [f64; 2] {{ sin_cos([x])[0] }}\n}}",
        models::sin_cos::SOURCE
    );
    h
}

/// One module under test: its request, the emitted C, its directory and the compiled
/// Rust side.
pub struct Case {
    pub request: Request,
    pub c: EmittedC,
    pub dir: PathBuf,
    rust_exe: PathBuf,
    rust_fma: bool,
    pub compiler: String,
}

fn run(cmd: &mut Command, what: &str) {
    let out = cmd.output().unwrap_or_else(|e| panic!("{what}: {e}"));
    assert!(
        out.status.success(),
        "{what} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

impl Case {
    /// Emits `request` in both languages into a fresh directory named `label`, compiles
    /// the emitted C on its own under [`STRICT`] (and its header as C++ where a C++
    /// compiler exists), and builds the Rust side (`rust_flags` added to rustc's).
    pub fn new(label: &str, request: Request, compiler: &str, rust_flags: &[&str]) -> Case {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("c-{label}"));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("test directory");
        let module = request.module.clone();
        let c = codegen::emit_c(
            &request,
            &["emitted by codegen/tests".into()],
            &format!("{module}.h"),
        )
        .expect("C emission");
        std::fs::write(dir.join(format!("{module}.h")), &c.header).unwrap();
        std::fs::write(dir.join(format!("{module}.c")), &c.source).unwrap();
        run(
            Command::new(compiler)
                .args(STRICT)
                .arg("-c")
                .arg(format!("{module}.c"))
                .current_dir(&dir),
            "compiling the emitted C under the strict flags",
        );
        if Command::new("c++")
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
        {
            run(
                Command::new("c++")
                    .args([
                        "-x",
                        "c++",
                        "-std=c++11",
                        "-fsyntax-only",
                        "-Wall",
                        "-Wextra",
                        "-Werror",
                        "-pedantic",
                    ])
                    .arg(format!("{module}.h"))
                    .current_dir(&dir),
                "reading the emitted header as C++",
            );
        }
        // The Rust side: the standalone file, with the dynamics interface inlined.
        let rust =
            codegen::emit(&request.clone().with_support(Support::Inline)).expect("Rust emission");
        let text = codegen::render_file(&rust.tokens, &[]).expect("render");
        std::fs::write(dir.join("module.rs"), text).unwrap();
        std::fs::write(
            dir.join("harness.rs"),
            rust_harness(&c, &module, request.links),
        )
        .unwrap();
        std::fs::write(dir.join("harness.c"), c_harness(&c, &module, request.links)).unwrap();
        let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
        let exe = dir.join("rust_side");
        run(
            Command::new(rustc)
                .args([
                    "--edition",
                    "2024",
                    "-C",
                    "opt-level=1",
                    "-C",
                    "target-cpu=native",
                ])
                .args(rust_flags)
                .arg("-o")
                .arg(&exe)
                .arg(dir.join("harness.rs"))
                .current_dir(env!("CARGO_MANIFEST_DIR")),
            "compiling the Rust side",
        );
        let probe = Command::new(&exe)
            .stdin(Stdio::null())
            .output()
            .expect("the Rust side runs");
        let rust_fma = String::from_utf8_lossy(&probe.stdout).starts_with("fma 1");
        Case {
            request,
            c,
            dir,
            rust_exe: exe,
            rust_fma,
            compiler: compiler.to_string(),
        }
    }

    /// Whether the Rust side's `mul_add` is one FMA instruction (else the plain operations).
    pub fn rust_fma(&self) -> bool {
        self.rust_fma
    }

    /// Builds the C side `label` from `source` (the emitted `.c`, or a mutation of it),
    /// with fused multiply-adds or (`fma` false) `FISHDYN_NO_FMA`, and `trig`.
    pub fn build_c(&self, label: &str, source: &str, trig: Trig, fma: bool) -> PathBuf {
        let module = &self.request.module;
        std::fs::write(self.dir.join(format!("{module}.c")), source).unwrap();
        let exe = self.dir.join(format!("c_side_{label}"));
        let mut cmd = Command::new(&self.compiler);
        cmd.args(STRICT).current_dir(&self.dir);
        if trig == Trig::Rust {
            cmd.arg("-DHARNESS_RUST_TRIG");
        }
        if !fma {
            cmd.arg("-DFISHDYN_NO_FMA");
        }
        cmd.arg("-o").arg(&exe).arg("harness.c").arg("-lm");
        run(&mut cmd, "compiling the C harness");
        std::fs::write(self.dir.join(format!("{module}.c")), &self.c.source).unwrap();
        exe
    }

    /// The input text: parameters, then `states` random states, each with its table of
    /// the Rust kernels' sines and cosines of every joint angle.
    pub fn input(&self, params: Option<&codegen::Parameters>, states: usize, seed: u64) -> String {
        let mut rng = Rng::new(seed);
        let mut s = String::new();
        let needs = |a: InitArgument| self.c.inits.iter().any(|i| i.arguments.contains(&a));
        if let Some(p) = params {
            if needs(InitArgument::Links) {
                for l in p.links() {
                    let _ = writeln!(
                        s,
                        "{:?} {:?} {:?} {:?}",
                        l.mass, l.inertia, l.length, l.centroid
                    );
                }
            }
            if needs(InitArgument::Moments) {
                for m in p.moments() {
                    let _ = writeln!(
                        s,
                        "{:?} {:?} {:?} {:?} {:?}",
                        m.m0, m.m1, m.m2, m.start, m.end
                    );
                }
            }
            if needs(InitArgument::Speed) {
                let _ = writeln!(s, "{:?}", p.speed());
            }
        }
        if needs(InitArgument::Forebody) {
            let f = forebody();
            let _ = writeln!(s, "{:?} {:?} {:?}", f.mass, f.inertia, f.centroid);
        }
        let _ = writeln!(s, "{states}");
        let slots = slots(&self.c);
        for k in 0..states {
            let mut angles = Vec::new();
            for (name, shape) in &slots {
                let values: Vec<f64> = (0..len(shape).max(1))
                    .map(|_| match (name.as_str(), k) {
                        // The first state at rest (every angle inside ±π/4: the kernels
                        // without reduction), then ordinary and large angles.
                        (_, 0) => 0.0,
                        ("q", k) if k % 4 == 3 => rng.uniform(-40.0, 40.0),
                        ("q", _) => rng.uniform(-3.2, 3.2),
                        ("qd", _) => rng.uniform(-3.0, 3.0),
                        ("qdd", _) => rng.uniform(-20.0, 20.0),
                        ("tau", _) => rng.uniform(-60.0, 60.0),
                        ("u", _) => rng.uniform(0.0, 3.0),
                        _ => rng.uniform(-1.0, 1.0),
                    })
                    .collect();
                if name == "q" {
                    angles.extend(values.iter().copied());
                }
                let text: Vec<String> = values.iter().map(|v| format!("{v:?}")).collect();
                let _ = writeln!(s, "{}", text.join(" "));
            }
            let mut sin = vec![0.0; angles.len()];
            let mut cos = vec![0.0; angles.len()];
            models::sin_cos::sin_cos_into(&angles, &mut sin, &mut cos);
            let _ = writeln!(s, "{}", angles.len());
            for i in 0..angles.len() {
                let _ = writeln!(s, "{:?} {:?} {:?}", angles[i], sin[i], cos[i]);
            }
        }
        s
    }

    /// Runs the Rust side on `input`.
    pub fn rust_run(&self, input: &str) -> Vec<Line> {
        self.rust_run_with_trig(input).0
    }

    /// Runs the Rust side on `input`: its lines, and its own kernels' (angle, sin, cos) of
    /// every joint angle, state by state.
    pub fn rust_run_with_trig(&self, input: &str) -> (Vec<Line>, Vec<Line>) {
        parse(&execute(&self.rust_exe, input))
            .into_iter()
            .filter(|l| l.name != "fma")
            .partition(|l| l.name != "trig")
    }

    /// `input` with each state's table replaced by the Rust side's own values (`trig`, in
    /// order): the kernels of the Rust build, whatever its target features.
    pub fn with_rust_table(&self, input: &str, trig: &[Line]) -> String {
        let mut values = trig.iter();
        let mut out = String::new();
        let mut lines = input.lines();
        let slots = slots(&self.c).len();
        // Parameters and the state count pass through; each state's table is rewritten.
        let states: usize;
        loop {
            let l = lines.next().expect("the state count");
            let _ = writeln!(out, "{l}");
            if !l.contains(' ') && !l.contains('.') {
                states = l.trim().parse().expect("a count");
                break;
            }
        }
        for _ in 0..states {
            for _ in 0..slots {
                let _ = writeln!(out, "{}", lines.next().expect("a slot"));
            }
            let count: usize = lines
                .next()
                .expect("a table")
                .trim()
                .parse()
                .expect("count");
            let _ = writeln!(out, "{count}");
            for _ in 0..count {
                lines.next();
                let t = values.next().expect("a trig line");
                let _ = writeln!(out, "{:?} {:?} {:?}", t.values[0], t.values[1], t.values[2]);
            }
        }
        out
    }
}

/// Runs `exe` with `input` on its standard input and returns its standard output.
pub fn execute(exe: &Path, input: &str) -> String {
    use std::io::Write;
    let mut child = Command::new(exe)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(input.as_bytes())
        .expect("write input");
    let out = child.wait_with_output().expect("run");
    assert!(
        out.status.success(),
        "{} failed: {}",
        exe.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

/// Runs a C side on `input`: its lines, and separately libm's (angle, sin, cos).
pub fn run_c(exe: &Path, input: &str) -> (Vec<Line>, Vec<Line>) {
    parse(&execute(exe, input))
        .into_iter()
        .partition(|l| l.name != "libm")
}

/// One printed line: a name (function, `init Params`, `const NAME`) and its numbers.
#[derive(Debug, Clone)]
pub struct Line {
    pub name: String,
    pub values: Vec<f64>,
}

fn parse(text: &str) -> Vec<Line> {
    text.lines()
        .map(|l| {
            let mut words: Vec<&str> = l.split_whitespace().collect();
            let mut name = words.remove(0).to_string();
            if matches!(name.as_str(), "init" | "const") {
                name = format!("{name} {}", words.remove(0));
            }
            let values = words
                .iter()
                .map(|w| {
                    w.parse::<f64>()
                        .unwrap_or_else(|_| panic!("not a number: {w} in {l}"))
                })
                .collect();
            Line { name, values }
        })
        .collect()
}

/// The differences of two runs: `(line name, entry, c, rust)`, and whether the lines
/// themselves (names, counts) agree.
pub fn differences(
    c: &[Line],
    rust: &[Line],
    tolerance: impl Fn(&str, f64, f64) -> bool,
) -> Vec<String> {
    let mut out = Vec::new();
    if c.len() != rust.len() {
        out.push(format!(
            "{} lines from C, {} from Rust",
            c.len(),
            rust.len()
        ));
    }
    for (k, (a, b)) in c.iter().zip(rust).enumerate() {
        if a.name != b.name || a.values.len() != b.values.len() {
            out.push(format!(
                "line {k}: C `{}` ({} values), Rust `{}` ({} values)",
                a.name,
                a.values.len(),
                b.name,
                b.values.len()
            ));
            continue;
        }
        for (i, (x, y)) in a.values.iter().zip(&b.values).enumerate() {
            if !tolerance(&a.name, *x, *y) {
                out.push(format!("line {k} `{}`[{i}]: C {x:e}, Rust {y:e}", a.name));
            }
        }
    }
    out
}

/// `source` with one digit of the first number literal (of six or more decimals) in the
/// function `function` changed (a twin: one coefficient off by about 1e-4 relative).
pub fn mutate_first_literal(source: &str, function: &str) -> String {
    let start = source
        .find(&format!("void {function}("))
        .expect("the function's definition");
    let body_start = start + source[start..].find('{').expect("a body");
    let bytes = source.as_bytes();
    let mut k = body_start;
    // A literal: a digit run containing a '.', not part of a name.
    loop {
        k += 1;
        if bytes[k].is_ascii_digit()
            && !(bytes[k - 1].is_ascii_alphanumeric() || bytes[k - 1] == b'_')
        {
            let mut end = k;
            while bytes[end].is_ascii_digit() || bytes[end] == b'.' {
                end += 1;
            }
            if let Some(dot) = source[k..end].find('.')
                && end - (k + dot) > 5
            {
                // The fourth digit after the point: a change far above the rounding.
                let at = k + dot + 4;
                let digit = bytes[at];
                let swapped = if digit == b'9' {
                    '8'
                } else {
                    char::from(digit + 1)
                };
                let mut out = source.to_string();
                out.replace_range(at..at + 1, &swapped.to_string());
                return out;
            }
            k = end;
        }
    }
}

/// Bit for bit.
pub fn identical(_: &str, c: f64, rust: f64) -> bool {
    c.to_bits() == rust.to_bits()
}
