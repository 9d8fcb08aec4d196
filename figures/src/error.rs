//! Why a figure could not be produced.

use std::fmt;
use std::path::PathBuf;

/// Which coordinate of a data point is meant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// The horizontal coordinate (`xs` of a series).
    X,
    /// The vertical coordinate (`ys` of a series).
    Y,
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Axis::X => "x",
            Axis::Y => "y",
        })
    }
}

/// Everything that can go wrong between a figure description and a PNG file.
///
/// Every problem with the input data is detected before anything is drawn or written, so a
/// failed call never leaves a partial or misleading picture behind.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// The PNG could not be written to `path`.
    #[error("cannot write figure to {}: {source}", path.display())]
    Io {
        /// The output path that was asked for.
        path: PathBuf,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
    /// The figure has no panel to draw.
    #[error("figure \"{figure}\" has no panels")]
    NoPanels {
        /// The figure's title.
        figure: String,
    },
    /// A panel has no series to draw.
    #[error("panel {panel} of figure \"{figure}\" has no series")]
    EmptyPanel {
        /// The figure's title.
        figure: String,
        /// 1-based panel number, counted from the top.
        panel: usize,
    },
    /// An axis has no description; a reader cannot trust an axis without quantity and unit.
    #[error("the {axis} axis of panel {panel} of figure \"{figure}\" has no label")]
    MissingAxisLabel {
        /// The figure's title.
        figure: String,
        /// 1-based panel number, counted from the top.
        panel: usize,
        /// Which axis lacks its label.
        axis: Axis,
    },
    /// A series has no points.
    #[error("series \"{series}\" in panel {panel} has no points")]
    EmptySeries {
        /// 1-based panel number, counted from the top.
        panel: usize,
        /// The series' legend label.
        series: String,
    },
    /// A series has a different number of x and y values.
    #[error("series \"{series}\" in panel {panel} has {xs} x values but {ys} y values")]
    LengthMismatch {
        /// 1-based panel number, counted from the top.
        panel: usize,
        /// The series' legend label.
        series: String,
        /// Number of x values.
        xs: usize,
        /// Number of y values.
        ys: usize,
    },
    /// A data value is NaN or infinite.
    #[error(
        "series \"{series}\" in panel {panel}: {axis} value at index {index} is {value}, not a finite number"
    )]
    NonFinite {
        /// 1-based panel number, counted from the top.
        panel: usize,
        /// The series' legend label.
        series: String,
        /// Which coordinate is bad.
        axis: Axis,
        /// 0-based index of the bad point within the series.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The data extent on an axis is finite but its width overflows `f64`, so no scale can map it.
    #[error("the {axis} data of panel {panel} span [{min}, {max}], too wide to scale")]
    RangeOverflow {
        /// 1-based panel number, counted from the top.
        panel: usize,
        /// Which axis overflows.
        axis: Axis,
        /// Smallest data value on that axis.
        min: f64,
        /// Largest data value on that axis.
        max: f64,
    },
    /// A series asks for the colour of joint 0 (joints are numbered from 1).
    #[error(
        "series \"{series}\" in panel {panel} asks for joint {joint}; joints are numbered from 1"
    )]
    UnknownJoint {
        /// 1-based panel number, counted from the top.
        panel: usize,
        /// The series' legend label.
        series: String,
        /// The joint number that was asked for.
        joint: usize,
    },
    /// The requested image size cannot hold a legible figure (too small for the text and
    /// panels, or beyond the renderer's size limit).
    #[error("a {width}×{height} px image does not work: {reason}")]
    CanvasSize {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
        /// What does not fit, or which limit is exceeded.
        reason: String,
    },
    /// The bundled font could not be registered with the renderer.
    #[error("the bundled font could not be loaded")]
    Font,
    /// The renderer failed while drawing.
    #[error("drawing the figure failed: {0}")]
    Drawing(String),
    /// The rendered pixels could not be encoded as PNG.
    #[error("encoding the figure as PNG failed: {0}")]
    Encoding(#[source] image::ImageError),
}
