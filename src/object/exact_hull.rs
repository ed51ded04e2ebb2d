//! A convex polyhedron whose point queries are exact: parry's `ConvexPolyhedron` with its
//! point projection replaced by one over its face planes and face polygons.
//!
//! Why: parry answers `ConvexPolyhedron::project_local_point` with GJK in f32, and at the
//! centimetre sizes of our objects (in metres) its tolerances misjudge points near some
//! prisms — a fingertip centre 8.5 mm outside a 7-gon prism came back 8.5 mm *inside*
//! (`tests/convex_hull_queries.rs` keeps that case). rapier builds every ball-against-convex
//! contact from this projection, so a fingertip sphere near such a prism got deep, spurious
//! contacts that shoved the object (docs/physics.md, "Exact point queries on prisms"). The
//! support map, the polygonal features (all other contact pairs), ray casts and mass
//! properties are the polyhedron's own and unchanged.

use rapier3d::math::{Pose, Real, Vector};
use rapier3d::parry::bounding_volume::{Aabb, BoundingSphere};
use rapier3d::parry::mass_properties::MassProperties;
use rapier3d::parry::query::{PointProjection, PointQuery, Ray, RayCast, RayIntersection};
use rapier3d::parry::shape::{
    ConvexPolyhedron, FeatureId, PolygonalFeatureMap, Shape, ShapeType, SharedShape, SubShapeId, SupportMap, TypedShape,
};
use rapier3d::parry::transformation::convex_hull;

/// A convex polyhedron with exact point queries (see the module comment).
#[derive(Clone, Debug)]
pub struct ExactHull {
    poly: ConvexPolyhedron,
    /// The flat faces the queries run over: the polyhedron's own faces when each is flat, else
    /// the hull's triangles (see [`ExactHull::new`]).
    faces: Vec<Face>,
}

/// One flat face: its outward unit normal, its plane offset (`normal · x = offset`) and its
/// vertices in order around it.
#[derive(Clone, Debug)]
struct Face {
    normal: Vector,
    offset: Real,
    verts: Vec<Vector>,
}

/// How far (m) a face's vertex may lie off the face's plane for the face to count as flat:
/// far below anything physical, above f32 rounding at object sizes.
const FLATNESS_TOLERANCE: Real = 1e-6;

impl ExactHull {
    /// The convex hull of `points`, or `None` when it is degenerate (as parry's).
    pub fn from_points(points: &[Vector]) -> Option<Self> {
        ConvexPolyhedron::from_convex_hull(points).map(Self::new)
    }

    /// Wraps `poly`. parry merges neighbouring hull triangles whose normals differ by up to
    /// about 1.5°, and a merged face keeps its first triangle's plane, so on a finely
    /// tessellated mesh a "face" can bend by millimetres. The queries use the polyhedron's
    /// faces when every vertex lies within [`FLATNESS_TOLERANCE`] of its face's plane (every
    /// procedural prism and the shipped meshes), else the hull's own triangles, each an exact
    /// supporting plane.
    pub fn new(poly: ConvexPolyhedron) -> Self {
        let faces: Vec<Face> = poly
            .faces()
            .iter()
            .map(|f| {
                let first = f.first_vertex_or_edge as usize;
                let ids = &poly.vertices_adj_to_face()[first..first + f.num_vertices_or_edges as usize];
                let verts: Vec<Vector> = ids.iter().map(|&i| poly.points()[i as usize]).collect();
                Face { normal: f.normal, offset: f.normal.dot(verts[0]), verts }
            })
            .collect();
        let flat =
            faces.iter().all(|f| f.verts.iter().all(|v| (f.normal.dot(*v) - f.offset).abs() <= FLATNESS_TOLERANCE));
        let faces = if flat { faces } else { hull_triangles(poly.points()) };
        Self { poly, faces }
    }

    /// The wrapped polyhedron (its feature ids, support map and mass).
    pub fn polyhedron(&self) -> &ConvexPolyhedron {
        &self.poly
    }

