//! The benchmark's chart as SVG text, drawn by the page itself: GPU ms per frame as bars
//! stacked by pass (the render method's passes, then the solver's), one per run and grouped
//! by render method, then fps on the same rows. Sized for a phone: 585 units wide, text
//! large enough to read when it is shown at that width or a little less.

use super::report::{gpu_unavailable, Report, RunResult};
use crate::settings::grouped;
use std::fmt::Write;

pub const WIDTH: f64 = 585.0;
const LABEL_W: f64 = 150.0;
/// Room right of the longest bar for its value.
const VALUE_W: f64 = 56.0;
const ROW: f64 = 22.0;
const BAR: f64 = 15.0;
const FONT: f64 = 14.0;
const PAD: f64 = 10.0;
/// Colours for passes in the order the legend lists them: Okabe & Ito's eight, distinct for
/// colour-blind eyes, then lighter ones, so every pass of four render methods has its own.
const PALETTE: [&str; 12] = [
    "#56b4e9", "#e69f00", "#009e73", "#f0e442", "#cc79a7", "#d55e00", "#0072b2", "#b8b8b8",
    "#a6dcff", "#ffd08a", "#8fe3c0", "#f2b8de",
];
const SOLVER_COLOUR: &str = "#8c8cff";
const FPS_COLOUR: &str = "#4fc3a1";

/// The whole chart: `<svg>` with a `viewBox`, scaling to its container's width.
pub fn svg(report: &Report) -> String {
    let rows = rows(&report.runs);
    let mut body = String::new();
    let mut y = PAD;
    if report.gpu_measured() {
        y = gpu_section(&mut body, report, &rows, y);
    } else {
        y = heading(&mut body, "GPU time per frame", y);
        text(
            &mut body,
            PAD,
            y + FONT,
            "start",
            gpu_unavailable(report.timestamps),
        );
        y += ROW + PAD;
    }
    y = fps_section(&mut body, &rows, y + PAD);
    let height = y + PAD;
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {WIDTH} {height}\" \
         width=\"100%\" role=\"img\" aria-label=\"Benchmark: GPU time per pass and frames per \
         second of each run\" font-family=\"system-ui, sans-serif\" font-size=\"{FONT}\" \
         fill=\"currentColor\"><title>Tidepool benchmark on {}</title>{body}</svg>",
        escape(&report.adapter)
    )
}

/// A row of the chart: a render method's heading, or one of its runs.
enum Row<'a> {
    Group(&'a str),
    Run(&'a RunResult),
}

/// Runs grouped by render method, methods in the order they first ran.
fn rows(runs: &[RunResult]) -> Vec<Row<'_>> {
    let mut modes: Vec<&str> = Vec::new();
    for r in runs {
        if !modes.contains(&r.mode) {
            modes.push(r.mode);
        }
    }
    modes
        .into_iter()
        .flat_map(|m| {
            std::iter::once(Row::Group(m))
                .chain(runs.iter().filter(move |r| r.mode == m).map(Row::Run))
        })
        .collect()
}

/// `PBF · 1 500 · ×0.5`: the run within its method's group.
fn run_label(r: &RunResult) -> String {
    format!(
        "{} · {} · ×{}",
        r.solver.to_ascii_uppercase(),
        grouped(u64::from(r.particles)),
        crate::settings::shortest(r.scale)
    )
}

/// The segments of a run's GPU bar: each render pass, then the solver's passes as one.
fn segments(r: &RunResult) -> Vec<(String, f64)> {
    let render = r.render_gpu_ms.iter().flatten();
    let mut out: Vec<(String, f64)> = render.map(|(p, ms)| (p.to_string(), *ms)).collect();
    if let Some(ms) = r.solver_total_ms() {
        out.push(("solver".into(), ms));
    }
    out
}

