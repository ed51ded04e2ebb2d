//! The table: a static slab whose top is the plane z = 0.

use rapier3d::dynamics::CoefficientCombineRule;
use rapier3d::geometry::ColliderBuilder;
use rapier3d::math::Vector;

/// Coulomb friction between the table and an object (docs/algorithms.md §2: ≈0.5).
pub const TABLE_FRICTION: f64 = 0.5;

/// Half extents of the table slab (m): 1 m × 1 m, 4 cm thick.
pub const TABLE_HALF_EXTENTS: [f64; 3] = [0.5, 0.5, 0.02];

/// The table collider (static, attached to no body), top face at z = 0.
///
/// Its friction combines by `Min` so that against the high-friction objects (see
/// `grasp_world::OBJECT_FRICTION`) the table–object friction is exactly [`TABLE_FRICTION`].
pub fn table_collider() -> ColliderBuilder {
    let [hx, hy, hz] = TABLE_HALF_EXTENTS.map(|x| x as f32);
    ColliderBuilder::cuboid(hx, hy, hz)
        .translation(Vector::new(0.0, 0.0, -hz))
        .friction(TABLE_FRICTION as f32)
        .friction_combine_rule(CoefficientCombineRule::Min)
}
