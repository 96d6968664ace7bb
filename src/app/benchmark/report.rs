//! What a benchmark measured: one result per run, the whole as CSV, and a short summary a
//! user can paste.

use crate::settings::grouped;
use serde::Serialize;

/// GPU milliseconds per pass, in pipeline order.
pub type PassMs = Vec<(&'static str, f64)>;

/// One run's numbers, means over its measured frames.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct RunResult {
    pub mode: &'static str,
    pub solver: &'static str,
    /// The particle budget asked for.
    pub particles: u32,
    /// Particles the scene was filled with.
    pub count: u32,
    pub scale: f32,
    /// Drawing-buffer size, device pixels.
    pub canvas: [u32; 2],
    pub frames: u32,
    pub fps: f64,
    pub frame_ms: f64,
    /// Solver substeps per frame.
    pub substeps: f64,
    /// Simulated seconds per wall second.
    pub realtime: f64,
    /// GPU ms per render pass (the scene pass first), where timestamps were read back.
    pub render_gpu_ms: Option<PassMs>,
    /// GPU ms per solver pass over a frame's substeps.
    pub solver_gpu_ms: Option<PassMs>,
}

impl RunResult {
    pub fn render_total_ms(&self) -> Option<f64> {
        self.render_gpu_ms.as_ref().map(total)
    }

    pub fn solver_total_ms(&self) -> Option<f64> {
        self.solver_gpu_ms.as_ref().map(total)
    }

    /// `screen-space, PBF, 3 000 particles, scale 0.5`.
    pub fn label(&self) -> String {
        describe(self.mode, self.solver, self.particles, self.scale)
    }
}

fn total(passes: &PassMs) -> f64 {
    passes.iter().map(|(_, ms)| ms).sum()
}

/// How a run is named in progress and summaries.
pub fn describe(mode: &str, solver: &str, particles: u32, scale: f32) -> String {
    format!(
        "{mode}, {}, {} particles, scale {}",
        solver.to_ascii_uppercase(),
        grouped(u64::from(particles)),
        crate::settings::shortest(scale)
    )
}

#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Report {
    pub adapter: String,
    /// Whether the device has timestamp queries; without them only fps and frame times are
    /// measured.
    pub timestamps: bool,
    pub scene: &'static str,
    pub frames: u32,
    pub warmup: u32,
    /// What was changed from the options, in words.
    pub notices: Vec<String>,
    pub runs: Vec<RunResult>,
}

/// Columns every row has, before one per pass.
const COLUMNS: [&str; 15] = [
    "adapter",
    "mode",
    "solver",
    "particles",
    "count",
    "scale",
    "width",
    "height",
    "frames",
    "fps",
    "frame_ms",
    "substeps",
    "realtime",
    "render_gpu_ms",
    "solver_gpu_ms",
];

impl Report {
    /// Every render pass and every solver pass any run timed, in the order first seen.
    pub fn passes(&self) -> (Vec<&'static str>, Vec<&'static str>) {
        let union = |f: fn(&RunResult) -> Option<&PassMs>| {
            let mut names = Vec::new();
            for p in self.runs.iter().filter_map(f).flatten() {
                if !names.contains(&p.0) {
                    names.push(p.0);
                }
            }
            names
        };
        (
            union(|r| r.render_gpu_ms.as_ref()),
            union(|r| r.solver_gpu_ms.as_ref()),
        )
    }

    /// A header and one row per run; GPU columns are empty where no timings were read back.
    pub fn csv(&self) -> String {
        let (render, solver) = self.passes();
        let mut header: Vec<String> = COLUMNS.iter().map(|c| c.to_string()).collect();
        // Pass names may have spaces ("fluid depth"); column names are one word.
        let column = |group: &str, p: &str| format!("{group}_{}_ms", p.replace(' ', "_"));
        header.extend(render.iter().map(|p| column("render", p)));
        header.extend(solver.iter().map(|p| column("solver", p)));
        let mut out = row(&header);
        let ms = |x: Option<f64>| x.map_or(String::new(), |x| format!("{x:.4}"));
        let pass = |passes: &Option<PassMs>, name: &str| {
            ms(passes
                .as_ref()
                .and_then(|p| p.iter().find(|(n, _)| *n == name).map(|(_, ms)| *ms)))
        };
        for r in &self.runs {
            let mut cells = vec![
                self.adapter.clone(),
                r.mode.to_string(),
                r.solver.to_string(),
                r.particles.to_string(),
                r.count.to_string(),
                crate::settings::shortest(r.scale).to_string(),
                r.canvas[0].to_string(),
                r.canvas[1].to_string(),
                r.frames.to_string(),
                format!("{:.2}", r.fps),
                format!("{:.3}", r.frame_ms),
                format!("{:.2}", r.substeps),
                format!("{:.4}", r.realtime),
                ms(r.render_total_ms()),
                ms(r.solver_total_ms()),
            ];
            cells.extend(render.iter().map(|p| pass(&r.render_gpu_ms, p)));
            cells.extend(solver.iter().map(|p| pass(&r.solver_gpu_ms, p)));
            out.push_str(&row(&cells));
        }
        out
    }

