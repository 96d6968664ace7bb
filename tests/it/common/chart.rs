//! SVG line charts of a test's measurements against an experiment's, written under
//! `artifacts/` (the README and `docs/VALIDATION.md` show the copies in `docs/`).

/// One plotted series: `(x, y)` points drawn as a line, or as dots for an experiment.
pub struct Series {
    pub label: String,
    pub colour: &'static str,
    pub points: Vec<(f32, f32)>,
    pub dots: bool,
}

pub struct Chart {
    pub title: String,
    pub x_label: &'static str,
    pub y_label: &'static str,
    pub x: (f32, f32),
    pub y: (f32, f32),
    pub series: Vec<Series>,
}

impl Chart {
    pub fn svg(&self) -> String {
        let (w, plot_h, pad) = (620.0f32, 340.0f32, 48.0f32);
        // The legend goes under the plot, two entries a row.
        let rows = self.series.len().div_ceil(2) as f32;
        let h = plot_h + 16.0 * rows + 12.0;
        let sx = |v: f32| pad + (v - self.x.0) / (self.x.1 - self.x.0) * (w - 1.6 * pad);
        let sy =
            |v: f32| plot_h - pad - (v - self.y.0) / (self.y.1 - self.y.0) * (plot_h - 1.8 * pad);
        let mut svg = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
             font-family=\"sans-serif\" font-size=\"12\">\n\
             <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
             <text x=\"{}\" y=\"18\" text-anchor=\"middle\" font-size=\"13\">{}</text>\n",
            w / 2.0,
            escape(&self.title)
        );
        for k in 0..=5 {
            let (vx, vy) = (
                self.x.0 + (self.x.1 - self.x.0) * k as f32 / 5.0,
                self.y.0 + (self.y.1 - self.y.0) * k as f32 / 5.0,
            );
            svg += &format!(
                "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#ddd\"/>\
                 <text x=\"{0}\" y=\"{3}\" text-anchor=\"middle\">{4}</text>\n\
                 <line x1=\"{5}\" y1=\"{6}\" x2=\"{7}\" y2=\"{6}\" stroke=\"#ddd\"/>\
                 <text x=\"{8}\" y=\"{9}\" text-anchor=\"end\">{10}</text>\n",
                sx(vx),
                sy(self.y.0),
                sy(self.y.1),
                plot_h - pad + 16.0,
                short(vx),
                sx(self.x.0),
                sy(vy),
                sx(self.x.1),
                sx(self.x.0) - 6.0,
                sy(vy) + 4.0,
                short(vy),
            );
        }
        svg += &format!(
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n\
             <text x=\"12\" y=\"{}\" transform=\"rotate(-90 12 {})\" text-anchor=\"middle\">{}</text>\n",
            sx(0.5 * (self.x.0 + self.x.1)),
            plot_h - 8.0,
            escape(self.x_label),
            sy(0.5 * (self.y.0 + self.y.1)),
            sy(0.5 * (self.y.0 + self.y.1)),
            escape(self.y_label)
        );
        for (i, s) in self.series.iter().enumerate() {
            if s.dots {
                for &(x, y) in &s.points {
                    svg += &format!(
                        "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"1.6\" fill=\"{}\"/>\n",
                        sx(x),
                        sy(y),
                        s.colour
                    );
                }
            } else {
                let points: Vec<String> = s
                    .points
                    .iter()
                    .map(|&(x, y)| format!("{:.1},{:.1}", sx(x), sy(y)))
                    .collect();
                svg += &format!(
                    "<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.8\" points=\"{}\"/>\n",
                    s.colour,
                    points.join(" ")
                );
            }
            svg += &format!(
                "<text x=\"{}\" y=\"{}\" fill=\"{}\" font-size=\"11\">{}{}</text>\n",
                12.0 + (w / 2.0) * (i % 2) as f32,
                plot_h + 8.0 + 16.0 * (i / 2) as f32,
                s.colour,
                if s.dots { "● " } else { "— " },
                escape(&s.label)
            );
        }
        svg + "</svg>\n"
    }

    /// Writes the chart to `artifacts/<name>`.
    pub fn write(&self, name: &str) {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("artifacts");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(name), self.svg()).unwrap();
    }
}

/// `text` as SVG text holds it.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A tick label: as few digits as the value needs.
fn short(v: f32) -> String {
    let s = format!("{v:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}
