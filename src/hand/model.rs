//! The hand model: the URDF validated ([`super::urdf_check`]), checked for the
//! structure the kinematics and the grasp controller rely on, and the finger
//! geometry extracted from it. Reading the file is the caller's business
//! (`experiment::inputs::load_hand`): this module touches no files.

use rapier3d_urdf::urdf_rs::{self, Geometry, JointType, Robot};

use super::kinematics::FingerGeometry;
use super::urdf_check;

/// Number of fingers of the Stanford/JPL hand.
pub const NUM_FINGERS: usize = 3;

/// The palm link's name.
pub const PALM_LINK: &str = "palm";

/// Names of the links of finger `i`: knuckle, proximal, distal, tip.
pub fn finger_links(i: usize) -> [String; 4] {
    ["knuckle", "proximal", "distal", "tip"].map(|s| format!("f{i}_{s}"))
}

/// Names of the joints of finger `i`: abduction, flexion 1, flexion 2 (revolute), tip (fixed).
pub fn finger_joints(i: usize) -> [String; 4] {
    ["abduction", "flex1", "flex2", "tip_fixed"].map(|s| format!("f{i}_{s}"))
}

pub use super::error::HandError;

/// A loaded, checked hand model (the URDF and the geometry of its fingers).
#[derive(Debug, Clone)]
pub struct HandModel {
    /// Where the URDF came from (file path or a name), for messages.
    pub source: String,
    /// The parsed URDF (urdf-rs 0.9 as re-exported by rapier3d-urdf).
    pub robot: Robot,
    /// The geometry of fingers 0 (thumb), 1, 2.
    pub fingers: [FingerGeometry; NUM_FINGERS],
    /// Fingertip sphere radius (m), the same for all fingers.
    pub tip_radius: f64,
}

/// The URDF embedded in the library.
pub const DEFAULT_URDF: &str = include_str!("../../robots/stanford_jpl_hand.urdf");

impl HandModel {
    /// The embedded `robots/stanford_jpl_hand.urdf`.
    pub fn default_model() -> Self {
        Self::from_urdf_str(DEFAULT_URDF, "robots/stanford_jpl_hand.urdf")
            .expect("the embedded URDF is checked by the tests")
    }

    /// Validates, parses and checks URDF text; `source` names it in errors. The
    /// raw text is checked against the limits of [`urdf_check`] before it is
    /// parsed, and every number and the link tree after.
    pub fn from_urdf_str(text: &str, source: &str) -> Result<Self, HandError> {
        urdf_check::scan_xml(text, source)?;
        let robot = urdf_rs::read_from_string(text)
            .map_err(|e| HandError::Xml { file: source.to_string(), reason: e.to_string() })?;
        urdf_check::check_robot(&robot, PALM_LINK, source)?;
        let checker = Checker { file: source, robot: &robot };
        checker.structure()?;
        let mut fingers = Vec::with_capacity(NUM_FINGERS);
        let mut tip_radius = None;
        for i in 0..NUM_FINGERS {
            fingers.push(checker.finger(i)?);
            let r = checker.tip_radius(i)?;
            match tip_radius {
                None => tip_radius = Some(r),
                Some(r0) if (r0 - r).abs() > 1e-9 => {
                    return Err(checker.err("link", &finger_links(i)[3], "fingertip radii differ between fingers"))
                }
                _ => {}
            }
        }
        let fingers = [fingers[0], fingers[1], fingers[2]];
        Ok(Self { source: source.to_string(), robot, fingers, tip_radius: tip_radius.unwrap_or(0.0) })
    }

    /// Index of the link named `name` in the URDF.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.robot.links.iter().position(|l| l.name == name)
    }

    /// The robot the physics is built from: [`Self::robot`] with every capsule written in
    /// standard URDF — a `<cylinder>` and, in the same link, two `<sphere>`s of its radius
    /// centred on the ends of its axis — given to rapier as the one capsule it describes (the
    /// union is exactly that capsule). The shipped hand's phalanges are written so.
    ///
    /// Why not the three shapes: the same solid, but rapier 0.36's cylinder–convex-polyhedron
    /// contact manifolds have phantom contacts. Measured on `scenes/piater2001.toml`, seed 1
    /// (haptic2, episode 1): where the lifted prism swings past the thumb's proximal link, the
    /// cylinder got contact points with negative depth and impulse while exactly 3.2–4.8 mm
    /// from the prism, and pushed it (the lift's rotation went from 78 to 45 degrees); the
    /// capsule in the same states had none. And every collider logs its own link-contact
    /// onsets. Over 60 episodes, the three shapes turned haptic2's 44 link contacts into 211.
    /// Links without the pattern are passed on unchanged.
    pub fn physics_robot(&self) -> Robot {
        let mut robot = self.robot.clone();
        for link in &mut robot.links {
            merge_capsules(&mut link.collision);
        }
        robot
    }
}

