//! Runs the WGSL shallow-water solver natively through wgpu (the same files as the browser).
//!
//! Buffers and bind groups are made once; [`WaterGpu::step`] records every pass of n steps in
//! one compute pass and submits once (with auto dt, one step per submission, since the
//! simulated time needs the step that the GPU chose).

use bytemuck::{Pod, Zeroable};

use super::scenario::{Fields, Scenario};
use super::{STATS_WGSL, WATER_WGSL};
use crate::common::gpu::{BindingKind, Bound, GpuContext, Kernel};

/// The WGSL uniform `Params` of water.wgsl and stats.wgsl (64 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct Params {
    /// Cells along x.
    pub nx: u32,
    /// Cells along y.
    pub ny: u32,
    /// 0 slides, 1 conservative.
    pub scheme: u32,
    /// 1: the GPU chooses dt each step.
    pub auto_dt: u32,
    /// Cell size (m).
    pub dx: f32,
    /// Time step, or the largest one with auto dt (s).
    pub dt: f32,
    /// Gravity a (m/s²).
    pub a: f32,
    /// Velocity damping (1/s).
    pub damping: f32,
    /// Courant number C of the auto dt.
    pub cfl: f32,
    /// Water surface that `init` fills to (m).
    pub level: f32,
    /// 0 water, 1 terrain.
    pub brush_mode: u32,
    /// 0 walls (reflecting), 1 open (absorbing): see `open_face` in water.wgsl.
    pub boundary: u32,
    /// Brush centre x (m).
    pub brush_x: f32,
    /// Brush centre y (m).
    pub brush_y: f32,
    /// Brush radius (m).
    pub brush_r: f32,
    /// Height added at the brush centre (m).
    pub brush_amount: f32,
}

impl Params {
    /// The uniform of a scenario.
    pub fn of(s: &Scenario) -> Params {
        Params {
            nx: s.nx as u32,
            ny: s.ny as u32,
            scheme: s.scheme,
            auto_dt: s.auto_dt as u32,
            dx: s.dx,
            dt: s.dt,
            a: s.gravity,
            damping: s.damping,
            cfl: s.cfl,
            boundary: s.boundary,
            ..Default::default()
        }
    }
}

/// Entry points of water.wgsl, in the order of [`WaterGpu`]'s kernels.
const WATER_ENTRIES: [&str; 7] = [
    "init",
    "advect_slides",
    "height_velocity_slides",
    "advect_conservative",
    "height_conservative",
    "velocity_conservative",
    "brush",
];
/// Index in [`WATER_ENTRIES`] of `init`, of the passes of each scheme's step (slides: advect,
/// height + velocity fused; conservative: advect, height, velocity), and of `brush`.
const INIT: usize = 0;
const STEP: [&[usize]; 2] = [&[1, 2], &[3, 4, 5]];
const BRUSH: usize = 6;
/// Workgroup of the grid kernels (`WG_X`, `WG_Y` in water.wgsl).
const WG_X: u32 = 16;
const WG_Y: u32 = 16;
/// `ROWS` of water.wgsl: the strip kernels (height_velocity_slides, height_conservative,
/// velocity_conservative: indices 2, 4, 5 of [`WATER_ENTRIES`]) handle ROWS rows per invocation.
const ROWS: u32 = 4;
const STRIP: [usize; 3] = [2, 4, 5];
/// stats.wgsl: workgroup of stats_partial (`WG1`) and its most threads (`MAXT`), each writing
/// one record of 5 values to `partial`; stats_final is one workgroup.
const STATS_WG1: u32 = 64;
const STATS_MAXT: u32 = 16384;

/// Named indices into the `stats` buffer (see stats.wgsl).
pub mod stat {
    /// Σ η dx² (m³).
    pub const VOLUME: usize = 0;
    /// max over faces of |v1|, |v2| (m/s).
    pub const VMAX: usize = 1;
    /// max η (m).
    pub const HMAX: usize = 2;
    /// CFL number of the step.
    pub const CFL: usize = 3;
    /// auto time step (s).
    pub const DT: usize = 4;
    /// count of non-finite values.
    pub const NON_FINITE: usize = 5;
    /// min η (m).
    pub const HMIN: usize = 6;
}

