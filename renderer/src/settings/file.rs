//! Look files: reading (strict about typos, lenient about age), migration between format
//! versions, and the text that is written.
//!
//! Reading a `*.look.ron`:
//! 1. The file is read with a size limit (a look is a few KB; [`MAX_TEXT_FILE_BYTES`]),
//!    only if it is a regular file, as UTF-8 (a byte-order mark is accepted). Text nested
//!    deeper than [`MAX_NESTING`] levels is refused before anything parses it.
//! 2. The `version` is read first, so a file from a newer lookdev is refused as such
//!    (naming both versions) rather than as unknown fields.
//! 3. The strict parse: an unknown field or value is an error with file:line:column that
//!    names the nearest known one; a missing field takes its default.
//! 4. Each field the file does not spell out is reported as a warning.
//! 5. Older versions migrate one step at a time ([`MIGRATIONS`]); each step says what it
//!    changed.
//! 6. Every value is checked against its range; one out of range is an error located at
//!    the value.

use std::fmt;
use std::path::Path;

use serde::Deserialize;

use super::ron_scan::{
    MAX_NESTING, ValuePositions, check_nesting, find_position, locate_path, ron_options, value_positions,
};
use super::{LOOK_VERSION, LookSettings, RangeIssue, SsaoQuality};

/// The largest text file (look, shot) lookdev reads: far above any real one, far below
/// what could exhaust memory.
pub const MAX_TEXT_FILE_BYTES: u64 = 8 * 1024 * 1024;

/// How deep a look file's brackets nest: the look, a section, a colour.
pub const LOOK_NESTING: usize = 3;

/// Longest piece of the file's own text an error message repeats.
const MAX_ECHO_CHARS: usize = 80;

/// A 1-based line and column (in characters) in a text file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct TextPos {
    pub line: usize,
    pub column: usize,
}

/// A file label with a position in it, where known. Displays as `file:line:col` or
/// `file`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    pub file: String,
    pub pos: Option<TextPos>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.pos {
            Some(p) => write!(f, "{}:{}:{}", self.file, p.line, p.column),
            None => f.write_str(&self.file),
        }
    }
}

/// A range issue together with where it is in the file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LocatedIssue {
    pub location: Location,
    pub issue: RangeIssue,
}

impl fmt::Display for LocatedIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.location, self.issue)
    }
}

/// Why a look file could not be read. `Display` is one sentence that starts with
/// `file:line:col` where the position is known.
#[derive(Debug, thiserror::Error)]
pub enum SettingsError {
    /// The file could not be read.
    #[error("{file}: could not read the file ({error})")]
    Read { file: String, error: std::io::Error },
    /// The text is not a valid look: RON syntax, unknown or duplicate field, wrong type,
    /// a newer version.
    #[error("{location}: {message}")]
    Parse { location: Location, message: String },
    /// The text parsed, but values are out of range. The first issue is displayed; every
    /// issue is in `issues`.
    #[error("{}", display_issues(.issues))]
    Invalid { issues: Vec<LocatedIssue> },
}

fn display_issues(issues: &[LocatedIssue]) -> String {
    match issues {
        [] => "invalid look settings".to_string(),
        [one] => one.to_string(),
        [first, rest @ ..] => {
            format!("{first} (and {} more invalid value{})", rest.len(), if rest.len() == 1 { "" } else { "s" })
        }
    }
}

impl SettingsError {
    /// Where the error is, when it is about the file's contents.
    pub fn location(&self) -> Option<&Location> {
        match self {
            SettingsError::Parse { location, .. } => Some(location),
            SettingsError::Invalid { issues } => issues.first().map(|i| &i.location),
            SettingsError::Read { .. } => None,
        }
    }
}

/// A value read from a file, with what the reader had to say about it (defaults filled
/// in, migrations, settings that were inconsistent), each a sentence that starts with the
/// file (and line and column where known).
#[derive(Clone, Debug, PartialEq)]
pub struct Loaded<T> {
    pub value: T,
    pub warnings: Vec<String>,
    /// The version the file was written in, when it was older and was migrated.
    pub migrated_from: Option<u32>,
}

