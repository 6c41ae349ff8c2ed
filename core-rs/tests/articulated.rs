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
