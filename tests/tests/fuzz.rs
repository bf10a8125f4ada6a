//! Fuzzing kept in the test suite (issue 12): proptest mutates real inputs — the shipped
//! look presets and shots, the glTF test assets and the hostile fixtures — by truncating
//! them, flipping bits, splicing in bytes, duplicating slices and nesting brackets deep, and
//! feeds each result to the reader that takes it from users. No input may panic; every
//! refusal is one line that starts with the file's label. Looks and shots nested past 128
//! levels at a value are refused at the bracket that went too deep (issue 28). 192 cases
//! per reader keep it to seconds on this machine (set PROPTEST_CASES for a longer run).

use std::path::{Path, PathBuf};

use lookdev::timeline::shot::Shot;
use lookdev_renderer::LookSettings;
use lookdev_renderer::scene::gltf_import;
use proptest::prelude::*;

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(path)
}

fn files(dir: &str, suffix: &str) -> Vec<Vec<u8>> {
    let mut out: Vec<Vec<u8>> = std::fs::read_dir(repo(dir))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(suffix))
        .map(|p| std::fs::read(p).unwrap())
        .collect();
    out.sort();
    assert!(!out.is_empty(), "no {suffix} files in {dir}");
    out
}

/// One mutation of a byte string.
#[derive(Clone, Debug)]
enum Mutation {
    Truncate(usize),
    FlipBit(usize, u8),
    Insert(usize, Vec<u8>),
    Duplicate(usize, usize),
    Replace(usize, u8),
    /// Opening brackets, as many as the count, of the kind [`brackets`] takes.
    Nest(usize, usize, u8),
}

/// `n` opening brackets: `(`, `[` or `{` for `kind` 0 to 2, else the three in turn.
fn brackets(kind: u8, n: usize) -> String {
    match kind {
        0..=2 => ["(", "[", "{"][kind as usize].repeat(n),
        _ => "([{".chars().cycle().take(n).collect(),
    }
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::Truncate),
        (any::<usize>(), 0u8..8).prop_map(|(i, b)| Mutation::FlipBit(i, b)),
        (any::<usize>(), proptest::collection::vec(any::<u8>(), 1..12)).prop_map(|(i, b)| Mutation::Insert(i, b)),
        (any::<usize>(), 1usize..64).prop_map(|(i, n)| Mutation::Duplicate(i, n)),
        // Characters that matter to the grammars: brackets, quotes, digits, signs.
        (any::<usize>(), prop::sample::select(b"{}[]()\":,.-+e0159 \n\\".to_vec()))
            .prop_map(|(i, c)| Mutation::Replace(i, c)),
        // Deep nesting (issue 28), below and past the 128-level cap.
        (any::<usize>(), 1usize..2000, 0u8..4).prop_map(|(i, n, kind)| Mutation::Nest(i, n, kind)),
    ]
}

fn apply(bytes: &[u8], mutations: &[Mutation]) -> Vec<u8> {
    let mut b = bytes.to_vec();
    for m in mutations {
        let at = |i: usize, len: usize| if len == 0 { 0 } else { i % (len + 1) };
        match m {
            Mutation::Truncate(i) => b.truncate(at(*i, b.len())),
            Mutation::FlipBit(i, bit) if !b.is_empty() => {
                let i = i % b.len();
                b[i] ^= 1 << bit;
            }
            Mutation::Insert(i, extra) => {
                let i = at(*i, b.len());
                b.splice(i..i, extra.iter().copied());
            }
            Mutation::Duplicate(i, n) if !b.is_empty() => {
                let i = i % b.len();
                let end = (i + n).min(b.len());
                let slice = b[i..end].to_vec();
                b.splice(i..i, slice);
            }
            Mutation::Replace(i, c) if !b.is_empty() => {
                let i = i % b.len();
                b[i] = *c;
            }
            Mutation::Nest(i, n, kind) => {
                let i = at(*i, b.len());
                b.splice(i..i, brackets(*kind, *n).into_bytes());
            }
            _ => {}
        }
    }
    b
}

fn check_one_line(result: Result<(), String>, label: &str) -> Result<(), TestCaseError> {
    if let Err(message) = result {
        prop_assert!(message.starts_with(label), "does not name the file: {message}");
        prop_assert!(!message.contains('\n'), "more than one line: {message}");
    }
    Ok(())
}

