//! Helpers shared by the command-line integration tests: running the built binary, scratch
//! directories, geometry files derived from the embedded VCUUV, CSV and PNG checks.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The eight bytes every PNG file starts with (PNG specification, §5.2).
pub const PNG_SIGNATURE: &[u8; 8] = b"\x89PNG\r\n\x1a\n";

/// Runs the built `fishdyn` binary with `args` in the directory `cwd`.
pub fn fishdyn(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fishdyn"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the fishdyn binary runs")
}

/// Runs the built `fishdyn` binary with `args` in the test's own working directory.
pub fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fishdyn"))
        .args(args)
        .output()
        .expect("the fishdyn binary runs")
}

/// Standard output of a run, lossily decoded.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard error of a run, lossily decoded.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The one JSON object a successful run printed.
#[track_caller]
pub fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "failed: {}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("stdout is one JSON object")
}

/// Asserts that a run failed the way bad input must: exit status 2 and exactly one line on
/// standard error, containing every one of `needles`.
#[track_caller]
pub fn fails_with(o: &Output, needles: &[&str]) {
    assert_eq!(o.status.code(), Some(2), "stderr: {}", stderr(o));
    let err = stderr(o);
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` missing from: {err}");
    }
}

/// A directory under the system temp directory named after `tag` and the process id,
/// created if missing and kept after the test (for outputs worth looking at).
pub fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fishdyn-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp directory");
    d
}

/// Runs `fishdyn` and asserts it succeeded; returns its standard output.
pub fn fishdyn_ok(cwd: &Path, args: &[&str]) -> String {
    let out = fishdyn(cwd, args);
    assert!(
        out.status.success(),
        "fishdyn {args:?} failed with {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

/// Asserts that `out` is a failure with exit status 2 and a single line on standard error
/// that names `flag`.
pub fn assert_flag_error(out: &Output, flag: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {stderr}");
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "not one line: {stderr}"
    );
    assert!(stderr.contains(flag), "does not name {flag}: {stderr}");
}

/// A fresh, empty scratch directory under the system temp directory, removed on drop.
pub struct Scratch(pub PathBuf);

impl Scratch {
    /// A new directory whose name contains `tag`, the process id and a counter, so that
    /// concurrently running tests never share one.
    pub fn new(tag: &str) -> Self {
        static NEXT: AtomicUsize = AtomicUsize::new(0);
        let n = NEXT.fetch_add(1, Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("fishdyn-test-{tag}-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("scratch directory");
        Self(dir)
    }

    /// A path inside the directory.
    pub fn join(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    /// The directory as a command-line argument.
    pub fn arg(&self, name: &str) -> String {
        self.join(name).display().to_string()
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Header and numeric rows of a CSV file whose every field is a number.
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let (header, rows) = read_csv_loose(path);
    let rows = rows
        .into_iter()
        .map(|r| {
            r.into_iter()
                .map(|v| v.unwrap_or_else(|| panic!("{}: empty CSV field", path.display())))
                .collect()
        })
        .collect();
    (header, rows)
}

/// Asserts that `path` is a non-empty file starting with the PNG signature.
pub fn assert_png(path: &Path) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(bytes.len() > 1000, "{} is too small", path.display());
    assert_eq!(
        &bytes[..8],
        PNG_SIGNATURE,
        "{} is not a PNG",
        path.display()
    );
}

/// The embedded VCUUV file without its `[hydraulics]` tables (which need one cylinder per link).
fn vcuuv_without_hydraulics() -> String {
    let text = geometry::VCUUV_TOML;
    let cut = text
        .find("\n[hydraulics]")
        .expect("VCUUV file has [hydraulics]");
    text[..cut].to_owned()
}

/// The VCUUV's link tables replaced by `links` (TOML text of `[[links]]` tables).
fn with_links(links: &str) -> String {
    let text = vcuuv_without_hydraulics();
    let start = text.find("[[links]]").expect("VCUUV file has links");
    let end = text
        .find("# Barrett")
        .expect("VCUUV file has the gait comment");
    format!("{}{links}\n{}", &text[..start], &text[end..])
}

/// The VCUUV with its caudal fin removed: links 1–3 of Table 2.2, link 3 becoming the last
/// (the depth profile still reaches beyond the new tip at 32.98 in, as the format requires).
pub fn three_link_toml() -> String {
    let text = vcuuv_without_hydraulics();
    let start = text
        .find("[[links]]              # link 4")
        .expect("link 4");
    let end = text.find("# Barrett").expect("gait comment");
    format!("{}{}", &text[..start], &text[end..])
}

/// A nine-link chain (9 × 5 in = 45 in, inside the VCUUV's 48.48 in depth profile).
pub fn nine_link_toml() -> String {
    let link = "[[links]]\nmass = 2.0\ninertia = 10.0\nlength = 5.0\ncentroid = 2.5\n\n";
    with_links(&link.repeat(9))
}

/// A nine-link chain in SI units with its own gait, `[depth]` and `[actuators]`: every
/// command that needs a plant runs on it through the loop model (no precompiled module).
pub fn nine_link_si_toml() -> String {
    let mut nine = String::from("name = \"nine links\"\n");
    for k in 0..9 {
        let l = 0.05 + 0.002 * k as f64;
        nine.push_str(&format!(
            "[[links]]\nmass = {}\ninertia = {:e}\nlength = {l}\ncentroid = {}\n",
            0.3 - 0.02 * k as f64,
            2.0e-4 - 1.0e-5 * k as f64,
            0.4 * l
        ));
    }
    let total: f64 = (0..9).map(|k| 0.05 + 0.002 * k as f64).sum();
    nine.push_str(&format!(
        "[gait]\nfrequency_hz = 1.0\nspeed_body_lengths_per_s = 0.6\nc1 = 0.02\nc2 = 0.08\n\
         wavelength = {:.4}\nbody_length = {:.4}\ntheta0 = -0.2\npsi = 1.48\n\
         [depth]\nx = [0.0, {:.4}, {:.4}]\ns = [0.08, 0.05, 0.07]\n\
         [actuators]\ntorque_limit = [2, 2, 2, 2, 2, 1, 1, 1, 1]\n",
        1.2 * total,
        1.6 * total,
        total / 2.0,
        total + 1e-3
    ));
    nine
}

/// A copy of the embedded VCUUV (without hydraulics), to run the run-time-parameter path.
pub fn vcuuv_copy_toml() -> String {
    vcuuv_without_hydraulics()
}

/// Header and rows of a CSV file whose fields may be empty (an undefined quantity, such as a
/// servovalve current at an instant beyond the supply pressure); numeric fields must parse.
pub fn read_csv_loose(path: &Path) -> (Vec<String>, Vec<Vec<Option<f64>>>) {
    let mut reader = csv::Reader::from_path(path).expect("CSV file opens");
    let header = reader
        .headers()
        .expect("CSV header")
        .iter()
        .map(str::to_owned)
        .collect();
    let rows = reader
        .records()
        .map(|r| {
            r.expect("CSV record")
                .iter()
                .map(|v| {
                    (!v.is_empty()).then(|| {
                        v.parse::<f64>()
                            .unwrap_or_else(|_| panic!("{}: field {v:?}", path.display()))
                    })
                })
                .collect()
        })
        .collect();
    (header, rows)
}
