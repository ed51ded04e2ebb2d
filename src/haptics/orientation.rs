//! Hand orientation θ_H of a grasp configuration (Piater Fig. 6.7, docs/algorithms.md §3).
//!
//! A pair: the azimuth of the vector from the second finger's contact to the
//! first's (thumb first when the thumb is in the pair; finger 1 first for the
//! (1, 2) pair). The triple: the azimuth of the vector from the contact
//! centroid to the thumb's contact. With the pre-shape placements of
//! [`FingerSet::placements`] these reproduce θ_h for contacts on the pre-shape circle.

use crate::hand::SensedContact;

use super::finger_set::FingerSet;
use crate::angles::wrap_0_2pi;

/// Below this horizontal length (m) the orientation vector is undefined.
const MIN_LENGTH: f64 = 1e-9;

/// θ_H (rad, in [0, 2π)) from horizontal contact positions given in the
/// order of `set.fingers()`; `None` when the count is wrong or the vector vanishes.
pub fn orientation_of_positions(set: FingerSet, xy: &[[f64; 2]]) -> Option<f64> {
    if xy.len() != set.count() {
        return None;
    }
    let (dx, dy) = match set {
        FingerSet::Triple => {
            let cx = xy.iter().map(|p| p[0]).sum::<f64>() / 3.0;
            let cy = xy.iter().map(|p| p[1]).sum::<f64>() / 3.0;
            (xy[0][0] - cx, xy[0][1] - cy)
        }
        _ => (xy[0][0] - xy[1][0], xy[0][1] - xy[1][1]),
    };
    if !(dx.is_finite() && dy.is_finite()) || dx.hypot(dy) < MIN_LENGTH {
        return None;
    }
    Some(wrap_0_2pi(dy.atan2(dx)))
}

/// θ_H from sensed contacts (any order; matched by finger id). `None` when a
/// finger of the set has no contact or the configuration is degenerate.
pub fn hand_orientation(set: FingerSet, contacts: &[SensedContact]) -> Option<f64> {
    let xy: Option<Vec<[f64; 2]>> = set
        .fingers()
        .iter()
        .map(|f| contacts.iter().find(|c| c.finger == *f).map(|c| [c.position[0], c.position[1]]))
        .collect();
    orientation_of_positions(set, &xy?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn contact(finger: usize, x: f64, y: f64) -> SensedContact {
        SensedContact { finger, position: [x, y, 0.025], normal: [1.0, 0.0, 0.0], force: 0.2 }
    }

    #[test]
    fn pair_points_from_the_other_finger_to_the_thumb() {
        // Thumb at (0, 1), finger 1 at (0, −1): θ_H = 90°.
        let cs = [contact(1, 0.0, -1.0), contact(0, 0.0, 1.0)];
        assert!((hand_orientation(FingerSet::Pair01, &cs).unwrap() - PI / 2.0).abs() < 1e-12);
        // Finger pair: from finger 2 to finger 1.
        let cs = [contact(1, -1.0, 0.0), contact(2, 1.0, 0.0)];
        assert!((hand_orientation(FingerSet::Pair12, &cs).unwrap() - PI).abs() < 1e-12);
        // Thumb + finger 2 at 45° below-left of the thumb → θ_H = 45°.
        let cs = [contact(0, 0.01, 0.01), contact(2, 0.0, 0.0)];
        assert!((hand_orientation(FingerSet::Pair02, &cs).unwrap() - PI / 4.0).abs() < 1e-12);
    }

    #[test]
    fn triple_points_from_the_centroid_to_the_thumb() {
        // Equilateral contacts with the thumb at −30° from the centroid (1, 2).
        let th = -PI / 6.0;
        let cs: Vec<SensedContact> = (0..3)
            .map(|i| {
                let a = th + i as f64 * 2.0 * PI / 3.0;
                contact(i, 1.0 + 0.02 * a.cos(), 2.0 + 0.02 * a.sin())
            })
            .collect();
        let got = hand_orientation(FingerSet::Triple, &cs).unwrap();
        assert!((got - (2.0 * PI + th)).abs() < 1e-9, "{got}");
        // An irregular triple: the centroid is what counts.
        let cs = [contact(0, 3.0, 0.0), contact(1, 0.0, 0.0), contact(2, 0.0, 3.0)];
        let want = (0.0f64 - 1.0).atan2(3.0 - 1.0);
        assert!((hand_orientation(FingerSet::Triple, &cs).unwrap() - wrap_0_2pi(want)).abs() < 1e-12);
    }

    #[test]
    fn preshape_placements_reproduce_theta_h() {
        for set in FingerSet::ALL {
            for th in [0.0, 1.0, 3.5, 6.0] {
                let cs: Vec<SensedContact> = set
                    .placements(th)
                    .iter()
                    .map(|p| contact(p.finger, 0.05 * p.azimuth.cos(), 0.05 * p.azimuth.sin()))
                    .collect();
                let got = hand_orientation(set, &cs).unwrap();
                let d = (got - th).rem_euclid(2.0 * PI);
                assert!(d.min(2.0 * PI - d) < 1e-9, "{set:?} {th} → {got}");
            }
        }
    }

    #[test]
    fn missing_or_degenerate_contacts_give_none() {
        assert_eq!(hand_orientation(FingerSet::Pair01, &[contact(0, 0.0, 0.0)]), None);
        assert_eq!(hand_orientation(FingerSet::Pair01, &[contact(0, 0.0, 0.0), contact(1, 0.0, 0.0)]), None);
        assert_eq!(orientation_of_positions(FingerSet::Triple, &[[0.0, 0.0]]), None);
    }
}
