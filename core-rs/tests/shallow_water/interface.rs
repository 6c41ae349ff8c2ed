//! kernels.json, the interface of the shallow-water kernels that the page (sim.ts), the native
//! runner and the OpenCL host (validation/shallow_water/water.py) read, against the
//! hand-written WGSL, through naga's reflection: for water.wgsl and stats.wgsl, the members of
//! `struct Params` (names, types, offsets, size), the bindings (names, binding numbers, address
//! spaces), the named constants, the compute entry points with their workgroup sizes, and the
//! storage bindings that each entry point reads and writes (naga's `GlobalUse`, which the bytes
//! per cell of the bandwidth figures count). The OpenCL C side is compared with the same file by
//! validation/common/test_kernel_ports.py. Needs no GPU.

use naga::valid::{Capabilities, GlobalUse, ModuleInfo, ValidationFlags, Validator};
use naga::{AddressSpace, Expression, Literal, ScalarKind, ShaderStage, StorageAccess, TypeInner};
use pantin_core::common::gpu::BindingKind;
use pantin_core::shallow_water::runner::kernels::{Dispatch, Interface, Module, Val};
use pantin_core::shallow_water::runner::{interface, stat, Params, WaterGpu};
use pantin_core::shallow_water::{KERNELS_JSON, SCHEMES, SCHEME_ALIASES, STATS_WGSL, WATER_WGSL};

fn iface() -> &'static Interface {
    interface().unwrap_or_else(|e| panic!("{e}"))
}

/// The parsed and validated module (validation gives the entry points' global uses).
fn reflect(src: &str) -> Result<(naga::Module, ModuleInfo), String> {
    let module = naga::front::wgsl::parse_str(src).map_err(|e| format!("WGSL parse error: {e}"))?;
    let info = Validator::new(ValidationFlags::all(), Capabilities::default())
        .validate(&module)
        .map_err(|e| format!("naga validation error: {e:?}"))?;
    Ok((module, info))
}

/// The kernels.json name of a scalar type ("u32", "f32"), or how naga sees it.
fn type_name(t: &TypeInner) -> String {
    match *t {
        TypeInner::Scalar(s) if s.width == 4 && s.kind == ScalarKind::Uint => "u32".into(),
        TypeInner::Scalar(s) if s.width == 4 && s.kind == ScalarKind::Float => "f32".into(),
        ref other => format!("{other:?}"),
    }
}

/// The kernels.json kind of a binding's address space.
fn kind_of(space: AddressSpace) -> Option<BindingKind> {
    match space {
        AddressSpace::Uniform => Some(BindingKind::Uniform),
        AddressSpace::Storage { access } if access.contains(StorageAccess::STORE) => {
            Some(BindingKind::StorageReadWrite)
        }
        AddressSpace::Storage { .. } => Some(BindingKind::StorageRead),
        _ => None,
    }
}

/// (name, offset) of every member of struct `name` in WGSL source `src`.
fn members(src: &str, name: &str) -> Vec<(String, usize)> {
    let (module, _) = reflect(src).unwrap_or_else(|e| panic!("{e}"));
    let ty = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("no struct {name}"));
    match &ty.1.inner {
        TypeInner::Struct { members, .. } => members
            .iter()
            .map(|m| (m.name.clone().unwrap_or_default(), m.offset as usize))
            .collect(),
        other => panic!("{name} is {other:?}"),
    }
}

