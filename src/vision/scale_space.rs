//! The half-octave Gaussian scale space (dissertation §3.3) and the γ-normalised scale
//! functions s_edge, s_blob, s_corner (Lindeberg; Eqs. 3.9–3.11).
//!
//! Responses are stored scale-normalised (σᵈ · I_d for derivative order d, γ = 1), so that a
//! structure zoomed by a factor s yields the same numbers at scale sσ; this is what makes the
//! feature vectors scale-invariant and interpolation between scale levels meaningful.

use super::filters::{Derivatives, Plane};
use super::passes::multiversion;
use super::pyramid::{FilterScratch, RowSink};

/// The number of half-octave scales σ_0 2^{i/2} that stay at or below `max_sigma` (at least 3,
/// so that scale-space maxima can be strictly enclosed).
pub fn scale_count(sigma_0: f64, max_sigma: f64) -> usize {
    let n = (2.0 * (max_sigma / sigma_0).log2()).floor() as i64 + 1;
    n.max(3) as usize
}

/// Scale-normalised basis responses at every scale: per level, per pixel
/// [σ I_x, σ I_y, σ² I_xx, σ² I_xy, σ² I_yy].
#[derive(Debug, Clone, Default)]
pub struct ScaleSpace {
    width: usize,
    height: usize,
    sigma_0: f64,
    sigmas: Vec<f64>,
    levels: Vec<Vec<[f32; 5]>>,
}

/// Appends the five rows of a scale to one level, interleaved per pixel, and hands each
/// finished row on.
struct Interleave<'a, F> {
    level: usize,
    out: &'a mut Vec<[f32; 5]>,
    each_row: &'a mut F,
}

impl<F: FnMut(usize, usize, [&[f32]; 5])> RowSink for Interleave<'_, F> {
    fn row(&mut self, y: usize, p: [&[f32]; 5]) {
        let start = self.out.len();
        debug_assert_eq!(start, y * p[0].len(), "rows arrive in order");
        self.out.resize(start + p[0].len(), [0.0; 5]);
        interleave(&mut self.out[start..], p);
        (self.each_row)(self.level, y, p);
    }
}

multiversion! {
/// dst[x] = [p[0][x], …, p[4][x]].
fn interleave(dst: &mut [[f32; 5]], p: [&[f32]; 5]) {
    let px = p[0].iter().zip(p[1]).zip(p[2]).zip(p[3]).zip(p[4]);
    for (o, ((((&a, &b), &c), &d), &e)) in dst.iter_mut().zip(px) {
        *o = [a, b, c, d, e];
    }
}
}

/// Collects the five rows of a scale into planes.
struct Planes(Derivatives);

impl RowSink for Planes {
    fn row(&mut self, y: usize, p: [&[f32]; 5]) {
        for (plane, row) in self.0.planes.iter_mut().zip(p) {
            let w = plane.width;
            plane.data[y * w..(y + 1) * w].copy_from_slice(row);
        }
    }
}

/// The five raw basis responses at `sigma`, computed as the scale space computes them: by
/// direct convolution below σ = 4, on the pyramid (`pyramid`) from σ = 4 on.
pub fn derivatives(plane: &Plane, sigma: f64) -> Derivatives {
    let mut scratch = FilterScratch::default();
    scratch.build_pyramid(plane);
    let z = Plane::zeros(plane.width, plane.height);
    let mut sink = Planes(Derivatives { sigma, planes: std::array::from_fn(|_| z.clone()) });
    scratch.filter_scale(sigma, 1.0, &mut sink);
    sink.0
}

impl ScaleSpace {
    /// Filters `plane` at σ_i = σ_0 2^{i/2}, i = 0..n.
    pub fn new(plane: &Plane, sigma_0: f64, n: usize) -> Self {
        let mut s = Self::default();
        s.recompute(plane, sigma_0, n, &mut FilterScratch::default());
        s
    }

    /// As [`Self::new`], into this scale space's own memory and with `scratch` for the
    /// intermediate planes, so that filtering a stream of images allocates nothing once the
    /// buffers have grown to the image size. The result does not depend on what the buffers
    /// held before.
    pub fn recompute(&mut self, plane: &Plane, sigma_0: f64, n: usize, scratch: &mut FilterScratch) {
        self.recompute_with(plane, sigma_0, n, scratch, |_, _, _| {});
    }

