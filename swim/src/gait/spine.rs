//! The prescribed continuous spine wave and the caudal fin's pitch law.

use std::f64::consts::{PI, TAU};

use geometry::Gait;

use super::{GaitError, check};

/// Lateral displacement of a body station and its partial derivatives at one instant.
///
/// `y(x,t)` is the lateral position of the station `x` (aft of joint 1 along the straight
/// tail) at time `t`. These are exactly the quantities Lighthill's elongated-body theory needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralKinematics {
    /// Lateral displacement `y`, m.
    pub y: f64,
    /// Lateral velocity `∂y/∂t`, m/s.
    pub dy_dt: f64,
    /// Local slope `∂y/∂x`, dimensionless (rad for small slopes).
    pub dy_dx: f64,
    /// Lateral acceleration `∂²y/∂t²`, m/s².
    pub d2y_dt2: f64,
    /// Slope rate `∂²y/∂x∂t`, 1/s.
    pub d2y_dxdt: f64,
    /// Curvature term `∂²y/∂x²`, 1/m.
    pub d2y_dx2: f64,
}

/// Barrett's travelling spine wave `y(x,t) = a(x) sin(kx − ωt)` (thesis eqs 2.1–2.2), `x` in
/// m aft of joint 1, SI throughout, with the envelope `a(x) = κ (c1 ξ + c2 ξ²)` of the
/// station's distance `ξ = x + x₀` from the envelope's origin, `x₀` forward of joint 1, and
/// the bridge's heave removed (docs/model.md §14.2):
///
/// `y(x,t) = a(x) sin(kx − ωt) − a(0) sin(−ωt)`.
///
/// The fixed-base tail sees the spine's shape, not the heave of the body it is clamped to: the
/// chord angles between spine points are those of the wave, and joint 1 stays at `y = 0`.
/// With `x₀ = 0` and `κ = 1` (Table 2.1 read literally) `a(0) = 0` and this is eq. 2.1 as
/// printed. The wave travels aft at the phase speed `ω/k = fλ`. It is odd under a
/// half-period shift: `y(x, t + T/2) = −y(x, t)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spine {
    c1: f64,
    c2: f64,
    scale: f64,
    origin: f64,
    wavenumber: f64,
    frequency: f64,
}

impl Spine {
    /// The spine of a gait. Checks that the frequency and wavelength are positive and finite
    /// and that `c1`, `c2` are finite.
    pub fn new(gait: &Gait) -> Result<Self, GaitError> {
        let frequency = check("frequency", gait.frequency, "positive (Hz)", |v| v > 0.0)?;
        let wavelength = check("wavelength", gait.wavelength, "positive (m)", |v| v > 0.0)?;
        let c1 = check("c1", gait.c1, "finite", |_| true)?;
        let c2 = check("c2", gait.c2, "finite (1/m)", |_| true)?;
        let scale = check("amplitude_scale", gait.amplitude_scale, "positive", |v| {
            v > 0.0
        })?;
        let origin = check(
            "envelope_origin",
            gait.envelope_origin,
            "non-negative (m)",
            |v| v >= 0.0,
        )?;
        Ok(Self {
            c1,
            c2,
            scale,
            origin,
            wavenumber: TAU / wavelength,
            frequency,
        })
    }

    /// Wavenumber `k = 2π/λ`, rad/m.
    pub fn wavenumber(&self) -> f64 {
        self.wavenumber
    }

    /// Tail-beat frequency `f`, Hz.
    pub fn frequency(&self) -> f64 {
        self.frequency
    }

    /// Angular frequency `ω = 2πf`, rad/s.
    pub fn angular_frequency(&self) -> f64 {
        TAU * self.frequency
    }

    /// Period `T = 1/f`, s.
    pub fn period(&self) -> f64 {
        1.0 / self.frequency
    }

    /// Envelope `a(x) = κ (c1 ξ + c2 ξ²)`, `ξ = x + x₀`, at station `x` (m aft of joint 1), m.
    pub fn amplitude(&self, x: f64) -> f64 {
        let xi = x + self.origin;
        self.scale * (xi * (self.c1 + self.c2 * xi))
    }

    /// Envelope gradient `a'(x) = κ (c1 + 2·c2·ξ)` at station `x` (m), dimensionless.
    pub fn amplitude_slope(&self, x: f64) -> f64 {
        self.scale * (self.c1 + 2.0 * self.c2 * (x + self.origin))
    }

    /// Amplitude `a(0)` of the heave the spine wave has at joint 1, removed from `y`, m
    /// (0 when the envelope starts at joint 1).
    pub fn bridge_heave(&self) -> f64 {
        self.amplitude(0.0)
    }

