//! The grasp-point classifier: Saxena's features and a logistic model, applied densely to an
//! image (a probability map), and the examples one training view contributes.

use image::GrayImage;
use rand::RngExt;
use serde::{Deserialize, Serialize};

use super::error::ReachError;
use super::features::{FeatureMaps, DIM};
use super::labels::{contains, smoothed_label};
use super::logistic::{Examples, FitReport, LogisticModel};
use super::params::ReachParams;

/// Smoothed labels below this count as negatives when drawing examples.
const NEGATIVE_BELOW: f64 = 0.02;
/// Radius around the grasping point's image within which half the negatives are drawn (px):
/// the hard negatives, on and beside the object.
const NEAR_RADIUS_PX: f64 = 24.0;

/// P(patch holds the grasping point's image) at every evaluation location of one image.
#[derive(Debug, Clone, PartialEq)]
pub struct ProbabilityMap {
    /// Locations per row and column.
    pub grid: [usize; 2],
    /// Spacing of the locations (px).
    pub stride: usize,
    /// Row-major probabilities.
    pub values: Vec<f32>,
}

impl ProbabilityMap {
    /// Bilinear probability at pixel coordinates `px` (clamped to the grid).
    pub fn at(&self, px: [f64; 2]) -> f64 {
        let [gw, gh] = self.grid;
        let half = (self.stride as f64 - 1.0) / 2.0;
        let g = [0, 1].map(|k| ((px[k] - half) / self.stride as f64).clamp(0.0, (self.grid[k] - 1) as f64));
        let (x0, y0) = ((g[0] as usize).min(gw.saturating_sub(2)), (g[1] as usize).min(gh.saturating_sub(2)));
        let (fx, fy) = (g[0] - x0 as f64, g[1] - y0 as f64);
        let v = |x: usize, y: usize| self.values[y.min(gh - 1) * gw + x.min(gw - 1)] as f64;
        let top = v(x0, y0) + fx * (v(x0 + 1, y0) - v(x0, y0));
        let bottom = v(x0, y0 + 1) + fx * (v(x0 + 1, y0 + 1) - v(x0, y0 + 1));
        top + fy * (bottom - top)
    }

    /// The most probable location: its pixel coordinates, refined to the probability-weighted
    /// centroid of its 3×3 neighbourhood, and its probability.
    pub fn peak(&self) -> ([f64; 2], f64) {
        let [gw, gh] = self.grid;
        let (best, p) =
            self.values.iter().enumerate().fold((0, f32::MIN), |m, (i, &v)| if v > m.1 { (i, v) } else { m });
        let (bx, by) = ((best % gw) as isize, (best / gw) as isize);
        let (mut sx, mut sy, mut sw) = (0.0, 0.0, 0.0);
        for dy in -1..=1 {
            for dx in -1..=1 {
                let (x, y) = (bx + dx, by + dy);
                if x < 0 || y < 0 || x >= gw as isize || y >= gh as isize {
                    continue;
                }
                let w = self.values[y as usize * gw + x as usize] as f64;
                sx += w * FeatureMaps::centre(x as usize, self.stride);
                sy += w * FeatureMaps::centre(y as usize, self.stride);
                sw += w;
            }
        }
        if sw > 0.0 {
            ([sx / sw, sy / sw], p as f64)
        } else {
            // An all-zero neighbourhood (probabilities that underflowed): the location itself.
            ([FeatureMaps::centre(bx as usize, self.stride), FeatureMaps::centre(by as usize, self.stride)], p as f64)
        }
    }
}

/// The fitted classifier with the feature settings it was trained under.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspPointClassifier {
    /// Patch side (px).
    pub patch_px: u32,
    /// Evaluation stride (px).
    pub stride_px: u32,
    /// The logistic model on the 459 features.
    pub model: LogisticModel,
    /// How the fit went.
    pub fit: FitReport,
    /// Training examples used.
    pub examples: usize,
}

impl GraspPointClassifier {
    /// Fits the classifier to `examples` under `params`.
    pub fn fit(examples: &Examples, params: &ReachParams) -> Result<Self, ReachError> {
        let (model, fit) = LogisticModel::fit(examples, params.ridge, params.max_iterations)?;
        Ok(Self { patch_px: params.patch_px, stride_px: params.stride_px, model, fit, examples: examples.len() })
    }

    /// Checks that a saved classifier fits `params` (same features).
    pub fn check(&self, params: &ReachParams) -> Result<(), ReachError> {
        if self.model.weights.len() != DIM || self.model.mean.len() != DIM || self.model.scale.len() != DIM {
            return Err(ReachError::Mismatch(format!("{} weights, expected {DIM}", self.model.weights.len())));
        }
        if (self.patch_px, self.stride_px) != (params.patch_px, params.stride_px) {
            return Err(ReachError::Mismatch(format!(
                "trained with reach.patch_px = {}, reach.stride_px = {}; the scene has {} and {}",
                self.patch_px, self.stride_px, params.patch_px, params.stride_px
            )));
        }
        Ok(())
    }

    /// The image's feature maps under this classifier's settings.
    pub fn features(&self, image: &GrayImage) -> FeatureMaps {
        FeatureMaps::new(image, self.patch_px as usize, self.stride_px as usize)
    }

