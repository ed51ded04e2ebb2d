//! The ray caster for a [`PosedCamera`]: the same shading, shadows and sampling as the
//! overhead tracer ([`super::tracer`]), for rays from any centre of projection.
//!
//! The overhead tracer's shortcuts (rays entering at the top of the bounding cylinder, a
//! pixel-space box) assume a camera looking straight down; here every ray starts at the
//! camera and the object's own bounding test ([`TracedObject::cast`]) culls it.

use super::posed_camera::PosedCamera;
use super::target::TracedObject;
use super::texture::TableTexture;
use super::tracer::{trace_rows, TracedImage, Tracer, SHADOW_EPS};

/// Farthest object hit a camera ray looks for (m).
const MAX_RAY: f32 = 20.0;

impl Tracer {
    /// Renders radiance and ray-hit coverage of `obj` on the textured table as seen by `camera`.
    /// Rays that miss both the object and the table (above the horizon) see the ambient sky.
    pub fn trace_posed(&self, camera: &PosedCamera, obj: &TracedObject, texture: &TableTexture) -> TracedImage {
        trace_rows(camera.width, camera.height, |row, rad, cov| {
            self.trace_posed_row(camera, row, obj, texture, rad, cov)
        })
    }

    fn trace_posed_row(
        &self,
        camera: &PosedCamera,
        row: usize,
        obj: &TracedObject,
        texture: &TableTexture,
        rad: &mut [f32],
        cov: &mut [f32],
    ) {
        let origin = camera.position.map(|c| c as f32);
        let dirs = self.lighting.all_directions();
        let per_sample = self.lighting.per_sample();
        let inv_n = 1.0 / self.offsets.len() as f32;
        let (ambient, intensity) = (self.lighting.ambient, self.lighting.intensity);
        for (col, (rad, cov)) in rad.iter_mut().zip(cov.iter_mut()).enumerate() {
            let (mut sum, mut hits) = (0.0f32, 0u32);
            for (j, off) in self.offsets.iter().enumerate() {
                let px = [col as f64 + off[0] as f64, row as f64 + off[1] as f64];
                let dir = camera.ray_direction(px).map(|d| d as f32);
                if let Some(hit) = obj.cast(origin, dir, MAX_RAY) {
                    hits += 1;
                    sum += self.lighting.shade_unshadowed(obj.albedo, hit.normal);
                    continue;
                }
                if dir[2] >= 0.0 {
                    sum += ambient;
                    continue;
                }
                let t = -origin[2] / dir[2];
                let p = [origin[0] + t * dir[0], origin[1] + t * dir[1]];
                let mut e = 0.0;
                for &d in dirs.iter().skip(j * per_sample).take(per_sample) {
                    if !(self.shadows && obj.occludes([p[0], p[1], SHADOW_EPS], d)) {
                        e += d[2];
                    }
                }
                sum += texture.albedo(p[0], p[1]) * (ambient + intensity * e / per_sample as f32);
            }
            *rad = sum * inv_n;
            *cov = hits as f32 * inv_n;
        }
    }
}
