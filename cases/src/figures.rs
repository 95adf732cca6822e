//! PNG figures for the examples (plotters, bitmap backend, text with ab_glyph).
//!
//! Text needs a TrueType font: DejaVu Sans from the system (or the file named by SPHKIT_FONT).
//! Without one the figures are still drawn, only without captions and labels.

use std::path::Path;

use plotters::prelude::*;
use sphkit::LifeStatus;

/// Colours of the reference paper's Fig. 6: wall brown, adult pink, mother blue, killer black,
/// new-born green, dying yellow; deleted grey.
pub fn status_colour(s: LifeStatus) -> RGBColor {
    match s {
        LifeStatus::Wall => RGBColor(140, 90, 40),
        LifeStatus::Adult => RGBColor(240, 120, 180),
        LifeStatus::Mother => RGBColor(40, 80, 220),
        LifeStatus::Killer => RGBColor(0, 0, 0),
        LifeStatus::NewBorn => RGBColor(30, 170, 60),
        LifeStatus::Dying => RGBColor(235, 200, 0),
    }
}

/// Grey for deleted particles.
pub const DELETED: RGBColor = RGBColor(150, 150, 150);

/// Registers a font for captions; returns whether text can be drawn.
pub fn font_available() -> bool {
    use std::sync::OnceLock;
    static OK: OnceLock<bool> = OnceLock::new();
    *OK.get_or_init(|| {
        let candidates = [
            std::env::var("SPHKIT_FONT").unwrap_or_default(),
            "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf".to_string(),
            "/usr/share/fonts/TTF/DejaVuSans.ttf".to_string(),
        ];
        for c in candidates.iter().filter(|c| !c.is_empty()) {
            if let Ok(bytes) = std::fs::read(c) {
                let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
                if plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_ok() {
                    return true;
                }
            }
        }
        false
    })
}

fn err(e: impl std::fmt::Display) -> sphkit::SphError {
    sphkit::SphError::Output(e.to_string())
}

/// A blue–white–red ramp for `t` in [−1, 1] (signed fields: stress, velocity, pressure).
pub fn ramp(t: f64) -> RGBColor {
    let t = t.clamp(-1.0, 1.0);
    let mix = |a: f64, b: f64, s: f64| (a + (b - a) * s) as u8;
    if t < 0.0 {
        RGBColor(mix(255.0, 30.0, -t), mix(255.0, 60.0, -t), 255)
    } else {
        RGBColor(255, mix(255.0, 40.0, t), mix(255.0, 30.0, t))
    }
}

/// A named data series: label, points, colour.
pub type Series<'a> = (&'a str, Vec<(f64, f64)>, RGBColor);

/// What a particle picture's axes show (quantity and unit), and the value its colours carry.
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    /// Label of the horizontal axis.
    pub x: &'a str,
    /// Label of the vertical axis.
    pub y: &'a str,
    /// The colour bar, when the points are coloured by [`ramp`].
    pub bar: Option<ColourBar<'a>>,
}

impl<'a> Frame<'a> {
    /// Axes only (colours name kinds of particles, as in a legend).
    pub fn axes(x: &'a str, y: &'a str) -> Self {
        Self { x, y, bar: None }
    }

    /// Axes and a colour bar: [`ramp`]'s −1 … 1 stands for `lo … hi` of `label`.
    pub fn with_bar(self, label: &'a str, lo: f64, hi: f64) -> Self {
        Self { bar: Some(ColourBar { label, lo, hi }), ..self }
    }
}

/// A colour bar: the value `label` from `lo` (the ramp's −1, blue) to `hi` (+1, red).
#[derive(Debug, Clone, Copy)]
pub struct ColourBar<'a> {
    /// Quantity and unit.
    pub label: &'a str,
    /// Value at the ramp's −1.
    pub lo: f64,
    /// Value at the ramp's +1.
    pub hi: f64,
}

/// A tick's number: three significant figures or so, without a crowd of zeros.
fn tick(v: f64) -> String {
    let a = v.abs();
    if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 1.0 || a == 0.0 {
        format!("{v:.2}")
    } else {
        format!("{v:.3}")
    }
}

/// Width in pixels of the colour bar's strip beside the plot.
const BAR_WIDTH: u32 = 130;

