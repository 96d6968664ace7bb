//! The benchmark's plan: every run (render mode × solver × particle count × render scale) and
//! the frames each gets, from a host's options. Options out of range are clamped with a
//! notice; options that cannot mean anything (an unknown mode, a list of nothing, text where
//! a number belongs) are refused in words.

use crate::app::registry::{find, Limits};
use crate::render::method::RenderMode;
use crate::settings::{shorten, Value};
use serde_json::Value as Json;

/// Measured frames per run when a host asks for none, and the range it may ask for.
pub const DEFAULT_FRAMES: u32 = 20;
pub const FRAMES: (u32, u32) = (3, 600);
/// Frames each run settles for before it is measured: the scene is rebuilt, render targets
/// resized, and timestamps from before the change read back.
pub const DEFAULT_WARMUP: u32 = 5;
pub const WARMUP: (u32, u32) = (1, 120);
/// Most particle counts, and most render scales, one benchmark compares.
pub const MAX_VALUES: usize = 4;
/// Most frames one benchmark runs in all: well over an hour on a software adapter.
pub const MAX_TOTAL_FRAMES: u32 = 20_000;

/// The options a host may pass, as `sim.benchmark(options)` names them.
pub const OPTIONS: [&str; 7] = [
    "scene",
    "frames",
    "warmup",
    "particles",
    "scales",
    "modes",
    "solvers",
];

/// One measured configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Run {
    pub mode: RenderMode,
    /// An option of the `solver` setting.
    pub solver: &'static str,
    /// The particle budget the scene is filled to.
    pub particles: u32,
    pub scale: f32,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The preset every run starts from.
    pub scene: &'static str,
    /// Particle count outermost and render mode innermost, so the costly changes (a
    /// rebuild) happen least often.
    pub runs: Vec<Run>,
    pub frames: u32,
    pub warmup: u32,
    /// What was changed from the options, in words.
    pub notices: Vec<String>,
}

/// What the defaults follow: the device's default particle count and the user's render
/// scale, within the limits the panel has.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Defaults {
    pub particles: u32,
    pub render_scale: f32,
    pub limits: Limits,
}

