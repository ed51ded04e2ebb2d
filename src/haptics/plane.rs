//! Plane geometry of the idealised hand's cross sections: polygon normals, inside tests,
//! closest points, ray intersections and the normal of a rounded vertex.

use std::f64::consts::PI;

use crate::geometry::{cross2 as cross, dot2 as dot};

/// Outward unit normal of the edge a→b of a counter-clockwise polygon.
pub(crate) fn outward_normal(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l = dx.hypot(dy).max(1e-300);
    [dy / l, -dx / l]
}

/// Whether `q` lies inside (or on) the counter-clockwise convex polygon `vs`.
pub(crate) fn inside_polygon(vs: &[[f64; 2]], q: [f64; 2]) -> bool {
    let n = vs.len();
    (0..n).all(|i| {
        let (a, b) = (vs[i], vs[(i + 1) % n]);
        cross([b[0] - a[0], b[1] - a[1]], [q[0] - a[0], q[1] - a[1]]) >= 0.0
    })
}

/// Closest boundary point of the polygon to `q`, and the index of its edge.
pub(crate) fn closest_on_polygon(vs: &[[f64; 2]], q: [f64; 2]) -> ([f64; 2], usize) {
    let n = vs.len();
    let mut best = (vs[0], 0, f64::INFINITY);
    for i in 0..n {
        let (a, b) = (vs[i], vs[(i + 1) % n]);
        let e = [b[0] - a[0], b[1] - a[1]];
        let ee = dot(e, e).max(1e-300);
        let s = (dot([q[0] - a[0], q[1] - a[1]], e) / ee).clamp(0.0, 1.0);
        let p = [a[0] + s * e[0], a[1] + s * e[1]];
        let d = (q[0] - p[0]).hypot(q[1] - p[1]);
        if d < best.2 {
            best = (p, i, d);
        }
    }
    (best.0, best.1)
}

/// First t ≥ 0 where q + t·u meets the segment a–b.
pub(crate) fn ray_segment(q: [f64; 2], u: [f64; 2], a: [f64; 2], b: [f64; 2]) -> Option<f64> {
    let e = [b[0] - a[0], b[1] - a[1]];
    let den = cross(u, e);
    if den.abs() < 1e-300 {
        return None;
    }
    let aq = [a[0] - q[0], a[1] - q[1]];
    let t = cross(aq, e) / den;
    let s = cross(aq, u) / den;
    (t >= 0.0 && (-1e-12..=1.0 + 1e-12).contains(&s)).then_some(t)
}

/// First t ≥ 0 where q + t·u meets the circle (c, r) from outside.
pub(crate) fn ray_circle(q: [f64; 2], u: [f64; 2], c: [f64; 2], r: f64) -> Option<f64> {
    let w = [q[0] - c[0], q[1] - c[1]];
    let b = dot(w, u);
    let disc = b * b - (dot(w, w) - r * r);
    if disc < 0.0 {
        return None;
    }
    let t = -b - disc.sqrt();
    (t >= 0.0).then_some(t)
}

/// Outward normal of a vertex rounded by a vanishing arc, met by a ray along `u`
/// (faces before and after the vertex have outward normals `na`, `nb`).
///
/// The arc's centre sits at v − (ρ / cos(φ/2))·b (b the outward bisector, φ the
/// angle between na and nb); the ray through v passes it at the lateral offset
/// d⊥ = (ρ / cos(φ/2))·(b − (b·u)u), so the normal is −√(1 − |s|²)·u + s with
/// s = d⊥/ρ, clamped to the arc's range [na, nb].
pub(crate) fn rounded_vertex_normal(na: [f64; 2], nb: [f64; 2], u: [f64; 2]) -> [f64; 2] {
    let bs = [na[0] + nb[0], na[1] + nb[1]];
    let bl = bs[0].hypot(bs[1]);
    if bl < 1e-12 {
        return na;
    }
    let b = [bs[0] / bl, bs[1] / bl];
    let half = dot(na, nb).clamp(-1.0, 1.0).acos() / 2.0;
    let bu = dot(b, u);
    let s = [(b[0] - bu * u[0]) / half.cos(), (b[1] - bu * u[1]) / half.cos()];
    let ss = dot(s, s);
    let m = if ss <= 1.0 {
        let c = (1.0 - ss).sqrt();
        [-c * u[0] + s[0], -c * u[1] + s[1]]
    } else {
        b // the ray grazes; the clamp below picks a face
    };
    // Clamp the angle of m into the arc from na to nb (counter-clockwise, < π).
    let ang = |v: [f64; 2]| v[1].atan2(v[0]);
    let span = (ang(nb) - ang(na)).rem_euclid(2.0 * PI);
    let off = (ang(m) - ang(na)).rem_euclid(2.0 * PI);
    if off <= span {
        m
    } else if off - span < 2.0 * PI - off {
        nb
    } else {
        na
    }
}
