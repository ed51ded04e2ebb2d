//! Features as data: a primitive or a geometric compound of any number of primitives
//! (dissertation §3.5.1, Algorithm 3.6), and their value in an image (Eq. 3.14).

use serde::{Deserialize, Serialize};

use super::features::{push_vector, PrimitiveKind};
use super::measurements::Measurements;

/// One primitive's stored response vector (2 values for an edgel, 15 for a texel).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Primitive {
    /// Edgel or texel.
    pub kind: PrimitiveKind,
    /// The rotation- and scale-normalised response vector.
    pub response: Vec<f64>,
}

/// The attitude of subfeature i relative to subfeature i−1 (Algorithm 3.6, step 3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Link {
    /// d_i: distance in units of the previous subfeature's scale σ_{i−1}.
    pub distance: f64,
    /// φ_i: direction of the displacement relative to θ_{i−1} (radians).
    pub direction: f64,
    /// Δθ_i: orientation of subfeature i relative to θ_{i−1} (radians).
    pub rotation: f64,
    /// Δσ_i = σ_i / σ_{i−1}.
    pub scale_ratio: f64,
}

/// A pattern feature: a reference primitive (subfeature 0) followed by linked primitives.
/// With an empty chain it is a primitive feature.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Feature {
    /// Subfeature 0, measured at a salient point of its kind.
    pub reference: Primitive,
    /// Subfeatures 1.., each placed relative to its predecessor.
    pub chain: Vec<(Link, Primitive)>,
}

/// Where and how well a feature matches an image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeatureMatch {
    /// f_f(I) = max over reference points of max(0, normalised inner product).
    pub value: f64,
    /// θ_0 at the best match (radians, [0, 2π)).
    pub orientation: f64,
    /// Reference point position [x, y] (pixels).
    pub position: [f64; 2],
    /// Reference point scale σ_0 (pixels).
    pub scale: f64,
    /// Index of the reference point in `Measurements::salient_points()`.
    pub reference: usize,
}

/// The placement of one subfeature in an image (Algorithm 3.6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// [x, y] in pixels.
    pub position: [f64; 2],
    /// θ_i (radians).
    pub orientation: f64,
    /// σ_i (pixels).
    pub scale: f64,
}

impl Link {
    /// The placement of the next subfeature given the previous one (Algorithm 3.6, step 3).
    pub fn apply(&self, prev: &Placement) -> Placement {
        let a = prev.orientation + self.direction;
        let r = prev.scale * self.distance;
        Placement {
            position: [prev.position[0] + r * a.cos(), prev.position[1] + r * a.sin()],
            orientation: prev.orientation + self.rotation,
            scale: prev.scale * self.scale_ratio,
        }
    }

    /// The link that places `next` relative to `prev`.
    pub fn between(prev: &Placement, next: &Placement) -> Self {
        let (dx, dy) = (next.position[0] - prev.position[0], next.position[1] - prev.position[1]);
        let tau = std::f64::consts::TAU;
        Self {
            distance: dx.hypot(dy) / prev.scale,
            direction: (dy.atan2(dx) - prev.orientation).rem_euclid(tau),
            rotation: (next.orientation - prev.orientation).rem_euclid(tau),
            scale_ratio: next.scale / prev.scale,
        }
    }
}

impl Feature {
    /// The number of primitives.
    pub fn len(&self) -> usize {
        1 + self.chain.len()
    }

    /// Never empty: there is always a reference primitive.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// True when every stored vector has its kind's length and every number is finite.
    pub fn is_well_formed(&self) -> bool {
        let ok = |p: &Primitive| p.response.len() == p.kind.len() && p.response.iter().all(|v| v.is_finite());
        ok(&self.reference)
            && self.chain.iter().all(|(l, p)| {
                ok(p)
                    && [l.distance, l.direction, l.rotation, l.scale_ratio].iter().all(|v| v.is_finite())
                    && l.scale_ratio > 0.0
            })
    }

