// uPlot plots: the CoM ground track seen from above (the paper's Figs. 9–13) of recent trials,
// one colour per strategy; lean angle and CoM height against time (live or a replayed trial).
//
// Reads: trial results (com_track [[t, x, y, z], ...], support_action_used, inertia_shaping),
//   live snapshots (time_s, lean_deg, com).
// Writes: two uPlot charts into the given containers.
// Parameters: PlotConfig below.

import uPlot from 'uplot';
import { fmt } from './frames.js';

export const PlotConfig = {
  liveWindow_s: 12,
  liveMaxSamples: 3000,
  redrawPeriod_ms: 100,
  maxTrialsShown: 8,
  minTrackSpan_m: 0.3,
};

// One colour per strategy (support action + inertia shaping).
const kStrategyColors = {
  none: '#495057',
  auto: '#1971c2',
  lift_left: '#2b8a3e',
  lift_right: '#e8590c',
  step_left: '#7048e8',
  step_right: '#c2255c',
};
const kShapingColors = ['#0b7285', '#5c940d', '#d6336c', '#f59f00', '#3b5bdb', '#862e9c'];

export function strategyKey(trial) {
  const a = trial.support_action_used ?? trial.support_action ?? 'none';
  return trial.inertia_shaping ? `${a} + inertia shaping` : a;
}

export function strategyColor(key) {
  if (kStrategyColors[key]) return kStrategyColors[key];
  const base = key.replace(' + inertia shaping', '');
  const names = Object.keys(kStrategyColors);
  const i = Math.max(0, names.indexOf(base));
  return kShapingColors[i % kShapingColors.length];
}

const kAxisStyle = { font: '11px system-ui, sans-serif', labelFont: '11px system-ui, sans-serif', labelSize: 16, labelGap: 0 };

// Draws a series' points in data order (uPlot's builders assume sorted x).
function orderedLinePath(u, seriesIdx) {
  const d = u.data[seriesIdx];
  const s = u.series[seriesIdx];
  const xs = d[0];
  const ys = d[1];
  const path = new Path2D();
  let started = false;
  for (let i = 0; i < xs.length; i++) {
    if (xs[i] === null || ys[i] === null) {
      started = false;
      continue;
    }
    const X = u.valToPos(xs[i], s.facets[0].scale, true);
    const Y = u.valToPos(ys[i], s.facets[1].scale, true);
    if (started) path.lineTo(X, Y);
    else path.moveTo(X, Y);
    started = true;
  }
  return { stroke: path, fill: null, clip: null, flags: 0 };
}

// Plot area size that fits the container together with uPlot's title and legend.
function sizeOf(el, minH, plot = null) {
  let extra_px = 0;
  if (plot) {
    extra_px += plot.root.querySelector('.u-title')?.offsetHeight ?? 0;
    extra_px += plot.root.querySelector('.u-legend')?.offsetHeight ?? 0;
  } else {
    extra_px = 48;  // before the first layout: title + one legend row
  }
  return { width: Math.max(200, el.clientWidth - 4), height: Math.max(minH, el.clientHeight - extra_px - 4) };
}

// Top view of CoM ground tracks. Plot axes: horizontal = world y, LEFT to the left (so the plotted
// value is −y and the tick labels show y), vertical = world x forward up.
export class TrackPlot {
  constructor(container, config = PlotConfig) {
    this.config_ = { ...PlotConfig, ...config };
    this.container_ = container;
    this.trials_ = [];
    this.live_ = { xs: [], ys: [] };
    this.bounds_ = { ux: [-0.15, 0.15], uy: [-0.15, 0.15] };
    this.plot_ = null;
    this.build_();
    new ResizeObserver(() => this.resize_()).observe(container);
  }

  build_() {
    if (this.plot_) this.plot_.destroy();
    const series = [{}];
    const data = [null];
    const facets = () => [{ scale: 'u', auto: false }, { scale: 'v', auto: false }];
    for (const t of this.trials_) {
      series.push({ label: t.label, stroke: t.color, width: 2, facets: facets(), paths: orderedLinePath, points: { show: false } });
      data.push([t.us, t.vs]);
    }
    series.push({ label: 'live', stroke: '#adb5bd', width: 1.5, dash: [4, 3], facets: facets(), paths: orderedLinePath, points: { show: false } });
    data.push([this.live_.xs, this.live_.ys]);
    const range = (axis) => (u) => this.range_(u, axis);
    const opts = {
      mode: 2,
      ...sizeOf(this.container_, 120),
      title: 'CoM ground track (top view)',
      legend: { live: false },
      cursor: { show: false },
      scales: { u: { time: false, range: range('u') }, v: { time: false, range: range('v') } },
      axes: [
        { scale: 'u', label: '← left    y (m)    right →', values: (u, ticks) => ticks.map((v) => (-v).toFixed(2)), ...kAxisStyle, size: 28 },
        { scale: 'v', label: 'x forward (m)', ...kAxisStyle, size: 40 },
      ],
      series,
    };
    this.plot_ = new uPlot(opts, data, this.container_);
    requestAnimationFrame(() => this.resize_());  // the legend's height is known after layout
  }

