//! Grading LUTs (`lookdev export --look FILE --lut OUT.cube [--size 33]`): a look's
//! exposure, white balance, tone curve and grading baked into a 3D LUT in the Adobe /
//! Resolve `.cube` format, for a game engine's or a grading tool's LUT slot.
//!
//! 1. Input: scene-linear Rec. 709 RGB `v`, what the `final` view's EXR holds (before
//!    exposure), through the log2 shaper `x = clamp((log2(v) + 10) / 16, 0, 1)` per channel
//!    ([`shaper`]): 16 stops from `2^-10` to `2^6`, a lattice point every `16 / (N - 1)`
//!    stops. Lattice point `i` of `N` is `v = 2^(16 i / (N - 1) - 10)` ([`shaper_inverse`]);
//!    values below `2^-10` read as `2^-10`, above `2^6` as `2^6`.
//! 2. Output: the renderer's tone-map pass on that `v`, computed by its CPU reference
//!    ([`tonemap_pixel_with_white_balance`]: exposure, white balance, curve, saturation,
//!    contrast, lift / gamma / gain, clamp), then sRGB-encoded ([`srgb_encode`]): the
//!    display values the PNG holds, before its rounding to 8 bits (`display_value` in
//!    [`lut_table`], the one function the LUT bakes). The pass has nothing that depends on
//!    the pixel's position (no dither, no vignette), so one LUT is the whole pass.
//! 3. Entries ([`fit_lattice`]): not the display values at the lattice points but the values
//!    whose trilinear interpolation, clamped to [0, 1] as a consumer clamps it (a UNORM
//!    target does), is closest to them between the points. Where a channel clamps (0 or 1)
//!    inside a cell, point values put the kink at the lattice point and the steep foot of the
//!    sRGB curve turns that into several 1/255: so a clamped channel is continued past its
//!    clamp along each lattice edge that leaves it, to the line through the clamp's edge
//!    (found by bisection) and the neighbour's value ([`continue_past_clamps`]): such entries
//!    lie below 0 or above 1, which the `.cube` format allows and the clamp after
//!    interpolation reads as the clamp. Then, around lattice points where the values are not
//!    smooth (a second difference above 1/255), a least-squares fit against samples inside
//!    the cells ([`refine`]). Where the function is smooth the entries are its values.
//! 4. File: `#` comments stating the shaper, `TITLE`, `LUT_3D_SIZE N`, `DOMAIN_MIN 0 0 0`,
//!    `DOMAIN_MAX 1 1 1`, then `N³` lines `R G B`, red changing fastest, then green, then
//!    blue (`docs/game-export.md`).
//!
//! [`CubeLut`] (`lookdev_renderer::cube_lut`) reads `.cube` files back and samples them
//! trilinearly, as a LUT slot does.

use std::path::Path;

use anyhow::{Context, Result, bail};
use lookdev_renderer::LookSettings;
pub use lookdev_renderer::cube_lut::CubeLut;
use lookdev_renderer::reference::tonemap::{
    creative_lut_encoded, srgb_encode, tonemap_pixel_with_white_balance, white_balance_matrix,
};

use crate::document::files;

/// The shaper's lowest input, as a power of two: `2^-10` maps to 0.
pub const SHAPER_LOG2_MIN: f32 = -10.0;

/// The shaper's span in stops: `2^(SHAPER_LOG2_MIN + SHAPER_STOPS)` = `2^6` maps to 1.
pub const SHAPER_STOPS: f32 = 16.0;

/// The LUT size `--size` gives when it is not given.
pub const DEFAULT_SIZE: u32 = 33;

/// The sizes a written LUT may have (65 is the largest Resolve and most engines read).
pub const SIZES: std::ops::RangeInclusive<u32> = 2..=65;

/// The shaper: scene-linear `v` to the LUT's input coordinate in [0, 1]. Zero, negative and
/// NaN values read as the bottom of the range.
pub fn shaper(v: f32) -> f32 {
    if v > 0.0 { ((v.log2() - SHAPER_LOG2_MIN) / SHAPER_STOPS).clamp(0.0, 1.0) } else { 0.0 }
}

