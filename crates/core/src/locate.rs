//! Source positions inside a RON file (materials and scenes). serde gives values without positions, so after
//! `ron` has accepted the file, this small scanner walks the same text and records where every
//! struct field, map entry and list item starts; errors ask it for a path such as
//! `nodes / "wall" / inputs / "uv"`.

use rustc_hash::FxHashMap;
use std::borrow::Cow;
use std::sync::OnceLock;

/// A 1-based line and column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Pos {
    pub line: usize,
    pub column: usize,
}

/// Positions of a value and of its children (struct fields, map keys, list indices). Keys
/// borrow the scanned text unless they hold an escape, so a 100,000-node file allocates no
/// string per key.
#[derive(Debug, Clone, Default)]
pub struct SpanTree<'a> {
    pub pos: Pos,
    pub children: Vec<(Cow<'a, str>, SpanTree<'a>)>,
    /// First child of each key, kept only once a value has more than [`INDEX_ABOVE`] children:
    /// lookups stay O(1) in maps of 100,000 nodes, while the many small values (a node's
    /// fields, its options, a constant's components) allocate no table.
    index: FxHashMap<Cow<'a, str>, usize>,
}

/// Values with up to this many children are searched in order instead of through an index.
const INDEX_ABOVE: usize = 16;

/// List items are keyed by their index as text; the first [`NAMED_INDICES`] share one table.
const NAMED_INDICES: usize = 64;

fn index_key(i: usize) -> Cow<'static, str> {
    static NAMES: OnceLock<Vec<String>> = OnceLock::new();
    let names = NAMES.get_or_init(|| (0..NAMED_INDICES).map(|i| i.to_string()).collect());
    match names.get(i) {
        Some(name) => Cow::Borrowed(name.as_str()),
        None => Cow::Owned(i.to_string()),
    }
}

impl<'a> SpanTree<'a> {
    pub fn child(&self, key: &str) -> Option<&SpanTree<'a>> {
        if self.children.len() <= INDEX_ABOVE {
            return self.children.iter().find(|(k, _)| k == key).map(|(_, t)| t);
        }
        self.index.get(key).map(|&i| &self.children[i].1)
    }
    fn push(&mut self, key: Cow<'a, str>, tree: SpanTree<'a>) {
        self.children.push((key, tree));
        let len = self.children.len();
        if len == INDEX_ABOVE + 1 {
            for (i, (k, _)) in self.children.iter().enumerate() {
                self.index.entry(k.clone()).or_insert(i);
            }
        } else if len > INDEX_ABOVE + 1 {
            let key = &self.children[len - 1].0;
            if !self.index.contains_key(key.as_ref()) {
                self.index.insert(key.clone(), len - 1);
            }
        }
    }
    /// The first map key or struct field (at any depth) longer than `max` characters.
    pub fn long_key(&self, max: usize) -> Option<(Pos, usize)> {
        for (key, child) in &self.children {
            // A key has at most as many characters as bytes: most need no count.
            if key.len() > max {
                let len = key.chars().count();
                if len > max {
                    return Some((child.pos, len));
                }
            }
            if let Some(found) = child.long_key(max) {
                return Some(found);
            }
        }
        None
    }
    /// All children under `key` (map keys may repeat: duplicates are what we report).
    pub fn children_named<'s>(
        &'s self,
        key: &'s str,
    ) -> impl Iterator<Item = &'s SpanTree<'a>> + 's {
        self.children
            .iter()
            .filter(move |(k, _)| k == key)
            .map(|(_, t)| t)
    }
    /// The value at the end of the longest existing prefix of `path`.
    pub fn deepest(&self, path: &[&str]) -> &SpanTree<'a> {
        let mut here = self;
        for key in path {
            match here.child(key) {
                Some(next) => here = next,
                None => break,
            }
        }
        here
    }
    /// The value at `path` itself, if every key of it exists.
    pub fn get(&self, path: &[&str]) -> Option<&SpanTree<'a>> {
        path.iter().try_fold(self, |t, k| t.child(k))
    }
    /// The position at the end of the longest existing prefix of `path`.
    pub fn find(&self, path: &[&str]) -> Pos {
        self.deepest(path).pos
    }
}

/// Walks the text by byte offset (always on a character boundary); columns count characters.
struct Scanner<'a> {
    text: &'a str,
    at: usize,
    line: usize,
    column: usize,
}