/// The shallow-water state on the GPU with its kernels.
pub struct WaterGpu<'c> {
    ctx: &'c GpuContext,
    /// The uniform as last written.
    pub params: Params,
    kernels: Vec<Kernel>,
    stats_kernels: Vec<Kernel>,
    uniform: wgpu::Buffer,
    bufs: Vec<wgpu::Buffer>,
    stats: wgpu::Buffer,
    group: wgpu::BindGroup,
    stats_group: wgpu::BindGroup,
    /// Simulated time (s).
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
}

impl<'c> WaterGpu<'c> {
    /// Uploads the scenario's fields and compiles the kernels.
    pub fn new(ctx: &'c GpuContext, s: &Scenario) -> Result<WaterGpu<'c>, String> {
        s.fields.check(s.nx, s.ny)?;
        let params = Params::of(s);
        let cells = s.nx * s.ny;
        let limit = ctx.limits().max_storage_buffer_binding_size as usize;
        if 4 * (s.nx + 1) * (s.ny + 1) > limit {
            return Err(format!(
                "grid {}×{}: a field needs more than the adapter's {limit}-byte storage binding limit",
                s.nx, s.ny
            ));
        }
        let groups = (s.nx + 1)
            .div_ceil(WG_X as usize)
            .max((s.ny + 1).div_ceil(WG_Y as usize));
        if groups > ctx.limits().max_compute_workgroups_per_dimension as usize {
            return Err(format!("grid {}×{}: too many workgroups", s.nx, s.ny));
        }
        use BindingKind::*;
        let kernels = ctx.kernels_with_layout(
            WATER_WGSL,
            &WATER_ENTRIES,
            &[
                Uniform,
                StorageReadWrite,
                StorageReadWrite,
                StorageReadWrite,
                StorageReadWrite,
                StorageReadWrite,
                StorageReadWrite,
                StorageReadWrite,
                StorageRead,
            ],
        )?;
        let stats_kernels = ctx.kernels_with_layout(
            STATS_WGSL,
            &["stats_partial", "stats_final"],
            &[
                Uniform,
                StorageRead,
                StorageRead,
                StorageRead,
                StorageReadWrite,
                StorageReadWrite,
            ],
        )?;
        let uniform = ctx.uniform(&params)?;
        let f = &s.fields;
        let bufs = vec![
            ctx.storage(&f.g)?,
            ctx.storage(&f.eta)?,
            ctx.storage(&f.v1)?,
            ctx.storage(&f.v2)?,
            ctx.storage(&f.eta)?,
            ctx.storage(&f.v1)?,
            ctx.storage(&f.v2)?,
        ];
        debug_assert_eq!(f.eta.len(), cells);
        let stats = ctx.storage(&[0.0_f32; 8])?;
        let partial = ctx.storage(&vec![0.0_f32; (STATS_MAXT * 5) as usize])?;
        let mut all: Vec<&wgpu::Buffer> = vec![&uniform];
        all.extend(bufs.iter());
        all.push(&stats);
        let group = ctx.bind(&kernels[0], &all)?;
        let stats_group = ctx.bind(
            &stats_kernels[0],
            &[&uniform, &bufs[1], &bufs[2], &bufs[3], &partial, &stats],
        )?;
        Ok(WaterGpu {
            ctx,
            params,
            kernels,
            stats_kernels,
            uniform,
            bufs,
            stats,
            group,
            stats_group,
            time: 0.0,
            steps: 0,
        })
    }

    fn grid(&self, k: usize) -> Bound<'_> {
        let p = &self.params;
        Bound {
            kernel: &self.kernels[k],
            group: &self.group,
            workgroups: [
                (p.nx + 1).div_ceil(WG_X),
                (p.ny + 1).div_ceil(WG_Y * if STRIP.contains(&k) { ROWS } else { 1 }),
                1,
            ],
        }
    }

    fn stats_passes(&self) -> [Bound<'_>; 2] {
        let p = &self.params;
        let n = ((p.nx + 1) * p.ny).max(p.nx * (p.ny + 1));
        [
            Bound {
                kernel: &self.stats_kernels[0],
                group: &self.stats_group,
                workgroups: [
                    (n.div_ceil(STATS_WG1) * STATS_WG1).min(STATS_MAXT) / STATS_WG1,
                    1,
                    1,
                ],
            },
            Bound {
                kernel: &self.stats_kernels[1],
                group: &self.stats_group,
                workgroups: [1, 1, 1],
            },
        ]
    }

