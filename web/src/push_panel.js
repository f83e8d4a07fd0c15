// Push panel: presets (the paper's experiments), pose, kind, heading, force or actuator speed and
// stroke, duration, release on trigger; Push (or "Reset and push" when the robot is not standing
// in the chosen pose) and the headless trial with the same settings.
//
// Reads: the live phase, the server's push schema (GET /api/v1/openapi.json: whether pushes of
//   kind "actuator" exist). Writes: WebSocket ops `push` (with reset_first when the robot is not
//   balancing), `reset` (a different pose), `trial`.

import { $ } from './ui.js';
import { fmtHeading, wrapDeg } from './frames.js';
import { httpJson } from './connection.js';
import { hitText } from './trial_fields.js';

// The paper's push (Sec. V-B): "a steady push from behind until it switches to fall control
// mode" by a linear actuator, the robot's trigger from its IMU lean. The presets are the actuator
// push of scripts/reproduce (docs/reproduction.md): standing, a rod at 0.1 m/s from behind; single
// support on the left foot (Figs. 11-12), a rod at 0.6 m/s from the left; stroke 0.2 m, out for
// at most 3 s, retracted at the trigger. A server without the actuator gets the steady-force
// versions (1.2x the 8.5 N standing threshold; 1.5x the 4.8 N single-support one, docs/controller.md).
export const kPushPresets = {
  paper: { pose: 'stand', kind: 'actuator', heading_deg: 0, speed_mps: 0.1, stroke_m: 0.2, duration_s: 3,
    force_N: 10.2, force_duration_s: 5, release_on_trigger: true },
  single_left: { pose: 'single_support_left', kind: 'actuator', heading_deg: 90, speed_mps: 0.6, stroke_m: 0.2, duration_s: 3,
    force_N: 7.2, force_duration_s: 5, release_on_trigger: true },
};

const kFieldIds = ['push-pose', 'push-kind', 'push-heading', 'push-heading-range', 'push-force', 'push-force-range',
  'push-speed', 'push-stroke', 'push-duration', 'push-release'];

export class PushPanel {
  constructor(app) {
    this.app_ = app;
    this.actuator_ = null;  // the actuator push's schema, once the server has one
    const link = (rangeId, numberId) => {
      const r = $(rangeId), n = $(numberId);
      r.addEventListener('input', () => { n.value = r.value; });
      n.addEventListener('input', () => { r.value = n.value; });
    };
    link('push-heading-range', 'push-heading');
    link('push-force-range', 'push-force');
    for (const b of document.querySelectorAll('#push-panel [data-heading]')) {
      b.addEventListener('click', () => {
        this.setHeading(Number(b.dataset.heading));
        $('push-preset').value = 'custom';
        this.renderButton();
      });
    }
    for (const id of kFieldIds) {
      $(id).addEventListener('input', () => {
        $('push-preset').value = 'custom';
        this.renderButton();
      });
    }
    $('push-kind').addEventListener('change', () => this.showKind_());
    $('push-preset').addEventListener('change', () => this.applyPreset($('push-preset').value));
    $('push-btn').addEventListener('click', () => this.push());
    $('fab-push').addEventListener('click', () => this.push());
    $('trial-btn').addEventListener('click', () => this.headlessTrial());
    this.applyPreset('paper');
    this.loadSchema_();
  }

  // Pushes of kind "actuator" (the paper's linear actuator) when the server's schema has them.
  async loadSchema_() {
    try {
      const api = await httpJson('GET', '/api/v1/openapi.json');
      const push = api?.components?.schemas?.Push?.properties ?? {};
      if (!(push.kind?.enum ?? []).includes('actuator')) return;
      this.actuator_ = true;
      const o = document.createElement('option');
      o.value = 'actuator';
      o.textContent = 'actuator (the paper\'s)';
      $('push-kind').appendChild(o);
      // The presets are actuator pushes: fill the panel again now that the kind exists.
      if (kPushPresets[$('push-preset').value]) this.applyPreset($('push-preset').value);
    } catch {
      // an older server: steady pushes only
    }
  }

  showKind_() {
    const actuator = $('push-kind').value === 'actuator';
    for (const e of document.querySelectorAll('#push-panel .actuator-only')) e.classList.toggle('hidden', !actuator);
    for (const id of ['push-force', 'push-force-range']) $(id).disabled = actuator;
  }