/// Draws `bar` as a vertical strip in `area` (pixel coordinates): the ramp from `hi` at the top to
/// `lo` at the bottom, three ticks, the label above.
fn draw_bar(area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>, bar: &ColourBar<'_>) -> sphkit::Result<()> {
    let (_, h) = area.dim_in_pixel();
    let (top, bottom) = (45i32, h as i32 - 45);
    if bottom - top < 20 {
        return Ok(());
    }
    let n = 100;
    for k in 0..n {
        let (y0, y1) = (top + (bottom - top) * k / n, top + (bottom - top) * (k + 1) / n);
        let t = 1.0 - 2.0 * (k as f64 + 0.5) / n as f64;
        area.draw(&Rectangle::new([(12, y0), (36, y1)], ramp(t).filled())).map_err(err)?;
    }
    area.draw(&Rectangle::new([(12, top), (36, bottom)], BLACK.stroke_width(1))).map_err(err)?;
    let font = ("sans-serif", 15);
    for (v, y) in [(bar.hi, top), (0.5 * (bar.lo + bar.hi), (top + bottom) / 2), (bar.lo, bottom)] {
        area.draw(&PathElement::new(vec![(36, y), (42, y)], BLACK)).map_err(err)?;
        area.draw(&Text::new(tick(v), (46, y - 8), font)).map_err(err)?;
    }
    area.draw(&Text::new(bar.label.to_string(), (4, 12), font)).map_err(err)?;
    Ok(())
}

/// The chart of a particle picture on `area`: caption and labelled axes when text can be
/// drawn, no grid, the ranges `x` and `y`.
fn framed_chart<'a, 'b>(
    area: &'a DrawingArea<BitMapBackend<'b>, plotters::coord::Shift>,
    caption: &str,
    frame: &Frame<'_>,
    x: (f64, f64),
    y: (f64, f64),
    text: bool,
) -> sphkit::Result<ChartContext<'a, BitMapBackend<'b>, Coords>> {
    let mut b = ChartBuilder::on(area);
    b.margin(10);
    if text {
        b.caption(caption, ("sans-serif", 20)).x_label_area_size(45).y_label_area_size(60);
    }
    let mut chart = b.build_cartesian_2d(x.0..x.1, y.0..y.1).map_err(err)?;
    if text {
        chart.configure_mesh().disable_mesh().x_desc(frame.x).y_desc(frame.y).draw().map_err(err)?;
    }
    Ok(chart)
}

/// The coordinates of a framed chart.
type Coords = Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>;

/// A picture's areas: the whole image, the chart's part and the colour bar's, and whether text
/// can be drawn.
type Areas<'p> = (
    DrawingArea<BitMapBackend<'p>, plotters::coord::Shift>,
    DrawingArea<BitMapBackend<'p>, plotters::coord::Shift>,
    DrawingArea<BitMapBackend<'p>, plotters::coord::Shift>,
    bool,
);

