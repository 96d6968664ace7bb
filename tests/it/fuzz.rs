//! Links and scene files fuzzed at scale: random text, mutated links, hostile payloads and
//! mangled files are decoded, checked within limits, and built as the app builds them on a
//! software adapter, within its particle cap. A few thousand cases run by default; a million
//! with `cargo test --release --locked --test it fuzz:: -- --ignored --nocapture`.

use crate::common;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rayon::prelude::*;
use std::time::{Duration, Instant};
use tidepool::app::registry::Settings;
use tidepool::app::startup::{scene_budget, Device};
use tidepool::scene::share::{decode, encode, fallback, from_json, within_limits, Decoded};
use tidepool::scene::{preset, PRESETS, SCENE_VERSION};
use tidepool::sim::Simulation;

fn software() -> Device {
    Device {
        adapter: "SwiftShader".into(),
        software: true,
        phone: false,
        host: false,
        max_particles: 684_000,
    }
}

/// A number a hostile file might hold: range ends, zero, huge, tiny, negative, not a number.
fn hostile_number(rng: &mut StdRng) -> String {
    const FIXED: [&str; 14] = [
        "0",
        "-1",
        "1e30",
        "-1e30",
        "1e999",
        "1e-30",
        "0.005",
        "0.001",
        "5",
        "1000000000",
        "\"NaN\"",
        "null",
        "[]",
        "{}",
    ];
    if rng.random_bool(0.5) {
        FIXED[rng.random_range(0..FIXED.len())].into()
    } else {
        format!("{:e}", f64::from_bits(rng.random()))
    }
}

/// A scene's JSON with some of its numbers swapped for hostile ones.
fn hostile_json(rng: &mut StdRng) -> String {
    let mut scene = preset(PRESETS[rng.random_range(0..PRESETS.len())]).unwrap();
    // Nozzles as wide and fine as a link may ask for: a layer of millions of points.
    if rng.random_bool(0.3) {
        let n = rng.random_range(1..=8);
        common::wide_fine_nozzles(&mut scene, [0.5, 0.5, 0.2], n);
    }
    let mut text = serde_json::to_string(&scene).unwrap();
    let numbers = number_spans(&text);
    let swaps = if numbers.is_empty() {
        0
    } else {
        rng.random_range(1..6)
    };
    let mut chosen: Vec<(usize, usize)> = (0..swaps)
        .map(|_| numbers[rng.random_range(0..numbers.len())])
        .collect();
    // From the last, so the spans before stay where they were.
    chosen.sort_unstable();
    chosen.dedup();
    for (a, b) in chosen.into_iter().rev() {
        let n = hostile_number(rng);
        text.replace_range(a..b, &n);
    }
    if rng.random_bool(0.2) {
        let keys: String = (0..rng.random_range(1..3000))
            .map(|k| format!(",\"k{k}\":1"))
            .collect();
        text.insert_str(text.len() - 1, &keys);
    }
    text
}

/// Where the numbers of a JSON text are.
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let numeric = |b: u8| b.is_ascii_digit() || b"-+.eE".contains(&b);
        if numeric(bytes[i]) && (i == 0 || b":,[".contains(&bytes[i - 1])) {
            let start = i;
            while i < bytes.len() && numeric(bytes[i]) {
                i += 1;
            }
            out.push((start, i));
        } else {
            i += 1;
        }
    }
    out
}

fn raw_link(json: &str) -> String {
    use base64::Engine;
    let packed = miniz_oxide::deflate::compress_to_vec(json.as_bytes(), 1);
    format!(
        "{SCENE_VERSION}.{}",
        base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(packed)
    )
}

