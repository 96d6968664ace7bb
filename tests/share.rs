//! Share links: random scenes survive the round trip exactly; anything else fed to the
//! decoder never panics and always comes back as a scene within limits, with the changes
//! listed.

use glam::Vec3;
use proptest::prelude::*;
use tidepool::render::settings::format_colour;
use tidepool::scene::limits::EXTENT;
use tidepool::scene::share::{decode, encode, within_limits};
use tidepool::scene::{preset, BoxSpec, CameraSpec, Scene, SphereSpec, PRESETS, SCENE_VERSION};
use tidepool::sim::{Obstacle, Params, Solver, SortMethod};

fn coord() -> impl Strategy<Value = f32> {
    -10.0f32..10.0
}

fn vec3() -> impl Strategy<Value = [f32; 3]> {
    [coord(), coord(), coord()]
}

fn boxes() -> impl Strategy<Value = BoxSpec> {
    (vec3(), [0.01f32..5.0, 0.01f32..5.0, 0.01f32..5.0]).prop_map(|(min, size)| BoxSpec {
        min,
        max: [min[0] + size[0], min[1] + size[1], min[2] + size[2]],
    })
}

fn obstacle() -> impl Strategy<Value = Obstacle> {
    prop_oneof![
        boxes().prop_map(|b| Obstacle::Box {
            min: Vec3::from(b.min),
            max: Vec3::from(b.max),
        }),
        (vec3(), 0.01f32..3.0).prop_map(|(c, r)| Obstacle::Sphere {
            centre: Vec3::from(c),
            radius: r,
        }),
    ]
}

