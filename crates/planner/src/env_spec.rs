//! Environment entries as written in scenario files, and how they are read.
//!
//! An entry is a map with a `type` key (`ground`, `box` or `sphere`) and that type's keys. It is
//! read key by key (not buffered as an internally tagged enum would be), so a misspelt key, a
//! wrong type or a missing key is reported at the entry's own line and column, with its index
//! (`environment[2]: unknown field `radious``).

use std::fmt;

use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::{Deserialize, Serialize};

/// An environment object as written in files (m, degrees in `rpy_deg`).
#[derive(Debug, Clone, Serialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum EnvSpec {
    /// The plane z = height.
    Ground {
        /// Height (m).
        height: f64,
    },
    /// An oriented box.
    Box {
        /// Name.
        name: String,
        /// Centre (m).
        center: [f64; 3],
        /// Edge lengths (m).
        size: [f64; 3],
        /// Roll, pitch, yaw (degrees).
        rpy_deg: [f64; 3],
    },
    /// A sphere.
    Sphere {
        /// Name.
        name: String,
        /// Centre (m).
        center: [f64; 3],
        /// Radius (m).
        radius: f64,
    },
}

const TYPES: &[&str] = &["ground", "box", "sphere"];
const GROUND_KEYS: &[&str] = &["type", "height"];
const BOX_KEYS: &[&str] = &["type", "name", "center", "size", "rpy_deg"];
const SPHERE_KEYS: &[&str] = &["type", "name", "center", "radius"];
const ALL_KEYS: &[&str] = &[
    "type", "name", "center", "size", "rpy_deg", "radius", "height",
];

#[derive(Clone, Copy)]
enum Kind {
    Ground,
    Box,
    Sphere,
}

impl Kind {
    fn keys(self) -> &'static [&'static str] {
        match self {
            Kind::Ground => GROUND_KEYS,
            Kind::Box => BOX_KEYS,
            Kind::Sphere => SPHERE_KEYS,
        }
    }
}

impl<'de> Deserialize<'de> for EnvSpec {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_map(EnvVisitor)
    }
}

struct EnvVisitor;

#[derive(Default)]
struct Keys {
    name: Option<String>,
    center: Option<[f64; 3]>,
    size: Option<[f64; 3]>,
    rpy_deg: Option<[f64; 3]>,
    radius: Option<f64>,
    height: Option<f64>,
}

impl Keys {
    /// The keys given, in [`ALL_KEYS`] order (without `type`).
    fn given(&self) -> impl Iterator<Item = &'static str> {
        [
            ("name", self.name.is_some()),
            ("center", self.center.is_some()),
            ("size", self.size.is_some()),
            ("rpy_deg", self.rpy_deg.is_some()),
            ("radius", self.radius.is_some()),
            ("height", self.height.is_some()),
        ]
        .into_iter()
        .filter_map(|(k, given)| given.then_some(k))
    }
}

fn set<'de, A: MapAccess<'de>, T: Deserialize<'de>>(
    slot: &mut Option<T>,
    key: &'static str,
    map: &mut A,
) -> Result<(), A::Error> {
    if slot.is_some() {
        return Err(de::Error::duplicate_field(key));
    }
    *slot = Some(map.next_value()?);
    Ok(())
}

impl<'de> Visitor<'de> for EnvVisitor {
    type Value = EnvSpec;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("an environment object: a map with `type: ground`, `box` or `sphere`")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<EnvSpec, A::Error> {
        let mut kind: Option<Kind> = None;
        let mut k = Keys::default();
        while let Some(key) = map.next_key::<String>()? {
            if let Some(t) = kind {
                if !t.keys().contains(&key.as_str()) {
                    return Err(de::Error::unknown_field(&key, t.keys()));
                }
            }
            match key.as_str() {
                "type" => {
                    if kind.is_some() {
                        return Err(de::Error::duplicate_field("type"));
                    }
                    let t: String = map.next_value()?;
                    let t = match t.as_str() {
                        "ground" => Kind::Ground,
                        "box" => Kind::Box,
                        "sphere" => Kind::Sphere,
                        other => return Err(de::Error::unknown_variant(other, TYPES)),
                    };
                    if let Some(extra) = k.given().find(|g| !t.keys().contains(g)) {
                        return Err(de::Error::unknown_field(extra, t.keys()));
                    }
                    kind = Some(t);
                }
                "name" => set(&mut k.name, "name", &mut map)?,
                "center" => set(&mut k.center, "center", &mut map)?,
                "size" => set(&mut k.size, "size", &mut map)?,
                "rpy_deg" => set(&mut k.rpy_deg, "rpy_deg", &mut map)?,
                "radius" => set(&mut k.radius, "radius", &mut map)?,
                "height" => set(&mut k.height, "height", &mut map)?,
                other => return Err(de::Error::unknown_field(other, ALL_KEYS)),
            }
        }
        let kind = kind.ok_or_else(|| de::Error::missing_field("type"))?;
        Ok(match kind {
            Kind::Ground => EnvSpec::Ground {
                height: k.height.unwrap_or(0.0),
            },
            Kind::Box => EnvSpec::Box {
                name: k.name.unwrap_or_default(),
                center: k.center.ok_or_else(|| de::Error::missing_field("center"))?,
                size: k.size.ok_or_else(|| de::Error::missing_field("size"))?,
                rpy_deg: k.rpy_deg.unwrap_or([0.0; 3]),
            },
            Kind::Sphere => EnvSpec::Sphere {
                name: k.name.unwrap_or_default(),
                center: k.center.ok_or_else(|| de::Error::missing_field("center"))?,
                radius: k.radius.ok_or_else(|| de::Error::missing_field("radius"))?,
            },
        })
    }
}
