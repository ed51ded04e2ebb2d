//! Procedural prisms: sampling an object, its parry shape, and its ground truth.
//!
//! An [`ObjectSpec`] is plain data: everything needed to build the physical
//! body (world), render it (render) or judge a grasp of it (evaluation and the
//! oracle). The haptic controller and the visual learner never see it.

use std::f64::consts::{PI, TAU};

use rand::RngExt;
use rapier3d::math::{Pose, Rotation, Vector};
use rapier3d::parry::shape::SharedShape;
use serde::{Deserialize, Serialize};

pub use super::category::Category;
use super::exact_hull::ExactHull;
use super::params::ObjectParams;
use super::sections::{
    normal_within_sigmas, parallelogram, plan_outline, polygon_area, triangle_angles, triangle_from_sides,
};

/// The cross-section of a prism in its own frame, centred on its centroid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum CrossSection {
    /// A convex polygon, vertices counter-clockwise (m).
    Polygon(Vec<[f64; 2]>),
    /// A circle of the given radius (m).
    Circle(f64),
    /// Not a prism: the convex hull of these vertices (m, object frame, z from −h/2 to h/2);
    /// a user mesh.
    Hull(Vec<[f64; 3]>),
}

/// One sampled object: category, geometry, pose on the table, appearance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObjectSpec {
    /// What the object is (ground truth).
    pub category: Category,
    /// Cross-section in the object frame.
    pub section: CrossSection,
    /// Prism height (m).
    pub height: f64,
    /// Centre of the footprint on the table (m, world x/y).
    pub center: [f64; 2],
    /// Rotation about the world z axis (rad).
    pub azimuth: f64,
    /// Diffuse reflectance in [0, 1] for the renderer.
    pub albedo: f64,
    /// Density (kg/m³).
    pub density: f64,
}

/// Ground truth for evaluation and the oracle only.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GroundTruth {
    /// The object's category.
    pub category: Category,
    /// Order of rotational symmetry about z (4 cube, 3 triangle, 2 rectangle, n regular
    /// n-gon, 1 irregular; the nominal shape's); `None` for ∞ (cylinder).
    pub symmetry: Option<u32>,
    /// Outward unit normals of the side faces in the world x/y plane (empty for a cylinder).
    pub face_normals: Vec<[f64; 2]>,
    /// Midpoints of the side faces in world x/y (empty for a cylinder).
    pub face_midpoints: Vec<[f64; 2]>,
    /// Footprint vertices in world x/y, counter-clockwise (empty for a cylinder).
    pub vertices: Vec<[f64; 2]>,
}

impl ObjectSpec {
    /// Draws a category by `params.mix` and then an object of it.
    pub fn sample(params: &ObjectParams, rng: &mut impl RngExt) -> Self {
        let category = params.mix.choose(rng.random::<f64>());
        Self::sample_category(params, category, rng)
    }

