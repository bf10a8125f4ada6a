//! Saving survives the worst: a child process that saves in a loop is killed at random
//! moments 200 times, and the file is always the old or the new look, never a mix, a
//! truncation or nothing; a panic writes the recovery file before the process ends.

use std::process::Command;
use std::time::Duration;

use lookdev_renderer::LookSettings;

#[test]
fn killing_a_save_never_leaves_a_broken_file() {
    let dir = lookdev_tests::temp_dir("saving-kill");
    let path = dir.join("looped.look.ron");
    std::fs::write(&path, LookSettings::default().to_ron_string()).unwrap();
    let allowed: Vec<f32> = vec![0.0, 1.0, -1.0];
    // A small deterministic generator for the kill times (0 to 12 ms after the start).
    let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    let mut seen = std::collections::BTreeSet::new();
    for round in 0..200 {
        let mut child = Command::new(env!("CARGO_BIN_EXE_save_loop")).arg(&path).spawn().expect("start the saver");
        std::thread::sleep(Duration::from_micros(next() % 12_000));
        child.kill().expect("kill the saver");
        child.wait().unwrap();
        let look =
            LookSettings::load(&path).unwrap_or_else(|e| panic!("round {round}: the file is broken after a kill: {e}"));
        assert!(allowed.contains(&look.tonemap.exposure_ev), "round {round}: an unknown look");
        seen.insert(look.tonemap.exposure_ev.to_bits());
    }
    println!("200 kills: the file was always a whole look ({} distinct looks seen)", seen.len());
    assert!(seen.len() >= 2, "the saver got to save before most kills");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_panic_writes_the_recovery_file() {
    let dir = lookdev_tests::temp_dir("saving-panic");
    let path = dir.join("recovery.look-session.ron");
    let out = Command::new(env!("CARGO_BIN_EXE_crash_with_unsaved_work")).arg(&path).output().unwrap();
    assert!(!out.status.success(), "the child panicked");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("your work is saved in"), "{stderr}");
    let recovery = lookdev::document::recovery::Recovery::read(&path).unwrap().expect("the recovery file exists");
    assert_eq!(recovery.look.grading.saturation, 0.25);
    assert_eq!(recovery.differences(), ["grading.saturation: 1 factor → 0.25 factor"]);
    std::fs::remove_dir_all(&dir).unwrap();
}
