//! Reading one field of a scene file: typed getters, the range checks,
//! and how a value is shown in a one-line error message.

use crate::error::SceneError;

/// Largest magnitude of volume, pre-tension, surface energies and omega2:
/// beyond it the scene is absurd and products of such numbers could overflow.
pub const MAX_MAGNITUDE: f64 = 1e6;

/// Refuse any key of `t` not in `keys`; `prefix` is the table's dotted path plus ".".
pub(crate) fn only_keys(
    t: &toml::Table,
    prefix: &str,
    keys: &[&str],
    allowed: &'static str,
) -> Result<(), SceneError> {
    match t.iter().find(|(k, _)| !keys.contains(&k.as_str())) {
        None => Ok(()),
        Some((k, v)) => Err(SceneError::UnknownField {
            field: format!("{prefix}{}", show_key(k)),
            value: show(v),
            allowed,
        }),
    }
}

pub(crate) fn get_table<'a>(
    t: &'a toml::Table,
    key: &str,
    field: &'static str,
    allowed: &'static str,
) -> Result<Option<&'a toml::Table>, SceneError> {
    match t.get(key) {
        None => Ok(None),
        Some(toml::Value::Table(x)) => Ok(Some(x)),
        Some(v) => Err(wrong_type(field, v, allowed)),
    }
}

pub(crate) fn get_str<'a>(
    t: &'a toml::Table,
    key: &str,
    field: &'static str,
    allowed: &'static str,
) -> Result<Option<&'a str>, SceneError> {
    match t.get(key) {
        None => Ok(None),
        Some(toml::Value::String(s)) => Ok(Some(s.as_str())),
        Some(v) => Err(wrong_type(field, v, allowed)),
    }
}

pub(crate) fn get_bool(
    t: &toml::Table,
    key: &str,
    field: &'static str,
    allowed: &'static str,
) -> Result<Option<bool>, SceneError> {
    match t.get(key) {
        None => Ok(None),
        Some(toml::Value::Boolean(b)) => Ok(Some(*b)),
        Some(v) => Err(wrong_type(field, v, allowed)),
    }
}

/// A number: a TOML float, or an integer taken as a float.
pub(crate) fn get_f64(
    t: &toml::Table,
    key: &str,
    field: &'static str,
    allowed: &'static str,
) -> Result<Option<f64>, SceneError> {
    match t.get(key) {
        None => Ok(None),
        Some(toml::Value::Float(x)) => Ok(Some(*x)),
        Some(toml::Value::Integer(i)) => Ok(Some(*i as f64)),
        Some(v) => Err(wrong_type(field, v, allowed)),
    }
}

/// A whole, non-negative count (TOML integer).
pub(crate) fn get_count(
    t: &toml::Table,
    key: &str,
    field: &'static str,
    allowed: &'static str,
) -> Result<Option<usize>, SceneError> {
    match t.get(key) {
        None => Ok(None),
        Some(toml::Value::Integer(i)) => match usize::try_from(*i) {
            Ok(n) => Ok(Some(n)),
            Err(_) => Err(SceneError::CountOutOfRange {
                field,
                value: *i,
                allowed,
            }),
        },
        Some(v) => Err(wrong_type(field, v, allowed)),
    }
}

pub(crate) fn wrong_type(
    field: &'static str,
    v: &toml::Value,
    allowed: &'static str,
) -> SceneError {
    SceneError::WrongType {
        field,
        value: show(v),
        allowed,
    }
}

pub(crate) fn unknown_value(field: &'static str, value: &str, allowed: &'static str) -> SceneError {
    SceneError::UnknownValue {
        field,
        value: show(&toml::Value::String(value.to_string())),
        allowed,
    }
}

/// Longest value or key shown in an error message, in characters.
const SHOW_MAX: usize = 48;

pub(crate) fn truncate(s: &str) -> String {
    if s.chars().count() <= SHOW_MAX {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(SHOW_MAX).collect();
        t.push_str("...");
        t
    }
}

/// A value as one short line of TOML-like text (strings quoted and escaped).
pub(crate) fn show(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => format!("\"{}\"", truncate(&s.escape_debug().to_string())),
        toml::Value::Float(x) if x.is_nan() => "nan".to_string(),
        // a whole float keeps its point: `400.0`, not `400`, where the type matters
        toml::Value::Float(x) if x.fract() == 0.0 && x.abs() < 1e15 => format!("{x:.1}"),
        toml::Value::Float(x) => x.to_string(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::Datetime(d) => d.to_string(),
        toml::Value::Array(_) => format!("(an array) {}", truncate(&escaped_line(&v.to_string()))),
        toml::Value::Table(_) => format!("(a table) {}", truncate(&escaped_line(&v.to_string()))),
    }
}

/// A key as written: bare if it is a bare key, else quoted and escaped.
pub(crate) fn show_key(k: &str) -> String {
    let bare = !k.is_empty()
        && k.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if bare {
        truncate(k)
    } else {
        format!("\"{}\"", truncate(&k.escape_debug().to_string()))
    }
}

/// One line: whitespace runs collapsed, control characters escaped.
pub(crate) fn escaped_line(s: &str) -> String {
    one_line(s)
        .chars()
        .flat_map(|c| {
            if c.is_control() {
                c.escape_debug().collect::<Vec<_>>()
            } else {
                vec![c]
            }
        })
        .collect()
}

/// A TOML syntax error as one line: line, column, the offending text and the parser's message.
pub(crate) fn syntax_error(text: &str, e: &toml::de::Error) -> SceneError {
    let message = escaped_line(e.message());
    let Some(span) = e.span() else {
        return SceneError::Parse { message };
    };
    // Byte offsets, clamped to the text and moved back to char boundaries.
    let floor = |mut i: usize| {
        i = i.min(text.len());
        while !text.is_char_boundary(i) {
            i -= 1;
        }
        i
    };
    let start = floor(span.start);
    let end = floor(span.end.max(span.start));
    let before = &text[..start];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = text[line_start..start].chars().count() + 1;
    let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
    let line_text = truncate(&escaped_line(text[line_start..line_end].trim()));
    let token = truncate(&escaped_line(&text[start..end.min(line_end)]));
    let at = if token.is_empty() {
        String::new()
    } else {
        format!(" at `{token}`")
    };
    SceneError::Parse {
        message: format!("line {line}, column {column}{at} (in `{line_text}`): {message}"),
    }
}

/// `v` if finite, else [`SceneError::NotFinite`].
pub(crate) fn finite(
    field: &'static str,
    v: f64,
    allowed: &'static str,
) -> Result<f64, SceneError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(SceneError::NotFinite {
            field,
            value: v,
            allowed,
        })
    }
}

/// `v` if finite and `ok(v)`, else the matching error.
pub(crate) fn checked(
    field: &'static str,
    v: f64,
    allowed: &'static str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64, SceneError> {
    let v = finite(field, v, allowed)?;
    if ok(v) {
        Ok(v)
    } else {
        Err(SceneError::OutOfRange {
            field,
            value: v,
            allowed,
        })
    }
}

pub(crate) fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}
