//! The thesis's special case: the forebody clamped and towed at the fixed speed U
//! (docs/model.md §11.3). At small amplitude the free model's joint torques are then the
//! fixed-base rigid torques plus an elongated-body load Λ q̈ + Ω q̇ + E' q, with Λ and Ω the
//! thesis's discrete EBT (block D, docs/model.md §5.4) exactly, and E' = E too: the free
//! model's sections carry the whole convective derivative `U ∂(m_a w)/∂x` of Lighthill's
//! fluid momentum, the jump `U q_j` of w at every joint included, so E' is Lighthill's
//! stiffness of the kinked body, and fishdyn's block D adds the same joint terms to the
//! thesis's link-by-link integral. With the kinks' flux removed ([`JointTerms::Dropped`]) the
//! stiffness is the thesis's own block D, E − K with K_ij = U² m_a(x_j) (x_j − x_i) for i < j
//! (zero otherwise), x the joints' stations.

use dynamics::Dynamics;
use freeswim::{JointTerms, Medium, Swimmer};
use geometry::Vehicle;

/// The joint torques of the free model with the base at joint 1 moving at `speed` along its
/// heading (ψ = 0), no base acceleration, and joint state (q, q̇, q̈).
fn towed(s: &Swimmer, speed: f64, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
    let n = q.len();
    let mut big_q = vec![0.0; 3];
    big_q.extend_from_slice(q);
    let mut big_qd = vec![speed, 0.0, 0.0];
    big_qd.extend_from_slice(qd);
    let e = s.equations(&big_q, &big_qd);
    (0..n)
        .map(|i| (0..n).map(|j| e.mass[(3 + i, 3 + j)] * qdd[j]).sum::<f64>() - e.force[3 + i])
        .collect()
}

/// Central difference in the amplitude ε of the towed torques: the linear part, to O(ε²).
fn linear(s: &Swimmer, speed: f64, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
    let eps = 1e-4;
    let scale = |v: &[f64], k: f64| v.iter().map(|x| k * x).collect::<Vec<f64>>();
    let plus = towed(s, speed, &scale(q, eps), &scale(qd, eps), &scale(qdd, eps));
    let minus = towed(
        s,
        speed,
        &scale(q, -eps),
        &scale(qd, -eps),
        &scale(qdd, -eps),
    );
    plus.iter()
        .zip(&minus)
        .map(|(p, m)| (p - m) / (2.0 * eps))
        .collect()
}

/// The towed free model's linear matrices (row-major N×N): of q̈, q̇ and q.
fn towed_matrices(s: &Swimmer, speed: f64, n: usize) -> [Vec<f64>; 3] {
    let mut out = [vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]];
    let z = vec![0.0; n];
    for j in 0..n {
        let mut unit = vec![0.0; n];
        unit[j] = 1.0;
        let cols = [
            linear(s, speed, &z, &z, &unit),
            linear(s, speed, &z, &unit, &z),
            linear(s, speed, &unit, &z, &z),
        ];
        for (m, col) in out.iter_mut().zip(&cols) {
            for i in 0..n {
                m[i * n + j] = col[i];
            }
        }
    }
    out
}

fn setup() -> (Vehicle, Swimmer) {
    let mut v = Vehicle::vcuuv();
    // The thesis has no resistive drag; the towing force on the base does not reach the
    // joint rows, the cross-flow drag would (at second order in ε, odd in ε).
    let mut d = v.drag.unwrap();
    d.crossflow_coefficient = 0.0;
    v.drag = Some(d);
    let s = Swimmer::new(&v, Medium::Water).unwrap();
    (v, s)
}

/// Block D's matrices for the embedded VCUUV (the generated module): Λ + H(0), Ω, E.
fn block_d() -> [Vec<f64>; 3] {
    let model = generated::vcuuv::Model;
    let n = 4;
    let mut lambda = vec![0.0; n * n];
    let mut omega = vec![0.0; n * n];
    let mut stiff = vec![0.0; n * n];
    model.hydro(&mut lambda, &mut omega, &mut stiff);
    let mut h0 = vec![0.0; n * n];
    model.inertia(&[0.0; 4], &mut h0);
    for (l, h) in lambda.iter_mut().zip(&h0) {
        *l += h;
    }
    [lambda, omega, stiff]
}

