//! The report's figures, drawn with plotters once as PNG (an embedded DejaVu Sans, through
//! ab_glyph: no system fonts needed) and once as SVG.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, Result};

/// One team's points: (x, mean, standard deviation); a line series leaves the deviation 0.
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64, f64)>,
}

/// How a figure draws its series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Means with ±1 standard-deviation bars (the dissertation's figures), log y.
    ErrorBars,
    /// Lines, linear y.
    Lines,
}

/// A figure to draw.
pub struct Figure<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub style: Style,
    pub series: &'a [Series],
}

const SIZE: (u32, u32) = (900, 540);

fn fonts() {
    static REGISTER: Once = Once::new();
    REGISTER.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
        plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).unwrap_or_else(|_| panic!("the embedded font loads"));
    });
}

/// Draws `figure` to `<stem>.png` and `<stem>.svg`.
pub fn draw(figure: &Figure, stem: &Path) -> Result<()> {
    fonts();
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    let fail = |p: &Path, e: String| Error::internal(format!("{}: cannot draw: {e}", p.display()));
    plot(BitMapBackend::new(&png, SIZE).into_drawing_area(), figure).map_err(|e| fail(&png, e))?;
    plot(SVGBackend::new(&svg, SIZE).into_drawing_area(), figure).map_err(|e| fail(&svg, e))
}

fn plot<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, f: &Figure) -> std::result::Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("{e:?}");
    root.fill(&WHITE).map_err(err)?;
    let all = || f.series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1) = all().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.0), b.max(p.0)));
    if !x0.is_finite() {
        (x0, x1) = (0.0, 1.0);
    }
    let pad = ((x1 - x0) * 0.04).max(1e-6);
    let (x0, x1) = (x0 - pad, x1 + pad);
    let mut builder = ChartBuilder::on(&root);
    builder.caption(f.title, ("sans-serif", 20)).margin(14).x_label_area_size(44).y_label_area_size(70);
    match f.style {
        Style::ErrorBars => {
            let lo = all().map(|p| p.1).filter(|&m| m > 0.0).fold(f64::INFINITY, f64::min);
            let hi = all().map(|p| p.1 + p.2).fold(1.0, f64::max);
            let lo = if lo.is_finite() { lo * 0.5 } else { 0.5 };
            let mut chart = builder.build_cartesian_2d(x0..x1, (lo..hi * 1.3).log_scale()).map_err(err)?;
            chart.configure_mesh().x_desc(f.x_label).y_desc(f.y_label).label_style(("sans-serif", 14)).draw().map_err(err)?;
            for (i, s) in f.series.iter().enumerate() {
                let color = Palette99::pick(i).to_rgba();
                chart
                    .draw_series(s.points.iter().map(|&(x, m, sd)| {
                        ErrorBar::new_vertical(x, (m - sd).max(lo), m.max(lo), (m + sd).max(lo), color.stroke_width(1), 4)
                    }))
                    .map_err(err)?;
                chart
                    .draw_series(s.points.iter().map(|&(x, m, _)| Circle::new((x, m.max(lo)), 3, color.filled())))
                    .map_err(err)?
                    .label(s.name.as_str())
                    .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 14))
                .draw()
                .map_err(err)?;
        }
        Style::Lines => {
            let hi = all().map(|p| p.1).fold(0.0, f64::max).max(1e-9) * 1.08;
            let mut chart = builder.build_cartesian_2d(x0..x1, 0.0..hi).map_err(err)?;
            chart.configure_mesh().x_desc(f.x_label).y_desc(f.y_label).label_style(("sans-serif", 14)).draw().map_err(err)?;
            for (i, s) in f.series.iter().enumerate() {
                let color = Palette99::pick(i).to_rgba();
                chart
                    .draw_series(LineSeries::new(s.points.iter().map(|&(x, y, _)| (x, y)), color.stroke_width(2)))
                    .map_err(err)?
                    .label(s.name.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 14))
                .draw()
                .map_err(err)?;
        }
    }
    root.present().map_err(err)
}
