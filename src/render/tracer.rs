//! The ray caster: camera rays against the object's parry shape and the table
//! plane, Lambertian shading, shadow rays toward the light.
//!
//! Each camera sub-sample is one ray from the pinhole. A ray that hits the
//! object (exact cast on the parry shape, see [`super::target`]) is shaded with
//! the object's albedo and the hit normal; otherwise it meets the table top
//! z = 0 analytically and is shaded with the textured table albedo, the direct
//! term weighted by the shadow rays that reach the light. Conservative bounds
//! (the projected bounding cylinder for camera rays, its swept shadow for
//! shadow rays) let most rays skip the exact test. Rows are traced in
//! parallel; no pixel depends on another or on any random state, so the result
//! is independent of the thread count.

use image::{ImageBuffer, Luma};
use rayon::prelude::*;

use super::camera::Camera;
use super::lighting::Lighting;
use super::target::TracedObject;
use super::texture::TableTexture;
use crate::object::ObjectSpec;

/// A single-channel float image (linear intensity, 1.0 = white).
pub type FloatImage = ImageBuffer<Luma<f32>, Vec<f32>>;

/// Height above the table from which shadow rays start (m), so they never re-hit the table.
pub(super) const SHADOW_EPS: f32 = 1e-5;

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
    pub(super) lighting: Lighting,
    /// Sub-sample offsets from the pixel centre (px), row-major over an s×s grid.
    pub(super) offsets: Vec<[f32; 2]>,
    pub(super) shadows: bool,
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
        self.trace_target(&TracedObject::new(object), texture)
    }

    /// Renders radiance and ray-hit coverage of a prepared object on a table with `texture`.
    pub fn trace_target(&self, obj: &TracedObject, texture: &TableTexture) -> TracedImage {
        let (w, h) = (self.camera.width(), self.camera.height());
        let culls = Culls::new(&self.camera, &self.lighting, obj);
        trace_rows(w, h, |row, rad, cov| self.trace_row(row, obj, &culls, Some(texture), rad, cov))
    }

    /// Only the ray-hit coverage of `object` (no shading, no shadow rays).
    pub fn coverage(&self, object: &ObjectSpec) -> FloatImage {
        let obj = TracedObject::new(object);
        let culls = Culls::new(&self.camera, &self.lighting, &obj);
        let (w, h) = (self.camera.width(), self.camera.height());
        let mut radiance = vec![0.0f32; w as usize];
        let mut coverage = vec![0.0f32; (w * h) as usize];
        for (row, cov) in coverage.chunks_mut(w as usize).enumerate() {
            self.trace_row(row, &obj, &culls, None, &mut radiance, cov);
        }
        to_image(w, h, coverage)
    }

    /// One image row; with `texture == None` only the coverage is computed.
    ///
    /// The table texture is evaluated once per pixel, at the table point seen through the
    /// pixel centre (its finest octave spans ~2 px, so evaluating it per ray would quadruple
    /// the texture work for no visible change); shading and shadows are per ray.
    fn trace_row(
        &self,
        row: usize,
        obj: &TracedObject,
        culls: &Culls,
        texture: Option<&TableTexture>,
        rad: &mut [f32],
        cov: &mut [f32],
    ) {
        let cam_z = self.camera.elevation() as f32;
        let inv_f = (1.0 / self.camera.focal_px()) as f32;
        let [cx, cy] = self.camera.principal_point().map(|c| c as f32);
        let (top, per_sample) = (culls.top, self.lighting.per_sample());
        let dirs = self.lighting.all_directions();
        let inv_n = 1.0 / self.offsets.len() as f32;
        let (ambient, intensity) = (self.lighting.ambient, self.lighting.intensity);
        for (col, (rad, cov)) in rad.iter_mut().zip(cov.iter_mut()).enumerate() {
            let mut sum = 0.0f32;
            let mut hits = 0u32;
            let mut albedo = None;
            for (j, off) in self.offsets.iter().enumerate() {
                let (u, v) = (col as f32 + off[0], row as f32 + off[1]);
                let dx = (u - cx) * inv_f;
                let dy = -(v - cy) * inv_f;
                if culls.may_see(u, v) {
                    let len = (dx * dx + dy * dy + 1.0).sqrt();
                    let dir = [dx / len, dy / len, -1.0 / len];
                    // Enter at the top of the bounding cylinder: t = (h_cam − top)·len.
                    let t0 = (cam_z - top) * len;
                    let o = [dir[0] * t0, dir[1] * t0, top];
                    if let Some(hit) = obj.intersect(o, dir, cam_z * len - t0) {
                        hits += 1;
                        if texture.is_some() {
                            sum += self.lighting.shade_unshadowed(obj.albedo, hit.normal);
                        }
                        continue;
                    }
                }
                let Some(texture) = texture else { continue };
                let a = *albedo.get_or_insert_with(|| {
                    let (pcx, pcy) = ((col as f32 - cx) * inv_f * cam_z, -(row as f32 - cy) * inv_f * cam_z);
                    texture.albedo(pcx, pcy)
                });
                let p = [dx * cam_z, dy * cam_z];
                let mut e = 0.0;
                for (k, &d) in dirs.iter().enumerate().skip(j * per_sample).take(per_sample) {
                    let blocked = self.shadows
                        && culls.may_shadow(p, k)
                        && obj.intersect([p[0], p[1], SHADOW_EPS], d, 1.0e3).is_some();
                    if !blocked {
                        e += d[2];
                    }
                }
                sum += a * (ambient + intensity * e / per_sample as f32);
            }
            *rad = sum * inv_n;
            *cov = hits as f32 * inv_n;
        }
    }
}

