//! Gaussian-derivative filters (dissertation §3.2, Eq. 3.8): the five steerable basis responses
//! I_x, I_y, I_xx, I_xy, I_yy by separable convolution, a pyramid method whose cost does not
//! grow with σ, and steering to any orientation.
//!
//! Border rule: the image is extended by replicating its edge pixels (clamp-to-edge), so a
//! uniform background produces no spurious border response. Kernels are the sampled analytic
//! Gaussian derivatives truncated at radius ⌈4σ⌉ (no renormalisation), so the sampled
//! separable bases steer exactly onto the sampled rotated kernels. Salient points are kept
//! only where their support disc (radius max(σ, `border_margin`)) lies inside the image, so
//! the replicated border never creates salient points by itself.
//!
//! Coordinates: x = column (to the right), y = row (down); an angle θ is measured from +x
//! towards +y, so the gradient orientation is atan2(I_y, I_x).

/// A single-channel floating-point image, row-major.
#[derive(Debug, Clone, PartialEq)]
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

/// Taps of the correlation kernel equal to convolution with the 1-D Gaussian derivative of
/// `order` (0, 1, 2) at scale `sigma`: c[t] = g⁽ᵈ⁾(r − t), t = 0..=2r, r = ⌈4σ⌉.
/// Scales below 0.25 px (or non-finite) are raised to 0.25 px.
pub fn kernel_taps(sigma: f64, order: usize) -> Vec<f32> {
    let sigma = if sigma.is_finite() { sigma.max(0.25) } else { 0.25 };
    let r = (4.0 * sigma).ceil().max(1.0) as i64;
    let s2 = sigma * sigma;
    let norm = 1.0 / ((std::f64::consts::TAU).sqrt() * sigma);
    (0..=2 * r)
        .map(|t| {
            let x = (r - t) as f64; // convolution: kernel evaluated at −offset
            let g = norm * (-x * x / (2.0 * s2)).exp();
            let v = match order {
                0 => g,
                1 => -x / s2 * g,
                _ => (x * x / (s2 * s2) - 1.0 / s2) * g,
            };
            v as f32
        })
        .collect()
}

