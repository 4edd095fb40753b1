//! Extractors by name with options set by field name (`extract(..., sigma=0.03)`).
//!
//! glm-extract's options structs derive `Serialize`/`Deserialize`, so a field is set
//! generically: the defaults are serialised to a JSON tree, the caller's values are
//! written into it by name, and the tree is deserialised back. JSON has no ∞ or NaN
//! (serde_json writes them as `null`), so [`Lenient`] reads `null` as +∞ (every
//! non-finite default is an "∞ disables" gate; a test checks the defaults survive the
//! round trip) and the strings `"inf"`, `"-inf"`, `"nan"` as those floats.
use glm_extract::{
    Clus, ClusOptions, EmExtractor, EmOptions, Extractor, HoughExtractor, HoughOptions, Iepf,
    IepfOptions, LineTracking, LtOptions, OptionsError, RansacOptions, Rlf, SequentialRansac, Smsm,
    SmsmOptions, Wsac, WsacGe, WsacGeOptions, WsacOptions,
};
use serde::de::value::{MapDeserializer, SeqDeserializer};
use serde::de::{DeserializeOwned, IntoDeserializer, Visitor};
use serde::{Deserializer, Serialize, forward_to_deserialize_any};
use serde_json::{Map, Value};

/// Field name → value, as the caller gave them.
pub type Overrides = Map<String, Value>;

/// The extractor `method` with `overrides` applied to its default options; the
/// registry's own instance when there are none (so results equal the CLI's).
pub fn build_extractor(method: &str, overrides: &Overrides) -> Result<Box<dyn Extractor>, String> {
    if overrides.is_empty() {
        return glm_extract::extractor(method).map_err(|e| e.to_string());
    }
    let (inner, clus) = match method.strip_suffix("+clus") {
        Some(inner) => {
            let mut rest = overrides.clone();
            let clus = match rest.remove("clus") {
                Some(v) => Some(with_overrides(
                    ClusOptions::default(),
                    &as_object(v, "clus")?,
                    "clus",
                )?),
                None => Some(ClusOptions::default()),
            };
            (inner, (clus, rest))
        }
        None => (method, (None, overrides.clone())),
    };
    let (clus, o) = clus;
    let boxed: Box<dyn Extractor> = match (inner, clus) {
        ("lt", c) => boxed(LineTracking::new(set(LtOptions::default(), &o, method)?), c)?,
        ("iepf", None) => boxed(Iepf::new(set(IepfOptions::default(), &o, method)?), None)?,
        ("rlf", None) => boxed(Rlf::new(set(IepfOptions::default(), &o, method)?), None)?,
        ("smsm", None) => boxed(Smsm::new(set(SmsmOptions::default(), &o, method)?), None)?,
        ("ht", c) => boxed(
            HoughExtractor::new(set(HoughOptions::default(), &o, method)?),
            c,
        )?,
        ("em", c) => boxed(EmExtractor::new(set(EmOptions::default(), &o, method)?), c)?,
        ("ransac", c) => boxed(
            SequentialRansac::new(set(RansacOptions::default(), &o, method)?),
            c,
        )?,
        ("wsac", None) => boxed(Wsac::new(set(WsacOptions::default(), &o, method)?), None)?,
        ("wsac-ge", None) => boxed(
            WsacGe::new(set(WsacGeOptions::default(), &o, method)?),
            None,
        )?,
        ("wsac/thesis", None) => boxed(
            Wsac::named(method, set(WsacOptions::thesis(), &o, method)?),
            None,
        )?,
        ("wsac-ge/thesis", None) => boxed(
            WsacGe::named(method, set(WsacGeOptions::thesis(), &o, method)?),
            None,
        )?,
        (name @ ("wsac-ge/window" | "wsac-ge/no-penalty" | "wsac-ge/no-similar"), None) => {
            let preset = match name {
                "wsac-ge/window" => WsacGe::window_ablation(),
                "wsac-ge/no-penalty" => WsacGe::no_penalty_ablation(),
                _ => WsacGe::no_similar_ablation(),
            };
            boxed(
                WsacGe::named(name, set(*preset.options(), &o, method)?),
                None,
            )?
        }
        _ => {
            // Unknown names get the registry's message; known ones without options here
            // get this one.
            glm_extract::extractor(method).map_err(|e| e.to_string())?;
            return Err(format!("method {method:?} takes no options"));
        }
    };
    Ok(boxed)
}

/// The extractor a fallible constructor built, wrapped in `Clus` when `clus` is set;
/// an invalid option is an error naming its field.
fn boxed<E: Extractor + 'static>(
    built: Result<E, OptionsError>,
    clus: Option<ClusOptions>,
) -> Result<Box<dyn Extractor>, String> {
    let inner = built.map_err(|e| e.to_string())?;
    Ok(match clus {
        None => Box::new(inner),
        Some(c) => Box::new(Clus::new(inner, c).map_err(|e| e.to_string())?),
    })
}

