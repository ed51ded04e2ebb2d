//! Scene files: the typed, validated schema, the embedded default, and --set overrides.
