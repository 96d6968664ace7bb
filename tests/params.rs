//! Parameter validation over random inputs: NaN, infinities, negatives and absurd magnitudes
//! are refused with a message naming the parameter; everything in range is accepted.

use proptest::prelude::*;
use tidepool::sim::params::{range_of, RANGES};
use tidepool::sim::Params;

fn hostile() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(-1.0),
        Just(1e30),
        Just(-1e30),
        any::<f64>(),
        -1e12f64..1e12,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn set_accepts_exactly_the_valid_range(index in 0..RANGES.len(), value in hostile()) {
        let r = RANGES[index];
        let mut p = Params::default();
        let before = p.clone();
        let valid = value.is_finite() && value >= r.min && value <= r.max;
        match p.set(r.name, value) {
            Ok(()) => {
                prop_assert!(valid, "{} accepted {}", r.name, value);
                prop_assert!(p.validate().is_ok());
            }
            Err(e) => {
                prop_assert!(!valid, "{} refused valid {}: {}", r.name, value, e);
                prop_assert_eq!(e.name, r.name);
                prop_assert!(!e.message.is_empty());
                prop_assert_eq!(&p, &before, "a refused value must change nothing");
            }
        }
    }

    #[test]
    fn validate_refuses_any_bad_field(index in 0..RANGES.len() + 3, value in hostile()) {
        let mut p = Params::default();
        let name = if index < RANGES.len() { RANGES[index].name } else { ["gravity_x", "gravity_y", "gravity_z"][index - RANGES.len()] };
        let f = value as f32;
        match name {
            "gravity_x" => p.gravity[0] = f,
            "gravity_y" => p.gravity[1] = f,
            "gravity_z" => p.gravity[2] = f,
            "smoothing_radius" => p.smoothing_radius = f,
            "rest_density" => p.rest_density = f,
            "stiffness" => p.stiffness = f,
            "tension" => p.tension = f,
            "near_stiffness" => p.near_stiffness = f,
            "viscosity" => p.viscosity = f,
            "damping" => p.damping = f,
            "substeps" => p.substeps = if f.is_finite() { f.clamp(0.0, u32::MAX as f32) as u32 } else { 0 },
            "time_scale" => p.time_scale = f,
            "max_speed" => p.max_speed = f,
            "cfl" => p.cfl = f,
            "interaction_radius" => p.interaction_radius = f,
            "interaction_strength" => p.interaction_strength = f,
            other => panic!("test does not know {other}"),
        }
        let r = range_of(name).unwrap_or(tidepool::sim::params::GRAVITY_RANGE);
        let stored = match name {
            "substeps" => f64::from(p.substeps),
            _ => f64::from(f),
        };
        let valid = stored.is_finite() && stored >= r.min && stored <= r.max;
        prop_assert_eq!(p.validate().is_ok(), valid, "{} = {}", name, stored);
        // Whatever was accepted gives a finite, positive substep.
        if valid {
            let plan = p.plan(1.0 / 60.0);
            prop_assert!(plan.dt.is_finite() && plan.dt >= 0.0 && plan.substeps >= 1);
        }
    }
}

#[test]
fn unknown_name_is_refused_in_words() {
    let e = Params::default().set("gravityy", 1.0).unwrap_err();
    assert_eq!(e.to_string(), "parameter: unknown parameter \"gravityy\"");
}
