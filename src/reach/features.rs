//! Saxena et al.'s patch features (2006, §2.1), adapted to grey images.
//!
//! Per patch and scale, 17 energies: 6 oriented edge filters and the 9 Laws' 3×3 masks on
//! the intensity, plus 2 low-frequency channels in place of the paper's two colour channels
//! (our images have none): the squared contrast of the locally averaged intensity against the
//! image's median (the table's level), and its darker-than-the-table part (shadows, dark
//! objects). Each energy is the mean of the squared filter output over the patch; we feed its
//! logarithm to the classifier, as the energies span several decades.
//!
//! Three scales: the image itself and 3×3 and 9×9 box-averaged copies, with the patch side
//! fixed in each copy's pixels, so the coarse patches see 3× and 9× more of the scene. The
//! feature vector of a patch is its own 17 energies at 3 scales and those of its 24
//! neighbours of a 5×5 window at the finest scale: 17·3 + 24·17 = 459 (the paper's count).
//!
//! The edge energies use the steerability of first derivatives: the energy of the derivative
//! at angle θ is cos²θ·Σgx² + 2 sinθ cosθ·Σgx·gy + sin²θ·Σgy², so 6 orientations cost 3 sums.
//! The derivatives are 5×5 Gaussian derivatives (σ = 1 px), an oriented edge family of the
//! paper's 5×5 size (its masks are Nevatia–Babu templates), distinct from the 3×3 Laws masks.

use image::GrayImage;

/// Energies per patch and scale.
pub const PER_SCALE: usize = 17;
/// Scales (box factors 1, 3, 9).
pub const SCALES: usize = 3;
/// Neighbours of the 5×5 window.
pub const NEIGHBOURS: usize = 24;
/// The feature dimension: 17·3 + 24·17.
pub const DIM: usize = PER_SCALE * SCALES + NEIGHBOURS * PER_SCALE;

/// Planes whose patch means make the 17 energies: gx², gx·gy, gy², 9 Laws, 2 grey channels.
const PLANES: usize = 14;
/// Offset inside the logarithm (energies of a flat patch are 0).
const LOG_FLOOR: f64 = 1e-7;

/// The 17 energies of every evaluation location at every scale.
#[derive(Debug, Clone, PartialEq)]
pub struct FeatureMaps {
    /// Evaluation locations per row and per column.
    pub grid: [usize; 2],
    /// Spacing of the locations (px).
    pub stride: usize,
    /// Neighbour spacing in locations (patch / stride).
    patch_steps: usize,
    /// `energies[s][(gy * gw + gx) * 17 + k]`.
    energies: [Vec<f32>; SCALES],
}

/// Summed-area table of one plane (f64, one extra row and column of zeros).
struct Integral {
    w: usize,
    sums: Vec<f64>,
}

impl Integral {
    fn new(plane: &[f64], w: usize, h: usize) -> Self {
        let mut sums = vec![0.0; (w + 1) * (h + 1)];
        for y in 0..h {
            let mut row = 0.0;
            for x in 0..w {
                row += plane[y * w + x];
                sums[(y + 1) * (w + 1) + x + 1] = sums[y * (w + 1) + x + 1] + row;
            }
        }
        Self { w, sums }
    }

    /// Mean over the pixel rectangle [x0, x1) × [y0, y1) (non-empty).
    fn mean(&self, x0: usize, y0: usize, x1: usize, y1: usize) -> f64 {
        let s = &self.sums;
        let w = self.w + 1;
        let total = s[y1 * w + x1] - s[y0 * w + x1] - s[y1 * w + x0] + s[y0 * w + x0];
        total / ((x1 - x0) * (y1 - y0)) as f64
    }
}

/// Box average by `factor` (partial blocks at the border average what they hold).
fn box_down(img: &[f64], w: usize, h: usize, factor: usize) -> (Vec<f64>, usize, usize) {
    let (ws, hs) = (w.div_ceil(factor), h.div_ceil(factor));
    let mut out = vec![0.0; ws * hs];
    for (yo, row) in out.chunks_mut(ws).enumerate() {
        for (xo, v) in row.iter_mut().enumerate() {
            let (x1, y1) = (((xo + 1) * factor).min(w), ((yo + 1) * factor).min(h));
            let mut sum = 0.0;
            for y in yo * factor..y1 {
                sum += img[y * w + xo * factor..y * w + x1].iter().sum::<f64>();
            }
            *v = sum / ((x1 - xo * factor) * (y1 - yo * factor)) as f64;
        }
    }
    (out, ws, hs)
}

