//! The indices as every output writes them: the quantities of [`INDEX_FIELDS`], by their
//! keys and in their order, without the quadrature's bookkeeping (`evaluations`). Use with
//! `#[serde(with = "hiirs_study::indices_json")]`.

use std::fmt;

use hiirs_spectra::{FieldShape, IndexField, Indices, INDEX_FIELDS};
use serde::de::{self, DeserializeSeed, IgnoredAny, MapAccess, SeqAccess, Visitor};
use serde::ser::{SerializeStruct, SerializeTuple};
use serde::{Deserializer, Serialize, Serializer};

/// The name a malformed input is told it should have been.
const STRUCT: &str = "Indices";

/// Writes the documented fields.
pub fn serialize<S: Serializer>(i: &Indices, s: S) -> Result<S::Ok, S::Error> {
    let mut out = s.serialize_struct(STRUCT, INDEX_FIELDS.len())?;
    for field in INDEX_FIELDS {
        match field.shape {
            FieldShape::Number => out.serialize_field(field.key, &field.number(i))?,
            FieldShape::Array { .. } => {
                out.serialize_field(field.key, &Array((field.values)(i)))?
            }
        }
    }
    out.end()
}

/// An array field, written as the fixed-length array it is (a tuple to serde).
struct Array<'a>(&'a [f64]);

impl Serialize for Array<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut out = s.serialize_tuple(self.0.len())?;
        for v in self.0 {
            out.serialize_element(v)?;
        }
        out.end()
    }
}

/// Reads the documented fields (the evaluation count is 0): every field but the optional
/// ones is required, unknown names are ignored.
pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Indices, D::Error> {
    const KEYS: [&str; INDEX_FIELDS.len()] = {
        let mut keys = [""; INDEX_FIELDS.len()];
        let mut k = 0;
        while k < keys.len() {
            keys[k] = INDEX_FIELDS[k].key;
            k += 1;
        }
        keys
    };
    d.deserialize_struct(STRUCT, &KEYS, IndicesVisitor)
}

struct IndicesVisitor;

impl<'de> Visitor<'de> for IndicesVisitor {
    type Value = Indices;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "struct {STRUCT}")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Indices, A::Error> {
        let mut indices = Indices::default();
        let mut seen = [false; INDEX_FIELDS.len()];
        while let Some(key) = map.next_key::<FieldName>()? {
            let Some(k) = key.0 else {
                map.next_value::<IgnoredAny>()?;
                continue;
            };
            let field = &INDEX_FIELDS[k];
            if seen[k] {
                return Err(de::Error::duplicate_field(field.key));
            }
            seen[k] = true;
            map.next_value_seed(Value(field, &mut indices))?;
        }
        match INDEX_FIELDS
            .iter()
            .zip(seen)
            .find(|(f, seen)| !seen && !f.optional)
        {
            Some((missing, _)) => Err(de::Error::missing_field(missing.key)),
            None => Ok(indices),
        }
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Indices, A::Error> {
        let mut indices = Indices::default();
        for (k, field) in INDEX_FIELDS.iter().enumerate() {
            if seq.next_element_seed(Value(field, &mut indices))?.is_none() && !field.optional {
                let expected = format!("struct {STRUCT} with {} elements", INDEX_FIELDS.len());
                return Err(de::Error::invalid_length(k, &expected.as_str()));
            }
        }
        Ok(indices)
    }
}

/// A map key: the position of the field in [`INDEX_FIELDS`], `None` for an unknown name.
struct FieldName(Option<usize>);

impl<'de> serde::Deserialize<'de> for FieldName {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_identifier(FieldNameVisitor).map(FieldName)
    }
}

struct FieldNameVisitor;

impl Visitor<'_> for FieldNameVisitor {
    type Value = Option<usize>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("field identifier")
    }

    fn visit_u64<E: de::Error>(self, k: u64) -> Result<Self::Value, E> {
        Ok(usize::try_from(k).ok().filter(|&k| k < INDEX_FIELDS.len()))
    }

    fn visit_str<E: de::Error>(self, name: &str) -> Result<Self::Value, E> {
        Ok(INDEX_FIELDS.iter().position(|f| f.key == name))
    }

    fn visit_bytes<E: de::Error>(self, name: &[u8]) -> Result<Self::Value, E> {
        Ok(INDEX_FIELDS.iter().position(|f| f.key.as_bytes() == name))
    }
}

