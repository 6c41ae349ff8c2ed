//! Parameter tables: every chapter's parameters (name, unit, range, default, step or log
//! scale, whether a change rebuilds the scene, one doc line) are defined once, here in the
//! core, as a `PARAMS` table in the chapter's module. The page reads the tables through
//! wasm-bindgen ([`table_json`]), `pantin <id> params` prints them, and the page's `meta.ts`
//! only adds labels in the course's two languages, keyed by name.
//!
//! A page parameter is what the student sets (a slider, a checkbox, a list); the solver's own
//! configuration may spell things differently (cloth's two `solver_*` choices become one
//! solver code per cloth), but a name that both use has one range: the solver's setter checks
//! it against this table ([`ParamDef::check`]).

use serde_json::{json, Map, Value};

/// The motion library the app ships: DeepMimic clips of the pinned pybullet wheel, converted
/// to BVH at set-up (`scripts/motion-library.mjs`). The chapters that play a clip take one of
/// these names.
pub const LIBRARY: [&str; 15] = [
    "walk",
    "run",
    "jump",
    "spin",
    "roll",
    "getup_faceup",
    "getup_facedown",
    "kick",
    "spinkick",
    "punch",
    "cartwheel",
    "backflip",
    "crawl",
    "dance_a",
    "dance_b",
];

/// What a parameter holds, with its range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// A real number in [min, max]; `step` is the slider's step (0: none), `log` a log-scale
    /// slider.
    Float {
        min: f64,
        max: f64,
        step: f64,
        log: bool,
    },
    /// A whole number in [min, max], in steps of `step` (1 for every integer).
    Int { min: i64, max: i64, step: i64 },
    /// On or off.
    Bool,
    /// One of a list of names.
    Enum { options: &'static [&'static str] },
}

/// A default value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Default {
    Num(f64),
    Bool(bool),
    Name(&'static str),
}

impl Default {
    fn json(&self) -> Value {
        match *self {
            Default::Num(x) => json!(x),
            Default::Bool(b) => json!(b),
            Default::Name(n) => json!(n),
        }
    }
}

/// One parameter of a chapter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamDef {
    /// Name: the URL's query key, the slider's key and the solver's name for it.
    pub name: &'static str,
    /// SI unit ('' for none).
    pub unit: &'static str,
    pub kind: Kind,
    pub default: Default,
    /// Changing it rebuilds the scene (a reset) rather than updating it live.
    pub resets: bool,
    /// One line on what it does (English; the page's labels and help are in `meta.ts`).
    pub doc: &'static str,
    /// Enums: old option names still accepted, (old, current), so shared links keep working.
    pub aliases: &'static [(&'static str, &'static str)],
    /// A default that depends on an enum parameter of the table, (that parameter, [(its value,
    /// this parameter's default then)]); its values not listed give `default`. Setting that
    /// parameter sets this one to its default for the new value (a preset that picks its
    /// scheme, a gait that sets its rows of targets), and a link that does not name this one
    /// gets that default.
    pub default_by: Option<DefaultBy>,
}

