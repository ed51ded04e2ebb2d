//! Salient points (dissertation §3.4.3): edgels from the projected s_edge scale space with
//! gradient-parallel non-maximum suppression, and texels as scale-space maxima of s_blob and
//! s_corner strictly enclosed in scale, projected and merged.
//!
//! Refinements beyond the dissertation (documented deviations): positions and intrinsic
//! scales are refined to sub-pixel / sub-level precision by fitting a parabola through the
//! maximum and its two neighbours (along the gradient for edgels, along x, y and log σ for
//! texels); thresholds are relative to the image's own maxima, so contrast does not matter.

use serde::{Deserialize, Serialize};

use super::params::VisionParams;
use super::passes::multiversion;
use super::scale_space::{s_edge, ScaleSpace};

/// The type of a salient point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum SalientKind {
    /// A gradient-parallel maximum of the projected s_edge.
    Edgel,
    /// A scale-space maximum of s_blob.
    Blob,
    /// A scale-space maximum of s_corner.
    Corner,
}

/// One salient point with its intrinsic scale and orientation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SalientPoint {
    /// Edgel, blob or corner.
    pub kind: SalientKind,
    /// Column (pixels, sub-pixel).
    pub x: f64,
    /// Row (pixels, down, sub-pixel).
    pub y: f64,
    /// Intrinsic scale σ in pixels.
    pub scale: f64,
    /// Image angle atan2(I_y, I_x) in [0, 2π) (Chomat's rule for texels).
    pub orientation: f64,
    /// The value of the scale function at the maximum.
    pub strength: f64,
}

/// The scale-space projection of s_edge: per pixel the maximum over σ and its level.
#[derive(Debug, Clone, Default)]
pub struct EdgeProjection {
    /// max_σ s_edge per pixel.
    pub value: Vec<f32>,
    /// The level index attaining it.
    pub level: Vec<u8>,
    /// The largest value (0 when all are smaller).
    pub max: f32,
}

/// Vertex offset of the parabola through (−1, a), (0, b), (1, c), clamped to ±½.
fn parabola_offset(a: f64, b: f64, c: f64) -> f64 {
    let den = a - 2.0 * b + c;
    if den < 0.0 {
        (0.5 * (a - c) / den).clamp(-0.5, 0.5)
    } else {
        0.0
    }
}

/// The fractional level at which the scale function `f` peaks near integer level `l`.
fn refine_level(f: impl Fn(usize) -> f64, l: usize, n: usize) -> f64 {
    if l == 0 || l + 1 >= n {
        return l as f64;
    }
    l as f64 + parabola_offset(f(l - 1), f(l), f(l + 1))
}

fn bilinear(v: &[f32], w: usize, h: usize, x: f64, y: f64) -> f64 {
    let xc = x.clamp(0.0, (w - 1) as f64);
    let yc = y.clamp(0.0, (h - 1) as f64);
    let (x0, y0) = (xc.floor() as usize, yc.floor() as usize);
    let (x1, y1) = ((x0 + 1).min(w - 1), (y0 + 1).min(h - 1));
    let (fx, fy) = (xc - x0 as f64, yc - y0 as f64);
    let g = |x: usize, y: usize| v[y * w + x] as f64;
    (g(x0, y0) * (1.0 - fx) + g(x1, y0) * fx) * (1.0 - fy) + (g(x0, y1) * (1.0 - fx) + g(x1, y1) * fx) * fy
}

fn sigma_at(ss: &ScaleSpace, t: f64) -> f64 {
    ss.sigmas()[0] * 2f64.powf(t / 2.0)
}

/// Salient edgels: gradient-parallel maxima of the projected s_edge above the threshold
/// max(edgel_threshold · max, edgel_noise_factor · median), strongest first, at most
/// `max_edgels`.
pub fn edgels(ss: &ScaleSpace, proj: &EdgeProjection, p: &VisionParams) -> Vec<SalientPoint> {
    edgels_with(ss, proj, p, &mut Vec::new())
}

