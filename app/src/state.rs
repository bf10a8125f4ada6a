//! The editor's state, kept apart from drawing: the document session (scene reference,
//! look, camera, undo; see [`crate::document`]) and the UI state around it: the loaded
//! scene, the camera controller, the debug view, the focus tools, the DoF plot and the
//! last GPU timings.
//!
//! Nothing here knows about wgpu or egui widgets; the panels (`ui/`) edit the document
//! through the session's funnel and the viewport (`viewport/`) turns it into pixels. A
//! [`EditorState::revision`] counter goes up whenever anything that affects the picture
//! changes, so the viewport renders a new frame only when it has to.

use lookdev_renderer::settings::{DofSettings, ParamValue};
use lookdev_renderer::{Camera, DebugView, LookSettings, PassTime, Scene};

use crate::camera_control::{CameraController, GameCamera};
use crate::document::{Document, Session};
use crate::scene_loading;

/// What the timeline spans: the open sequence (in sequence time) or the shot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimelineSpan {
    pub duration_s: f32,
    pub frame_rate: f32,
    /// The timeline's time minus this is the edited shot's time (0 without a sequence).
    pub shot_offset_s: f32,
}

/// The built-in scene the editor opens when no file is given.
pub const DEFAULT_SCENE: &str = "game";

/// GPU pass timing: whether and how often to measure (timestamp read-back blocks the CPU,
/// so it happens only every few rendered frames, when asked, or once after a change) and
/// the last result.
#[derive(Clone, Debug)]
pub struct Profiling {
    /// The renderer's device has timestamp queries (set by the viewport).
    pub available: bool,
    /// The device is a software rasteriser (a CPU adapter such as lavapipe), so heavy views
    /// like `ssao-reference` take seconds per frame (set by the viewport).
    pub software_adapter: bool,
    /// Measure every `every_n_frames`-th rendered frame.
    pub continuous: bool,
    pub every_n_frames: u32,
    /// Measure again once the look, debug view or render size differ from the last measured
    /// frame's and no mouse button is held (so one drag is measured once, when it ends).
    pub auto: bool,
    /// Measure the next frame, rendering one even when nothing changed.
    pub measure_now: bool,
    /// Pass times of the last measured frame, and which render it was.
    pub last: Vec<PassTime>,
    pub last_frame: Option<u64>,
    /// What the last measured frame was rendered with.
    pub measured: Option<Measured>,
}

/// What the Stats tab shows besides the measured pass times.
#[derive(Clone, Debug, Default)]
pub struct FrameStats {
    /// The last [`FrameStats::HISTORY`] rendered frames: (rendered frame number, wall-clock
    /// milliseconds from the start of rendering to the GPU being done, the stage the frame
    /// resumed at or "whole frame", the render scale it used).
    pub recent: std::collections::VecDeque<(u64, f64, &'static str, f32)>,
    /// Editor frames (egui passes) so far, and those that rendered nothing new.
    pub ui_frames: u64,
    pub idle_frames: u64,
}

impl FrameStats {
    pub const HISTORY: usize = 240;

    pub fn push(&mut self, frame: u64, ms: f64, stage: &'static str, scale: f32) {
        if self.recent.len() == Self::HISTORY {
            self.recent.pop_front();
        }
        self.recent.push_back((frame, ms, stage, scale));
    }
}

/// Render scale: the viewport renders at `scale` x its size in pixels (0.25 to 1), and at
/// `interactive` x while a slider or the camera is being dragged (when `interactive_on`),
/// refining to `scale` when the gesture ends, as Blender's viewport does.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderScale {
    pub scale: f32,
    pub interactive_on: bool,
    pub interactive: f32,
}

impl RenderScale {
    pub const MIN: f32 = 0.25;
    pub const MAX: f32 = 1.0;

    /// The scale to render at now.
    pub fn current(&self, dragging: bool) -> f32 {
        let scale = self.scale.clamp(Self::MIN, Self::MAX);
        if dragging && self.interactive_on { self.interactive.clamp(Self::MIN, Self::MAX).min(scale) } else { scale }
    }
}

impl Default for RenderScale {
    fn default() -> RenderScale {
        RenderScale { scale: 1.0, interactive_on: true, interactive: 0.5 }
    }
}

/// The inputs of a measured frame that change its pass times.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    pub look: LookSettings,
    pub view: DebugView,
    /// Render size in pixels.
    pub size: (u32, u32),
}

impl Default for Profiling {
    fn default() -> Self {
        Profiling {
            available: false,
            software_adapter: false,
            continuous: false,
            every_n_frames: 30,
            auto: true,
            measure_now: false,
            last: Vec::new(),
            last_frame: None,
            measured: None,
        }
    }
}

impl Profiling {
    /// Whether render number `frame` (counting from 0) should be measured.
    pub fn wants(&self, frame: u64) -> bool {
        self.available
            && (self.measure_now || (self.continuous && frame.is_multiple_of(u64::from(self.every_n_frames.max(1)))))
    }

    /// Whether [`Profiling::auto`] asks for a measurement of a frame rendered from `look`,
    /// `view` at `size`: nothing measured yet, or something that changes the times differs.
    pub fn auto_wants(&self, look: &LookSettings, view: DebugView, size: (u32, u32)) -> bool {
        self.available
            && self.auto
            && self.measured.as_ref().is_none_or(|m| m.view != view || m.size != size || m.look != *look)
    }
}