/// See [`ParamDef::default_by`].
pub type DefaultBy = (&'static str, &'static [(&'static str, Default)]);

impl ParamDef {
    /// A float on a linear slider.
    pub const fn float(
        name: &'static str,
        unit: &'static str,
        min: f64,
        max: f64,
        step: f64,
        default: f64,
        doc: &'static str,
    ) -> ParamDef {
        ParamDef {
            name,
            unit,
            kind: Kind::Float {
                min,
                max,
                step,
                log: false,
            },
            default: Default::Num(default),
            resets: false,
            doc,
            aliases: &[],
            default_by: None,
        }
    }

    /// A float on a log-scale slider.
    pub const fn log(
        name: &'static str,
        unit: &'static str,
        min: f64,
        max: f64,
        default: f64,
        doc: &'static str,
    ) -> ParamDef {
        ParamDef {
            name,
            unit,
            kind: Kind::Float {
                min,
                max,
                step: 0.0,
                log: true,
            },
            default: Default::Num(default),
            resets: false,
            doc,
            aliases: &[],
            default_by: None,
        }
    }

    /// A whole number in [min, max].
    pub const fn int(
        name: &'static str,
        unit: &'static str,
        min: i64,
        max: i64,
        default: i64,
        doc: &'static str,
    ) -> ParamDef {
        ParamDef {
            name,
            unit,
            kind: Kind::Int { min, max, step: 1 },
            default: Default::Num(default as f64),
            resets: false,
            doc,
            aliases: &[],
            default_by: None,
        }
    }

    /// On or off.
    pub const fn flag(name: &'static str, default: bool, doc: &'static str) -> ParamDef {
        ParamDef {
            name,
            unit: "",
            kind: Kind::Bool,
            default: Default::Bool(default),
            resets: false,
            doc,
            aliases: &[],
            default_by: None,
        }
    }

    /// One of `options`.
    pub const fn choice(
        name: &'static str,
        options: &'static [&'static str],
        default: &'static str,
        doc: &'static str,
    ) -> ParamDef {
        ParamDef {
            name,
            unit: "",
            kind: Kind::Enum { options },
            default: Default::Name(default),
            resets: false,
            doc,
            aliases: &[],
            default_by: None,
        }
    }

    /// The same, rebuilding the scene when it changes.
    pub const fn resetting(mut self) -> ParamDef {
        self.resets = true;
        self
    }

    /// The same, accepting the old option names of `aliases` ((old, current) pairs).
    pub const fn with_aliases(
        mut self,
        aliases: &'static [(&'static str, &'static str)],
    ) -> ParamDef {
        self.aliases = aliases;
        self
    }

    /// The same, with a default that depends on the enum parameter `param` (see
    /// [`ParamDef::default_by`]).
    pub const fn with_default_by(
        mut self,
        param: &'static str,
        values: &'static [(&'static str, Default)],
    ) -> ParamDef {
        self.default_by = Some((param, values));
        self
    }

    /// The same, with slider step `step` (ints: the step between allowed values).
    pub const fn with_step(mut self, s: f64) -> ParamDef {
        self.kind = match self.kind {
            Kind::Float { min, max, log, .. } => Kind::Float {
                min,
                max,
                step: s,
                log,
            },
            Kind::Int { min, max, .. } => Kind::Int {
                min,
                max,
                step: s as i64,
            },
            k => k,
        };
        self
    }

    /// The numeric range [min, max] (booleans [0, 1], enums [0, options − 1] as codes).
    pub fn range(&self) -> (f64, f64) {
        match self.kind {
            Kind::Float { min, max, .. } => (min, max),
            Kind::Int { min, max, .. } => (min as f64, max as f64),
            Kind::Bool => (0.0, 1.0),
            Kind::Enum { options } => (0.0, options.len().saturating_sub(1) as f64),
        }
    }

    /// The default as a number (booleans 0/1, enums the option's index).
    pub fn default_number(&self) -> f64 {
        match (self.default, self.kind) {
            (Default::Num(x), _) => x,
            (Default::Bool(b), _) => f64::from(u8::from(b)),
            (Default::Name(n), Kind::Enum { options }) => {
                options.iter().position(|o| *o == n).unwrap_or(0) as f64
            }
            (Default::Name(_), _) => 0.0,
        }
    }

    /// Whether `d` is a valid value of this parameter (its kind, its range or options);
    /// `what` says which default it is in the message.
    fn check_default(&self, chapter: &str, d: Default, what: &str) -> Result<(), String> {
        match (d, self.kind) {
            (Default::Name(n), Kind::Enum { options }) if !options.contains(&n) => Err(format!(
                "{chapter}: {} {what} {n}, not an option",
                self.name
            )),
            (Default::Name(_), Kind::Enum { .. }) | (Default::Bool(_), Kind::Bool) => Ok(()),
            (Default::Num(x), Kind::Float { .. } | Kind::Int { .. }) => {
                self.check(chapter, x).map(|_| ())
            }
            _ => Err(format!(
                "{chapter}: {} {what} a value of another kind",
                self.name
            )),
        }
    }

    /// Checks `x` against the table (finite, inside the range, whole for ints and codes):
    /// `Ok(x)` or an error naming the parameter, the range and the unit. `chapter` starts
    /// the message ("cloth parameter dt must be ...").
    pub fn check(&self, chapter: &str, x: f64) -> Result<f64, String> {
        let name = self.name;
        if !x.is_finite() {
            return Err(format!(
                "{chapter} parameter {name} must be a finite number, got {x}"
            ));
        }
        let (lo, hi) = self.range();
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        if !(lo..=hi).contains(&x) {
            return Err(format!(
                "{chapter} parameter {name} must be in [{lo}, {hi}]{unit}, got {x}"
            ));
        }
        if !matches!(self.kind, Kind::Float { .. }) && x.fract() != 0.0 {
            return Err(format!(
                "{chapter} parameter {name} must be a whole number, got {x}"
            ));
        }
        Ok(x)
    }

    /// [`ParamDef::check`] for a value the solver stores as `f32`: `x`, min and max are compared
    /// after rounding to `f32`, so a value read back from the solver (an `f32` widened to
    /// `f64`, e.g. dt = 1e-5 → 9.99999997e-6) is still inside the range it was set in.
    pub fn check_f32(&self, chapter: &str, x: f64) -> Result<f64, String> {
        let r = |v: f64| f64::from(v as f32);
        match self.kind {
            Kind::Float { min, max, .. } if x.is_finite() && (r(min)..=r(max)).contains(&r(x)) => {
                Ok(x.clamp(min, max))
            }
            _ => self.check(chapter, x),
        }
    }

    /// The definition as JSON: `{name, unit, kind, min, max, step, log, options, default,
    /// resets, doc}` (the fields that apply to its kind).
    pub fn json(&self) -> Value {
        let mut m = Map::new();
        m.insert("name".into(), json!(self.name));
        m.insert("unit".into(), json!(self.unit));
        match self.kind {
            Kind::Float {
                min,
                max,
                step,
                log,
            } => {
                m.insert("kind".into(), json!("float"));
                m.insert("min".into(), json!(min));
                m.insert("max".into(), json!(max));
                if step > 0.0 {
                    m.insert("step".into(), json!(step));
                }
                m.insert("log".into(), json!(log));
            }
            Kind::Int { min, max, step } => {
                m.insert("kind".into(), json!("int"));
                m.insert("min".into(), json!(min));
                m.insert("max".into(), json!(max));
                if step > 1 {
                    m.insert("step".into(), json!(step));
                }
            }
            Kind::Bool => {
                m.insert("kind".into(), json!("bool"));
            }
            Kind::Enum { options } => {
                m.insert("kind".into(), json!("enum"));
                m.insert("options".into(), json!(options));
                if !self.aliases.is_empty() {
                    let a: Map<String, Value> = self
                        .aliases
                        .iter()
                        .map(|(old, new)| (old.to_string(), json!(new)))
                        .collect();
                    m.insert("aliases".into(), Value::Object(a));
                }
            }
        }
        m.insert("default".into(), self.default.json());
        m.insert("resets".into(), json!(self.resets));
        m.insert("doc".into(), json!(self.doc));
        if let Some((param, values)) = self.default_by {
            let v: Map<String, Value> = values
                .iter()
                .map(|(k, d)| (k.to_string(), d.json()))
                .collect();
            m.insert(
                "default_by".into(),
                json!({ "param": param, "values": Value::Object(v) }),
            );
        }
        Value::Object(m)
    }
}

