//! x–y shape plots: curves of y against x in one plane, such as the spine and tail of the
//! vehicle at several instants of a swimming period (thesis Fig. 2-2).

use std::path::Path;

use crate::axis::MARGIN;
use crate::error::{Axis, FigureError};
use crate::figure::{extent, fixed_colour, lines};
pub use crate::render::Aspect;
use crate::render::{self, PanelPlot, Plot};
use crate::series::Series;
use crate::style::{Colour, sequence_colour};

/// A single x–y plot of curves, by default with equal scales on both axes so that shapes are
/// shown undistorted (one metre is as long across as it is up).
///
/// Both axes span the data plus 5 % margin; with [`Aspect::Equal`] the axis with less data per
/// pixel is then widened about its centre until both scales agree. Automatically coloured
/// series are taken as an ordered sequence (instant 1, 2, …) and coloured from dark purple to
/// green along the viridis map.
#[derive(Clone, Debug, PartialEq)]
pub struct ShapePlot {
    /// The title above the plot; empty for none.
    pub title: String,
    /// The x axis label, quantity and unit, for instance "x (m)". Must not be empty.
    pub x_label: String,
    /// The y axis label, quantity and unit, for instance "y (m)". Must not be empty.
    pub y_label: String,
    /// The curves, drawn in order (later ones on top).
    pub series: Vec<Series>,
    /// Whether the two axes share one scale.
    pub aspect: Aspect,
}

impl ShapePlot {
    /// An empty equal-aspect plot with the given title and axis labels.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            aspect: Aspect::Equal,
        }
    }

    /// Add a curve.
    pub fn with(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Add a curve in place.
    pub fn push(&mut self, series: Series) {
        self.series.push(series);
    }

    /// Choose whether the axes share one scale.
    pub fn aspect(mut self, aspect: Aspect) -> Self {
        self.aspect = aspect;
        self
    }

    /// The plot as PNG file contents, `width` × `height` pixels.
    ///
    /// Fails, without drawing anything, on bad data (see [`FigureError`]) or on a size too
    /// small to lay the plot out legibly.
    pub fn render_png(&self, width: u32, height: u32) -> Result<Vec<u8>, FigureError> {
        render::render_png(&self.plot()?, width, height)
    }

    /// Render the plot and write it as a PNG file at `path` (the directory must exist).
    ///
    /// Nothing is written unless rendering succeeds; an IO failure names `path`. Bad data
    /// are refused at once; inside [`crate::rendering_in_background`] the drawing and the
    /// writing are left to a background thread, and their errors are returned by that call.
    pub fn save_png(
        &self,
        path: impl AsRef<Path>,
        width: u32,
        height: u32,
    ) -> Result<(), FigureError> {
        // The data are checked here, where the figure is made; the drawing may be left to a
        // background thread (`rendering_in_background`).
        self.plot()?;
        let (figure, path) = (self.clone(), path.as_ref().to_path_buf());
        crate::background::run_or_queue(move || {
            render::write_file(&path, &figure.render_png(width, height)?)
        })
    }

    /// Validate the description and resolve colours and ranges.
    pub(crate) fn plot(&self) -> Result<Plot<'_>, FigureError> {
        const PANEL: usize = 1;
        if self.series.is_empty() {
            return Err(FigureError::EmptyPanel {
                figure: self.title.clone(),
                panel: PANEL,
            });
        }
        for (axis, label) in [(Axis::X, &self.x_label), (Axis::Y, &self.y_label)] {
            if label.trim().is_empty() {
                return Err(FigureError::MissingAxisLabel {
                    figure: self.title.clone(),
                    panel: PANEL,
                    axis,
                });
            }
        }
        for s in &self.series {
            s.validate(PANEL)?;
        }
        let auto = self
            .series
            .iter()
            .filter(|s| s.style.colour == Colour::Auto)
            .count();
        let mut next_auto = 0;
        let colours = self
            .series
            .iter()
            .map(|s| {
                Ok(fixed_colour(s, PANEL)?.unwrap_or_else(|| {
                    next_auto += 1;
                    sequence_colour(next_auto - 1, auto)
                }))
            })
            .collect::<Result<Vec<_>, FigureError>>()?;
        let scaled = |axis: Axis| {
            let data = extent(self.series.iter().flat_map(|s| match axis {
                Axis::X => s.xs.iter().copied(),
                Axis::Y => s.ys.iter().copied(),
            }));
            data.scaled(MARGIN).ok_or(FigureError::RangeOverflow {
                panel: PANEL,
                axis,
                min: data.lo,
                max: data.hi,
            })
        };
        Ok(Plot {
            title: &self.title,
            x_label: &self.x_label,
            x: scaled(Axis::X)?,
            panels: vec![PanelPlot {
                title: "",
                y_label: &self.y_label,
                y: scaled(Axis::Y)?,
                lines: lines(&self.series, &colours),
            }],
            aspect: self.aspect,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::axis::Interval;
    use crate::style::Rgb;

    #[test]
    fn both_axes_are_padded_and_automatic_colours_are_ordered() {
        let plot = ShapePlot::new("s", "x (m)", "y (m)")
            .with(Series::new("t = 0", [0.0, 1.0], [0.0, 0.1]))
            .with(Series::new("t = T/2", [0.0, 1.0], [0.0, -0.1]).rgb(Rgb(0, 0, 0)))
            .with(Series::new("t = T", [0.0, 1.0], [0.0, 0.1]));
        let p = plot.plot().unwrap();
        // x: [0, 1] ± 0.05; y: [−0.1, 0.1] ± 0.01.
        assert_eq!(
            p.x,
            Interval {
                lo: -0.05,
                hi: 1.05
            }
        );
        let y = p.panels[0].y;
        assert!((y.lo + 0.11).abs() < 1e-15 && (y.hi - 0.11).abs() < 1e-15);
        let colours: Vec<Rgb> = p.panels[0].lines.iter().map(|l| l.colour).collect();
        // Two automatic series: first and last of a 2-long sequence; the explicit one kept.
        assert_eq!(
            colours,
            vec![sequence_colour(0, 2), Rgb(0, 0, 0), sequence_colour(1, 2)]
        );
        assert_eq!(p.aspect, Aspect::Equal);
    }

    #[test]
    fn empty_and_unlabelled_plots_are_refused() {
        let plot = ShapePlot::new("s", "x (m)", "y (m)");
        assert!(matches!(plot.plot(), Err(FigureError::EmptyPanel { .. })));
        let plot = ShapePlot::new("s", "x (m)", "").with(Series::new("a", [0.0], [0.0]));
        assert!(matches!(
            plot.plot(),
            Err(FigureError::MissingAxisLabel { axis: Axis::Y, .. })
        ));
    }
}