/// Per-image conservative bounds that let rays skip the exact object test.
struct Culls {
    /// Pixel-space box (u0, v0, u1, v1) containing the projected bounding cylinder.
    bbox: [f32; 4],
    /// Bounding cylinder centre, squared radius and top.
    center: [f32; 2],
    radius2: f32,
    top: f32,
    /// Per shadow direction: the x/y offset from the bounding cylinder's foot to where its top
    /// casts along −l, and 1/|offset|² (0 if none).
    shadow_segments: Vec<[f32; 3]>,
}

impl Culls {
    fn new(camera: &Camera, lighting: &Lighting, obj: &TracedObject) -> Self {
        let (center, radius, top) = obj.bounding_cylinder();
        let mut bbox = [f32::INFINITY, f32::INFINITY, f32::NEG_INFINITY, f32::NEG_INFINITY];
        for z in [0.0, top as f64] {
            if let Some(c) = camera.world_to_pixel([center[0] as f64, center[1] as f64, z]) {
                let r = radius as f64 * camera.pixels_per_metre(z) + 0.5;
                bbox = [
                    bbox[0].min((c[0] - r) as f32),
                    bbox[1].min((c[1] - r) as f32),
                    bbox[2].max((c[0] + r) as f32),
                    bbox[3].max((c[1] + r) as f32),
                ];
            }
        }
        let shadow_segments = lighting
            .all_directions()
            .iter()
            .map(|d| {
                let s = [-top * d[0] / d[2], -top * d[1] / d[2]];
                let ss = s[0] * s[0] + s[1] * s[1];
                [s[0], s[1], if ss > 0.0 { 1.0 / ss } else { 0.0 }]
            })
            .collect();
        Self { bbox, center, radius2: radius * radius, top, shadow_segments }
    }

    /// Can the camera ray through pixel coordinates (u, v) meet the object?
    #[inline]
    fn may_see(&self, u: f32, v: f32) -> bool {
        u >= self.bbox[0] && v >= self.bbox[1] && u <= self.bbox[2] && v <= self.bbox[3]
    }

    /// Can the shadow ray `k` from table point `p` meet the object? True iff `p` lies within the
    /// bounding radius of the segment swept by the bounding cylinder's axis along −l.
    #[inline]
    fn may_shadow(&self, p: [f32; 2], k: usize) -> bool {
        let [sx, sy, inv_ss] = self.shadow_segments[k];
        let (ax, ay) = (p[0] - self.center[0], p[1] - self.center[1]);
        let u = ((ax * sx + ay * sy) * inv_ss).clamp(0.0, 1.0);
        let (qx, qy) = (ax - u * sx, ay - u * sy);
        qx * qx + qy * qy <= self.radius2
    }
}

/// A `w`×`h` image whose rows `trace(row, radiance, coverage)` fills, rows in parallel.
pub(super) fn trace_rows(w: u32, h: u32, trace: impl Fn(usize, &mut [f32], &mut [f32]) + Sync) -> TracedImage {
    let mut radiance = vec![0.0f32; (w * h) as usize];
    let mut coverage = vec![0.0f32; (w * h) as usize];
    radiance
        .par_chunks_mut(w as usize)
        .zip(coverage.par_chunks_mut(w as usize))
        .enumerate()
        .for_each(|(row, (rad, cov))| trace(row, rad, cov));
    TracedImage { radiance: to_image(w, h, radiance), coverage: to_image(w, h, coverage) }
}

pub(super) fn to_image(w: u32, h: u32, data: Vec<f32>) -> FloatImage {
    ImageBuffer::from_raw(w, h, data).expect("buffer sized to the image")
}
