//! File > Render…: the dialog that renders the open shot or sequence to an image sequence
//! in the background ([`crate::render_job`]), its progress and time left in the Stats tab and
//! the status line, Cancel (after the frame in flight), and a notification when it ends.
//!
//! The render reads the shot or sequence from its file, as `lookdev render` does: with
//! unsaved changes the dialog offers Save and Render, so what renders is what the artist
//! sees.

use std::path::PathBuf;

use super::file_ui::{FileUi, StatusKind};
use crate::cli::TierArg;
use crate::cli::frames::FrameFormat;
use crate::render_job::{Finished, RenderJob, RenderRequest, Source, default_folder};
use crate::state::EditorState;

/// The render dialog's fields.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderDialog {
    pub request: RenderRequest,
    /// The folder as typed.
    pub folder: String,
    pub error: Option<String>,
}

/// The render UI's state: the dialog when open, and the render running.
#[derive(Default)]
pub struct RenderUi {
    pub dialog: Option<RenderDialog>,
    pub job: Option<RenderJob>,
}

const TIERS: [(Option<TierArg>, &str); 5] = [
    (None, "the look's own"),
    (Some(TierArg::Low), "low"),
    (Some(TierArg::Medium), "medium"),
    (Some(TierArg::High), "high"),
    (Some(TierArg::Ultra), "ultra"),
];

/// What the render would render now: the open sequence's file, else the shot's, with its
/// last frame at its frame rate. None when neither has a file yet.
fn source_of(state: &EditorState) -> Option<(Source, u32)> {
    let span = state.span();
    // A sequence's last frame lies before its end (the end belongs to no cut); a shot's
    // frames run to its end, included.
    let sequence_last = ((span.duration_s * span.frame_rate).ceil() as u32).saturating_sub(1);
    let session = &state.session;
    match (&session.document().sequence, &session.sequence_file.path, &session.shot_file.path) {
        (Some(_), Some(path), _) => Some((Source::Sequence(path.clone()), sequence_last)),
        (Some(_), None, _) => None,
        (None, _, Some(path)) => Some((Source::Shot(path.clone()), session.shot().frame_count().saturating_sub(1))),
        (None, _, None) => None,
    }
}

impl RenderUi {
    /// Open the dialog on the open shot or sequence (or say why it cannot).
    pub fn open_dialog(&mut self, state: &EditorState) -> Result<(), String> {
        let Some((source, last)) = source_of(state) else {
            return Err("save the shot or the sequence first: a render reads it from its file".into());
        };
        let path = match &source {
            Source::Shot(p) | Source::Sequence(p) => p.clone(),
        };
        let out = default_folder(&path);
        let request = RenderRequest {
            source,
            first: 0,
            last,
            width: 1280,
            height: 720,
            tier: None,
            format: FrameFormat::Png,
            out: out.clone(),
            resume: true,
        };
        self.dialog = Some(RenderDialog { request, folder: format!("{}/", out.display()), error: None });
        Ok(())
    }

    pub fn running(&self) -> bool {
        self.job.is_some()
    }

    /// Start the dialog's render (saving the document first when asked). Err: one sentence.
    fn start(&mut self, state: &mut EditorState, save_first: bool) -> Result<(), String> {
        let Some(dialog) = &self.dialog else { return Ok(()) };
        if self.job.is_some() {
            return Err("a render is running: cancel it or wait for it to end".into());
        }
        let mut request = dialog.request.clone();
        request.out = PathBuf::from(dialog.folder.trim());
        if request.first > request.last {
            return Err(format!("the first frame ({}) comes after the last ({})", request.first, request.last));
        }
        if save_first {
            let saved = match &request.source {
                Source::Sequence(path) => state.session.save_sequence_to(path),
                Source::Shot(path) => state.session.save_shot_to(path),
            };
            saved.map_err(|e| format!("{e:#}"))?;
            state.sync_shown();
        }
        if !request.out.is_dir() {
            std::fs::create_dir_all(&request.out)
                .map_err(|e| format!("cannot create the folder {}: {e}", request.out.display()))?;
        }
        self.job = Some(RenderJob::start(request)?);
        self.dialog = None;
        Ok(())
    }

    /// How the running render ended, as a status message, once it has.
    pub fn poll(&mut self) -> Option<(StatusKind, String)> {
        let finished = self.job.as_mut()?.poll()?;
        let job = self.job.take()?;
        let folder = job.request.out.display().to_string();
        Some(match finished {
            Finished::Done { frames, seconds } => {
                (StatusKind::Info, format!("Rendered {frames} frames to {folder} in {seconds:.1} s."))
            }
            Finished::Stopped { done, total } => (
                StatusKind::Warning,
                format!("The render stopped with {done} of {total} frames in {folder}: Render… with Resume goes on."),
            ),
            Finished::Failed(message) => (StatusKind::Error, format!("The render failed: {message}")),
        })
    }

    /// The running render as a line: frames done, time left.
    pub fn progress_line(&mut self) -> Option<String> {
        let job = self.job.as_mut()?;
        let (done, total) = (job.frames_done(), job.request.frame_count());
        let left = job.seconds_left().map_or("estimating".to_string(), |s| format!("{s:.0} s left"));
        let cancelling = if job.cancelling { " · stopping after this frame" } else { "" };
        Some(format!("Rendering frame {} of {total} · {left}{cancelling}", (done + 1).min(total)))
    }

