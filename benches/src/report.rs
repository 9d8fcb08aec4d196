//! The performance report: criterion's median estimates read back from
//! `target/criterion`, the generated operation counts, and the machine, written as a
//! Markdown table (`PERFORMANCE.md`) and a PNG of the growth with link count.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use codegen::{Function, OpCount, ParamMode, Request};
use thiserror::Error;

use crate::catalogue::{self as cat, Quantity};
use crate::reference::SympyForm;

/// Why the report could not be produced.
#[derive(Debug, Error)]
pub enum ReportError {
    /// An estimates file exists but could not be read or parsed.
    #[error("{path}: {message}")]
    Estimates {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// The generator failed for a link count of the growth study.
    #[error("codegen for {links} links: {message}")]
    Codegen {
        /// Link count.
        links: usize,
        /// The generator's message.
        message: String,
    },
    /// A listing could not be derived or written for a link count of the listing study.
    #[error("listing of {links} links: {message}")]
    Listing {
        /// Link count.
        links: usize,
        /// What went wrong.
        message: String,
    },
    /// The figure could not be drawn or written.
    #[error(transparent)]
    Figure(#[from] figures::FigureError),
}

/// Target for generated forward dynamics, ns.
pub const TARGET_FD_NS: f64 = 60.0;

/// The machine the numbers were measured on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Machine {
    /// CPU model name from `/proc/cpuinfo`.
    pub cpu: String,
    /// Logical processors available to this process.
    pub cores: usize,
}

impl Machine {
    /// Reads `/proc/cpuinfo` (the first `model name`) and the available parallelism;
    /// unknown parts are reported as such.
    pub fn detect() -> Machine {
        let cpu = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|s| model_name(&s))
            .unwrap_or_else(|| "unknown CPU".to_string());
        let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
        Machine { cpu, cores }
    }
}

/// The first `model name` of a `/proc/cpuinfo` text.
fn model_name(cpuinfo: &str) -> Option<String> {
    cpuinfo.lines().find_map(|l| {
        let (key, value) = l.split_once(':')?;
        (key.trim() == "model name").then(|| value.trim().to_string())
    })
}

/// Criterion's output directory: `$CARGO_TARGET_DIR/criterion` if set, else the
/// workspace's `target/criterion`.
pub fn default_criterion_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(t) => PathBuf::from(t).join("criterion"),
        None => Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/criterion"),
    }
}

/// Median time per iteration (ns) of the benchmark at `id` (its path components under
/// the criterion directory), or `None` if it has not been run.
///
/// # Errors
///
/// [`ReportError::Estimates`] if the file exists but is not criterion's estimates.
pub fn median_ns(criterion: &Path, id: &[&str]) -> Result<Option<f64>, ReportError> {
    let mut path = criterion.to_path_buf();
    path.extend(id);
    path.push("new");
    path.push("estimates.json");
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => {
            return Err(ReportError::Estimates {
                path,
                message: e.to_string(),
            });
        }
    };
    parse_median(&text)
        .map(Some)
        .map_err(|message| ReportError::Estimates { path, message })
}

/// `median.point_estimate` of a criterion `estimates.json`, ns.
fn parse_median(text: &str) -> Result<f64, String> {
    let v: serde_json::Value = serde_json::from_str(text).map_err(|e| e.to_string())?;
    v.get("median")
        .and_then(|m| m.get("point_estimate"))
        .and_then(serde_json::Value::as_f64)
        .filter(|x| x.is_finite() && *x > 0.0)
        .ok_or_else(|| "no positive median.point_estimate".to_string())
}

/// Generated operation counts of one link count (run-time parameters).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GrowthOps {
    /// `inertia` plus `coriolis` (two functions, each with its own trig).
    pub hc: OpCount,
    /// `forward_dynamics`.
    pub fd: OpCount,
}

/// Total floating-point operations of a count (trig calls counted as one each).
pub fn total(c: &OpCount) -> usize {
    c.add + c.mul + c.div + c.trig
}

/// The operation counts `codegen` reports for an N-link chain.
///
/// # Errors
///
/// [`ReportError::Codegen`] if the generator rejects `links`.
pub fn growth_ops(links: usize) -> Result<GrowthOps, ReportError> {
    let req = Request::new(format!("chain{links}"), links, ParamMode::Runtime)
        .with_functions([Function::InertiaAndCoriolis, Function::ForwardDynamics])
        .with_origin(format!("a generic {links}-link chain"));
    let emitted = codegen::emit(&req).map_err(|e| ReportError::Codegen {
        links,
        message: e.to_string(),
    })?;
    let get = |name: &str| {
        emitted
            .stats
            .iter()
            .find(|(f, _)| f == name)
            .map(|(_, c)| *c)
            .unwrap_or_default()
    };
    Ok(GrowthOps {
        hc: get("inertia_and_coriolis"),
        fd: get("forward_dynamics"),
    })
}

/// Medians (ns) of one VCUUV quantity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuantityTimes {
    /// Which quantity.
    pub quantity: Quantity,
    /// Generated code.
    pub generated: Option<f64>,
    /// CRBA/RNEA baseline.
    pub baseline: Option<f64>,
    /// Symbolic evaluator.
    pub symbolic: Option<f64>,
}

/// Medians (ns) of one batched VCUUV quantity: one batch of [`cat::BATCH`] states,
/// through the scalar function state by state and through its `_x8` variant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatchedTimes {
    /// Criterion group.
    pub group: &'static str,
    /// What is computed, for the table.
    pub label: &'static str,
    /// The scalar function on the batch's states, one call each, ns per batch.
    pub scalar: Option<f64>,
    /// One `_x8` call on the batch, ns per batch.
    pub batched: Option<f64>,
}

impl BatchedTimes {
    /// The scalar time per state, ns.
    pub fn scalar_per_state(&self) -> Option<f64> {
        self.scalar.map(|t| t / cat::BATCH as f64)
    }
    /// The batched time per state, ns.
    pub fn batched_per_state(&self) -> Option<f64> {
        self.batched.map(|t| t / cat::BATCH as f64)
    }
}

/// Goal for batched H + c of the VCUUV, ns per state.
pub const TARGET_HC_X8_NS: f64 = 6.0;
/// Goal for batched forward dynamics + EBT of the VCUUV, ns per state.
pub const TARGET_FD_HYDRO_X8_NS: f64 = 10.0;
/// Goal for the batched H + c throughput against the scalar call measured in the same run.
pub const TARGET_HC_X8_SPEEDUP: f64 = 3.5;

/// One row of the growth study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrowthRow {
    /// Link count N.
    pub links: usize,
    /// Operation counts.
    pub ops: GrowthOps,
    /// Lagrangian derivation, ns.
    pub derive_lagrange: Option<f64>,
    /// Absolute-form derivation plus emission, ns.
    pub derive_emit: Option<f64>,
    /// H + c, generated / baseline, ns.
    pub hc: (Option<f64>, Option<f64>),
    /// Forward dynamics, generated / baseline, ns.
    pub fd: (Option<f64>, Option<f64>),
    /// The loop model `models::AnyChain` of the same chain (no compile-time module):
    /// H + c and forward dynamics, ns.
    pub loop_model: (Option<f64>, Option<f64>),
}

/// One row of the listing study (`fishdyn derive --links N` into a sink).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ListingRow {
    /// Link count N.
    pub links: usize,
    /// Derivation of every listed quantity, ns.
    pub derive: Option<f64>,
    /// Derivation plus the text listing, ns.
    pub derive_text: Option<f64>,
    /// Derivation plus the JSON listing, ns.
    pub derive_json: Option<f64>,
    /// The text listing of a finished derivation, ns.
    pub text: Option<f64>,
    /// The JSON listing of a finished derivation, ns.
    pub json: Option<f64>,
    /// Size of the text and of the JSON listing, bytes.
    pub bytes: (u64, u64),
}

