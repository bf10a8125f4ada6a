//! Sequences (`*.sequence.ron`): shots cut together. A sequence is a name, a frame rate and
//! an ordered list of cuts; each cut is a shot file (relative to the sequence), trimmed to
//! the part from `in_s` to `out_s` of the shot's time, with an optional look that replaces
//! the shot's. A cut switches camera and look at once: nothing interpolates across it.
//!
//! Sequence time runs through the cuts one after another: [`Sequence::at`] maps a time (or
//! frame N at N / `frame_rate`) to the cut and the shot time it shows, a pure function the
//! command line (and later the editor and the export) share. Read with the same rules as
//! looks and shots: unknown fields name the nearest known one with file:line:column, a
//! newer version is refused naming both, out-of-range values get one sentence each.

use std::path::{Path, PathBuf};

use lookdev_renderer::settings::RangeIssue;
use lookdev_renderer::settings::file::{Loaded, SettingsError, read_text_file};
use serde::{Deserialize, Serialize};

use super::versioned;

/// The sequence-file format version this build reads and writes.
pub const SEQUENCE_VERSION: u32 = 1;

/// How deep a sequence file's brackets nest: the sequence, its cuts, a cut, `Some(`.
pub const SEQUENCE_NESTING: usize = 4;

/// How sequence files are read ([`versioned::parse`]).
const SEQUENCE_FORMAT: versioned::Format = versioned::Format {
    kind: "sequence",
    version: SEQUENCE_VERSION,
    nesting: SEQUENCE_NESTING,
    section_of: |name| match name {
        "Cut" => Some("cut"),
        _ => None,
    },
};

fn version_one() -> u32 {
    1
}

/// A sequence of shots.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sequence {
    #[serde(default = "version_one")]
    pub version: u32,
    pub name: String,
    /// Frames per second of the sequence's renders (frame N shows time N / frame_rate).
    pub frame_rate: f32,
    pub cuts: Vec<Cut>,
    /// The look volumes every cut is seen through (a `.volumes.ron` relative to the
    /// sequence); None: the first cut's shot's, if it names any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub volumes: Option<PathBuf>,
}

/// One shot of a sequence, trimmed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cut {
    /// The shot file, relative to the sequence file's folder.
    pub shot: PathBuf,
    /// Where the cut enters the shot, seconds of shot time.
    #[serde(default)]
    pub in_s: f32,
    /// Where it leaves, seconds of shot time (None: the shot's end).
    #[serde(default)]
    pub out_s: Option<f32>,
    /// A look file (relative to the sequence) that replaces the shot's own look.
    #[serde(default)]
    pub look: Option<PathBuf>,
}

/// Where a sequence time falls: the cut and the shot time it shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CutTime {
    /// The cut's index in [`Sequence::cuts`].
    pub cut: usize,
    pub shot_time_s: f32,
}

impl Sequence {
    /// Each cut's length in seconds, given each cut's shot duration.
    pub fn cut_lengths_s(&self, shot_durations_s: &[f32]) -> Vec<f32> {
        self.cuts
            .iter()
            .zip(shot_durations_s)
            .map(|(cut, &duration)| (cut.out_s.unwrap_or(duration) - cut.in_s).max(0.0))
            .collect()
    }

    /// Where each cut starts and ends in sequence time, seconds: the lengths summed in f32
    /// in order, so that a cut's end is exactly the next cut's start (the game export
    /// writes these, and [`Sequence::at`] compares against them).
    pub fn cut_spans_s(&self, shot_durations_s: &[f32]) -> Vec<(f32, f32)> {
        let mut start = 0.0f32;
        self.cut_lengths_s(shot_durations_s)
            .into_iter()
            .map(|length| {
                let span = (start, start + length);
                start = span.1;
                span
            })
            .collect()
    }

    /// The cut and shot time at sequence time `time_s` (a cut owns its first instant, the
    /// next cut its last: a cut switches at once), or None past the end.
    pub fn at(&self, time_s: f32, shot_durations_s: &[f32]) -> Option<CutTime> {
        let spans = self.cut_spans_s(shot_durations_s);
        let cut = spans.iter().position(|&(start, end)| time_s >= start && time_s < end)?;
        Some(CutTime { cut, shot_time_s: self.cuts[cut].in_s + (time_s - spans[cut].0) })
    }

    /// The sequence's length in seconds.
    pub fn duration_s(&self, shot_durations_s: &[f32]) -> f32 {
        self.cut_lengths_s(shot_durations_s).iter().sum()
    }

    /// The shot file of cut `i`, resolved against the sequence's folder.
    pub fn shot_path(&self, i: usize, sequence_path: &Path) -> PathBuf {
        sequence_path.parent().unwrap_or(Path::new(".")).join(&self.cuts[i].shot)
    }

    /// The look volumes file it names, resolved against the sequence's folder.
    pub fn volumes_path(&self, sequence_path: &Path) -> Option<PathBuf> {
        let volumes = self.volumes.as_ref()?;
        Some(sequence_path.parent().unwrap_or(Path::new(".")).join(volumes))
    }

    /// The look file that replaces cut `i`'s shot's look, resolved against the sequence's
    /// folder.
    pub fn look_path(&self, i: usize, sequence_path: &Path) -> Option<PathBuf> {
        let look = self.cuts[i].look.as_ref()?;
        Some(sequence_path.parent().unwrap_or(Path::new(".")).join(look))
    }

