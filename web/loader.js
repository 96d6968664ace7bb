// Starts the wasm module trunk built, named (with its content hash) by the attributes trunk
// writes on this script's tag. trunk's own loader is an inline script, which a strict
// Content-Security-Policy (no 'unsafe-inline') refuses to run; this file is 'self'.
const tag = document.querySelector('script[data-tidepool-js]');
const bindings = await import(tag.dataset.tidepoolJs);
const wasm = await bindings.default({ module_or_path: tag.dataset.tidepoolWasm });
window.wasmBindings = bindings;
dispatchEvent(new CustomEvent('TrunkApplicationStarted', { detail: { wasm } }));
