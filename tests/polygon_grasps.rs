//! Whole grasps of the novel scene's polygon prisms stay physical: no fingertip sinks into
//! the object and the probing does not shove it across the table. Before the objects'
//! colliders had exact point queries (`object::exact_hull`), parry's GJK projection called
//! fingertip centres millimetres outside some prisms inside, and 8–12 % of polygon grasps
//! moved the object by more than 5 mm, with lift-test penetrations up to 20 mm.

use preshape::cue::{Blind, Cue};
use preshape::experiment::episode::{Phase, Pipeline};
use preshape::learn::FingerClass;
use preshape::object::Category;
use preshape::rng::Stage;

fn scene() -> preshape::scene::ValidScene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/novel.toml");
    preshape::experiment::inputs::load_scene(Some(&path), &[]).unwrap()
}

/// (largest lift-test penetration, largest object shift, grasps lifted), in metres, over
/// `n` blind grasps of each polygon category with each finger class.
fn worst_of(seed: u64, n: u64) -> (f64, f64, usize) {
    let scene = scene();
    let p = Pipeline::new(&scene, seed).unwrap();
    let (mut pen, mut shift, mut lifted) = (0.0f64, 0.0f64, 0);
    for cat in [Category::Polygon, Category::Irregular] {
        for class in [FingerClass::Two, FingerClass::Three] {
            for i in 0..n {
                let trial = p.trial(Phase::Train.key(i), Some(cat));
                let d = Blind { class }.recommend(&trial.view(), &mut p.rng(trial.key, Stage::Cue));
                let r = p.grasp(&trial, &d.preshape).unwrap();
                shift = shift.max(r.object_shift);
                if let Some(l) = &r.lift {
                    pen = pen.max(l.penetration);
                    lifted += 1;
                }
            }
        }
    }
    (pen, shift, lifted)
}

/// 40 grasps (regular and random polygons, two and three fingers): every lift-test
/// penetration stays under 0.2 mm (measured 0.07 mm at most over the 1,800 polygon grasps of
/// three `--ceiling` runs, against up to 20 mm before) and no object moves more than 5 mm
/// (before, about one grasp in ten).
#[test]
fn polygon_grasps_neither_sink_nor_shove() {
    let (pen, shift, lifted) = worst_of(7, 10);
    assert!(lifted >= 20, "only {lifted} of 40 grasps reached the lift");
    assert!(pen < 2e-4, "a fingertip sank {:.2} mm into a polygon", pen * 1e3);
    assert!(shift < 5e-3, "a grasp shoved a polygon by {:.1} mm", shift * 1e3);
}
