//! The `train-reach` protocol and the classifier file: train, measure, save; load a saved
//! classifier for `compare --reach-model`; the probability-map figure (Saxena's Fig. 5).

use std::path::Path;

use image::{GrayImage, Rgb, RgbImage};
use serde::{Deserialize, Serialize};

use super::episode::{Phase, Pipeline};
use super::error::ExperimentError;
use super::figures::tile_rgb;
use super::output::{ensure_dir, write_json_atomic, write_png_atomic};
use super::progress::Progress;
use super::reach::{camera_rig, locate_trial, train_reach, ReachReport};
use crate::draw;
use crate::reach::{GraspPointClassifier, ProbabilityMap, VisionReach};

/// The classifier file's format tag.
pub const MODEL_FORMAT: &str = "preshape grasp-point classifier 1";
/// The classifier file written by `train-reach` (and by `compare` when it trains one).
pub const MODEL_FILE: &str = "reach_model.json";
/// The report beside it.
pub const REPORT_FILE: &str = "reach_report.json";
/// The probability-map figure.
pub const MAPS_FILE: &str = "reach_maps.png";

/// A saved classifier: format tag, the scene it was trained under, the model.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SavedClassifier {
    /// [`MODEL_FORMAT`].
    pub format: String,
    /// Name of the training scene.
    pub scene: String,
    /// The run seed of the training views.
    pub seed: u64,
    /// The classifier.
    pub classifier: GraspPointClassifier,
}

/// Trains the classifier under the pipeline's scene, measures it on held-out objects, and
/// writes the model, the report and the probability-map figure into `out`.
pub fn run_train_reach(p: &Pipeline<'_>, progress: &dyn Progress, out: &Path) -> Result<ReachReport, ExperimentError> {
    ensure_dir(out)?;
    let (reach, report) = train_reach(p, progress)?;
    save_classifier(p, &reach, out)?;
    write_json_atomic(&out.join(REPORT_FILE), &report)?;
    write_png_atomic(&out.join(MAPS_FILE), &maps_figure(p, &reach, 3))?;
    Ok(report)
}

/// Writes `reach`'s classifier as [`MODEL_FILE`] into `out`.
pub fn save_classifier(p: &Pipeline<'_>, reach: &VisionReach, out: &Path) -> Result<(), ExperimentError> {
    let saved = SavedClassifier {
        format: MODEL_FORMAT.into(),
        scene: p.scene.name.clone(),
        seed: p.seed,
        classifier: reach.classifier.clone(),
    };
    Ok(write_json_atomic(&out.join(MODEL_FILE), &saved)?)
}

/// Reads a saved classifier and builds the reach cue of the pipeline's cameras around it.
pub fn load_classifier(p: &Pipeline<'_>, path: &Path) -> Result<VisionReach, ExperimentError> {
    let bad = |problem: String| ExperimentError::ReachModel { file: path.display().to_string(), problem };
    let text = std::fs::read_to_string(path).map_err(|e| bad(e.to_string()))?;
    let saved: SavedClassifier = serde_json::from_str(&text).map_err(|e| bad(format!("not a classifier file: {e}")))?;
    if saved.format != MODEL_FORMAT {
        return Err(bad(format!("format \"{}\", expected \"{MODEL_FORMAT}\"", saved.format)));
    }
    saved.classifier.check(&p.scene.reach).map_err(|e| bad(e.to_string()))?;
    let finite = saved.classifier.model.weights.iter().chain(&saved.classifier.model.mean).all(|w| w.is_finite())
        && saved.classifier.model.scale.iter().all(|s| s.is_finite() && *s > 0.0);
    if !finite || !saved.classifier.model.bias.is_finite() {
        return Err(bad("non-finite weights or non-positive scales".into()));
    }
    Ok(VisionReach::new(saved.classifier, camera_rig(p), &p.scene.reach))
}

/// One view with its probability map in red, the detection (green cross) and the true image
/// of the grasping point (blue ring), upscaled 2×.
fn view_panel(image: &GrayImage, map: &ProbabilityMap, detection: [f64; 2], truth: Option<[f64; 2]>) -> RgbImage {
    let mut rgb = draw::to_rgb(image);
    for (x, y, px) in rgb.enumerate_pixels_mut() {
        let p = map.at([x as f64, y as f64]) as f32;
        let g = px.0[0] as f32 * (1.0 - 0.7 * p);
        *px = Rgb([(g + 255.0 * 0.7 * p).min(255.0) as u8, g as u8, g as u8]);
    }
    let mut big = draw::upscale(&rgb, 2);
    let s = |q: [f64; 2]| [2.0 * q[0] + 0.5, 2.0 * q[1] + 0.5];
    if let Some(t) = truth {
        draw::circle(&mut big, s(t), 5.0, Rgb([40, 120, 255]));
    }
    let d = s(detection);
    draw::line(&mut big, [d[0] - 6.0, d[1]], [d[0] + 6.0, d[1]], Rgb([0, 220, 0]));
    draw::line(&mut big, [d[0], d[1] - 6.0], [d[0], d[1] + 6.0], Rgb([0, 220, 0]));
    big
}

/// The probability maps of every view of `objects` held-out objects, one row per object.
pub fn maps_figure(p: &Pipeline<'_>, reach: &VisionReach, objects: u64) -> RgbImage {
    let mut panels = Vec::new();
    for i in 0..objects {
        let trial = p.trial(Phase::ReachCheck.key(i), None);
        let (views, estimate) = locate_trial(p, reach, &trial);
        let point = trial.object.grasp_point();
        for (v, image) in views.images(&trial.image).into_iter().enumerate() {
            let truth = views.actual[v].project(point);
            panels.push(view_panel(image, &estimate.maps[v], estimate.detections[v].pixel, truth));
        }
    }
    tile_rgb(&panels, reach.rig.len() as u32)
}
