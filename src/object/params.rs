//! The parametric distributions procedural objects are drawn from (docs/algorithms.md §1).
//!
//! Lengths in metres, angles in degrees (as the scene file writes them).
//! Every normal distribution is truncated to mean ± `TRUNCATE_SIGMAS`·std
//! (and to hard geometric limits) so no degenerate object can be produced.

use serde::{Deserialize, Serialize};

use super::mesh::{MeshTemplate, UpAxis};

use crate::params::{check_int_range, check_non_negative, check_range, ParamError, Validate};

/// How many standard deviations either side of the mean a distribution keeps.
pub const TRUNCATE_SIGMAS: f64 = 3.0;

/// Relative weights of the object categories (`objects.mix`): any finite,
/// non-negative numbers, at least one positive; a category is drawn with
/// probability weight / sum (computed after dividing by the largest weight, so
/// neither huge nor subnormal weights lose a category). A mix a scene states
/// lists its categories: an absent one weighs 0. Without a mix, or when `--set
/// objects.mix.KEY=…` sets one weight of a scene that states none, the others
/// keep the default weight 1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CategoryMix {
    /// Weight of roughly square prisms.
    #[serde(default)]
    pub cube: f64,
    /// Weight of roughly triangular prisms.
    #[serde(default)]
    pub triangle: f64,
    /// Weight of cylinders.
    #[serde(default)]
    pub cylinder: f64,
    /// Weight of rectangular prisms of a clear aspect ratio (none by default).
    #[serde(default)]
    pub rectangle: f64,
    /// Weight of regular n-gon prisms, n ≥ 5 (none by default).
    #[serde(default)]
    pub polygon: f64,
    /// Weight of random convex polygon prisms (none by default).
    #[serde(default)]
    pub irregular: f64,
    /// Weight of the user meshes of `objects.mesh` (none by default).
    #[serde(default)]
    pub mesh: f64,
}

impl CategoryMix {
    /// The weights in the order of `Category::EVERY`.
    pub fn weights(&self) -> [f64; 7] {
        [self.cube, self.triangle, self.cylinder, self.rectangle, self.polygon, self.irregular, self.mesh]
    }
}

/// Rectangular prisms: a rectangle whose long side is the short one times an aspect ratio.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RectangleParams {
    /// Mean of the short side (m).
    pub short_side_mean: f64,
    /// Std of the short side (m).
    pub short_side_std: f64,
    /// Aspect ratio long / short, drawn uniformly from this range.
    pub aspect_range: [f64; 2],
}

/// Regular n-gon prisms.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PolygonParams {
    /// The number of sides n is drawn uniformly from this inclusive range.
    pub sides_range: [u32; 2],
    /// Mean circumradius (m).
    pub circumradius_mean: f64,
    /// Std of the circumradius (m).
    pub circumradius_std: f64,
}

/// Random convex polygon prisms: vertices at sorted random angles and random radii about the
/// centre, kept when the polygon is convex with every interior angle and edge large enough.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IrregularParams {
    /// The number of vertices is drawn uniformly from this inclusive range.
    pub vertices_range: [u32; 2],
    /// Mean distance of a vertex from the centre (m).
    pub radius_mean: f64,
    /// Std of that distance (m).
    pub radius_std: f64,
    /// Smallest interior angle accepted (deg).
    pub min_angle_deg: f64,
    /// Shortest edge accepted (m): a fingertip must find room on every face.
    pub min_edge: f64,
}

/// Roughly square prisms: a parallelogram cross-section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CubeParams {
    /// Mean of the first side a (m).
    pub side_mean: f64,
    /// Std of the first side (m).
    pub side_std: f64,
    /// Std of the relative difference of the second side, b = a·(1 + N(0, s)).
    pub aspect_std: f64,
    /// Std of the interior angle's deviation from 90° (deg).
    pub angle_std_deg: f64,
}

/// Roughly equilateral triangular prisms.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TriangleParams {
    /// Mean side length (m).
    pub side_mean: f64,
    /// Std of each side (m).
    pub side_std: f64,
    /// Smallest interior angle accepted (deg).
    pub min_angle_deg: f64,
    /// Largest interior angle accepted (deg).
    pub max_angle_deg: f64,
}