    /// Every value out of range, one issue each (the trims against the shots' durations
    /// are checked by [`Sequence::check_trims`] once the shots are read).
    pub fn validate(&self) -> Vec<RangeIssue> {
        let mut issues = Vec::new();
        if !(self.frame_rate >= 1.0 && self.frame_rate <= 240.0) {
            issues.push(RangeIssue::new(
                "frame_rate",
                format!("frame_rate = {} must be from 1 to 240 frames per second", self.frame_rate),
            ));
        }
        if self.cuts.is_empty() {
            issues.push(RangeIssue::new("cuts", "cuts is empty: a sequence needs at least one shot".into()));
        }
        for (i, cut) in self.cuts.iter().enumerate() {
            if !(cut.in_s >= 0.0 && cut.in_s.is_finite()) {
                issues.push(RangeIssue::new(
                    &format!("cuts[{i}].in_s"),
                    format!("cuts[{i}].in_s = {} must be 0 or more seconds", cut.in_s),
                ));
            }
            if let Some(out) = cut.out_s
                && !(out > cut.in_s && out.is_finite())
            {
                issues.push(RangeIssue::new(
                    &format!("cuts[{i}].out_s"),
                    format!("cuts[{i}].out_s = {out} must come after in_s = {} s", cut.in_s),
                ));
            }
        }
        issues
    }

    /// Each trim against its shot's duration: one sentence per cut that leaves its shot.
    pub fn check_trims(&self, shot_durations_s: &[f32]) -> Vec<String> {
        let mut problems = Vec::new();
        for (i, (cut, &duration)) in self.cuts.iter().zip(shot_durations_s).enumerate() {
            let out = cut.out_s.unwrap_or(duration);
            if cut.in_s >= duration || out > duration + 1e-4 {
                problems.push(format!(
                    "cuts[{i}] ({}) trims {} to {} s, outside the shot's 0 to {duration} s",
                    cut.shot.display(),
                    cut.in_s,
                    out
                ));
            }
        }
        problems
    }

    /// Read a sequence file's text (`file_label` names it in errors).
    pub fn parse(text: &str, file_label: &str) -> Result<Loaded<Sequence>, SettingsError> {
        let mut sequence: Sequence = versioned::parse(text, file_label, &SEQUENCE_FORMAT, Sequence::validate)?;
        sequence.version = SEQUENCE_VERSION;
        Ok(Loaded { value: sequence, warnings: Vec::new(), migrated_from: None })
    }

    /// Read a sequence file.
    pub fn read(path: &Path) -> Result<Loaded<Sequence>, SettingsError> {
        let text = read_text_file(path)?;
        Sequence::parse(&text, &path.display().to_string())
    }

    /// Pretty RON that [`Sequence::parse`] reads back equal.
    pub fn to_ron_string(&self) -> String {
        let config = ron::ser::PrettyConfig::new().depth_limit(3);
        let mut s = ron::ser::to_string_pretty(self, config).expect("a sequence always serialises");
        s.push('\n');
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sequence() -> Sequence {
        let cut = |shot: &str, in_s: f32, out_s: Option<f32>| Cut { shot: shot.into(), in_s, out_s, look: None };
        Sequence {
            version: 1,
            name: "three".into(),
            volumes: None,
            frame_rate: 24.0,
            cuts: vec![
                cut("a.shot.ron", 1.0, Some(3.0)),
                cut("b.shot.ron", 0.0, None),
                cut("a.shot.ron", 4.0, Some(5.0)),
            ],
        }
    }

    #[test]
    fn sequence_time_runs_through_the_cuts_and_switches_at_once() {
        let s = sequence();
        let durations = [6.0, 1.5, 6.0];
        assert_eq!(s.cut_lengths_s(&durations), [2.0, 1.5, 1.0]);
        assert_eq!(s.duration_s(&durations), 4.5);
        assert_eq!(s.at(0.0, &durations), Some(CutTime { cut: 0, shot_time_s: 1.0 }));
        assert_eq!(s.at(1.999, &durations).unwrap().cut, 0);
        assert_eq!(s.at(2.0, &durations), Some(CutTime { cut: 1, shot_time_s: 0.0 }), "the next cut owns the cut");
        assert_eq!(s.at(3.5, &durations), Some(CutTime { cut: 2, shot_time_s: 4.0 }));
        assert_eq!(s.at(4.5, &durations), None, "past the end");
        assert_eq!(s.check_trims(&durations), Vec::<String>::new());
        assert_eq!(s.check_trims(&[6.0, 1.5, 4.5]).len(), 1, "a trim past its shot's end");
    }

    #[test]
    fn reading_is_strict_about_typos_and_ranges_and_round_trips() {
        let s = sequence();
        let text = s.to_ron_string();
        assert_eq!(Sequence::parse(&text, "s.sequence.ron").unwrap().value, s);
        let typo = text.replace("in_s", "inn_s");
        let err = Sequence::parse(&typo, "s.sequence.ron").unwrap_err().to_string();
        assert!(err.contains("s.sequence.ron:") && err.contains("in_s"), "{err}");
        let bad = text.replace("frame_rate: 24.0", "frame_rate: 0.0");
        let err = Sequence::parse(&bad, "s.sequence.ron").unwrap_err().to_string();
        assert!(err.contains("frame_rate = 0") && err.contains("s.sequence.ron:"), "{err}");
        let newer = text.replacen("version: 1", "version: 9", 1);
        let err = Sequence::parse(&newer, "s.sequence.ron").unwrap_err().to_string();
        assert!(err.contains("version = 9") && err.contains("versions 1 to 1"), "{err}");
        let backwards = text.replace("out_s: Some(3.0)", "out_s: Some(0.5)");
        let err = Sequence::parse(&backwards, "s.sequence.ron").unwrap_err().to_string();
        assert!(err.contains("cuts[0].out_s = 0.5 must come after in_s = 1"), "{err}");
    }
}
