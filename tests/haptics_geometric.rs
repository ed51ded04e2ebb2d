//! The haptic controller on the idealised geometric hand: the papers' structure
//! (Piater ch. 6, Fig. 9) and the recorded end of every failure.
//!
//! Objects are drawn from `ObjectParams::default()`; the grasp centre is the
//! object's centre plus a uniform ±4 mm placement error; the initial azimuth
//! is uniform. good = μ0 < 0.35 (`metrics.good_mu0`).

use preshape::hand::{Approach, FingerId, Fingertips, MotionError, Placement, SensedContact};
use preshape::haptics::{
    run_grasp, ControllerParams, FingerSet, GeometricHand, GeometricHandParams, GraspPlan, HapticOutcome, HapticStatus,
};
use preshape::object::{Category, ObjectParams, ObjectSpec};
use preshape::rng::{stream, Stage};
use rand::RngExt;

mod haptics_support;
use haptics_support::blind_plan;

const GOOD: f64 = 0.35;

/// One blind grasp of episode `ep`'s object with `set`.
fn grasp(seed: u64, ep: u64, set: FingerSet) -> (Category, HapticOutcome) {
    let spec = ObjectSpec::sample(&ObjectParams::default(), &mut stream(seed, ep, Stage::Object));
    let plan = blind_plan(&spec, set, seed, ep);
    let mut hand = GeometricHand::new(&spec, GeometricHandParams::default()).unwrap();
    (spec.category, run_grasp(&mut hand, &plan, &ControllerParams::default()))
}

fn good_rate(outs: &[(Category, HapticOutcome)], cat: Category) -> f64 {
    let sel: Vec<_> = outs.iter().filter(|(c, _)| *c == cat).collect();
    sel.iter().filter(|(_, o)| o.mu0.is_some_and(|m| m < GOOD)).count() as f64 / sel.len() as f64
}

#[test]
fn two_fingers_suit_cubes_three_fingers_suit_triangles_cylinders_suit_both() {
    for seed in [1u64, 2, 3] {
        let two: Vec<_> = (0..240).map(|ep| grasp(seed, ep, FingerSet::Pair01)).collect();
        let three: Vec<_> = (0..240).map(|ep| grasp(seed, ep, FingerSet::Triple)).collect();
        for (c, o) in two.iter().chain(&three) {
            assert!(o.status.completed(), "seed {seed} {c}: {:?}", o.status);
            assert!(o.probes >= 1 && o.probes <= 30 && o.trace.len() as u32 <= o.probes);
        }
        let rates = [
            good_rate(&two, Category::Cube),
            good_rate(&two, Category::Triangle),
            good_rate(&two, Category::Cylinder),
            good_rate(&three, Category::Cube),
            good_rate(&three, Category::Triangle),
            good_rate(&three, Category::Cylinder),
        ];
        let msg = format!("seed {seed}: 2f cube/tri/cyl, 3f cube/tri/cyl good rates {rates:.2?}");
        assert!(rates[0] >= 0.7 && rates[1] <= 0.3 && rates[2] >= 0.7, "{msg}");
        assert!(rates[3] <= 0.3 && rates[4] >= 0.7 && rates[5] >= 0.7, "{msg}");
    }
}

/// μ0 histogram (bins of 0.05 up to 1, then ≥ 1 and ∞ together) of cubes and triangles.
fn histogram(outs: &[(Category, HapticOutcome)]) -> [usize; 21] {
    let mut h = [0; 21];
    for (_, o) in outs.iter().filter(|(c, _)| *c != Category::Cylinder) {
        let m = o.mu0.unwrap_or(f64::INFINITY);
        h[((m / 0.05) as usize).min(20)] += 1;
    }
    h
}