    /// The placements of all subfeatures when the reference sits at salient point `reference`.
    pub fn placements(&self, m: &Measurements, reference: usize) -> Vec<Placement> {
        let p = &m.salient_points()[reference];
        let mut cur = Placement { position: [p.x, p.y], orientation: p.orientation, scale: p.scale };
        let mut out = vec![cur];
        for (l, _) in &self.chain {
            cur = l.apply(&cur);
            out.push(cur);
        }
        out
    }

    /// The value of the feature at salient point `reference` (Algorithm 3.6 then Eq. 3.13).
    pub fn value_at(&self, m: &Measurements, reference: usize, buf: &mut Vec<f64>) -> f64 {
        let p = &m.salient_points()[reference];
        let own = m.own_vector(reference);
        let (mut ab, mut aa, mut bb) = (0.0, 0.0, 0.0);
        let mut acc = |f: &[f64], g: &[f64]| {
            for (x, y) in f.iter().zip(g) {
                ab += x * y;
                aa += x * x;
                bb += y * y;
            }
        };
        acc(&self.reference.response, own);
        let mut cur = Placement { position: [p.x, p.y], orientation: p.orientation, scale: p.scale };
        let ss = m.scale_space();
        for (l, prim) in &self.chain {
            cur = l.apply(&cur);
            buf.clear();
            push_vector(ss, prim.kind, cur.position[0], cur.position[1], cur.scale, cur.orientation, buf);
            acc(&prim.response, buf);
        }
        if aa <= 0.0 || bb <= 0.0 {
            0.0
        } else {
            (ab / (aa * bb).sqrt()).max(0.0)
        }
    }

    /// f_f(I): the best match over the salient points of the reference's kind, or `None`
    /// when the image has no such point or the feature is malformed.
    ///
    /// The value is that of [`Self::value_at`] maximised over the reference points, the first
    /// point (in [`Measurements::indices_of`] order) winning ties. A compound is evaluated by
    /// branch and bound, with the same result bit for bit: after its first subfeatures are
    /// matched at a point, Cauchy–Schwarz bounds the value the point can still reach, whatever
    /// the image holds where the rest fall,
    ///
    /// v ≤ √(max(0, a·b)²/‖b‖² + ‖a_rest‖²) / ‖a‖,
    ///
    /// (a: the stored vectors, a_rest: those not yet matched, b: the image's vectors matched
    /// so far). The search is best first: the point whose bound is highest is matched one
    /// subfeature further, until the highest bound left falls below the best complete value by
    /// a margin (10⁻⁹) far above the rounding error of either. The expensive part of a
    /// compound — steering the filters at every linked placement — is so skipped wherever it
    /// cannot change the maximum.
    pub fn evaluate(&self, m: &Measurements) -> Option<FeatureMatch> {
        self.evaluate_above(m, f64::NEG_INFINITY)
    }

    /// [`Self::evaluate`] when its value exceeds `floor`, else None: the same match, found by
    /// a search that also drops every point whose bound falls below the floor.
    pub fn evaluate_above(&self, m: &Measurements, floor: f64) -> Option<FeatureMatch> {
        if !self.is_well_formed() {
            return None;
        }
        let mut buf = Vec::with_capacity(15);
        let mut best: Option<(f64, usize)> = None;
        if self.chain.is_empty() {
            for &i in m.indices_of(self.reference.kind) {
                let v = self.value_at(m, i, &mut buf);
                if best.is_none_or(|(bv, _)| v > bv) {
                    best = Some((v, i));
                }
            }
        } else {
            best = self.best_bounded(m, &mut buf, floor);
        }
        best.filter(|b| floor == f64::NEG_INFINITY || b.0 > floor).map(|(value, i)| {
            let p = &m.salient_points()[i];
            FeatureMatch { value, orientation: p.orientation, position: [p.x, p.y], scale: p.scale, reference: i }
        })
    }

