//! The timeline widget's own state ([`TimelineUi`]): its view (zoom, scroll), the key
//! selection, drags, the clipboard and last frame's hit boxes. The editor state holds it;
//! it depends on nothing of the editor's, so the widget (`timeline/widget.rs`, which reads
//! and edits the editor state) and the state never import each other.

use egui::{Pos2, Rect};

use super::edit::{Clip, KeyRef};
use super::shot::Shot;

/// A drag in progress on the canvas.
#[derive(Clone, Debug, PartialEq)]
pub enum Drag {
    Scrub,
    Pan {
        start_s: f32,
    },
    Box {
        start: Pos2,
    },
    /// Selected keys, with their times when the drag began and the time grabbed.
    Keys {
        origin: Vec<(KeyRef, f32)>,
        grab_s: f32,
    },
}

/// Which end of a cut a trim drags.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CutEnd {
    In,
    Out,
}

/// A drag in progress on the sequence track.
#[derive(Clone, Debug, PartialEq)]
pub enum CutDrag {
    /// Cut `cut` moving to another place in the list (dropped where the pointer is).
    Move { cut: usize },
    /// Cut `cut`'s in or out point, with its trim when the drag began and the sequence
    /// time grabbed.
    Trim { cut: usize, end: CutEnd, in_s: f32, out_s: f32, grab_s: f32 },
}

/// The timeline widget's own state: its view (zoom, scroll), the key selection, drags, the
/// clipboard and last frame's hit boxes. None of it is saved with the document; the
/// playhead and the transport's switches are [`crate::timeline::playback::Playback`].
#[derive(Clone, Debug, PartialEq)]
pub struct TimelineUi {
    /// The time at the canvas's left edge, seconds.
    pub view_start_s: f32,
    /// Zoom: points per second.
    pub px_per_s: f32,
    /// Zoom the canvas to the whole shot when it next draws: on the first frame, when a
    /// shot is opened, and on Home over the canvas or the toolbar's Fit.
    pub fit_pending: bool,
    pub selection: Vec<KeyRef>,
    pub drag: Option<Drag>,
    pub clipboard: Vec<Clip>,
    /// The retime factor the toolbar applies.
    pub retime_factor: f32,
    /// Where each diamond was drawn last frame (hit testing and tests).
    pub key_rects: Vec<(KeyRef, Rect)>,
    /// The canvas's ruler, last frame (tests scrub on it).
    pub ruler_rect: Option<Rect>,
    /// The shot as it was when a key drag began (the drag re-applies its offset to it).
    pub drag_origin_shot: Option<Shot>,
    /// The curve view's key being dragged: its track and index.
    pub curve_drag: Option<(String, usize)>,
    /// A drag on the sequence track.
    pub cut_drag: Option<CutDrag>,
    /// Where each cut's block was drawn last frame (hit testing and tests).
    pub cut_rects: Vec<Rect>,
}

impl Default for TimelineUi {
    fn default() -> Self {
        TimelineUi {
            view_start_s: -0.25,
            px_per_s: 60.0,
            fit_pending: true,
            selection: Vec::new(),
            drag: None,
            clipboard: Vec::new(),
            retime_factor: 1.0,
            key_rects: Vec::new(),
            ruler_rect: None,
            drag_origin_shot: None,
            curve_drag: None,
            cut_drag: None,
            cut_rects: Vec::new(),
        }
    }
}