/// The scene-linear value at shaper coordinate `x` in [0, 1].
pub fn shaper_inverse(x: f32) -> f32 {
    (x * SHAPER_STOPS + SHAPER_LOG2_MIN).exp2()
}

/// The LUT's entries for `look` at `size` points per axis, red fastest: entry
/// `r + size (g + size b)` belongs to lattice point (r, g, b). They are fitted ([`fit_lattice`])
/// to `display_value`, the function the LUT bakes: scene-linear `v` to the display value the
/// PNG holds. A stage added to the pass goes into `display_value`, nowhere else.
///
/// `creative` is the look's creative LUT (`grading.lut_file`, read), applied last with
/// `grading.lut_mix` as the pass applies it (step 8 of `reference::tonemap`); None: none.
pub fn lut_table(look: &LookSettings, creative: Option<&CubeLut>, size: u32) -> Vec<[f32; 3]> {
    fit_lattice(&baked_function(look, creative), size as usize)
}

/// The function a LUT of `look` bakes, from shaper coordinates: scene-linear `v` (the shaper's
/// inverse) to `display_value`, the display value the PNG holds. A stage added to the pass
/// goes here, nowhere else.
fn baked_function<'a>(
    look: &'a LookSettings,
    creative: Option<&'a CubeLut>,
) -> impl Fn([f32; 3]) -> [f32; 3] + Sync + 'a {
    let white_balance = white_balance_matrix(look.grading.temperature, look.grading.tint);
    let creative = creative.filter(|_| look.grading.lut_mix > 0.0);
    move |x: [f32; 3]| -> [f32; 3] {
        let v = x.map(shaper_inverse);
        let display_value =
            tonemap_pixel_with_white_balance(v, &look.tonemap, &look.grading, &white_balance).map(srgb_encode);
        match creative {
            Some(lut) => creative_lut_encoded(display_value, lut, look.grading.lut_mix),
            None => display_value,
        }
    }
}

/// How close `table` (a LUT of `look` at `size` points per axis) is to the look: the largest
/// difference and its 99th percentile, in 1/255, between its trilinear interpolation, clamped to
/// [0, 1], and the look's display values over every channel at 8 points in each lattice cell
/// (at 0.3 and 0.7 of it along each axis: not where the fit samples).
fn accuracy(look: &LookSettings, creative: Option<&CubeLut>, table: &[[f32; 3]], size: u32) -> (f32, f32) {
    let n = size as usize;
    let cells = n - 1;
    let lut = CubeLut { table: table.to_vec(), ..CubeLut::identity(n) };
    let points: Vec<[f32; 3]> = (0..cells * cells * cells * 8)
        .map(|i| {
            let (cell, corner) = (i / 8, i % 8);
            let at = [cell % cells, cell / cells % cells, cell / (cells * cells)];
            std::array::from_fn(|c| (at[c] as f32 + if corner >> c & 1 == 1 { 0.7 } else { 0.3 }) / cells as f32)
        })
        .collect();
    let expected = evaluate(&baked_function(look, creative), &points);
    let mut differences: Vec<f32> = points
        .iter()
        .zip(&expected)
        .flat_map(|(&x, e)| {
            let got = lut.sample(x);
            (0..3).map(move |c| (got[c].clamp(0.0, 1.0) - e[c].clamp(0.0, 1.0)).abs() * 255.0)
        })
        .collect();
    differences.sort_by(f32::total_cmp);
    (differences[differences.len() - 1], differences[differences.len() * 99 / 100])
}

/// A second difference along an axis above this (1/255) marks a lattice point as rough: the
/// interpolation error there may exceed about a quarter of it, so [`refine`] fits it.
const ROUGH: f32 = 1.0 / 255.0;

/// Samples per axis in each cell that [`refine`] fits against, at `(k + 1/2) / samples`: 3 up
/// to 33 points per axis, 2 above (8 times as many cells), which bounds the export's time.
fn samples_per_axis(n: usize) -> usize {
    if n <= 33 { 3 } else { 2 }
}

/// Iterations of [`refine`].
const ITERATIONS: usize = 30;

