// The page around the simulator: start-up, the no-WebGPU page, the control panel, stats and
// keyboard shortcuts. Everything goes through the public `Tidepool` API that the wasm module
// exports; nothing from the URL or from errors is ever inserted as HTML.

const $ = (id) => document.getElementById(id);

// The one fatal-error banner. The first fatal error is the cause; what follows it (the
// "unreachable" a panic leaves behind) must not replace it.
function showFatal(text) {
  const el = $('tp-fatal');
  if (!el.hidden) return;
  el.textContent = text;
  el.hidden = false;
  $('tp-loading').hidden = true;
}

let toastTimer;
function toast(text) {
  const el = $('tp-toast');
  el.textContent = text;
  el.hidden = false;
  clearTimeout(toastTimer);
  toastTimer = setTimeout(() => { el.hidden = true; }, 6000);
}

// The page's own listeners on document and its timers end with the simulation's destroy().
const page = new AbortController();
const { signal } = page;

const query = new URLSearchParams(location.search);
const embedded = query.has('embed');
// A page that only runs the benchmark, with its options from the query.
const benchOnly = query.has('bench');

function startOptions() {
  const options = {};
  if (query.has('s')) options.link = query.get('s');
  if (query.has('scene')) options.scene = query.get('scene');
  // On a ?bench page `particles` is the benchmark's list; its runs set the count.
  if (query.has('particles') && !benchOnly) options.particles = Number(query.get('particles'));
  return options;
}

// sim.benchmark()'s options from a ?bench page's query: lists are comma-separated. Rust
// checks them all, so a typo is refused in words rather than guessed at here.
function benchQueryOptions() {
  const options = {};
  const list = (key) => query.get(key).split(',').map((v) => v.trim()).filter((v) => v !== '');
  if (query.has('scene')) options.scene = query.get('scene');
  for (const key of ['frames', 'warmup']) if (query.has(key)) options[key] = Number(query.get(key));
  for (const key of ['particles', 'scales']) if (query.has(key)) options[key] = list(key).map(Number);
  for (const key of ['modes', 'solvers']) if (query.has(key)) options[key] = list(key);
  return options;
}

// This page's address for a share string, without the page's own query.
function shareUrl(share, { embed = false } = {}) {
  const url = new URL(location.href);
  url.search = '';
  url.hash = '';
  if (embed) url.searchParams.set('embed', '');
  url.searchParams.set('s', share);
  return url.toString().replace('embed=&', 'embed&');
}

function showNotices(list) {
  if (list.length) toast(`Some of the scene was changed to fit: ${list.join(' ')}`);
}

function format(value, spec) {
  if (typeof value !== 'number') return String(value);
  if (spec.integer) return String(Math.round(value));
  const abs = Math.abs(value);
  if (abs !== 0 && (abs < 0.01 || abs >= 1e5)) return value.toExponential(2);
  return String(Number(value.toPrecision(4)));
}

function message(text, isError) {
  const el = $('tp-message');
  el.textContent = text;
  el.classList.toggle('tp-error', Boolean(isError));
}

// Where the browser sends orientation events only after the user allows it (iOS), asks;
// resolves to whether tilt may be turned on.
async function allowTilt() {
  const ask = window.DeviceOrientationEvent && DeviceOrientationEvent.requestPermission;
  if (typeof ask !== 'function') return true;
  try {
    if (await DeviceOrientationEvent.requestPermission() === 'granted') return true;
    toast('Tilt gravity needs motion and orientation access; this browser did not grant it.');
  } catch (e) {
    toast(`Tilt gravity could not ask for motion access: ${e.message || e.name}.`);
  }
  return false;
}

// An on/off choice is a switch.
const isSwitch = (spec) => spec.kind === 'choice' && spec.options.length === 2
  && spec.options.includes('on') && spec.options.includes('off');