    /// As [`Self::recompute`], calling `each_row(level, y, bases)` with every row of every
    /// level as soon as it is complete (levels in increasing order, rows top to bottom; one
    /// slice per basis, as stored in [`Self::level`]), so that per-pixel work on the responses
    /// can be done while they are in cache.
    pub fn recompute_with(
        &mut self,
        plane: &Plane,
        sigma_0: f64,
        n: usize,
        scratch: &mut FilterScratch,
        mut each_row: impl FnMut(usize, usize, [&[f32]; 5]),
    ) {
        (self.width, self.height, self.sigma_0) = (plane.width, plane.height, sigma_0);
        self.sigmas.clear();
        self.sigmas.extend((0..n).map(|i| sigma_0 * 2f64.powf(i as f64 / 2.0)));
        self.levels.resize_with(n, Vec::new);
        self.levels.truncate(n);
        scratch.build_pyramid(plane);
        for (l, (lev, &s)) in self.levels.iter_mut().zip(&self.sigmas).enumerate() {
            lev.clear();
            lev.reserve(plane.data.len());
            scratch.filter_scale(s, s, &mut Interleave { level: l, out: lev, each_row: &mut each_row });
        }
    }

    /// Image columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Image rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The scales σ_i in pixels.
    pub fn sigmas(&self) -> &[f64] {
        &self.sigmas
    }

    /// The normalised responses of level `i` (row-major pixels).
    pub fn level(&self, i: usize) -> &[[f32; 5]] {
        &self.levels[i]
    }

    /// The fractional level index of scale σ (i = 2 log₂(σ/σ_0)), clamped to the stored range.
    pub fn level_coordinate(&self, sigma: f64) -> f64 {
        let t = 2.0 * (sigma.max(1e-9) / self.sigma_0).log2();
        t.clamp(0.0, (self.sigmas.len() - 1) as f64)
    }

    /// The normalised responses at (x, y) and σ, interpolated bilinearly in space and linearly
    /// in the level coordinate; positions outside the image are clamped to its border and
    /// scales outside the range to the end levels.
    pub fn sample(&self, x: f64, y: f64, sigma: f64) -> [f64; 5] {
        self.sample_level(x, y, self.level_coordinate(sigma))
    }

    /// As [`Self::sample`] with the fractional level index given directly.
    pub fn sample_level(&self, x: f64, y: f64, t: f64) -> [f64; 5] {
        let n = self.sigmas.len();
        let t = t.clamp(0.0, (n - 1) as f64);
        // t, xc and yc are clamped to non-negative ranges (or NaN), where `as usize` truncates
        // exactly as `floor` would (NaN → 0 either way) without the libm call.
        let l0 = (t as usize).min(n - 1);
        let l1 = (l0 + 1).min(n - 1);
        let wl = (t - l0 as f64) as f32;
        let xc = x.clamp(0.0, (self.width - 1) as f64);
        let yc = y.clamp(0.0, (self.height - 1) as f64);
        let (x0, y0) = (xc as usize, yc as usize);
        let (x1, y1) = ((x0 + 1).min(self.width - 1), (y0 + 1).min(self.height - 1));
        let (wx, wy) = ((xc - x0 as f64) as f32, (yc - y0 as f64) as f32);
        let w = [(1.0 - wx) * (1.0 - wy), wx * (1.0 - wy), (1.0 - wx) * wy, wx * wy];
        let idx = [y0 * self.width + x0, y0 * self.width + x1, y1 * self.width + x0, y1 * self.width + x1];
        let mut out = [0.0f32; 5];
        for (l, wlev) in [(l0, 1.0 - wl), (l1, wl)] {
            if wlev == 0.0 {
                continue;
            }
            let lev = &self.levels[l];
            for (&i, &wi) in idx.iter().zip(&w) {
                let v = &lev[i];
                let k = wlev * wi;
                for c in 0..5 {
                    out[c] += k * v[c];
                }
            }
        }
        out.map(|v| v as f64)
    }
}

/// s_edge = σ^{1/2} |∇I| from normalised responses at scale σ (γ = 1/2).
pub fn s_edge(n: &[f32; 5], sigma: f32) -> f32 {
    (n[0] * n[0] + n[1] * n[1]).sqrt() / sigma.sqrt()
}

/// s_blob = σ² |I_xx + I_yy| (γ = 1).
pub fn s_blob(n: &[f32; 5]) -> f32 {
    (n[2] + n[4]).abs()
}

/// s_corner = σ⁴ |I_y² I_xx − 2 I_x I_y I_xy + I_x² I_yy| (γ = 1).
pub fn s_corner(n: &[f32; 5]) -> f32 {
    (n[1] * n[1] * n[2] - 2.0 * n[0] * n[1] * n[3] + n[0] * n[0] * n[4]).abs()
}
