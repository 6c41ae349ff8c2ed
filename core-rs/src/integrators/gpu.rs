//! The integrators' stability sweep on the GPU: `sweep_step` of
//! `web/src/demos/integrators/sweep.wgsl` through the native wgpu runner of
//! [`crate::common::gpu`] (native builds only).

use super::sweep::{check_sweep, SweepParams};
use crate::common::gpu::{workgroups_for, Dispatch, GpuContext, GpuRunInfo};

/// The stability-sweep kernel, shared with the browser.
pub const SWEEP_WGSL: &str = include_str!("../../../web/src/demos/integrators/sweep.wgsl");

/// Workgroup size of `sweep_step` (`@workgroup_size(64)` in sweep.wgsl).
pub const SWEEP_WORKGROUP_SIZE: u32 = 64;

/// Runs `sweep_step` of sweep.wgsl on a new [`GpuContext`]: oscillator i goes from
/// (`x[i]`, `v[i]`) with step `dt[i]` (s) for `nsteps[i]` steps; x and v are overwritten with the
/// end states. Same contract as [`super::sweep::sweep_cpu`].
pub fn run_sweep(
    p: &SweepParams,
    dt: &[f32],
    nsteps: &[u32],
    x: &mut [f32],
    v: &mut [f32],
) -> Result<GpuRunInfo, String> {
    run_sweep_on(&GpuContext::new()?, p, dt, nsteps, x, v)
}

/// [`run_sweep`] on an existing context.
pub fn run_sweep_on(
    ctx: &GpuContext,
    p: &SweepParams,
    dt: &[f32],
    nsteps: &[u32],
    x: &mut [f32],
    v: &mut [f32],
) -> Result<GpuRunInfo, String> {
    check_sweep(p, dt, nsteps, x, v)?;
    let adapter = ctx.adapter_info();
    if p.n == 0 {
        return Ok(GpuRunInfo {
            adapter,
            seconds: 0.0,
        });
    }
    let groups = workgroups_for(p.n as usize, SWEEP_WORKGROUP_SIZE)?;
    let kernel = ctx.kernel(SWEEP_WGSL, "sweep_step")?;
    let params = ctx.uniform(p)?;
    let dt_buf = ctx.storage(dt)?;
    let nsteps_buf = ctx.storage(nsteps)?;
    let x_buf = ctx.storage(x)?;
    let v_buf = ctx.storage(v)?;
    let seconds = ctx.dispatch(&[Dispatch {
        kernel: &kernel,
        buffers: &[&params, &dt_buf, &nsteps_buf, &x_buf, &v_buf],
        workgroups: [groups, 1, 1],
    }])?;
    x.copy_from_slice(&ctx.read::<f32>(&x_buf)?);
    v.copy_from_slice(&ctx.read::<f32>(&v_buf)?);
    Ok(GpuRunInfo { adapter, seconds })
}
