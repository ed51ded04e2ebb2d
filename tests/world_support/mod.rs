//! Shared by the world-level tests: the cube they press and the two-finger pre-shape over it.

use preshape::hand::{Fingertips, HandModel, HandParams};
use preshape::haptics::FingerSet;
use preshape::object::{Category, CrossSection, ObjectSpec};
use preshape::rng::{stream, Stage};
use preshape::scene::Scene;
use preshape::world::GraspWorld;

/// A 50 mm cube of 500 kg/m³ at the origin.
pub fn cube() -> ObjectSpec {
    let h = 0.025;
    ObjectSpec {
        category: Category::Cube,
        section: CrossSection::Polygon(vec![[-h, -h], [h, -h], [h, h], [-h, h]]),
        height: 2.0 * h,
        center: [0.0, 0.0],
        azimuth: 0.0,
        albedo: 0.5,
        density: 500.0,
    }
}

/// The world over [`cube`] after the pre-shape of the thumb and finger 1 (`FingerSet::Pair01`,
/// hand azimuth 0, mid-height, the default scene's `arm.open_radius`): finger 2 is parked.
pub fn preshaped_pair(params: &HandParams) -> GraspWorld {
    let object = cube();
    let mut w = GraspWorld::new(&object, &HandModel::default_model(), params, stream(1, 0, Stage::Sensor)).unwrap();
    let placements = FingerSet::Pair01.placements(0.0);
    w.preshape(object.center, object.height / 2.0, Scene::default().arm.open_radius, &placements).unwrap();
    w
}