  applyPreset(name) {
    const p = kPushPresets[name];
    $('push-preset').value = p ? name : 'custom';
    if (!p) return;
    $('push-pose').value = p.pose;
    const kind = [...$('push-kind').options].some((o) => o.value === p.kind) ? p.kind : 'force';
    $('push-kind').value = kind;
    this.setHeading(p.heading_deg);
    $('push-force').value = String(p.force_N);
    $('push-force-range').value = String(p.force_N);
    $('push-speed').value = String(p.speed_mps);
    $('push-stroke').value = String(p.stroke_m);
    $('push-duration').value = String(kind === 'actuator' ? p.duration_s : p.force_duration_s);
    $('push-release').checked = p.release_on_trigger;
    this.showKind_();
    this.renderButton();
  }

  setHeading(h) {
    const v = Math.round(wrapDeg(h));
    $('push-heading').value = String(v);
    $('push-heading-range').value = String(v);
  }

  fields(heading_deg) {
    const h = heading_deg ?? Number($('push-heading').value);
    if ($('push-kind').value === 'actuator') {
      return { kind: 'actuator', heading_deg: h, speed_mps: Number($('push-speed').value), stroke_m: Number($('push-stroke').value),
        duration_s: Number($('push-duration').value), release_on_trigger: $('push-release').checked };
    }
    return { heading_deg: h, force_N: Number($('push-force').value), duration_s: Number($('push-duration').value),
      release_on_trigger: $('push-release').checked };
  }

  describe_(f) {
    const what = f.kind === 'actuator' ? `actuator ${f.speed_mps} m/s over ${f.stroke_m} m (out ≤ ${f.duration_s} s)` : `${f.force_N} N for ${f.duration_s} s`;
    return `${what} toward ${fmtHeading(f.heading_deg)}${f.release_on_trigger ? ', released on trigger' : ''}`;
  }

  // What Push will do now: plain, reset-first (not standing) or reset into another pose first.
  plan() {
    const phase = this.app_.live.latest?.controller?.phase ?? 'balancing';
    const pose = $('push-pose').value;
    if (pose !== this.app_.state.pose) return { kind: 'pose', pose, why: `the robot is in ${this.app_.state.pose}, the push needs ${pose}` };
    if (phase !== 'balancing') return { kind: 'reset_first', pose, why: `the robot is ${phase}` };
    return { kind: 'plain', pose };
  }

  renderButton() {
    const p = this.plan();
    const label = p.kind === 'plain' ? 'Push' : 'Reset and push';
    const note = p.kind === 'plain' ? '' : `${p.why}: Push resets it to ${p.pose} first.`;
    if (label === this.label_ && note === this.note_) return;  // no DOM write (and repaint) every tick
    this.label_ = label;
    this.note_ = note;
    for (const id of ['push-btn', 'fab-push']) $(id).textContent = label;
    $('push-note').textContent = note;
  }

  async push(heading_deg) {
    const app = this.app_;
    $('first-hint').classList.add('hidden');
    if (app.trials.replay) app.trials.stopReplay();
    if (heading_deg !== undefined) this.setHeading(heading_deg);
    const f = this.fields();
    const plan = this.plan();
    if (plan.kind === 'pose') {
      if (!(await app.sim.reset(plan.pose))) return null;
    } else if (plan.kind === 'reset_first') {
      f.reset_first = true;
      app.clearLive();
    }
    const r = await app.ui.op('push', f, (res) => `Push${res?.push_id !== undefined ? ` #${res.push_id}` : ''}: ${this.describe_(f)}` +
      `${plan.kind === 'plain' ? '' : ` (reset to ${plan.pose} first)`}`);
    this.renderButton();
    return r;
  }

  async headlessTrial() {
    const app = this.app_;
    $('trial-btn').disabled = true;
    const r = await app.ui.op('trial', { pose: $('push-pose').value, push: this.fields(), controller: app.strategy.fromPanel(),
      objects: app.objects.objects }, null, 120);
    $('trial-btn').disabled = false;
    if (r) {
      const hit = (r.request?.objects ?? []).length || (r.objects_hit ?? []).length ? `; objects hit: ${hitText(r)}` : '';
      app.ui.toast(`Headless trial #${r.id}: ${r.fell ? `fell toward ${fmtHeading(r.fall_heading_deg)}` : 'did not fall'}${hit}`, 'info');
      app.trials.remember(r);
      await app.trials.refresh();
    }
  }
}
