//! The hand model: URDF structure, FK/IK over the controller's workspace, malformed files.

use preshape::hand::model::DEFAULT_URDF;
use preshape::hand::{HandError, HandModel, HandParams};
use preshape::object::{Category, CrossSection, ObjectSpec};
use preshape::rng::{stream, Stage};
use preshape::world::GraspWorld;
use rapier3d::geometry::ShapeType;
use rapier3d_urdf::urdf_rs::JointType;

#[test]
fn urdf_loads_with_three_fingers_nine_revolute_joints_and_three_fingertip_spheres() {
    let m = HandModel::default_model();
    assert_eq!(m.fingers.len(), 3);
    assert_eq!(m.robot.joints.iter().filter(|j| j.joint_type == JointType::Revolute).count(), 9);
    // Joint 1 is vertical; joints 2 and 3 are parallel to each other and orthogonal to it.
    for j in &m.robot.joints {
        let a = j.axis.xyz.0;
        if j.name.ends_with("abduction") {
            assert_eq!(a, [0.0, 0.0, 1.0]);
        } else if j.name.contains("flex") {
            assert_eq!(a, [0.0, -1.0, 0.0]);
        }
    }
    let w = cube_world(&m);
    let mut balls = 0;
    for i in 0..3 {
        let co = w.physics.colliders.get(w.tip_collider(i)).unwrap();
        let r = co.shape().as_ball().expect("fingertip collider is a sphere").radius;
        assert!((r - 0.008).abs() < 1e-6);
        balls += 1;
    }
    assert_eq!(balls, 3);
    // Thumb on +x; finger 1 on +y, finger 2 on -y, both on the -x side.
    assert!(m.fingers[0].base[0] > 0.0 && m.fingers[0].base[1].abs() < 1e-9);
    assert!(m.fingers[1].base[1] > 0.0 && m.fingers[2].base[1] < 0.0);
    assert!(m.fingers[1].base[0] < 0.0 && m.fingers[2].base[0] < 0.0);
}

/// The workspace the grasp controller relies on: palm 15–25 mm above objects 38–62 mm tall,
/// contacts at mid-height, radii 5–55 mm, and each finger's azimuth range.
#[test]
fn fk_of_ik_is_exact_over_the_required_workspace() {
    let m = HandModel::default_model();
    let ranges: [(f64, f64); 3] = [(-60.0, 60.0), (50.0, 220.0), (200.0, 280.0)];
    let mut worst: f64 = 0.0;
    let mut count = 0;
    for (i, (a0, a1)) in ranges.iter().enumerate() {
        let f = &m.fingers[i];
        for depth_mm in [34.0, 40.0, 45.0, 50.0, 56.0] {
            for r_mm in [5.0, 15.0, 25.0, 35.0, 45.0, 55.0] {
                let steps = 12;
                for k in 0..=steps {
                    let az = (a0 + (a1 - a0) * k as f64 / steps as f64).to_radians();
                    let t = [r_mm * 1e-3 * az.cos(), r_mm * 1e-3 * az.sin(), -depth_mm * 1e-3];
                    let q =
                        f.ik(t, 0.0).unwrap_or_else(|e| panic!("finger {i} r {r_mm} az {az} depth {depth_mm}: {e}"));
                    assert!(f.within_limits(&q));
                    let p = f.fk(&q);
                    let err = ((p[0] - t[0]).powi(2) + (p[1] - t[1]).powi(2) + (p[2] - t[2]).powi(2)).sqrt();
                    worst = worst.max(err);
                    count += 1;
                }
            }
        }
    }
    assert!(worst < 0.5e-3, "worst FK(IK) error {worst} m over {count} targets");
    assert!(count > 1000);
}

#[test]
fn unreachable_targets_are_reported_not_panicked() {
    let m = HandModel::default_model();
    let f = &m.fingers[1];
    for t in [[0.3, 0.0, -0.04], [f.base[0], f.base[1], -0.002], [0.0, 0.0, f64::INFINITY]] {
        assert!(matches!(f.ik(t, 0.0), Err(preshape::hand::MotionError::Unreachable { finger: 1, .. })));
    }
}

