//! The browser app: gesture mapping (plain Rust, tested natively) and, on wasm, the
//! wasm-bindgen exports that the page's panel and any host page drive.

pub mod input;
