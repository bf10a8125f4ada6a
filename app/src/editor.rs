//! The editor window: an eframe app on the wgpu backend whose viewport and panels are tabs
//! of a docked layout ([`crate::dock`]; the Window menu reopens closed tabs and resets the
//! layout). `lookdev [FILE]` calls [`run`]; tests build an [`EditorApp`] in an egui_kittest
//! harness the same way.

use std::sync::Arc;

use anyhow::{Context, anyhow};

use lookdev_renderer::gpu::DeviceLoss;

use crate::dock::{self, Tab};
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

/// Open the editor window on `file` (game, story, a .gltf/.glb path, a .look.ron, a shot or
/// a sequence; the default scene when None), starting from the look preset `look` when given,
/// comparing with `compare` and with the look volumes `volumes`, and run until it is closed. A scene or look that cannot be loaded is
/// reported before any window opens.
pub fn run(
    file: Option<&str>,
    look: Option<&std::path::Path>,
    compare: Option<&std::path::Path>,
    volumes: Option<&std::path::Path>,
) -> anyhow::Result<()> {
    // `lookdev FILE.look.ron` opens the look on the default scene; a shot or a sequence
    // opens on its own.
    let shot = file.filter(|f| f.ends_with(".shot.ron")).map(std::path::PathBuf::from);
    let sequence = file.filter(|f| f.ends_with(".sequence.ron")).map(std::path::PathBuf::from);
    let (scene, look) = match file {
        Some(f) if f.ends_with(".shot.ron") || f.ends_with(".sequence.ron") => (None, look),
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
    if let Some(path) = &sequence {
        let warnings = crate::ui::sequence_menu::open_sequence(&mut state, path).map_err(|e| anyhow!(e))?;
        for warning in &warnings {
            eprintln!("lookdev: warning: {warning}");
        }
    }
    if let Some(path) = volumes {
        for warning in state.session.open_volumes(path)? {
            eprintln!("lookdev: warning: {warning}");
        }
        state.sync_shown();
    }
    if let Some(path) = compare {
        let loaded = lookdev_renderer::LookSettings::read(path)?;
        state.compare.active = Some(crate::compare::CompareState::new(path.to_path_buf(), loaded.value));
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
    let create =
        move |cc: &eframe::CreationContext| -> Result<Box<dyn eframe::App>, Box<dyn std::error::Error + Send + Sync>> {
            let mut app = EditorApp::with_state(cc, state)?;
            app.files.show_notifications = true;
            // The window's editor readies every debug view while it starts (the UI tests'
            // editors build a view's pipeline when it is first shown).
            app.viewport.warm_views_after_start();
            Ok(Box::new(app))
        };
    eframe::run_native(TITLE, options, Box::new(create)).map_err(|e| {
        // winit's errors end with its own source path; the sentence is what matters.
        let message = e.to_string();
        let message = message
            .rsplit_once(": ")
            .filter(|(head, _)| head.contains(".rs:"))
            .map_or(message.as_str(), |(_, tail)| tail);
        anyhow!("the editor window failed: {message}")
    })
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
    /// The docked layout, and its text as last written to `layout.ron`.
    dock: egui_dock::DockState<Tab>,
    saved_layout: String,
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
        let (dock, layout_problem) = dock::load_layout(&state_dir);
        let saved_layout = ron::to_string(&dock).unwrap_or_default();
        let mut files = FileUi::new(state_dir);
        if let Some(problem) = layout_problem {
            files.say(StatusKind::Warning, problem);
        }
        Ok(EditorApp {
            state,
            files,
            cheat_sheet: false,
            viewport,
            render_state,
            device_loss,
            gpu_lost: None,
            dock,
            saved_layout,
        })
    }

    /// The docked layout.
    pub fn dock(&self) -> &egui_dock::DockState<Tab> {
        &self.dock
    }

    pub fn dock_mut(&mut self) -> &mut egui_dock::DockState<Tab> {
        &mut self.dock
    }

    /// Write the layout to `layout.ron` when it changed since it was last written (not
    /// while a tab or a divider is being dragged).
    fn keep_layout(&mut self, dragging: bool) {
        if dragging {
            return;
        }
        let Ok(text) = ron::to_string(&self.dock) else { return };
        if text != self.saved_layout {
            let result = dock::save_layout(&self.files.state_dir, &self.dock);
            self.saved_layout = text;
            if let Err(e) = result {
                self.files.say(StatusKind::Warning, format!("The layout cannot be kept: {e:#}."));
            }
        }
    }

    /// F12: the viewport's picture at its render resolution as a PNG, and the look beside it
    /// (`NAME.look.ron`), named by scene and time, in [`captures_dir`]; says where.
    pub fn save_screenshot(&mut self) -> Option<std::path::PathBuf> {
        let (width, height) = self.viewport_size();
        let Some(pixels) = self.viewport_pixels() else {
            self.files.say(StatusKind::Error, "There is no picture to save yet.");
            return None;
        };
        let dir = captures_dir();
        let scene: String = self
            .state
            .scene_name()
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() || c == '-' { c } else { '_' })
            .collect();
        let name = format!("{scene}-{}", file_time());
        let png = dir.join(format!("{name}.png"));
        let look = dir.join(format!("{name}.look.ron"));
        let result = std::fs::create_dir_all(&dir).map_err(anyhow::Error::from).and_then(|()| {
            let image = image::RgbaImage::from_raw(width, height, pixels)
                .ok_or_else(|| anyhow!("the picture is not {width}x{height}"))?;
            files::write_atomic_with(&png, false, |tmp| {
                image.save_with_format(tmp, image::ImageFormat::Png).map_err(anyhow::Error::from)
            })?;
            // Beside the picture, the look names its files (the HDRI) from there.
            let mut saved = self.state.look().clone();
            saved.rebase_files(crate::ui::environment_panel::look_file(&self.state), &look);
            files::write_atomic(&look, saved.to_ron_string().as_bytes())
        });
        match result {
            Ok(()) => {
                self.files.say(
                    StatusKind::Info,
                    format!(
                        "Saved the screenshot {} ({width}x{height}) and its look {}.",
                        png.display(),
                        look.display()
                    ),
                );
                Some(png)
            }
            Err(e) => {
                self.files.say(StatusKind::Error, format!("The screenshot cannot be saved: {e:#}."));
                None
            }
        }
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

    /// The lines the viewport shows over the picture about the look's files (an HDRI or a
    /// creative LUT that could not be read, or what was repaired).
    pub fn viewport_messages(&self) -> Vec<String> {
        self.viewport.file_messages()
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
            ui.menu_button("Window", |ui| {
                for tab in Tab::ALL {
                    let mut open = dock::is_open(&self.dock, tab);
                    if ui
                        .add_enabled(tab.closeable(), egui::Checkbox::new(&mut open, tab.title()))
                        .on_hover_text(tab.help())
                        .changed()
                    {
                        dock::set_open(&mut self.dock, tab, open);
                    }
                }
                ui.separator();
                if ui.button("Reset layout").on_hover_text("Back to the default arrangement of the tabs").clicked() {
                    self.dock = dock::default_layout();
                    ui.close();
                }
            });
            ui.separator();

            // The talk's dual mode, one switch: each mode keeps its own camera and look.
            let current = if self.state.game_mode {
                1
            } else if self.state.playback.story_mode {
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
                    self.state.playback.story_mode = i == 2;
                    self.state.playback.playing = false;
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
        ui::ParamRows::publish(&ctx, &self.state);
        let rendered_before = self.state.frames_rendered;
        egui::Panel::top("lookdev top bar").show(ui, |ui| self.top_bar(ui));
        egui::Panel::bottom("lookdev status").show(ui, |ui| self.files.status_ui(ui));
        let mut tabs = Tabs {
            state: &mut self.state,
            files: &mut self.files,
            viewport: &mut self.viewport,
            render_state: &self.render_state,
            gpu_lost: self.gpu_lost.as_deref(),
            changed: false,
        };
        egui::CentralPanel::no_frame().show(ui, |ui| {
            egui_dock::DockArea::new(&mut self.dock)
                .id(egui::Id::unique("lookdev dock"))
                .style(egui_dock::Style::from_egui(ui.style().as_ref()))
                .show_leaf_collapse_buttons(false)
                .show_leaf_close_all_buttons(false)
                .show_inside(ui, &mut tabs);
        });
        if tabs.changed {
            self.state.mark_changed();
        }
        for path in ui::KeyButtons::take_clicked(&ctx) {
            self.state.toggle_param_key(path);
        }
        for path in ui::ParamRows::take_override_toggles(&ctx) {
            self.state.toggle_override(path);
            self.state.mark_changed();
        }
        for path in ui::ParamRows::take_resets(&ctx) {
            let mut look = self.state.look().clone();
            if let Some(default) = lookdev_renderer::LookSettings::default().get(path) {
                look.set(path, &default);
                let params = lookdev_renderer::LookSettings::params();
                let label = params.iter().find(|p| p.path == path).map_or(path, |p| p.label);
                ui::commit_look(&mut self.state, look, Some(&format!("Reset {label}")));
                self.state.mark_changed();
            }
        }
        self.state.stats.ui_frames += 1;
        if self.state.frames_rendered == rendered_before {
            self.state.stats.idle_frames += 1;
        }
        if !ctx.text_edit_focused() && ctx.input(|i| i.key_pressed(egui::Key::F12)) {
            self.save_screenshot();
        }
        if self.files.show_notifications {
            self.files.toasts.show(&ctx);
        }
        self.keep_layout(ctx.dragged_id().is_some() || ctx.input(|i| i.pointer.any_down()));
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
        self.keep_layout(false);
        self.files.clean_exit();
    }
}

/// Where F12 screenshots go: `LOOKDEV_CAPTURE_DIR`, else `lookdev-captures` in the current
/// folder.
pub fn captures_dir() -> std::path::PathBuf {
    std::env::var_os("LOOKDEV_CAPTURE_DIR")
        .filter(|d| !d.is_empty())
        .map_or_else(|| std::path::PathBuf::from("lookdev-captures"), std::path::PathBuf::from)
}

/// The current time as "YYYYMMDD-HHMMSS-mmm" (UTC), for file names that sort by time.
fn file_time() -> String {
    let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap_or_default();
    let secs = now.as_secs();
    let (days, rest) = (secs / 86_400, secs % 86_400);
    // Howard Hinnant's days-to-civil.
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}{month:02}{day:02}-{:02}{:02}{:02}-{:03}",
        rest / 3600,
        rest / 60 % 60,
        rest % 60,
        now.subsec_millis()
    )
}

