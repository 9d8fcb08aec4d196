//! `fishdyn sweep`: the JSON contract, thread-count independence, shards merged, one-line
//! errors.

use std::path::PathBuf;
use std::process::{Command, Output};

fn fishdyn(args: &[&str], threads: Option<&str>) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_fishdyn"));
    c.args(args);
    if let Some(t) = threads {
        c.env("RAYON_NUM_THREADS", t);
    }
    c.output().expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    assert!(
        o.status.success(),
        "failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fishdyn-sweep-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const SAMPLES: &str = "24";

#[test]
fn same_json_on_one_and_two_threads_with_ordered_quantiles() {
    let args = ["sweep", "--samples", SAMPLES, "--json"];
    let one = stdout(&fishdyn(&args, Some("1")));
    let two = stdout(&fishdyn(&args, Some("2")));
    assert_eq!(one, two);
    let v: serde_json::Value = serde_json::from_str(&one).unwrap();
    assert_eq!(v["samples"], 24);
    let f = v["fraction_meeting_spec"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&f));
    for key in ["mean_pos_err_quantiles", "mean_vel_err_quantiles"] {
        let q = &v[key];
        for j in 0..4 {
            let at = |p: &str| q[p][j].as_f64().unwrap();
            assert!(at("p50") <= at("p90") && at("p90") <= at("p99") && at("p99") <= at("max"));
        }
    }
    assert_eq!(
        v["worst_sample"]["parameters"].as_array().unwrap().len(),
        32
    );
    // Another seed is another sweep.
    let other = stdout(&fishdyn(
        &["sweep", "--samples", SAMPLES, "--json", "--seed", "7"],
        None,
    ));
    assert_ne!(one, other);
}

#[test]
fn merged_shards_print_the_whole_sweep() {
    let whole = stdout(&fishdyn(&["sweep", "--samples", SAMPLES, "--json"], None));
    let dir = temp_dir("shards");
    let mut files = Vec::new();
    for k in 0..3 {
        let shard = format!("{k}/3");
        let d = dir.to_str().unwrap();
        let out = stdout(&fishdyn(
            &[
                "sweep",
                "--samples",
                SAMPLES,
                "--shard",
                &shard,
                "--out",
                d,
                "--json",
            ],
            None,
        ));
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["samples"], 8);
        files.push(dir.join(format!("sweep_shard{k}of3_samples.json")));
        assert!(dir.join(format!("sweep_shard{k}of3.csv")).is_file());
        assert!(
            dir.join(format!("sweep_shard{k}of3_histogram.png"))
                .is_file()
        );
    }
    let mut args = vec!["sweep", "merge", "--json"];
    args.extend(files.iter().rev().map(|f| f.to_str().unwrap()));
    assert_eq!(stdout(&fishdyn(&args, None)), whole);
    // A missing shard is one line, exit 2.
    let o = fishdyn(&["sweep", "merge", files[0].to_str().unwrap()], None);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("shards [1, 2] of 3 are missing"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_settings_are_one_line_naming_the_flag() {
    for (args, needle) in [
        (vec!["sweep", "--spread", "1.5"], "--spread"),
        (vec!["sweep", "--samples", "0"], "--samples"),
        (vec!["sweep", "--shard", "3/3"], "0 ≤ K < M"),
    ] {
        let o = fishdyn(&args, None);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}