// The panel, built from paramSpecs(); `changed` runs after every setting it applies.
function buildPanel(sim, changed) {
  const form = $('tp-controls');
  form.replaceChildren();
  form.addEventListener('submit', (e) => e.preventDefault());
  const controls = new Map();
  const groups = new Map();
  for (const spec of sim.paramSpecs()) {
    let group = groups.get(spec.group);
    if (!group) {
      group = document.createElement('fieldset');
      const legend = document.createElement('legend');
      legend.textContent = spec.group;
      group.append(legend);
      groups.set(spec.group, group);
      form.append(group);
    }
    const row = document.createElement('div');
    row.className = 'tp-field';
    const id = `tp-p-${spec.name}`;
    const label = document.createElement('label');
    label.htmlFor = id;
    label.textContent = spec.unit ? `${spec.label} (${spec.unit})` : spec.label;
    label.title = spec.help;
    row.append(label);
    if (spec.kind === 'colour') {
      const input = document.createElement('input');
      input.type = 'color';
      input.id = id;
      input.name = spec.name;
      input.addEventListener('input', () => apply(spec.name, input.value));
      row.append(input);
      controls.set(spec.name, { spec, select: input });
    } else if (isSwitch(spec)) {
      const box = document.createElement('input');
      box.type = 'checkbox';
      box.id = id;
      box.name = spec.name;
      box.setAttribute('role', 'switch');
      box.addEventListener('change', async () => {
        // Turning tilt on is the tap iOS asks its permission on.
        if (box.checked && spec.name === 'tilt_gravity' && !(await allowTilt())) {
          box.checked = false;
          return;
        }
        apply(spec.name, box.checked ? 'on' : 'off');
      });
      row.classList.add('tp-switch');
      row.prepend(box);
      controls.set(spec.name, { spec, toggle: box });
    } else if (spec.kind === 'choice') {
      const select = document.createElement('select');
      select.id = id;
      select.name = spec.name;
      const unavailable = new Map(spec.unavailable.map((u) => [u.option, u.reason]));
      for (const o of spec.options) {
        const option = document.createElement('option');
        option.value = o;
        option.textContent = o;
        if (unavailable.has(o)) {
          // Greyed out with the reason, never a blank canvas.
          option.disabled = true;
          option.textContent = `${o} (unavailable)`;
          option.title = `This device cannot use ${o}: ${unavailable.get(o)}`;
        }
        select.append(option);
      }
      select.addEventListener('change', () => apply(spec.name, select.value));
      row.append(select);
      controls.set(spec.name, { spec, select });
    } else {
      const slider = document.createElement('input');
      slider.type = 'range';
      slider.id = id;
      slider.name = spec.name;
      const number = document.createElement('input');
      number.type = 'number';
      number.setAttribute('aria-label', `${spec.label} value`);
      number.inputMode = 'decimal';
      slider.addEventListener('input', () => {
        number.value = format(Number(slider.value), spec);
        apply(spec.name, Number(slider.value));
      });
      number.addEventListener('change', () => apply(spec.name, Number(number.value)));
      row.append(slider, number);
      controls.set(spec.name, { spec, slider, number });
    }
    group.append(row);
  }

  function refresh() {
    const specs = new Map(sim.paramSpecs().map((s) => [s.name, s]));
    const values = sim.params();
    for (const [name, c] of controls) {
      const value = values[name];
      if (c.toggle) {
        c.toggle.checked = value === 'on';
        continue;
      }
      if (c.select) {
        c.select.value = value;
        continue;
      }
      const spec = specs.get(name) ?? c.spec;
      c.spec = spec;
      // The slider spans the practical range, widened to show any valid value set via the API.
      const lo = Math.min(spec.sliderMin, value);
      const hi = Math.max(spec.sliderMax, value);
      c.slider.min = lo;
      c.slider.max = hi;
      c.slider.step = spec.step > 0 ? spec.step : 'any';
      c.number.min = spec.min;
      c.number.max = spec.max;
      c.number.step = 'any';
      if (document.activeElement !== c.slider) c.slider.value = value;
      if (document.activeElement !== c.number) c.number.value = format(value, spec);
    }
  }

  function apply(name, value) {
    try {
      sim.setParam(name, value);
      message('');
    } catch (e) {
      message(e.message, true);
    }
    refresh();
    changed();
  }

  refresh();
  return refresh;
}

