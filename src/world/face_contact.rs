//! Whether a fingertip touches a flat face of the object, and not an edge or a curved
//! surface: the lift prediction's rolling-pinch balance (`haptics::pinch_turn`) holds for a
//! sphere on a plane only.

use rapier3d::math::Vector;

use super::grasp_world::GraspWorld;
use crate::object::exact_hull::convex_polyhedron;

/// A contact is on a face when its normal is within this angle (deg) of one of the object's
/// face normals: at an edge the normal lies strictly between its two faces' normals.
pub const FACE_NORMAL_TOLERANCE_DEG: f64 = 1.0;

impl GraspWorld {
    /// Whether the contact with inward unit normal `normal` (world) lies on a flat face of the
    /// object: the object is a convex polyhedron (a prism or a mesh's hull; a cylinder is not)
    /// and `normal` is within [`FACE_NORMAL_TOLERANCE_DEG`] of one of its faces' inward normals.
    pub fn on_object_face(&self, normal: [f64; 3]) -> bool {
        let Some(co) = self.physics.colliders.get(self.object_collider) else { return false };
        let Some(poly) = convex_polyhedron(co.shape()) else { return false };
        let outward = -Vector::new(normal[0] as f32, normal[1] as f32, normal[2] as f32).normalize_or_zero();
        let rotation = co.position().rotation;
        let cos_tol = FACE_NORMAL_TOLERANCE_DEG.to_radians().cos() as f32;
        poly.faces().iter().any(|f| (rotation * f.normal).dot(outward) > cos_tol)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hand::{HandModel, HandParams};
    use crate::object::{Category, CrossSection, ObjectSpec};
    use crate::rng::{stream, Stage};

    fn world(section: CrossSection, azimuth: f64) -> GraspWorld {
        let o = ObjectSpec {
            category: Category::Cube,
            section,
            height: 0.05,
            center: [0.0, 0.0],
            azimuth,
            albedo: 0.5,
            density: 600.0,
        };
        GraspWorld::new(&o, &HandModel::default_model(), &HandParams::default(), stream(1, 0, Stage::Sensor)).unwrap()
    }

    #[test]
    fn a_face_normal_is_on_a_face_and_an_edge_normal_is_not() {
        let square = CrossSection::Polygon(vec![[-0.025, -0.025], [0.025, -0.025], [0.025, 0.025], [-0.025, 0.025]]);
        let w = world(square, 0.3);
        let (s, c) = 0.3f64.sin_cos();
        // Inward normal of the face at +x (turned with the object), and 0.5° off it.
        assert!(w.on_object_face([-c, -s, 0.0]));
        let (s5, c5) = (0.3f64 + 0.5f64.to_radians()).sin_cos();
        assert!(w.on_object_face([-c5, -s5, 0.0]));
        // Halfway between two faces' normals: a sphere on the vertical edge between them.
        let d = 0.3 + std::f64::consts::FRAC_PI_4;
        assert!(!w.on_object_face([-d.cos(), -d.sin(), 0.0]));
        // A cylinder has no flat side.
        assert!(!world(CrossSection::Circle(0.025), 0.0).on_object_face([-1.0, 0.0, 0.0]));
    }
}
