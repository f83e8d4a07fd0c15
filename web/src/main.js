// safefall viewer: wires the connection, the 3D scene, overlays, controls, plots and trials.
//
// Reads: GET /api/v1/model, /state, /controller, /trials; the WebSocket stream (docs/api.md).
// Writes: WebSocket ops reset, push, controller, objects, sim, trial.
// Parameters: ViewerConfig below. window.safefall exposes read-only state for the browser tests.

import { Connection, httpJson } from './connection.js';
import { Scene3D } from './scene3d.js';
import { Overlays, kOverlays } from './overlays.js';
import { ObjectLayer } from './objects.js';
import { TrackPlot, TimePlot } from './plots.js';
import { Trials, interpolateBodies } from './trials.js';
import { Interaction } from './interaction.js';
import { HeadingDial, FsrWidget } from './widgets.js';
import { fmt, fmtHeading, headingDistanceDeg, wrapDeg } from './frames.js';

const ViewerConfig = {
  maxInterpolationDelay_ms: 120,
  snapshotBufferSize: 12,
  statusPeriod_ms: 100,
  plotPeriod_ms: 150,
  eventLogLength: 8,
  toastTime_s: 5,
  followBody: 'torso',
};

const $ = (id) => document.getElementById(id);

// ---------------------------------------------------------------- components
const conn = new Connection();
const scene = new Scene3D($('scene'));
const overlays = new Overlays(scene.root);
const objects = new ObjectLayer(overlays.groupOf('objects'), conn);
const fsr = new FsrWidget($('fsr'));
const trackPlot = new TrackPlot($('track-plot'));
const timePlot = new TimePlot($('time-plot'));

const state = {
  model: null,
  latest: null,          // latest snapshot
  shown: null,           // snapshot drawn last frame (interpolated)
  buffer: [],            // [{at_ms, s}]
  interval_ms: 33,
  controller: null,      // controller config in force (server's)
  lastPose: 'stand',
  lastFall: null,
  events: [],
  errors: [],
  modelLoads: 0,
};

function toast(message, kind = 'error') {
  const d = document.createElement('div');
  d.className = `toast ${kind === 'info' ? 'info' : ''}`;
  d.textContent = message;
  $('toasts').appendChild(d);
  while ($('toasts').children.length > 4) $('toasts').firstChild.remove();
  setTimeout(() => d.remove(), ViewerConfig.toastTime_s * 1000);
  if (kind !== 'info') state.errors.push(message);
}

async function op(name, fields, okMessage, timeout_s) {
  try {
    const r = await conn.request(name, fields, timeout_s);
    if (okMessage) toast(typeof okMessage === 'function' ? okMessage(r) : okMessage, 'info');
    return r;
  } catch (e) {
    toast(`${name}: ${e.apiMessage ?? e.message}`);
    return null;
  }
}

// ---------------------------------------------------------------- trials
const trials = new Trials({
  toast,
  onList: (detailed) => trackPlot.setTrials(detailed),
  onReplayStart: (r) => {
    $('replay-badge').classList.remove('hidden');
    scene.setRobotGhost(r.frames.length === 0);
    overlays.clearTrace();
    overlays.setReplayTrack(r.track);
    timePlot.showTrial(r.trial);
    objects.setHit(r.trial.objects_hit ?? []);
    renderLegend();
  },
  onReplayFrame: (sample, r) => {
    if (sample.com) overlays.setReplayMarker(sample.com);
    if (sample.bodies) scene.setBodyPoses(sample.bodies);
    overlays.update({
      com: sample.com ?? null,
      cop: sample.cop ?? null,
      capture_point: sample.capture_point ?? null,
      support_polygon: sample.support_polygon ?? [],
      controller: {
        predicted_heading_deg: r.trial.predicted_heading_deg ?? null,
        default_heading_deg: r.trial.default_heading_deg ?? null,
        target_heading_deg: r.trial.request?.controller?.target_heading_deg ?? r.trial.target_heading_deg ?? null,
      },
      push: null,
    }, (n) => scene.bodyPosition(n));
    timePlot.setCursor(sample.t);
    if (sample.com) scene.followPoint(sample.com);
  },
  onReplayStop: () => {
    $('replay-badge').classList.add('hidden');
    scene.setRobotGhost(false);
    overlays.setReplayTrack(null);
    overlays.clearTrace();
    timePlot.showTrial(null);
    objects.setHit(state.lastFall?.objects_hit ?? []);
    renderLegend();
  },
});

