//! Rasterisation: page layout, axes, lines and legends drawn with plotters into an RGB buffer,
//! then PNG encoding. Text uses the bundled DejaVu Sans, so no system font or library is needed.

use std::path::Path;
#[cfg(test)]
use std::path::PathBuf;
use std::sync::OnceLock;

use image::ImageEncoder;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::axis::{Interval, Ticks};
use crate::error::FigureError;
use crate::style::{Dash, Rgb};

/// Whether the two axes of a plot share one scale.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Aspect {
    /// One data unit is the same number of pixels on both axes: shapes are undistorted.
    #[default]
    Equal,
    /// Each axis is scaled to fill the plot on its own.
    Free,
}

/// A resolved line: data, colour and dash, ready to draw.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Line<'a> {
    pub label: &'a str,
    pub xs: &'a [f64],
    pub ys: &'a [f64],
    pub colour: Rgb,
    pub dash: Dash,
}

/// A resolved panel: y axis and lines.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PanelPlot<'a> {
    pub title: &'a str,
    pub y_label: &'a str,
    pub y: Interval,
    pub lines: Vec<Line<'a>>,
}

/// A validated figure: shared x axis, panels top to bottom, axis ranges with margins applied.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Plot<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub x: Interval,
    pub panels: Vec<PanelPlot<'a>>,
    pub aspect: Aspect,
}

/// The font family name under which the bundled font is registered with plotters.
const FAMILY: &str = "sans-serif";
/// DejaVu Sans 2.37 (see fonts/LICENSE).
static FONT: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// Register the bundled font once per process.
fn ensure_font() -> Result<(), FigureError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED
        .get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    if ok { Ok(()) } else { Err(FigureError::Font) }
}

/// Largest accepted image side: 8192 px is 27 inches at 300 dpi, beyond any printed figure.
const MAX_SIDE: u32 = 8192;
/// Smallest accepted image side: below this no axis can carry legible labels.
const MIN_SIDE: u32 = 200;

/// Budget of rendered pixels for supersampling. Plotters' bitmap backend draws lines without
/// anti-aliasing; drawing at `k` times the size and averaging `k × k` blocks smooths lines
/// and text. `k` is 2 (5 grey levels per edge pixel) while `4 w h` stays within this budget
/// (about 3160 × 3160 output), else 1; 40 Mpx is a 120 MB RGB buffer. (`k` = 3 looks
/// barely smoother at report sizes and costs 2.25 times the pixels: it doubled the report's
/// run time.)
const SUPERSAMPLED_PIXELS: u64 = 40_000_000;

/// Supersampling factor for a `width` × `height` output.
fn supersampling(width: u32, height: u32) -> u32 {
    let pixels = u64::from(width) * u64::from(height);
    [2u32]
        .into_iter()
        .find(|&k| u64::from(k * k) * pixels <= SUPERSAMPLED_PIXELS)
        .unwrap_or(1)
}

/// Sizes in rendered pixels, scaled with the output width so that a figure looks the same at
/// any resolution (1000 px wide gives 14 px tick labels, as matplotlib's 10-point text at
/// 100 dpi) and multiplied by the supersampling factor.
struct Metrics {
    /// Supersampling factor: rendered pixels per output pixel along each axis.
    ss: i32,
    title: f64,
    label: f64,
    tick: f64,
    legend: f64,
    caption: f64,
    /// Line width of data series.
    stroke: u32,
    /// Length of tick marks.
    tick_len: i32,
    /// General spacing unit.
    pad: i32,
    /// Dash and gap lengths of dashed lines.
    dash: i32,
    gap: i32,
    /// Length of a legend swatch.
    swatch: i32,
}

impl Metrics {
    fn new(width: u32, ss: u32) -> Self {
        let s = (f64::from(width) / 1000.0).clamp(0.8, 4.0) * f64::from(ss);
        let px = |v: f64| (v * s).round().max(1.0) as i32;
        Self {
            ss: ss as i32,

            title: 20.0 * s,
            label: 16.0 * s,
            tick: 14.0 * s,
            legend: 14.0 * s,
            caption: 15.0 * s,
            stroke: px(2.0) as u32,
            tick_len: px(5.0),
            pad: px(8.0),
            dash: px(9.0),
            gap: px(5.0),
            swatch: px(34.0),
        }
    }
}

/// Pixel rectangle `[left, left + width) × [top, top + height)`.
#[derive(Clone, Copy, Debug)]
struct Rect {
    left: i32,
    top: i32,
    width: i32,
    height: i32,
}

/// Where everything goes, in pixels.
struct Layout {
    title_centre: (i32, i32),
    /// Left edge of the y label area (tick labels and rotated axis label).
    outer_left: i32,
    /// The plotting rectangle of each panel.
    plots: Vec<Rect>,
    /// Height reserved above each plot for its caption.
    caption_h: i32,
    /// Left edge of the legend column.
    legend_left: i32,
    /// Axis ranges after aspect correction, and their ticks.
    x: Interval,
    x_ticks: Ticks,
    ys: Vec<Interval>,
    y_ticks: Vec<Ticks>,
}

