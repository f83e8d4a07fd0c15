// Simulation panel: pause / resume, step, speed, robot profile, reset pose.
//
// Reads: snapshots (paused, speed, profile). Writes: WebSocket ops `sim`, `profile`, `reset`.

import { $ } from './ui.js';

export class SimPanel {
  constructor(app) {
    this.app_ = app;
    $('pause-btn').addEventListener('click', () => this.togglePause());
    $('step-btn').addEventListener('click', () => this.step());
    $('speed').addEventListener('change', () => app.ui.op('sim', { action: 'set_speed', speed: Number($('speed').value) }));
    $('profile').addEventListener('change', () => this.setProfile($('profile').value));
    for (const b of document.querySelectorAll('#sim-panel [data-pose]')) b.addEventListener('click', () => this.reset(b.dataset.pose));
  }

  async togglePause() {
    await this.app_.ui.op('sim', { action: this.app_.live.latest?.paused ? 'resume' : 'pause' });
  }

  // Advances a paused simulation by the panel's step count (a no-op while running: says so).
  async step() {
    if (!this.app_.live.latest?.paused) {
      this.app_.ui.toast('Step works while paused: press space (or Pause) first.', 'info');
      return;
    }
    await this.app_.ui.op('sim', { action: 'step', steps: Number($('step-count').value) });
  }

  async setProfile(name) {
    const r = await this.app_.ui.op('profile', { profile: name });
    if (r) this.app_.ui.toast(`Profile ${r.profile ?? name} in force: the simulation restarted (robot back in ${this.app_.state.pose}, t = 0).`, 'info');
  }

  // Resets into pose (default: the last one); resolves true on success.
  async reset(pose) {
    const app = this.app_;
    if (app.trials.replay) app.trials.stopReplay();
    const p = pose ?? app.state.pose;
    app.clearLive();
    const r = await app.ui.op('reset', { pose: p });
    if (r === null) return false;
    app.state.pose = p;
    app.push.renderButton();
    return true;
  }

  render(s) {
    $('pause-btn').textContent = s.paused ? 'Resume' : 'Pause';
    $('step-btn').disabled = !s.paused;
    const speed = $('speed');
    if (document.activeElement !== speed && Number.isFinite(s.speed)) {
      const match = [...speed.options].find((o) => Math.abs(Number(o.value) - s.speed) < 1e-6);
      if (match) speed.value = match.value;
    }
    const prof = $('profile');
    if (document.activeElement !== prof && s.profile && [...prof.options].some((o) => o.value === s.profile)) prof.value = s.profile;
  }
}
