//! The idealised hand: an exact geometric implementation of [`Fingertips`]
//! for tests and fast analytic experiments. It is **not** the physics.
//!
//! Each fingertip is a point (or, optionally, a sphere of radius
//! `tip_radius`) that moves along horizontal straight lines; a guarded
//! approach travels toward the vertical axis through the grasp centre and
//! stops at the first contact with the analytic prism of an [`ObjectSpec`]
//! (its world cross-section, extruded from z = 0 to its height). The object
//! never moves, contacts are exact unless sensor noise is asked for, the touch force is the
//! constant `touch_force`, and a probe retracts the tip `lift_off` back along
//! its approach direction, displaces it by Δ, and approaches again.
//!
//! Normals: on a face, the face's inward normal. A point tip hitting a
//! polygon vertex exactly gets the normal of a *rounded-edge model* in the
//! limit of vanishing rounding radius: the corner is replaced by a circular
//! arc of radius ρ → 0 tangent to both faces, and the normal is the arc's
//! normal where the approach ray meets it (for an approach along the corner's
//! bisector, the bisector; a ray that would miss the arc gets the normal of
//! the face it meets). A sphere tip of radius r > 0 touches a vertex with the
//! normal from the tip centre to the vertex — the same rounded-edge model
//! with ρ = r — which makes edge contacts a finite-probability event.

use super::plane::{
    closest_on_polygon, inside_polygon, outward_normal, ray_circle, ray_segment, rounded_vertex_normal,
};
use crate::geometry::dot2 as dot;
use crate::hand::{Approach, FingerId, Fingertips, MotionError, Placement, SensedContact};
use crate::object::{CrossSection, ObjectSpec};
use crate::params::{check_range, Checked, ParamError, Validate};
use crate::rng::{standard_normal, PreshapeRng};
use rand::SeedableRng;

/// Number of fingers of the Stanford/JPL hand.
const FINGERS: usize = 3;

/// Settings of the idealised hand.
#[derive(Debug, Clone, PartialEq)]
pub struct GeometricHandParams {
    /// Fingertip radius (m); 0 for point fingertips (the default).
    pub tip_radius: f64,
    /// Retraction back along the approach direction before a probe's displacement (m).
    pub lift_off: f64,
    /// Normal force reported by every contact (N): the touch threshold.
    pub touch_force: f64,
    /// Longest guarded approach (m); the approach also stops (a miss) at the centre axis.
    pub max_travel: f64,
    /// Std of zero-mean Gaussian noise on every reported contact position, per axis (m); 0 = exact.
    pub position_noise: f64,
    /// Std of the angular noise on every reported normal (deg); 0 = exact.
    pub normal_noise_deg: f64,
    /// Seed of the sensor-noise stream (only used when a noise std is positive).
    pub noise_seed: u64,
}

impl Default for GeometricHandParams {
    fn default() -> Self {
        Self {
            tip_radius: 0.0,
            lift_off: 0.005,
            touch_force: 0.2,
            max_travel: 0.2,
            position_noise: 0.0,
            normal_noise_deg: 0.0,
            noise_seed: 0,
        }
    }
}

impl Validate for GeometricHandParams {
    /// Checks every range.
    fn validate(&self) -> Result<(), ParamError> {
        check_range("tip_radius", self.tip_radius, 0.0, 0.05)?;
        check_range("lift_off", self.lift_off, 0.0, 0.05)?;
        check_range("touch_force", self.touch_force, 0.0, 100.0)?;
        check_range("max_travel", self.max_travel, 1e-3, 10.0)?;
        check_range("position_noise", self.position_noise, 0.0, 0.01)?;
        check_range("normal_noise_deg", self.normal_noise_deg, 0.0, 30.0)
    }
}

/// The analytic cross-section in world x/y.
#[derive(Debug, Clone, PartialEq)]
enum Section {
    /// Convex polygon, counter-clockwise.
    Polygon(Vec<[f64; 2]>),
    /// Circle: centre and radius.
    Circle([f64; 2], f64),
}

/// One finger's state.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Finger {
    /// Whether the current pre-shape placed this finger.
    placed: bool,
    /// Tip centre (world, m).
    tip: [f64; 3],
    /// The current contact, if touching.
    contact: Option<SensedContact>,
}

/// The idealised geometric hand around one static object.
#[derive(Debug, Clone)]
pub struct GeometricHand {
    section: Section,
    height: f64,
    params: GeometricHandParams,
    center: [f64; 2],
    fingers: [Finger; FINGERS],
    noise: PreshapeRng,
}

