//! Runs the WGSL shallow-water solver natively through wgpu (the same files as the browser).
//!
//! Buffers and bind groups are made once; [`WaterGpu::step`] records every pass of n steps in
//! one compute pass and submits once (with auto dt, one step per submission, since the
//! simulated time needs the step that the GPU chose). What the kernels take and which passes
//! make a step come from kernels.json ([`kernels`]), as in the page and the OpenCL host.

use std::sync::OnceLock;

use super::scenario::{Fields, Scenario};
use super::{KERNELS_JSON, STATS_WGSL, WATER_WGSL};
use crate::common::gpu::{BindingKind, Bound, GpuContext, Kernel};

/// kernels.json parsed: the interface of water.wgsl and stats.wgsl that the page (sim.ts), this
/// runner and the OpenCL host (validation/shallow_water/water.py) share. The shaders and the
/// OpenCL C ports are hand-written; core-rs/tests/shallow_water/interface.rs checks the WGSL
/// against this description with naga's reflection, validation/common/test_kernel_ports.py
/// the OpenCL C.
pub mod kernels {
    use serde_json::Value;

    use crate::common::gpu::BindingKind;

    /// Type of a field of the uniform (4 bytes each, laid out in order without padding).
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum Scalar {
        /// `u32` (OpenCL `uint`).
        U32,
        /// `f32` (OpenCL `float`).
        F32,
    }

