//! Round trips: data simulated from chains the other tests never see (model D, the
//! independent loop model), 1 % torque noise, identified and validated on a separate
//! trajectory; and the fit's refusals of bad data.

mod common;

use common::{model_d, random_chain, random_fourier, sidak_z, simulate, three_sigma_level};
use ident::NumericRegressor;
use ident::data::{self, Sample};
use ident::fit::{self, Fit, FitError};
use ident::identification::{self, Options};
use rand::SeedableRng;
use rand::rngs::StdRng;
use symbolic::mechanics::regressor::standard_values;

/// The base parameters of `f` farther than `z_max` standard deviations from `truth`, as
/// `name = β̂ ± σ against truth (z)`.
fn outliers(y: &NumericRegressor, f: &Fit, truth: &[f64], z_max: f64) -> Vec<String> {
    truth
        .iter()
        .enumerate()
        .filter_map(|(b, t)| {
            let z = (f.beta[b] - t) / f.std[b];
            (z.abs() > z_max).then(|| {
                format!(
                    "{} = {} ± {} against {t} (z = {z:.2})",
                    y.base_parameters()[b].name,
                    f.beta[b],
                    f.std[b]
                )
            })
        })
        .collect()
}

/// From model-D data with 1 % noise (given q̇, q̈), every base parameter comes back
/// within the 3σ family level of the truth, and the fit predicts a separate validation
/// trajectory within 2 % RMS.
///
/// The three chains have 8 + 13 + 18 = 39 base parameters (5N − 2). Tested one by one at
/// 3σ, a correct fit would raise a false alarm somewhere with probability
/// 1 − (1 − 0.27 %)^39 ≈ 10 %, so the per-parameter threshold is Šidák's for a family-wise
/// 0.27 % (the level of one 3σ test): 3.98σ for 39 parameters (`common::sidak_z`).
#[test]
fn model_d_parameters_come_back_within_three_sigma() {
    let mut fits = Vec::new();
    for (seed, n) in [(101u64, 2usize), (202, 3), (303, 4)] {
        let mut rng = StdRng::seed_from_u64(seed);
        let (links, moments) = random_chain(&mut rng, n);
        let u = 0.8;
        let model = model_d(&links, &moments, u);
        let y = NumericRegressor::new(&links.iter().map(|l| l.length).collect::<Vec<_>>()).unwrap();
        let truth = y.base_values(&standard_values(&links, &moments));
        let excitation = random_fourier(&mut rng, n, 4, 0.5, 0.8);
        let data = simulate(&model, &excitation, 100.0, 4, u, 0.01, &mut rng);
        let f = fit::fit(&y, &data).unwrap();
        let other = random_fourier(&mut rng, n, 3, 0.7, 0.6);
        let validation = simulate(&model, &other, 100.0, 3, u, 0.01, &mut rng);
        let p = fit::predict(&y, &f.beta, &validation);
        assert!(p.relative < 0.02, "n = {n}: validation {}", p.relative);
        // The per-joint noise estimates find the 1 % noise (within 20 %).
        for i in 0..n {
            let rms =
                (data.iter().map(|s| s.tau[i].powi(2)).sum::<f64>() / data.len() as f64).sqrt();
            let ratio = f.noise[i] / (0.01 * rms);
            assert!(
                (ratio - 1.0).abs() < 0.2,
                "n = {n}, joint {i}: noise ratio {ratio}"
            );
        }
        fits.push((n, y, f, truth));
    }
    let m: usize = fits.iter().map(|(_, y, _, _)| y.base_count()).sum();
    assert_eq!(m, 39, "base parameters of the 2-, 3- and 4-link chains");
    let z = sidak_z(three_sigma_level(), m);
    assert!(
        (z - 3.979).abs() < 0.001,
        "Šidák threshold for 39 tests: {z}"
    );
    for (n, y, f, truth) in &fits {
        let out = outliers(y, f, truth, z);
        assert!(out.is_empty(), "n = {n}: outside {z:.2}σ: {out:?}");
    }
}

/// The twin: data from a perturbed model (link 3's centroidal inertia raised so that its
/// base parameter moves by 6σ of the fit) fail the family-level 3σ check against the
/// unperturbed truth, and pass it against their own; a fit with the speed zeroed is
/// refused; a model fitted at the wrong speed mispredicts.
#[test]
fn the_round_trip_can_fail() {
    let mut rng = StdRng::seed_from_u64(404);
    let (links, moments) = random_chain(&mut rng, 3);
    let model = model_d(&links, &moments, 0.8);
    let y = NumericRegressor::new(&links.iter().map(|l| l.length).collect::<Vec<_>>()).unwrap();
    let truth = y.base_values(&standard_values(&links, &moments));
    let excitation = random_fourier(&mut rng, 3, 4, 0.5, 0.8);
    let data = simulate(&model, &excitation, 100.0, 4, 0.8, 0.01, &mut rng);
    let f = fit::fit(&y, &data).unwrap();
    let z = sidak_z(three_sigma_level(), y.base_count());
    assert_eq!(outliers(&y, &f, &truth, z), Vec::<String>::new());

    // The perturbation: ΔIc on link 3 moves β linearly; scale it to 6σ at its largest.
    let shifted = |delta: f64| {
        let mut l = links.clone();
        l[2].inertia += delta;
        l
    };
    let probe = 1e-3 * links[2].inertia;
    let moved = y.base_values(&standard_values(&shifted(probe), &moments));
    let sigmas = (0..truth.len())
        .map(|b| (moved[b] - truth[b]).abs() / f.std[b])
        .fold(0.0, f64::max);
    let wrong = shifted(6.0 * probe / sigmas);
    let wrong_truth = y.base_values(&standard_values(&wrong, &moments));
    let mut rng = StdRng::seed_from_u64(405);
    let wrong_data = simulate(
        &model_d(&wrong, &moments, 0.8),
        &excitation,
        100.0,
        4,
        0.8,
        0.01,
        &mut rng,
    );
    let g = fit::fit(&y, &wrong_data).unwrap();
    let caught = outliers(&y, &g, &truth, z);
    assert!(
        !caught.is_empty(),
        "a 6σ shift of link 3's inertia passed the {z:.2}σ check"
    );
    assert_eq!(outliers(&y, &g, &wrong_truth, z), Vec::<String>::new());

    let zeroed: Vec<Sample> = data
        .iter()
        .map(|s| Sample {
            u: 0.0,
            ..s.clone()
        })
        .collect();
    assert!(matches!(
        fit::fit(&y, &zeroed),
        Err(FitError::RankDeficient { .. })
    ));
    let fast: Vec<Sample> = data
        .iter()
        .map(|s| Sample {
            u: 1.6,
            ..s.clone()
        })
        .collect();
    let g = fit::fit(&y, &fast).unwrap();
    assert!(fit::predict(&y, &g.beta, &data).relative > 0.02);
}

