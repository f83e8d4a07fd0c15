// uPlot plots: the CoM ground track seen from above (the paper's Figs. 9–13) of recent trials, with
// the scene's objects and the target direction; lean angle and CoM height against time (live or a
// replayed trial). Each trial has its own colour and, as a second cue, a line style per support
// action and its number at the end of its track; the legend below the plot scrolls; hovering
// shows the values under the pointer; the replayed trial is drawn bold, the others faded.
//
// Reads: trial results (com_track [[t, x, y, z], ...], support_action_used, inertia_shaping,
//   request), live snapshots (time_s, lean_deg, com), the scene's objects and target heading.
// Writes: two uPlot charts, the legend list and the two readouts given to the constructors.
// Parameters: PlotConfig below.

import uPlot from 'uplot';
import { fmt, directionFromHeadingDeg } from './frames.js';
import { strategyText } from './trial_fields.js';

export const PlotConfig = {
  liveWindow_s: 12,
  liveMaxSamples: 3000,
  maxTrialsShown: 8,
  minTrackSpan_m: 0.3,
  hoverRadius_px: 14,
  hoverTie_px: 2,
  targetRayLength_m: 0.35,
  minHeightSpan_m: 0.05,
  minLeanSpan_deg: 5,
};

// One colour per trial (by id, so it stays when the list moves), a line style per support action.
const kTrialColors = ['#1971c2', '#e8590c', '#2b8a3e', '#c2255c', '#7048e8', '#0b7285', '#a61e4d', '#5c940d', '#d9480f', '#364fc7'];
const kActionDash = {
  none: [],
  lift_left: [8, 4],
  lift_right: [8, 4],
  step_left: [2, 3],
  step_right: [2, 3],
  auto: [10, 3, 2, 3],
};

export function trialStyle(trial) {
  const id = Number.isFinite(trial.id) ? trial.id : 0;
  const action = trial.support_action_used ?? 'none';
  return {
    color: kTrialColors[((id % kTrialColors.length) + kTrialColors.length) % kTrialColors.length],
    dash: kActionDash[action] ?? [],
    width: trial.inertia_shaping ? 3 : 2,
  };
}

// A small inline SVG line in a trial's colour and dash (legend and table swatches).
export function styleSwatchSvg(style) {
  const dash = style.dash.length ? ` stroke-dasharray="${style.dash.map((d) => d * 0.6).join(' ')}"` : '';
  return `<svg class="line-swatch" width="22" height="8" aria-hidden="true"><line x1="1" y1="4" x2="21" y2="4" stroke="${style.color}" stroke-width="${style.width}"${dash}/></svg>`;
}

const kAxisStyle = { font: '11px system-ui, sans-serif', labelFont: '11px system-ui, sans-serif', labelSize: 16, labelGap: 0 };

// The track plot's horizontal axis label, and the shorter one for a plot too narrow for it (the
// label is centred under the plot area: at 1280 px wide the long one ran past the canvas edge).
const kTrackULabels = ['← robot\'s left    y (m)    robot\'s right →', '← left    y (m)    right →'];
let measureCtx = null;
function textWidth_px(text, font) {
  measureCtx ??= document.createElement('canvas').getContext('2d');
  measureCtx.font = font;
  return measureCtx.measureText(text).width;
}

// Tick labels with as many decimals as the tick spacing needs (never one label repeated).
export function tickLabels(ticks, scale = 1) {
  const step = ticks.length > 1 ? Math.abs(ticks[1] - ticks[0]) : 1;
  const digits = Math.max(0, Math.min(6, Math.ceil(-Math.log10(step) - 1e-9)));
  return ticks.map((v) => fmt(v * scale, digits));
}

// A range of at least minSpan around [lo, hi].
function paddedRange(lo, hi, minSpan) {
  if (!Number.isFinite(lo) || !Number.isFinite(hi)) return [0, minSpan];
  const c = (lo + hi) / 2;
  const half = Math.max(minSpan, (hi - lo) * 1.1) / 2;
  return [c - half, c + half];
}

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

function sizeOf(el, minH, plot = null) {
  const extra_px = plot ? (plot.root.querySelector('.u-title')?.offsetHeight ?? 0) : 20;
  return { width: Math.max(160, el.clientWidth - 4), height: Math.max(minH, el.clientHeight - extra_px - 4) };
}