/// Sizes in bytes of the text and JSON listings of `links` links (what
/// `fishdyn derive --links N` writes), counted without keeping them.
pub fn listing_bytes(links: usize) -> Result<(u64, u64), ReportError> {
    use symbolic::mechanics::chain::Chain;
    use symbolic::mechanics::derivation::{Derivation, Listing, Selection};
    /// A writer that only counts.
    struct Count(u64);
    impl std::io::Write for Count {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            self.0 += buf.len() as u64;
            Ok(buf.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }
    let chain = Chain::new(links).map_err(|e| ReportError::Listing {
        links,
        message: e.to_string(),
    })?;
    let d = Derivation::derive(&chain, Selection::ALL);
    let description = format!("{links}-link chain, symbolic parameters (SI)");
    let listing = Listing::new(&d, &description);
    let (mut text, mut json) = (Count(0), Count(0));
    listing
        .write_text(&mut text)
        .and_then(|()| listing.write_json(&mut json))
        .map_err(|e| ReportError::Listing {
            links,
            message: e.to_string(),
        })?;
    Ok((text.0, json.0))
}

/// One row of the linear-algebra comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct LinalgRow {
    /// What is solved.
    pub label: String,
    /// nalgebra fixed-size, nalgebra dynamic, faer, ns.
    pub times: [Option<f64>; 3],
}

/// Goal for the generated model-D forward-dynamics derivatives: at most this many
/// `forward_dynamics_hydro` calls measured in the same run (a ratio of times).
pub const TARGET_FD_DERIVATIVES_RATIO: f64 = 3.0;

/// Medians (ns) of the derivatives group [`cat::FD_DERIVATIVES`] of the VCUUV
/// (`benches/derivatives.rs`): one forward-dynamics call and the derivatives against it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DerivativeTimes {
    /// One `forward_dynamics_hydro` call ([`cat::FD_HYDRO_CALL`]), ns.
    pub forward: Option<f64>,
    /// Generated `forward_dynamics_hydro_derivatives` ([`cat::FD_HYDRO_DERIVATIVES`]), ns.
    pub generated: Option<f64>,
    /// Generated `forward_dynamics_derivatives`, rigid ([`cat::FD_RIGID_DERIVATIVES`]), ns.
    pub rigid: Option<f64>,
    /// Central differences of `forward_dynamics_hydro` ([`cat::FD_HYDRO_CENTRAL`]), ns.
    pub central: Option<f64>,
    /// The loop model's `forward_dynamics_hydro_derivatives`
    /// ([`cat::FD_HYDRO_DERIVATIVES_LOOP`]), ns.
    pub loop_model: Option<f64>,
}

impl DerivativeTimes {
    /// Reads the group's medians from the criterion directory `dir`.
    ///
    /// # Errors
    ///
    /// Any [`ReportError`] of [`median_ns`].
    pub fn collect(dir: &Path) -> Result<DerivativeTimes, ReportError> {
        let get = |f: &str| median_ns(dir, &[cat::FD_DERIVATIVES, f]);
        Ok(DerivativeTimes {
            forward: get(cat::FD_HYDRO_CALL)?,
            generated: get(cat::FD_HYDRO_DERIVATIVES)?,
            rigid: get(cat::FD_RIGID_DERIVATIVES)?,
            central: get(cat::FD_HYDRO_CENTRAL)?,
            loop_model: get(cat::FD_HYDRO_DERIVATIVES_LOOP)?,
        })
    }

    /// Each function's criterion name and median (ns), in table order.
    pub fn named(&self) -> [(&'static str, Option<f64>); 5] {
        [
            (cat::FD_HYDRO_CALL, self.forward),
            (cat::FD_HYDRO_DERIVATIVES, self.generated),
            (cat::FD_RIGID_DERIVATIVES, self.rigid),
            (cat::FD_HYDRO_CENTRAL, self.central),
            (cat::FD_HYDRO_DERIVATIVES_LOOP, self.loop_model),
        ]
    }

    /// The generated model-D derivatives ÷ one `forward_dynamics_hydro` call (the goal's
    /// ratio, dimensionless), if both were measured.
    pub fn generated_ratio(&self) -> Option<f64> {
        Some(self.generated? / self.forward?)
    }
}

/// Medians (ns) of the emitted-C group [`cat::EMITTED_C`] of the VCUUV
/// (`benches/c_emitted.rs`): the emitted C, the emitted Rust and the SymPy C reference.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EmittedCTimes {
    /// H + c by the emitted C ([`cat::EMITTED_HC_C`]), ns.
    pub hc_c: Option<f64>,
    /// H + c by the emitted Rust ([`cat::EMITTED_HC_RUST`]), ns.
    pub hc_rust: Option<f64>,
    /// H + c by the SymPy C, LagrangesMethod form ([`cat::EMITTED_HC_SYMPY`]), ns.
    pub hc_sympy: Option<f64>,
    /// Forward dynamics by the emitted C ([`cat::EMITTED_FD_C`]), ns.
    pub fd_c: Option<f64>,
    /// Forward dynamics by the emitted Rust ([`cat::EMITTED_FD_RUST`]), ns.
    pub fd_rust: Option<f64>,
}

impl EmittedCTimes {
    /// Reads the group's medians from the criterion directory `dir`.
    ///
    /// # Errors
    ///
    /// Any [`ReportError`] of [`median_ns`].
    pub fn collect(dir: &Path) -> Result<EmittedCTimes, ReportError> {
        let get = |f: &str| median_ns(dir, &[cat::EMITTED_C, f]);
        Ok(EmittedCTimes {
            hc_c: get(cat::EMITTED_HC_C)?,
            hc_rust: get(cat::EMITTED_HC_RUST)?,
            hc_sympy: get(cat::EMITTED_HC_SYMPY)?,
            fd_c: get(cat::EMITTED_FD_C)?,
            fd_rust: get(cat::EMITTED_FD_RUST)?,
        })
    }

    /// Each function's criterion name and median (ns).
    pub fn named(&self) -> [(&'static str, Option<f64>); 5] {
        [
            (cat::EMITTED_HC_C, self.hc_c),
            (cat::EMITTED_HC_RUST, self.hc_rust),
            (cat::EMITTED_HC_SYMPY, self.hc_sympy),
            (cat::EMITTED_FD_C, self.fd_c),
            (cat::EMITTED_FD_RUST, self.fd_rust),
        ]
    }
}

/// The flags `build.rs` compiles the emitted C with (each only if the compiler takes it).
pub const EMITTED_C_FLAGS: &str = "-std=c99 -O3 -march=native -ffp-contract=off";
/// The flags `build.rs` compiles the SymPy C references with.
pub const SYMPY_C_FLAGS: &str = "-O3 -march=native";

/// Everything the report shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Results {
    /// The machine.
    pub machine: Machine,
    /// VCUUV quantities.
    pub vcuuv: Vec<QuantityTimes>,
    /// VCUUV quantities over batches of eight states, scalar and `_x8`.
    pub batched: Vec<BatchedTimes>,
    /// Growth with link count.
    pub growth: Vec<GrowthRow>,
    /// The listing of `fishdyn derive --links N`.
    pub listing: Vec<ListingRow>,
    /// Linear algebra, nalgebra versus faer.
    pub linalg: Vec<LinalgRow>,
    /// The full 12-state CARE of `control::riccati`, ns.
    pub care: Option<f64>,
    /// H + c of the VCUUV as two calls, `inertia` then `coriolis`, ns (the table's
    /// H + c is the fused `inertia_and_coriolis`).
    pub hc_separate: Option<f64>,
    /// H + c of the VCUUV by the SymPy-generated C reference in the trigsimp form
    /// (`-O3 -march=native`), measured in the same run, ns.
    pub hc_sympy_trigsimp: Option<f64>,
    /// H + c of the VCUUV by the SymPy-generated C reference in the LagrangesMethod form
    /// (`-O3 -march=native`), measured in the same run, ns.
    pub hc_sympy_lagranges: Option<f64>,
    /// The VCUUV's forward-dynamics derivatives against one forward call, ns.
    pub derivatives: DerivativeTimes,
    /// The VCUUV's emitted C against the emitted Rust and the SymPy C, ns.
    pub emitted_c: EmittedCTimes,
}