/// Samples of the unit-sum Gaussian (σ = 1 px) at −2…2 px: the edge filters' smoothing.
const EDGE_SMOOTH: [f64; 5] = [0.054_488_684_5, 0.244_201_342_0, 0.402_619_946_9, 0.244_201_342_0, 0.054_488_684_5];
/// Samples of its derivative, scaled to respond 1 to a unit intensity ramp: the edge filters'
/// derivative (x G(x) / Σ x² G(x) at x = −2…2).
const EDGE_DERIVATIVE: [f64; 5] = [-0.117_901_044_4, -0.264_197_911_1, 0.0, 0.264_197_911_1, 0.117_901_044_4];

/// The 14 squared-response planes of one scale's image (clamp-to-edge borders).
fn planes(img: &[f64], w: usize, h: usize, median: f64) -> Vec<Integral> {
    const L3: [f64; 3] = [1.0 / 4.0, 2.0 / 4.0, 1.0 / 4.0];
    const E3: [f64; 3] = [-0.5, 0.0, 0.5];
    const S3: [f64; 3] = [-0.25, 0.5, -0.25];
    let masks = [L3, E3, S3];
    let at = |x: isize, y: isize| img[(y.clamp(0, h as isize - 1) as usize) * w + x.clamp(0, w as isize - 1) as usize];
    let mut out: Vec<Vec<f64>> = vec![vec![0.0; w * h]; PLANES];
    for y in 0..h as isize {
        for x in 0..w as isize {
            let mut n = [[0.0; 3]; 3];
            for (dy, row) in n.iter_mut().enumerate() {
                for (dx, v) in row.iter_mut().enumerate() {
                    *v = at(x + dx as isize - 1, y + dy as isize - 1);
                }
            }
            let i = y as usize * w + x as usize;
            // Laws' masks: vertical vector a, horizontal vector b.
            let mut laws = [0.0; 9];
            for (ai, a) in masks.iter().enumerate() {
                for (bi, b) in masks.iter().enumerate() {
                    let mut r = 0.0;
                    for dy in 0..3 {
                        for dx in 0..3 {
                            r += a[dy] * b[dx] * n[dy][dx];
                        }
                    }
                    laws[ai * 3 + bi] = r;
                }
            }
            // The edge filters' derivatives: 5×5 Gaussian derivatives (σ = 1 px), wider than
            // and distinct from the 3×3 Laws masks.
            let (mut gx, mut gy) = (0.0, 0.0);
            for (j, gj) in EDGE_SMOOTH.iter().enumerate() {
                for (k, dk) in EDGE_DERIVATIVE.iter().enumerate() {
                    let (dj, dkk) = (j as isize - 2, k as isize - 2);
                    gx += gj * dk * at(x + dkk, y + dj);
                    gy += gj * dk * at(x + dj, y + dkk);
                }
            }
            out[0][i] = gx * gx;
            out[1][i] = gx * gy;
            out[2][i] = gy * gy;
            for k in 0..9 {
                out[3 + k][i] = laws[k] * laws[k];
            }
            let contrast = laws[0] - median;
            out[12][i] = contrast * contrast;
            out[13][i] = contrast.min(0.0).powi(2);
        }
    }
    out.iter().map(|p| Integral::new(p, w, h)).collect()
}

/// The 17 log energies of the planes' means over one patch.
fn patch_energies(planes: &[Integral], x0: usize, y0: usize, x1: usize, y1: usize, out: &mut [f32]) {
    let m: Vec<f64> = planes.iter().map(|p| p.mean(x0, y0, x1, y1)).collect();
    for (k, o) in out.iter_mut().take(6).enumerate() {
        let (s, c) = (k as f64 * std::f64::consts::PI / 6.0).sin_cos();
        let e = c * c * m[0] + 2.0 * s * c * m[1] + s * s * m[2];
        *o = (e.max(0.0) + LOG_FLOOR).ln() as f32;
    }
    for k in 0..11 {
        out[6 + k] = (m[3 + k] + LOG_FLOOR).ln() as f32;
    }
}

/// Median grey level of the image in [0, 1].
fn median(image: &GrayImage) -> f64 {
    let mut hist = [0usize; 256];
    for p in image.pixels() {
        hist[p.0[0] as usize] += 1;
    }
    let half = (image.width() as usize * image.height() as usize).div_ceil(2);
    let mut seen = 0;
    for (v, n) in hist.iter().enumerate() {
        seen += n;
        if seen >= half {
            return v as f64 / 255.0;
        }
    }
    1.0
}

