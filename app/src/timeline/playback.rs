//! Story mode's playback: whether the viewport shows the shot, the playhead, play / loop and
//! keying switches, and the pure step that advances the playhead. None of it is saved with
//! the document, and none of it is the timeline widget's view (zoom, selection, drags, hit
//! boxes: [`super::widget::TimelineUi`]).

/// The playback state.
#[derive(Clone, Debug, PartialEq)]
pub struct Playback {
    /// Story mode: the viewport shows the shot at the playhead and edits write keys.
    pub story_mode: bool,
    /// The playhead, seconds.
    pub time_s: f32,
    pub playing: bool,
    pub looping: bool,
    /// The loop range (in, out), seconds; None: the whole shot.
    pub loop_range: Option<(f32, f32)>,
    /// Record every edit as a key at the playhead.
    pub auto_key: bool,
    /// Look through the shot's camera (else the free camera).
    pub through_shot_camera: bool,
    /// The clock (egui's input time, seconds) at the last step while playing.
    last_tick_s: Option<f64>,
}

impl Default for Playback {
    fn default() -> Self {
        Playback {
            story_mode: false,
            time_s: 0.0,
            playing: false,
            looping: true,
            loop_range: None,
            auto_key: false,
            through_shot_camera: true,
            last_tick_s: None,
        }
    }
}

impl Playback {
    /// One frame of playback at clock `now_s`: the playhead moves on by the time since the
    /// last step (at most half a second), wrapping into the loop range while looping, else
    /// stopping at the shot's end (`duration_s`, `fps` frames a second). Returns whether it
    /// was playing (when it was not, nothing moves).
    pub fn advance(&mut self, now_s: f64, duration_s: f32, fps: f32) -> bool {
        if !self.playing {
            self.last_tick_s = None;
            return false;
        }
        let dt = self.last_tick_s.map_or(0.0, |last| (now_s - last) as f32);
        self.last_tick_s = Some(now_s);
        let (start, end) = self.loop_range.filter(|_| self.looping).unwrap_or((0.0, duration_s));
        let mut t = self.time_s + dt.clamp(0.0, 0.5);
        if t > end || t < start {
            if self.looping {
                t = start + (t - start).rem_euclid((end - start).max(1.0 / fps));
            } else {
                t = duration_s.min(t);
                if t >= duration_s {
                    self.playing = false;
                }
            }
        }
        self.time_s = t;
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn playing_wraps_in_the_loop_range_and_stops_at_the_end_without_it() {
        let mut p = Playback { playing: true, loop_range: Some((1.0, 2.0)), time_s: 1.5, ..Default::default() };
        assert!(p.advance(10.0, 4.0, 24.0), "the first step starts the clock");
        assert_eq!(p.time_s, 1.5);
        p.advance(10.4, 4.0, 24.0);
        assert!((p.time_s - 1.9).abs() < 1e-5);
        p.advance(10.6, 4.0, 24.0);
        assert!((p.time_s - 1.1).abs() < 1e-4, "wrapped to {}", p.time_s);
        let mut p = Playback { playing: true, looping: false, time_s: 3.8, ..Default::default() };
        p.advance(0.0, 4.0, 24.0);
        p.advance(0.4, 4.0, 24.0);
        assert_eq!((p.time_s, p.playing), (4.0, false), "stops at the end");
        assert!(!p.advance(0.5, 4.0, 24.0));
    }
}