type Area<'b> = DrawingArea<BitMapBackend<'b>, Shift>;

fn draw_err(e: impl std::fmt::Display) -> FigureError {
    FigureError::Drawing(e.to_string())
}

fn text_style(size: f64) -> TextStyle<'static> {
    TextStyle::from((FAMILY, size).into_font()).color(&BLACK)
}

fn colour(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// Render a validated plot into PNG bytes.
pub(crate) fn render_png(plot: &Plot<'_>, width: u32, height: u32) -> Result<Vec<u8>, FigureError> {
    let size_error = |reason: String| FigureError::CanvasSize {
        width,
        height,
        reason,
    };
    if width < MIN_SIDE || height < MIN_SIDE || width > MAX_SIDE || height > MAX_SIDE {
        return Err(size_error(format!(
            "each side must be between {MIN_SIDE} and {MAX_SIDE} px"
        )));
    }
    ensure_font()?;
    let ss = supersampling(width, height);
    let (rw, rh) = (width * ss, height * ss);
    // At most 40 Mpx or 8192² = 67 Mpx (k = 1), so 3 bytes each fit in usize even on 32 bits.
    let mut buffer = vec![255u8; 3 * rw as usize * rh as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (rw, rh)).into_drawing_area();
        let metrics = Metrics::new(width, ss);
        let layout = layout(&root, plot, &metrics, rw, rh).map_err(size_error)?;
        draw(&root, plot, &metrics, &layout)?;
        root.present().map_err(draw_err)?;
    }
    let pixels = downsample(&buffer, width, height, ss);
    let mut png = Vec::new();
    // Default compression with adaptive filtering: the supersampled, anti-aliased lines of
    // dense signals (sensor noise) defeat the fast setting, which made such figures 3–4 times
    // larger; figures are embedded in the self-contained report, so size matters more here
    // than the few milliseconds per figure it costs.
    PngEncoder::new_with_quality(&mut png, CompressionType::Default, FilterType::Adaptive)
        .write_image(&pixels, width, height, image::ColorType::Rgb8)
        .map_err(FigureError::Encoding)?;
    Ok(png)
}

/// Average each `ss × ss` block of an RGB image `ss · width` × `ss · height` into one pixel.
fn downsample(rendered: &[u8], width: u32, height: u32, ss: u32) -> Vec<u8> {
    if ss == 1 {
        return rendered.to_vec();
    }
    let (w, k) = (width as usize, ss as usize);
    let n = ss * ss;
    // The rounded mean (s + n/2) / n of every possible block sum s (≤ 255 n, so each fits a
    // byte): a table look-up per byte instead of an integer division, which took half of a
    // figure's drawing time.
    let mean: Vec<u8> = (0..=255 * n).map(|s| ((s + n / 2) / n) as u8).collect();
    let mut out = vec![0u8; 3 * w * height as usize];
    // Channel sums of one output row, accumulated over its `k` rendered rows in memory order.
    let mut sums = vec![0u32; 3 * w];
    for (out_row, rows) in out
        .chunks_exact_mut(3 * w)
        .zip(rendered.chunks_exact(3 * w * k * k))
    {
        sums.fill(0);
        for rendered_row in rows.chunks_exact(3 * w * k) {
            for (block, sum) in rendered_row
                .chunks_exact(3 * k)
                .zip(sums.chunks_exact_mut(3))
            {
                for pixel in block.chunks_exact(3) {
                    sum[0] += u32::from(pixel[0]);
                    sum[1] += u32::from(pixel[1]);
                    sum[2] += u32::from(pixel[2]);
                }
            }
        }
        for (o, &sum) in out_row.iter_mut().zip(&sums) {
            *o = mean[sum as usize];
        }
    }
    out
}