#[test]
fn mu0_histograms_are_bimodal_near_0_2_and_0_6() {
    for seed in [11u64, 12, 13] {
        for set in [FingerSet::Pair01, FingerSet::Triple] {
            let outs: Vec<_> = (0..120).map(|ep| grasp(seed, ep, set)).collect();
            let h = histogram(&outs);
            let total: usize = h.iter().sum();
            let low: usize = h[0..5].iter().sum(); // [0, 0.25)
            let gap: usize = h[5..9].iter().sum(); // [0.25, 0.45)
            let high: usize = h[9..16].iter().sum(); // [0.45, 0.8)
            let msg = format!("seed {seed} {set:?}: histogram {h:?}");
            // Two populated modes, one at 0–0.25 and one at 0.45–0.8, with a valley between.
            assert!(low as f64 >= 0.25 * total as f64 && high as f64 >= 0.25 * total as f64, "{msg}");
            assert!((gap as f64) < 0.05 * total as f64, "{msg}");
            let peak_low = *h[0..5].iter().max().unwrap();
            let peak_high = *h[9..16].iter().max().unwrap();
            let valley = *h[5..9].iter().max().unwrap();
            assert!(valley * 4 < peak_low.min(peak_high), "{msg}");
        }
    }
}

#[test]
fn initial_and_final_azimuths_are_recorded() {
    let (_, o) = grasp(5, 0, FingerSet::Triple);
    assert!((0.0..std::f64::consts::TAU).contains(&o.initial_azimuth));
    let th = o.final_azimuth.expect("a completed grasp has θ_H");
    assert!((0.0..std::f64::consts::TAU).contains(&th));
    assert_eq!(o.contacts.len(), 3);
    assert_eq!(o.trace[0].probe, 1);
    assert_eq!(o.trace.last().unwrap().epsilon, o.epsilon.unwrap());
}

#[test]
fn same_seed_same_outcome() {
    let a: Vec<_> = (0..20).map(|ep| grasp(9, ep, FingerSet::Pair01).1).collect();
    let b: Vec<_> = (0..20).map(|ep| grasp(9, ep, FingerSet::Pair01).1).collect();
    assert_eq!(a, b);
}

/// A scripted hand for the failure paths.
struct Scripted {
    miss_approach: Option<FingerId>,
    lose_after_probes: Option<u32>,
    probe_error: bool,
    bad_normal: bool,
    probes: u32,
    x: [f64; 3],
}

impl Scripted {
    fn new() -> Self {
        Self {
            miss_approach: None,
            lose_after_probes: None,
            probe_error: false,
            bad_normal: false,
            probes: 0,
            x: [0.0; 3],
        }
    }

    fn contact(&self, f: FingerId) -> SensedContact {
        // Two contacts on parallel faces with a lateral offset that shrinks as the thumb moves.
        let (pos, n) = if f == 0 {
            ([-0.025, self.x[0], 0.025], [1.0, 0.0, 0.0])
        } else {
            ([0.025, 0.01, 0.025], [-1.0, 0.0, 0.0])
        };
        let n = if self.bad_normal { [0.0, 0.0, 0.0] } else { n };
        SensedContact { finger: f, position: pos, normal: n, force: 0.2 }
    }
}

impl Fingertips for Scripted {
    fn preshape(&mut self, _c: [f64; 2], _z: f64, _r: f64, p: &[Placement]) -> Result<(), MotionError> {
        if p.iter().any(|p| p.finger > 2) {
            return Err(MotionError::NotPreshaped(9));
        }
        Ok(())
    }
    fn approach(&mut self, f: FingerId) -> Result<Approach, MotionError> {
        if self.miss_approach == Some(f) || self.lose_after_probes.is_some_and(|n| self.probes >= n) {
            return Ok(Approach::Miss { travel: 0.07 });
        }
        Ok(Approach::Touch(self.contact(f)))
    }
    fn probe(&mut self, f: FingerId, d: [f64; 3]) -> Result<Approach, MotionError> {
        self.probes += 1;
        if self.probe_error {
            return Err(MotionError::Unreachable { finger: f, why: "scripted".into() });
        }
        if f == 0 {
            self.x[0] += d[1];
        }
        self.approach(f)
    }
    fn sense(&mut self, f: FingerId) -> Option<SensedContact> {
        if self.lose_after_probes.is_some_and(|n| self.probes >= n) {
            None
        } else {
            Some(self.contact(f))
        }
    }
}

fn plan() -> GraspPlan {
    GraspPlan { center: [0.0, 0.0], contact_height: 0.025, open_radius: 0.07, fingers: FingerSet::Pair01, azimuth: 0.0 }
}

