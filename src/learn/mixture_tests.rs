//! Unit tests of `learn::mixture` (a file of their own to keep `mixture.rs` short).

use super::*;
use crate::learn::mode_model::mode_model;
use crate::learn::von_mises::{circular_distance, sample};
use crate::rng::{stream, Stage};
use rand::RngExt;

#[test]
fn degenerate_data_is_defined() {
    let mut rng = stream(1, 0, Stage::Learn);
    let opt = FitOptions::default();
    for data in [vec![0.7], vec![0.7, 0.7], vec![1.0; 50], vec![0.2, 0.4]] {
        let m = fit(&data, None, &opt, &mut rng).unwrap();
        assert_eq!(m.components.len(), 1);
        let c = m.components[0];
        assert!(c.mu.is_finite() && c.kappa.is_finite() && m.icl.is_finite() && m.log_likelihood.is_finite());
        assert!(c.kappa <= opt.kappa_max);
    }
    assert!(fit(&[], None, &opt, &mut rng).is_none());
}

/// Recovers K and the means for 1, 2 and 4 well separated components in ≥ 90 % of 50 seeds.
#[test]
fn icl_recovers_known_mixtures() {
    let truths: [&[(f64, f64, f64)]; 3] = [
        &[(1.0, 0.8, 30.0)],
        &[(0.5, -2.0, 25.0), (0.5, 1.0, 40.0)],
        &[(0.25, -2.5, 40.0), (0.25, -1.0, 30.0), (0.25, 0.6, 50.0), (0.25, 2.2, 35.0)],
    ];
    let opt = FitOptions::default();
    for truth in truths {
        let mut hits = 0;
        for seed in 0..50 {
            let mut rng = stream(seed, truth.len() as u64, Stage::Learn);
            let mut xs = Vec::new();
            for &(w, mu, kappa) in truth {
                for _ in 0..(w * 200.0) as usize {
                    xs.push(sample(mu, kappa, &mut rng));
                }
            }
            let m = fit(&xs, None, &opt, &mut rng).unwrap();
            let means_ok = m.components.len() == truth.len()
                && truth.iter().all(|t| m.components.iter().any(|c| circular_distance(c.mu, t.1) < 5f64.to_radians()));
            if means_ok {
                hits += 1;
            }
        }
        assert!(hits >= 45, "K={}: {hits}/50", truth.len());
    }
}

#[test]
fn mode_model_finds_the_cluster_over_clutter() {
    let mut rng = stream(3, 0, Stage::Learn);
    let mut xs: Vec<f64> = (0..60).map(|_| sample(-1.2, 100.0, &mut rng)).collect();
    xs.extend((0..140).map(|_| wrap(rng.random::<f64>() * TAU)));
    let m = mode_model(&CircularData::new(&xs, None), 20f64.to_radians(), 1000.0).unwrap();
    let k = m.most_concentrated(3.0).unwrap();
    assert!(circular_distance(k.mu, -1.2) < 2f64.to_radians(), "{m:?}");
}

#[test]
fn weights_act_as_repetitions() {
    let mut rng = stream(2, 0, Stage::Learn);
    let opt = FitOptions { k_max: 1, ..FitOptions::default() };
    let a = fit(&[0.1, 0.3, 0.3], None, &opt, &mut rng).unwrap();
    let b = fit(&[0.1, 0.3], Some(&[1.0, 2.0]), &opt, &mut rng).unwrap();
    assert!((a.components[0].mu - b.components[0].mu).abs() < 1e-12);
    assert!((a.components[0].kappa - b.components[0].kappa).abs() < 1e-9 * a.components[0].kappa);
}