/// The plan for `options`, a JSON object (`null` or empty for every default).
pub fn plan(options: &str, defaults: &Defaults) -> Result<Plan, String> {
    let json: Json = serde_json::from_str(options)
        .map_err(|_| "the benchmark options must be an object, like { frames: 20 }".to_string())?;
    let empty = serde_json::Map::new();
    let map = match &json {
        Json::Object(m) => m,
        Json::Null => &empty,
        _ => return Err("the benchmark options must be an object, like { frames: 20 }".into()),
    };
    if let Some(key) = map.keys().find(|k| !OPTIONS.contains(&k.as_str())) {
        return Err(format!(
            "unknown benchmark option \"{}\": use {}",
            shorten(key),
            crate::settings::either(&OPTIONS)
        ));
    }
    let given = |key: &str| map.get(key);
    let mut notices = Vec::new();

    let scene_setting = find("scene").ok_or("the scene setting is missing")?;
    let scene = scene_setting
        .check_choice(&match given("scene") {
            None => scene_setting.default_value(),
            Some(v) => Value::Text(text("scene", v)?),
        })
        .map_err(|e| e.to_string())?;

    let frames = match given("frames") {
        None => DEFAULT_FRAMES,
        Some(v) => whole("frames", "measured frames per run", v, FRAMES, &mut notices)?,
    };
    let warmup = match given("warmup") {
        None => DEFAULT_WARMUP,
        Some(v) => whole("warmup", "warm-up frames per run", v, WARMUP, &mut notices)?,
    };

    let particle_setting = find("particles").ok_or("the particles setting is missing")?;
    let counts = defaults
        .limits
        .range(particle_setting)
        .ok_or("the particles setting has no range")?;
    let particles: Vec<u32> = match given("particles") {
        None => {
            let full = f64::from(defaults.particles);
            let half = (full / 200.0).round() * 100.0;
            vec![half, full]
                .into_iter()
                .map(|n| n.clamp(counts.min, counts.max) as u32)
                .collect()
        }
        Some(v) => list("particles", "particle counts", v)?
            .iter()
            .map(|v| {
                let n = finite("particles", v)?;
                let used = n.round().clamp(counts.min, counts.max);
                if used != n {
                    notices.push(format!(
                        "Asked for {n} particles; using {used}, the nearest this device allows."
                    ));
                }
                Ok(used as u32)
            })
            .collect::<Result<_, String>>()?,
    };

    let scale_range = find("render_scale")
        .and_then(|s| s.valid())
        .ok_or("the render_scale setting has no range")?;
    let scales: Vec<f32> = match given("scales") {
        None => {
            let user = f64::from(defaults.render_scale);
            vec![scale_range.clamp(user / 2.0), scale_range.clamp(user)]
        }
        Some(v) => list("scales", "render scales", v)?
            .iter()
            .map(|v| {
                let x = finite("scales", v)?;
                let used = scale_range.clamp(x);
                if !scale_range.holds(x as f32) {
                    notices.push(format!(
                        "The render scale {x} is outside {}..{}; using {}.",
                        scale_range.min,
                        scale_range.max,
                        crate::settings::shortest(used)
                    ));
                }
                Ok(used)
            })
            .collect::<Result<_, String>>()?,
    };

    // Each named once, in the options' order: the order they are run and listed in.
    let mut modes: Vec<RenderMode> = match given("modes") {
        None => RenderMode::all().collect(),
        Some(v) => {
            let asked = list("modes", "render modes", v)?
                .iter()
                .map(|v| RenderMode::parse(&text("modes", v)?).map_err(|e| e.to_string()))
                .collect::<Result<Vec<_>, String>>()?;
            RenderMode::all().filter(|m| asked.contains(m)).collect()
        }
    };
    let render = &defaults.limits.render;
    modes.retain(|m| match m.unsupported(render) {
        Some(why) => {
            notices.push(format!(
                "Left out {}: this device cannot run it ({why}).",
                m.name()
            ));
            false
        }
        None => true,
    });
    if modes.is_empty() {
        return Err("this device can run none of the render modes asked for".into());
    }

    let solver_setting = find("solver").ok_or("the solver setting is missing")?;
    let options = solver_setting.options();
    let solvers: Vec<&'static str> = match given("solvers") {
        None => options.clone(),
        Some(v) => {
            let asked = list("solvers", "solvers", v)?
                .iter()
                .map(|v| {
                    solver_setting
                        .check_choice(&Value::Text(text("solvers", v)?))
                        .map_err(|e| e.to_string())
                })
                .collect::<Result<Vec<_>, String>>()?;
            options.into_iter().filter(|o| asked.contains(o)).collect()
        }
    };

    let particles = sorted(particles);
    let scales = sorted(scales);
    let runs: Vec<Run> = particles
        .iter()
        .flat_map(|&particles| {
            let (modes, scales) = (&modes, &scales);
            solvers.iter().flat_map(move |&solver| {
                scales.iter().flat_map(move |&scale| {
                    modes.iter().map(move |&mode| Run {
                        mode,
                        solver,
                        particles,
                        scale,
                    })
                })
            })
        })
        .collect();
    let total = runs.len() as u64 * u64::from(frames + warmup);
    if total > u64::from(MAX_TOTAL_FRAMES) {
        return Err(format!(
            "{} runs of {} frames is {total} frames in all, more than the {MAX_TOTAL_FRAMES} a \
             benchmark may run: ask for fewer frames, particle counts, scales, modes or solvers",
            runs.len(),
            frames + warmup
        ));
    }
    Ok(Plan {
        scene,
        runs,
        frames,
        warmup,
        notices,
    })
}

/// Ascending, each value once. The lists hold at most [`MAX_VALUES`] values, so an insertion
/// sort does; std's sorts bring a kilobyte or more of download per element type.
fn sorted<T: PartialOrd + Copy>(mut v: Vec<T>) -> Vec<T> {
    for i in 1..v.len() {
        let mut j = i;
        while j > 0 && v[j - 1] > v[j] {
            v.swap(j - 1, j);
            j -= 1;
        }
    }
    v.dedup();
    v
}

/// How a refusal shows a value a host passed.
fn shown(v: &Json) -> String {
    match v {
        // JSON has no NaN or Infinity: JS's JSON.stringify writes them as null.
        Json::Null => "NaN or null".into(),
        Json::String(s) => format!("\"{}\"", shorten(s)),
        other => shorten(&other.to_string()),
    }
}

