//! From per-view probability maps to one 3-D grasping point (Saxena et al. 2006, §2.3–2.4).
//!
//! The workspace is a regular grid of cells. A cell's image in view i is the pixel its centre
//! projects to; the ray through that pixel crosses K cells of the grid, and if the pixel holds
//! a grasping point's image, any of them may be it. With the paper's naive-Bayes assumptions
//! a cell is a grasping point with probability 1 − (1 − P_i)^{1/K} given view i (Eq. 5), and
//! the views combine by a product (Eq. 7), so the MAP cell maximises
//! Σ_i ln(1 − (1 − P_i)^{1/K_i}) (Eq. 9). We search a coarse grid, then a grid 4× finer
//! around the coarse MAP cell. For comparison, [`least_squares_point`] intersects the rays
//! through each view's most probable pixel in the least-squares sense.

use super::classifier::ProbabilityMap;
use crate::render::posed_camera::{cross, dot};
use crate::render::PosedCamera;

/// Smallest per-view probability used (keeps the logarithm finite).
const P_FLOOR: f64 = 1e-9;
/// Refinement: the fine grid's step is the coarse step over this.
const REFINE: f64 = 4.0;

/// The workspace box searched (m): x, y in ±`half_width`, z in [0, `top`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Workspace {
    /// Half-width in x and y (m).
    pub half_width: f64,
    /// Top (m); the bottom is the table.
    pub top: f64,
    /// Coarse cell size (m).
    pub step: f64,
}

/// The MAP grasping point and what it rests on.
#[derive(Debug, Clone, PartialEq)]
pub struct Triangulation {
    /// Centre of the refined MAP cell (world, m).
    pub point: [f64; 3],
    /// Its log posterior (up to a constant).
    pub log_posterior: f64,
    /// The posterior mean over the fine grid around the MAP cell (the estimate that minimises
    /// the expected squared error, where the MAP cell minimises the chance of a miss).
    pub mean: [f64; 3],
}

/// Length of the ray p + t·d (t ≥ 0, unit d) inside the workspace box (slab method).
fn chord(ws: &Workspace, origin: [f64; 3], dir: [f64; 3]) -> f64 {
    let lo = [-ws.half_width, -ws.half_width, 0.0];
    let hi = [ws.half_width, ws.half_width, ws.top];
    let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
    for k in 0..3 {
        if dir[k].abs() < 1e-12 {
            if origin[k] < lo[k] || origin[k] > hi[k] {
                return 0.0;
            }
            continue;
        }
        let (a, b) = ((lo[k] - origin[k]) / dir[k], (hi[k] - origin[k]) / dir[k]);
        t0 = t0.max(a.min(b));
        t1 = t1.min(a.max(b));
    }
    (t1 - t0.max(0.0)).max(0.0)
}

/// Eq. 9's terms of one view at every location of its probability map, for cells of size
/// `step`: ln(1 − (1 − P)^{1/K}) with K the number of cells the location's ray crosses. A
/// cell's term is then the bilinear value at its image (interpolating the term rather than P:
/// the same at the grid's locations, and it spares a logarithm per cell and view).
fn view_terms(camera: &PosedCamera, map: &ProbabilityMap, ws: &Workspace, step: f64) -> ProbabilityMap {
    let [gw, _] = map.grid;
    let values = map
        .values
        .iter()
        .enumerate()
        .map(|(i, &p)| {
            let px =
                [(i % gw) as f64, (i / gw) as f64].map(|g| g * map.stride as f64 + (map.stride as f64 - 1.0) / 2.0);
            let k = (chord(ws, camera.position, camera.ray_direction(px)) / step).max(1.0);
            let prob = (p as f64).clamp(P_FLOOR, 1.0 - 1e-12);
            // 1 − (1 − P)^{1/K}, computed as −expm1(ln(1 − P)/K) for accuracy at small P.
            (-((-prob).ln_1p() / k).exp_m1()).max(P_FLOOR).ln() as f32
        })
        .collect();
    ProbabilityMap { grid: map.grid, stride: map.stride, values }
}

