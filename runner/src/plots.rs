//! Figures as data (panels of series), rendered with plotters to PNG (bitmap backend) and SVG.
//!
//! Text in a PNG needs a font; plotters' `ab_glyph` feature renders a TrueType file we load at
//! run time, so there is no fontconfig/freetype dependency: Debian's `fonts-dejavu-core`
//! (`/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf`, installed by `cargo xtask test` and
//! `cargo xtask paper`), or any `.ttf` named by `OCTOFTC_FONT`; where neither is there, the
//! copy a release archive ships beside the binary (`share/DejaVuSans.ttf`, `cargo xtask dist`).

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use anyhow::{Result, anyhow};
use plotters::coord::Shift;
use plotters::prelude::*;

/// The font every figure uses.
pub const FONT: &str = "sans-serif";
/// Where Debian's fonts-dejavu-core puts DejaVu Sans.
pub const DEFAULT_FONT_PATH: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// Where a release archive puts the font, relative to the folder of the `octoftc` binary.
pub const ARCHIVE_FONT_PATH: &str = "../share/DejaVuSans.ttf";

fn font_path() -> PathBuf {
    if let Some(path) = std::env::var_os("OCTOFTC_FONT") {
        return PathBuf::from(path);
    }
    let system = PathBuf::from(DEFAULT_FONT_PATH);
    let shipped = std::env::current_exe()
        .ok()
        .and_then(|exe| Some(exe.parent()?.join(ARCHIVE_FONT_PATH)));
    match shipped {
        Some(shipped) if !system.is_file() && shipped.is_file() => shipped,
        _ => system,
    }
}

/// Loads and registers the font once; a clear error when it is missing. Call before any work
/// whose output includes figures, so a missing font fails before anything runs.
pub fn ensure_font() -> Result<()> {
    static LOADED: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    LOADED
        .get_or_init(|| {
            let path = font_path();
            let bytes = std::fs::read(&path).map_err(|e| {
                format!(
                    "the plots need a TrueType font and `{}` cannot be read ({e}); install it with \
                     `apt-get install fonts-dejavu-core`, or set OCTOFTC_FONT to a .ttf file",
                    path.display()
                )
            })?;
            let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
            plotters::style::register_font(FONT, FontStyle::Normal, bytes)
                .map_err(|_| format!("`{}` is not a usable TrueType font", path.display()))
        })
        .clone()
        .map_err(|e| anyhow!(e))
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Style {
    Line,
    Dashed,
    Points,
}

/// One line (or point set) of a panel.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub color: RGBColor,
    pub style: Style,
    pub points: Vec<(f64, f64)>,
}

/// One chart.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Vertical markers (x, label): the fault onset.
    pub vlines: Vec<(f64, String)>,
    /// Horizontal markers (y, label): thresholds.
    pub hlines: Vec<(f64, String)>,
    /// Draw the series' legend in this panel.
    pub legend: bool,
    /// Fixed y range instead of the data's.
    pub y_range: Option<(f64, f64)>,
}

/// A grid of panels.
#[derive(Debug, Clone)]
pub struct Figure {
    pub title: String,
    pub cols: usize,
    pub panels: Vec<Panel>,
    pub size: (u32, u32),
}

/// Colours of the study's controllers (and the reference / truth in black).
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];
pub const MARKER: RGBColor = RGBColor(200, 0, 0);