/// Reads a text file with lookdev's limits: only a regular file, at most
/// [`MAX_TEXT_FILE_BYTES`], UTF-8, a leading byte-order mark dropped.
pub fn read_text_file(path: &Path) -> Result<String, SettingsError> {
    let file = path.display().to_string();
    let read_err = |error| SettingsError::Read { file: file.clone(), error };
    let meta = std::fs::metadata(path).map_err(read_err)?;
    if !meta.is_file() {
        let what = if meta.is_dir() { "a folder" } else { "not a regular file" };
        return Err(read_err(std::io::Error::new(std::io::ErrorKind::InvalidInput, format!("it is {what}"))));
    }
    if meta.len() > MAX_TEXT_FILE_BYTES {
        return Err(read_err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("it is {} bytes, over the limit of {MAX_TEXT_FILE_BYTES} bytes for a text file", meta.len()),
        )));
    }
    use std::io::Read;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    std::fs::File::open(path)
        .map_err(read_err)?
        .take(MAX_TEXT_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(read_err)?;
    if bytes.len() as u64 > MAX_TEXT_FILE_BYTES {
        return Err(read_err(std::io::Error::new(std::io::ErrorKind::InvalidData, "it grew past the size limit")));
    }
    let text = String::from_utf8(bytes).map_err(|e| SettingsError::Parse {
        location: Location { file: file.clone(), pos: None },
        message: format!("the file is not UTF-8 text (invalid byte at offset {})", e.utf8_error().valid_up_to()),
    })?;
    Ok(text.strip_prefix('\u{feff}').map(str::to_string).unwrap_or(text))
}

/// `text` cut to `MAX_ECHO_CHARS` characters (with "…" when cut) and with control
/// characters escaped, for echoing a file's own words in an error.
pub fn echo(text: &str) -> String {
    // Control characters (a newline inside a name) are escaped, so the message stays one line.
    let escaped: String = text
        .chars()
        .take(MAX_ECHO_CHARS + 1)
        .flat_map(|c| if c.is_control() { c.escape_default().collect::<Vec<_>>() } else { vec![c] })
        .collect();
    if text.chars().count() <= MAX_ECHO_CHARS {
        escaped
    } else {
        format!("{}…", escaped.chars().take(MAX_ECHO_CHARS).collect::<String>())
    }
}

/// The known name closest to `found` by edit distance, if it is close enough to be a typo.
pub fn nearest<'a>(found: &str, known: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (found.chars().count() / 3).max(1);
    known.into_iter().map(|k| (edit_distance(found, k), k)).filter(|(d, _)| *d <= limit).min().map(|(_, k)| k)
}

/// Optimal-string-alignment distance: insertions, deletions, substitutions and swaps of
/// two neighbours each cost 1.
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().take(256).collect();
    let b: Vec<char> = b.chars().collect();
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[i - 1][j] + 1).min(d[i][j - 1] + 1).min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = v;
        }
    }
    d[a.len()][b.len()]
}

/// One sentence, lower-case start, for a ron error in a look file. `section_of` maps a
/// serde struct name (`DofSettings`) to its key in the file (`dof`).
pub fn describe_ron_error(code: &ron::Error, section_of: &dyn Fn(&str) -> Option<&'static str>) -> String {
    use ron::Error as E;
    let within = |outer: &Option<String>| -> (Option<&'static str>, String) {
        let section = outer.as_deref().and_then(section_of);
        (section, section.map(|s| format!(" in `{s}`")).unwrap_or_default())
    };
    match code {
        E::NoSuchStructField { expected, found, outer } => {
            let (_, where_) = within(outer);
            match nearest(found, expected.iter().copied()) {
                Some(near) => format!("unknown field `{}`{where_}; did you mean `{near}`?", echo(found)),
                None => format!("unknown field `{}`{where_} (the fields are: {})", echo(found), expected.join(", ")),
            }
        }
        E::NoSuchEnumVariant { expected, found, outer } => {
            let for_ = outer.as_ref().map(|o| format!(" for {o}")).unwrap_or_default();
            match nearest(found, expected.iter().copied()) {
                Some(near) => format!(
                    "unknown value `{}`{for_}; did you mean `{near}`? (expected one of: {})",
                    echo(found),
                    expected.join(", ")
                ),
                None => format!("unknown value `{}`{for_} (expected one of: {})", echo(found), expected.join(", ")),
            }
        }
        E::DuplicateStructField { field, outer } => {
            let (_, where_) = within(outer);
            format!("field `{field}` appears more than once{where_}")
        }
        E::MissingStructField { field, outer } => {
            let (_, where_) = within(outer);
            format!("missing field `{field}`{where_}")
        }
        E::Eof => "the file ends unexpectedly (is it truncated?)".to_string(),
        E::ExceededRecursionLimit => format!("nested too deep to parse (past ron's recursion limit of {MAX_NESTING})"),
        E::IntegerOutOfBounds => {
            "this number does not fit the field (it must be a whole number from 0 to 4294967295)".to_string()
        }
        other => {
            let s = echo(&other.to_string());
            let mut chars = s.chars();
            match chars.next() {
                Some(c) => c.to_lowercase().chain(chars).collect(),
                None => "invalid file".to_string(),
            }
        }
    }
}

