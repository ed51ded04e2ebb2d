//! What the world senses: the fingertip contact readings (exact and with sensor noise), every
//! link's contacts with the object after each step, and the fingertips' spin friction applied
//! before each step from last step's contact forces (docs/physics.md).

use super::grasp_world::GraspWorld;
use super::spin_friction::{apply_spin_friction, relative_spin, spin_radius};
use crate::hand::sensor::{add_noise, read_contact, read_link_contact};
use crate::hand::{FingerId, LinkContact, SensedContact, NUM_FINGERS};

impl GraspWorld {
    /// Soft-finger spin friction at every touching fingertip for the coming step
    /// (`spin_friction`); returns which fingertips got a reaction torque.
    pub(super) fn apply_spin_friction(&mut self) -> [bool; NUM_FINGERS] {
        let mut spun = [false; NUM_FINGERS];
        let rho = spin_radius(self.params.spin_patch_radius);
        if rho <= 0.0 {
            return spun;
        }
        let (mu, dt) = (self.params.fingertip_friction, self.params.dt);
        let contacts: [Option<SensedContact>; NUM_FINGERS] = std::array::from_fn(|i| self.exact_contact(i));
        // Each patch's twist grows by the turn the last step integrated, read before any impulse.
        for (i, c) in contacts.iter().enumerate() {
            let spin = c.and_then(|c| relative_spin(&self.physics.bodies, self.object, self.tip_body(i), c.normal));
            self.spin_twist[i] = spin.map_or(0.0, |w| self.spin_twist[i] + w * dt);
        }
        for (i, s) in spun.iter_mut().enumerate() {
            if let Some(c) = &contacts[i] {
                let tip = self.tip_body(i);
                let twist = &mut self.spin_twist[i];
                *s = apply_spin_friction(&mut self.physics.bodies, self.object, tip, c, mu * rho, dt, twist);
            }
        }
        spun
    }

    /// Reads every non-fingertip hand collider against the object: a contact that starts is
    /// logged as a new [`LinkContact`], one that lasts keeps its largest force.
    pub(super) fn sense_links(&mut self) {
        let dt = self.params.dt;
        for (k, &(link, c)) in self.link_colliders.iter().enumerate() {
            let reading =
                read_link_contact(&self.physics.narrow_phase, &self.physics.colliders, c, self.object_collider, dt);
            self.link_now[k] = reading.map(|r| r.2);
            let Some((position, normal, force)) = reading else {
                self.link_event_of[k] = None;
                continue;
            };
            let now = LinkContact { link, position, normal, force };
            match self.link_event_of[k] {
                Some(e) if self.link_events[e].force >= force => {}
                Some(e) => self.link_events[e] = now,
                None => {
                    self.link_event_of[k] = Some(self.link_events.len());
                    self.link_events.push(now);
                }
            }
        }
    }

    /// Every contact of a non-fingertip link with the object since the world was built, one
    /// per onset, with the largest force it reached.
    pub fn link_contacts(&self) -> &[LinkContact] {
        &self.link_events
    }

    /// The largest normal force (N) a non-fingertip link of finger `i` (or the palm, `None`)
    /// exerts on the object after the last step; 0 when none touches.
    pub fn link_force(&self, i: Option<FingerId>) -> f64 {
        let now = self.link_colliders.iter().zip(&self.link_now);
        now.filter(|((link, _), _)| link.finger() == i).filter_map(|(_, f)| *f).fold(0.0, f64::max)
    }

    /// The exact fingertip reading of finger `i` (no noise), or `None` when not touching.
    pub fn exact_contact(&self, i: FingerId) -> Option<SensedContact> {
        read_contact(
            &self.physics.narrow_phase,
            &self.physics.colliders,
            i,
            self.tips[i],
            self.object_collider,
            self.params.dt,
        )
    }

    /// The fingertip reading of finger `i` with sensor noise (when enabled), drawn from the sensor stream.
    pub fn sensed_contact(&mut self, i: FingerId) -> Option<SensedContact> {
        let c = self.exact_contact(i)?;
        Some(add_noise(c, &self.params, &mut self.rng))
    }
}
