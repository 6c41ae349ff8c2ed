// Axis ranges for the uPlot plots, in their own module (no imports) so that a test can run them
// against uPlot's tick splitters in a bare page. Each function is self-contained: the test sends
// its source text to the page.

/**
 * Log axes: a positive range whose ends are exact powers of ten, from 1e-20 to 1e20. uPlot's log
 * splitter starts at the range minimum and steps by the power of ten below it; from an
 * unaligned minimum near the top of a decade (0.00096 up to 0.12, say) its rounding collapses
 * the next tick to 0 and it pushes ticks until the array overflows ("RangeError: Invalid array
 * length"). uPlot's own default range snaps to powers of ten; this one does too, and keeps to
 * the decades where that splitter's rounding holds in Chromium (every pair of powers from 1e-22
 * to 1e22 was checked; 1e-25 to 1e31 fails, for instance), and survives empty or non-positive data.
 */
export function logRange(_u: unknown, min: number | null, max: number | null): [number, number] {
  const lo = min != null && Number.isFinite(min) && min > 0 ? min : 1e-2;
  const hi = max != null && Number.isFinite(max) && max > lo ? max : lo;
  // exact powers of ten from their decimal text (10 ** -24 is not the double nearest 1e-24)
  const p10 = (e: number) => Number(`1e${e}`);
  let a = Math.floor(Math.log10(lo));
  if (p10(a) > lo) a--; // log10 may round up across a power
  if (p10(a + 1) <= lo) a++;
  let b = Math.ceil(Math.log10(hi));
  if (p10(b) < hi) b++;
  if (p10(b - 1) >= hi) b--;
  a = Math.max(-20, Math.min(19, a));
  b = Math.max(a + 1, Math.min(20, b));
  return [p10(a), p10(b)];
}

/** Linear axes: pad a little, and survive empty, constant or non-finite data. */
export function linRange(_u: unknown, min: number | null, max: number | null): [number, number] {
  if (min == null || max == null || !Number.isFinite(min) || !Number.isFinite(max)) return [-1, 1];
  // a (nearly) constant series: show at least ±1e-4 of its value (or ±1e-12 around 0)
  const minSpan = Math.max(1e-12, 2e-4 * Math.max(Math.abs(min), Math.abs(max)));
  if (max - min < minSpan) {
    const mid = (min + max) / 2;
    return [mid - minSpan / 2, mid + minSpan / 2];
  }
  const pad = 0.05 * (max - min);
  return [min - pad, max + pad];
}