/// Largest mismatch (m) between a sphere of a written capsule and the cylinder's radius or axis end.
const CAPSULE_MATCH_M: f64 = 1e-9;

/// Replaces each `<cylinder>` that has two `<sphere>`s of its radius centred on its axis ends
/// (among `collision`) by one `<capsule>` of the cylinder's origin, radius and length, and drops
/// those spheres. Every other element is kept, in order.
fn merge_capsules(collision: &mut Vec<urdf_rs::Collision>) {
    let mut dropped = vec![false; collision.len()];
    for i in 0..collision.len() {
        let Geometry::Cylinder { radius, length } = collision[i].geometry else { continue };
        let o = &collision[i].origin;
        let [roll, pitch, yaw] = o.rpy.0;
        let (sr, cr) = roll.sin_cos();
        let (sp, cp) = pitch.sin_cos();
        let (sy, cy) = yaw.sin_cos();
        // The cylinder's axis, the link's z turned by rpy (R = Rz(yaw) Ry(pitch) Rx(roll)).
        let axis = [cy * sp * cr + sy * sr, sy * sp * cr - cy * sr, cp * cr];
        let end = |s: f64| -> [f64; 3] { std::array::from_fn(|k| o.xyz.0[k] + s * 0.5 * length * axis[k]) };
        let ends = [end(-1.0), end(1.0)];
        let sphere_at = |p: [f64; 3], taken: &[bool]| {
            (0..collision.len()).find(|&j| {
                !taken[j]
                    && matches!(collision[j].geometry, Geometry::Sphere { radius: r } if (r - radius).abs() <= CAPSULE_MATCH_M)
                    && (0..3).all(|k| (collision[j].origin.xyz.0[k] - p[k]).abs() <= CAPSULE_MATCH_M)
            })
        };
        let Some(a) = sphere_at(ends[0], &dropped) else { continue };
        let mut taken = dropped.clone();
        taken[a] = true;
        let Some(b) = sphere_at(ends[1], &taken) else { continue };
        dropped[a] = true;
        dropped[b] = true;
        collision[i].geometry = Geometry::Capsule { radius, length };
    }
    let mut k = 0;
    collision.retain(|_| {
        k += 1;
        !dropped[k - 1]
    });
}

/// Structural checks of a parsed URDF.
struct Checker<'a> {
    file: &'a str,
    robot: &'a Robot,
}

