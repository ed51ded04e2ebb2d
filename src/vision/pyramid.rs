//! The large scales at a cost that does not grow with σ (dissertation §3.3): a Gaussian
//! pyramid with exact clamp-to-edge borders, residual filtering on a coarse level and cubic
//! B-spline upsampling, and the scratch memory that filtering reuses from image to image.
//!
//! Level k (k ≥ 1) is the image blurred to σ = 2ᵏ original pixels (1 pixel of its own grid)
//! and decimated by 2ᵏ: level k − 1 is blurred by 2 (k = 1) or √3 of its own pixels, which
//! composes in variance to 2 pixels before decimation. A response at scale σ ≥ 4 is filtered
//! on level k = ⌊log₂(σ/2)⌋ (at most the coarsest) with the residual σ_r = √((σ/2ᵏ)² − 1),
//! so σ/2ᵏ lies in [2, 2√2) level pixels and the residual kernels stay short.
//!
//! Borders. Each level is stored on a grid that reaches past the image by the kernel radius
//! of the blur that made it, halved at each decimation. Past that margin every sample of the
//! clamp-extended image under the kernel is an edge pixel, so the level is constant there:
//! clamping a level to its stored grid is exact, and coarse levels see precisely the border
//! extension that direct filtering of the whole clamp-extended image sees.
//!
//! Upsampling is by cubic B-splines (Unser's interpolating splines): the coarse responses are
//! prefiltered by the inverse of the B-spline's sampled kernel [1, 4, 1]/6, folded into the
//! residual kernels, and the spline is evaluated at every original pixel with four taps per
//! axis. On a sinusoid of 0.7 rad per level pixel (where second-derivative responses at 2
//! level pixels peak) its error is 7e-4 of the amplitude, against 5.4e-3 for Catmull–Rom
//! interpolation; aliasing at decimation is attenuated by the residual filter far below
//! that. Against the full Gaussian derivatives the scales σ ≥ 4 are within 2.1e-3 of each
//! response's range, borders included (docs/algorithms.md §6).

use super::filters::{column_at, correlate_into, fill_clamped, kernel_taps, Plane};
use super::passes::{columns5, multiversion, rows3};

/// A plane on the positions x0..x0+w × y0..y0+h of its own level, read clamp-to-edge beyond.
#[derive(Debug, Clone, Default)]
pub(crate) struct Grid {
    x0: i64,
    y0: i64,
    w: usize,
    h: usize,
    data: Vec<f32>,
}

impl Grid {
    fn reset(&mut self, x0: i64, y0: i64, w: usize, h: usize) {
        (self.x0, self.y0, self.w, self.h) = (x0, y0, w, h);
        self.data.clear();
        self.data.resize(w * h, 0.0);
    }
}

/// Scratch memory of the filters: pyramid levels and intermediate planes, reused across images.
#[derive(Debug, Clone, Default)]
pub struct FilterScratch {
    levels: Vec<Grid>,
    tmp: Vec<f32>,
    buf: Vec<f32>,
    rows: [Vec<f32>; 3],
    coef: [Vec<f32>; 5],
    up: [Vec<f32>; 5],
    out: [Vec<f32>; 5],
    xs: Vec<(usize, [f32; 4])>,
    offs: Vec<(usize, usize)>,
}

/// The largest pyramid level: the smaller image side at that level stays at least 8 samples.
pub fn coarsest_level(width: usize, height: usize) -> usize {
    let mut k = 0;
    while width.min(height) >> (k + 1) >= 8 {
        k += 1;
    }
    k
}

/// The pyramid level scale σ is filtered on (0: directly on the image).
pub fn level_for(sigma: f64, width: usize, height: usize) -> usize {
    if sigma < 4.0 {
        0
    } else {
        ((sigma / 2.0).log2().floor() as usize).min(coarsest_level(width, height))
    }
}

/// The five basis responses of one scale, row by row: `emit(y, [I_x, I_y, I_xx, I_xy, I_yy])`,
/// each multiplied by `norm`ᵈ for derivative order d (pass σ for scale-normalised responses,
/// 1 for raw ones).
pub trait RowSink {
    /// Receives row `y` of the five planes (each `width` long).
    fn row(&mut self, y: usize, planes: [&[f32]; 5]);
}

impl FilterScratch {
    /// Builds the pyramid levels 1..=k_max of `src` (level 0 is `src` itself).
    pub fn build_pyramid(&mut self, src: &Plane) {
        let k_max = coarsest_level(src.width, src.height);
        self.levels.resize_with(k_max + 1, Grid::default);
        let l0 = &mut self.levels[0];
        l0.reset(0, 0, src.width, src.height);
        l0.data.copy_from_slice(&src.data);
        for k in 1..=k_max {
            let g = kernel_taps(if k == 1 { 2.0 } else { 3f64.sqrt() }, 0);
            let (done, rest) = self.levels.split_at_mut(k);
            reduce(&done[k - 1], &g, &mut rest[0], &mut self.tmp, &mut self.buf);
        }
    }

