// Trials: the list of recent results (live and API), replay of one in 3D with a time scrubber,
// downloads as JSON or CSV.
//
// Reads: GET /api/v1/trials ({"trials": [...]}, most recent first), GET
//   /api/v1/trials/{id} (trial result: com_track [[t, x, y, z], ...]; optional `track`
//   [{t, cop, capture_point, support_polygon, lean_deg, ...}] and `frames`
//   [{t, bodies: [{name, pos, quat}]}]).
// Writes: the trials table, the replay controls; calls the hooks given to the constructor to
//   pose the scene during replay.
// Parameters: TrialsConfig below.

import { httpJson } from './connection.js';
import { fmt, fmtHeading } from './frames.js';
import { trialStyle, styleSwatchSvg } from './plots.js';
import { trialRecord, kTableColumns, kRecordFields, recordsToCsv, strategyText, csvCell, hitText, cellParts } from './trial_fields.js';

export const TrialsConfig = {
  maxListed: 50,
  maxDetailsCached: 60,
  maxPlotted: 8,
  scrubSteps: 1000,
  frameStep_s: 1 / 30,   // one replay frame: what ← / → move the scrubber by
};


// Index i with a[i].t <= t < a[i+1].t (binary search on a sorted time key).
function bracket(n, timeAt, t) {
  let lo = 0, hi = n - 1;
  if (n === 0) return -1;
  if (t <= timeAt(0)) return 0;
  if (t >= timeAt(hi)) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (timeAt(mid) <= t) lo = mid;
    else hi = mid;
  }
  return lo;
}

const lerp = (a, b, f) => a + (b - a) * f;

function slerpQuat(q0, q1, f) {
  // (w, x, y, z); shortest path.
  let d = q0[0] * q1[0] + q0[1] * q1[1] + q0[2] * q1[2] + q0[3] * q1[3];
  const s = d < 0 ? -1 : 1;
  d = Math.abs(d);
  if (d > 0.9995) {
    const q = q0.map((v, i) => lerp(v, s * q1[i], f));
    const n = Math.hypot(...q);
    return q.map((v) => v / n);
  }
  const th = Math.acos(d);
  const a = Math.sin((1 - f) * th) / Math.sin(th);
  const b = (s * Math.sin(f * th)) / Math.sin(th);
  return q0.map((v, i) => a * v + b * q1[i]);
}

export function interpolateBodies(b0, b1, f) {
  const byName = new Map(b1.map((b) => [b.name, b]));
  return b0.map((a) => {
    const b = byName.get(a.name);
    if (!b) return a;
    return { name: a.name, pos: a.pos.map((v, i) => lerp(v, b.pos[i], f)), quat: slerpQuat(a.quat, b.quat, f) };
  });
}

// CSV of a trial: one row per com_track sample, plus per-sample track fields when present.
// The first two lines are the trial's record (the table's fields: push, pose, strategy, target,
// outcome) as `# field,...` / `# value,...`.
export function trialToCsv(trial) {
  const lines = [];
  const rec = trialRecord(trial);
  lines.push(`# ${kRecordFields.join(',')}`);
  lines.push(`# ${kRecordFields.map((k) => csvCell(rec[k])).join(',')}`);
  const track = Array.isArray(trial.track) ? trial.track : [];
  const byT = new Map(track.map((k) => [k.t, k]));
  const extra = track.length > 0;
  lines.push(['t_s', 'com_x_m', 'com_y_m', 'com_z_m', ...(extra ? ['cop_x_m', 'cop_y_m', 'capture_x_m', 'capture_y_m', 'lean_deg'] : [])].join(','));
  for (const r of trial.com_track ?? []) {
    const row = [r[0], r[1], r[2], r[3]];
    if (extra) {
      const k = byT.get(r[0]);
      row.push(k?.cop?.[0] ?? '', k?.cop?.[1] ?? '', k?.capture_point?.[0] ?? '', k?.capture_point?.[1] ?? '', k?.lean_deg ?? '');
    }
    lines.push(row.join(','));
  }
  return lines.join('\n') + '\n';
}

