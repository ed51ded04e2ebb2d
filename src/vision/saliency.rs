//! The per-pixel scale functions that salient points are found in (dissertation §3.4.3): the
//! projection of s_edge over the scales and the per-level planes of s_blob and s_corner.
//!
//! They are accumulated row by row while the scale space is filtered
//! (`ScaleSpace::recompute_with`), while each row is still in cache, instead of reading the
//! whole scale space back afterwards; the values are the same either way.

use super::params::VisionParams;
use super::passes::multiversion;
use super::salient::{edgels_with, texels_from, EdgeProjection, SalientPoint};
use super::scale_space::{s_blob, s_corner, ScaleSpace};

/// Scratch memory of salient-point extraction, reused across images: the s_edge projection,
/// the per-level s_blob and s_corner planes with their maxima, and a sorting buffer.
#[derive(Debug, Clone, Default)]
pub struct SalientScratch {
    pub(crate) proj: EdgeProjection,
    blob: Vec<Vec<f32>>,
    corner: Vec<Vec<f32>>,
    blob_max: Vec<f32>,
    corner_max: Vec<f32>,
    /// The projection's level indices while absorbing (as f32, see `absorb`).
    level: Vec<f32>,
    width: usize,
    sorted: Vec<f32>,
}

impl SalientScratch {
    /// Prepares for a scale space of `levels` levels of `width` × `height` pixels.
    pub fn begin(&mut self, levels: usize, width: usize, height: usize) {
        let len = width * height;
        self.width = width;
        let p = &mut self.proj;
        p.value.clear();
        p.value.resize(len, f32::NEG_INFINITY);
        self.level.clear();
        self.level.resize(len, 0.0);
        for planes in [&mut self.blob, &mut self.corner] {
            planes.resize_with(levels, Vec::new);
            planes.iter_mut().for_each(|v| v.resize(len, 0.0));
        }
        self.blob_max.clear();
        self.blob_max.resize(levels, 0.0);
        self.corner_max.clear();
        self.corner_max.resize(levels, 0.0);
    }

    /// Takes in row `y` of level `l` (scale `sigma`) of the normalised responses, one slice
    /// per basis [σ I_x, σ I_y, σ² I_xx, σ² I_xy, σ² I_yy]. Every row of every level must be
    /// absorbed once, levels in increasing order, before [`Self::finish`].
    pub fn absorb(&mut self, l: usize, sigma: f64, y: usize, row: [&[f32]; 5]) {
        let at = y * self.width..(y + 1) * self.width;
        let inv = 1.0 / sigma as f32;
        let lf = l as f32;
        let value = &mut self.proj.value[at.clone()];
        let level = &mut self.level[at.clone()];
        let (blob, corner) = (&mut self.blob[l][at.clone()], &mut self.corner[l][at]);
        absorb_row(value, level, blob, corner, row, inv, lf);
        self.blob_max[l] = self.blob_max[l].max(max8(blob));
        self.corner_max[l] = self.corner_max[l].max(max8(corner));
    }

    /// Absorbs every row of `ss` (when it was not filtered with this scratch).
    pub fn absorb_all(&mut self, ss: &ScaleSpace) {
        let (w, h) = (ss.width(), ss.height());
        self.begin(ss.sigmas().len(), w, h);
        let mut planar: [Vec<f32>; 5] = Default::default();
        for (l, &sigma) in ss.sigmas().iter().enumerate() {
            for (y, row) in ss.level(l).chunks_exact(w).enumerate() {
                for (b, p) in planar.iter_mut().enumerate() {
                    p.clear();
                    p.extend(row.iter().map(|r| r[b]));
                }
                self.absorb(l, sigma, y, [&planar[0], &planar[1], &planar[2], &planar[3], &planar[4]]);
            }
        }
    }

    /// The salient points (edgels first, then blobs and corners) of the absorbed scale space
    /// `ss`, as [`super::salient::edgels`] followed by [`texels`].
    pub fn finish(&mut self, ss: &ScaleSpace, p: &VisionParams) -> Vec<SalientPoint> {
        self.finish_projection();
        let mut out = edgels_with(ss, &self.proj, p, &mut self.sorted);
        out.extend(texels_from(ss, &self.proj, self.blob(), self.corner(), p));
        out
    }