// ---------------------------------------------------------------- model and connection
async function loadModel() {
  const model = await httpJson('GET', '/api/v1/model');
  state.model = model;
  scene.buildFromModel(model);
  objects.set(model.objects ?? []);
  state.modelLoads += 1;
  try {
    const s = await httpJson('GET', '/api/v1/state');
    onState(s);
    if (state.modelLoads === 1) scene.resetCamera();
  } catch {
    // the stream will pose the robot
  }
}

async function loadController() {
  try {
    setControllerPanel(await httpJson('GET', '/api/v1/controller'));
  } catch (e) {
    toast(`Could not read the controller config: ${e.message}`);
  }
}

conn.on('status', (st) => {
  const pill = $('conn-pill');
  if (st.connected) {
    pill.textContent = 'connected';
    pill.className = 'pill pill-ok';
    $('banner').classList.add('hidden');
  } else {
    const everConnected = state.modelLoads > 0;
    pill.textContent = everConnected ? 'disconnected' : 'connecting…';
    pill.className = `pill ${everConnected ? 'pill-bad' : 'pill-wait'}`;
    if (everConnected || st.attempt > 2) {
      const b = $('banner');
      b.textContent = `${everConnected ? 'Lost the connection to the server' : 'Cannot reach the server'} — reconnecting ` +
        `(attempt ${st.attempt}, next try in ${st.nextRetry_s.toFixed(1)} s). The view is frozen meanwhile.`;
      b.classList.remove('hidden');
    }
  }
});

conn.on('open', async (hello) => {
  try {
    if (!state.model || hello.newSession) {
      // A new server process: its trial ids start again, its scene may differ.
      trials.forget();
      state.lastFall = null;
      $('last-fall').textContent = 'No fall yet: push the robot.';
      $('last-fall').dataset.measuredHeading = '';
      state.buffer = [];
      overlays.clearTrace();
      trackPlot.clearLive();
      await loadModel();
    }
    await loadController();
    await refreshTrials();
  } catch (e) {
    toast(`Could not load the scene: ${e.message}`);
  }
});

conn.on('close', () => {
  state.buffer = [];
});

function onState(s) {
  if (!s || !Array.isArray(s.bodies)) return;
  const now = performance.now();
  const prev = state.buffer[state.buffer.length - 1];
  if (prev) state.interval_ms = 0.9 * state.interval_ms + 0.1 * Math.min(500, now - prev.at_ms);
  state.buffer.push({ at_ms: now, s });
  if (state.buffer.length > ViewerConfig.snapshotBufferSize) state.buffer.shift();
  state.latest = s;
  if (!trials.replay) {
    timePlot.addLive(s);
    trackPlot.addLive(s.com);
  }
}
conn.on('state', onState);

conn.on('event', (ev) => {
  const t = Number.isFinite(ev.time_s) ? ev.time_s : (Number.isFinite(ev.t) ? ev.t : state.latest?.time_s);
  const extra = ev.detail ? ` (${ev.detail})` : '';
  state.events.unshift(`t = ${fmt(t, 2, 's')}: ${ev.event.replaceAll('_', ' ')}${extra}`);
  state.events.length = Math.min(state.events.length, ViewerConfig.eventLogLength);
  renderEvents();
  if (ev.event === 'reset') {
    overlays.clearTrace();
    trackPlot.clearLive();
    objects.setHit([]);
  } else if (ev.event === 'trial_done' || ev.event === 'fallen') {
    onFallOrTrial(ev);
  } else if (ev.event === 'sim_diverged') {
    toast('The simulation diverged; reset the robot.');
  } else if (ev.event === 'backend_disconnected') {
    toast('The robot backend is disconnected.');
  }
});

async function onFallOrTrial(ev) {
  if (Number.isFinite(ev.fall_heading_deg) && ev.event === 'fallen') {
    setLastFall({ ...ev, measured_only_event: true });
  }
  if (ev.event !== 'trial_done') return;
  const id = ev.trial_id ?? ev.id ?? ev.trial?.id;
  let trial = ev.trial && Number.isFinite(ev.trial.fall_heading_deg) ? ev.trial : null;
  if (!trial && id !== undefined) {
    try {
      trial = await trials.detail(id);
    } catch {
      trial = null;
    }
  }
  const newest = await refreshTrials();
  trial = trial ?? newest;
  if (trial && (trial.source ?? 'live') === 'live') setLastFall(trial);
}