    /// Each flat face the queries use, as (outward unit normal, a vertex on it): the planes
    /// that bound the hull exactly (the renderer clips rays against them).
    pub fn face_planes(&self) -> impl Iterator<Item = (Vector, Vector)> + '_ {
        self.faces.iter().map(|f| (f.normal, f.verts[0]))
    }

    /// This hull as a collider shape.
    pub fn into_shared(self) -> SharedShape {
        SharedShape::new(self)
    }

    /// The point of face `i`'s polygon nearest `p`, `d` the signed distance of `p` to its
    /// plane: the foot on the plane if it lies inside the (convex) polygon, else the nearest
    /// point of its edges.
    fn nearest_on_face(&self, i: usize, p: Vector, d: Real) -> Vector {
        let Face { normal, verts, .. } = &self.faces[i];
        let foot = p - *normal * d;
        let n = verts.len();
        let (mut pos, mut neg) = (false, false);
        for k in 0..n {
            let (a, b) = (verts[k], verts[(k + 1) % n]);
            let s = (b - a).cross(foot - a).dot(*normal);
            pos |= s > 0.0;
            neg |= s < 0.0;
        }
        if !(pos && neg) {
            return foot;
        }
        (0..n)
            .map(|k| nearest_on_segment(verts[k], verts[(k + 1) % n], p))
            .min_by(|a, b| (*a - p).length_squared().total_cmp(&(*b - p).length_squared()))
            .unwrap_or(foot)
    }

    /// The exact projection of `point` and the face it lies on or nearest to, in one pass
    /// over the faces: the plane `point` is farthest above (for a convex polyhedron `point` is
    /// inside exactly when that distance is ≤ 0), and the nearest point over the faces whose
    /// planes it is above.
    fn project(&self, point: Vector, solid: bool) -> (PointProjection, usize) {
        let (mut deepest, mut depth) = (0, Real::MIN);
        let mut nearest = (Real::MAX, point, 0);
        for (k, f) in self.faces.iter().enumerate() {
            let d = f.normal.dot(point) - f.offset;
            if d > depth {
                (deepest, depth) = (k, d);
            }
            if d > 0.0 {
                let q = self.nearest_on_face(k, point, d);
                let d2 = (q - point).length_squared();
                if d2 < nearest.0 {
                    nearest = (d2, q, k);
                }
            }
        }
        if depth > 0.0 {
            return (PointProjection::new(false, nearest.1), nearest.2);
        }
        let on_surface = point - self.faces[deepest].normal * depth;
        // A point on the surface to f32 precision is not inside: the ball contact would
        // otherwise take its normal from the shapes' centres for a step.
        if on_surface == point {
            return (PointProjection::new(false, point), deepest);
        }
        (PointProjection::new(true, if solid { point } else { on_surface }), deepest)
    }
}

/// The hull of `points` as triangles, outward normals, each an exact supporting plane.
fn hull_triangles(points: &[Vector]) -> Vec<Face> {
    let (verts, tris) = convex_hull(points);
    let centre = verts.iter().fold(Vector::ZERO, |a, v| a + *v) / verts.len().max(1) as Real;
    tris.iter()
        .filter_map(|t| {
            let [a, b, c] = t.map(|i| verts[i as usize]);
            let mut normal = (b - a).cross(c - a).try_normalize()?;
            let mut tri = vec![a, b, c];
            if normal.dot(a - centre) < 0.0 {
                normal = -normal;
                tri.reverse();
            }
            Some(Face { normal, offset: normal.dot(a), verts: tri })
        })
        .collect()
}

/// The point of the segment `a`–`b` nearest `p`.
fn nearest_on_segment(a: Vector, b: Vector, p: Vector) -> Vector {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 == 0.0 {
        return a;
    }
    a + ab * ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
}

impl PointQuery for ExactHull {
    /// Exact: inside, the foot on the nearest face plane (it lies on that face, by
    /// convexity); outside, the nearest point over the faces whose planes `point` is above.
    fn project_local_point(&self, point: Vector, solid: bool) -> PointProjection {
        self.project(point, solid).0
    }

    /// The projection above, and the feature toward it as parry's own polyhedron names it
    /// (for a point on the surface, the face it lies on).
    fn project_local_point_and_get_feature(&self, point: Vector) -> (PointProjection, FeatureId) {
        let (proj, face) = self.project(point, false);
        let dpt = point - proj.point;
        let dir = if proj.is_inside { -dpt } else { dpt };
        let dir = dir.try_normalize().unwrap_or(self.faces[face].normal);
        (proj, self.poly.support_feature_id_toward(dir))
    }
}

impl RayCast for ExactHull {
    fn cast_local_ray_and_get_normal(
        &self,
        ray: &Ray,
        max_time_of_impact: Real,
        solid: bool,
    ) -> Option<RayIntersection> {
        self.poly.cast_local_ray_and_get_normal(ray, max_time_of_impact, solid)
    }
}

impl Shape for ExactHull {
    fn compute_local_aabb(&self) -> Aabb {
        self.poly.local_aabb()
    }

    fn compute_local_bounding_sphere(&self) -> BoundingSphere {
        self.poly.local_bounding_sphere()
    }

    fn compute_aabb(&self, position: &Pose) -> Aabb {
        self.poly.aabb(position)
    }

    fn clone_dyn(&self) -> Box<dyn Shape> {
        Box::new(self.clone())
    }

    fn scale_dyn(&self, scale: Vector, _num_subdivisions: u32) -> Option<Box<dyn Shape>> {
        Some(Box::new(Self::new(self.poly.clone().scaled(scale)?)))
    }

