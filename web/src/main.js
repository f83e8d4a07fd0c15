// safefall viewer: builds the components and the panels and wires them to the connection.
//
// Reads: GET /api/v1/model, /state, /controller, /trials, /health; the WebSocket stream (docs/api.md).
// Writes: through the panels, WebSocket ops reset, push, controller, objects, sim, profile, trial,
// estop.
// window.safefall exposes read-only state for the browser tests.
//
// Panels (one file each): status_panel.js, push_panel.js, strategy_panel.js, sim_panel.js,
// overlay_panel.js, robot_panel.js (a robot backend: link, safety, e-stop), trials.js (table and
// replay), keys.js (shortcuts, help); live_stream.js holds the snapshots, ui.js the toasts.

import { Connection, httpJson } from './connection.js';
import { Scene3D } from './scene3d.js';
import { Overlays } from './overlays.js';
import { ObjectLayer } from './objects.js';
import { TrackPlot, TimePlot } from './plots.js';
import { Trials } from './trials.js';
import { Interaction } from './interaction.js';
import { FsrWidget } from './widgets.js';
import { fmt } from './frames.js';
import { $, Ui } from './ui.js';
import { LiveStream } from './live_stream.js';
import { StatusPanel } from './status_panel.js';
import { PushPanel } from './push_panel.js';
import { StrategyPanel } from './strategy_panel.js';
import { SimPanel } from './sim_panel.js';
import { OverlayPanel } from './overlay_panel.js';
import { Keys } from './keys.js';
import { RobotPanel } from './robot_panel.js';

const ViewerConfig = {
  statusPeriod_ms: 100,
  plotPeriod_ms: 150,
  followBody: 'torso',
  narrowWidth_px: 900,
};

// ---------------------------------------------------------------- components
const conn = new Connection();
const app = {
  conn,
  ui: new Ui(conn),
  live: new LiveStream(),
  scene: new Scene3D($('scene')),
  state: { model: null, modelLoads: 0, pose: 'stand' },
};
app.overlays = new Overlays(app.scene.root);
app.objects = new ObjectLayer(app.overlays.groupOf('objects'), conn);
app.fsr = new FsrWidget($('fsr'));
app.trackPlot = new TrackPlot($('track-plot'), { legend: $('track-legend'), readout: $('track-readout') });
app.timePlot = new TimePlot($('time-plot'), { readout: $('time-readout') });
// Forgets the live traces (a reset, a push that resets first).
app.clearLive = () => {
  app.overlays.clearTrace();
  app.trackPlot.clearLive();
};

app.trials = new Trials({
  toast: (m) => app.ui.toast(m),
  onList: (detailed) => {
    app.trackPlot.setTrials(detailed);
    if (detailed.length) $('first-hint').classList.add('hidden');  // the user knows how to push
  },
  onReplayStart: (r) => {
    $('replay-badge').classList.remove('hidden');
    app.scene.setRobotGhost(r.frames.length === 0);
    app.overlays.clearTrace();
    app.overlays.setReplayTrack(r.track);
    app.timePlot.showTrial(r.trial);
    app.trackPlot.setHighlight(r.trial.id);
    app.objects.setHit(r.trial.objects_hit ?? []);
    app.overlayPanel.renderLegend();
  },
  onReplayFrame: (sample, r) => {
    if (sample.com) app.overlays.setReplayMarker(sample.com);
    if (sample.bodies) app.scene.setBodyPoses(sample.bodies);
    app.overlays.update({
      com: sample.com ?? null,
      cop: sample.cop ?? null,
      capture_point: sample.capture_point ?? null,
      support_polygon: sample.support_polygon ?? [],
      controller: {
        predicted_heading_deg: r.trial.predicted_heading_deg,
        default_heading_deg: r.trial.default_heading_deg,
        target_heading_deg: r.trial.request?.controller?.target_heading_deg ?? null,
      },
      push: null,
    }, (n) => app.scene.bodyPosition(n));
    app.overlays.setCandidates(r.trial.plan_candidates ?? [], r.track[0]?.slice(1, 3));
    app.timePlot.setCursor(sample.t);
    if (sample.com) app.scene.followPoint(sample.com);
  },
  onReplayStop: () => {
    $('replay-badge').classList.add('hidden');
    app.scene.setRobotGhost(false);
    app.overlays.setReplayTrack(null);
    app.overlays.clearTrace();
    app.timePlot.showTrial(null);
    app.trackPlot.setHighlight(null);
    app.objects.setHit(app.status.lastFall?.objects_hit ?? []);
    app.overlayPanel.renderLegend();
  },
});

