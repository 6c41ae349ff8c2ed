//! Native wgpu runner for the WGSL compute kernels of `web/` (native builds only).
//!
//! The same `.wgsl` files that the browser imports are compiled here with `include_str!` and
//! dispatched on whatever adapter exists: a real GPU, or Mesa's lavapipe on a CPU-only machine.
//!
//! The generic path is small: [`GpuContext::kernel`] compiles an entry point,
//! [`GpuContext::uniform`] / [`GpuContext::storage`] make buffers from plain data,
//! [`GpuContext::dispatch`] binds buffer i to `@group(0) @binding(i)` and runs one or more
//! dispatches, and [`GpuContext::read`] copies a buffer back. Buffers stay on the device
//! between dispatches, so a multi-pass solver uploads once and reads back once.
//!
//! wgpu reports validation errors through a callback; every call here captures them in error
//! scopes and returns them as `Err(String)`, so a bad shader or a bad binding never panics.

use std::sync::mpsc;
use std::time::Instant;

use bytemuck::Pod;
use wgpu::util::DeviceExt;

/// Hint appended to every "no adapter" error.
const INSTALL_HINT: &str = "install mesa-vulkan-drivers (Debian) or a GPU driver";

/// A wgpu device and queue on the first adapter found (hardware preferred, fallback allowed).
pub struct GpuContext {
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
}

/// A compiled compute entry point whose bindings all live in `@group(0)`.
pub struct Kernel {
    pipeline: wgpu::ComputePipeline,
    entry: String,
}

/// One dispatch: `buffers[i]` is bound to `@group(0) @binding(i)` of `kernel`.
pub struct Dispatch<'a> {
    /// The entry point to run.
    pub kernel: &'a Kernel,
    /// Buffers in binding order.
    pub buffers: &'a [&'a wgpu::Buffer],
    /// Number of workgroups along x, y, z.
    pub workgroups: [u32; 3],
}

/// What a GPU run reports besides its results.
#[derive(Clone, Debug)]
pub struct GpuRunInfo {
    /// The adapter that ran it, as [`GpuContext::adapter_info`] prints it.
    pub adapter: String,
    /// Wall time of the dispatches, from submission to completion (s); excludes shader
    /// compilation, uploads and read-back.
    pub seconds: f64,
}

