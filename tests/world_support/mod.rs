//! Shared by the world-level tests: the object they press.

use preshape::object::{Category, CrossSection, ObjectSpec};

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