impl GeometricHand {
    /// A hand around the (static) object `spec`.
    pub fn new(spec: &ObjectSpec, params: GeometricHandParams) -> Result<Self, ParamError> {
        let params = Checked::new(params)?.into_inner();
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let ok = match &spec.section {
            CrossSection::Polygon(vs) => vs.len() >= 3 && vs.iter().all(|v| finite(v)),
            CrossSection::Circle(r) => r.is_finite() && *r > 0.0,
            CrossSection::Hull(ps) => ps.len() >= 4 && ps.iter().all(|v| finite(v)),
        };
        let height_ok = spec.height.is_finite() && spec.height > 0.0;
        if !(ok && finite(&spec.center) && height_ok) {
            return Err(ParamError::new("object", "degenerate cross-section, centre or height"));
        }
        let section = match &spec.section {
            // A hull is idealised as the prism of its plan-view outline (simplification: this
            // geometric hand knows prisms only; the physical world uses the hull itself).
            CrossSection::Polygon(_) | CrossSection::Hull(_) => Section::Polygon(spec.world_vertices()),
            CrossSection::Circle(r) => Section::Circle(spec.center, *r),
        };
        let idle = Finger { placed: false, tip: [0.0; 3], contact: None };
        let noise = PreshapeRng::seed_from_u64(params.noise_seed);
        Ok(Self { section, height: spec.height, params, center: spec.center, fingers: [idle; FINGERS], noise })
    }

    /// The tip centre of `finger` (world, m), if it exists.
    pub fn tip(&self, finger: FingerId) -> Option<[f64; 3]> {
        self.fingers.get(finger).map(|f| f.tip)
    }

    /// The hand's settings.
    pub fn params(&self) -> &GeometricHandParams {
        &self.params
    }

    /// A sensor reading of the exact contact `c`: fresh Gaussian noise on the
    /// position and a normal tilted by an isotropic perturbation of the given angular std.
    fn noisy(&mut self, mut c: SensedContact) -> SensedContact {
        let (sp, sn) = (self.params.position_noise, self.params.normal_noise_deg.to_radians());
        if sp > 0.0 {
            for x in &mut c.position {
                *x += sp * standard_normal(&mut self.noise);
            }
        }
        if sn > 0.0 {
            let mut n = c.normal;
            for x in &mut n {
                *x += sn * standard_normal(&mut self.noise);
            }
            let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            if l > 1e-9 {
                c.normal = n.map(|x| x / l);
            }
        }
        c
    }

    fn finger_mut(&mut self, finger: FingerId) -> Result<&mut Finger, MotionError> {
        match self.fingers.get_mut(finger) {
            Some(f) if f.placed => Ok(f),
            _ => Err(MotionError::NotPreshaped(finger)),
        }
    }

    /// Horizontal distance from `q` to the (dilated) cross-section: ≤ 0 inside.
    fn clearance(&self, q: [f64; 2]) -> f64 {
        let r = self.params.tip_radius;
        match &self.section {
            Section::Circle(c, rad) => (q[0] - c[0]).hypot(q[1] - c[1]) - rad - r,
            Section::Polygon(vs) => {
                let (cp, _) = closest_on_polygon(vs, q);
                let d = (q[0] - cp[0]).hypot(q[1] - cp[1]);
                if inside_polygon(vs, q) {
                    -d - r
                } else {
                    d - r
                }
            }
        }
    }

    /// The guarded approach of the tip at `tip` toward the centre axis.
    fn approach_from(&self, finger: FingerId, tip: [f64; 3]) -> (Approach, [f64; 3]) {
        let q = [tip[0], tip[1]];
        let to_axis = [self.center[0] - q[0], self.center[1] - q[1]];
        let dist = to_axis[0].hypot(to_axis[1]);
        let limit = dist.min(self.params.max_travel);
        let in_height = (0.0..=self.height).contains(&tip[2]);
        if dist < 1e-12 || !in_height || !tip.iter().all(|x| x.is_finite()) {
            return (Approach::Miss { travel: 0.0 }, tip);
        }
        let u = [to_axis[0] / dist, to_axis[1] / dist];
        let hit = if self.clearance(q) <= 0.0 { Some(0.0) } else { self.first_hit(q, u) };
        match hit {
            Some(t) if t <= limit => {
                let m = [q[0] + t * u[0], q[1] + t * u[1]];
                let (point, normal) = self.contact_at(m, u);
                let contact = SensedContact {
                    finger,
                    position: [point[0], point[1], tip[2]],
                    normal: [normal[0], normal[1], 0.0],
                    force: self.params.touch_force,
                };
                (Approach::Touch(contact), [m[0], m[1], tip[2]])
            }
            _ => (Approach::Miss { travel: limit }, [q[0] + limit * u[0], q[1] + limit * u[1], tip[2]]),
        }
    }

    /// Smallest t ≥ 0 at which the tip centre q + t·u touches the object.
    fn first_hit(&self, q: [f64; 2], u: [f64; 2]) -> Option<f64> {
        let r = self.params.tip_radius;
        match &self.section {
            Section::Circle(c, rad) => ray_circle(q, u, *c, rad + r),
            Section::Polygon(vs) => {
                let n = vs.len();
                let mut best: Option<f64> = None;
                let mut keep = |t: Option<f64>| {
                    if let Some(t) = t {
                        if best.is_none_or(|b| t < b) {
                            best = Some(t);
                        }
                    }
                };
                for i in 0..n {
                    let (a, b) = (vs[i], vs[(i + 1) % n]);
                    let no = outward_normal(a, b);
                    if dot(u, no) >= 0.0 {
                        continue; // the ray cannot enter through this face
                    }
                    let (a2, b2) = ([a[0] + r * no[0], a[1] + r * no[1]], [b[0] + r * no[0], b[1] + r * no[1]]);
                    keep(ray_segment(q, u, a2, b2));
                    if r > 0.0 {
                        keep(ray_circle(q, u, a, r));
                    }
                }
                best
            }
        }
    }

