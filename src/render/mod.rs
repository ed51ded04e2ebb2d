//! The overhead camera: a ray tracer over the physics shapes, with a sensor model
//! (docs/algorithms.md §5). Build a [`Renderer`] once from [`RenderParams`], then call
//! [`Renderer::render`] per object with the episode's render stream.
pub mod camera;
pub mod intersect;
pub mod lighting;
pub mod params;
pub mod posed_camera;
pub mod posed_trace;
pub mod projection;
pub mod renderer;
pub mod sensor;
pub mod sheet;
pub mod target;
pub mod texture;
pub mod tracer;

pub use camera::Camera;
pub use params::RenderParams;
pub use posed_camera::PosedCamera;
pub use renderer::{render_object, Renderer};
pub use sheet::contact_sheet;
pub use tracer::{FloatImage, TracedImage};