// Fits a plot (canvas and title) into its container. The title wraps to the new width only once
// the plot has it: a second pass uses the wrapped title's height (narrowing 1920 → 1280 px wrapped
// the track plot's title to two lines and pushed its axis label out of the container).
function fitPlot(plot, el, minH) {
  for (let pass = 0; pass < 2; pass++) {
    const title_px = plot.root.querySelector('.u-title')?.offsetHeight ?? 0;
    plot.batch(() => plot.setSize(sizeOf(el, minH, plot)));  // committed now: the title has the new width
    if ((plot.root.querySelector('.u-title')?.offsetHeight ?? 0) === title_px) break;
  }
}

// Top view of CoM ground tracks. Plot axes: horizontal = world y, LEFT to the left (the plotted
// value is −y and the tick labels show y), vertical = world x forward up; equal scale.
export class TrackPlot {
  // elements: {legend, readout} (optional).
  constructor(container, elements = {}, config = PlotConfig) {
    this.config_ = { ...PlotConfig, ...config };
    this.container_ = container;
    this.legend_ = elements.legend ?? null;
    this.readout_ = elements.readout ?? null;
    this.trials_ = [];
    this.live_ = { xs: [], ys: [], t: null };
    this.objects_ = [];
    this.target_deg = null;
    this.highlight = null;  // id of the replayed trial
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
      const hi = this.highlight === null || this.highlight === t.id;
      const color = hi ? t.style.color : `${t.style.color}55`;
      series.push({ label: t.label, stroke: color, width: this.highlight === t.id ? t.style.width + 2 : t.style.width, dash: t.style.dash,
        facets: facets(), paths: orderedLinePath, points: { show: false } });
      data.push([t.us, t.vs]);
    }
    series.push({ label: 'live', stroke: '#868e96', width: 1.5, dash: [4, 3], facets: facets(), paths: orderedLinePath, points: { show: false } });
    data.push([this.live_.xs, this.live_.ys]);
    const range = (axis) => (u) => this.range_(u, axis);
    const opts = {
      mode: 2,
      ...sizeOf(this.container_, 120),
      title: 'CoM ground track (top view, m)',
      legend: { show: false },
      cursor: { show: false },
      scales: { u: { time: false, range: range('u') }, v: { time: false, range: range('v') } },
      axes: [
        { scale: 'u', label: kTrackULabels[0], values: (u, ticks) => tickLabels(ticks, -1), ...kAxisStyle, size: 28 },
        { scale: 'v', label: 'x forward (m)', values: (u, ticks) => tickLabels(ticks), ...kAxisStyle, size: 40 },
      ],
      series,
      hooks: { draw: [(u) => this.drawScene_(u)] },
    };
    this.plot_ = new uPlot(opts, data, this.container_);
    this.plot_.over.addEventListener('mousemove', (e) => this.hover_(e));
    this.plot_.over.addEventListener('mouseleave', () => this.setReadout_('hover a track'));
    this.renderLegend_();
    requestAnimationFrame(() => this.resize_());
  }

  renderLegend_() {
    if (!this.legend_) return;
    this.legend_.textContent = '';
    const add = (html, text, id, cls = '') => {
      const li = document.createElement('li');
      li.innerHTML = html;
      li.append(text);
      if (id !== undefined) li.dataset.id = String(id);
      if (cls) li.className = cls;
      this.legend_.appendChild(li);
    };
    for (const t of this.trials_) {
      add(styleSwatchSvg(t.style), t.label, t.id, this.highlight === t.id ? 'highlight' : (this.highlight !== null ? 'faded' : ''));
    }
    add(styleSwatchSvg({ color: '#868e96', dash: [4, 3], width: 1.5 }), 'live CoM');
    if (this.objects_.length) add('<span class="legend-object"></span>', 'objects (true size)');
    if (this.target_deg !== null) add(styleSwatchSvg({ color: '#2b8a3e', dash: [6, 3], width: 2 }), `target ${fmt(this.target_deg, 0)}°`);
  }

  // Objects (circles at true size) and the target ray from the robot's start.
  drawScene_(u) {
    const ctx = u.ctx;
    const px = (x, y) => [u.valToPos(-y, 'u', true), u.valToPos(x, 'v', true)];
    ctx.save();
    const mpp = (u.scales.u.max - u.scales.u.min) / Math.max(1, u.bbox.width);  // metres per canvas px
    for (const o of this.objects_) {
      const [X, Y] = px(o.x_m, o.y_m);
      ctx.beginPath();
      ctx.arc(X, Y, Math.max(2, o.radius_m / mpp), 0, 2 * Math.PI);
      ctx.fillStyle = o.hit ? 'rgba(224,49,49,.35)' : 'rgba(134,142,150,.3)';
      ctx.strokeStyle = o.hit ? '#e03131' : '#495057';
      ctx.lineWidth = 1.5;
      ctx.fill();
      ctx.stroke();
      ctx.fillStyle = '#343a40';
      ctx.font = `${Math.round(10 * devicePixelRatio)}px system-ui, sans-serif`;
      ctx.fillText(o.name, X + 4 + o.radius_m / mpp, Y);
    }
    if (this.target_deg !== null) {
      const start = this.start_();
      const [dx, dy] = directionFromHeadingDeg(this.target_deg);
      const L = this.config_.targetRayLength_m;
      const [X0, Y0] = px(start[0], start[1]);
      const [X1, Y1] = px(start[0] + dx * L, start[1] + dy * L);
      ctx.strokeStyle = '#2b8a3e';
      ctx.lineWidth = 2 * devicePixelRatio;
      ctx.setLineDash([6 * devicePixelRatio, 3 * devicePixelRatio]);
      ctx.beginPath();
      ctx.moveTo(X0, Y0);
      ctx.lineTo(X1, Y1);
      ctx.stroke();
      ctx.setLineDash([]);
      ctx.fillStyle = '#2b8a3e';
      ctx.font = `${Math.round(10 * devicePixelRatio)}px system-ui, sans-serif`;
      ctx.fillText(`target ${fmt(this.target_deg, 0)}°`, X1 + 3, Y1);
    }
    // Second cue: each trial's number at the end of its track.
    ctx.font = `bold ${Math.round(10 * devicePixelRatio)}px system-ui, sans-serif`;
    for (const t of this.trials_) {
      const n = t.us.length;
      if (!n) continue;
      const X = u.valToPos(t.us[n - 1], 'u', true), Y = u.valToPos(t.vs[n - 1], 'v', true);
      ctx.fillStyle = this.highlight === null || this.highlight === t.id ? t.style.color : `${t.style.color}77`;
      ctx.beginPath();
      ctx.arc(X, Y, 3 * devicePixelRatio, 0, 2 * Math.PI);
      ctx.fill();
      ctx.fillText(`#${t.id}`, X + 4, Y - 4);
    }
    ctx.restore();
  }

  start_() {
    const t = this.trials_.find((q) => q.id === this.highlight) ?? this.trials_[0];
    if (t && t.us.length) return [t.vs[0], -t.us[0]];
    if (this.live_.xs.length) return [this.live_.ys[0], -this.live_.xs[0]];
    return [0, 0];
  }

  hover_(e) {
    const u = this.plot_;
    const r = u.over.getBoundingClientRect();
    const mx = e.clientX - r.left, my = e.clientY - r.top;
    // Each track's point nearest the pointer; tracks that overlap there (within a pixel or two of
    // the nearest) are all named, the newest first: near-identical falls lie on one another.
    const near = [];
    const consider = (label, id, us, vs, ts) => {
      let best = null;
      for (let i = 0; i < us.length; i++) {
        const d = Math.hypot(u.valToPos(us[i], 'u') - mx, u.valToPos(vs[i], 'v') - my);
        if (d < this.config_.hoverRadius_px && (!best || d < best.d)) best = { d, label, id, x: vs[i], y: -us[i], t: ts ? ts[i] : null };
      }
      if (best) near.push(best);
    };
    for (const t of this.trials_) consider(`#${t.id}`, t.id, t.us, t.vs, t.ts);
    consider('live', -Infinity, this.live_.xs, this.live_.ys, null);
    if (!near.length) {
      const x = u.posToVal(my, 'v'), y = -u.posToVal(mx, 'u');
      this.setReadout_(`x ${fmt(x, 3)} m, y ${fmt(y, 3)} m`);
      return;
    }
    const dMin = Math.min(...near.map((q) => q.d));
    const shown = near.filter((q) => q.d <= dMin + this.config_.hoverTie_px).sort((a, b) => b.id - a.id);
    const best = shown[0];
    const also = shown.length > 1 ? ` (also ${shown.slice(1).map((q) => q.label).join(', ')})` : '';
    this.setReadout_(`${best.label}${best.t !== null ? ` t ${fmt(best.t, 2)} s` : ''}: x ${fmt(best.x, 3)} m, y ${fmt(best.y, 3)} m${also}`);
  }

  setReadout_(text) {
    if (this.readout_) this.readout_.textContent = text;
  }

  // Equal metres per pixel on both axes, around all tracks and objects.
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
    const addPoint = (u, v) => {
      if (u < umin) umin = u;
      if (u > umax) umax = u;
      if (v < vmin) vmin = v;
      if (v > vmax) vmax = v;
    };
    for (const t of this.trials_) for (let i = 0; i < t.us.length; i++) addPoint(t.us[i], t.vs[i]);
    for (let i = 0; i < this.live_.xs.length; i++) addPoint(this.live_.xs[i], this.live_.ys[i]);
    for (const o of this.objects_) {
      addPoint(-o.y_m - o.radius_m, o.x_m - o.radius_m);
      addPoint(-o.y_m + o.radius_m, o.x_m + o.radius_m);
    }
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
        const heading = Number.isFinite(t.fall_heading_deg) ? ` → ${fmt(t.fall_heading_deg, 0)}°` : '';
        return {
          id: t.id,
          label: `#${t.id} ${strategyText(t)}${heading}`,
          style: trialStyle(t),
          us: t.com_track.map((r) => -r[2]),
          vs: t.com_track.map((r) => r[1]),
          ts: t.com_track.map((r) => r[0]),
        };
      });
    this.updateBounds_();
    this.build_();
  }

  // The replayed trial (bold, the others faded), or null.
  setHighlight(id) {
    if (this.highlight === id) return;
    this.highlight = id;
    this.build_();
  }

  // The live scene: objects [{name, x_m, y_m, radius_m, hit}] and the target heading (or null).
  setScene(objects, target_deg) {
    const key = JSON.stringify([objects, target_deg]);
    if (key === this.sceneKey_) return;
    this.sceneKey_ = key;
    this.objects_ = objects;
    this.target_deg = Number.isFinite(target_deg) ? target_deg : null;
    this.updateBounds_();
    this.build_();
  }

  // Live CoM ground point at sim time time_s; a time going back (a reset) starts a new track.
  addLive(com, time_s) {
    if (!com) return;
    if (Number.isFinite(time_s) && this.live_.t !== null && time_s < this.live_.t) this.clearLive();
    if (Number.isFinite(time_s)) this.live_.t = time_s;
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

  get livePoints() {
    return this.live_.xs.length;
  }

  // Redraws the live series if it changed (call at a low rate).
  flush() {
    if (!this.dirty_ || !this.plot_) return;
    this.dirty_ = false;
    this.updateBounds_();
    const data = [null, ...this.trials_.map((t) => [t.us, t.vs]), [this.live_.xs, this.live_.ys]];
    this.plot_.setData(data);
  }

  // Plot-canvas CSS position of a world point (for the browser tests).
  screenOf(x_m, y_m) {
    const u = this.plot_;
    const r = u.over.getBoundingClientRect();
    return { x: r.left + u.valToPos(-y_m, 'u'), y: r.top + u.valToPos(x_m, 'v') };
  }

  // The horizontal axis label as drawn: its text and its extent, and the canvas', in page px.
  axisLayout() {
    const u = this.plot_;
    const r = u.root.querySelector('canvas').getBoundingClientRect();
    const label = u.axes[0].label;
    const w = textWidth_px(label, kAxisStyle.labelFont);
    const centre = r.left + (u.bbox.left + u.bbox.width / 2) / devicePixelRatio;
    const box = this.container_.getBoundingClientRect();
    return { label, left: centre - w / 2, right: centre + w / 2, canvasLeft: r.left, canvasRight: r.right,
      canvasBottom: r.bottom, containerBottom: box.bottom };
  }

  resize_() {
    const u = this.plot_;
    if (!u) return;
    fitPlot(u, this.container_, 120);
    // The equal-scale range depends on the plot area's size: recompute it for the new size (uPlot
    // keeps a scale's range on setSize; the range at build time was for the whole container).
    u.setData(u.data);
    // The longest axis label that fits the canvas, centred under the plot area.
    const cssWidth = u.width;
    const centre = (u.bbox.left + u.bbox.width / 2) / devicePixelRatio;
    const fits = (t) => textWidth_px(t, kAxisStyle.labelFont) / 2 <= Math.min(centre, cssWidth - centre) - 2;
    const label = kTrackULabels.find(fits) ?? kTrackULabels[kTrackULabels.length - 1];
    if (u.axes[0].label !== label) {
      u.axes[0].label = label;
      u.redraw(false, true);
    }
  }
}

