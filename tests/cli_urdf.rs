//! Bad hand models through the real binary: every reproducer of the fuzzing pass
//! (which panicked inside rapier, aborted, or was silently accepted) is made by
//! mutating the shipped URDF and must exit 2 quickly, naming the file, the
//! element and the problem.

use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

const URDF: &str = include_str!("../robots/stanford_jpl_hand.urdf");

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("preshape-urdf-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `preshape grasp` with the URDF text written to `name`; exit code, stderr, time taken.
fn grasp_with(name: &str, text: &str) -> (i32, String, Duration) {
    let path = dir().join(name);
    std::fs::write(&path, text).unwrap();
    let t = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_preshape"))
        .args(["grasp", "--object", "cube", "--fingers", "2", "--quiet", "--urdf"])
        .arg(&path)
        .output()
        .expect("binary runs");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned(), t.elapsed())
}

/// Replaces the first occurrence of `from` (which must exist) by `to`.
fn once(from: &str, to: &str) -> String {
    assert!(URDF.contains(from), "the shipped URDF has no {from:?}");
    URDF.replacen(from, to, 1)
}

fn before_end(extra: &str) -> String {
    URDF.replace("</robot>", &format!("{extra}</robot>"))
}

const LINK: &str =
    r#"<inertial><mass value="0.01"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>"#;

fn extra_link(name: &str, parent: &str) -> String {
    format!(
        r#"<link name="{name}">{LINK}</link><joint name="{name}_joint" type="fixed"><parent link="{parent}"/><child link="{name}"/></joint>"#
    )
}

