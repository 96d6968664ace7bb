//! The page's state for one `Tidepool`: its shell, canvas, frame loop, listeners and the
//! benchmark's waiting promise, shared by the exports, the frame loop and the listeners.

use super::shell::Shell;
use crate::app::benchmark::report::Report;
use crate::app::recovery::Losses;
use crate::app::AppError;
use std::cell::{Cell, RefCell};
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

pub(super) type Listener = Closure<dyn FnMut(web_sys::Event)>;
pub(super) type FrameCallback = Closure<dyn FnMut(f64)>;
pub(super) type BenchOutcome = Result<Report, AppError>;

pub(super) struct Inner {
    /// `None` once destroyed.
    pub(super) shell: RefCell<Option<Shell>>,
    pub(super) canvas: HtmlCanvasElement,
    pub(super) frame: RefCell<Option<FrameCallback>>,
    /// The animation frame requested and not yet run.
    pub(super) frame_id: Cell<Option<i32>>,
    /// The loop stopped because the page is hidden: the next `visibilitychange` to visible
    /// starts it again.
    pub(super) parked: Cell<bool>,
    /// The document's `visibilitychange` listener.
    pub(super) visibility: RefCell<Option<Listener>>,
    pub(super) losses: RefCell<Losses>,
    pub(super) listeners: RefCell<Vec<(&'static str, Listener)>>,
    /// Listeners elsewhere: the window's orientation events, the battery's changes.
    pub(super) others: RefCell<Vec<(web_sys::EventTarget, &'static str, Listener)>>,
    /// Where the running benchmark's outcome goes: the promise `benchmark()` returned.
    pub(super) bench: RefCell<Option<futures_channel::oneshot::Sender<BenchOutcome>>>,
}

impl Inner {
    pub(super) fn new(shell: Shell, canvas: HtmlCanvasElement) -> Self {
        Self {
            shell: RefCell::new(Some(shell)),
            canvas,
            frame: RefCell::new(None),
            frame_id: Cell::new(None),
            parked: Cell::new(false),
            visibility: RefCell::new(None),
            losses: RefCell::new(Losses::default()),
            listeners: RefCell::new(Vec::new()),
            others: RefCell::new(Vec::new()),
            bench: RefCell::new(None),
        }
    }

    /// Hands a finished benchmark's outcome to the promise waiting for it.
    pub(super) fn deliver_benchmark(&self) {
        let Some(outcome) = self
            .shell
            .borrow_mut()
            .as_mut()
            .and_then(|s| s.app.take_benchmark())
        else {
            return;
        };
        if let Some(tx) = self.bench.borrow_mut().take() {
            let _ = tx.send(outcome);
        }
    }
}
