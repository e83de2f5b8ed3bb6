//! What the page's and the workers' wasm modules share: the panic hook and the host clock.
//!
//! Panics in wasm abort the instance; before that, the hook hands the message to JS
//! (`globalThis.__mmPanic(message)` when defined, else `console.error`) so the page can show a
//! recovery message instead of going blank.

use std::sync::Once;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// Milliseconds from `performance.now()` (window or worker).
pub fn now_ms() -> f64 {
    js_sys::Reflect::get(&js_sys::global(), &JsValue::from_str("performance"))
        .ok()
        .and_then(|p| p.dyn_into::<web_sys::Performance>().ok())
        .map(|p| p.now())
        .unwrap_or(0.0)
}

/// The host's clock for budgets, as the core wants it.
pub fn clock() -> impl Fn() -> f64 {
    now_ms
}

/// A core error as a JS value (its message).
pub fn err(e: impl std::fmt::Display) -> JsValue {
    JsValue::from_str(&e.to_string())
}

static HOOK: Once = Once::new();

/// Installs the hook (idempotent). Called by every entry point that builds state.
#[wasm_bindgen(js_name = installPanicHook)]
pub fn install() {
    HOOK.call_once(|| {
        std::panic::set_hook(Box::new(|info| {
            let message = info.to_string();
            let global = js_sys::global();
            let handler = js_sys::Reflect::get(&global, &JsValue::from_str("__mmPanic"))
                .ok()
                .and_then(|f| f.dyn_into::<js_sys::Function>().ok());
            match handler {
                Some(f) => {
                    let _ = f.call1(&JsValue::NULL, &JsValue::from_str(&message));
                }
                None => web_sys::console::error_1(&JsValue::from_str(&message)),
            }
        }));
    });
}

/// Panics on purpose, for the recovery tests (`?test&panic=xy|z`).
#[wasm_bindgen(js_name = injectPanic)]
pub fn inject_panic(what: &str) {
    install();
    panic!("injected panic in the {what} worker (test)");
}