/// Every way WGSL source `src` differs from module `m` of `iface`; empty when they agree.
fn mismatches(iface: &Interface, m: &Module, src: &str) -> Vec<String> {
    let f = &m.file;
    let (module, info) = match reflect(src) {
        Ok(x) => x,
        Err(e) => return vec![format!("{f}: {e}")],
    };
    let mut out = Vec::new();

    // the uniform struct
    let s = &iface.params_struct;
    let want: Vec<(String, String, u32)> = iface
        .params
        .iter()
        .map(|p| (p.name.clone(), p.ty.name().to_string(), p.offset as u32))
        .collect();
    match module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(s.as_str()))
        .map(|(_, t)| &t.inner)
    {
        Some(TypeInner::Struct { members, span }) => {
            let got: Vec<(String, String, u32)> = members
                .iter()
                .map(|mb| {
                    let name = mb.name.clone().unwrap_or_default();
                    (name, type_name(&module.types[mb.ty].inner), mb.offset)
                })
                .collect();
            for (k, (g, w)) in got.iter().zip(&want).enumerate() {
                if g != w {
                    out.push(format!(
                        "{f}: {s} member {k} is {} {}: at {}, kernels.json declares {} {} at {}",
                        g.0, g.1, g.2, w.0, w.1, w.2
                    ));
                }
            }
            if got.len() != want.len() {
                out.push(format!(
                    "{f}: {s} has {} members, kernels.json declares {}",
                    got.len(),
                    want.len()
                ));
            }
            if *span as usize != iface.params_bytes {
                out.push(format!(
                    "{f}: {s} is {span} bytes, kernels.json says {}",
                    iface.params_bytes
                ));
            }
        }
        _ => out.push(format!("{f}: no struct {s}")),
    }

    // the bindings, in binding order
    let mut globals: Vec<_> = module
        .global_variables
        .iter()
        .filter_map(|(h, g)| g.binding.as_ref().map(|b| (b.group, b.binding, h, g)))
        .collect();
    globals.sort_by_key(|&(group, binding, ..)| (group, binding));
    let got: Vec<(u32, u32, String, Option<BindingKind>)> = globals
        .iter()
        .map(|&(group, binding, _, g)| {
            let name = g.name.clone().unwrap_or_default();
            (group, binding, name, kind_of(g.space))
        })
        .collect();
    let want: Vec<(u32, u32, String, Option<BindingKind>)> = m
        .bindings
        .iter()
        .enumerate()
        .map(|(i, b)| (0, i as u32, b.name.clone(), Some(b.kind)))
        .collect();
    for (k, (g, w)) in got.iter().zip(&want).enumerate() {
        if g != w {
            out.push(format!(
                "{f}: binding {k} is @group({}) @binding({}) {} {:?}, kernels.json declares {} {:?}",
                g.0, g.1, g.2, g.3, w.2, w.3
            ));
        }
    }
    if got.len() != want.len() {
        out.push(format!(
            "{f}: {} bindings, kernels.json declares {}",
            got.len(),
            want.len()
        ));
    }

    // the constants
    for c in &m.constants {
        let value = module
            .constants
            .iter()
            .find(|(_, k)| k.name.as_deref() == Some(c.name.as_str()))
            .map(|(_, k)| match module.global_expressions[k.init] {
                Expression::Literal(Literal::U32(v)) => Some(v as i64),
                Expression::Literal(Literal::I32(v)) => Some(v as i64),
                Expression::Literal(Literal::AbstractInt(v)) => Some(v),
                _ => None,
            });
        match value {
            None => out.push(format!("{f}: no const {}", c.name)),
            Some(None) => out.push(format!("{f}: const {} is not an integer literal", c.name)),
            Some(Some(v)) if v != c.value as i64 => out.push(format!(
                "{f}: const {} = {v}, kernels.json says {}",
                c.name, c.value
            )),
            Some(Some(_)) => {}
        }
    }

    // the entry points: sizes and the storage bindings each one reads and writes
    let mut got: Vec<&str> = module
        .entry_points
        .iter()
        .filter(|e| e.stage == ShaderStage::Compute)
        .map(|e| e.name.as_str())
        .collect();
    let mut want: Vec<&str> = m.entries.iter().map(|e| e.name.as_str()).collect();
    got.sort_unstable();
    want.sort_unstable();
    if got != want {
        out.push(format!(
            "{f}: compute entry points {got:?}, kernels.json declares {want:?}"
        ));
    }
    for e in &m.entries {
        let Some(k) = module.entry_points.iter().position(|x| x.name == e.name) else {
            continue;
        };
        let ep = &module.entry_points[k];
        if ep.workgroup_size != e.workgroup_size {
            out.push(format!(
                "{f}: {} has @workgroup_size {:?}, kernels.json says {:?}",
                e.name, ep.workgroup_size, e.workgroup_size
            ));
        }
        let uses = info.get_entry_point(k);
        let used = |flag: GlobalUse| -> Vec<String> {
            let mut v: Vec<String> = globals
                .iter()
                .filter(|&&(.., h, g)| g.space != AddressSpace::Uniform && uses[h].contains(flag))
                .map(|&(.., g)| g.name.clone().unwrap_or_default())
                .collect();
            v.sort();
            v
        };
        let sorted = |v: &[String]| -> Vec<String> {
            let mut v = v.to_vec();
            v.sort();
            v
        };
        for (what, got, want) in [
            ("reads", used(GlobalUse::READ), sorted(&e.reads)),
            ("writes", used(GlobalUse::WRITE), sorted(&e.writes)),
        ] {
            if got != want {
                out.push(format!(
                    "{f}: {} {what} {got:?}, kernels.json says {want:?}",
                    e.name
                ));
            }
        }
    }
    out
}