    impl Scalar {
        /// The type's name in kernels.json and WGSL.
        pub fn name(self) -> &'static str {
            match self {
                Scalar::U32 => "u32",
                Scalar::F32 => "f32",
            }
        }
    }

    /// A value of a uniform field.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub enum Val {
        /// A `u32` field's value.
        U32(u32),
        /// An `f32` field's value.
        F32(f32),
    }

    impl Val {
        fn scalar(self) -> Scalar {
            match self {
                Val::U32(_) => Scalar::U32,
                Val::F32(_) => Scalar::F32,
            }
        }
    }

    /// A field of the uniform block.
    #[derive(Clone, Debug, PartialEq)]
    pub struct Field {
        /// Name (the WGSL and OpenCL C member).
        pub name: String,
        /// Type.
        pub ty: Scalar,
        /// Byte offset in the block.
        pub offset: usize,
    }

    /// `@group(0) @binding(i)` of a file, i its index in [`Module::bindings`].
    #[derive(Clone, Debug, PartialEq)]
    pub struct Binding {
        /// Variable name (the OpenCL kernel argument of the same name).
        pub name: String,
        /// How the kernels use it.
        pub kind: BindingKind,
        /// One value per cell or face of the grid (what [`Entry::bytes_per_cell`] counts).
        pub grid: bool,
    }

    /// How the workgroups of an entry point are counted.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum Dispatch {
        /// ⌈(nx+1)/x⌉ × ⌈(ny+1)/(y·rows)⌉ workgroups of the entry's workgroup size [x, y, 1].
        Grid,
        /// min(MAXT, ⌈n/x⌉·x) invocations in workgroups of x, n the larger face count (one
        /// record of `partial` each).
        Records,
        /// One workgroup.
        One,
    }

    /// A compute entry point.
    #[derive(Clone, Debug, PartialEq)]
    pub struct Entry {
        /// Its name (the OpenCL kernel of the same name).
        pub name: String,
        /// How its workgroups are counted.
        pub dispatch: Dispatch,
        /// `@workgroup_size`.
        pub workgroup_size: [u32; 3],
        /// Rows per invocation (`ROWS` for the strip kernels, else 1).
        pub rows: u32,
        /// Storage bindings it loads from.
        pub reads: Vec<String>,
        /// Storage bindings it stores to.
        pub writes: Vec<String>,
        /// Bytes read and written per cell (4 per grid binding read, 4 per one written).
        pub bytes_per_cell: u32,
    }

    /// A named constant of a file (`const` in WGSL, `#define` in OpenCL C).
    #[derive(Clone, Debug, PartialEq)]
    pub struct Constant {
        /// Its name.
        pub name: String,
        /// Its value.
        pub value: u32,
    }

    /// One WGSL file: its bindings in binding order, constants and entry points.
    #[derive(Clone, Debug, PartialEq)]
    pub struct Module {
        /// File name next to kernels.json.
        pub file: String,
        /// Bindings, `@binding(i)` at index i.
        pub bindings: Vec<Binding>,
        /// Named constants.
        pub constants: Vec<Constant>,
        /// Entry points.
        pub entries: Vec<Entry>,
    }

    impl Module {
        /// Index of entry point `name` in [`Module::entries`].
        pub fn index(&self, name: &str) -> Result<usize, String> {
            self.entries
                .iter()
                .position(|e| e.name == name)
                .ok_or_else(|| format!("{} has no entry point {name} in kernels.json", self.file))
        }

        /// The value of constant `name`.
        pub fn constant(&self, name: &str) -> Result<u32, String> {
            self.constants
                .iter()
                .find(|c| c.name == name)
                .map(|c| c.value)
                .ok_or_else(|| format!("{} has no constant {name} in kernels.json", self.file))
        }
    }

    /// A scheme: the entry points of water.wgsl that make one step, in order.
    #[derive(Clone, Debug, PartialEq)]
    pub struct Scheme {
        /// Its name ([`crate::shallow_water::SCHEMES`]).
        pub name: String,
        /// The passes of a step.
        pub passes: Vec<String>,
    }

    /// The whole declaration.
    #[derive(Clone, Debug, PartialEq)]
    pub struct Interface {
        /// Name of the uniform struct (`Params`).
        pub params_struct: String,
        /// Size of the uniform block (bytes).
        pub params_bytes: usize,
        /// Its fields in order.
        pub params: Vec<Field>,
        /// water.wgsl.
        pub water: Module,
        /// stats.wgsl.
        pub stats: Module,
        /// The schemes, indexed by `Params::scheme`.
        pub schemes: Vec<Scheme>,
        /// The passes (of stats.wgsl) that run before a step's when dt is automatic.
        pub auto_dt: Vec<String>,
        /// Names of the values of the `stats` buffer, in order.
        pub stats_values: Vec<String>,
    }

    fn get<'a>(v: &'a Value, key: &str, at: &str) -> Result<&'a Value, String> {
        v.get(key).ok_or_else(|| format!("{at}.{key}: missing"))
    }

    fn string(v: &Value, key: &str, at: &str) -> Result<String, String> {
        get(v, key, at)?
            .as_str()
            .map(str::to_string)
            .ok_or_else(|| format!("{at}.{key}: not a string"))
    }

    fn uint(v: &Value, key: &str, at: &str) -> Result<u32, String> {
        get(v, key, at)?
            .as_u64()
            .and_then(|n| u32::try_from(n).ok())
            .ok_or_else(|| format!("{at}.{key}: not a u32"))
    }

    fn array<'a>(v: &'a Value, key: &str, at: &str) -> Result<&'a Vec<Value>, String> {
        get(v, key, at)?
            .as_array()
            .ok_or_else(|| format!("{at}.{key}: not an array"))
    }

    fn strings(v: &Value, key: &str, at: &str) -> Result<Vec<String>, String> {
        array(v, key, at)?
            .iter()
            .map(|s| {
                s.as_str()
                    .map(str::to_string)
                    .ok_or_else(|| format!("{at}.{key}: {s} is not a string"))
            })
            .collect()
    }

    fn module(v: &Value, at: &str) -> Result<Module, String> {
        let bindings = array(v, "bindings", at)?
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let at = format!("{at}.bindings[{i}]");
                let kind = match string(b, "kind", &at)?.as_str() {
                    "uniform" => BindingKind::Uniform,
                    "storage" => BindingKind::StorageReadWrite,
                    "read-only-storage" => BindingKind::StorageRead,
                    k => return Err(format!("{at}.kind: unknown kind {k:?}")),
                };
                let grid = b.get("grid").and_then(Value::as_bool).unwrap_or(false);
                Ok(Binding {
                    name: string(b, "name", &at)?,
                    kind,
                    grid,
                })
            })
            .collect::<Result<Vec<_>, String>>()?;
        let constants = array(v, "constants", at)?
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let at = format!("{at}.constants[{i}]");
                Ok(Constant {
                    name: string(c, "name", &at)?,
                    value: uint(c, "value", &at)?,
                })
            })
            .collect::<Result<Vec<_>, String>>()?;
        let entries = array(v, "entries", at)?
            .iter()
            .enumerate()
            .map(|(i, e)| {
                let at = format!("{at}.entries[{i}]");
                let dispatch = match string(e, "dispatch", &at)?.as_str() {
                    "grid" => Dispatch::Grid,
                    "records" => Dispatch::Records,
                    "one" => Dispatch::One,
                    d => return Err(format!("{at}.dispatch: unknown dispatch {d:?}")),
                };
                let wg = array(e, "workgroup_size", &at)?;
                let size: Vec<u32> = wg
                    .iter()
                    .filter_map(|n| n.as_u64().and_then(|n| u32::try_from(n).ok()))
                    .filter(|&n| n > 0)
                    .collect();
                let workgroup_size: [u32; 3] = size
                    .try_into()
                    .map_err(|_| format!("{at}.workgroup_size: {wg:?} is not 3 sizes ≥ 1"))?;
                let rows = uint(e, "rows", &at)?;
                if rows == 0 {
                    return Err(format!("{at}.rows: must be ≥ 1"));
                }
                let entry = Entry {
                    name: string(e, "name", &at)?,
                    dispatch,
                    workgroup_size,
                    rows,
                    reads: strings(e, "reads", &at)?,
                    writes: strings(e, "writes", &at)?,
                    bytes_per_cell: uint(e, "bytes_per_cell", &at)?,
                };
                for b in entry.reads.iter().chain(&entry.writes) {
                    if !bindings.iter().any(|x| &x.name == b) {
                        return Err(format!("{at}: {b} is not a binding of the file"));
                    }
                }
                Ok(entry)
            })
            .collect::<Result<Vec<_>, String>>()?;
        Ok(Module {
            file: string(v, "file", at)?,
            bindings,
            constants,
            entries,
        })
    }

    impl Interface {
        /// Parses kernels.json; the message names the key that is wrong.
        pub fn parse(json: &str) -> Result<Interface, String> {
            let v: Value = serde_json::from_str(json).map_err(|e| format!("not JSON: {e}"))?;
            let p = get(&v, "params", "kernels.json")?;
            let mut offset = 0;
            let mut params = Vec::new();
            for (i, f) in array(p, "fields", "params")?.iter().enumerate() {
                let at = format!("params.fields[{i}]");
                let name = string(f, "name", &at)?;
                if params.iter().any(|x: &Field| x.name == name) {
                    return Err(format!("{at}: a second field {name}"));
                }
                let ty = match string(f, "type", &at)?.as_str() {
                    "u32" => Scalar::U32,
                    "f32" => Scalar::F32,
                    t => return Err(format!("{at}.type: {t:?} is not u32 or f32")),
                };
                params.push(Field { name, ty, offset });
                offset += 4;
            }
            let params_bytes = uint(p, "bytes", "params")? as usize;
            if params_bytes != offset {
                return Err(format!(
                    "params.bytes: {params_bytes}, but the fields take {offset} bytes"
                ));
            }
            let m = get(&v, "modules", "kernels.json")?;
            let water = module(get(m, "water", "modules")?, "modules.water")?;
            let stats = module(get(m, "stats", "modules")?, "modules.stats")?;
            let schemes = array(&v, "schemes", "kernels.json")?
                .iter()
                .enumerate()
                .map(|(i, s)| {
                    let at = format!("schemes[{i}]");
                    let scheme = Scheme {
                        name: string(s, "name", &at)?,
                        passes: strings(s, "passes", &at)?,
                    };
                    for e in &scheme.passes {
                        water.index(e).map_err(|e| format!("{at}: {e}"))?;
                    }
                    Ok(scheme)
                })
                .collect::<Result<Vec<_>, String>>()?;
            if schemes.is_empty() {
                return Err("schemes: empty".into());
            }
            let auto_dt = strings(get(&v, "auto_dt", "kernels.json")?, "passes", "auto_dt")?;
            for e in &auto_dt {
                stats.index(e).map_err(|e| format!("auto_dt: {e}"))?;
            }
            let stats_values = array(get(&v, "stats", "kernels.json")?, "values", "stats")?
                .iter()
                .enumerate()
                .map(|(i, s)| string(s, "name", &format!("stats.values[{i}]")))
                .collect::<Result<Vec<_>, String>>()?;
            Ok(Interface {
                params_struct: string(p, "struct", "params")?,
                params_bytes,
                params,
                water,
                stats,
                schemes,
                auto_dt,
                stats_values,
            })
        }

        /// The uniform block from name → value: walks the declared fields in order and writes
        /// each one's value at its offset (little-endian, as WebGPU and OpenCL read it). Every
        /// field needs a value of its type, and every value a field.
        pub fn pack(&self, values: &[(&str, Val)]) -> Result<Vec<u8>, String> {
            let s = &self.params_struct;
            let mut out = vec![0u8; self.params_bytes];
            for f in &self.params {
                let mut hits = values.iter().filter(|(n, _)| *n == f.name);
                let v = match (hits.next(), hits.next()) {
                    (Some(&(_, v)), None) => v,
                    (None, _) => return Err(format!("{s}.{}: no value", f.name)),
                    (Some(_), Some(_)) => return Err(format!("{s}.{}: two values", f.name)),
                };
                let bytes = match (f.ty, v) {
                    (Scalar::U32, Val::U32(x)) => x.to_le_bytes(),
                    (Scalar::F32, Val::F32(x)) => x.to_le_bytes(),
                    _ => {
                        return Err(format!(
                            "{s}.{}: a {} value for a {} field",
                            f.name,
                            v.scalar().name(),
                            f.ty.name()
                        ))
                    }
                };
                out[f.offset..f.offset + 4].copy_from_slice(&bytes);
            }
            if let Some((n, _)) = values
                .iter()
                .find(|(n, _)| !self.params.iter().any(|f| f.name == *n))
            {
                return Err(format!("{s} has no field {n} in kernels.json"));
            }
            Ok(out)
        }

        /// The scheme of code `scheme` (the last one for a larger code).
        pub fn scheme(&self, scheme: u32) -> &Scheme {
            &self.schemes[(scheme as usize).min(self.schemes.len() - 1)]
        }

        /// Bytes moved per cell per step: the sum over the scheme's passes, plus the auto dt
        /// passes with `auto_dt`.
        pub fn bytes_per_cell_step(&self, scheme: u32, auto_dt: bool) -> Result<u32, String> {
            let mut sum = 0;
            for e in &self.scheme(scheme).passes {
                sum += self.water.entries[self.water.index(e)?].bytes_per_cell;
            }
            if auto_dt {
                for e in &self.auto_dt {
                    sum += self.stats.entries[self.stats.index(e)?].bytes_per_cell;
                }
            }
            Ok(sum)
        }
    }
}

