//! The CLI's contract: CSV output with a JSON sidecar, and one clear sentence plus a
//! non-zero exit for bad input.

use std::process::Command;

fn tidepool(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_tidepool"))
        .args(args)
        .output()
        .unwrap()
}

/// Runs a command that must succeed and print JSON.
fn json_report(args: &[&str]) -> serde_json::Value {
    let out = tidepool(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn refuses(args: &[&str], expect: &str) {
    let out = tidepool(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} succeeded");
    assert!(
        err.contains(expect),
        "{args:?}: stderr {err:?} lacks {expect:?}"
    );
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
}

#[test]
fn bad_arguments_and_scene_files_are_refused() {
    let dir = std::env::temp_dir().join(format!("tidepool-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    refuses(
        &["simulate", "--scene", "no-such-preset"],
        "neither a preset",
    );
    refuses(
        &["simulate", "--scene", "pool", "--seconds", "nan"],
        "--seconds",
    );
    refuses(&["simulate", "--scene", "pool", "--every", "0"], "--every");
    refuses(
        &["simulate", "--scene", &write("bad.json", "{ not json")],
        "not valid",
    );
    refuses(
        &[
            "simulate",
            "--scene",
            &write("unknown.json", r#"{"fluidz": []}"#),
        ],
        "unknown field",
    );
    // …and says where.
    refuses(
        &[
            "simulate",
            "--scene",
            &write("unknown-at.json", "{\n  \"fluidz\": []}"),
        ],
        "line 2",
    );
    let nan_param = write(
        "nan.json",
        r#"{"fluid": [{"min": [0,0,0], "max": [0.1,0.1,0.1]}], "params": {"stiffness": -5}}"#,
    );
    refuses(&["simulate", "--scene", &nan_param, "--cpu"], "stiffness");
    let huge = write(
        "huge.json",
        r#"{"container": {"min": [0,0,0], "max": [1e30,1,1]}, "fluid": [{"min": [0,0,0], "max": [1,1,1]}]}"#,
    );
    refuses(&["simulate", "--scene", &huge, "--cpu"], "container");
    refuses(
        &[
            "simulate",
            "--scene",
            "pool",
            "--particles",
            "1000000000",
            "--cpu",
        ],
        "particle count",
    );
    refuses(&["bench", "--sort", "quick"], "unknown sort method");
    refuses(&["bench", "--solver", "sph"], "unknown solver");
    refuses(&["bench", "--particles", "0"], "positive counts");
    refuses(&["bench", "--set", "iterations"], "name=value");
    refuses(&["bench", "--set", "itrations=4"], "unknown parameter");
    refuses(
        &["bench", "--set", "iterations=1000"],
        "outside the valid range",
    );
}

#[test]
fn simulate_writes_csv_and_sidecar() {
    let dir = std::env::temp_dir().join(format!("tidepool-sim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("run.csv");
    for engine in [&["--cpu"][..], &[][..]] {
        let mut args = vec![
            "simulate",
            "--scene",
            "dam-break",
            "--particles",
            "500",
            "--seconds",
            "0.05",
            "--every",
            "0.025",
            "--out",
            csv.to_str().unwrap(),
            "--probe",
            "height:0.1,0.15",
            "--probe",
            "pressure:0.1,0.02,0.15",
        ];
        args.extend_from_slice(engine);
        let out = tidepool(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = std::fs::read_to_string(&csv).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("time,id,x,y,z,vx,vy,vz,rho,p"));
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        let n = rows.iter().filter(|r| r[0] == 0.0).count();
        assert!(n > 300, "{n} particles at t = 0");
        let times: std::collections::BTreeSet<String> =
            rows.iter().map(|r| format!("{:.3}", r[0])).collect();
        assert!(times.len() >= 3, "snapshots at {times:?}");
        assert!(rows
            .iter()
            .all(|r| r.len() == 10 && r.iter().all(|v| v.is_finite())));
        // The gauges: every frame, the column's height over its middle and the pressure near
        // its foot, which the collapse keeps between 0 and the still column's ρ0·g·H.
        let probes = std::fs::read_to_string(dir.join("run-probes.csv")).unwrap();
        let mut lines = probes.lines();
        assert_eq!(
            lines.next(),
            Some("time,height(0.1,0.15),pressure(0.1,0.02,0.15)")
        );
        let readings: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        assert!(readings.len() >= 3, "{} frames of gauges", readings.len());
        // At 500 particles the lattice is 7 layers of 0.3/8.4 m: the top layer's surface, half
        // a pitch above its centres, is what the gauge reads, not the preset's 0.3 m.
        let top = rows
            .iter()
            .filter(|r| r[0] == 0.0)
            .map(|r| r[3])
            .fold(f64::MIN, f64::max);
        let pitch = 0.3 / (n as f64).cbrt();
        let first = &readings[0];
        assert!(
            first[1] > top && first[1] < top + pitch,
            "height {} over a top layer at {top}",
            first[1]
        );
        let still = 1000.0 * 9.81 * (top + 0.5 * pitch);
        for r in &readings[1..] {
            assert!(
                r[2] > 0.0 && r[2] < still,
                "pressure {} at {} s",
                r[2],
                r[0]
            );
        }
        let meta: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
        assert_eq!(meta["scene"]["name"], "dam-break");
        assert!(meta["dt"].as_f64().unwrap() > 0.0);
        assert!(meta["adapter"].as_str().is_some());
    }
}

#[test]
fn simulate_refuses_probes_it_cannot_read() {
    for (probe, says) in [
        ("depth:1,2", "height:x,z or pressure:x,y,z"),
        ("height:1,nan", "height:x,z or pressure:x,y,z"),
        ("height:9,0.1", "outside the tank"),
    ] {
        let out = tidepool(&[
            "simulate",
            "--scene",
            "pool",
            "--particles",
            "300",
            "--seconds",
            "0.02",
            "--probe",
            probe,
            "--probes",
            "/dev/null",
            "--cpu",
        ]);
        assert!(!out.status.success(), "{probe} was accepted");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{probe}: {err}");
    }
}

#[test]
fn bench_reports_every_pass_for_both_solvers_and_sorts() {
    let report = json_report(&[
        "bench",
        "--particles",
        "2000",
        "--solver",
        "both",
        "--sort",
        "both",
        "--frames",
        "1",
        "--json",
    ]);
    let rows = report["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    let cases = [
        ("pbf", "counting"),
        ("pbf", "bitonic"),
        ("wcsph", "counting"),
        ("wcsph", "bitonic"),
    ];
    for (row, (solver, sort)) in rows.iter().zip(cases) {
        assert_eq!(
            (row["solver"].as_str(), row["sort"].as_str()),
            (Some(solver), Some(sort))
        );
        for field in [
            "ms_per_substep",
            "ns_per_particle_substep",
            "substeps_per_sim_second",
            "wall_ms_per_sim_second",
            "realtime",
            "bytes_per_particle",
        ] {
            assert!(row[field].as_f64().unwrap() > 0.0, "{field}: {row}");
        }
        for field in ["median_density_error", "max_density_error"] {
            let e = row[field].as_f64().unwrap();
            assert!(e.is_finite() && e.abs() < 1.0, "{field}: {row}");
        }
        if row["clock"] == "timestamp" {
            assert_eq!(row["passes"].as_array().unwrap().len(), 6);
        }
    }
    // PBF's step follows the flow, WCSPH's the speed of sound.
    assert!(rows[0]["substeps"].as_u64() < rows[2]["substeps"].as_u64());
}

#[test]
fn bench_runs_with_the_settings_it_is_given() {
    let report = json_report(&[
        "bench",
        "--particles",
        "2000",
        "--solver",
        "pbf",
        "--set",
        "iterations=3",
        "--set",
        "flow_cfl=1.5",
        "--frames",
        "1",
        "--json",
    ]);
    let row = &report["rows"][0];
    assert_eq!(row["iteration_cap"].as_u64(), Some(3), "{row}");
    assert!(row["iterations"].as_f64().unwrap() <= 3.0, "{row}");
}

#[test]
fn render_bench_times_every_method_pass_by_pass() {
    let report = json_report(&[
        "render-bench",
        "--particles",
        "1500",
        "--size",
        "160x120",
        "--settle",
        "2",
        "--frames",
        "1",
        "--whitewater",
        "--json",
    ]);
    let rows = report["rows"].as_array().unwrap();
    let modes: Vec<_> = rows.iter().map(|r| r["mode"].as_str().unwrap()).collect();
    assert_eq!(modes, tidepool::render::method::RenderMode::names());
    let passes = |mode: &str| {
        let row = rows.iter().find(|r| r["mode"] == mode).unwrap();
        row["passes"].as_array().unwrap().len()
    };
    // The shared scene pass, then the method's own.
    assert_eq!(passes("screen-space"), 7);
    let screen = rows.iter().find(|r| r["mode"] == "screen-space").unwrap();
    let whitewater = screen["passes"].as_array().unwrap().last().unwrap();
    assert_eq!(whitewater[0], "whitewater");
    assert!(whitewater[1].as_f64().unwrap() > 0.0, "its passes ran");
    assert_eq!(passes("particles"), 2);
    for row in rows {
        assert!(row["total_ms"].as_f64().unwrap() > 0.0);
    }
    refuses(&["render-bench", "--size", "10x0"], "WIDTHxHEIGHT");
}