    /// The temporal phase `ωt` reduced to `[0, 2π)`, computed as `2π·frac(f·t)` so that large
    /// times do not lose the phase to cancellation.
    pub(crate) fn time_phase(&self, t: f64) -> f64 {
        TAU * (self.frequency * t).rem_euclid(1.0)
    }

    /// Lateral displacement `y(x,t)` of station `x` (m) at time `t` (s), m.
    pub fn displacement(&self, x: f64, t: f64) -> f64 {
        let wt = self.time_phase(t);
        self.amplitude(x) * (self.wavenumber * x - wt).sin() + self.bridge_heave() * wt.sin()
    }

    /// Displacement and its first and second partial derivatives at station `x` (m), time `t` (s).
    pub fn kinematics(&self, x: f64, t: f64) -> LateralKinematics {
        let w = self.angular_frequency();
        let k = self.wavenumber;
        let a = self.amplitude(x);
        let a1 = self.amplitude_slope(x);
        let a2 = 2.0 * self.scale * self.c2;
        let wt = self.time_phase(t);
        let (s, c) = (k * x - wt).sin_cos();
        let (a0, (s0, c0)) = (self.bridge_heave(), wt.sin_cos());
        LateralKinematics {
            y: a * s + a0 * s0,
            dy_dt: -w * a * c + w * a0 * c0,
            dy_dx: a1 * s + a * k * c,
            d2y_dt2: -w * w * a * s - w * w * a0 * s0,
            d2y_dxdt: w * (a * k * s - a1 * c),
            d2y_dx2: (a2 - a * k * k) * s + 2.0 * a1 * k * c,
        }
    }

    /// Upper bound of the slope `|∂y/∂x|` over `0 ≤ x ≤ x_end` (m) and all times,
    /// `sqrt(max a'² + k² max a²)`, dimensionless.
    ///
    /// `|∂y/∂x| = |a' sin ξ + a k cos ξ| ≤ sqrt(a'² + k²a²)` (the bridge's heave has no slope);
    /// `a'` is linear in `x` (extremes at the ends) and `a` quadratic (extremes at the ends or
    /// at the vertex `ξ = −c1/(2c2)`).
    pub fn slope_bound(&self, x_end: f64) -> f64 {
        let x_end = x_end.max(0.0);
        let max_a1 = self
            .amplitude_slope(0.0)
            .abs()
            .max(self.amplitude_slope(x_end).abs());
        let mut max_a = self.amplitude(0.0).abs().max(self.amplitude(x_end).abs());
        if self.c2 != 0.0 {
            let vertex = -self.c1 / (2.0 * self.c2) - self.origin;
            if vertex > 0.0 && vertex < x_end {
                max_a = max_a.max(self.amplitude(vertex).abs());
            }
        }
        max_a1.hypot(self.wavenumber * max_a)
    }

    /// Phase of the heave of station `x` (m) relative to joint 1, rad: `y(x, t) = A sin(ωt + φ_h)`
    /// with `φ_h = arg(a(0) − a(x) e^(−ikx))`, which is `π − kx` when the envelope starts at
    /// joint 1 (and `a(x) > 0`).
    pub fn heave_phase(&self, x: f64) -> f64 {
        let a0 = self.bridge_heave();
        if a0 == 0.0 {
            return PI - self.wavenumber * x;
        }
        let a = self.amplitude(x);
        let (s, c) = (self.wavenumber * x).sin_cos();
        (a * s).atan2(a0 - a * c)
    }

    /// Peak-to-peak lateral excursion of station `x` (m) over a period relative to joint 1,
    /// `2 |a(0) − a(x) e^(−ikx)|`, m (`2|a(x)|` when the envelope starts at joint 1).
    pub fn peak_to_peak(&self, x: f64) -> f64 {
        let a = self.amplitude(x);
        let a0 = self.bridge_heave();
        if a0 == 0.0 {
            return 2.0 * a.abs();
        }
        let (s, c) = (self.wavenumber * x).sin_cos();
        2.0 * (a0 - a * c).hypot(a * s)
    }
}

/// The caudal fin's prescribed absolute angle `θ_tail(t) = θ0 sin(ωt + φ)`, rad, with
/// `φ = φ_h(x_p) + ψ` (docs/model.md §3.3, [`Spine::heave_phase`]; `π − k·x_p` when the
/// envelope starts at joint 1): the fin angle leads the heave `y(x_p, t)` of its pivot by `ψ`.
///
/// `θ_tail` is an absolute angle in the forebody frame, positive from `+x` (aft) towards `+y`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinMotion {
    amplitude: f64,
    frequency: f64,
    phase: f64,
}