fn finite(key: &str, v: &Json) -> Result<f64, String> {
    v.as_f64()
        .filter(|x| x.is_finite())
        .ok_or_else(|| format!("{key} must hold finite numbers, got {}", shown(v)))
}

fn text(key: &str, v: &Json) -> Result<String, String> {
    v.as_str()
        .map(str::to_string)
        .ok_or_else(|| format!("{key} must hold names, got {}", shown(v)))
}

/// A list option: an array of one to [`MAX_VALUES`] values (any number for names), or one
/// value standing for a list of it.
fn list<'a>(key: &str, what: &str, v: &'a Json) -> Result<Vec<&'a Json>, String> {
    let items: Vec<&Json> = match v {
        Json::Array(a) => a.iter().collect(),
        one => vec![one],
    };
    if items.is_empty() {
        return Err(format!("{key} is empty: name at least one of the {what}"));
    }
    let names = matches!(key, "modes" | "solvers");
    if !names && items.len() > MAX_VALUES {
        return Err(format!(
            "{key} holds {} {what}; a benchmark compares at most {MAX_VALUES}",
            items.len()
        ));
    }
    Ok(items)
}

/// A whole number of frames, clamped into `range` with a notice.
fn whole(
    key: &str,
    what: &str,
    v: &Json,
    (min, max): (u32, u32),
    notices: &mut Vec<String>,
) -> Result<u32, String> {
    let x = v
        .as_f64()
        .filter(|x| x.is_finite())
        .ok_or_else(|| format!("{key} must be a finite number, got {}", shown(v)))?;
    let used = x.round().clamp(f64::from(min), f64::from(max));
    if used != x {
        notices.push(format!(
            "Asked for {x} {what}; using {used}, within {min}..{max}."
        ));
    }
    Ok(used as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEFAULTS: Defaults = Defaults {
        particles: 3_000,
        render_scale: 1.0,
        limits: Limits {
            spacing: 0.015,
            max_particles: 50_000,
            render: crate::render::method::RenderCaps::WEBGPU,
        },
    };

    fn ok(json: &str) -> Plan {
        plan(json, &DEFAULTS).unwrap_or_else(|e| panic!("{json}: {e}"))
    }

    fn refused(json: &str) -> String {
        match plan(json, &DEFAULTS) {
            Ok(p) => panic!("{json} was accepted: {p:?}"),
            Err(e) => e,
        }
    }

    #[test]
    fn the_default_plan_crosses_every_mode_and_solver_with_two_counts_and_scales() {
        let p = ok("{}");
        assert_eq!(p, ok("null"));
        let solvers = find("solver").unwrap().options();
        let modes = RenderMode::names();
        assert_eq!(p.runs.len(), 2 * 2 * modes.len() * solvers.len());
        assert_eq!((p.frames, p.warmup), (DEFAULT_FRAMES, DEFAULT_WARMUP));
        assert_eq!(p.scene, "dam-break");
        assert!(p.notices.is_empty(), "{:?}", p.notices);
        for m in &modes {
            for s in &solvers {
                for n in [1_500, 3_000] {
                    for scale in [0.5, 1.0] {
                        let want = Run {
                            mode: RenderMode::parse(m).unwrap(),
                            solver: s,
                            particles: n,
                            scale,
                        };
                        assert!(p.runs.contains(&want), "{want:?} missing");
                    }
                }
            }
        }
        // The particle count changes least often: it rebuilds the scene.
        let changes = p
            .runs
            .windows(2)
            .filter(|w| w[0].particles != w[1].particles)
            .count();
        assert_eq!(changes, 1);
        assert_eq!(p.runs[0].mode, RenderMode::all().next().unwrap());
        assert_eq!(p.runs[1].solver, p.runs[0].solver);
        if modes.len() > 1 {
            assert_ne!(p.runs[1].mode, p.runs[0].mode, "the mode varies fastest");
        }
    }

    #[test]
    fn chosen_options_are_sorted_deduplicated_and_clamped_with_notices() {
        let p = ok(
            r#"{"frames": 7.4, "warmup": 0, "particles": [2000, 500, 2000, 1e9],
            "scales": [1, 0.1], "modes": "particles", "solvers": ["wcsph", "pbf", "wcsph"]}"#,
        );
        assert_eq!((p.frames, p.warmup), (7, 1));
        let counts: Vec<u32> = p.runs.iter().map(|r| r.particles).collect();
        assert_eq!(counts.first(), Some(&500));
        assert_eq!(counts.last(), Some(&50_000));
        assert_eq!(p.runs.len(), 3 * 2 * 2);
        assert_eq!(p.runs[0].scale, 0.25);
        assert_eq!(
            p.runs[0].solver, "pbf",
            "solvers follow the setting's order"
        );
        assert!(p.runs.iter().all(|r| r.mode.name() == "particles"));
        let notes = p.notices.join(" ");
        for words in [
            "7.4 measured frames",
            "0 warm-up frames",
            "1000000000 particles; using 50000",
            "render scale 0.1",
        ] {
            assert!(notes.contains(words), "{notes} lacks {words}");
        }
        assert_eq!(p.notices.len(), 4, "{:?}", p.notices);
    }

    #[test]
    fn defaults_follow_the_device_and_the_render_scale() {
        let small = Defaults {
            particles: 12_000,
            render_scale: 0.3,
            ..DEFAULTS
        };
        let p = plan(r#"{"modes": ["particles"], "solvers": "pbf"}"#, &small).unwrap();
        let runs: Vec<(u32, f32)> = p.runs.iter().map(|r| (r.particles, r.scale)).collect();
        // Half of 0.3 is below the scale's range, so the two scales meet at its end.
        assert_eq!(
            runs,
            [(6_000, 0.25), (6_000, 0.3), (12_000, 0.25), (12_000, 0.3)]
        );
    }

    #[test]
    fn modes_the_device_cannot_run_are_left_out_with_a_word() {
        let flat = Defaults {
            limits: Limits {
                render: crate::render::method::RenderCaps {
                    max_texture_dimension_3d: 8,
                    ..crate::render::method::RenderCaps::WEBGPU
                },
                ..DEFAULTS.limits
            },
            ..DEFAULTS
        };
        let p = plan("{}", &flat).unwrap();
        assert!(p.runs.iter().all(|r| r.mode.name() != "ray-march"));
        assert!(p.runs.iter().any(|r| r.mode.name() == "particles"));
        assert!(
            p.notices.iter().any(|n| n.contains("Left out ray-march")),
            "{:?}",
            p.notices
        );
        let e = plan(r#"{"modes": ["marching-cubes"]}"#, &flat).unwrap_err();
        assert!(e.contains("none of the render modes"), "{e}");
    }

    #[test]
    fn nonsense_is_refused_in_words() {
        for (json, words) in [
            ("[1, 2]", "must be an object"),
            ("{frames: 3}", "must be an object"),
            (
                r#"{"frame": 3}"#,
                "unknown benchmark option \"frame\": use scene",
            ),
            (
                r#"{"frames": null}"#,
                "frames must be a finite number, got NaN or null",
            ),
            (r#"{"frames": "ten"}"#, "got \"ten\""),
            (r#"{"particles": []}"#, "particles is empty"),
            (
                r#"{"particles": [1000, null]}"#,
                "particles must hold finite numbers",
            ),
            (r#"{"particles": [1, 2, 3, 4, 5]}"#, "at most 4"),
            (r#"{"scales": ["big"]}"#, "scales must hold finite numbers"),
            (
                r#"{"modes": ["ray-traced"]}"#,
                "unknown render mode \"ray-traced\": use",
            ),
            (r#"{"modes": [3]}"#, "modes must hold names, got 3"),
            (
                r#"{"solvers": ["sph"]}"#,
                "unknown solver \"sph\": use pbf or wcsph",
            ),
            (r#"{"scene": "<img src=x>"}"#, "unknown scene"),
            (
                r#"{"frames": 600, "warmup": 120, "particles": [1e3, 2e3, 3e3, 4e3], "scales": [0.25, 0.5, 0.75, 1]}"#,
                "frames in all",
            ),
        ] {
            let e = refused(json);
            assert!(e.contains(words), "{json}: {e}");
        }
        // JS's NaN reaches Rust as null, in a list or as the list: refused, never a default.
        for key in OPTIONS {
            let e = refused(&format!(r#"{{"{key}": null}}"#));
            assert!(
                e.starts_with(key) && e.contains("NaN or null"),
                "{key}: {e}"
            );
        }
    }
}