  // Equal metres per pixel on both axes, around all tracks.
  range_(u, axis) {
    const b = this.bounds_;
    const w = Math.max(1, u.bbox?.width || this.container_.clientWidth);
    const h = Math.max(1, u.bbox?.height || this.container_.clientHeight);
    const cu = (b.ux[0] + b.ux[1]) / 2;
    const cv = (b.uy[0] + b.uy[1]) / 2;
    const mpp = Math.max((b.ux[1] - b.ux[0]) / w, (b.uy[1] - b.uy[0]) / h) * 1.1;
    return axis === 'u' ? [cu - (mpp * w) / 2, cu + (mpp * w) / 2] : [cv - (mpp * h) / 2, cv + (mpp * h) / 2];
  }

  updateBounds_() {
    let umin = Infinity, umax = -Infinity, vmin = Infinity, vmax = -Infinity;
    const add = (us, vs) => {
      for (let i = 0; i < us.length; i++) {
        if (us[i] < umin) umin = us[i];
        if (us[i] > umax) umax = us[i];
        if (vs[i] < vmin) vmin = vs[i];
        if (vs[i] > vmax) vmax = vs[i];
      }
    };
    for (const t of this.trials_) add(t.us, t.vs);
    add(this.live_.xs, this.live_.ys);
    if (!Number.isFinite(umin)) {
      umin = -0.1; umax = 0.1; vmin = -0.1; vmax = 0.1;
    }
    const m = this.config_.minTrackSpan_m / 2;
    const cu = (umin + umax) / 2, cv = (vmin + vmax) / 2;
    this.bounds_ = {
      ux: [Math.min(umin, cu - m), Math.max(umax, cu + m)],
      uy: [Math.min(vmin, cv - m), Math.max(vmax, cv + m)],
    };
  }

  // trials: full trial results (most recent first); shows the first maxTrialsShown with a track.
  setTrials(trials) {
    this.trials_ = trials
      .filter((t) => Array.isArray(t.com_track) && t.com_track.length > 1)
      .slice(0, this.config_.maxTrialsShown)
      .map((t) => {
        const key = strategyKey(t);
        const heading = Number.isFinite(t.fall_heading_deg) ? ` → ${fmt(t.fall_heading_deg, 0)}°` : '';
        return {
          label: `#${t.id} ${key}${heading}`,
          color: strategyColor(key),
          us: t.com_track.map((r) => -r[2]),
          vs: t.com_track.map((r) => r[1]),
        };
      });
    this.updateBounds_();
    this.build_();
  }

  // Live CoM ground point; cleared by clearLive().
  addLive(com) {
    if (!com) return;
    const xs = this.live_.xs, ys = this.live_.ys;
    const n = xs.length;
    if (n && Math.hypot(xs[n - 1] + com[1], ys[n - 1] - com[0]) < 0.002) return;
    xs.push(-com[1]);
    ys.push(com[0]);
    if (xs.length > this.config_.liveMaxSamples) {
      xs.splice(0, xs.length - this.config_.liveMaxSamples);
      ys.splice(0, ys.length - this.config_.liveMaxSamples);
    }
    this.dirty_ = true;
  }

  clearLive() {
    this.live_.xs.length = 0;
    this.live_.ys.length = 0;
    this.dirty_ = true;
  }

  // Redraws the live series if it changed (call at a low rate).
  flush() {
    if (!this.dirty_ || !this.plot_) return;
    this.dirty_ = false;
    this.updateBounds_();
    const data = [null, ...this.trials_.map((t) => [t.us, t.vs]), [this.live_.xs, this.live_.ys]];
    this.plot_.setData(data);
  }

  resize_() {
    if (this.plot_) this.plot_.setSize(sizeOf(this.container_, 120, this.plot_));
  }
}

