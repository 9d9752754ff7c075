//! Serde helpers that keep non-finite `f64` values (JSON has no infinity).

/// `Vec<f64>` with `inf`, `-inf` and `nan` written as strings.
pub mod vec_ext {
    use serde::de::Error;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    #[derive(Serialize, Deserialize)]
    #[serde(untagged)]
    enum Value {
        Number(f64),
        Text(String),
    }

    pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        let values: Vec<Value> = v
            .iter()
            .map(|&x| {
                if x.is_finite() {
                    Value::Number(x)
                } else if x.is_nan() {
                    Value::Text("nan".into())
                } else if x > 0.0 {
                    Value::Text("inf".into())
                } else {
                    Value::Text("-inf".into())
                }
            })
            .collect();
        values.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        let values = Vec::<Value>::deserialize(d)?;
        values
            .into_iter()
            .map(|v| match v {
                Value::Number(x) => Ok(x),
                Value::Text(t) => match t.as_str() {
                    "inf" => Ok(f64::INFINITY),
                    "-inf" => Ok(f64::NEG_INFINITY),
                    "nan" => Ok(f64::NAN),
                    other => Err(D::Error::custom(format!("not a number: {other}"))),
                },
            })
            .collect()
    }
}