#[test]
fn malformed_urdfs_give_typed_errors_naming_file_and_problem() {
    let e = HandModel::from_urdf_str("<robot name=\"h\"><link name=\"palm\">", "broken.urdf").unwrap_err();
    assert!(matches!(&e, HandError::Xml { file, .. } if file == "broken.urdf"), "{e}");
    assert!(e.to_string().starts_with("broken.urdf: malformed URDF"), "{e}");

    // A missing fingertip link (the joint that should carry it dangles).
    let text = DEFAULT_URDF.replace("<link name=\"f1_tip\">", "<link name=\"f1_tipp\">");
    let e = HandModel::from_urdf_str(&text, "no_tip.urdf").unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, HandError::Model { .. }), "{msg}");
    assert!(msg.contains("no_tip.urdf") && msg.contains("f1_tip_fixed") && msg.contains("f1_tip"), "{msg}");

    // The whole fingertip (link and joint) removed: the finger is incomplete.
    let start = DEFAULT_URDF.find("<link name=\"f2_tip\">").unwrap();
    let end = start + DEFAULT_URDF[start..].find("</link>").unwrap() + "</link>".len();
    let mut text = format!("{}{}", &DEFAULT_URDF[..start], &DEFAULT_URDF[end..]);
    let js = text.find("<joint name=\"f2_tip_fixed\"").unwrap();
    let je = js + text[js..].find("</joint>").unwrap() + "</joint>".len();
    text.replace_range(js..je, "");
    let e = HandModel::from_urdf_str(&text, "cut.urdf").unwrap_err().to_string();
    assert!(e.contains("cut.urdf") && e.contains("<link name=\"f2_tip\">") && e.contains("missing"), "{e}");

    // A wrong joint type changes the revolute count.
    let text =
        DEFAULT_URDF.replace("<joint name=\"f0_flex2\" type=\"revolute\">", "<joint name=\"f0_flex2\" type=\"fixed\">");
    let e = HandModel::from_urdf_str(&text, "fixed.urdf").unwrap_err().to_string();
    assert!(e.contains("8 revolute joints"), "{e}");

    // A file that does not exist.
    let e = preshape::experiment::inputs::load_hand(std::path::Path::new("/nonexistent/dir/hand.urdf")).unwrap_err();
    assert!(matches!(&e, HandError::Io { file, .. } if file.contains("hand.urdf")), "{e}");
}

#[test]
fn the_urdf_file_on_disk_equals_the_embedded_one() {
    let m = preshape::experiment::inputs::load_hand(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/robots/stanford_jpl_hand.urdf"
    )))
    .unwrap();
    assert_eq!(m.fingers, HandModel::default_model().fingers);
}

/// Each phalanx collides as a capsule written in standard URDF: a cylinder over the capsule's
/// segment plus a sphere of the same radius at each end. Read as it is by rapier3d-urdf (one
/// collider per `<collision>`, on the link's body; URDF cylinders lie along z, rapier's along y,
/// which the loader turns) the union of a phalanx's colliders is exactly the capsule: the
/// distance from any point to the nearest of them equals the distance to the capsule. (The
/// simulation gets the capsule itself: `HandModel::physics_robot`, checked below.)
#[test]
fn each_phalanx_collides_as_its_capsule() {
    use rapier3d::math::Vector;
    use rapier3d_urdf::{UrdfLoaderOptions, UrdfRobot};
    // (link, radius, segment ends along the link's z) of the capsules the model had as `<capsule>`.
    let capsules = [("proximal", 0.006f32, -0.044f32, -0.006f32), ("distal", 0.0055, -0.030, -0.005)];
    let (urdf, robot) =
        UrdfRobot::from_str(DEFAULT_URDF, UrdfLoaderOptions::default(), std::path::Path::new(".")).unwrap();
    let mut points = 0;
    for i in 0..3 {
        for (link, r, z0, z1) in capsules {
            let name = format!("f{i}_{link}");
            let l = urdf.links.iter().find(|l| robot.links[l.urdf_link_index].name == name).unwrap();
            assert_eq!(l.colliders.len(), 3, "{name}: a cylinder and two spheres");
            // A grid around the capsule in the link frame, 1 mm apart, and the points on its axis.
            for (x, y, z) in (-12..=12)
                .flat_map(|x| (-12..=12).map(move |y| (x, y)))
                .flat_map(|(x, y)| (-50..=10).map(move |z| (x, y, z)))
                .filter(|&(x, y, _)| (x % 3 == 0 && y % 3 == 0) || (x == 0 && y == 0))
            {
                let p = Vector::new(x as f32, y as f32, z as f32) * 1e-3;
                let on_axis = Vector::new(0.0, 0.0, p.z.clamp(z0, z1));
                let capsule = ((p - on_axis).length() - r).max(0.0);
                let union = l
                    .colliders
                    .iter()
                    .map(|c| c.collider.shape().distance_to_point(c.collider.position(), p, true))
                    .fold(f32::INFINITY, f32::min);
                assert!((union - capsule).abs() < 1e-6, "{name} at {p:?}: colliders {union} m, capsule {capsule} m");
                points += 1;
            }
        }
    }
    assert_eq!(points, 3 * 2 * (9 * 9) * 61);
}