/// kernels.json, parsed once ([`kernels::Interface::parse`]).
pub fn interface() -> Result<&'static kernels::Interface, String> {
    static PARSED: OnceLock<Result<kernels::Interface, String>> = OnceLock::new();
    PARSED
        .get_or_init(|| kernels::Interface::parse(KERNELS_JSON))
        .as_ref()
        .map_err(|e| format!("web/src/demos/shallow_water/kernels.json: {e}"))
}

use kernels::Val;

/// The values of the uniform `Params` of water.wgsl and stats.wgsl; [`Params::block`] packs
/// them in the order and types that kernels.json declares.
#[derive(Clone, Copy, Debug, Default)]
pub struct Params {
    /// Cells along x.
    pub nx: u32,
    /// Cells along y.
    pub ny: u32,
    /// 0 slides, 1 volume, 2 momentum.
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

    /// Name → value of every field, named as in kernels.json.
    pub fn values(&self) -> Vec<(&'static str, Val)> {
        use Val::{F32, U32};
        vec![
            ("nx", U32(self.nx)),
            ("ny", U32(self.ny)),
            ("scheme", U32(self.scheme)),
            ("auto_dt", U32(self.auto_dt)),
            ("dx", F32(self.dx)),
            ("dt", F32(self.dt)),
            ("a", F32(self.a)),
            ("damping", F32(self.damping)),
            ("cfl", F32(self.cfl)),
            ("level", F32(self.level)),
            ("brush_mode", U32(self.brush_mode)),
            ("boundary", U32(self.boundary)),
            ("brush_x", F32(self.brush_x)),
            ("brush_y", F32(self.brush_y)),
            ("brush_r", F32(self.brush_r)),
            ("brush_amount", F32(self.brush_amount)),
        ]
    }

