//! A strict subset of RON, read in one pass; any text outside it is read again by `ron`.
//!
//! `ron` 0.12 spends about 200 instructions per byte of a material file (a quarter of compiling
//! a 100,000-node chain), most of it in its whitespace and comment skipping and its
//! struct-or-tuple lookahead. Material files written by hand or by a node editor use a small
//! part of RON: named and unnamed structs, maps with string keys, lists, tuples, plain strings,
//! decimal numbers, `true` / `false`, `//` comments. This deserializer reads exactly that part
//! and gives up ([`Outside`]) on everything else: escapes, raw strings, block comments, `Some`
//! and `None`, hexadecimal or `_`-separated numbers, `inf` and `NaN`, unicode whitespace,
//! `#![enable(..)]`, non-ASCII identifiers, and any value the schema's visitors refuse.
//!
//! Giving up costs a second reading by `ron`, which then reports the error with its line and
//! column, so the messages a person sees are `ron`'s (and the loader's) as before. What this
//! reader accepts it reads as `ron` does with the material options (`IMPLICIT_SOME`): the same
//! visitor calls with the same values (a number with a `.` or an exponent as `f64`, which `ron`
//! also parses as `f64` before narrowing; integers as `u64` or `i64`). The tests check that
//! every file and snippet it accepts gives `ron`'s value, and that what `ron` refuses it
//! refuses.

use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use std::fmt;

/// The text leaves the subset, or the schema refused a value: read it again with `ron`.
#[derive(Debug)]
pub(crate) struct Outside;

impl fmt::Display for Outside {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("outside the strict RON subset")
    }
}

impl std::error::Error for Outside {}

impl de::Error for Outside {
    // The message is dropped unformatted: `ron` rebuilds it with its position.
    fn custom<T: fmt::Display>(_: T) -> Self {
        Outside
    }
}

type Result<T> = std::result::Result<T, Outside>;

/// `T` read from `text` when the whole text lies in the subset and the schema accepts it;
/// `None` means "ask `ron`". Brackets nested deeper than `max_depth` give up too, so a hostile
/// file cannot exhaust the stack here.
pub(crate) fn from_str<'de, T: de::Deserialize<'de>>(
    text: &'de str,
    max_depth: usize,
) -> Option<T> {
    let mut reader = Reader {
        text,
        at: 0,
        depth: 0,
        max_depth,
    };
    let value = T::deserialize(&mut reader).ok()?;
    reader.trivia().ok()?;
    (reader.at == text.len()).then_some(value)
}

struct Reader<'de> {
    text: &'de str,
    at: usize,
    depth: usize,
    max_depth: usize,
}

/// A number as `ron` hands it to a visitor.
enum Number {
    Unsigned(u64),
    Signed(i64),
    Float(f64),
}

fn is_ident_start(b: u8) -> bool {
    b.is_ascii_alphabetic() || b == b'_'
}

