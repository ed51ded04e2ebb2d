//! The shape of a scene tree checked against the schema before typing.
//!
//! serde's derived structs also accept a positional array (`render = [64, 64]`
//! would set `width` and `height`), and its fixed-size arrays ignore extra
//! elements (`albedo_range = [0.5, 0.6, 0.7]`). Both are errors here: wherever
//! the schema (the fully defaulted scene) has a table the input must have a
//! table, and wherever it has an array the input must have an array of the same
//! length — except the lists in [`VARIABLE_LISTS`] (`objects.mesh`), whose elements
//! the typed parse checks. Keys the schema lacks are left to the typed parse, which
//! rejects them with line and column.

use toml::Value;

fn kind(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a float",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date-time",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

/// The scene's variable-length lists (of strings), dotted.
pub const VARIABLE_LISTS: [&str; 1] = ["objects.mesh"];

/// What replaced a key that scenes had before (`None`: never a scene key).
pub fn replaced(key: &str) -> Option<&'static str> {
    key.strip_prefix("learner.").and_then(crate::learn::modes::replaced_key)
}

/// Checks `value` (at the dotted `key`) against `schema`; the error is the
/// offending key and the problem.
pub fn check(value: &Value, schema: &Value, key: &str) -> Result<(), (String, String)> {
    let join = |k: &str| if key.is_empty() { k.to_string() } else { format!("{key}.{k}") };
    match (schema, value) {
        (Value::Table(s), Value::Table(v)) => {
            for (k, child) in v {
                match s.get(k) {
                    Some(sc) => check(child, sc, &join(k))?,
                    None => {
                        if let Some(hint) = replaced(&join(k)) {
                            return Err((join(k), hint.to_string()));
                        }
                    }
                }
            }
            Ok(())
        }
        (Value::Table(_), other) => {
            Err((key.to_string(), format!("must be a table of named keys, got {}", kind(other))))
        }
        (Value::Array(_), Value::Array(v)) if VARIABLE_LISTS.contains(&key) => {
            match v.iter().position(|e| !e.is_str()) {
                Some(i) => Err((format!("{key}[{i}]"), format!("must be a string (a file path), got {}", kind(&v[i])))),
                None => Ok(()),
            }
        }
        (Value::Array(s), Value::Array(v)) => {
            if s.len() != v.len() {
                return Err((key.to_string(), format!("must have exactly {} elements, got {}", s.len(), v.len())));
            }
            for (i, (sc, child)) in s.iter().zip(v).enumerate() {
                check(child, sc, &format!("{key}[{i}]"))?;
            }
            Ok(())
        }
        (Value::Array(s), other) => {
            Err((key.to_string(), format!("must be an array of {} elements, got {}", s.len(), kind(other))))
        }
        // Scalars: the typed parse checks them.
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(text: &str) -> Value {
        Value::Table(toml::from_str(text).unwrap())
    }

    #[test]
    fn tables_must_be_tables_and_arrays_keep_their_length() {
        let schema = v("[render]\nwidth = 1\n[objects]\nalbedo_range = [0.5, 0.9]\n[objects.mix]\ncube = 1.0\n");
        assert!(check(&v("[render]\nwidth = 3\n"), &schema, "").is_ok());
        let e = check(&v("render = [64, 64]\n"), &schema, "").unwrap_err();
        assert_eq!(e.0, "render");
        let e = check(&v("[objects]\nmix = [0.0, 1.0]\n"), &schema, "").unwrap_err();
        assert_eq!(e.0, "objects.mix");
        let e = check(&v("[objects]\nalbedo_range = [0.5, 0.6, 0.7]\n"), &schema, "").unwrap_err();
        assert_eq!(e.0, "objects.albedo_range");
        assert!(e.1.contains("exactly 2"), "{}", e.1);
        let e = check(&v("[objects]\nalbedo_range = 0.5\n"), &schema, "").unwrap_err();
        assert_eq!(e.0, "objects.albedo_range");
    }
}
