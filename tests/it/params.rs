//! Parameter validation over random inputs and every range's ends: NaN, infinities,
//! negatives and absurd magnitudes are refused with a message naming the parameter;
//! everything in range is accepted, its ends included, and a value clamped into the range is
//! always accepted.

use proptest::prelude::*;
use tidepool::settings::Value;
use tidepool::sim::params::SETTINGS;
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

/// The number settings' indices.
fn numbers() -> Vec<usize> {
    (0..SETTINGS.len())
        .filter(|&i| SETTINGS[i].numeric().is_some())
        .collect()
}

/// A range end, or a value a hair either side of one: where an f32/f64 mismatch shows.
fn near_an_end() -> impl Strategy<Value = (usize, f64)> {
    let ends = numbers();
    (0..ends.len(), 0usize..2, -2i32..=2).prop_map(move |(k, end, ulps)| {
        let n = SETTINGS[ends[k]].numeric().unwrap();
        let x = if end == 0 { n.valid.min } else { n.valid.max };
        if ulps == 0 {
            return (ends[k], x);
        }
        // The end as f32 and its f32 neighbours.
        let mut v = x as f32;
        for _ in 1..ulps.abs() {
            v = if ulps > 0 { v.next_up() } else { v.next_down() };
        }
        (ends[k], f64::from(v))
    })
}

fn valid(index: usize, value: f64) -> bool {
    let n = SETTINGS[index].numeric().unwrap();
    let store = |x: f64| n.store(x);
    value.is_finite() && store(value) >= store(n.valid.min) && store(value) <= store(n.valid.max)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn set_accepts_exactly_the_valid_range(k in 0..numbers().len(), value in hostile()) {
        let index = numbers()[k];
        check_set(index, value)?;
    }

    #[test]
    fn set_accepts_both_ends_and_refuses_just_beyond((index, value) in near_an_end()) {
        check_set(index, value)?;
    }

    #[test]
    fn a_clamped_value_is_always_accepted(k in 0..numbers().len(), value in hostile()) {
        let s = &SETTINGS[numbers()[k]];
        let n = s.numeric().unwrap();
        let mut p = Params::default();
        let c = n.clamp(value, n.valid);
        prop_assert!(p.set(s.name, &Value::Number(c)).is_ok(), "{} refused its clamp of {} ({})", s.name, value, c);
        prop_assert!(p.validate().is_ok());
    }
}

fn check_set(index: usize, value: f64) -> Result<(), TestCaseError> {
    let s = &SETTINGS[index];
    let mut p = Params::default();
    let before = p.clone();
    match p.set(s.name, &Value::Number(value)) {
        Ok(()) => {
            prop_assert!(valid(index, value), "{} accepted {}", s.name, value);
            prop_assert!(p.validate().is_ok());
            // Whatever was accepted gives a finite, non-negative substep.
            let plan = p.plan(1.0 / 60.0);
            prop_assert!(plan.dt.is_finite() && plan.dt >= 0.0 && plan.substeps >= 1);
        }
        Err(e) => {
            prop_assert!(
                !valid(index, value),
                "{} refused valid {}: {}",
                s.name,
                value,
                e
            );
            prop_assert!(e.to_string().contains(s.name), "{e}");
            prop_assert_eq!(&p, &before, "a refused value must change nothing");
        }
    }
    Ok(())
}

#[test]
fn unknown_names_and_wrong_kinds_are_refused_in_words() {
    let mut p = Params::default();
    let e = p.set("gravityy", &Value::Number(1.0)).unwrap_err();
    assert_eq!(e.to_string(), "unknown parameter \"gravityy\"");
    let e = p.set("sort", &Value::Number(1.0)).unwrap_err();
    assert!(e.to_string().contains("named options"), "{e}");
    let e = p
        .set("viscosity", &Value::Text("thick".into()))
        .unwrap_err();
    assert!(e.to_string().contains("must be a number"), "{e}");
    assert_eq!(p, Params::default());
}
