//! The reach cue: where to grasp, from the images alone.
//!
//! [`VisionReach::locate`] takes the views' images and nothing else; the calibrated cameras
//! and the classifier are its own. No type it can reach holds the object or its ground
//! truth, so a reach decided here cannot read them (docs/reach.md).

use image::GrayImage;
use serde::{Deserialize, Serialize};

use super::classifier::{GraspPointClassifier, ProbabilityMap};
use super::params::ReachParams;
use super::rig::CameraRig;
use super::triangulate::{least_squares_point, map_point, Workspace};
use crate::render::PosedCamera;

/// One view's most probable grasping-point pixel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Detection {
    /// View index (0: overhead).
    pub view: usize,
    /// Pixel coordinates (col, row).
    pub pixel: [f64; 2],
    /// The classifier's probability there.
    pub probability: f64,
}

/// Where the reach cue puts the grasping point.
#[derive(Debug, Clone, PartialEq)]
pub struct ReachEstimate {
    /// The grasping point: the posterior mean around the MAP cell (world, m).
    pub point: [f64; 3],
    /// The MAP cell's centre (Saxena's Eq. 9 estimate).
    pub map_cell: [f64; 3],
    /// The least-squares intersection of the rays through each view's detection.
    pub least_squares: Option<[f64; 3]>,
    /// Each view's detection.
    pub detections: Vec<Detection>,
    /// Each view's probability map (for figures).
    pub maps: Vec<ProbabilityMap>,
}

/// The trained reach cue: classifier, calibrated cameras and workspace grid.
#[derive(Debug, Clone)]
pub struct VisionReach {
    /// The grasp-point classifier.
    pub classifier: GraspPointClassifier,
    /// The calibrated cameras (overhead first).
    pub rig: CameraRig,
    workspace: Workspace,
}

impl VisionReach {
    /// The cue of `classifier` with the cameras `rig` and the grid of `params`.
    pub fn new(classifier: GraspPointClassifier, rig: CameraRig, params: &ReachParams) -> Self {
        let workspace = Workspace {
            half_width: params.grid_half_width_m,
            top: params.grid_top_m,
            step: params.grid_step_mm * 1e-3,
        };
        Self { classifier, rig, workspace }
    }

    /// The grasping point seen in `images` (one per camera of the rig, overhead first).
    pub fn locate(&self, images: &[&GrayImage]) -> ReachEstimate {
        let maps: Vec<ProbabilityMap> = images.iter().map(|im| self.classifier.probability_map(im)).collect();
        let views: Vec<(&PosedCamera, &ProbabilityMap)> = self.rig.nominal.iter().zip(&maps).collect();
        let t = map_point(&views, &self.workspace);
        let detections: Vec<Detection> = maps
            .iter()
            .enumerate()
            .map(|(view, m)| {
                let (pixel, probability) = m.peak();
                Detection { view, pixel, probability }
            })
            .collect();
        let rays: Vec<(&PosedCamera, [f64; 2])> =
            detections.iter().map(|d| (&self.rig.nominal[d.view], d.pixel)).collect();
        ReachEstimate { point: t.mean, map_cell: t.point, least_squares: least_squares_point(&rays), detections, maps }
    }
}
