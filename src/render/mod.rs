//! The overhead camera: a ray tracer over the physics shapes, with a sensor model.
pub mod params;

pub use params::RenderParams;