fn is_ident_continue(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

impl<'de> Reader<'de> {
    fn peek(&self) -> Option<u8> {
        self.text.as_bytes().get(self.at).copied()
    }

    /// Skips ASCII whitespace and `//` comments.
    fn trivia(&mut self) -> Result<()> {
        let bytes = self.text.as_bytes();
        while let Some(&b) = bytes.get(self.at) {
            match b {
                b' ' | b'\t' | b'\n' | b'\r' => self.at += 1,
                b'/' if bytes.get(self.at + 1) == Some(&b'/') => {
                    let line = bytes[self.at..].iter().position(|&b| b == b'\n');
                    self.at = line.map_or(bytes.len(), |end| self.at + end + 1);
                }
                _ if b.is_ascii() && b != b'/' => return Ok(()),
                // A block comment, unicode whitespace, or any other non-ASCII byte.
                _ => return Err(Outside),
            }
        }
        Ok(())
    }

    fn expect(&mut self, b: u8) -> Result<()> {
        self.trivia()?;
        if self.peek() == Some(b) {
            self.at += 1;
            Ok(())
        } else {
            Err(Outside)
        }
    }

    /// An ASCII identifier, not the start of a raw string or raw identifier (`r"`, `r#`).
    fn ident(&mut self) -> Result<&'de str> {
        self.trivia()?;
        let bytes = self.text.as_bytes();
        let start = self.at;
        if !bytes.get(start).is_some_and(|&b| is_ident_start(b)) {
            return Err(Outside);
        }
        let len = bytes[start..]
            .iter()
            .position(|&b| !is_ident_continue(b))
            .unwrap_or(bytes.len() - start);
        let end = start + len;
        if bytes
            .get(end)
            .is_some_and(|&b| !b.is_ascii() || b == b'"' || b == b'#')
        {
            return Err(Outside);
        }
        self.at = end;
        Ok(&self.text[start..end])
    }

    /// A string without escapes or control characters, borrowed from the text.
    fn string(&mut self) -> Result<&'de str> {
        self.expect(b'"')?;
        let bytes = self.text.as_bytes();
        let body = self.at;
        let len = bytes[body..]
            .iter()
            .position(|&b| b == b'"' || b == b'\\' || b < 0x20)
            .ok_or(Outside)?;
        if bytes[body + len] != b'"' {
            return Err(Outside);
        }
        self.at = body + len + 1;
        Ok(&self.text[body..body + len])
    }

    /// `-? digits (. digits?)? ([eE] [+-]? digits)?` or `-? . digits ...`, followed by
    /// neither an identifier character (a suffix such as `f32`) nor a `.` (a range).
    fn number(&mut self) -> Result<Number> {
        self.trivia()?;
        let bytes = self.text.as_bytes();
        let start = self.at;
        let mut i = start;
        let digits = |i: &mut usize| {
            let from = *i;
            while bytes.get(*i).is_some_and(u8::is_ascii_digit) {
                *i += 1;
            }
            *i - from
        };
        let negative = bytes.get(i) == Some(&b'-');
        if negative {
            i += 1;
        }
        let whole = digits(&mut i);
        let mut float = false;
        if bytes.get(i) == Some(&b'.') {
            if bytes.get(i + 1) == Some(&b'.') {
                return Err(Outside);
            }
            i += 1;
            float = true;
            if whole + digits(&mut i) == 0 {
                return Err(Outside);
            }
        } else if whole == 0 {
            return Err(Outside);
        }
        if matches!(bytes.get(i), Some(b'e' | b'E')) {
            i += 1;
            if matches!(bytes.get(i), Some(b'+' | b'-')) {
                i += 1;
            }
            if digits(&mut i) == 0 {
                return Err(Outside);
            }
            float = true;
        }
        if bytes
            .get(i)
            .is_some_and(|&b| is_ident_continue(b) || b == b'.' || !b.is_ascii())
        {
            return Err(Outside);
        }
        let literal = &self.text[start..i];
        self.at = i;
        // Integers past 15 digits might round differently through `u64` and `f64`: `ron`'s.
        if float {
            literal.parse().map(Number::Float).map_err(|_| Outside)
        } else if whole > 15 {
            Err(Outside)
        } else if negative {
            literal.parse().map(Number::Signed).map_err(|_| Outside)
        } else {
            literal.parse().map(Number::Unsigned).map_err(|_| Outside)
        }
    }

    /// Runs `f` one bracket deeper.
    fn nested<T>(&mut self, f: impl FnOnce(&mut Self) -> Result<T>) -> Result<T> {
        if self.depth >= self.max_depth {
            return Err(Outside);
        }
        self.depth += 1;
        let value = f(self);
        self.depth -= 1;
        value
    }

    /// The items between `open` and `close`, handed to `visitor`.
    fn seq<V: Visitor<'de>>(&mut self, open: u8, close: u8, visitor: V) -> Result<V::Value> {
        self.expect(open)?;
        self.nested(|reader| {
            let value = visitor.visit_seq(Items {
                reader: &mut *reader,
                close,
                first: true,
            })?;
            reader.expect(close)?;
            Ok(value)
        })
    }

    /// `( field: value, ... )` or `{ key: value, ... }`, handed to `visitor`.
    fn entries<V: Visitor<'de>>(
        &mut self,
        open: u8,
        close: u8,
        field_keys: bool,
        visitor: V,
    ) -> Result<V::Value> {
        self.expect(open)?;
        self.nested(|reader| {
            let value = visitor.visit_map(Entries {
                reader: &mut *reader,
                close,
                first: true,
                field_keys,
            })?;
            reader.expect(close)?;
            Ok(value)
        })
    }

    /// Whether the text at `(` opens a named-field struct (`(ident:`), which `ron` reads as
    /// a map where a tuple was asked for.
    fn parens_hold_fields(&self) -> bool {
        let mut probe = Reader {
            text: self.text,
            at: self.at + 1,
            depth: 0,
            max_depth: 0,
        };
        probe.ident().is_ok() && probe.expect(b':').is_ok()
    }
}

/// Before each item after the first, a comma; after the last, an optional trailing comma.
/// `Ok(false)` at the closing bracket.
fn more(reader: &mut Reader, close: u8, first: &mut bool) -> Result<bool> {
    reader.trivia()?;
    if reader.peek() == Some(close) {
        return Ok(false);
    }
    if !*first {
        reader.expect(b',')?;
        reader.trivia()?;
        if reader.peek() == Some(close) {
            return Ok(false);
        }
    }
    *first = false;
    Ok(true)
}

struct Items<'r, 'de> {
    reader: &'r mut Reader<'de>,
    close: u8,
    first: bool,
}

impl<'de> SeqAccess<'de> for Items<'_, 'de> {
    type Error = Outside;
    fn next_element_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Result<Option<T::Value>> {
        if !more(self.reader, self.close, &mut self.first)? {
            return Ok(None);
        }
        seed.deserialize(&mut *self.reader).map(Some)
    }
}

struct Entries<'r, 'de> {
    reader: &'r mut Reader<'de>,
    close: u8,
    first: bool,
    /// Struct fields are identifiers; map keys are values.
    field_keys: bool,
}

