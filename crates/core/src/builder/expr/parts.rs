//! The inline parts of some expressions: a field of a record core declares, and the letters of
//! a swizzle. Stored by value, so that building one allocates no string.

use std::rc::Rc;

/// The parts of a [`super::Kind::Member`]: `record.field`.
#[derive(Debug, Clone)]
pub(crate) struct Member {
    pub record: &'static str,
    pub field: FieldName,
}

/// The parts of a [`super::Kind::Element`]: `array[index].member`, `array` a path core
/// declares (`frame.lights`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Element {
    pub array: &'static str,
    pub index: u8,
    pub member: &'static str,
}

/// A field's name: declared in Rust, or handed out by [`crate::builder::names::Names`].
#[derive(Debug, Clone)]
pub(crate) enum FieldName {
    Static(&'static str),
    Shared(Rc<str>),
}

impl FieldName {
    pub fn as_str(&self) -> &str {
        match self {
            FieldName::Static(s) => s,
            FieldName::Shared(s) => s,
        }
    }
}

/// The 1 to 4 components of a swizzle (`xyzw` or `rgba` letters), stored inline.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Components {
    letters: [u8; 4],
    len: u8,
}

impl Components {
    /// `None` unless `s` is 1 to 4 ASCII letters.
    pub fn new(s: &str) -> Option<Components> {
        let bytes = s.as_bytes();
        if bytes.is_empty() || bytes.len() > 4 || !bytes.iter().all(u8::is_ascii_lowercase) {
            return None;
        }
        let mut letters = [0u8; 4];
        letters[..bytes.len()].copy_from_slice(bytes);
        Some(Components {
            letters,
            len: bytes.len() as u8,
        })
    }
    pub fn as_str(&self) -> &str {
        std::str::from_utf8(&self.letters[..usize::from(self.len)]).expect("ASCII letters")
    }
}
