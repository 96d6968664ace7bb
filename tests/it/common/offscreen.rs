//! Shared by the offscreen render tests: a colour target, reading a texture back, and
//! writing an image under `artifacts/` for a person to look at. Each test file uses a part.

use tidepool::gpu::GpuContext;

pub fn target(
    ctx: &GpuContext,
    size: (u32, u32),
    format: wgpu::TextureFormat,
) -> (tidepool::gpu::Texture, wgpu::TextureView) {
    let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
    tidepool::gpu::texture(&ctx.device, "offscreen", size, format, usage)
}

/// Every texel of a 2D or 3D `texture` of `bytes_per_texel`, as `T`s, x fastest.
pub fn read_texture<T: bytemuck::Pod>(
    ctx: &GpuContext,
    texture: &wgpu::Texture,
    bytes_per_texel: u32,
) -> Vec<T> {
    pollster::block_on(tidepool::gpu::read_texture(
        &ctx.device,
        &ctx.queue,
        texture,
        bytes_per_texel,
    ))
    .unwrap()
}

/// An IEEE half as f32.
pub fn half(bits: u16) -> f32 {
    let sign = if bits & 0x8000 != 0 { -1.0 } else { 1.0 };
    let exp = i32::from((bits >> 10) & 0x1f);
    let frac = f32::from(bits & 0x3ff);
    sign * match exp {
        0 => frac * 2f32.powi(-24),
        31 => f32::INFINITY,
        e => (1.0 + frac / 1024.0) * 2f32.powi(e - 15),
    }
}

pub fn save_png(name: &str, size: (u32, u32), pixels: &[[u8; 4]]) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("artifacts");
    std::fs::create_dir_all(&dir).unwrap();
    write_png(&dir.join(name), size, pixels);
}

pub fn write_png(path: &std::path::Path, (width, height): (u32, u32), pixels: &[[u8; 4]]) {
    let file = std::fs::File::create(path).unwrap();
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header()
        .unwrap()
        .write_image_data(bytemuck::cast_slice(pixels))
        .unwrap();
}

/// Draws `frame` with `renderer` into a new offscreen target of `size` (a 4-byte `format`)
/// and reads its pixels back, waiting for the frame's timestamps too.
pub fn draw(
    ctx: &GpuContext,
    renderer: &mut tidepool::render::Renderer,
    size: (u32, u32),
    format: wgpu::TextureFormat,
    frame: &tidepool::render::Frame<'_>,
) -> Vec<[u8; 4]> {
    let (target, view) = target(ctx, size, format);
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    renderer.render(ctx, &mut encoder, &view, size, frame);
    ctx.queue.submit([encoder.finish()]);
    renderer.after_submit();
    ctx.wait_idle();
    read_texture(ctx, &target, 4)
}

/// The current render method's intermediate texture called `name`.
pub fn intermediate<'a>(renderer: &'a tidepool::render::Renderer, name: &str) -> &'a wgpu::Texture {
    renderer
        .method()
        .unwrap()
        .intermediates()
        .into_iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| t)
        .unwrap()
}

/// The screen-space water's view-space normals, one per pixel (zero where there is none).
pub fn read_normals(ctx: &GpuContext, renderer: &tidepool::render::Renderer) -> Vec<glam::Vec3> {
    let halves: Vec<u16> = read_texture(ctx, intermediate(renderer, "normals"), 8);
    halves
        .chunks(4)
        .map(|c| glam::Vec3::new(half(c[0]), half(c[1]), half(c[2])))
        .collect()
}