impl Results {
    /// Collects the results from the criterion directory `dir` and the generator.
    ///
    /// # Errors
    ///
    /// Any [`ReportError`] of [`median_ns`] or [`growth_ops`].
    pub fn collect(dir: &Path, machine: Machine) -> Result<Results, ReportError> {
        let vcuuv = cat::VCUUV
            .iter()
            .map(|&quantity| {
                let get = |f: &str| median_ns(dir, &[quantity.group, f]);
                Ok(QuantityTimes {
                    quantity,
                    generated: get(cat::GENERATED)?,
                    baseline: get(cat::BASELINE)?,
                    symbolic: get(cat::SYMBOLIC)?,
                })
            })
            .collect::<Result<Vec<_>, ReportError>>()?;
        let batched = cat::VCUUV_BATCHED
            .iter()
            .map(|&(group, label)| {
                Ok(BatchedTimes {
                    group,
                    label,
                    scalar: median_ns(dir, &[group, cat::GENERATED])?,
                    batched: median_ns(dir, &[group, cat::GENERATED_X8])?,
                })
            })
            .collect::<Result<Vec<_>, ReportError>>()?;
        let growth = collect_growth(dir)?;
        let listing = cat::LISTING_LINKS
            .iter()
            .map(|&n| {
                let p = n.to_string();
                let get = |f: &str| median_ns(dir, &[cat::DERIVE_LISTING, f, &p]);
                Ok(ListingRow {
                    links: n,
                    derive: get(cat::LISTING_DERIVE)?,
                    derive_text: get(cat::LISTING_TEXT)?,
                    derive_json: get(cat::LISTING_JSON)?,
                    text: get(cat::PRINT_TEXT)?,
                    json: get(cat::PRINT_JSON)?,
                    bytes: listing_bytes(n)?,
                })
            })
            .collect::<Result<Vec<_>, ReportError>>()?;
        let linalg = collect_linalg(dir)?;
        let care = median_ns(dir, &[cat::CARE_12, cat::CONTROL_CRATE])?;
        let hc_separate = median_ns(dir, &["vcuuv-hc", cat::GENERATED_SEPARATE])?;
        let hc_sympy_trigsimp = median_ns(dir, &["vcuuv-hc", cat::SYMPY_C_TRIGSIMP])?;
        let hc_sympy_lagranges = median_ns(dir, &["vcuuv-hc", cat::SYMPY_C_LAGRANGES])?;
        Ok(Results {
            machine,
            vcuuv,
            batched,
            growth,
            listing,
            linalg,
            care,
            hc_separate,
            hc_sympy_trigsimp,
            hc_sympy_lagranges,
            derivatives: DerivativeTimes::collect(dir)?,
            emitted_c: EmittedCTimes::collect(dir)?,
        })
    }

    /// H + c of one SymPy C form, ns, if measured.
    pub fn hc_sympy(&self, form: SympyForm) -> Option<f64> {
        match form {
            SympyForm::Trigsimp => self.hc_sympy_trigsimp,
            SympyForm::Lagranges => self.hc_sympy_lagranges,
        }
    }

