// Pointer input on the canvas shared by the demos: dragging something picked with the left
// button (the orbit camera holds still meanwhile) and clicking (a press and release that did
// not move). Each returns a function that removes its listeners.

/** What a drag does; `start` decides whether a press begins one. */
export interface DragHandlers {
  /** A left-button press: true when it picked something to drag (modifiers are the demo's to check). */
  start(e: PointerEvent): boolean;
  /** The pointer moved during the drag. */
  move(e: PointerEvent): void;
  /** The drag ended (button released or pointer cancelled). */
  end(): void;
  /** Capture the pointer during the drag, so it goes on outside the canvas (default true). */
  capture?: boolean;
}

/** Drags on `canvas`: while one lasts, `camera.enabled` is false. */
export function pointerDrag(canvas: HTMLCanvasElement, camera: { enabled: boolean }, h: DragHandlers): () => void {
  let dragging = false;
  const onDown = (e: PointerEvent) => {
    if (e.button !== 0 || !h.start(e)) return;
    dragging = true;
    camera.enabled = false;
    if (h.capture ?? true) canvas.setPointerCapture(e.pointerId);
  };
  const onMove = (e: PointerEvent) => {
    if (dragging) h.move(e);
  };
  const onUp = () => {
    if (!dragging) return;
    dragging = false;
    h.end();
    camera.enabled = true;
  };
  canvas.addEventListener('pointerdown', onDown);
  canvas.addEventListener('pointermove', onMove);
  canvas.addEventListener('pointerup', onUp);
  canvas.addEventListener('pointercancel', onUp);
  return () => {
    canvas.removeEventListener('pointerdown', onDown);
    canvas.removeEventListener('pointermove', onMove);
    canvas.removeEventListener('pointerup', onUp);
    canvas.removeEventListener('pointercancel', onUp);
  };
}

/** Clicks on `canvas`: a left press that `accept` takes and a release within `slop` px of it. */
export function pointerClick(
  canvas: HTMLCanvasElement,
  accept: (e: PointerEvent) => boolean,
  click: (e: PointerEvent) => void,
  slop = 5,
): () => void {
  let down: { x: number; y: number } | null = null;
  const onDown = (e: PointerEvent) => {
    if (e.button === 0 && accept(e)) down = { x: e.clientX, y: e.clientY };
  };
  const onUp = (e: PointerEvent) => {
    if (down && Math.hypot(e.clientX - down.x, e.clientY - down.y) < slop) click(e);
    down = null;
  };
  canvas.addEventListener('pointerdown', onDown);
  canvas.addEventListener('pointerup', onUp);
  return () => {
    canvas.removeEventListener('pointerdown', onDown);
    canvas.removeEventListener('pointerup', onUp);
  };
}