/// Only the version, read leniently before the strict parse.
#[derive(Deserialize)]
#[serde(rename = "LookSettings")]
struct VersionProbe {
    /// 0 when the file has no `version` (the scanner tells the two apart).
    #[serde(default)]
    version: u32,
}

/// Reads the top-level `version` field of a RON file leniently: Ok(None) when the file
/// has none, Err with a sentence when it is not a whole number.
pub fn probe_version(text: &str) -> Option<Result<u32, String>> {
    let positions = value_positions(text);
    let present = positions.contains("version");
    match ron_options().from_str::<VersionProbe>(text) {
        Ok(VersionProbe { version }) => present.then_some(Ok(version)),
        Err(_) if present => {
            // A `version` that is there but is not a whole number (e.g. `1.0`).
            let pos = find_position(&positions, "version")?;
            let line = text.lines().nth(pos.line - 1)?;
            let word: String =
                line.chars().skip(pos.column - 1).take_while(|c| !",)".contains(*c) && !c.is_whitespace()).collect();
            word.parse::<u32>().is_err().then(|| {
                Err(format!("version = {} must be a whole number, e.g. `version: {LOOK_VERSION}`", echo(&word)))
            })
        }
        Err(_) => None,
    }
}

/// A version error: newer than this build, or one it never knew.
pub fn version_issue(version: u32) -> RangeIssue {
    let message = if version > LOOK_VERSION {
        format!(
            "version = {version} is newer than this build of lookdev, which reads look versions 1 to \
             {LOOK_VERSION}; open the file with a newer lookdev"
        )
    } else {
        format!("version = {version} is not a known look version (this build reads versions 1 to {LOOK_VERSION})")
    };
    RangeIssue::new("version", message)
}

/// A migration step: turns a look read from version `N` into version `N + 1`, saying
/// what it changed (each note a sentence fragment naming the path).
pub type Migration = fn(&mut LookSettings, &mut Vec<String>);

/// `MIGRATIONS[i]` migrates version `i + 1` to `i + 2`.
pub const MIGRATIONS: &[Migration] =
    &[migrate_v1_to_v2, migrate_v2_to_v3, migrate_v3_to_v4, migrate_v4_to_v5, migrate_v5_to_v6];

/// The parameters each version added: an older file does not have them, and that is no
/// cause for a warning (they take their defaults).
pub const ADDED_IN_VERSION: &[(u32, &[&str])] = &[
    (
        3,
        &[
            "lighting.default_sun_elevation_deg",
            "lighting.default_sun_azimuth_deg",
            "lighting.default_sun_color",
            "lighting.default_sun_illuminance",
        ],
    ),
    (4, &["lighting.ambient_specular"]),
    (
        5,
        &[
            "environment.source",
            "environment.rotation_deg",
            "environment.intensity_ev",
            "environment.background",
            "environment.background_blur",
        ],
    ),
    (6, &["grading.lut_mix"]),
];

/// The version that added the parameter at `path` (1: the first format).
fn added_in(path: &str) -> u32 {
    ADDED_IN_VERSION.iter().find(|(_, paths)| paths.contains(&path)).map_or(1, |(v, _)| *v)
}

/// Version 6 added the creative LUT; an older look names none (the default).
fn migrate_v5_to_v6(_look: &mut LookSettings, _notes: &mut Vec<String>) {}

/// Version 5 added the environment (image-based lighting); an older look keeps the flat
/// ambient light it was made with (the section's default).
fn migrate_v4_to_v5(_look: &mut LookSettings, _notes: &mut Vec<String>) {}

/// Version 4 added ambient specular (the reflection of the ambient light); an older look
/// takes its default, as a new one does, like the default sun of version 3.
fn migrate_v3_to_v4(_look: &mut LookSettings, _notes: &mut Vec<String>) {}