    /// The bytes of the uniform block ([`kernels::Interface::pack`] of [`Params::values`]).
    pub fn block(&self) -> Result<Vec<u8>, String> {
        interface()?.pack(&self.values())
    }
}

/// Named indices into the `stats` buffer (the order of kernels.json's `stats.values`; a test
/// compares them).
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
    /// simulated time Σ dt (s), summed in f32 by the last pass of each step.
    pub const TIME: usize = 7;
}

/// The shallow-water state on the GPU with its kernels.
pub struct WaterGpu<'c> {
    ctx: &'c GpuContext,
    iface: &'static kernels::Interface,
    /// The uniform as last written.
    pub params: Params,
    /// The kernels of water.wgsl and of stats.wgsl, in the order of their kernels.json entries.
    kernels: Vec<Kernel>,
    stats_kernels: Vec<Kernel>,
    /// Indices in `kernels` of the passes of each scheme's step, in `stats_kernels` of the auto
    /// dt passes, and of `init` and `brush`.
    step: Vec<Vec<usize>>,
    auto_dt: Vec<usize>,
    init: usize,
    brush: usize,
    /// `MAXT` of stats.wgsl: the most invocations of a `records` dispatch.
    maxt: u32,
    uniform: wgpu::Buffer,
    /// g, eta, v1, v2, eta2, v1b, v2b.
    bufs: Vec<wgpu::Buffer>,
    stats: wgpu::Buffer,
    group: wgpu::BindGroup,
    stats_group: wgpu::BindGroup,
    /// Simulated time (s).
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
}