    /// The faster of the measured SymPy C forms and its H + c, ns: the strongest form of
    /// the peer, which the bar is set against. `None` if neither was measured.
    pub fn stronger_sympy(&self) -> Option<(SympyForm, f64)> {
        SympyForm::ALL
            .into_iter()
            .filter_map(|f| self.hc_sympy(f).map(|t| (f, t)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }

    /// Names of the benchmarks without results (to warn about).
    pub fn missing(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (name, t) in [
            (cat::SYMPY_C_TRIGSIMP, self.hc_sympy_trigsimp),
            (cat::SYMPY_C_LAGRANGES, self.hc_sympy_lagranges),
        ] {
            if t.is_none() {
                out.push(format!("vcuuv-hc/{name}"));
            }
        }
        for q in &self.vcuuv {
            let want = [
                (cat::GENERATED, true, q.generated),
                (cat::BASELINE, q.quantity.baseline, q.baseline),
                (cat::SYMBOLIC, q.quantity.symbolic, q.symbolic),
            ];
            for (f, expected, got) in want {
                if expected && got.is_none() {
                    out.push(format!("{}/{f}", q.quantity.group));
                }
            }
        }
        for b in &self.batched {
            for (f, t) in [(cat::GENERATED, b.scalar), (cat::GENERATED_X8, b.batched)] {
                if t.is_none() {
                    out.push(format!("{}/{f}", b.group));
                }
            }
        }
        for g in &self.growth {
            let all = [
                g.derive_lagrange,
                g.derive_emit,
                g.hc.0,
                g.hc.1,
                g.fd.0,
                g.fd.1,
            ];
            if all.iter().any(Option::is_none) {
                out.push(format!("growth, {} links", g.links));
            }
        }
        for l in &self.listing {
            let all = [l.derive, l.derive_text, l.derive_json, l.text, l.json];
            if all.iter().any(Option::is_none) {
                out.push(format!("{}, {} links", cat::DERIVE_LISTING, l.links));
            }
        }
        for l in &self.linalg {
            if l.times.iter().any(Option::is_none) {
                out.push(l.label.clone());
            }
        }
        if self.care.is_none() {
            out.push(format!("{}/{}", cat::CARE_12, cat::CONTROL_CRATE));
        }
        let groups = [
            (cat::FD_DERIVATIVES, self.derivatives.named()),
            (cat::EMITTED_C, self.emitted_c.named()),
        ];
        for (group, named) in groups {
            for (f, t) in named {
                if t.is_none() {
                    out.push(format!("{group}/{f}"));
                }
            }
        }
        out
    }
}

/// The growth rows: operation counts and times at every link count of the study.
fn collect_growth(dir: &Path) -> Result<Vec<GrowthRow>, ReportError> {
    cat::GROWTH_LINKS
        .iter()
        .map(|&n| {
            let p = n.to_string();
            let get = |g: &str, f: &str| median_ns(dir, &[g, f, &p]);
            Ok(GrowthRow {
                links: n,
                ops: growth_ops(n)?,
                derive_lagrange: get(cat::GROWTH_DERIVE, cat::DERIVE_LAGRANGE)?,
                derive_emit: get(cat::GROWTH_DERIVE, cat::DERIVE_EMIT)?,
                hc: (
                    get(cat::GROWTH_HC, cat::GENERATED)?,
                    get(cat::GROWTH_HC, cat::BASELINE)?,
                ),
                fd: (
                    get(cat::GROWTH_FD, cat::GENERATED)?,
                    get(cat::GROWTH_FD, cat::BASELINE)?,
                ),
                loop_model: (
                    get(cat::GROWTH_HC, cat::LOOP_MODEL)?,
                    get(cat::GROWTH_FD, cat::LOOP_MODEL)?,
                ),
            })
        })
        .collect::<Result<Vec<_>, ReportError>>()
}

/// The linear-algebra rows: the SPD solves at every size, the LU solve and the sign step.
fn collect_linalg(dir: &Path) -> Result<Vec<LinalgRow>, ReportError> {
    let libs = [cat::NALGEBRA_STATIC, cat::NALGEBRA_DYNAMIC, cat::FAER];
    let mut linalg = Vec::new();
    for n in cat::SPD_SIZES {
        let p = n.to_string();
        let mut times = [None; 3];
        for (t, lib) in times.iter_mut().zip(libs) {
            *t = median_ns(dir, &[cat::SPD_SOLVE, lib, &p])?;
        }
        linalg.push(LinalgRow {
            label: format!("Cholesky solve, {n}×{n} SPD, 1 rhs"),
            times,
        });
    }
    for (group, label) in [
        (cat::LU_SOLVE_12, "LU solve, 12×12, 12 rhs"),
        (
            cat::SIGN_STEP_24,
            "sign-function step Z ← (Z + Z⁻¹)/2, 24×24 Hamiltonian",
        ),
    ] {
        let mut times = [None; 3];
        for (t, lib) in times.iter_mut().zip(libs) {
            *t = median_ns(dir, &[group, lib])?;
        }
        linalg.push(LinalgRow {
            label: label.to_string(),
            times,
        });
    }
    Ok(linalg)
}

/// A time in ns with three significant digits and a fitting unit; "—" if absent.
pub fn time(ns: Option<f64>) -> String {
    let Some(ns) = ns else {
        return "—".to_string();
    };
    let (v, unit) = if ns < 1e3 {
        (ns, "ns")
    } else if ns < 1e6 {
        (ns / 1e3, "µs")
    } else if ns < 1e9 {
        (ns / 1e6, "ms")
    } else {
        (ns / 1e9, "s")
    };
    let digits = if v < 10.0 {
        2
    } else if v < 100.0 {
        1
    } else {
        0
    };
    format!("{v:.digits$} {unit}")
}

/// A size in bytes as megabytes (10⁶ bytes) with three significant digits.
pub fn megabytes(bytes: u64) -> String {
    let mb = bytes as f64 / 1e6;
    if mb >= 100.0 {
        format!("{mb:.0} MB")
    } else if mb >= 10.0 {
        format!("{mb:.1} MB")
    } else {
        format!("{mb:.2} MB")
    }
}

/// `slow / fast` as "12.3×"; "—" if either is absent.
pub fn ratio(slow: Option<f64>, fast: Option<f64>) -> String {
    match (slow, fast) {
        (Some(s), Some(f)) => {
            let r = s / f;
            if r < 10.0 {
                format!("{r:.2}×")
            } else if r < 100.0 {
                format!("{r:.1}×")
            } else {
                format!("{r:.0}×")
            }
        }
        _ => "—".to_string(),
    }
}

fn ops(c: &OpCount) -> String {
    format!(
        "{} ({} add, {} mul, {} div, {} trig)",
        total(c),
        c.add,
        c.mul,
        c.div,
        c.trig
    )
}

/// The command that regenerates the report (documented in the README).
pub const COMMAND: &str =
    "cargo bench -p benches && cargo run --profile bench -p benches --bin perf-table";

/// The compile target's SIMD features that the generated code uses, as this binary was
/// built (the benchmarks are built with the same flags by the same command).
pub fn target_features() -> String {
    let yes = |b: bool| if b { "yes" } else { "no" };
    format!(
        "SIMD level **{}** (compiled with AVX {}, AVX2 {}, AVX-512F {}, FMA {}; the \
         workspace's `.cargo/config.toml` sets `-C target-cpu=native`)",
        simd_level(),
        yes(cfg!(target_feature = "avx")),
        yes(cfg!(target_feature = "avx2")),
        yes(cfg!(target_feature = "avx512f")),
        yes(cfg!(target_feature = "fma"))
    )
}

/// The widest vector level the benchmarks were compiled for: `AVX-512`, `AVX2`, `AVX` or
/// `SSE2` (the x86-64 baseline), or `scalar` off x86-64.
pub fn simd_level() -> &'static str {
    if cfg!(target_feature = "avx512f") {
        "AVX-512"
    } else if cfg!(target_feature = "avx2") {
        "AVX2"
    } else if cfg!(target_feature = "avx") {
        "AVX"
    } else if cfg!(target_arch = "x86_64") {
        "SSE2"
    } else {
        "scalar"
    }
}

/// The report as Markdown.
pub fn markdown(r: &Results, figure: &str) -> String {
    let mut s = String::new();
    let w = &mut s;
    // Writing to a String cannot fail.
    introduction(w, r);
    vcuuv_section(w, r);
    batched_section(w, r);
    field_section(w, r);
    growth_section(w, r, figure);
    loop_model_section(w, r);
    derivatives_section(w, r);
    emitted_c_section(w, r);
    listing_section(w, r);
    linalg_section(w, r);
    s
}

/// The title, how the report was made and the machine it was measured on.
fn introduction(w: &mut String, r: &Results) {
    let _ = writeln!(w, "# Performance\n");
    let _ = writeln!(
        w,
        "Generated by `{COMMAND}` (criterion medians of the time per call; inputs cycle \
         through a ring of 64 precomputed states behind `black_box`). Do not edit by hand.\n"
    );
    let _ = writeln!(
        w,
        "Machine: **{}**, {} logical cores. Profile `bench` (opt-level 3), {}.\n",
        r.machine.cpu,
        r.machine.cores,
        target_features()
    );
}

/// The VCUUV's per-call times: generated, CRBA/RNEA baseline and symbolic evaluator, and
/// their ratios; H + c as two calls.
fn vcuuv_section(w: &mut String, r: &Results) {
    let _ = writeln!(w, "## VCUUV (4 links), per call\n");
    let _ = writeln!(
        w,
        "| quantity | generated | CRBA/RNEA baseline | symbolic evaluator | baseline ÷ generated | symbolic ÷ generated |"
    );
    let _ = writeln!(w, "|---|---:|---:|---:|---:|---:|");
    for q in &r.vcuuv {
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} | {} | {} |",
            q.quantity.label,
            time(q.generated),
            time(q.baseline),
            time(q.symbolic),
            ratio(q.baseline, q.generated),
            ratio(q.symbolic, q.generated)
        );
    }
    let _ = writeln!(
        w,
        "\nGenerated H + c is `inertia_and_coriolis` (one set of `sin_cos` for both); as two \
         calls, `inertia` then `coriolis`, it takes {}. The controller step is the same code \
         whichever model is used; the baseline has no Coriolis-matrix algorithm (a generic \
         library computes c by the RNEA, not C).\n",
        time(r.hc_separate)
    );
}

/// "Against the field": the generated H + c and forward dynamics against the two SymPy C
/// references and the 1.5× bar.
fn field_section(w: &mut String, r: &Results) {
    let get = |g: &str| {
        r.vcuuv
            .iter()
            .find(|q| q.quantity.group == g)
            .and_then(|q| q.generated)
    };
    let (hc, fd) = (get("vcuuv-hc"), get("vcuuv-fd"));
    let _ = writeln!(w, "### Against the field\n");
    let _ = writeln!(
        w,
        "Both SymPy C references are measured in this run. `benches/reference/sympy_vcuuv.py` \
         derives H and c of the VCUUV with SymPy alone, in two forms, each with one `cse` over \
         the twenty outputs, the parameters baked in and `ccode`; both are compiled with \
         `-O3 -march=native` and called through the same ring. The trigsimp form simplifies \
         every entry into composite angles (six `sincos` calls); the LagrangesMethod form \
         (`sympy.physics.mechanics`, no trigsimp) keeps products of sine and cosine of the \
         single joint angles (three `sincos` calls). The bar is H + c at least 1.5× faster \
         than the faster of the two.\n"
    );
    let _ = writeln!(
        w,
        "| implementation | H + c | forward dynamics | H + c ÷ generated |"
    );
    let _ = writeln!(w, "|---|---:|---:|---:|");
    let _ = writeln!(
        w,
        "| fishdyn generated (measured here) | {} | {} | 1.00× |",
        time(hc),
        time(fd)
    );
    for form in SympyForm::ALL {
        let t = r.hc_sympy(form);
        let _ = writeln!(
            w,
            "| SymPy C, {}, CSE, -O3 -march=native (measured here) | {} | — | {} |",
            sympy_label(form),
            time(t),
            ratio(t, hc)
        );
    }
    let stronger = r.stronger_sympy();
    let target = stronger.map(|(_, t)| t / 1.5);
    let stronger_name = stronger.map_or("none measured", |(f, _)| sympy_name(f));
    let _ = writeln!(
        w,
        "| bar: 1.5× faster than the faster SymPy C ({stronger_name}); forward dynamics | < {} | < {} | ≥ 1.50× |",
        time(target),
        time(Some(TARGET_FD_NS))
    );
    let _ = writeln!(
        w,
        "\nH + c against the bar from the faster SymPy C measured here ({stronger_name}): {}. \
         Forward dynamics against 60 ns: {}.",
        verdict(hc, target),
        verdict(fd, Some(TARGET_FD_NS))
    );
}