/// The lattice of `n` points per axis whose trilinear interpolation, clamped to [0, 1] as a
/// consumer clamps it, is closest to `f` (shaper coordinates in [0, 1]³ to display values in
/// [0, 1]): the values of `f` at the lattice points ([`point_values`]), then the clamped
/// channels continued past their clamp ([`continue_past_clamps`]), then a least-squares fit
/// where the function is not smooth ([`refine`]).
fn fit_lattice(f: &(dyn Fn([f32; 3]) -> [f32; 3] + Sync), n: usize) -> Vec<[f32; 3]> {
    let mut table = point_values(f, n);
    continue_past_clamps(f, &mut table, n);
    refine(f, &mut table, n);
    table
}

/// Lattice point `i` (red fastest) of `n` per axis, in shaper coordinates.
fn lattice_point(i: usize, n: usize) -> [f32; 3] {
    [i % n, i / n % n, i / (n * n)].map(|k| k as f32 / (n - 1) as f32)
}

/// `f` at `points`, on the machine's cores.
fn evaluate(f: &(dyn Fn([f32; 3]) -> [f32; 3] + Sync), points: &[[f32; 3]]) -> Vec<[f32; 3]> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(16);
    let chunk = points.len().div_ceil(threads).max(1024);
    let mut out = vec![[0.0; 3]; points.len()];
    std::thread::scope(|scope| {
        for (points, out) in points.chunks(chunk).zip(out.chunks_mut(chunk)) {
            scope.spawn(move || points.iter().zip(out).for_each(|(p, o)| *o = f(*p)));
        }
    });
    out
}

/// `f` at every lattice point.
fn point_values(f: &(dyn Fn([f32; 3]) -> [f32; 3] + Sync), n: usize) -> Vec<[f32; 3]> {
    let points: Vec<[f32; 3]> = (0..n * n * n).map(|i| lattice_point(i, n)).collect();
    evaluate(f, &points)
}

/// Where a channel is clamped (0 or 1) at a lattice point and not at an axis neighbour, the
/// clamp's edge lies between them: found by bisection at `t` (0 at the point, 1 at the
/// neighbour), the point gets the value of the line through (t, clamp) and the neighbour's
/// value, so that interpolation along the edge, clamped, crosses into the clamp where `f`
/// does instead of bending early (the mean over such neighbours). The consumer's clamp makes
/// the values outside [0, 1] read as the clamp: only the kink moves to where it belongs.
fn continue_past_clamps(f: &(dyn Fn([f32; 3]) -> [f32; 3] + Sync), table: &mut [[f32; 3]], n: usize) {
    let point = table.to_vec();
    let h = 1.0 / (n - 1) as f32;
    let clamped = |v: f32| v <= 0.0 || v >= 1.0;
    for (i, entry) in table.iter_mut().enumerate() {
        let at = [i % n, i / n % n, i / (n * n)];
        for c in 0..3 {
            let bound = point[i][c].clamp(0.0, 1.0);
            if !clamped(point[i][c]) {
                continue;
            }
            let (mut sum, mut count) = (0.0, 0);
            for axis in 0..3 {
                for step in [-1i64, 1] {
                    let k = at[axis] as i64 + step;
                    if !(0..n as i64).contains(&k) {
                        continue;
                    }
                    let mut next = at;
                    next[axis] = k as usize;
                    let neighbour = point[next[0] + n * (next[1] + n * next[2])][c];
                    if clamped(neighbour) {
                        continue;
                    }
                    let origin = at.map(|k| k as f32 * h);
                    let (mut inside, mut outside) = (0.0f32, 1.0f32);
                    for _ in 0..14 {
                        let t = 0.5 * (inside + outside);
                        let mut x = origin;
                        x[axis] += step as f32 * t * h;
                        if clamped(f(x)[c]) { inside = t } else { outside = t }
                    }
                    // At most 8 times the neighbour's distance from the clamp (t <= 8/9).
                    let t = (0.5 * (inside + outside)).min(8.0 / 9.0);
                    sum += bound - (neighbour - bound) * t / (1.0 - t);
                    count += 1;
                }
            }
            if count > 0 {
                entry[c] = sum / count as f32;
            }
        }
    }
}