function showStats(sim) {
  const s = sim.stats();
  const rows = [
    ['fps', s.fps.toFixed(0)],
    ['ms / frame', s.frameMs.toFixed(1)],
    ['particles', s.particles.toLocaleString('en')],
    ['solver', s.iterations != null ? `${s.solver}, ${s.iterations.toFixed(1)} of ${s.iterationCap} iterations` : s.solver],
    ...(s.densityError ? [['density error', `${(100 * s.densityError[0]).toFixed(2)}% mean, ${(100 * s.densityError[1]).toFixed(1)}% max`]] : []),
    ['substeps', `${s.substeps} × ${(s.dt * 1000).toFixed(2)} ms${s.slowed ? ' (slowed)' : ''}`],
    ['realtime', `${s.realtime.toFixed(s.realtime < 0.1 ? 3 : 2)} sim s per s`],
    ['sim time', `${s.simTime.toFixed(2)} s`],
    ['canvas', `${s.canvas[0]}×${s.canvas[1]}`],
  ];
  if (s.volume) rows.push(['volume', `${s.volume.join('×')} samples`]);
  const q = s.quality;
  rows.push(['quality', q.adaptive
    ? `level ${q.level} of ${q.floor}, target ${q.targetFps} fps (${q.targetReason}): ${q.reason}`
    : `adaptive off, target ${q.targetFps} fps`]);
  const tilt = { off: 'off', ask: 'off until you tap Tilt gravity', waiting: 'on, waiting for the sensor', on: 'on' }[s.tilt];
  rows.push(['gravity', `${s.gravity.map((g) => g.toFixed(2)).join(', ')} m/s² (tilt ${tilt})`]);
  if (s.gpuMs) {
    const total = s.gpuMs.reduce((sum, [, ms]) => sum + ms, 0);
    rows.push(['GPU solver', `${total.toFixed(2)} ms`]);
    for (const [pass, ms] of s.gpuMs) rows.push([`· ${pass}`, `${ms.toFixed(2)} ms`]);
  } else if (s.path === 'cpu') {
    rows.push(['CPU step', s.cpuStepMs == null ? 'measuring…' : `${s.cpuStepMs.toFixed(1)} ms in the worker`]);
  } else {
    rows.push(['GPU passes', s.timestamps ? 'measuring…' : 'no timestamp queries on this adapter']);
  }
  if (s.renderGpuMs) {
    const total = s.renderGpuMs.reduce((sum, [, ms]) => sum + ms, 0);
    rows.push(['GPU render', `${total.toFixed(2)} ms`]);
    for (const [pass, ms] of s.renderGpuMs) rows.push([`· ${pass}`, `${ms.toFixed(2)} ms`]);
  }
  rows.push(['adapter', s.adapter || 'WebGPU']);
  const dl = $('tp-stats');
  dl.replaceChildren(...rows.flatMap(([k, v]) => {
    const dt = document.createElement('dt');
    dt.textContent = k;
    const dd = document.createElement('dd');
    dd.textContent = v;
    return [dt, dd];
  }));
}