async function refreshTrials() {
  return trials.refresh();
}

function setLastFall(r) {
  state.lastFall = r;
  const el = $('last-fall');
  const measured = r.fall_heading_deg;
  const predicted = r.predicted_heading_deg;
  const err = Number.isFinite(measured) && Number.isFinite(predicted) ? headingDistanceDeg(measured, predicted) : null;
  const hit = (r.objects_hit ?? []).length ? r.objects_hit.join(', ') : 'none';
  const id = r.id !== undefined ? ` (trial #${r.id})` : '';
  el.dataset.measuredHeading = Number.isFinite(measured) ? String(measured) : '';
  el.dataset.fell = String(r.fell ?? true);
  el.innerHTML = '';
  const lines = [
    [`Last fall${id}: `, r.fell === false ? 'the robot did not fall' : `measured fall heading ${fmtHeading(measured)}`],
    ['Predicted: ', `${fmtHeading(predicted)}${err !== null ? ` (error ${err.toFixed(1)}°)` : ''}`],
    ['Default (no action): ', fmtHeading(r.default_heading_deg)],
    ['Action: ', `${r.support_action_used ?? '—'}${r.inertia_shaping ? ' + inertia shaping' : ''}`],
    ['Time to fall: ', `${fmt(r.time_to_fall_s, 2, 's')} measured` +
      `${Number.isFinite(r.predicted_time_to_fall_s) ? `, ${fmt(r.predicted_time_to_fall_s, 2, 's')} predicted` : ''}`],
    ['Objects hit: ', hit],
  ];
  for (const [k, v] of lines) {
    const div = document.createElement('div');
    const b = document.createElement('span');
    b.className = 'muted';
    b.textContent = k;
    const val = document.createElement('b');
    val.textContent = v;
    div.append(b, val);
    el.appendChild(div);
  }
  if (!trials.replay) objects.setHit(r.objects_hit ?? []);
}

function renderEvents() {
  const ol = $('event-log');
  ol.textContent = '';
  for (const e of state.events) {
    const li = document.createElement('li');
    li.textContent = e;
    ol.appendChild(li);
  }
}

// ---------------------------------------------------------------- interpolation
function interpolated(now) {
  const buf = state.buffer;
  if (!buf.length) return null;
  const delay = Math.min(ViewerConfig.maxInterpolationDelay_ms, 1.2 * state.interval_ms);
  const t = now - delay;
  let i = buf.length - 1;
  while (i > 0 && buf[i - 1].at_ms > t) i--;
  if (i === 0 || buf[i].at_ms <= t) return buf[Math.max(0, i)].s;
  const a = buf[i - 1], b = buf[i];
  const f = Math.max(0, Math.min(1, (t - a.at_ms) / Math.max(1, b.at_ms - a.at_ms)));
  if (b.s.time_s < a.s.time_s) return b.s;  // reset in between: no blending across it
  const s = { ...b.s, bodies: interpolateBodies(a.s.bodies, b.s.bodies, f) };
  if (Array.isArray(a.s.com) && Array.isArray(b.s.com)) s.com = a.s.com.map((v, k) => v + (b.s.com[k] - v) * f);
  return s;
}