    /// Filters scale `sigma` of the image the pyramid was built from (`build_pyramid` first)
    /// and hands the five responses (times `norm`ᵈ) to `sink` row by row.
    pub fn filter_scale(&mut self, sigma: f64, norm: f64, sink: &mut impl RowSink) {
        let (w, h) = (self.levels[0].w, self.levels[0].h);
        let k = level_for(sigma, w, h);
        if k == 0 {
            self.direct(sigma, norm, sink);
        } else {
            self.coarse(k, sigma, norm, sink);
        }
    }

    /// Direct separable filtering of level 0 (cost ∝ σ per pixel; used for σ < 4).
    fn direct(&mut self, sigma: f64, norm: f64, sink: &mut impl RowSink) {
        let taps: Vec<Vec<f32>> = (0..3).map(|d| scaled(kernel_taps(sigma, d), norm.powi(d as i32))).collect();
        let src = &self.levels[0];
        let (w, h) = (src.w, src.h);
        let r = taps[0].len() / 2;
        let t3 = [&taps[0][..], &taps[1], &taps[2]];
        self.rows.iter_mut().for_each(|p| p.resize(w * h, 0.0));
        for y in 0..h {
            fill_clamped(&src.data[y * w..(y + 1) * w], -(r as i64), w + 2 * r, &mut self.buf);
            let at = y * w..(y + 1) * w;
            rows3(&self.buf, t3, self.rows.each_mut().map(|p| &mut p[at.clone()]));
        }
        self.out.iter_mut().for_each(|o| o.resize(w, 0.0));
        let planes = [&self.rows[0][..], &self.rows[1], &self.rows[2]];
        for y in 0..h {
            columns5(planes, w, y as i64, t3, &mut self.offs, self.out.each_mut().map(|o| &mut o[..]));
            sink.row(y, [&self.out[0], &self.out[1], &self.out[2], &self.out[3], &self.out[4]]);
        }
    }

    /// Residual filtering on level k and B-spline upsampling to the image grid.
    fn coarse(&mut self, k: usize, sigma: f64, norm: f64, sink: &mut impl RowSink) {
        let f = (1u64 << k) as f64;
        let sl = sigma / f; // total σ in level-k pixels, in [2, 2√2)
        let resid = (sl * sl - 1.0).max(0.25).sqrt();
        let pre = spline_prefilter();
        let taps: Vec<Vec<f32>> =
            (0..3).map(|d| scaled(convolve(&kernel_taps(resid, d), &pre), (norm / f).powi(d as i32))).collect();
        let (w, h) = (self.levels[0].w, self.levels[0].h);
        let lev = &self.levels[k];
        // Spline coefficients on level positions −1..=⌊(n−1)/2ᵏ⌋+2 cover every image pixel.
        let (cw, ch) = (((w - 1) >> k) + 4, ((h - 1) >> k) + 4);
        let r = taps[0].len() / 2;
        let t3 = [&taps[0][..], &taps[1], &taps[2]];
        self.rows.iter_mut().for_each(|p| p.resize(lev.h * cw, 0.0));
        for y in 0..lev.h {
            let row = &lev.data[y * lev.w..(y + 1) * lev.w];
            fill_clamped(row, -1 - lev.x0 - r as i64, cw + 2 * r, &mut self.buf);
            let at = y * cw..(y + 1) * cw;
            rows3(&self.buf, t3, self.rows.each_mut().map(|p| &mut p[at.clone()]));
        }
        self.coef.iter_mut().for_each(|c| c.resize(ch * cw, 0.0));
        let planes = [&self.rows[0][..], &self.rows[1], &self.rows[2]];
        for j in 0..ch {
            let y = j as i64 - 1 - lev.y0;
            let outs = self.coef.each_mut().map(|c| &mut c[j * cw..(j + 1) * cw]);
            columns5(planes, cw, y, t3, &mut self.offs, outs);
        }
        self.upsample(k, cw, ch, sink);
    }

    /// Evaluates the B-spline with coefficients `coef` (level k, origin −1) at every pixel.
    fn upsample(&mut self, k: usize, cw: usize, ch: usize, sink: &mut impl RowSink) {
        let (w, h) = (self.levels[0].w, self.levels[0].h);
        let inv = 1.0 / (1u64 << k) as f32;
        self.xs.clear();
        self.xs.extend((0..w).map(|x| spline_taps(x, k, inv)));
        // Pixels x = 2ᵏ j + p share the weights of phase p and read coefficients j..j+3.
        let phases = &self.xs[..w.min(1 << k)];
        for (c, u) in self.coef.iter().zip(self.up.iter_mut()) {
            u.resize(ch * w, 0.0);
            spline_rows(c, cw, u, w, phases, k);
        }
        for o in self.out.iter_mut() {
            o.resize(w, 0.0);
        }
        for y in 0..h {
            let (j, wt) = spline_taps(y, k, inv);
            for (u, o) in self.up.iter().zip(self.out.iter_mut()) {
                spline_column(u, w, j, wt, o);
            }
            sink.row(y, [&self.out[0], &self.out[1], &self.out[2], &self.out[3], &self.out[4]]);
        }
    }
}

