//! JSON's data model as Tidepool writes it.

use serde::Serialize;
use serde_json::Value;

/// `value` as a JSON `Value` whose numbers are those its text holds: each f32 the shortest
/// decimal that reads back as it, where `serde_json::to_value` widens an f32 to the f64 it
/// equals (0.1 would become 0.10000000149011612 in every link and export). Through text,
/// each type's `Serialize` is also compiled for one serialiser only, which keeps the page's
/// download smaller.
pub fn to_value<T: Serialize>(value: &T) -> serde_json::Result<Value> {
    serde_json::from_str(&serde_json::to_string(value)?)
}

#[cfg(test)]
mod tests {
    #[test]
    fn an_f32_keeps_its_shortest_decimal() {
        let v = super::to_value(&[0.1f32, 0.6, 1e-7]).unwrap();
        assert_eq!(v.to_string(), "[0.1,0.6,1e-7]");
        assert_eq!(
            serde_json::to_value(0.1f32).unwrap().to_string(),
            "0.10000000149011612",
            "serde_json's own to_value still widens; if not, this module can go"
        );
    }
}