/// Scans `text`; on malformed input (which `ron` has already rejected) it returns what it saw.
pub fn scan(text: &str) -> SpanTree<'_> {
    let mut s = Scanner::new(text);
    s.skip_trivia();
    s.value(0)
}

const MAX_DEPTH: usize = 256;

/// The position of the first bracket that opens more than `max` levels deep, if any (strings
/// and comments skipped). Run before `ron`, whose recursive descent would otherwise go as deep
/// as the file does.
pub fn too_deep(text: &str, max: usize) -> Option<Pos> {
    let mut s = Scanner::new(text);
    let mut depth = 0usize;
    loop {
        s.skip_trivia();
        match s.peek() {
            None => return None,
            _ if s.is_string_start() => {
                s.string();
            }
            Some('(' | '[' | '{') => {
                depth += 1;
                if depth > max {
                    return Some(s.pos());
                }
                s.bump();
            }
            Some(')' | ']' | '}') => {
                depth = depth.saturating_sub(1);
                s.bump();
            }
            Some(_) => {
                s.bump();
            }
        }
    }
}

/// The start of the first ordinary (not raw) string before `before` that runs over a line
/// break. No value of a material holds a line break, so such a string is one whose closing
/// quote is missing: `ron` reads on to the next quote and fails somewhere after it, and this is
/// where the mistake is.
pub fn string_spanning_lines(text: &str, before: Pos) -> Option<Pos> {
    let mut s = Scanner::new(text);
    loop {
        s.skip_trivia();
        let start = s.pos();
        if (start.line, start.column) >= (before.line, before.column) {
            return None;
        }
        match s.peek() {
            None => return None,
            Some('"') => {
                s.string();
                if s.line > start.line {
                    return Some(start);
                }
            }
            _ if s.is_string_start() => {
                s.string();
            }
            Some(_) => {
                s.bump();
            }
        }
    }
}