/// What the dock's tabs draw with.
struct Tabs<'a> {
    state: &'a mut EditorState,
    files: &'a mut FileUi,
    viewport: &'a mut Viewport,
    render_state: &'a egui_wgpu::RenderState,
    gpu_lost: Option<&'a str>,
    /// A panel changed something the picture shows.
    changed: bool,
}

impl egui_dock::TabViewer for Tabs<'_> {
    type Tab = Tab;

    fn id(&mut self, tab: &mut Tab) -> egui::Id {
        egui::Id::unique(("lookdev tab", *tab))
    }

    fn title(&mut self, tab: &mut Tab) -> egui::WidgetText {
        tab.title().into()
    }

    fn ui(&mut self, ui: &mut egui::Ui, tab: &mut Tab) {
        if *tab == Tab::Viewport {
            self.tab_ui(ui, *tab);
        } else {
            // Each panel tab scrolls vertically in a scroll area of its own id.
            egui::ScrollArea::vertical()
                .id_salt(("lookdev tab scroll", *tab))
                .auto_shrink([false, false])
                .show(ui, |ui| self.tab_ui(ui, *tab));
        }
    }

    fn is_closeable(&self, tab: &Tab) -> bool {
        tab.closeable()
    }

    fn scroll_bars(&self, _tab: &Tab) -> [bool; 2] {
        // Each tab scrolls itself (see `ui`).
        [false, false]
    }

    fn clear_background(&self, tab: &Tab) -> bool {
        *tab != Tab::Viewport
    }
}

impl Tabs<'_> {
    fn tab_ui(&mut self, ui: &mut egui::Ui, tab: Tab) {
        let state = &mut *self.state;
        match tab {
            Tab::Viewport => match self.gpu_lost {
                None => self.viewport.show(ui, state, self.render_state),
                Some(message) => {
                    ui.centered_and_justified(|ui| ui.colored_label(ui.visuals().error_fg_color, message));
                }
            },
            Tab::Look => self.changed |= ui::look_tab(ui, state),
            Tab::Scene => self.changed |= ui::scene_panel::scene_ui(ui, state),
            Tab::View => self.changed |= ui::view_panel::view_ui(ui, state),
            Tab::Stats => {
                self.files.render.progress_ui(ui);
                let memory = self.viewport.renderer().target_memory();
                self.changed |= ui::stats_panel::stats_ui(ui, state, &memory);
            }
            Tab::Timing => self.changed |= ui::timing_panel::timing_ui(ui, state),
            Tab::Timeline => self.changed |= crate::timeline::widget::timeline_ui(ui, state),
            Tab::Log => ui::log_panel::log_ui(ui, self.files),
        }
    }
}