    /// Draws an object of the given category (docs/algorithms.md §1).
    pub fn sample_category(params: &ObjectParams, category: Category, rng: &mut impl RngExt) -> Self {
        let section = match category {
            Category::Cube => {
                let c = &params.cube;
                let a = normal_within_sigmas(rng, c.side_mean, c.side_std);
                let b = a * (1.0 + normal_within_sigmas(rng, 0.0, c.aspect_std));
                let dev = normal_within_sigmas(rng, 0.0, c.angle_std_deg);
                CrossSection::Polygon(parallelogram(a, b, (90.0 + dev).to_radians()))
            }
            Category::Triangle => {
                let p = &params.triangle;
                let mut sides = [p.side_mean; 3];
                for _ in 0..1000 {
                    let s = [0, 1, 2].map(|_| normal_within_sigmas(rng, p.side_mean, p.side_std));
                    if triangle_angles(s).is_some_and(|ang| {
                        ang.iter().all(|a| (p.min_angle_deg..=p.max_angle_deg).contains(&a.to_degrees()))
                    }) {
                        sides = s;
                        break;
                    }
                }
                CrossSection::Polygon(triangle_from_sides(sides))
            }
            Category::Cylinder => {
                CrossSection::Circle(normal_within_sigmas(rng, params.cylinder.radius_mean, params.cylinder.radius_std))
            }
            Category::Rectangle => {
                let r = &params.rectangle;
                let a = normal_within_sigmas(rng, r.short_side_mean, r.short_side_std);
                let [lo, hi] = r.aspect_range;
                let b = a * (lo + (hi - lo) * rng.random::<f64>());
                CrossSection::Polygon(parallelogram(b, a, std::f64::consts::FRAC_PI_2))
            }
            Category::Polygon => {
                let p = &params.polygon;
                let [lo, hi] = p.sides_range;
                let n = rng.random_range(lo..=hi.max(lo));
                let r = normal_within_sigmas(rng, p.circumradius_mean, p.circumradius_std);
                CrossSection::Polygon(super::polygon::regular(n as usize, r))
            }
            Category::Irregular => CrossSection::Polygon(super::polygon::sample_irregular(&params.irregular, rng)),
            Category::Mesh => match params.meshes.len() {
                // Unreachable for a loaded scene: a positive mesh weight needs mesh files.
                0 => return Self::sample_category(params, Category::Cube, rng),
                n => CrossSection::Hull(params.meshes[rng.random_range(0..n)].hull.clone()),
            },
        };
        let height = match &section {
            CrossSection::Hull(ps) => {
                let (lo, hi) =
                    ps.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p[2]), b.max(p[2])));
                hi - lo
            }
            _ => normal_within_sigmas(rng, params.height_mean, params.height_std),
        };
        let azimuth = rng.random::<f64>() * TAU;
        let o = params.offset_std;
        let center = [normal_within_sigmas(rng, 0.0, o), normal_within_sigmas(rng, 0.0, o)];
        let [a0, a1] = params.albedo_range;
        let albedo = a0 + (a1 - a0) * rng.random::<f64>();
        Self { category, section, height, center, azimuth, albedo, density: params.density }
    }

    /// World pose of the body frame: footprint centre at mid-height, rotated by the azimuth.
    pub fn body_pose(&self) -> Pose {
        Pose::from_parts(
            Vector::new(self.center[0] as f32, self.center[1] as f32, (self.height / 2.0) as f32),
            Rotation::from_rotation_z(self.azimuth as f32),
        )
    }

    /// The parry shape and its pose in the body frame (a cylinder's axis is
    /// parry's y axis, turned here onto z).
    pub fn local_shape(&self) -> (SharedShape, Pose) {
        let h = self.height as f32;
        match &self.section {
            CrossSection::Polygon(vs) => {
                let pts: Vec<Vector> = vs
                    .iter()
                    .flat_map(|v| {
                        [
                            Vector::new(v[0] as f32, v[1] as f32, -h / 2.0),
                            Vector::new(v[0] as f32, v[1] as f32, h / 2.0),
                        ]
                    })
                    .collect();
                let shape = ExactHull::from_points(&pts)
                    .expect("a validated prism is a non-degenerate convex hull")
                    .into_shared();
                (shape, Pose::IDENTITY)
            }
            CrossSection::Hull(ps) => {
                let pts: Vec<Vector> = ps.iter().map(|p| Vector::new(p[0] as f32, p[1] as f32, p[2] as f32)).collect();
                let shape =
                    ExactHull::from_points(&pts).expect("a loaded mesh's hull has volume (checked)").into_shared();
                (shape, Pose::IDENTITY)
            }
            CrossSection::Circle(r) => (
                SharedShape::cylinder(h / 2.0, *r as f32),
                Pose::from_rotation(Rotation::from_rotation_x(std::f32::consts::FRAC_PI_2)),
            ),
        }
    }

    /// Area of the cross-section (m²); for a hull, of its plan-view outline.
    pub fn section_area(&self) -> f64 {
        match &self.section {
            CrossSection::Polygon(vs) => polygon_area(vs),
            CrossSection::Circle(r) => PI * r * r,
            CrossSection::Hull(ps) => polygon_area(&plan_outline(ps)),
        }
    }

    /// The grasping point the reach cue is trained to find: the footprint centre at
    /// mid-height, where the arm centres the hand and the fingertips close (m, world).
    pub fn grasp_point(&self) -> [f64; 3] {
        [self.center[0], self.center[1], self.height / 2.0]
    }

    /// Mass (kg): volume × density (a hull's volume from parry's mass properties).
    pub fn mass(&self) -> f64 {
        match &self.section {
            CrossSection::Hull(_) => {
                let (shape, _) = self.local_shape();
                shape.mass_properties(self.density as f32).mass() as f64
            }
            _ => self.section_area() * self.height * self.density,
        }
    }

    /// Footprint vertices in world x/y (counter-clockwise); empty for a cylinder. For a hull,
    /// its plan-view outline (the convex hull of its vertices seen from above).
    pub fn world_vertices(&self) -> Vec<[f64; 2]> {
        match &self.section {
            CrossSection::Polygon(vs) => vs.iter().map(|v| self.to_world(*v)).collect(),
            CrossSection::Circle(_) => Vec::new(),
            CrossSection::Hull(ps) => plan_outline(ps).into_iter().map(|v| self.to_world(v)).collect(),
        }
    }

    /// The object's corners in world coordinates (z up from the table): the bottom and top
    /// outlines of a prism (a circle as `circle_vertices` points), every vertex of a hull.
    pub fn world_corners(&self, circle_vertices: usize) -> Vec<[f64; 3]> {
        let outline: Vec<[f64; 2]> = match &self.section {
            CrossSection::Hull(ps) => {
                return ps
                    .iter()
                    .map(|p| {
                        let w = self.to_world([p[0], p[1]]);
                        [w[0], w[1], p[2] + self.height / 2.0]
                    })
                    .collect()
            }
            CrossSection::Polygon(_) => self.world_vertices(),
            CrossSection::Circle(r) => (0..circle_vertices)
                .map(|i| {
                    let t = TAU * i as f64 / circle_vertices as f64;
                    [self.center[0] + r * t.cos(), self.center[1] + r * t.sin()]
                })
                .collect(),
        };
        [0.0, self.height].iter().flat_map(|&z| outline.iter().map(move |p| [p[0], p[1], z])).collect()
    }

    /// Maps a point of the object frame's x/y plane to world x/y.
    pub fn to_world(&self, p: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.azimuth.sin_cos();
        [self.center[0] + c * p[0] - s * p[1], self.center[1] + s * p[0] + c * p[1]]
    }

    /// The largest distance from the centre to the boundary (m).
    pub fn circumradius(&self) -> f64 {
        match &self.section {
            CrossSection::Polygon(vs) => vs.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max),
            CrossSection::Circle(r) => *r,
            CrossSection::Hull(ps) => ps.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max),
        }
    }

    /// Ground truth (category, symmetry, faces) in world coordinates.
    pub fn ground_truth(&self) -> GroundTruth {
        let vertices = self.world_vertices();
        let n = vertices.len();
        let mut face_normals = Vec::with_capacity(n);
        let mut face_midpoints = Vec::with_capacity(n);
        for i in 0..n {
            let (a, b) = (vertices[i], vertices[(i + 1) % n]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len = dx.hypot(dy);
            // Counter-clockwise polygon: the outward normal is the edge turned clockwise.
            face_normals.push([dy / len, -dx / len]);
            face_midpoints.push([(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0]);
        }
        let symmetry = match self.category {
            Category::Cube => Some(4),
            Category::Triangle => Some(3),
            Category::Cylinder => None,
            Category::Rectangle => Some(2),
            Category::Polygon => Some(n as u32),
            Category::Irregular | Category::Mesh => Some(1),
        };
        GroundTruth { category: self.category, symmetry, face_normals, face_midpoints, vertices }
    }
}

#[cfg(test)]
#[path = "spec_tests.rs"]
mod tests;
