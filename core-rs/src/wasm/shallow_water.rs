//! JS wrappers of [`crate::shallow_water::analytic`]: the analytic 1D solutions the page draws
//! beside the simulation (the simulation itself runs in WGSL, not here).

use wasm_bindgen::prelude::*;

use super::*;
use crate::shallow_water::analytic::Solution;

/// Depths (m) of an analytic solution at the positions `xs` (m) and time `t` (s ≥ 0).
///
/// `waterAnalytic(case: string, paramsJson: string, xs: Float64Array, t: number): Float64Array`
///
/// * `case`: `"stoker"` (wet dam break), `"ritter"` (dry dam break) or `"thacker"` (planar
///   surface oscillating in a parabolic bowl).
/// * `paramsJson`: a JSON object of name → number, each optional (defaults: the page's
///   `dam_break`, `dry_dam_break` and `bowl` presets in the 8 m box): stoker `hl`, `hr`, `x0`;
///   ritter `hl`, `x0`; thacker `h0`, `a`, `eta`, `xc` (ground h0·(x − xc)²/a², wet-interval
///   centre xc + eta·cos ωt); every case also `g` (9.81). `""` or `"{}"`: the defaults.
/// * returns one depth per x, the same length as `xs` (a copy).
///
/// Throws an `Error` naming the problem: an unknown case or parameter, a non-number or
/// out-of-range value (e.g. `hr ≥ hl`), t < 0, a non-finite t or x.
#[wasm_bindgen(js_name = waterAnalytic)]
pub fn water_analytic(
    case: &str,
    params_json: &str,
    xs: &[f64],
    t: f64,
) -> Result<Vec<f64>, JsError> {
    let s = Solution::from_json(case, params_json).map_err(js_err)?;
    s.profile(xs, t).map_err(js_err)
}

/// Until when (s) the analytic solution is also the one of a walled box [0, `boxLength`] m:
/// until the first wave reaches a wall (dam breaks), or while the wet interval stays inside
/// (Thacker). `Infinity` when it always holds, 0 when it never does (the page's bowl spills
/// over the wall at x = 8 m from the start).
///
/// `waterAnalyticValidUntil(case: string, paramsJson: string, boxLength: number): number`
///
/// Same `case` and `paramsJson` as `waterAnalytic`. Throws an `Error` on bad parameters, a
/// length that is not finite and > 0, or a dam outside the box.
#[wasm_bindgen(js_name = waterAnalyticValidUntil)]
pub fn water_analytic_valid_until(
    case: &str,
    params_json: &str,
    box_length: f64,
) -> Result<f64, JsError> {
    let s = Solution::from_json(case, params_json).map_err(js_err)?;
    s.valid_until(box_length).map_err(js_err)
}
