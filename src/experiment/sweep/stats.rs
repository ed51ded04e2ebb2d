//! The statistics a sweep merges with (docs/sweeps.md): Student-t intervals over seeds, a
//! seed-stratified percentile bootstrap over episodes, and McNemar's exact paired test.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Two-sided 97.5 % quantiles of Student's t for 1 to 30 degrees of freedom (standard tables).
const T975: [f64; 30] = [
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
    2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042,
];

/// The 97.5 % quantile of Student's t with `df` degrees of freedom: the table up to 30, then
/// the Cornish–Fisher expansion about the normal quantile (error below 1e-3 beyond 30).
pub fn t_quantile_975(df: usize) -> f64 {
    if df == 0 {
        return f64::INFINITY;
    }
    if df <= T975.len() {
        return T975[df - 1];
    }
    let z = 1.959_963_984_540_054_f64;
    let n = df as f64;
    z + (z.powi(3) + z) / (4.0 * n) + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * n * n)
}

/// A point estimate with a 95 % interval; infinite values stay infinite, missing ones `None`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Interval {
    /// The estimate.
    pub value: f64,
    /// Lower end of the 95 % interval.
    pub lo: f64,
    /// Upper end of the 95 % interval.
    pub hi: f64,
}

/// Mean of `values` (one per seed) with the 95 % Student-t interval mean ± t s/√n; one value
/// gives an unbounded interval, an infinite value an infinite mean. `None` when empty.
pub fn seed_interval(values: &[f64]) -> Option<Interval> {
    let n = values.len();
    if n == 0 {
        return None;
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    if !mean.is_finite() {
        return Some(Interval { value: mean, lo: mean, hi: mean });
    }
    if n == 1 {
        return Some(Interval { value: mean, lo: f64::NEG_INFINITY, hi: f64::INFINITY });
    }
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    let half = t_quantile_975(n - 1) * (var / n as f64).sqrt();
    Some(Interval { value: mean, lo: mean - half, hi: mean + half })
}

/// Bootstrap resamples per interval.
pub const BOOTSTRAP_RESAMPLES: usize = 1000;

/// Percentile bootstrap intervals (2.5 % and 97.5 %) of several statistics over groups of
/// observations (one group per seed), resampling with replacement within each group so every
/// resample keeps the design's episodes per seed. `statistics` gets a resample as (group,
/// index) pairs and returns each statistic's value; a `None` (e.g. no lift ran) leaves that
/// resample out of that statistic. Deterministic for a given `seed`.
pub fn stratified_bootstrap(
    group_sizes: &[usize],
    seed: u64,
    statistics: impl Fn(&[(usize, usize)]) -> Vec<Option<f64>>,
) -> Vec<Option<(f64, f64)>> {
    let total: usize = group_sizes.iter().sum();
    if total == 0 {
        return Vec::new();
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut stats: Vec<Vec<f64>> = Vec::new();
    let mut sample = Vec::with_capacity(total);
    for _ in 0..BOOTSTRAP_RESAMPLES {
        sample.clear();
        for (g, &n) in group_sizes.iter().enumerate() {
            for _ in 0..n {
                sample.push((g, rng.random_range(0..n)));
            }
        }
        let values = statistics(&sample);
        stats.resize_with(values.len().max(stats.len()), Vec::new);
        for (k, v) in values.into_iter().enumerate() {
            stats[k].extend(v);
        }
    }
    stats
        .into_iter()
        .map(|mut v| {
            v.sort_by(f64::total_cmp);
            (!v.is_empty()).then(|| (percentile(&v, 0.025), percentile(&v, 0.975)))
        })
        .collect()
}

/// The `q` quantile of ascending `sorted` by linear interpolation between order statistics.
pub fn percentile(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let (i, frac) = (pos.floor() as usize, pos - pos.floor());
    match sorted.get(i + 1) {
        Some(&next) if frac > 0.0 && sorted[i].is_finite() && next.is_finite() => sorted[i] + frac * (next - sorted[i]),
        _ => sorted[i],
    }
}

/// McNemar's exact test of paired successes: `b` pairs where only the first succeeded, `c`
/// where only the second did. The two-sided p-value 2 · P(X ≤ min(b, c)), X ~ Binomial(b + c,
/// ½), capped at 1; 1 when there are no discordant pairs.
pub fn mcnemar_exact(b: u64, c: u64) -> f64 {
    let n = b + c;
    if n == 0 {
        return 1.0;
    }
    let k = b.min(c);
    // log C(n, i) accumulated term by term; sums in linear space after subtracting n ln 2.
    let ln2n = n as f64 * std::f64::consts::LN_2;
    let mut ln_choose = 0.0_f64;
    let mut tail = 0.0_f64;
    for i in 0..=k {
        if i > 0 {
            ln_choose += ((n - i + 1) as f64).ln() - (i as f64).ln();
        }
        tail += (ln_choose - ln2n).exp();
    }
    (2.0 * tail).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantiles_join_the_normal_limit() {
        assert_eq!(t_quantile_975(1), 12.706);
        assert!((t_quantile_975(31) - 2.0395).abs() < 1e-3, "{}", t_quantile_975(31));
        assert!((t_quantile_975(60) - 2.0003).abs() < 1e-3, "{}", t_quantile_975(60));
        assert!((t_quantile_975(100_000) - 1.95996).abs() < 1e-4);
    }

    #[test]
    fn seed_interval_of_known_values() {
        // mean 2, s = 1, n = 3: half-width 4.303 / √3.
        let i = seed_interval(&[1.0, 2.0, 3.0]).unwrap();
        assert_eq!(i.value, 2.0);
        assert!((i.hi - 2.0 - 4.303 / 3f64.sqrt()).abs() < 1e-12);
        assert!((i.lo - (2.0 - 4.303 / 3f64.sqrt())).abs() < 1e-12);
        let one = seed_interval(&[0.5]).unwrap();
        assert!(one.lo.is_infinite() && one.hi.is_infinite());
        assert!(seed_interval(&[]).is_none());
        assert_eq!(seed_interval(&[1.0, f64::INFINITY]).unwrap().value, f64::INFINITY);
    }

    #[test]
    fn mcnemar_matches_binomial_tails() {
        // b = 0, c = 5: 2 · 0.5⁵ = 0.0625.
        assert!((mcnemar_exact(0, 5) - 0.0625).abs() < 1e-12);
        // b = 2, c = 8: 2 · (1 + 10 + 45) / 1024.
        assert!((mcnemar_exact(2, 8) - 112.0 / 1024.0).abs() < 1e-12);
        assert_eq!(mcnemar_exact(4, 4), 1.0);
        assert_eq!(mcnemar_exact(0, 0), 1.0);
        assert!(mcnemar_exact(0, 200) < 1e-50);
    }

    #[test]
    fn bootstrap_of_a_proportion_brackets_the_normal_interval() {
        // 400 Bernoulli observations at p = 0.3 in two groups: the interval ≈ p ± 1.96 √(p(1−p)/n).
        let data: Vec<Vec<f64>> = (0..2).map(|g| (0..200).map(|i| f64::from(((i + g) % 10) < 3)).collect()).collect();
        let sizes = [200, 200];
        let stat = |s: &[(usize, usize)]| vec![Some(s.iter().map(|&(g, i)| data[g][i]).sum::<f64>() / s.len() as f64)];
        let (lo, hi) = stratified_bootstrap(&sizes, 7, stat)[0].unwrap();
        let half = 1.96 * (0.3f64 * 0.7 / 400.0).sqrt();
        assert!((lo - (0.3 - half)).abs() < 0.015 && (hi - (0.3 + half)).abs() < 0.015, "{lo} {hi}");
        assert_eq!(stratified_bootstrap(&sizes, 7, stat), [Some((lo, hi))], "deterministic");
        assert_eq!(stratified_bootstrap(&[0], 7, stat), Vec::<Option<(f64, f64)>>::new());
    }
}