impl<'de> MapAccess<'de> for Entries<'_, 'de> {
    type Error = Outside;
    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>> {
        if !more(self.reader, self.close, &mut self.first)? {
            return Ok(None);
        }
        if self.field_keys {
            let field = self.reader.ident()?;
            seed.deserialize(de::value::BorrowedStrDeserializer::new(field))
                .map(Some)
        } else {
            seed.deserialize(&mut *self.reader).map(Some)
        }
    }
    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value> {
        self.reader.expect(b':')?;
        seed.deserialize(&mut *self.reader)
    }
}

impl<'de> Deserializer<'de> for &mut Reader<'de> {
    type Error = Outside;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        self.trivia()?;
        match self.peek().ok_or(Outside)? {
            b'"' => visitor.visit_borrowed_str(self.string()?),
            b'[' => self.seq(b'[', b']', visitor),
            b'{' => self.entries(b'{', b'}', false, visitor),
            // `()` is `ron`'s unit and `(a: ..)` its struct; anything else a tuple.
            b'(' if self.text.as_bytes().get(self.at + 1) == Some(&b')') => Err(Outside),
            b'(' if self.parens_hold_fields() => Err(Outside),
            b'(' => self.seq(b'(', b')', visitor),
            b'0'..=b'9' | b'-' | b'.' => match self.number()? {
                Number::Unsigned(v) => visitor.visit_u64(v),
                Number::Signed(v) => visitor.visit_i64(v),
                Number::Float(v) => visitor.visit_f64(v),
            },
            _ => self.deserialize_bool(visitor),
        }
    }

    fn deserialize_bool<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        match self.ident()? {
            "true" => visitor.visit_bool(true),
            "false" => visitor.visit_bool(false),
            _ => Err(Outside),
        }
    }

    fn deserialize_str<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        visitor.visit_borrowed_str(self.string()?)
    }

    fn deserialize_string<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        self.deserialize_str(visitor)
    }

    fn deserialize_identifier<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        visitor.visit_borrowed_str(self.ident()?)
    }

    /// `IMPLICIT_SOME`: a value is `Some(value)`. Written-out `Some(..)` and `None` are `ron`'s.
    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        self.trivia()?;
        let bytes = &self.text.as_bytes()[self.at..];
        let spelled = |word: &[u8]| {
            bytes.starts_with(word) && !bytes.get(word.len()).is_some_and(|&b| is_ident_continue(b))
        };
        if spelled(b"Some") || spelled(b"None") {
            return Err(Outside);
        }
        visitor.visit_some(self)
    }

    fn deserialize_seq<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        self.seq(b'[', b']', visitor)
    }

    fn deserialize_tuple<V: Visitor<'de>>(self, _len: usize, visitor: V) -> Result<V::Value> {
        self.trivia()?;
        if self.peek() != Some(b'(') || self.parens_hold_fields() {
            return Err(Outside);
        }
        self.seq(b'(', b')', visitor)
    }

    fn deserialize_map<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        self.entries(b'{', b'}', false, visitor)
    }

    /// `Name( field: value, ... )`, the name optional but, when written, the struct's own.
    fn deserialize_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        _fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value> {
        self.trivia()?;
        if self.peek().is_some_and(is_ident_start) && self.ident()? != name {
            return Err(Outside);
        }
        self.entries(b'(', b')', true, visitor)
    }

    fn deserialize_f32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        match self.number()? {
            Number::Unsigned(v) => visitor.visit_u64(v),
            Number::Signed(v) => visitor.visit_i64(v),
            Number::Float(v) => visitor.visit_f64(v),
        }
    }

    fn deserialize_f64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        self.deserialize_f32(visitor)
    }

    fn deserialize_ignored_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value> {
        Err(Outside)
    }

    // Integers do not occur in material files; a number read for one is checked by serde's
    // own visitor.
    serde::forward_to_deserialize_any! {
        i8 i16 i32 i64 i128 u8 u16 u32 u64 u128
    }

    // The rest of serde's data model is `ron`'s to read, with its own rules for units,
    // newtypes and enums.
    fn deserialize_unit<V: Visitor<'de>>(self, _: V) -> Result<V::Value> {
        Err(Outside)
    }
    fn deserialize_unit_struct<V: Visitor<'de>>(self, _: &'static str, _: V) -> Result<V::Value> {
        Err(Outside)
    }
    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        _: V,
    ) -> Result<V::Value> {
        Err(Outside)
    }
    fn deserialize_tuple_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        _: usize,
        _: V,
    ) -> Result<V::Value> {
        Err(Outside)
    }
    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _: &'static str,
        _: &'static [&'static str],
        _: V,
    ) -> Result<V::Value> {
        Err(Outside)
    }
    fn deserialize_char<V: Visitor<'de>>(self, _: V) -> Result<V::Value> {
        Err(Outside)
    }
    fn deserialize_bytes<V: Visitor<'de>>(self, _: V) -> Result<V::Value> {
        Err(Outside)
    }
    fn deserialize_byte_buf<V: Visitor<'de>>(self, _: V) -> Result<V::Value> {
        Err(Outside)
    }
}

#[cfg(test)]
#[path = "strict_ron_tests.rs"]
mod tests;