/// The talk's depth-of-field focus tools ("Real-time editing in-game": target depth on the
/// mouse wheel, lock once, lock live), as the viewport applies them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FocusTools {
    /// Focus tool mode (T): the mouse wheel sets the target depth (the focal depth) instead
    /// of moving the camera.
    pub wheel_sets_focus: bool,
    /// Lock live (X1 + middle button, Shift+L): every rendered frame sets the focal depth to
    /// the depth under [`FocusTools::pin`].
    pub lock_live: bool,
    /// Where lock live reads the depth: the cursor's position at the last lock, as a fraction
    /// of the viewport (0..1, top left first), so it survives a resize.
    pub pin: Option<[f32; 2]>,
    /// What the last lock did, for the hint line ("locked 4.21 m", "sky: focus unchanged").
    pub last_lock: Option<String>,
}

impl FocusTools {
    /// Target depth changes by this factor per wheel notch or bracket key.
    pub const STEP_FACTOR: f32 = 1.1;
    /// Smallest step, metres (so a focal depth of 0 can move).
    pub const MIN_STEP_M: f32 = 0.05;

    /// The viewport's focus-tool hint line.
    pub fn hint(&self) -> &'static str {
        if self.wheel_sets_focus {
            "FOCUS TOOL: wheel target depth · [ ] nearer/farther · X1 or L lock once · X1+MMB or Shift+L lock live · T camera wheel"
        } else {
            "Focus: T focus tool (wheel = target depth) · [ ] nearer/farther · X1 or L lock once · X1+MMB or Shift+L lock live"
        }
    }
}

/// A keyable parameter's key button: not animated, keyed at the playhead, or animated
/// (keys elsewhere).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KeyState {
    NotAnimated,
    KeyedHere,
    Animated,
}

/// A draggable line of the DoF panel's CoC plot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DofHandle {
    Focal,
    NoBlur,
    MaxBlur,
    NearNoBlur,
    NearMaxBlur,
}

/// How many depth bins the DoF plot's histogram has.
pub const DEPTH_HISTOGRAM_BINS: usize = 96;

/// A histogram of a rendered frame's depths, and what it was read from (so it is read again
/// only when the depth map can have changed: camera, scene, render size or range).
#[derive(Clone, Debug, PartialEq)]
pub struct DepthHistogram {
    /// Bins cover [0, range_m) in equal steps; sky is not counted.
    pub range_m: f32,
    pub counts: Vec<u32>,
    pub camera: Camera,
    pub scene_revision: u64,
    pub size: (u32, u32),
}

/// The DoF panel's plot state: the depth range it wants a histogram over (set each frame the
/// panel is drawn, taken by the viewport), the last histogram, and the handle being dragged.
#[derive(Clone, Debug, Default)]
pub struct DofPlot {
    pub wanted_range_m: Option<f32>,
    pub histogram: Option<DepthHistogram>,
    /// The handle being dragged and the plot's depth range when the drag began (kept for the
    /// whole drag, so the axis does not move under the pointer).
    pub dragging: Option<(DofHandle, f32)>,
    /// Where each handle was drawn last frame, in points (for tests and hit testing).
    pub handles_on_screen: Vec<(DofHandle, [f32; 2])>,
}

/// The editor's state: the document session (what the user owns; every edit goes through
/// its funnel) and the UI state around it (scene data, camera controller, debug view, focus
/// tools, plots, telemetry), which is never saved with the document.
pub struct EditorState {
    /// The document, its history and its file.
    pub session: Session,
    pub scene: Scene,
    scene_revision: u64,
    pub controller: CameraController,
    pub view: DebugView,
    /// The "Open glTF…" text field.
    pub gltf_path: String,
    /// The last scene-loading error, one sentence.
    pub scene_error: Option<String>,
    /// How long the scene took to load (reading, parsing, decoding images), seconds.
    pub scene_load_s: f64,
    /// GPU memory of the scene's textures with their mips, bytes (the viewport fills it in
    /// when it uploads the scene).
    pub scene_texture_bytes: u64,
    pub profiling: Profiling,
    /// How many frames the viewport has rendered (for tests and the timing panel).
    pub frames_rendered: u64,
    /// The Stats tab's figures: recent frame times, rendered and idle frames.
    pub stats: FrameStats,
    /// The local light selected in the Scene tab (its volume is outlined in the viewport).
    pub selected_light: Option<usize>,
    /// The render scale and the lower scale used while something is being dragged.
    pub scale: RenderScale,
    /// The depth-of-field focus tools (wheel target depth, lock once, lock live).
    pub focus: FocusTools,
    /// The DoF panel's CoC plot and depth histogram.
    pub dof_plot: DofPlot,
    /// The look compared with (A/B), if any.
    pub compare: crate::compare::Compare,
    /// Story mode's playhead and transport: what the viewport shows of the shot.
    pub playback: crate::timeline::playback::Playback,
    /// The timeline widget's view, key selection, drags and hit boxes.
    pub timeline: crate::timeline::view::TimelineUi,
    /// The talk's game mode: the viewport looks through the game's overhead camera.
    pub game_mode: bool,
    pub game_camera: GameCamera,
    /// What the viewport shows and the panels edit: the document's look and free camera,
    /// or in story mode the shot sampled at the playhead (see [`EditorState::sync_shown`]).
    shown: (LookSettings, Camera),
    /// What the viewport renders: the shown look with the volumes blended at the camera.
    rendered: LookSettings,
    /// With a volume selected: the look the panels show and edit (the shown look with the
    /// volume's overrides at full strength).
    volume_look: Option<LookSettings>,
    /// The look volume the Scene tab selected: the viewport draws its handles and the Look
    /// tab edits its overrides.
    pub selected_volume: Option<usize>,
    /// Counts changes of what is drawn besides the document (the debug view).
    view_revision: u64,
    /// Counts rewrites on disk of the files the rendered look names (its HDRI, its
    /// creative LUT): the viewport reads them again when it changes.
    look_files_revision: u64,
    seen_view: DebugView,
    seen_time: f32,
}

