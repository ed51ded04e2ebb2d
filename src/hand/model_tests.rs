//! Unit tests of `hand::model` (a file of their own to keep `model.rs` short).

use super::*;

#[test]
fn embedded_model_loads_with_three_fingers() {
    let m = HandModel::default_model();
    assert_eq!(m.robot.joints.iter().filter(|j| j.joint_type == JointType::Revolute).count(), 9);
    assert!((m.tip_radius - 0.008).abs() < 1e-12);
    assert!((m.fingers[0].proximal - 0.05).abs() < 1e-12);
    assert!((m.fingers[1].base[1] - 0.015 * (120f64).to_radians().sin()).abs() < 1e-6);
}

fn collision(xyz: [f64; 3], rpy: [f64; 3], geometry: Geometry) -> urdf_rs::Collision {
    urdf_rs::Collision {
        name: None,
        origin: urdf_rs::Pose { xyz: urdf_rs::Vec3(xyz), rpy: urdf_rs::Vec3(rpy) },
        geometry,
    }
}

#[test]
fn a_cylinder_with_spheres_on_its_axis_ends_becomes_a_capsule() {
    let (cyl, ball) = (Geometry::Cylinder { radius: 0.01, length: 0.04 }, Geometry::Sphere { radius: 0.01 });
    let box_ = Geometry::Box { size: urdf_rs::Vec3([0.01; 3]) };
    // Along x (pitch 90 deg turns z onto x), the spheres listed before the cylinder, a box kept.
    let turn = [0.0, std::f64::consts::FRAC_PI_2, 0.0];
    let mut c = vec![
        collision([0.03, 0.0, 0.1], [0.0; 3], ball.clone()),
        collision([0.0, 0.0, 0.5], [0.0; 3], box_.clone()),
        collision([-0.01, 0.0, 0.1], [0.0; 3], ball.clone()),
        collision([0.01, 0.0, 0.1], turn, cyl.clone()),
    ];
    merge_capsules(&mut c);
    assert_eq!(c.len(), 2, "{c:?}");
    assert!(matches!(c[0].geometry, Geometry::Box { .. }));
    assert!(matches!(c[1].geometry, Geometry::Capsule { radius, length } if radius == 0.01 && length == 0.04));
    assert_eq!(c[1].origin.rpy.0, turn);
    // A sphere off the axis end, or of another radius: nothing is merged.
    for odd in [
        collision([0.0, 0.0, 0.0205], [0.0; 3], ball.clone()),
        collision([0.0, 0.0, 0.02], [0.0; 3], Geometry::Sphere { radius: 0.011 }),
    ] {
        let mut c =
            vec![collision([0.0; 3], [0.0; 3], cyl.clone()), collision([0.0, 0.0, -0.02], [0.0; 3], ball.clone()), odd];
        merge_capsules(&mut c);
        assert_eq!(c.len(), 3);
        assert!(matches!(c[0].geometry, Geometry::Cylinder { .. }));
    }
}

#[test]
fn the_shipped_phalanges_reach_the_physics_as_capsules() {
    let m = HandModel::default_model();
    let physics = m.physics_robot();
    for (link, shipped) in physics.links.iter().zip(&m.robot.links) {
        let expected = match link.name.rsplit('_').next() {
            Some("proximal") => Some((0.006, 0.038, -0.025)),
            Some("distal") => Some((0.0055, 0.025, -0.0175)),
            _ => None,
        };
        match expected {
            Some((r, l, z)) => {
                assert_eq!(shipped.collision.len(), 3, "{}", link.name);
                assert_eq!(link.collision.len(), 1, "{}", link.name);
                let c = &link.collision[0];
                assert!(
                    matches!(c.geometry, Geometry::Capsule { radius, length } if radius == r && length == l),
                    "{}: {:?}",
                    link.name,
                    c.geometry
                );
                assert_eq!(c.origin.xyz.0, [0.0, 0.0, z]);
            }
            None => assert_eq!(link.collision.len(), shipped.collision.len(), "{}", link.name),
        }
    }
}

#[test]
fn bad_inputs_give_typed_errors() {
    let e = HandModel::from_urdf_str("<robot name=\"x\"><link name=", "bad.urdf").unwrap_err();
    assert!(matches!(e, HandError::Xml { ref file, .. } if file == "bad.urdf"), "{e}");
    let no_tip = DEFAULT_URDF.replace("<link name=\"f2_tip\">", "<link name=\"f2_tap\">");
    let e = HandModel::from_urdf_str(&no_tip, "no_tip.urdf").unwrap_err();
    assert!(e.to_string().contains("no_tip.urdf") && e.to_string().contains("f2_tip"), "{e}");
}
