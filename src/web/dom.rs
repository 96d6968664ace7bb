//! Small browser helpers: messages on the page and facts about the screen.

use web_sys::HtmlCanvasElement;

fn window() -> Option<web_sys::Window> {
    web_sys::window()
}

pub fn console_error(message: &str) {
    web_sys::console::error_1(&message.into());
}

/// Reports a fatal error: to the console, and as a `tidepool:fatal` event on `window`
/// (`detail` holds the message), which the page shows in its banner.
pub fn report_fatal(message: &str) {
    console_error(message);
    dispatch("tidepool:fatal", message);
}

/// Tells the page something changed while the app ran (a smaller budget after the GPU
/// refused an allocation, a recovered device), as a `tidepool:notice` event on `window`.
pub fn report_notice(message: &str) {
    dispatch("tidepool:notice", message);
}

/// A `kind` event on `window` whose `detail` is `message`.
fn dispatch(kind: &str, message: &str) {
    let Some(w) = window() else {
        return;
    };
    let init = web_sys::CustomEventInit::new();
    init.set_detail(&message.into());
    if let Ok(event) = web_sys::CustomEvent::new_with_event_init_dict(kind, &init) {
        let _ = w.dispatch_event(&event);
    }
}

/// Sends panics to the console (with `console_error_panic_hook`) and to the page.
pub fn install_panic_hook() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        std::panic::set_hook(Box::new(|info| {
            console_error_panic_hook::hook(info);
            report_fatal(&format!(
                "Tidepool stopped because of a bug: {info}. Reloading the page starts it again; \
                 the browser console has the details."
            ));
        }));
    });
}

/// Whether the page is hidden (a background tab, a minimised window, a locked phone).
pub fn hidden() -> bool {
    window()
        .and_then(|w| w.document())
        .is_some_and(|d| d.visibility_state() == web_sys::VisibilityState::Hidden)
}

pub fn device_pixel_ratio() -> f64 {
    window().map_or(1.0, |w| w.device_pixel_ratio())
}

/// A touch-first device with a small screen: a phone, or a small tablet.
pub fn is_phone() -> bool {
    let Some(w) = window() else {
        return false;
    };
    let coarse = w
        .match_media("(pointer: coarse)")
        .ok()
        .flatten()
        .is_some_and(|m| m.matches());
    let small = w
        .screen()
        .ok()
        .and_then(|s| Some(s.width().ok()?.min(s.height().ok()?)))
        .is_some_and(|side| side <= 820);
    coarse && small
}

/// The canvas's size in CSS pixels.
pub fn css_size(canvas: &HtmlCanvasElement) -> glam::Vec2 {
    glam::Vec2::new(
        canvas.client_width().max(1) as f32,
        canvas.client_height().max(1) as f32,
    )
}

/// Whether this browser exposes WebGPU at all (`navigator.gpu`).
pub fn has_webgpu() -> bool {
    window().is_some_and(|w| {
        js_sys::Reflect::get(&w.navigator(), &"gpu".into())
            .is_ok_and(|g| !g.is_undefined() && !g.is_null())
    })
}

/// What the browser says about its WebGPU adapter (`GPUAdapter.info`), which wgpu does not
/// pass on: `"vendor architecture device description"`, and whether it is a fallback
/// (software) adapter.
pub async fn adapter_info() -> Option<(String, bool)> {
    use js_sys::Reflect;
    let nav = window()?.navigator();
    let gpu = Reflect::get(&nav, &"gpu".into()).ok()?;
    use wasm_bindgen::JsCast;
    let request: js_sys::Function = Reflect::get(&gpu, &"requestAdapter".into())
        .ok()?
        .dyn_into()
        .ok()?;
    let promise: js_sys::Promise = request.call0(&gpu).ok()?.dyn_into().ok()?;
    let adapter = wasm_bindgen_futures::JsFuture::from(promise).await.ok()?;
    if adapter.is_null() || adapter.is_undefined() {
        return None;
    }
    let info = Reflect::get(&adapter, &"info".into()).ok()?;
    let text = |key: &str| {
        Reflect::get(&info, &key.into())
            .ok()
            .and_then(|v| v.as_string())
            .unwrap_or_default()
    };
    let flag = |obj: &wasm_bindgen::JsValue| {
        Reflect::get(obj, &"isFallbackAdapter".into())
            .ok()
            .and_then(|v| v.as_bool())
            .unwrap_or(false)
    };
    let name = ["vendor", "architecture", "device", "description"]
        .map(text)
        .into_iter()
        .filter(|s| !s.is_empty())
        .collect::<Vec<_>>()
        .join(" ");
    Some((name, flag(&info) || flag(&adapter)))
}

/// A property of a JS object, by name; `undefined` where the object or the name is missing.
fn property(target: &wasm_bindgen::JsValue, key: &str) -> wasm_bindgen::JsValue {
    js_sys::Reflect::get(target, &key.into()).unwrap_or(wasm_bindgen::JsValue::UNDEFINED)
}

/// A number field of an event (`beta`, `gamma`); `None` where it is null or not a number.
pub fn number_field(event: &web_sys::Event, key: &str) -> Option<f64> {
    property(event, key).as_f64()
}

/// Whether the primary pointer is a finger: a phone or a tablet.
pub fn touch_first() -> bool {
    window()
        .and_then(|w| w.match_media("(pointer: coarse)").ok().flatten())
        .is_some_and(|m| m.matches())
}

/// Whether the browser has orientation events at all, and whether it asks the user's
/// permission before sending them (`DeviceOrientationEvent.requestPermission`, iOS).
pub fn orientation_sensor() -> (bool, bool) {
    let Some(w) = window() else {
        return (false, false);
    };
    let class = property(&w, "DeviceOrientationEvent");
    let present = !class.is_undefined() && !class.is_null() && sensors_allowed(&w);
    (present, property(&class, "requestPermission").is_function())
}

