//! Gaussian-derivative filters (dissertation §3.2, Eq. 3.8): the five steerable basis responses
//! I_x, I_y, I_xx, I_xy, I_yy by separable convolution, and steering to any orientation. The
//! pyramid that serves the large scales at a cost that does not grow with σ is in `pyramid`.
//!
//! Border rule: the image is extended by replicating its edge pixels (clamp-to-edge, scipy's
//! `mode='nearest'`), so a uniform background produces no spurious border response. Kernels
//! are the sampled analytic Gaussian derivatives truncated at radius ⌈5σ⌉ and renormalised
//! so that they are exact on polynomials up to their order (the smoothing kernel sums to 1;
//! the first-derivative kernel maps the ramp x to 1; the second-derivative kernel sums to 0
//! and maps x²/2 to 1). Past 5σ the second-derivative kernel's tail holds about 1e-5 of its
//! mass, so these agree with the untruncated Gaussian derivatives to within 2.1e-5 of the
//! response range (docs/algorithms.md §6); the separable bases steer onto the sampled
//! rotated kernels to about the same precision. Salient points are kept only where their support
//! disc (radius max(σ, `border_margin`)) lies inside the image, so the replicated border never
//! creates salient points by itself.
//!
//! Coordinates: x = column (to the right), y = row (down); an angle θ is measured from +x
//! towards +y, so the gradient orientation is atan2(I_y, I_x).

/// Kernels are truncated at ⌈TRUNCATE · σ⌉ samples.
pub const TRUNCATE: f64 = 5.0;

/// A single-channel floating-point image, row-major.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Plane {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// `width * height` samples, row-major.
    pub data: Vec<f32>,
}

impl Plane {
    /// A plane of zeros.
    pub fn zeros(width: usize, height: usize) -> Self {
        Self { width, height, data: vec![0.0; width * height] }
    }

    /// The 8-bit image as intensities in [0, 1].
    pub fn from_gray(img: &image::GrayImage) -> Self {
        let data = img.as_raw().iter().map(|&v| v as f32 / 255.0).collect();
        Self { width: img.width() as usize, height: img.height() as usize, data }
    }

    /// The sample at column `x`, row `y`, with clamp-to-edge outside the plane.
    pub fn at_clamped(&self, x: i64, y: i64) -> f32 {
        let xc = x.clamp(0, self.width as i64 - 1) as usize;
        let yc = y.clamp(0, self.height as i64 - 1) as usize;
        self.data[yc * self.width + xc]
    }
}

/// The five basis responses at one scale: I_x, I_y, I_xx, I_xy, I_yy (raw, not scale-normalised).
#[derive(Debug, Clone, PartialEq)]
pub struct Derivatives {
    /// The scale σ in pixels of the original image.
    pub sigma: f64,
    /// I_x, I_y, I_xx, I_xy, I_yy.
    pub planes: [Plane; 5],
}

/// The kernel radius ⌈5σ⌉ (at least 1) of scale `sigma` as [`kernel_taps`] raises it.
pub fn kernel_radius(sigma: f64) -> usize {
    (TRUNCATE * clamp_sigma(sigma)).ceil().max(1.0) as usize
}

fn clamp_sigma(sigma: f64) -> f64 {
    if sigma.is_finite() {
        sigma.max(0.25)
    } else {
        0.25
    }
}

/// Taps of the correlation kernel equal to convolution with the 1-D Gaussian derivative of
/// `order` (0, 1, 2) at scale `sigma`: c\[t\] = g⁽ᵈ⁾(r − t), t = 0..=2r, r = ⌈5σ⌉, renormalised
/// to be exact on polynomials up to degree `order` (see the module comment). Scales below
/// 0.25 px (or non-finite) are raised to 0.25 px.
pub fn kernel_taps(sigma: f64, order: usize) -> Vec<f32> {
    let sigma = clamp_sigma(sigma);
    let r = kernel_radius(sigma) as i64;
    let s2 = sigma * sigma;
    let xs: Vec<f64> = (0..=2 * r).map(|t| (r - t) as f64).collect(); // kernel at −offset
    let g: Vec<f64> = xs.iter().map(|x| (-x * x / (2.0 * s2)).exp()).collect();
    let sum: f64 = g.iter().sum();
    let g: Vec<f64> = g.iter().map(|v| v / sum).collect();
    let taps: Vec<f64> = match order {
        0 => g,
        1 => {
            let k: Vec<f64> = xs.iter().zip(&g).map(|(x, g)| -x / s2 * g).collect();
            // Convolving the ramp x gives −Σ x k(x); make it 1.
            let m: f64 = -xs.iter().zip(&k).map(|(x, k)| x * k).sum::<f64>();
            k.iter().map(|k| k / m).collect()
        }
        _ => {
            let k: Vec<f64> = xs.iter().zip(&g).map(|(x, g)| (x * x / (s2 * s2) - 1.0 / s2) * g).collect();
            let dc: f64 = k.iter().sum();
            let k: Vec<f64> = k.iter().zip(&g).map(|(k, g)| k - dc * g).collect();
            let m: f64 = xs.iter().zip(&k).map(|(x, k)| 0.5 * x * x * k).sum();
            k.iter().map(|k| k / m).collect()
        }
    };
    taps.into_iter().map(|v| v as f32).collect()
}

