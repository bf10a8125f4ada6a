//! The editor window: an eframe app on the wgpu backend, with the panels in a side bar and
//! the renderer's picture filling the rest ([`crate::viewport`]). `lookdev [FILE]` calls
//! [`run`]; tests build an [`EditorApp`] in an egui_kittest harness the same way.

use std::sync::Arc;

use anyhow::{Context, anyhow};

use lookdev_renderer::gpu::DeviceLoss;

use crate::document::files;
use crate::state::EditorState;
use crate::ui;
use crate::ui::file_ui::{FileUi, StatusKind};
use crate::viewport::Viewport;

/// The window's title.
pub const TITLE: &str = "lookdev";

/// How eframe should create the wgpu device: egui's defaults plus the features the renderer
/// uses when the adapter has them (timestamps for the timing panel, depth clamping for
/// light volumes).
pub fn wgpu_setup() -> egui_wgpu::WgpuSetup {
    let mut setup = egui_wgpu::WgpuSetupCreateNew::without_display_handle();
    setup.device_descriptor = Arc::new(|adapter: &wgpu::Adapter| {
        let base = if adapter.get_info().backend == wgpu::Backend::Gl {
            wgpu::Limits::downlevel_webgl2_defaults()
        } else {
            wgpu::Limits::default()
        };
        wgpu::DeviceDescriptor {
            label: Some("lookdev editor"),
            required_features: lookdev_renderer::gpu::wanted_features(adapter),
            required_limits: lookdev_renderer::gpu::wanted_limits(
                adapter,
                wgpu::Limits { max_texture_dimension_2d: 8192, ..base },
            ),
            ..Default::default()
        }
    });
    egui_wgpu::WgpuSetup::CreateNew(setup)
}

/// Open the editor window on `file` (game, story, a .gltf/.glb path or a .look.ron; the
/// default scene when None), starting from the look preset `look` when given and comparing
/// with `compare`, and run until it is closed. A scene or look that cannot be loaded is
/// reported before any window opens.
pub fn run(
    file: Option<&str>,
    look: Option<&std::path::Path>,
    compare: Option<&std::path::Path>,
) -> anyhow::Result<()> {
    // `lookdev FILE.look.ron` opens the look on the default scene; a shot opens on its own.
    let shot = file.filter(|f| f.ends_with(".shot.ron")).map(std::path::PathBuf::from);
    let (scene, look) = match file {
        Some(f) if f.ends_with(".shot.ron") => (None, look),
        Some(f) if f.ends_with(".ron") && look.is_none() => (None, Some(std::path::Path::new(f))),
        _ => (file, look),
    };
    let mut state = EditorState::new(scene)?;
    if let Some(path) = look {
        let loaded = lookdev_renderer::LookSettings::read(path)?;
        for warning in &loaded.warnings {
            eprintln!("lookdev: warning: {warning}");
        }
        state = state.with_look(loaded.value, Some(path));
    }
    if let Some(path) = &shot {
        let warnings = crate::ui::file_ui::open_shot(&mut state, path).map_err(|e| anyhow!(e))?;
        for warning in &warnings {
            eprintln!("lookdev: warning: {warning}");
        }
    }
    if let Some(path) = compare {
        let loaded = lookdev_renderer::LookSettings::read(path)?;
        state.compare.active = Some(crate::ui::compare_panel::CompareState::new(path.to_path_buf(), loaded.value));
    }
    let unset = |name: &str| std::env::var_os(name).is_none_or(|v| v.is_empty());
    if cfg!(target_os = "linux") && unset("DISPLAY") && unset("WAYLAND_DISPLAY") && unset("WAYLAND_SOCKET") {
        anyhow::bail!("no display: set DISPLAY (or WAYLAND_DISPLAY) to open the editor, or use `lookdev render`");
    }
    crate::document::recovery::install_panic_hook();
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title(TITLE)
            .with_inner_size([1600.0, 900.0])
            .with_min_inner_size([640.0, 360.0]),
        renderer: eframe::Renderer::Wgpu,
        wgpu_options: egui_wgpu::WgpuConfiguration { wgpu_setup: wgpu_setup(), ..Default::default() },
        ..Default::default()
    };
    eframe::run_native(TITLE, options, Box::new(move |cc| Ok(Box::new(EditorApp::with_state(cc, state)?)))).map_err(
        |e| {
            // winit's errors end with its own source path; the sentence is what matters.
            let message = e.to_string();
            let message = message
                .rsplit_once(": ")
                .filter(|(head, _)| head.contains(".rs:"))
                .map_or(message.as_str(), |(_, tail)| tail);
            anyhow!("the editor window failed: {message}")
        },
    )
}

/// The editor: what the user edits ([`EditorState`]), the viewport that draws it and the
/// File UI that keeps it.
pub struct EditorApp {
    pub state: EditorState,
    pub files: FileUi,
    /// The F1 cheat sheet is open.
    pub cheat_sheet: bool,
    viewport: Viewport,
    render_state: egui_wgpu::RenderState,
    /// Set when the GPU device is lost ([`EditorApp::recover_from_device_loss`]).
    device_loss: DeviceLoss,
    /// The device was lost and the renderer could not be rebuilt: what the viewport says
    /// instead of drawing.
    gpu_lost: Option<String>,
}

