//! The reach cue (Saxena et al. 2006): oblique views render to their analytic outline, the
//! classifier learns grasping-point patches from synthetic views, training is deterministic
//! whatever the thread count, `cued_vision_reach` decides from images alone, and the command
//! line trains, saves, reuses and refuses classifier files.

use std::path::PathBuf;
use std::process::Command;

use preshape::experiment::episode::{Phase, Pipeline};
use preshape::experiment::online::new_cue;
use preshape::experiment::reach::{camera_rig, decide_from_images, train_reach, trial_views, vision_reach_record};
use preshape::experiment::Silent;
use preshape::geometry::convex_hull_2d;
use preshape::object::{Category, ObjectSpec};
use preshape::render::projection::{coverage_iou, polygon_coverage};
use preshape::rng::{stream, Stage};
use preshape::scene::{self, ValidScene};

fn scene_with(sets: &[&str]) -> ValidScene {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    scene::load_str(scene::DEFAULT_SCENE, scene::DEFAULT_SCENE_NAME, &sets).unwrap()
}

/// Every oblique camera's ray-hit silhouette of a prism matches the convex hull of its
/// projected corners (the outline of a convex body seen by a pinhole).
#[test]
fn oblique_views_render_to_the_projected_outline() {
    let s = scene_with(&[]);
    let p = Pipeline::new(&s, 1).unwrap();
    let rig = camera_rig(&p);
    assert_eq!(rig.len(), 4);
    for (k, cat) in [Category::Cube, Category::Triangle, Category::Cylinder].into_iter().enumerate() {
        let object = ObjectSpec::sample_category(&s.objects, cat, &mut stream(3, k as u64, Stage::Object));
        for cam in &rig.nominal[1..] {
            let pts: Vec<[f64; 2]> = object.world_corners(256).into_iter().filter_map(|q| cam.project(q)).collect();
            let analytic = polygon_coverage(&convex_hull_2d(&pts), cam.width, cam.height, 8);
            let traced = p.renderer.silhouette_posed(&object, cam);
            let iou = coverage_iou(&traced, &analytic);
            assert!(iou >= 0.97, "{cat:?}: IoU {iou}");
        }
    }
}

/// A small training set already classifies held-out patches well and places the grasping
/// point within millimetres; the same scene and seed give the same classifier bit for bit
/// on one thread and on two.
#[test]
fn a_classifier_trained_on_synthetic_views_finds_the_grasping_point_deterministically() {
    let s = scene_with(&["reach.train_objects=60", "reach.check_objects=30"]);
    let p = Pipeline::new(&s, 4).unwrap();
    let train = |threads| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| train_reach(&p, &Silent).unwrap())
    };
    let (one, report) = train(1);
    let (two, report2) = train(2);
    assert_eq!(serde_json::to_string(&one.classifier).unwrap(), serde_json::to_string(&two.classifier).unwrap());
    assert_eq!(report.accuracy, report2.accuracy);
    assert!(report.fit.converged, "{report:?}");
    assert!(report.accuracy >= 0.88, "balanced accuracy {}", report.accuracy);
    assert!(report.reach_error_mm_median <= 4.0, "median reach error {} mm", report.reach_error_mm_median);
    assert!(report.horizontal_error_mm_median <= 2.5, "{report:?}");
}

