//! Test images for the vision tests: a small supersampled analytic rasteriser (filled polygons
//! and discs over a shaded background, Gaussian blur, seeded noise, 8-bit quantisation) and
//! prisms seen from above like the simulator's objects (≈640 px/m).
#![allow(dead_code)]

use image::GrayImage;
use preshape::rng::{standard_normal, PreshapeRng};
use preshape::vision::filters::{blur, Plane};
use rand::SeedableRng;

/// A filled shape with a constant intensity in [0, 1].
#[derive(Debug, Clone)]
pub enum Shape {
    /// A polygon (any orientation; even–odd rule).
    Polygon(Vec<[f64; 2]>, f64),
    /// A disc: centre, radius, intensity.
    Disc([f64; 2], f64, f64),
}

impl Shape {
    fn contains(&self, p: [f64; 2]) -> bool {
        match self {
            Shape::Disc(c, r, _) => (p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) <= r * r,
            Shape::Polygon(vs, _) => {
                let mut inside = false;
                let n = vs.len();
                for i in 0..n {
                    let (a, b) = (vs[i], vs[(i + n - 1) % n]);
                    if (a[1] > p[1]) != (b[1] > p[1]) && p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0] {
                        inside = !inside;
                    }
                }
                inside
            }
        }
    }

    fn intensity(&self) -> f64 {
        match self {
            Shape::Polygon(_, v) | Shape::Disc(_, _, v) => *v,
        }
    }
}

/// A scene: pixel centres sit at integer coordinates (x = column, y = row down).
#[derive(Debug, Clone)]
pub struct Scene {
    pub width: u32,
    pub height: u32,
    /// Background intensity at the image centre.
    pub background: f64,
    /// Background intensity change per pixel along x and y (shading gradient).
    pub gradient: [f64; 2],
    /// Shapes painted in order (later ones on top).
    pub shapes: Vec<Shape>,
    /// Subsamples per pixel side.
    pub supersample: usize,
    /// Camera blur σ in pixels (0 for none).
    pub blur: f64,
    /// Pixel noise standard deviation (intensity units).
    pub noise: f64,
    pub seed: u64,
}

impl Scene {
    /// An empty scene of the given size with the defaults used throughout the tests.
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            background: 0.3,
            gradient: [0.0, 0.0],
            shapes: Vec::new(),
            supersample: 4,
            blur: 0.7,
            noise: 0.005,
            seed: 1,
        }
    }

    /// Rasterises the scene.
    pub fn render(&self) -> GrayImage {
        let (w, h, n) = (self.width as usize, self.height as usize, self.supersample.max(1));
        let mut plane = Plane::zeros(w, h);
        let (cx, cy) = (w as f64 / 2.0, h as f64 / 2.0);
        for y in 0..h {
            for x in 0..w {
                let mut acc = 0.0;
                for sy in 0..n {
                    for sx in 0..n {
                        let p = [
                            x as f64 - 0.5 + (sx as f64 + 0.5) / n as f64,
                            y as f64 - 0.5 + (sy as f64 + 0.5) / n as f64,
                        ];
                        let mut v = self.background + self.gradient[0] * (p[0] - cx) + self.gradient[1] * (p[1] - cy);
                        for s in &self.shapes {
                            if s.contains(p) {
                                v = s.intensity();
                            }
                        }
                        acc += v;
                    }
                }
                plane.data[y * w + x] = (acc / (n * n) as f64) as f32;
            }
        }
        if self.blur > 0.0 {
            plane = blur(&plane, self.blur);
        }
        let mut rng = PreshapeRng::seed_from_u64(self.seed);
        GrayImage::from_fn(self.width, self.height, |x, y| {
            let v = plane.data[y as usize * w + x as usize] as f64 + self.noise * standard_normal(&mut rng);
            image::Luma([(v * 255.0).round().clamp(0.0, 255.0) as u8])
        })
    }
}

/// The prism cross-sections used in the tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Prism {
    /// A square of 50 mm sides.
    Square,
    /// An equilateral triangle of 55 mm sides.
    Triangle,
}

/// Pixels per metre of the simulated overhead camera at zoom 1.
pub const PX_PER_M: f64 = 640.0;

impl Prism {
    /// Vertices of the cross-section (side scaled by `size`) around `centre`, rotated by `angle`
    /// (image angle: from +x towards +y).
    pub fn vertices(self, centre: [f64; 2], size: f64, angle: f64) -> Vec<[f64; 2]> {
        let (k, side) = match self {
            Prism::Square => (4, 0.050),
            Prism::Triangle => (3, 0.055),
        };
        let side_px = side * PX_PER_M * size;
        let circum = side_px / (2.0 * (std::f64::consts::PI / k as f64).sin());
        (0..k)
            .map(|i| {
                let a = angle + std::f64::consts::TAU * i as f64 / k as f64 + 0.25;
                [centre[0] + circum * a.cos(), centre[1] + circum * a.sin()]
            })
            .collect()
    }

    /// The order of its rotational symmetry.
    pub fn symmetry(self) -> usize {
        match self {
            Prism::Square => 4,
            Prism::Triangle => 3,
        }
    }
}

/// A 128×128 overhead view of one prism at the image centre (offset by `shift` px), rotated by
/// `angle` and zoomed by `zoom`, over a shaded background; `seed` varies the noise.
pub fn prism_image(prism: Prism, angle: f64, zoom: f64, shift: [f64; 2], seed: u64) -> GrayImage {
    prism_image_shadowed(prism, angle, zoom, shift, seed, None)
}

/// As [`prism_image`], with a cast shadow: the cross-section displaced by `shadow` pixels
/// (fixed light direction, so the shadow does not rotate with the object) painted darker
/// under the object, like the renderer's overhead views.
pub fn prism_image_shadowed(
    prism: Prism,
    angle: f64,
    zoom: f64,
    shift: [f64; 2],
    seed: u64,
    shadow: Option<[f64; 2]>,
) -> GrayImage {
    let mut s = Scene::new(128, 128);
    s.gradient = [0.0008, 0.0005];
    s.seed = seed;
    let c = [64.0 + shift[0], 64.0 + shift[1]];
    if let Some(d) = shadow {
        s.shapes.push(Shape::Polygon(prism.vertices([c[0] + d[0], c[1] + d[1]], zoom, angle), 0.15));
    }
    s.shapes.push(Shape::Polygon(prism.vertices(c, zoom, angle), 0.75));
    s.render()
}

/// Smallest absolute difference between angles `a` and `b` modulo `period`.
pub fn angle_diff(a: f64, b: f64, period: f64) -> f64 {
    let d = (a - b).rem_euclid(period);
    d.min(period - d)
}

/// The median of the values (sorted copy).
pub fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.total_cmp(b));
    if s.is_empty() {
        f64::NAN
    } else if s.len() % 2 == 1 {
        s[s.len() / 2]
    } else {
        0.5 * (s[s.len() / 2 - 1] + s[s.len() / 2])
    }
}