// ---------------------------------------------------------------- status
function renderStatus() {
  const s = state.latest;
  if (!s) return;
  const c = s.controller ?? {};
  const phase = c.phase ?? '—';
  const ph = $('st-phase');
  ph.textContent = phase;
  ph.dataset.phase = phase;
  // The configured action, and the one the controller chose once it acts (auto picks one).
  const used = c.action_used && c.action_used !== 'none' && c.action_used !== c.support_action ? ` → ${c.action_used}` : '';
  const acting = phase === 'acting' || phase === 'fallen' || phase === 'falling';
  $('st-action').textContent = `${c.support_action ?? '—'}${acting ? used : ''}${c.inertia_shaping ? ' + inertia shaping' : ''}`;
  $('st-default').textContent = fmtHeading(c.default_heading_deg);
  $('st-lean').textContent = fmt(s.lean_deg, 1, '°');
  $('st-predicted').textContent = fmtHeading(c.predicted_heading_deg);
  $('st-target').textContent = fmtHeading(c.target_heading_deg);
  $('st-ttf').textContent = fmt(c.time_to_fall_s, 2, 's');
  $('st-push').textContent = s.push && s.push.active
    ? `${fmt(s.push.force_N, 0, 'N')} toward ${fmtHeading(s.push.heading_deg)}` : 'none';
  $('sim-clock').textContent = `sim t = ${fmt(s.time_s, 2, 's')} · ${s.paused ? 'paused' : 'running'} · ${fmt(s.speed, 2)}× · ${s.backend ?? ''} ${s.profile ? `(${s.profile})` : ''}`;
  $('pause-btn').textContent = s.paused ? 'Resume' : 'Pause';
  $('step-btn').disabled = !s.paused;
  const speed = $('speed');
  if (document.activeElement !== speed && Number.isFinite(s.speed)) {
    const match = [...speed.options].find((o) => Math.abs(Number(o.value) - s.speed) < 1e-6);
    if (match) speed.value = match.value;
  }
  const prof = $('profile');
  if (document.activeElement !== prof && s.profile && [...prof.options].some((o) => o.value === s.profile)) prof.value = s.profile;
  fsr.update(s.fsr_N);
  // Objects changed elsewhere (another client, the API): follow the server.
  if (Array.isArray(s.objects)) {
    const key = JSON.stringify(s.objects);
    if (key !== state.objectsKey) {
      state.objectsKey = key;
      if (key !== JSON.stringify(objects.objects) && !interaction.dragging) objects.set(s.objects);
    }
  }
}

// ---------------------------------------------------------------- push panel
function linkRange(rangeId, numberId) {
  const r = $(rangeId), n = $(numberId);
  r.addEventListener('input', () => { n.value = r.value; });
  n.addEventListener('input', () => { r.value = n.value; });
}
linkRange('push-heading-range', 'push-heading');
linkRange('push-force-range', 'push-force');
for (const b of document.querySelectorAll('#push-panel [data-heading]')) {
  b.addEventListener('click', () => setPushHeading(Number(b.dataset.heading)));
}
function setPushHeading(h) {
  const v = Math.round(wrapDeg(h));
  $('push-heading').value = String(v);
  $('push-heading-range').value = String(v);
}
function pushFields(heading_deg) {
  const h = heading_deg ?? Number($('push-heading').value);
  return {
    heading_deg: h,
    force_N: Number($('push-force').value),
    duration_s: Number($('push-duration').value),
    release_on_trigger: $('push-release').checked,
  };
}
if (window.matchMedia('(max-width: 900px)').matches) $('legend-box').open = false;