/// `cued_vision_reach` decides from the images alone: scrambling the trial's ground truth
/// changes nothing in its record, and the hand goes where the triangulation says.
#[test]
fn vision_reach_reads_no_ground_truth() {
    let s = scene_with(&["reach.train_objects=30", "reach.check_objects=5"]);
    let p = Pipeline::new(&s, 2).unwrap();
    let (reach, _) = train_reach(&p, &Silent).unwrap();
    let cue = new_cue(&p).unwrap();
    let trial = p.trial(Phase::Test.key(0), None);
    let mut blind = trial.clone();
    blind.truth.category = Category::Cylinder;
    blind.truth.face_normals = vec![[f64::NAN, f64::NAN]; 7];
    blind.truth.vertices.clear();
    let strip = |mut r: preshape::experiment::EpisodeRecord| {
        r.timing_ms = Default::default();
        serde_json::to_string(&r).unwrap()
    };
    let a = vision_reach_record(&p, &cue, &reach, 0, &trial).unwrap();
    let b = vision_reach_record(&p, &cue, &reach, 0, &blind).unwrap();
    assert_eq!(strip(a.clone()), strip(b));
    // The record's point is the images' estimate, not the truth.
    let views = trial_views(&p, &reach.rig, &trial);
    let (_, estimate) = decide_from_images(&cue, &reach, &trial.image, &views.oblique, &mut stream(0, 0, Stage::Cue));
    let got = a.reach.unwrap();
    assert_eq!(got.point_mm, estimate.point.map(|v| v * 1e3));
    assert!(got.error_mm > 0.0 && got.error_mm < 15.0, "{got:?}");
    assert_eq!(got.detections.len(), 4);
}

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_preshape"))
}

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("preshape-reach-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn train_reach_saves_a_classifier_that_compare_reuses_and_bad_files_are_refused() {
    let dir = out_dir("cli");
    let small = ["--set", "reach.train_objects=12", "--set", "reach.check_objects=4", "--quiet"];
    let out = bin().args(["train-reach", "--seed", "3", "--out"]).arg(&dir).args(small).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(report["accuracy"].as_f64().unwrap() > 0.5, "{report}");
    for f in ["reach_model.json", "reach_report.json", "reach_maps.png"] {
        assert!(dir.join(f).is_file(), "missing {f}");
    }
    let model = dir.join("reach_model.json");
    let cmp = dir.join("compare");
    let out = bin()
        .args(["compare", "--train", "3", "--test", "2", "--quiet", "--reach-model"])
        .arg(&model)
        .arg("--out")
        .arg(&cmp)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(cmp.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["conditions"]["cued_vision_reach"]["n"], 2);
    assert!(summary["conditions"]["cued_vision_reach"]["reach_error_mm_median"].as_f64().is_some());
    assert!(!cmp.join("reach_model.json").exists(), "a given classifier is not trained again");
    // A classifier of other features, a damaged file and a missing one: exit 2, naming the file.
    let broken = dir.join("broken.json");
    std::fs::write(&broken, "{\"format\": \"preshape grasp-point classifier 1\", \"scene\": 3}").unwrap();
    for (file, sets) in
        [(&model, vec!["--set", "reach.patch_px=4"]), (&broken, vec![]), (&dir.join("none.json"), vec![])]
    {
        let out = bin()
            .args(["compare", "--train", "1", "--test", "1", "--quiet", "--reach-model"])
            .arg(file)
            .args(&sets)
            .arg("--out")
            .arg(dir.join("refused"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(file.file_name().unwrap().to_str().unwrap()), "{err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Trained at the scene's light, the classifier can take a shadow for the object once the
/// light moves; trained on views under varied light (`reach.train_varied_fraction`), it
/// places the point better under the moved light.
#[test]
fn training_under_varied_light_helps_under_a_changed_light() {
    let base = ["reach.train_objects=150", "reach.check_objects=1"];
    let fixed = scene_with(&base);
    let varied = scene_with(&[base[0], base[1], "reach.train_varied_fraction=1"]);
    let shifted =
        scene_with(&["render.light_azimuth_deg=120", "render.light_elevation_deg=35", "render.noise_sigma=0.05"]);
    let test = Pipeline::new(&shifted, 6).unwrap();
    let p90 = |s: &ValidScene| {
        let (reach, _) = train_reach(&Pipeline::new(s, 6).unwrap(), &Silent).unwrap();
        let reach = preshape::reach::VisionReach::new(reach.classifier, camera_rig(&test), &test.scene.reach);
        preshape::experiment::reach::evaluate_reach(&test, &reach, 60).unwrap().reach_error_mm_p90
    };
    let (without, with) = (p90(&fixed), p90(&varied));
    // Measured: about 8 mm varied against about 89 mm fixed.
    assert!(
        with < 0.5 * without && with < 15.0,
        "p90 reach error under the moved light: {with} mm varied, {without} mm fixed"
    );
}