function wirePanel(sim, refresh) {
  const panel = $('tp-panel');
  const toggle = $('tp-panel-toggle');
  const pause = $('tp-pause');
  const setExpanded = (open) => {
    toggle.setAttribute('aria-expanded', String(open));
    panel.classList.toggle('tp-collapsed', !open);
    document.body.classList.toggle('tp-sheet-open', open);
  };
  // On a phone the sheet starts folded, so the water is the first thing seen.
  setExpanded(!matchMedia('(max-width: 720px)').matches);
  toggle.addEventListener('click', () => setExpanded(toggle.getAttribute('aria-expanded') !== 'true'));
  const syncPause = () => { pause.textContent = sim.isPaused() ? 'Resume' : 'Pause'; };
  const togglePause = () => { sim.isPaused() ? sim.resume() : sim.pause(); syncPause(); };
  const step = () => { sim.pause(); syncPause(); sim.step(); };
  const reset = () => {
    try { sim.reset(); message('Scene restarted.'); } catch (e) { message(e.message, true); }
  };
  pause.addEventListener('click', togglePause);
  $('tp-step').addEventListener('click', step);
  $('tp-reset').addEventListener('click', reset);
  $('tp-share').addEventListener('click', async () => {
    const url = shareUrl(await sim.shareString());
    if (navigator.share) {
      try {
        await navigator.share({ title: 'Tidepool scene', url });
        return;
      } catch (e) {
        if (e && e.name === 'AbortError') return;
      }
    }
    try {
      await navigator.clipboard.writeText(url);
      toast(`Link copied (${url.length} characters).`);
    } catch {
      toast(`Copy this link: ${url}`);
    }
    $('tp-share-url').value = url;
  });
  $('tp-embed').addEventListener('click', async () => {
    const url = shareUrl(await sim.shareString(), { embed: true });
    const snippet = `<iframe src="${url}" width="640" height="400" style="border:0" loading="lazy" allow="fullscreen" title="Tidepool fluid simulation"></iframe>`;
    $('tp-share-url').value = snippet;
    try {
      await navigator.clipboard.writeText(snippet);
      toast('Embed snippet copied.');
    } catch {
      toast('Copy the embed snippet from the box below.');
    }
  });
  $('tp-export').addEventListener('click', () => {
    const blob = new Blob([sim.exportScene()], { type: 'application/json' });
    const a = document.createElement('a');
    a.href = URL.createObjectURL(blob);
    a.download = 'tidepool-scene.json';
    a.click();
    setTimeout(() => URL.revokeObjectURL(a.href), 1000);
  });
  const importText = (text) => {
    try {
      const changes = sim.importScene(text);
      message('Scene loaded.');
      showNotices(changes);
    } catch (e) {
      message(e.message, true);
    }
    refresh();
  };
  // The size is checked before anything is read, and a file that cannot be read (a folder,
  // a file removed meanwhile) is a message, never the fatal overlay.
  const importFile = async (file) => {
    const max = window.wasmBindings.maxSceneFileBytes();
    if (file.size > max) {
      message(`Kept the current scene: ${file.name} is ${(file.size / 2 ** 20).toFixed(1)} MiB, and a scene file is at most ${max / 2 ** 20} MiB.`, true);
      return;
    }
    let text;
    try {
      text = await file.text();
    } catch (e) {
      message(`Kept the current scene: ${file.name} could not be read (${e.message || e.name}).`, true);
      return;
    }
    importText(text);
  };
  $('tp-import-file').addEventListener('change', (e) => {
    const file = e.target.files[0];
    e.target.value = '';
    if (file) importFile(file);
  });
  document.addEventListener('dragover', (e) => e.preventDefault(), { signal });
  document.addEventListener('drop', (e) => {
    e.preventDefault();
    const file = e.dataTransfer && e.dataTransfer.files[0];
    if (file) importFile(file);
  }, { signal });
  $('tp-defaults').addEventListener('click', () => {
    try { sim.resetDefaults(); message('Every control is back to its default.'); } catch (e) { message(e.message, true); }
    refresh();
  });
  document.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    if (e.target.closest && e.target.closest('input, select, textarea, button')) return;
    if ($('tp-bench').open) return;
    switch (e.key) {
      case ' ': e.preventDefault(); togglePause(); break;
      case 's': case 'S': step(); break;
      case 'r': case 'R': reset(); break;
      case 'h': case 'H': panel.hidden = !panel.hidden; break;
      default: return;
    }
  }, { signal });
  // iOS sends orientation events only after a tap that asks: a button over the water
  // while the app says it waits for one.
  const tiltButton = $('tp-tilt');
  tiltButton.addEventListener('click', async () => {
    if (!(await allowTilt())) return;
    try { sim.setParam('tilt_gravity', 'on'); } catch (e) { message(e.message, true); }
    tiltButton.hidden = true;
    refresh();
  });
  const syncTilt = () => { tiltButton.hidden = sim.stats().tilt !== 'ask'; };
  panel.hidden = false;
  syncTilt();
  const stats = setInterval(() => { showStats(sim); syncTilt(); }, 500);
  signal.addEventListener('abort', () => clearInterval(stats));
  showStats(sim);
}


