//! The reach cue in experiments: rendering every episode's oblique views, training the
//! grasp-point classifier on synthetic views with exact labels, and measuring it on
//! held-out objects (balanced patch accuracy, 3-D reach error).

use std::time::Instant;

use image::GrayImage;
use serde::{Deserialize, Serialize};

use super::episode::{Phase, Pipeline, ReachTarget, Trial};
use super::error::ExperimentError;
use super::parallel::ordered_par_map;
use super::progress::Progress;
use super::record::{EpisodeRecord, ReachRecord};
use crate::cue::visual::VisualContext;
use crate::cue::{Cue, Decision, View, VisualCue};
use crate::object::ObjectSpec;
use crate::reach::classifier::{balance, view_accuracy, view_examples};
use crate::reach::logistic::{Examples, FitReport};
use crate::reach::{features::DIM, CameraRig, GraspPointClassifier, ReachEstimate, VisionReach};
use crate::render::PosedCamera;
use crate::render::Renderer;
use crate::rng::PreshapeRng;
use crate::rng::Stage;
use rand::RngExt;

/// Every view of one trial, overhead first, and the poses the cameras really had.
#[derive(Debug, Clone)]
pub struct TrialViews {
    /// The oblique views' images (the overhead image is the trial's).
    pub oblique: Vec<GrayImage>,
    /// The cameras' actual poses (overhead first).
    pub actual: Vec<PosedCamera>,
    /// Time spent rendering them (ms).
    pub render_ms: f64,
}

impl TrialViews {
    /// All images, overhead (`overhead`) first.
    pub fn images<'a>(&'a self, overhead: &'a GrayImage) -> Vec<&'a GrayImage> {
        std::iter::once(overhead).chain(&self.oblique).collect()
    }
}

/// The rig of the pipeline's scene.
pub fn camera_rig(p: &Pipeline<'_>) -> CameraRig {
    CameraRig::new(&p.scene.reach, p.renderer.camera())
}

/// Renders the trial's oblique views from the cameras' actual poses, drawn with the textures
/// and noise from the episode's reach stream.
pub fn trial_views(p: &Pipeline<'_>, rig: &CameraRig, trial: &Trial) -> TrialViews {
    render_views(p, &p.renderer, rig, &trial.object, trial.key)
}

/// [`trial_views`] of `object` in episode `key` with `renderer`.
fn render_views(p: &Pipeline<'_>, renderer: &Renderer, rig: &CameraRig, object: &ObjectSpec, key: u64) -> TrialViews {
    let t0 = Instant::now();
    let mut rng = p.rng(key, Stage::Reach);
    let actual = rig.actual(&mut rng);
    let oblique = actual[1..].iter().map(|cam| renderer.render_posed(object, cam, &mut rng)).collect();
    TrialViews { oblique, actual, render_ms: t0.elapsed().as_secs_f64() * 1e3 }
}

/// The renderer of one training object: with probability `reach.train_varied_fraction` its
/// light and noise are drawn from the training ranges, else the scene's (always four uniform
/// draws from `rng`).
fn training_renderer(p: &Pipeline<'_>, rng: &mut PreshapeRng) -> Result<Renderer, ExperimentError> {
    let reach = &p.scene.reach;
    let (pick, u, v, w): (f64, f64, f64, f64) = (rng.random(), rng.random(), rng.random(), rng.random());
    if pick >= reach.train_varied_fraction {
        return Ok(p.renderer.clone());
    }
    let mut params = p.renderer.params().clone();
    let [e0, e1] = reach.train_light_elevation_deg;
    let [n0, n1] = reach.train_noise_sigma;
    params.light_azimuth_deg = 360.0 * u - 180.0;
    // Keep an area light above the horizon (its radius is validated against the scene's elevation).
    params.light_elevation_deg = (e0 + (e1 - e0) * v).max(params.area_light_radius_deg + 5.0).min(90.0);
    params.noise_sigma = n0 + (n1 - n0) * w;
    Renderer::new(&params).map_err(|e| ExperimentError::params("reach", e))
}

/// What training produced and how well the classifier does on held-out objects.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReachReport {
    /// Training objects (each seen in every view).
    pub train_objects: u64,
    /// Training examples (locations).
    pub examples: usize,
    /// The fit.
    pub fit: FitReport,
    /// Held-out objects evaluated.
    pub test_objects: u64,
    /// Balanced accuracy at p ≥ 0.5: positive patches and as many random ones (Saxena's test).
    pub accuracy: f64,
    /// The same, with the negatives drawn within 24 px of the grasping point's image.
    pub accuracy_near: f64,
    /// Positive patches in the accuracy test.
    pub positives: usize,
    /// Median 3-D error of the estimate, the posterior mean around the MAP cell (mm).
    pub reach_error_mm_median: f64,
    /// 90th percentile of the estimate's error (mm).
    pub reach_error_mm_p90: f64,
    /// Median error of the MAP cell's centre (mm).
    pub map_cell_error_mm_median: f64,
    /// Median error of the least-squares ray intersection (mm).
    pub least_squares_error_mm_median: f64,
    /// Median horizontal (x/y) error of the estimate (mm): what places the hand.
    pub horizontal_error_mm_median: f64,
    /// Wall time of training (s).
    pub train_s: f64,
}