/// The definition called `name` in `table`.
pub fn find<'a>(table: &'a [ParamDef], name: &str) -> Option<&'a ParamDef> {
    table.iter().find(|p| p.name == name)
}

/// A chapter's table as JSON text: `{"chapter": id, "params": [ParamDef::json, ...]}`.
pub fn table_json(chapter: &str, table: &[ParamDef]) -> String {
    let params: Vec<Value> = table.iter().map(ParamDef::json).collect();
    json!({ "chapter": chapter, "params": params }).to_string()
}

/// Checks a table's own consistency: unique names, defaults inside their ranges, enum
/// defaults among the options, min ≤ max, log scales strictly positive. The tests run it on
/// every chapter's table.
pub fn validate(chapter: &str, table: &[ParamDef]) -> Result<(), String> {
    for (i, p) in table.iter().enumerate() {
        if table[..i].iter().any(|q| q.name == p.name) {
            return Err(format!("{chapter}: parameter {} is defined twice", p.name));
        }
        let (lo, hi) = p.range();
        if lo > hi {
            return Err(format!("{chapter}: {} has min {lo} > max {hi}", p.name));
        }
        if let Kind::Float { log: true, .. } = p.kind {
            if lo <= 0.0 {
                return Err(format!("{chapter}: {} is log-scaled from {lo} ≤ 0", p.name));
            }
        }
        p.check_default(chapter, p.default, "defaults to")?;
        if let Some((param, values)) = p.default_by {
            let Some(Kind::Enum { options: theirs }) = find(table, param).map(|q| q.kind) else {
                return Err(format!(
                    "{chapter}: {}'s default follows {param}, not an enum of the table",
                    p.name
                ));
            };
            for (v, d) in values {
                if !theirs.contains(v) {
                    return Err(format!(
                        "{chapter}: {}'s default follows {param} = {v}: not an option",
                        p.name
                    ));
                }
                p.check_default(chapter, *d, &format!("for {param} = {v} defaults to"))?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_chapter_table_is_consistent() {
        for (id, table) in crate::chapters::CHAPTERS {
            validate(id, table).unwrap();
            assert!(!table.is_empty(), "{id} has no parameters");
            let v: Value = serde_json::from_str(&table_json(id, table)).unwrap();
            assert_eq!(v["params"].as_array().unwrap().len(), table.len());
        }
    }

    #[test]
    fn a_default_that_follows_a_preset_is_checked_and_exported() {
        const PRESETS: [&str; 2] = ["a", "b"];
        const SCHEMES: [&str; 2] = ["x", "y"];
        let preset = ParamDef::choice("preset", &PRESETS, "a", "Preset");
        let good = ParamDef::choice("scheme", &SCHEMES, "x", "Scheme")
            .with_default_by("preset", &[("b", Default::Name("y"))]);
        validate("t", &[preset, good]).unwrap();
        let j = good.json();
        assert_eq!(j["default_by"]["param"], "preset");
        assert_eq!(j["default_by"]["values"]["b"], "y");
        let bad = ParamDef::choice("scheme", &SCHEMES, "x", "Scheme")
            .with_default_by("preset", &[("c", Default::Name("y"))]);
        assert!(validate("t", &[preset, bad])
            .unwrap_err()
            .contains("preset = c"));
        let orphan = ParamDef::choice("scheme", &SCHEMES, "x", "Scheme")
            .with_default_by("level", &[("a", Default::Name("y"))]);
        assert!(validate("t", &[preset, orphan])
            .unwrap_err()
            .contains("not an enum"));
        // a number that follows the preset: in range, exported as a number
        let gain = ParamDef::float("k", "", 0.0, 1.0, 0.1, 0.5, "Gain")
            .with_default_by("preset", &[("b", Default::Num(0.25))]);
        validate("t", &[preset, gain]).unwrap();
        assert_eq!(gain.json()["default_by"]["values"]["b"], 0.25);
        let out = ParamDef::float("k", "", 0.0, 1.0, 0.1, 0.5, "Gain")
            .with_default_by("preset", &[("b", Default::Num(2.0))]);
        assert!(validate("t", &[preset, out]).is_err());
        let wrong = ParamDef::flag("f", false, "Flag")
            .with_default_by("preset", &[("b", Default::Num(1.0))]);
        assert!(validate("t", &[preset, wrong])
            .unwrap_err()
            .contains("another kind"));
    }

    #[test]
    fn check_names_the_range_and_the_unit() {
        let dt = find(crate::cloth::PARAMS, "dt").unwrap();
        let e = dt.check("cloth", 1.0).unwrap_err();
        assert!(e.contains("cloth parameter dt") && e.contains(" s,"), "{e}");
        // an f32 read back from the solver stays inside the range it was set in
        let f = f64::from(1e-5_f32);
        assert!(f < 1e-5 && dt.check("cloth", f).is_err());
        assert_eq!(dt.check_f32("cloth", f), Ok(1e-5));
        assert!(dt.check_f32("cloth", 0.9e-5).is_err());
        let it = find(crate::cloth::PARAMS, "iterations").unwrap();
        assert!(it.check("cloth", 2.5).unwrap_err().contains("whole number"));
        assert_eq!(it.check("cloth", 100.0), Ok(100.0));
        assert!(it.check("cloth", 101.0).is_err());
    }
}
