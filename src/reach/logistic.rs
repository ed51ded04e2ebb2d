//! Logistic regression by maximum likelihood (Saxena et al. 2006, Eq. 3): Newton's method
//! (iteratively reweighted least squares) with a small ridge, on standardised features.
//!
//! Targets may be fractional (the pose-smoothed labels of [`super::labels`]) and examples
//! weighted (classes balanced). The Hessian is accumulated over fixed chunks of examples that
//! are summed in order, so the fit is the same bit for bit whatever the number of threads.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::error::ReachError;

/// Examples per Hessian chunk (fixed: it, not the thread count, decides the summation order).
const CHUNK: usize = 512;

/// A fitted model: σ(w · (x − μ)/s + b).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LogisticModel {
    /// Feature means of the training set.
    pub mean: Vec<f64>,
    /// Feature standard deviations of the training set (1 where a feature is constant).
    pub scale: Vec<f64>,
    /// Weights on the standardised features.
    pub weights: Vec<f64>,
    /// Intercept.
    pub bias: f64,
}

/// How the fit went.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitReport {
    /// Newton iterations taken.
    pub iterations: u32,
    /// Final penalised negative log-likelihood per unit of example weight.
    pub loss: f64,
    /// Whether the largest Newton step fell below the tolerance.
    pub converged: bool,
}

/// Training examples: `rows` of `dim` features, a target in [0, 1] and a weight each.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Examples {
    /// Feature dimension.
    pub dim: usize,
    /// Row-major features.
    pub rows: Vec<f32>,
    /// Targets in [0, 1].
    pub targets: Vec<f64>,
    /// Example weights (> 0).
    pub weights: Vec<f64>,
}

impl Examples {
    /// No examples of dimension `dim`.
    pub fn new(dim: usize) -> Self {
        Self { dim, ..Self::default() }
    }

    /// Number of examples.
    pub fn len(&self) -> usize {
        self.targets.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.targets.is_empty()
    }

    /// Appends one example.
    pub fn push(&mut self, row: &[f32], target: f64, weight: f64) {
        self.rows.extend_from_slice(row);
        self.targets.push(target);
        self.weights.push(weight);
    }

    /// Appends all of `other`.
    pub fn extend(&mut self, other: &Examples) {
        self.rows.extend_from_slice(&other.rows);
        self.targets.extend_from_slice(&other.targets);
        self.weights.extend_from_slice(&other.weights);
    }

    fn row(&self, i: usize) -> &[f32] {
        &self.rows[i * self.dim..(i + 1) * self.dim]
    }
}

fn sigmoid(a: f64) -> f64 {
    if a >= 0.0 {
        1.0 / (1.0 + (-a).exp())
    } else {
        let e = a.exp();
        e / (1.0 + e)
    }
}

/// ln(1 + eᵃ), stable.
fn softplus(a: f64) -> f64 {
    if a > 0.0 {
        a + (-a).exp().ln_1p()
    } else {
        a.exp().ln_1p()
    }
}

/// A model with its standardisation folded into the weights, for dense evaluation:
/// σ(v · x + c) with v = w / s and c = b − Σ w μ / s.
#[derive(Debug, Clone, PartialEq)]
pub struct FoldedModel {
    weights: Vec<f32>,
    bias: f64,
}

impl FoldedModel {
    /// P(label = 1 | x), the dot product in eight f32 lanes (the same bits on every machine
    /// and thread count: the order of the sums is fixed).
    pub fn probability(&self, x: &[f32]) -> f64 {
        let mut lanes = [0.0f32; 8];
        let (w, x) = (&self.weights[..], &x[..self.weights.len()]);
        let (wc, xc) = (w.chunks_exact(8), x.chunks_exact(8));
        let (wr, xr) = (wc.remainder(), xc.remainder());
        for (a, b) in wc.zip(xc) {
            for k in 0..8 {
                lanes[k] += a[k] * b[k];
            }
        }
        let tail: f32 = wr.iter().zip(xr).map(|(a, b)| a * b).sum();
        let dot = lanes.iter().map(|&l| l as f64).sum::<f64>() + tail as f64;
        sigmoid(dot + self.bias)
    }
}

impl LogisticModel {
    /// The model with its standardisation folded in ([`FoldedModel`]).
    pub fn folded(&self) -> FoldedModel {
        let weights = self.weights.iter().zip(&self.scale).map(|(w, s)| (w / s) as f32).collect();
        let shift: f64 = (0..self.weights.len()).map(|k| self.weights[k] * self.mean[k] / self.scale[k]).sum();
        FoldedModel { weights, bias: self.bias - shift }
    }

    /// P(label = 1 | x).
    pub fn probability(&self, x: &[f32]) -> f64 {
        sigmoid(self.activation(x))
    }

