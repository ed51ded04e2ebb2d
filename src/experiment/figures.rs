//! Pictures of results: a converged grasp over its overhead view (Piater
//! Fig. 6.11) and learned features on the images where they matched best (Fig. 10).

use std::path::Path;

use image::{GrayImage, Rgb, RgbImage};

use super::episode::Pipeline;
use super::output::{write_png_atomic, OutputError};
use crate::cue::VisualCue;
use crate::learn::FingerClass;

use crate::draw;
use crate::hand::SensedContact;
use crate::object::{CrossSection, ObjectSpec};
use crate::render::Camera;
use crate::vision::{Feature, Measurements};

/// Upscaling factor of the figures drawn over 128-px views.
pub const FIGURE_SCALE: u32 = 4;

const OUTLINE: Rgb<u8> = Rgb([60, 200, 255]);
const CONTACT: Rgb<u8> = Rgb([255, 60, 40]);
const NORMAL: Rgb<u8> = Rgb([255, 200, 0]);
const HAND_RAY: Rgb<u8> = Rgb([40, 255, 90]);

/// The converged grasp over the rendered view: the object's outline (at
/// contact height), the contacts with their sensed inward normals, and the
/// hand-orientation ray θ_H from the object's centre.
pub fn grasp_picture(
    image: &GrayImage,
    camera: &Camera,
    object: &ObjectSpec,
    contacts: &[SensedContact],
    final_azimuth: Option<f64>,
) -> RgbImage {
    let f = FIGURE_SCALE as f64;
    let mut img = draw::upscale(&draw::to_rgb(image), FIGURE_SCALE);
    let z = object.height / 2.0;
    let px = |p: [f64; 3]| camera.world_to_pixel(p).map(|q| [(q[0] + 0.5) * f - 0.5, (q[1] + 0.5) * f - 0.5]);
    let outline: Vec<[f64; 3]> = match &object.section {
        // A hull is drawn by its plan-view outline at mid-height.
        CrossSection::Polygon(_) | CrossSection::Hull(_) => {
            object.world_vertices().into_iter().map(|v| [v[0], v[1], z]).collect()
        }
        CrossSection::Circle(r) => (0..48)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / 48.0;
                [object.center[0] + r * t.cos(), object.center[1] + r * t.sin(), z]
            })
            .collect(),
    };
    let pts: Vec<[f64; 2]> = outline.into_iter().filter_map(px).collect();
    draw::polygon(&mut img, &pts, OUTLINE);
    let c = [object.center[0], object.center[1], z];
    if let (Some(a), Some(c0)) = (final_azimuth, px(c)) {
        let tip = [c[0] + 0.06 * a.cos(), c[1] + 0.06 * a.sin(), z];
        if let Some(t) = px(tip) {
            draw::line(&mut img, c0, t, HAND_RAY);
            draw::disc(&mut img, c0, 3.0, HAND_RAY);
        }
    }
    for k in contacts {
        let p = k.position;
        let q = [p[0] - 0.012 * k.normal[0], p[1] - 0.012 * k.normal[1], p[2]];
        if let (Some(a), Some(b)) = (px(p), px(q)) {
            draw::line(&mut img, b, a, NORMAL);
            draw::disc(&mut img, a, 4.0, CONTACT);
        }
    }
    img
}

/// Tiles RGB images row by row, `cols` per row, with a white gap of 4 px.
pub fn tile_rgb(images: &[RgbImage], cols: u32) -> RgbImage {
    draw::tile(images, cols, 4, Rgb([255; 3]))
}

/// Each feature drawn on the image (of `examples`) where it matched best.
pub fn features_sheet(features: &[&Feature], examples: &[(GrayImage, Measurements)], cols: u32) -> RgbImage {
    let tiles: Vec<RgbImage> = features
        .iter()
        .filter_map(|f| {
            let best = examples
                .iter()
                .filter_map(|(img, m)| f.evaluate(m).map(|hit| (hit.value, img, m)))
                .max_by(|a, b| a.0.total_cmp(&b.0))?;
            Some(crate::vision::draw::draw_feature(best.1, f, best.2, FIGURE_SCALE))
        })
        .collect();
    if tiles.is_empty() {
        // Nothing learned yet: the plain view, so the file is still a valid picture.
        return examples.first().map_or_else(
            || RgbImage::from_pixel(1, 1, Rgb([255; 3])),
            |(img, _)| draw::upscale(&draw::to_rgb(img), FIGURE_SCALE),
        );
    }
    tile_rgb(&tiles, cols)
}

/// Draws the strongest learned features of both classes on example images into `out/features.png`.
pub fn write_features_png(
    p: &Pipeline<'_>,
    cue: &VisualCue,
    images: &[GrayImage],
    out: &Path,
) -> Result<(), OutputError> {
    let examples: Vec<(GrayImage, Measurements)> =
        images.iter().filter_map(|im| Measurements::new(im, &p.scene.vision).ok().map(|m| (im.clone(), m))).collect();
    let summaries = cue.learner.summaries();
    let mut chosen = Vec::new();
    for class in FingerClass::ALL {
        let mut top: Vec<_> = summaries.iter().filter(|s| s.class == class && s.ksd > 0.0).collect();
        top.sort_by(|a, b| b.times_chosen.cmp(&a.times_chosen).then(b.ksd.total_cmp(&a.ksd)));
        chosen.extend(top.into_iter().take(4).map(|s| &s.structure));
    }
    let sheet = features_sheet(&chosen, &examples, 4);
    write_png_atomic(&out.join("features.png"), &sheet)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiles_lay_out_row_by_row() {
        let a = RgbImage::from_pixel(10, 8, Rgb([1, 2, 3]));
        let s = tile_rgb(&[a.clone(), a.clone(), a], 2);
        assert_eq!(tile_rgb(&[], 3).width(), 0);
        assert_eq!((s.width(), s.height()), (24, 20));
        assert_eq!(*s.get_pixel(14, 0), Rgb([1, 2, 3]));
        assert_eq!(*s.get_pixel(14, 12), Rgb([255; 3]));
    }
}