fn gpu_section(out: &mut String, report: &Report, rows: &[Row<'_>], y: f64) -> f64 {
    let mut y = heading(out, "GPU time per frame (ms)", y);
    let (render, _) = report.passes();
    let mut legend: Vec<(&str, &str)> = render
        .iter()
        .enumerate()
        .map(|(i, p)| (*p, PALETTE[i % PALETTE.len()]))
        .collect();
    if report.runs.iter().any(|r| r.solver_gpu_ms.is_some()) {
        legend.push(("solver", SOLVER_COLOUR));
    }
    y = legend_rows(out, &legend, y);
    let colour = |pass: &str| {
        legend
            .iter()
            .find(|(p, _)| *p == pass)
            .map_or(PALETTE[0], |(_, c)| c)
    };
    let max = report
        .runs
        .iter()
        .map(|r| segments(r).iter().map(|s| s.1).sum::<f64>())
        .fold(0.0, f64::max);
    bars(out, rows, y, max, "ms", |out, r, y, scale| {
        let segments = segments(r);
        if segments.is_empty() {
            // No timestamps were read back during this run: not the same as taking no time.
            return (LABEL_W, "not timed".into());
        }
        let mut x = LABEL_W;
        let mut sum = 0.0;
        for (pass, ms) in segments {
            let w = ms.max(0.0) * scale;
            let _ = write!(
                out,
                "<rect class=\"bar\" data-pass=\"{}\" x=\"{x:.1}\" y=\"{y:.1}\" width=\"{w:.1}\" \
                 height=\"{BAR}\" fill=\"{}\"><title>{}: {pass} {ms:.2} ms</title></rect>",
                escape(&pass),
                colour(&pass),
                escape(&r.label())
            );
            x += w;
            sum += ms;
        }
        (x, format!("{sum:.2}"))
    })
}

fn fps_section(out: &mut String, rows: &[Row<'_>], y: f64) -> f64 {
    let y = heading(out, "Frames per second", y);
    let max = rows
        .iter()
        .filter_map(|row| match row {
            Row::Run(r) => Some(r.fps),
            Row::Group(_) => None,
        })
        .fold(0.0, f64::max);
    bars(out, rows, y, max, "fps", |out, r, y, scale| {
        let w = r.fps.max(0.0) * scale;
        let _ = write!(
            out,
            "<rect class=\"bar\" data-pass=\"fps\" x=\"{LABEL_W}\" y=\"{y:.1}\" width=\"{w:.1}\" \
             height=\"{BAR}\" fill=\"{FPS_COLOUR}\"><title>{}: {:.1} fps</title></rect>",
            escape(&r.label()),
            r.fps
        );
        (LABEL_W + w, format!("{:.1}", r.fps))
    })
}

/// The rows of one bar chart with its axis below; `bar` draws a run's bar at `y` with
/// `scale` units per value and returns where it ends and the value to print there.
fn bars(
    out: &mut String,
    rows: &[Row<'_>],
    mut y: f64,
    max: f64,
    unit: &str,
    bar: impl Fn(&mut String, &RunResult, f64, f64) -> (f64, String),
) -> f64 {
    let (step, top) = ticks(max);
    let scale = (WIDTH - LABEL_W - VALUE_W) / top;
    let first = y;
    for row in rows {
        match row {
            Row::Group(mode) => {
                let _ = write!(
                    out,
                    "<text x=\"{PAD}\" y=\"{:.1}\" font-weight=\"bold\">{}</text>",
                    y + FONT,
                    escape(mode)
                );
            }
            Row::Run(r) => {
                text(out, LABEL_W - 6.0, y + FONT - 1.0, "end", &run_label(r));
                let (end, value) = bar(out, r, y + (ROW - BAR) / 2.0, scale);
                text(out, end + 4.0, y + FONT - 1.0, "start", &value);
            }
        }
        y += ROW;
    }
    // The axis: a line, ticks with their values, and the unit.
    let _ = write!(
        out,
        "<g stroke=\"currentColor\" stroke-opacity=\"0.5\"><line x1=\"{LABEL_W}\" y1=\"{first:.1}\" \
         x2=\"{LABEL_W}\" y2=\"{y:.1}\"/><line x1=\"{LABEL_W}\" y1=\"{y:.1}\" x2=\"{:.1}\" \
         y2=\"{y:.1}\"/></g>",
        LABEL_W + top * scale
    );
    let mut t = 0.0;
    let mut i = 0;
    while t <= top + step * 1e-9 {
        let x = LABEL_W + t * scale;
        let _ = write!(
            out,
            "<line x1=\"{x:.1}\" y1=\"{y:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\" stroke=\"currentColor\" \
             stroke-opacity=\"0.5\"/>",
            y + 4.0
        );
        text(out, x, y + 4.0 + FONT, "middle", &tick_text(t, step));
        i += 1;
        t = step * f64::from(i);
    }
    text(out, WIDTH - PAD, y + 4.0 + 2.0 * FONT + 2.0, "end", unit);
    y + 4.0 + 2.0 * FONT + 6.0
}

/// A tick step of 1, 2 or 5 × 10ⁿ giving at most five intervals, and the axis's end.
fn ticks(max: f64) -> (f64, f64) {
    let max = if max.is_finite() && max > 0.0 {
        max
    } else {
        1.0
    };
    let raw = max / 5.0;
    // The power of ten at or below `raw`, by steps rather than log10 and powf, which would
    // bring f64 logarithms into the page for one axis.
    let mut pow = 1.0;
    while pow > raw {
        pow /= 10.0;
    }
    while pow * 10.0 <= raw {
        pow *= 10.0;
    }
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * pow)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * pow);
    (step, (max / step).ceil() * step)
}

fn tick_text(t: f64, step: f64) -> String {
    let mut decimals = 0;
    let mut scaled = step;
    while scaled < 1.0 - 1e-9 && decimals < 12 {
        scaled *= 10.0;
        decimals += 1;
    }
    format!("{t:.decimals$}")
}

fn heading(out: &mut String, title: &str, y: f64) -> f64 {
    let _ = write!(
        out,
        "<text x=\"{PAD}\" y=\"{:.1}\" font-size=\"{}\" font-weight=\"bold\">{}</text>",
        y + FONT + 2.0,
        FONT + 2.0,
        escape(title)
    );
    y + FONT + 2.0 + PAD
}

/// Swatches and names, wrapped to the chart's width.
fn legend_rows(out: &mut String, items: &[(&str, &str)], y: f64) -> f64 {
    let (mut x, mut y) = (PAD, y);
    for (name, colour) in items {
        // About 0.6 em per character.
        let w = 14.0 + 6.0 + name.chars().count() as f64 * FONT * 0.6 + 14.0;
        if x + w > WIDTH - PAD && x > PAD {
            x = PAD;
            y += ROW;
        }
        let _ = write!(
            out,
            "<rect x=\"{x:.1}\" y=\"{:.1}\" width=\"14\" height=\"14\" fill=\"{colour}\"/>",
            y + 3.0
        );
        text(out, x + 20.0, y + FONT, "start", name);
        x += w;
    }
    y + ROW + PAD / 2.0
}

fn text(out: &mut String, x: f64, y: f64, anchor: &str, s: &str) {
    let _ = write!(
        out,
        "<text x=\"{x:.1}\" y=\"{y:.1}\" text-anchor=\"{anchor}\">{}</text>",
        escape(s)
    );
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&#39;")
}

#[cfg(test)]
mod tests {
    use super::super::report::tests::report;
    use super::*;

    /// Attribute `name` of every element that has one, as numbers.
    fn numbers(svg: &str, element: &str, name: &str) -> Vec<f64> {
        svg.split(&format!("<{element} "))
            .skip(1)
            .filter_map(|e| {
                let at = e.find(&format!(" {name}=\""))? + name.len() + 3;
                e[at..].split('"').next()?.parse().ok()
            })
            .collect()
    }

    #[test]
    fn bars_stack_every_pass_and_scale_with_the_numbers() {
        let r = report(true);
        let svg = svg(&r);
        assert!(svg.starts_with("<svg ") && svg.ends_with("</svg>"));
        assert!(svg.contains(&format!("viewBox=\"0 0 {WIDTH} ")));
        // Per run: three render passes and the solver; then its fps bar.
        assert_eq!(svg.matches("class=\"bar\"").count(), 4 * 4 + 4);
        for words in [
            "GPU time per frame (ms)",
            "Frames per second",
            ">screen-space</text>",
            ">particles</text>",
            ">solver</text>",
            "PBF · 3 000 · ×0.5",
            ">7.50</text>",
            ">40.0</text>",
        ] {
            assert!(svg.contains(words), "the chart lacks {words}");
        }
        // Widths are proportional: the 40 fps bar is twice the 20 fps one.
        let fps: Vec<f64> = svg
            .split("<rect ")
            .filter(|e| e.contains("data-pass=\"fps\""))
            .filter_map(|e| e.split("width=\"").nth(1)?.split('"').next()?.parse().ok())
            .collect();
        assert_eq!(fps.len(), 4);
        // Rows by method: screen-space's PBF (20 fps) and WCSPH runs, then particles' PBF (40).
        let (w20, w40) = (fps[0], fps[2]);
        assert!((w40 / w20 - 2.0).abs() < 0.01, "{fps:?}");
        // Nothing runs off the chart's width.
        for x in numbers(&svg, "text", "x") {
            assert!((0.0..=WIDTH).contains(&x), "text at {x}");
        }
        let max_bar = numbers(&svg, "rect", "width")
            .into_iter()
            .fold(0.0, f64::max);
        assert!(LABEL_W + max_bar <= WIDTH - VALUE_W + 0.5, "{max_bar}");
    }

    #[test]
    fn methods_group_their_runs() {
        let svg = svg(&report(true));
        let heading = |m: &str| {
            svg.find(&format!("font-weight=\"bold\">{m}</text>"))
                .unwrap()
        };
        let (ss, pa) = (heading("screen-space"), heading("particles"));
        let wcsph = svg.find("WCSPH · 3 000").unwrap();
        assert!(
            ss < wcsph && wcsph < pa,
            "screen-space's runs sit under its heading"
        );
    }

    #[test]
    fn a_run_without_readings_says_so_instead_of_showing_zero() {
        let mut r = report(true);
        r.runs[1].render_gpu_ms = None;
        r.runs[1].solver_gpu_ms = None;
        let svg = svg(&r);
        assert_eq!(svg.matches(">not timed</text>").count(), 1);
        assert!(!svg.contains(">0.00</text>"));
        assert_eq!(svg.matches("class=\"bar\"").count(), 3 * 4 + 4);
    }

    #[test]
    fn without_gpu_times_the_chart_says_so_and_still_shows_fps() {
        let svg = svg(&report(false));
        assert!(svg.contains("this device has no timestamp queries"));
        assert_eq!(svg.matches("class=\"bar\"").count(), 4);
    }

    #[test]
    fn every_pass_of_many_methods_has_its_own_colour() {
        // The scene pass and the passes of four methods of 2–5 passes each.
        const NAMES: [&str; 12] = ["a", "b", "c", "d", "e", "f", "g", "h", "i", "j", "k", "l"];
        let mut r = report(true);
        for (run, names) in r.runs.iter_mut().zip(NAMES.chunks(3)) {
            run.render_gpu_ms = Some(names.iter().map(|n| (*n, 1.0)).collect());
        }
        let svg = svg(&r);
        let legend: Vec<&str> = svg
            .split("<rect x=")
            .skip(1)
            .filter_map(|e| e.split("fill=\"").nth(1)?.split('"').next())
            .collect();
        assert_eq!(
            legend.len(),
            NAMES.len() + 1,
            "every pass and the solver: {legend:?}"
        );
        let mut distinct = legend.clone();
        distinct.sort_unstable();
        distinct.dedup();
        assert_eq!(distinct.len(), legend.len(), "{legend:?}");
    }

    #[test]
    fn text_is_escaped_and_ticks_are_round() {
        let mut r = report(true);
        r.adapter = "<script>alert(1)</script> & co".into();
        let svg = svg(&r);
        assert!(!svg.contains("<script>"));
        assert!(svg.contains("&lt;script&gt;alert(1)&lt;/script&gt; &amp; co"));
        assert_eq!(ticks(6.5), (2.0, 8.0));
        assert_eq!(ticks(40.0), (10.0, 40.0));
        assert_eq!(ticks(0.37), (0.1, 0.4));
        assert_eq!(ticks(0.0), (0.2, 1.0));
        assert_eq!(ticks(f64::NAN), (0.2, 1.0));
        assert_eq!(tick_text(0.30000000000000004, 0.1), "0.3");
        assert_eq!(tick_text(20.0, 10.0), "20");
    }
}
