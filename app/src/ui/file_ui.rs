//! The File and Edit menus and everything around keeping the artist's work: New, Open…,
//! Save, Save As…, Revert, Open Recent, Export for Game…, Export Grading LUT…, drag-and-drop
//! of files onto the window, the "unsaved changes" question before anything that would drop
//! them, the recovery offer after a crash, autosave, the title bar, and a status line that
//! says what happened.
//!
//! Paths come from the desktop's native file dialog (rfd: the XDG desktop portal, or
//! zenity) where the desktop has a dialog service; elsewhere, or when the native dialog
//! fails, from a modal with a path field that completes file names (Tab) and lists matches.
//! `LOOKDEV_NO_NATIVE_DIALOGS=1` always uses the modal.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use egui::{Color32, Key, KeyboardShortcut, Modifiers};

use crate::clock::Clock;
use crate::document::files::RecentFiles;
use crate::document::recovery::{self, AUTOSAVE_INTERVAL_SECS, Recovery};
use crate::state::EditorState;

/// The path field's label (tests find the field by it).
pub const PATH_FIELD_LABEL: &str = "Path (Tab completes):";

/// What a path dialog is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathPurpose {
    Open,
    SaveAs,
    SaveShotAs,
    ExportGame,
    ExportLut,
    Compare,
    OpenSequence,
    SaveSequenceAs,
    AddCut,
    OpenVolumes,
    SaveVolumesAs,
}

impl PathPurpose {
    pub(super) fn title(self) -> &'static str {
        match self {
            PathPurpose::Open => "Open look",
            PathPurpose::SaveAs => "Save look as",
            PathPurpose::SaveShotAs => "Save shot as",
            PathPurpose::ExportGame => "Export for game",
            PathPurpose::ExportLut => "Export grading LUT",
            PathPurpose::Compare => "Compare with look",
            PathPurpose::OpenSequence => "Open sequence",
            PathPurpose::SaveSequenceAs => "Save sequence as",
            PathPurpose::AddCut => "Add a shot to the sequence",
            PathPurpose::OpenVolumes => "Open look volumes",
            PathPurpose::SaveVolumesAs => "Save look volumes as",
        }
    }
    pub(super) fn button(self) -> &'static str {
        match self {
            PathPurpose::Open | PathPurpose::OpenSequence | PathPurpose::OpenVolumes => "Open",
            PathPurpose::SaveAs
            | PathPurpose::SaveShotAs
            | PathPurpose::SaveSequenceAs
            | PathPurpose::SaveVolumesAs => "Save",
            PathPurpose::ExportGame | PathPurpose::ExportLut => "Export",
            PathPurpose::Compare => "Compare",
            PathPurpose::AddCut => "Add",
        }
    }

    /// Whether the dialog names a file to write (else one to read).
    pub(super) fn saves(self) -> bool {
        matches!(
            self,
            PathPurpose::SaveAs
                | PathPurpose::SaveShotAs
                | PathPurpose::ExportGame
                | PathPurpose::ExportLut
                | PathPurpose::SaveSequenceAs
                | PathPurpose::SaveVolumesAs
        )
    }
}

/// The path dialog's state.
#[derive(Clone, Debug, PartialEq)]
pub struct PathDialog {
    pub purpose: PathPurpose,
    pub text: String,
    pub error: Option<String>,
}

/// Something that would drop unsaved changes, waiting for Save / Discard / Cancel.
#[derive(Clone, Debug, PartialEq)]
pub enum Pending {
    New,
    OpenDialog,
    Open(PathBuf),
    Quit,
}

/// How a status message reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StatusKind {
    Info,
    Warning,
    Error,
}

/// One message of the Log tab.
#[derive(Clone, Debug)]
pub struct LogEntry {
    pub kind: StatusKind,
    pub message: String,
    /// When it came, "HH:MM:SS" (UTC).
    pub time: String,
}

/// The time of day, "HH:MM:SS" UTC.
fn clock_time() -> String {
    let secs = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
    format!("{:02}:{:02}:{:02}", secs / 3600 % 24, secs / 60 % 60, secs % 60)
}