impl Checker<'_> {
    fn err(&self, kind: &str, name: &str, reason: impl Into<String>) -> HandError {
        HandError::Model {
            file: self.file.to_string(),
            element: format!("<{kind} name=\"{name}\">"),
            reason: reason.into(),
        }
    }

    fn link(&self, name: &str) -> Result<&urdf_rs::Link, HandError> {
        self.robot.links.iter().find(|l| l.name == name).ok_or_else(|| self.err("link", name, "missing"))
    }

    fn joint(&self, name: &str) -> Result<&urdf_rs::Joint, HandError> {
        self.robot.joints.iter().find(|j| j.name == name).ok_or_else(|| self.err("joint", name, "missing"))
    }

    /// Every joint refers to existing links; joint counts and types; positive masses.
    fn structure(&self) -> Result<(), HandError> {
        for j in &self.robot.joints {
            for l in [&j.parent.link, &j.child.link] {
                if !self.robot.links.iter().any(|k| &k.name == l) {
                    return Err(self.err("joint", &j.name, format!("refers to the missing link \"{l}\"")));
                }
            }
        }
        self.link(PALM_LINK)?;
        let revolute = self.robot.joints.iter().filter(|j| j.joint_type == JointType::Revolute).count();
        if revolute != 3 * NUM_FINGERS {
            return Err(self.err(
                "robot",
                &self.robot.name,
                format!("has {revolute} revolute joints, the hand needs {}", 3 * NUM_FINGERS),
            ));
        }
        if let Some(j) =
            self.robot.joints.iter().find(|j| !matches!(j.joint_type, JointType::Revolute | JointType::Fixed))
        {
            return Err(self.err("joint", &j.name, "only revolute and fixed joints are supported"));
        }
        for l in &self.robot.links {
            let m = l.inertial.mass.value;
            if !(m.is_finite() && m > 0.0) {
                return Err(self.err("link", &l.name, format!("needs a positive <inertial> mass, got {m}")));
            }
        }
        Ok(())
    }

    fn expect_joint(
        &self,
        name: &str,
        kind: JointType,
        parent: &str,
        child: &str,
    ) -> Result<&urdf_rs::Joint, HandError> {
        let j = self.joint(name)?;
        if j.joint_type != kind {
            return Err(self.err("joint", name, format!("must be {kind:?}, is {:?}", j.joint_type)));
        }
        if j.parent.link != parent || j.child.link != child {
            return Err(self.err("joint", name, format!("must connect \"{parent}\" to \"{child}\"")));
        }
        Ok(j)
    }

    fn axis_is(&self, j: &urdf_rs::Joint, want: [f64; 3]) -> Result<(), HandError> {
        let a = j.axis.xyz.0;
        let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        if n == 0.0 || (0..3).any(|k| (a[k] / n - want[k]).abs() > 1e-6) {
            return Err(self.err(
                "joint",
                &j.name,
                format!("axis must be {want:?} for the analytic inverse kinematics"),
            ));
        }
        Ok(())
    }

    fn no_rotation(&self, j: &urdf_rs::Joint, what: &str) -> Result<(), HandError> {
        if j.origin.rpy.0.iter().any(|r| r.abs() > 1e-9) {
            return Err(self.err("joint", &j.name, format!("{what}: origin must not be rotated")));
        }
        Ok(())
    }

    /// The finger's chain, checked against the structure the analytic IK assumes.
    fn finger(&self, i: usize) -> Result<FingerGeometry, HandError> {
        let [knuckle, prox, dist, tip] = finger_links(i);
        for l in [&knuckle, &prox, &dist, &tip] {
            self.link(l)?;
        }
        let [ja, jf1, jf2, jt] = finger_joints(i);
        let a = self.expect_joint(&ja, JointType::Revolute, PALM_LINK, &knuckle)?;
        let f1 = self.expect_joint(&jf1, JointType::Revolute, &knuckle, &prox)?;
        let f2 = self.expect_joint(&jf2, JointType::Revolute, &prox, &dist)?;
        let t = self.expect_joint(&jt, JointType::Fixed, &dist, &tip)?;
        let rpy = a.origin.rpy.0;
        if rpy[0].abs() > 1e-9 || rpy[1].abs() > 1e-9 {
            return Err(self.err("joint", &ja, "the abduction axis must be vertical: origin roll and pitch must be 0"));
        }
        self.axis_is(a, [0.0, 0.0, 1.0])?;
        self.axis_is(f1, [0.0, -1.0, 0.0])?;
        self.axis_is(f2, [0.0, -1.0, 0.0])?;
        for j in [f1, f2, t] {
            self.no_rotation(j, "flexion chain")?;
        }
        let o1 = f1.origin.xyz.0;
        if o1.iter().any(|x| x.abs() > 1e-9) {
            return Err(self.err("joint", &jf1, "flexion 1 must sit on the abduction axis (origin 0 0 0)"));
        }
        let along_minus_z = |j: &urdf_rs::Joint| -> Result<f64, HandError> {
            let o = j.origin.xyz.0;
            if o[0].abs() > 1e-9 || o[1].abs() > 1e-9 || o[2] >= 0.0 {
                return Err(self.err("joint", &j.name, "origin must lie on the link's -z axis"));
            }
            Ok(-o[2])
        };
        let proximal = along_minus_z(f2)?;
        let distal = along_minus_z(t)?;
        let lim = |j: &urdf_rs::Joint| -> Result<[f64; 2], HandError> {
            if j.limit.lower.partial_cmp(&j.limit.upper) != Some(std::cmp::Ordering::Less) {
                return Err(self.err("joint", &j.name, "<limit> lower must be below upper"));
            }
            Ok([j.limit.lower, j.limit.upper])
        };
        let o = a.origin.xyz.0;
        Ok(FingerGeometry {
            finger: i,
            base: o,
            inward: rpy[2],
            proximal,
            distal,
            limits: [lim(a)?, lim(f1)?, lim(f2)?],
        })
    }

    /// The fingertip link must carry exactly one sphere collider centred on its frame.
    fn tip_radius(&self, i: usize) -> Result<f64, HandError> {
        let name = &finger_links(i)[3];
        let link = self.link(name)?;
        match link.collision.as_slice() {
            [c] => match c.geometry {
                Geometry::Sphere { radius } if radius > 0.0 && c.origin.xyz.0.iter().all(|x| x.abs() < 1e-9) => {
                    Ok(radius)
                }
                _ => Err(self.err("link", name, "the fingertip collider must be a sphere centred on the link frame")),
            },
            _ => Err(self.err("link", name, "the fingertip needs exactly one <collision> (a sphere)")),
        }
    }
}

#[cfg(test)]
#[path = "model_tests.rs"]
mod tests;
