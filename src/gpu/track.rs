//! Every GPU buffer and texture Tidepool makes, counted while it lives and destroyed as soon
//! as its owner lets go of it. wgpu's WebGPU backend does not destroy a dropped buffer or
//! texture: its memory waits for the JS garbage collector, which after a few rebuilds or
//! resizes can hold gigabytes. Every allocation site makes a [`Buffer`] or a [`Texture`], so
//! [`live`] is the one count of what the app holds.

use std::ops::Deref;
use std::sync::atomic::{AtomicUsize, Ordering};

static BUFFERS: AtomicUsize = AtomicUsize::new(0);
static TEXTURES: AtomicUsize = AtomicUsize::new(0);

/// GPU buffers and textures alive in this process (on the web: this page's wasm module).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Live {
    pub buffers: usize,
    pub textures: usize,
}

pub fn live() -> Live {
    Live {
        buffers: BUFFERS.load(Ordering::Relaxed),
        textures: TEXTURES.load(Ordering::Relaxed),
    }
}

/// A buffer that is destroyed when dropped. It is not `Clone`: one owner decides when the
/// memory goes. Bind groups and caches may hold `wgpu::Buffer` clones of it as keys; those
/// see a destroyed buffer afterwards, never freed memory in use.
#[derive(Debug)]
pub struct Buffer(wgpu::Buffer);

impl Buffer {
    pub fn new(device: &wgpu::Device, desc: &wgpu::BufferDescriptor<'_>) -> Self {
        Self::count(device.create_buffer(desc))
    }

    pub fn init(device: &wgpu::Device, desc: &wgpu::util::BufferInitDescriptor<'_>) -> Self {
        use wgpu::util::DeviceExt;
        Self::count(device.create_buffer_init(desc))
    }

    fn count(buffer: wgpu::Buffer) -> Self {
        BUFFERS.fetch_add(1, Ordering::Relaxed);
        Self(buffer)
    }
}

impl Deref for Buffer {
    type Target = wgpu::Buffer;
    fn deref(&self) -> &wgpu::Buffer {
        &self.0
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        self.0.destroy();
        BUFFERS.fetch_sub(1, Ordering::Relaxed);
    }
}

/// A texture that is destroyed when dropped; see [`Buffer`].
#[derive(Debug)]
pub struct Texture(wgpu::Texture);

impl Texture {
    pub fn new(device: &wgpu::Device, desc: &wgpu::TextureDescriptor<'_>) -> Self {
        TEXTURES.fetch_add(1, Ordering::Relaxed);
        Self(device.create_texture(desc))
    }
}

impl Deref for Texture {
    type Target = wgpu::Texture;
    fn deref(&self) -> &wgpu::Texture {
        &self.0
    }
}

impl Drop for Texture {
    fn drop(&mut self) {
        self.0.destroy();
        TEXTURES.fetch_sub(1, Ordering::Relaxed);
    }
}
