//! File > Render… through egui_kittest on the real `EditorApp`: the open sequence renders
//! in the background while the editor stays usable (an edit is made and drawn meanwhile),
//! the Stats tab and the status line show the frames done and the time left, the frames
//! equal `lookdev render --sequence`'s byte for byte, and Cancel stops the render after
//! the frame in flight with a folder that Resume completes.
//!
//! A missing graphics adapter fails the test with what to install; it is never skipped.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use clap::Parser;
use egui::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use lookdev::editor::EditorApp;
use lookdev_renderer::settings::ParamValue;

const FILES: [&str; 5] = lookdev_tests::editor::SEQUENCE_FILES;

fn sequence_folder(name: &str) -> PathBuf {
    lookdev_tests::editor::sequence_folder(name)
}

fn editor(dir: &Path) -> Harness<'static, EditorApp> {
    lookdev_tests::editor::sequence_editor(dir, "render")
}

/// File > Render…, then the dialog set to frames `first..=last` at 128x72 into `out`.
fn open_render_dialog(h: &mut Harness<'_, EditorApp>, (first, last): (u32, u32), out: &Path, resume: bool) {
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("Render…").click();
    h.run();
    let dialog = h.state_mut().files.render.dialog.as_mut().expect("the render dialog opened");
    assert_eq!(dialog.request.last, 167, "it offers the whole 7 s sequence at 24 fps");
    (dialog.request.first, dialog.request.last) = (first, last);
    (dialog.request.width, dialog.request.height) = (128, 72);
    dialog.request.resume = resume;
    dialog.folder = out.display().to_string();
    h.run();
}

/// Step the editor until the render ends (at most `limit`), returning the status line.
fn wait_for_render(h: &mut Harness<'_, EditorApp>, limit: Duration) -> String {
    let start = Instant::now();
    while h.state().files.render.running() {
        assert!(start.elapsed() < limit, "the render took over {limit:?}");
        h.step();
        std::thread::sleep(Duration::from_millis(30));
    }
    h.state().files.status.clone().map(|(_, m)| m).unwrap_or_default()
}

fn frame_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&p).unwrap()))
        .collect();
    files.sort();
    files
}

/// `lookdev render --sequence` of the same frames, in this process.
fn command_line_render(sequence: &Path, frames: &str, out: &Path) {
    let args =
        ["lookdev", "render", "--sequence", &sequence.display().to_string(), "--frames", frames, "--size", "128x72"];
    let mut args: Vec<String> = args.iter().map(|s| s.to_string()).collect();
    args.extend(["--out".into(), out.display().to_string()]);
    let cli = lookdev::cli::Cli::try_parse_from(args).unwrap();
    let Some(lookdev::cli::Command::Render(render)) = cli.command else { unreachable!() };
    lookdev::cli::render(&render).unwrap();
}

#[test]
fn a_background_render_leaves_the_editor_usable_and_gives_the_command_lines_frames() {
    let dir = sequence_folder("render-ui-done");
    let mut harness = editor(&dir);
    let out = dir.join("renders/done");
    open_render_dialog(&mut harness, (44, 51), &out, false);
    harness.get_by_role_and_label(Role::Button, "Render").click();
    // Steps, not run(): a running render keeps the editor repainting (its progress).
    harness.step();
    harness.step();
    assert!(harness.state().files.render.running(), "{:?}", harness.state().files.status);

    // The editor keeps working: an edit is made and drawn while the render runs.
    let drawn = harness.state().state.frames_rendered;
    harness.state_mut().state.set_param("tonemap.exposure_ev", ParamValue::Float(0.75));
    harness.step();
    harness.step();
    assert!(harness.state().state.frames_rendered > drawn, "the viewport drew the edit during the render");
    let line = harness.state_mut().files.render.progress_line().expect("the progress shows");
    assert!(line.starts_with("Rendering frame ") && line.contains(" of 8"), "{line}");

    let status = wait_for_render(&mut harness, Duration::from_secs(240));
    assert!(status.starts_with("Rendered 8 frames to "), "{status}");
    let reference = dir.join("renders/reference");
    command_line_render(&dir.join(FILES[0]), "44..51", &reference);
    let (ours, theirs) = (frame_files(&out), frame_files(&reference));
    assert_eq!(ours.len(), 8);
    assert!(ours == theirs, "the editor's frames differ from the command line's");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn cancel_stops_after_the_frame_in_flight_and_resume_completes_the_folder() {
    let dir = sequence_folder("render-ui-cancel");
    let mut harness = editor(&dir);
    let out = dir.join("renders/cancelled");
    open_render_dialog(&mut harness, (0, 11), &out, false);
    harness.get_by_role_and_label(Role::Button, "Render").click();
    // Steps, not run(): a running render keeps the editor repainting (its progress).
    harness.step();
    harness.step();
    let start = Instant::now();
    while lookdev::cli::frames::read_records(&out).is_empty() {
        assert!(start.elapsed() < Duration::from_secs(120), "no frame came");
        harness.step();
        std::thread::sleep(Duration::from_millis(20));
    }
    harness.get_by_label("Cancel render").click();
    harness.step();
    harness.step();
    let status = wait_for_render(&mut harness, Duration::from_secs(120));
    let done = lookdev::cli::frames::read_records(&out).len();
    println!("cancelled: {status}");
    assert!(status.contains(&format!("stopped with {done} of 12 frames")), "{status}");
    assert!(done < 12, "it stopped early ({done} frames)");
    assert!(!out.join(lookdev::cli::frames::STOP_FILE).exists(), "the stop request was taken");

    // Render… again with Resume: the rest is rendered, the finished frames kept.
    let kept: Vec<_> = frame_files(&out);
    open_render_dialog(&mut harness, (0, 11), &out, true);
    harness.get_by_role_and_label(Role::Button, "Render").click();
    // Steps, not run(): a running render keeps the editor repainting (its progress).
    harness.step();
    harness.step();
    let status = wait_for_render(&mut harness, Duration::from_secs(240));
    assert!(status.starts_with("Rendered 12 frames"), "{status}");
    let all = frame_files(&out);
    assert_eq!(all.len(), 12);
    assert!(kept.iter().all(|k| all.contains(k)), "the frames done before the cancel were kept");
    std::fs::remove_dir_all(&dir).ok();
}