/// The examples one training object contributes from every view.
fn object_examples(p: &Pipeline<'_>, rig: &CameraRig, index: u64) -> Result<Examples, ExperimentError> {
    let params = &p.scene.reach;
    let key = Phase::ReachTrain.key(index);
    let object = ObjectSpec::sample(&p.scene.objects, &mut p.rng(key, Stage::Object));
    // The appearance draws come from the episode's cue stream (unused otherwise here), so
    // that with no variation the views and examples are those of the scene's own renderer.
    let renderer = training_renderer(p, &mut p.rng(key, Stage::Cue))?;
    let mut rng = p.rng(key, Stage::Learn);
    let overhead = renderer.render(&object, &mut p.rng(key, Stage::Render));
    let views = render_views(p, &renderer, rig, &object, key);
    let point = object.grasp_point();
    let mut out = Examples::new(DIM);
    for (v, image) in views.images(&overhead).into_iter().enumerate() {
        let cam = &views.actual[v];
        let Some(px) = cam.project(point) else { continue };
        let maps = crate::reach::features::FeatureMaps::new(image, params.patch_px as usize, params.stride_px as usize);
        let sigma = label_sigma(p, v, &rig.nominal[v]);
        out.extend(&view_examples(
            &maps,
            px,
            params.patch_px as f64,
            sigma,
            params.negatives_per_view as usize,
            &mut rng,
        ));
    }
    Ok(out)
}

/// The label smoothing σ of a view (px): its pose error's image displacement (Eq. 2), at
/// least one pixel (the sensor's own blur and the patch grid's half step). View 0, the fixed
/// overhead camera, has no pose error. The distance is the camera's from the workspace centre.
fn label_sigma(p: &Pipeline<'_>, view: usize, cam: &PosedCamera) -> f64 {
    if view == 0 {
        return 1.0;
    }
    let d = (0..3).map(|k| cam.position[k].powi(2)).sum::<f64>().sqrt();
    p.scene.reach.pose_sigma_px(d).max(1.0)
}

/// Trains the grasp-point classifier on `reach.train_objects` synthetic objects of the
/// pipeline's scene (episode keys disjoint from training and test grasps).
pub fn train_reach(p: &Pipeline<'_>, progress: &dyn Progress) -> Result<(VisionReach, ReachReport), ExperimentError> {
    let t0 = Instant::now();
    let rig = camera_rig(p);
    let params = &p.scene.reach;
    let n = params.train_objects as u64;
    let mut data = Examples::new(DIM);
    progress.start("reach training views", n, 0);
    ordered_par_map::<_, ExperimentError, _, _>(
        0..n,
        |i| object_examples(p, &rig, i),
        |_, ex| {
            data.extend(&ex);
            progress.step();
            Ok(())
        },
    )?;
    progress.finish();
    balance(&mut data);
    let classifier = GraspPointClassifier::fit(&data, params)?;
    let reach = VisionReach::new(classifier, rig, params);
    let mut report = evaluate_reach(p, &reach, params.check_objects as u64)?;
    report.train_objects = n;
    report.train_s = t0.elapsed().as_secs_f64();
    Ok((reach, report))
}

/// The reach error of one estimate against the true grasping point (mm).
pub fn reach_error_mm(estimate: &[f64; 3], truth: [f64; 3]) -> f64 {
    (0..3).map(|k| (estimate[k] - truth[k]).powi(2)).sum::<f64>().sqrt() * 1e3
}

/// The horizontal (x/y) part of that error (mm): what places the hand's approach axis.
pub fn horizontal_error_mm(estimate: &[f64; 3], truth: [f64; 3]) -> f64 {
    (estimate[0] - truth[0]).hypot(estimate[1] - truth[1]) * 1e3
}

/// The reach cue on a trial: its views, the estimate and the error against the truth.
pub fn locate_trial(p: &Pipeline<'_>, reach: &VisionReach, trial: &Trial) -> (TrialViews, ReachEstimate) {
    let views = trial_views(p, &reach.rig, trial);
    let estimate = reach.locate(&views.images(&trial.image));
    (views, estimate)
}