pub(crate) fn edgels_with(
    ss: &ScaleSpace,
    proj: &EdgeProjection,
    p: &VisionParams,
    sorted: &mut Vec<f32>,
) -> Vec<SalientPoint> {
    let (w, h) = (ss.width(), ss.height());
    let margin = p.border_margin.max(1.0).ceil() as usize;
    if w <= 2 * margin || h <= 2 * margin {
        return Vec::new();
    }
    let vmax = proj.max as f64;
    sorted.clear();
    sorted.extend_from_slice(&proj.value);
    let mid = sorted.len() / 2;
    let median = *sorted.select_nth_unstable_by(mid, |a, b| a.total_cmp(b)).1 as f64;
    let thr = (p.edgel_threshold * vmax).max(p.edgel_noise_factor * median).max(0.4 * p.min_contrast);
    let n = ss.sigmas().len();
    let mut out = Vec::new();
    for y in margin..h - margin {
        for x in margin..w - margin {
            let i = y * w + x;
            let m = proj.value[i] as f64;
            if m < thr || m <= 0.0 {
                continue;
            }
            let l = proj.level[i] as usize;
            let r = ss.level(l)[i];
            let theta = (r[1] as f64).atan2(r[0] as f64);
            let (c, s) = (theta.cos(), theta.sin());
            let a = bilinear(&proj.value, w, h, x as f64 - c, y as f64 - s);
            let b = bilinear(&proj.value, w, h, x as f64 + c, y as f64 + s);
            if !(m > a && m >= b) {
                continue;
            }
            let off = parabola_offset(a, m, b);
            let t = refine_level(|k| s_edge(&ss.level(k)[i], ss.sigmas()[k] as f32) as f64, l, n);
            out.push(SalientPoint {
                kind: SalientKind::Edgel,
                x: x as f64 + off * c,
                y: y as f64 + off * s,
                scale: sigma_at(ss, t),
                orientation: theta.rem_euclid(std::f64::consts::TAU),
                strength: m,
            });
        }
    }
    out.retain(|q| supported(ss, q, p.border_margin));
    strongest(out, p.max_edgels)
}

/// True when the point's support (a disc of radius max(σ, margin)) lies inside the image.
fn supported(ss: &ScaleSpace, q: &SalientPoint, margin: f64) -> bool {
    let r = q.scale.max(margin);
    let (w, h) = ((ss.width() - 1) as f64, (ss.height() - 1) as f64);
    q.x >= r && q.y >= r && q.x <= w - r && q.y <= h - r
}

fn strongest(mut pts: Vec<SalientPoint>, k: usize) -> Vec<SalientPoint> {
    pts.sort_by(|a, b| b.strength.total_cmp(&a.strength).then(a.y.total_cmp(&b.y)).then(a.x.total_cmp(&b.x)));
    pts.truncate(k);
    pts
}

/// Scale-space maxima of one scale function (26-neighbourhood, strictly inside in scale; ties
/// broken by scan order), with sub-pixel and sub-level refinement.
fn scale_space_maxima(
    ss: &ScaleSpace,
    (f, vmax): (&[Vec<f32>], f32),
    rel_threshold: f64,
    floor: f64,
    margin: usize,
    kind: SalientKind,
) -> Vec<SalientPoint> {
    let (w, h, n) = (ss.width(), ss.height(), f.len());
    let mut out = Vec::new();
    if n < 3 || w <= 2 * margin || h <= 2 * margin {
        return out;
    }
    let thr = (rel_threshold as f32 * vmax).max(floor as f32).max(f32::MIN_POSITIVE);
    const CHUNK: usize = 16;
    for l in 1..n - 1 {
        for y in margin..h - margin {
            for x0 in (margin..w - margin).step_by(CHUNK) {
                // Most pixels are below the threshold or not a maximum of their four in-level
                // neighbours: skip chunks without a candidate (the count vectorises).
                let end = (x0 + CHUNK).min(w - margin);
                if candidates(&f[l], y * w + x0, y * w + end, w, thr) == 0 {
                    continue;
                }
                for x in x0..end {
                    let i = y * w + x;
                    let v = f[l][i];
                    if v < thr || !is_maximum(f, l, i, w) {
                        continue;
                    }
                    let g = |k: usize, j: usize| f[k][j] as f64;
                    let ox = parabola_offset(g(l, i - 1), v as f64, g(l, i + 1));
                    let oy = parabola_offset(g(l, i - w), v as f64, g(l, i + w));
                    let t = l as f64 + parabola_offset(g(l - 1, i), v as f64, g(l + 1, i));
                    out.push(SalientPoint {
                        kind,
                        x: x as f64 + ox,
                        y: y as f64 + oy,
                        scale: sigma_at(ss, t),
                        orientation: 0.0,
                        strength: v as f64,
                    });
                }
            }
        }
    }
    out
}

