//! The wasm-bindgen façade (feature `wasm`): thin wrappers, no logic. Every error of the core
//! becomes a thrown JS `Error` with the core's message. `Vec<f64>` results arrive in JS as
//! `Float64Array` copies (no view of WASM memory is handed out).
//!
//! One file per chapter: `wasm/<topic>.rs` wraps `crate::<topic>`.

use wasm_bindgen::prelude::*;

/// Version of the core crate (Cargo's package version).
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// The parameter table of chapter `id` as JSON text (`{"chapter", "params": [...]}`, see
/// `crate::common::params::ParamDef::json`); the page builds its panel and validates URLs
/// from it.
#[wasm_bindgen(js_name = chapterParams)]
pub fn chapter_params(id: &str) -> Result<String, JsError> {
    crate::chapters::params_of(id)
        .map(|t| crate::common::params::table_json(id, t))
        .ok_or_else(|| js_err(format!("no parameter table for chapter '{id}'")))
}

/// A plain JS object of named fields: how the façade hands over a record of results (named,
/// not an index array; the TypeScript shape is declared next to each use with
/// `typescript_custom_section`).
pub(crate) fn record(fields: &[(&str, JsValue)]) -> JsValue {
    let o = js_sys::Object::new();
    for (k, v) in fields {
        // setting a property on a fresh plain object cannot fail
        let _ = js_sys::Reflect::set(&o, &JsValue::from_str(k), v);
    }
    o.into()
}

pub(crate) fn js_err(msg: String) -> JsError {
    JsError::new(&msg)
}

mod articulated;
mod balance;
mod cloth;
mod collisions;
mod integrators;
mod mocap;
mod motion_graph;
mod pd_tracking;
mod ragdoll;
mod shallow_water;
mod simbicon;

pub use articulated::*;
pub use balance::*;
pub use cloth::*;
pub use collisions::*;
pub use integrators::*;
pub use mocap::*;
pub use motion_graph::*;
pub use pd_tracking::*;
pub use ragdoll::*;
pub use shallow_water::*;
pub use simbicon::*;
