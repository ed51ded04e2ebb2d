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
use preshape::world::table::TABLE_FRICTION;

fn scene() -> preshape::scene::ValidScene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/novel.toml");
    preshape::experiment::inputs::load_scene(Some(&path), &[]).unwrap()
}

/// (largest lift-test penetration, largest object shift, grasps lifted, grasps whose shift
/// was judged), in metres, over `n` blind grasps of each polygon category with each finger
/// class. The shift is judged only on objects that friction holds on the table against the
/// touch force: a lighter one slides before a guarded approach can sense it (the touch force
/// is a threshold, `hand.touch_force`), so a fingertip may push it by design, whatever the
/// collider; at 0.12 N that is a prism under about 24 g.
fn worst_of(seed: u64, n: u64) -> (f64, f64, usize, usize) {
    let scene = scene();
    let p = Pipeline::new(&scene, seed).unwrap();
    let (mut pen, mut shift, mut lifted, mut judged) = (0.0f64, 0.0f64, 0, 0);
    for cat in [Category::Polygon, Category::Irregular] {
        for class in [FingerClass::Two, FingerClass::Three] {
            for i in 0..n {
                let trial = p.trial(Phase::Train.key(i), Some(cat));
                let d = Blind { class }.recommend(&trial.view(), &mut p.rng(trial.key, Stage::Cue));
                let r = p.grasp(&trial, &d.preshape).unwrap();
                if TABLE_FRICTION * trial.object.mass() * 9.81 > scene.hand.touch_force {
                    shift = shift.max(r.object_shift);
                    judged += 1;
                }
                if let Some(l) = &r.lift {
                    pen = pen.max(l.penetration);
                    lifted += 1;
                }
            }
        }
    }
    (pen, shift, lifted, judged)
}

/// 40 grasps (regular and random polygons, two and three fingers): every lift-test
/// penetration stays under 0.2 mm (measured 0.07 mm at most over the 1,800 polygon grasps of
/// three `--ceiling` runs, against up to 20 mm before) and no object moves more than 5 mm
/// (before, about one grasp in ten).
#[test]
fn polygon_grasps_neither_sink_nor_shove() {
    let (pen, shift, lifted, judged) = worst_of(7, 10);
    assert!(lifted >= 20, "only {lifted} of 40 grasps reached the lift");
    assert!(judged >= 30, "only {judged} of 40 objects are heavy enough to judge their shift");
    assert!(pen < 2e-4, "a fingertip sank {:.2} mm into a polygon", pen * 1e3);
    assert!(shift < 5e-3, "a grasp shoved a polygon by {:.1} mm", shift * 1e3);
}
