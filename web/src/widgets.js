// Small SVG widgets: the target-heading dial and the foot-pressure (FSR) bars.
//
// Dial: seen from above with the robot facing up: 0° up (forward), +90° right (the robot's right),
//   ±180° down, as API headings (docs/architecture.md *Conventions*).
// FSR widget: both soles seen from above (robot facing up), one bar per sensor at its position in
//   the ankle frame (NAO docs, docs/viewer.md), bar length ∝ force, 0–FsrConfig.fullScale_N.

import { wrapDeg } from './frames.js';

const SVG = 'http://www.w3.org/2000/svg';

function el(name, attrs = {}, parent = null) {
  const e = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

export class HeadingDial {
  constructor(container, onChange) {
    this.onChange_ = onChange;
    this.value = 0;
    this.enabled = true;
    this.container_ = container;
    const svg = el('svg', { viewBox: '-60 -60 120 120' }, container);
    el('circle', { r: 52, fill: '#f8f9fa', stroke: '#adb5bd', 'stroke-width': 1.5 }, svg);
    for (let d = 0; d < 360; d += 30) {
      const a = (d * Math.PI) / 180;
      const r0 = d % 90 === 0 ? 42 : 46;
      el('line', { x1: r0 * Math.sin(a), y1: -r0 * Math.cos(a), x2: 52 * Math.sin(a), y2: -52 * Math.cos(a), stroke: '#adb5bd' }, svg);
    }
    const labels = [['0°', 0, -33], ['90°', 32, 4], ['−90°', -31, 4], ['180°', 0, 40]];
    for (const [t, x, y] of labels) {
      const tx = el('text', { x, y, 'text-anchor': 'middle', 'font-size': 9, fill: '#495057' }, svg);
      tx.textContent = t;
    }
    // Robot from above: a small foot-print pair, facing up.
    el('rect', { x: -9, y: -6, width: 6, height: 13, rx: 2, fill: '#ced4da' }, svg);
    el('rect', { x: 3, y: -6, width: 6, height: 13, rx: 2, fill: '#ced4da' }, svg);
    el('path', { d: 'M -4 -12 L 0 -18 L 4 -12 Z', fill: '#868e96' }, svg);
    this.needle_ = el('line', { x1: 0, y1: 0, x2: 0, y2: -44, stroke: '#2b8a3e', 'stroke-width': 4, 'stroke-linecap': 'round' }, svg);
    this.knob_ = el('circle', { cx: 0, cy: -44, r: 6, fill: '#2b8a3e' }, svg);
    this.svg_ = svg;
    const fromEvent = (ev) => {
      const r = svg.getBoundingClientRect();
      const x = ev.clientX - (r.left + r.width / 2);
      const y = ev.clientY - (r.top + r.height / 2);
      return Math.round(wrapDeg((Math.atan2(x, -y) * 180) / Math.PI) / 5) * 5;
    };
    let dragging = false;
    svg.addEventListener('pointerdown', (ev) => {
      if (!this.enabled) return;
      dragging = true;
      svg.setPointerCapture(ev.pointerId);
      this.set(fromEvent(ev));
    });
    svg.addEventListener('pointermove', (ev) => {
      if (dragging) this.set(fromEvent(ev), false);
    });
    svg.addEventListener('pointerup', (ev) => {
      if (!dragging) return;
      dragging = false;
      this.set(fromEvent(ev));
    });
    container.addEventListener('keydown', (ev) => {
      if (!this.enabled) return;
      if (ev.key === 'ArrowRight' || ev.key === 'ArrowUp') this.set(wrapDeg(this.value + 5));
      else if (ev.key === 'ArrowLeft' || ev.key === 'ArrowDown') this.set(wrapDeg(this.value - 5));
      else return;
      ev.preventDefault();
    });
    this.draw_();
  }

  // Sets the dial; notify=false only moves the needle (while dragging).
  set(value_deg, notify = true) {
    this.value = wrapDeg(value_deg);
    this.draw_();
    if (notify && this.onChange_) this.onChange_(this.value);
  }

  setEnabled(enabled) {
    this.enabled = enabled;
    this.container_.classList.toggle('disabled', !enabled);
  }

  draw_() {
    const a = (this.value * Math.PI) / 180;
    const x = 44 * Math.sin(a), y = -44 * Math.cos(a);
    this.needle_.setAttribute('x2', x);
    this.needle_.setAttribute('y2', y);
    this.knob_.setAttribute('cx', x);
    this.knob_.setAttribute('cy', y);
    this.container_.setAttribute('aria-valuenow', String(this.value));
  }
}

export const FsrConfig = {
  fullScale_N: 25,  // NAO FSR working range 0–25 N (Aldebaran FSR docs)
  // Sensor positions in the ankle frame (x forward, y left), metres (Aldebaran FSR page, models/nao/SOURCES.md *Sensors*).
  positions_m: {
    LFsrFL: [0.07025, 0.0299], LFsrFR: [0.07025, -0.0231], LFsrRL: [-0.03025, 0.0299], LFsrRR: [-0.02965, -0.0191],
    RFsrFL: [0.07025, 0.0231], RFsrFR: [0.07025, -0.0299], RFsrRL: [-0.03025, 0.0191], RFsrRR: [-0.02965, -0.0299],
  },
  footSeparation_m: 0.10,
};

export class FsrWidget {
  constructor(container, config = FsrConfig) {
    this.config_ = { ...FsrConfig, ...config };
    const scale = 600;  // px per metre
    const w = 170, h = 128;
    const svg = el('svg', { width: w, height: h, viewBox: `0 0 ${w} ${h}` }, container);
    const title = el('text', { x: 4, y: 11, 'font-size': 10, fill: '#495057' }, svg);
    title.textContent = `Foot pressure (N), full bar ${this.config_.fullScale_N} N`;
    this.bars_ = {};
    this.labels_ = {};
    this.totals_ = {};
    const cx = { L: w / 2 - 38, R: w / 2 + 38 };
    const cy = h / 2 + 14;
    for (const side of ['L', 'R']) {
      // Sole outline (robot facing up): x forward → up, y left → left.
      const gx = cx[side], gy = cy;
      el('rect', { x: gx - 0.045 * scale * 0.8, y: gy - 0.10 * scale * 0.8, width: 0.09 * scale * 0.8, height: 0.16 * scale * 0.8, rx: 12, fill: '#f1f3f5', stroke: '#adb5bd' }, svg);
      const lbl = el('text', { x: gx, y: h - 3, 'text-anchor': 'middle', 'font-size': 10, fill: '#495057' }, svg);
      lbl.textContent = side === 'L' ? 'left foot' : 'right foot';
      this.totals_[side] = lbl;
      for (const [name, p] of Object.entries(this.config_.positions_m)) {
        if (name[0] !== side) continue;
        const px = gx - p[1] * scale * 0.8;
        const py = gy - (p[0] - 0.02) * scale * 0.8;
        el('rect', { x: px - 5, y: py - 24, width: 10, height: 24, fill: '#fff', stroke: '#ced4da' }, svg);
        this.bars_[name] = el('rect', { x: px - 5, y: py, width: 10, height: 0, fill: '#1c7ed6' }, svg);
        this.bars_[name].dataset.base = String(py);
        this.labels_[name] = el('text', { x: px, y: py + 10, 'text-anchor': 'middle', 'font-size': 8, fill: '#495057' }, svg);
      }
    }
  }

  update(fsr_N) {
    const totals = { L: 0, R: 0 };
    for (const [name, bar] of Object.entries(this.bars_)) {
      const f = Number.isFinite(fsr_N?.[name]) ? fsr_N[name] : null;
      const frac = f === null ? 0 : Math.max(0, Math.min(1, f / this.config_.fullScale_N));
      const base = Number(bar.dataset.base);
      bar.setAttribute('y', base - 24 * frac);
      bar.setAttribute('height', 24 * frac);
      bar.setAttribute('fill', f !== null && f > this.config_.fullScale_N ? '#e03131' : '#1c7ed6');
      this.labels_[name].textContent = f === null ? '—' : f.toFixed(1);
      if (f !== null) totals[name[0]] += f;
    }
    this.totals_.L.textContent = `left ${totals.L.toFixed(1)} N`;
    this.totals_.R.textContent = `right ${totals.R.toFixed(1)} N`;
  }
}
