//! User meshes as objects: the example meshes of objects/ load, keep their closed-form volume,
//! render to their analytic silhouette, and are grasped with contacts on their surface (a mesh
//! that stands on a face; one that rocks on a curved bottom is off by its own shift); bad
//! mesh files are exit code 2 naming the file.

use std::path::Path;
use std::process::Command;

use preshape::cue::{Blind, Cue};
use preshape::experiment::episode::{Phase, Pipeline};
use preshape::experiment::inputs::load_scene;
use preshape::haptics::run_grasp;
use preshape::learn::FingerClass;
use preshape::object::{Category, CrossSection, ObjectSpec};
use preshape::render::projection::{coverage_iou, polygon_coverage, silhouette_polygon};
use preshape::render::{RenderParams, Renderer};
use preshape::rng::{stream, Stage};
use preshape::world::GraspWorld;

fn scene_path() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/meshes.toml"))
}

#[test]
fn example_meshes_keep_their_volume_and_render_to_their_silhouette() {
    let scene = load_scene(Some(scene_path()), &[]).unwrap();
    assert_eq!(scene.objects.meshes.len(), 3);
    // The frustum: 50 mm base, 30 mm top, 50 mm high in the file, scaled so that its base
    // diagonal is mesh_size: V = h/3 (A₁ + A₂ + √(A₁A₂)) times the cube of the scale.
    let frustum = &scene.objects.meshes[0];
    assert_eq!(frustum.name, "frustum.obj");
    let s = scene.objects.mesh_size / (0.05 * 2f64.sqrt());
    let volume = 0.05 / 3.0 * (0.05f64.powi(2) + 0.03f64.powi(2) + 0.05 * 0.03) * s.powi(3);
    let spec = ObjectSpec {
        category: Category::Mesh,
        section: CrossSection::Hull(frustum.hull.clone()),
        height: 0.05 * s,
        center: [0.004, -0.003],
        azimuth: 0.7,
        albedo: 0.7,
        density: 600.0,
    };
    assert!((spec.mass() / (600.0 * volume) - 1.0).abs() < 1e-4, "mass {} vs {}", spec.mass(), 600.0 * volume);
    let renderer =
        Renderer::new(&RenderParams { noise_sigma: 0.0, blur_sigma: 0.0, ..RenderParams::default() }).unwrap();
    for seed in 0..9 {
        let o = ObjectSpec::sample_category(&scene.objects, Category::Mesh, &mut stream(seed, 0, Stage::Object));
        let exact = polygon_coverage(&silhouette_polygon(&o, renderer.camera()), 128, 128, 8);
        let iou = coverage_iou(&renderer.silhouette(&o), &exact);
        assert!(iou >= 0.97, "seed {seed}: IoU {iou}");
    }
}

#[test]
fn grasped_meshes_have_their_contacts_on_the_surface() {
    let scene = load_scene(Some(scene_path()), &["hand.sensor_noise=false".to_string()]).unwrap();
    let p = Pipeline::new(&scene, 3).unwrap();
    let (mut grasps, mut flat, mut rocking) = (0, 0, 0);
    for k in 0..12u64 {
        let class = if k % 2 == 0 { FingerClass::Two } else { FingerClass::Three };
        let trial = p.trial(Phase::Train.key(k), Some(Category::Mesh));
        let d = Blind { class }.recommend(&trial.view(), &mut p.rng(trial.key, Stage::Cue));
        let mut w =
            GraspWorld::new(&trial.object, &p.hand, scene.checked_hand(), p.rng(trial.key, Stage::Sensor)).unwrap();
        let out = run_grasp(&mut w, &p.plan(&trial, &d.preshape), scene.checked_controller());
        if out.contacts.len() == out.fingers.count() {
            grasps += 1;
            let g = out.contacts.iter().map(|c| w.surface_distance(c.position)).fold(0.0, f64::max);
            // A mesh standing on a face (frustum, wedge) stays put: its contacts are on its
            // surface as on the prisms. The pebble stands on a curved bottom and rocks under the
            // probes: its earlier readings are then off by the object's own shift.
            let standing = match &trial.object.section {
                CrossSection::Hull(h) => h.iter().filter(|p| p[2] < -trial.object.height / 2.0 + 1e-6).count() >= 3,
                _ => unreachable!("a mesh is a hull"),
            };
            let shift = w.object_shift();
            if standing {
                flat += 1;
                assert!(g <= 0.5e-3, "grasp {k}: a reported contact lies {g} m from a standing mesh's surface");
            } else {
                rocking += 1;
                assert!(g <= shift + 0.5e-3, "grasp {k}: contact {g} m off, more than the shift {shift} m");
            }
        }
    }
    assert!(grasps >= 6 && flat >= 3 && rocking >= 1, "{grasps} complete grasps, {flat} standing, {rocking} rocking");
}

#[test]
fn bad_mesh_files_are_exit_2_naming_the_file() {
    let dir = std::env::temp_dir().join(format!("preshape-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let open_box = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\n";
    std::fs::write(dir.join("open.obj"), open_box).unwrap();
    std::fs::write(dir.join("flat.stl"), [0u8; 90]).unwrap();
    std::fs::write(dir.join("shape.ply"), "ply\n").unwrap();
    for (file, needle) in [
        ("open.obj", "not closed"),
        ("flat.stl", "bytes"),
        ("shape.ply", ".obj or .stl"),
        ("missing.obj", "cannot read"),
    ] {
        let scene = dir.join(format!("{file}.toml"));
        std::fs::write(&scene, format!("name = \"bad\"\n[objects]\nmix = {{ mesh = 1.0 }}\nmesh = [\"{file}\"]\n"))
            .unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_preshape"))
            .args(["render", "--scene", scene.to_str().unwrap(), "--out", dir.join("x.png").to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{file}: {err}");
        assert!(err.contains(file) && err.contains("objects.mesh") && err.contains(needle), "{file}: {err}");
    }
    // A positive mesh weight without files is caught by validation.
    let scene = dir.join("none.toml");
    std::fs::write(&scene, "name = \"bad\"\n[objects]\nmix = { mesh = 1.0 }\n").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_preshape"))
        .args(["scene", "--scene", scene.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("objects.mix.mesh"));
}