    /// A few lines a user can paste: the device, then each method's and each solver's mean
    /// over the runs that used it, then the fastest and slowest run.
    pub fn share_text(&self) -> String {
        let mut lines = vec![format!(
            "Tidepool benchmark on {}: {} runs of {} frames, {} scene.",
            if self.adapter.is_empty() {
                "a WebGPU adapter"
            } else {
                &self.adapter
            },
            self.runs.len(),
            self.frames,
            self.scene
        )];
        for (m, runs) in grouped_by(&self.runs, |r| r.mode) {
            let gpu = mean(runs.iter().filter_map(|r| r.render_total_ms()));
            lines.push(format!(
                "{m}: {:.1} fps{}",
                mean(runs.iter().map(|r| r.fps)).unwrap_or(0.0),
                gpu.map_or(String::new(), |ms| format!(", GPU render {ms:.2} ms"))
            ));
        }
        for (s, runs) in grouped_by(&self.runs, |r| r.solver) {
            let gpu = mean(runs.iter().filter_map(|r| r.solver_total_ms()));
            lines.push(format!(
                "{}: realtime {:.2}{}",
                s.to_ascii_uppercase(),
                mean(runs.iter().map(|r| r.realtime)).unwrap_or(0.0),
                gpu.map_or(String::new(), |ms| format!(
                    ", GPU solver {ms:.2} ms per frame"
                ))
            ));
        }
        let by_fps = |a: &&RunResult, b: &&RunResult| a.fps.total_cmp(&b.fps);
        let extremes = self
            .runs
            .iter()
            .max_by(by_fps)
            .zip(self.runs.iter().min_by(by_fps));
        if let Some((fast, slow)) = extremes.filter(|(f, s)| f.fps > s.fps) {
            lines.push(format!("Fastest: {} at {:.1} fps.", fast.label(), fast.fps));
            lines.push(format!("Slowest: {} at {:.1} fps.", slow.label(), slow.fps));
        }
        if !self.gpu_measured() {
            lines.push(gpu_unavailable(self.timestamps).into());
        }
        lines.join("\n")
    }

    /// Whether any run has GPU times.
    pub fn gpu_measured(&self) -> bool {
        self.runs
            .iter()
            .any(|r| r.render_gpu_ms.is_some() || r.solver_gpu_ms.is_some())
    }
}

/// Why a report has no GPU times.
pub fn gpu_unavailable(timestamps: bool) -> &'static str {
    if timestamps {
        "GPU times unavailable: no timestamps were read back during the runs."
    } else {
        "GPU times unavailable: this device has no timestamp queries."
    }
}

/// `runs` grouped by `key`, the groups in the order their keys first appear.
fn grouped_by(
    runs: &[RunResult],
    key: fn(&RunResult) -> &'static str,
) -> Vec<(&'static str, Vec<&RunResult>)> {
    let mut groups: Vec<(&str, Vec<&RunResult>)> = Vec::new();
    for r in runs {
        match groups.iter_mut().find(|(k, _)| *k == key(r)) {
            Some((_, group)) => group.push(r),
            None => groups.push((key(r), vec![r])),
        }
    }
    groups
}

fn mean(values: impl Iterator<Item = f64>) -> Option<f64> {
    let (sum, n) = values.fold((0.0, 0u32), |(s, n), x| (s + x, n + 1));
    (n > 0).then(|| sum / f64::from(n))
}

