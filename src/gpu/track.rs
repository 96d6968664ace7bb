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

/// `$name`, a `$inner` counted in `$count` while it lives and destroyed when dropped.
macro_rules! tracked {
    ($(#[$doc:meta])* $name:ident($inner:ty), $count:ident) => {
        $(#[$doc])*
        #[derive(Debug)]
        pub struct $name($inner);

        impl $name {
            fn count(inner: $inner) -> Self {
                $count.fetch_add(1, Ordering::Relaxed);
                Self(inner)
            }
        }

        impl Deref for $name {
            type Target = $inner;
            fn deref(&self) -> &$inner {
                &self.0
            }
        }

        impl Drop for $name {
            fn drop(&mut self) {
                self.0.destroy();
                $count.fetch_sub(1, Ordering::Relaxed);
            }
        }
    };
}

tracked! {
    /// A buffer that is destroyed when dropped. It is not `Clone`: one owner decides when the
    /// memory goes. Bind groups and caches may hold `wgpu::Buffer` clones of it as keys; those
    /// see a destroyed buffer afterwards, never freed memory in use.
    Buffer(wgpu::Buffer), BUFFERS
}

tracked! {
    /// A texture that is destroyed when dropped; see [`Buffer`].
    Texture(wgpu::Texture), TEXTURES
}

impl Buffer {
    pub fn new(device: &wgpu::Device, desc: &wgpu::BufferDescriptor<'_>) -> Self {
        Self::count(device.create_buffer(desc))
    }

    pub fn init(device: &wgpu::Device, desc: &wgpu::util::BufferInitDescriptor<'_>) -> Self {
        use wgpu::util::DeviceExt;
        Self::count(device.create_buffer_init(desc))
    }
}

impl Texture {
    pub fn new(device: &wgpu::Device, desc: &wgpu::TextureDescriptor<'_>) -> Self {
        Self::count(device.create_texture(desc))
    }
}