// Lean angle (°, left axis) and CoM height (m, right axis) against time (s).
export class TimePlot {
  constructor(container, elements = {}, config = PlotConfig) {
    this.config_ = { ...PlotConfig, ...config };
    this.container_ = container;
    this.readout_ = elements.readout ?? null;
    this.t_ = [];
    this.lean_ = [];
    this.height_ = [];
    this.cursor_s = null;
    this.mode = 'live';
    this.dirty_ = false;
    const minMax = (arr) => {
      let lo = Infinity, hi = -Infinity;
      for (const v of arr) if (v !== null) { if (v < lo) lo = v; if (v > hi) hi = v; }
      return [lo, hi];
    };
    const opts = {
      ...sizeOf(container, 100),
      title: 'Lean angle and CoM height',
      legend: { show: false },
      scales: {
        x: { time: false },
        deg: { range: () => paddedRange(...minMax(this.lean_), this.config_.minLeanSpan_deg) },
        m: { range: () => paddedRange(...minMax(this.height_), this.config_.minHeightSpan_m) },
      },
      axes: [
        { label: 'time (s)', values: (u, ticks) => tickLabels(ticks), ...kAxisStyle, size: 28 },
        { scale: 'deg', label: 'lean (°) ——', stroke: '#d9480f', values: (u, ticks) => tickLabels(ticks), ...kAxisStyle, size: 40 },
        { scale: 'm', label: 'CoM height (m) - - -', stroke: '#1971c2', side: 1, values: (u, ticks) => tickLabels(ticks), ...kAxisStyle, size: 48, grid: { show: false } },
      ],
      series: [
        { label: 't (s)' },
        { label: 'lean (°)', scale: 'deg', stroke: '#d9480f', width: 2 },
        { label: 'CoM height (m)', scale: 'm', stroke: '#1971c2', width: 2, dash: [6, 4] },
      ],
      cursor: { y: false, points: { show: true } },
      hooks: {
        draw: [(u) => this.drawCursor_(u)],
        setCursor: [(u) => this.hover_(u)],
      },
    };
    this.plot_ = new uPlot(opts, [[], [], []], container);
    const fit = () => fitPlot(this.plot_, container, 100);
    requestAnimationFrame(fit);
    new ResizeObserver(fit).observe(container);
  }

  hover_(u) {
    if (!this.readout_) return;
    const i = u.cursor.idx;
    if (i === null || i === undefined || i >= this.t_.length) {
      this.readout_.textContent = 'hover the plot';
      return;
    }
    this.readout_.textContent = `t ${fmt(this.t_[i], 2)} s · lean ${fmt(this.lean_[i], 1)}° · CoM height ${fmt(this.height_[i], 3)} m`;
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
    const leanByT = new Map();
    for (const k of trial.track ?? []) if (Number.isFinite(k.lean_deg)) leanByT.set(k.t, k.lean_deg);
    for (const r of trial.com_track ?? []) {
      this.t_.push(r[0]);
      this.height_.push(r[3]);
      this.lean_.push(leanByT.get(r[0]) ?? null);
    }
    this.dirty_ = true;
    this.flush();
  }

  // Tick labels of an axis as drawn (for the browser tests).
  axisLabels(i) {
    const a = this.plot_.axes[i];
    return a?._values ? [...a._values] : [];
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