/// Least squares over samples inside the cells: the lattice points near a rough one (a second
/// difference above [`ROUGH`] along an axis) move to minimise the sum of squared differences
/// between the interpolation and `f` at [`samples_per_axis`]³ points in each cell around them, a
/// difference counting as none where `f` is clamped and the interpolation lies beyond the
/// clamp (the consumer clamps it). [`ITERATIONS`] simultaneous (Jacobi) steps, each lattice
/// value moving by the weighted mean of the differences it takes part in (which never
/// overshoots: the weights of a sample sum to 1).
fn refine(f: &(dyn Fn([f32; 3]) -> [f32; 3] + Sync), table: &mut [[f32; 3]], n: usize) {
    let index = |p: [usize; 3]| p[0] + n * (p[1] + n * p[2]);
    let mut free = vec![false; table.len()];
    for i in 0..table.len() {
        let at = [i % n, i / n % n, i / (n * n)];
        let rough = (0..3).any(|axis| {
            if at[axis] == 0 || at[axis] == n - 1 {
                return false;
            }
            let (mut below, mut above) = (at, at);
            below[axis] -= 1;
            above[axis] += 1;
            let (b, h, a) = (table[index(below)], table[i], table[index(above)]);
            (0..3).any(|c| (b[c] - 2.0 * h[c] + a[c]).abs() > ROUGH)
        });
        if rough {
            // It and its 26 neighbours move.
            for d in 0..27 {
                let p: [usize; 3] = std::array::from_fn(|axis| (at[axis] + d / [1, 3, 9][axis] % 3).wrapping_sub(1));
                if p.iter().all(|&k| k < n) {
                    free[index(p)] = true;
                }
            }
        }
    }
    let cells = n - 1;
    let corner = |cell: [usize; 3], k: usize| index([cell[0] + (k & 1), cell[1] + (k >> 1 & 1), cell[2] + (k >> 2)]);
    let fitted: Vec<[usize; 3]> = (0..cells * cells * cells)
        .map(|i| [i % cells, i / cells % cells, i / (cells * cells)])
        .filter(|&cell| (0..8).any(|k| free[corner(cell, k)]))
        .collect();
    if fitted.is_empty() {
        return;
    }
    // The samples' offsets in a cell and their trilinear weights on its 8 corners.
    let m = samples_per_axis(n);
    let offsets: Vec<[f32; 3]> =
        (0..m * m * m).map(|s| [s % m, s / m % m, s / (m * m)].map(|k| (k as f32 + 0.5) / m as f32)).collect();
    let weights: Vec<[f32; 8]> = offsets
        .iter()
        .map(|o| std::array::from_fn(|k| (0..3).map(|c| if k >> c & 1 == 1 { o[c] } else { 1.0 - o[c] }).product()))
        .collect();
    let h = 1.0 / cells as f32;
    let points: Vec<[f32; 3]> = fitted
        .iter()
        .flat_map(|cell| offsets.iter().map(move |o| std::array::from_fn(|c| (cell[c] as f32 + o[c]) * h)))
        .collect();
    let targets = evaluate(f, &points);
    let corners: Vec<[usize; 8]> = fitted.iter().map(|&cell| std::array::from_fn(|k| corner(cell, k))).collect();
    // Each lattice value's total weight over the samples (the step's denominator).
    let mut total = vec![0.0f32; table.len()];
    for cs in &corners {
        for w in &weights {
            (0..8).for_each(|k| total[cs[k]] += w[k]);
        }
    }
    let mut sum = vec![[0.0f32; 3]; table.len()];
    for _ in 0..ITERATIONS {
        sum.iter_mut().for_each(|s| *s = [0.0; 3]);
        for (cs, targets) in corners.iter().zip(targets.chunks(offsets.len())) {
            let values: [[f32; 3]; 8] = std::array::from_fn(|k| table[cs[k]]);
            for (w, target) in weights.iter().zip(targets) {
                for c in 0..3 {
                    let y: f32 = (0..8).map(|k| w[k] * values[k][c]).sum();
                    let t = target[c];
                    let beyond = (t <= 0.0 && y <= 0.0) || (t >= 1.0 && y >= 1.0);
                    let difference = if beyond { 0.0 } else { y - t };
                    (0..8).for_each(|k| sum[cs[k]][c] += w[k] * difference);
                }
            }
        }
        for ((entry, sum), (&free, &total)) in table.iter_mut().zip(&sum).zip(free.iter().zip(&total)) {
            if free && total > 0.0 {
                (0..3).for_each(|c| entry[c] -= sum[c] / total);
            }
        }
    }
}