/// A white picture of `size` (`size.1 = 0`: equal axis scales) with room for the frame's colour
/// bar where text can be drawn; the caller draws the chart on the second area and ends with
/// [`finish`].
fn canvas<'p>(
    path: &'p Path,
    frame: &Frame<'_>,
    x: (f64, f64),
    y: (f64, f64),
    size: (u32, u32),
) -> sphkit::Result<Areas<'p>> {
    let text = font_available();
    let bar = text && frame.bar.is_some();
    let bar_width = if bar { BAR_WIDTH } else { 0 };
    // Height 0: equal axis scales (particle pictures); otherwise as given (x–t diagrams).
    let (width, height) = size;
    let height = if height > 0 {
        height
    } else {
        let aspect = (y.1 - y.0) / (x.1 - x.0);
        ((width as f64 * aspect) as u32 + if text { 110 } else { 20 }).max(if bar { 260 } else { 120 })
    };
    let root = BitMapBackend::new(path, (width + bar_width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (main, side) = root.split_horizontally(width);
    Ok((root, main, side, text))
}

/// Draws the frame's colour bar (where text can be drawn) and writes the picture.
fn finish(
    root: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    side: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    frame: &Frame<'_>,
    text: bool,
) -> sphkit::Result<()> {
    if let (true, Some(bar)) = (text, &frame.bar) {
        draw_bar(side, bar)?;
    }
    root.present().map_err(err)
}

/// A scatter plot of coloured points (particles) with a caption, labelled axes, a legend and,
/// where the colours carry a value, a colour bar; `size.1 = 0` keeps equal axis scales.
#[allow(clippy::too_many_arguments)] // a plotting call: every argument is one visible choice
pub fn scatter(
    path: &Path,
    caption: &str,
    frame: &Frame<'_>,
    points: &[(f64, f64, RGBColor)],
    x: (f64, f64),
    y: (f64, f64),
    size: (u32, u32),
    legend: &[(&str, RGBColor)],
    marker: u32,
) -> sphkit::Result<()> {
    let (root, main, side, text) = canvas(path, frame, x, y, size)?;
    let mut chart = framed_chart(&main, caption, frame, x, y, text)?;
    chart.draw_series(points.iter().map(|&(px, py, c)| Circle::new((px, py), marker, c.filled()))).map_err(err)?;
    if text {
        for (name, c) in legend.iter() {
            let c = *c;
            chart
                .draw_series(std::iter::once(Circle::new((x.0, y.0), 0, c.filled())))
                .map_err(err)?
                .label(name.to_string())
                .legend(move |(lx, ly)| Circle::new((lx, ly), 4, c.filled()));
        }
        if !legend.is_empty() {
            chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(err)?;
        }
    }
    finish(&root, &side, frame, text)
}

/// Filled polygons (a surface's triangles, projected and drawn in the order given, so that the
/// last drawn lie on top) in data units, equal axis scales, `width` pixels wide, with the
/// frame's colour bar.
pub fn polygons(
    path: &Path,
    caption: &str,
    frame: &Frame<'_>,
    polygons: &[(Vec<(f64, f64)>, RGBColor)],
    x: (f64, f64),
    y: (f64, f64),
    width: u32,
) -> sphkit::Result<()> {
    let (root, main, side, text) = canvas(path, frame, x, y, (width, 0))?;
    let mut chart = framed_chart(&main, caption, frame, x, y, text)?;
    chart.draw_series(polygons.iter().map(|(pts, c)| Polygon::new(pts.clone(), c.filled()))).map_err(err)?;
    finish(&root, &side, frame, text)
}

/// An arrow: tail and vector, in data units.
pub type Arrow = ((f64, f64), (f64, f64));

/// Arrows `(tail, vector)` in data units over a background of coloured points (walls), equal
/// axis scales, `width` pixels wide.
#[allow(clippy::too_many_arguments)] // a plotting call: every argument is one visible choice
pub fn arrows(
    path: &Path,
    caption: &str,
    frame: &Frame<'_>,
    arrows: &[Arrow],
    background: &[(f64, f64, RGBColor)],
    x: (f64, f64),
    y: (f64, f64),
    width: u32,
) -> sphkit::Result<()> {
    let text = font_available();
    let aspect = (y.1 - y.0) / (x.1 - x.0);
    let height = ((width as f64 * aspect) as u32 + if text { 110 } else { 20 }).max(120);
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let mut chart = framed_chart(&root, caption, frame, x, y, text)?;
    chart.draw_series(background.iter().map(|&(px, py, c)| Circle::new((px, py), 2, c.filled()))).map_err(err)?;
    for &((x0, y0), (vx, vy)) in arrows {
        let tip = (x0 + vx, y0 + vy);
        // Head: two strokes at ±25° back from the tip, a third of the shaft long.
        let (c, s) = (25f64.to_radians().cos(), 25f64.to_radians().sin());
        let (bx, by) = (-vx / 3.0, -vy / 3.0);
        let left = (tip.0 + c * bx - s * by, tip.1 + s * bx + c * by);
        let right = (tip.0 + c * bx + s * by, tip.1 - s * bx + c * by);
        chart
            .draw_series(std::iter::once(PathElement::new(vec![(x0, y0), tip, left, tip, right], BLACK)))
            .map_err(err)?;
    }
    root.present().map_err(err)
}

/// Line plot of several series, with points for the second kind (e.g. SPH samples vs analytic).
pub fn lines(
    path: &Path,
    caption: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Series<'_>],
    dots: &[Series<'_>],
) -> sphkit::Result<()> {
    let text = font_available();
    let all = curves.iter().chain(dots.iter()).flat_map(|c| c.1.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in all {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !(x0.is_finite() && x1.is_finite() && y0.is_finite() && y1.is_finite()) {
        // Nothing finite to draw (plotters would spin on an infinite range): say so instead.
        return Err(sphkit::SphError::Output(format!("{}: no finite data to plot", path.display())));
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    let pad = 0.05 * (y1 - y0).max(1e-12);
    let root = BitMapBackend::new(path, (800, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let mut b = ChartBuilder::on(&root);
    b.margin(15);
    if text {
        b.caption(caption, ("sans-serif", 20)).x_label_area_size(40).y_label_area_size(60);
    }
    let mut chart = b.build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad)).map_err(err)?;
    if text {
        chart.configure_mesh().x_desc(x_label).y_desc(y_label).draw().map_err(err)?;
    }
    for (name, pts, c) in curves {
        let c = *c;
        let s = chart.draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2))).map_err(err)?;
        // An unnamed series (one of a family drawn alike) takes no legend entry.
        if text && !name.is_empty() {
            s.label(name.to_string())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
        }
    }
    for (name, pts, c) in dots {
        let c = *c;
        let s = chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled()))).map_err(err)?;
        if text {
            s.label(name.to_string()).legend(move |(x, y)| Circle::new((x + 10, y), 3, c.filled()));
        }
    }
    if text {
        chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(err)?;
    }
    root.present().map_err(err)
}

/// The legend entries for the paper's status colours.
pub fn status_legend() -> Vec<(&'static str, RGBColor)> {
    vec![
        ("wall", status_colour(LifeStatus::Wall)),
        ("mother", status_colour(LifeStatus::Mother)),
        ("new-born", status_colour(LifeStatus::NewBorn)),
        ("adult", status_colour(LifeStatus::Adult)),
        ("dying", status_colour(LifeStatus::Dying)),
        ("killer", status_colour(LifeStatus::Killer)),
    ]
}
