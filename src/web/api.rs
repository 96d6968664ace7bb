//! The JS API: a `Tidepool` class over one canvas. The page's panel uses nothing else, so any
//! host page can drive the simulator the same way (docs/API.md).

use super::deflate;
use super::dom;
use super::page::Inner;
use super::shell::Shell;
use super::{events, frame_loop};
use crate::app::benchmark::{chart, report::Report};
use crate::app::quality::Power;
use crate::app::registry::specs;
use crate::app::startup::Options;
use crate::app::tilt::Tilt;
use crate::app::{App, AppError, Edit};
use crate::scene::edit::{Handle, List, NewItem};
use crate::settings::Value;
use glam::{Vec2, Vec3};
use std::rc::Rc;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

/// A running simulation on one canvas.
#[wasm_bindgen]
pub struct Tidepool {
    inner: Rc<Inner>,
}

fn to_js<T: serde::Serialize>(value: &T) -> JsValue {
    serde_json::to_string(value)
        .ok()
        .and_then(|s| js_sys::JSON::parse(&s).ok())
        .unwrap_or(JsValue::NULL)
}

/// A JS `Error` whose `name` is the variant's.
fn error(e: AppError) -> JsValue {
    let js = js_sys::Error::new(&e.to_string());
    js.set_name(e.js_name());
    js.into()
}

/// What every call on a destroyed `Tidepool` throws.
fn destroyed() -> JsValue {
    js_sys::Error::new("this Tidepool was destroyed").into()
}

fn refused(message: impl Into<String>) -> JsValue {
    error(AppError::Refused(message.into()))
}

/// The largest scene file `importScene` reads, in bytes, for a page to check a file's size
/// before reading it.
#[wasm_bindgen(js_name = maxSceneFileBytes)]
pub fn max_scene_file_bytes() -> u32 {
    crate::scene::share::MAX_FILE_BYTES as u32
}

fn value_of(v: &JsValue) -> Result<Value, JsValue> {
    if let Some(x) = v.as_f64() {
        Ok(Value::Number(x))
    } else if let Some(s) = v.as_string() {
        Ok(Value::Text(s))
    } else {
        Err(refused("a parameter value must be a number or a string"))
    }
}

/// A builder list and index as JS names them.
fn item(list: &str, index: f64) -> Result<(List, usize), JsValue> {
    let list = List::parse(list).map_err(|e| error(e.into()))?;
    if !(index.is_finite() && index >= 0.0 && index.fract() == 0.0) {
        return Err(refused(format!("{index} is not an item number")));
    }
    Ok((list, index as usize))
}

async fn read_options(options: &JsValue) -> Options {
    let get = |key: &str| js_sys::Reflect::get(options, &key.into()).ok();
    if options.is_undefined() || options.is_null() {
        return Options::default();
    }
    let link = match get("link").and_then(|v| v.as_string()) {
        Some(text) => Some(deflate::decode(&text).await),
        None => None,
    };
    Options {
        scene: get("scene").and_then(|v| v.as_string()),
        link,
        particles: get("particles").and_then(|v| {
            if v.is_undefined() || v.is_null() {
                None
            } else {
                Some(v.as_f64().unwrap_or(f64::NAN))
            }
        }),
    }
}

/// The benchmark options as JSON, which `app::benchmark::plan` checks in words.
fn bench_options(options: &JsValue) -> Result<String, JsValue> {
    if options.is_undefined() || options.is_null() {
        return Ok("{}".into());
    }
    js_sys::JSON::stringify(options)
        .ok()
        .and_then(|s| s.as_string())
        .ok_or_else(|| refused("the benchmark options must be an object, like { frames: 20 }"))
}

/// What `benchmark()` resolves to: the report, with its CSV, share text and chart.
fn bench_result(report: &Report) -> JsValue {
    let mut out = crate::json::to_value(report).unwrap_or_default();
    if let Some(map) = out.as_object_mut() {
        map.insert("csv".into(), report.csv().into());
        map.insert("share".into(), report.share_text().into());
        map.insert("svg".into(), chart::svg(report).into());
    }
    to_js(&out)
}