/// Joint stations x_1 = 0 … x_N and the tip, m aft of joint 1.
fn stations(v: &Vehicle) -> Vec<f64> {
    let mut x = vec![0.0];
    for l in &v.links {
        x.push(x.last().unwrap() + l.length);
    }
    x
}

/// The joint terms K_ij = U² m_a(x_j) (x_j − x_i), i < j, at the gait's U.
fn kinks(v: &Vehicle) -> Vec<f64> {
    let n = v.links.len();
    let u = v.gait.speed;
    let x = stations(v);
    let mut k = vec![0.0; n * n];
    for j in 1..n {
        let ma = v.added_mass_at(x[j]);
        for i in 0..j {
            k[i * n + j] = u * u * ma * (x[j] - x[i]);
        }
    }
    k
}

/// ∫ m_a dx over [a, b] by Simpson's rule on every piece between the depth knots (m_a is
/// quadratic on each: exact).
fn integral(v: &Vehicle, a: f64, b: f64) -> f64 {
    let mut cuts = vec![a];
    cuts.extend(v.depth.x.iter().copied().filter(|&k| a < k && k < b));
    cuts.push(b);
    cuts.windows(2)
        .map(|w| {
            let (p, q) = (w[0], w[1]);
            (q - p) / 6.0
                * (v.added_mass_at(p) + 4.0 * v.added_mass_at(0.5 * (p + q)) + v.added_mass_at(q))
        })
        .sum()
}

/// Lighthill's small-amplitude stiffness of the towed, clamped linkage, computed here from
/// the depth profile alone. A static unit q_j gives θ = 1 aft of x_j and w = U θ; the lateral
/// force per unit length on the body is `−U ∂(m_a w)/∂x` over the body up to the tip (whose
/// wake flux it contains), the jump of w at x_j included when `with_kinks`. The torque at
/// joint i that holds it, `−∫_(x_i)^L f (x − x_i) dx`, is, integrating by parts,
/// `U² [m_a(L)(L − x_i) − m_a(a)(a − x_i) − ∫_a^L m_a dx] + U² m_a(x_j)(x_j − x_i)` for j > i
/// (the kink's term), a = max(x_i, x_j).
fn lighthill_stiffness(v: &Vehicle, with_kinks: bool) -> Vec<f64> {
    let n = v.links.len();
    let u = v.gait.speed;
    let x = stations(v);
    let tip = x[n];
    let mut e = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            let a = x[i].max(x[j]);
            let mut t = v.added_mass_at(tip) * (tip - x[i])
                - v.added_mass_at(a) * (a - x[i])
                - integral(v, a, tip);
            if with_kinks && j > i {
                t += v.added_mass_at(x[j]) * (x[j] - x[i]);
            }
            e[i * n + j] = u * u * t;
        }
    }
    e
}

fn max_abs(m: &[f64]) -> f64 {
    m.iter().fold(0.0_f64, |a, x| a.max(x.abs()))
}

/// Largest entry of |a − b| over `scale`.
fn worst(a: &[f64], b: &[f64], scale: f64) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / scale)
        .fold(0.0_f64, f64::max)
}

/// Kinks kept (the default): the towed free model is block D exactly, Λ, Ω and E (block D
/// carries the joint terms too, docs/model.md §5.4).
#[test]
fn towed_at_fixed_speed_the_load_is_block_d() {
    let (v, s) = setup();
    let n = 4;
    let [a, b, c] = towed_matrices(&s, v.gait.speed, n);
    let [lambda, omega, stiff] = block_d();
    assert!(
        worst(&a, &lambda, max_abs(&lambda)) < 1e-7,
        "Λ+H {a:?} vs {lambda:?}"
    );
    assert!(
        worst(&b, &omega, max_abs(&omega)) < 1e-7,
        "Ω {b:?} vs {omega:?}"
    );
    assert!(
        worst(&c, &stiff, max_abs(&stiff)) < 1e-7,
        "E {c:?} vs {stiff:?}"
    );
}