/// One view's terms at both grid resolutions.
struct ViewTerms<'a> {
    camera: &'a PosedCamera,
    coarse: ProbabilityMap,
    fine: ProbabilityMap,
}

fn log_posterior(views: &[ViewTerms<'_>], p: [f64; 3], fine: bool) -> f64 {
    views
        .iter()
        .map(|v| match v.camera.project(p).filter(|px| v.camera.contains(*px)) {
            Some(px) => {
                if fine {
                    v.fine.at(px)
                } else {
                    v.coarse.at(px)
                }
            }
            // A cell outside a view's image gets the least support a view can give.
            None => P_FLOOR.ln(),
        })
        .sum()
}

/// The MAP grid cell of Eq. 9 over `ws`, refined on a 4× finer grid around the coarse winner.
/// Cells are visited in a fixed order and ties keep the first, so the result is deterministic.
pub fn map_point(views: &[(&PosedCamera, &ProbabilityMap)], ws: &Workspace) -> Triangulation {
    let fine = ws.step / REFINE;
    let views: Vec<ViewTerms<'_>> = views
        .iter()
        .map(|(camera, map)| ViewTerms {
            camera,
            coarse: view_terms(camera, map, ws, ws.step),
            fine: view_terms(camera, map, ws, fine),
        })
        .collect();
    let n_xy = ((2.0 * ws.half_width / ws.step).round() as usize).max(1);
    let n_z = ((ws.top / ws.step).round() as usize).max(1);
    let centre = |i: usize, n: usize, lo: f64, len: f64| lo + (i as f64 + 0.5) * len / n as f64;
    let mut best = Triangulation { point: [0.0; 3], log_posterior: f64::NEG_INFINITY, mean: [0.0; 3] };
    for iz in 0..n_z {
        for iy in 0..n_xy {
            for ix in 0..n_xy {
                let p = [
                    centre(ix, n_xy, -ws.half_width, 2.0 * ws.half_width),
                    centre(iy, n_xy, -ws.half_width, 2.0 * ws.half_width),
                    centre(iz, n_z, 0.0, ws.top),
                ];
                let l = log_posterior(&views, p, false);
                if l > best.log_posterior {
                    best = Triangulation { point: p, log_posterior: l, mean: p };
                }
            }
        }
    }
    // The fine grid: cells of step/4 covering the coarse winner and a coarse cell around it.
    let reach = REFINE as isize; // ±4 fine cells = ±1 coarse cell
    let coarse = best.point;
    let mut cells = Vec::with_capacity((2 * reach as usize + 1).pow(3));
    let mut refined = Triangulation { point: coarse, log_posterior: f64::NEG_INFINITY, mean: coarse };
    for dz in -reach..=reach {
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let p = [coarse[0] + dx as f64 * fine, coarse[1] + dy as f64 * fine, coarse[2] + dz as f64 * fine];
                let inside =
                    p[0].abs() <= ws.half_width && p[1].abs() <= ws.half_width && (0.0..=ws.top).contains(&p[2]);
                if !inside {
                    continue;
                }
                let l = log_posterior(&views, p, true);
                cells.push((p, l));
                if l > refined.log_posterior {
                    refined.point = p;
                    refined.log_posterior = l;
                }
            }
        }
    }
    let (mut mean, mut total) = ([0.0; 3], 0.0);
    for (p, l) in &cells {
        let w = (l - refined.log_posterior).exp();
        (0..3).for_each(|k| mean[k] += w * p[k]);
        total += w;
    }
    refined.mean = mean.map(|m| m / total);
    refined
}

