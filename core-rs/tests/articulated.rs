//! Chapter `articulated`: Featherstone's ABA, Baraff's method and the dense CRBA solve agree on
//! random trees, conserve energy as their integrators should, and cost what their papers say.

#[path = "articulated/agree.rs"]
mod agree;
#[path = "articulated/cost.rs"]
mod cost;
#[path = "articulated/energy.rs"]
mod energy;
#[path = "articulated/random.rs"]
mod random;

/// The cost test times steps: every test of this binary holds this lock, so that none runs
/// beside it (cargo runs a binary's tests on parallel threads).
pub fn serial() -> std::sync::MutexGuard<'static, ()> {
    static LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());
    LOCK.lock().unwrap_or_else(|e| e.into_inner())
}