/// Growth with link count: derivation and emission times, operation counts, and generated
/// against baseline times of H + c and forward dynamics; `figure` is the growth plot.
fn growth_section(w: &mut String, r: &Results, figure: &str) {
    let _ = writeln!(w, "\n## Growth with link count (run-time parameters)\n");
    let _ = writeln!(w, "![growth]({figure})\n");
    let _ = writeln!(
        w,
        "| N | derive (Lagrange) | derive + emit (codegen) | ops H + c | ops FD | H + c generated | H + c baseline | ratio | FD generated | FD baseline | ratio |"
    );
    let _ = writeln!(w, "|---:|---:|---:|---|---|---:|---:|---:|---:|---:|---:|");
    for g in &r.growth {
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            g.links,
            time(g.derive_lagrange),
            time(g.derive_emit),
            ops(&g.ops.hc),
            ops(&g.ops.fd),
            time(g.hc.0),
            time(g.hc.1),
            ratio(g.hc.1, g.hc.0),
            time(g.fd.0),
            time(g.fd.1),
            ratio(g.fd.1, g.fd.0),
        );
    }
    let _ = writeln!(
        w,
        "\nOperation counts are of the emitted code as `codegen` reports them (a `sin_cos` \
         counts as two trig evaluations).\n"
    );
}

/// Printing the derivation: the times of `fishdyn derive`'s listings and their sizes (MB).
fn listing_section(w: &mut String, r: &Results) {
    let _ = writeln!(
        w,
        "## Printing the derivation (`fishdyn derive --links N`)\n"
    );
    let _ = writeln!(
        w,
        "| N | derive | derive + text | derive + JSON | text alone | JSON alone | text | JSON |"
    );
    let _ = writeln!(w, "|---:|---:|---:|---:|---:|---:|---:|---:|");
    for l in &r.listing {
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            l.links,
            time(l.derive),
            time(l.derive_text),
            time(l.derive_json),
            time(l.text),
            time(l.json),
            megabytes(l.bytes.0),
            megabytes(l.bytes.1),
        );
    }
    let _ = writeln!(
        w,
        "\nThe derivation of every quantity the command lists (J_L, J_A, H, h_ijk, c, Λ, Ω, \
         E), alone and with its listing written through a 64 KiB buffer into a sink \
         (`benches/derive.rs`); the last two columns are the sizes of the listings. The \
         derivations run in one process, so the symbolic store's memo tables are warm.\n"
    );
}

/// Linear algebra: nalgebra (fixed and dynamic size) against faer, and the Riccati solve.
fn linalg_section(w: &mut String, r: &Results) {
    let _ = writeln!(w, "## Linear algebra: nalgebra versus faer\n");
    let _ = writeln!(
        w,
        "| problem | nalgebra (fixed size) | nalgebra (dynamic) | faer | faer ÷ nalgebra fixed | faer ÷ nalgebra dynamic |"
    );
    let _ = writeln!(w, "|---|---:|---:|---:|---:|---:|");
    for l in &r.linalg {
        let [s, d, f] = l.times;
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} | {} | {} |",
            l.label,
            time(s),
            time(d),
            time(f),
            ratio(f, s),
            ratio(f, d)
        );
    }
    let _ = writeln!(
        w,
        "\nThe complete 12-state Riccati solve of the VCUUV integral LQR (`control::riccati::Care::try_new`, \
         nalgebra, validation + sign function + Newton refinement + verification): {}.",
        time(r.care)
    );
}

/// The batched (`_x8`) table: per state, scalar and batched, and the goals.
fn batched_section(w: &mut String, r: &Results) {
    let _ = writeln!(w, "### Eight states per call (`_x8`)\n");
    let _ = writeln!(
        w,
        "The same quantities over batches of {n} states (`benches/benches/batched.rs`): the \
         scalar function called on each state of a batch, and one `_x8` call on the batch in \
         structure-of-arrays layout (docs/generator.md §16; lane k is bit for bit the scalar \
         result). Times are per state (a batch's median ÷ {n}); throughput is scalar ÷ batched.\n",
        n = cat::BATCH
    );
    let _ = writeln!(
        w,
        "| quantity | scalar, per state | `_x8`, per state | throughput ÷ scalar |"
    );
    let _ = writeln!(w, "|---|---:|---:|---:|");
    for b in &r.batched {
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} |",
            b.label,
            time(b.scalar_per_state()),
            time(b.batched_per_state()),
            ratio(b.scalar, b.batched)
        );
    }
    let row = |g: &str| r.batched.iter().find(|b| b.group == g);
    let hc = row(cat::VCUUV_HC_X8);
    let fdh = row(cat::VCUUV_FD_HYDRO_X8);
    let hc_ns = hc.and_then(BatchedTimes::batched_per_state);
    let speedup = hc.and_then(|b| Some(b.scalar? / b.batched?));
    let _ = writeln!(
        w,
        "\nGoals: H + c ≤ {} per state: {}; at least {TARGET_HC_X8_SPEEDUP:.1}× the scalar \
         throughput: {}; forward dynamics + EBT ≤ {} per state: {}.\n",
        time(Some(TARGET_HC_X8_NS)),
        at_most(hc_ns, TARGET_HC_X8_NS),
        at_least(speedup, TARGET_HC_X8_SPEEDUP),
        time(Some(TARGET_FD_HYDRO_X8_NS)),
        at_most(
            fdh.and_then(BatchedTimes::batched_per_state),
            TARGET_FD_HYDRO_X8_NS
        ),
    );
}

/// The loop model (any link count, no compile-time module) against the generated module of
/// the same chain, in the same run; the goal is H + c within 3× at 8 links.
fn loop_model_section(w: &mut String, r: &Results) {
    let _ = writeln!(
        w,
        "### The loop model: any link count without a compiled module\n"
    );
    let _ = writeln!(
        w,
        "`models::AnyChain` evaluates a chain of any length by loops over its tables \
         (docs/generator.md §15); commands use it beyond the precompiled link counts. Same \
         chains and states as above.\n"
    );
    let _ = writeln!(
        w,
        "| N | H + c loop model | H + c generated | loop ÷ generated | FD loop model | FD generated | loop ÷ generated |"
    );
    let _ = writeln!(w, "|---:|---:|---:|---:|---:|---:|---:|");
    for g in &r.growth {
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} | {} | {} | {} |",
            g.links,
            time(g.loop_model.0),
            time(g.hc.0),
            ratio(g.loop_model.0, g.hc.0),
            time(g.loop_model.1),
            time(g.fd.0),
            ratio(g.loop_model.1, g.fd.0),
        );
    }
    if let Some(g) = r.growth.iter().find(|g| g.links == 8) {
        let within = match (g.loop_model.0, g.hc.0) {
            (Some(l), Some(h)) if l <= 3.0 * h => "met",
            (Some(_), Some(_)) => "NOT met",
            _ => "not measured",
        };
        let _ = writeln!(
            w,
            "\n{GOAL_LOOP_MODEL} within 3× of the generated module at 8 links: {within} ({}).\n",
            ratio(g.loop_model.0, g.hc.0)
        );
    }
}