async function push(heading_deg) {
  $('first-hint').classList.add('hidden');
  if (trials.replay) trials.stopReplay();
  if (heading_deg !== undefined) setPushHeading(heading_deg);
  const f = pushFields();
  overlays.clearTrace();
  trackPlot.clearLive();
  await op('push', f, (r) => `Push${r?.push_id !== undefined ? ` #${r.push_id}` : ''}: ${f.force_N} N toward ${fmtHeading(f.heading_deg)} for ${f.duration_s} s`);
}
$('push-btn').addEventListener('click', () => push());
$('trial-btn').addEventListener('click', async () => {
  const ctrl = controllerFromPanel();
  $('trial-btn').disabled = true;
  const r = await op('trial', { pose: state.lastPose, push: pushFields(), controller: ctrl, objects: objects.objects }, null, 120);
  $('trial-btn').disabled = false;
  if (r) {
    toast(`Headless trial #${r.id}: ${r.fell ? `fell toward ${fmtHeading(r.fall_heading_deg)}` : 'did not fall'}`, 'info');
    if (r.id !== undefined) trials.details_.set(r.id, r);
    await refreshTrials();
  }
});

// ---------------------------------------------------------------- strategy panel
const dial = new HeadingDial($('target-dial'), (v) => {
  $('target-heading').value = String(v);
  sendController();
});
dial.setEnabled(!$('target-none').checked);
$('target-heading').disabled = $('target-none').checked;
function setControllerPanel(cfg) {
  if (!cfg) return;
  state.controller = cfg;
  if (cfg.support_action) $('support-action').value = cfg.support_action;
  $('inertia-shaping').checked = !!cfg.inertia_shaping;
  $('controller-enabled').checked = cfg.enabled !== false;
  const none = cfg.target_heading_deg === null || cfg.target_heading_deg === undefined;
  $('target-none').checked = none;
  if (!none) {
    $('target-heading').value = String(cfg.target_heading_deg);
    dial.set(cfg.target_heading_deg, false);
  }
  dial.setEnabled(!none);
  $('target-heading').disabled = none;
  $('controller-config').textContent = `In force on the server: ${cfg.support_action}, inertia shaping ${cfg.inertia_shaping ? 'on' : 'off'}, ` +
    `target ${none ? 'none' : `${cfg.target_heading_deg}°`}${Number.isFinite(cfg.trigger_lean_deg) ? `, trigger at ${cfg.trigger_lean_deg}° lean` : ''}` +
    `${cfg.enabled === false ? ', fall control OFF' : ''}.`;
}
function controllerFromPanel() {
  const none = $('target-none').checked;
  return {
    ...(state.controller ?? {}),
    support_action: $('support-action').value,
    inertia_shaping: $('inertia-shaping').checked,
    target_heading_deg: none ? null : Number($('target-heading').value),
    enabled: $('controller-enabled').checked,
  };
}
async function sendController() {
  const r = await op('controller', controllerFromPanel());
  if (r) setControllerPanel(r);
  else if (state.controller) setControllerPanel(state.controller);
}
for (const id of ['support-action', 'inertia-shaping', 'controller-enabled', 'target-heading']) {
  $(id).addEventListener('change', () => {
    if (id === 'target-heading') dial.set(Number($('target-heading').value), false);
    sendController();
  });
}
$('target-none').addEventListener('change', () => {
  const none = $('target-none').checked;
  dial.setEnabled(!none);
  $('target-heading').disabled = none;
  sendController();
});

// ---------------------------------------------------------------- simulation panel
async function togglePause() {
  const paused = state.latest?.paused;
  await op('sim', { action: paused ? 'resume' : 'pause' });
}
async function reset(pose) {
  if (trials.replay) trials.stopReplay();
  state.lastPose = pose ?? state.lastPose;
  overlays.clearTrace();
  trackPlot.clearLive();
  await op('reset', { pose: state.lastPose });
}
$('pause-btn').addEventListener('click', togglePause);
$('step-btn').addEventListener('click', () => op('sim', { action: 'step', steps: Number($('step-count').value) }));
$('speed').addEventListener('change', () => op('sim', { action: 'set_speed', speed: Number($('speed').value) }));
$('profile').addEventListener('change', () => op('profile', { profile: $('profile').value }, (r) => `Profile in force: ${r?.profile ?? $('profile').value}`));
for (const b of document.querySelectorAll('#sim-panel [data-pose]')) b.addEventListener('click', () => reset(b.dataset.pose));

// ---------------------------------------------------------------- overlays and objects panel
const legend = $('legend');
function renderLegend() {
  legend.textContent = '';
  for (const o of kOverlays) {
    if (!overlays.isVisible(o.key)) continue;
    const d = document.createElement('div');
    d.innerHTML = `<span class="swatch" style="background:${o.color}"></span>`;
    d.append(o.label);
    legend.appendChild(d);
  }
  if (trials.replay) {
    const d = document.createElement('div');
    d.innerHTML = '<span class="swatch" style="background:#5f3dc4"></span>';
    d.append('Replayed CoM track');
    legend.appendChild(d);
  }
}
for (const o of kOverlays) {
  const label = document.createElement('label');
  label.className = 'check';
  const cb = document.createElement('input');
  cb.type = 'checkbox';
  cb.checked = true;
  cb.id = `ov-${o.key}`;
  cb.addEventListener('change', () => {
    overlays.setVisible(o.key, cb.checked);
    if (o.key === 'fsr') $('fsr').classList.toggle('hidden', !cb.checked);
    renderLegend();
  });
  const sw = document.createElement('span');
  sw.className = 'swatch';
  sw.style.background = o.color;
  label.append(cb, sw, o.label);
  $('overlay-toggles').appendChild(label);
}
renderLegend();
objects.onChange((list) => {
  const ul = $('object-list');
  ul.textContent = '';
  if (!list.length) {
    const li = document.createElement('li');
    li.className = 'muted';
    li.textContent = 'No objects.';
    ul.appendChild(li);
  }
  for (const o of list) {
    const li = document.createElement('li');
    const span = document.createElement('span');
    span.textContent = `${o.name}: x ${o.x_m.toFixed(2)} m, y ${o.y_m.toFixed(2)} m, r ${o.radius_m.toFixed(2)} m, h ${o.height_m.toFixed(2)} m`;
    const rm = document.createElement('button');
    rm.className = 'small';
    rm.textContent = '×';
    rm.title = `Remove ${o.name}`;
    rm.addEventListener('click', () => objects.remove(o.name).catch((e) => toast(`Could not remove ${o.name}: ${e.message}`)));
    li.append(span, rm);
    ul.appendChild(li);
  }
});
$('objects-clear').addEventListener('click', () => objects.clear().catch((e) => toast(`Could not remove objects: ${e.message}`)));

const interaction = new Interaction($('viewport'), scene, overlays, objects, {
  push: (h) => push(h),
  canPlaceObject: () => $('place-objects').checked && overlays.isVisible('objects'),
  newObjectSize: () => ({ radius_m: Number($('obj-radius').value), height_m: Number($('obj-height').value) }),
  pushForceLabel: () => `${$('push-force').value} N for ${$('push-duration').value} s`,
  isReplaying: () => !!trials.replay,
  toast,
});

// ---------------------------------------------------------------- camera
$('follow').addEventListener('change', () => { scene.follow = $('follow').checked; });
for (const b of document.querySelectorAll('#view-buttons [data-view]')) b.addEventListener('click', () => scene.setView(b.dataset.view));

// ---------------------------------------------------------------- keyboard
document.addEventListener('keydown', (e) => {
  if (e.ctrlKey || e.metaKey || e.altKey) return;
  const t = e.target;
  const typing = t instanceof HTMLSelectElement || t instanceof HTMLTextAreaElement ||
    (t instanceof HTMLInputElement && !['checkbox', 'range', 'radio', 'button'].includes(t.type));
  if (typing) return;
  if (e.key === ' ') {
    e.preventDefault();
    togglePause();
  } else if (e.key === 'r' || e.key === 'R') {
    reset();
  } else if (e.key === 'p' || e.key === 'P') {
    push();
  }
});

// ---------------------------------------------------------------- render loop
let lastFrame = performance.now();
let lastStatus = 0;
let lastPlot = 0;
function frame(now) {
  const dt_s = Math.min(0.1, (now - lastFrame) / 1000);
  lastFrame = now;
  if (trials.replay) {
    trials.tick(dt_s);
    if (!trials.replay?.frames.length) {
      const s = interpolated(now);
      if (s) scene.setBodyPoses(s.bodies);
    }
  } else {
    const s = interpolated(now);
    if (s) {
      state.shown = s;
      scene.setBodyPoses(s.bodies);
      overlays.update(s, (n) => scene.bodyPosition(n));
      scene.followPoint(scene.bodyPosition(ViewerConfig.followBody) ?? s.com);
    }
  }
  if (now - lastStatus > ViewerConfig.statusPeriod_ms) {
    lastStatus = now;
    renderStatus();
  }
  if (now - lastPlot > ViewerConfig.plotPeriod_ms) {
    lastPlot = now;
    trackPlot.flush();
    timePlot.flush();
  }
  scene.render();
  requestAnimationFrame(frame);
}
conn.start();
requestAnimationFrame(frame);

// Read-only view of the viewer's state for the browser tests (and the curious).
window.safefall = {
  get connected() { return conn.connected; },
  get sessionId() { return conn.sessionId; },
  get latest() { return state.latest; },
  get lastFall() { return state.lastFall; },
  get errors() { return [...state.errors]; },
  get modelLoads() { return state.modelLoads; },
  get replay() {
    const r = trials.replay;
    return r ? { id: r.trial.id, t: r.t, t0: r.t0, t1: r.t1, playing: r.playing, speed: r.speed, hasFrames: r.frames.length > 0 } : null;
  },
  bodyPosition: (name) => scene.bodyPosition(name),
  get robotGhost() { return scene.ghost; },
  screenOf: (p_W) => scene.screenOf(p_W),
  // Not state: places the camera (world frame), for scripted screenshots.
  lookAt: (p_W, target_W) => scene.lookAt(p_W, target_W),
  replayMarker: () => overlays.replayMarker.position.toArray(),
  pushArrowVisible: () => overlays.push_.visible && overlays.isVisible('push'),
  meshCount: () => { let n = 0; scene.robot.traverse((o) => { if (o.isMesh) n++; }); return n; },
  trialIds: () => trials.list.map((t) => t.id),
};