/// Version 3 added the look's default sun (for scenes with no lights of their own); an
/// older look takes its defaults.
fn migrate_v2_to_v3(_look: &mut LookSettings, _notes: &mut Vec<String>) {}

/// Version 1 let a quality tier override `sample_count`, `full_resolution` and
/// `blur_passes` whatever they said; version 2 renders the fields. The tier's values are
/// what a version-1 file rendered, so they are written into the fields.
fn migrate_v1_to_v2(look: &mut LookSettings, notes: &mut Vec<String>) {
    let ssao = &mut look.ssao;
    for (key, was, now) in ssao.tier_mismatches() {
        notes.push(format!(
            "ssao.{key} = {was} was overridden by quality {} in version 1; migrated to {now}, the value it rendered with",
            ssao.quality.label()
        ));
    }
    let quality = ssao.quality;
    ssao.set_quality(quality);
}

/// What a version-`version` look file leaves out (`present` holds what it gives), each
/// taking its default: the `version` field, whole sections and single fields (those its
/// version has), a warning for each.
fn missing_field_warnings(present: &ValuePositions, file_label: &str, version: u32) -> Vec<String> {
    let at = |pos: Option<TextPos>| Location { file: file_label.to_string(), pos };
    let has = |path: &str| present.contains(path);
    let mut warnings = Vec::new();
    if !has("version") {
        warnings.push(format!("{file_label}: no `version` field; read as version {LOOK_VERSION}"));
    }
    for section in LookSettings::section_keys() {
        let in_version = LookSettings::params().iter().any(|p| p.section == section && added_in(p.path) <= version);
        if !has(section) && !in_version {
            // A section later versions added: an older file has no cause to name it.
            continue;
        }
        if !has(section) {
            warnings.push(format!("{file_label}: section `{section}` is missing; it takes its defaults"));
            continue;
        }
        for p in LookSettings::params()
            .iter()
            .filter(|p| p.section == section && !has(p.path) && added_in(p.path) <= version)
        {
            warnings.push(format!(
                "{}: `{}` is missing; it takes its default {}{}",
                at(find_position(present, section)),
                p.path,
                p.default_text(),
                if p.unit.is_empty() { String::new() } else { format!(" {}", p.unit) }
            ));
        }
    }
    warnings
}

impl LookSettings {
    /// Parses, migrates and validates a look from RON text. `file_label` names the file in
    /// messages (e.g. `presets/x.look.ron`).
    pub fn parse(text: &str, file_label: &str) -> Result<Loaded<LookSettings>, SettingsError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        check_nesting(text, file_label, "a look file", LOOK_NESTING)?;
        let at = |pos: Option<TextPos>| Location { file: file_label.to_string(), pos };
        let mut warnings = Vec::new();
        let version = match probe_version(text) {
            Some(Ok(v)) => v,
            Some(Err(message)) => {
                return Err(SettingsError::Parse { location: at(locate_path(text, "version")), message });
            }
            None => LOOK_VERSION,
        };
        if version > LOOK_VERSION || version == 0 {
            let message = version_issue(version).message;
            return Err(SettingsError::Parse { location: at(locate_path(text, "version")), message });
        }
        let mut look: LookSettings = ron_options().from_str(text).map_err(|e| SettingsError::Parse {
            location: at(Some(TextPos { line: e.span.start.line, column: e.span.start.col })),
            message: describe_ron_error(&e.code, &LookSettings::section_of_type),
        })?;

        // What the file leaves out takes its default; say so.
        let present = value_positions(text);
        warnings.extend(missing_field_warnings(&present, file_label, version));

        // Older versions migrate one step at a time.
        let migrated_from = (version < LOOK_VERSION).then_some(version);
        for step in version..LOOK_VERSION {
            let mut notes = Vec::new();
            MIGRATIONS[(step - 1) as usize](&mut look, &mut notes);
            for note in notes {
                warnings.push(format!("{file_label}: {note}"));
            }
        }
        look.version = LOOK_VERSION;

