//! `identify --out` always writes its fit: on random chains of 2 to 6 links in water with a
//! prior 40 % off, the written file's `eval` (H q̈ + c plus Λ q̈ + Ω q̇ + E q at the file's
//! gait speed) reproduces an unseen record within 2 % RMS; the file carries the record's
//! speed, and the same file at the prior's speed does not reproduce it (the twin).

mod common;

use common::{run as fishdyn, stderr, temp_dir};
use dynamics::{Dynamics, Link, Moments};
use ident::data::Sample;
use ident::trajectory::Fourier;
use std::path::Path;

/// A small deterministic generator (64-bit LCG, top bits), uniform in [0, 1).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
    /// Roughly standard normal: the sum of 12 uniforms minus 6.
    fn normal(&mut self) -> f64 {
        (0..12).map(|_| self.next()).sum::<f64>() - 6.0
    }
    /// 1 − 0.4 or 1 + 0.4, at random.
    fn off(&mut self) -> f64 {
        if self.next() < 0.5 { 0.6 } else { 1.4 }
    }
}

/// A random chain: links 0.1–0.5 m, 1–10 kg, and a linearly tapering added mass.
fn random_chain(rng: &mut Lcg, n: usize) -> (Vec<Link>, Vec<Moments>) {
    let mut links = Vec::new();
    let mut moments = Vec::new();
    for _ in 0..n {
        let length = rng.range(0.1, 0.5);
        let mass = rng.range(1.0, 10.0);
        links.push(Link {
            mass,
            inertia: mass * length * length / 12.0 * rng.range(0.5, 1.5),
            length,
            centroid: length * rng.range(0.2, 0.8),
            lateral_centroid: 0.0,
        });
        let (a, b) = (rng.range(1.0, 30.0), rng.range(1.0, 30.0));
        let l = length;
        moments.push(Moments {
            m0: l * (a + b) / 2.0,
            m1: l * l * (a / 6.0 + b / 3.0),
            m2: l.powi(3) * (a / 12.0 + b / 4.0),
            start: a,
            end: b,
        });
    }
    (links, moments)
}

/// The prior: every mass, inertia, centroid and moment 40 % too small or too large (the
/// centroid kept inside its link, as a prior geometry must have it).
fn prior_of(rng: &mut Lcg, links: &[Link], moments: &[Moments]) -> (Vec<Link>, Vec<Moments>) {
    let links = links
        .iter()
        .map(|l| Link {
            mass: l.mass * rng.off(),
            inertia: l.inertia * rng.off(),
            length: l.length,
            centroid: (l.centroid * rng.off()).min(0.95 * l.length),
            lateral_centroid: 0.0,
        })
        .collect();
    let moments = moments
        .iter()
        .map(|m| {
            let a = m.to_array().map(|x| x * rng.off());
            Moments::from_array(a)
        })
        .collect();
    (links, moments)
}

/// A geometry file of `links` and `moments` (the VCUUV's other tables, no hydraulics).
fn geometry_file(path: &Path, links: &[Link], moments: &[Moments]) {
    let vcuuv = geometry::Vehicle::vcuuv();
    // The VCUUV's depth profile stretched to reach this chain's tip (model D uses the
    // stated moments, not the profile).
    let tail: f64 = links.iter().map(|l| l.length).sum();
    let reach = *vcuuv.depth.x.last().unwrap();
    let k = (1.01 * tail / reach).max(1.0);
    let depth = geometry::DepthProfile {
        x: vcuuv.depth.x.iter().map(|x| x * k).collect(),
        s: vcuuv.depth.s.clone(),
    };
    let v = geometry::Vehicle {
        name: "random chain".into(),
        depth,
        links: links.to_vec(),
        added_mass: Some(moments.to_vec()),
        hydraulics: None,
        actuators: None,
        ..vcuuv
    };
    std::fs::write(path, v.to_toml()).unwrap();
}

/// A random periodic excitation and its torques of model D (the loop model) at speed `u`,
/// with 1 % Gaussian noise on each joint's RMS torque.
fn record(rng: &mut Lcg, links: &[Link], moments: &[Moments], u: f64) -> Vec<Sample> {
    let n = links.len();
    let h = 4;
    let amp = 0.8;
    let offset = (0..n).map(|_| rng.range(-0.1, 0.1)).collect();
    let mut r = || rng.range(-amp, amp) / h as f64;
    let traj = Fourier {
        frequency: 0.5,
        offset,
        sine: (0..n * h).map(|_| r()).collect(),
        cosine: (0..n * h).map(|_| r()).collect(),
        harmonics: h,
    };
    let model = models::AnyChain::new(
        &models::Parameters::try_new(links.to_vec(), moments.to_vec(), u).unwrap(),
    )
    .unwrap();
    let mut samples: Vec<Sample> = traj
        .sample(100.0, 4)
        .into_iter()
        .map(|(t, [q, qd, qdd])| {
            let mut tau = vec![0.0; n];
            model.inverse_dynamics_hydro(&q, &qd, &qdd, &mut tau);
            Sample {
                t,
                q,
                qd,
                qdd,
                u,
                tau,
            }
        })
        .collect();
    let count = samples.len() as f64;
    let rms: Vec<f64> = (0..n)
        .map(|i| (samples.iter().map(|s| s.tau[i].powi(2)).sum::<f64>() / count).sqrt())
        .collect();
    for s in &mut samples {
        for (t, r) in s.tau.iter_mut().zip(&rms) {
            *t += 0.01 * r * rng.normal();
        }
    }
    samples
}