/// The buffers of a file's bindings, in binding order, from name → buffer.
fn bound<'b>(
    m: &kernels::Module,
    named: &[(&str, &'b wgpu::Buffer)],
) -> Result<Vec<&'b wgpu::Buffer>, String> {
    m.bindings
        .iter()
        .map(|b| {
            named
                .iter()
                .find(|(n, _)| *n == b.name)
                .map(|&(_, buf)| buf)
                .ok_or_else(|| format!("{}: no buffer for binding {}", m.file, b.name))
        })
        .collect()
}

impl<'c> WaterGpu<'c> {
    /// Uploads the scenario's fields and compiles the kernels.
    pub fn new(ctx: &'c GpuContext, s: &Scenario) -> Result<WaterGpu<'c>, String> {
        s.fields.check(s.nx, s.ny)?;
        let iface = interface()?;
        let (water, stats_m) = (&iface.water, &iface.stats);
        let params = Params::of(s);
        let block = params.block()?;
        let cells = s.nx * s.ny;
        let limit = ctx.limits().max_storage_buffer_binding_size as usize;
        if 4 * (s.nx + 1) * (s.ny + 1) > limit {
            return Err(format!(
                "grid {}×{}: a field needs more than the adapter's {limit}-byte storage binding limit",
                s.nx, s.ny
            ));
        }
        let groups = water
            .entries
            .iter()
            .map(|e| {
                let [x, y, _] = e.workgroup_size;
                (s.nx + 1)
                    .div_ceil(x as usize)
                    .max((s.ny + 1).div_ceil(y as usize))
            })
            .max()
            .unwrap_or(0);
        if groups > ctx.limits().max_compute_workgroups_per_dimension as usize {
            return Err(format!("grid {}×{}: too many workgroups", s.nx, s.ny));
        }
        fn names(m: &kernels::Module) -> Vec<&str> {
            m.entries.iter().map(|e| e.name.as_str()).collect()
        }
        fn kinds(m: &kernels::Module) -> Vec<BindingKind> {
            m.bindings.iter().map(|b| b.kind).collect()
        }
        let kernels = ctx.kernels_with_layout(WATER_WGSL, &names(water), &kinds(water))?;
        let stats_kernels =
            ctx.kernels_with_layout(STATS_WGSL, &names(stats_m), &kinds(stats_m))?;
        let step = iface
            .schemes
            .iter()
            .map(|sc| sc.passes.iter().map(|e| water.index(e)).collect())
            .collect::<Result<Vec<Vec<usize>>, String>>()?;
        let auto_dt = iface
            .auto_dt
            .iter()
            .map(|e| stats_m.index(e))
            .collect::<Result<Vec<usize>, String>>()?;
        let uniform = ctx.device().create_buffer(&wgpu::BufferDescriptor {
            label: Some("water params"),
            size: block.len() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        ctx.write(&uniform, &block)?;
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
        let stats = ctx.storage(&vec![0.0_f32; iface.stats_values.len()])?;
        let maxt = stats_m.constant("MAXT")?;
        let records = maxt * stats_m.constant("REC")?;
        let partial = ctx.storage(&vec![0.0_f32; records as usize])?;
        let named: [(&str, &wgpu::Buffer); 10] = [
            ("P", &uniform),
            ("g", &bufs[0]),
            ("eta", &bufs[1]),
            ("v1", &bufs[2]),
            ("v2", &bufs[3]),
            ("eta2", &bufs[4]),
            ("v1b", &bufs[5]),
            ("v2b", &bufs[6]),
            ("stats", &stats),
            ("partial", &partial),
        ];
        let group = ctx.bind(&kernels[0], &bound(water, &named)?)?;
        let stats_group = ctx.bind(&stats_kernels[0], &bound(stats_m, &named)?)?;
        Ok(WaterGpu {
            ctx,
            iface,
            params,
            init: water.index("init")?,
            brush: water.index("brush")?,
            kernels,
            stats_kernels,
            step,
            auto_dt,
            maxt,
            uniform,
            bufs,
            stats,
            group,
            stats_group,
            time: 0.0,
            steps: 0,
        })
    }

    /// The workgroups of one dispatch of `e` on this grid (see [`kernels::Dispatch`]).
    fn workgroups(&self, e: &kernels::Entry) -> [u32; 3] {
        let p = &self.params;
        let [x, y, _] = e.workgroup_size;
        match e.dispatch {
            kernels::Dispatch::Grid => [(p.nx + 1).div_ceil(x), (p.ny + 1).div_ceil(y * e.rows), 1],
            kernels::Dispatch::Records => {
                let n = ((p.nx + 1) * p.ny).max(p.nx * (p.ny + 1));
                [(n.div_ceil(x) * x).min(self.maxt) / x, 1, 1]
            }
            kernels::Dispatch::One => [1, 1, 1],
        }
    }

    /// Entry point `k` of water.wgsl.
    fn grid(&self, k: usize) -> Bound<'_> {
        Bound {
            kernel: &self.kernels[k],
            group: &self.group,
            workgroups: self.workgroups(&self.iface.water.entries[k]),
        }
    }

    /// The reductions of stats.wgsl (the auto dt passes).
    fn stats_passes(&self) -> Vec<Bound<'_>> {
        self.auto_dt
            .iter()
            .map(|&k| Bound {
                kernel: &self.stats_kernels[k],
                group: &self.stats_group,
                workgroups: self.workgroups(&self.iface.stats.entries[k]),
            })
            .collect()
    }

    /// Bytes read and written per cell per step by the step's passes (and the reductions with
    /// `auto_dt`): the sum of their `bytes_per_cell` in kernels.json, which counts 4 bytes per
    /// f32 access, each face or cell once per kernel that touches it (neighbour reads assumed
    /// to hit the cache). Slides: advect 24 + height and velocity fused 28; volume: advect 24 +
    /// height 16 + velocity 24; momentum: fluxes 24 + height 20 + velocity 28; auto dt adds 12.
    pub fn bytes_per_cell_step(scheme: u32, auto_dt: bool) -> f64 {
        interface()
            .and_then(|i| i.bytes_per_cell_step(scheme, auto_dt))
            .map(f64::from)
            .expect("kernels.json (parsed by the tests) names every pass of its schemes")
    }

    /// The passes of a step of the current scheme.
    fn step_passes(&self) -> Vec<Bound<'_>> {
        self.step[(self.params.scheme as usize).min(self.step.len() - 1)]
            .iter()
            .map(|&k| self.grid(k))
            .collect()
    }

    /// Advances n steps; returns the GPU wall time (s).
    pub fn step(&mut self, n: u64) -> Result<f64, String> {
        let mut seconds = 0.0;
        if self.params.auto_dt != 0 {
            for _ in 0..n {
                let mut passes = self.stats_passes();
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

    /// Writes the uniform block from [`WaterGpu::params`].
    fn write_params(&self) -> Result<(), String> {
        self.ctx.write(&self.uniform, &self.params.block()?)
    }

    /// Fills with still water up to `level` (m) over the current ground; zero velocity.
    pub fn init(&mut self, level: f32) -> Result<(), String> {
        self.params.level = level;
        self.write_params()?;
        self.ctx
            .dispatch_bound(&[self.grid(self.init)], 1)
            .map(|_| ())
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
        self.write_params()?;
        self.ctx
            .dispatch_bound(&[self.grid(self.brush)], 1)
            .map(|_| ())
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
