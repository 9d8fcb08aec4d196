//! The sweep against control's own simulation, and its determinism across threads and shards.

use control::simulation::{self, Scenario};
use generated::dynamics_for;
use geometry::Vehicle;
use std::path::PathBuf;
use sweep::perturbation::{parameter_count, parameter_names};
use sweep::{Metrics, Perturbation, Settings, Shard, Study, Sweep};

fn study(samples: u64) -> Study {
    Study::new(&Vehicle::vcuuv(), &Settings::model_error(samples)).unwrap()
}

/// `a` and `b` agree to `rel` of the larger magnitude (plus an absolute floor of 1e-15).
fn close(a: &[f64], b: &[f64], rel: f64) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= rel * x.abs().max(y.abs()) + 1e-15)
}

fn metrics_close(a: &Metrics, b: &Metrics, rel: f64) -> bool {
    close(&a.mean_pos_err, &b.mean_pos_err, rel)
        && close(&a.max_pos_err, &b.max_pos_err, rel)
        && close(&a.mean_vel_err, &b.mean_vel_err, rel)
        && close(&a.max_vel_err, &b.max_vel_err, rel)
}

#[test]
fn the_fast_loop_equals_control_s_simulation() {
    // The specialised loop re-reads g over one period instead of re-evaluating the table at
    // t + kT; the table's phase reduction then differs in the last bits, a 1e-16 relative
    // change of g. Errors of ~1e-4 rad accumulated over 20,001 samples keep it far below
    // 1e-9 relative.
    let s = study(6);
    for i in 0..6 {
        let fast = s.sample(i);
        let slow = s.sample_with_control(i);
        assert_eq!(fast.factors, slow.factors);
        let (f, c) = (fast.metrics.unwrap(), slow.metrics.unwrap());
        assert!(metrics_close(&f, &c, 1e-9), "sample {i}: {f:?} vs {c:?}");
    }
}

#[test]
fn the_fast_loop_can_tell_a_wrong_design_from_the_true_one() {
    // Twin of the equality above: a sample's metrics differ from another sample's by far
    // more than that tolerance, so the comparison is not vacuous.
    let s = study(2);
    let (a, b) = (s.sample(0).metrics.unwrap(), s.sample(1).metrics.unwrap());
    assert!(!metrics_close(&a, &b, 1e-3), "{a:?} vs {b:?}");
}

#[test]
fn a_fast_loop_a_part_in_a_million_wrong_fails_the_equality() {
    // Twin of the equality with a small defect: the same sample (the same factors) run on a
    // plant whose link-1 mass is wrong by one part in 10⁶, as a fast loop that read one
    // parameter slightly wrong would be. Its metrics leave the 1e-9 tolerance of the
    // equality test, so that test would catch such a loop.
    let s = study(1);
    let mut v = Vehicle::vcuuv();
    v.links[0].mass *= 1.0 + 1e-6;
    let wrong = Study::new(&v, &Settings::model_error(1)).unwrap();
    let (right, wrong) = (s.sample_with_control(0), wrong.sample(0));
    assert_eq!(right.factors, wrong.factors);
    let (r, w) = (right.metrics.unwrap(), wrong.metrics.unwrap());
    assert!(!metrics_close(&r, &w, 1e-9), "{r:?} vs {w:?}");
}

#[test]
fn uniform_factors_reproduce_the_thesis_s_over_model_case() {
    // Masses, inertias and added-mass moments all × 1.25 with the centroids kept scale H(0)
    // (linear in mass and inertia at fixed centroids), Λ, Ω and E (linear in the moments)
    // by 1.25: exactly the thesis's "model 25 % over" (docs/model.md §8.4, scenario 4a), which
    // control simulates by scaling M, Ω, E. Both must give the same metrics.
    let vehicle = Vehicle::vcuuv();
    let s = study(1);
    let n = vehicle.links.len();
    let names = parameter_names(n);
    for (factor, scenario) in [(1.25, Scenario::ModelOver), (0.75, Scenario::ModelUnder)] {
        let factors: Vec<f64> = names
            .iter()
            .map(|(name, _)| {
                if name.ends_with(".centroid") {
                    1.0
                } else {
                    factor
                }
            })
            .collect();
        assert_eq!(factors.len(), parameter_count(n));
        assert_eq!(
            Perturbation::thesis_case(n, factor),
            Perturbation::from_factors(factors.clone())
        );
        let ours = s.run_factors(&Perturbation::from_factors(factors)).unwrap();
        let plant = dynamics_for(&vehicle).unwrap();
        let limits = control::actuator::ActuatorLimits::of_vehicle(&vehicle).unwrap();
        let trajectory =
            swim::gait::JointTrajectory::from_gait(&vehicle.links, &vehicle.gait).unwrap();
        let thesis = simulation::simulate(&*plant, &trajectory, &limits, &scenario.config())
            .unwrap()
            .metrics;
        // Scaling M, Ω, E after assembly and assembling from scaled parameters differ by
        // round-off in M (1e-16 relative); the loop amplifies that little.
        assert!(
            close(&ours.mean_pos_err, &thesis.mean_pos_err, 1e-8)
                && close(&ours.mean_vel_err, &thesis.mean_vel_err, 1e-8)
                && close(&ours.max_pos_err, &thesis.max_pos_err, 1e-8),
            "{scenario:?}: {ours:?} vs {thesis:?}"
        );
    }
}

