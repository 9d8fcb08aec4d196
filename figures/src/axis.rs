//! Axis scaling: data extents, margins, and round tick values with their labels.

/// Fraction of the data span added as white space at each end of a padded axis, so that
/// extrema do not sit on the frame.
pub(crate) const MARGIN: f64 = 0.05;

/// A data span narrower than this fraction of its magnitude is treated as constant: a plotted
/// "range" of 1e-13 on values near 1 would be floating-point noise shown with 13 decimals.
const CONSTANT_RELATIVE_SPAN: f64 = 1e-9;

/// A closed interval `[lo, hi]` of axis values, `lo < hi` once scaled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Interval {
    pub lo: f64,
    pub hi: f64,
}

impl Interval {
    /// Smallest interval holding every value, `None` for no values. Values must be finite.
    pub fn enclosing(values: impl IntoIterator<Item = f64>) -> Option<Self> {
        values.into_iter().fold(None, |acc, v| match acc {
            None => Some(Self { lo: v, hi: v }),
            Some(Self { lo, hi }) => Some(Self {
                lo: lo.min(v),
                hi: hi.max(v),
            }),
        })
    }

    /// The union of two intervals.
    pub fn union(self, other: Self) -> Self {
        Self {
            lo: self.lo.min(other.lo),
            hi: self.hi.max(other.hi),
        }
    }

    /// Width `hi − lo`.
    pub fn span(self) -> f64 {
        self.hi - self.lo
    }

    /// Midpoint.
    pub fn centre(self) -> f64 {
        0.5 * self.lo + 0.5 * self.hi
    }

    /// The interval to draw: widened by `margin` × span at each end, or, for (numerically)
    /// constant data, centred on the value with half-width 10 % of its magnitude (1 for zero),
    /// so the line sits in the middle of a sensibly labelled axis. `None` when the result
    /// would not be finite.
    pub fn scaled(self, margin: f64) -> Option<Self> {
        let magnitude = self.lo.abs().max(self.hi.abs());
        let span = self.span();
        let out = if span <= CONSTANT_RELATIVE_SPAN * magnitude {
            let c = self.centre();
            let half = if magnitude > 0.0 {
                0.1 * magnitude
            } else {
                1.0
            };
            Self {
                lo: c - half,
                hi: c + half,
            }
        } else {
            Self {
                lo: self.lo - margin * span,
                hi: self.hi + margin * span,
            }
        };
        (out.lo.is_finite() && out.hi.is_finite() && out.span().is_finite() && out.span() > 0.0)
            .then_some(out)
    }

    /// The same interval widened symmetrically about its centre to `span`, if that is wider.
    pub fn widened_to(self, span: f64) -> Self {
        if span <= self.span() {
            return self;
        }
        let c = self.centre();
        Self {
            lo: c - 0.5 * span,
            hi: c + 0.5 * span,
        }
    }
}

/// Tick values at a round step (1, 2 or 5 × 10ⁿ) inside an interval, and their labels.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Ticks {
    pub values: Vec<f64>,
    pub step: f64,
    format: TickFormat,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum TickFormat {
    /// Fixed point with this many decimals.
    Fixed(usize),
    /// Mantissa × 10^exponent with a common exponent for all ticks (that of the largest) and
    /// this many mantissa decimals, so labels line up: 0.5×10⁵, 1.0×10⁵, 1.5×10⁵.
    Scientific { exponent: i32, decimals: usize },
}

/// Fixed-point labels need more than this many decimals → scientific notation instead.
const MAX_FIXED_DECIMALS: i32 = 4;
/// Tick values at or above this magnitude are labelled in scientific notation.
const MAX_FIXED_MAGNITUDE: f64 = 1e5;

