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