/// The File UI's state (none of it is part of the document).
pub struct FileUi {
    pub recent: RecentFiles,
    /// Where the recovery file and the recent list live.
    pub state_dir: PathBuf,
    pub dialog: Option<PathDialog>,
    pub confirm: Option<Pending>,
    /// A recovery file found at start, offered until recovered or discarded.
    pub recovery_offer: Option<Recovery>,
    /// The last thing that happened, one sentence.
    pub status: Option<(StatusKind, String)>,
    /// Every status message so far (newest last), for the Log tab.
    pub log: Vec<LogEntry>,
    /// The same messages as notifications over the window.
    pub toasts: egui_notify::Toasts,
    /// Whether the notifications are drawn (the window turns them on; UI tests leave them
    /// queued but undrawn, since their fading animation never lets a test frame settle).
    pub show_notifications: bool,
    /// Quit was confirmed: let the window close.
    pub allow_close: bool,
    /// Ask for paths with the desktop's dialog (else the path modal); starts as
    /// [`native_dialogs_available`].
    pub native_dialogs: bool,
    /// Where the autosave deadline reads the time (tests move a manual one).
    pub clock: Clock,
    /// When the oldest change not yet in the recovery file was made.
    unsaved_since: Option<Instant>,
    remembered_revision: Option<u64>,
    title: String,
    /// A native dialog running on its own thread, and what its answer is for.
    native: Option<(PathPurpose, std::sync::mpsc::Receiver<Option<PathBuf>>)>,
    /// File > Render…: its dialog and the render running in the background.
    pub render: super::render_ui::RenderUi,
    /// Live reload: the watched files ([`super::live_reload`]).
    pub live: super::live_reload::LiveReload,
}

/// Whether the desktop can show a native file dialog: a D-Bus session (the XDG portal) or
/// zenity, and not switched off with `LOOKDEV_NO_NATIVE_DIALOGS`.
pub fn native_dialogs_available() -> bool {
    if std::env::var_os("LOOKDEV_NO_NATIVE_DIALOGS").is_some() {
        return false;
    }
    if cfg!(any(target_os = "windows", target_os = "macos")) {
        return true;
    }
    let on_path = |exe: &str| {
        std::env::var_os("PATH").is_some_and(|paths| std::env::split_paths(&paths).any(|d| d.join(exe).is_file()))
    };
    std::env::var_os("DBUS_SESSION_BUS_ADDRESS").is_some() || on_path("zenity")
}

impl FileUi {
    /// The File UI over the state folder `state_dir`; a recovery file left there by a crash
    /// is offered.
    pub fn new(state_dir: PathBuf) -> FileUi {
        let recovery_offer = match Recovery::read(&recovery::recovery_path(&state_dir)) {
            Ok(found) => found,
            Err(e) => {
                log::warn!("{e:#}");
                None
            }
        };
        FileUi {
            recent: RecentFiles::load(&state_dir),
            state_dir,
            dialog: None,
            confirm: None,
            recovery_offer,
            status: None,
            log: Vec::new(),
            toasts: egui_notify::Toasts::default().with_anchor(egui_notify::Anchor::BottomRight),
            show_notifications: false,
            allow_close: false,
            native_dialogs: native_dialogs_available(),
            clock: Clock::system(),
            unsaved_since: None,
            remembered_revision: None,
            title: String::new(),
            native: None,
            render: Default::default(),
            live: Default::default(),
        }
    }

    pub fn recovery_path(&self) -> PathBuf {
        recovery::recovery_path(&self.state_dir)
    }

    /// Says `e` (with its causes: `{e:#}`) as an error, and returns it for the path dialog.
    pub(crate) fn failed(&mut self, e: impl std::fmt::Display) -> Result<(), String> {
        let message = format!("{e:#}");
        self.say(StatusKind::Error, message.clone());
        Err(message)
    }