impl FeatureMaps {
    /// The energies of `image` at locations every `stride` px, patches of `patch` px
    /// (`stride` divides `patch`; both validated by the scene).
    pub fn new(image: &GrayImage, patch: usize, stride: usize) -> Self {
        let (w, h) = (image.width() as usize, image.height() as usize);
        let base: Vec<f64> = image.pixels().map(|p| p.0[0] as f64 / 255.0).collect();
        let med = median(image);
        let grid = [w / stride, h / stride];
        let mut energies: [Vec<f32>; SCALES] = Default::default();
        for (s, maps) in energies.iter_mut().enumerate() {
            let factor = 3usize.pow(s as u32);
            let (img, ws, hs) = if factor == 1 { (base.clone(), w, h) } else { box_down(&base, w, h, factor) };
            let planes = planes(&img, ws, hs, med);
            let side = patch.min(ws).min(hs);
            *maps = vec![0.0; grid[0] * grid[1] * PER_SCALE];
            for gy in 0..grid[1] {
                for gx in 0..grid[0] {
                    // The location's centre in this scale's pixels; the patch around it, clamped inside.
                    let (cx, cy) = (Self::centre(gx, stride), Self::centre(gy, stride));
                    let (sx, sy) = ((cx + 0.5) / factor as f64, (cy + 0.5) / factor as f64);
                    let x0 = ((sx - side as f64 / 2.0).round().max(0.0) as usize).min(ws - side);
                    let y0 = ((sy - side as f64 / 2.0).round().max(0.0) as usize).min(hs - side);
                    let at = (gy * grid[0] + gx) * PER_SCALE;
                    patch_energies(&planes, x0, y0, x0 + side, y0 + side, &mut maps[at..at + PER_SCALE]);
                }
            }
        }
        Self { grid, stride, patch_steps: (patch / stride).max(1), energies }
    }

    /// Pixel coordinate of the centre of location `g` along one axis.
    pub fn centre(g: usize, stride: usize) -> f64 {
        (g * stride) as f64 + (stride as f64 - 1.0) / 2.0
    }

    /// The 459-dimensional feature vector of location (gx, gy) into `out`; neighbours past the
    /// border repeat the edge location.
    pub fn vector(&self, gx: usize, gy: usize, out: &mut [f32]) {
        let [gw, gh] = self.grid;
        let block = |s: usize, x: usize, y: usize| {
            let at = (y * gw + x) * PER_SCALE;
            &self.energies[s][at..at + PER_SCALE]
        };
        for s in 0..SCALES {
            out[s * PER_SCALE..(s + 1) * PER_SCALE].copy_from_slice(block(s, gx, gy));
        }
        let mut k = SCALES * PER_SCALE;
        let step = self.patch_steps as isize;
        for dy in -2isize..=2 {
            for dx in -2isize..=2 {
                if dx == 0 && dy == 0 {
                    continue;
                }
                let x = (gx as isize + dx * step).clamp(0, gw as isize - 1) as usize;
                let y = (gy as isize + dy * step).clamp(0, gh as isize - 1) as usize;
                out[k..k + PER_SCALE].copy_from_slice(block(0, x, y));
                k += PER_SCALE;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Luma;

    #[test]
    fn the_dimension_is_the_papers() {
        assert_eq!(DIM, 459);
    }

    /// A vertical step edge: the 0° derivative (across the edge) carries the edge energy and
    /// the 90° one none; a flat image has no edge or texture energy at all.
    #[test]
    fn edge_energy_follows_the_edge_orientation() {
        let edge = GrayImage::from_fn(32, 32, |x, _| Luma([if x < 16 { 40 } else { 200 }]));
        let maps = FeatureMaps::new(&edge, 4, 2);
        let mut v = vec![0.0; DIM];
        maps.vector(7, 8, &mut v); // the location centred at x = 14.5, its patch spans the step
        let (across, along) = (v[0] as f64, v[3] as f64);
        assert!(across > -4.0 && along < (LOG_FLOOR * 1.01).ln(), "{across} {along}");
        // The edge filter is not the L3E3 Laws mask (their energies differ on the same patch).
        assert!((v[0] - v[7]).abs() > 0.05, "{} {}", v[0], v[7]);
        // 30° and 150° see cos² 30° = 3/4 of the energy.
        assert!(((v[1] - v[0]) as f64 - 0.75f64.ln()).abs() < 1e-4 && (v[1] - v[5]).abs() < 1e-5);
        let flat = GrayImage::from_pixel(32, 32, Luma([120]));
        FeatureMaps::new(&flat, 4, 2).vector(5, 5, &mut v);
        // Everything but the L3L3 energy (the squared mean intensity) is zero.
        let zero = |k: usize| (v[k] as f64 - LOG_FLOOR.ln()).abs() < 1e-3;
        assert!((0..PER_SCALE).filter(|&k| k != 6).all(zero), "{v:?}");
    }
}
