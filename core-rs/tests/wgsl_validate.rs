//! Parses and validates every `*.wgsl` under `web/` with naga, the WGSL front end that wgpu
//! uses. A new shader is covered without editing this test.
//!
//! A line `// #include NAME` is replaced by the file NAME of the same folder first, as
//! `withIncludes` in web/src/gpu/wgsl.ts does before the browser compiles the shader.
//!
//! Validation uses naga's default flags and capabilities, which are those a browser's WebGPU
//! core gives every shader; a shader that needs more fails here as it would in a page.

use std::path::{Path, PathBuf};

/// Collects the `*.wgsl` files below `dir`, skipping `node_modules` and hidden folders.
fn wgsl_files(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if path.is_dir() {
            if name != "node_modules" && !name.starts_with('.') {
                wgsl_files(&path, out)?;
            }
        } else if path.extension().is_some_and(|e| e == "wgsl") {
            out.push(path);
        }
    }
    Ok(())
}

/// The source of `path` with its `// #include NAME` lines replaced by the files NAME of the
/// same folder (one level, as in wgsl.ts).
fn with_includes(path: &Path) -> Result<String, String> {
    let source = std::fs::read_to_string(path).map_err(|e| format!("cannot read: {e}"))?;
    let mut out = String::with_capacity(source.len());
    for line in source.lines() {
        match line.strip_prefix("// #include ") {
            Some(rest) => {
                let name = rest.split_whitespace().next().unwrap_or("");
                let inc = path.with_file_name(name);
                let text = std::fs::read_to_string(&inc).map_err(|e| {
                    format!("{}: cannot include {}: {e}", path.display(), inc.display())
                })?;
                out.push_str(&text);
            }
            None => out.push_str(line),
        }
        out.push('\n');
    }
    Ok(out)
}

/// The parse or validation error of one shader, with the source lines it points at.
fn check(path: &Path) -> Result<(), String> {
    let source = with_includes(path)?;
    let shown = path.display().to_string();
    let module = naga::front::wgsl::parse_str(&source).map_err(|e| {
        format!(
            "WGSL parse error: {}",
            e.emit_to_string_with_path(&source, &shown)
        )
    })?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::default(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .map_err(|e| {
        format!(
            "naga validation error: {}",
            e.emit_to_string_with_path(&source, &shown)
        )
    })?;
    Ok(())
}

#[test]
fn every_wgsl_shader_under_web_parses_and_validates() {
    let web = Path::new(env!("CARGO_MANIFEST_DIR")).join("../web");
    let web = web.canonicalize().unwrap_or(web);
    let mut files = Vec::new();
    wgsl_files(&web, &mut files).unwrap_or_else(|e| panic!("cannot walk {}: {e}", web.display()));
    files.sort();
    assert!(
        !files.is_empty(),
        "no *.wgsl file found under {}",
        web.display()
    );

    let failures: Vec<String> = files
        .iter()
        .filter_map(|f| check(f).err().map(|e| format!("{}:\n{e}", f.display())))
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} shaders failed naga validation:\n\n{}",
        failures.len(),
        files.len(),
        failures.join("\n\n")
    );
    eprintln!(
        "validated {} WGSL shaders under {}",
        files.len(),
        web.display()
    );
}

/// The checker itself must reject a broken shader and a shader that is valid WGSL syntax but
/// fails validation, or the test above could pass vacuously.
#[test]
fn checker_rejects_bad_shaders() {
    let dir = std::env::temp_dir().join(format!("pantin-wgsl-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        ("syntax.wgsl", "parse", "fn f( -> f32 { return 1.0; }"),
        // parses, but a uniform array needs a 16-byte stride: only the validator sees it
        (
            "layout.wgsl",
            "validation",
            "@group(0) @binding(0) var<uniform> u: array<f32, 4>;\n\
             @compute @workgroup_size(1) fn main() { _ = u[0]; }",
        ),
        // an include of a file that is not there
        (
            "include.wgsl",
            "include",
            "// #include missing.wgsl\n@compute @workgroup_size(1) fn main() {}",
        ),
        // the included file's declarations are used: without them `frame` is unknown
        (
            "uses.wgsl",
            "parse",
            "// #include empty.wgsl\n@fragment fn fs() -> @location(0) vec4f { return frame.eye; }",
        ),
    ];
    std::fs::write(dir.join("empty.wgsl"), "").unwrap();
    for (name, stage, src) in cases {
        let path = dir.join(name);
        std::fs::write(&path, src).unwrap();
        let err = check(&path).expect_err(name);
        assert!(err.contains(name), "error does not name the file: {err}");
        assert!(
            err.contains(stage),
            "{name} should fail at the {stage} stage: {err}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
