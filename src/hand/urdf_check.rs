//! URDF validation before anything reaches the physics engine.
//!
//! Two stages. [`scan_xml`] reads the raw text with a streaming (non-recursive)
//! XML reader and enforces the size limits below *before* the recursive URDF
//! parser sees it: deep nesting overflowed that parser's stack, and thousands of
//! links made the world take minutes and gigabytes to build. [`check_robot`] then
//! checks every number and the link/joint graph of the parsed robot: rapier
//! panics on non-finite poses or singular inertia, and silently accepts much
//! else that breaks the simulation (NaN axes, inverted limits, two-parent links).
//!
//! The limits are generous for a hand (the shipped model has 13 links, 12 joints,
//! 220 elements, nesting depth 5 and 18 kB) and tight enough that a hostile file
//! fails fast:
//!
//! | quantity | limit |
//! |---|---|
//! | file size | [`MAX_URDF_BYTES`] = 1 MiB |
//! | XML elements | [`MAX_URDF_ELEMENTS`] = 4,000 |
//! | element nesting depth | [`MAX_URDF_DEPTH`] = 16 |
//! | links / joints | [`MAX_LINKS`] = [`MAX_JOINTS`] = 64 |
//! | origin coordinates | ±[`MAX_COORDINATE_M`] = 10 m |
//! | origin angles (rpy) | ±[`MAX_ANGLE_RAD`] = 4π |
//! | link mass | [[`MIN_MASS_KG`], [`MAX_MASS_KG`]] = [1 mg, 100 kg] |
//! | principal moments of inertia | [[`MIN_INERTIA`], [`MAX_INERTIA`]] = [1e-12, 100] kg·m² |
//! | collider sizes | [[`MIN_SIZE_M`], [`MAX_SIZE_M`]] = [1 µm, 10 m] |
//! | revolute limits | within ±2π, lower ≤ 0 ≤ upper |

use std::collections::{HashMap, HashSet};

use rapier3d_urdf::urdf_rs::{Geometry, Inertial, Joint, JointType, Link, Pose, Robot};

use super::error::HandError;
pub use super::urdf_xml::{scan_xml, MAX_URDF_BYTES, MAX_URDF_DEPTH, MAX_URDF_ELEMENTS};
use crate::params::fmt_number as num;

/// Most `<link>` elements accepted.
pub const MAX_LINKS: usize = 64;
/// Most `<joint>` elements accepted.
pub const MAX_JOINTS: usize = 64;
/// Bound on every origin coordinate (m).
pub const MAX_COORDINATE_M: f64 = 10.0;
/// Bound on every origin angle (rad).
pub const MAX_ANGLE_RAD: f64 = 4.0 * std::f64::consts::PI;
/// Smallest link mass (kg).
pub const MIN_MASS_KG: f64 = 1e-6;
/// Largest link mass (kg).
pub const MAX_MASS_KG: f64 = 100.0;
/// Smallest principal moment of inertia (kg·m²).
pub const MIN_INERTIA: f64 = 1e-12;
/// Largest principal moment of inertia (kg·m²).
pub const MAX_INERTIA: f64 = 100.0;
/// Smallest collider or visual dimension (m).
pub const MIN_SIZE_M: f64 = 1e-6;
/// Largest collider or visual dimension (m).
pub const MAX_SIZE_M: f64 = 10.0;
/// Bound on revolute joint limits (rad).
pub const MAX_REVOLUTE_LIMIT: f64 = 2.0 * std::f64::consts::PI;

/// The element and problem of a failed check.
struct Fail {
    element: String,
    reason: String,
}

type Check = Result<(), Fail>;

fn link_el(name: &str) -> String {
    format!("<link name=\"{name}\">")
}

fn joint_el(name: &str) -> String {
    format!("<joint name=\"{name}\">")
}

fn fail(element: &str, reason: impl Into<String>) -> Fail {
    Fail { element: element.to_string(), reason: reason.into() }
}

/// `x` finite and within [lo, hi].
fn in_range(el: &str, what: &str, x: f64, lo: f64, hi: f64, unit: &str) -> Check {
    if !x.is_finite() {
        return Err(fail(el, format!("{what} is {x}: every number must be finite")));
    }
    if x < lo || x > hi {
        return Err(fail(el, format!("{what} = {} is outside [{}, {}]{unit}", num(x), num(lo), num(hi))));
    }
    Ok(())
}

