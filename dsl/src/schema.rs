//! The JSON Schema of the scenario format, generated from [`crate::raw`].
//!
//! Editors use it through a first line `# yaml-language-server: $schema=PATH`. It checks
//! structure and key names; units, ranges and formulas are checked by `dyad validate`.

use crate::raw::RawScenario;

/// The schema as a JSON value.
pub fn json_schema() -> serde_json::Value {
    let schema = schemars::schema_for!(RawScenario);
    let mut v = serde_json::to_value(schema).unwrap_or(serde_json::Value::Null);
    if let Some(o) = v.as_object_mut() {
        o.insert("title".into(), "Dyad scenario v1".into());
        o.insert(
            "description".into(),
            "A pHRI scenario: environment, object, partners, intent timeline, assumptions and properties. Units are checked by `dyad validate`.".into(),
        );
    }
    v
}

/// The schema as pretty-printed JSON text.
pub fn json_schema_text() -> String {
    serde_json::to_string_pretty(&json_schema()).unwrap_or_default() + "\n"
}