// ---- Scene builder ----
// The items, their limits, edits and undo/redo live in Rust behind the API (beginEdit,
// addItem, setItemField, dragItem, undo, …), which updates the running simulation in place.
// This is only the DOM: a list with numeric fields, and finger-sized handles over the canvas
// at each item's projected position.

function wireBuilder(sim, refresh) {
  const toggle = $('tp-edit');
  const panel = $('tp-builder');
  const overlay = $('tp-handles');
  const itemsBox = $('tp-items');
  let state = null;
  let selected = null;
  let editing = false;
  let frame = 0;

  // Runs one builder request: its notices are shown, a refusal is said in words.
  const run = (request) => {
    try {
      showNotices(request());
    } catch (e) {
      message(e.message, true);
    }
    state = sim.editState();
    render();
  };
  const isSelected = (it) => selected && selected.list === it.list && selected.index === it.index;

  function render() {
    itemsBox.replaceChildren();
    overlay.replaceChildren();
    $('tp-undo').disabled = !state.canUndo;
    $('tp-redo').disabled = !state.canRedo;
    for (const it of state.items) {
      const row = document.createElement('div');
      row.className = `tp-item${isSelected(it) ? ' tp-selected' : ''}`;
      const head = document.createElement('div');
      head.className = 'tp-item-head';
      const title = document.createElement('button');
      title.type = 'button';
      title.textContent = it.name;
      title.addEventListener('click', () => { selected = { list: it.list, index: it.index }; render(); });
      const del = document.createElement('button');
      del.type = 'button';
      del.textContent = 'Delete';
      del.setAttribute('aria-label', `Delete ${it.name}`);
      del.addEventListener('click', () => { selected = null; run(() => sim.deleteItem(it.list, it.index)); });
      head.append(title, del);
      const fields = document.createElement('div');
      fields.className = 'tp-item-fields';
      for (const f of it.fields) {
        const l = document.createElement('label');
        l.textContent = f.label;
        const input = document.createElement('input');
        input.type = 'number';
        input.step = 'any';
        input.min = f.min;
        input.max = f.max;
        input.value = String(f.value);
        input.setAttribute('aria-label', `${it.name} ${f.label}`);
        input.addEventListener('change', () => run(() => sim.setItemField(it.list, it.index, f.key, f.axis, Number(input.value))));
        l.append(input);
        fields.append(l);
      }
      row.append(head, fields);
      itemsBox.append(row);
      for (const [mode, glyph] of [['move', '✥'], ['lift', '↕'], ['size', '⤢']]) {
        const h = document.createElement('button');
        h.type = 'button';
        h.className = `tp-handle${isSelected(it) ? ' tp-selected' : ''}`;
        h.textContent = glyph;
        h.dataset.list = it.list;
        h.dataset.index = String(it.index);
        h.dataset.mode = mode;
        h.setAttribute('aria-label', `${mode} ${it.name}`);
        h.addEventListener('pointerdown', (e) => startDrag(e, it, mode));
        overlay.append(h);
      }
    }
    place();
  }

  // Handle offsets: move at the centre, lift above it, size beside it (CSS px).
  const OFFSETS = { move: [0, 0], lift: [0, -52], size: [52, 0] };
  function place() {
    for (const h of overlay.children) {
      const it = state.items.find((i) => i.list === h.dataset.list && i.index === Number(h.dataset.index));
      const p = it && sim.project(...it.centre);
      if (!p) { h.hidden = true; continue; }
      h.hidden = false;
      const [ox, oy] = OFFSETS[h.dataset.mode];
      h.style.left = `${p[0] + ox}px`;
      h.style.top = `${p[1] + oy}px`;
    }
  }
  const follow = () => { if (editing) { place(); frame = requestAnimationFrame(follow); } };

  function startDrag(e, it, mode) {
    e.preventDefault();
    e.stopPropagation();
    const h = e.currentTarget;
    h.setPointerCapture(e.pointerId);
    selected = { list: it.list, index: it.index };
    const start = [e.clientX, e.clientY];
    let pending = null;
    let scheduled = false;
    // At most one update of the running simulation per animation frame.
    const drag = () => {
      scheduled = false;
      if (!pending) return;
      const [dx, dy] = pending;
      pending = null;
      try {
        sim.dragItem(it.list, it.index, mode, dx, dy);
      } catch (err) {
        message(err.message, true);
      }
      state = sim.editState();
      place();
    };
    const move = (ev) => {
      pending = [ev.clientX - start[0], ev.clientY - start[1]];
      if (!scheduled) {
        scheduled = true;
        requestAnimationFrame(drag);
      }
    };
    const up = (ev) => {
      h.removeEventListener('pointermove', move);
      h.removeEventListener('pointerup', up);
      h.removeEventListener('pointercancel', up);
      pending = [ev.clientX - start[0], ev.clientY - start[1]];
      drag();
      run(() => sim.endDrag());
    };
    h.addEventListener('pointermove', move);
    h.addEventListener('pointerup', up);
    h.addEventListener('pointercancel', up);
  }

  function setEditing(on, play = false) {
    if (on) {
      try {
        state = sim.beginEdit();
      } catch (e) {
        message(e.message, true);
        return;
      }
    } else {
      sim.endEdit(play);
    }
    editing = on;
    toggle.setAttribute('aria-pressed', String(on));
    toggle.textContent = on ? 'Leave the builder' : 'Edit scene';
    panel.hidden = !on;
    overlay.hidden = !on;
    document.documentElement.dataset.editing = String(on);
    if (on) {
      render();
      frame = requestAnimationFrame(follow);
    } else {
      cancelAnimationFrame(frame);
      overlay.replaceChildren();
    }
    refresh();
  }

  toggle.addEventListener('click', () => setEditing(!editing));
  for (const b of panel.querySelectorAll('[data-add]')) b.addEventListener('click', () => run(() => sim.addItem(b.dataset.add)));
  $('tp-undo').addEventListener('click', () => run(() => sim.undo()));
  $('tp-redo').addEventListener('click', () => run(() => sim.redo()));
  $('tp-play').addEventListener('click', () => setEditing(false, true));
  document.addEventListener('keydown', (e) => {
    if (!editing || !(e.ctrlKey || e.metaKey) || e.key.toLowerCase() !== 'z') return;
    if (e.target.closest && e.target.closest('input')) return;
    e.preventDefault();
    run(() => (e.shiftKey ? sim.redo() : sim.undo()));
  }, { signal });
  return {
    sync() {
      if (!editing) return;
      state = sim.editState();
      render();
    },
  };
}