#[wasm_bindgen]
impl Tidepool {
    /// Starts a simulation on `canvas`. `options` may name a `scene` and a `particles` budget;
    /// values out of range are clamped and listed by `notices()`. Rejects with an `Error`
    /// named `NoWebGpu` when the browser has no WebGPU adapter.
    pub async fn create(canvas: HtmlCanvasElement, options: JsValue) -> Result<Tidepool, JsValue> {
        dom::install_panic_hook();
        // The display's pace, timed while nothing is drawn yet.
        let cadence = dom::Cadence::start();
        let mut shell = Shell::new(canvas.clone(), read_options(&options).await)
            .await
            .map_err(error)?;
        shell.app.set_power(Power {
            display_hz: cadence.hz(),
            battery: None,
        });
        drop(cadence);
        let (sensor, asks) = dom::orientation_sensor();
        let touch = dom::touch_first();
        shell.app.start_tilt(Tilt::starts_on(touch, sensor, asks));
        shell.app.tilt_asks(touch && sensor && asks);
        let inner = Rc::new(Inner::new(shell, canvas));
        events::listen(&inner)?;
        events::listen_to_tilt(&inner)?;
        if touch && sensor && asks {
            events::ask_for_tilt(&inner);
        }
        events::watch_battery(&inner);
        frame_loop::start(&inner);
        Ok(Tidepool { inner })
    }

    /// Sets a parameter by name; throws an `Error` saying why if the name is unknown or the
    /// value is refused, and then nothing changes.
    #[wasm_bindgen(js_name = setParam)]
    pub fn set_param(&self, name: &str, value: JsValue) -> Result<(), JsValue> {
        let v = value_of(&value)?;
        self.app_mut()?.set(name, &v).map_err(error)
    }