/// Accumulates Σ_t taps[t] · src(i + t − r) into `out` for every i, where `src` holds the
/// clamp-extended signal (length out.len() + 2r). The kernels are even or odd, so
/// symmetric pairs share one multiply.
pub(crate) fn correlate_into(out: &mut [f32], src: &[f32], taps: &[f32], odd: bool) {
    let r = taps.len() / 2;
    let n = out.len();
    let c0 = taps[r];
    for (o, &v) in out.iter_mut().zip(&src[r..r + n]) {
        *o = c0 * v;
    }
    for d in 1..=r {
        let c = taps[r + d]; // weight of src(i + d); src(i − d) has ±c
        let (lo, hi) = (&src[r - d..r - d + n], &src[r + d..r + d + n]);
        if odd {
            for ((o, &l), &h) in out.iter_mut().zip(lo).zip(hi) {
                *o += c * (h - l);
            }
        } else {
            for ((o, &l), &h) in out.iter_mut().zip(lo).zip(hi) {
                *o += c * (h + l);
            }
        }
    }
}

/// Fills `buf` with row[clamp(start + i)] for i in 0..len.
pub(crate) fn fill_clamped(row: &[f32], start: i64, len: usize, buf: &mut Vec<f32>) {
    let n = row.len() as i64;
    let end = start + len as i64;
    buf.clear();
    // Left extension, the row itself, right extension.
    let left = (0.min(end) - start).max(0) as usize;
    buf.extend(std::iter::repeat_n(row[0], left));
    let (a, b) = (start.clamp(0, n), end.clamp(0, n));
    buf.extend_from_slice(&row[a as usize..b.max(a) as usize]);
    buf.resize(len, row[row.len() - 1]);
}

/// Correlates the column signal of a `w`-wide plane `src` (rows clamped to its height) at
/// row position `y` with `taps` (odd length, even or odd symmetry), for every column.
pub(crate) fn column_at(src: &[f32], w: usize, y: i64, taps: &[f32], odd: bool, out: &mut [f32]) {
    let last = (src.len() / w) as i64 - 1;
    let r = taps.len() as i64 / 2;
    let row = |y: i64| {
        let yy = y.clamp(0, last) as usize;
        &src[yy * w..(yy + 1) * w]
    };
    let c0 = taps[r as usize];
    for (ov, &v) in out.iter_mut().zip(row(y)) {
        *ov = c0 * v;
    }
    for d in 1..=r {
        let c = taps[(r + d) as usize];
        let (lo, hi) = (row(y - d), row(y + d));
        if odd {
            for ((ov, &l), &hv) in out.iter_mut().zip(lo).zip(hi) {
                *ov += c * (hv - l);
            }
        } else {
            for ((ov, &l), &hv) in out.iter_mut().zip(lo).zip(hi) {
                *ov += c * (hv + l);
            }
        }
    }
}

/// Correlates every row with `taps` (odd length, even or odd symmetry), clamp-to-edge.
fn rows(src: &Plane, taps: &[f32], odd: bool) -> Plane {
    let r = taps.len() / 2;
    let w = src.width;
    let mut out = Plane::zeros(w, src.height);
    let mut buf = Vec::with_capacity(w + 2 * r);
    for y in 0..src.height {
        fill_clamped(&src.data[y * w..(y + 1) * w], -(r as i64), w + 2 * r, &mut buf);
        correlate_into(&mut out.data[y * w..(y + 1) * w], &buf, taps, odd);
    }
    out
}

/// Correlates every column with `taps` (odd length, even or odd symmetry), clamp-to-edge.
fn cols(src: &Plane, taps: &[f32], odd: bool) -> Plane {
    let w = src.width;
    let mut out = Plane::zeros(w, src.height);
    for (y, o) in out.data.chunks_exact_mut(w).enumerate() {
        column_at(&src.data, w, y as i64, taps, odd, o);
    }
    out
}

/// Gaussian smoothing at `sigma` (separable, clamp-to-edge).
pub fn blur(src: &Plane, sigma: f64) -> Plane {
    let g = kernel_taps(sigma, 0);
    cols(&rows(src, &g, false), &g, false)
}

/// The five basis responses at `sigma` by direct separable convolution (cost ∝ σ per pixel).
pub fn derivatives_direct(src: &Plane, sigma: f64) -> Derivatives {
    let k: Vec<Vec<f32>> = (0..3).map(|d| kernel_taps(sigma, d)).collect();
    let r0 = rows(src, &k[0], false);
    let r1 = rows(src, &k[1], true);
    let r2 = rows(src, &k[2], false);
    let planes = [
        cols(&r1, &k[0], false),
        cols(&r0, &k[1], true),
        cols(&r2, &k[0], false),
        cols(&r1, &k[1], true),
        cols(&r0, &k[2], false),
    ];
    Derivatives { sigma, planes }
}