// ---- Benchmark ----
// The runs, their numbers, the CSV, the share text and the chart's SVG all come from Rust
// (sim.benchmark); this is the dialog around them. While it is open the rest of the page is
// inert, and the app refuses setParam, so nothing changes what is measured.

function wireBenchmark(sim, done) {
  const dialog = $('tp-bench');
  const status = $('tp-bench-status');
  const bar = $('tp-bench-progress');
  const cancel = $('tp-bench-cancel');
  const csv = $('tp-bench-csv');
  const share = $('tp-bench-share');
  const close = $('tp-bench-close');
  const shareText = $('tp-bench-share-text');
  let running = false;
  let result = null;

  const show = (el, on) => { el.hidden = !on; };
  const progress = () => {
    const p = sim.benchmarkProgress();
    if (!p) return;
    status.textContent = p.text;
    bar.value = (p.run - 1 + p.frame / p.frames) / p.runs;
  };

  function table(runs) {
    const head = ['Method', 'Solver', 'Particles', 'Scale', 'fps', 'ms / frame', 'GPU render ms', 'GPU solver ms', 'Realtime'];
    const ms = (passes) => (passes ? passes.reduce((sum, [, v]) => sum + v, 0).toFixed(2) : '–');
    const rows = runs.map((r) => [r.mode, r.solver.toUpperCase(), r.count.toLocaleString('en'), String(r.scale),
      r.fps.toFixed(1), r.frameMs.toFixed(1), ms(r.renderGpuMs), ms(r.solverGpuMs), r.realtime.toFixed(2)]);
    const line = (cells, tag) => {
      const tr = document.createElement('tr');
      for (const c of cells) {
        const cell = document.createElement(tag);
        cell.textContent = c;
        tr.append(cell);
      }
      return tr;
    };
    $('tp-bench-table').replaceChildren(line(head, 'th'), ...rows.map((r) => line(r, 'td')));
  }

  function showResult(r) {
    result = r;
    const words = [`${r.runs.length} runs of ${r.frames} frames on ${r.adapter || 'this WebGPU adapter'}; your settings are back and the scene starts over.`];
    if (r.notices.length) words.push(`Changed from the options: ${r.notices.join(' ')}`);
    status.textContent = words.join(' ');
    bar.value = 1;
    // The chart is SVG text from Rust with every label escaped; parsed as SVG, never as HTML.
    const svg = new DOMParser().parseFromString(r.svg, 'image/svg+xml').documentElement;
    $('tp-bench-chart').replaceChildren(document.importNode(svg, true));
    table(r.runs);
    show($('tp-bench-results'), true);
    show(csv, true);
    show(share, true);
  }

  // Runs the benchmark with `options` in the dialog; resolves to its result, or null.
  async function run(options) {
    if (running) return null;
    running = true;
    result = null;
    show($('tp-bench-results'), false);
    show($('tp-bench-share-label'), false);
    show(shareText, false);
    for (const b of [csv, share, close]) show(b, false);
    show(cancel, true);
    show(bar, true);
    bar.value = 0;
    status.textContent = 'Starting the benchmark…';
    if (!dialog.open) dialog.showModal();
    const timer = setInterval(progress, 250);
    try {
      const pending = sim.benchmark(options);
      progress();
      showResult(await pending);
    } catch (e) {
      status.textContent = e && e.name === 'AbortError'
        ? 'Benchmark cancelled; your settings are back and the scene starts over.'
        : `The benchmark could not run: ${e && e.message ? e.message : e}`;
      show(bar, false);
    } finally {
      clearInterval(timer);
      running = false;
      show(cancel, false);
      show(close, true);
      close.focus();
      done();
    }
    return result;
  }

  cancel.addEventListener('click', () => sim.cancelBenchmark());
  // Escape cancels a running benchmark but keeps the dialog open to say so.
  dialog.addEventListener('cancel', (e) => {
    if (!running) return;
    e.preventDefault();
    sim.cancelBenchmark();
  });
  close.addEventListener('click', () => dialog.close());
  csv.addEventListener('click', () => {
    const a = document.createElement('a');
    a.href = URL.createObjectURL(new Blob([result.csv], { type: 'text/csv' }));
    a.download = 'tidepool-benchmark.csv';
    a.click();
    setTimeout(() => URL.revokeObjectURL(a.href), 1000);
  });
  share.addEventListener('click', async () => {
    try {
      await navigator.clipboard.writeText(result.share);
      toast('Benchmark result copied.');
    } catch {
      shareText.value = result.share;
      show($('tp-bench-share-label'), true);
      show(shareText, true);
      shareText.focus();
      shareText.select();
    }
  });
  return { run };
}