    /// Every parameter's current value, by name, and `gravity`: the gravity in use, m/s²
    /// (the scene's, or tilt's).
    pub fn params(&self) -> Result<JsValue, JsValue> {
        let app = self.app()?;
        let mut map: serde_json::Map<String, serde_json::Value> = app
            .settings()
            .all()
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_json()))
            .collect();
        map.insert(
            "gravity".into(),
            serde_json::json!(app.gravity().to_array()),
        );
        Ok(to_js(&map))
    }

    /// Every parameter's label, group, unit, help, valid range, slider range and options.
    #[wasm_bindgen(js_name = paramSpecs)]
    pub fn param_specs(&self) -> Result<JsValue, JsValue> {
        Ok(to_js(&specs(self.app()?.limits())))
    }

    pub fn pause(&self) -> Result<(), JsValue> {
        self.app_mut()?.paused = true;
        Ok(())
    }

    pub fn resume(&self) -> Result<(), JsValue> {
        self.app_mut()?.paused = false;
        Ok(())
    }

    #[wasm_bindgen(js_name = isPaused)]
    pub fn is_paused(&self) -> Result<bool, JsValue> {
        Ok(self.app()?.paused)
    }

    /// Advances one frame (1/60 s of simulated time at time scale 1) while paused.
    pub fn step(&self) -> Result<(), JsValue> {
        self.app_mut()?.step_once();
        Ok(())
    }

    /// Restarts the scene with the current parameters.
    pub fn reset(&self) -> Result<(), JsValue> {
        self.app_mut()?.reset().map_err(error)
    }

    /// Returns every parameter to the scene's defaults and restarts it.
    #[wasm_bindgen(js_name = resetDefaults)]
    pub fn reset_defaults(&self) -> Result<(), JsValue> {
        self.app_mut()?.reset_defaults().map_err(error)
    }

    #[wasm_bindgen(js_name = resetView)]
    pub fn reset_view(&self) -> Result<(), JsValue> {
        self.app_mut()?.reset_view();
        Ok(())
    }

    /// fps, ms per frame, particle count, substeps, per-pass GPU ms (where the adapter has
    /// timestamp queries) and the adapter's name.
    pub fn stats(&self) -> Result<JsValue, JsValue> {
        Ok(to_js(&self.app()?.stats()))
    }

    #[wasm_bindgen(js_name = particleCount)]
    pub fn particle_count(&self) -> Result<u32, JsValue> {
        Ok(self.app()?.simulation().particle_count())
    }

    /// Copies the particles back from the GPU: resolves to `{positions, velocities}`, each a
    /// `Float32Array` of xyz triples. For tests and exports, not for every frame.
    #[wasm_bindgen(js_name = readParticles)]
    pub fn read_particles(&self) -> Result<js_sys::Promise, JsValue> {
        let pending = self.app()?.simulation().start_read();
        Ok(wasm_bindgen_futures::future_to_promise(async move {
            let state = pending.finish().await.map_err(|e| error(e.into()))?;
            let flat = |f: &dyn Fn(&crate::sim::Particle) -> Vec3| {
                let v: Vec<f32> = state
                    .particles
                    .iter()
                    .flat_map(|p| f(p).to_array())
                    .collect();
                js_sys::Float32Array::from(v.as_slice())
            };
            let out = js_sys::Object::new();
            js_sys::Reflect::set(&out, &"positions".into(), &flat(&|p| p.position))?;
            js_sys::Reflect::set(&out, &"velocities".into(), &flat(&|p| p.velocity))?;
            js_sys::Reflect::set(&out, &"recovered".into(), &state.recovered.into())?;
            Ok(out.into())
        }))
    }

    /// The camera: `{distance, yaw, pitch, target}` (metres and radians).
    pub fn camera(&self) -> Result<JsValue, JsValue> {
        let app = self.app()?;
        let c = app.camera();
        Ok(to_js(&serde_json::json!({
            "distance": c.distance,
            "yaw": c.yaw,
            "pitch": c.pitch,
            "target": c.target.to_array(),
        })))
    }

    /// Where the world point (x, y, z) shows on the canvas, as `[x, y]` CSS pixels from its
    /// top left, or `null` if it is behind the camera.
    pub fn project(&self, x: f32, y: f32, z: f32) -> Result<JsValue, JsValue> {
        let p = self.app()?.project(Vec3::new(x, y, z));
        Ok(p.map_or(JsValue::NULL, |p| to_js(&p.to_array())))
    }

    /// The tank's corners, `{min, max}`, metres.
    pub fn container(&self) -> Result<JsValue, JsValue> {
        let c = self.app()?.simulation().container();
        Ok(to_js(
            &serde_json::json!({ "min": c.min.to_array(), "max": c.max.to_array() }),
        ))
    }

    /// The running scene (tank, bodies, obstacles, parameters, camera, render settings) as
    /// pretty JSON, for export.
    #[wasm_bindgen(js_name = exportScene)]
    pub fn export_scene(&self) -> Result<String, JsValue> {
        Ok(self.app()?.scene().to_json())
    }

    /// Resolves to the share string of the running scene: put it in a URL as `?s=<string>`.
    #[wasm_bindgen(js_name = shareString)]
    pub fn share_string(&self) -> Result<js_sys::Promise, JsValue> {
        let scene = self.app()?.scene();
        Ok(wasm_bindgen_futures::future_to_promise(async move {
            deflate::encode(&scene)
                .await
                .map(JsValue::from)
                .map_err(|why| refused(format!("No share link: {why}.")))
        }))
    }

    /// Loads a scene from a share string or a URL with one in its `s` parameter (a URL
    /// without one is refused and the scene stays). Anything unreadable or out of range is
    /// replaced or clamped; resolves to the list of what was changed, in words.
    #[wasm_bindgen(js_name = loadShare)]
    pub fn load_share(&self, text: &str) -> js_sys::Promise {
        let link = match App::link_in(text) {
            Ok(link) => link,
            Err(e) => return js_sys::Promise::reject(&error(e)),
        };
        let inner = self.inner.clone();
        wasm_bindgen_futures::future_to_promise(async move {
            let decoded = deflate::decode(&link).await;
            let mut shell = inner.shell.borrow_mut();
            let app = &mut shell.as_mut().ok_or_else(destroyed)?.app;
            Ok(to_js(&app.load(decoded).map_err(error)?))
        })
    }

    /// Loads a scene from JSON (an exported file); like `loadShare`, returns what was changed.
    #[wasm_bindgen(js_name = importScene)]
    pub fn import_scene(&self, json: &str) -> Result<JsValue, JsValue> {
        let decoded = crate::scene::share::from_json(json)
            .map_err(|why| refused(format!("Kept the current scene: {why}.")))?;
        let changes = self.app_mut()?.load(decoded).map_err(error)?;
        Ok(to_js(&changes))
    }

    /// What was changed from the start-up options, in words.
    pub fn notices(&self) -> Result<JsValue, JsValue> {
        Ok(to_js(&self.app()?.notices()))
    }

    /// Opens the scene builder on the scene's starting layout (the simulation pauses);
    /// returns its state, as `editState()` does.
    #[wasm_bindgen(js_name = beginEdit)]
    pub fn begin_edit(&self) -> Result<JsValue, JsValue> {
        self.app_mut()?.begin_edit().map_err(error)?;
        self.edit_state()
    }

    /// The builder's items (`{list, index, name, centre, fields: [{label, key, axis, value,
    /// min, max}]}`) and `canUndo` / `canRedo`; `null` when it is closed.
    #[wasm_bindgen(js_name = editState)]
    pub fn edit_state(&self) -> Result<JsValue, JsValue> {
        Ok(self
            .app()?
            .edit_state()
            .map_or(JsValue::NULL, |(items, undo, redo)| {
                to_js(&serde_json::json!({ "items": items, "canUndo": undo, "canRedo": redo }))
            }))
    }

    /// Adds an item: `fluid`, `fluid_spheres`, `box`, `sphere` or `emitters`. Returns what
    /// the checks changed, in words.
    #[wasm_bindgen(js_name = addItem)]
    pub fn add_item(&self, kind: &str) -> Result<JsValue, JsValue> {
        let kind = NewItem::parse(kind).map_err(|e| error(e.into()))?;
        self.edit(Edit::Add(kind))
    }

    #[wasm_bindgen(js_name = deleteItem)]
    pub fn delete_item(&self, list: &str, index: f64) -> Result<JsValue, JsValue> {
        let (list, index) = item(list, index)?;
        self.edit(Edit::Delete(list, index))
    }

    /// Sets one number of an item (`axis` 0–2 for a vector's component, else `null`).
    #[wasm_bindgen(js_name = setItemField)]
    pub fn set_item_field(
        &self,
        list: &str,
        index: f64,
        key: &str,
        axis: JsValue,
        value: f64,
    ) -> Result<JsValue, JsValue> {
        let (list, index) = item(list, index)?;
        let axis = match axis.as_f64() {
            Some(a) if (0.0..3.0).contains(&a) && a.fract() == 0.0 => Some(a as usize),
            Some(a) => return Err(refused(format!("axis {a} is not 0, 1 or 2"))),
            None => None,
        };
        self.edit(Edit::Set {
            list,
            index,
            key: key.into(),
            axis,
            value,
        })
    }

    /// Drags a handle (`move`, `lift` or `size`) of an item by `(dx, dy)` CSS pixels from
    /// where the drag began; the simulation shows it at once. `endDrag()` makes the drag one
    /// step of history.
    #[wasm_bindgen(js_name = dragItem)]
    pub fn drag_item(
        &self,
        list: &str,
        index: f64,
        handle: &str,
        dx: f32,
        dy: f32,
    ) -> Result<JsValue, JsValue> {
        let (list, index) = item(list, index)?;
        let handle = Handle::parse(handle).map_err(|e| error(e.into()))?;
        if !(dx.is_finite() && dy.is_finite()) {
            return Err(refused("a drag must be a finite number of pixels"));
        }
        self.edit(Edit::Drag {
            list,
            index,
            handle,
            delta: Vec2::new(dx, dy),
        })
    }

    #[wasm_bindgen(js_name = endDrag)]
    pub fn end_drag(&self) -> Result<JsValue, JsValue> {
        self.edit(Edit::EndDrag)
    }

    pub fn undo(&self) -> Result<JsValue, JsValue> {
        self.edit(Edit::Undo)
    }

    pub fn redo(&self) -> Result<JsValue, JsValue> {
        self.edit(Edit::Redo)
    }

    /// Closes the builder; with `play` the edited scene runs.
    #[wasm_bindgen(js_name = endEdit)]
    pub fn end_edit(&self, play: bool) -> Result<(), JsValue> {
        self.app_mut()?.end_edit(play);
        Ok(())
    }

    /// Runs every render method and solver at a few particle counts and render scales for a
    /// fixed number of frames each (docs/API.md lists `options`), then gives the user's
    /// scene and settings back. Resolves to `{adapter, timestamps, scene, frames, warmup,
    /// notices, runs: [{mode, solver, particles, count, scale, canvas, frames, fps, frameMs,
    /// substeps, realtime, renderGpuMs, solverGpuMs}], csv, share, svg}`; rejects with an
    /// `Error` saying why for bad options, and one named `AbortError` when cancelled.
    pub fn benchmark(&self, options: JsValue) -> js_sys::Promise {
        let started = bench_options(&options)
            .and_then(|json| self.app_mut()?.start_benchmark(&json).map_err(error));
        if let Err(e) = started {
            return js_sys::Promise::reject(&e);
        }
        let (tx, rx) = futures_channel::oneshot::channel();
        *self.inner.bench.borrow_mut() = Some(tx);
        wasm_bindgen_futures::future_to_promise(async move {
            match rx.await {
                Ok(Ok(report)) => Ok(bench_result(&report)),
                Ok(Err(e)) => Err(error(e)),
                // The Tidepool object was freed while the benchmark ran.
                Err(_) => Err(refused("the benchmark stopped: the simulation was freed")),
            }
        })
    }

    /// Where the running benchmark is: `{run, runs, mode, solver, particles, scale, frame,
    /// frames, warmingUp, text}`, or `null` when none runs.
    #[wasm_bindgen(js_name = benchmarkProgress)]
    pub fn benchmark_progress(&self) -> Result<JsValue, JsValue> {
        Ok(self
            .app()?
            .benchmark_progress()
            .map_or(JsValue::NULL, |p| to_js(&p)))
    }

    /// Stops a running benchmark and gives the scene back; its promise rejects with an
    /// `AbortError`. Returns whether one was running.
    #[wasm_bindgen(js_name = cancelBenchmark)]
    pub fn cancel_benchmark(&self) -> Result<bool, JsValue> {
        let cancelled = self.app_mut()?.cancel_benchmark();
        self.inner.deliver_benchmark();
        Ok(cancelled)
    }

    /// Stops the simulation (and a running benchmark), cancels its pending animation frame,
    /// removes its listeners and destroys its GPU device and memory; every later call throws
    /// "this Tidepool was destroyed".
    pub fn destroy(&self) -> Result<(), JsValue> {
        self.cancel_benchmark()?;
        let inner = &self.inner;
        frame_loop::stop(inner);
        events::unlisten(inner);
        if let Some(shell) = inner.shell.borrow_mut().take() {
            shell.destroy();
        }
        Ok(())
    }

    /// For tests: loses the GPU device as a driver reset would, by `GPUDevice.destroy()` on
    /// the live device; the app recovers as from any loss it did not cause itself.
    #[wasm_bindgen(js_name = testLoseDevice)]
    pub fn test_lose_device(&self) -> Result<(), JsValue> {
        let app = self.app()?;
        let ctx = app.context().ok_or_else(|| {
            refused("this page runs without WebGPU: there is no GPU device to lose")
        })?;
        ctx.device.destroy();
        Ok(())
    }
}

impl Tidepool {
    fn app(&self) -> Result<std::cell::Ref<'_, App>, JsValue> {
        std::cell::Ref::filter_map(self.inner.shell.borrow(), |s| s.as_ref().map(|s| &s.app))
            .map_err(|_| destroyed())
    }

    fn app_mut(&self) -> Result<std::cell::RefMut<'_, App>, JsValue> {
        std::cell::RefMut::filter_map(self.inner.shell.borrow_mut(), |s| {
            s.as_mut().map(|s| &mut s.app)
        })
        .map_err(|_| destroyed())
    }

    fn edit(&self, edit: Edit) -> Result<JsValue, JsValue> {
        let changes = self.app_mut()?.edit(edit).map_err(error)?;
        Ok(to_js(&changes))
    }
}