        // A tier whose values the fields do not hold: the fields render, so the tier is
        // Custom (version 2 never writes such a file; a hand edit can).
        let mismatches = look.ssao.tier_mismatches();
        if !mismatches.is_empty() {
            let list: Vec<String> =
                mismatches.iter().map(|(k, v, t)| format!("ssao.{k} = {v} (the tier sets {t})")).collect();
            warnings.push(format!(
                "{}: ssao.quality = {} does not match {}; loaded as Custom, so the values in the file are the ones used",
                at(find_position(&present, "ssao.quality")),
                look.ssao.quality.label(),
                list.join(", ")
            ));
            look.ssao.quality = SsaoQuality::Custom;
        }

        let issues = look.validate();
        if !issues.is_empty() {
            return Err(SettingsError::Invalid {
                issues: issues
                    .into_iter()
                    .map(|issue| LocatedIssue { location: at(find_position(&present, &issue.path)), issue })
                    .collect(),
            });
        }
        Ok(Loaded { value: look, warnings, migrated_from })
    }

    /// [`LookSettings::parse`] without the warnings.
    pub fn from_ron_str(text: &str, file_label: &str) -> Result<LookSettings, SettingsError> {
        LookSettings::parse(text, file_label).map(|loaded| loaded.value)
    }

    /// Reads, parses, migrates and validates a look file, with the reader's warnings.
    pub fn read(path: &Path) -> Result<Loaded<LookSettings>, SettingsError> {
        let text = read_text_file(path)?;
        LookSettings::parse(&text, &path.display().to_string())
    }

    /// [`LookSettings::read`] without the warnings.
    pub fn load(path: &Path) -> Result<LookSettings, SettingsError> {
        LookSettings::read(path).map(|loaded| loaded.value)
    }

    /// Pretty, human-readable RON that [`LookSettings::parse`] reads back to an equal
    /// value; the same look always gives the same bytes. Colours and per-channel values
    /// stay on one line.
    pub fn to_ron_string(&self) -> String {
        let config = ron::ser::PrettyConfig::new().depth_limit(2);
        let mut s = ron::ser::to_string_pretty(self, config).expect("LookSettings always serialises to RON");
        s.push('\n');
        s
    }
}

#[cfg(test)]
#[allow(clippy::field_reassign_with_default)]
mod tests {
    use super::*;
    use crate::settings::ToneOperator;

    fn default_text() -> String {
        LookSettings::default().to_ron_string()
    }

    /// Line (1-based) of the first line containing `needle`.
    fn line_of(text: &str, needle: &str) -> usize {
        text.lines().position(|l| l.contains(needle)).expect("needle present") + 1
    }

    #[test]
    fn round_trip_and_stable_bytes() {
        let mut s = LookSettings::default();
        s.tonemap.operator = ToneOperator::Filmic;
        s.tonemap.exposure_ev = -1.25;
        s.grading.lift = [0.01, -0.02, 0.03];
        s.lighting.shadows_enabled = false;
        s.lighting.shadow_map_size = 4096;
        let text = s.to_ron_string();
        let loaded = LookSettings::parse(&text, "mem.look.ron").unwrap();
        assert_eq!(loaded.value, s);
        assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
        assert_eq!(loaded.value.to_ron_string(), text, "save twice, same bytes");
        let d = default_text();
        assert!(d.contains("exposure_ev: 0.0"), "{d}");
        assert!(d.contains("operator: AcesFitted"), "{d}");
    }

    #[test]
    fn the_environment_and_its_file_round_trip_and_a_version_4_look_keeps_the_flat_ambient() {
        use crate::settings::EnvironmentSource;
        let mut s = LookSettings::default();
        s.environment.source = EnvironmentSource::Hdri;
        s.environment.file = "hdri/studio hall.exr".into();
        s.environment.rotation_deg = -90.0;
        let text = s.to_ron_string();
        assert!(text.contains("file: \"hdri/studio hall.exr\""), "{text}");
        let loaded = LookSettings::parse(&text, "e.look.ron").unwrap();
        assert_eq!(loaded.value, s);
        assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
        // A version-4 look (no environment section) migrates without a word to the flat ambient.
        let old: String = default_text()
            .replace("version: 6", "version: 4")
            .split("    environment: (")
            .enumerate()
            .map(|(i, part)| if i == 0 { part.to_string() } else { part.split_once("    ),\n").unwrap().1.to_string() })
            .collect();
        let loaded = LookSettings::parse(&old, "old.look.ron").unwrap();
        assert_eq!(loaded.migrated_from, Some(4));
        assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
        assert_eq!(loaded.value.environment.source, EnvironmentSource::Flat);
        // A typo in the new section is named.
        let msg = LookSettings::from_ron_str(&text.replace("background_blur", "backgroud_blur"), "t").unwrap_err();
        assert!(msg.to_string().contains("did you mean `background_blur`?"), "{msg}");
    }

