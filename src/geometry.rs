//! Small-vector geometry shared by every module: 3-vectors as `[f64; 3]` (the form the
//! scene, the sensors and the renderer store) with conversions to nalgebra's `Vector3` (the
//! form rapier and the wrench code compute with), and 2-vectors in the horizontal plane.
//!
//! The arithmetic is written out in one fixed order, so results do not depend on how a
//! library orders its sums.

pub use rapier3d::na::Vector3;

/// The nalgebra vector of `v`.
pub fn vector(v: [f64; 3]) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

/// The array of `v`.
pub fn array(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// a · b.
pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// a × b.
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// |v|.
pub fn norm(v: [f64; 3]) -> f64 {
    dot(v, v).sqrt()
}

/// v / |v|; the zero vector stays zero.
pub fn normalize(v: [f64; 3]) -> [f64; 3] {
    let n = norm(v);
    if n > 0.0 {
        v.map(|x| x / n)
    } else {
        v
    }
}

/// a · b in the plane.
pub fn dot2(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// The z component of a × b in the plane (positive when b is counter-clockwise of a).
pub fn cross2(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Convex hull (Andrew's monotone chain), counter-clockwise in a right-handed x/y frame,
/// without collinear points.
pub fn convex_hull_2d(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> =
            if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for &q in iter {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0 {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_match_nalgebra() {
        let (a, b) = ([0.3, -1.2, 2.5], [1.1, 0.4, -0.7]);
        let (va, vb) = (vector(a), vector(b));
        assert!((dot(a, b) - va.dot(&vb)).abs() < 1e-15);
        let c = cross(a, b);
        assert!((vector(c) - va.cross(&vb)).norm() < 1e-15);
        assert!((norm(normalize(a)) - 1.0).abs() < 1e-15);
        assert_eq!(normalize([0.0; 3]), [0.0; 3]);
        assert_eq!(array(&va), a);
        assert_eq!(cross2([1.0, 0.0], [0.0, 1.0]), 1.0);
        assert_eq!(dot2([1.0, 2.0], [3.0, 4.0]), 11.0);
    }
}
