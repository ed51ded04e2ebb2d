//! The papers' histograms: probes (bins 1..19 and ≥ 20) and μ0 (width 0.05 up to 1, and ≥ 1).

use super::record::EpisodeRecord;

/// One histogram bin: `[lo, hi)` and its count (`hi` infinite for the last bin).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bin {
    /// Lower edge (inclusive).
    pub lo: f64,
    /// Upper edge (exclusive; infinite for the overflow bin).
    pub hi: f64,
    /// Number of episodes in the bin.
    pub count: usize,
}

/// Which quantity a histogram counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Metric {
    /// Probes per grasp.
    Probes,
    /// μ0 per grasp (infinite μ0 falls into the ≥ 1 bin).
    Mu0,
}

impl Metric {
    /// The name written in `histograms.csv`.
    pub fn name(self) -> &'static str {
        match self {
            Metric::Probes => "probes",
            Metric::Mu0 => "mu0",
        }
    }
}

/// Probes histogram: bins [k, k+1) for k = 1..19, then [20, ∞).
pub fn probe_histogram(records: &[&EpisodeRecord]) -> Vec<Bin> {
    let mut bins: Vec<Bin> = (1..20).map(|k| Bin { lo: k as f64, hi: (k + 1) as f64, count: 0 }).collect();
    bins.push(Bin { lo: 20.0, hi: f64::INFINITY, count: 0 });
    for r in records {
        let idx = (r.probes.max(1) as usize - 1).min(19);
        bins[idx].count += 1;
    }
    bins
}

/// μ0 histogram: 20 bins of width 0.05 over [0, 1), then [1, ∞) (including infinite μ0).
pub fn mu0_histogram(records: &[&EpisodeRecord]) -> Vec<Bin> {
    let mut bins: Vec<Bin> =
        (0..20).map(|k| Bin { lo: k as f64 * 0.05, hi: (k + 1) as f64 * 0.05, count: 0 }).collect();
    bins.push(Bin { lo: 1.0, hi: f64::INFINITY, count: 0 });
    for r in records {
        let m = r.mu0.unwrap_or(f64::INFINITY).max(0.0);
        let idx = if m >= 1.0 { 20 } else { ((m / 0.05).floor() as usize).min(19) };
        bins[idx].count += 1;
    }
    bins
}

/// The histogram of `metric` over `records`.
pub fn histogram(metric: Metric, records: &[&EpisodeRecord]) -> Vec<Bin> {
    match metric {
        Metric::Probes => probe_histogram(records),
        Metric::Mu0 => mu0_histogram(records),
    }
}

/// `histograms.csv`: `condition,metric,bin_lo,bin_hi,count` for every condition (in order).
pub fn histograms_csv(conditions: &[(String, Vec<&EpisodeRecord>)]) -> String {
    let mut out = String::from("condition,metric,bin_lo,bin_hi,count\n");
    for (name, recs) in conditions {
        for metric in [Metric::Probes, Metric::Mu0] {
            for b in histogram(metric, recs) {
                let hi = if b.hi.is_finite() { format!("{}", round6(b.hi)) } else { "inf".into() };
                out += &format!("{name},{},{},{hi},{}\n", metric.name(), round6(b.lo), b.count);
            }
        }
    }
    out
}

fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::metrics::tests::record;
    use crate::object::Category;

    #[test]
    fn bins_put_extremes_in_the_overflow_bins() {
        let recs = [
            record("a", Category::Cube, Some(0.0), 1),
            record("a", Category::Cube, Some(0.051), 19),
            record("a", Category::Cube, Some(1.0), 20),
            record("a", Category::Cube, None, 30),
        ];
        let refs: Vec<&EpisodeRecord> = recs.iter().collect();
        let p = probe_histogram(&refs);
        assert_eq!(p.len(), 20);
        assert_eq!((p[0].count, p[18].count, p[19].count), (1, 1, 2));
        let m = mu0_histogram(&refs);
        assert_eq!(m.len(), 21);
        assert_eq!((m[0].count, m[1].count, m[20].count), (1, 1, 2));
        let csv = histograms_csv(&[("a".into(), refs)]);
        assert!(csv.contains("a,probes,20,inf,2\n") && csv.contains("a,mu0,0.05,0.1,1\n"), "{csv}");
        assert_eq!(csv.lines().count(), 1 + 20 + 21);
    }
}