#[test]
fn every_failure_ends_with_a_recorded_status() {
    let p = ControllerParams::default();
    let mut h = Scripted { miss_approach: Some(1), ..Scripted::new() };
    let o = run_grasp(&mut h, &plan(), &p);
    assert_eq!(o.status, HapticStatus::ApproachMissed { finger: 1 });
    assert!(!o.converged && o.mu0.is_none() && o.probes == 0);

    let mut h = Scripted { lose_after_probes: Some(1), ..Scripted::new() };
    let o = run_grasp(&mut h, &plan(), &p);
    assert!(matches!(o.status, HapticStatus::ContactLost { .. }), "{:?}", o.status);

    let mut h = Scripted { probe_error: true, ..Scripted::new() };
    let o = run_grasp(&mut h, &plan(), &p);
    assert!(matches!(o.status, HapticStatus::MotionFailed { finger: 0, .. }), "{:?}", o.status);

    let mut h = Scripted { bad_normal: true, ..Scripted::new() };
    let o = run_grasp(&mut h, &plan(), &p);
    assert!(matches!(o.status, HapticStatus::BadContacts { .. }), "{:?}", o.status);

    let o = run_grasp(&mut Scripted::new(), &GraspPlan { open_radius: f64::NAN, ..plan() }, &p);
    assert!(matches!(o.status, HapticStatus::InvalidInput { .. }));
    let o = run_grasp(&mut Scripted::new(), &plan(), &ControllerParams { d_min: -1.0, ..p.clone() });
    assert!(matches!(o.status, HapticStatus::InvalidInput { .. }));

    // The scripted hand converges: the thumb slides to cancel the 10 mm offset.
    let o = run_grasp(&mut Scripted::new(), &plan(), &p);
    assert!(o.converged, "{:?}", o.status);
    assert!(o.mu0.unwrap() < 0.05, "{o:?}");
}

#[test]
fn a_grasp_centre_off_the_object_is_a_recorded_miss() {
    let spec = ObjectSpec::sample_category(&ObjectParams::default(), Category::Cube, &mut stream(3, 0, Stage::Object));
    let mut hand = GeometricHand::new(&spec, GeometricHandParams::default()).unwrap();
    let far = GraspPlan { center: [spec.center[0] + 0.2, spec.center[1]], contact_height: 0.02, ..plan() };
    let o = run_grasp(&mut hand, &far, &ControllerParams::default());
    assert!(matches!(o.status, HapticStatus::ApproachMissed { .. }), "{:?}", o.status);
    // Above the object: every approach misses too.
    let above = GraspPlan { center: spec.center, contact_height: spec.height + 0.01, ..plan() };
    let o = run_grasp(&mut hand, &above, &ControllerParams::default());
    assert!(matches!(o.status, HapticStatus::ApproachMissed { finger: 0 }), "{:?}", o.status);
    // A pre-shape inside the object is refused by the hand and recorded.
    let inside = GraspPlan { center: spec.center, open_radius: 0.005, ..plan() };
    let o = run_grasp(&mut hand, &inside, &ControllerParams::default());
    assert!(matches!(o.status, HapticStatus::PreshapeFailed { .. }), "{:?}", o.status);
}

/// On an antipodal pair of parallel faces μ0 = δ/w, and the contact line makes
/// the angle atan(δ/w) with the face normal: θ_H and μ0 must agree exactly.
#[test]
fn two_finger_cube_orientation_agrees_with_mu0() {
    let mut checked = 0;
    for ep in 0..200u64 {
        let (cat, o) = grasp(21, ep, FingerSet::Pair01);
        if cat != Category::Cube || !o.converged {
            continue;
        }
        let (Some(mu), Some(th)) = (o.mu0, o.final_azimuth) else { continue };
        let n0 = o.contacts[0].normal;
        let n1 = o.contacts[1].normal;
        if (n0[0] + n1[0]).abs() > 1e-9 || (n0[1] + n1[1]).abs() > 1e-9 {
            continue; // not on a pair of parallel faces
        }
        // The thumb's inward normal points from the thumb toward the other finger: θ_H ≈ its reverse.
        let face = (-n0[1]).atan2(-n0[0]);
        let d = (th - face).rem_euclid(std::f64::consts::TAU);
        let d = d.min(std::f64::consts::TAU - d);
        assert!((d - mu.atan()).abs() < 1e-6, "ep {ep}: angle {d} vs atan μ0 {}", mu.atan());
        assert!(d.to_degrees() < 6.0, "ep {ep}: converged {:.1}° off the face normal", d.to_degrees());
        checked += 1;
    }
    assert!(checked >= 40, "only {checked} antipodal cube grasps");
}