app.status = new StatusPanel(app);
app.strategy = new StrategyPanel(app);
app.sim = new SimPanel(app);
app.push = new PushPanel(app);
app.overlayPanel = new OverlayPanel(app);
app.robot = new RobotPanel(app);

app.interaction = new Interaction($('viewport'), app.scene, app.overlays, app.objects, {
  push: (h) => app.push.push(h),
  canEditObjects: (e) => (app.overlayPanel.placeMode || e.shiftKey) && app.overlays.isVisible('objects'),
  addObject: (x, y, size) => app.overlayPanel.add(x, y, size),
  moveObject: (name, x, y) => app.overlayPanel.move(name, x, y),
  newObjectSize: () => ({ radius_m: Number($('obj-radius').value), height_m: Number($('obj-height').value) }),
  pushForceLabel: () => `${$('push-force').value} N for ${$('push-duration').value} s`,
  isReplaying: () => !!app.trials.replay,
});

// ---------------------------------------------------------------- camera and keys
$('follow').addEventListener('change', () => { app.scene.follow = $('follow').checked; });
$('camera-reset').addEventListener('click', () => app.scene.resetCamera());
for (const b of document.querySelectorAll('#view-buttons [data-view]')) b.addEventListener('click', () => app.scene.setView(b.dataset.view));
const narrow = window.matchMedia(`(max-width: ${ViewerConfig.narrowWidth_px}px)`).matches;
const short = window.matchMedia('(max-height: 760px)').matches;
if (narrow || short) {
  $('legend-box').open = false;
  $('fsr-box').open = !narrow && !short;
}

app.keys = new Keys({
  space: () => app.sim.togglePause(),
  estop: () => (app.robot.active ? (app.robot.estop(), true) : false),
  push: () => app.push.push(),
  reset: () => app.sim.reset(),
  step: () => app.sim.step(),
  cameraReset: () => app.scene.resetCamera(),
  view: (name) => app.scene.setView(name),
  follow: () => {
    $('follow').checked = !$('follow').checked;
    app.scene.follow = $('follow').checked;
  },
  placeMode: () => app.overlayPanel.setPlaceMode(!app.overlayPanel.placeMode),
  undo: () => app.overlayPanel.undo(),
  legend: () => { $('legend-box').open = !$('legend-box').open; },
  escape: () => {
    if (app.overlayPanel.placeMode) app.overlayPanel.setPlaceMode(false);
  },
  replayKey: (e) => app.trials.replayKey(e),
});

// ---------------------------------------------------------------- model and connection
// The scene depends on the profile too (its foot shape: the box or the curved sole).
app.reloadModel = () => loadModel();

async function loadModel() {
  const model = await httpJson('GET', '/api/v1/model');
  app.state.model = model;
  app.scene.buildFromModel(model);
  app.objects.set(model.objects);
  app.state.modelLoads += 1;
  try {
    onState(await httpJson('GET', '/api/v1/state'));
    if (app.state.modelLoads === 1) app.scene.resetCamera();
  } catch {
    // the stream will pose the robot
  }
}

function showBackend(hello) {
  const b = $('backend-badge');
  const kind = hello.backend ?? '?';
  b.textContent = `backend: ${kind}`;
  b.dataset.backend = kind;
  b.classList.remove('hidden');
  b.title = kind === 'sim' ? 'The simulator: the robot\'s exact state is known'
    : `A ${kind} robot: the pose shown is estimated (no ground truth); the E-STOP (key space) cuts its stiffness`;
  app.robot.setCapabilities(hello.capabilities ?? { backend: kind });
  $('space-key-action').textContent = kind === 'sim' ? 'pause' : 'E-STOP';
}