/// Whether this document may read motion sensors: a frame embedded without
/// `allow="accelerometer; gyroscope"` may not, and listening there only logs a violation.
/// Browsers without the Permissions Policy API allow them.
fn sensors_allowed(w: &web_sys::Window) -> bool {
    use wasm_bindgen::JsCast;
    let document = property(w, "document");
    let policy = [
        property(&document, "permissionsPolicy"),
        property(&document, "featurePolicy"),
    ]
    .into_iter()
    .find(|p| !p.is_undefined() && !p.is_null());
    let Some(policy) = policy else {
        return true;
    };
    let Ok(allows) = property(&policy, "allowsFeature").dyn_into::<js_sys::Function>() else {
        return true;
    };
    ["accelerometer", "gyroscope"].iter().all(|f| {
        allows
            .call1(&policy, &(*f).into())
            .map_or(true, |v| v.as_bool().unwrap_or(true))
    })
}

/// Asks for orientation events without a tap: Chrome grants it so, iOS refuses until the
/// user taps. Whether it was granted.
pub async fn orientation_granted() -> bool {
    use wasm_bindgen::JsCast;
    let Some(w) = window() else {
        return false;
    };
    let class = property(&w, "DeviceOrientationEvent");
    let Ok(ask) = property(&class, "requestPermission").dyn_into::<js_sys::Function>() else {
        return false;
    };
    let Some(promise) = ask
        .call0(&class)
        .ok()
        .and_then(|p| p.dyn_into::<js_sys::Promise>().ok())
    else {
        return false;
    };
    wasm_bindgen_futures::JsFuture::from(promise)
        .await
        .ok()
        .and_then(|answer| answer.as_string())
        .is_some_and(|answer| answer == "granted")
}

/// How far the browser has turned its content from the device's natural orientation,
/// degrees: `screen.orientation.angle`, or the older `window.orientation`; 0 where neither
/// says.
pub fn screen_angle() -> f64 {
    let Some(w) = window() else {
        return 0.0;
    };
    let screen = property(&w, "screen");
    property(&property(&screen, "orientation"), "angle")
        .as_f64()
        .or_else(|| property(&w, "orientation").as_f64())
        .unwrap_or(0.0)
}

/// The battery manager (`navigator.getBattery()`), where the browser has one.
pub async fn battery() -> Option<web_sys::EventTarget> {
    use wasm_bindgen::JsCast;
    let nav = window()?.navigator();
    let get: js_sys::Function = property(&nav, "getBattery").dyn_into().ok()?;
    let promise: js_sys::Promise = get.call0(&nav).ok()?.dyn_into().ok()?;
    let manager = wasm_bindgen_futures::JsFuture::from(promise).await.ok()?;
    manager.dyn_into().ok()
}

/// Whether a battery manager says it charges, and how full it is (0–1).
pub fn battery_state(manager: &web_sys::EventTarget) -> Option<(bool, f64)> {
    Some((
        property(manager, "charging").as_bool()?,
        property(manager, "level").as_f64()?,
    ))
}

/// Animation frames a [`Cadence`] probe times.
const PROBE_FRAMES: usize = 10;
/// The longest frame interval a probe trusts as the display's, ms: a longer one is the page
/// being busy, not the display.
const PROBE_MAX_INTERVAL_MS: f64 = 50.0;

type FrameClosure = wasm_bindgen::closure::Closure<dyn FnMut(f64)>;

/// Times a few animation frames while the app starts (before it draws anything), to learn
/// how often the display refreshes: the quickest interval is the display's, however busy the
/// page was between. Cancels its frame when dropped.
pub struct Cadence {
    times: std::rc::Rc<std::cell::RefCell<Vec<f64>>>,
    callback: std::rc::Rc<std::cell::RefCell<Option<FrameClosure>>>,
    id: std::rc::Rc<std::cell::Cell<Option<i32>>>,
}

fn request_probe(callback: &std::cell::RefCell<Option<FrameClosure>>) -> Option<i32> {
    use wasm_bindgen::JsCast;
    let callback = callback.borrow();
    window()?
        .request_animation_frame(callback.as_ref()?.as_ref().unchecked_ref())
        .ok()
}

impl Cadence {
    pub fn start() -> Self {
        use std::rc::Rc;
        let times = Rc::new(std::cell::RefCell::new(Vec::new()));
        let callback = Rc::new(std::cell::RefCell::new(None));
        let id = Rc::new(std::cell::Cell::new(None));
        let (t, again, i) = (times.clone(), Rc::downgrade(&callback), id.clone());
        *callback.borrow_mut() = Some(FrameClosure::new(move |now: f64| {
            i.set(None);
            t.borrow_mut().push(now);
            if t.borrow().len() < PROBE_FRAMES {
                if let Some(cb) = again.upgrade() {
                    i.set(request_probe(&cb));
                }
            }
        }));
        id.set(request_probe(&callback));
        Self {
            times,
            callback,
            id,
        }
    }

    /// The display's refresh rate, Hz, once two frames came back to back.
    pub fn hz(&self) -> Option<f64> {
        let times = self.times.borrow();
        let quickest = times
            .windows(2)
            .map(|w| w[1] - w[0])
            .filter(|dt| dt.is_finite() && *dt > 0.0)
            .min_by(f64::total_cmp)?;
        (quickest <= PROBE_MAX_INTERVAL_MS).then(|| 1000.0 / quickest)
    }
}

impl Drop for Cadence {
    fn drop(&mut self) {
        if let (Some(w), Some(id)) = (window(), self.id.take()) {
            let _ = w.cancel_animation_frame(id);
        }
        self.callback.borrow_mut().take();
    }
}