/// The world's phalanges are capsules, one collider each (the fingertips, palm, table and object
/// aside): no cylinder reaches rapier from the shipped hand.
#[test]
fn the_simulated_phalanges_are_one_capsule_each() {
    let m = HandModel::default_model();
    let w = cube_world(&m);
    let kinds: Vec<_> = w.physics.colliders.iter().map(|(_, c)| c.shape().shape_type()).collect();
    let count = |t: ShapeType| kinds.iter().filter(|&&k| k == t).count();
    assert_eq!(count(ShapeType::Capsule), 6, "{kinds:?}");
    assert_eq!(count(ShapeType::Cylinder), 0, "{kinds:?}");
    assert_eq!(count(ShapeType::Ball), 3, "{kinds:?}");
    assert_eq!(kinds.len(), 6 + 3 + 3, "{kinds:?}"); // + palm, table, object
                                                     // Each fingertip is welded to its distal link: that body holds the distal capsule and the ball.
    for i in 0..3 {
        let tip = w.physics.bodies.get(w.tip_body(i)).unwrap();
        let shapes: Vec<_> = tip.colliders().iter().map(|&c| w.physics.colliders[c].shape().shape_type()).collect();
        assert_eq!(shapes, vec![ShapeType::Capsule, ShapeType::Ball], "finger {i}");
    }
}

/// ROS's reference URDF parser (`check_urdf` of Debian's liburdfdom-tools) reads the shipped
/// model without an error. It prints its errors yet exits 0, so its output is what is checked.
#[test]
fn the_shipped_urdf_passes_ros_check_urdf() {
    use std::io::Write;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/stanford_jpl_hand.urdf");
    let out = match std::process::Command::new("check_urdf").arg(path).output() {
        Ok(out) => out,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            // Written to stderr directly, past the test harness's capture: the skip shows in every run.
            let _ = writeln!(
                std::io::stderr(),
                "the_shipped_urdf_passes_ros_check_urdf: skipped: check_urdf not installed \
                 (apt-get install liburdfdom-tools)"
            );
            return;
        }
        Err(e) => panic!("check_urdf did not run: {e}"),
    };
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    let all = format!("{stdout}{stderr}");
    assert!(out.status.success(), "check_urdf exited with {}: {all}", out.status);
    assert!(!all.to_lowercase().contains("error"), "check_urdf reports an error:\n{all}");
    assert!(stdout.contains("Successfully Parsed XML"), "{all}");
    assert!(stdout.contains("root Link: palm has 3 child(ren)"), "{all}");
}

/// The hand of `m` above a 50 mm cube at the origin, default parameters.
fn cube_world(m: &HandModel) -> GraspWorld {
    let cube = ObjectSpec {
        category: Category::Cube,
        section: CrossSection::Polygon(vec![[-0.025, -0.025], [0.025, -0.025], [0.025, 0.025], [-0.025, 0.025]]),
        height: 0.05,
        center: [0.0, 0.0],
        azimuth: 0.0,
        albedo: 0.5,
        density: 600.0,
    };
    GraspWorld::new(&cube, m, &HandParams::default(), stream(1, 0, Stage::Sensor)).unwrap()
}
