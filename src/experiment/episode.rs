//! One episode, as data flows: object → image → pre-shape → grasp in physics → record.
//!
//! Every stage draws from its own stream of (run seed, episode key, stage), so
//! conditions that share a key face the very same object, image and sensor noise.

use std::time::Instant;

use image::GrayImage;

use crate::cue::{Decision, GraspObservation, Preshape, View};
use crate::hand::{HandError, HandModel, LiftHold};
use crate::haptics::lift_swing::{contact_axis, transient_lift_friction, SwingDynamics};
use crate::haptics::{
    free_grip_balance, free_grip_lift_friction, lift_friction, pinch_turn, run_grasp, FingerSet, GraspPlan,
    HapticOutcome, LiftContact,
};
use crate::learn::FingerClass;
use crate::object::{GroundTruth, ObjectSpec};
use crate::render::Renderer;
use crate::rng::{stream, PreshapeRng, Stage};
use crate::scene::ValidScene;
use crate::world::{GraspWorld, LiftOutcome, MotionSteps};

use super::record::{EpisodeRecord, StageTiming};

/// Which phase an episode belongs to; phases use disjoint episode keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Blind haptic runs and on-line learning (the training objects).
    Train,
    /// The test objects of `compare`.
    Test,
    /// The objects the grasp-point classifier is trained on.
    ReachTrain,
    /// Held-out objects the grasp-point classifier is evaluated on.
    ReachCheck,
}

impl Phase {
    /// The stream key of episode `index` of this phase.
    pub fn key(self, index: u64) -> u64 {
        match self {
            Phase::Train => index,
            Phase::Test => (1 << 40) | index,
            Phase::ReachTrain => (2 << 40) | index,
            Phase::ReachCheck => (3 << 40) | index,
        }
    }
}

/// An object on the table and the camera's view of it.
#[derive(Debug, Clone)]
pub struct Trial {
    /// Stream key of the episode.
    pub key: u64,
    /// The sampled object.
    pub object: ObjectSpec,
    /// Its ground truth (evaluation and oracle only).
    pub truth: GroundTruth,
    /// The overhead image.
    pub image: GrayImage,
    /// Time spent rendering (ms).
    pub render_ms: f64,
}

impl Trial {
    /// What a cue sees of this trial.
    pub fn view(&self) -> View<'_> {
        View { image: &self.image, truth: Some(&self.truth) }
    }
}

/// The physical result of executing one pre-shape.
#[derive(Debug, Clone)]
pub struct GraspResult {
    /// The controller's outcome.
    pub outcome: HapticOutcome,
    /// The lift test, when the controller reached a grasp configuration.
    pub lift: Option<LiftOutcome>,
    /// The lift's physical prediction: the least friction with which the grip at lift start
    /// resists gravity plus the lift's peak acceleration (`None`: none suffices, or no lift).
    pub mu_lift: Option<f64>,
    /// Horizontal displacement of the object during the grasp (m).
    pub object_shift: f64,
    /// Number of non-fingertip link contacts with the object during the grasp and lift.
    pub link_contacts: usize,
    /// Time spent in physics and control (ms).
    pub physics_ms: f64,
    /// The world steps the grasp and its lift took, by motion.
    pub world_steps: MotionSteps,
}

impl GraspResult {
    /// What the learner is told about the grasp.
    pub fn observation(&self) -> GraspObservation {
        GraspObservation {
            final_azimuth: self.outcome.final_azimuth,
            mu0: self.outcome.mu0,
            probes: self.outcome.probes,
        }
    }
}

/// Where the arm brings the hand: the grasp centre on the table and the fingertips' height
/// (the object's top is taken to be twice that: fingertips close at mid-height).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReachTarget {
    /// Grasp centre (world x, y; m).
    pub center: [f64; 2],
    /// Fingertip height (m).
    pub contact_height: f64,
}

impl ReachTarget {
    /// The true reach: the object's centre at mid-height (the arm's positioning is given).
    pub fn truth(object: &ObjectSpec) -> Self {
        let [x, y, z] = object.grasp_point();
        Self { center: [x, y], contact_height: z }
    }

    /// A reach to an estimated grasping point (world, m), allowing `top_margin` (m) for an
    /// underestimated height: the assumed top is 2ẑ + margin, the fingertips close at ẑ +
    /// margin/2 (half of it), so the palm, twice the contact height plus its clearance, clears it.
    pub fn at_point(point: [f64; 3], top_margin: f64) -> Self {
        Self { center: [point[0], point[1]], contact_height: point[2] + top_margin / 2.0 }
    }
}

/// Everything an experiment needs to run episodes of one scene and seed.
pub struct Pipeline<'a> {
    /// The validated scene.
    pub scene: &'a ValidScene,
    /// The hand model.
    pub hand: HandModel,
    /// The overhead renderer.
    pub renderer: Renderer,
    /// The run seed.
    pub seed: u64,
}

