// Interleaved timing of water.wgsl versions in one SwiftShader page (not part of `npm run bench`):
// each variant's step (or one pass) over the same buffers, REPS dispatches per submission, ROUNDS
// rounds interleaved; wall time (performance.now) and CPU time of Chromium's GPU process
// (/proc/<pid>/stat, 10 ms ticks) per step. Then, with NUMPY=1, the numpy steps of the same grid
// (step_numpy and, for the slides scheme, fast_numpy's, the benchmark's baseline), interleaved
// (drop in a pool, wall and process CPU time). Used for docs/benchmarks.md "Shallow water".
//   N=256 REPS=40 ROUNDS=6 V=98317fd:1,new:1/4 [SCHEME=0|1] [PASS=entry] [NUMPY=1] \
//     node tests/bench/shallow_water.interleave.mjs
// V: name:rows per pass (1 = one row per invocation, 4 = the strip kernels); "new" is the working
// tree's water.wgsl, an absolute path a WGSL file, any other name a git revision whose water.wgsl
// is read with `git show`.
import { chromium } from 'playwright';
import { findChromium, webgpuChromiumArgs } from '../../scripts/find-chromium.mjs';
import { spawn, execSync, spawnSync } from 'node:child_process';
import { readFileSync, mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const WGSL = 'web/src/demos/shallow_water/water.wgsl';
const N = +(process.env.N ?? 256),
  ROUNDS = +(process.env.ROUNDS ?? 6),
  REPS = +(process.env.REPS ?? 10),
  SCHEME = +(process.env.SCHEME ?? 0);
const vars = (process.env.V ?? 'old:1,new:4').split(',').map((v) => {
  const [name, rows] = v.split(':');
  return {
    name,
    rows: rows.split('/').map(Number),
    code:
      name === 'new'
        ? readFileSync(join(ROOT, WGSL), 'utf8')
        : name.startsWith('/')
          ? readFileSync(name, 'utf8')
          : execSync(`git show ${name}:${WGSL}`, { cwd: ROOT }).toString(),
  };
});
const passes =
  SCHEME === 0 ? ['advect_slides', 'height_velocity_slides'] : ['advect_volume', 'height_volume', 'velocity_volume'];
const only = process.env.PASS ? [process.env.PASS] : passes;
const PORT = process.env.PANTIN_BENCH_PORT ?? '4332';
const www = mkdtempSync(join(tmpdir(), 'shallow_water-interleave-'));
writeFileSync(join(www, 'index.html'), '<!doctype html><title>water</title>');
const server = spawn('python3', ['-m', 'http.server', PORT, '--bind', '127.0.0.1', '--directory', www], {
  stdio: 'ignore',
});
await new Promise((r) => setTimeout(r, 700));
const browser = await chromium.launch({ executablePath: findChromium(), args: webgpuChromiumArgs() });
const page = await browser.newPage();
page.on('console', (m) => {
  if (m.type() === 'error' && !m.text().includes('404')) console.log('[page]', m.text());
});
function gpuCpu() {
  const out = execSync("ps -eo pid,args | grep -- '--type=gpu-process' | grep -v grep | awk '{print $1}'")
    .toString()
    .trim()
    .split('\n')
    .filter(Boolean);
  let t = 0;
  for (const pid of out) {
    const f = readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].split(' ');
    t += (+f[11] + +f[12]) * 10;
  }
  return t; // ms
}
try {
  await page.goto(`http://127.0.0.1:${PORT}/index.html`);
  await page.evaluate(
    async ([N, SCHEME, vars, passes]) => {
      const adapter = await navigator.gpu.requestAdapter();
      const device = await adapter.requestDevice({
        requiredLimits: { maxStorageBuffersPerShaderStage: adapter.limits.maxStorageBuffersPerShaderStage },
      });
      const c = N * N,
        f = (N + 1) * N;
      const dx = 8 / N;
      const ab = new ArrayBuffer(64),
        u = new Uint32Array(ab),
        fl = new Float32Array(ab);
      u[0] = N;
      u[1] = N;
      u[2] = SCHEME;
      u[3] = 0;
      fl[4] = dx;
      fl[5] = (0.2 * dx) / Math.sqrt(9.81 * 1.1);
      fl[6] = 9.81;
      fl[7] = 0;
      fl[8] = 0.5;
      fl[9] = 1;
      fl[14] = 1;
      const uni = device.createBuffer({ size: 64, usage: GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST });
      device.queue.writeBuffer(uni, 0, ab);
      const mk = (n, fn) => {
        const b = device.createBuffer({ size: 4 * n, usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_DST });
        const a = new Float32Array(n);
        for (let k = 0; k < n; k++) a[k] = fn(k);
        device.queue.writeBuffer(b, 0, a);
        return b;
      };
      const bufs = [
        mk(c, () => 0),
        mk(c, (k) => 1 + 0.1 * Math.sin(k * 0.37)),
        mk(f, (k) => 0.3 * Math.sin(k * 0.13)),
        mk(f, (k) => 0.3 * Math.cos(k * 0.11)),
        mk(c, () => 1),
        mk(f, () => 0),
        mk(f, () => 0),
        mk(8, () => 0),
      ];
      const E = (b, t) => ({ binding: b, visibility: GPUShaderStage.COMPUTE, buffer: { type: t } });
      const layout = device.createBindGroupLayout({
        entries: [E(0, 'uniform'), ...[1, 2, 3, 4, 5, 6, 7].map((b) => E(b, 'storage')), E(8, 'read-only-storage')],
      });
      const pl = device.createPipelineLayout({ bindGroupLayouts: [layout] });
      const group = device.createBindGroup({
        layout,
        entries: [uni, ...bufs].map((buffer, binding) => ({ binding, resource: { buffer } })),
      });
      window.V = {};
      for (const v of vars) {
        const mod = device.createShaderModule({ code: v.code });
        for (const m of (await mod.getCompilationInfo()).messages)
          if (m.type === 'error') console.log('WGSL error', v.name, m.lineNum, m.message);
        window.V[v.name] = {
          rows: v.rows,
          pipes: passes.map((e) =>
            device.createComputePipeline({ layout: pl, compute: { module: mod, entryPoint: e } }),
          ),
        };
      }
      window.run = async (name, reps) => {
        const v = window.V[name];
        const enc = device.createCommandEncoder();
        const pass = enc.beginComputePass();
        pass.setBindGroup(0, group);
        const gx = Math.ceil((N + 1) / 16);
        for (let r = 0; r < reps; r++)
          v.pipes.forEach((p, k) => {
            pass.setPipeline(p);
            pass.dispatchWorkgroups(gx, Math.ceil((N + 1) / (16 * (v.rows[k] ?? v.rows[0]))));
          });
        pass.end();
        await device.queue.onSubmittedWorkDone();
        const t0 = performance.now();
        device.queue.submit([enc.finish()]);
        await device.queue.onSubmittedWorkDone();
        return (performance.now() - t0) / reps;
      };
    },
    [N, SCHEME, vars.map(({ name, rows, code }) => ({ name, rows, code })), only],
  );
  for (const v of vars) await page.evaluate(([n]) => window.run(n, 2), [v.name]);
  const res = Object.fromEntries(vars.map((v) => [v.name, { wall: [], cpu: [] }]));
  for (let r = 0; r < ROUNDS; r++)
    for (const v of vars) {
      const c0 = gpuCpu();
      const wall = await page.evaluate(([n, reps]) => window.run(n, reps), [v.name, REPS]);
      const cpu = (gpuCpu() - c0) / REPS;
      res[v.name].wall.push(wall);
      res[v.name].cpu.push(cpu);
    }
  const med = (a) => [...a].sort((x, y) => x - y)[a.length >> 1];
  for (const v of vars) {
    const x = res[v.name];
    console.log(
      `N=${N} scheme=${SCHEME} ${only.join('+')} ${v.name.padEnd(8)} wall min ${Math.min(...x.wall).toFixed(2)} med ${med(x.wall).toFixed(2)} ms/step | gpu-proc cpu min ${Math.min(...x.cpu).toFixed(2)} med ${med(x.cpu).toFixed(2)} ms/step`,
    );
  }
} finally {
  await browser.close();
  server.kill();
}
if (process.env.NUMPY) {
  const py = `import time
from validation.shallow_water import water as W
from validation.shallow_water.bench import drop_in_pool
from validation.shallow_water.fast_numpy import SlidesNumpy
n, scheme = ${N}, ${SCHEME}
s = drop_in_pool(n, scheme); p = s.params(); st = [s.eta, s.v1, s.v2]
def ref():
    st[0], st[1], st[2], _ = W.step_numpy(p, s.g, *st)
runs = {"numpy (step_numpy)": ref}
if scheme == 0:
    runs["numpy (fast, the benchmark's)"] = SlidesNumpy(s).step
k = max(1, int(2e6 // (n * n)))
res = {name: ([], []) for name in runs}
for fn in runs.values(): fn()
for r in range(5):
    for name, fn in runs.items():
        t0, c0 = time.perf_counter(), time.process_time()
        for _ in range(k):
            fn()
        res[name][0].append((time.perf_counter() - t0) / k * 1e3); res[name][1].append((time.process_time() - c0) / k * 1e3)
med = lambda x: sorted(x)[len(x) // 2]
for name, (wall, cpu) in res.items():
    print(f"N={n} scheme={scheme} {name} wall min {min(wall):.2f} med {med(wall):.2f} ms/step | cpu min {min(cpu):.2f} med {med(cpu):.2f} ms/step")`;
  const r = spawnSync(join(ROOT, '.venv', 'bin', 'python'), ['-c', py], { cwd: ROOT, encoding: 'utf8' });
  process.stdout.write(r.stdout + r.stderr);
}
