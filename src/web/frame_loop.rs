//! The animation-frame loop: one frame of the app per animation frame, parked while the page
//! is hidden, and restarted on a new device after a device loss.
//!
//! Device loss: the frame loop has stopped; a new adapter and device are asked for and the
//! running scene is rebuilt on them from its share string, unless the device was lost
//! [`MAX_LOSSES`] times within a minute.

use super::dom;
use super::page::Inner;
use super::shell::Shell;
use crate::app::recovery::{Restore, MAX_LOSSES};
use std::rc::Rc;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// Starts the loop, or starts it again after a device loss.
pub(super) fn start(inner: &Rc<Inner>) {
    let weak = Rc::downgrade(inner);
    let f = Closure::new(move |now: f64| {
        if let Some(inner) = weak.upgrade() {
            run_frame(&inner, now);
        }
    });
    *inner.frame.borrow_mut() = Some(f);
    request_frame(inner);
}

/// No GPU work while the page is hidden: the pending frame is cancelled and the loop parks;
/// it starts again when the page shows, and that frame integrates one frame's time, not the
/// time away.
pub(super) fn visibility_changed(inner: &Inner) {
    if dom::hidden() {
        if let (Some(w), Some(id)) = (web_sys::window(), inner.frame_id.take()) {
            let _ = w.cancel_animation_frame(id);
            park(inner);
        }
    } else if inner.parked.replace(false) {
        request_frame(inner);
    }
}

fn park(inner: &Inner) {
    inner.parked.set(true);
    if let Some(shell) = inner.shell.borrow_mut().as_mut() {
        shell.app.suspend();
    }
}

fn request_frame(inner: &Inner) {
    if dom::hidden() {
        park(inner);
        return;
    }
    if let (Some(w), Some(f)) = (web_sys::window(), inner.frame.borrow().as_ref()) {
        inner
            .frame_id
            .set(w.request_animation_frame(f.as_ref().unchecked_ref()).ok());
    }
}

/// Runs one animation frame; the loop stops when the device is lost, and recovery starts.
fn run_frame(inner: &Rc<Inner>, now: f64) {
    inner.frame_id.set(None);
    let lost = {
        let mut shell = inner.shell.borrow_mut();
        let Some(shell) = shell.as_mut() else {
            return;
        };
        match shell.lost() {
            Some(why) => Some(why),
            None => {
                shell.frame(now);
                for notice in shell.app.take_new_notices() {
                    dom::report_notice(&notice);
                }
                None
            }
        }
    };
    inner.deliver_benchmark();
    match lost {
        Some(why) => recover(inner.clone(), why, now),
        None => request_frame(inner),
    }
}

/// Cancels the pending frame and drops the loop's callback, for `destroy()`.
pub(super) fn stop(inner: &Inner) {
    if let (Some(w), Some(id)) = (web_sys::window(), inner.frame_id.take()) {
        let _ = w.cancel_animation_frame(id);
    }
    inner.frame.borrow_mut().take();
    inner.parked.set(false);
}

fn recover(inner: Rc<Inner>, why: String, now: f64) {
    let Some(restore) = inner.shell.borrow_mut().as_mut().map(|s| {
        s.app.cancel_benchmark();
        Restore::capture(&s.app)
    }) else {
        return;
    };
    inner.deliver_benchmark();
    if !inner.losses.borrow_mut().record(now) {
        dom::report_fatal(&format!(
            "The GPU device was lost {MAX_LOSSES} times within a minute (last: {why}); \
             Tidepool stopped. Reloading the page starts it again."
        ));
        return;
    }
    dom::report_notice(&format!(
        "The GPU device was lost ({why}); starting the scene again on a new one."
    ));
    wasm_bindgen_futures::spawn_local(async move {
        match Shell::new(inner.canvas.clone(), restore.options()).await {
            Ok(mut shell) => {
                let mut current = inner.shell.borrow_mut();
                // Destroyed meanwhile: the new device goes too.
                if current.is_none() {
                    drop(current);
                    shell.destroy();
                    return;
                }
                restore.apply(&mut shell.app);
                if let Some(old) = current.replace(shell) {
                    drop(old);
                }
                drop(current);
                dom::report_notice("The simulation is running again on a new GPU device.");
                start(&inner);
            }
            Err(e) => dom::report_fatal(&format!(
                "The GPU device was lost ({why}) and a new one could not start: {e}. \
                 Reloading the page may help."
            )),
        }
    });
}
