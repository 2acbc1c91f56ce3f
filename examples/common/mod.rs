//! What the figure examples share: where figures go, the bundled font, plotting helpers,
//! and writing a plot as PNG and SVG **completely or not at all** (through
//! [`image_io::write_atomic`]). Image files themselves are [`image_io`]'s.
#![allow(dead_code)] // each example uses a different subset

pub mod image_io;

pub use image_io::write_atomic;

use std::error::Error;
use std::fs;
use std::path::{Path, PathBuf};

use image::ImageEncoder;
use plotters::coord::Shift;
use plotters::prelude::*;

pub type Result<T = ()> = std::result::Result<T, Box<dyn Error>>;

/// The output directory: the first command-line argument, or `figures/`. Created if
/// missing; a clear error if that fails.
pub fn out_dir() -> Result<PathBuf> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "figures".into()));
    fs::create_dir_all(&dir)
        .map_err(|e| format!("cannot create output directory {}: {e}", dir.display()))?;
    Ok(dir)
}

/// Registers DejaVu Sans (shipped in `assets/fonts`, Bitstream Vera licence) as plotters'
/// "sans-serif", so that no system font library is needed.
pub fn register_font() {
    static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
        .unwrap_or_else(|_| panic!("the bundled DejaVuSans.ttf is not a valid font"));
}

/// Draws a PNG of `size` with `draw` into memory, then writes it atomically.
pub fn write_png(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(DrawingArea<BitMapBackend<'_>, Shift>) -> Result,
) -> Result {
    let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(root.clone())?;
        root.present()?;
    }
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png).write_image(
        &rgb,
        size.0,
        size.1,
        image::ExtendedColorType::Rgb8,
    )?;
    Ok(write_atomic(path, &png)?)
}

/// Draws an SVG of `size` with `draw` into memory, then writes it atomically.
pub fn write_svg(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(DrawingArea<SVGBackend<'_>, Shift>) -> Result,
) -> Result {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(root.clone())?;
        root.present()?;
    }
    Ok(write_atomic(path, svg.as_bytes())?)
}

/// `figure!(dir, "name", (w, h), |root| { ... })` draws the same plot twice, into
/// `dir/name.png` and `dir/name.svg`, and prints where it wrote them.
#[macro_export]
macro_rules! figure {
    ($dir:expr, $name:expr, $size:expr, |$root:ident| $body:block) => {{
        let png = $dir.join(format!("{}.png", $name));
        let svg = $dir.join(format!("{}.svg", $name));
        common::write_png(&png, $size, |$root| $body)?;
        common::write_svg(&svg, $size, |$root| $body)?;
        println!("wrote {} and {}", png.display(), svg.display());
    }};
}

/// The smallest font size (plotters' size, whose em is size / 1.24) that is still 11.5 px
/// tall on the book's page, which shows a figure at most 750 px wide: a figure `width`
/// pixels wide is scaled by 750 / width.
pub fn min_font(width: u32) -> u32 {
    (11.5 * 1.242 * width.max(750) as f64 / 750.0).ceil() as u32
}

/// Axis label font: 11.5 px on the page for a figure up to 1000 px wide ([`min_font`]).
pub fn label_font() -> TextStyle<'static> {
    ("sans-serif", min_font(1000)).into_font().into()
}

/// Caption font, a little larger than the labels.
pub fn caption_font() -> TextStyle<'static> {
    ("sans-serif", min_font(1000) + 4).into_font().into()
}

/// A dark-blue → yellow colour ramp for t in [0, 1] (viridis' end points, linear).
pub fn sequential(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let stops = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let x = t * (stops.len() - 1) as f64;
    let i = (x as usize).min(stops.len() - 2);
    let f = x - i as f64;
    let (a, b) = (stops[i], stops[i + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f) as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Line styles for up to eight series, distinguishable in colour.
pub fn palette(i: usize) -> RGBColor {
    const COLORS: [RGBColor; 8] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
        RGBColor(255, 127, 14),
        RGBColor(23, 190, 207),
        RGBColor(140, 86, 75),
        RGBColor(127, 127, 127),
    ];
    COLORS[i % COLORS.len()]
}

/// One `(name, points)` series as a line with a legend entry.
pub fn line<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    name: &str,
    points: Vec<(X::ValueType, Y::ValueType)>,
    style: ShapeStyle,
) -> Result
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged,
    Y: Ranged,
    X::ValueType: Clone + 'static,
    Y::ValueType: Clone + 'static,
{
    chart
        .draw_series(LineSeries::new(points, style))?
        .label(name.to_string())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
    Ok(())
}

/// The legend box in the given corner, in [`label_font`].
pub fn legend<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    pos: SeriesLabelPosition,
) -> Result
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged,
    Y: Ranged,
{
    legend_sized(chart, pos, min_font(1000))
}

/// The legend box in the given corner, with labels of `font` (a figure wider than 1000 px
/// needs [`min_font`] of its width).
pub fn legend_sized<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    pos: SeriesLabelPosition,
    font: u32,
) -> Result
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged,
    Y: Ranged,
{
    chart
        .configure_series_labels()
        .position(pos)
        .label_font(("sans-serif", font))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .draw()?;
    Ok(())
}

/// A vertical colour bar from `lo` to `hi` (labelled on its right), coloured by
/// `colour(t)` for t ∈ [0, 1].
pub fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    lo: f64,
    hi: f64,
    colour: &dyn Fn(f64) -> RGBColor,
    font: u32,
) -> Result
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(area)
        .margin_top(34)
        .margin_bottom(52)
        .margin_left(6)
        .right_y_label_area_size(3 * font as i32)
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(6)
        // Enough decimals for about three significant digits of the range.
        .y_label_formatter(&|v| {
            format!(
                "{v:.*}",
                (2.0 - (hi - lo).log10().floor()).clamp(0.0, 6.0) as usize
            )
        })
        .label_style(("sans-serif", font))
        .draw()?;
    let steps = 64;
    chart.draw_series((0..steps).map(|k| {
        let (t0, t1) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
        Rectangle::new(
            [(0.0, lo + (hi - lo) * t0), (1.0, lo + (hi - lo) * t1)],
            colour(0.5 * (t0 + t1)).filled(),
        )
    }))?;
    Ok(())
}