    pub fn say(&mut self, kind: StatusKind, message: impl Into<String>) {
        let message = message.into();
        match kind {
            StatusKind::Error => log::error!("{message}"),
            StatusKind::Warning => log::warn!("{message}"),
            StatusKind::Info => log::info!("{message}"),
        }
        // The icons are letters: egui's default fonts have none of egui-notify's own.
        let (icon, color, seconds) = match kind {
            StatusKind::Info => ("i", Color32::from_rgb(120, 170, 255), 5),
            StatusKind::Warning => ("!", Color32::from_rgb(240, 190, 80), 8),
            StatusKind::Error => ("!", Color32::from_rgb(255, 110, 90), 12),
        };
        self.toasts
            .custom(message.clone(), icon.to_string(), color)
            .duration(Some(std::time::Duration::from_secs(seconds)))
            .closable(false);
        self.log.push(LogEntry { kind, message: message.clone(), time: clock_time() });
        self.status = Some((kind, message));
    }

    /// Open `path` (a look, or a glTF scene), reporting the result.
    pub fn open_path(&mut self, state: &mut EditorState, path: &Path) -> bool {
        let name = path.to_string_lossy().to_ascii_lowercase();
        if name.ends_with(".gltf") || name.ends_with(".glb") {
            return match state.load_scene(&path.to_string_lossy()) {
                Ok(()) => {
                    for w in state.scene.warnings.clone() {
                        self.say(StatusKind::Warning, w);
                    }
                    self.say(StatusKind::Info, format!("Opened the scene {}.", path.display()));
                    true
                }
                Err(e) => {
                    self.say(StatusKind::Error, e);
                    false
                }
            };
        }
        if name.ends_with(".shot.ron") {
            return self.open_shot_path(state, path);
        }
        if name.ends_with(".sequence.ron") {
            return self.open_sequence_path(state, path);
        }
        if name.ends_with(".volumes.ron") {
            return self.open_volumes_path(state, path).is_ok();
        }
        match state.session.open(path) {
            Ok(warnings) => {
                self.recent.add(path);
                if warnings.is_empty() {
                    self.say(StatusKind::Info, format!("Opened {}.", path.display()));
                } else {
                    for w in &warnings {
                        self.say(StatusKind::Warning, w.clone());
                    }
                    self.say(
                        StatusKind::Warning,
                        format!("Opened {} with {} warning(s) (see the log).", path.display(), warnings.len()),
                    );
                }
                true
            }
            Err(e) => {
                self.say(StatusKind::Error, format!("{e:#}"));
                false
            }
        }
    }

    /// Save to `path`; on failure the document and the old file stay as they were.
    pub fn save_to(&mut self, state: &mut EditorState, path: &Path) -> Result<(), String> {
        match state.session.save_to(path) {
            Ok(()) => {
                // The look's files may have been rebased to its new folder.
                state.sync_shown();
                let saved = state.session.file.path.clone().unwrap_or_else(|| path.to_path_buf());
                self.recent.add(&saved);
                self.say(StatusKind::Info, format!("Saved {}.", saved.display()));
                Ok(())
            }
            Err(e) => self.failed(e),
        }
    }

    /// Save to the document's files (the look, and the shot when it changed), or ask for
    /// a path. Returns whether it saved.
    pub fn save(&mut self, state: &mut EditorState) -> bool {
        if state.session.shot_dirty() || state.session.story_look_dirty() {
            match state.session.shot_file.path.clone() {
                Some(path) => {
                    if self.perform(state, PathPurpose::SaveShotAs, &path).is_err() {
                        return false;
                    }
                }
                None => {
                    self.ask_path(state, PathPurpose::SaveShotAs);
                    return false;
                }
            }
            if !state.session.look_dirty() {
                return true;
            }
        }
        match state.session.file.path.clone() {
            Some(path) => self.save_to(state, &path).is_ok(),
            None => {
                self.ask_path(state, PathPurpose::SaveAs);
                false
            }
        }
    }

    /// Export the look for a game runtime to `path`.
    pub fn export_to(&mut self, state: &EditorState, path: &Path) -> Result<(), String> {
        match crate::export::write_look_export_for(state.session.look(), state.session.file.path.as_deref(), path) {
            Ok(()) => {
                self.say(StatusKind::Info, format!("Exported {}.", path.display()));
                Ok(())
            }
            Err(e) => self.failed(e),
        }
    }

