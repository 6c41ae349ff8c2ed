// Plain-JavaScript XPBD cloth: the baseline a JS demo would use, written straightforwardly
// with flat typed arrays (Float32Array positions, Uint32Array links), the same grid, links and
// step as the Rust core's XPBD (gravity, air drag, prediction, ground contacts, Gauss–Seidel
// sweeps with compliance in the core's link order, velocity update). Not bit-identical to the
// core (Math.sqrt in f64).

/** An n×n cloth, the core's default parameters: size 1 m, height 1.2 m, two corners (or the top edge) pinned. */
export function makeCloth(
  n,
  {
    pin = 'corners',
    iterations = 10,
    substeps = 1,
    dt = 0.001,
    compliance = 1e-6,
    bending = 0.1,
    mass = 1,
    g = 9.81,
    air = 0.2,
    friction = 0.3,
  } = {},
) {
  const N = n * n;
  const s = 1 / (n - 1);
  const x = new Float32Array(3 * N);
  const v = new Float32Array(3 * N);
  const p = new Float32Array(3 * N);
  const w = new Float32Array(N).fill(N / mass);
  w[0] = 0;
  w[n - 1] = 0;
  if (pin === 'top_edge') for (let c = 0; c < n; c++) w[c] = 0;
  for (let r = 0; r < n; r++)
    for (let c = 0; c < n; c++) {
      const i = r * n + c;
      x[3 * i] = (c - (n - 1) / 2) * s;
      x[3 * i + 1] = 1.2;
      x[3 * i + 2] = (r - (n - 1) / 2) * s;
    }
  const li = [];
  const lj = [];
  const rest = [];
  const bend = [];
  const add = (a, b, l, isBend) => (li.push(a), lj.push(b), rest.push(l), bend.push(isBend ? 1 : 0));
  // the core's link order (core-rs/src/cloth/mesh.rs): twelve colours, no two links of a colour
  // sharing a particle; structural rows by the parity of c, columns by the parity of r, both
  // shear diagonals by the parity of r, bending rows by c mod 4, bending columns by r mod 4
  for (const q of [0, 1])
    for (let r = 0; r < n; r++) for (let c = q; c < n - 1; c += 2) add(r * n + c, r * n + c + 1, s, false);
  for (const q of [0, 1])
    for (let r = q; r < n - 1; r += 2) for (let c = 0; c < n; c++) add(r * n + c, (r + 1) * n + c, s, false);
  for (const q of [0, 1])
    for (let r = q; r < n - 1; r += 2)
      for (let c = 0; c < n - 1; c++) add(r * n + c, (r + 1) * n + c + 1, s * Math.SQRT2, false);
  for (const q of [0, 1])
    for (let r = q; r < n - 1; r += 2)
      for (let c = 0; c < n - 1; c++) add(r * n + c + 1, (r + 1) * n + c, s * Math.SQRT2, false);
  for (const q of [0, 2])
    for (let r = 0; r < n; r++)
      for (let c = 0; c < n - 2; c++)
        if ((c & 3) === q || (c & 3) === q + 1) add(r * n + c, r * n + c + 2, 2 * s, true);
  for (const q of [0, 2])
    for (let r = 0; r < n - 2; r++)
      if ((r & 3) === q || (r & 3) === q + 1) for (let c = 0; c < n; c++) add(r * n + c, (r + 2) * n + c, 2 * s, true);
  const I = Uint32Array.from(li);
  const J = Uint32Array.from(lj);
  const L0 = Float32Array.from(rest);
  const B = Uint8Array.from(bend);
  const lambda = new Float32Array(I.length);
  const M = I.length;

  function step() {
    const h = dt / substeps;
    const at = compliance / (h * h);
    const atb = at / bending;
    for (let sub = 0; sub < substeps; sub++) {
      for (let i = 0; i < N; i++) {
        if (w[i] === 0) continue;
        // v += h (g − air v);  p = x + h v
        v[3 * i] += h * (-air * v[3 * i]);
        v[3 * i + 1] += h * (-g - air * v[3 * i + 1]);
        v[3 * i + 2] += h * (-air * v[3 * i + 2]);
      }
      for (let k = 0; k < 3 * N; k++) p[k] = x[k] + h * v[k];
      lambda.fill(0);
      for (let it = 0; it < iterations; it++) {
        for (let c = 0; c < M; c++) {
          const a = I[c];
          const b = J[c];
          const alpha = B[c] ? atb : at;
          const ws = w[a] + w[b] + alpha;
          if (ws === 0) continue;
          const dx = p[3 * a] - p[3 * b];
          const dy = p[3 * a + 1] - p[3 * b + 1];
          const dz = p[3 * a + 2] - p[3 * b + 2];
          const l = Math.sqrt(dx * dx + dy * dy + dz * dz);
          if (l === 0) continue;
          // Δλ = (−C − α̃ λ)/(w1 + w2 + α̃)
          const dl = (-(l - L0[c]) - alpha * lambda[c]) / ws;
          lambda[c] += dl;
          const sc = dl / l;
          p[3 * a] += w[a] * sc * dx;
          p[3 * a + 1] += w[a] * sc * dy;
          p[3 * a + 2] += w[a] * sc * dz;
          p[3 * b] -= w[b] * sc * dx;
          p[3 * b + 1] -= w[b] * sc * dy;
          p[3 * b + 2] -= w[b] * sc * dz;
        }
        for (let i = 0; i < N; i++) if (w[i] > 0 && p[3 * i + 1] < 0) p[3 * i + 1] = 0; // ground y ≥ 0
      }
      for (let i = 0; i < N; i++) {
        if (w[i] === 0) continue;
        for (let k = 3 * i; k < 3 * i + 3; k++) {
          v[k] = (p[k] - x[k]) / h;
          x[k] = p[k];
        }
        if (x[3 * i + 1] === 0) {
          v[3 * i] *= 1 - friction;
          v[3 * i + 2] *= 1 - friction;
          if (v[3 * i + 1] < 0) v[3 * i + 1] = 0;
        }
      }
    }
  }
  return { step, x, v, links: M };
}
