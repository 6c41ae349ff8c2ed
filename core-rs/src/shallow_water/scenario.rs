//! The scenario format shared by the three runners (browser, `pantin shallow_water`, the oracle).
//!
//! A JSON file (format tag `pantin.water/1`) names the grid, the parameters and one `.npy`
//! file per field, relative to the JSON file; see README "Scenario files". A malformed file
//! is an `Err` whose message names the field that is wrong.

use std::path::Path;

use serde_json::Value;

use super::{npy, SCHEMES, SCHEME_ALIASES};

/// Format tag of a scenario file.
pub const FORMAT: &str = "pantin.water/1";

/// The four fields of the water state, flat, in the layout of the WGSL buffers.
#[derive(Clone, Debug, PartialEq)]
pub struct Fields {
    /// Depth η (m), nx·ny values, `j·nx + i`.
    pub eta: Vec<f32>,
    /// Ground height g (m), nx·ny values.
    pub g: Vec<f32>,
    /// x velocity (m/s) on the x-faces, (nx+1)·ny values, `j·(nx+1) + i`.
    pub v1: Vec<f32>,
    /// y velocity (m/s) on the y-faces, nx·(ny+1) values, `j·nx + i`.
    pub v2: Vec<f32>,
}

/// Shape (rows, columns) of each field for an nx × ny grid, as in the `.npy` files.
pub fn shape_of(name: &str, nx: usize, ny: usize) -> [usize; 2] {
    match name {
        "v1" => [ny, nx + 1],
        "v2" => [ny + 1, nx],
        _ => [ny, nx],
    }
}

/// Names of the fields, in the order of [`Fields`].
pub const FIELD_NAMES: [&str; 4] = ["eta", "g", "v1", "v2"];

impl Fields {
    /// Zero fields for an nx × ny grid.
    pub fn zeros(nx: usize, ny: usize) -> Fields {
        Fields {
            eta: vec![0.0; nx * ny],
            g: vec![0.0; nx * ny],
            v1: vec![0.0; (nx + 1) * ny],
            v2: vec![0.0; nx * (ny + 1)],
        }
    }

    /// The field called `name` (eta, g, v1, v2).
    pub fn get(&self, name: &str) -> &[f32] {
        match name {
            "g" => &self.g,
            "v1" => &self.v1,
            "v2" => &self.v2,
            _ => &self.eta,
        }
    }

    fn get_mut(&mut self, name: &str) -> &mut Vec<f32> {
        match name {
            "g" => &mut self.g,
            "v1" => &mut self.v1,
            "v2" => &mut self.v2,
            _ => &mut self.eta,
        }
    }

    /// Checks sizes and values: finite everywhere, η ≥ 0. The message names the field.
    pub fn check(&self, nx: usize, ny: usize) -> Result<(), String> {
        for name in FIELD_NAMES {
            let [r, c] = shape_of(name, nx, ny);
            let a = self.get(name);
            if a.len() != r * c {
                return Err(format!(
                    "fields.{name}: {} values, expected {r}×{c} = {} for nx={nx}, ny={ny}",
                    a.len(),
                    r * c
                ));
            }
            if let Some(k) = a.iter().position(|x| !x.is_finite()) {
                return Err(format!(
                    "fields.{name}: non-finite value {} at row {}, column {}",
                    a[k],
                    k / c,
                    k % c
                ));
            }
        }
        if let Some(k) = self.eta.iter().position(|&x| x < 0.0) {
            return Err(format!(
                "fields.eta: negative depth {} at row {}, column {}",
                self.eta[k],
                k / nx,
                k % nx
            ));
        }
        Ok(())
    }

    /// Volume Σ η dx² (m³), summed in f64.
    pub fn volume(&self, dx: f64) -> f64 {
        self.eta.iter().map(|&e| e as f64).sum::<f64>() * dx * dx
    }
}