// Lean angle (°, left axis) and CoM height (m, right axis) against time (s).
export class TimePlot {
  constructor(container, config = PlotConfig) {
    this.config_ = { ...PlotConfig, ...config };
    this.container_ = container;
    this.t_ = [];
    this.lean_ = [];
    this.height_ = [];
    this.cursor_s = null;
    this.mode = 'live';
    this.dirty_ = false;
    const opts = {
      ...sizeOf(container, 100),
      title: 'Lean angle and CoM height',
      scales: { x: { time: false }, deg: { auto: true }, m: { auto: true } },
      axes: [
        { label: 'time (s)', ...kAxisStyle, size: 28 },
        { scale: 'deg', label: 'lean (°)', ...kAxisStyle, size: 40 },
        { scale: 'm', label: 'CoM height (m)', side: 1, ...kAxisStyle, size: 44, grid: { show: false } },
      ],
      series: [
        { label: 't (s)', value: (u, v) => (v === null ? '—' : v.toFixed(2)) },
        { label: 'lean (°)', scale: 'deg', stroke: '#d9480f', width: 2, value: (u, v) => (v === null ? '—' : v.toFixed(1)) },
        { label: 'CoM height (m)', scale: 'm', stroke: '#1971c2', width: 2, value: (u, v) => (v === null ? '—' : v.toFixed(3)) },
      ],
      hooks: { draw: [(u) => this.drawCursor_(u)] },
    };
    this.plot_ = new uPlot(opts, [[], [], []], container);
    const fit = () => this.plot_.setSize(sizeOf(container, 100, this.plot_));
    requestAnimationFrame(fit);
    new ResizeObserver(fit).observe(container);
  }

  drawCursor_(u) {
    if (this.cursor_s === null) return;
    const x = u.valToPos(this.cursor_s, 'x', true);
    const ctx = u.ctx;
    ctx.save();
    ctx.strokeStyle = '#5f3dc4';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(x, u.bbox.top);
    ctx.lineTo(x, u.bbox.top + u.bbox.height);
    ctx.stroke();
    ctx.restore();
  }

  addLive(s) {
    if (this.mode !== 'live' || !Number.isFinite(s.time_s)) return;
    const n = this.t_.length;
    if (n && s.time_s < this.t_[n - 1]) this.clear();  // reset: time went back
    if (n && s.time_s === this.t_[n - 1]) return;       // paused
    this.t_.push(s.time_s);
    this.lean_.push(Number.isFinite(s.lean_deg) ? s.lean_deg : null);
    this.height_.push(Array.isArray(s.com) ? s.com[2] : null);
    const t0 = s.time_s - this.config_.liveWindow_s;
    let cut = 0;
    while (cut < this.t_.length && this.t_[cut] < t0) cut++;
    if (cut > 0 || this.t_.length > this.config_.liveMaxSamples) {
      cut = Math.max(cut, this.t_.length - this.config_.liveMaxSamples);
      this.t_.splice(0, cut);
      this.lean_.splice(0, cut);
      this.height_.splice(0, cut);
    }
    this.dirty_ = true;
  }

  clear() {
    this.t_ = [];
    this.lean_ = [];
    this.height_ = [];
    this.dirty_ = true;
  }

  // Shows one trial (replay) or, with null, returns to the live stream.
  showTrial(trial) {
    this.clear();
    if (!trial) {
      this.mode = 'live';
      this.cursor_s = null;
      return;
    }
    this.mode = 'replay';
    const track = trial.com_track ?? [];
    const leanByT = new Map();
    for (const k of trial.track ?? []) if (Number.isFinite(k.t) && Number.isFinite(k.lean_deg)) leanByT.set(k.t, k.lean_deg);
    const hasLean = leanByT.size > 0;
    for (const r of track) {
      this.t_.push(r[0]);
      this.height_.push(r[3]);
      this.lean_.push(hasLean ? (leanByT.get(r[0]) ?? null) : null);
    }
    if (hasLean && this.lean_.every((v) => v === null)) {
      // Samples on different times: plot lean on its own times merged in order.
      const merged = [...track.map((r) => [r[0], null, r[3]]), ...[...leanByT].map(([t, l]) => [t, l, null])];
      merged.sort((a, b) => a[0] - b[0]);
      this.t_ = merged.map((m) => m[0]);
      this.lean_ = merged.map((m) => m[1]);
      this.height_ = merged.map((m) => m[2]);
    }
    this.dirty_ = true;
    this.flush();
  }

  setCursor(t_s) {
    this.cursor_s = t_s;
    this.plot_.redraw(false, false);
  }

  flush() {
    if (!this.dirty_) return;
    this.dirty_ = false;
    this.plot_.setData([this.t_, this.lean_, this.height_]);
  }
}
