//! A small RON scanner that finds where each value of a file starts, by its dotted path
//! (`tonemap.exposure_ev`, `grading.lift[1]`), so that errors found after parsing (a value
//! out of range, a default filled in) can still name a line and column. It also tells
//! which paths a file spells out at all, and refuses a file nested deeper than any reader
//! needs ([`check_nesting`]) before a parser sees it.
//!
//! Both run in memory linear in the text (issue 28): a value's path is kept as its parent
//! and its last part, never as the whole dotted string, so 100,000 nested brackets cost
//! 100,000 entries of 24 bytes, not 100,000 ever longer strings (15 GB).

use std::cmp::Ordering;

use super::TextPos;
use super::file::{Location, SettingsError};

/// The deepest the brackets (`(`, `[`, `{`) of any file lookdev reads may nest; real files
/// nest less than ten.
pub const MAX_NESTING: usize = 128;

/// Refuses RON text whose brackets nest deeper than [`MAX_NESTING`] levels: one sentence
/// with the file, line and column of the bracket that went too deep. `kind` names the
/// file's kind and `deepest` how deep a real one nests, for the sentence ("a look file",
/// 3). Brackets inside strings and comments do not count. Every reader of a RON file calls
/// it before parsing; ron's own recursion limit ([`ron_options`]) is the second guard.
pub fn check_nesting(text: &str, file_label: &str, kind: &str, deepest: usize) -> Result<(), SettingsError> {
    nesting_depth(text, MAX_NESTING).map(|_| ()).map_err(|pos| SettingsError::Parse {
        location: Location { file: file_label.to_string(), pos: Some(pos) },
        message: format!("nesting deeper than {MAX_NESTING} levels; {kind} needs at most {deepest}"),
    })
}

/// The deepest level the brackets of `text` reach, or the position of the first bracket
/// that opens a level past `limit`.
pub fn nesting_depth(text: &str, limit: usize) -> Result<usize, TextPos> {
    let lexer = Lexer::new(text);
    let (mut depth, mut deepest) = (0usize, 0usize);
    let mut i = lexer.skip_trivia(0);
    while i < lexer.chars.len() {
        let (token, end) = lexer.token(i);
        match token {
            Token::Open if depth == limit => return Err(Cursor::START.advance(&lexer.chars, i)),
            Token::Open => {
                depth += 1;
                deepest = deepest.max(depth);
            }
            Token::Close => depth = depth.saturating_sub(1),
            _ => {}
        }
        i = lexer.skip_trivia(end);
    }
    Ok(deepest)
}

/// The options every lookdev reader parses RON with: ron's defaults, its recursion limit
/// held at [`MAX_NESTING`] so that it guards the deserializer whatever a later ron's
/// default.
pub fn ron_options() -> ron::Options {
    ron::Options::default().with_recursion_limit(MAX_NESTING)
}

/// Position of the value at `path` (e.g. `tonemap.exposure_ev`, `grading.lift[1]`) in
/// RON text, falling back to the nearest enclosing value that can be found.
pub fn locate_path(text: &str, path: &str) -> Option<TextPos> {
    find_position(&value_positions(text), path)
}

/// Position of the value at `path` in `positions`, falling back to the nearest enclosing
/// value that is there.
pub fn find_position(positions: &ValuePositions, path: &str) -> Option<TextPos> {
    let value = &positions.values[positions.walk(path).0? as usize];
    Some(TextPos { line: value.line as usize, column: value.column as usize })
}

/// Where each value of a RON text starts, by its path ([`value_positions`]).
#[derive(Debug, Default)]
pub struct ValuePositions {
    /// Every value, by its id: values are numbered as they start.
    values: Vec<Value>,
    /// The keys of the values that have one, one after another.
    keys: String,
    /// Every id, sorted by parent and part (of two values with one path, the first comes
    /// first), to find a path's values by halving.
    by_path: Vec<u32>,
}