/// The relative RMS of `eval`'s torque on `geometry` against every 20th sample of `record`.
fn eval_error(geometry: &Path, record: &[Sample]) -> f64 {
    let join = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:e}"))
            .collect::<Vec<_>>()
            .join(",")
    };
    let g = geometry.to_str().unwrap();
    let (mut err, mut norm) = (0.0, 0.0);
    for s in record.iter().step_by(20) {
        let (q, qd, qdd) = (join(&s.q), join(&s.qd), join(&s.qdd));
        let o = fishdyn(&[
            "eval",
            "--geometry",
            g,
            "--q",
            &q,
            "--qd",
            &qd,
            "--qdd",
            &qdd,
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let m = |key: &str, i: usize, j: usize| v[key][i][j].as_f64().unwrap();
        let n = s.q.len();
        for i in 0..n {
            let mut tau = v["tau"][i].as_f64().unwrap();
            for j in 0..n {
                tau += m("Lambda", i, j) * s.qdd[j]
                    + m("Omega", i, j) * s.qd[j]
                    + m("E", i, j) * s.q[j];
            }
            err += (tau - s.tau[i]).powi(2);
            norm += s.tau[i].powi(2);
        }
    }
    (err / norm).sqrt()
}

#[test]
fn identify_out_reproduces_unseen_records_of_random_chains() {
    let dir = temp_dir("identify-out");
    let speed = 0.8;
    let mut rng = Lcg(0x2026_1222);
    for n in 2..=6 {
        let (links, moments) = random_chain(&mut rng, n);
        let (prior_links, prior_moments) = prior_of(&mut rng, &links, &moments);
        let prior = dir.join(format!("prior{n}.toml"));
        geometry_file(&prior, &prior_links, &prior_moments);
        let (fit, unseen) = (
            dir.join(format!("fit{n}.csv")),
            dir.join(format!("unseen{n}.csv")),
        );
        let fit_record = record(&mut rng, &links, &moments, speed);
        let unseen_record = record(&mut rng, &links, &moments, speed);
        // No U column: the speed comes from --speed.
        std::fs::write(&fit, ident::data::to_csv(&fit_record, true)).unwrap();
        std::fs::write(&unseen, ident::data::to_csv(&unseen_record, true)).unwrap();
        let fitted = dir.join(format!("fitted{n}.toml"));
        let o = fishdyn(&[
            "identify",
            "--geometry",
            prior.to_str().unwrap(),
            "--data",
            fit.to_str().unwrap(),
            "--speed",
            "0.8",
            "--out",
            fitted.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{n} links: {}", stderr(&o));
        let written = geometry::Vehicle::from_path(&fitted).unwrap();
        assert!(
            (written.gait.speed - speed).abs() < 1e-12,
            "{}",
            written.gait.speed
        );
        let error = eval_error(&fitted, &unseen_record);
        eprintln!(
            "{n} links: eval on the written file is {error:.4} off; {}",
            stderr(&o).trim()
        );
        assert!(
            error < 0.02,
            "{n} links: eval on the written file is {error} off"
        );

        // Twin: the same parameters at the prior's gait speed do not reproduce the record.
        if n == 3 {
            let text = std::fs::read_to_string(&fitted).unwrap();
            let prior_speed = geometry::Vehicle::vcuuv().gait;
            let at_prior: String = text
                .lines()
                .map(|l| {
                    if l.starts_with("speed_body_lengths_per_s") {
                        format!(
                            "speed_body_lengths_per_s = {:e}",
                            prior_speed.speed / prior_speed.body_length
                        )
                    } else {
                        l.to_owned()
                    }
                })
                .collect::<Vec<_>>()
                .join("\n");
            assert_ne!(at_prior, text, "the speed line is where the test looks");
            let wrong = dir.join("at_prior_speed.toml");
            std::fs::write(&wrong, at_prior).unwrap();
            let error = eval_error(&wrong, &unseen_record);
            assert!(error > 0.02, "at the prior's speed: {error}");
        }
    }
}