/// A shallow-water run: grid, parameters, initial fields, steps and checkpoints.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Cells along x and y (each ≥ 2).
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Cell size (m).
    pub dx: f32,
    /// Time step (s); with `auto_dt`, the largest step allowed.
    pub dt: f32,
    /// 0 slides, 1 volume, 2 momentum.
    pub scheme: u32,
    /// The box's sides: 0 "walls" (reflecting, the default), 1 "open" (absorbing).
    pub boundary: u32,
    /// Gravity a (m/s²).
    pub gravity: f32,
    /// Velocity damping (1/s).
    pub damping: f32,
    /// dt = C·dx/(|v|max + √(a·hmax)) each step.
    pub auto_dt: bool,
    /// Courant number C of the auto dt.
    pub cfl: f32,
    /// Steps of the run.
    pub steps: u64,
    /// Step counts at which the fields are written (sorted, unique).
    pub checkpoints: Vec<u64>,
    /// Initial fields.
    pub fields: Fields,
}

/// A scheme given by name (or an old name of [`SCHEME_ALIASES`]) or code.
pub fn scheme_code(s: &str) -> Result<u32, String> {
    let name = SCHEME_ALIASES
        .iter()
        .find(|&&(old, _)| old == s)
        .map_or(s, |&(_, new)| new);
    SCHEMES
        .iter()
        .position(|&n| n == name)
        .map(|i| i as u32)
        .or_else(|| {
            s.parse::<u32>()
                .ok()
                .filter(|&c| (c as usize) < SCHEMES.len())
        })
        .ok_or_else(|| format!("scheme: '{s}' is not one of {}", SCHEMES.join(", ")))
}

/// A number of the scenario, finite as the f32 the solvers hold it in (1e308 is not).
fn number(d: &Value, key: &str, default: Option<f64>) -> Result<f64, String> {
    match d.get(key) {
        None => default.ok_or_else(|| format!("{key}: missing")),
        Some(v) => match v.as_f64() {
            Some(x) if (x as f32).is_finite() && !v.is_boolean() => Ok(x),
            Some(x) if x.is_finite() => Err(format!(
                "{key}: {v} is beyond the range of the f32 fields (±3.4e38)"
            )),
            _ => Err(format!("{key}: {v} is not a finite number")),
        },
    }
}

/// A number > 0, also once rounded to f32 (1e-320 is 0 there).
fn positive(d: &Value, key: &str, default: Option<f64>) -> Result<f64, String> {
    let x = number(d, key, default)?;
    if x as f32 > 0.0 {
        Ok(x)
    } else {
        Err(format!("{key}: {x} must be > 0"))
    }
}

fn count(d: &Value, key: &str, default: Option<u64>, lo: u64) -> Result<u64, String> {
    match d.get(key) {
        None => default.ok_or_else(|| format!("{key}: missing")),
        Some(v) => match v.as_u64() {
            Some(n) if n >= lo => Ok(n),
            _ => Err(format!("{key}: {v} must be an integer ≥ {lo}")),
        },
    }
}

impl Scenario {
    /// A scenario with the given fields: nx × ny cells of dx (m), fixed step dt (s), `scheme`
    /// (0 slides, 1 volume, 2 momentum), and the format's defaults for everything else (a = 9.81,
    /// no damping, no auto dt, C = 0.5, no steps or checkpoints).
    pub fn with_fields(
        nx: usize,
        ny: usize,
        dx: f32,
        dt: f32,
        scheme: u32,
        fields: Fields,
    ) -> Scenario {
        Scenario {
            nx,
            ny,
            dx,
            dt,
            scheme,
            boundary: 0,
            gravity: 9.81,
            damping: 0.0,
            auto_dt: false,
            cfl: 0.5,
            steps: 0,
            checkpoints: vec![],
            fields,
        }
    }