fn check_pose(el: &str, what: &str, p: &Pose) -> Check {
    for (k, &x) in p.xyz.0.iter().enumerate() {
        in_range(el, &format!("{what} xyz[{k}]"), x, -MAX_COORDINATE_M, MAX_COORDINATE_M, " m")?;
    }
    for (k, &r) in p.rpy.0.iter().enumerate() {
        in_range(el, &format!("{what} rpy[{k}]"), r, -MAX_ANGLE_RAD, MAX_ANGLE_RAD, " rad")?;
    }
    Ok(())
}

/// Eigenvalues of a symmetric 3×3 matrix, ascending (closed form).
fn symmetric_eigenvalues(a: [[f64; 3]; 3]) -> [f64; 3] {
    let p1 = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    let mut e = if p1 == 0.0 {
        [a[0][0], a[1][1], a[2][2]]
    } else {
        let q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
        let p2 = (a[0][0] - q).powi(2) + (a[1][1] - q).powi(2) + (a[2][2] - q).powi(2) + 2.0 * p1;
        let p = (p2 / 6.0).sqrt();
        let b = |i: usize, j: usize| (a[i][j] - if i == j { q } else { 0.0 }) / p;
        let det = b(0, 0) * (b(1, 1) * b(2, 2) - b(1, 2) * b(2, 1)) - b(0, 1) * (b(1, 0) * b(2, 2) - b(1, 2) * b(2, 0))
            + b(0, 2) * (b(1, 0) * b(2, 1) - b(1, 1) * b(2, 0));
        let phi = (det / 2.0).clamp(-1.0, 1.0).acos() / 3.0;
        let e1 = q + 2.0 * p * phi.cos();
        let e3 = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
        [e1, 3.0 * q - e1 - e3, e3]
    };
    e.sort_by(f64::total_cmp);
    e
}

fn check_inertial(el: &str, inertial: &Inertial) -> Check {
    check_pose(el, "<inertial><origin>", &inertial.origin)?;
    let m = inertial.mass.value;
    if !(m.is_finite() && m > 0.0) {
        return Err(fail(el, format!("needs a positive <inertial> mass, got {m}")));
    }
    in_range(el, "<inertial><mass> value", m, MIN_MASS_KG, MAX_MASS_KG, " kg")?;
    let i = &inertial.inertia;
    for (name, x) in [("ixx", i.ixx), ("ixy", i.ixy), ("ixz", i.ixz), ("iyy", i.iyy), ("iyz", i.iyz), ("izz", i.izz)] {
        in_range(el, &format!("<inertia> {name}"), x, -MAX_INERTIA, MAX_INERTIA, " kg m^2")?;
    }
    let e = symmetric_eigenvalues([[i.ixx, i.ixy, i.ixz], [i.ixy, i.iyy, i.iyz], [i.ixz, i.iyz, i.izz]]);
    if e[0] <= 0.0 || !e.iter().all(|x| x.is_finite()) {
        return Err(fail(
            el,
            format!("<inertia> is not positive definite (principal moments {:.3e}, {:.3e}, {:.3e})", e[0], e[1], e[2]),
        ));
    }
    if e[0] < MIN_INERTIA {
        return Err(fail(el, format!("<inertia>: principal moment {:.3e} is below {MIN_INERTIA:e} kg m^2", e[0])));
    }
    if e[2] > MAX_INERTIA {
        return Err(fail(el, format!("<inertia>: principal moment {:.3e} is above {MAX_INERTIA} kg m^2", e[2])));
    }
    // A physical body's largest principal moment is at most the sum of the other two.
    if e[2] > (e[0] + e[1]) * (1.0 + 1e-6) {
        return Err(fail(
            el,
            format!(
                "<inertia> violates the triangle inequality: principal moment {:.3e} exceeds {:.3e} + {:.3e}",
                e[2], e[0], e[1]
            ),
        ));
    }
    Ok(())
}

fn size(el: &str, what: &str, x: f64, lo: f64) -> Check {
    in_range(el, what, x, lo, MAX_SIZE_M, " m")
}