#[test]
fn only_unphysical_draws_are_redrawn() {
    // A redrawn sample's earlier draws give no design model (M = Λ + H(0) not positive
    // definite), and its accepted draw is the next of the same stream.
    let s = study(20);
    let vehicle = Vehicle::vcuuv();
    let nominal = models::Parameters::from_vehicle(&vehicle);
    let mut redrawn = 0;
    for i in 0..20 {
        let r = s.sample(i);
        let draws: Vec<Perturbation> = Perturbation::draws(4, 0.25, sweep::DEFAULT_SEED, i)
            .take(r.draws as usize)
            .collect();
        assert_eq!(draws.last(), Some(&r.factors));
        let physical =
            |p: &Perturbation| generated::dynamics_of(&p.apply(&nominal).unwrap()).is_ok();
        assert!(draws[..draws.len() - 1].iter().all(|p| !physical(p)));
        assert!(physical(&r.factors));
        redrawn += usize::from(r.draws > 1);
    }
    // The twin: at ±25 % some of the first draws are unphysical (seven of the first 20).
    assert!(redrawn > 0);
}

#[test]
fn the_result_does_not_depend_on_the_thread_count() {
    let s = study(8);
    let on = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| s.run_shard(Shard::WHOLE, &|| {}))
    };
    let (one, two) = (on(1), on(2));
    assert_eq!(one, two);
    assert_eq!(
        serde_json::to_string(&one.summary()).unwrap(),
        serde_json::to_string(&two.summary()).unwrap()
    );
}

#[test]
fn merged_shards_equal_the_whole_sweep_and_quantiles_are_ordered() {
    let s = study(11);
    let whole = s.run_shard(Shard::WHOLE, &|| {});
    assert_eq!(whole.records.len(), 11);
    for count in [2u64, 3, 11] {
        // In reverse order: the merge must not depend on the order of its files.
        let parts: Vec<(PathBuf, Sweep)> = (0..count)
            .rev()
            .map(|k| {
                let shard = Shard::try_new(k, count).unwrap();
                // Through the sweep file's text, as `fishdyn sweep merge` reads it: floats
                // must come back bit for bit.
                let text = serde_json::to_string(&s.run_shard(shard, &|| {})).unwrap();
                let read: Sweep = serde_json::from_str(&text).unwrap();
                (PathBuf::from(format!("{k}")), read)
            })
            .collect();
        let merged = Sweep::merge(parts).unwrap();
        assert_eq!(merged, whole);
        assert_eq!(
            serde_json::to_string(&merged.summary()).unwrap(),
            serde_json::to_string(&whole.summary()).unwrap()
        );
    }
    let summary = whole.summary();
    assert_eq!(summary.samples, 11);
    for q in [
        summary.mean_pos_err_quantiles.as_ref().unwrap(),
        summary.mean_vel_err_quantiles.as_ref().unwrap(),
        summary.max_pos_err_quantiles.as_ref().unwrap(),
        summary.max_vel_err_quantiles.as_ref().unwrap(),
    ] {
        for j in 0..4 {
            assert!(q.p50[j] <= q.p90[j] && q.p90[j] <= q.p99[j] && q.p99[j] <= q.max[j]);
        }
    }
    // The worst sample is the one with the largest mean error relative to the spec.
    let worst = summary.worst_sample.unwrap();
    let top = whole
        .records
        .iter()
        .max_by(|a, b| a.spec_ratio().total_cmp(&b.spec_ratio()))
        .unwrap();
    assert_eq!(worst.index, top.index);
    assert_eq!(
        worst.spec_ratio,
        top.metrics.as_ref().map(Metrics::spec_ratio)
    );
    assert_eq!(worst.parameters.len(), 32);
    assert!((0.0..=1.0).contains(&summary.fraction_meeting_spec));
}

#[test]
fn incomplete_or_foreign_shards_are_refused() {
    let s = study(6);
    let part = |k| {
        (
            PathBuf::from(format!("shard{k}.json")),
            s.run_shard(Shard::try_new(k, 3).unwrap(), &|| {}),
        )
    };
    let missing = Sweep::merge(vec![part(0), part(2)])
        .unwrap_err()
        .to_string();
    assert_eq!(missing, "shards [1] of 3 are missing");
    let twice = Sweep::merge(vec![part(0), part(0)])
        .unwrap_err()
        .to_string();
    assert!(twice.contains("given twice"), "{twice}");
    let mut other = part(1);
    other.1.settings.seed += 1;
    let foreign = Sweep::merge(vec![part(0), other, part(2)])
        .unwrap_err()
        .to_string();
    assert!(
        foreign.contains("shard1.json: settings differ"),
        "{foreign}"
    );
    let mut cut = part(1);
    cut.1.records.pop();
    let short = Sweep::merge(vec![part(0), cut, part(2)])
        .unwrap_err()
        .to_string();
    assert!(short.contains("holds 1 samples"), "{short}");
}

#[test]
fn bad_settings_name_the_field() {
    let v = Vehicle::vcuuv();
    let with = |f: fn(&mut Settings)| {
        let mut s = Settings::model_error(10);
        f(&mut s);
        Study::new(&v, &s).err().unwrap().to_string()
    };
    assert!(with(|s| s.spread = 1.5).starts_with("spread = 1.5"));
    assert!(with(|s| s.spread = -0.1).starts_with("spread = -0.1"));
    assert!(with(|s| s.samples = 0).starts_with("samples = 0"));
    assert!(with(|s| s.seconds = 0.0001).starts_with("seconds = 0.0001"));
    // Link 4's centroid (4.72 in of 15.5 in) leaves its link beyond a spread of 2.28;
    // link 2's (4.18 of 11.20 in) at 1.68: all below 1, so the VCUUV takes any spread < 1.
    assert!(
        Study::new(
            &v,
            &Settings {
                spread: 0.99,
                ..Settings::model_error(1)
            }
        )
        .is_ok()
    );
}
