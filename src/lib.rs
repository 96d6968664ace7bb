//! Tidepool: real-time SPH fluid on WebGPU. The same WGSL solver runs in the browser (wasm)
//! and natively on any wgpu adapter; a CPU twin in plain Rust checks it.

pub mod app;
pub mod gpu;
pub mod json;
pub mod render;
pub mod scene;
pub mod settings;
pub mod shaders;
pub mod sim;
pub mod web;