impl Ticks {
    /// About `target` (at least 1) round ticks covering `range`, which must have positive
    /// finite span.
    pub fn nice(range: Interval, target: usize) -> Self {
        let raw = range.span() / target.max(1) as f64;
        // Powers of ten are built from exact integers (exact up to 10^22) and divided, not
        // multiplied by an inexact 10^-n, so a step of 0.0005 is the double nearest 0.0005.
        let exponent = raw.log10().floor() as i32;
        let scale = |m: f64| {
            if exponent >= 0 {
                m * 10f64.powi(exponent)
            } else {
                m / 10f64.powi(-exponent)
            }
        };
        let normalized = raw / scale(1.0);
        let mantissa = if normalized < 1.5 {
            1.0
        } else if normalized < 3.0 {
            2.0
        } else if normalized < 7.0 {
            5.0
        } else {
            10.0
        };
        let step = scale(mantissa);
        let first = (range.lo / step).ceil();
        let last = (range.hi / step).floor();
        // Ticks are k·step for integer k, computed by multiplication (not accumulation) so
        // that 3 × 0.1 labels as 0.3 and zero is exactly zero. Rounding the step down to a
        // round mantissa shrinks it by at most 1.5× (1.5 → 1), so there are at most
        // 1.5 × target + 1 ticks; the cap only guards spans so small that the step underflows.
        let count = if step > 0.0 && step.is_finite() {
            (last - first + 1.0).clamp(0.0, 2.0 * target.max(1) as f64 + 1.0) as usize
        } else {
            0
        };
        let values: Vec<f64> = (0..count)
            .map(|k| (first + k as f64) * step)
            .map(|v| if v == 0.0 { 0.0 } else { v })
            .collect();
        // Decimals needed to show the step exactly (1, 2 or 5 × 10^e needs −e decimals).
        let step_exponent = step.log10().floor();
        let step_decimals = -step_exponent as i32;
        let max_abs = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let format = if step_decimals > MAX_FIXED_DECIMALS || max_abs >= MAX_FIXED_MAGNITUDE {
            let top = if max_abs > 0.0 {
                max_abs.log10().floor()
            } else {
                0.0
            };
            TickFormat::Scientific {
                exponent: top as i32,
                decimals: (top - step_exponent).max(0.0) as usize,
            }
        } else {
            TickFormat::Fixed(step_decimals.max(0) as usize)
        };
        Self {
            values,
            step,
            format,
        }
    }

    /// The label of tick value `v`.
    pub fn label(&self, v: f64) -> String {
        // A tick that is zero up to rounding must not print as "-0.00".
        let v = if v.abs() < 1e-9 * self.step { 0.0 } else { v };
        let text = match self.format {
            TickFormat::Fixed(d) => format!("{v:.d$}"),
            TickFormat::Scientific { .. } if v == 0.0 => "0".to_string(),
            TickFormat::Scientific { exponent, decimals } => {
                let power = 10f64.powi(exponent.abs());
                let mantissa = if exponent >= 0 { v / power } else { v * power };
                format!("{mantissa:.decimals$}×10{}", superscript(exponent))
            }
        };
        // Typeset minus (U+2212), as in print, rather than the shorter hyphen.
        text.replace('-', "\u{2212}")
    }
}