impl GpuContext {
    /// Opens the first adapter that wgpu finds on any backend (environment variables such as
    /// `WGPU_BACKEND` are honoured), falling back to a software adapter such as lavapipe.
    /// The device gets the WebGPU default limits, so a kernel that runs here fits a browser.
    pub fn new() -> Result<GpuContext, String> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter =
            pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions::default()))
                .or_else(|_| {
                    pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                        force_fallback_adapter: true,
                        ..Default::default()
                    }))
                })
                .map_err(|e| format!("no GPU adapter found ({e}): {INSTALL_HINT}"))?;
        let info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("pantin"),
            required_limits: wgpu::Limits::default(),
            ..Default::default()
        }))
        .map_err(|e| {
            format!(
                "adapter {} refused a device with WebGPU default limits: {e}",
                info.name
            )
        })?;
        // Errors outside our error scopes (there should be none) are reported, not panicked on.
        device.on_uncaptured_error(std::sync::Arc::new(|e| eprintln!("wgpu error: {e}")));
        Ok(GpuContext {
            device,
            queue,
            info,
        })
    }

    /// The adapter as one line: name, backend, device type and driver.
    pub fn adapter_info(&self) -> String {
        let i = &self.info;
        format!(
            "{} ({:?}, {:?}, driver {} {})",
            i.name, i.backend, i.device_type, i.driver, i.driver_info
        )
    }

    /// The wgpu device, for what the helpers below do not cover.
    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    /// Runs `f`, returning the first validation, out-of-memory or internal error it raised.
    fn catch<R>(&self, what: &str, f: impl FnOnce() -> R) -> Result<R, String> {
        let oom = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let internal = self.device.push_error_scope(wgpu::ErrorFilter::Internal);
        let validation = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let r = f();
        let errors = [
            pollster::block_on(validation.pop()),
            pollster::block_on(internal.pop()),
            pollster::block_on(oom.pop()),
        ];
        match errors.into_iter().flatten().next() {
            Some(e) => Err(format!("{what}: {e}")),
            None => Ok(r),
        }
    }

    /// Compiles entry point `entry` of the WGSL source `wgsl` (layout deduced from the shader).
    pub fn kernel(&self, wgsl: &str, entry: &str) -> Result<Kernel, String> {
        self.catch(&format!("compiling compute entry point {entry}"), || {
            let module = self
                .device
                .create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(entry),
                    source: wgpu::ShaderSource::Wgsl(wgsl.into()),
                });
            let pipeline = self
                .device
                .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(entry),
                    layout: None,
                    module: &module,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    cache: None,
                });
            Kernel {
                pipeline,
                entry: entry.to_string(),
            }
        })
    }

    /// A uniform buffer holding `value` (a `#[repr(C)]` struct laid out like the WGSL one).
    pub fn uniform<T: Pod>(&self, value: &T) -> Result<wgpu::Buffer, String> {
        self.buffer(
            "uniform",
            bytemuck::bytes_of(value),
            wgpu::BufferUsages::UNIFORM,
        )
    }

    /// A storage buffer initialised with `data`, bindable as `read` or `read_write`, and
    /// readable with [`GpuContext::read`].
    pub fn storage<T: Pod>(&self, data: &[T]) -> Result<wgpu::Buffer, String> {
        self.buffer(
            "storage",
            bytemuck::cast_slice(data),
            wgpu::BufferUsages::STORAGE,
        )
    }

    fn buffer(
        &self,
        kind: &str,
        bytes: &[u8],
        usage: wgpu::BufferUsages,
    ) -> Result<wgpu::Buffer, String> {
        if bytes.is_empty() {
            return Err(format!(
                "{kind} buffer: no data (WebGPU cannot bind an empty buffer)"
            ));
        }
        // create_buffer_init pads the size to 4 bytes (COPY_BUFFER_ALIGNMENT) with zeros.
        self.catch(
            &format!("creating a {kind} buffer of {} bytes", bytes.len()),
            || {
                self.device
                    .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some(kind),
                        contents: bytes,
                        usage: usage | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
                    })
            },
        )
    }

    /// Records `dispatches` in one compute pass, submits them and waits for completion.
    /// Returns the wall time from submission to completion (s).
    pub fn dispatch(&self, dispatches: &[Dispatch]) -> Result<f64, String> {
        let commands = self.catch("recording dispatches", || {
            let mut encoder = self.device.create_command_encoder(&Default::default());
            {
                let mut pass = encoder.begin_compute_pass(&Default::default());
                for d in dispatches {
                    let entries: Vec<wgpu::BindGroupEntry> = d
                        .buffers
                        .iter()
                        .enumerate()
                        .map(|(i, b)| wgpu::BindGroupEntry {
                            binding: i as u32,
                            resource: b.as_entire_binding(),
                        })
                        .collect();
                    let bind_group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                        label: Some(&d.kernel.entry),
                        layout: &d.kernel.pipeline.get_bind_group_layout(0),
                        entries: &entries,
                    });
                    pass.set_pipeline(&d.kernel.pipeline);
                    pass.set_bind_group(0, &bind_group, &[]);
                    let [gx, gy, gz] = d.workgroups;
                    pass.dispatch_workgroups(gx, gy, gz);
                }
            }
            encoder.finish()
        })?;
        let start = Instant::now();
        self.catch("running dispatches", || self.queue.submit([commands]))?;
        self.wait()?;
        Ok(start.elapsed().as_secs_f64())
    }

    fn wait(&self) -> Result<(), String> {
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map(|_| ())
            .map_err(|e| format!("waiting for the device: {e}"))
    }

    /// Copies `buffer` back to the host as a `Vec<T>` (its whole size must be a multiple of
    /// the size of `T`).
    pub fn read<T: Pod>(&self, buffer: &wgpu::Buffer) -> Result<Vec<T>, String> {
        let size = buffer.size();
        let item = std::mem::size_of::<T>() as u64;
        if item == 0 || !size.is_multiple_of(item) {
            return Err(format!(
                "read: a buffer of {size} bytes is not a whole number of {item}-byte items"
            ));
        }
        let staging = self.catch("read-back", || {
            let staging = self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("read-back"),
                size,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let mut encoder = self.device.create_command_encoder(&Default::default());
            encoder.copy_buffer_to_buffer(buffer, 0, &staging, 0, size);
            self.queue.submit([encoder.finish()]);
            staging
        })?;
        let (tx, rx) = mpsc::channel();
        staging.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        self.wait()?;
        rx.recv()
            .map_err(|_| "read-back: the map callback never ran".to_string())?
            .map_err(|e| format!("read-back: mapping failed: {e}"))?;
        let mut out = vec![T::zeroed(); (size / item) as usize];
        {
            let view = staging
                .get_mapped_range(..)
                .map_err(|e| format!("read-back: {e}"))?;
            // Copy bytes rather than cast the mapping, which need not be aligned for T.
            bytemuck::cast_slice_mut::<T, u8>(&mut out).copy_from_slice(&view[..]);
        }
        staging.unmap();
        Ok(out)
    }
}

