//! The browser shell: on wasm, the wasm-bindgen exports that the page's panel and any host
//! page drive, over [`crate::app::App`]. It only translates DOM events and JS values; the
//! logic lives in plain Rust and is tested natively.

#[cfg(target_arch = "wasm32")]
mod api;
#[cfg(target_arch = "wasm32")]
mod dom;
#[cfg(target_arch = "wasm32")]
mod recover;
#[cfg(target_arch = "wasm32")]
mod shell;
#[cfg(target_arch = "wasm32")]
mod webgl;
#[cfg(target_arch = "wasm32")]
mod worker;
#[cfg(all(target_arch = "wasm32", feature = "threads"))]
pub use worker::init_thread_pool;
