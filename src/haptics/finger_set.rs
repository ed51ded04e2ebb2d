//! The four grasp controllers' finger subsets and their pre-shape placements
//! (docs/algorithms.md §2–3; Piater ch. 6.3.1: one grasp controller π_c per finger
//! combination c).

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::angles::wrap_0_2pi;
use crate::hand::{FingerId, Placement, THUMB};

/// A finger subset c: one of the three pairs or the triple.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FingerSet {
    /// Thumb and finger 1 — the experiments' "2 fingers" class.
    Pair01,
    /// Thumb and finger 2.
    Pair02,
    /// The two side-by-side fingers 1 and 2.
    Pair12,
    /// All three fingers — the "3 fingers" class.
    Triple,
}

impl FingerSet {
    /// All four controllers, in a fixed order.
    pub const ALL: [FingerSet; 4] = [FingerSet::Pair01, FingerSet::Pair02, FingerSet::Pair12, FingerSet::Triple];

    /// The fingers of the subset, in placement order (the first is the reference finger).
    pub fn fingers(self) -> &'static [FingerId] {
        match self {
            FingerSet::Pair01 => &[THUMB, 1],
            FingerSet::Pair02 => &[THUMB, 2],
            FingerSet::Pair12 => &[1, 2],
            FingerSet::Triple => &[THUMB, 1, 2],
        }
    }

    /// Number of fingers c (the learner's class: 2 or 3).
    pub fn count(self) -> usize {
        self.fingers().len()
    }

    /// The experiments' controller for a finger class: 2 → (0, 1), 3 → the triple.
    pub fn for_class(fingers: usize) -> Option<Self> {
        match fingers {
            2 => Some(FingerSet::Pair01),
            3 => Some(FingerSet::Triple),
            _ => None,
        }
    }

    /// Azimuth offsets of the fingers around θ_h, in the order of [`fingers`](Self::fingers):
    /// a pair 0 and π (thumb, or finger 1 for the (1,2) pair, at θ_h); the triple 0, 2π/3, 4π/3.
    pub fn offsets(self) -> &'static [f64] {
        match self {
            FingerSet::Pair01 | FingerSet::Pair02 | FingerSet::Pair12 => &[0.0, PI],
            FingerSet::Triple => &[0.0, 2.0 * PI / 3.0, 4.0 * PI / 3.0],
        }
    }

    /// The pre-shape placements for the initial hand azimuth `theta_h` (rad), angles wrapped to [0, 2π).
    pub fn placements(self, theta_h: f64) -> Vec<Placement> {
        self.fingers()
            .iter()
            .zip(self.offsets())
            .map(|(&finger, off)| Placement { finger, azimuth: wrap_0_2pi(theta_h + off) })
            .collect()
    }

    /// Whether `finger` belongs to the subset.
    pub fn contains(self, finger: FingerId) -> bool {
        self.fingers().contains(&finger)
    }

    /// Short name for output (`"01"`, `"02"`, `"12"`, `"012"`).
    pub fn name(self) -> &'static str {
        match self {
            FingerSet::Pair01 => "01",
            FingerSet::Pair02 => "02",
            FingerSet::Pair12 => "12",
            FingerSet::Triple => "012",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn placements_follow_the_stated_offsets() {
        let th = 0.3;
        let p = FingerSet::Pair01.placements(th);
        assert_eq!((p[0].finger, p[1].finger), (0, 1));
        assert!((p[0].azimuth - th).abs() < 1e-15 && (p[1].azimuth - (th + PI)).abs() < 1e-15);
        let p = FingerSet::Pair12.placements(th);
        assert_eq!((p[0].finger, p[1].finger), (1, 2));
        assert!((p[1].azimuth - (th + PI)).abs() < 1e-15);
        let p = FingerSet::Triple.placements(5.0);
        assert_eq!(p.iter().map(|p| p.finger).collect::<Vec<_>>(), vec![0, 1, 2]);
        assert!((p[1].azimuth - wrap_0_2pi(5.0 + 2.0 * PI / 3.0)).abs() < 1e-15);
        assert!((p[2].azimuth - wrap_0_2pi(5.0 + 4.0 * PI / 3.0)).abs() < 1e-12);
        assert!(p.iter().all(|p| (0.0..std::f64::consts::TAU).contains(&p.azimuth)));
    }

    #[test]
    fn classes_map_to_controllers() {
        assert_eq!(FingerSet::for_class(2), Some(FingerSet::Pair01));
        assert_eq!(FingerSet::for_class(3), Some(FingerSet::Triple));
        assert_eq!(FingerSet::for_class(4), None);
        assert!(FingerSet::ALL.iter().all(|s| s.count() == s.offsets().len()));
        assert!(FingerSet::Pair02.contains(2) && !FingerSet::Pair02.contains(1));
    }

    #[test]
    fn wrap_angle_is_in_range() {
        for a in [-7.0, -1e-18, 0.0, 3.0, std::f64::consts::TAU, 100.0] {
            let w = wrap_0_2pi(a);
            assert!((0.0..std::f64::consts::TAU).contains(&w), "{a} → {w}");
        }
    }
}
