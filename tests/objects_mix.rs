//! `objects.mix` sampling is exact for any finite non-negative weights, and a
//! partial override keeps the other default weights.

use preshape::object::{Category, ObjectSpec};
use preshape::rng::{stream, Stage};
use preshape::scene::{load_str, DEFAULT_SCENE, DEFAULT_SCENE_NAME};

/// Category counts [cube, triangle, cylinder] of `n` objects sampled with `--set` overrides.
fn counts(text: &str, sets: &[&str], n: u64) -> [u64; 3] {
    let all = counts6(text, sets, n);
    assert_eq!(all[3..], [0, 0, 0], "no novel category unless asked for");
    [all[0], all[1], all[2]]
}

/// Counts of every category, in the order of `Category::ALL`.
fn counts6(text: &str, sets: &[&str], n: u64) -> [u64; 6] {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let scene = load_str(text, "mix.toml", &sets).unwrap();
    let mut c = [0; 6];
    for i in 0..n {
        let o = ObjectSpec::sample(&scene.objects, &mut stream(7, i, Stage::Object));
        c[Category::ALL.iter().position(|k| *k == o.category).unwrap()] += 1;
    }
    c
}

#[test]
fn huge_equal_weights_give_both_categories_equally() {
    let c = counts(DEFAULT_SCENE, &["objects.mix={cube = 1e308, triangle = 1e308}"], 4000);
    assert_eq!(c[2], 0, "{c:?}");
    // Binomial(4000, 1/2): ±5 standard deviations is ±158.
    assert!((c[0] as i64 - 2000).abs() < 160 && c[0] + c[1] == 4000, "{c:?}");
}

#[test]
fn a_lone_subnormal_weight_is_the_only_category_drawn() {
    assert_eq!(counts(DEFAULT_SCENE, &["objects.mix={cube = 5e-324}"], 2000), [2000, 0, 0]);
    assert_eq!(counts(DEFAULT_SCENE, &["objects.mix={cylinder = 5e-324}"], 2000), [0, 0, 2000]);
    // Against weight 1, a subnormal weight is (as it should be) practically never drawn.
    assert_eq!(counts(DEFAULT_SCENE, &["objects.mix={cube = 5e-324, triangle = 1.0}"], 2000), [0, 2000, 0]);
}

#[test]
fn zero_weights_are_never_drawn_and_all_zero_is_bad_input() {
    let c = counts(DEFAULT_SCENE, &["objects.mix={cube = 0.0, triangle = 3.0, cylinder = 1.0}"], 4000);
    assert_eq!(c[0], 0, "{c:?}");
    assert!((c[1] as i64 - 3000).abs() < 140, "{c:?}");
    let err = load_str(DEFAULT_SCENE, DEFAULT_SCENE_NAME, &["objects.mix={cube = 0.0}".into()]).unwrap_err();
    assert!(err.to_string().contains("objects.mix"), "{err}");
    for bad in ["objects.mix.cube=-1.0", "objects.mix.cube=nan", "objects.mix.cube=inf"] {
        let err = load_str(DEFAULT_SCENE, DEFAULT_SCENE_NAME, &[bad.into()]).unwrap_err().to_string();
        assert!(err.contains("objects.mix.cube"), "{bad}: {err}");
    }
}

#[test]
fn a_partial_override_keeps_the_default_weights_of_the_others() {
    // A scene without a mix: the default weights are 1, 1, 1; only the cube's changes.
    let c = counts("name = \"bare\"\n", &["objects.mix.cube=2"], 4000);
    assert!(c.iter().all(|&k| k > 0), "{c:?}");
    assert!((c[0] as i64 - 2000).abs() < 160, "{c:?}");
    // The default scene states all three: the same result.
    assert_eq!(counts(DEFAULT_SCENE, &["objects.mix.cube=2"], 4000), c);
}

#[test]
fn the_novel_scene_draws_all_six_categories_equally() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/novel.toml")).unwrap();
    let c = counts6(&text, &[], 6000);
    // Binomial(6000, 1/6): sd 28.9, ±5 sd is ±145.
    for (k, n) in c.iter().enumerate() {
        assert!((*n as i64 - 1000).abs() < 145, "{:?}: {c:?}", Category::ALL[k]);
    }
    // A novel weight set on the default scene joins the default ones.
    let c = counts6(DEFAULT_SCENE, &["objects.mix.polygon=1"], 4000);
    assert!(c[3] == 0 && c[5] == 0 && (c[4] as i64 - 1000).abs() < 140, "{c:?}");
}