/// `text` with a few characters changed and maybe cut short.
fn mutate(text: &str, rng: &mut StdRng, alphabet: &[u8]) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for _ in 0..rng.random_range(0..4) {
        if !bytes.is_empty() {
            let i = rng.random_range(0..bytes.len());
            bytes[i] = alphabet[rng.random_range(0..alphabet.len())];
        }
    }
    if rng.random_bool(0.3) {
        bytes.truncate(rng.random_range(0..=bytes.len()));
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Case `i`, decoded: one of random text, a mutated link, a hostile payload, a mangled file
/// or a hostile file.
fn case(i: u64) -> Decoded {
    let mut rng = StdRng::seed_from_u64(i);
    match i % 5 {
        0 => {
            let len = rng.random_range(0..200);
            let text: String = (0..len)
                .map(|_| char::from_u32(rng.random_range(0..0x3000)).unwrap_or('?'))
                .collect();
            decode(&text)
        }
        1 => {
            let link = encode(&preset(PRESETS[rng.random_range(0..PRESETS.len())]).unwrap());
            decode(&mutate(&link, &mut rng, b"ABCxyz019-_.=+/%&#"))
        }
        2 => decode(&raw_link(&hostile_json(&mut rng))),
        3 => {
            let file = preset(PRESETS[rng.random_range(0..PRESETS.len())])
                .unwrap()
                .to_json();
            file_case(&mutate(&file, &mut rng, b"{}[]\":,-0123456789.eE tfn"))
        }
        _ => file_case(&hostile_json(&mut rng)),
    }
}

/// A file as the importer reads it: one it refuses leaves the running scene in place, which
/// the default scene stands for here.
fn file_case(text: &str) -> Decoded {
    from_json(text).unwrap_or_else(|why| {
        assert!(!why.is_empty(), "a refusal says why");
        Decoded {
            scene: fallback(),
            changes: vec![why],
        }
    })
}

/// A decoded case built as the app builds it on `device`.
enum Built {
    /// How long the build took.
    Ran(Duration),
    /// Refused in words (the app keeps its scene, or shows the dam break, and says why), and
    /// whether the input looked valid: a preset's link or file, mutated, that the decoder
    /// accepted as it was.
    Refused { why: String, untouched: bool },
}

fn build(d: Decoded, device: &Device, i: u64) -> Built {
    assert!(within_limits(&d.scene), "case {i}: {:?}", d.scene);
    // A mutated link or file of a preset, taken as it was: what a user's own scene looks
    // like. Random text and hostile payloads may be refused.
    let untouched = d.changes.is_empty() && matches!(i % 5, 1 | 3);
    let t = Instant::now();
    let cap = device.budget_cap() as usize;
    let (n, _) = scene_budget(d.scene.particles, device.default_particles(), device);
    let spacing = d.scene.spacing;
    let setup = match Settings::from_scene(d.scene, n, 1.0).scene(spacing).setup() {
        Ok(setup) => setup,
        Err(e) => {
            let why = e.to_string();
            assert!(!why.is_empty(), "case {i}: a refusal says why");
            return Built::Refused {
                why: format!("case {i}: {why}"),
                untouched,
            };
        }
    };
    assert!(
        setup.capacity <= cap && setup.state.len() <= cap,
        "case {i}: {} particles, room for {}, cap {cap}",
        setup.state.len(),
        setup.capacity
    );
    Simulation::cpu(&setup).unwrap_or_else(|e| panic!("case {i}: {e}"));
    Built::Ran(t.elapsed())
}

/// Cases `0..n` in parallel: the slowest build and how many were refused. A valid-looking
/// input (see [`Built::Refused`]) must build; any other may be refused (a hostile file's
/// water may lie outside its tank), in words, and is counted.
fn run(n: u64) -> (Duration, usize) {
    let device = software();
    let built: Vec<Built> = (0..n)
        .into_par_iter()
        .map(|i| build(case(i), &device, i))
        .collect();
    let untouched: Vec<&String> = built
        .iter()
        .filter_map(|b| match b {
            Built::Refused {
                why,
                untouched: true,
            } => Some(why),
            _ => None,
        })
        .collect();
    assert!(
        untouched.is_empty(),
        "{} of {n} valid-looking links and files did not build: {:?}",
        untouched.len(),
        &untouched[..untouched.len().min(5)]
    );
    let refused = built
        .iter()
        .filter(|b| matches!(b, Built::Refused { .. }))
        .count();
    let slowest = built
        .iter()
        .filter_map(|b| match b {
            Built::Ran(t) => Some(*t),
            Built::Refused { .. } => None,
        })
        .max()
        .unwrap_or_default();
    (slowest, refused)
}

#[test]
fn a_few_thousand_fuzzed_links_and_files_build_within_the_cap() {
    let (_, refused) = run(5_000);
    // Most cases decode to a scene that builds; the refusals are hostile geometry.
    assert!(refused < 500, "{refused} of 5 000 cases refused");
}

#[test]
#[ignore = "a million cases: minutes in release; run with --ignored"]
fn a_million_fuzzed_links_and_files_build_within_the_cap() {
    let cases = 1_000_000;
    let t = Instant::now();
    let (slowest, refused) = run(cases);
    println!(
        "{cases} cases in {:.1} s on {} threads, no panics; {refused} refused in words; \
         slowest build {:.1} ms",
        t.elapsed().as_secs_f64(),
        rayon::current_num_threads(),
        slowest.as_secs_f64() * 1000.0
    );
}