fn check_geometry(el: &str, what: &str, g: &Geometry, collision: bool) -> Check {
    match g {
        Geometry::Box { size: s } => {
            for (k, &x) in s.0.iter().enumerate() {
                size(el, &format!("{what} <box> size[{k}]"), x, MIN_SIZE_M)?;
            }
        }
        Geometry::Cylinder { radius, length } => {
            size(el, &format!("{what} <cylinder> radius"), *radius, MIN_SIZE_M)?;
            size(el, &format!("{what} <cylinder> length"), *length, MIN_SIZE_M)?;
        }
        Geometry::Capsule { radius, length } => {
            size(el, &format!("{what} <capsule> radius"), *radius, MIN_SIZE_M)?;
            size(el, &format!("{what} <capsule> length"), *length, 0.0)?;
        }
        Geometry::Sphere { radius } => size(el, &format!("{what} <sphere> radius"), *radius, MIN_SIZE_M)?,
        Geometry::Mesh { filename, scale } => {
            if collision {
                return Err(fail(
                    el,
                    format!(
                        "{what} <mesh filename=\"{filename}\">: mesh colliders are not supported \
                         (this build loads no mesh formats; use box, cylinder, capsule or sphere)"
                    ),
                ));
            }
            if filename.trim().is_empty() {
                return Err(fail(el, format!("{what} <mesh> has an empty filename")));
            }
            if let Some(s) = scale {
                for (k, &x) in s.0.iter().enumerate() {
                    if !x.is_finite() || x == 0.0 || x.abs() > 1e3 {
                        return Err(fail(
                            el,
                            format!("{what} <mesh> scale[{k}] = {x} must be finite, non-zero and within ±1000"),
                        ));
                    }
                }
            }
        }
    }
    Ok(())
}

fn check_link(link: &Link) -> Check {
    let el = link_el(&link.name);
    check_inertial(&el, &link.inertial)?;
    for (k, c) in link.collision.iter().enumerate() {
        let what = format!("<collision> {k}");
        check_pose(&el, &format!("{what} <origin>"), &c.origin)?;
        check_geometry(&el, &what, &c.geometry, true)?;
    }
    for (k, v) in link.visual.iter().enumerate() {
        let what = format!("<visual> {k}");
        check_pose(&el, &format!("{what} <origin>"), &v.origin)?;
        check_geometry(&el, &what, &v.geometry, false)?;
        if let Some(c) = v.material.as_ref().and_then(|m| m.color.as_ref()) {
            for (i, &x) in c.rgba.0.iter().enumerate() {
                in_range(&el, &format!("{what} <material><color> rgba[{i}]"), x, 0.0, 1.0, "")?;
            }
        }
    }
    Ok(())
}

fn check_joint(j: &Joint) -> Check {
    let el = joint_el(&j.name);
    check_pose(&el, "<origin>", &j.origin)?;
    let a = j.axis.xyz.0;
    for (k, &x) in a.iter().enumerate() {
        in_range(&el, &format!("<axis> xyz[{k}]"), x, -1e6, 1e6, "")?;
    }
    let moving = !matches!(j.joint_type, JointType::Fixed);
    if moving {
        let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        if n < 1e-6 {
            return Err(fail(&el, format!("<axis> xyz {a:?} has no direction (length {n:e})")));
        }
    }
    if matches!(j.joint_type, JointType::Revolute | JointType::Prismatic) {
        let l = &j.limit;
        let bound = if j.joint_type == JointType::Revolute { MAX_REVOLUTE_LIMIT } else { MAX_COORDINATE_M };
        in_range(&el, "<limit> lower", l.lower, -bound, bound, "")?;
        in_range(&el, "<limit> upper", l.upper, -bound, bound, "")?;
        if l.lower > l.upper {
            return Err(fail(&el, format!("<limit> lower {} is above upper {}", l.lower, l.upper)));
        }
        if l.lower > 0.0 || l.upper < 0.0 {
            return Err(fail(
                &el,
                format!("<limit> [{}, {}] excludes 0, the configuration the hand is built in", l.lower, l.upper),
            ));
        }
    }
    in_range(&el, "<limit> effort", j.limit.effort, 0.0, 1e6, "")?;
    in_range(&el, "<limit> velocity", j.limit.velocity, 0.0, 1e6, "")?;
    if let Some(d) = &j.dynamics {
        in_range(&el, "<dynamics> damping", d.damping, 0.0, 1e6, "")?;
        in_range(&el, "<dynamics> friction", d.friction, 0.0, 1e6, "")?;
    }
    if let Some(c) = &j.calibration {
        for (what, x) in [("rising", c.rising), ("falling", c.falling)] {
            if let Some(x) = x {
                in_range(&el, &format!("<calibration> {what}"), x, -1e6, 1e6, "")?;
            }
        }
    }
    if let Some(m) = &j.mimic {
        for (what, x) in [("multiplier", m.multiplier), ("offset", m.offset)] {
            if let Some(x) = x {
                in_range(&el, &format!("<mimic> {what}"), x, -1e6, 1e6, "")?;
            }
        }
    }
    if let Some(s) = &j.safety_controller {
        for (what, x) in [
            ("soft_lower_limit", s.soft_lower_limit),
            ("soft_upper_limit", s.soft_upper_limit),
            ("k_position", s.k_position),
            ("k_velocity", s.k_velocity),
        ] {
            in_range(&el, &format!("<safety_controller> {what}"), x, -1e6, 1e6, "")?;
        }
    }
    Ok(())
}

