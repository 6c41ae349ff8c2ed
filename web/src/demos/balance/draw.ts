// Drawing: the ragdoll's capsules, the sole corners, the centre of mass with its ground
// projection, and on the ground the support polygon, the centre of pressure, the capture point
// and the push; plus the top view (a 2D canvas under the plots) of the same indicators.
import type { DemoContext } from '../../app/types';
import type { BalanceLabJs, BalanceReadout } from '../../pkg/pantin_core.js';

type RGBA = [number, number, number, number];
export const COLORS = {
  body: [0.93, 0.62, 0.3, 1] as RGBA,
  foot: [0.55, 0.75, 0.95, 1] as RGBA,
  com: [1, 1, 1, 1] as RGBA,
  polygon: [0.45, 0.95, 0.55, 1] as RGBA,
  cop: [1, 0.6, 0.2, 1] as RGBA,
  capture: [0.35, 0.8, 1, 1] as RGBA,
  push: [1, 0.35, 0.35, 1] as RGBA,
};
export const CSS = {
  com: '#ffffff',
  polygon: '#73f28c',
  cop: '#ff9933',
  capture: '#59ccff',
  sole: '#8899aa',
};
/** A push is drawn this long per newton (m/N). */
const PUSH_SCALE = 0.004;
/** Lines on the ground are drawn this high (m) above it. */
const LIFT = 0.004;

/** A ground-plane cross of half size s at (x, z). */
function cross(out: number[], x: number, z: number, s: number) {
  out.push(x - s, LIFT, z, x + s, LIFT, z, x, LIFT, z - s, x, LIFT, z + s);
}

export function drawScene(ctx: DemoContext, lab: BalanceLabJs, r: BalanceReadout, push: number[] | null) {
  const rd = ctx.renderer;
  rd.ground({ size: 40, gridStep: 0.25 });
  const caps = lab.capsules();
  const n = caps.length / 7;
  const a = new Float32Array(3 * n);
  const b = new Float32Array(3 * n);
  const rad = new Float32Array(n);
  for (let k = 0; k < n; k++) {
    a.set([caps[7 * k]!, caps[7 * k + 1]!, caps[7 * k + 2]!], 3 * k);
    b.set([caps[7 * k + 3]!, caps[7 * k + 4]!, caps[7 * k + 5]!], 3 * k);
    rad[k] = caps[7 * k + 6]!;
  }
  rd.capsules(a, b, rad, COLORS.body);
  rd.spheres(new Float32Array(lab.soles()), 0.01, [0.9, 0.9, 0.9, 1]);
  const [cx, cy, cz] = r.com as unknown as [number, number, number];
  rd.spheres(new Float32Array([cx, cy, cz]), 0.03, COLORS.com);
  // the COM's vertical down to its projection
  rd.lines(new Float32Array([cx, cy, cz, cx, LIFT, cz]), COLORS.com);
  const poly = r.polygon;
  if (poly.length >= 4) {
    const pts: number[] = [];
    for (let i = 0; i <= poly.length / 2; i++) {
      const k = i % (poly.length / 2);
      pts.push(poly[2 * k]!, LIFT, poly[2 * k + 1]!);
    }
    rd.polyline(new Float32Array(pts), COLORS.polygon);
  }
  const marks: number[] = [];
  if (r.cop.length === 2) cross(marks, r.cop[0]!, r.cop[1]!, 0.03);
  rd.lines(new Float32Array(marks), COLORS.cop);
  const cp: number[] = [];
  cross(cp, r.capturePoint[0]!, r.capturePoint[1]!, 0.04);
  // from the projection to the capture point: where the COP must go
  cp.push(r.projection[0]!, LIFT, r.projection[1]!, r.capturePoint[0]!, LIFT, r.capturePoint[1]!);
  rd.lines(new Float32Array(cp), COLORS.capture);
  if (push) {
    const [px, py, pz, fx, fy, fz] = push as [number, number, number, number, number, number];
    rd.lines(
      new Float32Array([px - PUSH_SCALE * fx, py - PUSH_SCALE * fy, pz - PUSH_SCALE * fz, px, py, pz]),
      COLORS.push,
    );
  }
}

/** The top view: polygon, sole corners, COM projection, COP and capture point, ±0.5 m around
 * the polygon's centre (x forward up the canvas, z to the right). */
export function drawTopView(canvas: HTMLCanvasElement, lab: BalanceLabJs, r: BalanceReadout) {
  const g = canvas.getContext('2d');
  if (!g) return;
  const w = canvas.width;
  const h = canvas.height;
  g.fillStyle = '#1b1f27';
  g.fillRect(0, 0, w, h);
  const c = r.centre.length === 2 ? [r.centre[0]!, r.centre[1]!] : [r.projection[0]!, r.projection[1]!];
  const half = 0.5;
  const s = Math.min(w, h) / (2 * half);
  const px = (x: number, z: number): [number, number] => [w / 2 + (z - c[1]!) * s, h / 2 - (x - c[0]!) * s];
  g.strokeStyle = '#2c3340';
  g.lineWidth = 1;
  for (let k = -4; k <= 4; k++) {
    const o = (k * 0.1 * s) | 0;
    g.beginPath();
    g.moveTo(w / 2 + o, 0);
    g.lineTo(w / 2 + o, h);
    g.moveTo(0, h / 2 + o);
    g.lineTo(w, h / 2 + o);
    g.stroke();
  }
  const soles = lab.soles();
  g.fillStyle = CSS.sole;
  for (let k = 0; k < soles.length / 3; k++) {
    const [x, y] = px(soles[3 * k]!, soles[3 * k + 2]!);
    g.fillRect(x - 2, y - 2, 4, 4);
  }
  const poly = r.polygon;
  if (poly.length >= 4) {
    g.strokeStyle = CSS.polygon;
    g.fillStyle = 'rgba(115, 242, 140, 0.12)';
    g.lineWidth = 2;
    g.beginPath();
    for (let k = 0; k < poly.length / 2; k++) {
      const [x, y] = px(poly[2 * k]!, poly[2 * k + 1]!);
      if (k === 0) g.moveTo(x, y);
      else g.lineTo(x, y);
    }
    g.closePath();
    g.fill();
    g.stroke();
  }
  const dot = (x: number, z: number, color: string, rad: number) => {
    const [u, v] = px(x, z);
    g.fillStyle = color;
    g.beginPath();
    g.arc(u, v, rad, 0, 2 * Math.PI);
    g.fill();
  };
  if (r.cop.length === 2) dot(r.cop[0]!, r.cop[1]!, CSS.cop, 4);
  const [ux, uy] = px(r.projection[0]!, r.projection[1]!);
  const [vx, vy] = px(r.capturePoint[0]!, r.capturePoint[1]!);
  g.strokeStyle = CSS.capture;
  g.lineWidth = 1.5;
  g.beginPath();
  g.moveTo(ux, uy);
  g.lineTo(vx, vy);
  g.stroke();
  dot(r.capturePoint[0]!, r.capturePoint[1]!, CSS.capture, 5);
  dot(r.projection[0]!, r.projection[1]!, CSS.com, 5);
  g.fillStyle = '#8a94a6';
  g.font = '11px sans-serif';
  g.fillText('10 cm', 6, h - 6);
  g.fillText('x ↑', w - 24, 14);
}