impl EditorState {
    /// The state for a built-in scene name or a glTF path (`None`: [`DEFAULT_SCENE`]).
    pub fn new(scene: Option<&str>) -> anyhow::Result<EditorState> {
        let name = scene.unwrap_or(DEFAULT_SCENE);
        let (scene, seconds) = scene_loading::load_scene_timed(name)?;
        let mut state = EditorState::with_scene(name, scene);
        state.scene_load_s = seconds;
        Ok(state)
    }

    /// Start from `look` instead of the default look, as opened from `path` when given
    /// (the editor's `--look FILE`).
    pub fn with_look(mut self, look: LookSettings, path: Option<&std::path::Path>) -> EditorState {
        let document = Document { look: look.clone(), ..self.session.document().clone() };
        self.session = Session::new(document);
        self.session.file.path = path.map(|p| p.to_path_buf());
        self.sync_shown();
        self
    }

    pub fn with_scene(name: &str, scene: Scene) -> EditorState {
        let controller = CameraController::new(&scene);
        let camera = scene.default_camera();
        EditorState {
            session: Session::new(Document::new(name, LookSettings::default(), camera)),
            scene_revision: 0,
            look_files_revision: 0,
            controller,
            view: DebugView::Final,
            gltf_path: String::new(),
            scene_error: None,
            scene_load_s: 0.0,
            scene_texture_bytes: 0,
            profiling: Profiling::default(),
            frames_rendered: 0,
            stats: FrameStats::default(),
            selected_light: None,
            scale: RenderScale::default(),
            focus: FocusTools::default(),
            dof_plot: DofPlot::default(),
            compare: Default::default(),
            playback: Default::default(),
            timeline: Default::default(),
            game_mode: false,
            game_camera: GameCamera::for_scene(&scene),
            shown: (LookSettings::default(), camera),
            rendered: LookSettings::default(),
            volume_look: None,
            selected_volume: None,
            scene,
            view_revision: 0,
            seen_view: DebugView::Final,
            seen_time: 0.0,
        }
        .synced()
    }

    fn synced(mut self) -> EditorState {
        self.sync_shown();
        self
    }

    /// The look the panels show and edit: the document's look, or in story mode that look
    /// with the shot's keyed parameters at the playhead; with a volume selected, that look
    /// with the volume's overrides.
    pub fn look(&self) -> &LookSettings {
        self.volume_look.as_ref().unwrap_or(&self.shown.0)
    }

    /// The look the viewport renders: [`EditorState::look`]'s (the volume's aside) with the
    /// look volumes blended at the camera.
    pub fn rendered_look(&self) -> &LookSettings {
        &self.rendered
    }

    /// The selected volume, if any.
    pub fn volume(&self) -> Option<&crate::volumes::LookVolume> {
        self.selected_volume.and_then(|i| self.session.document().volumes.volumes.get(i))
    }

    /// The camera the viewport looks through: the free camera, or in story mode the shot's
    /// camera at the playhead.
    pub fn camera(&self) -> &Camera {
        &self.shown.1
    }

    /// "game", "story", or the path of the glTF file the scene came from.
    pub fn scene_name(&self) -> &str {
        &self.session.document().scene
    }

    /// Switch between game mode (the overhead game camera), story mode (the shot) and
    /// neither (the free camera): one switch, each mode keeps its camera.
    pub fn set_game_mode(&mut self, on: bool) {
        self.game_mode = on;
        if on {
            self.playback.story_mode = false;
            self.playback.playing = false;
        }
        self.mark_changed();
        self.sync_shown();
    }

    /// The talk's "set camera": the free camera back to the game camera (an undo step).
    pub fn set_free_camera_to_game_camera(&mut self) -> bool {
        let camera = self.game_camera.camera();
        self.session.end_gesture();
        let changed = self.session.set_camera(camera, "Set camera");
        self.session.end_gesture();
        self.sync_shown();
        changed
    }

    /// Whether the viewport looks through the shot's camera (story mode, a keyed camera
    /// track, and not switched to the free camera). In a sequence: the shot of the cut under
    /// the playhead.
    pub fn through_shot_camera(&self) -> bool {
        let doc = self.session.document();
        let shot = match &doc.sequence {
            Some(sequence) => sequence.cut_shot(sequence.at(self.playback.time_s).cut),
            None => &doc.shot,
        };
        self.playback.story_mode && self.playback.through_shot_camera && !shot.camera.keys.is_empty()
    }