/// One value of the text, however deep it is: its parent, the last part of its path, and
/// where it starts. Counts are u32 (a text read is at most a few MB).
#[derive(Clone, Copy, Debug)]
struct Value {
    /// The id of the value it is in; [`TOP`] at the top.
    parent: u32,
    part: Part,
    line: u32,
    column: u32,
}

/// The parent of the values at the top.
const TOP: u32 = u32::MAX;

/// The last part of a value's path: a field's key (where it lies in [`ValuePositions::keys`])
/// or an element's index.
#[derive(Clone, Copy, Debug)]
enum Part {
    Key { start: u32, len: u32 },
    Index(u32),
}

/// A part as it is compared: an index, or a key's text.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum PartName<'a> {
    Index(u32),
    Key(&'a str),
}

impl ValuePositions {
    /// Whether the text has a value at exactly `path`.
    pub fn contains(&self, path: &str) -> bool {
        self.walk(path).1
    }

    /// The parent and the part of value `id`, in the order [`ValuePositions::by_path`] keeps.
    fn sort_key(&self, id: u32) -> (u32, PartName<'_>) {
        let value = &self.values[id as usize];
        let name = match value.part {
            Part::Index(i) => PartName::Index(i),
            Part::Key { start, len } => {
                PartName::Key(self.keys.get(start as usize..start as usize + len as usize).unwrap_or_default())
            }
        };
        (value.parent, name)
    }

    /// The id of the first value in `parent` whose part is `name`.
    fn child(&self, parent: u32, name: PartName<'_>) -> Option<u32> {
        let target = (parent, name);
        let at = self.by_path.partition_point(|&id| self.sort_key(id).cmp(&target) == Ordering::Less);
        self.by_path.get(at).copied().filter(|&id| self.sort_key(id) == target)
    }

    /// The id of the deepest value on the way to `path` that the text has (None: not even
    /// the first part), and whether that is `path` itself. `a.b[1]` is the key `a`, the
    /// key `b`, the index 1; `[0]` is an element of the top.
    fn walk(&self, path: &str) -> (Option<u32>, bool) {
        let (mut found, mut rest) = (None, path);
        while !rest.is_empty() {
            let name = if let Some(after) = rest.strip_prefix('[') {
                let Some(close) = after.find(']') else { return (found, false) };
                let Ok(index) = after[..close].parse() else { return (found, false) };
                rest = &after[close + 1..];
                PartName::Index(index)
            } else {
                let key = if found.is_some() { rest.strip_prefix('.') } else { Some(rest) };
                let Some(key) = key.filter(|k| !k.is_empty()) else { return (found, false) };
                let end = key.find(['.', '[']).unwrap_or(key.len());
                rest = &key[end..];
                PartName::Key(&key[..end])
            };
            match self.child(found.unwrap_or(TOP), name) {
                Some(id) => found = Some(id),
                None => return (found, false),
            }
        }
        (found, found.is_some())
    }
}

/// A small RON scanner: returns the start position of every value, keyed by its path
/// (`section.key`, `section.key[i]` for tuple/array elements). Strings, char literals and
/// comments are skipped; struct names before `(` are ignored. It never fails: on odd
/// input it just finds fewer paths.
pub fn value_positions(text: &str) -> ValuePositions {
    let mut scanner = Scanner {
        lexer: Lexer::new(text),
        cursor: Cursor::START,
        stack: Vec::new(),
        name_start: None,
        out: ValuePositions::default(),
    };
    let mut i = scanner.lexer.skip_trivia(0);
    while i < scanner.lexer.chars.len() {
        let (token, end) = scanner.lexer.token(i);
        match token {
            Token::Open => scanner.open(i),
            Token::Close => {
                scanner.stack.pop();
            }
            Token::Comma => scanner.comma(),
            Token::Punct => {}
            Token::Literal => {
                scanner.record(i);
            }
            Token::Word => scanner.word(i, end),
        }
        i = scanner.lexer.skip_trivia(end);
    }
    let mut out = scanner.out;
    let mut by_path: Vec<u32> = (0..out.values.len() as u32).collect();
    by_path.sort_by(|&a, &b| out.sort_key(a).cmp(&out.sort_key(b)));
    out.by_path = by_path;
    out
}