    /// The Stats tab's render section: a progress bar with the time left, and Cancel.
    pub fn progress_ui(&mut self, ui: &mut egui::Ui) {
        let Some(line) = self.progress_line() else { return };
        let Some(job) = self.job.as_mut() else { return };
        ui.strong("Render");
        let fraction = job.frames_done() as f32 / job.request.frame_count() as f32;
        ui.add(egui::ProgressBar::new(fraction).text(line).show_percentage());
        ui.weak(format!("into {}", job.request.out.display()));
        if ui
            .add_enabled(!job.cancelling, egui::Button::new("Cancel render"))
            .on_hover_text("Stop after the frame in flight; the folder keeps every finished frame, and resumes")
            .clicked()
        {
            job.cancel();
        }
        ui.separator();
    }
}

impl FileUi {
    /// The File menu's Render… item.
    pub(super) fn render_menu_ui(&mut self, ui: &mut egui::Ui, state: &mut EditorState) {
        let busy = self.render.running();
        let item = ui
            .add_enabled(!busy, egui::Button::new("Render…"))
            .on_hover_text("Render the open shot or sequence to an image sequence, in the background");
        if item.clicked()
            && let Err(e) = self.render.open_dialog(state)
        {
            self.say(StatusKind::Error, e);
        }
    }

    /// The render dialog, while open.
    pub(super) fn render_dialog_ui(&mut self, ctx: &egui::Context, state: &mut EditorState) {
        let Some(mut dialog) = self.render.dialog.take() else { return };
        let dirty = state.session.is_dirty();
        let mut action = None;
        egui::Modal::new(egui::Id::unique("lookdev render dialog")).show(ctx, |ui| {
            ui.heading("Render");
            dialog_fields_ui(ui, &mut dialog);
            if dirty {
                ui.colored_label(
                    egui::Color32::from_rgb(240, 190, 80),
                    "There are unsaved changes: the render reads the files, so save them first.",
                );
            }
            if let Some(error) = &dialog.error {
                ui.colored_label(egui::Color32::from_rgb(255, 110, 90), error);
            }
            ui.horizontal(|ui| {
                let label = if dirty { "Save and Render" } else { "Render" };
                if ui.button(label).clicked() {
                    action = Some(true);
                }
                if ui.button("Cancel").clicked() || ui.input(|i| i.key_pressed(egui::Key::Escape)) {
                    action = Some(false);
                }
            });
        });
        self.render.dialog = match action {
            Some(false) => None,
            _ => Some(dialog),
        };
        if action == Some(true) {
            match self.render.start(state, dirty) {
                Ok(()) => self.say(StatusKind::Info, "Rendering in the background: the Stats tab shows how far."),
                Err(e) => {
                    if let Some(d) = &mut self.render.dialog {
                        d.error = Some(e.clone());
                    }
                    self.say(StatusKind::Error, e);
                }
            }
        }
    }
}

/// The dialog's fields: range, size, tier, format, folder, resume.
fn dialog_fields_ui(ui: &mut egui::Ui, dialog: &mut RenderDialog) {
    let r = &mut dialog.request;
    let what = match &r.source {
        Source::Shot(p) => format!("the shot {}", p.display()),
        Source::Sequence(p) => format!("the sequence {}", p.display()),
    };
    ui.label(format!("Renders {what}."));
    egui::Grid::new("lookdev render fields").num_columns(2).show(ui, |ui| {
        ui.label("Frames");
        ui.horizontal(|ui| {
            ui.add(egui::DragValue::new(&mut r.first).range(0..=r.last))
                .on_hover_text("The first frame (frame N shows N / fps s)");
            ui.label("to");
            ui.add(egui::DragValue::new(&mut r.last).range(r.first..=1_000_000))
                .on_hover_text("The last frame, included");
        });
        ui.end_row();
        ui.label("Size");
        ui.horizontal(|ui| {
            ui.add(egui::DragValue::new(&mut r.width).range(16..=8192).suffix(" px")).on_hover_text("Width, pixels");
            ui.label("×");
            ui.add(egui::DragValue::new(&mut r.height).range(16..=8192).suffix(" px")).on_hover_text("Height, pixels");
        });
        ui.end_row();
        ui.label("Tier");
        let current = TIERS.iter().find(|(t, _)| *t == r.tier).map_or("", |(_, n)| n);
        egui::ComboBox::new("lookdev render tier", "").selected_text(current).show_ui(ui, |ui| {
            for (tier, name) in TIERS {
                ui.selectable_value(&mut r.tier, tier, name);
            }
        });
        ui.end_row();
        ui.label("Format");
        ui.horizontal(|ui| {
            ui.radio_value(&mut r.format, FrameFormat::Png, "PNG").on_hover_text("The tone-mapped picture, 8 bits");
            ui.radio_value(&mut r.format, FrameFormat::Exr, "EXR")
                .on_hover_text("The scene-linear HDR before exposure and tone mapping, for compositing");
        });
        ui.end_row();
        let label = ui.label("Folder");
        ui.add(egui::TextEdit::singleline(&mut dialog.folder).desired_width(360.0)).labelled_by(label.id);
        ui.end_row();
        ui.label("");
        ui.checkbox(&mut r.resume, "Resume")
            .on_hover_text("Keep the frames already in the folder that match its record; render only the rest");
        ui.end_row();
    });
}
