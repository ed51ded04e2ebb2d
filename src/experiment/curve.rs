//! Learning curves: rolling good rate, median μ0 and mean probes over episodes.

use super::plot::Series;
use super::record::EpisodeRecord;
use crate::grading::MetricsParams;

/// One point of a learning curve (over the `window` episodes ending at `episode`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    /// Index of the last episode in the window (1-based count of episodes so far).
    pub episode: usize,
    /// Fraction of good grasps in the window.
    pub good_rate: f64,
    /// Median μ0 in the window (infinite values sort last; may be infinite).
    pub mu0_median: f64,
    /// Mean probes in the window.
    pub probes_mean: f64,
    /// Fraction of cued (not blind) grasps in the window.
    pub cued_rate: f64,
}

/// The rolling curve of `records` (in episode order) over a trailing window.
pub fn learning_curve(records: &[&EpisodeRecord], params: &MetricsParams) -> Vec<CurvePoint> {
    let w = params.curve_window.max(1) as usize;
    (1..=records.len())
        .map(|end| {
            let win = &records[end.saturating_sub(w)..end];
            let n = win.len() as f64;
            let mut mu0: Vec<f64> = win.iter().map(|r| r.mu0.unwrap_or(f64::INFINITY)).collect();
            mu0.sort_by(f64::total_cmp);
            let mid = mu0.len() / 2;
            let mu0_median = if mu0.len() % 2 == 1 { mu0[mid] } else { (mu0[mid - 1] + mu0[mid]) / 2.0 };
            CurvePoint {
                episode: end,
                good_rate: win.iter().filter(|r| r.mu0.is_some_and(|m| m < params.good_mu0)).count() as f64 / n,
                mu0_median,
                probes_mean: win.iter().map(|r| r.probes as f64).sum::<f64>() / n,
                cued_rate: win.iter().filter(|r| r.cued).count() as f64 / n,
            }
        })
        .collect()
}

/// `learning_curve.csv`: `condition,episode,good_rate,mu0_median,probes_mean,cued_rate`.
pub fn curve_csv(curves: &[(String, Vec<CurvePoint>)]) -> String {
    let mut out = String::from("condition,episode,good_rate,mu0_median,probes_mean,cued_rate\n");
    for (name, pts) in curves {
        for p in pts {
            let med = if p.mu0_median.is_finite() { format!("{:.6}", p.mu0_median) } else { "inf".into() };
            out += &format!("{name},{},{:.6},{med},{:.6},{:.6}\n", p.episode, p.good_rate, p.probes_mean, p.cued_rate);
        }
    }
    out
}

/// The three panels of `learning_curve.png` (good rate, median μ0, mean probes).
pub fn curve_panels(curves: &[(String, Vec<CurvePoint>)], window: u32) -> Vec<(String, Vec<Series>)> {
    let panel = |title: &str, f: &dyn Fn(&CurvePoint) -> f64| {
        let series =
            curves.iter().map(|(n, pts)| (n.clone(), pts.iter().map(|p| (p.episode as f64, f(p))).collect())).collect();
        (format!("{title} (rolling over {window} episodes)"), series)
    };
    vec![
        panel("good rate (mu0 < good_mu0)", &|p| p.good_rate),
        panel("median mu0", &|p| p.mu0_median.min(1.5)),
        panel("mean probes", &|p| p.probes_mean),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::metrics::tests::record;
    use crate::object::Category;

    #[test]
    fn rolling_window_tracks_improvement() {
        let recs: Vec<EpisodeRecord> = (0..100)
            .map(|i| {
                record("online", Category::Cube, Some(if i < 50 { 0.6 } else { 0.1 }), if i < 50 { 10 } else { 2 })
            })
            .collect();
        let refs: Vec<&EpisodeRecord> = recs.iter().collect();
        let params = MetricsParams { curve_window: 20, ..MetricsParams::default() };
        let c = learning_curve(&refs, &params);
        assert_eq!(c.len(), 100);
        assert_eq!(c[19].good_rate, 0.0);
        assert_eq!(c[99].good_rate, 1.0);
        assert_eq!(c[59].good_rate, 0.5);
        assert_eq!(c[99].probes_mean, 2.0);
        let csv = curve_csv(&[("online".into(), c)]);
        assert_eq!(csv.lines().count(), 101);
    }
}
