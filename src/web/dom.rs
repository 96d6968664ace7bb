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
    let Some(w) = window() else {
        return;
    };
    let init = web_sys::CustomEventInit::new();
    init.set_detail(&message.into());
    if let Ok(event) = web_sys::CustomEvent::new_with_event_init_dict("tidepool:fatal", &init) {
        let _ = w.dispatch_event(&event);
    }
}

/// Tells the page something changed while the app ran (a smaller budget after the GPU
/// refused an allocation, a recovered device), as a `tidepool:notice` event on `window`.
pub fn report_notice(message: &str) {
    let Some(w) = window() else {
        return;
    };
    let init = web_sys::CustomEventInit::new();
    init.set_detail(&message.into());
    if let Ok(event) = web_sys::CustomEvent::new_with_event_init_dict("tidepool:notice", &init) {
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
