//! Analytic projections of a prism, independent of the ray tracer: its image
//! silhouette under the pinhole and its shadow on the table under a directional
//! light. Used to check the tracer and by evaluation code that needs to know
//! where an object is in the image.
//!
//! A right prism is convex, so both projections are convex polygons: the
//! convex hull of the projected bottom and top outlines (a circle is taken as
//! a regular polygon of [`CIRCLE_VERTICES`] vertices; area error < 10⁻⁴).

use super::camera::Camera;
use super::tracer::FloatImage;
use crate::object::ObjectSpec;

/// Vertices used for a cylinder's circular outline.
pub const CIRCLE_VERTICES: usize = 512;

/// The object's image silhouette in pixel coordinates: the convex hull of its projected
/// corners (a prism's bottom and top outlines, a hull's vertices).
pub fn silhouette_polygon(object: &ObjectSpec, camera: &Camera) -> Vec<[f64; 2]> {
    let pts: Vec<[f64; 2]> =
        object.world_corners(CIRCLE_VERTICES).into_iter().filter_map(|p| camera.world_to_pixel(p)).collect();
    convex_hull(&pts)
}

/// The region of the table (world x/y) that the object keeps from the light whose unit
/// direction (toward the light) is `light`: the hull of its corners projected along −light
/// onto z = 0. It includes the footprint itself.
pub fn shadow_polygon(object: &ObjectSpec, light: [f64; 3]) -> Vec<[f64; 2]> {
    let pts: Vec<[f64; 2]> = object
        .world_corners(CIRCLE_VERTICES)
        .into_iter()
        .map(|p| [p[0] - light[0] * p[2] / light[2], p[1] - light[1] * p[2] / light[2]])
        .collect();
    convex_hull(&pts)
}

/// The 2-D convex hull (counter-clockwise), as the projections compute it.
pub use crate::geometry::convex_hull_2d as convex_hull;

/// Signed distance from `p` to the boundary of the convex polygon `poly` (either winding):
/// negative inside, positive outside (exact outside near edges, a lower bound near vertices).
pub fn signed_distance_convex(poly: &[[f64; 2]], p: [f64; 2]) -> f64 {
    let n = poly.len();
    let area2: f64 = (0..n).map(|i| poly[i][0] * poly[(i + 1) % n][1] - poly[(i + 1) % n][0] * poly[i][1]).sum();
    let sign = if area2 >= 0.0 { 1.0 } else { -1.0 };
    let mut max_out = f64::NEG_INFINITY;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let len = ex.hypot(ey);
        // Outward normal of a counter-clockwise edge is (ey, −ex).
        let d = sign * (ey * (p[0] - a[0]) - ex * (p[1] - a[1])) / len;
        max_out = max_out.max(d);
    }
    max_out
}

/// Fraction of each pixel covered by the convex polygon `poly` (pixel coordinates),
/// estimated with `samples`×`samples` points in pixels crossed by the boundary (pixels
/// whose centre is more than half a diagonal inside or outside are 1 or 0 exactly).
pub fn polygon_coverage(poly: &[[f64; 2]], width: u32, height: u32, samples: u32) -> FloatImage {
    let s = samples.max(1);
    let half_diagonal = std::f64::consts::FRAC_1_SQRT_2 + 1e-9;
    FloatImage::from_fn(width, height, |x, y| {
        let d = signed_distance_convex(poly, [x as f64, y as f64]);
        if d > half_diagonal {
            return image::Luma([0.0]);
        }
        if d < -half_diagonal {
            return image::Luma([1.0]);
        }
        let mut inside = 0u32;
        for j in 0..s * s {
            let p = [
                x as f64 + ((j % s) as f64 + 0.5) / s as f64 - 0.5,
                y as f64 + ((j / s) as f64 + 0.5) / s as f64 - 0.5,
            ];
            if signed_distance_convex(poly, p) <= 0.0 {
                inside += 1;
            }
        }
        image::Luma([inside as f32 / (s * s) as f32])
    })
}

/// Soft intersection over union of two coverage images: Σ min(a, b) / Σ max(a, b).
pub fn coverage_iou(a: &FloatImage, b: &FloatImage) -> f64 {
    let (mut inter, mut union) = (0.0f64, 0.0f64);
    for (x, y) in a.as_raw().iter().zip(b.as_raw()) {
        inter += x.min(*y) as f64;
        union += x.max(*y) as f64;
    }
    if union > 0.0 {
        inter / union
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_of_a_square_with_interior_points() {
        let pts = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5], [0.5, 0.0]];
        let h = convex_hull(&pts);
        assert_eq!(h.len(), 4);
        assert!((signed_distance_convex(&h, [0.5, 0.5]) + 0.5).abs() < 1e-12);
        assert!((signed_distance_convex(&h, [2.0, 0.5]) - 1.0).abs() < 1e-12);
    }
}
