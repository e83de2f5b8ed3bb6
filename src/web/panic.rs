//! Panics in wasm abort the instance; before that, the hook hands the message to JS
//! (`globalThis.__mmPanic(message)` when defined, else `console.error`) so the page can show a
//! recovery message instead of going blank.

use std::sync::Once;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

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
