//! A finger the pre-shape parks sleeps while the palm is still and wakes when the palm moves
//! or the finger is commanded (`world::parked`, `hand.sleep_parked_fingers`); the grasps are
//! the same bit for bit as with it awake throughout.

mod world_support;
use world_support::preshaped_pair;

use preshape::cue::{Blind, Cue};
use preshape::experiment::episode::{Phase, Pipeline};
use preshape::hand::{Approach, Fingertips, HandParams};
use preshape::haptics::FingerSet;
use preshape::learn::FingerClass;
use preshape::object::Category;
use preshape::rng::Stage;
use preshape::world::GraspWorld;

/// The world after a two-finger pre-shape (thumb and finger 1) and both approaches.
fn two_finger_press(params: HandParams) -> GraspWorld {
    let mut w = preshaped_pair(&params);
    for &i in FingerSet::Pair01.fingers() {
        assert!(matches!(w.approach(i).unwrap(), Approach::Touch(_)), "finger {i} missed the cube");
    }
    w
}

/// Finger 2 falls asleep within the approaches, keeps its pose exactly while asleep, and is
/// woken by the lift, whose palm it then follows: its tip rises with the palm (50 mm).
#[test]
fn the_parked_finger_sleeps_until_the_palm_moves() {
    let mut w = two_finger_press(HandParams::default());
    assert!(w.finger_is_asleep(2), "the parked finger is awake after the approaches");
    assert!(!w.finger_is_asleep(0) && !w.finger_is_asleep(1), "a pressing finger fell asleep");
    let (tip, palm_z) = (w.tip_position(2), w.palm_pose().z);
    for _ in 0..100 {
        w.step();
    }
    assert_eq!(w.tip_position(2), tip, "a sleeping finger moved");
    let lift = w.lift_test(2.0);
    assert!(!w.finger_is_asleep(2), "the lift did not wake the parked finger");
    let (rise, palm_rise) = (w.tip_position(2)[2] - tip[2], w.palm_pose().z - palm_z);
    assert!((palm_rise - 0.05).abs() < 1e-9, "the palm rose {palm_rise} m");
    assert!((rise - palm_rise).abs() < 5e-4, "the parked tip rose {rise} m with the palm's {palm_rise} m");
    assert!(lift.held, "the two-finger grasp of the cube was not held");
}

/// A command wakes a sleeping parked finger, and its joint then follows the new target.
#[test]
fn a_command_wakes_the_parked_finger() {
    let mut w = two_finger_press(HandParams::default());
    assert!(w.finger_is_asleep(2));
    let mut q = w.joint_angles(2);
    q[0] += 0.1;
    w.command(2, q);
    for _ in 0..50 {
        w.step();
    }
    let turned = w.joint_angles(2)[0] - (q[0] - 0.1);
    assert!((turned - 0.1).abs() < 0.01, "the woken finger's abduction turned {turned} rad of 0.1");
}

/// A palm motion wakes the sleeping finger before the step that makes it (here the mount is
/// still pinned: no lift has released it), the finger follows the palm (its tip moves with
/// the palm's 2 mm), and it stays awake once the palm is still again.
#[test]
fn a_palm_motion_wakes_the_parked_finger() {
    let mut w = two_finger_press(HandParams::default());
    assert!(w.finger_is_asleep(2));
    let tip = w.tip_position(2);
    let mut palm = w.palm_pose();
    for _ in 0..20 {
        palm.z += 1e-4;
        w.move_palm(palm);
        w.step();
        assert!(!w.finger_is_asleep(2), "asleep while the palm moves");
    }
    for _ in 0..25 {
        w.step();
    }
    let rise = w.tip_position(2)[2] - tip[2];
    assert!((rise - 0.002).abs() < 2e-4, "the parked tip rose {rise} m with the palm's 2 mm");
    // Woken by the palm, it stays awake (and its mount free) for the rest of the world's life.
    assert!(!w.finger_is_asleep(2), "the finger fell asleep again after the palm moved");
}

/// With the key off nothing sleeps.
#[test]
fn without_the_key_the_parked_finger_stays_awake() {
    let w = two_finger_press(HandParams { sleep_parked_fingers: false, ..HandParams::default() });
    assert!(!w.finger_is_asleep(2));
}

/// Blind two- and three-finger grasps of every original category, with and without the
/// parked finger's sleep: the same μ0, probes, final contacts and lift outcome, bit for bit
/// (the sleeping finger is its own island; nothing it could touch is moved by it).
#[test]
fn grasps_are_the_same_with_the_parked_finger_asleep() {
    let run = |sleep: bool| {
        let scene =
            preshape::experiment::inputs::load_scene(None, &[format!("hand.sleep_parked_fingers={sleep}")]).unwrap();
        let p = Pipeline::new(&scene, 3).unwrap();
        let mut out = Vec::new();
        for cat in [Category::Cube, Category::Triangle, Category::Cylinder] {
            for class in [FingerClass::Two, FingerClass::Three] {
                for i in 0..2 {
                    let trial = p.trial(Phase::Train.key(i), Some(cat));
                    let d = Blind { class }.recommend(&trial.view(), &mut p.rng(trial.key, Stage::Cue));
                    let r = p.grasp(&trial, &d.preshape).unwrap();
                    out.push(format!(
                        "{:?} {:?} {} {} {:?}",
                        r.outcome, r.lift, r.object_shift, r.link_contacts, r.world_steps
                    ));
                }
            }
        }
        out
    };
    let (asleep, awake) = (run(true), run(false));
    for (k, (a, b)) in asleep.iter().zip(&awake).enumerate() {
        assert_eq!(a, b, "grasp {k} differs");
    }
}
