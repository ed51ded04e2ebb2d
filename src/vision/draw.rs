//! Overlays in the style of the dissertation's Fig. 3.9 (salient points) and of the papers'
//! Fig. 10 (a compound feature at its best match).

use image::{GrayImage, Rgb, RgbImage};

use super::compound::{Feature, Placement};
use super::features::PrimitiveKind;
use super::measurements::Measurements;
use super::salient::{SalientKind, SalientPoint};
use crate::draw;

const EDGEL: Rgb<u8> = Rgb([40, 120, 255]);
const BLOB: Rgb<u8> = Rgb([255, 80, 40]);
const CORNER: Rgb<u8> = Rgb([40, 220, 60]);
const LINK: Rgb<u8> = Rgb([255, 220, 0]);

fn sc(p: [f64; 2], f: f64) -> [f64; 2] {
    // Pixel centres of the upscaled image.
    [(p[0] + 0.5) * f - 0.5, (p[1] + 0.5) * f - 0.5]
}

/// Draws one primitive marker: an edgel as a segment ⟂ the gradient of half-length σ, a blob
/// as a circle and a corner as a square of radius σ, each with a centre line along θ.
fn marker(img: &mut RgbImage, kind: SalientKind, at: [f64; 2], sigma: f64, theta: f64, f: f64, color: Rgb<u8>) {
    let c = sc(at, f);
    let r = sigma * f;
    let (ct, st) = (theta.cos(), theta.sin());
    match kind {
        SalientKind::Edgel => draw::line(img, [c[0] + r * st, c[1] - r * ct], [c[0] - r * st, c[1] + r * ct], color),
        SalientKind::Blob => {
            draw::circle(img, c, r, color);
            draw::line(img, c, [c[0] + r * ct, c[1] + r * st], color);
        }
        SalientKind::Corner => {
            draw::square(img, c, r, color);
            draw::line(img, c, [c[0] + r * ct, c[1] + r * st], color);
        }
    }
}

/// The salient edgels and texels over the image, upscaled by `factor` (like Fig. 3.9:
/// edgels blue, blobs red circles, corners green squares; marker radius = scale).
pub fn draw_salient(image: &GrayImage, m: &Measurements, factor: u32) -> RgbImage {
    let f = factor.max(1) as f64;
    let mut img = draw::upscale(&draw::to_rgb(image), factor);
    for p in m.salient_points() {
        let SalientPoint { kind, x, y, scale, orientation, .. } = *p;
        let color = match kind {
            SalientKind::Edgel => EDGEL,
            SalientKind::Blob => BLOB,
            SalientKind::Corner => CORNER,
        };
        marker(&mut img, kind, [x, y], scale, orientation, f, color);
    }
    img
}

/// The feature at its best match: every subfeature at its placement (edgels as segments,
/// texels as circles), consecutive subfeatures joined by their geometric links. Without a
/// match the plain (upscaled) image is returned.
pub fn draw_feature(image: &GrayImage, feature: &Feature, m: &Measurements, factor: u32) -> RgbImage {
    let f = factor.max(1) as f64;
    let mut img = draw::upscale(&draw::to_rgb(image), factor);
    let Some(best) = feature.evaluate(m) else { return img };
    let places: Vec<Placement> = feature.placements(m, best.reference);
    for w in places.windows(2) {
        draw::line(&mut img, sc(w[0].position, f), sc(w[1].position, f), LINK);
    }
    let kinds = std::iter::once(feature.reference.kind).chain(feature.chain.iter().map(|(_, p)| p.kind));
    for (i, (pl, kind)) in places.iter().zip(kinds).enumerate() {
        let (k, color) = match kind {
            PrimitiveKind::Edgel => (SalientKind::Edgel, EDGEL),
            PrimitiveKind::Texel => (SalientKind::Blob, BLOB),
        };
        marker(&mut img, k, pl.position, pl.scale, pl.orientation, f, if i == 0 { LINK } else { color });
    }
    img
}
