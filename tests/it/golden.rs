//! Golden images: every render method (and the screen-space water once more, with
//! anisotropic splats) draws fixed scenes offscreen on the native adapter
//! (lavapipe on CI), and each image is compared with the reference committed under
//! `tests/golden/`, so a change that alters the look fails here. The particles come from
//! the CPU twin, which is deterministic, so only rendering can change the picture.
//!
//! Tolerance: a mean absolute error of at most [`MEAN_LEVELS`] (of 255, over every channel
//! of every pixel); no pixel off by more than [`WORST_LEVELS`] in any channel; and at most
//! [`OUTLIERS`] of the pixels off by more than [`MAX_LEVELS`] (rasterisation at a silhouette
//! may flip single pixels between adapters).
//! `TIDEPOOL_BLESS=1 cargo test --test it golden::` writes new references after a deliberate
//! change; look at them before committing.

use crate::common;
use crate::common::offscreen;
use crate::common::still;

use std::path::PathBuf;
use still::still;
use tidepool::render::method::RenderMode;
use tidepool::render::Renderer;

const SIZE: (u32, u32) = (256, 192);
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const MEAN_LEVELS: f64 = 0.5;
const MAX_LEVELS: u8 = 16;
const OUTLIERS: f64 = 0.001;
const WORST_LEVELS: u8 = 64;

fn golden(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(format!("{name}.png"))
}

fn load_png(path: &PathBuf) -> Option<Vec<[u8; 4]>> {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).ok()?));
    let mut reader = decoder.read_info().ok()?;
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).ok()?;
    if (info.width, info.height) != SIZE || info.color_type != png::ColorType::Rgba {
        return None;
    }
    Some(bytemuck::cast_slice(&buf[..info.buffer_size()]).to_vec())
}

/// (mean absolute error in levels, share of pixels off by more than MAX_LEVELS, worst)
fn compare(a: &[[u8; 4]], b: &[[u8; 4]]) -> (f64, f64, u8) {
    let (mut sum, mut outliers, mut worst) = (0u64, 0usize, 0u8);
    for (p, q) in a.iter().zip(b) {
        let d = (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0);
        sum += (0..3).map(|c| u64::from(p[c].abs_diff(q[c]))).sum::<u64>();
        outliers += usize::from(d > MAX_LEVELS);
        worst = worst.max(d);
    }
    let n = a.len() as f64;
    (sum as f64 / (3.0 * n), outliers as f64 / n, worst)
}

#[test]
fn every_render_method_matches_its_golden_images() {
    let ctx = common::gpu();
    let bless = std::env::var_os("TIDEPOOL_BLESS").is_some();
    // A splash mid-flight, and a starting layout with every kind of obstacle.
    let stills = [
        ("dam-break", still("dam-break", 3000, 20)),
        ("obstacle-course", still("obstacle-course", 3000, 0)),
    ];
    let mut failures = Vec::new();
    for (scene_name, s) in &stills {
        let camera = s.camera(SIZE);
        let looks = RenderMode::all()
            .map(|mode| (mode, false, mode.name().to_string()))
            .chain(std::iter::once((
                RenderMode::default(),
                true,
                format!("{}-anisotropic", RenderMode::default().name()),
            )));
        for (mode, anisotropic, look) in looks {
            let mut renderer = Renderer::new(&ctx, FORMAT);
            renderer.style.mode = mode;
            renderer.style.fluid.anisotropic = anisotropic;
            let image = s.draw(&ctx, &mut renderer, &camera, SIZE, FORMAT);
            let name = format!("{scene_name}-{look}");
            offscreen::save_png(&format!("golden-{name}.png"), SIZE, &image);
            let path = golden(&name);
            if bless {
                std::fs::create_dir_all(path.parent().unwrap()).unwrap();
                offscreen::write_png(&path, SIZE, &image);
                continue;
            }
            let Some(reference) = load_png(&path) else {
                failures.push(format!(
                    "{name}: no reference at {} (TIDEPOOL_BLESS=1 writes it)",
                    path.display()
                ));
                continue;
            };
            let (mean, outliers, worst) = compare(&image, &reference);
            println!(
                "{name}: mean error {mean:.3} levels, {:.3}% of pixels over {MAX_LEVELS}, worst {worst}",
                100.0 * outliers
            );
            if mean > MEAN_LEVELS || outliers > OUTLIERS || worst > WORST_LEVELS {
                failures.push(format!(
                    "{name}: mean error {mean:.3} levels (at most {MEAN_LEVELS}), {:.3}% of \
                     pixels over {MAX_LEVELS} levels (at most {:.1}%), worst {worst} (at most \
                     {WORST_LEVELS}); the new image is artifacts/golden-{name}.png",
                    100.0 * outliers,
                    100.0 * OUTLIERS
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_comparison_sees_a_changed_look() {
    let a = vec![[40u8, 80, 160, 255]; 1000];
    let mut b = a.clone();
    assert_eq!(compare(&a, &b), (0.0, 0.0, 0));
    // A slightly different water colour everywhere: over the mean tolerance.
    for p in &mut b {
        p[2] += 2;
    }
    assert!(compare(&a, &b).0 > MEAN_LEVELS);
    // One pixel in a thousand a little off is within it, two are not; one far off is not.
    let mut c = a.clone();
    c[0] = [80, 120, 200, 255];
    let (_, outliers, worst) = compare(&a, &c);
    assert!(outliers <= OUTLIERS && worst <= WORST_LEVELS);
    c[1] = [80, 120, 200, 255];
    assert!(compare(&a, &c).1 > OUTLIERS);
    let mut d = a.clone();
    d[0] = [255, 255, 255, 255];
    assert!(compare(&a, &d).2 > WORST_LEVELS);
}