/// Direct (non-separable) convolution with the rotated Gaussian derivative G_d^θ of order
/// `order` (1 or 2), sampled analytically on the square of radius ⌈5σ⌉, clamp-to-edge. Slow
/// (cost ∝ σ²); the reference the steering is checked against.
pub fn oriented_derivative_direct(src: &Plane, sigma: f64, order: usize, theta: f64) -> Plane {
    let sigma = clamp_sigma(sigma);
    let r = kernel_radius(sigma) as i64;
    let s2 = sigma * sigma;
    let norm = 1.0 / (std::f64::consts::TAU * s2);
    let (c, s) = (theta.cos(), theta.sin());
    let side = (2 * r + 1) as usize;
    let mut kern = vec![0.0f64; side * side];
    for i in -r..=r {
        for j in -r..=r {
            let (x, y) = (j as f64, i as f64);
            let g = norm * (-(x * x + y * y) / (2.0 * s2)).exp();
            let u = x * c + y * s;
            kern[((i + r) as usize) * side + (j + r) as usize] =
                if order == 1 { -u / s2 * g } else { (u * u / (s2 * s2) - 1.0 / s2) * g };
        }
    }
    let mut out = Plane::zeros(src.width, src.height);
    for y in 0..src.height as i64 {
        for x in 0..src.width as i64 {
            let mut acc = 0.0f64;
            for i in -r..=r {
                for j in -r..=r {
                    let k = kern[((i + r) as usize) * side + (j + r) as usize];
                    acc += k * src.at_clamped(x - j, y - i) as f64;
                }
            }
            out.data[y as usize * src.width + x as usize] = acc as f32;
        }
    }
    out
}

/// First-derivative response steered to θ (Eq. 3.8): cos θ I_x + sin θ I_y.
pub fn steer1(ix: f64, iy: f64, theta: f64) -> f64 {
    theta.cos() * ix + theta.sin() * iy
}

/// Second-derivative response steered to θ: cos²θ I_xx + 2 cos θ sin θ I_xy + sin²θ I_yy.
pub fn steer2(ixx: f64, ixy: f64, iyy: f64, theta: f64) -> f64 {
    let (c, s) = (theta.cos(), theta.sin());
    c * c * ixx + 2.0 * c * s * ixy + s * s * iyy
}

/// The rotation-normalised basis responses at orientation θ: the first-derivative bases at
/// θ, θ + π/2 and the second-derivative bases at θ, θ + π/3, θ + 2π/3 (dissertation §3.2).
/// `d` holds I_x, I_y, I_xx, I_xy, I_yy.
pub fn steered_bases(d: [f64; 5], theta: f64) -> [f64; 5] {
    steered_bases_with(d, &SteerAngles::new(theta))
}

/// The cosines and sines of the five steering angles of [`steered_bases`] at one θ, so that
/// steering several responses to the same θ (a texel's three scales) evaluates them once.
#[derive(Debug, Clone, Copy)]
pub struct SteerAngles([(f64, f64); 5]);

impl SteerAngles {
    /// (cos, sin) of θ, θ + π/2 (first derivatives) and θ, θ + π/3, θ + 2π/3 (second).
    pub fn new(theta: f64) -> Self {
        use std::f64::consts::{FRAC_PI_2, FRAC_PI_3};
        let cs = |a: f64| (a.cos(), a.sin());
        let first = cs(theta);
        Self([first, cs(theta + FRAC_PI_2), first, cs(theta + FRAC_PI_3), cs(theta + 2.0 * FRAC_PI_3)])
    }
}

/// [`steered_bases`] with its angles' cosines and sines given; the same arithmetic, so the
/// same result bit for bit.
pub fn steered_bases_with(d: [f64; 5], a: &SteerAngles) -> [f64; 5] {
    let s1 = |(c, s): (f64, f64)| c * d[0] + s * d[1];
    let s2 = |(c, s): (f64, f64)| c * c * d[2] + 2.0 * c * s * d[3] + s * s * d[4];
    [s1(a.0[0]), s1(a.0[1]), s2(a.0[2]), s2(a.0[3]), s2(a.0[4])]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Steering with precomputed angles is the per-basis formula, bit for bit.
    #[test]
    fn steered_bases_are_steer1_and_steer2() {
        use std::f64::consts::{FRAC_PI_2, FRAC_PI_3};
        let mut x = 0.37f64;
        for k in 0..500 {
            x = (x * 3.7 + 0.123).fract();
            let theta = (k as f64 - 250.0) * 0.0731;
            let d = [x - 0.5, 0.3 - x, x * x, -x / 3.0, 1.0 - x];
            let want = [
                steer1(d[0], d[1], theta),
                steer1(d[0], d[1], theta + FRAC_PI_2),
                steer2(d[2], d[3], d[4], theta),
                steer2(d[2], d[3], d[4], theta + FRAC_PI_3),
                steer2(d[2], d[3], d[4], theta + 2.0 * FRAC_PI_3),
            ];
            assert_eq!(steered_bases(d, theta).map(f64::to_bits), want.map(f64::to_bits));
        }
    }
}
