//! Setting any field of a scenario by its dotted path (`sensors.lrf.noise_scale`,
//! `sensing.sweep.0.pitch_deg.step`) before it is checked and run.

use toml::{Table, Value};

use crate::error::{Error, Result};

/// Sets `value` at the dotted `path` of `table`: each part a key of a table (created if
/// missing) or, in an array, an index (of an element that exists). An error names the
/// path and the part that does not fit.
pub fn set_field(table: &mut Table, path: &str, value: Value) -> Result<()> {
    let parts: Vec<&str> = path.split('.').collect();
    if parts.iter().any(|part| part.is_empty()) {
        return Err(Error::setting(path, "not a dotted path of keys"));
    }
    let Some((first, rest)) = parts.split_first() else {
        return Err(Error::setting(path, "empty"));
    };
    let Some((last, between)) = rest.split_last() else {
        table.insert((*first).to_owned(), value);
        return Ok(());
    };
    let mut current = table
        .entry((*first).to_owned())
        .or_insert_with(|| Value::Table(Table::new()));
    for (depth, part) in between.iter().enumerate() {
        current = step(current, part, path, &parts[..=depth + 1].join("."))?;
    }
    let walked = parts[..parts.len() - 1].join(".");
    match current {
        Value::Table(inner) => {
            inner.insert((*last).to_owned(), value);
            Ok(())
        }
        Value::Array(items) => {
            let i = index(last, path)?;
            let slot = items.get_mut(i).ok_or_else(|| out_of_range(path, i))?;
            *slot = value;
            Ok(())
        }
        _ => Err(Error::setting(
            path,
            format!("'{walked}' is a value, not a table: it has no field '{last}'"),
        )),
    }
}

fn step<'v>(value: &'v mut Value, part: &str, path: &str, walked: &str) -> Result<&'v mut Value> {
    match value {
        Value::Table(inner) => Ok(inner
            .entry(part.to_owned())
            .or_insert_with(|| Value::Table(Table::new()))),
        Value::Array(items) => {
            let i = index(part, path)?;
            items.get_mut(i).ok_or_else(|| out_of_range(path, i))
        }
        _ => Err(Error::setting(
            path,
            format!("'{walked}' is a value, not a table or an array"),
        )),
    }
}

/// Reads a `FIELD=VALUE` setting from the command line: the dotted field, and the value as
/// TOML (`true`, `0.5`, `"real"`, `[1, 2]`); a bare word that is not TOML is taken as a
/// string.
pub fn parse_setting(text: &str) -> Result<(String, Value)> {
    let (field, value) = text
        .split_once('=')
        .ok_or_else(|| Error::setting(text, "a setting is FIELD=VALUE"))?;
    let (field, value) = (field.trim(), value.trim());
    if field.is_empty() {
        return Err(Error::setting(text, "no field before '='"));
    }
    let parsed = format!("v = {value}")
        .parse::<Table>()
        .ok()
        .and_then(|mut table| table.remove("v"))
        .unwrap_or_else(|| Value::String(value.to_owned()));
    Ok((field.to_owned(), parsed))
}

fn index(part: &str, path: &str) -> Result<usize> {
    part.parse()
        .map_err(|_| Error::setting(path, format!("'{part}' must be an index into an array")))
}

fn out_of_range(path: &str, index: usize) -> Error {
    Error::setting(path, format!("index {index} is past the end of the array"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_parse_as_toml_values_or_words() {
        let (field, value) = parse_setting("profile.incidence_bias=true").expect("bool");
        assert_eq!(
            (field.as_str(), value),
            ("profile.incidence_bias", Value::Boolean(true))
        );
        assert_eq!(
            parse_setting("a.b = 0.5").expect("float").1,
            Value::Float(0.5)
        );
        assert_eq!(
            parse_setting("profile.name=real").expect("word").1,
            Value::String("real".into())
        );
        assert!(parse_setting("no-equals").is_err());
        assert!(parse_setting("=1").is_err());
    }
}
