//! The visual learner on the ray tracer's images and the physical hand: after
//! a short on-line training it chooses the finger class by what it sees and
//! beats both blind controllers on the same test objects, also when the reach comes from
//! vision.

use std::process::Command;

#[test]
fn cued_grasps_beat_blind_ones_after_short_online_training() {
    let out = std::env::temp_dir().join(format!("preshape-learn-rendered-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/piater2001.toml");
    let status = Command::new(env!("CARGO_BIN_EXE_preshape"))
        .args(["compare", "--scene", scene, "--train", "150", "--test", "40", "--seed", "21", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let good = |c: &str| s["conditions"][c]["good_rate"].as_f64().unwrap();
    let by = |c: &str, o: &str| s["conditions"][c]["by_object"][o]["good_rate"].as_f64().unwrap();
    assert!(good("cued") >= 0.85, "cued {}", good("cued"));
    assert!(good("cued") > good("haptic2").max(good("haptic3")) + 0.2, "{s}");
    // The class follows the object: good on cubes (two fingers) and on triangles (three).
    assert!(by("cued", "cube") >= 0.8 && by("cued", "triangle") >= 0.8, "{s}");
    let probes = |c: &str| s["conditions"][c]["probes_mean"].as_f64().unwrap();
    assert!(probes("cued") < probes("haptic2").min(probes("haptic3")), "{s}");
    // Reaching from vision instead of the true centre costs little: the grasping point is
    // triangulated within millimetres, and the same pre-shapes stay nearly as good.
    assert!(good("cued_vision_reach") >= good("cued") - 0.1, "{s}");
    let reach = s["conditions"]["cued_vision_reach"]["reach_error_mm_median"].as_f64().unwrap();
    assert!(reach <= 4.0, "median reach error {reach} mm");
    assert!(s["reach"]["accuracy"].as_f64().unwrap() >= 0.9, "{}", s["reach"]);
    let _ = std::fs::remove_dir_all(&out);
}
