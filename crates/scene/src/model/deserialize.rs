//! The motion types' tagged form (`"type": "linear"`, ...), read by hand so that an error
//! names the field inside the variant (serde's internally tagged enums lose the path).

use super::{MOTION_TYPES, MotionSpec};
use serde::Deserialize;

impl<'de> Deserialize<'de> for MotionSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<MotionSpec, D::Error> {
        use serde::de::Error;
        let mut value = serde_json::Value::deserialize(d)?;
        let fields = value
            .as_object_mut()
            .ok_or_else(|| D::Error::custom("expected an object with a `type` field"))?;
        let kind = match fields.remove("type") {
            Some(serde_json::Value::String(k)) => k,
            Some(_) => return Err(D::Error::custom("type: expected a string")),
            None => return Err(D::Error::missing_field("type")),
        };
        fn variant<T: serde::de::DeserializeOwned, E: Error>(
            value: serde_json::Value,
        ) -> Result<T, E> {
            serde_path_to_error::deserialize(value).map_err(|e| {
                let path = e.path().to_string();
                if path.is_empty() || path == "." {
                    E::custom(e.inner())
                } else {
                    E::custom(format!("{path}: {}", e.inner()))
                }
            })
        }
        Ok(match kind.as_str() {
            "static" => MotionSpec::Static(variant(value)?),
            "linear" => MotionSpec::Linear(variant(value)?),
            "accelerated" => MotionSpec::Accelerated(variant(value)?),
            "circular" => MotionSpec::Circular(variant(value)?),
            "waypoints" => MotionSpec::Waypoints(variant(value)?),
            "trajectory" => MotionSpec::Trajectory(variant(value)?),
            other => return Err(D::Error::unknown_variant(other, &MOTION_TYPES)),
        })
    }
}