    fn activation(&self, x: &[f32]) -> f64 {
        let terms = self.weights.iter().zip(&self.mean).zip(&self.scale).zip(x);
        self.bias + terms.map(|(((w, m), s), &x)| w * (x as f64 - m) / s).sum::<f64>()
    }

    /// Fits by Newton's method with a ridge of `ridge` × total weight on the weights (not the
    /// intercept), at most `max_iterations` steps, each halved until the loss decreases.
    pub fn fit(data: &Examples, ridge: f64, max_iterations: u32) -> Result<(Self, FitReport), ReachError> {
        let (n, d) = (data.len(), data.dim);
        let total: f64 = data.weights.iter().sum();
        if n == 0 || total.is_nan() || total <= 0.0 {
            return Err(ReachError::Training("no training examples".into()));
        }
        let positive: f64 = data.targets.iter().zip(&data.weights).map(|(t, w)| t * w).sum();
        if positive <= 0.0 || positive >= total {
            return Err(ReachError::Training("the training labels are all of one class".into()));
        }
        let (mean, scale) = standardisation(data);
        let z: Vec<f64> = (0..n)
            .flat_map(|i| {
                let r = data.row(i);
                (0..d).map(|k| (r[k] as f64 - mean[k]) / scale[k]).collect::<Vec<_>>()
            })
            .collect();
        let lambda = ridge * total;
        let mut theta = vec![0.0; d + 1]; // weights, then bias
        theta[d] = (positive / (total - positive)).ln();
        let mut loss = penalised_loss(&z, data, &theta, lambda) / total;
        let (mut iterations, mut converged) = (0, false);
        while iterations < max_iterations {
            iterations += 1;
            let (grad, hess) = gradient_and_hessian(&z, data, &theta, lambda);
            let step = cholesky_solve(hess, &grad, d + 1)
                .ok_or_else(|| ReachError::Training("the Hessian is not positive definite".into()))?;
            let mut t = 1.0;
            let mut accepted = false;
            for _ in 0..30 {
                let trial: Vec<f64> = theta.iter().zip(&step).map(|(a, s)| a - t * s).collect();
                let l = penalised_loss(&z, data, &trial, lambda) / total;
                if l <= loss {
                    (theta, loss, accepted) = (trial, l, true);
                    break;
                }
                t *= 0.5;
            }
            let largest = step.iter().fold(0.0f64, |m, s| m.max((t * s).abs()));
            if !accepted || largest < 1e-6 {
                converged = true;
                break;
            }
        }
        let bias = theta[d];
        theta.truncate(d);
        Ok((Self { mean, scale, weights: theta, bias }, FitReport { iterations, loss, converged }))
    }
}

/// Weighted mean and standard deviation of every feature (σ = 1 for a constant feature).
fn standardisation(data: &Examples) -> (Vec<f64>, Vec<f64>) {
    let d = data.dim;
    let total: f64 = data.weights.iter().sum();
    let mut mean = vec![0.0; d];
    for i in 0..data.len() {
        for (m, &x) in mean.iter_mut().zip(data.row(i)) {
            *m += data.weights[i] * x as f64;
        }
    }
    mean.iter_mut().for_each(|m| *m /= total);
    let mut var = vec![0.0; d];
    for i in 0..data.len() {
        for ((v, &x), m) in var.iter_mut().zip(data.row(i)).zip(&mean) {
            *v += data.weights[i] * (x as f64 - m).powi(2);
        }
    }
    let scale = var.iter().map(|v| if *v / total > 1e-12 { (v / total).sqrt() } else { 1.0 }).collect();
    (mean, scale)
}

fn activation(z: &[f64], theta: &[f64]) -> f64 {
    let d = z.len();
    theta[d] + z.iter().zip(theta).map(|(a, b)| a * b).sum::<f64>()
}

/// Σ wᵢ (ln(1 + e^aᵢ) − tᵢ aᵢ) + λ/2 |w|².
fn penalised_loss(z: &[f64], data: &Examples, theta: &[f64], lambda: f64) -> f64 {
    let d = data.dim;
    let nll: f64 = (0..data.len())
        .map(|i| {
            let a = activation(&z[i * d..(i + 1) * d], theta);
            data.weights[i] * (softplus(a) - data.targets[i] * a)
        })
        .sum();
    nll + 0.5 * lambda * theta[..d].iter().map(|w| w * w).sum::<f64>()
}

