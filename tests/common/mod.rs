//! Shared by the GPU test files: the device, which must exist (lavapipe on CI).

use tidepool::gpu::GpuContext;

/// The machine's wgpu adapter. There is no silent skip: a missing adapter fails the test,
/// with the fix in the message (the README's test command installs lavapipe).
pub fn gpu() -> GpuContext {
    GpuContext::native().unwrap_or_else(|e| {
        panic!(
            "GPU tests need a wgpu adapter: {e}. Install Mesa's lavapipe \
             (apt-get install mesa-vulkan-drivers) or run the README's test command, which does."
        )
    })
}
