//! A readback buffer that a frame loop polls, never stalling a frame: a frame copies into it
//! only while no earlier copy is still on its way, and a later frame reads what came back.

use std::ops::RangeBounds;
use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::Arc;

const IDLE: u8 = 0;
const PENDING: u8 = 1;
const MAPPED: u8 = 2;
const FAILED: u8 = 3;

pub struct PolledReadback {
    buffer: super::Buffer,
    /// Shared with the mapping callback, which may run on another thread.
    state: Arc<AtomicU8>,
}

impl PolledReadback {
    pub fn new(device: &wgpu::Device, label: &str, bytes: u64) -> Self {
        Self {
            buffer: super::staging(device, label, bytes),
            state: Arc::new(AtomicU8::new(IDLE)),
        }
    }

    /// Whether no copy is on its way, so a frame may copy into [`Self::buffer`].
    pub fn idle(&self) -> bool {
        self.state.load(Ordering::Acquire) == IDLE
    }

    pub fn buffer(&self) -> &wgpu::Buffer {
        &self.buffer
    }

    /// Asks for `range` of the buffer; call after submitting the copy into it.
    pub fn map(&self, range: impl RangeBounds<wgpu::BufferAddress>) {
        self.state.store(PENDING, Ordering::Release);
        let state = self.state.clone();
        self.buffer
            .map_async(wgpu::MapMode::Read, range, move |result| {
                state.store(
                    if result.is_ok() { MAPPED } else { FAILED },
                    Ordering::Release,
                );
            });
    }

    /// What `read` makes of `range` of the bytes, once a mapping has come back; the buffer
    /// is idle again after. `None` while none has, or where the mapping failed.
    pub fn collect<R>(
        &self,
        range: impl RangeBounds<wgpu::BufferAddress>,
        read: impl FnOnce(&[u8]) -> R,
    ) -> Option<R> {
        match self.state.load(Ordering::Acquire) {
            MAPPED => {
                let out = self
                    .buffer
                    .get_mapped_range(range)
                    .ok()
                    .map(|view| read(&view));
                self.buffer.unmap();
                self.state.store(IDLE, Ordering::Release);
                out
            }
            FAILED => {
                self.state.store(IDLE, Ordering::Release);
                None
            }
            _ => None,
        }
    }
}
