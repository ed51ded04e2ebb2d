//! Deterministic random streams.
//!
//! Every stage of an episode draws from its own stream derived from
//! (run seed, episode index, stage), so an episode can be replayed alone and
//! two conditions can face the very same object and noise.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The random generator used throughout preshape (seedable, portable).
pub type PreshapeRng = ChaCha8Rng;

/// The stages of an episode that consume randomness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Stage {
    /// Sampling the object (category, dimensions, pose, albedo).
    Object = 1,
    /// Rendering (table texture phase, pixel noise).
    Render = 2,
    /// Fingertip sensor noise.
    Sensor = 3,
    /// The pre-shape source (blind azimuths, learner's feature sampling).
    Cue = 4,
    /// The haptic controller (tie breaks, perturbations).
    Controller = 5,
    /// Learning updates (mixture restarts, feature generation).
    Learn = 6,
    /// The reach cue: camera-pose errors and the oblique views' texture and noise.
    Reach = 7,
}

/// SplitMix64 finaliser: a bijective mixer with good avalanche.
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The stream of `stage` in episode `episode` of the run seeded by `seed`.
pub fn stream(seed: u64, episode: u64, stage: Stage) -> PreshapeRng {
    let key = splitmix64(splitmix64(splitmix64(seed) ^ episode) ^ stage as u64);
    PreshapeRng::seed_from_u64(key)
}

/// A standard normal deviate (Box–Muller; one of the pair is discarded so
/// that the number of draws per call is fixed, which keeps streams aligned).
pub fn standard_normal(rng: &mut impl RngExt) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// A normal deviate N(mean, std²) truncated to [lo, hi] by rejection.
///
/// Falls back to clamping after 64 rejections so a badly placed window can
/// never hang (validation keeps windows within a few σ of the mean).
pub fn truncated_normal(rng: &mut impl RngExt, mean: f64, std: f64, lo: f64, hi: f64) -> f64 {
    for _ in 0..64 {
        let x = mean + std * standard_normal(rng);
        if (lo..=hi).contains(&x) {
            return x;
        }
    }
    mean.clamp(lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_differ_by_stage_episode_and_seed_and_repeat() {
        let draw = |s, e, st| stream(s, e, st).random::<u64>();
        assert_eq!(draw(1, 0, Stage::Object), draw(1, 0, Stage::Object));
        assert_ne!(draw(1, 0, Stage::Object), draw(1, 0, Stage::Render));
        assert_ne!(draw(1, 0, Stage::Object), draw(1, 1, Stage::Object));
        assert_ne!(draw(1, 0, Stage::Object), draw(2, 0, Stage::Object));
    }

    #[test]
    fn standard_normal_has_unit_moments() {
        let mut rng = stream(7, 0, Stage::Learn);
        let n = 20_000;
        let xs: Vec<f64> = (0..n).map(|_| standard_normal(&mut rng)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.03, "mean {mean}");
        assert!((var - 1.0).abs() < 0.03, "var {var}");
    }

    #[test]
    fn truncated_normal_stays_in_window() {
        let mut rng = stream(3, 0, Stage::Object);
        for _ in 0..1000 {
            let x = truncated_normal(&mut rng, 0.05, 0.003, 0.041, 0.059);
            assert!((0.041..=0.059).contains(&x));
        }
    }
}