#[test]
fn every_reproducer_exits_2_naming_file_element_and_problem() {
    let f1_origin = r#"<origin xyz="0 0 -0.050" rpy="0 0 0"/>"#; // f0_flex2's joint origin
    let palm_inertial = r#"<origin xyz="0 0 0.010" rpy="0 0 0"/>
      <mass value="0.3"/>"#;
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "nan_joint_origin",
            once(f1_origin, r#"<origin xyz="0 0 NaN" rpy="0 0 0"/>"#),
            vec!["f0_flex2", "<origin>", "NaN"],
        ),
        ("inf_joint_origin", once(f1_origin, r#"<origin xyz="inf 0 -0.05" rpy="0 0 0"/>"#), vec!["f0_flex2", "inf"]),
        ("huge_joint_origin", once(f1_origin, r#"<origin xyz="0 0 -1e300" rpy="0 0 0"/>"#), vec!["f0_flex2", "-1e300"]),
        ("huge_joint_rpy", once(f1_origin, r#"<origin xyz="0 0 -0.05" rpy="0 1e300 0"/>"#), vec!["f0_flex2", "rpy"]),
        (
            "nan_inertial_origin",
            once(palm_inertial, "<origin xyz=\"NaN 0 0.010\" rpy=\"0 0 0\"/>\n      <mass value=\"0.3\"/>"),
            vec!["<link name=\"palm\">", "<inertial><origin>", "NaN"],
        ),
        (
            "huge_inertial_origin",
            once(palm_inertial, "<origin xyz=\"0 0 1e300\" rpy=\"0 0 0\"/>\n      <mass value=\"0.3\"/>"),
            vec!["palm", "<inertial><origin>", "1e300"],
        ),
        ("izz_zero", once(r#"izz="4.05e-4""#, r#"izz="0""#), vec!["palm", "positive definite"]),
        ("izz_nan", once(r#"izz="4.05e-4""#, r#"izz="NaN""#), vec!["palm", "izz", "NaN"]),
        ("izz_huge", once(r#"izz="4.05e-4""#, r#"izz="1e30""#), vec!["palm", "izz", "1e30"]),
        ("negative_inertia", once(r#"ixx="2.09e-4""#, r#"ixx="-2.09e-4""#), vec!["palm", "positive definite"]),
        ("triangle_inequality", once(r#"izz="4.05e-4""#, r#"izz="9e-4""#), vec!["palm", "triangle inequality"]),
        ("zero_mass", once(r#"<mass value="0.3"/>"#, r#"<mass value="0"/>"#), vec!["palm", "mass"]),
        ("nan_axis", once(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="NaN 0 1"/>"#), vec!["f0_abduction", "<axis>", "NaN"]),
        ("zero_axis", once(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="0 0 0"/>"#), vec!["f0_abduction", "<axis>"]),
        (
            "infinite_limits",
            once(r#"lower="-2.6" upper="2.6""#, r#"lower="-inf" upper="inf""#),
            vec!["f0_abduction", "<limit> lower", "inf"],
        ),
        (
            "limits_exclude_zero",
            once(r#"lower="-2.6" upper="2.6""#, r#"lower="0.5" upper="2.6""#),
            vec!["f0_abduction", "excludes 0"],
        ),
        (
            "inverted_limits",
            once(r#"lower="-2.6" upper="2.6""#, r#"lower="2.6" upper="-2.6""#),
            vec!["f0_abduction", "above upper"],
        ),
        (
            "negative_sphere",
            once(r#"<sphere radius="0.008"/>"#, r#"<sphere radius="-0.008"/>"#),
            vec!["f0_tip", "<sphere> radius", "-0.008"],
        ),
        (
            "nan_box",
            once(r#"<box size="0.09 0.09 0.016"/>"#, r#"<box size="0.09 NaN 0.016"/>"#),
            vec!["palm", "<box> size[1]", "NaN"],
        ),
        (
            "negative_cylinder",
            once(r#"<cylinder radius="0.006" length="0.038"/>"#, r#"<cylinder radius="0.006" length="-1"/>"#),
            vec!["f0_proximal", "<cylinder> length"],
        ),
        (
            // The shipped model is standard URDF (no capsules); rapier3d-urdf reads the extension.
            "negative_capsule",
            once(r#"<cylinder radius="0.006" length="0.038"/>"#, r#"<capsule radius="0.006" length="-1"/>"#),
            vec!["f0_proximal", "<capsule> length"],
        ),
        (
            "two_parents",
            before_end(
                r#"<joint name="extra" type="fixed"><parent link="f0_proximal"/><child link="f0_tip"/></joint>"#,
            ),
            vec!["<joint name=\"extra\">", "f0_tip", "parent"],
        ),
        (
            "cycle",
            before_end(&format!(
                r#"<link name="a">{LINK}</link><link name="b">{LINK}</link><joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint><joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint>"#
            )),
            vec!["cycle"],
        ),
        ("second_root_link", before_end(&format!(r#"<link name="loose">{LINK}</link>"#)), vec!["root", "loose"]),
        (
            "duplicate_link",
            before_end(&format!(r#"<link name="palm">{LINK}</link>"#)),
            vec!["<link name=\"palm\">", "twice"],
        ),
        (
            "duplicate_joint",
            before_end(&extra_link("x", "palm").replace("x_joint", "f0_abduction")),
            vec!["<joint name=\"f0_abduction\">", "twice"],
        ),
        (
            "self_joint",
            before_end(r#"<joint name="me" type="fixed"><parent link="palm"/><child link="palm"/></joint>"#),
            vec!["<joint name=\"me\">", "itself"],
        ),
        (
            "missing_mesh",
            once(
                r#"<geometry><sphere radius="0.008"/></geometry>
    </collision>"#,
                r#"<geometry><sphere radius="0.008"/></geometry>
    </collision>
    <visual><geometry><mesh filename="meshes/not_there.stl"/></geometry></visual>"#,
            ),
            vec!["f0_tip", "not_there.stl", "does not exist"],
        ),
        (
            "mesh_collider",
            once(r#"<box size="0.09 0.09 0.016"/>"#, r#"<mesh filename="palm.stl"/>"#),
            vec!["palm", "mesh colliders are not supported"],
        ),
        ("two_robot_roots", format!("{URDF}\n<robot name=\"second\"/>\n"), vec!["second root"]),
        ("doctype", format!("<!DOCTYPE robot [<!ENTITY e \"x\">]>\n{URDF}"), vec!["DOCTYPE"]),
        (
            "deep_nesting",
            before_end(&format!("{}{}", "<a>".repeat(30_000), "</a>".repeat(30_000))),
            vec!["nested deeper than 16"],
        ),
        (
            "five_thousand_links",
            before_end(&(0..5000).map(|i| format!(r#"<link name="x{i}"/>"#)).collect::<String>()),
            vec!["more than 4000 XML elements"],
        ),
        (
            "a_hundred_links",
            before_end(&(0..100).map(|i| extra_link(&format!("x{i}"), "palm")).collect::<String>()),
            vec!["links; at most 64"],
        ),
        ("too_large", before_end(&format!("<!-- {} -->", "x".repeat(1 << 20))), vec!["larger than 1048576 bytes"]),
        ("no_robot", "<!-- nothing -->".into(), vec!["no <robot>"]),
    ];
    for (name, text, needles) in cases {
        let file = format!("{name}.urdf");
        let (code, err, took) = grasp_with(&file, &text);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains(&file), "{name}: message does not name the file: {err}");
        for n in needles {
            assert!(err.contains(n), "{name}: message lacks {n:?}: {err}");
        }
        assert!(!err.contains("panicked"), "{name}: {err}");
        assert!(took < Duration::from_secs(10), "{name} took {took:?}");
    }
}

#[test]
fn the_shipped_model_and_a_harmless_extra_link_are_accepted() {
    let (code, err, _) = grasp_with("shipped.urdf", URDF);
    assert_eq!(code, 0, "{err}");
    // A sensor frame fixed to the palm, and a visual mesh that exists beside the URDF.
    std::fs::write(dir().join("palm_visual.stl"), "solid x\nendsolid x\n").unwrap();
    let text = before_end(&extra_link("camera_frame", "palm")).replacen(
        r#"<geometry><box size="0.09 0.09 0.016"/></geometry>
    </collision>"#,
        r#"<geometry><box size="0.09 0.09 0.016"/></geometry>
    </collision>
    <visual><geometry><mesh filename="palm_visual.stl"/></geometry></visual>"#,
        1,
    );
    let (code, err, _) = grasp_with("extra.urdf", &text);
    assert_eq!(code, 0, "{err}");
}