/// The `.cube` text of `look`'s LUT (with its read creative LUT, if any: [`lut_table`]) at
/// `size` points per axis; `title` names it (its look).
pub fn cube_text(look: &LookSettings, creative: Option<&CubeLut>, size: u32, title: &str) -> String {
    cube_file(&lut_table(look, creative, size), size, title)
}

/// The `.cube` text of `table`, a LUT at `size` points per axis, named `title`.
fn cube_file(table: &[[f32; 3]], size: u32, title: &str) -> String {
    use std::fmt::Write as _;
    // One line, no quote inside the quotes.
    let title: String = title.chars().map(|c| if c == '"' || c.is_control() { '\'' } else { c }).collect();
    let mut text = format!(
        "# lookdev grading LUT of \"{title}\": exposure, white balance, tone curve and grading.\n\
         # Input: scene-linear Rec. 709 RGB v (the final view's EXR values, before exposure), per channel\n\
         # through the log2 shaper x = clamp((log2(v) + 10) / 16, 0, 1): 2^-10 to 2^6, 16 stops.\n\
         # Output: display-encoded sRGB, as lookdev's PNGs hold it; clamp it to [0, 1] after interpolation\n\
         # (entries past a clamp lie outside [0, 1]). Red changes fastest.\n\
         TITLE \"{title}\"\nLUT_3D_SIZE {size}\nDOMAIN_MIN 0.0 0.0 0.0\nDOMAIN_MAX 1.0 1.0 1.0\n"
    );
    for [r, g, b] in table {
        let _ = writeln!(text, "{r:.6} {g:.6} {b:.6}");
    }
    text
}

/// `lookdev export --look FILE --lut OUT.cube [--size N]`: `args`' look as a LUT at `out`.
pub fn lut_export_command(args: &super::ExportArgs, out: &Path) -> Result<()> {
    let Some(look_path) = &args.look else { bail!("--lut bakes a look: give it with --look FILE.look.ron") };
    if args.shot.is_some() || args.sequence.is_some() || args.bake.is_some() || args.out.is_some() {
        bail!(
            "--lut writes a look's LUT, so it goes with --look and --size alone (not --shot, --sequence, --bake or --out)"
        );
    }
    let size = args.lut_size.unwrap_or(DEFAULT_SIZE);
    if !SIZES.contains(&size) {
        bail!("--size {size} is outside {} to {} points per axis", SIZES.start(), SIZES.end());
    }
    if !out.extension().is_some_and(|e| e.eq_ignore_ascii_case("cube")) {
        bail!("--lut {} must end in .cube", out.display());
    }
    let loaded = LookSettings::read(look_path)?;
    for warning in &loaded.warnings {
        eprintln!("lookdev: warning: {warning}");
    }
    let written = write_lut(&loaded.value, Some(look_path), size, out)?;
    println!("wrote {}: {written}", out.display());
    Ok(())
}

/// How close a written LUT is to its look between the lattice points (`accuracy`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WrittenLut {
    pub size: u32,
    /// The largest difference, in 1/255.
    pub largest: f32,
    /// The 99th percentile of the differences, in 1/255.
    pub p99: f32,
}

impl std::fmt::Display for WrittenLut {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}³ entries; between the lattice points 99 % within {:.1}/255 of the look, at most {:.1}/255 \
             (where a channel rises steeply out of black: a larger size comes closer)",
            self.size, self.p99, self.largest
        )
    }
}