    #[test]
    fn the_creative_lut_round_trips_and_a_version_5_look_names_none() {
        let mut s = LookSettings::default();
        s.grading.lut_file = "luts/film print.cube".into();
        s.grading.lut_mix = 0.4;
        let text = s.to_ron_string();
        assert!(text.contains("lut_file: \"luts/film print.cube\"") && text.contains("lut_mix: 0.4"), "{text}");
        let loaded = LookSettings::parse(&text, "l.look.ron").unwrap();
        assert_eq!(loaded.value, s);
        assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
        // A version-5 look (no LUT fields) migrates without a word to no LUT.
        let old = default_text()
            .replace("version: 6", "version: 5")
            .replace("        lut_mix: 1.0,\n", "")
            .replace("        lut_file: \"\",\n", "");
        assert!(!old.contains("lut_"), "{old}");
        let loaded = LookSettings::parse(&old, "old.look.ron").unwrap();
        assert_eq!((loaded.migrated_from, loaded.warnings.len()), (Some(5), 0), "{:?}", loaded.warnings);
        assert!(loaded.value.grading.lut_file.is_empty(), "no creative LUT");
        // A version-6 look that leaves the mix out is told so; out of range is an error.
        let missing = default_text().replace("        lut_mix: 1.0,\n", "");
        let warnings = LookSettings::parse(&missing, "m.look.ron").unwrap().warnings;
        assert!(warnings.iter().any(|w| w.contains("`grading.lut_mix` is missing")), "{warnings:?}");
        let msg = LookSettings::from_ron_str(&default_text().replace("lut_mix: 1.0", "lut_mix: 1.5"), "r").unwrap_err();
        assert!(msg.to_string().contains("grading.lut_mix = 1.5 is outside its range 0 to 1"), "{msg}");
    }

    #[test]
    fn unknown_field_names_the_nearest_with_position() {
        let text = default_text().replace("focal_depth_m:", "foacl_depth_m:");
        let line = line_of(&text, "foacl_depth_m:");
        let err = LookSettings::from_ron_str(&text, "presets/x.look.ron").unwrap_err();
        let msg = err.to_string();
        assert!(matches!(err, SettingsError::Parse { .. }), "{msg}");
        assert!(msg.starts_with(&format!("presets/x.look.ron:{line}:")), "{msg}");
        assert!(msg.ends_with("unknown field `foacl_depth_m` in `dof`; did you mean `focal_depth_m`?"), "{msg}");
        // A section name at the top level.
        let text = default_text().replace("heatmap:", "heatmop:");
        let msg = LookSettings::from_ron_str(&text, "t").unwrap_err().to_string();
        assert!(msg.contains("unknown field `heatmop`; did you mean `heatmap`?"), "{msg}");
        // Nothing close: the fields are listed.
        let text = default_text().replace("exposure_ev:", "zzzzzzzz:");
        let msg = LookSettings::from_ron_str(&text, "t").unwrap_err().to_string();
        assert!(msg.contains("(the fields are: operator, exposure_ev, filmic_white_point)"), "{msg}");
    }

    #[test]
    fn missing_fields_take_defaults_and_are_reported() {
        let text: String =
            default_text().lines().filter(|l| !l.contains("filmic_white_point")).map(|l| format!("{l}\n")).collect();
        let loaded = LookSettings::parse(&text, "m.look.ron").unwrap();
        assert_eq!(loaded.value, LookSettings::default());
        assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
        assert!(loaded.warnings[0].contains("`tonemap.filmic_white_point` is missing; it takes its default 11.2"));
        assert!(loaded.warnings[0].starts_with("m.look.ron:"), "{}", loaded.warnings[0]);
        // A whole section, and an empty file body.
        let loaded = LookSettings::parse("(version: 4)", "e").unwrap();
        assert_eq!(loaded.value, LookSettings::default());
        assert_eq!(loaded.warnings.len(), 6, "a version-4 file has no environment: {:?}", loaded.warnings);
        let loaded = LookSettings::parse("(version: 5)", "e").unwrap();
        assert_eq!(loaded.warnings.len(), 7, "{:?}", loaded.warnings);
        assert!(loaded.warnings.iter().any(|w| w.contains("section `environment` is missing")));
    }