/// The controller's finger subset for a finger class (two fingers: thumb and finger 1).
pub fn finger_set(class: FingerClass) -> FingerSet {
    match class {
        FingerClass::Two => FingerSet::Pair01,
        FingerClass::Three => FingerSet::Triple,
    }
}

/// The status's `kind` as serialised (`converged`, `max_probes`, …).
fn status_name(status: &crate::haptics::HapticStatus) -> String {
    serde_json::to_value(status)
        .ok()
        .and_then(|v| v.get("kind").and_then(|k| k.as_str()).map(str::to_string))
        .unwrap_or_else(|| "unknown".into())
}

fn ms_since(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// `mu_lift` of a lift test: the least friction with which its grip contacts (commanded normal
/// forces) hold the object against its load, about its centre of mass — rigidly, with the
/// normal-force changes of the grip's stiffened free motions ([`free_grip_lift_friction()`];
/// with `hand.grip_free_stiffness = 0` the plain rigid balance, and `None` for a pinch that
/// turns beyond the rotation bound, [`predicted_pinch_turn`]); for two fingers the smaller of
/// that and the least μ with which the turn about their contact axis while the load peaks stays
/// under the bound ([`transient_lift_friction`]); or, under `LiftHold::Swing`, possibly after
/// swinging ([`lift_friction()`]); `None` when no friction suffices.
pub fn predicted_lift_friction(lift: &LiftOutcome) -> Option<f64> {
    let contacts = lift_contacts(lift);
    match lift.hold {
        LiftHold::Rigid => {
            let stiffened = lift.free_stiffness > 0.0;
            if !stiffened {
                // A pinch that turns beyond the bound is not held where it is, whatever μ.
                let turn = pinch_turn(&contacts, &lift.push, &lift.on_face, lift.tip_radius);
                if turn.is_some_and(|t| t >= lift.max_rotation) {
                    return None;
                }
            }
            let rigid = free_grip_lift_friction(&contacts, &lift.push, lift.center_of_mass, lift.load, stiffened).value;
            // Two fingers may also turn about their contact axis while the load peaks.
            let Some(axis) = contact_axis(&contacts) else { return rigid };
            let (com, load) = (lift.center_of_mass, lift.load);
            let rest = free_grip_balance(&contacts, &lift.push, com, load, stiffened, Some(axis)).value;
            let dynamics =
                SwingDynamics { load: lift.lift_load, inertia: lift.inertia, max_rotation: lift.max_rotation };
            transient_lift_friction(rigid, rest, &contacts, com, load, &dynamics)
        }
        LiftHold::Swing => lift_friction(&contacts, lift.center_of_mass, lift.load).value,
    }
}

/// The turn (rad) at which a two-finger pinch across flat faces balances ([`pinch_turn()`]) when
/// the grip leaves its free motions free (`hand.grip_free_stiffness = 0`); `None` when the grip
/// is not such a pinch or stiffens them.
pub fn predicted_pinch_turn(lift: &LiftOutcome) -> Option<f64> {
    if lift.free_stiffness > 0.0 {
        // The stiffened grip holds the turn (`haptics::free_grip`): the model does not apply.
        return None;
    }
    pinch_turn(&lift_contacts(lift), &lift.push, &lift.on_face, lift.tip_radius)
}

/// The lift's gripping contacts as the predictions take them: the commanded forces and the
/// world's spin radius.
fn lift_contacts(lift: &LiftOutcome) -> Vec<LiftContact> {
    lift.grip.iter().map(|c| LiftContact { spin_radius: lift.spin_radius, ..LiftContact::from(c) }).collect()
}

impl<'a> Pipeline<'a> {
    /// A pipeline for `scene` (validated) and `seed`, with the embedded hand model.
    pub fn new(scene: &'a ValidScene, seed: u64) -> Result<Self, HandError> {
        let renderer = Renderer::new(&scene.render).map_err(HandError::Params)?;
        Ok(Self { scene, hand: HandModel::default_model(), renderer, seed })
    }

    /// The random stream of `stage` in the episode with `key`.
    pub fn rng(&self, key: u64, stage: Stage) -> PreshapeRng {
        stream(self.seed, key, stage)
    }

    /// Samples the episode's object (optionally of a fixed category) and renders it.
    pub fn trial(&self, key: u64, category: Option<crate::object::Category>) -> Trial {
        let mut rng = self.rng(key, Stage::Object);
        let object = match category {
            Some(c) => ObjectSpec::sample_category(&self.scene.objects, c, &mut rng),
            None => ObjectSpec::sample(&self.scene.objects, &mut rng),
        };
        let t0 = Instant::now();
        let image = self.renderer.render(&object, &mut self.rng(key, Stage::Render));
        let render_ms = ms_since(t0);
        let truth = object.ground_truth();
        Trial { key, object, truth, image, render_ms }
    }

    /// The arm's plan for a pre-shape with the true reach: the hand centred above the object,
    /// fingertips at mid-height.
    pub fn plan(&self, trial: &Trial, preshape: &Preshape) -> GraspPlan {
        self.plan_at(&ReachTarget::truth(&trial.object), preshape)
    }

    /// The arm's plan for a pre-shape at `reach`.
    pub fn plan_at(&self, reach: &ReachTarget, preshape: &Preshape) -> GraspPlan {
        GraspPlan {
            center: reach.center,
            contact_height: reach.contact_height,
            open_radius: self.scene.arm.open_radius,
            fingers: finger_set(preshape.class),
            azimuth: preshape.azimuth,
        }
    }

    /// Executes `preshape` on the trial's object in a fresh physical world, with the true reach.
    pub fn grasp(&self, trial: &Trial, preshape: &Preshape) -> Result<GraspResult, HandError> {
        self.grasp_with_lift(trial, preshape, self.scene.arm.lift_test)
    }

    /// [`Pipeline::grasp`], with the lift test only when `lift` (and the grasp is complete). The
    /// grasp itself does not depend on it: the lift only follows it.
    pub fn grasp_with_lift(&self, trial: &Trial, preshape: &Preshape, lift: bool) -> Result<GraspResult, HandError> {
        self.execute(trial, &ReachTarget::truth(&trial.object), preshape, lift)
    }

    /// Executes `preshape` at `reach` (the lift test as the scene says): the world holds the
    /// real object; only the hand's placement comes from `reach`.
    pub fn grasp_at(&self, trial: &Trial, reach: &ReachTarget, preshape: &Preshape) -> Result<GraspResult, HandError> {
        self.execute(trial, reach, preshape, self.scene.arm.lift_test)
    }

    fn execute(
        &self,
        trial: &Trial,
        reach: &ReachTarget,
        preshape: &Preshape,
        lift: bool,
    ) -> Result<GraspResult, HandError> {
        let t0 = Instant::now();
        let over = [reach.center[0], reach.center[1], 2.0 * reach.contact_height];
        let sensor = self.rng(trial.key, Stage::Sensor);
        let mut world = GraspWorld::new_over(&trial.object, &self.hand, self.scene.checked_hand(), sensor, over)?;
        let outcome = run_grasp(&mut world, &self.plan_at(reach, preshape), self.scene.checked_controller());
        // Measured before the lift test, which moves the object on purpose.
        let object_shift = world.object_shift();
        let lift = (lift && outcome.contacts.len() == outcome.fingers.count())
            .then(|| world.lift_test(self.scene.arm.grip_force));
        let mu_lift = lift.as_ref().and_then(predicted_lift_friction);
        let link_contacts = world.link_contacts().len();
        let world_steps = world.motion_steps();
        Ok(GraspResult { outcome, lift, mu_lift, object_shift, link_contacts, physics_ms: ms_since(t0), world_steps })
    }

    /// The record of one executed decision.
    pub fn record<C>(
        &self,
        condition: &str,
        episode: u64,
        trial: &Trial,
        decision: &Decision<C>,
        grasp: &GraspResult,
        learn_ms: f64,
    ) -> EpisodeRecord {
        let o = &grasp.outcome;
        let p = &decision.preshape;
        let prediction_error_deg = match (p.cued, o.final_azimuth) {
            (true, Some(f)) => Some(crate::learn::von_mises::circular_distance(f, p.azimuth).to_degrees()),
            _ => None,
        };
        EpisodeRecord {
            condition: condition.to_string(),
            episode,
            seed: self.seed,
            object: trial.object.category,
            fingers: p.class.fingers(),
            initial_azimuth_deg: p.azimuth.to_degrees(),
            final_azimuth_deg: o.final_azimuth.map(f64::to_degrees),
            probes: o.probes,
            mu0: o.mu0.filter(|m| m.is_finite()),
            mu0_infinite: o.mu0.is_none_or(|m| !m.is_finite()),
            converged: o.converged,
            held: grasp.lift.as_ref().map(|l| l.held),
            mu_lift: grasp.mu_lift,
            lift_predicted: grasp
                .lift
                .as_ref()
                .map(|_| grasp.mu_lift.is_some_and(|m| m < self.scene.hand.fingertip_friction)),
            penetration_mm: grasp.lift.as_ref().map(|l| l.penetration * 1e3),
            lift_rotation_deg: grasp.lift.as_ref().map(|l| l.rotation.to_degrees()),
            pinch_turn_deg: grasp.lift.as_ref().and_then(predicted_pinch_turn).map(f64::to_degrees),
            lift_slip_mm: grasp.lift.as_ref().map(|l| l.slip * 1e3),
            lift_sliding_mm_s: grasp.lift.as_ref().map(|l| l.sliding_speed * 1e3),
            link_contacts: grasp.link_contacts,
            contact_losses: o.contact_losses,
            object_shift_mm: grasp.object_shift * 1e3,
            cued: p.cued,
            feature_id: p.feature_id,
            prediction_error_deg,
            status: status_name(&o.status),
            world_steps: grasp.world_steps,
            timing_ms: StageTiming {
                render: trial.render_ms,
                vision: decision.vision_ms,
                learn: decision.learn_ms + learn_ms,
                physics: grasp.physics_ms,
            },
            reach: None,
        }
    }
}
