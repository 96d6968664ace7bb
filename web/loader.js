// Starts the wasm module trunk built, named (with its content hash) by the attributes trunk
// writes on this script's tag. trunk's own loader is an inline script, which a strict
// Content-Security-Policy (no 'unsafe-inline') refuses to run; this file is 'self'.
const tag = document.querySelector('script[data-tidepool-js]');
const bindings = await import(tag.dataset.tidepoolJs);
const wasm = await bindings.default({ module_or_path: tag.dataset.tidepoolWasm });
window.wasmBindings = bindings;
dispatchEvent(new CustomEvent('TrunkApplicationStarted', { detail: { wasm } }));

// The offline copy (sw.js, which the build writes with the list of its files), registered
// once the app is loaded so that its downloads never hold the app up. Where a browser has no
// service workers or refuses one (a private window, an iframe whose storage is blocked, a
// missing or broken sw.js) the page runs the same, online only.
if ('serviceWorker' in navigator) {
  navigator.serviceWorker
    .register(new URL('sw.js', import.meta.url), { scope: new URL('./', import.meta.url).href })
    .then(() => navigator.serviceWorker.ready)
    .then(() => { document.documentElement.dataset.offline = 'ready'; })
    .catch((e) => {
      document.documentElement.dataset.offline = 'unavailable';
      console.warn(`Tidepool will not work offline here: ${e && e.message ? e.message : e}`);
    });
}
