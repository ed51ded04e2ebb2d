//! The lift test's transient swing: how far an object held by two fingers turns about the
//! line through its contacts while the lift's peak load exceeds what the fingertips' spin
//! friction can hold (docs/lift_friction.md, "A swing while the load peaks").
//!
//! Point contacts exert no moment about the line through them, so the load's moment about
//! that axis is carried by the soft fingertips' spin friction alone, |τ_i| ≤ μ ρ_i f_i. The
//! load m (g + a(t)) follows the lift: the rigid balance (`rigid_lift_friction`) asks for the
//! friction that carries its peak, but the peak lasts a few tens of milliseconds. Above the
//! patches' capacity the object swings about the axis, decelerated by their kinetic spin
//! friction, and sticks again once the load falls: the lift holds if that swing stays below
//! the rotation bound. About the axis a through p₀:
//!
//! ```text
//! I_a θ̈ = M(t) − μ C sgn θ̇   (sliding)     θ̇ = 0 while |M(t)| ≤ μ C   (stuck)
//! M(t) = a · ((com − p₀) × (−F)) (g + a(t)) / (g + a_peak)     C = Σ ρ_i f_i |n_i · a|
//! I_a = aᵀ I_com a + m |(com − p₀)_⊥|²
//! ```
//!
//! with a(t) the follower's acceleration (`world::lift_profile::LiftLoad`). The least μ whose
//! swing stays below the bound is found by bisection (the swing shrinks as μ grows). The rest
//! of the balance — forces and the moments ⊥ a — must still hold at the peak
//! (`free_grip::free_grip_balance` with the axis).
//!
//! Simplifications: the swing is linearised (the load's arm about the axis is taken as
//! constant; a few degrees change it by under 0.2 %); the spin patches carry the axial moment
//! with their whole capacity although the rest of the balance may use part of it; the
//! normal forces are the commanded ones.

use rapier3d::na::{Matrix3, Vector3};

use super::lift_friction::LiftContact;
use crate::geometry::norm;
use crate::world::lift_profile::LiftLoad;

/// Samples of the follower's acceleration per lift time.
const PROFILE_STEPS: usize = 1000;

/// Bisection steps for the least friction (halving [0, μ_peak] 40 times).
const BISECTION_STEPS: usize = 40;

/// What the transient swing depends on besides the contacts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwingDynamics {
    /// The lift's load over time.
    pub load: LiftLoad,
    /// The object's inertia tensor about its centre of mass (kg·m², world).
    pub inertia: [[f64; 3]; 3],
    /// The largest swing that still counts as held (rad).
    pub max_rotation: f64,
}

/// The swing about the contact axis for one friction coefficient, and what it was computed from.
#[derive(Debug, Clone, PartialEq)]
pub struct Swing {
    /// Moment of the peak load about the contact axis (N·m, signed along `axis`).
    pub peak_moment: f64,
    /// Spin capacity about the axis per unit friction, C = Σ ρ_i f_i |n_i · a| (N·m).
    pub capacity_per_mu: f64,
    /// The object's inertia about the axis (kg·m²).
    pub inertia: f64,
    /// The load factor (g + a(t)) / (g + a_peak) at each sample.
    pub load_factor: Vec<f64>,
    /// Sample interval (s).
    pub dt: f64,
    /// Number of samples the motion runs for (the lift and the hold).
    pub samples: usize,
}

impl Swing {
    /// The swing (rad) at the end of the lift and hold with friction `mu`.
    pub fn angle(&self, mu: f64) -> f64 {
        let cap = mu * self.capacity_per_mu;
        let (mut theta, mut omega) = (0.0f64, 0.0f64);
        for k in 0..self.samples {
            let m = self.peak_moment * self.load_factor.get(k).copied().unwrap_or(0.0);
            if omega == 0.0 && m.abs() <= cap {
                continue;
            }
            let direction = if omega != 0.0 { omega.signum() } else { m.signum() };
            let next = omega + (m - cap * direction) / self.inertia * self.dt;
            // Kinetic friction stops the swing; it does not reverse it within one step.
            omega = if omega != 0.0 && next.signum() != omega.signum() { 0.0 } else { next };
            theta += omega * self.dt;
        }
        theta.abs()
    }

