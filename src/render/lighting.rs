//! Lighting: one directional light (optionally a disc-shaped area light) plus ambient.
//!
//! Shading is Lambertian: radiance = albedo · (ambient + I · Σₖ max(0, n·lₖ) · visₖ / K),
//! where lₖ are unit directions toward K points of the light's disc and visₖ ∈ {0, 1}
//! comes from a shadow ray. With a zero radius K = 1 and l₀ is the light's centre.

use std::f64::consts::PI;

use super::params::RenderParams;
use crate::geometry::{cross, normalize};

/// The light of the scene, with its shadow-ray directions pre-computed.
#[derive(Debug, Clone, PartialEq)]
pub struct Lighting {
    /// Unit direction toward the centre of the light.
    pub direction: [f32; 3],
    /// Irradiance of the direct light at normal incidence.
    pub intensity: f32,
    /// Ambient irradiance.
    pub ambient: f32,
    /// Shadow-ray directions: `per_sample` directions for each of `strata` camera sub-samples,
    /// laid out as `[stratum * per_sample + k]`.
    directions: Vec<[f32; 3]>,
    per_sample: usize,
    strata: usize,
}

impl Lighting {
    /// The lighting of validated parameters; `strata` is the number of camera rays per pixel.
    ///
    /// An area light of angular radius ρ is sampled by a Vogel (golden-angle) spiral of
    /// K·strata points over the disc of directions; camera sub-sample j of a pixel uses the
    /// points j, j + strata, …, so that one pixel's rays together cover the disc evenly
    /// (stratified, deterministic, no per-pixel randomness).
    pub fn new(p: &RenderParams, strata: usize) -> Self {
        let d = p.light_direction();
        let direction = [d[0] as f32, d[1] as f32, d[2] as f32];
        let radius = p.area_light_radius_deg.to_radians();
        let (per_sample, directions) = if radius > 0.0 {
            let k = p.area_light_samples as usize;
            (k, disc_directions(d, radius, k * strata))
        } else {
            (1, vec![direction; strata])
        };
        // Re-order from spiral index m = k·strata + j to [j·K + k].
        let mut ordered = Vec::with_capacity(directions.len());
        for j in 0..strata {
            for k in 0..per_sample {
                ordered.push(directions[k * strata + j]);
            }
        }
        Self {
            direction,
            intensity: p.light_intensity as f32,
            ambient: p.ambient as f32,
            directions: ordered,
            per_sample,
            strata,
        }
    }

    /// The shadow-ray directions for camera sub-sample `j` of a pixel.
    #[inline]
    pub fn directions_for(&self, j: usize) -> &[[f32; 3]] {
        let j = j % self.strata;
        &self.directions[j * self.per_sample..(j + 1) * self.per_sample]
    }

    /// All shadow-ray directions; those of sub-sample `j` start at index `j * per_sample()`.
    pub fn all_directions(&self) -> &[[f32; 3]] {
        &self.directions
    }

    /// Shadow rays per camera sub-sample.
    pub fn per_sample(&self) -> usize {
        self.per_sample
    }

    /// Radiance of a Lambertian surface point of albedo `albedo` and unit normal `n`,
    /// ignoring shadows (used for convex-object points: a convex body cannot shadow itself
    /// where n·l > 0).
    #[inline]
    pub fn shade_unshadowed(&self, albedo: f32, n: [f32; 3]) -> f32 {
        let c = n[0] * self.direction[0] + n[1] * self.direction[1] + n[2] * self.direction[2];
        albedo * (self.ambient + self.intensity * c.max(0.0))
    }
}

/// `count` unit directions spread over the cone of half-angle `radius` around `axis` (Vogel spiral).
fn disc_directions(axis: [f64; 3], radius: f64, count: usize) -> Vec<[f32; 3]> {
    // An orthonormal basis (e1, e2) perpendicular to the axis.
    let helper = if axis[2].abs() < 0.9 { [0.0, 0.0, 1.0] } else { [1.0, 0.0, 0.0] };
    let e1 = normalize(cross(helper, axis));
    let e2 = cross(axis, e1);
    let golden = PI * (3.0 - 5f64.sqrt());
    (0..count)
        .map(|m| {
            // Uniform in solid angle over the small cap: cos θ uniform in [cos ρ, 1].
            let u = (m as f64 + 0.5) / count as f64;
            let cos_t = 1.0 - u * (1.0 - radius.cos());
            let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
            let (s, c) = (m as f64 * golden).sin_cos();
            let v = [0, 1, 2].map(|i| cos_t * axis[i] + sin_t * (c * e1[i] + s * e2[i]));
            let v = normalize(v);
            [v[0] as f32, v[1] as f32, v[2] as f32]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn area_light_directions_stay_inside_the_disc_and_average_to_its_centre() {
        let p = RenderParams { area_light_radius_deg: 5.0, area_light_samples: 8, ..RenderParams::default() };
        let l = Lighting::new(&p, 4);
        let c = p.light_direction();
        let mut mean = [0.0f64; 3];
        for j in 0..4 {
            assert_eq!(l.directions_for(j).len(), 8);
            for d in l.directions_for(j) {
                let cos = d[0] as f64 * c[0] + d[1] as f64 * c[1] + d[2] as f64 * c[2];
                assert!(cos.acos().to_degrees() <= 5.0 + 1e-3);
                for i in 0..3 {
                    mean[i] += d[i] as f64 / 32.0;
                }
            }
        }
        let dev = ((mean[0] - c[0]).powi(2) + (mean[1] - c[1]).powi(2) + (mean[2] - c[2]).powi(2)).sqrt();
        assert!(dev < 0.1 * 5f64.to_radians(), "mean direction off by {dev}");
    }
}