/// `n` in superscript digits, for instance ⁻⁶.
fn superscript(n: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let decimal = n.unsigned_abs().to_string();
    let digits = decimal
        .chars()
        .filter_map(|c| c.to_digit(10))
        .map(|d| DIGITS[d as usize]);
    (n < 0).then_some('⁻').into_iter().chain(digits).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn iv(lo: f64, hi: f64) -> Interval {
        Interval { lo, hi }
    }

    #[test]
    fn enclosing_and_union() {
        assert_eq!(Interval::enclosing([3.0, -1.0, 2.0]), Some(iv(-1.0, 3.0)));
        assert_eq!(Interval::enclosing(std::iter::empty()), None);
        assert_eq!(iv(0.0, 1.0).union(iv(-2.0, 0.5)), iv(-2.0, 1.0));
    }

    #[test]
    fn margin_is_five_percent_of_span_each_side() {
        // [0, 10] with 5 % → [−0.5, 10.5].
        assert_eq!(iv(0.0, 10.0).scaled(MARGIN), Some(iv(-0.5, 10.5)));
        assert_eq!(iv(0.0, 2.0).scaled(0.0), Some(iv(0.0, 2.0)));
    }

    #[test]
    fn constant_data_gets_a_range_centred_on_the_value() {
        // Constant 3 → 3 ± 0.3; constant 0 → ±1; constant −50 → −50 ± 5.
        let r = iv(3.0, 3.0).scaled(MARGIN).unwrap();
        assert!((r.lo - 2.7).abs() < 1e-12 && (r.hi - 3.3).abs() < 1e-12);
        assert_eq!(iv(0.0, 0.0).scaled(MARGIN), Some(iv(-1.0, 1.0)));
        assert_eq!(iv(-50.0, -50.0).scaled(MARGIN), Some(iv(-55.0, -45.0)));
        // A span of floating-point noise counts as constant.
        let r = iv(1.0, 1.0 + 1e-14).scaled(MARGIN).unwrap();
        assert!((r.span() - 0.2).abs() < 1e-12);
    }

    #[test]
    fn overflowing_span_is_refused() {
        assert_eq!(iv(-f64::MAX, f64::MAX).scaled(MARGIN), None);
    }

    #[test]
    fn widening_is_symmetric_and_never_shrinks() {
        assert_eq!(iv(0.0, 2.0).widened_to(4.0), iv(-1.0, 3.0));
        assert_eq!(iv(0.0, 2.0).widened_to(1.0), iv(0.0, 2.0));
    }

    #[test]
    fn ticks_are_round_and_inside() {
        // [0, 2] in about 5 steps: raw step 0.4 → normalised 4 → 5 × 0.1 = 0.5.
        let t = Ticks::nice(iv(0.0, 2.0), 5);
        assert_eq!(t.values, vec![0.0, 0.5, 1.0, 1.5, 2.0]);
        let labels: Vec<String> = t.values.iter().map(|&v| t.label(v)).collect();
        assert_eq!(labels, ["0.0", "0.5", "1.0", "1.5", "2.0"]);
        // [−0.33, 0.33] in about 4: raw 0.165 → 1.65 → 2 × 0.1 = 0.2; ticks −0.2, 0, 0.2.
        let t = Ticks::nice(iv(-0.33, 0.33), 4);
        assert_eq!(t.values, vec![-0.2, 0.0, 0.2]);
        assert_eq!(t.label(t.values[1]), "0.0");
        // [−1500, 1300] in about 5: raw 560 → 5.6 → 5 × 100 = 500.
        let t = Ticks::nice(iv(-1500.0, 1300.0), 5);
        assert_eq!(t.values, vec![-1500.0, -1000.0, -500.0, 0.0, 500.0, 1000.0]);
        assert_eq!(t.label(-1500.0), "\u{2212}1500");
        // Multiplying, not accumulating: 3 × 0.1 must label as 0.3.
        let t = Ticks::nice(iv(0.0, 0.5), 5);
        assert_eq!(t.label(t.values[3]), "0.3");
    }

    #[test]
    fn small_and_large_values_switch_to_scientific() {
        // Errors of a few mrad: step 0.0005 → 4 decimals, still fixed point.
        let t = Ticks::nice(iv(0.0, 0.003), 6);
        assert_eq!(t.step, 0.0005);
        assert_eq!(t.label(0.0025), "0.0025");
        // [0, 9e-6] in about 5: step 2e-6 needs 6 decimals → scientific; the largest tick,
        // 8e-6, has the step's exponent, so no mantissa decimals: 4e-6 prints as "4×10⁻⁶",
        // and zero as a plain "0".
        let t = Ticks::nice(iv(-0.9e-5, 0.9e-5), 9);
        assert_eq!(t.values.len(), 9);
        assert_eq!(t.label(4e-6), "4×10⁻⁶");
        assert_eq!(t.label(-4e-6), "\u{2212}4×10⁻⁶");
        assert_eq!(t.label(0.0), "0");
        // Magnitude 2e5 with step 1e5 → "2×10⁵".
        let t = Ticks::nice(iv(0.0, 5e5), 5);
        assert_eq!(t.label(2e5), "2×10⁵");
        // Largest tick 1.2e5, step 2e4 → one mantissa decimal, common exponent 5: 1.2e5 and
        // 4e4 print as "1.2×10⁵" and "0.4×10⁵".
        let t = Ticks::nice(iv(0.0, 1.3e5), 6);
        assert_eq!(t.step, 2e4);
        assert_eq!(t.label(1.2e5), "1.2×10⁵");
        assert_eq!(t.label(4e4), "0.4×10⁵");
        // Exponents of two digits.
        assert_eq!(superscript(-12), "⁻¹²");
        assert_eq!(superscript(10), "¹⁰");
    }
}