conn.on('status', (st) => {
  const pill = $('conn-pill');
  if (st.connected) {
    pill.textContent = 'connected';
    pill.className = 'pill pill-ok';
    $('banner').classList.add('hidden');
  } else {
    const everConnected = app.state.modelLoads > 0;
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
  showBackend(hello);
  try {
    if (!app.state.model || hello.newServer) {
      // A new server process: its trial ids start again, its scene may differ. A reconnect to
      // the same server keeps the scene and the trial list.
      app.trials.forget();
      app.status.clearLastFall();
      app.live.clear();
      app.clearLive();
      app.state.pose = 'stand';
      await loadModel();
    }
    await app.strategy.load();
    await app.trials.refresh();
    // A page opened after a live fall shows that fall's result.
    const live = app.trials.list.find((t) => t.source === 'live');
    if (!app.status.lastFall && live) app.status.setLastFall(await app.trials.detail(live.id));
  } catch (e) {
    app.ui.toast(`Could not load the scene: ${e.message}`);
  }
});

conn.on('close', () => app.live.clear());

function onState(s) {
  if (!s || !Array.isArray(s.bodies)) return;
  app.live.add(s, performance.now());
  if (!app.trials.replay) {
    app.timePlot.addLive(s);
    app.trackPlot.addLive(s.com, s.time_s);
  }
}
conn.on('state', onState);

conn.on('event', (ev) => {
  app.status.logEvent(ev);
  if (ev.event === 'reset') {
    app.clearLive();
    app.objects.setHit([]);
    // A profile change by any client (curl, a script) may change the sole drawn.
    if (ev.cause === 'profile') app.reloadModel().catch((e) => app.ui.toast(`Could not reload the scene: ${e.message}`));
  } else if (ev.event === 'trial_done') {
    onTrialDone(ev);
  } else if (ev.event === 'sim_diverged') {
    app.ui.toast('The simulation diverged; reset the robot.');
  }
});

async function onTrialDone(ev) {
  const showLive = (trial) => {
    if (!trial || trial.source !== 'live') return;
    app.status.setLastFall(trial);
    if (!app.trials.replay) app.objects.setHit(trial.objects_hit ?? []);
  };
  let trial = null;
  if (ev.trial_id !== undefined) {
    try {
      trial = await app.trials.detail(ev.trial_id);
    } catch {
      trial = null;
    }
  }
  // The fall's result at once, not after the list reload (8 trials' details: seconds on a slow
  // machine, while the status already says fallen).
  showLive(trial);
  const newest = await app.trials.refresh();
  if (!trial) showLive(newest);
}

// ---------------------------------------------------------------- render loop
function renderScale() {
  const bar = app.scene.scaleBar();
  if (!Number.isFinite(bar.px)) return;
  $('scale-bar').querySelector('.scale-line').style.width = `${Math.round(bar.px)}px`;
  $('scale-text').textContent = `${fmt(bar.length_m, bar.length_m < 0.1 ? 2 : 1)} m${bar.exact ? '' : ' at the robot'}`;
}

function renderSlow() {
  const s = app.live.latest;
  app.status.render();
  app.push.renderButton();
  renderScale();
  if (!s) return;
  app.sim.render(s);
  app.robot.render(s);
  app.fsr.update(s.fsr_N);
  // Objects changed elsewhere (another client, the API): follow the server.
  const key = JSON.stringify(s.objects);
  if (key !== app.state.objectsKey) {
    app.state.objectsKey = key;
    if (key !== JSON.stringify(app.objects.objects) && !app.interaction.dragging) app.objects.set(s.objects);
  }
  const hit = new Set(app.trials.replay ? (app.trials.replay.trial.objects_hit ?? []) : (app.status.lastFall?.objects_hit ?? []));
  const objs = (app.trials.replay?.trial.request?.objects ?? app.objects.objects).map((o) => ({ ...o, hit: hit.has(o.name) }));
  const target = app.trials.replay ? app.trials.replay.trial.request?.controller?.target_heading_deg : s.controller?.target_heading_deg;
  app.trackPlot.setScene(objs, target ?? null);
  if (!app.trials.replay) {
    const com = s.com ?? [0, 0];
    app.overlays.setCandidates(s.controller?.candidates ?? [], [com[0], com[1]]);
  }
}

let lastFrame = performance.now();
let lastStatus = 0;
let lastPlot = 0;
function frame(now) {
  const dt_s = Math.min(0.1, (now - lastFrame) / 1000);
  lastFrame = now;
  if (app.trials.replay) {
    app.trials.tick(dt_s);
    if (!app.trials.replay?.frames.length) {
      const s = app.live.at(now);
      if (s) app.scene.setBodyPoses(s.bodies);
    }
  } else {
    const s = app.live.at(now);
    if (s) {
      app.scene.setBodyPoses(s.bodies);
      app.overlays.update(s, (n) => app.scene.bodyPosition(n));
      app.scene.followPoint(app.scene.bodyPosition(ViewerConfig.followBody) ?? s.com);
    }
  }
  if (now - lastStatus > ViewerConfig.statusPeriod_ms) {
    lastStatus = now;
    renderSlow();
  }
  if (now - lastPlot > ViewerConfig.plotPeriod_ms) {
    lastPlot = now;
    app.trackPlot.flush();
    app.timePlot.flush();
  }
  app.scene.render(now);
  requestAnimationFrame(frame);
}
conn.start();
requestAnimationFrame(frame);

// Read-only view of the viewer's state for the browser tests (and the curious).
window.safefall = {
  get connected() { return conn.connected; },
  get sessionId() { return conn.sessionId; },
  get serverId() { return conn.serverId; },
  get latest() { return app.live.latest; },
  get lastFall() { return app.status.lastFall; },
  get errors() { return [...app.ui.errors]; },
  get notes() { return [...app.ui.notes]; },
  get modelLoads() { return app.state.modelLoads; },
  get pose() { return app.state.pose; },
  get robotPanel() { return { active: app.robot.active, capabilities: app.robot.capabilities }; },
  get replay() {
    const r = app.trials.replay;
    return r ? { id: r.trial.id, t: r.t, t0: r.t0, t1: r.t1, playing: r.playing, speed: r.speed, hasFrames: r.frames.length > 0 } : null;
  },
  bodyPosition: (name) => app.scene.bodyPosition(name),
  get robotGhost() { return app.scene.ghost; },
  get view() { return app.scene.view; },
  get cameraKind() { return app.scene.camera.isOrthographicCamera ? 'orthographic' : 'perspective'; },
  cameraPosition: () => app.scene.camera.position.toArray(),
  screenOf: (p_W) => app.scene.screenOf(p_W),
  gpuMemory: () => app.scene.memory(),
  footLabels: () => app.scene.footLabels.map((t) => ({ side: t.userData.side, p_W: app.scene.root.worldToLocal(t.getWorldPosition(t.position.clone())).toArray() })),
  candidateArrows: () => app.overlays.candidateArrows(),
  directionLabelRects: () => app.overlays.directionLabels().map((l) => ({ text: l.userData.label, ...app.scene.spriteRect(l) })),
  trackPlotScreenOf: (x_m, y_m) => app.trackPlot.screenOf(x_m, y_m),
  trackPlotArea: () => document.querySelector('#track-plot .u-over').getBoundingClientRect().toJSON(),
  trackAxisLayout: () => app.trackPlot.axisLayout(),
  trackLivePoints: () => app.trackPlot.livePoints,
  traceCount: () => app.overlays.trace_.count,
  timeAxisLabels: (i) => app.timePlot.axisLabels(i),
  // Not state: places the camera (world frame), for scripted screenshots; drops the connection
  // (it reconnects by itself) as a network drop would.
  lookAt: (p_W, target_W) => app.scene.lookAt(p_W, target_W),
  dropConnection: () => conn.drop(),
  replayMarker: () => app.overlays.replayMarker.position.toArray(),
  pushArrowVisible: () => app.overlays.push_.visible && app.overlays.isVisible('push'),
  meshCount: () => { let n = 0; app.scene.robot.traverse((o) => { if (o.isMesh) n++; }); return n; },
  hasMesh: (name) => { let found = false; app.scene.robot.traverse((o) => { if (o.isMesh && o.name === name) found = true; }); return found; },
  trialIds: () => app.trials.list.map((t) => t.id),
};
