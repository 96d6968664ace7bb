// The solver's CPU twin off the page's thread, for browsers without WebGPU. The page's first
// message names the wasm-bindgen module and its wasm (the same files the page runs); each
// later one is a command for SimWorker, answered, for a frame, with its particles as one
// transferred Float32Array. Messages are handled strictly in order, also while the module
// is still loading.
let worker;
let queue = Promise.resolve();

async function start({ js, wasm }) {
  const bindings = await import(js);
  await bindings.default({ module_or_path: wasm });
  worker = new bindings.SimWorker();
}

function run({ header, bulk }) {
  const reply = worker.handle(header, bulk);
  if (reply) postMessage(reply, [reply.buffer]);
}

onmessage = ({ data }) => {
  queue = queue
    .then(() => (worker ? run(data) : start(data)))
    .catch((e) => postMessage(`the simulation's worker stopped: ${e?.message ?? e}`));
};
