//! How an executed grasp grows the learner's state: the instance and its occurrences
//! (Algorithm 6.2 step 5) and new features (step 10). The rest of the algorithm is
//! [`super::learner`].

use rand::RngExt;

use super::feature::LearnedFeature;
use super::learner::VisualLearner;
use super::params::AbsentScore;
use super::pruning::{enforce_cap, Clock};
use super::space::{FeatureSpace, FingerClass};
use super::state::{GraspRecord, Instance, LearnReport, Measurement, Recommendation};
use crate::rng::PreshapeRng;

impl<F: Clone + PartialEq + std::fmt::Debug> VisualLearner<F> {
    /// Step 5: appends the instance to the executed class's list, records every measured
    /// feature's occurrence and applies the instance and occurrence caps; returns its `seq`.
    pub(super) fn append(
        &mut self,
        rec: &Recommendation,
        grasp: &GraspRecord,
        meas: &[Measurement],
        theta_h: Option<f64>,
        mu0: f64,
    ) -> u64 {
        let p = &self.params;
        let episode = self.episodes;
        let cls = &mut self.classes[grasp.class.index()];
        let seq = cls.next_seq;
        cls.next_seq += 1;
        cls.instances.push_back(Instance {
            seq,
            episode,
            azimuth: if grasp.azimuth.is_finite() { grasp.azimuth } else { 0.0 },
            final_azimuth: theta_h,
            mu0: grasp.mu0.filter(|m| m.is_finite()),
            probes: grasp.probes,
            other_recognised: rec.recognised[1 - grasp.class.index()],
        });
        // Kept only for the rule that reads them (they are most of a checkpoint otherwise).
        if p.absent_score == AbsentScore::NearestByOther {
            cls.other_readings.push_back((seq, rec.readings[1 - grasp.class.index()].clone()));
        }
        cls.mu0_sum += mu0;
        cls.cost_sum += p.grasp_cost(mu0);
        cls.grasps += 1;
        for m in meas {
            if let Some(f) = cls.features.iter_mut().find(|f| f.id == m.id) {
                if f.usable(m.response, p.min_component_points, p.ksd_confidence) {
                    f.times_present += 1;
                }
                if rec.class == grasp.class && rec.feature == Some(f.id) {
                    f.times_chosen += 1;
                }
                f.record(seq, (m.response, m.orientation), m.prediction, (theta_h, mu0));
            }
        }
        while cls.instances.len() > p.instance_cap {
            cls.instances.pop_front();
        }
        if let Some(oldest) = cls.instances.front().map(|i| i.seq) {
            while cls.other_readings.front().is_some_and(|r| r.0 < oldest) {
                cls.other_readings.pop_front();
            }
        }
        // Occurrences of dropped instances go, and each feature keeps at most its latest
        // `occurrence_cap` (the occurrence cap's replacement rule: oldest first).
        if let Some(oldest) = cls.instances.front().map(|i| i.seq) {
            cls.features.iter_mut().for_each(|f| {
                f.expire(oldest, p.occurrence_cap);
            });
        }
        seq
    }

    /// Step 10: adds a feature sampled from the image and an expansion of a random feature of
    /// F_c (each unless already present), recording the grasp `(seq, θ_H, μ0)` in them, then
    /// bounds F_c to `feature_cap`.
    pub(super) fn generate<S>(
        &mut self,
        space: &S,
        image: &S::Image,
        class: FingerClass,
        (seq, theta_h, mu0): (u64, Option<f64>, f64),
        rng: &mut PreshapeRng,
        report: &mut LearnReport,
    ) where
        S: FeatureSpace<Feature = F>,
    {
        let fold = self.fold(class);
        let episode = self.episodes;
        let cls = &mut self.classes[class.index()];
        let parent = if cls.features.is_empty() { None } else { Some(rng.random_range(0..cls.features.len())) };
        let mut new = Vec::new();
        if let Some(f) = space.sample(image, rng) {
            new.push(f);
        }
        if let Some(f) = parent.and_then(|i| space.expand(&cls.features[i].feature, image, rng)) {
            new.push(f);
        }
        for f in new {
            if cls.features.iter().any(|g| g.feature == f) {
                continue;
            }
            let mut lf = LearnedFeature::new(self.next_id, f, episode).with_fold(fold);
            lf.created_grasp = cls.next_seq;
            self.next_id += 1;
            if let Some(m) = space.evaluate(&lf.feature, image).filter(|(r, o)| r.is_finite() && o.is_finite()) {
                lf.record(seq, m, None, (theta_h, mu0));
            }
            report.added.push(lf.id);
            cls.features.push(lf);
        }
        report.pruned += enforce_cap(&mut cls.features, &self.params, Clock { episode, class_grasps: cls.next_seq });
    }
}
