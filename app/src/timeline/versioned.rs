//! Reading story mode's versioned RON files (shots, sequences) by one rule, as looks are
//! read: nesting capped before anything else, a newer or unknown version refused naming
//! both versions, ron's error as one sentence at its line and column (typos name the
//! nearest known field), then every out-of-range value as one issue at its position.

use lookdev_renderer::settings::file::{Location, SettingsError, TextPos, describe_ron_error, probe_version};
use lookdev_renderer::settings::ron_scan::{check_nesting, find_position, ron_options, value_positions};
use lookdev_renderer::settings::{LocatedIssue, RangeIssue};
use serde::de::DeserializeOwned;

/// One versioned format: what its files are called and the rules its text follows.
pub struct Format {
    /// "shot", "sequence": in "a shot file", "shot versions 1 to 2".
    pub kind: &'static str,
    /// The version this build reads and writes (older ones read too).
    pub version: u32,
    /// How deep its brackets may nest.
    pub nesting: usize,
    /// The file's section a Rust struct name stands for, in ron's messages.
    pub section_of: fn(&str) -> Option<&'static str>,
}

/// Parse `text` (of the file `file_label`) as `format`, then check it with `validate`,
/// locating each issue it returns.
pub fn parse<T: DeserializeOwned>(
    text: &str,
    file_label: &str,
    format: &Format,
    validate: impl FnOnce(&T) -> Vec<RangeIssue>,
) -> Result<T, SettingsError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let Format { kind, version, nesting, section_of } = *format;
    check_nesting(text, file_label, &format!("a {kind} file"), nesting)?;
    let at = |pos: Option<TextPos>| Location { file: file_label.to_string(), pos };
    match probe_version(text) {
        Some(Err(message)) => return Err(SettingsError::Parse { location: at(None), message }),
        Some(Ok(v)) if v > version || v == 0 => {
            let message = if v > version {
                format!(
                    "version = {v} is newer than this build of lookdev, which reads {kind} versions 1 to {version}; open the file with a newer lookdev"
                )
            } else {
                format!("version = {v} is not a known {kind} version (this build reads versions 1 to {version})")
            };
            return Err(SettingsError::Parse { location: at(None), message });
        }
        _ => {}
    }
    let value: T = ron_options().from_str(text).map_err(|e| SettingsError::Parse {
        location: at(Some(TextPos { line: e.span.start.line, column: e.span.start.col })),
        message: describe_ron_error(&e.code, &section_of),
    })?;
    let issues = validate(&value);
    if !issues.is_empty() {
        let present = value_positions(text);
        return Err(SettingsError::Invalid {
            issues: issues
                .into_iter()
                .map(|issue| LocatedIssue { location: at(find_position(&present, &issue.path)), issue })
                .collect(),
        });
    }
    Ok(value)
}
