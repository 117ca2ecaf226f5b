//! `Deserialize` for the values a material writes in several shapes ([`Floats`], [`InputRef`]),
//! chosen by the shape the parser reports. serde's `untagged` derive buffered every such value
//! and tried each variant in turn, formatting an error message for each variant that failed
//! (three per input of every node); this reads each value once. What it accepts, and the
//! variant it picks, are those of the untagged order it replaces: `("node", "port")` is a
//! port, `"node"` a node or builtin, numbers and lists of numbers a constant.

use super::{Floats, InputRef};
use serde::de::{self, Deserialize, Deserializer, SeqAccess, Visitor};
use std::fmt;

/// What a bad input says (the loader shows it with the input's line and column).
const NOT_AN_INPUT: &str = "expected an input: \"node\", (\"node\", \"port\"), \
                              \"@builtin\", a number or a list of numbers";
/// What a bad constant or parameter value says.
const NOT_FLOATS: &str = "expected a number or a list of numbers";

/// Implements the scalar visits every shape-chosen value shares: numbers become `$number`,
/// every other shape the visitor does not name fails with `$message`.
macro_rules! numbers_and_refusals {
    ($number:expr, $message:expr) => {
        fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
            Ok($number(v as f32))
        }
        fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
            Ok($number(v as f32))
        }
        fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
            Ok($number(v as f32))
        }
        fn visit_bool<E: de::Error>(self, _: bool) -> Result<Self::Value, E> {
            Err(E::custom($message))
        }
        fn visit_unit<E: de::Error>(self) -> Result<Self::Value, E> {
            Err(E::custom($message))
        }
        fn visit_none<E: de::Error>(self) -> Result<Self::Value, E> {
            Err(E::custom($message))
        }
        fn visit_some<D: Deserializer<'de>>(self, _: D) -> Result<Self::Value, D::Error> {
            Err(de::Error::custom($message))
        }
        fn visit_newtype_struct<D: Deserializer<'de>>(self, _: D) -> Result<Self::Value, D::Error> {
            Err(de::Error::custom($message))
        }
        fn visit_map<A: de::MapAccess<'de>>(self, _: A) -> Result<Self::Value, A::Error> {
            Err(de::Error::custom($message))
        }
        fn visit_enum<A: de::EnumAccess<'de>>(self, _: A) -> Result<Self::Value, A::Error> {
            Err(de::Error::custom($message))
        }
        fn visit_bytes<E: de::Error>(self, _: &[u8]) -> Result<Self::Value, E> {
            Err(E::custom($message))
        }
    };
}

struct FloatsVisitor;

impl<'de> Visitor<'de> for FloatsVisitor {
    type Value = Floats;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(NOT_FLOATS)
    }
    numbers_and_refusals!(Floats::One, NOT_FLOATS);
    fn visit_str<E: de::Error>(self, _: &str) -> Result<Self::Value, E> {
        Err(E::custom(NOT_FLOATS))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut items = Vec::with_capacity(seq.size_hint().unwrap_or(4));
        while let Some(item) = seq.next_element::<Floats>()? {
            items.push(item);
        }
        Ok(Floats::Many(items))
    }
}

impl<'de> Deserialize<'de> for Floats {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(FloatsVisitor)
    }
}

/// An item of a parenthesized or bracketed input: a name (of a port's node and port) or a
/// number (of a constant).
enum Item {
    Name(String),
    Number(Floats),
}

struct ItemVisitor;

impl<'de> Visitor<'de> for ItemVisitor {
    type Value = Item;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(NOT_AN_INPUT)
    }
    numbers_and_refusals!(|x| Item::Number(Floats::One(x)), NOT_AN_INPUT);
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
        Ok(Item::Name(v.to_string()))
    }
    fn visit_string<E: de::Error>(self, v: String) -> Result<Self::Value, E> {
        Ok(Item::Name(v))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Self::Value, A::Error> {
        FloatsVisitor.visit_seq(seq).map(Item::Number)
    }
}

impl<'de> Deserialize<'de> for Item {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(ItemVisitor)
    }
}

struct InputRefVisitor;

impl<'de> Visitor<'de> for InputRefVisitor {
    type Value = InputRef;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(NOT_AN_INPUT)
    }
    numbers_and_refusals!(|x| InputRef::Value(Floats::One(x)), NOT_AN_INPUT);
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
        Ok(InputRef::Node(v.to_string()))
    }
    fn visit_string<E: de::Error>(self, v: String) -> Result<Self::Value, E> {
        Ok(InputRef::Node(v))
    }
    /// Two names are a port; numbers (or nested lists of them) a constant; an empty list the
    /// empty constant, as before.
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut names = Vec::new();
        let mut numbers = Vec::new();
        while let Some(item) = seq.next_element::<Item>()? {
            match item {
                Item::Name(n) => names.push(n),
                Item::Number(f) => numbers.push(f),
            }
        }
        match (names.len(), numbers.is_empty()) {
            (0, _) => Ok(InputRef::Value(Floats::Many(numbers))),
            (2, true) => {
                let port = names.pop().unwrap_or_default();
                let node = names.pop().unwrap_or_default();
                Ok(InputRef::Port(node, port))
            }
            _ => Err(de::Error::custom(NOT_AN_INPUT)),
        }
    }
}

impl<'de> Deserialize<'de> for InputRef {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(InputRefVisitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(text: &str) -> Result<InputRef, ron::error::SpannedError> {
        ron::from_str(text)
    }

    #[test]
    fn each_shape_reads_as_the_untagged_order_chose() {
        assert_eq!(input("\"a\"").unwrap(), InputRef::Node("a".into()));
        assert_eq!(input("\"@uv0\"").unwrap(), InputRef::Node("@uv0".into()));
        assert_eq!(
            input("(\"a\", \"rgb\")").unwrap(),
            InputRef::Port("a".into(), "rgb".into())
        );
        assert_eq!(input("0.5").unwrap(), InputRef::Value(Floats::One(0.5)));
        assert_eq!(input("2").unwrap(), InputRef::Value(Floats::One(2.0)));
        assert_eq!(
            input("[1, 0.5, -2]").unwrap(),
            InputRef::Value(Floats::Many(vec![
                Floats::One(1.0),
                Floats::One(0.5),
                Floats::One(-2.0)
            ]))
        );
        assert_eq!(
            input("[[1, 0], [0, 1]]").unwrap(),
            InputRef::Value(Floats::Many(vec![
                Floats::Many(vec![Floats::One(1.0), Floats::One(0.0)]),
                Floats::Many(vec![Floats::One(0.0), Floats::One(1.0)]),
            ]))
        );
        assert_eq!(input("[]").unwrap(), InputRef::Value(Floats::Many(vec![])));
    }

    #[test]
    fn other_shapes_say_what_an_input_is() {
        for text in [
            "true",
            "(\"a\")",
            "(\"a\", \"b\", \"c\")",
            "(\"a\", 1)",
            "{\"a\": 1}",
            "()",
        ] {
            let e = input(text).expect_err(text);
            assert_eq!(e.code.to_string(), NOT_AN_INPUT, "{text}");
        }
        let e = ron::from_str::<Floats>("\"a\"").unwrap_err();
        assert_eq!(e.code.to_string(), NOT_FLOATS);
        let e = ron::from_str::<Floats>("[1, true]").unwrap_err();
        assert_eq!(e.code.to_string(), NOT_FLOATS);
    }
}
