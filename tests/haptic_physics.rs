//! The papers' structure of blind grasping, in physics: two fingers suit
//! cubes and fail on triangles, three fingers the reverse, and the μ0
//! histogram is bimodal (modes near 0–0.2 and near 0.6).

use preshape::cue::{Blind, Cue};
use preshape::experiment::episode::{Phase, Pipeline};
use preshape::learn::FingerClass;
use preshape::object::Category;
use preshape::rng::Stage;

fn scene() -> preshape::scene::ValidScene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/piater2001.toml");
    preshape::experiment::inputs::load_scene(Some(&path), &[]).unwrap()
}

/// μ0 (∞ as f64::INFINITY) of blind grasps of `n` objects of `cat` with `class`.
fn blind_mu0(p: &Pipeline<'_>, cat: Category, class: FingerClass, n: u64) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let trial = p.trial(Phase::Train.key(i), Some(cat));
            let d = Blind { class }.recommend(&trial.view(), &mut p.rng(trial.key, Stage::Cue));
            p.grasp(&trial, &d.preshape).unwrap().outcome.mu0.unwrap_or(f64::INFINITY)
        })
        .collect()
}

fn good_rate(mu0: &[f64]) -> f64 {
    mu0.iter().filter(|&&m| m < 0.35).count() as f64 / mu0.len() as f64
}

#[test]
fn finger_classes_suit_the_categories_the_papers_report() {
    let scene = scene();
    let p = Pipeline::new(&scene, 11).unwrap();
    let n = 16;
    let c2 = blind_mu0(&p, Category::Cube, FingerClass::Two, n);
    let t2 = blind_mu0(&p, Category::Triangle, FingerClass::Two, n);
    let c3 = blind_mu0(&p, Category::Cube, FingerClass::Three, n);
    let t3 = blind_mu0(&p, Category::Triangle, FingerClass::Three, n);
    let rates = [good_rate(&c2), good_rate(&t2), good_rate(&c3), good_rate(&t3)];
    assert!(rates[0] >= 0.7, "2 fingers on cubes: {rates:?}");
    assert!(rates[1] <= 0.35, "2 fingers on triangles: {rates:?}");
    assert!(rates[2] <= 0.35, "3 fingers on cubes: {rates:?}");
    assert!(rates[3] >= 0.65, "3 fingers on triangles: {rates:?}");

    // Bimodal: most grasps are either good (< 0.25) or in the poor mode (0.4–0.9 or worse),
    // with few in between, and both modes are populated.
    let all: Vec<f64> = [c2, t2, c3, t3].concat();
    let low = all.iter().filter(|&&m| m < 0.25).count() as f64 / all.len() as f64;
    let mid = all.iter().filter(|&&m| (0.25..0.4).contains(&m)).count() as f64 / all.len() as f64;
    let high = all.iter().filter(|&&m| m >= 0.4).count() as f64 / all.len() as f64;
    assert!(low >= 0.3 && high >= 0.3 && mid <= 0.15, "low {low}, mid {mid}, high {high}");
}
