//! Whether the GPU accepted a block of work: out-of-memory and validation error scopes
//! pushed before it and popped after. Natively the answer is there at once; on the web it
//! arrives with a promise, so [`Check::poll`] asks without blocking, frame after frame.

use std::future::Future;
use std::pin::Pin;
use std::task::{Context, Poll, Waker};

type Popped = Pin<Box<dyn Future<Output = Option<wgpu::Error>>>>;

/// Scopes pushed on a device; [`Self::end`] pops them.
pub struct Watch {
    out_of_memory: wgpu::ErrorScopeGuard,
    validation: wgpu::ErrorScopeGuard,
}

/// Starts catching every out-of-memory and validation error `device` reports from now on.
pub fn watch(device: &wgpu::Device) -> Watch {
    let out_of_memory = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
    Watch {
        out_of_memory,
        validation,
    }
}

impl Watch {
    /// Stops catching; the answer comes through [`Check::poll`].
    pub fn end(self) -> Check {
        // Scopes pop in the reverse order of their pushes.
        let validation: Popped = Box::pin(self.validation.pop());
        let out_of_memory: Popped = Box::pin(self.out_of_memory.pop());
        Check {
            waiting: vec![validation, out_of_memory],
            failed: None,
        }
    }
}

/// The GPU's answer for one watched block, on its way.
pub struct Check {
    waiting: Vec<Popped>,
    failed: Option<String>,
}

impl Check {
    /// `None` while the answer is on its way; then `Ok` or the first error, in words.
    pub fn poll(&mut self) -> Option<Result<(), String>> {
        let mut cx = Context::from_waker(Waker::noop());
        let failed = &mut self.failed;
        self.waiting.retain_mut(|f| match f.as_mut().poll(&mut cx) {
            Poll::Pending => true,
            Poll::Ready(error) => {
                if let Some(e) = error {
                    failed.get_or_insert_with(|| e.to_string());
                }
                false
            }
        });
        self.waiting
            .is_empty()
            .then(|| self.failed.take().map_or(Ok(()), Err))
    }
}

/// Runs `work` under a watch and returns its result with the check.
pub fn checked<T>(device: &wgpu::Device, work: impl FnOnce() -> T) -> (T, Check) {
    let w = watch(device);
    let out = work();
    (out, w.end())
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn a_buffer_past_the_limit_is_caught_and_said_in_words() {
        let ctx = crate::gpu::GpuContext::native().expect("a GPU adapter");
        let too_big = ctx.device.limits().max_buffer_size + 4;
        let (_buffer, mut check) = checked(&ctx.device, || {
            crate::gpu::storage(&ctx.device, "too big", too_big)
        });
        let e = check.poll().expect("native scopes answer at once");
        assert!(e.is_err(), "{e:?}");
        let (_ok, mut check) =
            checked(&ctx.device, || crate::gpu::storage(&ctx.device, "fine", 64));
        assert_eq!(check.poll(), Some(Ok(())));
    }
}
