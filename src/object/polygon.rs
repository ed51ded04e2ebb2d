//! Cross-sections of the novel categories: regular n-gons and random convex polygons
//! (docs/algorithms.md §1, "Novel objects").

use std::f64::consts::{PI, TAU};

use rand::RngExt;

use super::params::IrregularParams;
use super::sections::{normal_within_sigmas, polygon_area};

/// A regular n-gon of circumradius `r`, counter-clockwise, centred on the origin, with face 0
/// (from vertex 0 to vertex 1) facing +x: vertex k at angle (2k − 1)π/n.
pub fn regular(n: usize, r: f64) -> Vec<[f64; 2]> {
    (0..n)
        .map(|k| {
            let a = (2.0 * k as f64 - 1.0) * PI / n as f64;
            [r * a.cos(), r * a.sin()]
        })
        .collect()
}

/// Interior angles above this (deg) are refused: such a vertex is no visible corner, and the
/// two faces beside it are one face to a fingertip.
pub const MAX_INTERIOR_ANGLE_DEG: f64 = 165.0;

/// Draws attempts before falling back to the regular polygon of the mean radius.
const ATTEMPTS: usize = 1000;

/// A random convex polygon: n vertices (uniform in `vertices_range`) at evenly spaced angles
/// jittered by up to ±40 % of the spacing, at radii N(radius_mean, radius_std²) truncated to
/// ±3σ; kept when it is convex, every interior angle lies in [min_angle_deg, 165°] and every
/// edge is at least `min_edge` long. Centred on its area centroid, counter-clockwise.
pub fn sample_irregular(p: &IrregularParams, rng: &mut impl RngExt) -> Vec<[f64; 2]> {
    let [lo, hi] = p.vertices_range;
    let n = rng.random_range(lo..=hi.max(lo)) as usize;
    let spacing = TAU / n as f64;
    for _ in 0..ATTEMPTS {
        let start = rng.random::<f64>() * TAU;
        let vs: Vec<[f64; 2]> = (0..n)
            .map(|k| {
                let a = start + spacing * (k as f64 + 0.8 * (rng.random::<f64>() - 0.5));
                let r = normal_within_sigmas(rng, p.radius_mean, p.radius_std);
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        if acceptable(&vs, p.min_angle_deg, p.min_edge) {
            return centred_on_area(vs);
        }
    }
    regular(n, p.radius_mean)
}

/// Interior angles (deg) of a counter-clockwise polygon, `None` unless strictly convex.
pub fn interior_angles_deg(vs: &[[f64; 2]]) -> Option<Vec<f64>> {
    let n = vs.len();
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let (a, b, c) = (vs[(i + n - 1) % n], vs[i], vs[(i + 1) % n]);
        let (u, w) = ([a[0] - b[0], a[1] - b[1]], [c[0] - b[0], c[1] - b[1]]);
        let turn = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
        if turn <= 0.0 {
            return None;
        }
        let cos = (u[0] * w[0] + u[1] * w[1]) / (u[0].hypot(u[1]) * w[0].hypot(w[1]));
        out.push(cos.clamp(-1.0, 1.0).acos().to_degrees());
    }
    Some(out)
}

fn acceptable(vs: &[[f64; 2]], min_angle_deg: f64, min_edge: f64) -> bool {
    let n = vs.len();
    let edges_ok = (0..n).all(|i| {
        let (a, b) = (vs[i], vs[(i + 1) % n]);
        (b[0] - a[0]).hypot(b[1] - a[1]) >= min_edge
    });
    edges_ok
        && interior_angles_deg(vs)
            .is_some_and(|ang| ang.iter().all(|&a| (min_angle_deg..=MAX_INTERIOR_ANGLE_DEG).contains(&a)))
}

/// The polygon moved so that its area centroid is the origin (where the body frame sits and
/// the hand is centred; for irregular polygons the vertex mean is not the centroid).
pub fn centred_on_area(vs: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    let n = vs.len();
    let area = polygon_area(&vs);
    let (mut cx, mut cy) = (0.0, 0.0);
    for i in 0..n {
        let (a, b) = (vs[i], vs[(i + 1) % n]);
        let cross = a[0] * b[1] - b[0] * a[1];
        cx += (a[0] + b[0]) * cross;
        cy += (a[1] + b[1]) * cross;
    }
    let (cx, cy) = (cx / (6.0 * area), cy / (6.0 * area));
    vs.into_iter().map(|v| [v[0] - cx, v[1] - cy]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{stream, Stage};

    #[test]
    fn regular_polygons_have_equal_sides_and_face_zero_towards_x() {
        for n in 3..=9 {
            let vs = regular(n, 0.03);
            let ang = interior_angles_deg(&vs).unwrap();
            for a in ang {
                assert!((a - 180.0 * (n as f64 - 2.0) / n as f64).abs() < 1e-9);
            }
            assert!((vs[0][0] - vs[1][0]).abs() < 1e-15 && vs[0][0] > 0.0, "face 0 is vertical at +x");
            // Area of a regular n-gon: (n/2) r² sin(2π/n).
            assert!((polygon_area(&vs) - n as f64 / 2.0 * 0.03f64.powi(2) * (TAU / n as f64).sin()).abs() < 1e-15);
        }
    }

    #[test]
    fn irregular_polygons_meet_their_constraints_and_are_centred() {
        let p = IrregularParams::default();
        for seed in 0..300 {
            let vs = sample_irregular(&p, &mut stream(seed, 0, Stage::Object));
            assert!((p.vertices_range[0] as usize..=p.vertices_range[1] as usize).contains(&vs.len()));
            let ang = interior_angles_deg(&vs).expect("convex, counter-clockwise");
            assert!(ang.iter().all(|&a| a >= p.min_angle_deg - 1e-9 && a <= MAX_INTERIOR_ANGLE_DEG + 1e-9), "{ang:?}");
            let c = centred_on_area(vs.clone());
            assert!(c.iter().zip(&vs).all(|(a, b)| (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12));
            assert!(vs.iter().all(|v| v[0].hypot(v[1]) < 0.05), "fits the hand");
        }
    }
}