    /// The branch-and-bound maximisation of [`Self::evaluate`] for a compound: (value, point).
    /// Points whose value cannot exceed `floor` are dropped too (−∞: none).
    fn best_bounded(&self, m: &Measurements, buf: &mut Vec<f64>, floor: f64) -> Option<(f64, usize)> {
        const MARGIN: f64 = 1e-9;
        let norm2 = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>();
        // ‖a_rest‖² after the reference and after each linked subfeature, and ‖a‖².
        let mut rest: Vec<f64> = self.chain.iter().map(|(_, p)| norm2(&p.response)).collect();
        for j in (0..rest.len().saturating_sub(1)).rev() {
            rest[j] += rest[j + 1];
        }
        rest.push(0.0);
        let total = norm2(&self.reference.response) + rest[0];
        if total <= 0.0 {
            // Every value is 0: the first point wins.
            return m.indices_of(self.reference.kind).first().map(|&i| (0.0, i));
        }
        // The squared bound (·)², compared with the square of (best − margin).
        let bound2 = |ab: f64, bb: f64, rest: f64| {
            let matched = if bb > 0.0 { ab.max(0.0).powi(2) / bb } else { 0.0 };
            (matched + rest) / total
        };
        // A point is dropped when its bound falls below the best complete value, or below the
        // floor, by the margin.
        let floor_cut = if floor > MARGIN { (floor - MARGIN).powi(2) } else { f64::NEG_INFINITY };
        let below = |b2: f64, best: Option<(f64, usize, usize)>| {
            b2 < floor_cut || best.is_some_and(|b| b.0 > MARGIN && b2 < (b.0 - MARGIN).powi(2))
        };
        // Best first: every point starts with its reference sums (in the accumulation order of
        // `value_at`); the point with the highest bound is matched one subfeature further, until
        // the highest bound left cannot reach the best complete value.
        struct Partial {
            order: usize,
            point: usize,
            cur: Placement,
            sums: (f64, f64, f64),
            depth: usize,
        }
        let mut states: Vec<Partial> = Vec::with_capacity(m.indices_of(self.reference.kind).len());
        let mut heap = std::collections::BinaryHeap::with_capacity(states.capacity());
        for (order, &i) in m.indices_of(self.reference.kind).iter().enumerate() {
            let (ab, aa, bb) = accumulate((0.0, 0.0, 0.0), &self.reference.response, m.own_vector(i));
            let p = &m.salient_points()[i];
            let cur = Placement { position: [p.x, p.y], orientation: p.orientation, scale: p.scale };
            // Bounds are ≥ 0, so their bits order them; among equal bounds the first point first.
            heap.push((bound2(ab, bb, rest[0]).to_bits(), std::cmp::Reverse(order), states.len()));
            states.push(Partial { order, point: i, cur, sums: (ab, aa, bb), depth: 0 });
        }
        let ss = m.scale_space();
        // (value, order, point) of the best complete value so far.
        let mut best: Option<(f64, usize, usize)> = None;
        while let Some((b2, _, k)) = heap.pop() {
            if below(f64::from_bits(b2), best) {
                break;
            }
            let st = &mut states[k];
            let (l, prim) = &self.chain[st.depth];
            st.cur = l.apply(&st.cur);
            buf.clear();
            push_vector(ss, prim.kind, st.cur.position[0], st.cur.position[1], st.cur.scale, st.cur.orientation, buf);
            let (ab, aa, bb) = accumulate(st.sums, &prim.response, buf);
            st.sums = (ab, aa, bb);
            st.depth += 1;
            if st.depth == self.chain.len() {
                let v = if aa <= 0.0 || bb <= 0.0 { 0.0 } else { (ab / (aa * bb).sqrt()).max(0.0) };
                if best.is_none_or(|b| v > b.0 || (v == b.0 && st.order < b.1)) {
                    best = Some((v, st.order, st.point));
                }
            } else {
                let b2 = bound2(ab, bb, rest[st.depth]);
                if !below(b2, best) {
                    heap.push((b2.to_bits(), std::cmp::Reverse(st.order), k));
                }
            }
        }
        best.map(|b| (b.0, b.2))
    }
}

/// Adds a's and b's products, element by element in order, to the sums (a·b, a·a, b·b).
fn accumulate(sums: (f64, f64, f64), a: &[f64], b: &[f64]) -> (f64, f64, f64) {
    let (mut ab, mut aa, mut bb) = sums;
    for (x, y) in a.iter().zip(b) {
        ab += x * y;
        aa += x * x;
        bb += y * y;
    }
    (ab, aa, bb)
}