fn median_mu0(seed: u64, cat: Category, set: FingerSet, params: &ControllerParams) -> (f64, f64) {
    let mut mus: Vec<f64> = (0..150u64)
        .map(|ep| {
            let spec = ObjectSpec::sample_category(&ObjectParams::default(), cat, &mut stream(seed, ep, Stage::Object));
            let mut rng = stream(seed, ep, Stage::Cue);
            let azimuth = rng.random::<f64>() * std::f64::consts::TAU;
            let plan = GraspPlan {
                center: spec.center,
                contact_height: spec.height / 2.0,
                open_radius: 0.07,
                fingers: set,
                azimuth,
            };
            let mut hand = GeometricHand::new(&spec, GeometricHandParams::default()).unwrap();
            run_grasp(&mut hand, &plan, params).mu0.unwrap_or(f64::INFINITY)
        })
        .collect();
    let good = mus.iter().filter(|m| **m < GOOD).count() as f64 / mus.len() as f64;
    mus.sort_by(f64::total_cmp);
    (mus[mus.len() / 2], good)
}

/// The two-phase controller (a documented deviation) against docs/algorithms.md §3
/// taken literally (curvature model throughout, no undo): where no opposing
/// face exists the literal controller keeps contacts circling and never
/// balances the moment, so μ0 lands far above the closed forms (tan 30° for
/// two fingers on a triangle, 0.5 for three on a square) that are the papers'
/// poor-grasp mode near 0.6; the two-phase controller reaches them.
#[test]
fn two_phase_controller_reaches_the_papers_modes_where_the_literal_one_does_not() {
    let ours = ControllerParams::default();
    let literal = ControllerParams { two_phase: false, undo_worse_probes: false, ..ControllerParams::default() };
    let (t2, _) = median_mu0(31, Category::Triangle, FingerSet::Pair01, &ours);
    let (t2_lit, _) = median_mu0(31, Category::Triangle, FingerSet::Pair01, &literal);
    assert!((t2 - 30f64.to_radians().tan()).abs() < 0.06, "two-phase 2-finger triangle median μ0 {t2}");
    assert!(t2_lit > 0.8, "literal 2-finger triangle median μ0 {t2_lit}");
    let (c3, _) = median_mu0(31, Category::Cube, FingerSet::Triple, &ours);
    let (c3_lit, _) = median_mu0(31, Category::Cube, FingerSet::Triple, &literal);
    assert!((0.5..0.7).contains(&c3), "two-phase 3-finger cube median μ0 {c3}");
    assert!(c3_lit > c3 + 0.1, "literal 3-finger cube median μ0 {c3_lit} vs {c3}");
    let (_, g3) = median_mu0(31, Category::Triangle, FingerSet::Triple, &ours);
    let (_, g3_lit) = median_mu0(31, Category::Triangle, FingerSet::Triple, &literal);
    println!("median μ0 2f-tri {t2:.3} (literal {t2_lit:.3}), 3f-cube {c3:.3} (literal {c3_lit:.3}); good 3f-tri {g3:.2} (literal {g3_lit:.2})");
    assert!(g3 > g3_lit + 0.2, "3-finger triangle good rate {g3} vs literal {g3_lit}");
}