/// The rows of the derivatives table: label and what the row is, in the order of
/// [`DerivativeTimes::named`].
const DERIVATIVE_ROWS: [(&str, &str); 5] = [
    (
        "one `forward_dynamics_hydro` call",
        "q̈ of model D (the rigid chain plus the discrete EBT load, docs/model.md §5.4) \
         by the generated module's absolute-angle LDLᵀ: the unit of the ratios",
    ),
    (
        "generated `forward_dynamics_hydro_derivatives`",
        "q̈ with ∂q̈/∂q, ∂q̈/∂q̇ and ∂q̈/∂τ of model D, emitted by `codegen` as one \
         straight-line body that extends the forward solve: the inverse from its own \
         factorization, then −T⁻¹ W (G T + E^θ) and −T⁻¹ W (R T + Ω^θ) from its sines, \
         cosines and θ̈ (docs/generator.md §8)",
    ),
    (
        "generated `forward_dynamics_derivatives` (rigid)",
        "the same for the rigid chain alone (H⁻¹, no EBT)",
    ),
    (
        "central differences of `forward_dynamics_hydro`",
        "the three Jacobians by 2 × 3N = 24 forward calls, a step of 10⁻⁶ in each of q, \
         q̇ and τ: what the analytic derivatives replace",
    ),
    (
        "loop model `forward_dynamics_hydro_derivatives`",
        "`models::AnyChain`'s analytic derivatives by loops over its tables (any link \
         count, no compiled module; docs/model.md §15)",
    ),
];

/// Derivatives of the dynamics: each function of [`cat::FD_DERIVATIVES`] (ns) and its
/// ratio to one `forward_dynamics_hydro` call of the same run, the ≤ 3× goal, and what
/// each row is.
fn derivatives_section(w: &mut String, r: &Results) {
    let d = &r.derivatives;
    let _ = writeln!(w, "## Derivatives of the dynamics (VCUUV, model D)\n");
    let _ = writeln!(
        w,
        "q̈ with its Jacobians ∂q̈/∂q, ∂q̈/∂q̇ and ∂q̈/∂τ at one state (docs/model.md §15), \
         what MPC, iLQR and an extended Kalman filter need at every step, against one \
         forward-dynamics call of the same module in the same run \
         (`benches/benches/derivatives.rs`; a ring of eight swimming states).\n"
    );
    let _ = writeln!(
        w,
        "| function | time | ÷ one `forward_dynamics_hydro` call |"
    );
    let _ = writeln!(w, "|---|---:|---:|");
    for ((label, _), (_, t)) in DERIVATIVE_ROWS.iter().zip(d.named()) {
        let _ = writeln!(w, "| {label} | {} | {} |", time(t), ratio(t, d.forward));
    }
    let _ = writeln!(
        w,
        "\n{GOAL_DERIVATIVES} at most {TARGET_FD_DERIVATIVES_RATIO:.0}× one \
         `forward_dynamics_hydro` call of the same run: {} ({}).\n",
        at_most(d.generated_ratio(), TARGET_FD_DERIVATIVES_RATIO),
        ratio(d.generated, d.forward)
    );
    for (label, what) in DERIVATIVE_ROWS {
        let _ = writeln!(w, "- {label}: {what}.");
    }
    let _ = writeln!(w);
}

/// The emitted C: H + c and forward dynamics by `codegen::emit_c`'s C, the emitted Rust
/// and the SymPy C (ns), their ratios, and the flags each is compiled with.
fn emitted_c_section(w: &mut String, r: &Results) {
    let e = &r.emitted_c;
    let _ = writeln!(w, "## The emitted C (VCUUV)\n");
    let _ = writeln!(
        w,
        "`codegen::emit_c` of the baked VCUUV (what `fishdyn codegen --lang c` writes: the \
         same operations in the same order as the Rust module, explicit multiply-adds as C99 \
         `fma`), written and compiled by `benches/build.rs` with `{EMITTED_C_FLAGS}`, \
         against the emitted Rust (`generated::vcuuv`, `-C target-cpu=native`) and the \
         SymPy C reference in the LagrangesMethod form (`{SYMPY_C_FLAGS}`). Same 64-state \
         ring, same run (`benches/benches/c_emitted.rs`); the bench first checks that the \
         C's H and c agree with the Rust's to 10⁻¹² (relative).\n"
    );
    let _ = writeln!(
        w,
        "| quantity | emitted C | emitted Rust | SymPy C (LagrangesMethod) | C ÷ Rust | SymPy C ÷ C |"
    );
    let _ = writeln!(w, "|---|---:|---:|---:|---:|---:|");
    let _ = writeln!(
        w,
        "| H + c | {} | {} | {} | {} | {} |",
        time(e.hc_c),
        time(e.hc_rust),
        time(e.hc_sympy),
        ratio(e.hc_c, e.hc_rust),
        ratio(e.hc_sympy, e.hc_c)
    );
    let _ = writeln!(
        w,
        "| forward dynamics H⁻¹(τ − c) | {} | {} | — | {} | — |",
        time(e.fd_c),
        time(e.fd_rust),
        ratio(e.fd_c, e.fd_rust)
    );
    let _ = writeln!(
        w,
        "\nC ÷ Rust above 1.00× means the C is the slower; SymPy C ÷ C above 1.00× means the \
         emitted C beats the reference. The SymPy C computes H and c only.\n"
    );
}

/// "met" if `got` ≤ `goal`, "**not met**" if not, "not measured" if absent.
fn at_most(got: Option<f64>, goal: f64) -> &'static str {
    match got {
        Some(g) if g <= goal => "met",
        Some(_) => "**not met**",
        None => "not measured",
    }
}

/// "met" if `got` ≥ `goal`, "**not met**" if not, "not measured" if absent.
fn at_least(got: Option<f64>, goal: f64) -> &'static str {
    match got {
        Some(g) if g >= goal => "met",
        Some(_) => "**not met**",
        None => "not measured",
    }
}

/// "met" if `got` is under `bar`, "**not met**" if not, "not measured" if either is absent.
fn verdict(got: Option<f64>, bar: Option<f64>) -> &'static str {
    match (got, bar) {
        (Some(g), Some(b)) if g < b => "met",
        (Some(_), Some(_)) => "**not met**",
        _ => "not measured",
    }
}

/// The short name of a SymPy form in the table.
fn sympy_name(form: SympyForm) -> &'static str {
    match form {
        SympyForm::Trigsimp => "trigsimp",
        SympyForm::Lagranges => "LagrangesMethod",
    }
}

/// A SymPy form's row label: its name and the angles its trigonometry takes.
fn sympy_label(form: SympyForm) -> &'static str {
    match form {
        SympyForm::Trigsimp => "trigsimp (composite angles, 6 `sincos`)",
        SympyForm::Lagranges => "LagrangesMethod (single angles, 3 `sincos`)",
    }
}

/// How the loop model's verdict line begins (the README summary copies it).
const GOAL_LOOP_MODEL: &str = "Goal, H + c of the loop model";
/// How the derivatives' verdict line begins (the README summary copies it).
const GOAL_DERIVATIVES: &str = "Goal, the generated model-D derivatives";

/// Marker lines around the generated section of the README.
pub const README_BEGIN: &str = "<!-- perf-table:begin (generated by perf-table; do not edit) -->";
/// See [`README_BEGIN`].
pub const README_END: &str = "<!-- perf-table:end -->";

/// `readme` with the text between [`README_BEGIN`] and [`README_END`] replaced by
/// `table`, or `None` if the markers are missing or out of order.
pub fn splice_readme(readme: &str, table: &str) -> Option<String> {
    let start = readme.find(README_BEGIN)? + README_BEGIN.len();
    let end = start + readme[start..].find(README_END)?;
    Some(format!(
        "{}\n{}\n{}",
        &readme[..start],
        table.trim_end(),
        &readme[end..]
    ))
}

/// The root README's summary of the table `markdown` wrote: the VCUUV per call, its `_x8`
/// throughput and the field (everything from `## VCUUV` up to the growth section), and the
/// verdict lines of the loop model and of the derivatives, headings one level down, with a
/// pointer to the full table.
pub fn readme_summary(table: &str) -> String {
    let start = table.find("## VCUUV").unwrap_or(0);
    let end = table[start..]
        .find("## Growth")
        .map_or(table.len(), |e| start + e);
    let mut out = String::new();
    // The machine and SIMD level stand beside every figure, here too.
    if let Some(machine) = table.lines().find(|l| l.starts_with("Machine:")) {
        out.push_str(machine);
        out.push_str("\n\n");
    }
    for line in table[start..end].lines() {
        if line.starts_with('#') {
            out.push('#');
        }
        out.push_str(line);
        out.push('\n');
    }
    for start in [GOAL_LOOP_MODEL, GOAL_DERIVATIVES] {
        if let Some(goal) = table.lines().find(|l| l.starts_with(start)) {
            out.push_str(goal);
            out.push_str("\n\n");
        }
    }
    out.push_str(
        "Growth with link count, the loop model at every N, the derivatives, the emitted C, \
         the derivation listing and linear algebra: \
         [benches/PERFORMANCE.md](benches/PERFORMANCE.md).\n",
    );
    out
}

