//! Edits of a shot's keys by reference (track + index): what the timeline widget does to
//! a selection, kept as pure functions over a [`Shot`] so they are testable without a UI.

use super::curve::{Interpolation, ScalarKey};
use super::shot::{CameraKey, Shot};

/// A track of a shot.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum TrackRef {
    Camera,
    /// A parameter track, by its look path.
    Param(String),
}

impl TrackRef {
    pub fn label(&self) -> &str {
        match self {
            TrackRef::Camera => "Camera",
            TrackRef::Param(p) => p,
        }
    }
}

/// One key of a shot.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct KeyRef {
    pub track: TrackRef,
    pub index: usize,
}

/// A copied key, with its time relative to the first copied key.
#[derive(Clone, Debug, PartialEq)]
pub enum Clip {
    Camera { offset_s: f32, key: CameraKey },
    Param { path: String, offset_s: f32, key: ScalarKey },
}

/// Every track of `shot`, camera first.
pub fn tracks(shot: &Shot) -> Vec<TrackRef> {
    std::iter::once(TrackRef::Camera).chain(shot.tracks.iter().map(|t| TrackRef::Param(t.path.clone()))).collect()
}

/// The times of the keys of `track`.
pub fn key_times(shot: &Shot, track: &TrackRef) -> Vec<f32> {
    match track {
        TrackRef::Camera => shot.camera.keys.iter().map(|k| k.time_s).collect(),
        TrackRef::Param(p) => shot.track(p).map(|t| t.keys.iter().map(|k| k.time_s).collect()).unwrap_or_default(),
    }
}

pub fn key_time(shot: &Shot, key: &KeyRef) -> Option<f32> {
    key_times(shot, &key.track).get(key.index).copied()
}

pub fn key_interpolation(shot: &Shot, key: &KeyRef) -> Option<Interpolation> {
    match &key.track {
        TrackRef::Camera => shot.camera.keys.get(key.index).map(|k| k.interpolation),
        TrackRef::Param(p) => shot.track(p).and_then(|t| t.keys.get(key.index)).map(|k| k.interpolation),
    }
}

fn set_time(shot: &mut Shot, key: &KeyRef, time_s: f32) {
    match &key.track {
        TrackRef::Camera => {
            if let Some(k) = shot.camera.keys.get_mut(key.index) {
                k.time_s = time_s;
            }
        }
        TrackRef::Param(p) => {
            if let Some(k) = shot.tracks.iter_mut().find(|t| t.path == *p).and_then(|t| t.keys.get_mut(key.index)) {
                k.time_s = time_s;
            }
        }
    }
}

/// Set the times of keys (given with their new times), keep every track sorted, and
/// return where the keys are now. Keys landing on the same time as another key of their
/// track replace it.
pub fn set_key_times(shot: &mut Shot, moves: &[(KeyRef, f32)]) -> Vec<KeyRef> {
    let end = shot.duration_s;
    // Tag the moved keys with NaN-free sentinel order: move, then sort, then find them by
    // (track, new time).
    for (key, t) in moves {
        set_time(shot, key, t.clamp(0.0, end));
    }
    let half_frame = 0.25 / shot.frame_rate.max(1.0);
    let moved: Vec<(TrackRef, f32)> = moves.iter().map(|(k, t)| (k.track.clone(), t.clamp(0.0, end))).collect();
    // Within each track, a moved key wins over an unmoved one at the same time.
    shot.camera.keys.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    dedup_by_time(
        &mut shot.camera.keys,
        |k| k.time_s,
        half_frame,
        |t| moved.iter().any(|(tr, mt)| *tr == TrackRef::Camera && *mt == t),
    );
    for track in &mut shot.tracks {
        track.keys.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        let path = TrackRef::Param(track.path.clone());
        dedup_by_time(
            &mut track.keys,
            |k| k.time_s,
            half_frame,
            |t| moved.iter().any(|(tr, mt)| *tr == path && *mt == t),
        );
    }
    shot.normalize();
    moved
        .iter()
        .filter_map(|(track, t)| {
            let index = key_times(shot, track).iter().position(|kt| kt == t)?;
            Some(KeyRef { track: track.clone(), index })
        })
        .collect()
}

/// Drop keys closer than `tolerance` to a neighbour, keeping the one `is_moved` prefers.
fn dedup_by_time<K>(keys: &mut Vec<K>, time: impl Fn(&K) -> f32, tolerance: f32, is_moved: impl Fn(f32) -> bool) {
    let mut i = 1;
    while i < keys.len() {
        if (time(&keys[i]) - time(&keys[i - 1])).abs() <= tolerance {
            let drop = if is_moved(time(&keys[i])) { i - 1 } else { i };
            keys.remove(drop);
        } else {
            i += 1;
        }
    }
}

/// Remove keys (parameter tracks left empty are removed too).
pub fn delete_keys(shot: &mut Shot, keys: &[KeyRef]) {
    let mut camera: Vec<usize> = keys.iter().filter(|k| k.track == TrackRef::Camera).map(|k| k.index).collect();
    camera.sort_unstable();
    for i in camera.into_iter().rev() {
        if i < shot.camera.keys.len() {
            shot.camera.keys.remove(i);
        }
    }
    for track in &mut shot.tracks {
        let mut idx: Vec<usize> =
            keys.iter().filter(|k| k.track == TrackRef::Param(track.path.clone())).map(|k| k.index).collect();
        idx.sort_unstable();
        for i in idx.into_iter().rev() {
            if i < track.keys.len() {
                track.keys.remove(i);
            }
        }
    }
    shot.tracks.retain(|t| !t.keys.is_empty());
}