    /// Bytes read and written per cell per step by the step's passes, counted from the kernels
    /// (4 bytes per f32 access, each face or cell counted once per kernel that touches it;
    /// neighbour reads assumed to hit the cache). Advect: reads v1, v2, η (slides: to advect
    /// it; conservative: to copy it), writes v1b, v2b, η2: 24 B. Slides, height and velocity
    /// fused: reads η2, v1b, v2b, g, writes η, v1, v2: 28 B. Conservative, height: reads η2,
    /// v1b, v2b, writes η: 16 B; velocity (with the walls): reads η, g, v1b, v2b, writes v1, v2:
    /// 24 B. Auto dt adds the reductions: reads η, v1, v2: 12 B.
    pub fn bytes_per_cell_step(scheme: u32, auto_dt: bool) -> f64 {
        24.0 + if scheme == 0 { 28.0 } else { 16.0 + 24.0 } + if auto_dt { 12.0 } else { 0.0 }
    }

    /// The passes of a step of the current scheme.
    fn step_passes(&self) -> Vec<Bound<'_>> {
        STEP[(self.params.scheme as usize).min(1)]
            .iter()
            .map(|&k| self.grid(k))
            .collect()
    }

    /// Advances n steps; returns the GPU wall time (s).
    pub fn step(&mut self, n: u64) -> Result<f64, String> {
        let mut seconds = 0.0;
        if self.params.auto_dt != 0 {
            for _ in 0..n {
                let mut passes: Vec<Bound<'_>> = self.stats_passes().into_iter().collect();
                passes.extend(self.step_passes());
                seconds += self.ctx.dispatch_bound(&passes, 1)?;
                let st: Vec<f32> = self.ctx.read(&self.stats)?;
                self.time += st[stat::DT] as f64;
                self.steps += 1;
            }
            return Ok(seconds);
        }
        let passes = self.step_passes();
        let mut left = n;
        while left > 0 {
            // at most 256 steps per submission, so that a long run is not one huge command buffer
            let k = left.min(256);
            seconds += self.ctx.dispatch_bound(&passes, k as u32)?;
            left -= k;
        }
        self.time += n as f64 * self.params.dt as f64;
        self.steps += n;
        Ok(seconds)
    }

    /// Runs the reductions and reads the 8 statistics (see [`stat`]).
    pub fn stats(&self) -> Result<[f32; 8], String> {
        self.ctx.dispatch_bound(&self.stats_passes(), 1)?;
        let v: Vec<f32> = self.ctx.read(&self.stats)?;
        let mut out = [0.0; 8];
        out.copy_from_slice(&v[..8]);
        Ok(out)
    }

    /// Fills with still water up to `level` (m) over the current ground; zero velocity.
    pub fn init(&mut self, level: f32) -> Result<(), String> {
        self.params.level = level;
        self.ctx.write(&self.uniform, &[self.params])?;
        self.ctx.dispatch_bound(&[self.grid(INIT)], 1).map(|_| ())
    }

    /// Adds `amount`·max(0, 1 − d²/r²) to η (mode 0) or g (mode 1) around (x, y) (m).
    pub fn brush(&mut self, mode: u32, x: f32, y: f32, r: f32, amount: f32) -> Result<(), String> {
        if !(r > 0.0 && x.is_finite() && y.is_finite() && amount.is_finite()) || mode > 1 {
            return Err(format!(
                "brush: mode {mode}, centre ({x}, {y}), radius {r}, amount {amount}: need mode 0|1, r > 0, finite values"
            ));
        }
        let p = &mut self.params;
        (
            p.brush_mode,
            p.brush_x,
            p.brush_y,
            p.brush_r,
            p.brush_amount,
        ) = (mode, x, y, r, amount);
        self.ctx.write(&self.uniform, &[self.params])?;
        self.ctx.dispatch_bound(&[self.grid(BRUSH)], 1).map(|_| ())
    }

    /// Reads the four fields back.
    pub fn read(&self) -> Result<Fields, String> {
        Ok(Fields {
            g: self.ctx.read(&self.bufs[0])?,
            eta: self.ctx.read(&self.bufs[1])?,
            v1: self.ctx.read(&self.bufs[2])?,
            v2: self.ctx.read(&self.bufs[3])?,
        })
    }
}