    /// What the timeline spans: the open sequence (all its cuts, in sequence time) or the
    /// shot.
    pub fn span(&self) -> TimelineSpan {
        let doc = self.session.document();
        match &doc.sequence {
            Some(sequence) => TimelineSpan {
                duration_s: sequence.duration_s(),
                frame_rate: sequence.sequence.frame_rate,
                shot_offset_s: sequence.shot_offset_s(),
            },
            None => {
                TimelineSpan { duration_s: doc.shot.duration_s, frame_rate: doc.shot.frame_rate, shot_offset_s: 0.0 }
            }
        }
    }

    /// The playhead in the edited shot's time (the playhead itself, without a sequence).
    pub fn shot_time_s(&self) -> f32 {
        self.playback.time_s - self.span().shot_offset_s
    }

    /// Edit cut `cut` of the open sequence in place: its shot's keys fill the timeline's
    /// rows and edits go to it (an undo step).
    pub fn edit_cut(&mut self, cut: usize) -> bool {
        let Some(sequence) = &self.session.document().sequence else { return false };
        if cut >= sequence.sequence.cuts.len() {
            return false;
        }
        let name = format!("Edit cut {}: {}", cut + 1, sequence.cut_label(cut));
        self.session.end_gesture();
        let changed = self.session.edit_sequence(&name, |s| s.editing = cut);
        self.session.end_gesture();
        self.timeline.selection.clear();
        self.sync_shown();
        changed
    }

    /// With a sequence open, make the cut under the playhead the edited one, so an edit goes
    /// to the shot the viewport shows.
    fn edit_cut_under_playhead(&mut self) {
        let Some(sequence) = &self.session.document().sequence else { return };
        let cut = sequence.at(self.playback.time_s).cut;
        if cut != sequence.editing {
            self.edit_cut(cut);
        }
    }

    /// Recompute what is shown from the document and the playhead. Every edit calls it; the
    /// editor also calls it once per frame (the session can be edited directly).
    pub fn sync_shown(&mut self) {
        let doc = self.session.document();
        let mut keyed = Vec::new();
        self.shown = if self.game_mode {
            (doc.look.clone(), self.game_camera.camera())
        } else if self.playback.story_mode {
            let sample = match &doc.sequence {
                Some(sequence) => sequence.sample(self.playback.time_s, &doc.camera).1,
                None => doc.shot.sample(self.playback.time_s, &doc.story_look, &doc.camera),
            };
            let camera = if self.through_shot_camera() { sample.camera } else { doc.camera };
            keyed = sample.keyed;
            (sample.look, camera)
        } else {
            (doc.look.clone(), doc.camera)
        };
        let volumes = &doc.volumes.volumes;
        // A shot may key the volumes' weights (`volumes.NAME.weight`).
        let weighted = crate::volumes::with_keyed_weights(volumes, &keyed);
        self.rendered = crate::volumes::blend(&self.shown.0, &weighted, self.shown.1.eye);
        if self.selected_volume.is_some_and(|i| i >= volumes.len()) {
            self.selected_volume = None;
        }
        self.volume_look = self.selected_volume.map(|i| crate::volumes::with_overrides(&self.shown.0, &volumes[i]));
    }