    fn mass_properties(&self, density: Real) -> MassProperties {
        self.poly.mass_properties(density)
    }

    fn shape_type(&self) -> ShapeType {
        ShapeType::Custom
    }

    fn as_typed_shape(&self) -> TypedShape<'_> {
        TypedShape::Custom(self)
    }

    fn ccd_thickness(&self) -> Real {
        self.poly.ccd_thickness()
    }

    fn ccd_angular_thickness(&self) -> Real {
        self.poly.ccd_angular_thickness()
    }

    fn is_convex(&self) -> bool {
        true
    }

    fn as_support_map(&self) -> Option<&dyn SupportMap> {
        Some(&self.poly as &dyn SupportMap)
    }

    fn as_polygonal_feature_map(&self) -> Option<(&dyn PolygonalFeatureMap, Real)> {
        Some((&self.poly as &dyn PolygonalFeatureMap, 0.0))
    }

    fn feature_normal_at_point(&self, subshape: SubShapeId, feature: FeatureId, point: Vector) -> Option<Vector> {
        self.poly.feature_normal_at_point(subshape, feature, point)
    }
}

/// The planes bounding a convex collider shape exactly, as (outward unit normal, a point on
/// it): an [`ExactHull`]'s faces, or a parry polyhedron's own; `None` for other shapes.
pub fn face_planes(shape: &dyn Shape) -> Option<Vec<(Vector, Vector)>> {
    if let Some(hull) = shape.as_shape::<ExactHull>() {
        return Some(hull.face_planes().collect());
    }
    let poly = shape.as_shape::<ConvexPolyhedron>()?;
    let (pts, adj) = (poly.points(), poly.vertices_adj_to_face());
    Some(poly.faces().iter().map(|f| (f.normal, pts[adj[f.first_vertex_or_edge as usize] as usize])).collect())
}

/// The convex polyhedron behind a collider shape: an [`ExactHull`]'s, or parry's own.
pub fn convex_polyhedron(shape: &dyn Shape) -> Option<&ConvexPolyhedron> {
    match shape.as_shape::<ExactHull>() {
        Some(hull) => Some(hull.polyhedron()),
        None => shape.as_shape::<ConvexPolyhedron>(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(half: f32) -> ExactHull {
        let pts: Vec<Vector> = (0..8)
            .map(|i| {
                let s = |b: i32| if i & b != 0 { half } else { -half };
                Vector::new(s(1), s(2), s(4))
            })
            .collect();
        ExactHull::from_points(&pts).expect("a cube")
    }

    #[test]
    fn projections_on_a_cube_are_exact() {
        let c = cube(0.025);
        let near = |a: Vector, b: Vector| (a - b).length() < 1e-7;
        // Inside: the nearest face.
        let p = c.project_local_point(Vector::new(0.02, 0.0, 0.0), false);
        assert!(p.is_inside && near(p.point, Vector::new(0.025, 0.0, 0.0)));
        // Outside above a face, an edge and a vertex.
        let p = c.project_local_point(Vector::new(0.03, 0.01, 0.0), false);
        assert!(!p.is_inside && near(p.point, Vector::new(0.025, 0.01, 0.0)));
        let p = c.project_local_point(Vector::new(0.04, 0.04, 0.01), false);
        assert!(near(p.point, Vector::new(0.025, 0.025, 0.01)));
        let p = c.project_local_point(Vector::new(0.04, -0.05, 0.03), false);
        assert!(near(p.point, Vector::new(0.025, -0.025, 0.025)));
        // Solid: an inside point projects onto itself.
        let p = c.project_local_point(Vector::new(0.01, 0.0, 0.0), true);
        assert!(p.is_inside && near(p.point, Vector::new(0.01, 0.0, 0.0)));
    }

    /// A point on the surface is not inside: it projects onto itself, on the face it lies on.
    #[test]
    fn a_point_on_a_face_is_its_own_projection() {
        let c = cube(0.025);
        let on = Vector::new(0.01, 0.005, 0.025);
        let (p, f) = c.project_local_point_and_get_feature(on);
        assert!(!p.is_inside && p.point == on);
        let n = c.feature_normal_at_point(0, f, on).expect("a face normal");
        assert!((n - Vector::Z).length() < 1e-6, "{n:?}");
    }

    #[test]
    fn the_feature_is_the_face_under_the_point() {
        let c = cube(0.025);
        let (_, f) = c.project_local_point_and_get_feature(Vector::new(0.0, 0.0, 0.04));
        let n = c.feature_normal_at_point(0, f, Vector::ZERO).expect("a face normal");
        assert!((n - Vector::Z).length() < 1e-6, "{n:?}");
    }
}