impl EditorApp {
    /// The editor on `file` (see [`run`]), drawing with `cc`'s wgpu device.
    pub fn new(cc: &eframe::CreationContext, file: Option<&str>) -> anyhow::Result<EditorApp> {
        EditorApp::with_state(cc, EditorState::new(file)?)
    }

    pub fn with_state(cc: &eframe::CreationContext, state: EditorState) -> anyhow::Result<EditorApp> {
        EditorApp::with_state_dir(cc, state, files::state_dir())
    }

    /// [`EditorApp::with_state`] keeping the recovery file and the recent list in
    /// `state_dir` (tests use a folder of their own).
    pub fn with_state_dir(
        cc: &eframe::CreationContext,
        mut state: EditorState,
        state_dir: std::path::PathBuf,
    ) -> anyhow::Result<EditorApp> {
        let render_state = cc
            .wgpu_render_state
            .clone()
            .ok_or_else(|| anyhow!("the editor needs eframe's wgpu renderer, and it has none"))?;
        lookdev_renderer::gpu::install_error_handler(&render_state.device);
        let device_loss = lookdev_renderer::gpu::watch_device_loss(&render_state.device);
        let viewport = Viewport::new(&render_state, &mut state).context("cannot start the renderer")?;
        Ok(EditorApp {
            state,
            files: FileUi::new(state_dir),
            cheat_sheet: false,
            viewport,
            render_state,
            device_loss,
            gpu_lost: None,
        })
    }

    /// The device-loss flag the editor watches (tests report a loss through it).
    pub fn device_loss(&self) -> &DeviceLoss {
        &self.device_loss
    }

    /// Why the viewport cannot draw (the device was lost for good), if it cannot.
    pub fn gpu_lost(&self) -> Option<&str> {
        self.gpu_lost.as_deref()
    }

    /// The GPU device was lost: the document is written to the recovery file at once, then
    /// the renderer is rebuilt on the window's device and the scene uploaded again. When
    /// that fails too (the window's device is the lost one, and eframe cannot replace it),
    /// the viewport says so and where the document is; the panels keep working and the
    /// document can still be saved.
    fn recover_from_device_loss(&mut self, reason: &str) {
        self.files.autosave_now(&mut self.state);
        let recovery = self.files.recovery_path();
        // The lost device's errors say nothing new.
        lookdev_renderer::gpu::take_uncaptured_errors();
        self.device_loss = lookdev_renderer::gpu::watch_device_loss(&self.render_state.device);
        let rebuilt = Viewport::new(&self.render_state, &mut self.state).map_err(|e| e.to_string()).and_then(
            |viewport| match self.device_loss.lost() {
                Some(again) => Err(again),
                None => Ok(viewport),
            },
        );
        match rebuilt {
            Ok(viewport) => {
                self.viewport.release(&self.render_state);
                self.viewport = viewport;
                self.files.say(
                    StatusKind::Error,
                    format!(
                        "The GPU device was lost ({reason}); the renderer was rebuilt and the document kept (also saved to {}).",
                        recovery.display()
                    ),
                );
            }
            Err(e) => {
                let message = format!(
                    "The GPU device was lost ({reason}) and the renderer cannot be rebuilt ({e}); the document is saved to {}: save it, restart lookdev, and it offers to restore it.",
                    recovery.display()
                );
                self.files.say(StatusKind::Error, message.clone());
                self.gpu_lost = Some(message);
            }
        }
    }

    /// The viewport's last rendered picture as sRGB RGBA8 (top row first), with its size.
    pub fn viewport_pixels(&self) -> Option<Vec<u8>> {
        self.viewport.pixels()
    }

    /// Look B's picture while the compare panel's A/B wipe is shown (sRGB RGBA8).
    pub fn wipe_pixels(&self) -> Option<Vec<u8>> {
        self.viewport.wipe_pixels()
    }

    /// Whether the last A/B wipe re-ran for B only the passes the two looks differ in.
    pub fn wipe_resumed(&self) -> bool {
        self.viewport.wipe_resumed
    }

    /// The renderer's output size in pixels.
    pub fn viewport_size(&self) -> (u32, u32) {
        self.viewport.renderer().size()
    }

    /// Where the viewport was painted last frame, in points.
    pub fn viewport_rect(&self) -> Option<egui::Rect> {
        self.viewport.rect()
    }

    /// The renderer's linear depth (m) at output pixel (`x`, `y`) of the frame on screen;
    /// None for sky, outside the picture or when it cannot be read.
    pub fn depth_at_pixel(&self, x: u32, y: u32) -> Option<f32> {
        self.viewport.renderer().depth_at_pixel(x, y).ok().flatten()
    }

