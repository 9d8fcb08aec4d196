//! PNG figures for fishdyn, in the style of the thesis's plots.
//!
//! Two kinds of figure:
//! - [`Figure`]: one or more [`Panel`]s stacked over a shared x axis (usually time), for
//!   instance the four joint angles of a tracking run one above the other, or model A's joint
//!   torques above model B's. Desired trajectories are conventionally [`Series::dashed`], actual
//!   ones solid.
//! - [`ShapePlot`]: curves of y against x with equal axis scales, for instance the spine and
//!   tail at ten instants of one swimming period (thesis Fig. 2-2).
//!
//! Every joint keeps its colour across all figures ([`JOINT_PALETTE`]). Axis labels must name
//! quantity and unit ("time (s)", "torque (N·m)"); the data are plotted in whatever unit the
//! labels state. Axis ranges are chosen from the data with a 5 % margin, constant data get a
//! range centred on the value, and NaN or infinite data are refused with
//! [`FigureError::NonFinite`] rather than drawn.
//!
//! Rendering is pure Rust (plotters' bitmap backend, PNG through the `image` crate) with the
//! DejaVu Sans font compiled in, so no system font or C library is involved.
//!
//! ```
//! use figures::{Figure, Panel, Series};
//! let t: Vec<f64> = (0..=200).map(|k| k as f64 * 0.01).collect();
//! let desired: Vec<f64> = t.iter().map(|&t| 0.2 * (std::f64::consts::TAU * t).sin()).collect();
//! let figure = Figure::new("Joint 1 tracking", "time (s)").with(
//!     Panel::new("angle (rad)")
//!         .with(Series::new("desired", t.clone(), desired.clone()).joint(1).dashed())
//!         .with(Series::new("actual", t, desired).joint(1)),
//! );
//! let png = figure.render_png(800, 400)?;
//! assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
//! # Ok::<(), figures::FigureError>(())
//! ```

mod axis;
mod background;
mod error;
mod figure;
mod render;
mod series;
mod shape;
mod style;

pub use background::rendering_in_background;
pub use error::{Axis, FigureError};
pub use figure::{Figure, Panel};
pub use series::Series;
pub use shape::{Aspect, ShapePlot};
pub use style::{Colour, Dash, JOINT_PALETTE, LineStyle, Rgb, joint_colour, sequence_colour};