    /// Bake the look's exposure, white balance, tone curve and grading (with its creative LUT)
    /// into a `.cube` LUT of the default size at `path`, as `lookdev export --lut` does.
    pub fn export_lut_to(&mut self, state: &EditorState, path: &Path) -> Result<(), String> {
        let look_path = state.session.file.path.as_deref();
        match crate::export::lut::write_lut(state.session.look(), look_path, crate::export::lut::DEFAULT_SIZE, path) {
            Ok(written) => {
                self.say(StatusKind::Info, format!("Exported the grading LUT {}: {written}.", path.display()));
                Ok(())
            }
            Err(e) => self.failed(e),
        }
    }

    /// Compare the document's look with the look file at `path` (A/B).
    pub fn compare_with(&mut self, state: &mut EditorState, path: &Path) -> Result<(), String> {
        match lookdev_renderer::LookSettings::read(path) {
            Ok(loaded) => {
                for w in &loaded.warnings {
                    self.say(StatusKind::Warning, w.clone());
                }
                let n = state.look().diff(&loaded.value).len();
                state.compare.active = Some(crate::compare::CompareState::new(path.to_path_buf(), loaded.value));
                state.mark_changed();
                self.say(StatusKind::Info, format!("Comparing with {}: {n} parameter(s) differ.", path.display()));
                Ok(())
            }
            Err(e) => self.failed(e),
        }
    }

    /// Open the path dialog for `purpose`, starting from the document's folder.
    pub fn ask_path(&mut self, state: &EditorState, purpose: PathPurpose) {
        let file = state.session.file.path.clone();
        let text = match (purpose, &file) {
            (PathPurpose::SaveAs, Some(p)) => p.display().to_string(),
            (PathPurpose::SaveShotAs, _) if state.session.shot_file.path.is_some() => {
                state.session.shot_file.path.as_ref().map(|p| p.display().to_string()).unwrap_or_default()
            }
            (PathPurpose::SaveSequenceAs | PathPurpose::AddCut | PathPurpose::OpenSequence, _)
                if state.session.sequence_file.path.is_some() || state.session.shot_file.path.is_some() =>
            {
                let path = state.session.sequence_file.path.clone().or(state.session.shot_file.path.clone());
                let path = path.unwrap_or_default();
                match purpose {
                    PathPurpose::SaveSequenceAs if state.session.sequence_file.path.is_some() => {
                        path.display().to_string()
                    }
                    _ => path.parent().map(|d| format!("{}/", d.display())).unwrap_or_default(),
                }
            }
            (PathPurpose::ExportGame, Some(p)) => {
                let name =
                    p.file_name().map(|n| n.to_string_lossy().replace(".look.ron", ".game.ron")).unwrap_or_default();
                p.with_file_name(name).display().to_string()
            }
            (PathPurpose::ExportLut, Some(p)) => {
                p.with_file_name(format!("{}.cube", crate::export::look_name(p))).display().to_string()
            }
            (_, Some(p)) => p.parent().map(|d| format!("{}/", d.display())).unwrap_or_default(),
            (_, None) => std::env::current_dir().map(|d| format!("{}/", d.display())).unwrap_or_default(),
        };
        if self.native_dialogs && self.native.is_none() {
            self.native = Some((purpose, super::path_dialog::spawn_native_dialog(purpose, &text)));
        } else {
            self.dialog = Some(PathDialog { purpose, text, error: None });
        }
    }