/// What a token of RON text is, to the scan.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Token {
    /// `(`, `[` or `{`.
    Open,
    /// `)`, `]` or `}`.
    Close,
    Comma,
    /// `:`, `#` or `!`.
    Punct,
    /// A string, raw string or char literal.
    Literal,
    /// An identifier or number (or any other run of word characters).
    Word,
}

/// The text's chars, split into tokens and trivia (whitespace and comments).
struct Lexer {
    chars: Vec<char>,
}

impl Lexer {
    fn new(text: &str) -> Lexer {
        Lexer { chars: text.chars().collect() }
    }

    fn starts_with(&self, i: usize, pair: [char; 2]) -> bool {
        i + 1 < self.chars.len() && self.chars[i] == pair[0] && self.chars[i + 1] == pair[1]
    }

    /// The token starting at char `i` (not trivia), and the index just past it.
    fn token(&self, i: usize) -> (Token, usize) {
        match self.chars[i] {
            '(' | '[' | '{' => (Token::Open, i + 1),
            ')' | ']' | '}' => (Token::Close, i + 1),
            ',' => (Token::Comma, i + 1),
            ':' | '#' | '!' => (Token::Punct, i + 1),
            '"' | '\'' => (Token::Literal, self.quoted_end(i)),
            'r' if matches!(self.chars.get(i + 1), Some('"' | '#')) => match self.raw_string_end(i) {
                Some(end) => (Token::Literal, end),
                None => (Token::Word, self.word_end(i)),
            },
            _ => (Token::Word, self.word_end(i)),
        }
    }

    /// Index of the next char that is not whitespace or inside a comment (`//` to the end
    /// of the line, or nested `/* */`).
    fn skip_trivia(&self, mut i: usize) -> usize {
        let chars = &self.chars;
        loop {
            while i < chars.len() && chars[i].is_whitespace() {
                i += 1;
            }
            if self.starts_with(i, ['/', '/']) {
                while i < chars.len() && chars[i] != '\n' {
                    i += 1;
                }
            } else if self.starts_with(i, ['/', '*']) {
                let mut depth = 0usize;
                while i < chars.len() {
                    if self.starts_with(i, ['/', '*']) {
                        depth += 1;
                        i += 2;
                    } else if self.starts_with(i, ['*', '/']) {
                        depth -= 1;
                        i += 2;
                        if depth == 0 {
                            break;
                        }
                    } else {
                        i += 1;
                    }
                }
            } else {
                return i;
            }
        }
    }

    /// End of a string or char literal, with escapes.
    fn quoted_end(&self, start: usize) -> usize {
        let quote = self.chars[start];
        let mut i = start + 1;
        while i < self.chars.len() && self.chars[i] != quote {
            if self.chars[i] == '\\' {
                i += 1;
            }
            i += 1;
        }
        (i + 1).min(self.chars.len())
    }

    /// End of a raw string, `r"..."` or `r#"..."#`; None for an `r` not followed by one.
    fn raw_string_end(&self, start: usize) -> Option<usize> {
        let chars = &self.chars;
        let mut j = start + 1;
        let mut hashes = 0;
        while j < chars.len() && chars[j] == '#' {
            hashes += 1;
            j += 1;
        }
        if j >= chars.len() || chars[j] != '"' {
            return None;
        }
        j += 1;
        while j < chars.len() {
            if chars[j] == '"' && (0..hashes).all(|h| chars.get(j + 1 + h) == Some(&'#')) {
                return Some(j + 1 + hashes);
            }
            j += 1;
        }
        Some(j)
    }

    /// End of a run of word characters (at least one char: a lone `/` that does not start
    /// a comment is a word of its own).
    fn word_end(&self, start: usize) -> usize {
        let chars = &self.chars;
        let mut i = start;
        while i < chars.len() && !chars[i].is_whitespace() && !"()[]{},:\"'#!/".contains(chars[i]) {
            i += 1;
        }
        i.max(start + 1)
    }
}