/// Set the interpolation out of each key.
pub fn set_interpolation(shot: &mut Shot, keys: &[KeyRef], interpolation: Interpolation) {
    for key in keys {
        match &key.track {
            TrackRef::Camera => {
                if let Some(k) = shot.camera.keys.get_mut(key.index) {
                    k.interpolation = interpolation;
                }
            }
            TrackRef::Param(p) => {
                if let Some(k) = shot.tracks.iter_mut().find(|t| t.path == *p).and_then(|t| t.keys.get_mut(key.index)) {
                    k.interpolation = interpolation;
                }
            }
        }
    }
}

/// Copy keys, their times relative to the earliest.
pub fn copy_keys(shot: &Shot, keys: &[KeyRef]) -> Vec<Clip> {
    let first = keys.iter().filter_map(|k| key_time(shot, k)).fold(f32::INFINITY, f32::min);
    keys.iter()
        .filter_map(|k| match &k.track {
            TrackRef::Camera => {
                let key = *shot.camera.keys.get(k.index)?;
                Some(Clip::Camera { offset_s: key.time_s - first, key })
            }
            TrackRef::Param(p) => {
                let key = *shot.track(p)?.keys.get(k.index)?;
                Some(Clip::Param { path: p.clone(), offset_s: key.time_s - first, key })
            }
        })
        .collect()
}

/// Paste copied keys with the earliest at `time_s`; returns the pasted keys.
pub fn paste_keys(shot: &mut Shot, clips: &[Clip], time_s: f32) -> Vec<KeyRef> {
    let mut moves = Vec::new();
    for clip in clips {
        match clip {
            Clip::Camera { offset_s, key } => {
                let t = (time_s + offset_s).clamp(0.0, shot.duration_s);
                shot.camera.keys.push(CameraKey { time_s: t, ..*key });
                moves.push((TrackRef::Camera, t));
            }
            Clip::Param { path, offset_s, key } => {
                let t = (time_s + offset_s).clamp(0.0, shot.duration_s);
                shot.set_param_key(path, t, key.value);
                if let Some(k) = shot
                    .tracks
                    .iter_mut()
                    .find(|tr| tr.path == *path)
                    .and_then(|tr| tr.keys.iter_mut().find(|k| k.time_s == t))
                {
                    k.interpolation = key.interpolation;
                    k.tangents = key.tangents;
                }
                moves.push((TrackRef::Param(path.clone()), t));
            }
        }
    }
    let refs: Vec<(KeyRef, f32)> = moves
        .iter()
        .filter_map(|(track, t)| {
            let index = key_times(shot, track).iter().position(|kt| kt == t)?;
            Some((KeyRef { track: track.clone(), index }, *t))
        })
        .collect();
    set_key_times(shot, &refs)
}

/// Scale the keys' timing around `pivot_s` by `factor` (retime); returns where they are.
pub fn retime_keys(shot: &mut Shot, keys: &[KeyRef], pivot_s: f32, factor: f32) -> Vec<KeyRef> {
    let moves: Vec<(KeyRef, f32)> =
        keys.iter().filter_map(|k| Some((k.clone(), pivot_s + (key_time(shot, k)? - pivot_s) * factor))).collect();
    set_key_times(shot, &moves)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shot() -> Shot {
        let mut s = Shot::new("t", "story", 10.0, 24.0);
        for (t, v) in [(0.0, 1.0), (2.0, 2.0), (4.0, 3.0)] {
            s.set_param_key("dof.focal_depth_m", t, v);
        }
        s
    }

    #[test]
    fn moving_keeps_tracks_sorted_and_follows_the_keys() {
        let mut s = shot();
        let k = KeyRef { track: TrackRef::Param("dof.focal_depth_m".into()), index: 0 };
        let moved = set_key_times(&mut s, &[(k, 3.0)]);
        assert_eq!(key_times(&s, &TrackRef::Param("dof.focal_depth_m".into())), [2.0, 3.0, 4.0]);
        assert_eq!(moved[0].index, 1);
        assert_eq!(s.track("dof.focal_depth_m").unwrap().keys[1].value, 1.0);
    }

    #[test]
    fn copy_paste_retime_delete() {
        let mut s = shot();
        let track = TrackRef::Param("dof.focal_depth_m".into());
        let refs: Vec<KeyRef> = (0..2).map(|index| KeyRef { track: track.clone(), index }).collect();
        let clips = copy_keys(&s, &refs);
        let pasted = paste_keys(&mut s, &clips, 6.0);
        assert_eq!(key_times(&s, &track), [0.0, 2.0, 4.0, 6.0, 8.0]);
        assert_eq!(pasted.len(), 2);
        let retimed = retime_keys(&mut s, &pasted, 6.0, 0.5);
        assert_eq!(key_times(&s, &track), [0.0, 2.0, 4.0, 6.0, 7.0]);
        delete_keys(&mut s, &retimed);
        assert_eq!(key_times(&s, &track), [0.0, 2.0, 4.0]);
        set_interpolation(&mut s, &[KeyRef { track: track.clone(), index: 1 }], Interpolation::Constant);
        assert_eq!(s.track("dof.focal_depth_m").unwrap().keys[1].interpolation, Interpolation::Constant);
        delete_keys(&mut s, &(0..3).map(|index| KeyRef { track: track.clone(), index }).collect::<Vec<_>>());
        assert!(s.tracks.is_empty(), "an emptied track goes away");
    }
}