/// Writes `look`'s LUT at `size` points per axis to `out` (atomically), named after `look_path`
/// (the look's file, against which its creative LUT is read; None: an unsaved look, "look"):
/// what `lookdev export --lut` and the editor's File > Export Grading LUT… write.
pub fn write_lut(look: &LookSettings, look_path: Option<&Path>, size: u32, out: &Path) -> Result<WrittenLut> {
    if !out.extension().is_some_and(|e| e.eq_ignore_ascii_case("cube")) {
        bail!("the LUT {} must end in .cube", out.display());
    }
    files::check_writable(out)?;
    // The creative LUT the look names, relative to it: baked in as the pass applies it.
    let mut look_files = crate::look_files::LookFiles::default();
    look_files.load(look, look_path)?;
    let creative = look_files.lut(look, look_path);
    let title = look_path.map_or_else(|| "look".to_string(), super::look_name);
    let table = lut_table(look, creative.as_deref(), size);
    files::write_atomic(out, cube_file(&table, size, &title).as_bytes())
        .with_context(|| format!("cannot write the LUT {}", out.display()))?;
    let (largest, p99) = accuracy(look, creative.as_deref(), &table, size);
    Ok(WrittenLut { size, largest, p99 })
}

#[cfg(test)]
mod tests {
    use super::*;
    use lookdev_renderer::reference::tonemap::tonemap_pixel;

    #[test]
    fn the_shaper_spans_sixteen_stops_and_inverts() {
        assert_eq!(shaper(2f32.powi(-10)), 0.0);
        assert_eq!(shaper(2f32.powi(6)), 1.0);
        assert_eq!(shaper(1.0), 10.0 / 16.0);
        assert_eq!((shaper(0.0), shaper(-1.0), shaper(f32::NAN), shaper(1e9)), (0.0, 0.0, 0.0, 1.0));
        for x in [0.0, 0.25, 0.6, 1.0] {
            assert!((shaper(shaper_inverse(x)) - x).abs() < 1e-6);
        }
    }

    /// The most error (in 1/255) of `lut`, clamped as a consumer clamps it, against `look`'s
    /// display values over a grid of 24³ points that are not lattice points.
    fn most_error(lut: &CubeLut, look: &LookSettings) -> f32 {
        let mut most = 0.0f32;
        for i in 0..24 * 24 * 24 {
            let x = [i % 24, i / 24 % 24, i / 576].map(|k| (k as f32 + 0.37) / 24.0);
            let expected = tonemap_pixel(x.map(shaper_inverse), &look.tonemap, &look.grading).map(srgb_encode);
            let got = lut.sample(x).map(|v| v.clamp(0.0, 1.0));
            most = (0..3).map(|c| (got[c] - expected[c]).abs() * 255.0).fold(most, f32::max);
        }
        most
    }

    #[test]
    fn a_written_lut_reads_back_and_is_fitted_to_the_tone_map() {
        let mut look = LookSettings::default();
        look.tonemap.exposure_ev = 0.7;
        look.grading.temperature = -30.0;
        look.grading.saturation = 1.2;
        let text = cube_text(&look, None, 5, "cool \"test\"");
        assert!(text.starts_with("# lookdev grading LUT") && text.contains("x = clamp((log2(v) + 10) / 16, 0, 1)"));
        assert!(text.contains("TITLE \"cool 'test'\"\nLUT_3D_SIZE 5\n"));
        let lut = CubeLut::parse(&text, "t.cube").unwrap();
        assert_eq!((lut.size, lut.table.len()), (5, 125));
        // Sampling at a lattice point gives its entry (r, g, b) = (1, 3, 2), line r + 5 (g + 5 b);
        // between two, their mean.
        let entry = lut.table[1 + 5 * (3 + 5 * 2)];
        assert_eq!(lut.sample([0.25, 0.75, 0.5]), entry);
        let (a, b) = (lut.table[0], lut.table[1]);
        let mid = lut.sample([0.125, 0.0, 0.0]);
        assert!((0..3).all(|c| (mid[c] - (a[c] + b[c]) / 2.0).abs() < 1e-6));

        for size in [9, 17] {
            let fitted = CubeLut::parse(&cube_text(&look, None, size, "t"), "t.cube").unwrap();
            let n = size as usize;
            let mut sampled = CubeLut::identity(n);
            sampled.table = (0..n * n * n)
                .map(|i| lattice_point(i, n).map(shaper_inverse))
                .map(|v| tonemap_pixel(v, &look.tonemap, &look.grading).map(srgb_encode))
                .collect();
            // The entries move from the tone map's values by little, except past a clamp (below
            // 0 or above 1), where the consumer clamps (where it is smooth they stay: below).
            for (got, point) in fitted.table.iter().zip(&sampled.table) {
                for c in 0..3 {
                    let past_clamp = (got[c] < 0.0 && point[c] == 0.0) || (got[c] > 1.0 && point[c] == 1.0);
                    assert!(past_clamp || (got[c] - point[c]).abs() < 0.1, "{size}: {got:?} for {point:?}");
                }
            }
            assert!(fitted.table.iter().flatten().any(|&v| v < 0.0), "{size}: no entry continues past 0");
            // Between lattice points the fitted LUT is closer to the tone map than its values are.
            let (fitted, sampled) = (most_error(&fitted, &look), most_error(&sampled, &look));
            assert!(fitted < 0.75 * sampled, "{size}: fitted {fitted}/255, point values {sampled}/255");
        }
    }