function download(name, text, type) {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

export class Trials {
  // hooks: {onList(trialsWithDetails), onReplayStart(trial), onReplayFrame(sample), onReplayStop(), toast(msg)}
  constructor(hooks, config = TrialsConfig) {
    this.config_ = { ...TrialsConfig, ...config };
    this.hooks_ = hooks;
    this.list = [];
    this.details_ = new Map();
    this.refreshGeneration_ = 0;  // the latest refresh() started (an older one writes nothing)
    this.replay = null;  // {trial, t0, t1, t, playing, speed, sample (the pose at t)}
    this.$ = (id) => document.getElementById(id);
    this.table_ = this.$('trials-table');
    this.tbody_ = this.table_.querySelector('tbody');
    // One listener for every row: the table is rebuilt whenever the list refreshes, and a click
    // that lands while it is rebuilt still reaches the row under the pointer.
    this.tbody_.addEventListener('click', (e) => {
      const tr = e.target.closest('tr[data-id]');
      if (tr) this.startReplay(Number(tr.dataset.id));
    });
    const head = this.table_.querySelector('thead tr');
    head.textContent = '';
    for (const c of kTableColumns) {
      const th = document.createElement('th');
      th.textContent = c.head;
      th.title = c.title;
      th.dataset.col = c.key;
      head.appendChild(th);
    }
    this.bind_();
  }

  // Keeps a result the page already holds (the reply of a headless trial): no second download.
  remember(result) {
    if (result?.id !== undefined) this.details_.set(result.id, result);
  }

  // The listed trials as flat records (the table's and the export's fields).
  records() {
    return this.list.map(trialRecord);
  }

  bind_() {
    this.$('trials-refresh').addEventListener('click', () => this.refresh());
    this.$('replay-play').addEventListener('click', () => this.togglePlay());
    this.$('replay-speed').addEventListener('change', (e) => {
      if (this.replay) this.replay.speed = Number(e.target.value);
    });
    this.$('replay-scrub').addEventListener('input', (e) => {
      if (!this.replay) return;
      this.replay.playing = false;
      this.$('replay-play').textContent = 'Play';
      const r = this.replay;
      this.seek(r.t0 + ((r.t1 - r.t0) * Number(e.target.value)) / this.config_.scrubSteps, false);
    });
    this.$('replay-json').addEventListener('click', () => {
      const t = this.replay?.trial;
      if (t) download(`safefall_trial_${t.id}.json`, JSON.stringify(t, null, 1), 'application/json');
    });
    this.$('replay-csv').addEventListener('click', () => {
      const t = this.replay?.trial;
      if (t) download(`safefall_trial_${t.id}.csv`, trialToCsv(t), 'text/csv');
    });
    this.$('replay-exit').addEventListener('click', () => this.stopReplay());
    this.$('trials-json').addEventListener('click', () => {
      download('safefall_trials.json', JSON.stringify(this.records(), null, 1), 'application/json');
    });
    this.$('trials-csv').addEventListener('click', () => download('safefall_trials.csv', recordsToCsv(this.records()), 'text/csv'));
    // The scrubber's own arrow keys would move it by 1/1000 of the trial: one frame instead.
    this.$('replay-scrub').addEventListener('keydown', (e) => {
      if (this.replayKey(e)) e.preventDefault();
    });
  }

  // Replay keys (while a replay is shown): space play/pause, ← / → one frame (Shift: ten),
  // Home / End, Esc back to live. Returns true if the key was used.
  replayKey(e) {
    const r = this.replay;
    if (!r) return false;
    const n = e.shiftKey ? 10 : 1;
    if (e.key === ' ') this.togglePlay();
    else if (e.key === 'ArrowRight') this.stepFrames(n);
    else if (e.key === 'ArrowLeft') this.stepFrames(-n);
    else if (e.key === 'Home') this.pauseAt_(r.t0);
    else if (e.key === 'End') this.pauseAt_(r.t1);
    else if (e.key === 'Escape') this.stopReplay();
    else return false;
    return true;
  }

  stepFrames(n) {
    const r = this.replay;
    if (!r) return;
    this.pauseAt_(r.t + n * this.config_.frameStep_s);
  }

  pauseAt_(t_s) {
    this.replay.playing = false;
    this.$('replay-play').textContent = 'Play';
    this.seek(t_s);
  }

  // Drops cached trials and any replay (after a server restart trial ids are reused).
  forget() {
    this.refreshGeneration_++;  // a refresh still loading the old server's list writes nothing
    this.stopReplay();
    this.details_.clear();
    this.list = [];
    this.renderTable_();
  }

  async detail(id) {
    if (this.details_.has(id)) return this.details_.get(id);
    const t = await httpJson('GET', `/api/v1/trials/${encodeURIComponent(id)}`);
    this.details_.set(id, t);
    if (this.details_.size > this.config_.maxDetailsCached) this.details_.delete(this.details_.keys().next().value);
    return t;
  }

  // Reloads the list (the table shows it as soon as it arrives) and the details of the newest
  // trials (then the plot); returns the newest trial (or null).
  // Refreshes overlap (the page's first load, a headless trial's reply, each trial_done): only
  // the most recently started one writes the table, so a slow earlier one (its list fetched
  // before a trial ended) never puts back a list without that trial.
  async refresh() {
    const generation = ++this.refreshGeneration_;
    let list;
    try {
      list = (await httpJson('GET', '/api/v1/trials')).trials;
    } catch (e) {
      this.hooks_.toast?.(`Could not load trials: ${e.message}`);
      return null;
    }
    list = list.slice(0, this.config_.maxListed);
    if (generation !== this.refreshGeneration_) return this.list[0] ?? null;  // a newer refresh runs
    // The rows at once (the list has every column), with the details already held; the plot
    // waits for the details (8 trials' tracks: seconds on a slow machine, the table empty meanwhile).
    this.list = list.map((t) => this.details_.get(t.id) ?? t);
    this.renderTable_();
    const withDetails = [];
    for (const t of list.slice(0, this.config_.maxPlotted)) {
      try {
        withDetails.push(Array.isArray(t.com_track) ? t : await this.detail(t.id));
      } catch {
        withDetails.push(t);
      }
    }
    if (generation !== this.refreshGeneration_) return this.list[0] ?? null;  // a newer refresh runs
    this.list = list.map((t) => withDetails.find((d) => d.id === t.id) ?? t);
    this.renderTable_();
    this.hooks_.onList?.(withDetails);
    return this.list[0] ?? null;
  }

  renderTable_() {
    this.tbody_.textContent = '';
    for (const t of this.list) {
      const tr = document.createElement('tr');
      tr.dataset.id = String(t.id);
      if (this.replay && this.replay.trial.id === t.id) tr.classList.add('selected');
      const rec = trialRecord(t);
      for (const c of kTableColumns) {
        const td = document.createElement('td');
        td.dataset.col = c.key;
        const text = c.text(rec);
        // A long cell wraps between its parts only, never between a number and its unit.
        cellParts(text).forEach((part, i) => {
          if (i) td.append(' ');
          const span = document.createElement('span');
          span.className = 'nb';
          span.textContent = part;
          td.append(span);
        });
        td.title = text;
        if (c.key === 'id') td.insertAdjacentHTML('afterbegin', styleSwatchSvg(trialStyle(t)));
        tr.appendChild(td);
      }
      tr.title = `Trial ${t.id}: ${strategyText(t)}, fall heading ${fmtHeading(t.fall_heading_deg)}; click to replay`;
      this.tbody_.appendChild(tr);
    }
  }

  async startReplay(id) {
    let trial;
    try {
      trial = await this.detail(id);
    } catch (e) {
      this.hooks_.toast?.(`Could not load trial ${id}: ${e.message}`);
      return;
    }
    const track = trial.com_track ?? [];
    const frames = Array.isArray(trial.frames) ? trial.frames.filter((f) => Array.isArray(f.bodies)) : [];
    const times = [...track.map((r) => r[0]), ...frames.map((f) => f.t)].filter(Number.isFinite);
    if (!times.length) {
      this.hooks_.toast?.(`Trial ${id} has no track to replay`);
      return;
    }
    const t0 = Math.min(...times), t1 = Math.max(...times);
    this.replay = { trial, frames, track, t0, t1, t: t0, playing: true, speed: Number(this.$('replay-speed').value) };
    for (const id of ['replay-play', 'replay-speed', 'replay-scrub', 'replay-json', 'replay-csv', 'replay-exit']) this.$(id).disabled = false;
    this.$('replay').classList.remove('disabled');
    this.$('replay-play').textContent = 'Pause';
    const robot = frames.length ? 'robot and CoM track' : 'CoM track only (the trial has no body frames)';
    const ttf = Number.isFinite(trial.time_to_fall_s)
      ? `, time to fall ${fmt(trial.time_to_fall_s, 2, 's')}${Number.isFinite(trial.predicted_time_to_fall_s) ? ` (predicted ${fmt(trial.predicted_time_to_fall_s, 2, 's')})` : ''}`
      : '';
    const hit = (trial.request?.objects ?? []).length || (trial.objects_hit ?? []).length ? `, objects hit: ${hitText(trial)}` : '';
    this.$('replay-title').textContent = `Trial #${trial.id} — ${strategyText(trial)}, fall ${fmtHeading(trial.fall_heading_deg)}${ttf}${hit} — ${robot}`;
    this.renderTable_();
    this.hooks_.onReplayStart?.(this.replay);
    this.seek(t0);
  }

  stopReplay() {
    if (!this.replay) return;
    this.replay = null;
    for (const id of ['replay-play', 'replay-speed', 'replay-scrub', 'replay-json', 'replay-csv', 'replay-exit']) this.$(id).disabled = true;
    this.$('replay').classList.add('disabled');
    this.$('replay-title').textContent = 'Pick a trial to replay it.';
    this.$('replay-time').textContent = '— s';
    this.$('replay-scrub').value = '0';
    this.renderTable_();
    this.hooks_.onReplayStop?.();
  }

  togglePlay() {
    const r = this.replay;
    if (!r) return;
    if (!r.playing && r.t >= r.t1) r.t = r.t0;
    r.playing = !r.playing;
    this.$('replay-play').textContent = r.playing ? 'Pause' : 'Play';
  }

  // Advances a playing replay by dt_s of wall time.
  tick(dt_s) {
    const r = this.replay;
    if (!r || !r.playing) return;
    let t = r.t + dt_s * r.speed;
    if (t >= r.t1) {
      t = r.t1;
      r.playing = false;
      this.$('replay-play').textContent = 'Play';
    }
    this.seek(t);
  }

  // Poses the replay at trial time t_s.
  seek(t_s, moveSlider = true) {
    const r = this.replay;
    if (!r) return;
    r.t = Math.max(r.t0, Math.min(r.t1, t_s));
    const sample = { t: r.t };
    const tr = r.track;
    if (tr.length) {
      const i = bracket(tr.length, (k) => tr[k][0], r.t);
      const j = Math.min(i + 1, tr.length - 1);
      const span = tr[j][0] - tr[i][0];
      const f = span > 0 ? Math.max(0, Math.min(1, (r.t - tr[i][0]) / span)) : 0;
      sample.com = [1, 2, 3].map((c) => lerp(tr[i][c], tr[j][c], f));
    }
    const track = Array.isArray(r.trial.track) ? r.trial.track : [];
    if (track.length) {
      const k = track[bracket(track.length, (q) => track[q].t, r.t)];
      sample.cop = k.cop ?? null;
      sample.capture_point = k.capture_point ?? null;
      sample.support_polygon = k.support_polygon ?? null;
      sample.lean_deg = k.lean_deg;
    }
    if (r.frames.length) {
      const fr = r.frames;
      const i = bracket(fr.length, (q) => fr[q].t, r.t);
      const j = Math.min(i + 1, fr.length - 1);
      const span = fr[j].t - fr[i].t;
      const f = span > 0 ? Math.max(0, Math.min(1, (r.t - fr[i].t) / span)) : 0;
      sample.bodies = interpolateBodies(fr[i].bodies, fr[j].bodies, f);
    }
    if (moveSlider) {
      const pos = r.t1 > r.t0 ? Math.round(((r.t - r.t0) / (r.t1 - r.t0)) * this.config_.scrubSteps) : 0;
      this.$('replay-scrub').value = String(pos);
    }
    this.$('replay-time').textContent = `${(r.t - r.t0).toFixed(2)} / ${(r.t1 - r.t0).toFixed(2)} s`;
    r.sample = sample;
    this.hooks_.onReplayFrame?.(sample, r);
  }
}