/// Reads one field's value into the indices.
struct Value<'a>(&'static IndexField, &'a mut Indices);

impl<'de> DeserializeSeed<'de> for Value<'_> {
    type Value = ();

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        let Value(field, indices) = self;
        let target = (field.values_mut)(indices);
        match field.shape {
            FieldShape::Number => target[0] = serde::Deserialize::deserialize(d)?,
            FieldShape::Array { .. } => d.deserialize_tuple(target.len(), ArrayVisitor(target))?,
        }
        Ok(())
    }
}

/// Fills a fixed-length array from a sequence of exactly its length.
struct ArrayVisitor<'a>(&'a mut [f64]);

impl<'de> Visitor<'de> for ArrayVisitor<'_> {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "an array of length {}", self.0.len())
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        for k in 0..self.0.len() {
            match seq.next_element()? {
                Some(v) => self.0[k] = v,
                None => return Err(de::Error::invalid_length(k, &self)),
            }
        }
        Ok(())
    }
}

/// The indices as a JSON value with the documented names.
pub fn to_value(i: &Indices) -> serde_json::Value {
    serialize(i, serde_json::value::Serializer).expect("numbers serialise")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Indices {
        let mut i = Indices::default();
        let mut next = 1.0;
        for field in INDEX_FIELDS {
            for v in (field.values_mut)(&mut i) {
                *v = next;
                next += 1.0;
            }
        }
        i
    }

    /// The documented JSON: every quantity in the table's order, arrays as arrays, and back.
    #[test]
    fn the_json_round_trips_in_the_tables_order() {
        let i = sample();
        let text = serde_json::to_string(&Json(i)).unwrap();
        assert!(text.starts_with(r#"{"ride_comfort":1.0,"road_holding":2.0,"#));
        assert!(text.contains(r#","motor_flow_rms":[10.0,11.0],"#));
        let at: Vec<usize> = INDEX_FIELDS
            .iter()
            .map(|f| text.find(&format!(r#""{}":"#, f.key)).unwrap())
            .collect();
        assert!(at.windows(2).all(|w| w[0] < w[1]));
        assert!(!text.contains("evaluations"));
        let back: Json = serde_json::from_str(&text).unwrap();
        assert_eq!(back.0, i);
        assert_eq!(
            to_value(&i),
            serde_json::from_str::<serde_json::Value>(&text).unwrap()
        );
    }

    /// The optional fields read as 0 when absent; the others are required, once each, and the
    /// arrays have their length.
    #[test]
    fn reading_names_what_is_missing_or_malformed() {
        let mut v = to_value(&sample());
        let object = v.as_object_mut().unwrap();
        object.remove("chamber_pressure_rms");
        object.remove("pressure_margin");
        object.insert("unknown".into(), serde_json::json!({"a": 1}));
        let read: Json = serde_json::from_value(v.clone()).unwrap();
        assert_eq!(read.0.chamber_pressure_rms, [0.0; 4]);
        assert_eq!(read.0.pressure_margin, 0.0);
        assert_eq!(read.0.road_holding, 2.0);

        let error = |text: &str| serde_json::from_str::<Json>(text).unwrap_err().to_string();
        let text = v.to_string();
        let without = text.replace(r#""road_holding_right""#, r#""other""#);
        assert!(error(&without).starts_with("missing field `road_holding_right`"));
        let twice = text.replacen('{', r#"{"ride_comfort":1,"#, 1);
        assert!(error(&twice).starts_with("duplicate field `ride_comfort`"));
        v["motor_flow_rms"] = serde_json::json!([1.0]);
        let short = serde_json::from_value::<Json>(v).unwrap_err().to_string();
        assert_eq!(short, "invalid length 1, expected an array of length 2");
        assert!(error("5").starts_with("invalid type: integer `5`, expected struct Indices"));
    }

    #[derive(Debug, serde::Serialize, serde::Deserialize)]
    struct Json(#[serde(with = "super")] Indices);
}