    /// The least friction with which the swing stays below `bound` (rad); ∞ when none does.
    pub fn least_friction(&self, bound: f64) -> f64 {
        if self.angle(0.0) < bound {
            return 0.0;
        }
        let peak = self.load_factor.iter().fold(0.0f64, |m, s| m.max(s.abs())) * self.peak_moment.abs();
        if self.capacity_per_mu.is_nan() || self.capacity_per_mu <= 0.0 {
            return f64::INFINITY;
        }
        // At μ C ≥ the largest moment the patches never slide.
        let (mut lo, mut hi) = (0.0, peak / self.capacity_per_mu);
        for _ in 0..BISECTION_STEPS {
            let mid = 0.5 * (lo + hi);
            if self.angle(mid) < bound {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    }
}

/// The swing of an object held by two `contacts` about the line through them
/// ([`contact_axis`]) with its centre of mass at `center_of_mass`, under the peak load
/// `required_force` (N, world; what the contacts must exert) and `dynamics`. `None` for other
/// than two distinct contacts or non-finite input.
pub fn swing(
    contacts: &[LiftContact],
    center_of_mass: [f64; 3],
    required_force: [f64; 3],
    dynamics: &SwingDynamics,
) -> Option<Swing> {
    let axis = Vector3::from(contact_axis(contacts)?);
    let p0 = Vector3::from(contacts[0].position);
    let com = Vector3::from(center_of_mass);
    let arm = com - p0;
    let peak_moment = axis.dot(&arm.cross(&-Vector3::from(required_force)));
    let capacity_per_mu: f64 = contacts
        .iter()
        .map(|c| c.spin_radius * c.normal_force * Vector3::from(c.normal).normalize().dot(&axis).abs())
        .sum();
    let inertia_com = Matrix3::from_fn(|r, c| dynamics.inertia[r][c]);
    let perp = arm - axis * arm.dot(&axis);
    let load = &dynamics.load;
    let inertia = axis.dot(&(inertia_com * axis)) + load.mass * perp.norm_squared();
    let (dt, accelerations) = load.accelerations(PROFILE_STEPS);
    let peak = load.gravity + load.peak_acceleration();
    let load_factor: Vec<f64> = accelerations.iter().map(|a| (load.gravity + a) / peak).collect();
    let samples = ((load.lift_time + load.hold_time) / dt).round() as usize;
    let finite = peak_moment.is_finite() && capacity_per_mu.is_finite() && inertia.is_finite() && peak.is_finite();
    (finite && inertia > 0.0 && peak > 0.0).then_some(Swing {
        peak_moment,
        capacity_per_mu,
        inertia,
        load_factor,
        dt,
        samples,
    })
}

/// The least μ of a two-finger grip that may swing about its contact axis during the load's
/// peak by less than the bound: the larger of `rest` (the balance without the axial moment)
/// and the swing's least friction; then the smaller of that and `rigid`.
pub fn transient_lift_friction(
    rigid: Option<f64>,
    rest: Option<f64>,
    contacts: &[LiftContact],
    center_of_mass: [f64; 3],
    required_force: [f64; 3],
    dynamics: &SwingDynamics,
) -> Option<f64> {
    let Some(sw) = swing(contacts, center_of_mass, required_force, dynamics) else { return rigid };
    let swing_mu = sw.least_friction(dynamics.max_rotation);
    let transient = rest.map(|r| r.max(swing_mu)).filter(|m| m.is_finite());
    match (rigid, transient) {
        (Some(r), Some(t)) => Some(r.min(t)),
        (r, t) => r.or(t),
    }
}

/// The unit direction from the first to the second of exactly two contacts (the axis a two-
/// finger grip may swing about); `None` for another number of contacts or coincident ones.
pub fn contact_axis(contacts: &[LiftContact]) -> Option<[f64; 3]> {
    let [a, b] = contacts else { return None };
    let d = [0, 1, 2].map(|k| b.position[k] - a.position[k]);
    let length = norm(d);
    (length.is_finite() && length > 1e-12).then(|| d.map(|x| x / length))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A swing under a constant moment `m` for `on` of `n` samples, then none.
    fn step_swing(m: f64, on: usize, n: usize, dt: f64) -> Swing {
        let load_factor = (0..n).map(|k| if k < on { 1.0 } else { 0.0 }).collect();
        Swing { peak_moment: m, capacity_per_mu: 0.01, inertia: 2e-5, load_factor, dt, samples: n }
    }

    #[test]
    fn a_brief_excess_turns_by_the_closed_form_and_then_sticks() {
        // M = 6 mN·m for T = 40 ms against μ C = 5 mN·m (μ = 0.5, C = 10 mN·m), I = 2e-5 kg·m²:
        // θ̈ = (M − μC)/I while the moment lasts, then −μC/I until the swing stops;
        // θ = ½ a₁ T² + (a₁ T)² / (2 a₂).
        let (dt, on, n) = (1e-5, 4000, 40000);
        let sw = step_swing(0.006, on, n, dt);
        let (a1, a2, t) = ((0.006 - 0.005) / 2e-5, 0.005 / 2e-5, on as f64 * dt);
        let expected = 0.5 * a1 * t * t + (a1 * t).powi(2) / (2.0 * a2);
        assert!((sw.angle(0.5) - expected).abs() < 1e-3 * expected, "{} against {expected}", sw.angle(0.5));
        // Enough friction never lets it slide; the least friction for a bound lies between.
        assert_eq!(sw.angle(0.6), 0.0);
        let mu = sw.least_friction(0.5 * expected);
        assert!(mu > 0.5 && mu < 0.6 && (sw.angle(mu) - 0.5 * expected).abs() < 1e-3 * expected, "{mu}");
    }

    #[test]
    fn the_contact_axis_is_that_of_two_distinct_contacts() {
        let c = |x: f64| LiftContact {
            position: [x, 0.0, 0.0],
            normal: [1.0, 0.0, 0.0],
            normal_force: 1.0,
            spin_radius: 0.0,
        };
        assert_eq!(contact_axis(&[c(0.0), c(0.02)]), Some([1.0, 0.0, 0.0]));
        assert_eq!(contact_axis(&[c(0.0), c(0.0)]), None);
        assert_eq!(contact_axis(&[c(0.0), c(0.01), c(0.02)]), None);
    }
}
