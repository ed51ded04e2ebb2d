//! The public renderer: built once from the scene's parameters, reused for every object.

use image::GrayImage;

use super::camera::Camera;
use super::lighting::Lighting;
use super::params::RenderParams;
use super::posed_camera::PosedCamera;
use super::sensor;
use super::target::TracedObject;
use super::texture::TableTexture;
use super::tracer::{FloatImage, TracedImage, Tracer};
use crate::object::ObjectSpec;
use crate::params::{Guard, ParamError};
use crate::rng::PreshapeRng;

/// The overhead camera with its light, table and sensor (docs/algorithms.md §5).
///
/// Per image the render stream is consumed in a fixed order: first the table
/// texture's lattice, then one Gaussian pair per two pixels of sensor noise.
#[derive(Debug, Clone)]
pub struct Renderer {
    params: RenderParams,
    tracer: Tracer,
    /// Half-width of the square of table the texture covers (m).
    texture_half_extent: f64,
}

impl Renderer {
    /// Validates `params` and pre-computes camera, light directions and sampling pattern.
    pub fn new(params: &impl Guard<RenderParams>) -> Result<Self, ParamError> {
        let params = params.checked()?;
        let camera = Camera::from_params(params);
        let s = params.supersample;
        let lighting = Lighting::new(params, (s * s) as usize);
        let half_view = 0.5 * params.width.max(params.height) as f64 / camera.pixels_per_metre(0.0);
        let tracer = Tracer::new(camera, lighting, s, params.shadows);
        Ok(Self { params: params.clone(), tracer, texture_half_extent: half_view * 1.05 + 0.01 })
    }

    /// The parameters this renderer was built from.
    pub fn params(&self) -> &RenderParams {
        &self.params
    }

    /// The camera (for mapping image measurements back to the world).
    pub fn camera(&self) -> &Camera {
        self.tracer.camera()
    }

    /// Draws this image's table texture from the render stream.
    pub fn table_texture(&self, rng: &mut PreshapeRng) -> TableTexture {
        let p = &self.params;
        TableTexture::new(p.table_albedo, p.texture_amplitude, p.texture_scale_m, self.texture_half_extent, rng)
    }

    /// The noise- and blur-free float image and the ray-hit coverage of `object`
    /// (draws only the table texture from `rng`).
    pub fn trace(&self, object: &ObjectSpec, rng: &mut PreshapeRng) -> TracedImage {
        let texture = self.table_texture(rng);
        self.tracer.trace(object, &texture)
    }

    /// [`Renderer::trace`] of a prepared object (e.g. one that uses parry's own ray casts).
    pub fn trace_target(&self, target: &TracedObject, rng: &mut PreshapeRng) -> TracedImage {
        let texture = self.table_texture(rng);
        self.tracer.trace_target(target, &texture)
    }

    /// The 8-bit camera image of `object`: trace, PSF blur, pixel noise, quantisation.
    pub fn render(&self, object: &ObjectSpec, rng: &mut PreshapeRng) -> GrayImage {
        let traced = self.trace(object, rng);
        sensor::expose(&traced.radiance, self.params.blur_sigma, self.params.noise_sigma, rng)
    }

    /// The 8-bit image of `object` seen by a posed camera, with this renderer's light, table
    /// and sensor model. The table texture covers a wider square than the overhead view's
    /// (oblique views see farther); the stream is consumed as by [`Renderer::render`].
    pub fn render_posed(&self, object: &ObjectSpec, camera: &PosedCamera, rng: &mut PreshapeRng) -> GrayImage {
        let p = &self.params;
        let half = OBLIQUE_TEXTURE_HALF_EXTENT.max(self.texture_half_extent);
        let texture = TableTexture::new(p.table_albedo, p.texture_amplitude, p.texture_scale_m, half, rng);
        let traced = self.tracer.trace_posed(camera, &TracedObject::new(object), &texture);
        sensor::expose(&traced.radiance, p.blur_sigma, p.noise_sigma, rng)
    }

    /// The ray-hit silhouette of `object` seen by a posed camera (no shading, no randomness).
    pub fn silhouette_posed(&self, object: &ObjectSpec, camera: &PosedCamera) -> FloatImage {
        let p = &self.params;
        let texture = TableTexture::new(
            p.table_albedo,
            0.0,
            p.texture_scale_m,
            0.01,
            &mut crate::rng::stream(0, 0, crate::rng::Stage::Render),
        );
        self.tracer.trace_posed(camera, &TracedObject::new(object), &texture).coverage
    }

    /// The silhouette by ray hit: per pixel, the fraction of camera rays that hit the object
    /// (no shading, no randomness).
    pub fn silhouette(&self, object: &ObjectSpec) -> FloatImage {
        self.tracer.coverage(object)
    }
}

/// Half-width of the table square textured for oblique views (m).
const OBLIQUE_TEXTURE_HALF_EXTENT: f64 = 0.35;

/// One-off convenience: validates `params`, renders `object` once.
pub fn render_object(
    object: &ObjectSpec,
    params: &RenderParams,
    rng: &mut PreshapeRng,
) -> Result<GrayImage, ParamError> {
    Ok(Renderer::new(params)?.render(object, rng))
}
