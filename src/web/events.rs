//! The page's listeners: pointer and wheel input on the canvas, page visibility, the
//! device's orientation for tilt gravity and the battery for adaptive quality.

use super::dom;
use super::frame_loop::visibility_changed;
use super::page::{Inner, Listener};
use crate::app::input::{PointerInput, PointerKind, Press};
use crate::app::quality::Power;
use crate::app::tilt::Tilt;
use std::rc::{Rc, Weak};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{PointerEvent, WheelEvent};

fn handle(inner: &Inner, event: &web_sys::Event) {
    let canvas = &inner.canvas;
    let mut shell = inner.shell.borrow_mut();
    let Some(shell) = shell.as_mut() else {
        return;
    };
    let local = |e: &web_sys::MouseEvent| shell.local(e);
    let input = match event.type_().as_str() {
        "pointerdown" => {
            let Some(e) = event.dyn_ref::<PointerEvent>() else {
                return;
            };
            event.prevent_default();
            let _ = canvas.set_pointer_capture(e.pointer_id());
            PointerInput::Down(Press {
                id: e.pointer_id(),
                at: local(e),
                kind: PointerKind::from_dom(&e.pointer_type()),
                button: e.button(),
                pull: e.shift_key() || e.ctrl_key() || e.alt_key() || e.meta_key(),
                time: event.time_stamp(),
            })
        }
        "pointermove" => {
            let Some(e) = event.dyn_ref::<PointerEvent>() else {
                return;
            };
            PointerInput::Move {
                id: e.pointer_id(),
                at: local(e),
            }
        }
        "pointerup" | "pointercancel" => {
            let Some(e) = event.dyn_ref::<PointerEvent>() else {
                return;
            };
            PointerInput::Up {
                id: e.pointer_id(),
                time: event.time_stamp(),
            }
        }
        "wheel" => {
            let Some(e) = event.dyn_ref::<WheelEvent>() else {
                return;
            };
            event.prevent_default();
            let scale = match e.delta_mode() {
                1 => 16.0,
                2 => f64::from(canvas.client_height()),
                _ => 1.0,
            };
            PointerInput::Wheel((e.delta_y() * scale) as f32)
        }
        "contextmenu" => {
            event.prevent_default();
            return;
        }
        _ => return,
    };
    shell.app.pointer(input);
}

const EVENTS: [&str; 6] = [
    "pointerdown",
    "pointermove",
    "pointerup",
    "pointercancel",
    "wheel",
    "contextmenu",
];

pub(super) fn listen(inner: &Rc<Inner>) -> Result<(), JsValue> {
    let options = web_sys::AddEventListenerOptions::new();
    // Wheel and touch defaults (page zoom, scroll) must be cancellable.
    options.set_passive(false);
    for name in EVENTS {
        let weak: Weak<Inner> = Rc::downgrade(inner);
        let f: Listener = Closure::new(move |e: web_sys::Event| {
            if let Some(inner) = weak.upgrade() {
                handle(&inner, &e);
            }
        });
        inner
            .canvas
            .add_event_listener_with_callback_and_add_event_listener_options(
                name,
                f.as_ref().unchecked_ref(),
                &options,
            )?;
        inner.listeners.borrow_mut().push((name, f));
    }
    let weak: Weak<Inner> = Rc::downgrade(inner);
    let f: Listener = Closure::new(move |_: web_sys::Event| {
        if let Some(inner) = weak.upgrade() {
            visibility_changed(&inner);
        }
    });
    if let Some(d) = web_sys::window().and_then(|w| w.document()) {
        d.add_event_listener_with_callback("visibilitychange", f.as_ref().unchecked_ref())?;
    }
    *inner.visibility.borrow_mut() = Some(f);
    Ok(())
}

