//! Figures as images: the papers' Fig. 9 histogram layout and learning curves.
//!
//! Drawn with plotters into an in-memory RGB buffer (text with the bundled
//! DejaVu Sans Mono font); saving is the caller's job.

use std::sync::Once;

use image::RgbImage;
use plotters::prelude::*;

use super::histogram::{histogram, Metric};
use super::record::EpisodeRecord;

const FONT: &[u8] = include_bytes!("fonts/DejaVuSansMono.ttf");

pub(crate) fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bundled font is a valid TrueType file; failure would leave plots without text only.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Errors while drawing a figure (plotters' backend errors, as text).
#[derive(Debug, thiserror::Error)]
#[error("drawing failed: {0}")]
pub struct PlotError(pub(crate) String);

pub(crate) fn plot_err<E: std::fmt::Debug>(e: E) -> PlotError {
    PlotError(format!("{e:?}"))
}

/// The histogram figure: one column per condition, rows probes and μ0
/// (rightmost bins: ≥ 20 probes, μ0 ≥ 1), like the papers' Figure 9.
pub fn histograms_png(conditions: &[(String, Vec<&EpisodeRecord>)]) -> Result<RgbImage, PlotError> {
    register_font();
    let cols = conditions.len().max(1) as u32;
    let (cw, rh) = (320u32, 240u32);
    let (w, h) = (cw * cols, rh * 2);
    let mut buf = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let panels = root.split_evenly((2, cols as usize));
        for (ci, (name, recs)) in conditions.iter().enumerate() {
            for (ri, metric) in [Metric::Probes, Metric::Mu0].into_iter().enumerate() {
                let area = &panels[ri * cols as usize + ci];
                let bins = histogram(metric, recs);
                let ymax = bins.iter().map(|b| b.count).max().unwrap_or(0).max(1) as f64 * 1.1;
                let nb = bins.len() as f64;
                let (label, xlab) = match metric {
                    Metric::Probes => ("probes", "probes (last bin: >= 20)"),
                    Metric::Mu0 => ("mu0", "mu0 (last bin: >= 1)"),
                };
                let mut chart = ChartBuilder::on(area)
                    .caption(format!("{name}: {label} (n = {})", recs.len()), ("sans-serif", 15))
                    .margin(6)
                    .x_label_area_size(30)
                    .y_label_area_size(36)
                    .build_cartesian_2d(0.0..nb, 0.0..ymax)
                    .map_err(plot_err)?;
                let fmt_x = move |x: &f64| match metric {
                    Metric::Probes => format!("{}", *x as i64 + 1),
                    Metric::Mu0 => format!("{:.1}", *x * 0.05),
                };
                chart
                    .configure_mesh()
                    .disable_mesh()
                    .x_desc(xlab)
                    .x_labels(6)
                    .y_labels(5)
                    .x_label_formatter(&fmt_x)
                    .label_style(("sans-serif", 11))
                    .draw()
                    .map_err(plot_err)?;
                let color = if ri == 0 { RGBColor(70, 110, 170) } else { RGBColor(190, 90, 60) };
                chart
                    .draw_series(bins.iter().enumerate().map(|(i, b)| {
                        Rectangle::new([(i as f64 + 0.1, 0.0), (i as f64 + 0.9, b.count as f64)], color.filled())
                    }))
                    .map_err(plot_err)?;
            }
        }
        root.present().map_err(plot_err)?;
    }
    RgbImage::from_raw(w, h, buf).ok_or_else(|| PlotError("buffer size".into()))
}

/// One series of a learning curve: name, and (episode, value) points.
pub type Series = (String, Vec<(f64, f64)>);

/// Learning curves: one panel per quantity (good rate, median μ0, mean probes), series per condition.
pub fn learning_curve_png(panels: &[(String, Vec<Series>)]) -> Result<RgbImage, PlotError> {
    register_font();
    let (w, ph) = (720u32, 220u32);
    let h = ph * panels.len().max(1) as u32;
    let mut buf = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let areas = root.split_evenly((panels.len().max(1), 1));
        let palette = [RGBColor(70, 110, 170), RGBColor(190, 90, 60), RGBColor(60, 150, 80), RGBColor(120, 80, 160)];
        for ((title, series), area) in panels.iter().zip(areas.iter()) {
            let xmax = series.iter().flat_map(|s| s.1.iter().map(|p| p.0)).fold(1.0, f64::max);
            let ymax =
                series.iter().flat_map(|s| s.1.iter().map(|p| p.1)).filter(|v| v.is_finite()).fold(0.0, f64::max);
            let ymax = if ymax <= 0.0 { 1.0 } else { ymax * 1.1 };
            let mut chart = ChartBuilder::on(area)
                .caption(title, ("sans-serif", 15))
                .margin(6)
                .x_label_area_size(26)
                .y_label_area_size(44)
                .build_cartesian_2d(0.0..xmax, 0.0..ymax)
                .map_err(plot_err)?;
            chart.configure_mesh().x_desc("episode").label_style(("sans-serif", 11)).draw().map_err(plot_err)?;
            for (i, (name, pts)) in series.iter().enumerate() {
                let c = palette[i % palette.len()];
                chart
                    .draw_series(LineSeries::new(pts.iter().copied().filter(|p| p.1.is_finite()), c.stroke_width(2)))
                    .map_err(plot_err)?
                    .label(name.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2)));
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 11))
                .draw()
                .map_err(plot_err)?;
        }
        root.present().map_err(plot_err)?;
    }
    RgbImage::from_raw(w, h, buf).ok_or_else(|| PlotError("buffer size".into()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::metrics::tests::record;
    use crate::object::Category;

    #[test]
    fn histogram_figure_has_a_column_per_condition_and_draws_bars() {
        let recs: Vec<EpisodeRecord> =
            (0..20).map(|i| record("h", Category::Cube, Some(0.03 * i as f64), i + 1)).collect();
        let refs: Vec<&EpisodeRecord> = recs.iter().collect();
        let img = histograms_png(&[("a".into(), refs.clone()), ("b".into(), refs)]).unwrap();
        assert_eq!((img.width(), img.height()), (640, 480));
        let colored = img.pixels().filter(|p| p[0] == 70 && p[1] == 110 && p[2] == 170).count();
        assert!(colored > 500, "{colored} bar pixels");
    }
}