impl FinMotion {
    /// The fin law of a gait whose fin pivots at `pivot` (m aft of joint 1). Checks that
    /// `|θ0| < π/2` (a fin pointing forward is not a gait), `ψ` is finite and `f > 0`.
    pub fn new(gait: &Gait, pivot: f64) -> Result<Self, GaitError> {
        let spine = Spine::new(gait)?;
        let amplitude = check(
            "theta0",
            gait.theta0,
            "finite with |θ0| < π/2 (rad)",
            |v| v.abs() < PI / 2.0,
        )?;
        let psi = check("psi", gait.psi, "finite (rad)", |_| true)?;
        let pivot = check("pivot", pivot, "non-negative (m)", |v| v >= 0.0)?;
        Ok(Self {
            amplitude,
            frequency: spine.frequency,
            phase: (spine.heave_phase(pivot) + psi).rem_euclid(TAU),
        })
    }

    /// Pitch amplitude `θ0`, rad.
    pub fn amplitude(&self) -> f64 {
        self.amplitude
    }

    /// Phase `φ = φ_h(x_p) + ψ` reduced to `[0, 2π)`, rad.
    pub fn phase(&self) -> f64 {
        self.phase
    }

    fn argument(&self, t: f64) -> f64 {
        TAU * (self.frequency * t).rem_euclid(1.0) + self.phase
    }

    /// Absolute fin angle `θ_tail(t)` at time `t` (s), rad.
    pub fn angle(&self, t: f64) -> f64 {
        self.amplitude * self.argument(t).sin()
    }

    /// Fin angular rate `θ̇_tail(t)`, rad/s.
    pub fn rate(&self, t: f64) -> f64 {
        TAU * self.frequency * self.amplitude * self.argument(t).cos()
    }