/// Adds `f` as a listener for `name` on `target`, removed on `destroy()`.
fn listen_on(
    inner: &Rc<Inner>,
    target: web_sys::EventTarget,
    name: &'static str,
    f: impl FnMut(&Inner, &web_sys::Event) + 'static,
) -> Result<(), JsValue> {
    let weak: Weak<Inner> = Rc::downgrade(inner);
    let mut f = f;
    let listener: Listener = Closure::new(move |e: web_sys::Event| {
        if let Some(inner) = weak.upgrade() {
            f(&inner, &e);
        }
    });
    target.add_event_listener_with_callback(name, listener.as_ref().unchecked_ref())?;
    inner.others.borrow_mut().push((target, name, listener));
    Ok(())
}

/// Orientation readings go to tilt gravity, which ignores them while it is off.
pub(super) fn listen_to_tilt(inner: &Rc<Inner>) -> Result<(), JsValue> {
    let Some(w) = web_sys::window().filter(|_| dom::orientation_sensor().0) else {
        return Ok(());
    };
    listen_on(inner, w.into(), "deviceorientation", |inner, e| {
        // A reading dispatched from inside a call on the API waits for the next one.
        let Ok(mut shell) = inner.shell.try_borrow_mut() else {
            return;
        };
        if let Some(shell) = shell.as_mut() {
            shell.app.tilt_reading(
                dom::number_field(e, "beta"),
                dom::number_field(e, "gamma"),
                dom::screen_angle(),
            );
        }
    })
}

/// Where the browser has `requestPermission`, asks without a tap: granted (Chrome), tilt
/// starts on; refused (iOS, until the user taps), it waits for the page's button.
pub(super) fn ask_for_tilt(inner: &Rc<Inner>) {
    let weak = Rc::downgrade(inner);
    wasm_bindgen_futures::spawn_local(async move {
        if !dom::orientation_granted().await {
            return;
        }
        let Some(inner) = weak.upgrade() else {
            return;
        };
        let Ok(mut shell) = inner.shell.try_borrow_mut() else {
            return;
        };
        if let Some(shell) = shell.as_mut() {
            shell.app.tilt_asks(false);
            shell.app.start_tilt(Tilt::starts_on(true, true, false));
        }
    });
}

/// The battery's charge, now and whenever it changes, for adaptive quality's target.
pub(super) fn watch_battery(inner: &Rc<Inner>) {
    let weak = Rc::downgrade(inner);
    wasm_bindgen_futures::spawn_local(async move {
        let Some(manager) = dom::battery().await else {
            return;
        };
        let Some(inner) = weak.upgrade() else {
            return;
        };
        let update = |inner: &Inner, manager: &web_sys::EventTarget| {
            if let Ok(mut shell) = inner.shell.try_borrow_mut() {
                if let Some(shell) = shell.as_mut() {
                    let power = Power {
                        battery: dom::battery_state(manager),
                        ..shell.app.quality().power()
                    };
                    shell.app.set_power(power);
                }
            }
        };
        if inner.shell.borrow().is_none() {
            return;
        }
        update(&inner, &manager);
        for name in ["chargingchange", "levelchange"] {
            let m = manager.clone();
            let _ = listen_on(&inner, manager.clone(), name, move |inner, _| {
                update(inner, &m)
            });
        }
    });
}

/// Removes every listener `listen`, `listen_to_tilt` and `watch_battery` added, for
/// `destroy()`.
pub(super) fn unlisten(inner: &Inner) {
    for (name, f) in inner.listeners.borrow_mut().drain(..) {
        let _ = inner
            .canvas
            .remove_event_listener_with_callback(name, f.as_ref().unchecked_ref());
    }
    for (target, name, f) in inner.others.borrow_mut().drain(..) {
        let _ = target.remove_event_listener_with_callback(name, f.as_ref().unchecked_ref());
    }
    if let (Some(d), Some(f)) = (
        web_sys::window().and_then(|w| w.document()),
        inner.visibility.borrow_mut().take(),
    ) {
        let _ =
            d.remove_event_listener_with_callback("visibilitychange", f.as_ref().unchecked_ref());
    }
}