/// Cylinders.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CylinderParams {
    /// Mean radius (m).
    pub radius_mean: f64,
    /// Std of the radius (m).
    pub radius_std: f64,
}

/// All object distributions (`[objects]` in a scene).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ObjectParams {
    /// Category weights.
    pub mix: CategoryMix,
    /// Prism height mean (m).
    pub height_mean: f64,
    /// Prism height std (m).
    pub height_std: f64,
    /// Std of the centre's offset from the workspace centre, per axis (m).
    pub offset_std: f64,
    /// Material density (kg/m³).
    pub density: f64,
    /// Object albedo is drawn uniformly from this range.
    pub albedo_range: [f64; 2],
    /// Square prisms.
    pub cube: CubeParams,
    /// Triangular prisms.
    pub triangle: TriangleParams,
    /// Cylinders.
    pub cylinder: CylinderParams,
    /// Rectangular prisms.
    pub rectangle: RectangleParams,
    /// Regular polygon prisms.
    pub polygon: PolygonParams,
    /// Random convex polygon prisms.
    pub irregular: IrregularParams,
    /// User meshes (OBJ or STL; paths relative to the scene file's folder): drawn with weight
    /// `mix.mesh`, one file uniformly at a time; physics and rendering use the convex hull.
    pub mesh: Vec<String>,
    /// The widest plan-view extent a mesh is scaled to (m).
    pub mesh_size: f64,
    /// Which axis of the mesh files points up.
    pub mesh_up: UpAxis,
    /// The meshes of `mesh`, loaded and prepared (`experiment::inputs::load_scene` fills this;
    /// not part of the scene file).
    #[serde(skip)]
    pub meshes: Vec<MeshTemplate>,
}

impl Default for ObjectParams {
    fn default() -> Self {
        Self {
            mix: CategoryMix {
                cube: 1.0,
                triangle: 1.0,
                cylinder: 1.0,
                rectangle: 0.0,
                polygon: 0.0,
                irregular: 0.0,
                mesh: 0.0,
            },
            height_mean: 0.050,
            height_std: 0.004,
            offset_std: 0.008,
            density: 600.0,
            albedo_range: [0.55, 0.9],
            cube: CubeParams::default(),
            triangle: TriangleParams::default(),
            cylinder: CylinderParams::default(),
            rectangle: RectangleParams::default(),
            polygon: PolygonParams::default(),
            irregular: IrregularParams::default(),
            mesh: Vec::new(),
            mesh_size: 0.055,
            mesh_up: UpAxis::Z,
            meshes: Vec::new(),
        }
    }
}

impl Default for CubeParams {
    fn default() -> Self {
        Self { side_mean: 0.050, side_std: 0.003, aspect_std: 0.04, angle_std_deg: 3.0 }
    }
}

impl Default for TriangleParams {
    fn default() -> Self {
        Self { side_mean: 0.055, side_std: 0.003, min_angle_deg: 50.0, max_angle_deg: 70.0 }
    }
}

impl Default for CylinderParams {
    fn default() -> Self {
        Self { radius_mean: 0.025, radius_std: 0.002 }
    }
}

impl Default for RectangleParams {
    fn default() -> Self {
        Self { short_side_mean: 0.036, short_side_std: 0.002, aspect_range: [1.2, 2.0] }
    }
}

impl Default for PolygonParams {
    fn default() -> Self {
        Self { sides_range: [5, 8], circumradius_mean: 0.030, circumradius_std: 0.002 }
    }
}

impl Default for IrregularParams {
    fn default() -> Self {
        Self { vertices_range: [4, 7], radius_mean: 0.030, radius_std: 0.004, min_angle_deg: 70.0, min_edge: 0.012 }
    }
}

/// The largest footprint dimension the hand closes around (m): a 50 mm cube's diagonal plus
/// its spread (robots/ URDF comments give the hand's reach as prisms of roughly 30–70 mm).
pub const MAX_FOOTPRINT: f64 = 0.085;

