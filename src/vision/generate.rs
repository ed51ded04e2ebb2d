//! The learner's feature generators (dissertation §6.3): propose a new feature from an image,
//! or expand an existing one by a nearby salient primitive at its strongest occurrence.

use rand::RngExt;

use super::compound::{Feature, Link, Placement, Primitive};
use super::features::{push_vector, PrimitiveKind};
use super::measurements::Measurements;
use super::params::VisionParams;

fn primitive_at(m: &Measurements, i: usize) -> Primitive {
    let kind = PrimitiveKind::of(m.salient_points()[i].kind);
    Primitive { kind, response: m.own_vector(i).to_vec() }
}

fn placement_of(m: &Measurements, i: usize) -> Placement {
    let p = &m.salient_points()[i];
    Placement { position: [p.x, p.y], orientation: p.orientation, scale: p.scale }
}

/// Salient points (any kind, or edgels only) within [min_distance, radius] of `at`.
fn neighbours(m: &Measurements, at: [f64; 2], edgels_only: bool, p: &VisionParams) -> Vec<usize> {
    let pts = m.salient_points();
    let pool: Vec<usize> =
        if edgels_only { m.indices_of(PrimitiveKind::Edgel).to_vec() } else { (0..pts.len()).collect() };
    pool.into_iter()
        .filter(|&j| {
            let d = (pts[j].x - at[0]).hypot(pts[j].y - at[1]);
            d >= p.compound_min_distance && d <= p.compound_radius
        })
        .collect()
}

/// A texel feature at a random salient texel.
pub fn sample_texel(m: &Measurements, rng: &mut impl RngExt) -> Option<Feature> {
    let tex = m.indices_of(PrimitiveKind::Texel);
    if tex.is_empty() {
        return None;
    }
    let i = tex[rng.random_range(0..tex.len())];
    Some(Feature { reference: primitive_at(m, i), chain: Vec::new() })
}

/// A two-edgel geometric compound: a random salient edgel and a random salient edgel near it.
pub fn sample_edgel_pair(m: &Measurements, p: &VisionParams, rng: &mut impl RngExt) -> Option<Feature> {
    let ed = m.indices_of(PrimitiveKind::Edgel);
    if ed.is_empty() {
        return None;
    }
    // A few tries in case the first reference has no neighbour in range.
    for _ in 0..8 {
        let i = ed[rng.random_range(0..ed.len())];
        let pi = placement_of(m, i);
        let near = neighbours(m, pi.position, true, p);
        if near.is_empty() {
            continue;
        }
        let j = near[rng.random_range(0..near.len())];
        return Some(Feature {
            reference: primitive_at(m, i),
            chain: vec![(Link::between(&pi, &placement_of(m, j)), primitive_at(m, j))],
        });
    }
    None
}

/// A new feature from the image: a random texel (probability `texel_probability`) or a
/// geometric compound of two nearby salient edgels; falls back to the other kind if needed.
pub fn sample_feature(m: &Measurements, p: &VisionParams, rng: &mut impl RngExt) -> Option<Feature> {
    if rng.random::<f64>() < p.texel_probability {
        sample_texel(m, rng).or_else(|| sample_edgel_pair(m, p, rng))
    } else {
        sample_edgel_pair(m, p, rng).or_else(|| sample_texel(m, rng))
    }
}

/// `feature` with one more subfeature (None once it has `max_primitives`, or when nothing can
/// be linked): at the feature's strongest occurrence in `m`, a random
/// salient edgel or texel near the last subfeature's position is appended, linked to it, with
/// its response measured at its own position, scale and orientation.
pub fn expand_feature(feature: &Feature, m: &Measurements, p: &VisionParams, rng: &mut impl RngExt) -> Option<Feature> {
    if feature.len() >= p.max_primitives {
        return None;
    }
    let best = feature.evaluate(m)?;
    let places = feature.placements(m, best.reference);
    let last = *places.last()?;
    let near = neighbours(m, last.position, false, p);
    if near.is_empty() {
        return None;
    }
    let j = near[rng.random_range(0..near.len())];
    let next = placement_of(m, j);
    let kind = PrimitiveKind::of(m.salient_points()[j].kind);
    let mut response = Vec::with_capacity(kind.len());
    push_vector(m.scale_space(), kind, next.position[0], next.position[1], next.scale, next.orientation, &mut response);
    let mut out = feature.clone();
    out.chain.push((Link::between(&last, &next), Primitive { kind, response }));
    Some(out)
}
