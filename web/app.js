// The page around the simulator: start-up, the no-WebGPU page, the control panel, stats and
// keyboard shortcuts. Everything goes through the public `Tidepool` API that the wasm module
// exports; nothing from the URL or from errors is ever inserted as HTML.

const $ = (id) => document.getElementById(id);

function showFatal(text) {
  const el = $('tp-fatal');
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

const query = new URLSearchParams(location.search);
const embedded = query.has('embed');

function startOptions() {
  const options = {};
  if (query.has('s')) options.link = query.get('s');
  if (query.has('scene')) options.scene = query.get('scene');
  if (query.has('particles')) options.particles = Number(query.get('particles'));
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

function buildPanel(sim) {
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
    row.append(label);
    if (spec.kind === 'colour') {
      const input = document.createElement('input');
      input.type = 'color';
      input.id = id;
      input.name = spec.name;
      input.addEventListener('input', () => apply(spec.name, input.value));
      row.append(input);
      controls.set(spec.name, { spec, select: input });
    } else if (spec.kind === 'choice') {
      const select = document.createElement('select');
      select.id = id;
      select.name = spec.name;
      for (const o of spec.options) {
        const option = document.createElement('option');
        option.value = o;
        option.textContent = o;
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
    ['substeps', `${s.substeps} × ${(s.dt * 1000).toFixed(2)} ms${s.slowed ? ' (slowed)' : ''}`],
    ['sim time', `${s.simTime.toFixed(2)} s`],
    ['canvas', `${s.canvas[0]}×${s.canvas[1]}`],
  ];
  if (s.gpuMs) {
    const total = s.gpuMs.reduce((sum, [, ms]) => sum + ms, 0);
    rows.push(['GPU solver', `${total.toFixed(2)} ms`]);
    for (const [pass, ms] of s.gpuMs) rows.push([`· ${pass}`, `${ms.toFixed(2)} ms`]);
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
    const url = shareUrl(sim.shareString());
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
    const url = shareUrl(sim.shareString(), { embed: true });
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
  $('tp-import-file').addEventListener('change', async (e) => {
    const file = e.target.files[0];
    if (file) importText(await file.text());
    e.target.value = '';
  });
  document.addEventListener('dragover', (e) => e.preventDefault());
  document.addEventListener('drop', async (e) => {
    e.preventDefault();
    const file = e.dataTransfer && e.dataTransfer.files[0];
    if (file) importText(await file.text());
  });
  $('tp-defaults').addEventListener('click', () => {
    try { sim.resetDefaults(); message('Every control is back to its default.'); } catch (e) { message(e.message, true); }
    refresh();
  });
  document.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    if (e.target.closest && e.target.closest('input, select, textarea, button')) return;
    switch (e.key) {
      case ' ': e.preventDefault(); togglePause(); break;
      case 's': case 'S': step(); break;
      case 'r': case 'R': reset(); break;
      case 'h': case 'H': panel.hidden = !panel.hidden; break;
      default: return;
    }
  });
  panel.hidden = false;
  setInterval(() => showStats(sim), 500);
  showStats(sim);
}


// ---- Scene builder ----
// Edits the scene description (what exportScene returns) and reloads it with importScene,
// so the builder, share links and files all go through the same checks. Handles are buttons
// over the canvas at each item's projected position, big enough for a finger.

const LISTS = ['fluid', 'fluid_spheres', 'obstacles', 'emitters'];

function itemCentre(list, it) {
  if (list === 'emitters') return it.position;
  if (it.centre) return it.centre;
  return it.min.map((m, k) => (m + it.max[k]) / 2);
}

function itemName(list, it, i) {
  const n = i + 1;
  if (list === 'fluid') return `Water box ${n}`;
  if (list === 'fluid_spheres') return `Water ball ${n}`;
  if (list === 'emitters') return `Nozzle ${n}`;
  return it.kind === 'box' ? `Block ${n}` : `Rock ${n}`;
}

function moveItem(list, it, d) {
  const add = (v) => v.map((x, k) => x + d[k]);
  if (list === 'emitters') it.position = add(it.position);
  else if (it.centre) it.centre = add(it.centre);
  else { it.min = add(it.min); it.max = add(it.max); }
}

function scaleItem(list, it, f) {
  if (it.radius !== undefined) { it.radius = Math.max(0.01, it.radius * f); return; }
  const c = itemCentre(list, it);
  it.min = it.min.map((m, k) => c[k] + (m - c[k]) * f);
  it.max = it.max.map((m, k) => c[k] + (m - c[k]) * f);
}

// The fields of one item, as [label, path, index] triples.
function itemFields(list, it) {
  const xyz = (key, label) => [0, 1, 2].map((k) => [`${label} ${'xyz'[k]}`, key, k]);
  if (list === 'emitters') {
    return [...xyz('position', 'at'), ...xyz('direction', 'dir'), ['rate /s', 'rate'], ['speed m/s', 'speed'], ['radius m', 'radius']];
  }
  if (it.centre) return [...xyz('centre', 'centre'), ['radius m', 'radius']];
  return [...xyz('min', 'min'), ...xyz('max', 'max')];
}

function wireBuilder(sim, refresh) {
  const toggle = $('tp-edit');
  const panel = $('tp-builder');
  const overlay = $('tp-handles');
  const itemsBox = $('tp-items');
  let scene = null;
  let undo = [];
  let redo = [];
  let selected = null;
  let editing = false;
  let frame = 0;

  const load = (s) => {
    try {
      showNotices(sim.importScene(JSON.stringify(s)));
    } catch (e) {
      message(e.message, true);
    }
    sim.pause();
    scene = JSON.parse(sim.exportScene());
  };
  const commit = (next) => {
    undo.push(JSON.stringify(scene));
    redo = [];
    load(next);
    render();
  };
  const edit = (fn) => {
    const next = JSON.parse(JSON.stringify(scene));
    fn(next);
    commit(next);
  };
  const tank = () => scene.container;
  const tankCentre = () => tank().min.map((m, k) => (m + tank().max[k]) / 2);

  function add(kind) {
    const c = tankCentre();
    const floor = tank().min[1];
    const h = tank().max[1] - floor;
    edit((s) => {
      if (kind === 'fluid') s.fluid.push({ min: [c[0] - 0.1, floor, c[2] - 0.1], max: [c[0] + 0.1, floor + 0.2, c[2] + 0.1] });
      if (kind === 'fluid_spheres') s.fluid_spheres.push({ centre: [c[0], floor + 0.6 * h, c[2]], radius: 0.08 });
      if (kind === 'box') s.obstacles.push({ kind: 'box', min: [c[0] - 0.05, floor, c[2] - 0.05], max: [c[0] + 0.05, floor + 0.1, c[2] + 0.05] });
      if (kind === 'sphere') s.obstacles.push({ kind: 'sphere', centre: [c[0], floor + 0.05, c[2]], radius: 0.07 });
      if (kind === 'emitters') s.emitters.push({ position: [c[0], floor + 0.9 * h, c[2]], direction: [0, -1, 0], rate: 1500, speed: 1.5, radius: 0.03 });
      const list = kind === 'box' || kind === 'sphere' ? 'obstacles' : kind;
      selected = { list, index: s[list].length - 1 };
    });
  }

  function render() {
    itemsBox.replaceChildren();
    overlay.replaceChildren();
    for (const list of LISTS) {
      scene[list].forEach((it, index) => {
        const isSel = selected && selected.list === list && selected.index === index;
        const row = document.createElement('div');
        row.className = `tp-item${isSel ? ' tp-selected' : ''}`;
        const head = document.createElement('div');
        head.className = 'tp-item-head';
        const title = document.createElement('button');
        title.type = 'button';
        title.textContent = itemName(list, it, index);
        title.addEventListener('click', () => { selected = { list, index }; render(); });
        const del = document.createElement('button');
        del.type = 'button';
        del.textContent = 'Delete';
        del.setAttribute('aria-label', `Delete ${itemName(list, it, index)}`);
        del.addEventListener('click', () => { selected = null; edit((s) => s[list].splice(index, 1)); });
        head.append(title, del);
        const fields = document.createElement('div');
        fields.className = 'tp-item-fields';
        for (const [label, key, k] of itemFields(list, it)) {
          const l = document.createElement('label');
          l.textContent = label;
          const input = document.createElement('input');
          input.type = 'number';
          input.step = 'any';
          input.value = String(k === undefined ? it[key] : it[key][k]);
          input.setAttribute('aria-label', `${itemName(list, it, index)} ${label}`);
          input.addEventListener('change', () => {
            const v = Number(input.value);
            edit((s) => { if (k === undefined) s[list][index][key] = v; else s[list][index][key][k] = v; });
          });
          l.append(input);
          fields.append(l);
        }
        row.append(head, fields);
        itemsBox.append(row);
        for (const [mode, glyph] of [['move', '✥'], ['lift', '↕'], ['size', '⤢']]) {
          const h = document.createElement('button');
          h.type = 'button';
          h.className = `tp-handle${isSel ? ' tp-selected' : ''}`;
          h.textContent = glyph;
          h.dataset.list = list;
          h.dataset.index = String(index);
          h.dataset.mode = mode;
          h.setAttribute('aria-label', `${mode} ${itemName(list, it, index)}`);
          h.addEventListener('pointerdown', (e) => startDrag(e, list, index, mode));
          overlay.append(h);
        }
      });
    }
    place();
  }

  // Handle offsets: move at the centre, lift above it, size beside it (CSS px).
  const OFFSETS = { move: [0, 0], lift: [0, -52], size: [52, 0] };
  function place() {
    for (const h of overlay.children) {
      const it = scene[h.dataset.list][Number(h.dataset.index)];
      if (!it) continue;
      const p = sim.project(...itemCentre(h.dataset.list, it));
      if (!p) { h.hidden = true; continue; }
      h.hidden = false;
      const [ox, oy] = OFFSETS[h.dataset.mode];
      h.style.left = `${p[0] + ox}px`;
      h.style.top = `${p[1] + oy}px`;
    }
  }
  const follow = () => { if (editing) { place(); frame = requestAnimationFrame(follow); } };

  // Screen pixels per metre along each world axis at p.
  function axes(p) {
    const at = sim.project(...p);
    const step = 0.05;
    return [0, 1, 2].map((k) => {
      const q = [...p];
      q[k] += step;
      const s = sim.project(...q);
      return s && at ? [(s[0] - at[0]) / step, (s[1] - at[1]) / step] : [0, 0];
    });
  }

  function startDrag(e, list, index, mode) {
    e.preventDefault();
    e.stopPropagation();
    const h = e.currentTarget;
    h.setPointerCapture(e.pointerId);
    selected = { list, index };
    const before = JSON.stringify(scene);
    const start = [e.clientX, e.clientY];
    const base = JSON.parse(before);
    const [ax, ay, az] = axes(itemCentre(list, base[list][index]));
    let pending = null;
    let applied = false;
    const target = (ev) => {
      const d = [ev.clientX - start[0], ev.clientY - start[1]];
      const next = JSON.parse(before);
      const it = next[list][index];
      if (mode === 'move') {
        // Solve d = a·ax + b·az for the floor-plane move.
        const det = ax[0] * az[1] - az[0] * ax[1];
        if (Math.abs(det) > 1e-6) {
          const a = (d[0] * az[1] - az[0] * d[1]) / det;
          const b = (ax[0] * d[1] - d[0] * ax[1]) / det;
          moveItem(list, it, [a, 0, b]);
        }
      } else if (mode === 'lift') {
        const len2 = ay[0] * ay[0] + ay[1] * ay[1];
        if (len2 > 1e-6) moveItem(list, it, [0, (d[0] * ay[0] + d[1] * ay[1]) / len2, 0]);
      } else {
        scaleItem(list, it, Math.max(0.1, 1 + d[0] / 150));
      }
      return next;
    };
    const move = (ev) => {
      pending = target(ev);
      if (!applied) {
        applied = true;
        requestAnimationFrame(() => { applied = false; if (pending) { load(pending); place(); } });
      }
    };
    const up = (ev) => {
      h.removeEventListener('pointermove', move);
      h.removeEventListener('pointerup', up);
      h.removeEventListener('pointercancel', up);
      const next = target(ev);
      pending = null;
      scene = JSON.parse(before);
      commit(next);
    };
    h.addEventListener('pointermove', move);
    h.addEventListener('pointerup', up);
    h.addEventListener('pointercancel', up);
  }

  function setEditing(on) {
    editing = on;
    toggle.setAttribute('aria-pressed', String(on));
    toggle.textContent = on ? 'Leave the builder' : 'Edit scene';
    panel.hidden = !on;
    overlay.hidden = !on;
    document.documentElement.dataset.editing = String(on);
    if (on) {
      scene = JSON.parse(sim.exportScene());
      undo = [];
      redo = [];
      load(scene);
      render();
      frame = requestAnimationFrame(follow);
    } else {
      cancelAnimationFrame(frame);
      overlay.replaceChildren();
    }
  }

  toggle.addEventListener('click', () => setEditing(!editing));
  for (const b of panel.querySelectorAll('[data-add]')) b.addEventListener('click', () => add(b.dataset.add));
  const step = (from, to) => {
    if (!from.length) return;
    to.push(JSON.stringify(scene));
    load(JSON.parse(from.pop()));
    render();
  };
  $('tp-undo').addEventListener('click', () => step(undo, redo));
  $('tp-redo').addEventListener('click', () => step(redo, undo));
  $('tp-play').addEventListener('click', () => {
    load(scene);
    setEditing(false);
    sim.resume();
    refresh();
  });
  document.addEventListener('keydown', (e) => {
    if (!editing || !(e.ctrlKey || e.metaKey) || e.key.toLowerCase() !== 'z') return;
    if (e.target.closest && e.target.closest('input')) return;
    e.preventDefault();
    if (e.shiftKey) step(redo, undo); else step(undo, redo);
  });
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
  document.addEventListener('visibilitychange', sync);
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
  $('tp-loading').hidden = true;
  if (embedded) {
    wireEmbed(sim);
  } else {
    const refresh = buildPanel(sim);
    wirePanel(sim, refresh);
    wireBuilder(sim, refresh);
  }
  showNotices(sim.notices());
  document.documentElement.dataset.state = 'running';
}

window.addEventListener('error', (e) => showFatal(`Tidepool stopped: ${e.message}`));
window.addEventListener('unhandledrejection', (e) => showFatal(`Tidepool stopped: ${e.reason && e.reason.message ? e.reason.message : e.reason}`));

if (window.wasmBindings) {
  start(window.wasmBindings);
} else {
  addEventListener('TrunkApplicationStarted', () => start(window.wasmBindings), { once: true });
}
