//! Closed-form ray intersections with the two kinds of parry shape the objects are made
//! of, evaluated on the shapes' own data (a `ConvexPolyhedron`'s face planes, a
//! `Cylinder`'s half-height and radius).
//!
//! Why not parry's `RayCast` (a documented deviation from docs/algorithms.md §5): for
//! these shapes parry 0.31 casts rays by GJK in f32, 0.4–0.6 µs per ray here
//! where a default image needs ~15 000 object rays, and on the `Cylinder` it
//! lands up to millimetres off the surface near the cap rim (its silhouette
//! IoU with the exact projection is ≈ 0.92, below the 0.97 the renderer must
//! meet; cf. dimforge/parry#429 and PR #414 on GJK's "last chance" exit
//! returning an unrefined time of impact). On prisms of five or more sides (the novel
//! categories) its cast lands off the surface, or past the true entry, on 2–4 % of random
//! rays, with oblique normals. The closed forms take a few tens of ns, put every hit on the surface
//! to f32 rounding, and agree with parry on polytopes (tests/render_geometry.rs
//! compares both on random rays and whole images). Semantics follow parry's
//! `solid = true`: a ray starting inside the shape hits at distance 0.

/// A face plane n·x = d of a convex polytope, n the unit outward normal: `[nx, ny, nz, d]`.
pub type Plane = [f32; 4];

#[inline]
fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// First intersection of the ray `o + t·d`, 0 ≤ t ≤ `max_t`, with the convex polytope
/// ∩ {n·x ≤ d} (Kay–Kajiya slab clipping). Returns t and the index of the entered face
/// (`None` when the origin is inside, t = 0).
#[inline]
pub fn ray_polytope(planes: &[Plane], o: [f32; 3], d: [f32; 3], max_t: f32) -> Option<(f32, Option<usize>)> {
    let (mut t0, mut t1, mut face) = (0.0f32, max_t, None);
    for (i, p) in planes.iter().enumerate() {
        let n = [p[0], p[1], p[2]];
        let inside = p[3] - dot(n, o); // > 0: origin on the inner side
        let den = dot(n, d);
        if den == 0.0 {
            if inside < 0.0 {
                return None;
            }
            continue;
        }
        let t = inside / den;
        if den < 0.0 {
            if t > t0 {
                t0 = t;
                face = Some(i);
            }
        } else if t < t1 {
            t1 = t;
        }
        if t0 > t1 {
            return None;
        }
    }
    Some((t0, face))
}

/// First intersection of the ray `o + t·d`, 0 ≤ t ≤ `max_t`, with the solid cylinder
/// x² + z² ≤ r², |y| ≤ `half_height` (parry's cylinder frame, axis y). Returns t and the
/// outward normal there (the ray direction reversed when the origin is inside).
#[inline]
pub fn ray_cylinder(half_height: f32, r: f32, o: [f32; 3], d: [f32; 3], max_t: f32) -> Option<(f32, [f32; 3])> {
    // Slab |y| ≤ h.
    let (mut t_in, mut t_out, mut n_in) = (f32::NEG_INFINITY, f32::INFINITY, [-d[0], -d[1], -d[2]]);
    if d[1] != 0.0 {
        let ta = (-half_height - o[1]) / d[1];
        let tb = (half_height - o[1]) / d[1];
        t_in = ta.min(tb);
        t_out = ta.max(tb);
        n_in = [0.0, -d[1].signum(), 0.0];
    } else if o[1].abs() > half_height {
        return None;
    }
    // Infinite cylinder x² + z² ≤ r².
    let a = d[0] * d[0] + d[2] * d[2];
    let b = o[0] * d[0] + o[2] * d[2];
    let c = o[0] * o[0] + o[2] * o[2] - r * r;
    let mut side_enters = false;
    if a > 0.0 {
        let disc = b * b - a * c;
        if disc < 0.0 {
            return None;
        }
        let sq = disc.sqrt();
        let (s_in, s_out) = ((-b - sq) / a, (-b + sq) / a);
        if s_in > t_in {
            t_in = s_in;
            side_enters = true;
        }
        t_out = t_out.min(s_out);
    } else if c > 0.0 {
        return None;
    }
    if t_in > t_out || t_out < 0.0 || t_in > max_t {
        return None;
    }
    if t_in <= 0.0 {
        return Some((0.0, [-d[0], -d[1], -d[2]]));
    }
    if side_enters {
        let (px, pz) = (o[0] + t_in * d[0], o[2] + t_in * d[2]);
        let l = (px * px + pz * pz).sqrt();
        n_in = [px / l, 0.0, pz / l];
    }
    Some((t_in, n_in))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_cube_and_cylinder_closed_forms() {
        let cube: Vec<Plane> = vec![
            [1.0, 0.0, 0.0, 1.0],
            [-1.0, 0.0, 0.0, 1.0],
            [0.0, 1.0, 0.0, 1.0],
            [0.0, -1.0, 0.0, 1.0],
            [0.0, 0.0, 1.0, 1.0],
            [0.0, 0.0, -1.0, 1.0],
        ];
        let (t, f) = ray_polytope(&cube, [0.5, 0.2, 5.0], [0.0, 0.0, -1.0], 10.0).unwrap();
        assert!((t - 4.0).abs() < 1e-6 && f == Some(4));
        assert!(ray_polytope(&cube, [1.5, 0.0, 5.0], [0.0, 0.0, -1.0], 10.0).is_none());
        assert!(ray_polytope(&cube, [0.0, 0.0, 5.0], [0.0, 0.0, -1.0], 3.0).is_none());
        assert_eq!(ray_polytope(&cube, [0.0, 0.0, 0.0], [0.0, 0.0, -1.0], 3.0), Some((0.0, None)));

        let (t, n) = ray_cylinder(1.0, 0.5, [2.0, 0.0, 0.0], [-1.0, 0.0, 0.0], 10.0).unwrap();
        assert!((t - 1.5).abs() < 1e-6 && (n[0] - 1.0).abs() < 1e-6);
        let (t, n) = ray_cylinder(1.0, 0.5, [0.1, 3.0, 0.0], [0.0, -1.0, 0.0], 10.0).unwrap();
        assert!((t - 2.0).abs() < 1e-6 && n == [0.0, 1.0, 0.0]);
        assert!(ray_cylinder(1.0, 0.5, [0.6, 3.0, 0.0], [0.0, -1.0, 0.0], 10.0).is_none());
    }
}