/// A char index with its line and column, moved forward as the scan goes (it asks for
/// positions in order), so that no table of every char's position is kept.
#[derive(Clone, Copy)]
struct Cursor {
    index: usize,
    pos: TextPos,
}

impl Cursor {
    const START: Cursor = Cursor { index: 0, pos: TextPos { line: 1, column: 1 } };

    /// The position of char `to`, walking on from this cursor (or from the start when
    /// `to` is behind it).
    fn advance(mut self, chars: &[char], to: usize) -> TextPos {
        self.move_to(chars, to);
        self.pos
    }

    fn move_to(&mut self, chars: &[char], to: usize) {
        let to = to.min(chars.len());
        if to < self.index {
            *self = Cursor::START;
        }
        for &c in &chars[self.index..to] {
            if c == '\n' {
                self.pos.line += 1;
                self.pos.column = 1;
            } else {
                self.pos.column += 1;
            }
        }
        self.index = to;
    }
}

/// One open `(`, `[` or `{` of the scan.
struct Frame {
    /// The id of the value it opens ([`TOP`] at the top, and for a value without a path,
    /// whose contents are then named from the top).
    id: u32,
    /// Which element comes next (tuples and arrays).
    index: u32,
    /// Whether a value may start now (after the opening or a comma).
    expect_element: bool,
    /// The key just read (`key:`), naming the next value.
    pending_key: Option<Part>,
}

impl Frame {
    /// The last part of the path of a value starting now in this frame, if one may.
    fn next_part(&mut self) -> Option<Part> {
        let part = if let Some(key) = self.pending_key.take() {
            Some(key)
        } else if self.expect_element {
            Some(Part::Index(self.index))
        } else {
            None
        };
        self.expect_element = false;
        part
    }
}

/// The scan's state. Each step takes the index of a char that starts a token.
struct Scanner {
    lexer: Lexer,
    /// Where the last recorded value started.
    cursor: Cursor,
    stack: Vec<Frame>,
    /// Where a struct or enum name began, when its `(` comes next.
    name_start: Option<usize>,
    out: ValuePositions,
}

impl Scanner {
    /// Records a value starting at char `start` in the innermost frame, if one may start
    /// there; returns its id.
    fn record(&mut self, start: usize) -> Option<u32> {
        let top = self.stack.last_mut()?;
        let part = top.next_part()?;
        let parent = top.id;
        self.cursor.move_to(&self.lexer.chars, start);
        let id = u32::try_from(self.out.values.len()).ok().filter(|&id| id != TOP)?;
        let (line, column) = (self.cursor.pos.line, self.cursor.pos.column);
        let [line, column] = [line, column].map(|n| u32::try_from(n).unwrap_or(u32::MAX));
        self.out.values.push(Value { parent, part, line, column });
        Some(id)
    }

    /// `(`, `[` or `{`: a value starts (at the struct name before it, if any) and a frame
    /// opens for its contents.
    fn open(&mut self, i: usize) {
        let value_start = self.name_start.take().unwrap_or(i);
        let id = self.record(value_start).unwrap_or(TOP);
        self.stack.push(Frame { id, index: 0, expect_element: true, pending_key: None });
    }

    /// `,`: the next element may start.
    fn comma(&mut self) {
        if let Some(top) = self.stack.last_mut() {
            top.index = top.index.saturating_add(1);
            top.expect_element = true;
            top.pending_key = None;
        }
    }

