//! `tidepool render-bench`: per-pass GPU time of every render method at a fixed particle count
//! and resolution, offscreen on the default adapter.

use serde::Serialize;
use tidepool::gpu::GpuContext;
use tidepool::render::camera::OrbitCamera;
use tidepool::render::method::RenderMode;
use tidepool::render::{Frame, Renderer};
use tidepool::scene::preset;
use tidepool::sim::Simulation;

#[derive(clap::Args)]
pub struct Args {
    /// Particles in the dam break that is drawn.
    #[arg(long, default_value_t = 16000)]
    particles: u32,
    /// Target size, WIDTHxHEIGHT pixels.
    #[arg(long, default_value = "1280x720")]
    size: String,
    /// Simulated frames before drawing, so the water has left its starting box.
    #[arg(long, default_value_t = 20)]
    settle: u32,
    /// Draw without the water's shadow and caustics on the floor.
    #[arg(long)]
    no_shadows: bool,
    /// Draw the screen-space water's particles as ellipsoids (anisotropic splats).
    #[arg(long)]
    anisotropy: bool,
    /// Draw the screen-space water's whitewater; the water then moves on a 60th of a second
    /// between drawn frames, and the screen-space view draws the settling frames too.
    #[arg(long)]
    whitewater: bool,
    /// Write the last frame of each method as DIR/render-<method>.png.
    #[arg(long, value_name = "DIR")]
    images: Option<std::path::PathBuf>,
    #[command(flatten)]
    timing: crate::Timing,
}

#[derive(Serialize)]
struct Row {
    mode: &'static str,
    /// (pass, mean GPU ms per frame)
    passes: Vec<(&'static str, f64)>,
    total_ms: f64,
}

#[derive(Serialize)]
struct Report {
    adapter: String,
    particles: u32,
    size: (u32, u32),
    rows: Vec<Row>,
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("--size must be WIDTHxHEIGHT within 1..=8192, got \"{s}\"");
    let (w, h) = s.split_once('x').ok_or_else(bad)?;
    let w: u32 = w.parse().map_err(|_| bad())?;
    let h: u32 = h.parse().map_err(|_| bad())?;
    if !(1..=8192).contains(&w) || !(1..=8192).contains(&h) {
        return Err(bad());
    }
    Ok((w, h))
}

pub fn run(args: Args) -> Result<(), String> {
    let size = parse_size(&args.size)?;
    if let Some(dir) = &args.images {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("could not make {}: {e}", dir.display()))?;
    }
    let frames = args.timing.frames()?;
    let ctx = GpuContext::native().map_err(|e| e.to_string())?;
    if !ctx.timestamps {
        return Err(format!(
            "{} has no timestamp queries, so render passes cannot be timed",
            ctx.adapter_name()
        ));
    }
    let mut scene = preset("dam-break").ok_or("the dam-break preset is missing")?;
    scene.particles = Some(args.particles);
    let setup = scene.setup().map_err(|e| e.to_string())?;
    let mut solver = Simulation::gpu(&ctx, &setup).map_err(|e| e.to_string())?;
    let format = wgpu::TextureFormat::Rgba8UnormSrgb;
    let (target, view) = tidepool::gpu::texture(
        &ctx.device,
        "render bench target",
        size,
        format,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
    );
    let camera = OrbitCamera::framing(solver.container(), size.0 as f32 / size.1 as f32);
    let mut renderers: Vec<Renderer> = RenderMode::all()
        .map(|mode| {
            let mut renderer = Renderer::new(&ctx, format);
            renderer.style.mode = mode;
            renderer.style.shadows = !args.no_shadows;
            renderer.style.fluid.anisotropic = args.anisotropy;
            renderer.style.fluid.whitewater = args.whitewater;
            renderer.set_profiling(true);
            renderer
        })
        .collect();
    let draw = |renderer: &mut Renderer, solver: &mut Simulation| -> Result<(), String> {
        let particles = solver
            .gpu_buffers()
            .ok_or("the GPU simulation has no buffers")?;
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        renderer.render(
            &ctx,
            &mut encoder,
            &view,
            size,
            &Frame {
                camera: &camera,
                container: solver.container(),
                particles,
                count: solver.particle_count(),
                particle_radius: 0.5 * solver.spacing(),
                field: tidepool::render::volume::FieldSource::of(solver),
                obstacles: solver.obstacles(),
                time: solver.time(),
            },
        );
        ctx.queue.submit([encoder.finish()]);
        renderer.after_submit();
        // Whitewater is shed by moving water, so the water moves on between its frames.
        if args.whitewater {
            solver.step(1.0 / 60.0);
        }
        solver.wait_idle();
        Ok(())
    };
    for _ in 0..args.settle {
        if args.whitewater {
            // The screen-space view draws the settling frames, so whitewater gathers.
            draw(&mut renderers[RenderMode::default().index()], &mut solver)?;
        } else {
            solver.step(1.0 / 60.0);
        }
    }
    solver.wait_idle();
    let mut rows = Vec::new();
    for (mode, renderer) in RenderMode::all().zip(&mut renderers) {
        let mut sums: Vec<(&'static str, f64)> = Vec::new();
        for frame in 0..frames + 2 {
            draw(renderer, &mut solver)?;
            let t = renderer.timings().ok_or("no render timings came back")?;
            if frame < 2 {
                continue;
            }
            if sums.is_empty() {
                sums = t.stages.iter().map(|(n, _)| (*n, 0.0)).collect();
            }
            for (sum, (_, ms)) in sums.iter_mut().zip(&t.stages) {
                sum.1 += ms / f64::from(frames);
            }
        }
        if let Some(dir) = &args.images {
            let path = dir.join(format!("render-{}.png", mode.name()));
            write_png(&ctx, &target, &path)?;
        }
        rows.push(Row {
            mode: mode.name(),
            total_ms: sums.iter().map(|(_, ms)| ms).sum(),
            passes: sums,
        });
    }
    let report = Report {
        adapter: ctx.adapter_name(),
        particles: solver.particle_count(),
        size,
        rows,
    };
    if args.timing.json(&report)? {
        return Ok(());
    }
    println!("adapter: {}", report.adapter);
    println!(
        "{} particles at {}x{}, GPU ms per frame (mean of {} frames)",
        report.particles, size.0, size.1, frames
    );
    for row in &report.rows {
        println!(
            "{:>12}: {:8.2} ms  ({})",
            row.mode,
            row.total_ms,
            crate::passes_text(&row.passes, 2)
        );
    }
    Ok(())
}

/// Reads `texture` (RGBA8) back and writes it to `path`.
fn write_png(
    ctx: &GpuContext,
    texture: &wgpu::Texture,
    path: &std::path::Path,
) -> Result<(), String> {
    let (w, h) = (texture.width(), texture.height());
    let pixels: Vec<u8> = pollster::block_on(tidepool::gpu::read_texture(
        &ctx.device,
        &ctx.queue,
        texture,
        4,
    ))
    .map_err(|e| format!("could not read the frame back: {e}"))?;
    let fail = |e: &dyn std::fmt::Display| format!("could not write {}: {e}", path.display());
    let file = std::fs::File::create(path).map_err(|e| fail(&e))?;
    let mut png = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    png.set_color(png::ColorType::Rgba);
    png.set_depth(png::BitDepth::Eight);
    png.write_header()
        .and_then(|mut writer| writer.write_image_data(&pixels))
        .map_err(|e| fail(&e))
}