/// The default options of `method` as a JSON tree (`null` for ∞), with a `clus` entry
/// for the `+clus` variants: the names `build_extractor` accepts.
pub fn default_options(method: &str) -> Result<Value, String> {
    let tree = |r: Result<Value, serde_json::Error>| r.map_err(|e| e.to_string());
    let (inner, clus) = match method.strip_suffix("+clus") {
        Some(inner) => (inner, true),
        None => (method, false),
    };
    let mut v = match inner {
        "lt" => tree(serde_json::to_value(LtOptions::default()))?,
        "iepf" | "rlf" if !clus => tree(serde_json::to_value(IepfOptions::default()))?,
        "smsm" if !clus => tree(serde_json::to_value(SmsmOptions::default()))?,
        "ht" => tree(serde_json::to_value(HoughOptions::default()))?,
        "em" => tree(serde_json::to_value(EmOptions::default()))?,
        "ransac" => tree(serde_json::to_value(RansacOptions::default()))?,
        "wsac" if !clus => tree(serde_json::to_value(WsacOptions::default()))?,
        "wsac-ge" if !clus => tree(serde_json::to_value(WsacGeOptions::default()))?,
        "wsac/thesis" => tree(serde_json::to_value(WsacOptions::thesis()))?,
        "wsac-ge/thesis" => tree(serde_json::to_value(WsacGeOptions::thesis()))?,
        "wsac-ge/window" => tree(serde_json::to_value(WsacGe::window_ablation().options()))?,
        "wsac-ge/no-penalty" => tree(serde_json::to_value(
            WsacGe::no_penalty_ablation().options(),
        ))?,
        "wsac-ge/no-similar" => tree(serde_json::to_value(
            WsacGe::no_similar_ablation().options(),
        ))?,
        _ => {
            glm_extract::extractor(method).map_err(|e| e.to_string())?;
            return Err(format!("method {method:?} takes no options"));
        }
    };
    if clus && let Value::Object(m) = &mut v {
        m.insert(
            "clus".into(),
            tree(serde_json::to_value(ClusOptions::default()))?,
        );
    }
    Ok(v)
}

fn as_object(v: Value, what: &str) -> Result<Overrides, String> {
    match v {
        Value::Object(m) => Ok(m),
        _ => Err(format!("option {what} must be a dict of fields")),
    }
}

fn set<O: Serialize + DeserializeOwned>(
    defaults: O,
    overrides: &Overrides,
    method: &str,
) -> Result<O, String> {
    with_overrides(defaults, overrides, method)
}

/// `defaults` with each named field replaced. A name is a top-level field, a dotted
/// path (`"common.sigma"`), or a field of a nested struct when exactly one has it
/// (`sigma` for `common.sigma`). A dict value for a struct field sets its fields.
pub fn with_overrides<O: Serialize + DeserializeOwned>(
    defaults: O,
    overrides: &Overrides,
    owner: &str,
) -> Result<O, String> {
    let mut tree = serde_json::to_value(&defaults).map_err(|e| e.to_string())?;
    for (name, value) in overrides {
        let path = resolve(&tree, name).map_err(|why| format!("option {name}: {why} ({owner})"))?;
        let slot = path
            .iter()
            .try_fold(&mut tree, |node, key| node.get_mut(key.as_str()))
            .ok_or_else(|| format!("option {name}: not found ({owner})"))?;
        merge(slot, value.clone());
    }
    O::deserialize(Lenient(&tree)).map_err(|e| {
        let mut names: Vec<&String> = overrides.keys().collect();
        names.sort();
        let names: Vec<&str> = names.iter().map(|s| s.as_str()).collect();
        format!("option {}: {e} ({owner})", names.join(", "))
    })
}

fn merge(slot: &mut Value, value: Value) {
    match (slot, value) {
        (Value::Object(dst), Value::Object(src)) => {
            for (k, v) in src {
                match dst.get_mut(&k) {
                    Some(d) => merge(d, v),
                    None => {
                        dst.insert(k, v);
                    }
                }
            }
        }
        (slot, value) => *slot = value,
    }
}