    /// The probability map of `image`.
    pub fn probability_map(&self, image: &GrayImage) -> ProbabilityMap {
        let maps = self.features(image);
        let model = self.model.folded();
        let [gw, gh] = maps.grid;
        let mut x = vec![0.0f32; DIM];
        let mut values = Vec::with_capacity(gw * gh);
        for gy in 0..gh {
            for gx in 0..gw {
                maps.vector(gx, gy, &mut x);
                values.push(model.probability(&x) as f32);
            }
        }
        ProbabilityMap { grid: maps.grid, stride: maps.stride, values }
    }
}

/// The labelled locations one training view contributes: every location whose smoothed label
/// reaches `NEGATIVE_BELOW`, and `negatives` others, half drawn near the point's image and
/// half anywhere. Targets are the smoothed labels; weights are 1 (balanced later).
pub fn view_examples(
    maps: &FeatureMaps,
    point_px: [f64; 2],
    patch: f64,
    sigma_px: f64,
    negatives: usize,
    rng: &mut impl RngExt,
) -> Examples {
    let [gw, gh] = maps.grid;
    let mut out = Examples::new(DIM);
    let mut x = vec![0.0f32; DIM];
    let loc = |gx: usize, gy: usize| [FeatureMaps::centre(gx, maps.stride), FeatureMaps::centre(gy, maps.stride)];
    for gy in 0..gh {
        for gx in 0..gw {
            let t = smoothed_label(loc(gx, gy), point_px, patch, sigma_px);
            if t >= NEGATIVE_BELOW {
                maps.vector(gx, gy, &mut x);
                out.push(&x, t, 1.0);
            }
        }
    }
    for k in 0..negatives {
        // Always two draws per negative; rejected draws (labels too high) are skipped.
        let (u, v) = (rng.random::<f64>(), rng.random::<f64>());
        let (gx, gy) = if k % 2 == 0 {
            ((u * gw as f64) as usize, (v * gh as f64) as usize)
        } else {
            near_location(maps, point_px, u, v)
        };
        let (gx, gy) = (gx.min(gw - 1), gy.min(gh - 1));
        let t = smoothed_label(loc(gx, gy), point_px, patch, sigma_px);
        if t < NEGATIVE_BELOW {
            maps.vector(gx, gy, &mut x);
            out.push(&x, t, 1.0);
        }
    }
    out
}

/// Reweights `data` so that label mass and non-label mass weigh the same (the classes
/// balanced): example weight α t + β (1 − t) with target α t / (α t + β (1 − t)).
pub fn balance(data: &mut Examples) {
    let pos: f64 = data.targets.iter().sum();
    let neg = data.len() as f64 - pos;
    if pos <= 0.0 || neg <= 0.0 {
        return;
    }
    let (alpha, beta) = (0.5 / pos, 0.5 / neg);
    let scale = data.len() as f64; // keep weights near 1
    for (t, w) in data.targets.iter_mut().zip(data.weights.iter_mut()) {
        let weight = alpha * *t + beta * (1.0 - *t);
        *t = alpha * *t / weight;
        *w = weight * scale;
    }
}

/// The location nearest to a point drawn uniformly from the disc of [`NEAR_RADIUS_PX`]
/// around `point_px`, from two uniform draws `u`, `v`.
fn near_location(maps: &FeatureMaps, point_px: [f64; 2], u: f64, v: f64) -> (usize, usize) {
    let (r, a) = (NEAR_RADIUS_PX * u.sqrt(), std::f64::consts::TAU * v);
    let half = (maps.stride as f64 - 1.0) / 2.0;
    let g = |c: f64, n: usize| (((c - half) / maps.stride as f64).round().max(0.0) as usize).min(n - 1);
    (g(point_px[0] + r * a.cos(), maps.grid[0]), g(point_px[1] + r * a.sin(), maps.grid[1]))
}

/// Balanced accuracy counts on one held-out view (its feature `maps`): every location whose
/// patch holds the exact image of the point (positives) and as many others (negatives),
/// drawn uniformly over the image, or near the point when `near_only`, classified at
/// p ≥ 0.5. Returns (positives right, positives, negatives right, negatives).
pub fn view_accuracy(
    classifier: &GraspPointClassifier,
    maps: &FeatureMaps,
    point_px: [f64; 2],
    near_only: bool,
    rng: &mut impl RngExt,
) -> [usize; 4] {
    let [gw, gh] = maps.grid;
    let patch = classifier.patch_px as f64;
    let model = classifier.model.folded();
    let mut x = vec![0.0f32; DIM];
    let loc = |gx: usize, gy: usize| [FeatureMaps::centre(gx, maps.stride), FeatureMaps::centre(gy, maps.stride)];
    let mut counts = [0usize; 4];
    for gy in 0..gh {
        for gx in 0..gw {
            if contains(loc(gx, gy), point_px, patch) {
                maps.vector(gx, gy, &mut x);
                counts[1] += 1;
                counts[0] += (model.probability(&x) >= 0.5) as usize;
            }
        }
    }
    let mut drawn = 0;
    for _ in 0..100 * counts[1].max(1) {
        if drawn == counts[1] {
            break;
        }
        let (u, v) = (rng.random::<f64>(), rng.random::<f64>());
        let (gx, gy) = if near_only {
            near_location(maps, point_px, u, v)
        } else {
            (((u * gw as f64) as usize).min(gw - 1), ((v * gh as f64) as usize).min(gh - 1))
        };
        if contains(loc(gx, gy), point_px, patch) {
            continue;
        }
        maps.vector(gx, gy, &mut x);
        counts[3] += 1;
        counts[2] += (model.probability(&x) < 0.5) as usize;
        drawn += 1;
    }
    counts
}
