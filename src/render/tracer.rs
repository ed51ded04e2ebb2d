//! The ray caster: camera rays against the object's parry shape and the table
//! plane, Lambertian shading, shadow rays toward the light.
//!
//! Each camera sub-sample is one ray from the pinhole. A ray that hits the
//! object (parry's exact cast) is shaded with the object's albedo and the hit
//! normal; otherwise it meets the table top z = 0 analytically and is shaded
//! with the textured table albedo, the direct term weighted by the shadow
//! rays that reach the light. Rows are traced in parallel; no pixel depends on
//! another or on any random state, so the result is independent of the thread count.

use image::{ImageBuffer, Luma};
use rayon::prelude::*;

use super::camera::Camera;
use super::lighting::Lighting;
use super::target::TracedObject;
use super::texture::TableTexture;
use crate::world::ObjectSpec;

/// A single-channel float image (linear intensity, 1.0 = white).
pub type FloatImage = ImageBuffer<Luma<f32>, Vec<f32>>;

/// Height above the table from which shadow rays start (m), so they never re-hit the table.
const SHADOW_EPS: f32 = 1e-5;

/// What the tracer produces before the sensor model: noise- and blur-free.
#[derive(Debug, Clone, PartialEq)]
pub struct TracedImage {
    /// Mean radiance of each pixel's sub-samples.
    pub radiance: FloatImage,
    /// Fraction of each pixel's camera rays that hit the object (ray-hit silhouette).
    pub coverage: FloatImage,
}

/// Camera, light and sampling pattern, fixed per scene.
#[derive(Debug, Clone)]
pub struct Tracer {
    camera: Camera,
    lighting: Lighting,
    /// Sub-sample offsets from the pixel centre (px), row-major over an s×s grid.
    offsets: Vec<[f32; 2]>,
    shadows: bool,
}

impl Tracer {
    /// A tracer with `supersample`×`supersample` camera rays per pixel.
    pub fn new(camera: Camera, lighting: Lighting, supersample: u32, shadows: bool) -> Self {
        let s = supersample.max(1);
        let offsets = (0..s * s)
            .map(|j| [((j % s) as f32 + 0.5) / s as f32 - 0.5, ((j / s) as f32 + 0.5) / s as f32 - 0.5])
            .collect();
        Self { camera, lighting, offsets, shadows }
    }

    /// The camera.
    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    /// Renders radiance and ray-hit coverage of `object` on a table with `texture`.
    pub fn trace(&self, object: &ObjectSpec, texture: &TableTexture) -> TracedImage {
        let obj = TracedObject::new(object);
        let (w, h) = (self.camera.width(), self.camera.height());
        let mut radiance = vec![0.0f32; (w * h) as usize];
        let mut coverage = vec![0.0f32; (w * h) as usize];
        radiance
            .par_chunks_mut(w as usize)
            .zip(coverage.par_chunks_mut(w as usize))
            .enumerate()
            .for_each(|(row, (rad, cov))| self.trace_row(row, &obj, Some(texture), rad, cov));
        TracedImage { radiance: to_image(w, h, radiance), coverage: to_image(w, h, coverage) }
    }

    /// Only the ray-hit coverage of `object` (no shading, no shadow rays).
    pub fn coverage(&self, object: &ObjectSpec) -> FloatImage {
        let obj = TracedObject::new(object);
        let (w, h) = (self.camera.width(), self.camera.height());
        let mut radiance = vec![0.0f32; w as usize];
        let mut coverage = vec![0.0f32; (w * h) as usize];
        for (row, cov) in coverage.chunks_mut(w as usize).enumerate() {
            self.trace_row(row, &obj, None, &mut radiance, cov);
        }
        to_image(w, h, coverage)
    }

    /// One image row; with `texture == None` only the coverage is computed.
    fn trace_row(
        &self,
        row: usize,
        obj: &TracedObject,
        texture: Option<&TableTexture>,
        rad: &mut [f32],
        cov: &mut [f32],
    ) {
        let cam_z = self.camera.elevation() as f32;
        let inv_f = (1.0 / self.camera.focal_px()) as f32;
        let [cx, cy] = self.camera.principal_point().map(|c| c as f32);
        let origin = [0.0, 0.0, cam_z];
        let inv_n = 1.0 / self.offsets.len() as f32;
        for (col, (rad, cov)) in rad.iter_mut().zip(cov.iter_mut()).enumerate() {
            let mut sum = 0.0f32;
            let mut hits = 0u32;
            for (j, off) in self.offsets.iter().enumerate() {
                let dx = (col as f32 + off[0] - cx) * inv_f;
                let dy = -(row as f32 + off[1] - cy) * inv_f;
                let len = (dx * dx + dy * dy + 1.0).sqrt();
                let dir = [dx / len, dy / len, -1.0 / len];
                if let Some(hit) = obj.cast(origin, dir, cam_z * len) {
                    hits += 1;
                    if texture.is_some() {
                        sum += self.lighting.shade_unshadowed(obj.albedo, hit.normal);
                    }
                    continue;
                }
                if let Some(texture) = texture {
                    let p = [dx * cam_z, dy * cam_z];
                    let albedo = texture.albedo(p[0], p[1]);
                    sum += albedo * (self.lighting.ambient + self.lighting.intensity * self.direct(p, j, obj));
                }
            }
            *rad = sum * inv_n;
            *cov = hits as f32 * inv_n;
        }
    }

    /// Cosine-weighted fraction of the light that reaches table point `p` (shadow rays of sub-sample `j`).
    #[inline]
    fn direct(&self, p: [f32; 2], j: usize, obj: &TracedObject) -> f32 {
        let dirs = self.lighting.directions_for(j);
        let origin = [p[0], p[1], SHADOW_EPS];
        let mut e = 0.0;
        for d in dirs {
            if !(self.shadows && obj.occludes(origin, *d)) {
                e += d[2];
            }
        }
        e / dirs.len() as f32
    }
}

fn to_image(w: u32, h: u32, data: Vec<f32>) -> FloatImage {
    ImageBuffer::from_raw(w, h, data).expect("buffer sized to the image")
}