/// Undoing a flat-phase probe that raised ε lowers the rate of grasps that end
/// unbalanceable (μ0 = ∞, e.g. two contacts on one face).
#[test]
fn undoing_worse_probes_avoids_unbalanceable_endings() {
    let inf = |params: &ControllerParams| {
        (0..300u64)
            .filter(|&ep| {
                let (cat, _) = grasp(41, ep, FingerSet::Triple);
                cat != Category::Cylinder
            })
            .filter(|&ep| {
                let spec = ObjectSpec::sample(&ObjectParams::default(), &mut stream(41, ep, Stage::Object));
                let mut rng = stream(41, ep, Stage::Cue);
                let azimuth = rng.random::<f64>() * std::f64::consts::TAU;
                let plan = GraspPlan {
                    center: spec.center,
                    contact_height: spec.height / 2.0,
                    open_radius: 0.07,
                    fingers: FingerSet::Triple,
                    azimuth,
                };
                let mut hand = GeometricHand::new(&spec, GeometricHandParams::default()).unwrap();
                run_grasp(&mut hand, &plan, params).mu0.is_none()
            })
            .count()
    };
    let with = inf(&ControllerParams::default());
    let without = inf(&ControllerParams { undo_worse_probes: false, ..ControllerParams::default() });
    println!("μ0 = ∞ endings (3 fingers, cubes+triangles): {with} with undo, {without} without");
    assert!(with * 2 < without, "μ0 = ∞ endings: {with} with undo, {without} without");
}

#[test]
fn outcomes_serialise_to_json() {
    let (_, o) = grasp(5, 1, FingerSet::Pair01);
    let v: serde_json::Value = serde_json::from_str(&serde_json::to_string(&o).unwrap()).unwrap();
    assert_eq!(v["fingers"], "pair01");
    assert!(v["status"]["kind"].as_str().unwrap().starts_with("converged") || v["status"]["kind"] == "probe_limit");
    assert_eq!(v["trace"].as_array().unwrap().len(), o.trace.len());
}

/// One blind grasp of a sampled object of category `cat` with `set`, under `params`.
fn grasp_category(params: &ObjectParams, cat: Category, seed: u64, ep: u64, set: FingerSet) -> HapticOutcome {
    let spec = ObjectSpec::sample_category(params, cat, &mut stream(seed, ep, Stage::Object));
    let plan = blind_plan(&spec, set, seed, ep);
    let mut hand = GeometricHand::new(&spec, GeometricHandParams::default()).unwrap();
    run_grasp(&mut hand, &plan, &ControllerParams::default())
}

/// Sorted μ0 of 120 blind grasps (∞ for none).
fn sorted_mu0(params: &ObjectParams, cat: Category, seed: u64, set: FingerSet) -> Vec<f64> {
    let mut mu: Vec<f64> =
        (0..120).map(|ep| grasp_category(params, cat, seed, ep, set).mu0.unwrap_or(f64::INFINITY)).collect();
    mu.sort_by(f64::total_cmp);
    mu
}

#[test]
fn novel_prisms_converge_to_their_closed_forms() {
    let defaults = ObjectParams::default();
    for seed in [5u64, 6] {
        // Rectangles: two fingers find opposite parallel faces (μ0 → 0); three cannot.
        let two = sorted_mu0(&defaults, Category::Rectangle, seed, FingerSet::Pair01);
        let three = sorted_mu0(&defaults, Category::Rectangle, seed, FingerSet::Triple);
        assert!(two[108] < 0.1 && three[12] > GOOD, "seed {seed}: rectangle 2f p90 {}, 3f p10 {}", two[108], three[12]);
        // Regular pentagons: two fingers converge onto faces 0 and 2, μ0 = tan 18° (the
        // closed form of haptics::mu0's tests), three fingers to ≥ 0.526 or worse.
        let mut pentagon = defaults.clone();
        pentagon.polygon.sides_range = [5, 5];
        let two = sorted_mu0(&pentagon, Category::Polygon, seed, FingerSet::Pair01);
        let three = sorted_mu0(&pentagon, Category::Polygon, seed, FingerSet::Triple);
        let tan18 = 18f64.to_radians().tan();
        assert!((two[60] - tan18).abs() < 0.02 && two[12] > tan18 - 0.05, "seed {seed}: pentagon 2f {:?}", &two[..]);
        assert!(three[30] > 0.5, "seed {seed}: pentagon 3f quartile {}", three[30]);
        // Random convex polygons: no closed form, but the controller still finishes well.
        let irr = sorted_mu0(&defaults, Category::Irregular, seed, FingerSet::Pair01);
        assert!(irr[60] < GOOD, "seed {seed}: irregular 2f median {}", irr[60]);
    }
}