/// One CSV line; a cell with a comma, quote or line break is quoted.
fn row(cells: &[String]) -> String {
    let quoted: Vec<String> = cells
        .iter()
        .map(|c| {
            if c.contains([',', '"', '\n', '\r']) {
                format!("\"{}\"", c.replace('"', "\"\""))
            } else {
                c.clone()
            }
        })
        .collect();
    format!("{}\n", quoted.join(","))
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    pub fn run(mode: &'static str, solver: &'static str, fps: f64, gpu: bool) -> RunResult {
        RunResult {
            mode,
            solver,
            particles: 3_000,
            count: 2_989,
            scale: 0.5,
            canvas: [480, 320],
            frames: 20,
            fps,
            frame_ms: 1000.0 / fps,
            substeps: 4.0,
            realtime: 0.5,
            render_gpu_ms: gpu.then(|| vec![("scene", 0.5), (mode, 2.0), ("fluid depth", 1.0)]),
            solver_gpu_ms: gpu.then(|| vec![("sort", 1.0), ("density", 3.0)]),
        }
    }

    pub fn report(gpu: bool) -> Report {
        Report {
            adapter: "Test GPU".into(),
            timestamps: gpu,
            scene: "dam-break",
            frames: 20,
            warmup: 5,
            notices: Vec::new(),
            runs: vec![
                run("screen-space", "pbf", 20.0, gpu),
                run("particles", "pbf", 40.0, gpu),
                run("screen-space", "wcsph", 10.0, gpu),
                run("particles", "wcsph", 30.0, gpu),
            ],
        }
    }

    #[test]
    fn the_csv_has_a_header_and_one_row_per_run_with_every_pass() {
        let csv = report(true).csv();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 5);
        let header: Vec<&str> = lines[0].split(',').collect();
        assert_eq!(&header[..4], ["adapter", "mode", "solver", "particles"]);
        for col in [
            "render_scene_ms",
            "render_screen-space_ms",
            "render_particles_ms",
            "solver_sort_ms",
            "solver_density_ms",
        ] {
            assert!(header.contains(&col), "{col} missing from {header:?}");
        }
        for line in &lines[1..] {
            assert_eq!(line.split(',').count(), header.len(), "{line}");
        }
        let first: Vec<&str> = lines[1].split(',').collect();
        let at = |name: &str| first[header.iter().position(|h| *h == name).unwrap()];
        assert_eq!(at("fps"), "20.00");
        assert_eq!(at("render_gpu_ms"), "3.5000");
        assert_eq!(at("render_fluid_depth_ms"), "1.0000");
        assert_eq!(at("solver_gpu_ms"), "4.0000");
        // A pass this run's method does not have is an empty cell, not a zero.
        assert_eq!(at("render_particles_ms"), "");
        assert_eq!(at("scale"), "0.5");
        assert_eq!(at("adapter"), "Test GPU");
    }

    #[test]
    fn without_timestamps_the_gpu_columns_are_empty_and_the_summary_says_why() {
        let r = report(false);
        let csv = r.csv();
        assert_eq!(
            csv.lines().next().unwrap().split(',').count(),
            COLUMNS.len()
        );
        assert!(csv.lines().nth(1).unwrap().ends_with(",,"));
        let text = r.share_text();
        assert!(text.contains("no timestamp queries"), "{text}");
        assert!(!text.contains("GPU render"), "{text}");
    }

    #[test]
    fn the_share_text_sums_up_each_method_and_solver() {
        let text = report(true).share_text();
        for words in [
            "Tidepool benchmark on Test GPU: 4 runs of 20 frames, dam-break scene.",
            "screen-space: 15.0 fps, GPU render 3.50 ms",
            "particles: 35.0 fps",
            "PBF: realtime 0.50, GPU solver 4.00 ms per frame",
            "WCSPH",
            "Fastest: particles, PBF, 3 000 particles, scale 0.5 at 40.0 fps.",
            "Slowest: screen-space, WCSPH",
        ] {
            assert!(text.contains(words), "{text}\nlacks {words}");
        }
        assert!(text.lines().count() <= 8, "a share text stays short");
    }

    #[test]
    fn an_adapter_name_with_a_comma_stays_one_cell() {
        let mut r = report(true);
        r.adapter = "Vendor, \"Model\"".into();
        let csv = r.csv();
        let row = csv.lines().nth(1).unwrap();
        assert!(
            row.starts_with("\"Vendor, \"\"Model\"\"\",screen-space,"),
            "{row}"
        );
    }

    #[test]
    fn cells_that_need_it_are_quoted() {
        assert_eq!(
            row(&["a,b".into(), "say \"hi\"".into(), "c".into()]),
            "\"a,b\",\"say \"\"hi\"\"\",c\n"
        );
        assert_eq!(grouped(12_000), "12 000");
        assert_eq!(grouped(999), "999");
        assert_eq!(grouped(1_234_567), "1 234 567");
    }
}
