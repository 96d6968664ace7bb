//! Device loss: the frame loop has stopped; a new adapter and device are asked for and the
//! running scene is rebuilt on them from its share string, unless the device was lost
//! [`MAX_LOSSES`] times within a minute.

use super::api::{deliver_benchmark, start_loop, Inner};
use super::dom;
use super::shell::Shell;
use crate::app::recovery::{Restore, MAX_LOSSES};
use std::rc::Rc;

pub fn recover(inner: Rc<Inner>, why: String, now: f64) {
    let Some(restore) = inner.shell.borrow_mut().as_mut().map(|s| {
        s.app.cancel_benchmark();
        Restore::capture(&s.app)
    }) else {
        return;
    };
    deliver_benchmark(&inner);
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
                start_loop(&inner);
            }
            Err(e) => dom::report_fatal(&format!(
                "The GPU device was lost ({why}) and a new one could not start: {e}. \
                 Reloading the page may help."
            )),
        }
    });
}