/// Gradient and (upper-triangular, row-major) Hessian of the penalised loss.
fn gradient_and_hessian(z: &[f64], data: &Examples, theta: &[f64], lambda: f64) -> (Vec<f64>, Vec<f64>) {
    let d = data.dim;
    let m = d + 1;
    let partials: Vec<(Vec<f64>, Vec<f64>)> = (0..data.len().div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let (mut g, mut h) = (vec![0.0; m], vec![0.0; m * m]);
            let mut x = vec![1.0; m];
            for i in c * CHUNK..((c + 1) * CHUNK).min(data.len()) {
                x[..d].copy_from_slice(&z[i * d..(i + 1) * d]);
                let p = sigmoid(activation(&x[..d], theta));
                let (r, e) = (data.weights[i] * p * (1.0 - p), data.weights[i] * (p - data.targets[i]));
                for a in 0..m {
                    g[a] += e * x[a];
                    let ra = r * x[a];
                    let row = &mut h[a * m..(a + 1) * m];
                    for b in a..m {
                        row[b] += ra * x[b];
                    }
                }
            }
            (g, h)
        })
        .collect();
    let (mut g, mut h) = (vec![0.0; m], vec![0.0; m * m]);
    for (pg, ph) in partials {
        g.iter_mut().zip(&pg).for_each(|(a, b)| *a += b);
        h.iter_mut().zip(&ph).for_each(|(a, b)| *a += b);
    }
    for k in 0..d {
        g[k] += lambda * theta[k];
        h[k * m + k] += lambda;
    }
    (g, h)
}

/// Solves H x = g for the symmetric positive definite H given by its upper triangle.
fn cholesky_solve(mut h: Vec<f64>, g: &[f64], m: usize) -> Option<Vec<f64>> {
    // In place: the lower triangle L with H = L Lᵀ (reading H's upper triangle as its lower).
    for j in 0..m {
        for i in j..m {
            let mut s = h[j * m + i];
            for k in 0..j {
                s -= h[i * m + k] * h[j * m + k];
            }
            if i == j {
                if s.is_nan() || s <= 0.0 {
                    return None;
                }
                h[j * m + j] = s.sqrt();
            } else {
                h[i * m + j] = s / h[j * m + j];
            }
        }
    }
    let mut y = g.to_vec();
    for i in 0..m {
        let s: f64 = (0..i).map(|k| h[i * m + k] * y[k]).sum();
        y[i] = (y[i] - s) / h[i * m + i];
    }
    for i in (0..m).rev() {
        let s: f64 = (i + 1..m).map(|k| h[k * m + i] * y[k]).sum();
        y[i] = (y[i] - s) / h[i * m + i];
    }
    Some(y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{standard_normal, stream, Stage};
    use rand::RngExt;

    /// Labels drawn from a known logistic model are fitted back to its parameters.
    #[test]
    fn recovers_a_known_model() {
        let mut rng = stream(5, 0, Stage::Learn);
        let truth = [1.5, -2.0, 0.0, 0.7];
        let bias = -0.4;
        let mut data = Examples::new(4);
        for _ in 0..20_000 {
            let x: Vec<f32> = (0..4).map(|_| standard_normal(&mut rng) as f32).collect();
            let a = bias + x.iter().zip(truth).map(|(x, w)| *x as f64 * w).sum::<f64>();
            let label = if rng.random::<f64>() < sigmoid(a) { 1.0 } else { 0.0 };
            data.push(&x, label, 1.0);
        }
        let (model, report) = LogisticModel::fit(&data, 0.0, 25).unwrap();
        assert!(report.converged, "{report:?}");
        for (k, t) in truth.iter().enumerate() {
            let w = model.weights[k] / model.scale[k];
            assert!((w - t).abs() < 0.08, "w{k} = {w}");
        }
        let b = model.bias - (0..4).map(|k| model.weights[k] * model.mean[k] / model.scale[k]).sum::<f64>();
        assert!((b - bias).abs() < 0.08, "bias {b}");
    }

    /// The folded model used for dense evaluation is the standardised one, to f32 rounding.
    #[test]
    fn the_folded_model_equals_the_standardised_one() {
        let model = LogisticModel {
            mean: vec![0.3, -1.2, 4.0],
            scale: vec![0.5, 2.0, 1.5],
            weights: vec![1.1, -0.4, 0.8],
            bias: -0.2,
        };
        let folded = model.folded();
        for x in [[0.0f32, 0.0, 0.0], [1.0, -2.0, 3.5], [-0.7, 5.0, 4.1]] {
            let (a, b) = (model.probability(&x), folded.probability(&x));
            assert!((a - b).abs() < 1e-6, "{a} {b}");
        }
    }

    #[test]
    fn one_class_is_an_error() {
        let mut data = Examples::new(1);
        data.push(&[1.0], 0.0, 1.0);
        assert!(LogisticModel::fit(&data, 1e-3, 5).is_err());
    }

    #[test]
    fn cholesky_solves_a_small_system() {
        // H = [[4, 2], [2, 3]] (upper triangle given), g = [2, 1] → x = [0.5, 0].
        let x = cholesky_solve(vec![4.0, 2.0, 0.0, 3.0], &[2.0, 1.0], 2).unwrap();
        assert!((x[0] - 0.5).abs() < 1e-12 && x[1].abs() < 1e-12, "{x:?}");
    }
}