/// Every `stride`-th point of a signal (and the last), so a 25 000-sample run stays a readable
/// SVG.
pub fn decimate(points: impl Iterator<Item = (f64, f64)>, stride: usize) -> Vec<(f64, f64)> {
    let all: Vec<(f64, f64)> = points.collect();
    let mut out: Vec<(f64, f64)> = all.iter().step_by(stride.max(1)).copied().collect();
    if let (Some(last), Some(kept)) = (all.last(), out.last())
        && last != kept
    {
        out.push(*last);
    }
    out
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(1.0) {
        let pad = 0.1 * lo.abs().max(1e-3);
        return (lo - pad, hi + pad);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// A tick label with as many decimals as the axis' span needs (plotters' default prints
/// "0.0" on every tick of a 1e-4-wide axis), scientific for tiny values, and no "-0".
pub fn tick(v: f64, span: f64) -> String {
    let step = (span / 8.0).abs();
    if !(step.is_finite() && step > 0.0) {
        return format!("{v}");
    }
    if v.abs() < step * 1e-6 {
        return "0".into();
    }
    let largest = v.abs().max(span.abs());
    if !(1e-3..1e6).contains(&largest) {
        return format!("{v:.1e}");
    }
    let decimals = (-step.log10()).ceil().max(0.0) as usize;
    format!("{v:.decimals$}")
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let points = || panel.series.iter().flat_map(|s| s.points.iter());
    let (x0, x1) = range(points().map(|p| p.0));
    let (y0, y1) = panel.y_range.unwrap_or_else(|| {
        range(
            points()
                .map(|p| p.1)
                .chain(panel.hlines.iter().map(|h| h.0)),
        )
    });
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FONT, 17))
        .margin(8)
        .x_label_area_size(38)
        .y_label_area_size(72)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .light_line_style(RGBColor(235, 235, 235))
        .x_label_formatter(&|v| tick(*v, x1 - x0))
        .y_label_formatter(&|v| tick(*v, y1 - y0))
        .draw()
        .map_err(e)?;
    let clip = |p: &(f64, f64)| (p.0, p.1.clamp(y0, y1));
    for s in &panel.series {
        let color = s.color;
        let anno = match s.style {
            Style::Line => chart
                .draw_series(LineSeries::new(
                    s.points.iter().filter(|p| p.1.is_finite()).map(clip),
                    color.stroke_width(2),
                ))
                .map_err(e)?,
            Style::Dashed => chart
                .draw_series(DashedLineSeries::new(
                    s.points.iter().filter(|p| p.1.is_finite()).map(clip),
                    6,
                    4,
                    color.stroke_width(2),
                ))
                .map_err(e)?,
            Style::Points => chart
                .draw_series(
                    s.points
                        .iter()
                        .filter(|p| p.1.is_finite())
                        .map(|p| Circle::new(clip(p), 3, color.filled())),
                )
                .map_err(e)?,
        };
        if !s.label.is_empty() {
            anno.label(s.label.as_str()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(3))
            });
        }
    }
    for (i, (x, label)) in panel.vlines.iter().enumerate() {
        let anno = chart
            .draw_series(DashedLineSeries::new(
                [(*x, y0), (*x, y1)],
                5,
                5,
                MARKER.stroke_width(1),
            ))
            .map_err(e)?;
        if i == 0 && !label.is_empty() {
            anno.label(label.as_str()).legend(|(x, y)| {
                PathElement::new(vec![(x, y), (x + 22, y)], MARKER.stroke_width(1))
            });
        }
    }
    for (y, label) in &panel.hlines {
        let anno = chart
            .draw_series(DashedLineSeries::new(
                [(x0, *y), (x1, *y)],
                5,
                5,
                BLACK.stroke_width(1),
            ))
            .map_err(e)?;
        if !label.is_empty() {
            anno.label(label.as_str()).legend(|(x, y)| {
                PathElement::new(vec![(x, y), (x + 22, y)], BLACK.stroke_width(1))
            });
        }
    }
    if panel.legend {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .label_font((FONT, 13))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(e)?;
    }
    Ok(())
}

fn render<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, fig: &Figure) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let root = root.titled(&fig.title, (FONT, 22)).map_err(e)?;
    let cols = fig.cols.max(1);
    let rows = fig.panels.len().div_ceil(cols);
    let areas = root.split_evenly((rows, cols));
    for (panel, area) in fig.panels.iter().zip(&areas) {
        draw_panel(area, panel)?;
    }
    root.present().map_err(e)?;
    Ok(())
}

/// Writes `dir/stem.png` and `dir/stem.svg`.
pub fn save(fig: &Figure, dir: &Path, stem: &str) -> Result<()> {
    ensure_font()?;
    let png = dir.join(format!("{stem}.png"));
    render(BitMapBackend::new(&png, fig.size).into_drawing_area(), fig)
        .map_err(|e| anyhow!("drawing {}: {e}", png.display()))?;
    let svg = dir.join(format!("{stem}.svg"));
    render(SVGBackend::new(&svg, fig.size).into_drawing_area(), fig)
        .map_err(|e| anyhow!("drawing {}: {e}", svg.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_resolve_small_spans_and_drop_the_sign_of_zero() {
        assert_eq!(tick(0.25, 0.5), "0.25");
        assert_eq!(tick(-1e-9, 0.5), "0");
        assert_eq!(tick(0.00002, 0.00008), "2.0e-5");
        assert_eq!(tick(0.02, 0.1), "0.02");
        assert_eq!(tick(15.0, 25.0), "15");
    }

    #[test]
    fn decimation_keeps_the_first_and_last_points() {
        let d = decimate((0..10).map(|i| (i as f64, 0.0)), 4);
        assert_eq!(
            d.iter().map(|p| p.0).collect::<Vec<_>>(),
            [0.0, 4.0, 8.0, 9.0]
        );
    }

    #[test]
    fn ranges_pad_the_data_and_survive_constants_and_non_finite_values() {
        assert_eq!(range([0.0, 10.0].into_iter()), (-0.5, 10.5));
        let (lo, hi) = range([2.0, 2.0, f64::NAN].into_iter());
        assert!(lo < 2.0 && hi > 2.0);
        assert_eq!(range([f64::NAN].into_iter()), (-1.0, 1.0));
    }
}
