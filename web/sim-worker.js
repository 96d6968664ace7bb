// The solver's CPU twin off the page's thread, for browsers without WebGPU. The page's first
// message names the worker's own wasm-bindgen module and its wasm (built with the `worker`
// feature, no page in it) and, in a cross-origin isolated page, the threaded build and its
// pool's size; each later one is a command for SimWorker, answered, for a frame, with its
// particles as one transferred Float32Array. Messages are handled strictly in order, also
// while the module is loading.
let worker;
let queue = Promise.resolve();

// A pool whose nested workers never report ready (blocked, or failing to load) would
// otherwise leave the water frozen; past this the worker falls back to one thread.
const POOL_START_MS = 20_000;

async function load(js, wasm) {
  const bindings = await import(js);
  await bindings.default({ module_or_path: wasm });
  return bindings;
}

async function threaded({ js, wasm, threads }) {
  const bindings = await load(js, wasm);
  let timer;
  const late = new Promise((_, fail) => {
    timer = setTimeout(() => fail(new Error(`its ${threads} threads did not start within ${POOL_START_MS / 1000} s`)), POOL_START_MS);
  });
  try {
    await Promise.race([bindings.initThreadPool(threads), late]);
  } finally {
    clearTimeout(timer);
  }
  return bindings;
}

async function start({ js, wasm, threaded: pool }) {
  let bindings;
  if (pool) {
    try {
      bindings = await threaded(pool);
    } catch (e) {
      postMessage({ notice: `The simulation runs on one thread: its threaded build did not start (${e?.message ?? e}).` });
    }
  }
  bindings ??= await load(js, wasm);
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