/// The growth figure: derivation time, operation count and evaluation times against N.
pub fn growth_figure(r: &Results) -> figures::Figure {
    use figures::{Figure, Panel, Series};
    let n: Vec<f64> = r.growth.iter().map(|g| g.links as f64).collect();
    // Only points that were measured are drawn.
    let series = |label: &str, f: &dyn Fn(&GrowthRow) -> Option<f64>, scale: f64| {
        let (xs, ys): (Vec<f64>, Vec<f64>) = r
            .growth
            .iter()
            .filter_map(|g| f(g).map(|y| (g.links as f64, y * scale)))
            .unzip();
        (!xs.is_empty()).then(|| Series::new(label, xs, ys))
    };
    let mut derive = Panel::new("derivation (ms)").titled("derivation");
    derive
        .series
        .extend(series("Lagrange (relative)", &|g| g.derive_lagrange, 1e-6));
    derive
        .series
        .extend(series("codegen emit", &|g| g.derive_emit, 1e-6));
    let ops = Panel::new("operations")
        .titled("generated operation count")
        .with(Series::new(
            "H + c",
            n.clone(),
            r.growth
                .iter()
                .map(|g| total(&g.ops.hc) as f64)
                .collect::<Vec<_>>(),
        ))
        .with(Series::new(
            "forward dynamics",
            n,
            r.growth
                .iter()
                .map(|g| total(&g.ops.fd) as f64)
                .collect::<Vec<_>>(),
        ));
    let mut eval = Panel::new("time per call (ns)").titled("evaluation");
    eval.series
        .extend(series("H + c generated", &|g| g.hc.0, 1.0));
    eval.series.extend(series("FD generated", &|g| g.fd.0, 1.0));
    eval.series
        .extend(series("H + c baseline", &|g| g.hc.1, 1.0).map(Series::dashed));
    eval.series
        .extend(series("FD baseline", &|g| g.fd.1, 1.0).map(Series::dashed));
    let mut fig = Figure::new("Growth with link count", "links N").with(ops);
    for p in [derive, eval] {
        if !p.series.is_empty() {
            fig.push(p);
        }
    }
    fig
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_criterion_medians_and_tolerates_missing_runs() {
        let dir = std::env::temp_dir().join(format!("benches-report-{}", std::process::id()));
        let file = dir.join("g/f/4/new");
        std::fs::create_dir_all(&file).unwrap();
        // The shape criterion 0.8 writes (abridged).
        std::fs::write(
            file.join("estimates.json"),
            r#"{"mean":{"point_estimate":30.5},"median":{"confidence_interval":{"confidence_level":0.95,"lower_bound":24.9,"upper_bound":25.1},"point_estimate":25.0,"standard_error":0.05}}"#,
        )
        .unwrap();
        assert_eq!(median_ns(&dir, &["g", "f", "4"]).unwrap(), Some(25.0));
        assert_eq!(median_ns(&dir, &["g", "f", "8"]).unwrap(), None);
        std::fs::write(file.join("estimates.json"), "{}").unwrap();
        assert!(median_ns(&dir, &["g", "f", "4"]).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn splices_the_readme_between_the_markers() {
        let readme = format!("# T\nintro\n{README_BEGIN}\nold\n{README_END}\ntail\n");
        let out = splice_readme(&readme, "| new |\n").unwrap();
        assert_eq!(
            out,
            format!("# T\nintro\n{README_BEGIN}\n| new |\n{README_END}\ntail\n")
        );
        assert_eq!(splice_readme("no markers", "x"), None);
        assert_eq!(
            splice_readme(&format!("{README_END}{README_BEGIN}"), "x"),
            None
        );
    }

    #[test]
    fn the_readme_summary_takes_the_vcuuv_sections_and_the_loop_model_goal() {
        let table = "# Performance\nintro\nMachine: **X**, SIMD level **AVX2**.\n## VCUUV (4 links)\n| a |\n### Eight states\n| b |\n\
                     ## Growth with link count\n| g |\nGoal, H + c of the loop model within 3×: met.\n\
                     ## Derivatives of the dynamics\n| d |\n\
                     Goal, the generated model-D derivatives at most 3×: met (2.70×).\n\
                     ## Linear algebra\n";
        let s = readme_summary(table);
        assert!(s.starts_with(
            "Machine: **X**, SIMD level **AVX2**.\n\n### VCUUV (4 links)\n| a |\n#### Eight states\n| b |\n"
        ));
        assert!(!s.contains("| g |") && !s.contains("intro") && !s.contains("Linear"));
        assert!(!s.contains("| d |"));
        assert!(s.contains(
            "Goal, H + c of the loop model within 3×: met.\n\n\
             Goal, the generated model-D derivatives at most 3×: met (2.70×).\n\n"
        ));
    }

    #[test]
    fn formats_times_and_ratios() {
        assert_eq!(time(Some(12.345)), "12.3 ns");
        assert_eq!(time(Some(1234.0)), "1.23 µs");
        assert_eq!(time(Some(2.5e7)), "25.0 ms");
        assert_eq!(time(None), "—");
        assert_eq!(ratio(Some(100.0), Some(8.0)), "12.5×");
        assert_eq!(ratio(Some(1.0), None), "—");
        assert_eq!(megabytes(71_010_917), "71.0 MB");
        assert_eq!(megabytes(480_096), "0.48 MB");
        assert_eq!(megabytes(250_000_000), "250 MB");
    }

    #[test]
    fn parses_the_cpu_model() {
        let info =
            "processor\t: 0\nvendor_id\t: GenuineIntel\nmodel name\t: Intel(R) Xeon(R) Processor\n";
        assert_eq!(
            model_name(info).as_deref(),
            Some("Intel(R) Xeon(R) Processor")
        );
        assert_eq!(model_name("processor : 0\n"), None);
    }

    #[test]
    fn op_counts_grow_with_the_chain() {
        let (a, b) = (growth_ops(2).unwrap(), growth_ops(4).unwrap());
        assert!(total(&b.hc) > total(&a.hc) && total(&b.fd) > total(&a.fd));
        // Joint 1's angle never appears (H depends on q_2..q_N only): one sine and one
        // cosine per remaining joint, shared by H and c (docs/model.md §4, docs/generator.md §2).
        assert_eq!(b.hc.trig, 2 * 3);
        assert!(growth_ops(17).is_err());
    }

    /// Results with only the H + c row: generated `hc`, the SymPy forms as given.
    fn hc_only(hc: f64, trigsimp: Option<f64>, lagranges: Option<f64>) -> Results {
        let dir = std::env::temp_dir().join("benches-report-empty-dir-that-does-not-exist");
        let mut r = Results::collect(&dir, Machine::detect()).unwrap();
        for q in &mut r.vcuuv {
            if q.quantity.group == "vcuuv-hc" {
                q.generated = Some(hc);
            }
        }
        r.hc_sympy_trigsimp = trigsimp;
        r.hc_sympy_lagranges = lagranges;
        r
    }

    #[test]
    fn the_bar_is_set_by_the_faster_sympy_form() {
        let r = hc_only(30.0, Some(160.0), Some(50.0));
        assert_eq!(r.stronger_sympy(), Some((SympyForm::Lagranges, 50.0)));
        let md = markdown(&r, "growth.png");
        // 50 / 1.5 = 33.3 ns, and 30 ns is under it.
        assert!(md.contains("| < 33.3 ns |"), "{md}");
        assert!(
            md.contains("faster SymPy C measured here (LagrangesMethod): met."),
            "{md}"
        );
        // Were the trigsimp form the faster, it would set the bar instead.
        let r = hc_only(30.0, Some(40.0), Some(50.0));
        assert_eq!(r.stronger_sympy(), Some((SympyForm::Trigsimp, 40.0)));
        assert!(markdown(&r, "growth.png").contains("(trigsimp): **not met**."));
        // One form missing: the other sets the bar; both missing: not measured.
        assert_eq!(
            hc_only(30.0, Some(160.0), None).stronger_sympy(),
            Some((SympyForm::Trigsimp, 160.0))
        );
        let r = hc_only(30.0, None, None);
        assert_eq!(r.stronger_sympy(), None);
        assert!(markdown(&r, "growth.png").contains("(none measured): not measured."));
        assert!(
            r.missing()
                .iter()
                .any(|m| m == "vcuuv-hc/sympy-c-lagranges")
        );
    }

    #[test]
    fn both_sympy_rows_are_shown() {
        let md = markdown(&hc_only(30.0, Some(160.0), Some(50.0)), "growth.png");
        assert!(md.contains("| SymPy C, trigsimp (composite angles, 6 `sincos`), CSE, -O3 -march=native (measured here) | 160 ns | — | 5.33× |"), "{md}");
        assert!(md.contains("| SymPy C, LagrangesMethod (single angles, 3 `sincos`), CSE, -O3 -march=native (measured here) | 50.0 ns | — | 1.67× |"), "{md}");
    }

    #[test]
    fn batched_rows_are_per_state_and_judged_against_the_goals() {
        let dir = std::env::temp_dir().join("benches-report-empty-dir-that-does-not-exist");
        let mut r = Results::collect(&dir, Machine::detect()).unwrap();
        assert!(r.missing().iter().any(|m| m == "vcuuv-hc-x8/generated-x8"));
        for b in &mut r.batched {
            (b.scalar, b.batched) = match b.group {
                cat::VCUUV_HC_X8 => (Some(160.0), Some(40.0)),
                cat::VCUUV_FD_HYDRO_X8 => (Some(400.0), Some(96.0)),
                _ => (None, None),
            };
        }
        let md = markdown(&r, "growth.png");
        // 160 / 8 = 20 ns scalar, 40 / 8 = 5 ns batched, 4× the throughput.
        assert!(md.contains("| H + c | 20.0 ns | 5.00 ns | 4.00× |"), "{md}");
        assert!(
            md.contains("| forward dynamics + EBT | 50.0 ns | 12.0 ns | 4.17× |"),
            "{md}"
        );
        assert!(
            md.contains("per state: met; at least 3.5× the scalar throughput: met;"),
            "{md}"
        );
        assert!(
            md.contains("forward dynamics + EBT ≤ 10.0 ns per state: **not met**."),
            "{md}"
        );
        assert!(
            md.contains("| forward dynamics H⁻¹(τ − c) | — | — | — |"),
            "{md}"
        );
    }

    /// Results from no criterion runs at all: every time "—".
    fn nothing_measured() -> Results {
        let dir = std::env::temp_dir().join("benches-report-empty-dir-that-does-not-exist");
        Results::collect(&dir, Machine::detect()).unwrap()
    }

    /// Results with only the derivatives group: one forward call of 40 ns, the generated
    /// model-D derivatives `generated` ns, the other rows as given.
    fn derivatives_only(generated: Option<f64>, central: Option<f64>) -> Results {
        let mut r = nothing_measured();
        r.derivatives = DerivativeTimes {
            forward: Some(40.0),
            generated,
            rigid: Some(80.0),
            central,
            loop_model: Some(400.0),
        };
        r
    }

    #[test]
    fn the_derivatives_are_judged_against_three_forward_calls() {
        // 100 / 40 = 2.5×: met.
        let md = markdown(&derivatives_only(Some(100.0), Some(1200.0)), "growth.png");
        assert!(
            md.contains("## Derivatives of the dynamics (VCUUV, model D)"),
            "{md}"
        );
        assert!(
            md.contains("| one `forward_dynamics_hydro` call | 40.0 ns | 1.00× |"),
            "{md}"
        );
        assert!(
            md.contains("| generated `forward_dynamics_hydro_derivatives` | 100 ns | 2.50× |"),
            "{md}"
        );
        assert!(
            md.contains("| generated `forward_dynamics_derivatives` (rigid) | 80.0 ns | 2.00× |")
        );
        assert!(
            md.contains("| central differences of `forward_dynamics_hydro` | 1.20 µs | 30.0× |")
        );
        assert!(
            md.contains("| loop model `forward_dynamics_hydro_derivatives` | 400 ns | 10.0× |")
        );
        assert!(md.contains("call of the same run: met (2.50×)."), "{md}");
        // Exactly 3× still meets the goal; 130 / 40 = 3.25× does not.
        let md = markdown(&derivatives_only(Some(120.0), None), "growth.png");
        assert!(md.contains("call of the same run: met (3.00×)."), "{md}");
        let md = markdown(&derivatives_only(Some(130.0), None), "growth.png");
        assert!(
            md.contains("call of the same run: **not met** (3.25×)."),
            "{md}"
        );
        // A row not run is "—", and so is its ratio; without the derivatives, no verdict.
        assert!(md.contains("| central differences of `forward_dynamics_hydro` | — | — |"));
        let r = derivatives_only(None, None);
        let md = markdown(&r, "growth.png");
        assert!(md.contains("| generated `forward_dynamics_hydro_derivatives` | — | — |"));
        assert!(
            md.contains("call of the same run: not measured (—)."),
            "{md}"
        );
        let missing = r.missing();
        let name = |f: &str| format!("{}/{f}", cat::FD_DERIVATIVES);
        assert!(missing.contains(&name(cat::FD_HYDRO_DERIVATIVES)));
        assert!(missing.contains(&name(cat::FD_HYDRO_CENTRAL)));
        assert!(!missing.contains(&name(cat::FD_HYDRO_CALL)));
        // The verdict line is what the README summary copies.
        assert!(readme_summary(&md).contains("Goal, the generated model-D derivatives at most 3×"));
    }

    #[test]
    fn the_emitted_c_is_set_beside_the_rust_and_the_sympy_c() {
        let mut r = nothing_measured();
        r.emitted_c = EmittedCTimes {
            hc_c: Some(38.0),
            hc_rust: Some(20.0),
            hc_sympy: Some(76.0),
            fd_c: Some(60.0),
            fd_rust: None,
        };
        let md = markdown(&r, "growth.png");
        assert!(md.contains("## The emitted C (VCUUV)"), "{md}");
        assert!(
            md.contains("| H + c | 38.0 ns | 20.0 ns | 76.0 ns | 1.90× | 2.00× |"),
            "{md}"
        );
        assert!(
            md.contains("| forward dynamics H⁻¹(τ − c) | 60.0 ns | — | — | — | — |"),
            "{md}"
        );
        assert!(md.contains(&format!("`{EMITTED_C_FLAGS}`")) && md.contains(SYMPY_C_FLAGS));
        assert_eq!(
            r.missing()
                .iter()
                .filter(|m| m.starts_with(cat::EMITTED_C))
                .collect::<Vec<_>>(),
            [&format!("{}/{}", cat::EMITTED_C, cat::EMITTED_FD_RUST)]
        );
        let md = markdown(&nothing_measured(), "growth.png");
        assert!(md.contains("| H + c | — | — | — | — | — |"), "{md}");
    }

    #[test]
    fn report_marks_missing_results() {
        let dir = std::env::temp_dir().join("benches-report-empty-dir-that-does-not-exist");
        let r = Results::collect(&dir, Machine::detect()).unwrap();
        assert!(r.missing().len() > 10);
        let md = markdown(&r, "growth.png");
        assert!(md.contains("| H + c (one state) | — |"));
        assert!(
            md.contains("| 16 | — | — | — | — | — | 25.2 MB | 72.5 MB |"),
            "{md}"
        );
        assert!(md.contains(COMMAND));
    }
}
