//! `--set KEY=VALUE` overrides applied to the parsed TOML tree before typing.

use toml::{Table, Value};

use super::error::SceneError;

/// Splits `KEY=VALUE`, parsing VALUE as a TOML value (a bare word that is not
/// valid TOML is taken as a string, so `--set name=foo` works).
pub fn parse_assignment(text: &str) -> Result<(String, Value), SceneError> {
    let (key, raw) = text
        .split_once('=')
        .ok_or_else(|| SceneError::Override { key: text.to_string(), problem: "expected KEY=VALUE".into() })?;
    let key = key.trim().to_string();
    if key.is_empty() || key.split('.').any(str::is_empty) {
        return Err(SceneError::Override { key, problem: "empty key segment".into() });
    }
    let raw = raw.trim();
    let value = match toml::from_str::<Table>(&format!("v = {raw}")) {
        Ok(mut t) => t.remove("v").expect("the key just written"),
        Err(_) => Value::String(raw.to_string()),
    };
    Ok((key, value))
}

/// Sets `key` (dotted) in `tree` to `value`. The key must exist in `schema`
/// (the fully defaulted scene), so a misspelt key is an error, not a silent no-op,
/// and the value must have the schema's shape there (a table where it has a table,
/// an array of its length where it has an array).
///
/// A section the tree lacks is first filled with its defaults from `schema`, so
/// setting one key of it keeps the defaults of the others (`--set
/// objects.mix.cube=2` on a scene without a mix keeps triangles and cylinders at
/// their default weight 1, where an empty table would have given them 0).
pub fn apply(tree: &mut Table, schema: &Table, key: &str, value: Value) -> Result<(), SceneError> {
    let parts: Vec<&str> = key.split('.').collect();
    let unknown = |at: &str| SceneError::Override {
        key: key.to_string(),
        problem: match super::shape::replaced(at) {
            Some(hint) => format!("`{at}` was {hint}"),
            None => format!("no scene key `{at}`"),
        },
    };
    let mut schema_node = schema;
    let mut node = tree;
    for (i, part) in parts.iter().enumerate() {
        let here = parts[..=i].join(".");
        let expected = schema_node.get(*part).ok_or_else(|| unknown(&here))?;
        if i + 1 == parts.len() {
            if expected.is_table() && !value.is_table() {
                return Err(SceneError::Override {
                    key: key.into(),
                    problem: "is a section; set one of its keys".into(),
                });
            }
            super::shape::check(&value, expected, key).map_err(|(at, problem)| SceneError::Override {
                key: key.into(),
                problem: if at == key { problem } else { format!("{at}: {problem}") },
            })?;
            node.insert(part.to_string(), value);
            return Ok(());
        }
        schema_node = expected.as_table().ok_or_else(|| SceneError::Override {
            key: key.into(),
            problem: format!("`{here}` is a value, not a section"),
        })?;
        let defaults = schema_node.clone();
        let entry = node.entry(part.to_string()).or_insert_with(|| Value::Table(defaults));
        node = entry.as_table_mut().ok_or_else(|| SceneError::Override {
            key: key.into(),
            problem: format!("`{here}` is a value in the scene file, not a section"),
        })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn schema() -> Table {
        toml::from_str("[render]\nwidth = 128\nnoise_sigma = 0.02\n[objects.mix]\ncube = 1.0\n").unwrap()
    }

    #[test]
    fn sets_nested_values_with_toml_types() {
        let mut tree = Table::new();
        let (k, v) = parse_assignment("render.noise_sigma=0.03").unwrap();
        apply(&mut tree, &schema(), &k, v).unwrap();
        assert_eq!(tree["render"]["noise_sigma"].as_float(), Some(0.03));
        let (k, v) = parse_assignment("objects.mix={cube = 2.0}").unwrap();
        apply(&mut tree, &schema(), &k, v).unwrap();
        assert_eq!(tree["objects"]["mix"]["cube"].as_float(), Some(2.0));
    }

    #[test]
    fn rejects_unknown_and_malformed_keys() {
        let mut tree = Table::new();
        let (k, v) = parse_assignment("render.noise=0.03").unwrap();
        let err = apply(&mut tree, &schema(), &k, v).unwrap_err().to_string();
        assert!(err.contains("render.noise"), "{err}");
        assert!(parse_assignment("render.width").is_err());
        assert!(parse_assignment("render..width=3").is_err());
    }
}