multiversion! {
/// The number of pixels i in start..end of plane `f` (rows `w` wide, not on its first or last
/// row or column) at or above `thr` that pass the in-level test of [`is_maximum`].
fn candidates(f: &[f32], start: usize, end: usize, w: usize, thr: f32) -> usize {
    let (c, l, r) = (&f[start..end], &f[start - 1..end - 1], &f[start + 1..end + 1]);
    let (u, d) = (&f[start - w..end - w], &f[start + w..end + w]);
    let mut n = 0u32;
    for ((((&v, &l), &r), &u), &d) in c.iter().zip(l).zip(r).zip(u).zip(d) {
        n += (v >= thr && v > l && v >= r && v > u && v >= d) as u32;
    }
    n as usize
}
}

/// True when f[l][i] is the maximum of its 26-neighbourhood in (x, y, level): larger than
/// every neighbour, and than those that come earlier in (level, row, column) order when
/// equal (ties go to the first in scan order).
fn is_maximum(f: &[Vec<f32>], l: usize, i: usize, w: usize) -> bool {
    let v = f[l][i];
    // Cheap in-level rejection first; most candidates fail here.
    let fl = &f[l];
    if fl[i - 1] >= v || fl[i + 1] > v || fl[i - w] >= v || fl[i + w] > v {
        return false;
    }
    for dl in [0i64, -1, 1] {
        for dy in [-1i64, 0, 1] {
            for dx in [-1i64, 0, 1] {
                if dl == 0 && dy == 0 && dx == 0 {
                    continue;
                }
                let j = (i as i64 + dy * w as i64 + dx) as usize;
                let u = f[(l as i64 + dl) as usize][j];
                let earlier = (dl, dy, dx) < (0, 0, 0);
                if u > v || (earlier && u == v) {
                    return false;
                }
            }
        }
    }
    true
}

/// Texels from precomputed planes: per scale function its per-level values and the largest
/// value over the inner levels 1..n−1.
pub(crate) fn texels_from(
    ss: &ScaleSpace,
    proj: &EdgeProjection,
    blob: (&[Vec<f32>], f32),
    corner: (&[Vec<f32>], f32),
    p: &VisionParams,
) -> Vec<SalientPoint> {
    let margin = p.border_margin.max(1.0).ceil() as usize;
    let mut b = scale_space_maxima(ss, blob, p.blob_threshold, 0.5 * p.min_contrast, margin, SalientKind::Blob);
    let mut c =
        scale_space_maxima(ss, corner, p.corner_threshold, 0.03 * p.min_contrast.powi(3), margin, SalientKind::Corner);
    b.retain(|q| supported(ss, q, p.border_margin));
    c.retain(|q| supported(ss, q, p.border_margin));
    // Share the budget in proportion to the counts, strongest of each kind first.
    let total = b.len() + c.len();
    if total > p.max_texels {
        let nb = ((b.len() * p.max_texels) as f64 / total as f64).round() as usize;
        b = strongest(b, nb);
        c = strongest(c, p.max_texels - nb.min(p.max_texels));
    } else {
        b = strongest(b, usize::MAX);
        c = strongest(c, usize::MAX);
    }
    let (w, h) = (ss.width(), ss.height());
    let mut all: Vec<SalientPoint> = b.into_iter().chain(c).collect();
    // Projection collisions: the smaller-scale point keeps the pixel, the larger-scale one is
    // nudged by a pixel (to the first free neighbour), so each pixel has one intrinsic scale.
    let mut order: Vec<usize> = (0..all.len()).collect();
    order.sort_by(|&i, &j| all[i].scale.total_cmp(&all[j].scale));
    let mut taken = std::collections::HashSet::new();
    for i in order {
        let q = &mut all[i];
        let key = |x: f64, y: f64| (x.round() as i64, y.round() as i64);
        if !taken.insert(key(q.x, q.y)) {
            for (dx, dy) in [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0), (1.0, 1.0), (-1.0, -1.0)] {
                let (nx, ny) = ((q.x + dx).clamp(0.0, (w - 1) as f64), (q.y + dy).clamp(0.0, (h - 1) as f64));
                if taken.insert(key(nx, ny)) {
                    (q.x, q.y) = (nx, ny);
                    break;
                }
            }
        }
    }
    for q in all.iter_mut() {
        let xi = (q.x.round() as usize).min(w - 1);
        let yi = (q.y.round() as usize).min(h - 1);
        let l = proj.level[yi * w + xi] as usize;
        let r = ss.sample_level(q.x, q.y, l as f64);
        q.orientation = r[1].atan2(r[0]).rem_euclid(std::f64::consts::TAU);
    }
    all
}
