//! Time-history figures: one or more panels stacked over a shared x axis.

use std::path::Path;

use crate::axis::{Interval, MARGIN};
use crate::error::{Axis, FigureError};
use crate::render::{self, Aspect, Line, PanelPlot, Plot};
use crate::series::Series;
use crate::style::{Colour, JOINT_PALETTE, Rgb, joint_colour};

/// One subplot of a [`Figure`]: a y axis with its label and the lines drawn against it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Panel {
    /// Optional caption above the panel, such as "joint 1" or "model A"; empty for none.
    pub title: String,
    /// The y axis label, quantity and unit, for instance "torque (N·m)". Must not be empty.
    pub y_label: String,
    /// The lines of this panel, drawn in order (later ones on top).
    pub series: Vec<Series>,
    /// A fixed y range `[lo, hi]` in the panel's unit (the axis of a figure being reproduced),
    /// or `None` for the data's range plus 5 % margin. Data outside a fixed range is clipped.
    pub y_range: Option<(f64, f64)>,
}

impl Panel {
    /// An empty panel whose y axis is labelled `y_label` (quantity and unit).
    pub fn new(y_label: impl Into<String>) -> Self {
        Self {
            title: String::new(),
            y_label: y_label.into(),
            series: Vec::new(),
            y_range: None,
        }
    }

    /// Fix the y axis to `[lo, hi]` (in the panel's unit), as a reproduced figure's axis is.
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }

    /// Give the panel a caption, drawn above its top left corner.
    pub fn titled(mut self, title: impl Into<String>) -> Self {
        self.title = title.into();
        self
    }

    /// Add a line.
    pub fn with(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Add a line in place.
    pub fn push(&mut self, series: Series) {
        self.series.push(series);
    }
}

/// A figure of stacked panels sharing one x axis (typically time), like the thesis's plots of
/// four joints one above the other, or model A's torques above model B's.
///
/// Every panel spans the same x range (the union of all series' x values, without margin, so
/// a simulation from 0 s to 2 s fills the width exactly); only the bottom panel carries x tick
/// labels and the x axis label. Each panel's y range is its own data range plus 5 % margin.
/// Each panel's legend sits to the right of it, outside the data.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Figure {
    /// The title above all panels; empty for none.
    pub title: String,
    /// The shared x axis label, quantity and unit, for instance "time (s)". Must not be empty.
    pub x_label: String,
    /// The panels, from top to bottom.
    pub panels: Vec<Panel>,
}

impl Figure {
    /// A figure without panels, titled `title`, whose shared x axis is labelled `x_label`.
    pub fn new(title: impl Into<String>, x_label: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            panels: Vec::new(),
        }
    }

    /// Add a panel below the existing ones.
    pub fn with(mut self, panel: Panel) -> Self {
        self.panels.push(panel);
        self
    }

    /// Add a panel below the existing ones, in place.
    pub fn push(&mut self, panel: Panel) {
        self.panels.push(panel);
    }

    /// The figure as PNG file contents, `width` × `height` pixels.
    ///
    /// Fails, without drawing anything, on bad data (see [`FigureError`]) or on a size too
    /// small to lay the panels out legibly.
    pub fn render_png(&self, width: u32, height: u32) -> Result<Vec<u8>, FigureError> {
        render::render_png(&self.plot()?, width, height)
    }

    /// Render the figure and write it as a PNG file at `path` (the directory must exist).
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
        if self.panels.is_empty() {
            return Err(FigureError::NoPanels {
                figure: self.title.clone(),
            });
        }
        let mut x_extent: Option<Interval> = None;
        let mut panels = Vec::with_capacity(self.panels.len());
        for (i, panel) in self.panels.iter().enumerate() {
            let number = i + 1;
            if panel.series.is_empty() {
                return Err(FigureError::EmptyPanel {
                    figure: self.title.clone(),
                    panel: number,
                });
            }
            for (axis, label) in [(Axis::X, &self.x_label), (Axis::Y, &panel.y_label)] {
                if label.trim().is_empty() {
                    return Err(FigureError::MissingAxisLabel {
                        figure: self.title.clone(),
                        panel: number,
                        axis,
                    });
                }
            }
            for s in &panel.series {
                s.validate(number)?;
            }
            let colours = palette_colours(&panel.series, number)?;
            let xs = extent(panel.series.iter().flat_map(|s| s.xs.iter().copied()));
            let ys = extent(panel.series.iter().flat_map(|s| s.ys.iter().copied()));
            x_extent = Some(x_extent.map_or(xs, |e| e.union(xs)));
            let y = match panel.y_range {
                Some((lo, hi)) if lo.is_finite() && hi.is_finite() && lo < hi => {
                    Interval { lo, hi }
                }
                Some((lo, hi)) => {
                    return Err(FigureError::RangeOverflow {
                        panel: number,
                        axis: Axis::Y,
                        min: lo,
                        max: hi,
                    });
                }
                None => ys.scaled(MARGIN).ok_or(FigureError::RangeOverflow {
                    panel: number,
                    axis: Axis::Y,
                    min: ys.lo,
                    max: ys.hi,
                })?,
            };
            panels.push(PanelPlot {
                title: &panel.title,
                y_label: &panel.y_label,
                y,
                lines: lines(&panel.series, &colours),
            });
        }
        // Non-empty panels guarantee an extent.
        let xs = x_extent.ok_or(FigureError::NoPanels {
            figure: self.title.clone(),
        })?;
        let x = xs.scaled(0.0).ok_or(FigureError::RangeOverflow {
            panel: self.panels.len(),
            axis: Axis::X,
            min: xs.lo,
            max: xs.hi,
        })?;
        Ok(Plot {
            title: &self.title,
            x_label: &self.x_label,
            x,
            panels,
            aspect: Aspect::Free,
        })
    }
}