    /// Do what a chosen path was asked for.
    pub fn perform(&mut self, state: &mut EditorState, purpose: PathPurpose, path: &Path) -> Result<(), String> {
        match purpose {
            PathPurpose::Open => {
                if self.open_path(state, path) {
                    Ok(())
                } else {
                    Err(self.status.clone().map(|(_, m)| m).unwrap_or_default())
                }
            }
            PathPurpose::SaveAs => self.save_to(state, path),
            PathPurpose::SaveShotAs => match state.session.save_shot_to(path) {
                Ok(()) => {
                    state.sync_shown();
                    let saved = state.session.shot_file.path.clone().unwrap_or_else(|| path.to_path_buf());
                    self.recent.add(&saved);
                    self.say(StatusKind::Info, format!("Saved the shot {}.", saved.display()));
                    Ok(())
                }
                Err(e) => self.failed(e),
            },
            PathPurpose::ExportGame => self.export_to(state, path),
            PathPurpose::ExportLut => self.export_lut_to(state, path),
            PathPurpose::Compare => self.compare_with(state, path),
            PathPurpose::OpenSequence => {
                if self.open_sequence_path(state, path) {
                    Ok(())
                } else {
                    Err(self.status.clone().map(|(_, m)| m).unwrap_or_default())
                }
            }
            PathPurpose::SaveSequenceAs => self.save_sequence_to(state, path),
            PathPurpose::AddCut => self.add_cut_path(state, path),
            PathPurpose::OpenVolumes => self.open_volumes_path(state, path),
            PathPurpose::SaveVolumesAs => self.save_volumes_to(state, path),
        }
    }

