//! Every array of a data file is read whole: a field of fixed length (`[f64; 3]`, a 3-tuple)
//! given more items is an error, not silently cut to its length (serde's arrays take the first N
//! items and leave the rest unread; `toml` does not complain). [`Strict`] wraps a deserializer and,
//! after each sequence a value was read from, requires the sequence to be used up; sequences of
//! any length (`Vec`) always are. Nested values are wrapped too, so the rule holds at any depth.

use std::fmt;

use serde::de::{
    self, DeserializeSeed, Deserializer, EnumAccess, MapAccess, SeqAccess, VariantAccess, Visitor,
};

/// A deserializer whose sequences must be read to their end.
pub struct Strict<D>(pub D);

/// The error when items are left: what the field takes, and how many more the file gave.
fn too_long<E: de::Error>(read: usize, left: usize) -> E {
    E::custom(format!(
        "expected {read} item{}, found {} (a field of fixed length: remove the extra item{})",
        if read == 1 { "" } else { "s" },
        read + left,
        if left == 1 { "" } else { "s" }
    ))
}

macro_rules! forward {
    ($($method:ident($($arg:ident: $ty:ty),*)),* $(,)?) => {$(
        fn $method<V: Visitor<'de>>(self, $($arg: $ty,)* visitor: V) -> Result<V::Value, D::Error> {
            self.0.$method($($arg,)* Wrap(visitor))
        }
    )*};
}

impl<'de, D: Deserializer<'de>> Deserializer<'de> for Strict<D> {
    type Error = D::Error;

    forward! {
        deserialize_any(), deserialize_bool(), deserialize_i8(), deserialize_i16(), deserialize_i32(),
        deserialize_i64(), deserialize_i128(), deserialize_u8(), deserialize_u16(), deserialize_u32(),
        deserialize_u64(), deserialize_u128(), deserialize_f32(), deserialize_f64(), deserialize_char(),
        deserialize_str(), deserialize_string(), deserialize_bytes(), deserialize_byte_buf(),
        deserialize_option(), deserialize_unit(), deserialize_seq(), deserialize_map(),
        deserialize_identifier(), deserialize_ignored_any(),
        deserialize_unit_struct(name: &'static str), deserialize_newtype_struct(name: &'static str),
        deserialize_tuple(len: usize), deserialize_tuple_struct(name: &'static str, len: usize),
        deserialize_struct(name: &'static str, fields: &'static [&'static str]),
        deserialize_enum(name: &'static str, variants: &'static [&'static str]),
    }

    fn is_human_readable(&self) -> bool {
        self.0.is_human_readable()
    }
}

/// A text value (a name, a title, a path) may not hold a word that reads as a number that is not
/// finite: every program refuses an answer that prints one (`cli::print_answer`), so a title
/// "NaN test" stopped a run with "the answer is not a finite number" (issue 30, class 5).
fn plain_text<E: de::Error>(v: &str) -> Result<(), E> {
    match super::not_finite_word(v) {
        Some(word) => Err(E::custom(format!(
            "the text {v:?} holds the word `{word}`, which reads as a number that is not finite in the \
             answer (every program refuses to print one): write it another way"
        ))),
        None => Ok(()),
    }
}

/// A visitor whose sequence, map and enum accesses hand out strict deserializers.
struct Wrap<V>(V);

macro_rules! pass {
    ($($method:ident($ty:ty)),* $(,)?) => {$(
        fn $method<E: de::Error>(self, v: $ty) -> Result<V::Value, E> {
            self.0.$method(v)
        }
    )*};
}

impl<'de, V: Visitor<'de>> Visitor<'de> for Wrap<V> {
    type Value = V::Value;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.expecting(f)
    }

    pass! {
        visit_bool(bool), visit_i8(i8), visit_i16(i16), visit_i32(i32), visit_i64(i64), visit_i128(i128),
        visit_u8(u8), visit_u16(u16), visit_u32(u32), visit_u64(u64), visit_u128(u128), visit_f32(f32),
        visit_f64(f64), visit_char(char), visit_bytes(&[u8]), visit_byte_buf(Vec<u8>),
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<V::Value, E> {
        plain_text(v)?;
        self.0.visit_str(v)
    }

    fn visit_string<E: de::Error>(self, v: String) -> Result<V::Value, E> {
        plain_text(&v)?;
        self.0.visit_string(v)
    }

    fn visit_borrowed_str<E: de::Error>(self, v: &'de str) -> Result<V::Value, E> {
        plain_text(v)?;
        self.0.visit_borrowed_str(v)
    }

    fn visit_borrowed_bytes<E: de::Error>(self, v: &'de [u8]) -> Result<V::Value, E> {
        self.0.visit_borrowed_bytes(v)
    }

    fn visit_none<E: de::Error>(self) -> Result<V::Value, E> {
        self.0.visit_none()
    }

    fn visit_unit<E: de::Error>(self) -> Result<V::Value, E> {
        self.0.visit_unit()
    }

    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<V::Value, D::Error> {
        self.0.visit_some(Strict(d))
    }

    fn visit_newtype_struct<D: Deserializer<'de>>(self, d: D) -> Result<V::Value, D::Error> {
        self.0.visit_newtype_struct(Strict(d))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<V::Value, A::Error> {
        let mut seq = Seq { inner: seq, read: 0 };
        let value = self.0.visit_seq(&mut seq)?;
        let read = seq.read;
        let mut left = 0;
        while seq.inner.next_element::<de::IgnoredAny>()?.is_some() {
            left += 1;
        }
        if left > 0 { Err(too_long(read, left)) } else { Ok(value) }
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<V::Value, A::Error> {
        self.0.visit_map(Map(map))
    }

    fn visit_enum<A: EnumAccess<'de>>(self, data: A) -> Result<V::Value, A::Error> {
        self.0.visit_enum(Enum(data))
    }
}

/// A seed whose deserializer is strict.
struct Seed<S>(S);

impl<'de, S: DeserializeSeed<'de>> DeserializeSeed<'de> for Seed<S> {
    type Value = S::Value;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<S::Value, D::Error> {
        self.0.deserialize(Strict(d))
    }
}

struct Seq<A> {
    inner: A,
    read: usize,
}

impl<'de, A: SeqAccess<'de>> SeqAccess<'de> for &mut Seq<A> {
    type Error = A::Error;

    fn next_element_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Result<Option<T::Value>, A::Error> {
        let item = self.inner.next_element_seed(Seed(seed))?;
        self.read += usize::from(item.is_some());
        Ok(item)
    }

    fn size_hint(&self) -> Option<usize> {
        self.inner.size_hint()
    }
}

struct Map<A>(A);

impl<'de, A: MapAccess<'de>> MapAccess<'de> for Map<A> {
    type Error = A::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>, A::Error> {
        self.0.next_key_seed(Seed(seed))
    }

    fn next_value_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Result<T::Value, A::Error> {
        self.0.next_value_seed(Seed(seed))
    }

    fn size_hint(&self) -> Option<usize> {
        self.0.size_hint()
    }
}

