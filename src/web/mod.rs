//! The browser app: gesture mapping (plain Rust, tested natively) and, on wasm, the
//! wasm-bindgen exports that the page's panel and any host page drive.

pub mod controls;
pub mod input;

#[cfg(target_arch = "wasm32")]
mod api;
#[cfg(target_arch = "wasm32")]
mod app;
#[cfg(target_arch = "wasm32")]
mod dom;