/// Balanced accuracy and reach error of `reach` on `objects` held-out objects.
pub fn evaluate_reach(p: &Pipeline<'_>, reach: &VisionReach, objects: u64) -> Result<ReachReport, ExperimentError> {
    struct One {
        counts: [usize; 4],
        near: [usize; 4],
        error: f64,
        map_error: f64,
        xy_error: f64,
        ls_error: f64,
    }
    let mut all = Vec::new();
    ordered_par_map::<_, ExperimentError, _, _>(
        0..objects,
        |i| {
            let trial = p.trial(Phase::ReachCheck.key(i), None);
            let (views, estimate) = locate_trial(p, reach, &trial);
            let point = trial.object.grasp_point();
            let mut rng = p.rng(trial.key, Stage::Learn);
            let (mut counts, mut near) = ([0; 4], [0; 4]);
            for (v, image) in views.images(&trial.image).into_iter().enumerate() {
                let Some(px) = views.actual[v].project(point) else { continue };
                let maps = reach.classifier.features(image);
                let c = view_accuracy(&reach.classifier, &maps, px, false, &mut rng);
                let c2 = view_accuracy(&reach.classifier, &maps, px, true, &mut rng);
                for k in 0..4 {
                    counts[k] += c[k];
                    near[k] += c2[k];
                }
            }
            let ls_error = estimate.least_squares.map_or(f64::INFINITY, |q| reach_error_mm(&q, point));
            let e = &estimate.point;
            Ok(One {
                counts,
                near,
                error: reach_error_mm(e, point),
                map_error: reach_error_mm(&estimate.map_cell, point),
                xy_error: horizontal_error_mm(e, point),
                ls_error,
            })
        },
        |_, one| {
            all.push(one);
            Ok(())
        },
    )?;
    let sum = |f: &dyn Fn(&One) -> [usize; 4]| {
        all.iter().fold([0usize; 4], |mut a, o| {
            let c = f(o);
            (0..4).for_each(|k| a[k] += c[k]);
            a
        })
    };
    let balanced = |c: [usize; 4]| 0.5 * (c[0] as f64 / c[1].max(1) as f64 + c[2] as f64 / c[3].max(1) as f64);
    let (counts, near) = (sum(&|o| o.counts), sum(&|o| o.near));
    let errors: Vec<f64> = all.iter().map(|o| o.error).collect();
    let ls: Vec<f64> = all.iter().map(|o| o.ls_error).collect();
    let map: Vec<f64> = all.iter().map(|o| o.map_error).collect();
    let xy: Vec<f64> = all.iter().map(|o| o.xy_error).collect();
    Ok(ReachReport {
        train_objects: 0,
        examples: reach.classifier.examples,
        fit: reach.classifier.fit.clone(),
        test_objects: objects,
        accuracy: balanced(counts),
        accuracy_near: balanced(near),
        positives: counts[1],
        reach_error_mm_median: quantile(&errors, 0.5),
        reach_error_mm_p90: quantile(&errors, 0.9),
        map_cell_error_mm_median: quantile(&map, 0.5),
        least_squares_error_mm_median: quantile(&ls, 0.5),
        horizontal_error_mm_median: quantile(&xy, 0.5),
        train_s: 0.0,
    })
}

/// The `q` quantile of `values` (linear interpolation); NaN when empty.
pub fn quantile(values: &[f64], q: f64) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return f64::NAN;
    }
    super::sweep::stats::percentile(&v, q)
}

/// The condition that takes the learned pre-shape and reaches from vision.
pub const VISION_REACH: &str = "cued_vision_reach";

/// What `cued_vision_reach` decides, from images alone: the learned pre-shape from the
/// overhead image and the grasping point from every view. Neither argument holds the object
/// or its ground truth (the view is [`View::image_only`]), so neither decision can read them.
pub fn decide_from_images(
    cue: &VisualCue,
    reach: &VisionReach,
    overhead: &GrayImage,
    oblique: &[GrayImage],
    rng: &mut PreshapeRng,
) -> (Decision<VisualContext>, ReachEstimate) {
    let decision = cue.recommend(&View::image_only(overhead), rng);
    let images: Vec<&GrayImage> = std::iter::once(overhead).chain(oblique).collect();
    (decision, reach.locate(&images))
}

/// Test object `episode` (its `trial`, as `cued` saw it) under the learned pre-shape with the
/// reach from vision; the record carries the reach error against the truth (evaluation).
pub fn vision_reach_record(
    p: &Pipeline<'_>,
    cue: &VisualCue,
    reach: &VisionReach,
    episode: u64,
    trial: &Trial,
) -> Result<EpisodeRecord, ExperimentError> {
    let views = trial_views(p, &reach.rig, trial);
    let t0 = Instant::now();
    // The cue's stream is `cued`'s: the same pre-shape, so the conditions differ in the reach only.
    let (decision, estimate) =
        decide_from_images(cue, reach, &trial.image, &views.oblique, &mut p.rng(trial.key, Stage::Cue));
    let reach_ms = t0.elapsed().as_secs_f64() * 1e3 - decision.vision_ms - decision.learn_ms;
    let target = ReachTarget::at_point(estimate.point, p.scene.reach.top_margin_mm * 1e-3);
    let grasp = p.grasp_at(trial, &target, &decision.preshape).map_err(ExperimentError::Grasp)?;
    let mut record = p.record(VISION_REACH, episode, trial, &decision, &grasp, 0.0);
    record.timing_ms.render += views.render_ms;
    record.timing_ms.vision += reach_ms.max(0.0);
    let truth = trial.object.grasp_point();
    let e = estimate.point;
    record.reach = Some(ReachRecord {
        point_mm: e.map(|v| v * 1e3),
        error_mm: reach_error_mm(&e, truth),
        horizontal_error_mm: horizontal_error_mm(&e, truth),
        least_squares_mm: estimate.least_squares.map(|q| q.map(|v| v * 1e3)),
        detections: estimate.detections,
    });
    Ok(record)
}