    /// Contact point on the object and inward normal for the tip centre `m` touching it.
    fn contact_at(&self, m: [f64; 2], u: [f64; 2]) -> ([f64; 2], [f64; 2]) {
        match &self.section {
            Section::Circle(c, rad) => {
                let (dx, dy) = (c[0] - m[0], c[1] - m[1]);
                let d = dx.hypot(dy);
                if d < 1e-15 {
                    return (m, u);
                }
                let n = [dx / d, dy / d];
                ([c[0] - rad * n[0], c[1] - rad * n[1]], n)
            }
            Section::Polygon(vs) => {
                let (cp, edge) = closest_on_polygon(vs, m);
                let d = (cp[0] - m[0]).hypot(cp[1] - m[1]);
                if self.params.tip_radius > 0.0 && d > 1e-12 {
                    return (cp, [(cp[0] - m[0]) / d, (cp[1] - m[1]) / d]);
                }
                // Point tip on the boundary: a face, or a vertex (rounded-edge limit).
                let n = vs.len();
                let (a, b) = (vs[edge], vs[(edge + 1) % n]);
                let len = (b[0] - a[0]).hypot(b[1] - a[1]);
                let tol = 1e-9 * len;
                let da = (cp[0] - a[0]).hypot(cp[1] - a[1]);
                let db = (cp[0] - b[0]).hypot(cp[1] - b[1]);
                let no = if da <= tol {
                    let prev = vs[(edge + n - 1) % n];
                    rounded_vertex_normal(outward_normal(prev, a), outward_normal(a, b), u)
                } else if db <= tol {
                    let next = vs[(edge + 2) % n];
                    rounded_vertex_normal(outward_normal(a, b), outward_normal(b, next), u)
                } else {
                    outward_normal(a, b)
                };
                (cp, [-no[0], -no[1]])
            }
        }
    }
}

impl Fingertips for GeometricHand {
    fn preshape(&mut self, center: [f64; 2], z: f64, radius: f64, placements: &[Placement]) -> Result<(), MotionError> {
        let bad = |finger, why: &str| MotionError::Unreachable { finger, why: why.to_string() };
        for p in placements {
            if p.finger >= FINGERS {
                return Err(bad(p.finger, "no such finger"));
            }
            if !(center.iter().all(|x| x.is_finite()) && z.is_finite() && radius > 0.0 && p.azimuth.is_finite()) {
                return Err(bad(p.finger, "non-finite or non-positive pre-shape"));
            }
            let tip = [center[0] + radius * p.azimuth.cos(), center[1] + radius * p.azimuth.sin()];
            if (0.0..=self.height).contains(&z) && self.clearance(tip) <= 0.0 {
                return Err(bad(p.finger, "pre-shape position inside the object"));
            }
        }
        self.center = center;
        for f in &mut self.fingers {
            *f = Finger { placed: false, tip: [0.0; 3], contact: None };
        }
        for p in placements {
            let tip = [center[0] + radius * p.azimuth.cos(), center[1] + radius * p.azimuth.sin(), z];
            self.fingers[p.finger] = Finger { placed: true, tip, contact: None };
        }
        Ok(())
    }

    fn approach(&mut self, finger: FingerId) -> Result<Approach, MotionError> {
        let tip = self.finger_mut(finger)?.tip;
        let (result, tip) = self.approach_from(finger, tip);
        let f = self.finger_mut(finger)?;
        f.tip = tip;
        f.contact = match result {
            Approach::Touch(c) => Some(c),
            Approach::Miss { .. } => None,
        };
        Ok(match result {
            Approach::Touch(c) => Approach::Touch(self.noisy(c)),
            miss => miss,
        })
    }

    fn probe(&mut self, finger: FingerId, delta: [f64; 3]) -> Result<Approach, MotionError> {
        let lift = self.params.lift_off;
        let center = self.center;
        let f = self.finger_mut(finger)?;
        let mut tip = f.tip;
        if f.contact.take().is_some() {
            // Retract straight back along the approach direction (away from the axis).
            let (dx, dy) = (tip[0] - center[0], tip[1] - center[1]);
            let d = dx.hypot(dy);
            if d > 1e-12 {
                tip[0] += lift * dx / d;
                tip[1] += lift * dy / d;
            }
        }
        for k in 0..3 {
            tip[k] += delta[k];
        }
        f.tip = tip;
        self.approach(finger)
    }

    fn sense(&mut self, finger: FingerId) -> Option<SensedContact> {
        let c = self.fingers.get(finger).and_then(|f| f.contact)?;
        Some(self.noisy(c))
    }
}

#[cfg(test)]
#[path = "geometric_hand_tests.rs"]
mod tests;