    fn shortcuts(&mut self, ctx: &egui::Context) {
        // A text field (or a number being typed) keeps its own Ctrl+Z.
        if ctx.text_edit_focused() {
            return;
        }
        let redo = egui::KeyboardShortcut::new(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::Z);
        let redo_y = egui::KeyboardShortcut::new(egui::Modifiers::COMMAND, egui::Key::Y);
        let undo = egui::KeyboardShortcut::new(egui::Modifiers::COMMAND, egui::Key::Z);
        // The longer shortcut first, or Ctrl+Z would swallow Ctrl+Shift+Z.
        if ctx.input_mut(|i| i.consume_shortcut(&redo) || i.consume_shortcut(&redo_y)) {
            self.state.redo();
        } else if ctx.input_mut(|i| i.consume_shortcut(&undo)) {
            self.state.undo();
        }
    }

    fn top_bar(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            self.files.menus_ui(ui, &mut self.state);
            ui.separator();
            // The talk's dual mode, one switch: each mode keeps its own camera and look.
            let current = if self.state.game_mode {
                1
            } else if self.state.timeline.story_mode {
                2
            } else {
                0
            };
            let modes = [
                ("Look-dev", "The free camera and the look"),
                ("Game", "The game's overhead camera (drag pans, wheel zooms, WASD) and the look"),
                ("Story", "The shot camera or the free camera, the timeline, and the story look the shot starts from"),
            ];
            for (i, (name, help)) in modes.iter().enumerate() {
                if ui.selectable_label(current == i, *name).on_hover_text(*help).clicked() && current != i {
                    self.state.set_game_mode(i == 1);
                    self.state.timeline.story_mode = i == 2;
                    self.state.timeline.playing = false;
                    self.state.mark_changed();
                    self.state.sync_shown();
                }
            }
            ui.separator();
            let mode = self.state.controller.mode;
            if ui
                .button(format!("Camera: {}", mode.label()))
                .on_hover_text("Switch between orbiting a target and flying (F in the viewport)")
                .clicked()
            {
                self.state.controller.mode = mode.toggled();
            }
            ui.separator();
            let dirty = if self.state.session.is_dirty() { "*" } else { "" };
            ui.strong(format!("{}{dirty}", self.state.session.display_name()));
            ui.weak(format!("{} · {}×{} px", self.state.scene_name(), self.viewport_size().0, self.viewport_size().1));
        });
    }
}

impl eframe::App for EditorApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        if self.gpu_lost.is_none()
            && let Some(reason) = self.device_loss.lost()
        {
            self.recover_from_device_loss(&reason);
        }
        // GPU errors no scope caught (last frame's): said once each, in the status line and
        // the log; the document is untouched.
        let gpu_errors = lookdev_renderer::gpu::take_uncaptured_errors();
        if let Some(first) = gpu_errors.first() {
            let more =
                if gpu_errors.len() > 1 { format!(" (and {} more)", gpu_errors.len() - 1) } else { String::new() };
            self.files.say(StatusKind::Error, format!("GPU error: {first}{more}"));
        }
        self.files.frame(&ctx, &mut self.state);
        self.shortcuts(&ctx);
        crate::timeline::widget::shortcuts(&ctx, &mut self.state);
        crate::timeline::widget::tick(&ctx, &mut self.state);
        self.state.sync_shown();
        ui::KeyButtons::publish(&ctx, &self.state);
        egui::Panel::top("lookdev top bar").show(ui, |ui| self.top_bar(ui));
        egui::Panel::bottom("lookdev status").show(ui, |ui| self.files.status_ui(ui));
        egui::Panel::bottom("lookdev timeline")
            .resizable(true)
            // Room for the ruler, a few tracks and the curve view once story mode is on.
            .min_size(if self.state.timeline.story_mode { 300.0 } else { 40.0 })
            .default_size(330.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().id_salt("timeline scroll").show(ui, |ui| {
                    crate::timeline::widget::timeline_ui(ui, &mut self.state);
                });
            });
        egui::Panel::left("lookdev side bar").default_size(340.0).min_size(260.0).show(ui, |ui| {
            egui::ScrollArea::vertical().auto_shrink([false, false]).show(ui, |ui| {
                if ui::side_bar(ui, &mut self.state) {
                    self.state.mark_changed();
                }
            });
        });
        for path in ui::KeyButtons::take_clicked(&ctx) {
            self.state.toggle_param_key(path);
        }
        egui::CentralPanel::no_frame().show(ui, |ui| match &self.gpu_lost {
            None => self.viewport.show(ui, &mut self.state, &self.render_state),
            Some(message) => {
                ui.centered_and_justified(|ui| ui.colored_label(ui.visuals().error_fg_color, message));
            }
        });
        if ctx.input(|i| i.key_pressed(egui::Key::F1)) {
            self.cheat_sheet = !self.cheat_sheet;
        }
        crate::ui::bindings::cheat_sheet_ui(&ctx, &mut self.cheat_sheet);
        self.files.modals_ui(&ctx, &mut self.state);
        // A held button or a wheel still scrolling is one gesture: one undo step.
        let gesture = ctx.input(|i| i.pointer.any_down() || i.smooth_scroll_delta != egui::Vec2::ZERO);
        self.state.end_frame(gesture);
    }

    fn on_exit(&mut self) {
        self.files.clean_exit();
    }
}