/// The point nearest (in summed squared distance) to the rays from each camera through its
/// pixel; `None` when the rays are (nearly) parallel.
pub fn least_squares_point(rays: &[(&PosedCamera, [f64; 2])]) -> Option<[f64; 3]> {
    // Σ (I − d dᵀ) x = Σ (I − d dᵀ) c.
    let mut a = [[0.0; 3]; 3];
    let mut b = [0.0; 3];
    for (cam, px) in rays {
        let d = cam.ray_direction(*px);
        let c = cam.position;
        for i in 0..3 {
            for j in 0..3 {
                let m = if i == j { 1.0 } else { 0.0 } - d[i] * d[j];
                a[i][j] += m;
                b[i] += m * c[j];
            }
        }
    }
    let det3 = |c: [[f64; 3]; 3]| dot(c[0], cross(c[1], c[2]));
    let det = det3(a);
    if det.is_nan() || det.abs() < 1e-9 {
        return None;
    }
    // Cramer's rule; the matrix is symmetric, so its rows are its columns.
    Some([det3([b, a[1], a[2]]) / det, det3([a[0], b, a[2]]) / det, det3([a[0], a[1], b]) / det])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rig() -> Vec<PosedCamera> {
        let target = [0.0, 0.0, 0.025];
        vec![
            PosedCamera::look_at(128, 128, 384.0, [0.0001, 0.0, 0.6], target),
            PosedCamera::look_at(128, 128, 384.0, [0.39, 0.0, 0.41], target),
            PosedCamera::look_at(128, 128, 384.0, [-0.2, 0.34, 0.41], target),
        ]
    }

    /// A map that is a Gaussian blob of peak `peak` around pixel `c`, on a low floor.
    fn blob(c: [f64; 2], sigma: f64, peak: f64) -> ProbabilityMap {
        let (gw, gh, stride) = (64, 64, 2);
        let values = (0..gw * gh)
            .map(|i| {
                let (x, y) = ((i % gw) as f64 * 2.0 + 0.5, (i / gw) as f64 * 2.0 + 0.5);
                let d2 = (x - c[0]).powi(2) + (y - c[1]).powi(2);
                (1e-4 + peak * (-d2 / (2.0 * sigma * sigma)).exp()) as f32
            })
            .collect();
        ProbabilityMap { grid: [gw, gh], stride, values }
    }

    #[test]
    fn map_and_least_squares_find_a_point_seen_in_every_view() {
        let cams = rig();
        let truth = [0.012, -0.008, 0.027];
        let maps: Vec<ProbabilityMap> = cams.iter().map(|c| blob(c.project(truth).unwrap(), 2.0, 0.8)).collect();
        let views: Vec<(&PosedCamera, &ProbabilityMap)> = cams.iter().zip(&maps).collect();
        let ws = Workspace { half_width: 0.05, top: 0.08, step: 0.002 };
        let t = map_point(&views, &ws);
        let err = (0..3).map(|k| (t.point[k] - truth[k]).powi(2)).sum::<f64>().sqrt();
        assert!(err < 0.0008, "MAP {:?} vs {truth:?}: {err}", t.point);
        let rays: Vec<(&PosedCamera, [f64; 2])> = cams.iter().map(|c| (c, c.project(truth).unwrap())).collect();
        let ls = least_squares_point(&rays).unwrap();
        let err = (0..3).map(|k| (ls[k] - truth[k]).powi(2)).sum::<f64>().sqrt();
        assert!(err < 1e-9, "{ls:?}");
    }

    #[test]
    fn a_false_detection_in_one_view_does_not_win() {
        let cams = rig();
        let truth = [-0.01, 0.015, 0.024];
        let mut maps: Vec<ProbabilityMap> = cams.iter().map(|c| blob(c.project(truth).unwrap(), 2.0, 0.6)).collect();
        // View 1 also sees a stronger blob elsewhere that no other view supports.
        let decoy = blob(cams[1].project([0.03, 0.03, 0.01]).unwrap(), 2.0, 0.95);
        for (v, d) in maps[1].values.iter_mut().zip(&decoy.values) {
            *v = v.max(*d);
        }
        let views: Vec<(&PosedCamera, &ProbabilityMap)> = cams.iter().zip(&maps).collect();
        let t = map_point(&views, &Workspace { half_width: 0.05, top: 0.08, step: 0.002 });
        // The decoy is 35 mm away; the estimate stays on the point every view supports.
        for q in [t.point, t.mean] {
            let err = (0..3).map(|k| (q[k] - truth[k]).powi(2)).sum::<f64>().sqrt();
            assert!(err < 0.0015, "{q:?}");
        }
    }
}