impl<'a> Scanner<'a> {
    fn new(text: &'a str) -> Self {
        Scanner {
            text,
            at: 0,
            line: 1,
            column: 1,
        }
    }
    fn byte(&self, k: usize) -> Option<u8> {
        self.text.as_bytes().get(self.at + k).copied()
    }
    fn peek(&self) -> Option<char> {
        match self.byte(0) {
            Some(b) if b.is_ascii() => Some(b as char),
            Some(_) => self.text[self.at..].chars().next(),
            None => None,
        }
    }
    fn peek_at(&self, k: usize) -> Option<char> {
        let ahead = &self.text.as_bytes()[self.at..];
        match ahead.get(..=k) {
            Some(run) if run.is_ascii() => Some(run[k] as char),
            _ => self.text[self.at..].chars().nth(k),
        }
    }
    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.at += c.len_utf8();
        if c == '\n' {
            self.line += 1;
            self.column = 1;
        } else {
            self.column += 1;
        }
        Some(c)
    }
    /// Moves over `text[self.at..end]`, which holds no line break.
    fn advance_on_line(&mut self, end: usize) {
        let run = &self.text.as_bytes()[self.at..end];
        // Characters, not bytes: UTF-8 continuation bytes start with 0b10.
        self.column += run.iter().filter(|&&b| b & 0xC0 != 0x80).count();
        self.at = end;
    }
    fn pos(&self) -> Pos {
        Pos {
            line: self.line,
            column: self.column,
        }
    }
    fn skip_trivia(&mut self) {
        loop {
            match self.byte(0) {
                // The ASCII characters `char::is_whitespace` accepts.
                Some(b' ' | b'\t' | b'\r' | 0x0b | 0x0c) => {
                    self.at += 1;
                    self.column += 1;
                }
                Some(b'\n') => {
                    self.at += 1;
                    self.line += 1;
                    self.column = 1;
                }
                Some(b'/') if self.byte(1) == Some(b'/') => {
                    let rest = &self.text.as_bytes()[self.at..];
                    let end = rest
                        .iter()
                        .position(|&b| b == b'\n')
                        .map_or(self.text.len(), |i| self.at + i);
                    self.advance_on_line(end);
                }
                Some(b'/') if self.byte(1) == Some(b'*') => {
                    self.bump();
                    self.bump();
                    let mut depth = 1;
                    while depth > 0 {
                        match (self.bump(), self.peek()) {
                            (None, _) => return,
                            (Some('*'), Some('/')) => {
                                self.bump();
                                depth -= 1;
                            }
                            (Some('/'), Some('*')) => {
                                self.bump();
                                depth += 1;
                            }
                            _ => {}
                        }
                    }
                }
                Some(b) if !b.is_ascii() => match self.peek() {
                    Some(c) if c.is_whitespace() => {
                        self.bump();
                    }
                    _ => return,
                },
                _ => return,
            }
        }
    }
    /// A string's contents: borrowed from the text when it holds no escape (the common case),
    /// unescaped otherwise.
    fn string(&mut self) -> Cow<'a, str> {
        if self.peek() == Some('"') {
            let body = self.at + 1;
            let bytes = &self.text.as_bytes()[body..];
            match bytes
                .iter()
                .position(|&b| matches!(b, b'"' | b'\\' | b'\n'))
            {
                Some(i) if bytes[i] == b'"' => {
                    self.advance_on_line(body + i + 1);
                    return Cow::Borrowed(&self.text[body..body + i]);
                }
                _ => {}
            }
        }
        Cow::Owned(self.escaped_string())
    }
    fn escaped_string(&mut self) -> String {
        let mut out = String::new();
        if self.peek() == Some('r') {
            self.bump();
            let mut hashes = 0;
            while self.peek() == Some('#') {
                self.bump();
                hashes += 1;
            }
            self.bump(); // opening quote
            while let Some(c) = self.bump() {
                if c == '"' && (0..hashes).all(|k| self.peek_at(k) == Some('#')) {
                    for _ in 0..hashes {
                        self.bump();
                    }
                    break;
                }
                out.push(c);
            }
            return out;
        }
        self.bump(); // opening quote
        while let Some(c) = self.bump() {
            match c {
                '"' => break,
                '\\' => match self.bump() {
                    Some('n') => out.push('\n'),
                    Some('t') => out.push('\t'),
                    Some('r') => out.push('\r'),
                    Some('0') => out.push('\0'),
                    Some('u') => {
                        let mut hex = String::new();
                        if self.peek() == Some('{') {
                            self.bump();
                            while let Some(h) = self.bump() {
                                if h == '}' {
                                    break;
                                }
                                hex.push(h);
                            }
                        }
                        if let Some(ch) =
                            u32::from_str_radix(&hex, 16).ok().and_then(char::from_u32)
                        {
                            out.push(ch);
                        }
                    }
                    Some(other) => out.push(other),
                    None => break,
                },
                other => out.push(other),
            }
        }
        out
    }
    fn is_string_start(&self) -> bool {
        self.peek() == Some('"')
            || (self.peek() == Some('r') && matches!(self.peek_at(1), Some('"') | Some('#')))
    }
    /// Moves over the characters `accept` takes (none of them a line break).
    fn take_while(&mut self, accept: impl Fn(char) -> bool) -> &'a str {
        let start = self.at;
        let rest = &self.text[start..];
        let len = rest
            .char_indices()
            .find(|&(_, c)| !accept(c))
            .map_or(rest.len(), |(i, _)| i);
        self.advance_on_line(start + len);
        &self.text[start..start + len]
    }
    fn ident(&mut self) -> &'a str {
        self.take_while(|c| c.is_alphanumeric() || c == '_' || c == '#')
    }
    fn atom(&mut self) -> &'a str {
        self.take_while(|c| c.is_alphanumeric() || matches!(c, '_' | '.' | '-' | '+' | '#'))
    }
    fn value(&mut self, depth: usize) -> SpanTree<'a> {
        let mut tree = SpanTree {
            pos: self.pos(),
            ..Default::default()
        };
        if depth > MAX_DEPTH {
            return tree;
        }
        match self.peek() {
            _ if self.is_string_start() => {
                self.string();
            }
            Some('[') => {
                self.bump();
                let mut i = 0;
                loop {
                    self.skip_trivia();
                    if matches!(self.peek(), Some(']') | None) {
                        self.bump();
                        break;
                    }
                    let item = self.value(depth + 1);
                    tree.push(index_key(i), item);
                    i += 1;
                    self.skip_trivia();
                    if self.peek() == Some(',') {
                        self.bump();
                    }
                }
            }
            Some('{') => {
                self.bump();
                loop {
                    self.skip_trivia();
                    if matches!(self.peek(), Some('}') | None) {
                        self.bump();
                        break;
                    }
                    let key_pos = self.pos();
                    let key = if self.is_string_start() {
                        self.string()
                    } else {
                        let before = self.at;
                        self.atom();
                        if self.at == before {
                            self.bump();
                        }
                        Cow::Borrowed(&self.text[before..self.at])
                    };
                    self.skip_trivia();
                    if self.peek() == Some(':') {
                        self.bump();
                    }
                    self.skip_trivia();
                    let mut value = self.value(depth + 1);
                    value.pos = key_pos;
                    tree.push(key, value);
                    self.skip_trivia();
                    if self.peek() == Some(',') {
                        self.bump();
                    }
                }
            }
            Some('(') => self.parenthesized(&mut tree, depth),
            Some(c) if c.is_alphabetic() || c == '_' => {
                self.ident();
                self.skip_trivia();
                if self.peek() == Some('(') {
                    self.parenthesized(&mut tree, depth);
                }
            }
            Some(_) => {
                let before = self.at;
                self.atom();
                if self.at == before {
                    self.bump();
                }
            }
            None => {}
        }
        tree
    }
    /// `( field: value, ... )` or `( value, ... )`.
    fn parenthesized(&mut self, tree: &mut SpanTree<'a>, depth: usize) {
        self.bump();
        let mut i = 0;
        loop {
            self.skip_trivia();
            if matches!(self.peek(), Some(')') | None) {
                self.bump();
                break;
            }
            let start = self.pos();
            let save = (self.at, self.line, self.column);
            let name = if self.peek().is_some_and(|c| c.is_alphabetic() || c == '_') {
                let name = self.ident();
                self.skip_trivia();
                if self.peek() == Some(':') {
                    self.bump();
                    Some(name)
                } else {
                    (self.at, self.line, self.column) = save;
                    None
                }
            } else {
                None
            };
            self.skip_trivia();
            let mut value = self.value(depth + 1);
            let key = match name {
                Some(n) => {
                    value.pos = start;
                    Cow::Borrowed(n)
                }
                None => index_key(i),
            };
            i += 1;
            tree.push(key, value);
            self.skip_trivia();
            if self.peek() == Some(',') {
                self.bump();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_map_entries_and_fields() {
        let text = "Material(\n  name: \"m\", // c\n  nodes: {\n    \"a\": (kind: \"x\"),\n    /* b */ \"b\": (\n      kind: \"y\",\n      inputs: { \"uv\": (\"a\", \"out\") },\n    ),\n  },\n)";
        let t = scan(text);
        assert_eq!(t.find(&["nodes", "a"]), Pos { line: 4, column: 5 });
        assert_eq!(t.find(&["nodes", "b", "kind"]), Pos { line: 6, column: 7 });
        assert_eq!(
            t.find(&["nodes", "b", "inputs", "uv"]),
            Pos {
                line: 7,
                column: 17
            }
        );
        assert_eq!(t.find(&["name"]), Pos { line: 2, column: 3 });
    }

    #[test]
    fn columns_count_characters_not_bytes() {
        let text = "Material(\n  name: \"été\", nodes: { \"ж\": (kind: \"x\") },\n)";
        let t = scan(text);
        let at = |line, column| Pos { line, column };
        assert_eq!(t.find(&["nodes"]), at(2, 16));
        assert_eq!(t.find(&["nodes", "ж"]), at(2, 25));
        assert_eq!(t.find(&["nodes", "ж", "kind"]), at(2, 31));
        assert_eq!(too_deep("[\"é\", [[1]]]", 2), Some(at(1, 8)));
    }

    #[test]
    fn small_and_indexed_values_find_the_first_of_a_repeated_key() {
        for n in [3, INDEX_ABOVE, INDEX_ABOVE + 1, 40] {
            let mut text = String::from("{\n");
            for i in 0..n {
                text.push_str(&format!("\"k{i}\": 1,\n"));
            }
            text.push_str("\"k0\": 2,\n}");
            let t = scan(&text);
            assert_eq!(t.children.len(), n + 1);
            assert_eq!(t.child("k0").map(|c| c.pos.line), Some(2), "{n} keys");
            assert_eq!(
                t.child(&format!("k{}", n - 1)).map(|c| c.pos.line),
                Some(n + 1)
            );
            assert_eq!(t.children_named("k0").count(), 2);
            assert!(t.child("absent").is_none());
        }
    }

    #[test]
    fn malformed_text_does_not_panic() {
        for text in [
            "",
            "(",
            "{\"a\":",
            "Material(nodes: [1, 2",
            "\"unterminated",
            "r#\"x",
            "/* open",
        ] {
            let _ = scan(text);
        }
    }
}
