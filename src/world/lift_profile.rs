//! The lift test's motion profile, shared by the lift (`physical_hand`) and its prediction's
//! load (docs/lift_friction.md, "Peak acceleration of the minimum-jerk lift").

/// The lift's position profile, the fraction of the lift height reached at the fraction `s`
/// of the lift time: the minimum-jerk polynomial 10 s³ − 15 s⁴ + 6 s⁵ (`s` clamped to [0, 1]).
///
/// Velocity and acceleration are zero at both ends, so the grip is never asked for a sudden
/// inertial force. (A cosine velocity profile, used before, starts with its peak acceleration
/// at once; the compliant contacts let the object lag and then catch up at 13–16 m/s² where
/// the hand moved at 11, so the grasps near the predicted friction slid.)
pub fn lift_profile(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 + s * (-15.0 + 6.0 * s))
}

/// Peak acceleration (m/s²) of [`lift_profile`] over a lift of `height` in `time`:
/// z̈ = (h / T²)(60 s − 180 s² + 120 s³) is largest at s = (3 − √3)/6, where it is
/// (10/√3) h / T² (decelerating equally at s = (3 + √3)/6); the contacts must then exert
/// m (g + a) and m (g − a). For h = 0.05 m and T = 0.15 s, a ≈ 12.8 m/s², more than g.
/// Meaningful for `time` > 0.
pub fn lift_peak_acceleration(height: f64, time: f64) -> f64 {
    10.0 / 3f64.sqrt() * height / (time * time)
}

/// The upward accelerations (m/s²) of a body of mass `mass` that follows the lift of `height`
/// in `time` through a linear spring `stiffness` (N/m) and damper `damping` (N·s/m), starting at
/// rest: m ẍ = k (z − x) + c (ż − ẋ), z the palm's [`lift_profile`]. Sampled every
/// `time / steps` s over the lift and as long again (2 `steps` + 1 values from t = 0),
/// integrated semi-implicitly at that step.
pub fn follower_accelerations(
    height: f64,
    time: f64,
    mass: f64,
    stiffness: f64,
    damping: f64,
    steps: usize,
) -> Vec<f64> {
    let n = steps.max(1);
    let dt = time / n as f64;
    let palm = |t: f64| {
        let s = (t / time).clamp(0.0, 1.0);
        let v = if t < time { height / time * 30.0 * s * s * (1.0 - s) * (1.0 - s) } else { 0.0 };
        (height * lift_profile(s), v)
    };
    let (mut x, mut v) = (0.0f64, 0.0f64);
    (0..=2 * n)
        .map(|k| {
            let (z, vz) = palm(k as f64 * dt);
            let a = (stiffness * (z - x) + damping * (vz - v)) / mass;
            v += a * dt;
            x += v * dt;
            a
        })
        .collect()
}

/// The largest upward acceleration (m/s²) of the follower of [`follower_accelerations`]: the
/// grip's compliance makes the object overshoot the palm's own peak
/// ([`lift_peak_acceleration`]). Integrated at 1/4000 of the lift time.
pub fn follower_peak_acceleration(height: f64, time: f64, mass: f64, stiffness: f64, damping: f64) -> f64 {
    follower_accelerations(height, time, mass, stiffness, damping, 4000).into_iter().fold(0.0, f64::max)
}

/// The lift as the prediction models its load: an object of `mass` (kg) under `gravity`, following the palm's
/// minimum-jerk lift of `height` (m) in `lift_time` (s) through the grip's tangential spring
/// `stiffness` (N/m) and damper `damping` (N·s/m), then held for `hold_time` (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiftLoad {
    /// Lift height (m).
    pub height: f64,
    /// Lift duration (s).
    pub lift_time: f64,
    /// Hold duration after the lift (s).
    pub hold_time: f64,
    /// Object mass (kg).
    pub mass: f64,
    /// The whole grip's tangential stiffness (N/m): fingers × `hand.grip_tangential_stiffness`.
    pub stiffness: f64,
    /// The whole grip's tangential damping (N·s/m).
    pub damping: f64,
    /// Gravitational acceleration (m/s²).
    pub gravity: f64,
}

impl LiftLoad {
    /// The object's largest upward acceleration ([`follower_peak_acceleration`]; m/s²).
    pub fn peak_acceleration(&self) -> f64 {
        follower_peak_acceleration(self.height, self.lift_time, self.mass, self.stiffness, self.damping)
    }

    /// The object's upward accelerations at `steps` samples per lift time, over the lift and as
    /// long again ([`follower_accelerations`]), with the sample interval (s).
    pub fn accelerations(&self, steps: usize) -> (f64, Vec<f64>) {
        let a = follower_accelerations(self.height, self.lift_time, self.mass, self.stiffness, self.damping, steps);
        (self.lift_time / steps.max(1) as f64, a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peak_acceleration_of_the_default_lift() {
        let a = lift_peak_acceleration(0.05, 0.15);
        assert!((a - 12.830005981991683).abs() < 1e-9, "{a}");
        // Twice the time, a quarter of the acceleration.
        assert!((lift_peak_acceleration(0.05, 0.3) - a / 4.0).abs() < 1e-12);
        // The profile's second difference over 75 steps peaks at the closed form (within 0.1 %)
        // and starts from rest: no step in velocity or acceleration.
        let (n, h, t) = (75, 0.05, 0.15);
        let dt = t / n as f64;
        let z = |k: i64| h * lift_profile(k as f64 / n as f64);
        let peak = (1..n as i64).map(|k| (z(k + 1) - 2.0 * z(k) + z(k - 1)) / (dt * dt)).fold(0.0, f64::max);
        assert!((peak / a - 1.0).abs() < 1e-3, "{peak} vs {a}");
        assert!(z(1) / h < 1e-4 && (lift_profile(1.0) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn a_stiff_grip_follows_the_palm_and_a_compliant_one_overshoots_it() {
        let a = lift_peak_acceleration(0.05, 0.15);
        // Critically damped at 1,000 rad/s: the object follows the palm to within 1 %.
        let (m, w) = (0.075, 1000.0);
        let stiff = follower_peak_acceleration(0.05, 0.15, m, m * w * w, 2.0 * m * w);
        assert!((stiff / a - 1.0).abs() < 0.01, "{stiff} vs {a}");
        // Two fingers of the default grip (2 × 1,000 N/m, 2 × 4 N·s/m) on a 75 g cube: it lags
        // and then overshoots, by 17 % (the simulated lift overshoots more, to about 17 m/s²).
        let grip = follower_peak_acceleration(0.05, 0.15, m, 2000.0, 8.0);
        assert!((grip / a - 1.168).abs() < 0.005, "{grip} vs {a}");
        // Linear: twice the height, twice the acceleration.
        let twice = follower_peak_acceleration(0.1, 0.15, m, 2000.0, 8.0);
        assert!((twice / grip - 2.0).abs() < 1e-9, "{twice} vs {grip}");
    }
}
