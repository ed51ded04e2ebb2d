//! `sweep.png`: each merged metric against the first swept key, a line per condition with its
//! 95 % band, and for more keys one row of panels per combination of the others (small
//! multiples). Bands are the interval over seeds, or the bootstrap one with a single seed.

use image::RgbImage;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::merge::{MetricDef, PointStats, SweepSummary, METRICS};
use crate::experiment::plot::{plot_err, register_font, PlotError};

const PALETTE: [RGBColor; 5] = [
    RGBColor(70, 110, 170),
    RGBColor(190, 90, 60),
    RGBColor(60, 150, 80),
    RGBColor(120, 80, 160),
    RGBColor(90, 90, 90),
];

/// One plotted point: x, the mean, and its band when there is one.
type Mark = (f64, f64, Option<(f64, f64)>);

/// The x coordinate of each value of the first key: the numbers themselves when every value
/// is a number, else the values' positions (labelled by the caption).
fn x_positions(values: &[String]) -> Vec<f64> {
    let nums: Option<Vec<f64>> = values.iter().map(|v| v.parse::<f64>().ok().filter(|x| x.is_finite())).collect();
    nums.unwrap_or_else(|| (0..values.len()).map(|i| i as f64).collect())
}

/// The band of one metric at one point: the seed interval when bounded, else the bootstrap.
fn band(p: &PointStats, cond: &str, metric: &str) -> Option<(f64, f64)> {
    let st = p.conditions.get(cond)?.metrics.get(metric)?;
    let bounded = |c: [f64; 2]| (c[0].is_finite() && c[1].is_finite()).then_some((c[0], c[1]));
    st.seed_ci.and_then(bounded).or_else(|| st.bootstrap_ci.and_then(bounded))
}

/// What one panel shows: a metric over the points of one row.
struct Panel<'a> {
    metric: &'a MetricDef,
    points: Vec<&'a PointStats>,
    first_values: &'a [String],
    xs: &'a [f64],
    x_range: (f64, f64),
    x_desc: String,
    title: String,
    conditions: &'a [String],
    legend: bool,
}

impl Panel<'_> {
    /// The marks of `cond` in this panel, in point order.
    fn marks(&self, cond: &str) -> Vec<Mark> {
        self.points
            .iter()
            .filter_map(|p| {
                let x = self.xs[self.first_values.iter().position(|v| Some(v) == p.values.first())?];
                let y = p.conditions.get(cond)?.metrics.get(self.metric.name)?.mean?;
                y.is_finite().then(|| (x, y, band(p, cond, self.metric.name)))
            })
            .collect()
    }

    fn draw(&self, area: &DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), PlotError> {
        let all: Vec<Mark> = self.conditions.iter().flat_map(|c| self.marks(c)).collect();
        let top = all.iter().map(|&(_, y, b)| b.map_or(y, |b| b.1.max(y))).fold(0.0, f64::max);
        let ymax = if self.metric.name.ends_with("_rate") {
            1.05
        } else if top > 0.0 {
            top * 1.1
        } else {
            1.0
        };
        let mut chart = ChartBuilder::on(area)
            .caption(&self.title, ("sans-serif", 13))
            .margin(6)
            .x_label_area_size(28)
            .y_label_area_size(40)
            .build_cartesian_2d(self.x_range.0..self.x_range.1, 0.0..ymax)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc(self.x_desc.clone())
            .x_labels(6)
            .y_labels(6)
            .light_line_style(WHITE)
            .label_style(("sans-serif", 10))
            .draw()
            .map_err(plot_err)?;
        for (ci, cond) in self.conditions.iter().enumerate() {
            let c = PALETTE[ci % PALETTE.len()];
            let marks = self.marks(cond);
            let upper: Vec<(f64, f64)> = marks.iter().filter_map(|&(x, _, b)| b.map(|b| (x, b.1.min(ymax)))).collect();
            let lower: Vec<(f64, f64)> = marks.iter().filter_map(|&(x, _, b)| b.map(|b| (x, b.0.max(0.0)))).collect();
            if upper.len() >= 2 {
                let poly: Vec<(f64, f64)> = upper.iter().copied().chain(lower.iter().rev().copied()).collect();
                chart.draw_series(std::iter::once(Polygon::new(poly, c.mix(0.18)))).map_err(plot_err)?;
            }
            let line: Vec<(f64, f64)> = marks.iter().map(|&(x, y, _)| (x, y)).collect();
            chart
                .draw_series(LineSeries::new(line.clone(), c.stroke_width(2)))
                .map_err(plot_err)?
                .label(cond.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2)));
            chart.draw_series(line.iter().map(|&p| Circle::new(p, 3, c.filled()))).map_err(plot_err)?;
        }
        if self.legend {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::LowerLeft)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 10))
                .draw()
                .map_err(plot_err)?;
        }
        Ok(())
    }
}

/// Draws the merged sweep.
pub fn sweep_png(s: &SweepSummary) -> Result<RgbImage, PlotError> {
    register_font();
    let first = s.grid.first().map(|g| g.values.clone()).unwrap_or_default();
    let xs = x_positions(&first);
    let key = s.grid.first().map_or("", |g| g.key.as_str());
    let x_desc =
        if first.iter().all(|v| v.parse::<f64>().is_ok()) { key.to_string() } else { format!("{key} (value index)") };
    let (lo, hi) = xs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.5 };
    let x_range = if lo.is_finite() { (lo - pad, hi + pad) } else { (0.0, 1.0) };
    // Rows: one per combination of the other keys' values, in the order points appear.
    let mut rows: Vec<Vec<String>> = Vec::new();
    for p in &s.points {
        let rest = p.values.get(1..).unwrap_or(&[]).to_vec();
        if !rows.contains(&rest) {
            rows.push(rest);
        }
    }
    if rows.is_empty() {
        rows.push(Vec::new());
    }
    let conditions: Vec<String> = s.points.first().map(|p| p.conditions.keys().cloned().collect()).unwrap_or_default();
    let (pw, ph) = (300u32, 230u32);
    let (w, h) = (pw * METRICS.len() as u32, ph * rows.len() as u32);
    let mut buf = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let areas = root.split_evenly((rows.len(), METRICS.len()));
        for (ri, rest) in rows.iter().enumerate() {
            let suffix: Vec<String> = s
                .grid
                .iter()
                .skip(1)
                .zip(rest)
                .map(|(g, v)| format!("{}={v}", g.key.rsplit('.').next().unwrap_or(&g.key)))
                .collect();
            for (mi, metric) in METRICS.iter().enumerate() {
                let title = if suffix.is_empty() {
                    metric.name.to_string()
                } else {
                    format!("{} ({})", metric.name, suffix.join(", "))
                };
                let panel = Panel {
                    metric,
                    points: s.points.iter().filter(|p| p.values.get(1..).unwrap_or(&[]) == rest.as_slice()).collect(),
                    first_values: &first,
                    xs: &xs,
                    x_range,
                    x_desc: x_desc.clone(),
                    title,
                    conditions: &conditions,
                    legend: mi == 0,
                };
                panel.draw(&areas[ri * METRICS.len() + mi])?;
            }
        }
        root.present().map_err(plot_err)?;
    }
    RgbImage::from_raw(w, h, buf).ok_or_else(|| PlotError("buffer size".into()))
}
