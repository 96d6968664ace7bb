//! The worker's side of [`crate::sim::remote`]: the module `web/sim-worker.js` loads, built
//! with the `worker` feature (scripts/build-workers.sh) so that the page's own module holds
//! no CPU twin. In the threaded build its passes run on a rayon pool of nested workers.

use crate::sim::remote::{Command, Server, Wire};
use wasm_bindgen::prelude::*;

/// `initThreadPool(n)` for `web/sim-worker.js`: starts rayon's pool on `n` nested workers,
/// so the CPU twin's passes run in parallel (the threaded build only).
#[cfg(feature = "threads")]
pub use wasm_bindgen_rayon::init_thread_pool;

/// The worker's side: the CPU twin and the commands the page sends it.
#[wasm_bindgen]
pub struct SimWorker {
    server: Server,
}

#[wasm_bindgen]
impl SimWorker {
    #[wasm_bindgen(constructor)]
    pub fn new() -> SimWorker {
        console_error_panic_hook::set_once();
        SimWorker {
            server: Server::default(),
        }
    }

    /// Runs one command; a frame answers with `[epoch, ms, count, positions…, velocities…]`.
    /// A message this module did not send is refused with the reason.
    pub fn handle(
        &mut self,
        header: String,
        bulk: js_sys::Float32Array,
    ) -> Result<Option<js_sys::Float32Array>, JsValue> {
        let wire = Wire {
            header,
            bulk: bulk.to_vec(),
        };
        let command = Command::decode(&wire).map_err(|e| js_sys::Error::new(&e))?;
        let reply = self.server.handle(command, js_sys::Date::now);
        Ok(reply.map(|r| js_sys::Float32Array::from(r.encode().as_slice())))
    }
}

impl Default for SimWorker {
    fn default() -> Self {
        Self::new()
    }
}