struct Enum<A>(A);

impl<'de, A: EnumAccess<'de>> EnumAccess<'de> for Enum<A> {
    type Error = A::Error;
    type Variant = Variant<A::Variant>;

    fn variant_seed<S: DeserializeSeed<'de>>(self, seed: S) -> Result<(S::Value, Self::Variant), A::Error> {
        self.0.variant_seed(Seed(seed)).map(|(v, variant)| (v, Variant(variant)))
    }
}

struct Variant<A>(A);

impl<'de, A: VariantAccess<'de>> VariantAccess<'de> for Variant<A> {
    type Error = A::Error;

    fn unit_variant(self) -> Result<(), A::Error> {
        self.0.unit_variant()
    }

    fn newtype_variant_seed<T: DeserializeSeed<'de>>(self, seed: T) -> Result<T::Value, A::Error> {
        self.0.newtype_variant_seed(Seed(seed))
    }

    fn tuple_variant<V: Visitor<'de>>(self, len: usize, visitor: V) -> Result<V::Value, A::Error> {
        self.0.tuple_variant(len, Wrap(visitor))
    }

    fn struct_variant<V: Visitor<'de>>(
        self,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, A::Error> {
        self.0.struct_variant(fields, Wrap(visitor))
    }
}

#[cfg(test)]
mod tests {
    use serde::Deserialize;

    use crate::data::DataFile;

    #[derive(Deserialize, Debug, PartialEq)]
    struct Inner {
        normal: [f64; 3],
    }

    #[derive(Deserialize, Debug, PartialEq)]
    struct Outer {
        point: [f64; 2],
        knots: Vec<f64>,
        pair: Option<(u32, u32)>,
        hoop: Vec<Inner>,
    }

    fn parse(text: &str) -> Result<Outer, String> {
        DataFile::from_text("t.toml", text).parse::<Outer>().map_err(|e| e.to_string())
    }

    #[test]
    fn arrays_of_fixed_length_take_exactly_their_length_at_any_depth() {
        let good = "point = [1, 2]\nknots = [0, 1, 2, 3, 4]\npair = [1, 2]\n[[hoop]]\nnormal = [0, 0, 1]\n";
        assert_eq!(parse(good).unwrap().hoop[0].normal, [0.0, 0.0, 1.0]);
        let cases = [
            ("point = [1, 2]", "point = [1, 2, 3]", "t.toml:1: field `point`: expected 2 items, found 3"),
            ("pair = [1, 2]", "pair = [1, 2, 3, 4]", "t.toml:3: field `pair`: expected 2 items, found 4"),
            (
                "normal = [0, 0, 1]",
                "normal = [0, 0, 1, 0]",
                "t.toml:5: field `hoop[0].normal`: expected 3 items, found 4",
            ),
        ];
        for (from, to, expect) in cases {
            let err = parse(&good.replace(from, to)).unwrap_err();
            assert!(err.starts_with(expect), "{to}: {err}");
        }
        // Too few is serde's own error; lists take any length.
        assert!(parse(&good.replace("point = [1, 2]", "point = [1]")).unwrap_err().contains("point"));
        assert_eq!(parse(&good.replace("[0, 1, 2, 3, 4]", "[0]")).unwrap().knots, vec![0.0]);
    }
}