    /// A word from `start` to `end`: a key before `:`, a struct or enum name before `(`,
    /// or else a value.
    fn word(&mut self, start: usize, end: usize) {
        let chars = &self.lexer.chars;
        let is_ident = chars[start].is_alphabetic() || chars[start] == '_';
        let next = self.lexer.skip_trivia(end);
        let next_c = chars.get(next).copied();
        let key = is_ident && next_c == Some(':') && chars.get(next + 1) != Some(&':');
        let name = is_ident && next_c == Some('(');
        if self.stack.is_empty() {
            return;
        }
        if key {
            let keys = &mut self.out.keys;
            let key_start = keys.len();
            keys.extend(&chars[start..end]);
            let [start, len] = [key_start, keys.len() - key_start].map(|n| u32::try_from(n).unwrap_or(u32::MAX));
            let top = self.stack.last_mut().expect("a frame is open");
            top.pending_key = Some(Part::Key { start, len });
            top.expect_element = true;
        } else if name {
            // Struct or enum name before its `(`: the `(` is the value.
            self.name_start = Some(start);
        } else {
            self.record(start);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scanner_handles_comments_and_struct_names() {
        let text = "// header\n#![enable(implicit_some)]\nLookSettings( /* c ( */\n  tonemap: ToneMapSettings(\n    exposure_ev: \"(\" , filmic_white_point: 3,\n  ),\n  grading: ( lift: (1, 2, 3) ),\n)";
        let pos = value_positions(text);
        let get = |p: &str| find_position(&pos, p).unwrap();
        assert_eq!(get("tonemap"), TextPos { line: 4, column: 12 });
        assert_eq!(get("tonemap.exposure_ev"), TextPos { line: 5, column: 18 });
        assert_eq!(get("tonemap.filmic_white_point"), TextPos { line: 5, column: 44 });
        assert_eq!(get("grading.lift[2]"), TextPos { line: 7, column: 27 });
        // Unknown leaf falls back to its section.
        assert_eq!(get("tonemap.nothing"), TextPos { line: 4, column: 12 });
        assert!(pos.contains("grading.lift[0]") && pos.contains("tonemap"));
        assert!(!pos.contains("grading.lift[3]") && !pos.contains("lift") && !pos.contains("tonemap."));
        assert_eq!(find_position(&pos, "nothing.at_all"), None);
    }

    #[test]
    fn elements_of_the_top_and_of_unnamed_values_are_named_from_the_top() {
        let pos = value_positions("[1, (a: 2)]");
        assert_eq!(find_position(&pos, "[1].a"), Some(TextPos { line: 1, column: 9 }));
        assert_eq!(find_position(&pos, "[0]"), Some(TextPos { line: 1, column: 2 }));
        // A second value with no comma before it has no path; its contents are named
        // from the top.
        let pos = value_positions("(a: 1 (b: 2))");
        assert_eq!(find_position(&pos, "b"), Some(TextPos { line: 1, column: 11 }));
    }

    #[test]
    fn nesting_counts_brackets_outside_strings_and_comments() {
        assert_eq!(nesting_depth("(a: [(1, 2)], b: {\"k\": 3})", MAX_NESTING), Ok(3));
        let quoted = "(a: \"((((\", b: r#\"[[[[\"#, c: '(', /* ((( /* ((( */ */ // [[[[\n d: 1)";
        assert_eq!(nesting_depth(quoted, 1), Ok(1));
        assert_eq!(nesting_depth("]]]) ((", 2), Ok(2));
        let exactly = format!("{}{}", "[".repeat(MAX_NESTING), "]".repeat(MAX_NESTING));
        assert_eq!(nesting_depth(&exactly, MAX_NESTING), Ok(MAX_NESTING));
        let deeper = format!("\n  {}", "[".repeat(MAX_NESTING + 1));
        assert_eq!(nesting_depth(&deeper, MAX_NESTING), Err(TextPos { line: 2, column: MAX_NESTING + 3 }));
        let err = check_nesting(&"({[".repeat(100), "d.look.ron", "a look file", 3).unwrap_err();
        assert_eq!(err.to_string(), "d.look.ron:1:129: nesting deeper than 128 levels; a look file needs at most 3");
    }

    #[test]
    fn a_deep_scan_keeps_one_small_entry_per_value() {
        let text = "[".repeat(100_000);
        let pos = value_positions(&text);
        assert_eq!(pos.values.len(), 99_999);
        assert_eq!(find_position(&pos, "[0][0][0]"), Some(TextPos { line: 1, column: 4 }));
        let long_key = format!("(k{}: [{}])", "k".repeat(10_000), "0,".repeat(10_000));
        let pos = value_positions(&long_key);
        assert_eq!(pos.values.len(), 10_001);
    }
}