    /// Reads a scenario JSON file and its `.npy` fields.
    pub fn load(path: &Path) -> Result<Scenario, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{}: cannot read ({e})", path.display()))?;
        let d: Value = serde_json::from_str(&text)
            .map_err(|e| format!("{}: not JSON ({e})", path.display()))?;
        let base = path.parent().unwrap_or(Path::new("."));
        Scenario::from_json(&d, base).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Builds a scenario from parsed JSON; field files are read relative to `base`.
    pub fn from_json(d: &Value, base: &Path) -> Result<Scenario, String> {
        if !d.is_object() {
            return Err("the top level must be a JSON object".into());
        }
        match d.get("format").and_then(Value::as_str) {
            Some(FORMAT) => {}
            other => {
                return Err(format!(
                    "format: {}, expected \"{FORMAT}\"",
                    other.map_or("missing".to_string(), |s| format!("\"{s}\""))
                ))
            }
        }
        let nx = count(d, "nx", None, 2)? as usize;
        let ny = count(d, "ny", None, 2)? as usize;
        if nx.saturating_mul(ny) > 1 << 26 {
            return Err(format!("nx, ny: {nx}×{ny} cells is more than 2^26"));
        }
        let steps = count(d, "steps", Some(1), 0)?;
        let checkpoints = match d.get("checkpoints") {
            None => vec![steps],
            Some(Value::Array(a)) => {
                let mut c = a
                    .iter()
                    .map(|v| {
                        v.as_u64()
                            .ok_or_else(|| format!("checkpoints: {v} is not a step count ≥ 0"))
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                c.sort_unstable();
                c.dedup();
                c
            }
            Some(v) => return Err(format!("checkpoints: {v} is not a list of step counts")),
        };
        let auto_dt = match d.get("auto_dt") {
            None => false,
            Some(Value::Bool(b)) => *b,
            Some(v) => return Err(format!("auto_dt: {v} must be true or false")),
        };
        let scheme = match d.get("scheme") {
            None => 0,
            Some(Value::String(s)) => scheme_code(s)?,
            Some(v) => return Err(format!("scheme: {v} must be one of {}", SCHEMES.join(", "))),
        };
        let boundary = match d.get("boundary") {
            None => 0,
            Some(Value::String(s)) if s == "walls" => 0,
            Some(Value::String(s)) if s == "open" => 1,
            Some(v) => return Err(format!("boundary: {v} must be \"walls\" or \"open\"")),
        };
        let files = d
            .get("fields")
            .and_then(Value::as_object)
            .ok_or("fields: missing or not an object of name → .npy file")?;
        let mut fields = Fields::zeros(nx, ny);
        if !files.contains_key("eta") {
            return Err("fields.eta: missing (the depth field is required)".into());
        }
        for (name, file) in files {
            if !FIELD_NAMES.contains(&name.as_str()) {
                return Err(format!("fields.{name}: unknown field (eta, g, v1, v2)"));
            }
            let file = file
                .as_str()
                .ok_or_else(|| format!("fields.{name}: {file} is not a file name"))?;
            let a = npy::read(&base.join(file)).map_err(|e| format!("fields.{name}: {e}"))?;
            let want = shape_of(name, nx, ny);
            let flat_ok = a.shape.len() == 1 && a.shape[0] == want[0] * want[1];
            if a.shape != want && !flat_ok {
                return Err(format!(
                    "fields.{name}: shape {:?}, expected {want:?} for nx={nx}, ny={ny}",
                    a.shape
                ));
            }
            *fields.get_mut(name) = a.data;
        }
        fields.check(nx, ny)?;
        Ok(Scenario {
            nx,
            ny,
            dx: positive(d, "dx", None)? as f32,
            dt: positive(d, "dt", None)? as f32,
            scheme,
            boundary,
            gravity: positive(d, "gravity", Some(9.81))? as f32,
            damping: {
                let k = number(d, "damping", Some(0.0))?;
                if k < 0.0 {
                    return Err(format!("damping: {k} must be ≥ 0"));
                }
                k as f32
            },
            auto_dt,
            cfl: positive(d, "cfl", Some(0.5))? as f32,
            steps,
            checkpoints,
            fields,
        })
    }
}