/// The path of field `name` in `tree`.
fn resolve(tree: &Value, name: &str) -> Result<Vec<String>, String> {
    let dotted: Vec<String> = name.split('.').map(str::to_string).collect();
    let mut node = tree;
    let mut found = true;
    for key in &dotted {
        match node.get(key.as_str()) {
            Some(n) => node = n,
            None => {
                found = false;
                break;
            }
        }
    }
    if found {
        return Ok(dotted);
    }
    let mut hits = Vec::new();
    find(tree, name, &mut Vec::new(), &mut hits);
    match hits.len() {
        1 => Ok(hits.remove(0)),
        0 => Err(format!(
            "unknown field; known: {}",
            field_names(tree).join(", ")
        )),
        _ => Err(format!(
            "ambiguous; use one of {}",
            hits.iter()
                .map(|p| p.join("."))
                .collect::<Vec<_>>()
                .join(", ")
        )),
    }
}

fn find(node: &Value, name: &str, prefix: &mut Vec<String>, hits: &mut Vec<Vec<String>>) {
    if let Value::Object(m) = node {
        for (k, v) in m {
            prefix.push(k.clone());
            if k == name {
                hits.push(prefix.clone());
            }
            find(v, name, prefix, hits);
            prefix.pop();
        }
    }
}

/// Every settable field, dotted, for error messages.
pub fn field_names(tree: &Value) -> Vec<String> {
    let mut out = Vec::new();
    fn walk(node: &Value, prefix: &str, out: &mut Vec<String>) {
        if let Value::Object(m) = node {
            for (k, v) in m {
                let path = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                if matches!(v, Value::Object(_)) {
                    walk(v, &path, out);
                } else {
                    out.push(path);
                }
            }
        }
    }
    walk(tree, "", &mut out);
    out
}

/// A deserializer over a JSON tree that reads `null` as +∞ and `"inf"`, `"-inf"`,
/// `"nan"` as floats where a float is expected.
#[derive(Clone, Copy)]
pub struct Lenient<'a>(pub &'a Value);

type Error = serde_json::Error;

impl<'de> IntoDeserializer<'de, Error> for Lenient<'_> {
    type Deserializer = Self;
    fn into_deserializer(self) -> Self {
        self
    }
}

fn special_float(s: &str) -> Option<f64> {
    match s.to_ascii_lowercase().as_str() {
        "inf" | "+inf" | "infinity" => Some(f64::INFINITY),
        "-inf" | "-infinity" => Some(f64::NEG_INFINITY),
        "nan" => Some(f64::NAN),
        _ => None,
    }
}

impl<'de> Deserializer<'de> for Lenient<'_> {
    type Error = Error;

    fn deserialize_any<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        match self.0 {
            Value::Null => v.visit_f64(f64::INFINITY),
            Value::Bool(b) => v.visit_bool(*b),
            Value::Number(n) => {
                if let Some(u) = n.as_u64() {
                    v.visit_u64(u)
                } else if let Some(i) = n.as_i64() {
                    v.visit_i64(i)
                } else {
                    v.visit_f64(n.as_f64().unwrap_or(f64::NAN))
                }
            }
            Value::String(s) => v.visit_str(s),
            Value::Array(a) => v.visit_seq(SeqDeserializer::new(a.iter().map(Lenient))),
            Value::Object(m) => v.visit_map(MapDeserializer::new(
                m.iter().map(|(k, x)| (k.as_str(), Lenient(x))),
            )),
        }
    }

    fn deserialize_f64<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        match self.0 {
            Value::String(s) => match special_float(s) {
                Some(f) => v.visit_f64(f),
                None => self.deserialize_any(v),
            },
            _ => self.deserialize_any(v),
        }
    }

    fn deserialize_f32<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        self.deserialize_f64(v)
    }

    fn deserialize_option<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        match self.0 {
            Value::Null => v.visit_none(),
            _ => v.visit_some(self),
        }
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        name: &'static str,
        variants: &'static [&'static str],
        v: V,
    ) -> Result<V::Value, Error> {
        match self.0 {
            Value::String(s) => v.visit_enum(s.as_str().into_deserializer()),
            other => other.clone().deserialize_enum(name, variants, v),
        }
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        v: V,
    ) -> Result<V::Value, Error> {
        v.visit_newtype_struct(self)
    }

    forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 char str string bytes byte_buf
        unit unit_struct seq tuple tuple_struct map struct identifier ignored_any
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Every method's defaults survive the JSON round trip (∞ gates included).
    #[test]
    fn defaults_round_trip() {
        fn check<O: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug + Copy>(o: O) {
            assert_eq!(with_overrides(o, &Map::new(), "t").unwrap(), o);
        }
        check(LtOptions::default());
        check(IepfOptions::default());
        check(SmsmOptions::default());
        check(HoughOptions::default());
        check(EmOptions::default());
        check(RansacOptions::default());
        check(ClusOptions::default());
        check(WsacOptions::default());
        check(WsacGeOptions::default());
        check(*WsacGe::window_ablation().options());
        check(*WsacGe::no_penalty_ablation().options());
        check(*WsacGe::no_similar_ablation().options());
    }
}