/// Accumulates Σ_t taps[t] · src(i + t − r) into `out` for every i, where `src` holds the
/// clamp-extended signal (length out.len() + 2r). The kernels are even or odd, so
/// symmetric pairs share one multiply.
fn correlate_into(out: &mut [f32], src: &[f32], taps: &[f32], odd: bool) {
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

/// Correlates every row with `taps` (odd length, even or odd symmetry), clamp-to-edge.
fn rows(src: &Plane, taps: &[f32], odd: bool) -> Plane {
    let r = taps.len() / 2;
    let w = src.width;
    let mut out = Plane::zeros(w, src.height);
    let mut buf = vec![0.0f32; w + 2 * r];
    for y in 0..src.height {
        let row = &src.data[y * w..(y + 1) * w];
        for (i, b) in buf.iter_mut().enumerate() {
            *b = row[(i as i64 - r as i64).clamp(0, w as i64 - 1) as usize];
        }
        correlate_into(&mut out.data[y * w..(y + 1) * w], &buf, taps, odd);
    }
    out
}

/// Correlates every column with `taps` (odd length, even or odd symmetry), clamp-to-edge.
fn cols(src: &Plane, taps: &[f32], odd: bool) -> Plane {
    let r = taps.len() as i64 / 2;
    let (w, h) = (src.width, src.height);
    let mut out = Plane::zeros(w, h);
    let row = |y: i64| {
        let yy = y.clamp(0, h as i64 - 1) as usize;
        &src.data[yy * w..(yy + 1) * w]
    };
    for y in 0..h as i64 {
        let o = &mut out.data[y as usize * w..(y as usize + 1) * w];
        let c0 = taps[r as usize];
        for (ov, &v) in o.iter_mut().zip(row(y)) {
            *ov = c0 * v;
        }
        for d in 1..=r {
            let c = taps[(r + d) as usize];
            let (lo, hi) = (row(y - d), row(y + d));
            if odd {
                for ((ov, &l), &hv) in o.iter_mut().zip(lo).zip(hi) {
                    *ov += c * (hv - l);
                }
            } else {
                for ((ov, &l), &hv) in o.iter_mut().zip(lo).zip(hi) {
                    *ov += c * (hv + l);
                }
            }
        }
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
/// `order` (1 or 2), clamp-to-edge. Slow (cost ∝ σ²); the reference the steering is checked
/// against.
pub fn oriented_derivative_direct(src: &Plane, sigma: f64, order: usize, theta: f64) -> Plane {
    let sigma = if sigma.is_finite() { sigma.max(0.25) } else { 0.25 };
    let r = (4.0 * sigma).ceil().max(1.0) as i64;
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

/// Takes every second sample in both directions: sample j of the result is sample 2j.
fn decimate(src: &Plane) -> Plane {
    let (w, h) = (src.width.div_ceil(2), src.height.div_ceil(2));
    let mut out = Plane::zeros(w, h);
    for y in 0..h {
        for x in 0..w {
            out.data[y * w + x] = src.data[2 * y * src.width + 2 * x];
        }
    }
    out
}

/// Cubic (Catmull–Rom) upsampling of a pyramid plane of level `k` (sample j ↔ original
/// pixel 2ᵏ (j − off)) to `width` × `height`, clamp-to-edge; separable, rows first.
fn upsample(src: &Plane, k: u32, off: f32, width: usize, height: usize) -> Plane {
    let f = 1.0 / (1u32 << k) as f32;
    let xs: Vec<([usize; 4], [f32; 4])> = (0..width).map(|x| cubic_taps(x as f32 * f + off, src.width)).collect();
    let mut tmp = Plane::zeros(width, src.height);
    for y in 0..src.height {
        let row = &src.data[y * src.width..(y + 1) * src.width];
        for (o, (ix, wx)) in tmp.data[y * width..(y + 1) * width].iter_mut().zip(&xs) {
            *o = wx[0] * row[ix[0]] + wx[1] * row[ix[1]] + wx[2] * row[ix[2]] + wx[3] * row[ix[3]];
        }
    }
    let mut out = Plane::zeros(width, height);
    for y in 0..height {
        let (iy, wy) = cubic_taps(y as f32 * f + off, src.height);
        let o = &mut out.data[y * width..(y + 1) * width];
        for (t, &wt) in iy.iter().zip(&wy) {
            for (ov, &v) in o.iter_mut().zip(&tmp.data[t * width..(t + 1) * width]) {
                *ov += wt * v;
            }
        }
    }
    out
}

/// Catmull–Rom sample indices (clamped to 0..n) and weights at coordinate `t`.
fn cubic_taps(t: f32, n: usize) -> ([usize; 4], [f32; 4]) {
    let i = t.floor();
    let u = t - i;
    let idx = [-1i64, 0, 1, 2].map(|d| (i as i64 + d).clamp(0, n as i64 - 1) as usize);
    let (u2, u3) = (u * u, u * u * u);
    let w = [
        0.5 * (-u3 + 2.0 * u2 - u),
        0.5 * (3.0 * u3 - 5.0 * u2 + 2.0),
        0.5 * (-3.0 * u3 + 4.0 * u2 + u),
        0.5 * (u3 - u2),
    ];
    (idx, w)
}

/// A Gaussian pyramid for scale-independent filtering cost.
///
/// Level k (k ≥ 1) is the image blurred to σ = 2ᵏ original pixels (1 pixel of its own grid)
/// and decimated by 2ᵏ. A response at scale σ is computed on the coarsest level k with
/// σ ≥ 2ᵏ⁺¹ using the exact residual σ_r = √((σ/2ᵏ)² − 1) (Gaussians compose in variance),
/// rescaled by 2⁻ᵏᵈ for derivative order d and upsampled bilinearly. The residual kernels
/// stay between √3 and √7 level pixels, so the work per level is bounded and the total is
/// a geometric series in the image area. Aliasing at decimation is below 1 % (the
/// pre-decimation blur of 2 level pixels attenuates the new Nyquist frequency by e^{−π²/2}).
#[derive(Debug, Clone)]
pub struct Pyramid {
    /// Level 0 is the unpadded image; levels k ≥ 1 are built from it padded by `pad` pixels
    /// of clamp-to-edge extension on every side, so that the coarse levels see the same
    /// border extension as direct filtering (pad is a multiple of 2ᵏ for every level).
    levels: Vec<Plane>,
    pad: usize,
}

/// Clamp-to-edge extension of `src` by `pad` pixels on every side.
fn pad_clamped(src: &Plane, pad: usize) -> Plane {
    let (w, h) = (src.width + 2 * pad, src.height + 2 * pad);
    let mut out = Plane::zeros(w, h);
    for y in 0..h {
        for x in 0..w {
            out.data[y * w + x] = src.at_clamped(x as i64 - pad as i64, y as i64 - pad as i64);
        }
    }
    out
}

impl Pyramid {
    /// Builds coarser levels while the image side at that level stays at least 8 samples.
    pub fn new(src: &Plane) -> Self {
        let mut k_max = 0;
        while src.width.min(src.height) >> (k_max + 1) >= 8 {
            k_max += 1;
        }
        let pad = (2usize << k_max).min(64).max(1 << k_max);
        let mut levels = vec![src.clone()];
        let mut prev = pad_clamped(src, pad);
        for k in 1..=k_max {
            let add = if k == 1 { 2.0 } else { 3f64.sqrt() };
            prev = decimate(&blur(&prev, add));
            levels.push(prev.clone());
        }
        Self { levels, pad }
    }

    /// The five basis responses at `sigma` (original pixels), at full resolution.
    pub fn derivatives(&self, sigma: f64) -> Derivatives {
        let full = &self.levels[0];
        let wanted = if sigma < 4.0 { 0 } else { (sigma / 2.0).log2().floor() as usize };
        let k = wanted.min(self.levels.len() - 1);
        if k == 0 {
            return derivatives_direct(full, sigma);
        }
        let f = (1u32 << k) as f64;
        let resid = ((sigma / f).powi(2) - 1.0).max(0.25).sqrt();
        let d = derivatives_direct(&self.levels[k], resid);
        let [a, b, c, e, g] = d.planes;
        let off = (self.pad >> k) as f32;
        let scale = |mut p: Plane, order: i32| {
            let m = f.powi(-order) as f32;
            p.data.iter_mut().for_each(|v| *v *= m); // on the coarse grid: fewer samples
            upsample(&p, k as u32, off, full.width, full.height)
        };
        Derivatives { sigma, planes: [scale(a, 1), scale(b, 1), scale(c, 2), scale(e, 2), scale(g, 2)] }
    }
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