    /// Replace the shown look (an undo step named after what changed). In story mode a
    /// keyable parameter that is animated (or any keyable one with auto-key on) gets a key
    /// at the playhead; everything else edits the look the shot starts from.
    pub fn set_look(&mut self, look: LookSettings) -> bool {
        if let Some(i) = self.selected_volume {
            return self.set_volume_look(i, &look);
        }
        let shown = self.shown.0.clone();
        let diffs = shown.diff(&look);
        // The files a look names (the HDRI, the creative LUT) are saved with it but are no
        // parameters (no diff row): each one edited is copied as it is.
        let files: Vec<(&'static str, String)> = look
            .file_fields()
            .into_iter()
            .zip(shown.file_fields())
            .filter(|(a, b)| a.1 != b.1)
            .map(|(a, _)| a)
            .collect();
        if diffs.is_empty() && files.is_empty() {
            return false;
        }
        let changed = if self.playback.story_mode {
            self.edit_cut_under_playhead();
            let name = crate::document::look_change_name(&shown, &look);
            let (t, auto) = (self.shot_time_s(), self.playback.auto_key);
            self.session.edit(&name, |doc| {
                for (path, file) in &files {
                    if let Some((_, field)) = doc.story_look.file_fields_mut().into_iter().find(|(p, _)| p == path) {
                        *field = file.clone();
                    }
                }
                for d in &diffs {
                    let animated = doc.shot.track(d.param.path).is_some();
                    match d.theirs.as_f32() {
                        Some(v) if d.param.keyable && (animated || auto) => doc.shot.set_param_key(d.param.path, t, v),
                        _ => {
                            // Story mode has its own look (the one the shot starts from).
                            doc.story_look.set(d.param.path, &d.theirs);
                        }
                    }
                }
            })
        } else {
            self.session.set_look(look)
        };
        self.sync_shown();
        changed
    }

    /// A volume's look edited: every overridden parameter that changed takes its new value
    /// (one undo step per gesture); parameters it does not override stay as they are.
    fn set_volume_look(&mut self, i: usize, look: &LookSettings) -> bool {
        let before = self.look().clone();
        let diffs = before.diff(look);
        let Some(volume) = self.session.document().volumes.volumes.get(i) else { return false };
        let name = format!("Edit volume {}: {}", volume.name, crate::document::look_change_name(&before, look));
        let changed = self.session.edit_volumes(&name, |set| {
            let volume = &mut set.volumes[i];
            for d in &diffs {
                if let Some(value) = volume.overrides.get_mut(d.param.path) {
                    *value = crate::volumes::Override::of(&d.theirs);
                }
            }
        });
        self.sync_shown();
        changed
    }

    /// Override `path` in the selected volume with its value now (or stop overriding it).
    pub fn toggle_override(&mut self, path: &str) -> bool {
        let Some(i) = self.selected_volume else { return false };
        let Some(value) = self.look().get(path) else { return false };
        let Some(volume) = self.session.document().volumes.volumes.get(i) else { return false };
        let overridden = volume.overrides.contains_key(path);
        let label = LookSettings::param(path).map(crate::document::param_step_name).unwrap_or_default();
        let verb = if overridden { "Stop overriding" } else { "Override" };
        let name = format!("{verb} {label} in {}", volume.name);
        self.session.end_gesture();
        let changed = self.session.edit_volumes(&name, |set| {
            let overrides = &mut set.volumes[i].overrides;
            if overridden {
                overrides.remove(path);
            } else {
                overrides.insert(path.to_string(), crate::volumes::Override::of(&value));
            }
        });
        self.session.end_gesture();
        self.sync_shown();
        changed
    }

    /// Story mode: key volume `name`'s weight at the playhead (the shot's track
    /// `volumes.NAME.weight`), so the look changes over the shot's time too.
    pub fn key_volume_weight(&mut self, name: &str, weight: f32) -> bool {
        self.edit_cut_under_playhead();
        let (path, t) = (crate::timeline::shot::volume_weight_path(name), self.shot_time_s());
        self.session.end_gesture();
        let step = format!("Key {name} weight");
        let changed = self.session.edit_shot(&step, |shot| shot.set_param_key(&path, t, weight.clamp(0.0, 1.0)));
        self.session.end_gesture();
        self.playback.story_mode = true;
        self.sync_shown();
        changed
    }

    /// Each volume's influence at the camera now.
    pub fn volume_influences(&self) -> Vec<f32> {
        let eye = self.shown.1.eye;
        self.session.document().volumes.volumes.iter().map(|v| v.influence(eye)).collect()
    }

    /// Set one parameter (clamped into its range) as [`EditorState::set_look`] would.
    pub fn set_param(&mut self, path: &str, value: ParamValue) -> bool {
        let Some(param) = LookSettings::param(path) else { return false };
        let mut look = self.shown.0.clone();
        look.set(path, &param.clamp(&value));
        self.set_look(look)
    }

    /// Move the camera (one undo step per gesture). Looking through the shot camera, this
    /// edits the camera key at the playhead (adding one with auto-key); with no key there
    /// it leaves the shot camera for the free camera.
    pub fn set_camera(&mut self, camera: Camera, name: &str) -> bool {
        let changed = if self.through_shot_camera() {
            self.edit_cut_under_playhead();
            let t = self.shot_time_s();
            let half_frame = 0.5 / self.session.shot().frame_rate.max(1.0);
            let keyed_here = self.session.shot().camera.keys.iter().any(|k| (k.time_s - t).abs() <= half_frame);
            if keyed_here || self.playback.auto_key {
                self.session.edit_shot(name, |shot| shot.set_camera_key(t, &camera))
            } else {
                self.playback.through_shot_camera = false;
                self.session.set_camera(camera, name)
            }
        } else {
            self.session.set_camera(camera, name)
        };
        self.sync_shown();
        changed
    }

    /// K: key the camera at the playhead (story mode's camera track).
    pub fn key_camera(&mut self) -> bool {
        if self.playback.story_mode {
            self.edit_cut_under_playhead();
        }
        let (t, camera) = (self.shot_time_s(), self.shown.1);
        self.session.end_gesture();
        let changed = self.session.edit_shot("Key camera", |shot| shot.set_camera_key(t, &camera));
        self.session.end_gesture();
        self.playback.story_mode = true;
        self.game_mode = false;
        self.playback.through_shot_camera = true;
        self.sync_shown();
        changed
    }

    /// Add a key of `path` at the playhead with its shown value, or remove the key there.
    pub fn toggle_param_key(&mut self, path: &str) -> bool {
        let Some(value) = self.shown.0.get(path).and_then(|v| v.as_f32()) else { return false };
        self.edit_cut_under_playhead();
        let t = self.shot_time_s();
        let half_frame = 0.5 / self.session.shot().frame_rate.max(1.0);
        let name = LookSettings::param(path).map(crate::document::param_step_name).unwrap_or_default();
        let keyed_here = self.key_state(path) == KeyState::KeyedHere;
        self.session.end_gesture();
        let changed = if keyed_here {
            self.session.edit_shot(&format!("Delete key: {name}"), |shot| {
                if let Some(track) = shot.tracks.iter_mut().find(|tr| tr.path == path) {
                    track.keys.retain(|k| (k.time_s - t).abs() > half_frame);
                }
                shot.tracks.retain(|tr| !tr.keys.is_empty());
            })
        } else {
            self.session.edit_shot(&format!("Key {name}"), |shot| shot.set_param_key(path, t, value))
        };
        self.session.end_gesture();
        self.playback.story_mode = true;
        self.sync_shown();
        changed
    }

    /// The key button's state for a parameter.
    pub fn key_state(&self, path: &str) -> KeyState {
        let shot = self.session.shot();
        let Some(track) = shot.track(path) else { return KeyState::NotAnimated };
        let half_frame = 0.5 / shot.frame_rate.max(1.0);
        let t = self.shot_time_s();
        if track.keys.iter().any(|k| (k.time_s - t).abs() <= half_frame) {
            KeyState::KeyedHere
        } else {
            KeyState::Animated
        }
    }

    /// Replace the scene with a built-in one or a glTF file. On failure the current scene
    /// stays and the error (one sentence) is kept in [`EditorState::scene_error`].
    pub fn load_scene(&mut self, name_or_path: &str) -> Result<(), String> {
        let name_or_path = name_or_path.trim();
        let (scene, seconds) = self.load_or_keep(name_or_path)?;
        self.set_scene(name_or_path, scene);
        self.scene_load_s = seconds;
        Ok(())
    }

    /// Loads a scene; on failure keeps the error (one sentence) in
    /// [`EditorState::scene_error`] and returns it.
    fn load_or_keep(&mut self, name_or_path: &str) -> Result<(Scene, f64), String> {
        scene_loading::load_scene_timed(name_or_path).map_err(|error| {
            let message = format!("{error:#}");
            self.scene_error = Some(message.clone());
            message
        })
    }

    /// Makes `scene` the document's scene (named `name`, seen through `camera`); the
    /// viewport uploads it on its next frame.
    fn install_scene(&mut self, name: &str, scene: Scene, camera: Camera) {
        self.session.replace_scene(name, camera);
        self.sync_shown();
        self.scene = scene;
        self.scene_error = None;
        self.scene_revision += 1;
    }

    /// Load the scene again from its files (another program rewrote one), keeping the
    /// camera and the selection. On failure the scene stays and the error is returned.
    pub fn reload_scene(&mut self) -> Result<(), String> {
        let name = self.scene_name().to_string();
        let mut parts = name.split(lookdev_renderer::scene::SCENE_SEPARATOR);
        let (mut scene, _) = self.load_or_keep(parts.next().unwrap_or_default())?;
        for part in parts {
            scene.merge(self.load_or_keep(part)?.0);
        }
        let camera = self.session.document().camera;
        self.install_scene(&name, scene, camera);
        if self.selected_light.is_some_and(|i| i >= self.scene.lights.len()) {
            self.selected_light = None;
        }
        Ok(())
    }

    /// The files the scene was read from: each glTF part with its external buffers and
    /// images (none for the built-in scenes).
    pub fn scene_files(&self) -> Vec<std::path::PathBuf> {
        let mut files = Vec::new();
        for part in self.scene_name().split(lookdev_renderer::scene::SCENE_SEPARATOR) {
            let lower = part.to_ascii_lowercase();
            if !(lower.ends_with(".gltf") || lower.ends_with(".glb")) {
                continue;
            }
            let path = std::path::PathBuf::from(part);
            if let Ok(external) = lookdev_renderer::scene::gltf_import::external_files(&path) {
                files.extend(external.into_iter().map(|f| f.path));
            }
            files.push(path);
        }
        files
    }

    /// Add a glTF file's contents to the scene, in the same world frame (a multi-part
    /// scene, like `--scene a --scene b`); the camera stays. On failure the scene stays and
    /// the error is kept in [`EditorState::scene_error`].
    pub fn add_scene(&mut self, path: &str) -> Result<(), String> {
        let path = path.trim();
        let (part, seconds) = self.load_or_keep(path)?;
        let name = format!("{}{}{path}", self.scene_name(), lookdev_renderer::scene::SCENE_SEPARATOR);
        let mut scene = self.scene.clone();
        scene.merge(part);
        self.install_scene(&name, scene, self.session.document().camera);
        self.scene_load_s += seconds;
        Ok(())
    }

    /// Use `scene` (already loaded) and frame it with its own camera.
    pub fn set_scene(&mut self, name: &str, scene: Scene) {
        self.controller = CameraController { mode: self.controller.mode, ..CameraController::new(&scene) };
        self.game_camera = GameCamera::for_scene(&scene);
        let camera = scene.default_camera();
        self.install_scene(name, scene, camera);
    }

    /// Counts scene replacements; the viewport uploads the scene when it changes.
    pub fn scene_revision(&self) -> u64 {
        self.scene_revision
    }

    /// The files the rendered look names (its HDRI, its creative LUT), resolved against the
    /// look's file: what live reload follows besides the document and the scene.
    pub fn look_files(&self) -> Vec<std::path::PathBuf> {
        let look = self.rendered_look();
        let look_file = self.look_file_path();
        look.environment.resolved_file(look_file).into_iter().chain(look.grading.resolved_lut_file(look_file)).collect()
    }

    /// The file of the look the panels edit (story mode's look in story mode), if it has
    /// one: what the files it names (`environment.file`, `grading.lut_file`) are relative to.
    pub fn look_file_path(&self) -> Option<&std::path::Path> {
        let file = if self.playback.story_mode { &self.session.story_look_file } else { &self.session.file };
        file.path.as_deref()
    }

    /// One of [`EditorState::look_files`] changed on disk: the viewport reads them again.
    pub fn look_files_changed(&mut self) {
        self.look_files_revision += 1;
        self.view_revision += 1;
    }

    /// Counts [`EditorState::look_files_changed`].
    pub fn look_files_revision(&self) -> u64 {
        self.look_files_revision
    }

    /// Put the camera back to the scene's own (or a framing one).
    pub fn reset_camera(&mut self) {
        let camera = self.scene.default_camera();
        self.session.end_gesture();
        self.set_camera(camera, "Reset camera");
        self.session.end_gesture();
    }

    /// Set the focal depth (clamped to its range). In story mode the talk's focus tools
    /// write focal-depth keys at the playhead. Returns whether the value changed.
    pub fn set_focal_depth(&mut self, depth_m: f32) -> bool {
        let path = DofSettings::FOCAL_DEPTH_M.path;
        if self.playback.story_mode {
            self.edit_cut_under_playhead();
        }
        if self.playback.story_mode && self.key_state(path) == KeyState::NotAnimated {
            let depth = DofSettings::FOCAL_DEPTH_M.clamp(depth_m);
            let t = self.shot_time_s();
            let changed = self.session.edit_shot("Key DoF focal depth", |shot| shot.set_param_key(path, t, depth));
            self.sync_shown();
            return changed;
        }
        self.set_param(path, ParamValue::Float(depth_m))
    }

    /// The talk's "target depth": move the focal depth `steps` notches farther (negative:
    /// nearer), each [`FocusTools::STEP_FACTOR`] of the depth and at least
    /// [`FocusTools::MIN_STEP_M`].
    pub fn nudge_focal_depth(&mut self, steps: f32) -> bool {
        let d = self.look().dof.focal_depth_m;
        let scaled = d * FocusTools::STEP_FACTOR.powf(steps);
        let min_move = FocusTools::MIN_STEP_M * steps.abs();
        let next = if steps > 0.0 { scaled.max(d + min_move) } else { scaled.min(d - min_move) };
        self.set_focal_depth(next)
    }

    /// Something drawn besides the document changed (forces a re-render).
    pub fn mark_changed(&mut self) {
        self.view_revision += 1;
    }

    /// Goes up whenever the picture must be redrawn: any document change, a view change.
    pub fn revision(&mut self) -> u64 {
        if self.seen_view != self.view || self.seen_time != self.playback.time_s {
            self.seen_view = self.view;
            self.seen_time = self.playback.time_s;
            self.view_revision += 1;
        }
        self.session.revision() + self.view_revision + self.scene_revision
    }

    /// Call once per frame: `gesture_active` (a mouse button held) keeps one drag as one
    /// undo step; when it ends, the next edit starts a new step.
    pub fn end_frame(&mut self, gesture_active: bool) {
        if !gesture_active {
            self.session.end_gesture();
        }
    }

    /// Undo the last step; returns its name.
    pub fn undo(&mut self) -> Option<String> {
        let name = self.session.undo();
        self.sync_shown();
        name
    }

    /// Redo the last undone step; returns its name.
    pub fn redo(&mut self) -> Option<String> {
        let name = self.session.redo();
        self.sync_shown();
        name
    }

    pub fn can_undo(&self) -> bool {
        self.session.can_undo()
    }

    pub fn can_redo(&self) -> bool {
        self.session.can_redo()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;
    use lookdev_renderer::scene::builtin;

    fn state() -> EditorState {
        EditorState::with_scene("story", builtin::by_name("story").unwrap())
    }

    #[test]
    fn revision_moves_only_on_change() {
        let mut s = state();
        let r0 = s.revision();
        assert_eq!(s.revision(), r0, "nothing changed");
        let mut look = s.look().clone();
        look.tonemap.exposure_ev = 1.0;
        assert!(s.set_look(look.clone()));
        let r1 = s.revision();
        assert!(r1 > r0, "an edit through the funnel moves the revision");
        assert!(!s.set_look(look), "the same look again is no change");
        assert_eq!(s.revision(), r1);
        s.view = DebugView::Depth;
        assert!(s.revision() > r1, "a view switch re-renders");
    }

    #[test]
    fn undo_redo_groups_gestures() {
        let mut s = state();
        let edit = |s: &mut EditorState, f: &dyn Fn(&mut LookSettings)| {
            let mut look = s.look().clone();
            f(&mut look);
            s.set_look(look);
        };
        edit(&mut s, &|l| l.tonemap.exposure_ev = 1.0);
        s.end_frame(true);
        edit(&mut s, &|l| l.tonemap.exposure_ev = 2.0);
        s.end_frame(false);
        edit(&mut s, &|l| l.grading.saturation = 0.5);
        s.end_frame(false);
        assert_eq!(s.undo().as_deref(), Some("Grading saturation"));
        assert_eq!(s.look().grading.saturation, 1.0);
        assert_eq!(s.look().tonemap.exposure_ev, 2.0);
        assert_eq!(s.undo().as_deref(), Some("Tone mapping exposure"));
        assert_eq!(s.look().tonemap.exposure_ev, 0.0, "the drag from 0 to 2 was one step");
        assert!(s.undo().is_none());
        assert!(s.redo().is_some());
        assert_eq!(s.look().tonemap.exposure_ev, 2.0);
        edit(&mut s, &|l| l.lighting.sun_intensity = 3.0);
        s.end_frame(false);
        assert!(s.redo().is_none(), "a new edit clears the redo stack");
    }

    #[test]
    fn auto_measures_once_per_change() {
        let mut s = state();
        let size = (640, 480);
        let mut look = s.look().clone();
        assert!(!s.profiling.auto_wants(&look, s.view, size), "no timestamps, no measuring");
        s.profiling.available = true;
        assert!(s.profiling.auto_wants(&look, s.view, size), "nothing measured yet");
        s.profiling.measured = Some(Measured { look: look.clone(), view: s.view, size });
        assert!(!s.profiling.auto_wants(&look, s.view, size));
        assert!(s.profiling.auto_wants(&look, s.view, (640, 400)));
        assert!(s.profiling.auto_wants(&look, DebugView::SsaoRaw, size));
        look.ssao.wide_strength = 0.0;
        assert!(s.profiling.auto_wants(&look, s.view, size));
        s.profiling.auto = false;
        assert!(!s.profiling.auto_wants(&look, s.view, size));
    }

    #[test]
    fn the_game_camera_is_the_game_scenes_and_pans_and_zooms() {
        let scene = builtin::by_name("game").unwrap();
        let game = GameCamera::for_scene(&scene);
        let c = game.camera();
        let own = scene.default_camera();
        assert!((c.eye - own.eye).length() < 1e-3 && (c.target - own.target).length() < 1e-3, "{c:?} vs {own:?}");
        let mut moved = game;
        moved.pan(Vec2::new(100.0, 0.0), 500.0);
        assert_eq!(moved.target.y, game.target.y, "panning stays on the ground");
        assert!(moved.target.x < game.target.x, "dragging right moves the view left (the ground follows)");
        moved.zoom(100.0);
        assert_eq!(moved.distance_m, GameCamera::MIN_DISTANCE_M);
        let pitch = (moved.camera().eye - moved.camera().target).normalize().y.asin().to_degrees();
        assert!((pitch - GameCamera::PITCH_DEG).abs() < 1e-3, "the pitch is fixed");
        let mut s = EditorState::with_scene("game", scene);
        s.set_game_mode(true);
        assert_eq!(*s.camera(), game.camera());
        s.set_game_mode(false);
        assert!(s.set_free_camera_to_game_camera());
        assert_eq!(*s.camera(), game.camera(), "set camera: the free camera is the game camera");
    }

    #[test]
    fn each_mode_keeps_its_look() {
        let mut s = state();
        s.playback.story_mode = true;
        s.sync_shown();
        assert!(s.set_param("tonemap.exposure_ev", ParamValue::Float(2.0)));
        assert_eq!(s.session.document().story_look.tonemap.exposure_ev, 2.0, "story mode edits the story look");
        assert_eq!(s.session.look().tonemap.exposure_ev, 0.0, "the look-dev/game look is untouched");
        s.set_game_mode(true);
        assert_eq!(s.look().tonemap.exposure_ev, 0.0, "game mode shows its own look");
        assert!(s.set_param("grading.saturation", ParamValue::Float(0.5)));
        assert_eq!(s.session.look().grading.saturation, 0.5);
        s.set_game_mode(false);
        s.playback.story_mode = true;
        s.sync_shown();
        assert_eq!(s.look().tonemap.exposure_ev, 2.0, "back in story mode, its look is back");
        assert_eq!(s.look().grading.saturation, 1.0);
    }

    #[test]
    fn bad_gltf_path_is_one_sentence() {
        let mut s = state();
        let err = s.load_scene("/nonexistent/thing.gltf").unwrap_err();
        assert!(!err.contains('\n'), "{err}");
        assert_eq!(s.scene_error.as_deref(), Some(err.as_str()));
        assert_eq!(s.scene_name(), "story", "the old scene stays");
    }

    #[test]
    fn adding_a_file_joins_it_to_the_scene_and_keeps_the_camera() {
        let mut s = state();
        let story_objects = s.scene.objects.len();
        let camera = *s.camera();
        let revision = s.scene_revision();
        s.add_scene("game").unwrap();
        let game = lookdev_renderer::scene::builtin::by_name("game").unwrap();
        assert_eq!(s.scene.objects.len(), story_objects + game.objects.len());
        assert_eq!(s.scene_name(), "story + game", "the name says what loads it again");
        assert_eq!(*s.camera(), camera, "adding does not move the camera");
        assert!(s.scene_revision() > revision, "the viewport uploads the joined scene");
        // A bad file leaves the joined scene as it was.
        let objects = s.scene.objects.len();
        assert!(s.add_scene("/nonexistent/part.gltf").is_err());
        assert_eq!(s.scene.objects.len(), objects);
        // The joined name loads the same scene again (saved sessions, recovery).
        let mut t = state();
        t.load_scene("story + game").unwrap();
        assert_eq!(t.scene.objects.len(), objects);
    }
}
