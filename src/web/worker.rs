//! The page's end of [`crate::sim::remote`]: [`WorkerLink`] starts `web/sim-worker.js`, which
//! loads the worker's own module (`super::sim_worker`, built by scripts/build-workers.sh),
//! or in a cross-origin isolated page its threaded build, and hands it every message.

use crate::sim::remote::{pool_threads, Link, Wire};
use std::cell::RefCell;
use std::collections::VecDeque;
use std::rc::Rc;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

type Handler = Closure<dyn FnMut(web_sys::MessageEvent)>;
type ErrorHandler = Closure<dyn FnMut(web_sys::ErrorEvent)>;

/// The page's side: a worker running `sim-worker.js` beside the page's loader.
pub struct WorkerLink {
    worker: web_sys::Worker,
    inbox: Rc<RefCell<VecDeque<Vec<f32>>>>,
    failed: Rc<RefCell<Option<String>>>,
    notices: Rc<RefCell<VecDeque<String>>>,
    _on_message: Handler,
    _on_error: ErrorHandler,
}

/// The URLs the worker needs, as the page's loader tag names them.
struct ModuleUrls {
    /// `sim-worker.js`, beside the loader script.
    worker: String,
    /// The worker's own single-thread module (wasm-bindgen JS and wasm).
    js: String,
    wasm: String,
    /// The threaded build's, where the web build made one.
    threaded: Option<(String, String)>,
}

fn module_urls() -> Result<ModuleUrls, String> {
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let tag = document
        .query_selector("script[data-tidepool-js]")
        .ok()
        .flatten()
        .ok_or("the page has no Tidepool loader script to start a worker from")?;
    let base = document.base_uri().ok().flatten().unwrap_or_default();
    let absolute = |attr: &str| -> Result<String, String> {
        let value = tag
            .get_attribute(attr)
            .ok_or_else(|| format!("the loader script lacks {attr}"))?;
        web_sys::Url::new_with_base(&value, &base)
            .map(|u| u.href())
            .map_err(|_| format!("{value} is not a URL"))
    };
    let loader = absolute("src")?;
    let worker = web_sys::Url::new_with_base("sim-worker.js", &loader)
        .map(|u| u.href())
        .map_err(|_| "no URL for the worker script".to_string())?;
    Ok(ModuleUrls {
        worker,
        js: absolute("data-tidepool-worker-js")?,
        wasm: absolute("data-tidepool-worker-wasm")?,
        threaded: absolute("data-tidepool-threads-js")
            .and_then(|js| Ok((js, absolute("data-tidepool-threads-wasm")?)))
            .ok(),
    })
}

/// Whether the page may share memory with its workers (COOP and COEP headers), which wasm
/// threads need.
fn cross_origin_isolated() -> bool {
    js_sys::Reflect::get(&js_sys::global(), &"crossOriginIsolated".into())
        .map(|v| v.is_truthy())
        .unwrap_or(false)
}

/// The worker's first message: the module to load, and where the page is cross-origin
/// isolated, the threaded build and its pool's size (the single-thread module stays the
/// fallback).
fn first_message(urls: &ModuleUrls) -> Result<js_sys::Object, JsValue> {
    let first = js_sys::Object::new();
    js_sys::Reflect::set(&first, &"js".into(), &urls.js.as_str().into())?;
    js_sys::Reflect::set(&first, &"wasm".into(), &urls.wasm.as_str().into())?;
    if let Some((js, wasm)) = urls.threaded.as_ref().filter(|_| cross_origin_isolated()) {
        let cores = web_sys::window()
            .map(|w| w.navigator().hardware_concurrency())
            .unwrap_or(f64::NAN);
        let threaded = js_sys::Object::new();
        js_sys::Reflect::set(&threaded, &"js".into(), &js.as_str().into())?;
        js_sys::Reflect::set(&threaded, &"wasm".into(), &wasm.as_str().into())?;
        js_sys::Reflect::set(
            &threaded,
            &"threads".into(),
            &(pool_threads(cores) as u32).into(),
        )?;
        js_sys::Reflect::set(&first, &"threaded".into(), &threaded)?;
    }
    Ok(first)
}

impl WorkerLink {
    pub fn start() -> Result<Self, String> {
        let urls = module_urls()?;
        let options = web_sys::WorkerOptions::new();
        options.set_type(web_sys::WorkerType::Module);
        let worker = web_sys::Worker::new_with_options(&urls.worker, &options)
            .map_err(|_| "the browser refused to start the simulation's worker".to_string())?;
        let inbox: Rc<RefCell<VecDeque<Vec<f32>>>> = Rc::default();
        let failed: Rc<RefCell<Option<String>>> = Rc::default();
        let notices: Rc<RefCell<VecDeque<String>>> = Rc::default();
        let (to, fail, say) = (inbox.clone(), failed.clone(), notices.clone());
        let on_message: Handler = Closure::new(move |e: web_sys::MessageEvent| {
            let data = e.data();
            if let Some(array) = data.dyn_ref::<js_sys::Float32Array>() {
                to.borrow_mut().push_back(array.to_vec());
            } else if let Some(why) = data.as_string() {
                fail.borrow_mut().get_or_insert(why);
            } else if let Some(notice) = js_sys::Reflect::get(&data, &"notice".into())
                .ok()
                .and_then(|n| n.as_string())
            {
                say.borrow_mut().push_back(notice);
            }
        });
        let fail = failed.clone();
        let on_error: ErrorHandler = Closure::new(move |e: web_sys::ErrorEvent| {
            e.prevent_default();
            fail.borrow_mut().get_or_insert(e.message());
        });
        worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        let first = first_message(&urls).map_err(|_| "no message")?;
        worker
            .post_message(&first)
            .map_err(|_| "the worker took no message".to_string())?;
        Ok(Self {
            worker,
            inbox,
            failed,
            notices,
            _on_message: on_message,
            _on_error: on_error,
        })
    }
}

impl Link for WorkerLink {
    fn send(&mut self, wire: Wire) {
        let bulk = js_sys::Float32Array::from(wire.bulk.as_slice());
        let message = js_sys::Object::new();
        let sent = js_sys::Reflect::set(&message, &"header".into(), &wire.header.into())
            .and_then(|_| js_sys::Reflect::set(&message, &"bulk".into(), &bulk))
            .and_then(|_| {
                self.worker
                    .post_message_with_transfer(&message, &js_sys::Array::of1(&bulk.buffer()))
            });
        if sent.is_err() {
            self.failed
                .borrow_mut()
                .get_or_insert("the worker took no message".into());
        }
    }

    fn receive(&mut self) -> Option<Vec<f32>> {
        self.inbox.borrow_mut().pop_front()
    }

    fn failure(&self) -> Option<String> {
        self.failed.borrow().clone()
    }

    fn take_notice(&mut self) -> Option<String> {
        self.notices.borrow_mut().pop_front()
    }
}

impl Drop for WorkerLink {
    fn drop(&mut self) {
        self.worker.set_onmessage(None);
        self.worker.set_onerror(None);
        self.worker.terminate();
    }
}