    #[test]
    fn a_smooth_function_keeps_its_values() {
        // Nothing clamps and nothing is rough: the lattice is the function's values.
        let f = |x: [f32; 3]| [0.2 + 0.5 * x[0], 0.3 + 0.2 * x[1] * x[2], 0.1 + 0.1 * (x[0] + x[2])];
        let table = fit_lattice(&f, 9);
        for (i, entry) in table.iter().enumerate() {
            assert_eq!(*entry, f(lattice_point(i, 9)));
        }
    }

    #[test]
    fn a_clamp_inside_a_cell_is_continued_past_it() {
        // max(0, x - 0.3): between lattice points 0.25 and 0.5 (at 5 per axis) the point
        // values would interpolate to a bend at 0.25; continued, the kink is at 0.3.
        let f = |x: [f32; 3]| [(x[0] - 0.3).max(0.0), 0.5, 0.5];
        let table = fit_lattice(&f, 5);
        let lut = CubeLut { table, ..CubeLut::identity(5) };
        for k in 0..=100 {
            let x = k as f32 / 100.0;
            let got = lut.sample([x, 0.5, 0.5])[0].clamp(0.0, 1.0);
            assert!((got - f([x, 0.5, 0.5])[0]).abs() < 1e-3, "{x}: {got}");
        }
    }

    /// The least largest difference (in 1/255), at `m` samples per cell, between `g` on
    /// [0, 1] and any function that is linear between `n` evenly spaced knots, clamped to
    /// [0, 1] as a consumer clamps it: a LUT of size `n` along one of its lattice lines. The
    /// knots are coupled only pairwise, so whether a difference `e` is possible is found by
    /// carrying the interval of feasible values from knot to knot (each cell's constraints cut
    /// a convex polygon of the two values, whose extent in the second is the next interval);
    /// bisection on `e` gives the least. A lower bound for any LUT along that line.
    fn least_max_along_a_line(g: &dyn Fn(f32) -> f32, n: usize, m: usize) -> f32 {
        let cells: Vec<Vec<(f64, f64)>> = (0..n - 1)
            .map(|k| {
                (0..=m)
                    .map(|s| (s as f64 / m as f64, f64::from(g((k as f32 + s as f32 / m as f32) / (n - 1) as f32))))
                    .collect()
            })
            .collect();
        let possible = |e: f64| -> bool {
            let mut interval = (-10.0f64, 10.0f64);
            for samples in &cells {
                // (a, b): the cell's two knot values, a inside the interval.
                let mut polygon =
                    vec![(interval.0, -10.0), (interval.1, -10.0), (interval.1, 10.0), (interval.0, 10.0)];
                for &(u, t) in samples {
                    let t = t.clamp(0.0, 1.0);
                    // clamp((1 - u) a + u b) within e of t: below t + e where that is under 1,
                    // above t - e where that is over 0.
                    let mut sides = Vec::new();
                    if t + e < 1.0 {
                        sides.push((1.0 - u, u, t + e));
                    }
                    if t - e > 0.0 {
                        sides.push((u - 1.0, -u, e - t));
                    }
                    for (pa, pb, bound) in sides {
                        let over = |p: (f64, f64)| pa * p.0 + pb * p.1 - bound;
                        let mut cut = Vec::new();
                        for (i, &p) in polygon.iter().enumerate() {
                            let q = polygon[(i + 1) % polygon.len()];
                            if over(p) <= 0.0 {
                                cut.push(p);
                            }
                            if (over(p) <= 0.0) != (over(q) <= 0.0) {
                                let s = over(p) / (over(p) - over(q));
                                cut.push((p.0 + s * (q.0 - p.0), p.1 + s * (q.1 - p.1)));
                            }
                        }
                        polygon = cut;
                        if polygon.is_empty() {
                            return false;
                        }
                    }
                }
                let b = polygon.iter().map(|p| p.1);
                interval = (b.clone().fold(f64::INFINITY, f64::min), b.fold(f64::NEG_INFINITY, f64::max));
            }
            true
        };
        let (mut impossible, mut possible_e) = (0.0f64, 0.1f64);
        for _ in 0..30 {
            let e = 0.5 * (impossible + possible_e);
            if possible(e) { possible_e = e } else { impossible = e }
        }
        (impossible * 255.0) as f32
    }

