//! The browser shell: on wasm, the wasm-bindgen exports that the page's panel and any host
//! page drive, over [`crate::app::App`]. It only translates DOM events and JS values; the
//! logic lives in plain Rust and is tested natively.

// The page's module: the API, the shell and the page's end of the worker.
#[cfg(all(target_arch = "wasm32", not(feature = "worker")))]
mod api;
#[cfg(all(target_arch = "wasm32", not(feature = "worker")))]
mod deflate;
#[cfg(all(target_arch = "wasm32", not(feature = "worker")))]
mod dom;
#[cfg(all(target_arch = "wasm32", not(feature = "worker")))]
mod events;
#[cfg(all(target_arch = "wasm32", not(feature = "worker")))]
mod frame_loop;
#[cfg(all(target_arch = "wasm32", not(feature = "worker")))]
mod page;
#[cfg(all(target_arch = "wasm32", not(feature = "worker")))]
mod shell;
#[cfg(all(target_arch = "wasm32", not(feature = "worker")))]
mod webgl;
#[cfg(all(target_arch = "wasm32", not(feature = "worker")))]
mod worker;
// The sim worker's module.
#[cfg(all(target_arch = "wasm32", feature = "worker"))]
mod sim_worker;
#[cfg(all(target_arch = "wasm32", feature = "threads"))]
pub use sim_worker::init_thread_pool;
