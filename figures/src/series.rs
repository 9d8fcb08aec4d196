//! One line of a plot: sampled points, a legend label and a style.

use crate::error::{Axis, FigureError};
use crate::style::{Colour, Dash, LineStyle, Rgb};

/// A line through the points `(xs[i], ys[i])`, drawn in order.
///
/// The values are in whatever unit the axis labels of the panel name (the figure does no unit
/// conversion); both vectors must have the same, non-zero length and hold finite numbers,
/// which is checked when the figure is rendered. A single point is drawn as a dot.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Text in the legend; an empty label keeps the series out of the legend.
    pub label: String,
    /// Horizontal coordinates, in the unit of the x axis label.
    pub xs: Vec<f64>,
    /// Vertical coordinates, in the unit of the y axis label.
    pub ys: Vec<f64>,
    /// Colour and dash pattern.
    pub style: LineStyle,
}

impl Series {
    /// A solid, automatically coloured line through `(xs[i], ys[i])`.
    pub fn new(label: impl Into<String>, xs: impl Into<Vec<f64>>, ys: impl Into<Vec<f64>>) -> Self {
        Self {
            label: label.into(),
            xs: xs.into(),
            ys: ys.into(),
            style: LineStyle::default(),
        }
    }

    /// Draw in the fixed colour of 1-based joint `joint` (see [`crate::JOINT_PALETTE`]).
    pub fn joint(mut self, joint: usize) -> Self {
        self.style.colour = Colour::Joint(joint);
        self
    }

    /// Draw in an explicit sRGB colour.
    pub fn rgb(mut self, colour: Rgb) -> Self {
        self.style.colour = Colour::Rgb(colour);
        self
    }

    /// Draw dashed (the convention for a desired trajectory or a second model).
    pub fn dashed(mut self) -> Self {
        self.style.dash = Dash::Dashed;
        self
    }

    /// Set the whole style at once.
    pub fn styled(mut self, style: LineStyle) -> Self {
        self.style = style;
        self
    }

    /// Check lengths and finiteness; `panel` is the 1-based panel number for the error.
    pub(crate) fn validate(&self, panel: usize) -> Result<(), FigureError> {
        if self.xs.len() != self.ys.len() {
            return Err(FigureError::LengthMismatch {
                panel,
                series: self.label.clone(),
                xs: self.xs.len(),
                ys: self.ys.len(),
            });
        }
        if self.xs.is_empty() {
            return Err(FigureError::EmptySeries {
                panel,
                series: self.label.clone(),
            });
        }
        for (axis, values) in [(Axis::X, &self.xs), (Axis::Y, &self.ys)] {
            if let Some((index, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(FigureError::NonFinite {
                    panel,
                    series: self.label.clone(),
                    axis,
                    index,
                    value,
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builders_set_style() {
        let s = Series::new("q1 desired", [0.0, 1.0], [0.0, 0.1])
            .joint(1)
            .dashed();
        assert_eq!(s.style.colour, Colour::Joint(1));
        assert_eq!(s.style.dash, Dash::Dashed);
        assert_eq!(s.xs, vec![0.0, 1.0]);
    }

    #[test]
    fn validation_names_the_first_bad_value() {
        let s = Series::new("q", [0.0, 1.0, 2.0], [0.0, f64::NAN, f64::INFINITY]);
        match s.validate(2) {
            Err(FigureError::NonFinite {
                panel: 2,
                axis: Axis::Y,
                index: 1,
                value,
                ..
            }) => assert!(value.is_nan()),
            other => panic!("expected NonFinite, got {other:?}"),
        }
        let s = Series::new("q", [0.0, f64::NEG_INFINITY], [0.0, 1.0]);
        assert!(matches!(
            s.validate(1),
            Err(FigureError::NonFinite {
                axis: Axis::X,
                index: 1,
                ..
            })
        ));
    }

    #[test]
    fn validation_rejects_mismatched_and_empty() {
        let s = Series::new("q", [0.0, 1.0], [0.0]);
        assert!(matches!(
            s.validate(1),
            Err(FigureError::LengthMismatch { xs: 2, ys: 1, .. })
        ));
        let s = Series::new("q", Vec::new(), Vec::new());
        assert!(matches!(
            s.validate(1),
            Err(FigureError::EmptySeries { .. })
        ));
        assert!(Series::new("q", [0.0], [5.0]).validate(1).is_ok());
    }
}
