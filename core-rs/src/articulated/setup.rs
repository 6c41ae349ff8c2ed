//! A lab from the chapter's parameters by name (the page's panel and URL, as JSON): each value
//! checked against [`super::PARAMS`], absent ones at their defaults.

use serde_json::{Map, Value};

use super::baraff::Stabilise;
use super::lab::{Config, Lab, Method};
use super::model::{Mechanism, Model};
use super::sim::{Ground, Integrator};
use super::PARAMS;
use crate::common::bvh;
use crate::common::params::{find, Kind};
use crate::common::physics::build::{build, BuildOptions};
use crate::common::skeleton::Clip;

/// Ground damping (N·s/m) and friction of the penalty ground (not on the panel).
pub const GROUND_DAMPING: f64 = 50.0;
pub const GROUND_FRICTION: f64 = 0.8;

/// Reads the parameter values of a JSON object, checked against the table.
pub struct Values<'a> {
    map: &'a Map<String, Value>,
}

impl<'a> Values<'a> {
    pub fn new(map: &'a Map<String, Value>) -> Result<Values<'a>, String> {
        for k in map.keys() {
            if find(PARAMS, k).is_none() {
                return Err(format!("articulated has no parameter '{k}'"));
            }
        }
        Ok(Values { map })
    }

    /// A number (float, int), checked.
    pub fn num(&self, name: &str) -> Result<f64, String> {
        let def = find(PARAMS, name).ok_or_else(|| format!("no parameter {name}"))?;
        match self.map.get(name) {
            None => Ok(def.default_number()),
            Some(v) => {
                let x = v.as_f64().ok_or_else(|| {
                    format!("articulated parameter {name} must be a number, got {v}")
                })?;
                def.check("articulated", x)
            }
        }
    }

    /// A flag (true/false, or 1/0).
    pub fn flag(&self, name: &str) -> Result<bool, String> {
        let def = find(PARAMS, name).ok_or_else(|| format!("no parameter {name}"))?;
        match self.map.get(name) {
            None => Ok(def.default_number() != 0.0),
            Some(Value::Bool(b)) => Ok(*b),
            Some(v) => match v.as_f64() {
                Some(x) if x == 0.0 || x == 1.0 => Ok(x == 1.0),
                _ => Err(format!(
                    "articulated parameter {name} must be true or false, got {v}"
                )),
            },
        }
    }

    /// A choice, by option name.
    pub fn choice(&self, name: &str) -> Result<&'static str, String> {
        let def = find(PARAMS, name).ok_or_else(|| format!("no parameter {name}"))?;
        let Kind::Enum { options } = def.kind else {
            return Err(format!("{name} is not a choice"));
        };
        let given = match self.map.get(name) {
            None => return Ok(options[def.default_number() as usize]),
            Some(Value::String(s)) => s.clone(),
            Some(v) if v.as_f64().is_some() => {
                // an option's code (its index), as the panel's selects hold it
                let k = def.check("articulated", v.as_f64().unwrap_or(-1.0))?;
                return Ok(options[k as usize]);
            }
            Some(v) => {
                return Err(format!(
                    "articulated parameter {name} must be one of {}, got {v}",
                    options.join(", ")
                ))
            }
        };
        options
            .iter()
            .find(|o| **o == given)
            .copied()
            .ok_or_else(|| {
                format!(
                    "articulated parameter {name} must be one of {}, got '{given}'",
                    options.join(", ")
                )
            })
    }
}

/// The methods switched on, in the table's order.
pub fn methods(v: &Values) -> Result<Vec<Method>, String> {
    let mut out = Vec::new();
    for m in Method::ALL {
        if v.flag(&m.name().replace('-', "_"))? {
            out.push(m);
        }
    }
    Ok(out)
}

/// The model of the parameters; `clip` is the clip of a skeleton mechanism.
pub fn model(v: &Values, clip: Option<(&str, &Clip)>) -> Result<Model, String> {
    let g = v.num("gravity")?;
    let mut model = match v.choice("mechanism")? {
        "skeleton" => {
            let (name, clip) = clip.ok_or("the skeleton mechanism needs a clip")?;
            let desc = build(name, clip, &BuildOptions::default())?;
            Model::skeleton(&desc, g, 0.3)
        }
        kind => {
            let n = v.num("links")? as usize;
            let m = if kind == "tree" {
                Mechanism::Tree(n)
            } else {
                Mechanism::Chain(n)
            };
            Model::mechanism(&m, v.choice("joint")? == "ball", g)
        }
    };
    model.damping = v.num("damping")?;
    Ok(model)
}

/// The configuration of the parameters.
pub fn config(v: &Values) -> Result<Config, String> {
    Ok(Config {
        dt: v.num("dt")?,
        integrator: Integrator::parse(v.choice("integrator")?).expect("the table's options"),
        stabilise: Stabilise::parse(v.choice("stabilise")?).expect("the table's options"),
        beta: v.num("beta")?,
        ground: if v.flag("ground")? {
            Some(Ground {
                height: v.num("ground_height")?,
                stiffness: v.num("ground_stiffness")?,
                damping: GROUND_DAMPING,
                friction: GROUND_FRICTION,
            })
        } else {
            None
        },
        initial_angle: v.num("initial_angle")?,
        iterations: v.num("iterations")? as usize,
    })
}

/// A lab from a JSON object of parameter values and, for a skeleton, the clip's BVH text.
pub fn lab_from_json(params: &str, bvh_text: Option<(&str, &str)>) -> Result<Lab, String> {
    let value: Value =
        serde_json::from_str(params).map_err(|e| format!("articulated parameters: {e}"))?;
    let map = value
        .as_object()
        .ok_or("articulated parameters: expected a JSON object")?;
    let v = Values::new(map)?;
    let clip = match bvh_text {
        Some((name, text)) if !text.is_empty() => {
            let b = bvh::parse(text).map_err(|e| format!("{name}: {e}"))?;
            Some((name.to_string(), Clip::from_bvh(&b)))
        }
        _ => None,
    };
    let model = model(&v, clip.as_ref().map(|(n, c)| (n.as_str(), c)))?;
    Lab::new(model, config(&v)?, &methods(&v)?)
}
