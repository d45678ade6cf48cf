//! Reading TOML values with errors that name the key, the value and what was expected.

use toml::Value;

use crate::expr::nearest;

/// A refused system or gains file: the key (a dotted path such as `sensors.clean.C[2]`) and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{key}`: {message}")]
pub struct KeyError {
    pub key: String,
    pub message: String,
}

pub fn err(key: impl Into<String>, message: impl Into<String>) -> KeyError {
    KeyError {
        key: key.into(),
        message: message.into(),
    }
}

pub fn type_name(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a number",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

/// Refuses keys of `table` that are not in `allowed`, naming the nearest allowed one.
pub fn known_keys(table: &toml::Table, prefix: &str, allowed: &[&str]) -> Result<(), KeyError> {
    for key in table.keys() {
        if !allowed.contains(&key.as_str()) {
            let hint = nearest(key, allowed.iter().copied())
                .map(|n| format!(" (nearest: `{n}`)"))
                .unwrap_or_default();
            return Err(err(
                join(prefix, key),
                format!("unknown key{hint}; allowed here: {}", allowed.join(", ")),
            ));
        }
    }
    Ok(())
}

pub fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

/// A finite number (TOML integer or float).
pub fn number(v: &Value, key: &str) -> Result<f64, KeyError> {
    let x = match v {
        Value::Integer(i) => *i as f64,
        Value::Float(f) => *f,
        other => {
            return Err(err(
                key,
                format!("expected a number, found {}", type_name(other)),
            ));
        }
    };
    if x.is_finite() {
        Ok(x)
    } else {
        Err(err(key, format!("{x} is not a finite number")))
    }
}

pub fn string<'a>(v: &'a Value, key: &str) -> Result<&'a str, KeyError> {
    v.as_str()
        .ok_or_else(|| err(key, format!("expected a string, found {}", type_name(v))))
}

pub fn array<'a>(v: &'a Value, key: &str) -> Result<&'a [Value], KeyError> {
    v.as_array()
        .map(Vec::as_slice)
        .ok_or_else(|| err(key, format!("expected an array, found {}", type_name(v))))
}

pub fn table<'a>(v: &'a Value, key: &str) -> Result<&'a toml::Table, KeyError> {
    v.as_table()
        .ok_or_else(|| err(key, format!("expected a table, found {}", type_name(v))))
}

/// A list of distinct identifiers.
pub fn names(v: &Value, key: &str) -> Result<Vec<String>, KeyError> {
    let items = array(v, key)?;
    let mut out: Vec<String> = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        let k = format!("{key}[{}]", i + 1);
        let name = string(item, &k)?;
        check_identifier(name, &k)?;
        if out.iter().any(|n| n == name) {
            return Err(err(k, format!("`{name}` is listed twice")));
        }
        out.push(name.to_string());
    }
    Ok(out)
}

/// Names are identifiers: a letter or `_`, then letters, digits or `_` (they appear in
/// expressions and in FMU variable names).
pub fn check_identifier(name: &str, key: &str) -> Result<(), KeyError> {
    let mut chars = name.chars();
    let ok = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    if ok {
        Ok(())
    } else {
        Err(err(
            key,
            format!(
                "`{name}` is not a name: use letters, digits and `_`, starting with a letter or `_`"
            ),
        ))
    }
}
