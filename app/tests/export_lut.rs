//! `lookdev export --look FILE --lut OUT.cube [--size N]` through the real binary: the
//! `.cube` file it writes, and what it refuses in one sentence.

mod common;
use common::*;

#[test]
fn export_lut_writes_a_cube_file() {
    let dir = out_dir("export-lut");
    let cube = dir.join("warm-dusk.cube");
    run_ok(
        lookdev()
            .args(["export", "--size", "9", "--lut"])
            .arg(&cube)
            .arg("--look")
            .arg(repo("presets/warm-dusk.look.ron")),
    );
    let text = std::fs::read_to_string(&cube).unwrap();
    assert!(text.lines().next().unwrap().starts_with("# lookdev grading LUT of \"warm-dusk\""), "{text:.200}");
    assert!(text.contains("\nTITLE \"warm-dusk\"\nLUT_3D_SIZE 9\nDOMAIN_MIN 0.0 0.0 0.0\nDOMAIN_MAX 1.0 1.0 1.0\n"));
    // Entry lines: three numbers, which may be negative (a channel continued past its clamp).
    let entries = text.lines().filter(|l| l.starts_with(|c: char| c.is_ascii_digit() || c == '-')).count();
    assert_eq!(entries, 9 * 9 * 9);
    let lut = lookdev::export::lut::CubeLut::read(&cube).unwrap();
    assert_eq!(lut.size, 9);

    // The default size is 33; the command says how close the LUT is to the look between the
    // lattice points (app/src/export/lut.rs `accuracy`; 0.5/255 and 6.8/255 for the default look).
    let default = dir.join("default.cube");
    let said =
        run_ok(lookdev().args(["export", "--look"]).arg(repo("presets/default.look.ron")).arg("--lut").arg(&default));
    assert_eq!(lookdev::export::lut::CubeLut::read(&default).unwrap().size, 33);
    let figure = |after: &str| -> f32 {
        let rest = &said[said.find(after).unwrap_or_else(|| panic!("{said}")) + after.len()..];
        rest[..rest.find("/255").unwrap()].parse().unwrap()
    };
    assert!(said.starts_with(&format!("wrote {}: 33³ entries;", default.display())), "{said}");
    let (p99, largest) = (figure("99 % within "), figure("at most "));
    assert!(p99 <= 1.0 && largest >= p99 && largest < 10.0, "{said}");
}

#[test]
fn export_lut_refuses_in_one_sentence() {
    let dir = out_dir("export-lut-refused");
    let look = repo("presets/warm-dusk.look.ron");
    let shot = repo("presets/story-dolly-rack-focus.shot.ron");
    let with_shot = run_err(lookdev().args(["export", "--shot"]).arg(&shot).arg("--lut").arg(dir.join("a.cube")));
    assert_eq!(with_shot, "lookdev: --lut bakes a look: give it with --look FILE.look.ron");
    let big =
        run_err(lookdev().args(["export", "--size", "129", "--look"]).arg(&look).arg("--lut").arg(dir.join("a.cube")));
    assert_eq!(big, "lookdev: --size 129 is outside 2 to 65 points per axis");
    let no_folder =
        run_err(lookdev().args(["export", "--look"]).arg(&look).arg("--lut").arg(dir.join("missing/a.cube")));
    assert!(no_folder.contains("does not exist"), "{no_folder}");
    // --size is the LUT's, and a game export still needs --out: clap says which is missing.
    let stderr = |cmd: &mut std::process::Command| String::from_utf8(cmd.output().unwrap().stderr).unwrap();
    let size_alone =
        stderr(lookdev().args(["export", "--size", "9", "--out"]).arg(dir.join("a.game.ron")).arg("--look").arg(&look));
    assert!(
        size_alone.starts_with("error: the following required arguments were not provided:\n  --lut"),
        "{size_alone}"
    );
    let no_out = stderr(lookdev().args(["export", "--look"]).arg(&look));
    assert!(no_out.starts_with("error: the following required arguments were not provided:\n  --out"), "{no_out}");
}
