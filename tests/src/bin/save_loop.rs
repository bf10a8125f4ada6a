//! A child process for the kill test (`tests/tests/saving.rs`): saves two different looks
//! to the file given as its argument, alternately, as fast as it can, until it is killed.

use lookdev::document::files::write_atomic;
use lookdev_renderer::LookSettings;

fn main() {
    let path = std::path::PathBuf::from(std::env::args().nth(1).expect("usage: save_loop FILE"));
    let mut a = LookSettings::default();
    a.tonemap.exposure_ev = 1.0;
    let mut b = LookSettings::default();
    b.tonemap.exposure_ev = -1.0;
    b.dof.focal_depth_m = 7.0;
    let texts = [a.to_ron_string(), b.to_ron_string()];
    for i in 0.. {
        if let Err(e) = write_atomic(&path, texts[i % 2].as_bytes()) {
            eprintln!("save_loop: {e:#}");
            std::process::exit(1);
        }
    }
}
