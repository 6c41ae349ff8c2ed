// Argument checks shared by the primitive modules, and the colour type they take.

/** Colour as sRGB red, green, blue, alpha in [0, 1]. */
export type RGBA = [number, number, number, number];

/** Items in an array of `length` floats with `per` floats each; throws unless it divides. */
export function checkCount(what: string, length: number, per: number): number {
  if (length % per !== 0) throw new Error(`${what}: length ${length} is not a multiple of ${per}`);
  return length / per;
}

/** Throws unless `color` is one RGBA or a Float32Array of rgba for each of `count` items. */
export function checkColor(what: string, color: RGBA | Float32Array, count: number): void {
  if (color instanceof Float32Array) {
    if (color.length !== 4 * count)
      throw new Error(`${what}: ${color.length} colour floats for ${count} items (need 4 per item)`);
  } else if (color.length !== 4) {
    throw new Error(`${what}: a colour is [r, g, b, a]`);
  }
}

/** Throws unless `radius` is one number or a Float32Array of one radius for each of `count` items. */
export function checkRadius(what: string, radius: number | Float32Array, count: number): void {
  if (radius instanceof Float32Array && radius.length !== count) {
    throw new Error(`${what}: ${radius.length} radii for ${count} items`);
  }
}
