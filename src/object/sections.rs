//! Cross-section helpers shared by the categories' samplers: the truncated normal draw, areas,
//! centring, parallelograms and triangles, and a hull's plan-view outline.

use rand::RngExt;

use super::params::TRUNCATE_SIGMAS;
use crate::rng::truncated_normal;

/// N(mean, std²) truncated to mean ± [`TRUNCATE_SIGMAS`]·std.
pub fn normal_within_sigmas(rng: &mut impl RngExt, mean: f64, std: f64) -> f64 {
    let t = TRUNCATE_SIGMAS * std;
    truncated_normal(rng, mean, std, mean - t, mean + t)
}

/// The plan-view outline of hull vertices: the counter-clockwise convex hull of their x/y.
pub fn plan_outline(points: &[[f64; 3]]) -> Vec<[f64; 2]> {
    let xy: Vec<[f64; 2]> = points.iter().map(|p| [p[0], p[1]]).collect();
    crate::geometry::convex_hull_2d(&xy)
}

/// Shoelace area of a polygon.
pub fn polygon_area(vs: &[[f64; 2]]) -> f64 {
    let n = vs.len();
    (0..n).map(|i| vs[i][0] * vs[(i + 1) % n][1] - vs[(i + 1) % n][0] * vs[i][1]).sum::<f64>().abs() / 2.0
}

/// Subtracts the mean of the vertices (the centroid, for parallelograms and triangles).
pub fn centred(vs: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    let n = vs.len() as f64;
    let cx = vs.iter().map(|v| v[0]).sum::<f64>() / n;
    let cy = vs.iter().map(|v| v[1]).sum::<f64>() / n;
    vs.into_iter().map(|v| [v[0] - cx, v[1] - cy]).collect()
}

/// A parallelogram with sides `a` (along x) and `b`, interior angle `gamma` at the origin.
pub fn parallelogram(a: f64, b: f64, gamma: f64) -> Vec<[f64; 2]> {
    let (bx, by) = (b * gamma.cos(), b * gamma.sin());
    centred(vec![[0.0, 0.0], [a, 0.0], [a + bx, by], [bx, by]])
}

/// Interior angles opposite each side, or `None` when the sides form no triangle.
pub fn triangle_angles(s: [f64; 3]) -> Option<[f64; 3]> {
    let [a, b, c] = s;
    if a + b <= c || a + c <= b || b + c <= a {
        return None;
    }
    let ang = |opp: f64, x: f64, y: f64| ((x * x + y * y - opp * opp) / (2.0 * x * y)).clamp(-1.0, 1.0).acos();
    Some([ang(a, b, c), ang(b, a, c), ang(c, a, b)])
}

/// A counter-clockwise triangle with the given side lengths, centred on its centroid.
pub fn triangle_from_sides(s: [f64; 3]) -> Vec<[f64; 2]> {
    let [a, b, c] = s; // side c along x from the origin; b from the origin to the apex
    let angle_at_origin = ((b * b + c * c - a * a) / (2.0 * b * c)).clamp(-1.0, 1.0).acos();
    centred(vec![[0.0, 0.0], [c, 0.0], [b * angle_at_origin.cos(), b * angle_at_origin.sin()]])
}