impl Validate for ObjectParams {
    /// Checks every range; keys are relative to `objects`.
    fn validate(&self) -> Result<(), ParamError> {
        let m = &self.mix;
        for (k, w) in
            ["cube", "triangle", "cylinder", "rectangle", "polygon", "irregular", "mesh"].iter().zip(m.weights())
        {
            check_non_negative(&format!("mix.{k}"), w)?;
        }
        if m.weights().into_iter().fold(0.0, f64::max) <= 0.0 {
            return Err(ParamError::new("mix", "at least one category needs a positive weight (all are 0)"));
        }
        // The hand reaches around prisms of roughly 30–70 mm (robots/ URDF comments).
        check_range("height_mean", self.height_mean, 0.02, 0.09)?;
        check_range("height_std", self.height_std, 0.0, 0.01)?;
        check_range("offset_std", self.offset_std, 0.0, 0.02)?;
        check_range("density", self.density, 50.0, 20_000.0)?;
        let [a0, a1] = self.albedo_range;
        check_range("albedo_range[0]", a0, 0.0, 1.0)?;
        check_range("albedo_range[1]", a1, a0, 1.0)?;
        check_range("cube.side_mean", self.cube.side_mean, 0.03, 0.065)?;
        check_range("cube.side_std", self.cube.side_std, 0.0, 0.006)?;
        check_range("cube.aspect_std", self.cube.aspect_std, 0.0, 0.1)?;
        check_range("cube.angle_std_deg", self.cube.angle_std_deg, 0.0, 8.0)?;
        check_range("triangle.side_mean", self.triangle.side_mean, 0.035, 0.075)?;
        check_range("triangle.side_std", self.triangle.side_std, 0.0, 0.006)?;
        check_range("triangle.min_angle_deg", self.triangle.min_angle_deg, 30.0, 60.0)?;
        check_range("triangle.max_angle_deg", self.triangle.max_angle_deg, 60.0, 90.0)?;
        check_range("cylinder.radius_mean", self.cylinder.radius_mean, 0.015, 0.033)?;
        check_range("cylinder.radius_std", self.cylinder.radius_std, 0.0, 0.004)?;
        let r = &self.rectangle;
        check_range("rectangle.short_side_mean", r.short_side_mean, 0.02, 0.05)?;
        check_range("rectangle.short_side_std", r.short_side_std, 0.0, 0.005)?;
        check_range("rectangle.aspect_range[0]", r.aspect_range[0], 1.0, 3.0)?;
        check_range("rectangle.aspect_range[1]", r.aspect_range[1], r.aspect_range[0], 3.0)?;
        let longest = (r.short_side_mean + TRUNCATE_SIGMAS * r.short_side_std) * r.aspect_range[1];
        if longest > MAX_FOOTPRINT {
            return Err(ParamError::new(
                "rectangle.aspect_range[1]",
                format!(
                    "the long side reaches {:.0} mm, more than the hand's {:.0} mm",
                    longest * 1e3,
                    MAX_FOOTPRINT * 1e3
                ),
            ));
        }
        let p = &self.polygon;
        check_int_range("polygon.sides_range[0]", p.sides_range[0] as u64, 3, 16)?;
        check_int_range("polygon.sides_range[1]", p.sides_range[1] as u64, p.sides_range[0] as u64, 16)?;
        check_range("polygon.circumradius_mean", p.circumradius_mean, 0.015, 0.04)?;
        check_range("polygon.circumradius_std", p.circumradius_std, 0.0, 0.004)?;
        let q = &self.irregular;
        check_int_range("irregular.vertices_range[0]", q.vertices_range[0] as u64, 3, 12)?;
        check_int_range("irregular.vertices_range[1]", q.vertices_range[1] as u64, q.vertices_range[0] as u64, 12)?;
        check_range("irregular.radius_mean", q.radius_mean, 0.015, 0.04)?;
        check_range("irregular.radius_std", q.radius_std, 0.0, 0.008)?;
        check_range("irregular.min_angle_deg", q.min_angle_deg, 30.0, 120.0)?;
        check_range("irregular.min_edge", q.min_edge, 0.0, 0.03)?;
        check_range("mesh_size", self.mesh_size, 0.02, MAX_FOOTPRINT)?;
        if m.mesh > 0.0 && self.mesh.is_empty() {
            return Err(ParamError::new("mix.mesh", "a positive weight needs mesh files in objects.mesh"));
        }
        if self.mesh.len() > 1000 {
            return Err(ParamError::new("mesh", "at most 1000 files"));
        }
        Ok(())
    }
}
