//! A faint procedural table texture: two octaves of smooth value noise.
//!
//! The lattice values are drawn from the render RNG stream, so each episode's
//! table looks slightly different yet is reproducible from the seed. The
//! albedo at table point p is `a · (1 + amplitude · noise(p))`, noise ∈ [−1, 1].

use rand::RngExt;

/// One octave: random values on a square lattice, smoothly interpolated.
#[derive(Debug, Clone, PartialEq)]
struct Octave {
    /// World x/y of lattice node (0, 0) (m).
    origin: [f32; 2],
    /// 1 / cell size (1/m).
    inv_cell: f32,
    /// Nodes per row (and per column).
    n: usize,
    values: Vec<f32>,
}

impl Octave {
    fn new(half_extent: f64, cell: f64, rng: &mut impl RngExt) -> Self {
        let n = (2.0 * half_extent / cell).ceil() as usize + 2;
        let values = (0..n * n).map(|_| 2.0 * rng.random::<f32>() - 1.0).collect();
        Self { origin: [-half_extent as f32, -half_extent as f32], inv_cell: (1.0 / cell) as f32, n, values }
    }

    #[inline]
    fn eval(&self, x: f32, y: f32) -> f32 {
        let last = (self.n - 2) as f32;
        let gx = ((x - self.origin[0]) * self.inv_cell).clamp(0.0, last);
        let gy = ((y - self.origin[1]) * self.inv_cell).clamp(0.0, last);
        let (ix, iy) = (gx as usize, gy as usize);
        let (fx, fy) = (smooth(gx - ix as f32), smooth(gy - iy as f32));
        let row = iy * self.n + ix;
        let v = &self.values;
        let top = v[row] + fx * (v[row + 1] - v[row]);
        let bottom = v[row + self.n] + fx * (v[row + self.n + 1] - v[row + self.n]);
        top + fy * (bottom - top)
    }
}

/// Smoothstep: C¹ interpolation weights so the texture has no visible lattice creases.
#[inline]
fn smooth(t: f32) -> f32 {
    t * t * (3.0 - 2.0 * t)
}

/// The table's albedo as a function of world x/y.
#[derive(Debug, Clone, PartialEq)]
pub struct TableTexture {
    albedo: f32,
    amplitude: f32,
    octaves: [Octave; 2],
}

impl TableTexture {
    /// Draws a texture covering the square |x|, |y| ≤ `half_extent` (m; clamped beyond);
    /// coarse cells of `cell` m and a fine octave at `cell / 4`. Always consumes the same
    /// number of draws for the same arguments, also when `amplitude` is 0.
    pub fn new(albedo: f64, amplitude: f64, cell: f64, half_extent: f64, rng: &mut impl RngExt) -> Self {
        let coarse = Octave::new(half_extent, cell, rng);
        let fine = Octave::new(half_extent, cell / 4.0, rng);
        Self { albedo: albedo as f32, amplitude: amplitude as f32, octaves: [coarse, fine] }
    }

    /// The table albedo at world (x, y).
    #[inline]
    pub fn albedo(&self, x: f32, y: f32) -> f32 {
        if self.amplitude == 0.0 {
            return self.albedo;
        }
        let n = 0.7 * self.octaves[0].eval(x, y) + 0.3 * self.octaves[1].eval(x, y);
        self.albedo * (1.0 + self.amplitude * n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{stream, Stage};

    #[test]
    fn texture_is_faint_continuous_and_seeded() {
        let t = TableTexture::new(0.4, 0.05, 0.012, 0.15, &mut stream(1, 0, Stage::Render));
        let u = TableTexture::new(0.4, 0.05, 0.012, 0.15, &mut stream(1, 0, Stage::Render));
        let w = TableTexture::new(0.4, 0.05, 0.012, 0.15, &mut stream(2, 0, Stage::Render));
        assert_eq!(t, u);
        assert_ne!(t, w);
        let mut max_step = 0.0f32;
        for i in 0..2000 {
            let x = -0.1 + 0.2 * i as f32 / 2000.0;
            let a = t.albedo(x, 0.013);
            assert!((a - 0.4).abs() <= 0.4 * 0.05 + 1e-6);
            max_step = max_step.max((a - t.albedo(x + 1e-4, 0.013)).abs());
        }
        assert!(max_step < 0.002, "texture jumps by {max_step}");
    }
}