/// Unique names; every joint joins two existing, distinct links; every link has at
/// most one parent; exactly one root, from which every link is reached (no cycles).
fn check_tree(robot: &Robot, root_name: &str) -> Check {
    let robot_el = format!("<robot name=\"{}\">", robot.name);
    if robot.links.len() > MAX_LINKS {
        return Err(fail(&robot_el, format!("has {} links; at most {MAX_LINKS} are accepted", robot.links.len())));
    }
    if robot.joints.len() > MAX_JOINTS {
        return Err(fail(&robot_el, format!("has {} joints; at most {MAX_JOINTS} are accepted", robot.joints.len())));
    }
    let mut links: HashMap<&str, usize> = HashMap::new();
    for (i, l) in robot.links.iter().enumerate() {
        if l.name.trim().is_empty() {
            return Err(fail("<link>", "a link needs a non-empty name"));
        }
        if links.insert(l.name.as_str(), i).is_some() {
            return Err(fail(&link_el(&l.name), "the link name is used twice"));
        }
    }
    let mut joint_names = HashSet::new();
    let mut parent_of: HashMap<&str, &str> = HashMap::new();
    let mut children: HashMap<&str, Vec<&str>> = HashMap::new();
    for j in &robot.joints {
        let el = joint_el(&j.name);
        if j.name.trim().is_empty() {
            return Err(fail("<joint>", "a joint needs a non-empty name"));
        }
        if !joint_names.insert(j.name.as_str()) {
            return Err(fail(&el, "the joint name is used twice"));
        }
        for l in [&j.parent.link, &j.child.link] {
            if !links.contains_key(l.as_str()) {
                return Err(fail(&el, format!("refers to the missing link \"{l}\"")));
            }
        }
        if j.parent.link == j.child.link {
            return Err(fail(&el, format!("joins the link \"{}\" to itself", j.parent.link)));
        }
        if let Some(p) = parent_of.insert(j.child.link.as_str(), j.name.as_str()) {
            return Err(fail(
                &el,
                format!("the link \"{}\" already has a parent joint \"{p}\" (a link has at most one)", j.child.link),
            ));
        }
        children.entry(j.parent.link.as_str()).or_default().push(j.child.link.as_str());
    }
    let roots: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).filter(|n| !parent_of.contains_key(n)).collect();
    match roots.as_slice() {
        [] => return Err(fail(&robot_el, "has no root link: the joints form a cycle")),
        [r] if *r != root_name => {
            return Err(fail(&link_el(r), format!("is the root of the tree; the root must be \"{root_name}\"")))
        }
        [_] => {}
        many => {
            return Err(fail(
                &robot_el,
                format!("has {} root links ({}); a tree has exactly one", many.len(), many.join(", ")),
            ))
        }
    }
    let mut seen: HashSet<&str> = HashSet::from([root_name]);
    let mut stack = vec![root_name];
    while let Some(n) = stack.pop() {
        for &c in children.get(n).map(Vec::as_slice).unwrap_or(&[]) {
            if seen.insert(c) {
                stack.push(c);
            }
        }
    }
    if let Some(l) = robot.links.iter().find(|l| !seen.contains(l.name.as_str())) {
        return Err(fail(
            &link_el(&l.name),
            format!("is not reached from the root \"{root_name}\": the joints form a cycle"),
        ));
    }
    Ok(())
}

/// Checks every number and the link/joint tree of a parsed robot whose root must be `root`.
pub fn check_robot(robot: &Robot, root: &str, file: &str) -> Result<(), HandError> {
    let to_err = |f: Fail| HandError::Model { file: file.to_string(), element: f.element, reason: f.reason };
    check_tree(robot, root).map_err(to_err)?;
    for l in &robot.links {
        check_link(l).map_err(to_err)?;
    }
    for j in &robot.joints {
        check_joint(j).map_err(to_err)?;
    }
    Ok(())
}

/// The visual mesh files a robot refers to, with the element naming each
/// (collision meshes are rejected by [`check_robot`]). The caller, which may
/// touch files, checks they exist.
pub fn mesh_files(robot: &Robot) -> Vec<(String, String)> {
    robot
        .links
        .iter()
        .flat_map(|l| {
            l.visual.iter().filter_map(move |v| match &v.geometry {
                Geometry::Mesh { filename, .. } => Some((link_el(&l.name), filename.clone())),
                _ => None,
            })
        })
        .collect()
}

#[cfg(test)]
#[path = "urdf_check_tests.rs"]
mod tests;