prop_compose! {
    fn scene()(
        name in "[a-zA-Z0-9 ]{0,20}",
        container in boxes(),
        fluid in prop::collection::vec(boxes(), 0..4),
        spheres in prop::collection::vec((vec3(), 0.01f32..2.0), 0..3),
        obstacles in prop::collection::vec(obstacle(), 0..16),
        spacing in 0.005f32..0.1,
        ratio in 1.2f32..4.0,
        particles in 100u32..2_000_000,
        viscosity in 0.0f32..1000.0,
        gravity in [-100.0f32..100.0, -100.0f32..100.0, -100.0f32..100.0],
        bitonic in any::<bool>(),
        camera in prop::option::of((vec3(), -6.0f32..6.0, -1.5f32..1.5, 0.1f32..50.0)),
        colour in [0.0f32..1.0, 0.0f32..1.0, 0.0f32..1.0],
        iterations in 0u32..=8,
        emitters in prop::collection::vec((vec3(), vec3(), 0.0f32..1e5, 0.1f32..20.0, 0.01f32..1.0), 0..3),
        wall in prop::option::of((0usize..=2, -1.0f32..1.0, 0.1f32..10.0)),
    ) -> Scene {
        let smoothing = ratio * spacing;
        Scene {
            version: SCENE_VERSION,
            name,
            container,
            fluid,
            fluid_spheres: spheres.into_iter().map(|(centre, radius)| SphereSpec { centre, radius }).collect(),
            obstacles,
            emitters: emitters.into_iter().map(|(position, d, rate, speed, radius)| tidepool::sim::emitter::Emitter {
                position,
                direction: if glam::Vec3::from(d).length() > 1e-3 { d } else { [0.0, 1.0, 0.0] },
                rate,
                speed,
                radius,
            }).collect(),
            moving_wall: wall.map(|(axis, amplitude, period)| tidepool::sim::MovingWall { axis, amplitude, period }),
            spacing,
            particles: Some(particles),
            params: Params {
                smoothing_radius: smoothing,
                viscosity,
                gravity,
                sort: if bitonic { SortMethod::Bitonic } else { SortMethod::Counting },
                ..Params::default()
            },
            camera: camera.map(|(target, yaw, pitch, distance)| CameraSpec { target, yaw, pitch, distance }),
            render: tidepool::scene::RenderSpec {
                water_colour: format_colour(colour),
                filter_iterations: iterations,
                ..Default::default()
            },
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn random_scenes_round_trip_exactly(s in scene()) {
        // Colours are stored as #rrggbb; normalise the generated one the same way.
        let link = encode(&s);
        let back = decode(&link);
        prop_assert!(back.changes.is_empty(), "{:?}", back.changes);
        prop_assert_eq!(back.scene, s);
    }
}

proptest! {
    // 100 000 hostile inputs: random text, random bytes behind a version mark, and real
    // links cut short or with characters changed.
    #![proptest_config(ProptestConfig::with_cases(40_000))]

    #[test]
    fn random_text_always_decodes_within_limits(text in ".{0,200}") {
        let d = decode(&text);
        prop_assert!(within_limits(&d.scene));
        // Only a real link decodes without a word of change.
        if d.changes.is_empty() {
            prop_assert!(text.contains('.'));
        }
    }

    #[test]
    fn mutated_links_always_decode_within_limits(
        s in scene(),
        cut in 0usize..400,
        flips in prop::collection::vec((0usize..400, any::<u8>()), 0..4),
    ) {
        let link = encode(&s);
        let mut bytes: Vec<u8> = link.into_bytes();
        for (at, b) in flips {
            if !bytes.is_empty() {
                let i = at % bytes.len();
                bytes[i] = b"ABCxyz019-_.=+/%&#"[usize::from(b) % 18];
            }
        }
        bytes.truncate(cut.min(bytes.len()));
        let text = String::from_utf8_lossy(&bytes);
        let d = decode(&text);
        prop_assert!(within_limits(&d.scene), "{:?}", d.scene);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    #[test]
    fn hostile_json_payloads_are_clamped_within_limits(json in hostile_json()) {
        let packed = miniz_oxide::deflate::compress_to_vec(json.as_bytes(), 6);
        use base64::Engine;
        let link = format!("2.{}", base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(packed));
        let d = decode(&link);
        prop_assert!(within_limits(&d.scene), "{json} → {:?}", d.scene);
    }
}

fn hostile_number() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("1e30".to_string()),
        Just("-1e30".to_string()),
        Just("1e999".to_string()),
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("1000000000".to_string()),
        Just("\"NaN\"".to_string()),
        Just("null".to_string()),
        Just("[]".to_string()),
        any::<f64>().prop_map(|x| format!("{x:e}")),
    ]
}

fn hostile_json() -> impl Strategy<Value = String> {
    let n = hostile_number;
    prop_oneof![
        (n(), n()).prop_map(|(a, b)| format!(r#"{{"container":{{"min":[{a},0,0],"max":[{b},1,1]}}}}"#)),
        n().prop_map(|a| format!(r#"{{"particles":{a}}}"#)),
        n().prop_map(|a| format!(r#"{{"spacing":{a},"fluid":[{{"min":[0,0,0],"max":[100,100,100]}}]}}"#)),
        (n(), n()).prop_map(|(a, b)| format!(r#"{{"params":{{"viscosity":{a},"gravity":[{b},0,0],"smoothing_radius":{a}}}}}"#)),
        (0usize..3000).prop_map(|k| format!(r#"{{"obstacles":[{}]}}"#, vec![r#"{"kind":"sphere","centre":[0,0,0],"radius":1}"#; k].join(","))),
        n().prop_map(|a| format!(r#"{{"obstacles":[{{"kind":"box","min":[0,0,0],"max":[{a},1,1]}},{{"kind":"blob"}}]}}"#)),
        n().prop_map(|a| format!(r#"{{"camera":{{"target":[0,0,0],"yaw":{a},"pitch":{a},"distance":{a}}}}}"#)),
        n().prop_map(|a| format!(r#"{{"render":{{"filter_iterations":{a},"water_colour":"<script>","thickness_scale":{a},"mode":"x"}}}}"#)),
        n().prop_map(|a| format!(r#"{{"fluid_spheres":[{{"centre":[{a},0,0],"radius":{a}}}],"future_field":{a}}}"#)),
        Just(r#"{"name":"\u0000<img src=x onerror=alert(1)>\u0007 a very long name that goes on and on and on and on"}"#.to_string()),
        Just("[1,2,3]".to_string()),
        Just("\"just a string\"".to_string()),
    ]
}

#[test]
fn presets_round_trip_and_the_obstacle_course_fits_in_a_chat_message() {
    for name in PRESETS {
        let s = preset(name).unwrap();
        let link = encode(&s);
        let d = decode(&link);
        assert!(d.changes.is_empty(), "{name}: {:?}", d.changes);
        assert_eq!(d.scene, s, "{name}");
        println!("{name}: {} characters: {link}", link.len());
    }
    let course = encode(&preset("obstacle-course").unwrap());
    // 450 characters today: well inside what chat apps and docs pages take in one line.
    assert!(
        course.len() < 500,
        "the obstacle-course link is {} characters",
        course.len()
    );
}

#[test]
fn hostile_links_come_back_usable_with_the_changes_in_words() {
    let d = decode("2.!!!not base64!!!");
    assert_eq!(d.scene, tidepool::scene::share::fallback());
    assert!(d.changes[0].contains("damaged"), "{:?}", d.changes);
    let d = decode("99.".to_string().as_str());
    assert!(
        d.changes.iter().any(|c| c.contains("newer Tidepool")),
        "{:?}",
        d.changes
    );
    let d = decode("https://example.org/tidepool/?embed&s=garbage");
    assert!(!d.changes.is_empty());
    let full = encode(&preset("obstacle-course").unwrap());
    let d = decode(&full[..full.len() / 2]);
    assert!(
        d.changes.iter().any(|c| c.contains("truncated")),
        "{:?}",
        d.changes
    );
    // A URL round trip: the share string inside a whole link.
    let d = decode(&format!("https://example.org/docs/?embed&s={full}#top"));
    assert!(d.changes.is_empty(), "{:?}", d.changes);
    assert_eq!(d.scene, preset("obstacle-course").unwrap());
    // Absurd values are clamped and listed.
    let absurd = Scene {
        container: BoxSpec {
            min: [0.0; 3],
            max: [1e30, 1.0, 1.0],
        },
        particles: Some(1_000_000_000),
        ..preset("pool").unwrap()
    };
    let d = decode(&encode(&absurd));
    assert!(within_limits(&d.scene));
    assert_eq!(d.scene.container.max[0], EXTENT.max as f32);
    assert!(d.changes.len() >= 2, "{:?}", d.changes);
}

#[test]
fn scene_files_read_like_links() {
    let s = preset("drop").unwrap();
    let d = tidepool::scene::share::from_json(&s.to_json()).unwrap();
    assert!(d.changes.is_empty(), "{:?}", d.changes);
    assert_eq!(d.scene, s);
    // What is not a scene file is refused, so the app keeps the scene it has.
    let e = tidepool::scene::share::from_json("{not json").unwrap_err();
    assert!(e.contains("not valid JSON"), "{e}");
    let e = tidepool::scene::share::from_json("[1, 2]").unwrap_err();
    assert!(e.contains("not a scene description"), "{e}");
    let huge = " ".repeat(tidepool::scene::share::MAX_FILE_BYTES + 1);
    let e = tidepool::scene::share::from_json(&huge).unwrap_err();
    assert!(e.contains("larger than"), "{e}");
    let d = tidepool::scene::share::from_json(r#"{"version": 7, "particles": -5}"#).unwrap();
    assert!(
        d.changes.iter().any(|c| c.contains("newer")),
        "{:?}",
        d.changes
    );
    assert!(within_limits(&d.scene));
}

#[test]
fn a_link_in_an_older_format_still_opens() {
    // Format 1 knew only the tank, fluid boxes, spacing, particle count and parameters.
    let v1 = r#"{"name":"old tank","container":{"min":[0,0,0],"max":[1,0.5,0.3]},"fluid":[{"min":[0,0,0],"max":[0.3,0.4,0.3]}],"spacing":0.015,"params":{"smoothing_radius":0.03,"viscosity":3}}"#;
    use base64::Engine;
    let packed = miniz_oxide::deflate::compress_to_vec(v1.as_bytes(), 9);
    let link = format!(
        "1.{}",
        base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(packed)
    );
    let d = decode(&link);
    assert!(d.changes.is_empty(), "{:?}", d.changes);
    assert_eq!(d.scene.name, "old tank");
    assert_eq!(d.scene.params.viscosity, 3.0);
    assert!(d.scene.obstacles.is_empty() && d.scene.emitters.is_empty());
    assert!(d.scene.build().is_ok());
    assert_eq!(d.scene.params.solver, Solver::Wcsph, "format 1 ran WCSPH");
}

/// Links and files made before the solver choice ran WCSPH and still do; today's run PBF
/// unless they say otherwise; a file without a version is today's.
#[test]
fn scenes_open_with_the_solver_they_were_made_with() {
    let scene = preset("dam-break").unwrap();
    assert_eq!(scene.params.solver, Solver::Pbf);
    let link = encode(&scene);
    assert!(link.starts_with(&format!("{SCENE_VERSION}.")));
    assert_eq!(decode(&link).scene.params.solver, Solver::Pbf);
    let (_, payload) = link.split_once('.').unwrap();
    let old = decode(&format!("2.{payload}"));
    assert!(old.changes.is_empty(), "{:?}", old.changes);
    assert_eq!(old.scene.params.solver, Solver::Wcsph);
    assert_eq!(
        Scene {
            params: Params {
                solver: Solver::Wcsph,
                ..scene.params.clone()
            },
            ..scene.clone()
        },
        old.scene
    );
    // An old link that chose a solver keeps it.
    let mut chose = scene.clone();
    chose.params.solver = Solver::Pbf;
    chose.params.iterations = 7;
    let mut json: serde_json::Value = serde_json::to_value(&chose).unwrap();
    json["version"] = 2.into();
    json["params"]["solver"] = "pbf".into();
    let file = tidepool::scene::share::from_json(&json.to_string()).unwrap();
    assert_eq!(file.scene.params.solver, Solver::Pbf);
    assert_eq!(file.scene.params.iterations, 7);
    json.as_object_mut().unwrap().remove("params");
    let file = tidepool::scene::share::from_json(&json.to_string()).unwrap();
    assert_eq!(file.scene.params.solver, Solver::Wcsph);
    assert_eq!(
        Scene::from_json(&json.to_string()).unwrap().params.solver,
        Solver::Wcsph
    );
    json.as_object_mut().unwrap().remove("version");
    assert_eq!(
        Scene::from_json(&json.to_string()).unwrap().params.solver,
        Solver::Pbf
    );
}

type Setter = Box<dyn Fn(&mut Scene, f32)>;

/// Every limit the decoder clamps to, with a way to set that field of a scene: the base
/// scene holds every kind of field, and each one alone is moved to its range's ends.
fn limits() -> Vec<(String, tidepool::settings::Range, Setter)> {
    use tidepool::render::settings::SETTINGS as RENDER;
    use tidepool::scene::limits::{CAMERA_DISTANCE, CAMERA_PITCH, PARTICLES, RADIUS, SPACING};
    use tidepool::sim::emitter::Emitter;
    use tidepool::sim::params::SETTINGS as SOLVER;
    use tidepool::sim::MovingWall;
    let field = |what: &str, range, set: Setter| (what.to_string(), range, set);
    let mut out = vec![
        field(
            "spacing",
            SPACING,
            Box::new(|s, x| {
                s.spacing = x;
                s.params.smoothing_radius = 2.0 * x;
            }),
        ),
        field(
            "particles",
            PARTICLES,
            Box::new(|s, x| s.particles = Some(x as u32)),
        ),
        field(
            "fluid sphere radius",
            RADIUS,
            Box::new(|s, x| s.fluid_spheres[0].radius = x),
        ),
        field(
            "fluid sphere centre",
            EXTENT,
            Box::new(|s, x| s.fluid_spheres[0].centre[1] = x),
        ),
        field(
            "rock radius",
            RADIUS,
            Box::new(|s, x| {
                if let Obstacle::Sphere { radius, .. } = &mut s.obstacles[0] {
                    *radius = x;
                }
            }),
        ),
        field(
            "camera pitch",
            CAMERA_PITCH,
            Box::new(|s, x| s.camera.as_mut().unwrap().pitch = x),
        ),
        field(
            "camera distance",
            CAMERA_DISTANCE,
            Box::new(|s, x| s.camera.as_mut().unwrap().distance = x),
        ),
        field(
            "camera target",
            EXTENT,
            Box::new(|s, x| s.camera.as_mut().unwrap().target[2] = x),
        ),
        field(
            "emitter position",
            EXTENT,
            Box::new(|s, x| s.emitters[0].position[0] = x),
        ),
        field(
            "emitter rate",
            Emitter::RATE,
            Box::new(|s, x| s.emitters[0].rate = x),
        ),
        field(
            "emitter speed",
            Emitter::SPEED,
            Box::new(|s, x| s.emitters[0].speed = x),
        ),
        field(
            "emitter radius",
            Emitter::RADIUS,
            Box::new(|s, x| s.emitters[0].radius = x),
        ),
        field(
            "wall amplitude",
            MovingWall::AMPLITUDE,
            Box::new(|s, x| s.moving_wall.as_mut().unwrap().amplitude = x),
        ),
        field(
            "wall period",
            MovingWall::PERIOD,
            Box::new(|s, x| s.moving_wall.as_mut().unwrap().period = x),
        ),
    ];
    for setting in SOLVER.iter().filter(|s| s.numeric().is_some()) {
        // The smoothing radius is bound to the spacing; its own case is "spacing".
        if setting.name == "smoothing_radius" {
            continue;
        }
        let name = setting.name;
        let whole = setting.numeric().is_some_and(|n| n.integer);
        // Out of range on purpose, so through the JSON rather than the checked setter.
        let set: Setter = Box::new(move |s, x| {
            let mut json = serde_json::to_value(&s.params).unwrap();
            let value = if whole {
                serde_json::json!(x as i64)
            } else {
                serde_json::json!(x)
            };
            match name.strip_prefix("gravity_") {
                Some(axis) => json["gravity"][usize::from(axis.as_bytes()[0] - b'x')] = value,
                None => json[name] = value,
            }
            if let Ok(p) = serde_json::from_value(json) {
                s.params = p;
            }
        });
        out.push(field(name, setting.valid().unwrap(), set));
    }
    for setting in RENDER.iter().filter(|s| s.numeric().is_some()) {
        let name = setting.name;
        let set: Setter = Box::new(move |s, x| {
            let r = &mut s.render;
            match name {
                "speed_range" => r.speed_range = x,
                "filter_radius" => r.filter_radius = x,
                "filter_iterations" if x >= 0.0 => r.filter_iterations = x as u32,
                "filter_iterations" => {}
                "absorption" => r.absorption = x,
                "volume_resolution" if x >= 0.0 => r.volume_resolution = x as u32,
                "march_steps" if x >= 0.0 => r.march_steps = x as u32,
                "volume_resolution" | "march_steps" => {}
                "iso_level" => r.iso_level = x,
                other => panic!("the test does not know the render setting {other}"),
            }
        });
        out.push(field(name, setting.valid().unwrap(), set));
    }
    out
}

fn every_field() -> Scene {
    let mut s = preset("obstacle-course").unwrap();
    s.particles = Some(20_000);
    s.fluid_spheres.push(SphereSpec {
        centre: [0.5, 0.3, 0.2],
        radius: 0.1,
    });
    s.emitters.push(tidepool::sim::emitter::Emitter {
        position: [0.5, 0.5, 0.2],
        direction: [0.0, -1.0, 0.0],
        rate: 1000.0,
        speed: 1.0,
        radius: 0.03,
    });
    s.moving_wall = Some(tidepool::sim::MovingWall {
        axis: 0,
        amplitude: 0.1,
        period: 1.0,
    });
    s.camera = Some(CameraSpec {
        target: [0.5, 0.2, 0.2],
        yaw: 0.3,
        pitch: 0.4,
        distance: 2.0,
    });
    s
}

/// The f32 just past `x` away from the range.
fn beyond(x: f64, up: bool) -> f32 {
    let v = x as f32;
    let v = if up { v.next_up() } else { v.next_down() };
    // Whole-number fields round: step a whole unit.
    if x.fract() == 0.0 && x.abs() >= 1.0 && x.abs() < 1e7 {
        if up {
            v.max(x as f32 + 1.0)
        } else {
            v.min(x as f32 - 1.0)
        }
    } else {
        v
    }
}

#[test]
fn within_limits_is_as_strict_as_the_decoder_at_every_range_end() {
    let base = every_field();
    assert!(within_limits(&base), "the base scene is within limits");
    for (what, range, set) in limits() {
        for (end, up) in [(range.min, false), (range.max, true)] {
            let mut at = base.clone();
            set(&mut at, end as f32);
            assert!(
                within_limits(&at),
                "{what} = {end} (a range end) is refused"
            );
            // The decoder keeps a value at its range end exactly, without a word.
            let d = decode(&encode(&at));
            assert!(d.changes.is_empty(), "{what} = {end}: {:?}", d.changes);
            let mut past = base.clone();
            set(&mut past, beyond(end, up));
            if past == base {
                // Only a count below zero cannot be held; any other value past an end must be.
                assert!(
                    beyond(end, up) < 0.0,
                    "{what} = {} (past {end}) left the scene unchanged",
                    beyond(end, up)
                );
                continue;
            }
            assert!(
                !within_limits(&past),
                "{what} = {} (past {end}) passes",
                beyond(end, up)
            );
            // …and brings a value past it back to the end, saying so.
            let d = decode(&encode(&past));
            assert!(
                within_limits(&d.scene),
                "{what} past {end} decodes out of limits"
            );
            assert!(!d.changes.is_empty(), "{what} past {end} changed silently");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    /// Hostile numbers in every clamped field, range ends and their f32 neighbours included.
    #[test]
    fn every_field_decodes_within_limits_at_and_past_its_ends(
        field in 0usize..64,
        end in 0usize..2,
        ulps in -3i32..=3,
        wild in prop::option::of(hostile_number()),
    ) {
        let fields = limits();
        let (what, range, set) = &fields[field % fields.len()];
        let mut scene = every_field();
        let mut value = (if end == 0 { range.min } else { range.max }) as f32;
        for _ in 0..ulps.abs() {
            value = if ulps > 0 { value.next_up() } else { value.next_down() };
        }
        set(&mut scene, value);
        let mut json = serde_json::to_string(&scene).unwrap();
        if let Some(w) = wild {
            // Swap the moved value for a hostile one in the JSON itself.
            json = json.replacen(&format!("{value}"), &w, 1);
        }
        let packed = miniz_oxide::deflate::compress_to_vec(json.as_bytes(), 6);
        use base64::Engine;
        let link = format!("2.{}", base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(packed));
        let d = decode(&link);
        prop_assert!(within_limits(&d.scene), "{what} = {value}: {:?}", d.scene);
    }
}

#[test]
fn a_nozzle_direction_at_the_edge_of_zero_decodes_within_limits() {
    for d in [1e-6f32, 1.1e-6, 0.9e-6, 0.0] {
        let mut s = every_field();
        s.emitters[0].direction = [d, 0.0, 0.0];
        let back = decode(&encode(&s));
        assert!(
            within_limits(&back.scene),
            "direction {d}: {:?}",
            back.scene.emitters
        );
        let kept = back.scene.emitters[0].direction == [d, 0.0, 0.0];
        assert_eq!(
            kept,
            back.changes.is_empty(),
            "direction {d}: {:?}",
            back.changes
        );
    }
}