/// Kinks dropped: Λ and Ω are block D's, the stiffness block D's less K (the thesis's own
/// treatment, eqs 2.24–2.29).
#[test]
fn without_the_joint_terms_the_towed_stiffness_is_block_d_less_k() {
    let (v, s) = setup();
    let s = s.with_joint_terms(JointTerms::Dropped);
    let n = 4;
    let [a, b, c] = towed_matrices(&s, v.gait.speed, n);
    let [lambda, omega, stiff] = block_d();
    let k = kinks(&v);
    let less_k: Vec<f64> = stiff.iter().zip(&k).map(|(e, k)| e - k).collect();
    assert!(
        worst(&a, &lambda, max_abs(&lambda)) < 1e-7,
        "Λ+H {a:?} vs {lambda:?}"
    );
    assert!(
        worst(&b, &omega, max_abs(&omega)) < 1e-7,
        "Ω {b:?} vs {omega:?}"
    );
    assert!(
        worst(&c, &less_k, max_abs(&stiff)) < 1e-7,
        "E {c:?} vs {less_k:?}"
    );
}

/// The twin of both: the two treatments differ by K, which the tolerance sees (K's largest
/// entry is a sizeable part of E's scale), so neither check passes with the other treatment.
#[test]
fn the_stiffness_checks_see_the_joint_terms() {
    let (v, s) = setup();
    let n = 4;
    let kept = towed_matrices(&s, v.gait.speed, n);
    let dropped = towed_matrices(
        &s.clone().with_joint_terms(JointTerms::Dropped),
        v.gait.speed,
        n,
    );
    let [_, _, stiff] = block_d();
    let k = kinks(&v);
    let diff: Vec<f64> = kept[2]
        .iter()
        .zip(&dropped[2])
        .map(|(a, b)| a - b)
        .collect();
    assert!(
        worst(&diff, &k, max_abs(&stiff)) < 1e-7,
        "{diff:?} vs K {k:?}"
    );
    assert!(max_abs(&k) / max_abs(&stiff) > 1e-2, "K {k:?}, E {stiff:?}");
    println!(
        "largest |K| {:.3} N·m/rad, largest |E| {:.3} N·m/rad",
        max_abs(&k),
        max_abs(&stiff)
    );
    assert!(worst(&dropped[2], &stiff, max_abs(&stiff)) > 1e-2);
    // Λ and Ω do not depend on the treatment.
    assert!(worst(&kept[0], &dropped[0], max_abs(&kept[0])) < 1e-12);
    assert!(worst(&kept[1], &dropped[1], max_abs(&kept[1])) < 1e-12);
}

/// Lighthill's stiffness, computed from the depth profile: the free model (kinks kept) and
/// block D are both the kinked body's whole convective derivative; the free model with the
/// kinks dropped is the same without the jumps of w at the joints.
#[test]
fn the_free_stiffness_and_block_d_are_lighthills_with_the_kinks() {
    let (v, s) = setup();
    let n = 4;
    let [_, _, c] = towed_matrices(&s, v.gait.speed, n);
    let [_, _, dropped] = towed_matrices(
        &s.clone().with_joint_terms(JointTerms::Dropped),
        v.gait.speed,
        n,
    );
    let [_, _, stiff] = block_d();
    let scale = max_abs(&stiff);
    let with = lighthill_stiffness(&v, true);
    let without = lighthill_stiffness(&v, false);
    assert!(
        worst(&c, &with, scale) < 1e-7,
        "free {c:?} vs Lighthill {with:?}"
    );
    assert!(
        worst(&stiff, &with, scale) < 1e-7,
        "D {stiff:?} vs {with:?}"
    );
    assert!(
        worst(&dropped, &without, scale) < 1e-7,
        "free, kinks dropped {dropped:?} vs {without:?}"
    );
    // The twin: each matches only its own reading.
    assert!(worst(&c, &without, scale) > 1e-2);
    assert!(worst(&stiff, &without, scale) > 1e-2);
}

/// The twin of the speed: at another speed the thesis's matrices (built at the gait's U) no
/// longer match.
#[test]
fn the_fixed_speed_check_sees_the_speed() {
    let (v, s) = setup();
    let [_, omega, _] = block_d();
    let n = 4;
    let z = [0.0; 4];
    let b = linear(&s, 0.5 * v.gait.speed, &z, &[0.0, 0.0, 0.0, 1.0], &z);
    let oscale = max_abs(&omega);
    let worst = (0..n)
        .map(|i| (b[i] - omega[i * n + 3]).abs() / oscale)
        .fold(0.0_f64, f64::max);
    assert!(worst > 1e-2, "{worst}");
}