    /// Fin angular acceleration `θ̈_tail(t)`, rad/s².
    pub fn acceleration(&self, t: f64) -> f64 {
        let w = TAU * self.frequency;
        -w * w * self.amplitude * self.argument(t).sin()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::fixtures::{BODY_LENGTH, IN, THETA0, gait, links};

    #[test]
    fn tip_amplitude_matches_model_reading_of_table_2_1() {
        // docs/model.md §3.2: with x in inches aft of joint 1,
        // a(48.48 in) = 4.88 in and the peak-to-peak tip excursion is 0.1135 body lengths
        // (Table 2.1 lists 0.115). docs/model.md quotes 3 significant figures, so half a unit of the
        // last digit is the tolerance.
        let spine = Spine::new(&gait(THETA0)).unwrap();
        let tip: f64 = links().iter().map(|l| l.length).sum();
        assert!((tip / IN - 48.48).abs() < 1e-9);
        assert!((spine.amplitude(tip) / IN - 4.88).abs() < 0.005);
        let excursion = spine.peak_to_peak(tip) / BODY_LENGTH;
        assert!((excursion - 0.1135).abs() < 0.00005);
        // Against Table 2.1's 0.115: the documented 1.3 % shortfall of the thesis's own numbers.
        assert!((excursion - 0.115).abs() / 0.115 < 0.015);
    }

    #[test]
    fn partial_derivatives_match_central_differences() {
        // Central differences of y: truncation h²/6·|y'''| plus rounding ε|y|/h. With
        // |y| ≤ 0.13 m, |∂³y/∂t³| ≤ ω³a ≈ 31 m/s³, |∂³y/∂x³| ≈ 0.1 1/m² and h = 1e-5 (s or m),
        // the first differences are good to ~1e-9 and the second (h²/12 y'''' + 4ε|y|/h²,
        // h = 1e-4) to ~1e-6; tolerances are set one decade above.
        let spine = Spine::new(&gait(THETA0)).unwrap();
        for &(x, t) in &[(0.1, 0.0), (0.5, 0.13), (0.84, 0.77), (1.2, 3.41)] {
            let k = spine.kinematics(x, t);
            let y = |x: f64, t: f64| spine.displacement(x, t);
            assert_eq!(k.y, y(x, t));
            let h = 1e-5;
            let dt = (y(x, t + h) - y(x, t - h)) / (2.0 * h);
            let dx = (y(x + h, t) - y(x - h, t)) / (2.0 * h);
            assert!((k.dy_dt - dt).abs() < 1e-8, "{} {}", k.dy_dt, dt);
            assert!((k.dy_dx - dx).abs() < 1e-8, "{} {}", k.dy_dx, dx);
            let h = 1e-4;
            let dtt = (y(x, t + h) - 2.0 * y(x, t) + y(x, t - h)) / (h * h);
            let dxx = (y(x + h, t) - 2.0 * y(x, t) + y(x - h, t)) / (h * h);
            let dxt = (y(x + h, t + h) - y(x + h, t - h) - y(x - h, t + h) + y(x - h, t - h))
                / (4.0 * h * h);
            assert!((k.d2y_dt2 - dtt).abs() < 1e-5, "{} {}", k.d2y_dt2, dtt);
            assert!((k.d2y_dx2 - dxx).abs() < 1e-5, "{} {}", k.d2y_dx2, dxx);
            assert!((k.d2y_dxdt - dxt).abs() < 1e-5, "{} {}", k.d2y_dxdt, dxt);
        }
    }

    #[test]
    fn wave_is_odd_under_half_period_shift() {
        let spine = Spine::new(&gait(THETA0)).unwrap();
        for &(x, t) in &[(0.3, 0.1), (1.0, 0.45)] {
            let a = spine.displacement(x, t);
            let b = spine.displacement(x, t + 0.5 * spine.period());
            assert!((a + b).abs() < 1e-15);
        }
    }

    #[test]
    fn fin_angle_leads_pivot_heave_by_psi() {
        // docs/model.md §3.3: the fin pitches ψ ahead of the pivot's heave.
        // Find the instants of maximum heave and of maximum fin angle independently (as the
        // zero crossings of the rates) and compare their separation with ψ.
        let g = gait(0.3);
        let pivot = 32.98 * IN;
        let spine = Spine::new(&g).unwrap();
        let fin = FinMotion::new(&g, pivot).unwrap();
        let w = spine.angular_frequency();
        // Heave y = a sin(kx_p − ωt) peaks where kx_p − ωt = π/2 (mod 2π).
        let t_heave = (spine.wavenumber() * pivot - PI / 2.0).rem_euclid(TAU) / w;
        // Fin angle θ0 sin(ωt + φ) peaks (θ0 > 0) where ωt + φ = π/2 (mod 2π).
        let t_fin = (PI / 2.0 - fin.phase()).rem_euclid(TAU) / w;
        assert!(spine.kinematics(pivot, t_heave).dy_dt.abs() < 1e-12);
        assert!(fin.rate(t_fin).abs() < 1e-12);
        assert!(spine.displacement(pivot, t_heave) > 0.0 && fin.angle(t_fin) > 0.0);
        let lead = ((t_heave - t_fin) * w).rem_euclid(TAU);
        assert!((lead - g.psi).abs() < 1e-12, "{lead}");
        // Rates and accelerations against central differences (h = 1e-5 s: error ~ω³θ0h²/6).
        let t = 0.37;
        let h = 1e-5;
        let rate = (fin.angle(t + h) - fin.angle(t - h)) / (2.0 * h);
        let acc = (fin.rate(t + h) - fin.rate(t - h)) / (2.0 * h);
        assert!((fin.rate(t) - rate).abs() < 1e-8);
        assert!((fin.acceleration(t) - acc).abs() < 1e-7);
    }

    #[test]
    fn invalid_parameters_are_rejected() {
        let mut g = gait(THETA0);
        g.frequency = f64::NAN;
        assert!(matches!(
            Spine::new(&g),
            Err(GaitError::InvalidParameter {
                name: "frequency",
                ..
            })
        ));
        let mut g = gait(THETA0);
        g.wavelength = 0.0;
        assert!(Spine::new(&g).is_err());
        let mut g = gait(THETA0);
        g.theta0 = 2.0;
        assert!(FinMotion::new(&g, 0.8).is_err());
        let mut g = gait(THETA0);
        g.psi = f64::INFINITY;
        assert!(FinMotion::new(&g, 0.8).is_err());
    }

    #[test]
    fn slope_bound_dominates_sampled_slopes() {
        let g = gait(THETA0);
        let spine = Spine::new(&g).unwrap();
        let x_end = 32.98 * IN;
        let bound = spine.slope_bound(x_end);
        let mut max: f64 = 0.0;
        for i in 0..=200 {
            for j in 0..50 {
                let x = x_end * i as f64 / 200.0;
                let t = j as f64 / 50.0;
                max = max.max(spine.kinematics(x, t).dy_dx.abs());
            }
        }
        assert!(max <= bound && bound < 1.01 * max, "{max} {bound}");
    }
}
