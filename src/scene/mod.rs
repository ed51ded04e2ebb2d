//! Scene files: the typed, validated schema, the embedded default, and `--set` overrides.
//!
//! This module parses text; reading a scene file is `experiment::inputs::load_scene`.
pub mod describe;
pub mod error;
pub mod overrides;
pub mod schema;
pub mod shape;
pub mod valid;

use serde::Deserialize;
use toml::{Table, Value};

pub use error::SceneError;
pub use schema::Scene;
pub use valid::ValidScene;

/// The default scene, embedded so the binary runs from a fresh checkout.
pub const DEFAULT_SCENE: &str = include_str!("../../scenes/default.toml");

/// The name the embedded default scene is reported under.
pub const DEFAULT_SCENE_NAME: &str = "<embedded scenes/default.toml>";

/// The fully defaulted scene as a TOML table: the schema keys and shapes are checked against.
pub fn schema_table() -> Table {
    match Value::try_from(Scene::default()) {
        Ok(Value::Table(t)) => t,
        // The default scene is plain data (numbers, strings, booleans, tables, arrays).
        _ => unreachable!("the default scene serialises to a table"),
    }
}

/// Parses scene text (from `file`, for messages), applies `KEY=VALUE`
/// overrides in order, types and validates it.
///
/// Errors blame their origin: the file (with line and column where the parser
/// has them) for the text, `--set KEY` for an override that is malformed, names
/// no key or has the wrong type or shape, and the key (marked as set by
/// `--set` where it was) for a value out of range.
pub fn load_str(text: &str, file: &str, overrides: &[String]) -> Result<ValidScene, SceneError> {
    let parse_err = |e: toml::de::Error| SceneError::Parse { file: file.to_string(), message: e.to_string() };
    let mut tree: Table = toml::from_str(text).map_err(parse_err)?;
    let schema = schema_table();
    shape::check(&Value::Table(tree.clone()), &Value::Table(schema.clone()), "")
        .map_err(|(key, problem)| SceneError::Invalid { file: file.to_string(), key, problem, set: false })?;
    // Type the text itself so parse errors carry line and column.
    let mut scene: Scene = toml::from_str(text).map_err(parse_err)?;
    let mut set_keys = Vec::with_capacity(overrides.len());
    for assignment in overrides {
        let (key, value) = overrides::parse_assignment(assignment)?;
        overrides::apply(&mut tree, &schema, &key, value)?;
        scene = Scene::deserialize(Value::Table(tree.clone()))
            .map_err(|e| SceneError::Override { key: key.clone(), problem: e.message().to_string() })?;
        set_keys.push(key);
    }
    scene.check().map_err(|e| {
        let set = set_keys
            .iter()
            .any(|k| e.key == *k || e.key.starts_with(&format!("{k}.")) || e.key.starts_with(&format!("{k}[")));
        SceneError::Invalid { file: file.to_string(), key: e.key, problem: e.problem, set }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(path: Option<&std::path::Path>, overrides: &[String]) -> Result<ValidScene, SceneError> {
        match path {
            None => load_str(DEFAULT_SCENE, DEFAULT_SCENE_NAME, overrides),
            Some(p) => load_str(&std::fs::read_to_string(p).unwrap(), &p.display().to_string(), overrides),
        }
    }

    #[test]
    fn default_scene_loads_and_validates() {
        let s = load(None, &[]).unwrap();
        assert_eq!(s.name, "default");
        assert!(s.objects.mix.cylinder > 0.0);
    }

    #[test]
    fn shipped_scenes_load() {
        let root = env!("CARGO_MANIFEST_DIR");
        let s = load(Some(&std::path::Path::new(root).join("scenes/piater2001.toml")), &[]).unwrap();
        assert_eq!(s.objects.mix.cylinder, 0.0);
    }

    #[test]
    fn the_dissertation_literal_scene_selects_the_dissertation_rules() {
        let root = env!("CARGO_MANIFEST_DIR");
        let s = load(Some(&std::path::Path::new(root).join("scenes/dissertation_literal.toml")), &[]).unwrap();
        assert_eq!(s.learner, crate::learn::LearnerParams::dissertation_literal());
    }

    /// NaN (and infinity) is rejected for every real-valued key, whatever its range.
    #[test]
    fn every_real_key_rejects_nan_and_infinity() {
        fn floats(t: &Table, prefix: &str, out: &mut Vec<String>) {
            for (k, v) in t {
                match v {
                    Value::Table(s) => floats(s, &format!("{prefix}{k}."), out),
                    Value::Float(_) => out.push(format!("{prefix}{k}")),
                    _ => {}
                }
            }
        }
        let mut keys = Vec::new();
        floats(&schema_table(), "", &mut keys);
        assert!(keys.len() > 80, "{keys:?}");
        for key in keys {
            for bad in ["nan", "inf", "-inf"] {
                let err = load(None, &[format!("{key}={bad}")]);
                assert!(err.is_err(), "{key} = {bad} was accepted");
            }
        }
    }

    #[test]
    fn old_learner_switches_name_their_replacement() {
        let err = load_str("[learner]\nclass_by_quality = false\n", "old.toml", &[]).unwrap_err().to_string();
        assert!(err.contains("learner.class_by_quality") && err.contains("class_choice"), "{err}");
        let err = load(None, &["learner.hand_symmetry=false".into()]).unwrap_err().to_string();
        assert!(err.contains("azimuth_fold") && err.contains("full_circle"), "{err}");
    }

    #[test]
    fn overrides_apply_and_are_validated() {
        let s = load(None, &["render.noise_sigma=0.03".into()]).unwrap();
        assert_eq!(s.render.noise_sigma, 0.03);
        let err = load(None, &["render.width=0".into()]).unwrap_err().to_string();
        assert!(err.contains("render.width") && err.contains("default.toml"), "{err}");
    }

    #[test]
    fn unknown_keys_and_bad_types_name_the_file_and_key() {
        let err = load_str("[render]\nwidht = 3\n", "bad.toml", &[]).unwrap_err().to_string();
        assert!(err.contains("bad.toml") && err.contains("widht"), "{err}");
        let err = load_str("[render]\nwidth = \"big\"\n", "bad.toml", &[]).unwrap_err().to_string();
        assert!(err.contains("bad.toml") && err.contains("width"), "{err}");
        let err = load_str("[objects.mix]\ncube = -1.0\n", "bad.toml", &[]).unwrap_err().to_string();
        assert!(err.contains("objects.mix.cube"), "{err}");
    }

    #[test]
    fn positional_tables_and_long_arrays_are_rejected() {
        for (text, key) in [
            ("[objects]\nmix = [0.0, 0.0, 1.0]\n", "objects.mix"),
            ("render = [64, 64]\n", "render"),
            ("[objects]\nalbedo_range = [0.5, 0.6, 0.7, \"x\"]\n", "objects.albedo_range"),
        ] {
            let err = load_str(text, "shape.toml", &[]).unwrap_err().to_string();
            assert!(err.contains("shape.toml") && err.contains(key), "{text}: {err}");
        }
        let err = load(None, &["render=[64, 64]".into()]).unwrap_err().to_string();
        assert!(err.starts_with("--set render"), "{err}");
    }

    #[test]
    fn override_type_errors_blame_the_override() {
        let err = load(None, &["render.width=1.5".into()]).unwrap_err().to_string();
        assert!(err.starts_with("--set render.width:") && !err.contains("default.toml"), "{err}");
        let err = load(None, &["objects.mix={cube = 1.0, cone = 1.0}".into()]).unwrap_err().to_string();
        assert!(err.starts_with("--set objects.mix:") && err.contains("cone"), "{err}");
        let err = load(None, &["render.width=8".into()]).unwrap_err().to_string();
        assert!(err.contains("--set") && err.contains("render.width"), "{err}");
    }

    #[test]
    fn a_partial_mix_override_keeps_the_other_default_weights() {
        let s = load_str("name = \"bare\"\n", "bare.toml", &["objects.mix.cube=2".into()]).unwrap();
        assert_eq!((s.objects.mix.cube, s.objects.mix.triangle, s.objects.mix.cylinder), (2.0, 1.0, 1.0));
        // A mix the scene states lists its categories: absent ones weigh 0.
        let root = env!("CARGO_MANIFEST_DIR");
        let p = std::path::Path::new(root).join("scenes/piater2001.toml");
        let s = load(Some(&p), &["objects.mix.cube=2".into()]).unwrap();
        assert_eq!((s.objects.mix.cube, s.objects.mix.triangle, s.objects.mix.cylinder), (2.0, 1.0, 0.0));
        let err = load(None, &["objects.mix={cube = 0.0}".into()]).unwrap_err().to_string();
        assert!(err.contains("objects.mix"), "{err}");
    }
}