    /// The native dialog's answer, when it has one.
    fn poll_native(&mut self, state: &mut EditorState) {
        let Some((purpose, rx)) = &self.native else { return };
        let purpose = *purpose;
        match rx.try_recv() {
            Ok(Some(path)) => {
                self.native = None;
                if let Err(e) = self.perform(state, purpose, &path) {
                    // Keep the answer in the modal, where it can be corrected.
                    self.dialog = Some(PathDialog { purpose, text: path.display().to_string(), error: Some(e) });
                }
            }
            Ok(None) => self.native = None,
            Err(std::sync::mpsc::TryRecvError::Empty) => {}
            Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                self.native = None;
                self.dialog = Some(PathDialog {
                    purpose,
                    text: String::new(),
                    error: Some("The desktop's file dialog failed; type the path instead.".into()),
                });
            }
        }
    }

    /// Run `pending` now, or ask first when it would drop unsaved changes.
    pub fn request(&mut self, ctx: &egui::Context, state: &mut EditorState, pending: Pending) {
        if state.session.is_dirty() {
            self.confirm = Some(pending);
        } else {
            self.run(ctx, state, pending);
        }
    }

    fn run(&mut self, ctx: &egui::Context, state: &mut EditorState, pending: Pending) {
        match pending {
            Pending::New => {
                state.session.new_look();
                self.say(StatusKind::Info, "New look (the defaults).");
            }
            Pending::OpenDialog => self.ask_path(state, PathPurpose::Open),
            Pending::Open(path) => {
                self.open_path(state, &path);
            }
            Pending::Quit => {
                self.allow_close = true;
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
    }

    /// The File and Edit menus (drawn in the top bar).
    pub fn menus_ui(&mut self, ui: &mut egui::Ui, state: &mut EditorState) {
        ui.menu_button("File", |ui| self.file_menu_ui(ui, state));
        ui.menu_button("Edit", |ui| Self::edit_menu_ui(ui, state));
    }

    /// New, Open, Open Recent; Save, Save As, Save Shot As, Revert; Export for Game, Export
    /// Grading LUT,
    /// Compare with; Quit. What would lose unsaved work asks first.
    fn file_menu_ui(&mut self, ui: &mut egui::Ui, state: &mut EditorState) {
        let ctx = ui.ctx().clone();
        if ui
            .add(egui::Button::new("New look").shortcut_text("Ctrl+N"))
            .on_hover_text("Start from the default look")
            .clicked()
        {
            self.request(&ctx, state, Pending::New);
        }
        if ui.add(egui::Button::new("Open…").shortcut_text("Ctrl+O")).clicked() {
            self.request(&ctx, state, Pending::OpenDialog);
        }
        ui.menu_button("Open Recent", |ui| {
            if self.recent.paths.is_empty() {
                ui.weak("No recent files");
            }
            for path in self.recent.paths.clone() {
                if ui.button(path.display().to_string()).clicked() {
                    self.request(&ctx, state, Pending::Open(path));
                }
            }
        });
        ui.separator();
        if ui.add(egui::Button::new("Save").shortcut_text("Ctrl+S")).clicked() {
            self.save(state);
        }
        if ui.add(egui::Button::new("Save As…").shortcut_text("Ctrl+Shift+S")).clicked() {
            self.ask_path(state, PathPurpose::SaveAs);
        }
        if ui.button("Save Shot As…").on_hover_text("Save the story-mode shot (.shot.ron)").clicked() {
            self.ask_path(state, PathPurpose::SaveShotAs);
        }
        ui.separator();
        self.sequence_menu_ui(ui, state);
        ui.separator();
        self.volumes_menu_ui(ui, state);
        ui.separator();
        self.render_menu_ui(ui, state);
        let can_revert = state.session.file.path.is_some() && state.session.is_dirty();
        if ui
            .add_enabled(can_revert, egui::Button::new("Revert"))
            .on_hover_text("Go back to the saved file (undoable)")
            .clicked()
        {
            match state.session.revert() {
                Ok(_) => self.say(StatusKind::Info, "Reverted to the saved file."),
                Err(e) => self.say(StatusKind::Error, format!("{e:#}")),
            }
        }
        ui.separator();
        if ui
            .button("Export for Game…")
            .on_hover_text("Write the look resolved for a game runtime (.game.ron)")
            .clicked()
        {
            self.ask_path(state, PathPurpose::ExportGame);
        }
        if ui
            .button("Export Grading LUT…")
            .on_hover_text(
                "Bake exposure, white balance, tone curve and grading (and the creative LUT) into a 33-point .cube LUT \
                 over a log2 shaper (docs/game-export.md), for an engine's or a grading tool's LUT slot",
            )
            .clicked()
        {
            self.ask_path(state, PathPurpose::ExportLut);
        }
        if ui
            .button("Compare with…")
            .on_hover_text("Compare this look (A) with another (B): the differences and an A/B wipe")
            .clicked()
        {
            self.ask_path(state, PathPurpose::Compare);
        }
        ui.separator();
        if ui.add(egui::Button::new("Quit").shortcut_text("Ctrl+Q")).clicked() {
            self.request(&ctx, state, Pending::Quit);
        }
    }

    /// Undo and Redo, each named after the step it takes back or brings again.
    fn edit_menu_ui(ui: &mut egui::Ui, state: &mut EditorState) {
        let undo = state.session.history().undo_name().map(|n| format!("Undo {n}"));
        if ui
            .add_enabled(
                undo.is_some(),
                egui::Button::new(undo.unwrap_or_else(|| "Undo".into())).shortcut_text("Ctrl+Z"),
            )
            .clicked()
        {
            state.undo();
        }
        let redo = state.session.history().redo_name().map(|n| format!("Redo {n}"));
        if ui
            .add_enabled(
                redo.is_some(),
                egui::Button::new(redo.unwrap_or_else(|| "Redo".into())).shortcut_text("Ctrl+Shift+Z"),
            )
            .clicked()
        {
            state.redo();
        }
    }

    /// Keyboard shortcuts, dropped files, the close button, autosave and the title. Call
    /// once per frame before the panels.
    pub fn frame(&mut self, ctx: &egui::Context, state: &mut EditorState) {
        if !ctx.text_edit_focused() && self.dialog.is_none() {
            let cmd_shift = Modifiers::COMMAND | Modifiers::SHIFT;
            let pressed = |m: Modifiers, k: Key| ctx.input_mut(|i| i.consume_shortcut(&KeyboardShortcut::new(m, k)));
            // Longer shortcuts first, or Ctrl+S would swallow Ctrl+Shift+S.
            if pressed(cmd_shift, Key::S) {
                self.ask_path(state, PathPurpose::SaveAs);
            } else if pressed(Modifiers::COMMAND, Key::S) {
                self.save(state);
            }
            if pressed(Modifiers::COMMAND, Key::O) {
                self.request(ctx, state, Pending::OpenDialog);
            }
            if pressed(Modifiers::COMMAND, Key::N) {
                self.request(ctx, state, Pending::New);
            }
            if pressed(Modifiers::COMMAND, Key::Q) {
                self.request(ctx, state, Pending::Quit);
            }
        }
        self.poll_native(state);
        if self.native.is_some() {
            // Keep polling the dialog's thread.
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
        if std::mem::take(&mut state.compare.wants_path) {
            self.ask_path(state, PathPurpose::Compare);
        }
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw.dropped_files.iter().map(|f| f.path().to_path_buf()).filter(|p| !p.as_os_str().is_empty()).collect()
        });
        for path in dropped {
            let is_look = path.to_string_lossy().ends_with(".ron") && !path.to_string_lossy().ends_with(".shot.ron");
            if is_look {
                self.request(ctx, state, Pending::Open(path));
            } else {
                self.open_path(state, &path);
            }
        }
        if ctx.input(|i| i.viewport().close_requested()) && !self.allow_close && state.session.is_dirty() {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.confirm = Some(Pending::Quit);
        }
        // The deadline wakes the editor: an idle window runs no frames, and the artist who
        // steps away must still get the recovery file 30 s after the last edit.
        if let Some(wait) = self.autosave(state, self.clock.now()) {
            ctx.request_repaint_after(wait);
        }
        self.live_reload(ctx, state);
        if self.render.running() {
            if let Some((kind, message)) = self.render.poll() {
                self.say(kind, message);
            }
            // Keep the progress moving while nothing else wakes the editor.
            ctx.request_repaint_after(Duration::from_millis(250));
        }
        let title = state.session.title();
        if title != self.title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.title = title;
        }
    }

    /// The window title last sent.
    pub fn title(&self) -> &str {
        &self.title
    }

    /// Keep the crash handler's copy current, and write the recovery file once edits have
    /// waited [`AUTOSAVE_INTERVAL_SECS`]. Returns how long the edits not yet written have
    /// left to wait (None when none are waiting), for the frame to wake the editor then.
    pub fn autosave(&mut self, state: &mut EditorState, now: Instant) -> Option<Duration> {
        let revision = state.session.revision();
        if self.remembered_revision != Some(revision) {
            self.remembered_revision = Some(revision);
            recovery::remember_for_crash(&self.recovery_path(), self.recovery_of(state));
        }
        if revision == state.session.autosaved_revision || !state.session.is_dirty() {
            self.unsaved_since = None;
            return None;
        }
        let since = *self.unsaved_since.get_or_insert(now);
        let waited = now.saturating_duration_since(since);
        let interval = Duration::from_secs_f64(AUTOSAVE_INTERVAL_SECS);
        if waited >= interval {
            self.autosave_now(state);
            return None;
        }
        Some(interval - waited)
    }

    /// Write the recovery file now.
    pub fn autosave_now(&mut self, state: &mut EditorState) {
        match recovery::write(&self.recovery_path(), &self.recovery_of(state)) {
            Ok(()) => state.session.autosaved_revision = state.session.revision(),
            Err(e) => self.say(StatusKind::Error, format!("autosave failed: {e:#}")),
        }
        self.unsaved_since = None;
    }

    fn recovery_of(&self, state: &EditorState) -> Recovery {
        Recovery::of_session(&state.session)
    }

    /// A clean exit: nothing to recover next time.
    pub fn clean_exit(&mut self) {
        let _ = std::fs::remove_file(self.recovery_path());
    }

    /// The modals, at most one at a time: the recovery offer first, then the
    /// unsaved-changes question, then the path dialog.
    pub fn modals_ui(&mut self, ctx: &egui::Context, state: &mut EditorState) {
        if let Some(recovered) = self.recovery_offer.clone() {
            self.recovery_modal(ctx, state, &recovered);
        } else if let Some(pending) = self.confirm.clone() {
            self.unsaved_modal(ctx, state, pending);
        } else if let Some(dialog) = self.dialog.clone() {
            self.path_modal(ctx, state, dialog);
        } else {
            self.render_dialog_ui(ctx, state);
        }
    }

    /// "Recover unsaved work?": what the recovery file holds (the look's differences from
    /// its saved file), with Recover and Discard.
    fn recovery_modal(&mut self, ctx: &egui::Context, state: &mut EditorState, recovered: &Recovery) {
        let mut choice = None;
        egui::Modal::new(egui::Id::unique("lookdev recovery")).show(ctx, |ui| {
            ui.heading("Recover unsaved work?");
            ui.label("lookdev did not close cleanly last time. The recovery file holds:");
            let what = recovered
                .look_file
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_else(|| "an unsaved look".into());
            ui.label(format!("{what} on the scene \"{}\".", recovered.scene));
            let diffs = recovered.differences();
            if diffs.is_empty() {
                ui.weak("The look equals the saved file (only the camera may differ).");
            } else {
                ui.label(format!("{} parameter(s) differ from the saved file:", diffs.len()));
                egui::ScrollArea::vertical().max_height(160.0).show(ui, |ui| {
                    for d in &diffs {
                        ui.monospace(d);
                    }
                });
            }
            ui.horizontal(|ui| {
                if ui.button("Recover").clicked() {
                    choice = Some(true);
                }
                if ui.button("Discard").clicked() {
                    choice = Some(false);
                }
            });
        });
        match choice {
            Some(true) => {
                if recovered.scene != state.scene_name()
                    && let Err(e) = state.load_scene(&recovered.scene)
                {
                    self.say(StatusKind::Error, e);
                }
                state.session.recover(recovered);
                self.recovery_offer = None;
                self.say(StatusKind::Info, "Recovered the unsaved work; save it to keep it.");
            }
            Some(false) => {
                self.recovery_offer = None;
                self.clean_exit();
                self.say(StatusKind::Info, "Discarded the recovery file.");
            }
            None => {}
        }
    }

    /// "Unsaved changes": Save (then the pending action, if the save worked), Discard (the
    /// pending action at once) or Cancel.
    fn unsaved_modal(&mut self, ctx: &egui::Context, state: &mut EditorState, pending: Pending) {
        let mut choice = None;
        egui::Modal::new(egui::Id::unique("lookdev unsaved")).show(ctx, |ui| {
            ui.heading("Unsaved changes");
            ui.label(format!("Save the changes to {} first?", state.session.display_name()));
            ui.horizontal(|ui| {
                if ui.button("Save").clicked() {
                    choice = Some("save");
                }
                if ui.button("Discard").clicked() {
                    choice = Some("discard");
                }
                if ui.button("Cancel").clicked() {
                    choice = Some("cancel");
                }
            });
        });
        match choice {
            Some("save") => {
                self.confirm = None;
                if self.save(state) {
                    self.run(ctx, state, pending);
                }
            }
            Some("discard") => {
                self.confirm = None;
                self.run(ctx, state, pending);
            }
            Some(_) => self.confirm = None,
            None => {}
        }
    }

    /// The status line at the bottom of the window (with a running render's progress at
    /// its right).
    pub fn status_ui(&mut self, ui: &mut egui::Ui) {
        if let Some(line) = self.render.progress_line() {
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                ui.label(line);
                ui.with_layout(egui::Layout::left_to_right(egui::Align::Center), |ui| self.status_line_ui(ui));
            });
        } else {
            self.status_line_ui(ui);
        }
    }

    fn status_line_ui(&self, ui: &mut egui::Ui) {
        match &self.status {
            Some((kind, message)) => {
                let color = match kind {
                    StatusKind::Info => ui.visuals().weak_text_color(),
                    StatusKind::Warning => Color32::from_rgb(240, 190, 80),
                    StatusKind::Error => Color32::from_rgb(255, 110, 90),
                };
                ui.colored_label(color, message);
            }
            None => {
                ui.weak("Ctrl+S saves the look; Ctrl+O opens one; drop a .look.ron or .gltf on the window.");
            }
        }
    }
}

/// Open a shot: its look, its scene, story mode at its start looking through its camera.
pub fn open_shot(state: &mut EditorState, path: &Path) -> Result<Vec<String>, String> {
    let (mut warnings, scene) = state.session.open_shot(path).map_err(|e| format!("{e:#}"))?;
    if scene != state.scene_name() {
        state.load_scene(&scene)?;
    }
    if let Some(volumes) = state.session.shot().volumes_path(path) {
        warnings.extend(state.session.open_volumes(&volumes).map_err(|e| format!("{e:#}"))?);
    }
    state.playback.story_mode = true;
    state.playback.through_shot_camera = true;
    state.playback.time_s = 0.0;
    state.timeline.selection.clear();
    state.timeline.fit_pending = true;
    state.sync_shown();
    Ok(warnings)
}