// Embed mode: canvas only, a play/pause button and an "open full" link; the simulation
// starts once the canvas is on screen and pauses whenever it leaves it or the tab is hidden.
function wireEmbed(sim) {
  const bar = $('tp-embed-bar');
  const play = $('tp-embed-play');
  const full = $('tp-embed-full');
  const u = new URL(location.href);
  u.searchParams.delete('embed');
  full.href = u.toString();
  bar.hidden = false;
  let userPaused = false;
  let visible = true;
  const sync = () => {
    const run = visible && !userPaused && document.visibilityState === 'visible';
    if (run) sim.resume(); else sim.pause();
    play.textContent = userPaused ? 'Play' : 'Pause';
    play.setAttribute('aria-pressed', String(!userPaused));
    document.documentElement.dataset.running = String(run);
  };
  play.addEventListener('click', () => { userPaused = !userPaused; sync(); });
  new IntersectionObserver((entries) => {
    visible = entries.some((e) => e.isIntersecting);
    sync();
  }).observe($('tp-canvas'));
  document.addEventListener('visibilitychange', sync, { signal });
  sync();
}

function whenVisible(el) {
  return new Promise((resolve) => {
    const io = new IntersectionObserver((entries) => {
      if (entries.some((e) => e.isIntersecting)) {
        io.disconnect();
        resolve();
      }
    });
    io.observe(el);
  });
}