    #[test]
    fn out_of_range_names_path_and_line() {
        let text = default_text().replace("exposure_ev: 0.0", "exposure_ev: 14.0");
        let line = line_of(&text, "exposure_ev: 14.0");
        let col = text.lines().nth(line - 1).unwrap().find("14.0").unwrap() + 1;
        let err = LookSettings::from_ron_str(&text, "presets/x.look.ron").unwrap_err();
        assert_eq!(
            err.to_string(),
            format!("presets/x.look.ron:{line}:{col}: tonemap.exposure_ev = 14 is outside its range -10 to 10 (EV)")
        );
    }

    #[test]
    fn newer_version_is_refused_naming_both() {
        let text =
            default_text().replace("version: 6", "version: 7").replace("budget: 8", "budget: 8, future_thing: 3");
        let err = LookSettings::from_ron_str(&text, "new.look.ron").unwrap_err();
        let msg = err.to_string();
        assert!(msg.starts_with(&format!("new.look.ron:{}:", line_of(&text, "version"))), "{msg}");
        assert!(
            msg.contains("version = 7 is newer than this build of lookdev, which reads look versions 1 to 6"),
            "{msg}"
        );
        let named = format!("LookSettings{text}");
        assert!(LookSettings::from_ron_str(&named, "n").unwrap_err().to_string().contains("newer"));
        let ok = format!("LookSettings{}", default_text());
        assert_eq!(LookSettings::from_ron_str(&ok, "n").unwrap(), LookSettings::default());
        let msg = LookSettings::from_ron_str("(version: 1.0)", "f").unwrap_err().to_string();
        assert!(msg.contains("version = 1.0 must be a whole number"), "{msg}");
    }

    #[test]
    fn version_1_migrates_the_ssao_tier_into_its_fields() {
        // Version 1 rendered Medium at quarter size whatever full_resolution said.
        let text = default_text()
            .replace("version: 6", "version: 1")
            .replace("full_resolution: false", "full_resolution: true")
            .replace("sample_count: 16", "sample_count: 30");
        let loaded = LookSettings::parse(&text, "old.look.ron").unwrap();
        assert_eq!(loaded.migrated_from, Some(1));
        assert_eq!(loaded.value.version, LOOK_VERSION);
        assert_eq!(loaded.value.ssao.effective(), (16, false, 2));
        assert_eq!(loaded.value.ssao.quality, SsaoQuality::Medium);
        assert_eq!(loaded.warnings.len(), 2, "{:?}", loaded.warnings);
        assert!(loaded.warnings[1].contains("ssao.full_resolution = true was overridden by quality Medium"));
        // Later versions' parameters take their defaults without a word.
        assert_eq!(loaded.value.lighting.ambient_specular, 1.0);
        // The same fields in a version-2 file are used, and the tier becomes Custom.
        let text = text.replace("version: 1", "version: 5");
        let loaded = LookSettings::parse(&text, "new.look.ron").unwrap();
        assert_eq!(loaded.value.ssao.effective(), (30, true, 2));
        assert_eq!(loaded.value.ssao.quality, SsaoQuality::Custom);
        assert!(loaded.warnings[0].contains("loaded as Custom"), "{:?}", loaded.warnings);
    }

    #[test]
    fn truncated_or_garbled_text_is_an_error_not_a_panic() {
        let text = default_text();
        for cut in [0, 1, text.len() / 3, text.len() / 2, text.len() - 3] {
            let msg = LookSettings::from_ron_str(&text[..cut], "t.look.ron").map(|_| ()).unwrap_err().to_string();
            assert!(msg.starts_with("t.look.ron"), "{msg}");
        }
        let msg = LookSettings::from_ron_str("(version: 2, lighting: (", "t").unwrap_err().to_string();
        assert!(msg.contains("truncated"), "{msg}");
        assert!(LookSettings::from_ron_str("}}}]]) ::: \"", "t").is_err());
    }