    #[test]
    fn no_lut_of_33_points_holds_night_ops_within_4_255_everywhere() {
        // Night-ops' cool white balance and ACES's output matrix clamp red to 0 for cyan and
        // blue colours, and the sRGB curve rises steeply from there (12.92 times the linear
        // value, then its 1/2.4 power): along the lattice line (red, 1/2, 1/2) no function
        // linear between 33 knots, so no LUT of size 33 with this shaper, stays within 4/255 of
        // it (tests/tests/grading_lut.rs measures 6.4 on a frame). At 65 it can, barely (3.8).
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../presets/night-ops.look.ron");
        let look = LookSettings::read(&path).unwrap().value;
        let red =
            |t: f32| tonemap_pixel([t, 0.5, 0.5].map(shaper_inverse), &look.tonemap, &look.grading).map(srgb_encode)[0];
        let (at_33, at_65) = (least_max_along_a_line(&red, 33, 16), least_max_along_a_line(&red, 65, 16));
        println!("the least largest difference along (red, 1/2, 1/2): {at_33:.2}/255 at 33, {at_65:.2}/255 at 65");
        assert!(at_33 > 4.5, "{at_33}/255 at 33");
        assert!(at_65 < 4.0, "{at_65}/255 at 65");
        // The export's own LUT is no better along that line than the least (so the bound holds).
        let lut = CubeLut::parse(&cube_text(&look, None, 33, "night-ops"), "n.cube").unwrap();
        let most = (0..=32 * 16)
            .map(|k| k as f32 / (32 * 16) as f32)
            .map(|t| (lut.sample([t, 0.5, 0.5])[0].clamp(0.0, 1.0) - red(t)).abs() * 255.0)
            .fold(0.0, f32::max);
        assert!(most >= at_33 - 1e-3, "the export's LUT is within {most}/255 along the line, the least is {at_33}");
        println!("the export's LUT along it: {most:.2}/255");
    }

    #[test]
    fn mutated_cube_files_never_panic_and_fail_in_one_line() {
        let text = cube_text(&LookSettings::default(), None, 3, "m");
        let bytes = text.as_bytes();
        for i in (0..bytes.len()).step_by(7) {
            for byte in [b'\n', b'x', b'-', b'9', b' ', 0xff] {
                let mut mutated = bytes.to_vec();
                mutated[i] = byte;
                let mutated = String::from_utf8_lossy(&mutated);
                if let Err(e) = CubeLut::parse(&mutated, "m.cube") {
                    assert!(e.starts_with("m.cube") && !e.contains('\n'), "{e}");
                }
                let _ = mutated.get(..i).map(|cut| CubeLut::parse(cut, "m.cube"));
            }
        }
    }
}