multiversion! {
/// Evaluates the spline along x: every pixel of every coefficient row, phase by phase.
fn spline_rows(c: &[f32], cw: usize, u: &mut [f32], w: usize, phases: &[(usize, [f32; 4])], k: usize) {
    for (crow, urow) in c.chunks_exact(cw).zip(u.chunks_exact_mut(w)) {
        for (p, &(_, wt)) in phases.iter().enumerate() {
            for (o, cj) in urow[p..].iter_mut().step_by(1 << k).zip(crow.windows(4)) {
                *o = wt[0] * cj[0] + wt[1] * cj[1] + wt[2] * cj[2] + wt[3] * cj[3];
            }
        }
    }
}
}

multiversion! {
/// Evaluates the spline along y for one image row from the x-evaluated rows j..j+3 of `u`.
fn spline_column(u: &[f32], w: usize, j: usize, wt: [f32; 4], o: &mut [f32]) {
    let [r0, r1, r2, r3]: [&[f32]; 4] = std::array::from_fn(|t| &u[(j + t) * w..(j + t + 1) * w]);
    for ((((ov, &a), &b), &c), &d) in o.iter_mut().zip(r0).zip(r1).zip(r2).zip(r3) {
        *ov = wt[0] * a + wt[1] * b + wt[2] * c + wt[3] * d;
    }
}
}

/// One level down: blur `src` with `g` and keep every second sample, on the grid that reaches
/// past `src`'s by the kernel radius, halved (beyond it the result is constant, see above).
fn reduce(src: &Grid, g: &[f32], dst: &mut Grid, tmp: &mut Vec<f32>, buf: &mut Vec<f32>) {
    let r = (g.len() / 2) as i64;
    let x0 = (src.x0 - r).div_euclid(2);
    let y0 = (src.y0 - r).div_euclid(2);
    let x1 = (src.x0 + src.w as i64 - 1 + r + 1).div_euclid(2);
    let y1 = (src.y0 + src.h as i64 - 1 + r + 1).div_euclid(2);
    dst.reset(x0, y0, (x1 - x0 + 1) as usize, (y1 - y0 + 1) as usize);
    // Rows at full rate over the needed span, then every second sample.
    let span = 2 * (dst.w - 1) + 1;
    let mut full = vec![0.0f32; span];
    tmp.clear();
    tmp.resize(src.h * dst.w, 0.0);
    for y in 0..src.h {
        let row = &src.data[y * src.w..(y + 1) * src.w];
        fill_clamped(row, 2 * x0 - src.x0 - r, span + 2 * r as usize, buf);
        correlate_into(&mut full, buf, g, false);
        for (o, v) in tmp[y * dst.w..(y + 1) * dst.w].iter_mut().zip(full.iter().step_by(2)) {
            *o = *v;
        }
    }
    for (j, o) in dst.data.chunks_exact_mut(dst.w).enumerate() {
        column_at(tmp, dst.w, 2 * (y0 + j as i64) - src.y0, g, false, o);
    }
}

fn scaled(mut taps: Vec<f32>, s: f64) -> Vec<f32> {
    taps.iter_mut().for_each(|t| *t = (*t as f64 * s) as f32);
    taps
}

/// Full convolution of two odd-length kernels, centred (both even, or one odd and one even).
fn convolve(a: &[f32], b: &[f64]) -> Vec<f32> {
    let mut out = vec![0.0f64; a.len() + b.len() - 1];
    for (i, &x) in a.iter().enumerate() {
        for (j, &y) in b.iter().enumerate() {
            out[i + j] += x as f64 * y;
        }
    }
    out.into_iter().map(|v| v as f32).collect()
}

/// The inverse of the sampled cubic B-spline [1, 4, 1]/6: √3 z^|n| with z = √3 − 2, truncated
/// where |z|^n < 1e-6 (n ≤ 11) and rescaled to sum to 1.
fn spline_prefilter() -> Vec<f64> {
    const M: i32 = 11;
    let z = 3f64.sqrt() - 2.0;
    let h: Vec<f64> = (-M..=M).map(|n| z.powi(n.abs())).collect();
    let s: f64 = h.iter().sum();
    h.into_iter().map(|v| v / s).collect()
}

/// Index of the first of the four coefficients (origin −1) and the cubic B-spline weights at
/// pixel `x` of the image, i.e. at level position x/2ᵏ.
fn spline_taps(x: usize, k: usize, inv: f32) -> (usize, [f32; 4]) {
    let j = x >> k;
    let u = (x - (j << k)) as f32 * inv;
    let v = 1.0 - u;
    let (u2, u3) = (u * u, u * u * u);
    let wt =
        [v * v * v / 6.0, (3.0 * u3 - 6.0 * u2 + 4.0) / 6.0, (-3.0 * u3 + 3.0 * u2 + 3.0 * u + 1.0) / 6.0, u3 / 6.0];
    (j, wt)
}