/// Smallest interval holding all (validated, so finite and non-empty) values.
pub(crate) fn extent(values: impl IntoIterator<Item = f64>) -> Interval {
    Interval::enclosing(values).unwrap_or(Interval { lo: 0.0, hi: 0.0 })
}

/// The colour of each series of a time-history panel: explicit ones as given, automatic ones
/// taking joint 1, 2, … colours in order.
fn palette_colours(series: &[Series], panel: usize) -> Result<Vec<Rgb>, FigureError> {
    let mut next_auto = 0;
    series
        .iter()
        .map(|s| {
            Ok(fixed_colour(s, panel)?.unwrap_or_else(|| {
                next_auto += 1;
                JOINT_PALETTE[(next_auto - 1) % JOINT_PALETTE.len()]
            }))
        })
        .collect()
}

/// The colour a series asks for by joint number or RGB value; `None` when it is automatic.
pub(crate) fn fixed_colour(series: &Series, panel: usize) -> Result<Option<Rgb>, FigureError> {
    match series.style.colour {
        Colour::Auto => Ok(None),
        Colour::Joint(joint) => {
            joint_colour(joint)
                .map(Some)
                .ok_or_else(|| FigureError::UnknownJoint {
                    panel,
                    series: series.label.clone(),
                    joint,
                })
        }
        Colour::Rgb(rgb) => Ok(Some(rgb)),
    }
}

/// The drawable lines of a panel, given each series' resolved colour.
pub(crate) fn lines<'a>(series: &'a [Series], colours: &[Rgb]) -> Vec<Line<'a>> {
    series
        .iter()
        .zip(colours)
        .map(|(s, &colour)| Line {
            label: &s.label,
            xs: &s.xs,
            ys: &s.ys,
            colour,
            dash: s.style.dash,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp() -> Series {
        Series::new("q", [0.0, 1.0, 2.0], [0.0, 1.0, 4.0])
    }

    #[test]
    fn x_range_is_shared_and_unpadded_y_range_is_per_panel_and_padded() {
        let fig = Figure::new("f", "time (s)")
            .with(Panel::new("a (rad)").with(ramp()))
            .with(Panel::new("b (rad)").with(Series::new("r", [0.5, 3.0], [-1.0, 1.0])));
        let plot = fig.plot().unwrap();
        // x: union of [0, 2] and [0.5, 3], no margin.
        assert_eq!(plot.x, Interval { lo: 0.0, hi: 3.0 });
        // y of panel 1: [0, 4] ± 0.2; panel 2: [−1, 1] ± 0.1.
        assert_eq!(plot.panels[0].y, Interval { lo: -0.2, hi: 4.2 });
        assert_eq!(plot.panels[1].y, Interval { lo: -1.1, hi: 1.1 });
    }

    #[test]
    fn automatic_colours_follow_the_joint_palette_and_explicit_ones_are_kept() {
        let panel = Panel::new("q (rad)")
            .with(ramp())
            .with(ramp().joint(4))
            .with(ramp())
            .with(ramp().rgb(Rgb(1, 2, 3)));
        let colours = palette_colours(&panel.series, 1).unwrap();
        assert_eq!(
            colours,
            vec![
                JOINT_PALETTE[0],
                JOINT_PALETTE[3],
                JOINT_PALETTE[1],
                Rgb(1, 2, 3)
            ]
        );
    }

    #[test]
    fn bad_descriptions_are_refused() {
        let fig = Figure::new("f", "time (s)");
        assert!(matches!(fig.plot(), Err(FigureError::NoPanels { .. })));

        let fig = Figure::new("f", "time (s)").with(Panel::new("q (rad)"));
        assert!(matches!(
            fig.plot(),
            Err(FigureError::EmptyPanel { panel: 1, .. })
        ));

        let fig = Figure::new("f", " ").with(Panel::new("q (rad)").with(ramp()));
        assert!(matches!(
            fig.plot(),
            Err(FigureError::MissingAxisLabel { axis: Axis::X, .. })
        ));

        let fig = Figure::new("f", "t (s)")
            .with(Panel::new("q (rad)").with(ramp()))
            .with(Panel::new("").with(ramp()));
        assert!(matches!(
            fig.plot(),
            Err(FigureError::MissingAxisLabel {
                axis: Axis::Y,
                panel: 2,
                ..
            })
        ));

        let joint = 0;
        let fig = Figure::new("f", "t (s)").with(Panel::new("q (rad)").with(ramp().joint(joint)));
        assert!(matches!(
            fig.plot(),
            Err(FigureError::UnknownJoint { joint: j, .. }) if j == joint
        ));

        // A long chain's panel: the automatic colours wrap around the palette.
        let mut panel = Panel::new("q (rad)");
        for _ in 0..20 {
            panel.push(ramp());
        }
        let fig = Figure::new("f", "t (s)").with(panel);
        let plot = fig.plot().unwrap();
        let colours: Vec<Rgb> = plot.panels[0].lines.iter().map(|l| l.colour).collect();
        assert_eq!(colours.len(), 20);
        for (i, c) in colours.iter().enumerate() {
            assert_eq!(*c, JOINT_PALETTE[i % JOINT_PALETTE.len()], "series {i}");
        }
        // Series 17 is the second time round: joint 1's colour again.
        assert_eq!(colours[16], colours[0]);
        assert_ne!(colours[15], colours[0]);

        let fig = Figure::new("f", "t (s)").with(Panel::new("q (rad)").with(Series::new(
            "huge",
            [0.0, 1.0],
            [-f64::MAX, f64::MAX],
        )));
        assert!(matches!(
            fig.plot(),
            Err(FigureError::RangeOverflow { axis: Axis::Y, .. })
        ));
    }
}