async function start(bindings) {
  const canvas = $('tp-canvas');
  if (embedded) {
    document.body.classList.add('tp-embedded');
    await whenVisible(canvas);
  }
  let sim;
  try {
    sim = await bindings.Tidepool.create(canvas, startOptions());
  } catch (e) {
    $('tp-loading').hidden = true;
    if (e && e.name === 'NoWebGpu') {
      $('tp-no-webgpu-detail').textContent = `Details: ${e.message}`;
      $('tp-no-webgpu').hidden = false;
      canvas.hidden = true;
      document.documentElement.dataset.state = 'no-webgpu';
      return;
    }
    showFatal(`Tidepool could not start: ${e && e.message ? e.message : e}`);
    document.documentElement.dataset.state = 'failed';
    return;
  }
  window.tidepool = sim;
  const destroy = sim.destroy.bind(sim);
  sim.destroy = () => { page.abort(); destroy(); };
  $('tp-loading').hidden = true;
  const stats = sim.stats();
  if (stats.path === 'cpu') {
    const badge = $('tp-path');
    badge.title = `${stats.backend}; ${stats.adapter}. The browser gave no WebGPU, so fewer particles run, drawn as spheres.`;
    badge.hidden = false;
  }
  if (embedded) {
    wireEmbed(sim);
  } else if (benchOnly) {
    document.body.classList.add('tp-bench-page');
    wireBenchmark(sim, () => {}).run(benchQueryOptions());
  } else {
    // A scene loaded or rebuilt while the builder is open is what it edits from then on.
    let builder = null;
    const refreshPanel = buildPanel(sim, () => builder.sync());
    builder = wireBuilder(sim, refreshPanel);
    wirePanel(sim, () => { refreshPanel(); builder.sync(); });
    const bench = wireBenchmark(sim, refreshPanel);
    $('tp-bench-start').addEventListener('click', () => bench.run({}));
  }
  showNotices(sim.notices());
  document.documentElement.dataset.state = 'running';
}

addEventListener('tidepool:fatal', (e) => showFatal(e.detail));
addEventListener('tidepool:notice', (e) => toast(e.detail));
window.addEventListener('error', (e) => showFatal(`Tidepool stopped: ${e.message}`));
window.addEventListener('unhandledrejection', (e) => showFatal(`Tidepool stopped: ${e.reason && e.reason.message ? e.reason.message : e.reason}`));

if (window.wasmBindings) {
  start(window.wasmBindings);
} else {
  addEventListener('TrunkApplicationStarted', () => start(window.wasmBindings), { once: true });
}