/// Parses `text` with the reader `label`'s kind goes to.
fn parse(text: &str, label: &str) -> Result<(), String> {
    if label.ends_with(".look.ron") {
        LookSettings::parse(text, label).map(|_| ()).map_err(|e| e.to_string())
    } else {
        Shot::parse(text, label).map(|_| ()).map_err(|e| e.to_string())
    }
}

/// Where a value starts in `text`: just after each `: ` on a line with no string or
/// comment in it (so every bracket before it is a real one).
fn value_starts(text: &str) -> Vec<usize> {
    let mut starts = Vec::new();
    let mut line_start = 0;
    for line in text.split_inclusive('\n') {
        if !line.contains(['"', '/']) {
            starts.extend(line.match_indices(": ").map(|(i, _)| line_start + i + 2));
        }
        line_start += line.len();
    }
    starts
}

fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(192);
    ProptestConfig { cases, failure_persistence: None, ..ProptestConfig::default() }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn mutated_looks_never_panic(which in any::<usize>(), mutations in proptest::collection::vec(mutation(), 1..6)) {
        let inputs = files("presets", ".look.ron");
        let bytes = apply(&inputs[which % inputs.len()], &mutations);
        let text = String::from_utf8_lossy(&bytes);
        check_one_line(LookSettings::parse(&text, "m.look.ron").map(|_| ()).map_err(|e| e.to_string()), "m.look.ron")?;
    }

    #[test]
    fn mutated_shots_never_panic(which in any::<usize>(), mutations in proptest::collection::vec(mutation(), 1..6)) {
        let inputs = files("presets", ".shot.ron");
        let bytes = apply(&inputs[which % inputs.len()], &mutations);
        let text = String::from_utf8_lossy(&bytes);
        check_one_line(Shot::parse(&text, "m.shot.ron").map(|_| ()).map_err(|e| e.to_string()), "m.shot.ron")?;
    }

    #[test]
    fn deep_looks_and_shots_are_refused_at_the_bracket(
        which in any::<usize>(),
        at in any::<usize>(),
        extra in 0usize..5000,
        kind in 0u8..4,
    ) {
        let mut inputs: Vec<(Vec<u8>, &str, usize)> =
            files("presets", ".look.ron").into_iter().map(|b| (b, "d.look.ron", 3)).collect();
        inputs.extend(files("presets", ".shot.ron").into_iter().map(|b| (b, "d.shot.ron", 7)));
        let (bytes, label, deepest) = &inputs[which % inputs.len()];
        let text = String::from_utf8(bytes.clone()).unwrap();
        let starts = value_starts(&text);
        let (before, after) = text.split_at(starts[at % starts.len()]);
        let open = before.matches(['(', '[', '{']).count() - before.matches([')', ']', '}']).count();
        let line = before.matches('\n').count() + 1;
        let column = before[before.rfind('\n').map_or(0, |n| n + 1)..].chars().count() + 1;
        // Past the cap: refused at the bracket that opens level 129, whatever follows.
        let deep = format!("{before}{}{after}", brackets(kind, 129 - open + extra));
        let kind_name = if label.ends_with(".look.ron") { "look" } else { "shot" };
        prop_assert_eq!(
            parse(&deep, label),
            Err(format!(
                "{label}:{line}:{}: nesting deeper than 128 levels; a {kind_name} file needs at most {deepest}",
                column + 128 - open
            ))
        );
        // Within the cap (the file nests at most `deepest` itself): the parser has the last
        // word, in one line, and it is not the depth.
        let within = format!("{before}{}{after}", brackets(kind, 128 - deepest));
        let result = parse(&within, label);
        check_one_line(result.clone(), label)?;
        prop_assert!(result.as_ref().is_err_and(|e| !e.contains("nesting deeper")), "{:?}", result);
    }

    #[test]
    fn mutated_gltf_never_panics(which in any::<usize>(), mutations in proptest::collection::vec(mutation(), 1..6)) {
        let mut inputs = files("tests/fixtures/hostile", ".gltf");
        inputs.extend(files("assets", ".gltf"));
        let bytes = apply(&inputs[which % inputs.len()], &mutations);
        // From memory: no external files (each refusal of one is a sentence too).
        let result = std::panic::catch_unwind(|| gltf_import::load_from_slice(&bytes, "m.gltf", None).map(|_| ()));
        prop_assert!(result.is_ok(), "the importer panicked on {}", String::from_utf8_lossy(&bytes));
        check_one_line(result.unwrap().map_err(|e| e.to_string()), "m.gltf")?;
    }
}