    #[test]
    fn a_byte_order_mark_is_accepted_and_long_names_are_cut() {
        let text = format!("\u{feff}{}", default_text());
        assert_eq!(LookSettings::from_ron_str(&text, "b").unwrap(), LookSettings::default());
        let long = "A".repeat(100_000);
        let text = default_text().replace("AcesFitted", &long);
        let msg = LookSettings::from_ron_str(&text, "o").unwrap_err().to_string();
        assert!(msg.len() < 400, "{} chars", msg.len());
        let text = default_text().replace("AcesFitted", "AcesFited");
        let msg = LookSettings::from_ron_str(&text, "o").unwrap_err().to_string();
        assert!(msg.contains("unknown value `AcesFited`"), "{msg}");
        assert!(msg.contains("did you mean `AcesFitted`?"), "{msg}");
    }

    #[test]
    fn out_of_range_array_component_located() {
        let mut s = LookSettings::default();
        s.grading.gain = [1.0, 9.0, 1.0];
        s.heatmap.budget = 0;
        let text = s.to_ron_string();
        let err = LookSettings::from_ron_str(&text, "g.look.ron").unwrap_err();
        let SettingsError::Invalid { issues } = &err else { panic!("{err}") };
        assert_eq!(issues.len(), 2);
        assert_eq!(issues[0].issue.path, "heatmap.budget");
        assert_eq!(issues[1].issue.path, "grading.gain[1]");
        let pos = issues[1].location.pos.unwrap();
        let line_text = text.lines().nth(pos.line - 1).unwrap();
        let rest: String = line_text.chars().skip(pos.column - 1).collect();
        assert!(rest.starts_with("9.0"), "{rest}");
        assert!(err.to_string().contains("(and 1 more invalid value)"));
    }

    #[test]
    fn reading_refuses_folders_and_huge_files() {
        let dir = std::env::temp_dir().join(format!("lookdev-read-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let msg = LookSettings::load(&dir).unwrap_err().to_string();
        assert!(msg.contains("it is a folder"), "{msg}");
        let big = dir.join("big.look.ron");
        std::fs::write(&big, vec![b' '; (MAX_TEXT_FILE_BYTES + 1) as usize]).unwrap();
        let msg = LookSettings::load(&big).unwrap_err().to_string();
        assert!(msg.contains("over the limit"), "{msg}");
        std::fs::remove_dir_all(&dir).unwrap();
        #[cfg(unix)]
        {
            let msg = LookSettings::load(Path::new("/dev/zero")).unwrap_err().to_string();
            assert!(msg.contains("not a regular file"), "{msg}");
        }
    }

    #[test]
    fn deep_nesting_is_refused_at_the_bracket_before_parsing() {
        use crate::settings::ron_scan::nesting_depth;
        assert_eq!(nesting_depth(&default_text(), MAX_NESTING), Ok(LOOK_NESTING));
        let msg = LookSettings::from_ron_str(&"[".repeat(100_000), "deep.look.ron").unwrap_err().to_string();
        assert_eq!(msg, "deep.look.ron:1:129: nesting deeper than 128 levels; a look file needs at most 3");
        // Inside a field's value, on a later line; brackets in a comment do not count.
        let text = default_text()
            .replace("exposure_ev: 0.0", &format!("exposure_ev: /* {} */ {}", "(".repeat(500), "(".repeat(200)));
        let line = line_of(&text, "exposure_ev:");
        let column = text.lines().nth(line - 1).unwrap().find("*/").unwrap() + 3 + MAX_NESTING - 1;
        let msg = LookSettings::from_ron_str(&text, "d").unwrap_err().to_string();
        assert_eq!(msg, format!("d:{line}:{column}: nesting deeper than 128 levels; a look file needs at most 3"));
        // At the cap the file reaches the parser, which says what is wrong with it.
        let text = format!("{}{}", "[".repeat(MAX_NESTING), "]".repeat(MAX_NESTING));
        let msg = LookSettings::from_ron_str(&text, "d").unwrap_err().to_string();
        assert!(msg.starts_with("d:1:") && !msg.contains("nesting"), "{msg}");
        // ron's own limit, the second guard, is a sentence too.
        let said = describe_ron_error(&ron::Error::ExceededRecursionLimit, &|_| None);
        assert_eq!(said, "nested too deep to parse (past ron's recursion limit of 128)");
    }

    #[test]
    fn edit_distance_counts_swaps_as_one() {
        assert_eq!(edit_distance("foacl", "focal"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(nearest("exposur", ["operator", "exposure_ev"]), None);
        assert_eq!(nearest("exposure_e", ["operator", "exposure_ev"]), Some("exposure_ev"));
    }
}