/// Write PNG bytes to `path`, naming the path on failure.
pub(crate) fn write_file(path: &Path, png: &[u8]) -> Result<(), FigureError> {
    std::fs::write(path, png).map_err(|source| FigureError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Width in pixels of `text` in `style` (0 for empty text or if the font cannot measure it).
fn text_width(root: &Area<'_>, text: &str, style: &TextStyle<'_>) -> i32 {
    if text.is_empty() {
        return 0;
    }
    root.estimate_text_size(text, style)
        .map(|(w, _)| w as i32)
        .unwrap_or(0)
}

/// Lay the figure out; `Err` says what does not fit.
fn layout(
    root: &Area<'_>,
    plot: &Plot<'_>,
    m: &Metrics,
    width: u32,
    height: u32,
) -> Result<Layout, String> {
    let (w, h) = (width as i32, height as i32);
    let n = plot.panels.len() as i32;
    let pad = m.pad;
    let tick_h = m.tick.ceil() as i32;
    let label_h = m.label.ceil() as i32;

    // Plot sizes and positions are whole output pixels (multiples of the supersampling
    // factor), so one-output-pixel frames and grid lines fill whole blocks and stay crisp.
    let snap = |v: i32| v / m.ss * m.ss;

    // Vertical: title, then per panel caption + plot + x label area; the bottom x label area
    // holds tick labels (two tick lengths below the axis) and the axis label.
    let title_h = if plot.title.is_empty() {
        pad
    } else {
        (m.title * 2.0).ceil() as i32
    };
    let caption_h = if plot.panels.iter().any(|p| !p.title.is_empty()) {
        (m.caption * 1.6).ceil() as i32
    } else {
        pad
    };
    let inner_x_area = m.tick_len + pad;
    let bottom_x_area = 2 * m.tick_len + tick_h + pad + label_h + pad;
    let available = h - title_h - pad - n * caption_h - (n - 1) * inner_x_area - bottom_x_area;
    let plot_h = snap(available / n);
    let min_plot_h = (4.0 * m.tick) as i32;
    if plot_h < min_plot_h {
        return Err(format!(
            "{n} panel(s) leave {} px of plot height each; at least {} px are needed",
            plot_h / m.ss,
            min_plot_h / m.ss
        ));
    }
    let mut plots_top = Vec::with_capacity(n as usize);
    let mut x_areas = Vec::with_capacity(n as usize);
    let mut top = snap(title_h);
    for i in 0..n {
        top = snap(top + caption_h);
        plots_top.push(top);
        let x_area = if i == n - 1 {
            bottom_x_area
        } else {
            inner_x_area
        };
        x_areas.push(x_area);
        top += plot_h + x_area;
    }

    // Horizontal: y label area, plot, legend column.
    let legend_style = text_style(m.legend);
    let legend_text = plot
        .panels
        .iter()
        .flat_map(|p| p.lines.iter())
        .map(|l| text_width(root, l.label, &legend_style))
        .max()
        .unwrap_or(0);
    let legend_w = if legend_text > 0 {
        2 * pad + m.swatch + pad + legend_text + pad
    } else {
        0
    };
    let tick_style = text_style(m.tick);
    let outer_left = pad;
    let right_margin = 2 * pad;
    let y_target = ((plot_h as f64 / (3.0 * m.tick)) as usize).clamp(2, 8);

    // The y tick labels' width sets the plot width, which (with equal aspect) sets the ranges,
    // which set the tick labels: widen the reserved label width until the labels fit in it.
    // With free aspect the ticks do not depend on the width, so the second round settles;
    // with equal aspect a narrower plot only widens the y range, which round ticks cover with
    // labels of the same length or one digit more. The reserved width only grows, so this
    // settles in a few rounds; not settling in eight is reported rather than drawn overlapped.
    let min_plot_w = (12.0 * m.tick) as i32;
    let mut label_w = 0;
    let mut settled = None;
    for _ in 0..8 {
        let y_area = 2 * m.tick_len + label_w + pad + label_h + pad;
        let plot_w = snap(w - outer_left - y_area - legend_w - right_margin);
        if plot_w < min_plot_w {
            return Err(format!(
                "the plot is {} px wide after labels and legend; at least {} px are needed",
                plot_w / m.ss,
                min_plot_w / m.ss
            ));
        }
        let mut x = plot.x;
        let mut ys: Vec<Interval> = plot.panels.iter().map(|p| p.y).collect();
        if plot.aspect == Aspect::Equal {
            // Data units per pixel on each axis; widen the finer one to the coarser scale.
            let per_px = ys.iter().fold(x.span() / f64::from(plot_w), |u, y| {
                u.max(y.span() / f64::from(plot_h))
            });
            x = x.widened_to(per_px * f64::from(plot_w));
            for y in &mut ys {
                *y = y.widened_to(per_px * f64::from(plot_h));
            }
        }
        let y_ticks: Vec<Ticks> = ys.iter().map(|&y| Ticks::nice(y, y_target)).collect();
        let needed = y_ticks
            .iter()
            .flat_map(|t| t.values.iter().map(move |&v| t.label(v)))
            .map(|s| text_width(root, &s, &tick_style))
            .max()
            .unwrap_or(0);
        if needed <= label_w {
            settled = Some((y_area, plot_w, x, ys, y_ticks));
            break;
        }
        label_w = needed;
    }
    let Some((y_area, plot_w, x, ys, y_ticks)) = settled else {
        return Err("the y tick labels do not settle on a width".to_string());
    };
    let plot_left = snap(outer_left + y_area);
    let x_target = ((plot_w as f64 / (6.0 * m.tick)) as usize).clamp(2, 10);
    let x_ticks = Ticks::nice(x, x_target);
    let plots: Vec<Rect> = plots_top
        .iter()
        .map(|&top| Rect {
            left: plot_left,
            top,
            width: plot_w,
            height: plot_h,
        })
        .collect();

    // Text that would overflow its place is refused rather than clipped or overlapped.
    let label_style = text_style(m.label);
    let pitch = plot_h + inner_x_area + caption_h;
    for p in &plot.panels {
        let len = text_width(root, p.y_label, &label_style);
        if len > pitch {
            return Err(format!(
                "the y label \"{}\" is {} px long but a panel is {} px high",
                p.y_label,
                len / m.ss,
                pitch / m.ss
            ));
        }
    }
    let x_len = text_width(root, plot.x_label, &label_style);
    if x_len > plot_w {
        return Err(format!(
            "the x label \"{}\" is {} px long but the plot is {} px wide",
            plot.x_label,
            x_len / m.ss,
            plot_w / m.ss
        ));
    }
    let title_len = text_width(root, plot.title, &text_style(m.title));
    if title_len > w - 2 * pad {
        return Err(format!(
            "the title \"{}\" is {} px long but the image is {} px wide",
            plot.title,
            title_len / m.ss,
            w / m.ss
        ));
    }
    let row = legend_row(m);
    for (i, p) in plot.panels.iter().enumerate() {
        let rows = p.lines.iter().filter(|l| !l.label.is_empty()).count() as i32;
        let room = plot_h + x_areas[i];
        if rows > 0 && pad + rows * row > room {
            return Err(format!(
                "panel {} has {rows} legend entries needing {} px, but only {} px are free",
                i + 1,
                (pad + rows * row) / m.ss,
                room / m.ss
            ));
        }
    }

    Ok(Layout {
        title_centre: (w / 2, title_h / 2),
        outer_left,
        plots,
        caption_h,
        legend_left: plot_left + plot_w + 2 * pad,
        x,
        x_ticks,
        ys,
        y_ticks,
    })
}

/// Height of one legend row.
fn legend_row(m: &Metrics) -> i32 {
    (m.legend * 1.6).ceil() as i32
}

/// Draw the laid-out plot onto the root area.
fn draw(root: &Area<'_>, plot: &Plot<'_>, m: &Metrics, layout: &Layout) -> Result<(), FigureError> {
    // The canvas starts white (`render_png` allocates it so): no fill needed.
    if !plot.title.is_empty() {
        let style = text_style(m.title).pos(Pos::new(HPos::Center, VPos::Center));
        root.draw(&Text::new(plot.title, layout.title_centre, style))
            .map_err(draw_err)?;
    }
    let last = plot.panels.len() - 1;
    let tick_style = text_style(m.tick);
    let label_style = text_style(m.label);
    let grid = RGBColor(225, 225, 225);
    for (i, panel) in plot.panels.iter().enumerate() {
        let rect = layout.plots[i];
        if !panel.title.is_empty() {
            let style = text_style(m.caption).pos(Pos::new(HPos::Left, VPos::Center));
            root.draw(&Text::new(
                panel.title,
                (rect.left, rect.top - layout.caption_h / 2),
                style,
            ))
            .map_err(draw_err)?;
        }
        // Plotters maps data to this panel's plotting rectangle; axes, ticks and labels are
        // drawn here from the precomputed ticks, at the pixels plotters maps them to.
        let area = root.clone().shrink(
            (rect.left, rect.top),
            (rect.width as u32, rect.height as u32),
        );
        let (x, y) = (layout.x, layout.ys[i]);
        let mut chart = ChartBuilder::on(&area)
            .build_cartesian_2d(x.lo..x.hi, y.lo..y.hi)
            .map_err(draw_err)?;
        let (bottom, right) = (rect.top + rect.height - 1, rect.left + rect.width - 1);
        let x_ticks = &layout.x_ticks;
        for &v in &x_ticks.values {
            let px = chart.backend_coord(&(v, y.lo)).0;
            vertical(root, m, px, rect.top, bottom, grid)?;
            vertical(root, m, px, bottom, bottom + m.tick_len, BLACK)?;
            if i == last {
                let style = tick_style.pos(Pos::new(HPos::Center, VPos::Top));
                root.draw(&Text::new(
                    x_ticks.label(v),
                    (px, bottom + 2 * m.tick_len),
                    style,
                ))
                .map_err(draw_err)?;
            }
        }
        let y_ticks = &layout.y_ticks[i];
        for &v in &y_ticks.values {
            let py = chart.backend_coord(&(x.lo, v)).1;
            horizontal(root, m, py, rect.left, right, grid)?;
            horizontal(root, m, py, rect.left - m.tick_len, rect.left, BLACK)?;
            let style = tick_style.pos(Pos::new(HPos::Right, VPos::Center));
            root.draw(&Text::new(
                y_ticks.label(v),
                (rect.left - 2 * m.tick_len, py),
                style,
            ))
            .map_err(draw_err)?;
        }
        let label_h = m.label.ceil() as i32;
        let style = label_style
            .transform(FontTransform::Rotate270)
            .pos(Pos::new(HPos::Center, VPos::Center));
        root.draw(&Text::new(
            panel.y_label,
            (layout.outer_left + label_h / 2, rect.top + rect.height / 2),
            style,
        ))
        .map_err(draw_err)?;
        if i == last {
            let style = label_style.pos(Pos::new(HPos::Center, VPos::Top));
            let top = bottom + 2 * m.tick_len + m.tick.ceil() as i32 + m.pad;
            root.draw(&Text::new(
                plot.x_label,
                (rect.left + rect.width / 2, top),
                style,
            ))
            .map_err(draw_err)?;
        }

        for line in &panel.lines {
            let style = colour(line.colour).stroke_width(m.stroke);
            let points = line.xs.iter().copied().zip(line.ys.iter().copied());
            if line.xs.len() == 1 {
                chart
                    .draw_series(points.map(|p| Circle::new(p, m.stroke + 2, style.filled())))
                    .map_err(draw_err)?;
            } else {
                match line.dash {
                    // One path element per segment, with a disc at every interior vertex as a
                    // round join: plotters joins a wide polyline with unlimited miters, which
                    // on dense zigzags (sensor noise) shoot spikes far outside the data range.
                    Dash::Solid => {
                        let segments = line.xs.windows(2).zip(line.ys.windows(2)).map(|(x, y)| {
                            PathElement::new(vec![(x[0], y[0]), (x[1], y[1])], style)
                        });
                        chart.draw_series(segments).map_err(draw_err)?;
                        let joins = points
                            .skip(1)
                            .take(line.xs.len().saturating_sub(2))
                            .map(|p| Circle::new(p, m.stroke / 2, style.filled()));
                        chart.draw_series(joins)
                    }
                    Dash::Dashed => {
                        chart.draw_series(DashedLineSeries::new(points, m.dash, m.gap, style))
                    }
                }
                .map_err(draw_err)?;
            }
        }

        // Full frame on top of the data, so lines at the extremes do not hide the border.
        vertical(root, m, rect.left, rect.top, bottom, BLACK)?;
        vertical(root, m, right, rect.top, bottom, BLACK)?;
        horizontal(root, m, rect.top, rect.left, right, BLACK)?;
        horizontal(root, m, bottom, rect.left, right, BLACK)?;

        draw_legend(root, panel, m, layout.legend_left, rect.top)?;
    }
    Ok(())
}

/// Draw a vertical hairline, one output pixel wide, through rendered column `x` from row `y0`
/// to row `y1` (inclusive): it fills the whole supersampling block column holding `x`.
fn vertical(
    root: &Area<'_>,
    m: &Metrics,
    x: i32,
    y0: i32,
    y1: i32,
    colour: RGBColor,
) -> Result<(), FigureError> {
    let left = x.div_euclid(m.ss) * m.ss;
    block(
        root,
        (left, y0.min(y1)),
        (left + m.ss, y0.max(y1) + 1),
        colour,
    )
}

/// Draw a horizontal hairline, one output pixel high, through rendered row `y` from column
/// `x0` to column `x1` (inclusive).
fn horizontal(
    root: &Area<'_>,
    m: &Metrics,
    y: i32,
    x0: i32,
    x1: i32,
    colour: RGBColor,
) -> Result<(), FigureError> {
    let top = y.div_euclid(m.ss) * m.ss;
    block(
        root,
        (x0.min(x1), top),
        (x0.max(x1) + 1, top + m.ss),
        colour,
    )
}

/// Fill the rendered pixels from `upper_left` (inclusive) to `lower_right` (exclusive), which
/// is how plotters' bitmap backend fills rectangles.
fn block(
    root: &Area<'_>,
    upper_left: (i32, i32),
    lower_right: (i32, i32),
    colour: RGBColor,
) -> Result<(), FigureError> {
    root.draw(&Rectangle::new([upper_left, lower_right], colour.filled()))
        .map_err(draw_err)
}

/// Draw a panel's legend as a column of swatch + label rows starting at (`left`, `top`).
fn draw_legend(
    root: &Area<'_>,
    panel: &PanelPlot<'_>,
    m: &Metrics,
    left: i32,
    top: i32,
) -> Result<(), FigureError> {
    let row = legend_row(m);
    let style = text_style(m.legend).pos(Pos::new(HPos::Left, VPos::Center));
    let labelled = panel.lines.iter().filter(|l| !l.label.is_empty());
    for (k, line) in labelled.enumerate() {
        let yc = top + m.pad + k as i32 * row + row / 2;
        let stroke = colour(line.colour).stroke_width(m.stroke);
        let (x0, x1) = (left, left + m.swatch);
        if line.xs.len() == 1 {
            root.draw(&Circle::new(
                ((x0 + x1) / 2, yc),
                m.stroke + 2,
                stroke.filled(),
            ))
        } else {
            match line.dash {
                Dash::Solid => root.draw(&PathElement::new(vec![(x0, yc), (x1, yc)], stroke)),
                Dash::Dashed => root.draw(&DashedPathElement::new(
                    vec![(x0, yc), (x1, yc)],
                    m.dash,
                    m.gap,
                    stroke,
                )),
            }
        }
        .map_err(draw_err)?;
        root.draw(&Text::new(line.label, (x1 + m.pad, yc), style.clone()))
            .map_err(draw_err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Figure, Panel, Series, ShapePlot};
    use image::RgbImage;

    /// A colour used by no palette, grid, text or background, so its pixels are the series'.
    const PROBE: Rgb = Rgb(255, 0, 0);

    /// A fresh directory under the system temp dir, unique to this process and test.
    fn scratch_dir(test: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("figures-{}-{test}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn decode(png: &[u8]) -> RgbImage {
        image::load_from_memory_with_format(png, image::ImageFormat::Png)
            .unwrap()
            .to_rgb8()
    }

    /// Pixels (x, y) exactly of colour `c`. With 3× supersampling and 2 px lines, the interior
    /// of a line covers whole blocks, so its exact colour survives averaging.
    fn pixels_of(img: &RgbImage, c: Rgb) -> Vec<(u32, u32)> {
        img.enumerate_pixels()
            .filter(|(_, _, p)| p.0 == [c.0, c.1, c.2])
            .map(|(x, y, _)| (x, y))
            .collect()
    }

    /// The plot rectangles of `plot` at `width` × `height`, in output pixels.
    fn plot_rects(plot: &Plot<'_>, width: u32, height: u32) -> Vec<Rect> {
        ensure_font().unwrap();
        let ss = supersampling(width, height);
        let mut buffer = vec![255u8; 3 * (width * ss * height * ss) as usize];
        let root =
            BitMapBackend::with_buffer(&mut buffer, (width * ss, height * ss)).into_drawing_area();
        let m = Metrics::new(width, ss);
        let layout = layout(&root, plot, &m, width * ss, height * ss).unwrap();
        let k = ss as i32;
        layout
            .plots
            .iter()
            .map(|r| Rect {
                left: r.left / k,
                top: r.top / k,
                width: r.width / k,
                height: r.height / k,
            })
            .collect()
    }

    fn time(n: usize, dt: f64) -> Vec<f64> {
        (0..n).map(|k| k as f64 * dt).collect()
    }

    #[test]
    fn saved_file_is_a_png_of_the_requested_size() {
        let dir = scratch_dir("size");
        let path = dir.join("tracking.png");
        let t = time(201, 0.01);
        let q: Vec<f64> = t
            .iter()
            .map(|t| (std::f64::consts::TAU * t).sin())
            .collect();
        let mut fig = Figure::new("tracking", "time (s)");
        for j in 1..=4 {
            fig.push(
                Panel::new("angle (rad)")
                    .titled(format!("joint {j}"))
                    .with(
                        Series::new("desired", t.clone(), q.clone())
                            .joint(j)
                            .dashed(),
                    )
                    .with(Series::new("actual", t.clone(), q.clone()).joint(j)),
            );
        }
        fig.save_png(&path, 900, 1000).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        // IHDR is the first chunk: width and height big-endian at bytes 16..24.
        assert_eq!(&bytes[12..16], b"IHDR");
        assert_eq!(u32::from_be_bytes(bytes[16..20].try_into().unwrap()), 900);
        assert_eq!(u32::from_be_bytes(bytes[20..24].try_into().unwrap()), 1000);
        let img = decode(&bytes);
        assert_eq!(img.dimensions(), (900, 1000));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn each_joint_is_drawn_in_its_palette_colour() {
        let t = time(101, 0.02);
        let mut panel = Panel::new("torque (N·m)");
        for j in 1..=4 {
            let y: Vec<f64> = t.iter().map(|t| j as f64 * t).collect();
            panel.push(Series::new(format!("τ{j}"), t.clone(), y).joint(j));
        }
        let png = Figure::new("torques", "time (s)")
            .with(panel)
            .render_png(800, 500)
            .unwrap();
        let img = decode(&png);
        for j in 1..=4 {
            assert!(
                !pixels_of(&img, crate::JOINT_PALETTE[j - 1]).is_empty(),
                "joint {j}"
            );
        }
        // Negative control: joint 5's colour was not used and does not appear.
        assert!(pixels_of(&img, crate::JOINT_PALETTE[4]).is_empty());
    }

    #[test]
    fn constant_series_is_a_horizontal_line_through_the_middle() {
        let fig = Figure::new("", "time (s)").with(
            Panel::new("pressure (Pa)")
                .with(Series::new("", [0.0, 1.0, 2.0], [7.0e6; 3]).rgb(PROBE)),
        );
        let (w, h) = (600, 400);
        let rect = plot_rects(&fig.plot().unwrap(), w, h)[0];
        let img = decode(&fig.render_png(w, h).unwrap());
        let px = pixels_of(&img, PROBE);
        // The line spans the plot's width (time 0 to 2 s fills the x axis, no margin) ...
        let xs = px.iter().map(|p| p.0 as i32);
        let (x_min, x_max) = (xs.clone().min().unwrap(), xs.max().unwrap());
        assert!(x_min <= rect.left + 1 && x_max >= rect.left + rect.width - 2);
        // ... and is level, at most the 2 px stroke thick, on the vertical centre of the plot
        // (the range is 7e6 ± 7e5), within the 1 px by which the centre and the stroke round.
        let rows: std::collections::BTreeSet<u32> = px.iter().map(|p| p.1).collect();
        assert!(rows.len() <= 2, "rows {rows:?}");
        let centre = f64::from(rect.top) + f64::from(rect.height) / 2.0;
        let mean = rows.iter().map(|&r| f64::from(r) + 0.5).sum::<f64>() / rows.len() as f64;
        assert!(
            (mean - centre).abs() <= 1.0,
            "line at {mean}, centre {centre}"
        );
    }

    /// Least-squares slope of pixel rows against columns.
    fn slope(px: &[(u32, u32)]) -> f64 {
        let n = px.len() as f64;
        let mx = px.iter().map(|p| f64::from(p.0)).sum::<f64>() / n;
        let my = px.iter().map(|p| f64::from(p.1)).sum::<f64>() / n;
        let sxy: f64 = px
            .iter()
            .map(|p| (f64::from(p.0) - mx) * (f64::from(p.1) - my))
            .sum();
        let sxx: f64 = px.iter().map(|p| (f64::from(p.0) - mx).powi(2)).sum();
        sxy / sxx
    }

    #[test]
    fn equal_aspect_draws_a_unit_diagonal_at_45_degrees() {
        let diagonal = || Series::new("", [0.0, 1.0], [0.0, 1.0]).rgb(PROBE);
        let plot = ShapePlot::new("", "x (m)", "y (m)").with(diagonal());
        // A 2:1 canvas: only an equal scale keeps the line at 45°. Image rows grow downwards,
        // so the slope in pixels is −1. Over a run of ~300 px, the 1 px quantisation of a 2 px
        // stroke moves the fitted slope by well under 1 %; 2 % is allowed.
        let img = decode(&plot.render_png(900, 450).unwrap());
        let s = slope(&pixels_of(&img, PROBE));
        assert!((s + 1.0).abs() < 0.02, "slope {s}");
        // Negative control: with free scales the same line follows the plot's diagonal, which
        // on this canvas is much flatter than 45°.
        let img = decode(
            &plot
                .clone()
                .aspect(Aspect::Free)
                .render_png(900, 450)
                .unwrap(),
        );
        let s = slope(&pixels_of(&img, PROBE));
        assert!(s > -0.8, "slope {s}");
    }

    #[test]
    fn dashed_lines_have_gaps_and_solid_lines_do_not() {
        let run_count = |dashed: bool| {
            let mut s = Series::new("", [0.0, 1.0], [0.0, 0.0]).rgb(PROBE);
            if dashed {
                s = s.dashed();
            }
            let fig = Figure::new("", "time (s)").with(Panel::new("q (rad)").with(s));
            let img = decode(&fig.render_png(600, 300).unwrap());
            let px = pixels_of(&img, PROBE);
            let row = px[0].1;
            let mut cols: Vec<u32> = px.iter().filter(|p| p.1 == row).map(|p| p.0).collect();
            cols.sort_unstable();
            // Number of maximal runs of consecutive columns.
            1 + cols.windows(2).filter(|w| w[1] != w[0] + 1).count()
        };
        assert_eq!(run_count(false), 1);
        // 9 px dashes with 5 px gaps at 1000 px wide, scaled by 0.8 at 600 px (the smallest
        // text scale): about 7 and 4 px, so a ~500 px plot holds some 45 dashes.
        assert!(run_count(true) > 20);
    }

    #[test]
    fn labelled_series_appear_in_the_legend_right_of_the_plot() {
        let legend_pixels = |label: &str| {
            let fig = Figure::new("", "time (s)").with(
                Panel::new("q (rad)").with(Series::new(label, [0.0, 1.0], [0.0, 1.0]).rgb(PROBE)),
            );
            let rect = plot_rects(&fig.plot().unwrap(), 700, 300)[0];
            let img = decode(&fig.render_png(700, 300).unwrap());
            pixels_of(&img, PROBE)
                .into_iter()
                .filter(|p| p.0 as i32 >= rect.left + rect.width)
                .count()
        };
        assert!(legend_pixels("measured") > 0);
        assert_eq!(legend_pixels(""), 0);
    }

    #[test]
    fn text_is_rasterised_with_the_bundled_font() {
        let dark_rows_on_top =
            |title: &str| {
                let fig = Figure::new(title, "time (s)")
                    .with(Panel::new("q (rad)").with(Series::new("", [0.0, 1.0], [0.0, 1.0])));
                let top = plot_rects(&fig.plot().unwrap(), 600, 300)[0].top as u32;
                let img = decode(&fig.render_png(600, 300).unwrap());
                // Dark pixels above the plot frame: only the title can put them there.
                img.enumerate_pixels()
                    .filter(|(_, y, p)| *y < top && p.0.iter().all(|&c| c < 100))
                    .count()
            };
        assert!(dark_rows_on_top("Joint torques") > 50);
        assert_eq!(dark_rows_on_top(""), 0);
    }

    #[test]
    fn single_points_are_drawn_as_dots() {
        let fig = Figure::new("", "time (s)")
            .with(Panel::new("q (rad)").with(Series::new("", [1.0], [2.0]).rgb(PROBE)));
        let img = decode(&fig.render_png(400, 300).unwrap());
        assert!(!pixels_of(&img, PROBE).is_empty());
    }

    #[test]
    fn non_finite_data_is_refused_and_nothing_is_written() {
        let dir = scratch_dir("nonfinite");
        let path = dir.join("bad.png");
        let fig = Figure::new("f", "time (s)").with(Panel::new("q (rad)").with(Series::new(
            "q1",
            [0.0, 1.0, 2.0],
            [0.0, f64::NAN, 1.0],
        )));
        let err = fig.save_png(&path, 600, 400).unwrap_err();
        assert!(
            matches!(err, FigureError::NonFinite { index: 1, ref series, .. } if series == "q1"),
            "{err}"
        );
        assert!(!path.exists());
        let shape = ShapePlot::new("s", "x (m)", "y (m)").with(Series::new(
            "tail",
            [0.0, f64::INFINITY],
            [0.0, 1.0],
        ));
        assert!(matches!(
            shape.save_png(&path, 600, 400),
            Err(FigureError::NonFinite { .. })
        ));
        assert!(!path.exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn io_failure_names_the_output_path() {
        let dir = scratch_dir("io");
        let path = dir.join("missing-subdir").join("fig.png");
        let fig = Figure::new("f", "time (s)").with(Panel::new("q (rad)").with(Series::new(
            "q",
            [0.0, 1.0],
            [0.0, 1.0],
        )));
        let err = fig.save_png(&path, 600, 400).unwrap_err();
        assert!(matches!(err, FigureError::Io { .. }));
        assert!(err.to_string().contains(&*path.to_string_lossy()), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn sizes_that_cannot_hold_a_legible_figure_are_refused() {
        let one = Figure::new("f", "time (s)").with(Panel::new("q (rad)").with(Series::new(
            "q",
            [0.0, 1.0],
            [0.0, 1.0],
        )));
        for (w, h) in [(100, 400), (400, 100), (9000, 400)] {
            assert!(matches!(
                one.render_png(w, h),
                Err(FigureError::CanvasSize { .. })
            ));
        }
        // Eight panels in 300 px leave under 56 px each for 14 px labels.
        let mut eight = Figure::new("f", "time (s)");
        for _ in 0..8 {
            eight.push(Panel::new("q (rad)").with(Series::new("q", [0.0, 1.0], [0.0, 1.0])));
        }
        assert!(matches!(
            eight.render_png(1000, 300),
            Err(FigureError::CanvasSize { .. })
        ));
        // The same eight panels at 1600 px: a 1000 × 1600 image in which every panel's line is
        // drawn (its probe colour appears in each eighth of the height's plot area).
        let mut eight = Figure::new("f", "time (s)");
        for _ in 0..8 {
            eight.push(
                Panel::new("q (rad)").with(Series::new("q", [0.0, 1.0], [0.0, 1.0]).rgb(PROBE)),
            );
        }
        let img = decode(&eight.render_png(1000, 1600).unwrap());
        assert_eq!(img.dimensions(), (1000, 1600));
        let drawn = pixels_of(&img, PROBE);
        let rects = plot_rects(&eight.plot().unwrap(), 1000, 1600);
        assert_eq!(rects.len(), 8);
        for (k, r) in rects.iter().enumerate() {
            let inside = drawn.iter().filter(|(x, y)| {
                (*x as i32) >= r.left
                    && (*x as i32) < r.left + r.width
                    && (*y as i32) >= r.top
                    && (*y as i32) < r.top + r.height
            });
            assert!(inside.count() > 50, "panel {} has no line", k + 1);
        }
    }

    #[test]
    fn supersampling_factor_respects_the_pixel_budget() {
        // 4 × 10⁶ ≤ 4 × 10⁷ → 2; 4 × 9 × 10⁶ ≤ it → 2; 4 × 1.21 × 10⁷ > it → 1.
        assert_eq!(supersampling(1000, 1000), 2);
        assert_eq!(supersampling(3000, 3000), 2);
        assert_eq!(supersampling(3300, 3300), 1);
        assert_eq!(supersampling(8000, 8000), 1);
    }

    #[test]
    fn downsampling_averages_blocks_with_rounding() {
        // A 2 × 2 block of black, white, white, black averages to (0 + 255 + 255 + 0 + 2) / 4
        // = 128 in integer arithmetic (rounded mean of 127.5).
        let (b, w) = ([0u8; 3], [255u8; 3]);
        let rendered: Vec<u8> = [b, w, w, b].concat();
        assert_eq!(downsample(&rendered, 1, 1, 2), vec![128, 128, 128]);
        assert_eq!(downsample(&rendered, 2, 2, 1), rendered);
    }
}