    /// Takes the square roots of the projected s_edge² and its maximum.
    pub(crate) fn finish_projection(&mut self) -> &EdgeProjection {
        let proj = &mut self.proj;
        proj.level.clear();
        proj.level.extend(self.level.iter().map(|&l| l as u8));
        proj.value.iter_mut().for_each(|v| *v = v.max(0.0).sqrt());
        proj.max = proj.value.iter().cloned().fold(0.0f32, f32::max);
        &self.proj
    }

    /// The per-level s_blob planes.
    pub(crate) fn blob(&self) -> (&[Vec<f32>], f32) {
        (&self.blob, inner_max(&self.blob_max))
    }

    /// The per-level s_corner planes.
    pub(crate) fn corner(&self) -> (&[Vec<f32>], f32) {
        (&self.corner, inner_max(&self.corner_max))
    }
}

/// Projects s_edge onto the image plane (maximum over the scales, remembering the arg-max).
pub fn project_edges(ss: &ScaleSpace) -> EdgeProjection {
    let mut sc = SalientScratch::default();
    sc.absorb_all(ss);
    sc.finish_projection().clone()
}

/// All salient points of a scale space, edgels first, then blobs and corners (as
/// [`super::salient::edgels`] followed by [`texels`]), with `scratch` for the intermediate planes.
pub fn salient_points(ss: &ScaleSpace, p: &VisionParams, scratch: &mut SalientScratch) -> Vec<SalientPoint> {
    scratch.absorb_all(ss);
    scratch.finish(ss, p)
}

/// Salient texels: the union of the projected scale-space maxima of s_blob and s_corner, each
/// with the orientation of the gradient at the scale that maximises s_edge at its pixel
/// (Chomat's rule). Where two maxima project onto the same pixel the larger-scale
/// one is nudged by one pixel. Strongest first per kind, at most `max_texels` in all.
pub fn texels(ss: &ScaleSpace, proj: &EdgeProjection, p: &VisionParams) -> Vec<SalientPoint> {
    let mut sc = SalientScratch::default();
    sc.absorb_all(ss);
    texels_from(ss, proj, sc.blob(), sc.corner(), p)
}

multiversion! {
/// The per-pixel work of [`SalientScratch::absorb`] on one row.
fn absorb_row(
    value: &mut [f32],
    level: &mut [f32],
    blob: &mut [f32],
    corner: &mut [f32],
    row: [&[f32]; 5],
    inv: f32,
    lf: f32,
) {
    let [ix, iy, ixx, ixy, iyy] = row;
    // Squared values (s_edge² = |σ∇I|² / σ); the square roots are taken once in `finish`.
    // Branch-free selects so that the loop vectorises; the level is kept as f32 for that.
    for (((v, lv), &a), &b) in value.iter_mut().zip(level.iter_mut()).zip(ix).zip(iy) {
        let (e2, old) = ((a * a + b * b) * inv, *v);
        // Arithmetic selects (exact: small integers, and max of non-NaN values).
        *lv += (lf - *lv) * ((e2 > old) as u32 as f32);
        *v = e2.max(old);
    }
    for ((b, &xx), &yy) in blob.iter_mut().zip(ixx).zip(iyy) {
        *b = s_blob(&[0.0, 0.0, xx, 0.0, yy]);
    }
    let bases = ix.iter().zip(iy).zip(ixx).zip(ixy).zip(iyy);
    for (c, ((((&x, &y), &xx), &xy), &yy)) in corner.iter_mut().zip(bases) {
        *c = s_corner(&[x, y, xx, xy, yy]);
    }
}
}

/// max(0, the largest value) (NaN-free input), with eight independent lanes so that it
/// vectorises; the maximum does not depend on the order of comparisons.
fn max8(v: &[f32]) -> f32 {
    let mut m = [0.0f32; 8];
    let chunks = v.chunks_exact(8);
    let rest = chunks.remainder();
    for c in chunks {
        for (m, &x) in m.iter_mut().zip(c) {
            *m = if x > *m { x } else { *m };
        }
    }
    rest.iter().chain(&m).fold(0.0f32, |a, &x| if x > a { x } else { a })
}

/// The largest of the per-level maxima over the inner levels 1..n−1 (0 for n < 3).
fn inner_max(m: &[f32]) -> f32 {
    if m.len() < 3 {
        0.0
    } else {
        m[1..m.len() - 1].iter().cloned().fold(0.0f32, f32::max)
    }
}
