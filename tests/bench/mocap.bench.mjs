// BVH parse throughput (MB/s, 1 MB = 1e6 bytes): the Rust core natively and in WASM
// (Chromium), against the pure-Python `bvh` package (PyPI bvh==0.3, pinned in
// validation/requirements.txt) parsing the same file and converting its frames to floats.
// Target (issue 5): parsing at least 50 MB/s natively.
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';

export const name = 'mocap';
export const description = 'BVH parse throughput (MB/s): native core, WASM in Chromium, Python bvh==0.3 peer';

const FILES = ['bvhtools_test3_blender_style.bvh', 'cmu_01_01_forward_jumps.bvh'];

const PEER = `
import sys, time, bvh
text = open(sys.argv[1], encoding="utf-8").read()
secs = float(sys.argv[2])
n, t0 = 0, time.perf_counter()
while True:
    m = bvh.Bvh(text)
    frames = [[float(v) for v in f] for f in m.frames]
    n += 1
    if time.perf_counter() - t0 >= secs:
        break
dt = time.perf_counter() - t0
print(len(text.encode()) * n / dt / 1e6, len(frames))
`;

export async function run(ctx) {
  const corpus = join(process.env.PANTIN_SHARED ?? join(ctx.root, '..', 'shared'), 'data', 'mocap');
  const py = join(ctx.root, '.venv', 'bin', 'python');
  await ctx.page.goto(`${ctx.base}?demo=mocap`);
  await ctx.page.waitForFunction(() => typeof window.pantin !== 'undefined');
  await ctx.page.evaluate(async () => {
    await window.pantin.ready();
    await window.pantin.open('mocap', {});
    window.pantin.pause();
    window.pantin.rendering(false); // no frames while timing: a CPU WebGPU shares the cores with them
  });
  const rows = [];
  for (const f of FILES) {
    const path = join(corpus, f);
    if (!existsSync(path)) throw new Error(`BVH corpus file ${path} not found (set PANTIN_SHARED)`);
    const mb = (readFileSync(path).length / 1e6).toFixed(1);
    const label = `${f.replace('.bvh', '').slice(0, 18)} ${mb} MB`;
    const native = ctx.native(['mocap', 'bench', path, '--seconds', String(ctx.seconds)]);
    const text = readFileSync(path, 'utf8');
    const web = await ctx.page.evaluate(([t, s]) => window.pantin.call('benchParse', t, s), [text, ctx.seconds]);
    const peer = spawnSync(py, ['-c', PEER, path, String(ctx.seconds)], { encoding: 'utf8' });
    if (peer.status !== 0) throw new Error(`python bvh peer failed: ${peer.stderr}`);
    const peerMBs = Number(peer.stdout.trim().split(/\s+/)[0]);
    rows.push(
      { case: label, runner: 'native (release)', value: native.mb_per_s, unit: 'MB/s', ratio: 1, baseline: 'native' },
      {
        case: label,
        runner: 'WASM (Chromium)',
        value: web.mb_per_s,
        unit: 'MB/s',
        ratio: web.mb_per_s / native.mb_per_s,
        baseline: 'native',
      },
      {
        case: label,
        runner: 'Python bvh 0.3',
        value: peerMBs,
        unit: 'MB/s',
        ratio: native.mb_per_s / peerMBs,
        baseline: 'native ÷ Python',
      },
      {
        case: label,
        runner: 'native vs target',
        value: native.mb_per_s,
        unit: 'MB/s',
        ratio: native.mb_per_s / 50,
        baseline: '50 MB/s',
        target: 1,
      },
    );
  }
  return rows;
}
