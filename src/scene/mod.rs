//! Scene files: the typed, validated schema, the embedded default, and `--set` overrides.
pub mod error;
pub mod overrides;
pub mod schema;

use toml::Table;

pub use error::SceneError;
pub use schema::Scene;

/// The default scene, embedded so the binary runs from a fresh checkout.
pub const DEFAULT_SCENE: &str = include_str!("../../scenes/default.toml");

/// The name the embedded default scene is reported under.
pub const DEFAULT_SCENE_NAME: &str = "<embedded scenes/default.toml>";

/// Parses scene text (from `file`, for messages), applies `KEY=VALUE`
/// overrides, types and validates it.
pub fn load_str(text: &str, file: &str, overrides: &[String]) -> Result<Scene, SceneError> {
    let parse_err = |e: toml::de::Error| SceneError::Parse { file: file.to_string(), message: e.to_string() };
    let mut tree: Table = toml::from_str(text).map_err(parse_err)?;
    let schema = Table::try_from(Scene::default()).expect("the default scene serialises to a table");
    for assignment in overrides {
        let (key, value) = overrides::parse_assignment(assignment)?;
        overrides::apply(&mut tree, &schema, &key, value)?;
    }
    // Without overrides, type the text itself so parse errors carry line and column.
    let scene: Scene = if overrides.is_empty() {
        toml::from_str(text).map_err(parse_err)?
    } else {
        toml::Value::Table(tree).try_into().map_err(parse_err)?
    };
    scene.validate().map_err(|e| SceneError::Invalid { file: file.to_string(), key: e.key, problem: e.problem })?;
    Ok(scene)
}

/// Loads the scene at `path`, or the embedded default when `path` is `None`.
pub fn load(path: Option<&std::path::Path>, overrides: &[String]) -> Result<Scene, SceneError> {
    match path {
        None => load_str(DEFAULT_SCENE, DEFAULT_SCENE_NAME, overrides),
        Some(p) => {
            let file = p.display().to_string();
            let text = std::fs::read_to_string(p).map_err(|source| SceneError::Read { file: file.clone(), source })?;
            load_str(&text, &file, overrides)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