#[test]
fn water_wgsl_matches_kernels_json() {
    let i = iface();
    let bad = mismatches(i, &i.water, WATER_WGSL);
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn stats_wgsl_matches_kernels_json() {
    let i = iface();
    let bad = mismatches(i, &i.stats, STATS_WGSL);
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// What kernels.json says of itself and of the Rust names that index into it.
#[test]
fn kernels_json_is_consistent_with_itself_and_the_rust_names() {
    let i = iface();
    assert_eq!(i.params_struct, "Params");
    for m in [&i.water, &i.stats] {
        for e in &m.entries {
            let grid = |names: &[String]| -> u32 {
                let is_grid = |n: &String| m.bindings.iter().any(|b| &b.name == n && b.grid);
                4 * names.iter().filter(|n| is_grid(n)).count() as u32
            };
            assert_eq!(
                e.bytes_per_cell,
                grid(&e.reads) + grid(&e.writes),
                "{}: bytes_per_cell is 4 per grid binding read plus 4 per one written",
                e.name
            );
            if e.rows > 1 {
                assert_eq!(e.dispatch, Dispatch::Grid, "{}: rows need a grid", e.name);
                assert_eq!(Ok(e.rows), m.constant("ROWS"), "{}: rows is ROWS", e.name);
            }
        }
    }
    let st = &i.stats;
    for e in &st.entries {
        let wg = match e.dispatch {
            Dispatch::Records => st.constant("WG1"),
            Dispatch::One => st.constant("WG"),
            Dispatch::Grid => continue,
        };
        assert_eq!(Ok(e.workgroup_size[0]), wg, "{}", e.name);
    }
    let names: Vec<&str> = i.schemes.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, SCHEMES, "scheme codes");
    // the old names that the params table and scenario::scheme_code accept are kernels.json's
    let v: serde_json::Value = serde_json::from_str(KERNELS_JSON).unwrap();
    let mut old: Vec<(String, String)> = Vec::new();
    for s in v["schemes"].as_array().unwrap() {
        for o in s["old_names"].as_array().unwrap() {
            old.push((
                o.as_str().unwrap().into(),
                s["name"].as_str().unwrap().into(),
            ));
        }
    }
    let ours: Vec<(String, String)> = SCHEME_ALIASES
        .iter()
        .map(|&(o, n)| (o.into(), n.into()))
        .collect();
    assert_eq!(
        ours, old,
        "SCHEME_ALIASES and the old_names of kernels.json"
    );
    let at = |n: &str| i.stats_values.iter().position(|v| v == n);
    assert_eq!(i.water.constant("S_DT"), Ok(at("dt_auto").unwrap() as u32));
    assert_eq!(i.water.constant("S_TIME"), Ok(at("time").unwrap() as u32));
    for (name, index) in [
        ("volume", stat::VOLUME),
        ("vmax", stat::VMAX),
        ("hmax", stat::HMAX),
        ("cfl", stat::CFL),
        ("dt_auto", stat::DT),
        ("non_finite", stat::NON_FINITE),
        ("hmin", stat::HMIN),
        ("time", stat::TIME),
    ] {
        assert_eq!(at(name), Some(index), "runner::stat of {name}");
    }
    assert_eq!(i.stats_values.len(), 8, "WaterGpu::stats returns 8 values");
    // the bandwidth figures of `pantin shallow_water --bench`, the browser and the oracle's bench
    // (docs/benchmarks.md): slides 24 + 28, volume 24 + 16 + 24, momentum 24 + 20 + 28, auto dt + 12
    assert_eq!(WaterGpu::bytes_per_cell_step(0, false), 52.0);
    assert_eq!(WaterGpu::bytes_per_cell_step(1, false), 64.0);
    assert_eq!(WaterGpu::bytes_per_cell_step(2, false), 72.0);
    assert_eq!(WaterGpu::bytes_per_cell_step(0, true), 64.0);
    assert_eq!(WaterGpu::bytes_per_cell_step(1, true), 76.0);
}

/// The block that the runner writes holds each value at the offset where naga says the WGSL of
/// both files reads the member of that name.
#[test]
fn the_params_block_puts_each_value_where_the_wgsl_reads_it() {
    let p = Params {
        nx: 101,
        ny: 102,
        scheme: 1,
        auto_dt: 1,
        dx: 0.25,
        dt: 0.125,
        a: 9.81,
        damping: 0.5,
        cfl: 0.4,
        level: 1.5,
        brush_mode: 1,
        boundary: 1,
        brush_x: 2.5,
        brush_y: 3.5,
        brush_r: 0.75,
        brush_amount: -0.0625,
    };
    let block = p.block().unwrap();
    let values = p.values();
    for src in [WATER_WGSL, STATS_WGSL] {
        let ms = members(src, "Params");
        assert_eq!(ms.len(), values.len());
        for (name, offset) in ms {
            let word: [u8; 4] = block[offset..offset + 4].try_into().unwrap();
            let got = match values.iter().find(|(n, _)| *n == name).unwrap().1 {
                Val::U32(_) => Val::U32(u32::from_le_bytes(word)),
                Val::F32(_) => Val::F32(f32::from_le_bytes(word)),
            };
            let want = values.iter().find(|(n, _)| *n == name).unwrap().1;
            assert_eq!(got, want, "{name} at byte {offset}");
        }
    }
}

/// A value with no field, a field with no value and a value of the wrong type are errors.
#[test]
fn packing_refuses_a_missing_unknown_or_mistyped_value() {
    let i = iface();
    let mut v = Params::default().values();
    assert!(i.pack(&v).is_ok());
    let last = v.pop().unwrap();
    assert!(i.pack(&v).unwrap_err().contains(last.0));
    v.push(last);
    v.push(("gravity", Val::F32(9.81)));
    assert!(i.pack(&v).unwrap_err().contains("no field gravity"));
    v.pop();
    v[0].1 = Val::F32(32.0);
    assert!(i.pack(&v).unwrap_err().contains("Params.nx: a f32 value"));
}

/// `src` with `from` replaced by `to` (once; `from` must be there).
fn edit(src: &str, from: &str, to: &str) -> String {
    assert_eq!(src.matches(from).count(), 1, "{from:?} should occur once");
    src.replacen(from, to, 1)
}

/// The check is not vacuous: copies of the WGSL or of kernels.json with two fields swapped, a
/// workgroup size, a constant, a binding or an entry point's use changed, each fail it.
#[test]
fn the_check_catches_swapped_fields_and_other_edits() {
    let i = iface();
    let swap = |src: &str, a: &str, b: &str| edit(&edit(src, a, "\u{1}"), b, a).replace('\u{1}', b);
    let water = |m: &Module, src: &str| mismatches(i, m, src);
    let cases: Vec<(&str, Vec<String>, &str)> = vec![
        (
            "dx and dt swapped in water.wgsl",
            water(
                &i.water,
                &swap(WATER_WGSL, "    dx: f32, ", "    dt: f32, "),
            ),
            "Params member 4 is dt f32",
        ),
        (
            "level and brush_mode swapped in stats.wgsl",
            water(
                &i.stats,
                &swap(STATS_WGSL, "    level: f32,", "    brush_mode: u32,"),
            ),
            "Params member 9 is brush_mode u32",
        ),
        (
            "a workgroup size",
            water(
                &i.water,
                &edit(
                    WATER_WGSL,
                    "@workgroup_size(16, 16)\nfn brush",
                    "@workgroup_size(8, 8)\nfn brush",
                ),
            ),
            "brush has @workgroup_size [8, 8, 1]",
        ),
        (
            "ROWS",
            water(
                &i.water,
                &edit(WATER_WGSL, "const ROWS: u32 = 4u;", "const ROWS: u32 = 2u;"),
            ),
            "const ROWS = 2, kernels.json says 4",
        ),
        (
            "two bindings swapped",
            water(&i.water, &swap(WATER_WGSL, "@binding(5)", "@binding(6)")),
            "binding 5 is @group(0) @binding(5) v1b",
        ),
        (
            "a kernel that no longer reads g",
            water(
                &i.water,
                &edit(
                    WATER_WGSL,
                    "eta[c] = max(P.level - g[c], 0.0);",
                    "eta[c] = P.level;",
                ),
            ),
            "init reads",
        ),
    ];
    for (what, bad, want) in cases {
        assert!(
            bad.iter().any(|m| m.contains(want)),
            "{what}: expected a mismatch containing {want:?}, got {bad:?}"
        );
    }
    // the same swap on the JSON side
    let json = swap(
        KERNELS_JSON,
        r#"{ "name": "dx", "type": "f32", "meaning": "cell size (m)" }"#,
        r#"{ "name": "dt", "type": "f32", "meaning": "time step (s); with auto_dt, the largest step allowed" }"#,
    );
    let swapped = Interface::parse(&json).unwrap();
    for (m, src) in [(&swapped.water, WATER_WGSL), (&swapped.stats, STATS_WGSL)] {
        let bad = mismatches(&swapped, m, src);
        assert!(
            bad.iter().any(
                |e| e.contains("member 4 is dx f32: at 16, kernels.json declares dt f32 at 16")
            ),
            "{bad:?}"
        );
    }
}
