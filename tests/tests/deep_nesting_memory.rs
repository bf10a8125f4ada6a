//! Memory while reading deeply nested files (issue 28: 100,000 brackets made `lookdev render
//! --look` grow past 8 GB, as the position scanner kept a path string per level). Every
//! reader reads two 1 MB files: one of nothing but opening brackets, refused by the depth
//! check, and one nested exactly to the 128-level cap all through, which passes it and is
//! scanned for positions. The process's peak resident memory (VmHWM) must stay under 64 MB.
//! Its own test binary with one test function, so nothing else's memory counts.

use std::path::Path;

use lookdev::timeline::shot::Shot;
use lookdev_renderer::LookSettings;
use lookdev_renderer::settings::file::read_text_file;

const MB: usize = 1024 * 1024;

/// The process's peak resident memory so far, MB.
fn peak_rss_mb() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("Linux /proc");
    let line = status.lines().find(|l| l.starts_with("VmHWM:")).expect("VmHWM in /proc/self/status");
    let kb: f64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
    kb / 1024.0
}

/// Reads `path` with every reader lookdev has for a RON or glTF file; each must refuse it.
fn read_with_every_reader(path: &Path) {
    let label = path.display().to_string();
    assert!(LookSettings::read(path).is_err(), "look");
    assert!(Shot::read(path).is_err(), "shot");
    let text = read_text_file(path).unwrap();
    assert!(lookdev::export::from_ron_str(&text, &label).is_err(), "game export");
    assert!(lookdev::document::recovery::Recovery::read(path).is_err(), "recovery");
    let dir = path.parent().unwrap();
    std::fs::copy(path, lookdev::dock::layout_path(dir)).unwrap();
    assert!(lookdev::dock::load_layout(dir).1.is_some(), "layout");
    assert!(lookdev_renderer::scene::gltf_import::load(path).is_err(), "glTF");
}

#[test]
fn reading_a_deeply_nested_megabyte_stays_under_64_mb() {
    let dir = std::env::temp_dir().join(format!("lookdev-deep-memory-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let start = peak_rss_mb();
    // Opening brackets only; then 127 `[` closed again, over and over, inside one `(`.
    let deepest = "([{".chars().cycle().take(MB).collect::<String>();
    let block = format!("{}{},", "[".repeat(127), "]".repeat(127));
    let at_cap = format!("({})", block.repeat(MB / block.len()));
    assert_eq!(lookdev_renderer::settings::ron_scan::nesting_depth(&at_cap, 128), Ok(128));
    for (name, text) in [("deepest.ron", deepest), ("at-the-cap.ron", at_cap)] {
        let path = dir.join(name);
        std::fs::write(&path, &text).unwrap();
        drop(text);
        read_with_every_reader(&path);
        println!("{name}: peak {:.1} MB", peak_rss_mb());
    }
    let peak = peak_rss_mb();
    println!("peak resident memory: {start:.1} MB at the start, {peak:.1} MB after reading");
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(peak < 64.0, "reading 1 MB deeply nested files peaked at {peak:.1} MB");
}
