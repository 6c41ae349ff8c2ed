//! The world's parameters ([`WorldParams`]: gravity, friction, restitution, solver iterations,
//! time step, damping, joint formulation) and the ranges they are checked against (the URL
//! parameters of the page are clamped to the same ranges).

/// Joint formulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Formulation {
    /// Maximal coordinates, constraint impulses (rapier `ImpulseJointSet`).
    Impulse,
    /// Reduced coordinates (rapier `MultibodyJointSet`).
    Multibody,
}

impl Formulation {
    pub fn name(self) -> &'static str {
        match self {
            Formulation::Impulse => "impulse",
            Formulation::Multibody => "multibody",
        }
    }

    pub fn parse(s: &str) -> Result<Formulation, String> {
        match s {
            "impulse" => Ok(Formulation::Impulse),
            "multibody" => Ok(Formulation::Multibody),
            other => Err(format!(
                "unknown formulation '{other}' (expected impulse or multibody)"
            )),
        }
    }
}

/// Parameters of a world (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldParams {
    /// Gravity (m/s², downwards).
    pub gravity: f64,
    /// Friction coefficient of every collider.
    pub friction: f64,
    /// Restitution of every collider.
    pub restitution: f64,
    /// Solver iterations per step.
    pub iterations: usize,
    /// Time step (s).
    pub dt: f64,
    /// Angular damping of ragdoll bodies (1/s): passive joint friction.
    pub damping: f64,
    pub formulation: Formulation,
}

impl Default for WorldParams {
    fn default() -> Self {
        WorldParams {
            gravity: 9.81,
            friction: 0.8,
            restitution: 0.0,
            iterations: 8,
            dt: 1.0 / 60.0,
            damping: 0.5,
            formulation: Formulation::Impulse,
        }
    }
}

/// Ranges accepted by [`WorldParams::check`] (min, max), also used to clamp URL parameters.
pub const GRAVITY_RANGE: (f64, f64) = (0.0, 30.0);
pub const FRICTION_RANGE: (f64, f64) = (0.0, 2.0);
pub const RESTITUTION_RANGE: (f64, f64) = (0.0, 1.0);
pub const ITERATIONS_RANGE: (usize, usize) = (1, 64);
pub const DT_RANGE: (f64, f64) = (1e-4, 0.05);
pub const DAMPING_RANGE: (f64, f64) = (0.0, 20.0);

impl WorldParams {
    /// Checks every field against its range.
    pub fn check(&self) -> Result<(), String> {
        let f = |name: &str, v: f64, r: (f64, f64)| {
            if v.is_finite() && v >= r.0 && v <= r.1 {
                Ok(())
            } else {
                Err(format!("{name} must be in [{}, {}], got {v}", r.0, r.1))
            }
        };
        f("gravity", self.gravity, GRAVITY_RANGE)?;
        f("friction", self.friction, FRICTION_RANGE)?;
        f("restitution", self.restitution, RESTITUTION_RANGE)?;
        f("dt", self.dt, DT_RANGE)?;
        f("damping", self.damping, DAMPING_RANGE)?;
        if self.iterations < ITERATIONS_RANGE.0 || self.iterations > ITERATIONS_RANGE.1 {
            return Err(format!(
                "iterations must be in [{}, {}], got {}",
                ITERATIONS_RANGE.0, ITERATIONS_RANGE.1, self.iterations
            ));
        }
        Ok(())
    }
}