/// How one binding of an explicit bind group layout is used (see
/// [`GpuContext::kernels_with_layout`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BindingKind {
    /// `var<uniform>`.
    Uniform,
    /// `var<storage, read>`.
    StorageRead,
    /// `var<storage, read_write>`.
    StorageReadWrite,
}

/// A bind group made once for a kernel and reused by many dispatches.
pub struct Bound<'a> {
    /// The entry point to run.
    pub kernel: &'a Kernel,
    /// The bind group of `@group(0)`, from [`GpuContext::bind`].
    pub group: &'a wgpu::BindGroup,
    /// Number of workgroups along x, y, z.
    pub workgroups: [u32; 3],
}

/// The copy kernel that [`GpuContext::copy_bandwidth`] times: the same file the browser benchmark
/// dispatches (and kernels-cl/shallow_water/copy.cl ports).
const COPY_WGSL: &str = include_str!("../../../web/src/demos/shallow_water/copy.wgsl");

impl GpuContext {
    /// Compiles several entry points of one WGSL source against one explicit layout:
    /// `bindings[i]` describes `@group(0) @binding(i)`, visible to compute. Unlike
    /// [`GpuContext::kernel`] (layout deduced per entry point), every kernel then accepts the
    /// same bind group, whichever bindings it actually uses.
    pub fn kernels_with_layout(
        &self,
        wgsl: &str,
        entries: &[&str],
        bindings: &[BindingKind],
    ) -> Result<Vec<Kernel>, String> {
        self.catch("compiling compute entry points", || {
            let module = self
                .device
                .create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: entries.first().copied(),
                    source: wgpu::ShaderSource::Wgsl(wgsl.into()),
                });
            let layout_entries: Vec<wgpu::BindGroupLayoutEntry> = bindings
                .iter()
                .enumerate()
                .map(|(i, kind)| wgpu::BindGroupLayoutEntry {
                    binding: i as u32,
                    visibility: wgpu::ShaderStages::COMPUTE,
                    ty: wgpu::BindingType::Buffer {
                        ty: match kind {
                            BindingKind::Uniform => wgpu::BufferBindingType::Uniform,
                            BindingKind::StorageRead => {
                                wgpu::BufferBindingType::Storage { read_only: true }
                            }
                            BindingKind::StorageReadWrite => {
                                wgpu::BufferBindingType::Storage { read_only: false }
                            }
                        },
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                })
                .collect();
            let group_layout =
                self.device
                    .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                        label: Some("explicit layout"),
                        entries: &layout_entries,
                    });
            let layout = self
                .device
                .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                    label: Some("explicit layout"),
                    bind_group_layouts: &[Some(&group_layout)],
                    immediate_size: 0,
                });
            entries
                .iter()
                .map(|entry| Kernel {
                    pipeline: self.device.create_compute_pipeline(
                        &wgpu::ComputePipelineDescriptor {
                            label: Some(entry),
                            layout: Some(&layout),
                            module: &module,
                            entry_point: Some(entry),
                            compilation_options: Default::default(),
                            cache: None,
                        },
                    ),
                    entry: entry.to_string(),
                })
                .collect()
        })
    }

    /// A bind group for `kernel` with `buffers[i]` at `@binding(i)`, for [`Bound`] dispatches.
    pub fn bind(
        &self,
        kernel: &Kernel,
        buffers: &[&wgpu::Buffer],
    ) -> Result<wgpu::BindGroup, String> {
        self.catch(&format!("binding buffers to {}", kernel.entry), || {
            let entries: Vec<wgpu::BindGroupEntry> = buffers
                .iter()
                .enumerate()
                .map(|(i, b)| wgpu::BindGroupEntry {
                    binding: i as u32,
                    resource: b.as_entire_binding(),
                })
                .collect();
            self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(&kernel.entry),
                layout: &kernel.pipeline.get_bind_group_layout(0),
                entries: &entries,
            })
        })
    }

    /// Records `passes` `repeat` times in one compute pass, submits once and waits. Returns
    /// the wall time from submission to completion (s).
    pub fn dispatch_bound(&self, passes: &[Bound], repeat: u32) -> Result<f64, String> {
        let commands = self.catch("recording dispatches", || {
            let mut encoder = self.device.create_command_encoder(&Default::default());
            {
                let mut pass = encoder.begin_compute_pass(&Default::default());
                for _ in 0..repeat {
                    for d in passes {
                        pass.set_pipeline(&d.kernel.pipeline);
                        pass.set_bind_group(0, d.group, &[]);
                        let [gx, gy, gz] = d.workgroups;
                        pass.dispatch_workgroups(gx, gy, gz);
                    }
                }
            }
            encoder.finish()
        })?;
        let start = Instant::now();
        self.catch("running dispatches", || self.queue.submit([commands]))?;
        self.wait()?;
        Ok(start.elapsed().as_secs_f64())
    }

    /// Overwrites the start of `buffer` with `data` (queued before the next submission).
    pub fn write<T: Pod>(&self, buffer: &wgpu::Buffer, data: &[T]) -> Result<(), String> {
        self.catch("writing a buffer", || {
            self.queue
                .write_buffer(buffer, 0, bytemuck::cast_slice(data))
        })
    }

    /// The device's limits (what a grid may use).
    pub fn limits(&self) -> wgpu::Limits {
        self.device.limits()
    }

    /// Bandwidth (bytes/s, read + write counted) of a plain copy kernel moving `bytes` bytes
    /// from one storage buffer to another, best of `reps` runs of 4 copies each: the yardstick
    /// against which a kernel's bytes moved per step are compared on the same device.
    pub fn copy_bandwidth(&self, bytes: u64, reps: u32) -> Result<f64, String> {
        let n = (bytes / 16).max(1) as usize;
        let src = self.storage(&vec![1.0_f32; 4 * n])?;
        let dst = self.storage(&vec![0.0_f32; 4 * n])?;
        let kernel = self.kernel(COPY_WGSL, "copy")?;
        let group = self.bind(&kernel, &[&src, &dst])?;
        let groups = n.div_ceil(256) as u32;
        let (gx, gy) = if groups <= 65_535 {
            (groups, 1)
        } else {
            (65_535, groups.div_ceil(65_535))
        };
        let pass = [Bound {
            kernel: &kernel,
            group: &group,
            workgroups: [gx, gy, 1],
        }];
        self.dispatch_bound(&pass, 1)?; // warm-up
        let mut best = f64::INFINITY;
        for _ in 0..reps.max(1) {
            best = best.min(self.dispatch_bound(&pass, 4)? / 4.0);
        }
        Ok(2.0 * 16.0 * n as f64 / best)
    }
}

/// Number of workgroups of `size` threads that cover `n` threads along one axis.
pub fn workgroups_for(n: usize, size: u32) -> Result<u32, String> {
    // WebGPU default maxComputeWorkgroupsPerDimension
    const MAX_GROUPS: usize = 65_535;
    let groups = n.div_ceil(size.max(1) as usize);
    if groups > MAX_GROUPS {
        return Err(format!(
            "{n} threads need {groups} workgroups of {size}, more than {MAX_GROUPS} per dimension"
        ));
    }
    Ok(groups as u32)
}
