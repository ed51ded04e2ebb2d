//! The resolved scene as a scene file: every key with its value.

use super::ValidScene;

/// The scene as TOML with every key and its value; itself a valid scene file that
/// reproduces the same runs.
pub fn annotated(scene: &ValidScene) -> String {
    let text = toml::to_string(scene.scene()).expect("a scene is plain data");
    format!(
        "# The resolved scene: every key with its value (SI units: m, kg, s, N; angles in the\n\
         # keys that end in _deg are degrees). Each key's meaning and range is documented on its\n\
         # field in src/<module>/params.rs. Use this file as --scene to reproduce the same runs.\n\n{text}"
    )
}
