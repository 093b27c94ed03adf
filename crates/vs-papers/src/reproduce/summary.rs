//! The machine-readable summary of the reproduction (`docs/reproduction/summary.json`): every
//! number of the report's tables under a named field, each with the check that `--check`
//! applies when it recomputes the numbers.

use std::collections::BTreeMap;

use serde_json::{Map, Value, json};

/// How a recomputed value is compared with the committed one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Check {
    /// `|new − old| ≤ abs + rel · |old|`: deterministic numbers (designs, eigenvalues).
    Close {
        /// Relative tolerance.
        rel: f64,
        /// Absolute tolerance.
        abs: f64,
    },
    /// The recomputed value must not exceed the bound (chattering-sensitive invariants such
    /// as a sliding band).
    AtMost(f64),
    /// The recomputed value must be at least the bound.
    AtLeast(f64),
    /// Informational: recorded, never compared (e.g. wall-clock times).
    Record,
}

impl Check {
    /// Tight comparison for deterministic linear algebra.
    pub const EXACTISH: Check = Check::Close {
        rel: 1e-9,
        abs: 1e-12,
    };

    fn to_json(self) -> Value {
        match self {
            Check::Close { rel, abs } => json!({"kind": "close", "rel": rel, "abs": abs}),
            Check::AtMost(b) => json!({"kind": "at_most", "bound": b}),
            Check::AtLeast(b) => json!({"kind": "at_least", "bound": b}),
            Check::Record => json!({"kind": "record"}),
        }
    }

    fn from_json(v: &Value) -> Option<Check> {
        let num = |k: &str| v.get(k).and_then(Value::as_f64);
        match v.get("kind")?.as_str()? {
            "close" => Some(Check::Close {
                rel: num("rel")?,
                abs: num("abs")?,
            }),
            "at_most" => Some(Check::AtMost(num("bound")?)),
            "at_least" => Some(Check::AtLeast(num("bound")?)),
            "record" => Some(Check::Record),
            _ => None,
        }
    }
}

/// The summary under construction.
#[derive(Debug, Default)]
pub struct Summary {
    fields: BTreeMap<String, (Value, Check)>,
}

impl Summary {
    /// Records a number.
    pub fn number(&mut self, name: impl Into<String>, value: f64, check: Check) -> f64 {
        let v = if value.is_finite() {
            json!(value)
        } else {
            json!(value.to_string())
        };
        self.fields.insert(name.into(), (v, check));
        value
    }

    /// A recorded number, if present and finite.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.fields.get(name).and_then(|(v, _)| v.as_f64())
    }

    /// Number of fields recorded.
    pub fn len(&self) -> usize {
        self.fields.len()
    }

    /// The JSON document.
    pub fn to_json(&self) -> Value {
        let mut fields = Map::new();
        for (name, (value, check)) in &self.fields {
            fields.insert(
                name.clone(),
                json!({"value": value, "check": check.to_json()}),
            );
        }
        json!({
            "description": "Every number of docs/reproduction.md, recomputed by `cargo xtask reproduce`. `check` says how `cargo xtask reproduce --check` compares a recomputation with this file.",
            "fields": Value::Object(fields),
        })
    }

    /// Compares this (recomputed) summary with a committed one; returns the differences.
    /// Only fields present in both are compared for value; a field missing from either side
    /// is a difference, except for `Record` fields. `prefixes` limits the comparison to the
    /// sections that were recomputed.
    pub fn compare(&self, committed: &Value, prefixes: &[&str]) -> Vec<String> {
        let mut out = Vec::new();
        let Some(old) = committed.get("fields").and_then(Value::as_object) else {
            return vec!["the committed summary has no `fields` object".to_string()];
        };
        let in_scope = |name: &str| prefixes.iter().any(|p| name.starts_with(p));
        for (name, entry) in old {
            if !in_scope(name) {
                continue;
            }
            let Some(check) = entry.get("check").and_then(Check::from_json) else {
                out.push(format!("{name}: committed entry has no valid check"));
                continue;
            };
            if check == Check::Record {
                continue;
            }
            let Some((new_value, _)) = self.fields.get(name) else {
                out.push(format!("{name}: not recomputed"));
                continue;
            };
            let old_value = entry.get("value").cloned().unwrap_or(Value::Null);
            match (old_value.as_f64(), new_value.as_f64()) {
                (Some(o), Some(n)) => {
                    let ok = match check {
                        Check::Close { rel, abs } => (n - o).abs() <= abs + rel * o.abs(),
                        Check::AtMost(b) => n <= b,
                        Check::AtLeast(b) => n >= b,
                        Check::Record => true,
                    };
                    if !ok {
                        out.push(format!(
                            "{name}: committed {o:.6e}, recomputed {n:.6e} (check {check:?})"
                        ));
                    }
                }
                _ => {
                    if &old_value != new_value {
                        out.push(format!(
                            "{name}: committed {old_value}, recomputed {new_value}"
                        ));
                    }
                }
            }
        }
        for (name, (_, check)) in &self.fields {
            if in_scope(name) && *check != Check::Record && !old.contains_key(name) {
                out.push(format!("{name}: new field, not in the committed summary"));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compare_detects_changes_within_scope_only() {
        let mut a = Summary::default();
        a.number(
            "paper_a.x",
            1.0,
            Check::Close {
                rel: 1e-6,
                abs: 0.0,
            },
        );
        a.number("paper_a.band", 0.5, Check::AtMost(1.0));
        a.number("paper_b.y", 2.0, Check::EXACTISH);
        let committed = a.to_json();
        let mut b = Summary::default();
        b.number(
            "paper_a.x",
            1.0 + 1e-3,
            Check::Close {
                rel: 1e-6,
                abs: 0.0,
            },
        );
        b.number("paper_a.band", 0.9, Check::AtMost(1.0));
        let diffs = b.compare(&committed, &["paper_a."]);
        assert_eq!(diffs.len(), 1, "{diffs:?}");
        assert!(diffs[0].starts_with("paper_a.x"));
        b.number("paper_a.band", 1.5, Check::AtMost(1.0));
        assert_eq!(b.compare(&committed, &["paper_a."]).len(), 2);
    }
}