/// Only q and τ in the file: derivatives from the zero-phase filter, identified and
/// validated within 2 % through the files.
#[test]
fn angles_only_through_the_filter() {
    let mut rng = StdRng::seed_from_u64(505);
    let (links, moments) = random_chain(&mut rng, 3);
    let u = 1.1;
    let model = model_d(&links, &moments, u);
    let dir = std::env::temp_dir().join(format!("ident-filter-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, samples: &[Sample]| {
        let mut text = String::from("t,q1,q2,q3,tau1,tau2,tau3\n");
        for s in samples {
            text.push_str(&format!(
                "{},{},{},{},{},{},{}\n",
                s.t, s.q[0], s.q[1], s.q[2], s.tau[0], s.tau[1], s.tau[2]
            ));
        }
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let d = simulate(
        &model,
        &random_fourier(&mut rng, 3, 4, 0.5, 0.8),
        500.0,
        4,
        u,
        0.01,
        &mut rng,
    );
    let v = simulate(
        &model,
        &random_fourier(&mut rng, 3, 3, 0.6, 0.6),
        500.0,
        3,
        u,
        0.01,
        &mut rng,
    );
    let options = Options {
        data: write("data.csv", &d),
        validate: Some(write("validate.csv", &v)),
        speed: Some(u),
        half_width: None,
    };
    let lengths: Vec<f64> = links.iter().map(|l| l.length).collect();
    let id = identification::identify(&lengths, &options).unwrap();
    let p = id.validation.unwrap();
    assert!(p.relative < 0.02, "validation {}", p.relative);
    assert!(
        id.violations.iter().all(|v| !v.significant),
        "{:?}",
        id.violations
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_data_is_refused_with_a_reason() {
    let y = NumericRegressor::new(&[0.3, 0.2]).unwrap();
    let s = Sample {
        t: 0.0,
        q: vec![0.1, 0.2],
        qd: vec![0.3, 0.4],
        qdd: vec![0.5, 0.6],
        u: 1.0,
        tau: vec![1.0, 2.0],
    };
    let e = fit::fit(&y, &vec![s.clone(); 5]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "5 samples are too few: identifying 8 base parameters needs at least 9"
    );
    let mut bad = vec![s.clone(); 20];
    bad[7].qd[1] = f64::NAN;
    assert!(matches!(
        fit::fit(&y, &bad),
        Err(FitError::NonFinite { sample: 8, .. })
    ));
    // Only joint 2 moves: joint 1's own parameters are not excited.
    let mut rng = StdRng::seed_from_u64(9);
    let mut traj = random_fourier(&mut rng, 2, 3, 0.5, 0.5);
    for l in 0..3 {
        traj.sine[l] = 0.0;
        traj.cosine[l] = 0.0;
    }
    let still: Vec<Sample> = traj
        .sample(50.0, 2)
        .into_iter()
        .map(|(t, [q, qd, qdd])| Sample {
            t,
            tau: y.torque(&[1.0; 8], &q, &qd, &qdd, 1.0),
            q,
            qd,
            qdd,
            u: 1.0,
        })
        .collect();
    match fit::fit(&y, &still) {
        Err(FitError::RankDeficient { combinations }) => {
            assert!(!combinations.is_empty());
            let text = combinations.join(" ");
            assert!(text.contains("J1R") || text.contains("Ma0_1"), "{text}");
        }
        other => panic!("expected rank deficiency, got {other:?}"),
    }
    // The samples written as CSV read back as they were (`{:e}` prints the shortest
    // representation that reads back to the same f64).
    let csv = data::to_csv(&still, true);
    let record = data::parse(&csv, "x", 2).unwrap();
    assert_eq!(record.t, still.iter().map(|s| s.t).collect::<Vec<_>>());
    assert_eq!(
        record.q,
        still.iter().map(|s| s.q.clone()).collect::<Vec<_>>()
    );
    assert_eq!(
        record.tau,
        still.iter().map(|s| s.tau.clone()).collect::<Vec<_>>()
    );
    assert_eq!(
        record.qd,
        Some(still.iter().map(|s| s.qd.clone()).collect::<Vec<_>>())
    );
    assert_eq!(
        record.qdd,
        Some(still.iter().map(|s| s.qdd.clone()).collect::<Vec<_>>())
    );
    assert_eq!(record.u, Some(vec![1.0; still.len()]));
}
