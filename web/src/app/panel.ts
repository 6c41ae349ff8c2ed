// The parameter panel, built with lil-gui from a demo's ParamSpec list. Each control shows
// the parameter's symbol, its unit and its range; log-scale sliders move the exponent and
// show the value in the label.
import GUI, { type Controller } from 'lil-gui';
import { tr } from './i18n';
import type { ParamSpec, ParamValue, ParamValues } from './types';

export class ParamPanel {
  private gui: GUI;
  private proxy: Record<string, number | boolean | string> = {};
  private controllers = new Map<string, Controller>();

  constructor(
    container: HTMLElement,
    private specs: ParamSpec[],
    private values: ParamValues,
    private onChange: (key: string, value: ParamValue) => void,
    title: string,
  ) {
    this.gui = new GUI({ container, title, autoPlace: false });
    const folders = new Map<string, GUI>();
    for (const s of specs) {
      let parent: GUI = this.gui;
      if (s.group) {
        const name = tr(s.group);
        let f = folders.get(name);
        if (!f) {
          f = this.gui.addFolder(name);
          folders.set(name, f);
        }
        if (s.closed) f.close();
        parent = f;
      }
      this.controllers.set(s.key, this.addControl(parent, s));
    }
  }

  private addControl(parent: GUI, s: ParamSpec): Controller {
    const v = this.values[s.key];
    let c: Controller;
    if (s.kind === 'bool') {
      this.proxy[s.key] = Boolean(v);
      c = parent.add(this.proxy, s.key);
    } else if (s.kind === 'enum') {
      this.proxy[s.key] = String(v);
      const opts: Record<string, string> = {};
      for (const o of s.options ?? []) opts[tr(o.label)] = o.value;
      c = parent.add(this.proxy, s.key, opts);
    } else if (s.log) {
      this.proxy[s.key] = Math.log10(Number(v));
      c = parent.add(this.proxy, s.key, Math.log10(s.min!), Math.log10(s.max!), 0.01);
    } else {
      this.proxy[s.key] = Number(v);
      c = parent.add(this.proxy, s.key, s.min, s.max, s.step ?? (s.kind === 'int' ? 1 : undefined));
    }
    c.onChange((raw: unknown) => {
      const value: ParamValue =
        s.kind === 'float' && s.log ? Number((10 ** Number(raw)).toPrecision(4)) : (raw as ParamValue);
      this.onChange(s.key, value);
      this.label(s, c);
    });
    c.domElement.dataset.param = s.key;
    // a log slider's number box would show the exponent: the label shows the value instead
    if (s.log) c.domElement.classList.add('log-slider');
    this.label(s, c);
    return c;
  }

  private label(s: ParamSpec, c: Controller): void {
    const unit = s.unit ? ` [${s.unit}]` : '';
    const cur = s.log ? ` = ${Number(this.values[s.key]).toPrecision(3)}` : '';
    c.name(`${tr(s.label)}${unit}${cur}`);
    const nameEl = (c as unknown as { $name: HTMLElement }).$name;
    if (s.kind === 'float' || s.kind === 'int') {
      const r = document.createElement('small');
      r.className = 'range';
      r.textContent = ` ${fmt(s.min)}…${fmt(s.max)}${s.log ? ' (log)' : ''}`;
      nameEl.appendChild(r);
    }
    const help = s.help ? tr(s.help) : '';
    c.domElement.title = `${s.key}${unit}${
      s.min !== undefined ? `, range ${fmt(s.min)} … ${fmt(s.max)}` : ''
    }${help ? ' — ' + help : ''}`;
  }

  /** Reflect values set elsewhere (URL, API, reset) without firing onChange. */
  sync(): void {
    for (const s of this.specs) {
      const c = this.controllers.get(s.key);
      if (!c) continue;
      const v = this.values[s.key];
      this.proxy[s.key] = s.log ? Math.log10(Number(v)) : (v as number | boolean | string);
      c.updateDisplay();
      this.label(s, c);
    }
  }

  destroy(): void {
    this.gui.destroy();
  }
}

function fmt(x: number | undefined): string {
  if (x === undefined) return '';
  if (Math.abs(x) >= 1e4 || (Math.abs(x) < 1e-2 && x !== 0)) return x.toExponential(0);
  return String(Number(x.toPrecision(4)));
}
