// Status panel: phase, chosen action, lean, default / predicted / target heading, time to fall,
// the push acting, auto's candidates (why it chose what it chose), the last fall against its
// target, and the recent events.
//
// Reads: snapshots (controller status; controller.candidates, a replayed trial's plan_candidates: [{action, predicted_heading_deg,
//   clearance_m, chosen}] once the server reports them), trial results, events.
// Writes: #status-panel, #auto-candidates, #last-fall, #event-log, #sim-clock.

import { $ } from './ui.js';
import { fmt, fmtHeading, headingDistanceDeg } from './frames.js';
import { hitText, pushText, strategyText, trialRecord } from './trial_fields.js';

export const StatusConfig = {
  eventLogLength: 8,
};

export class StatusPanel {
  constructor(app, config = StatusConfig) {
    this.app_ = app;
    this.config_ = { ...StatusConfig, ...config };
    this.events = [];
    this.lastFall = null;
  }

  // The candidates to show: the live controller's, or the replayed trial's.
  candidates_() {
    const r = this.app_.trials.replay;
    if (r) return r.trial.plan_candidates ?? [];
    return this.app_.live.latest?.controller?.candidates ?? [];
  }

  render() {
    const s = this.app_.live.latest;
    if (!s) return;
    const replay = this.app_.trials.replay;
    if (replay) {
      this.renderReplay_(replay, s);
      return;
    }
    const c = s.controller ?? {};
    const phase = c.phase ?? '—';
    const ph = $('st-phase');
    ph.textContent = phase;
    ph.dataset.phase = phase;
    // auto resolves at the trigger (to none too); shaping may be auto's choice (shaping_used).
    const used = c.action_used && c.action_used !== c.support_action ? ` → ${c.action_used}` : '';
    const acting = phase === 'acting' || phase === 'fallen' || phase === 'falling';
    const shaping = c.inertia_shaping || (acting && c.shaping_used);
    $('st-action').textContent = `${c.support_action ?? '—'}${acting ? used : ''}${shaping ? ' + inertia shaping' : ''}`;
    $('st-default').textContent = fmtHeading(c.default_heading_deg);
    $('st-lean').textContent = fmt(s.lean_deg, 1, '°');
    $('st-predicted').textContent = fmtHeading(c.predicted_heading_deg);
    $('st-target').textContent = fmtHeading(c.target_heading_deg);
    $('st-ttf').textContent = fmt(c.time_to_fall_s, 2, 's');
    $('st-push').textContent = s.push && s.push.active
      ? `${s.push.kind === 'actuator' ? `rod ${fmt(s.push.speed_mps, 2, 'm/s')}` : fmt(s.push.force_N, 1, 'N')} toward ${fmtHeading(s.push.heading_deg)}`
      : 'none';
    // A robot runs in real time on its own clock: no pause or speed to show.
    $('sim-clock').textContent = s.backend && s.backend !== 'sim'
      ? `robot t = ${fmt(s.time_s, 2, 's')}${s.profile ? ` · ${s.profile}` : ''}`
      : `sim t = ${fmt(s.time_s, 2, 's')} · ${s.paused ? 'paused' : 'running'} · ${fmt(s.speed, 2)}×${s.profile ? ` · ${s.profile}` : ''}`;
    this.renderCandidates_();
  }

  // A replay shows the replayed trial at the scrubbed time, not the live robot beside it: its
  // phase then (before the trigger, acting, fallen), its strategy, the lean of the replay's pose,
  // its headings, time to fall and push.
  renderReplay_(r, s) {
    const trial = r.trial;
    const t = r.t ?? 0;
    const trigger = trial.trigger_time_s, end = trial.fall_end_time_s;
    let phase = 'balancing';
    if (Number.isFinite(trigger) && t >= trigger) phase = 'acting';
    // The track ends at its last sample, a few ms before the fall's end.
    if (trial.fell && ((Number.isFinite(end) && t >= end) || t >= r.t1)) phase = 'fallen';
    const ph = $('st-phase');
    ph.textContent = `replay: ${phase}`;
    ph.dataset.phase = phase;
    $('st-action').textContent = strategyText(trial);
    $('st-default').textContent = fmtHeading(trial.default_heading_deg);
    $('st-lean').textContent = fmt(r.sample?.lean_deg, 1, '°');
    $('st-predicted').textContent = fmtHeading(trial.predicted_heading_deg);
    $('st-target').textContent = fmtHeading(trial.request?.controller?.target_heading_deg);
    $('st-ttf').textContent = fmt(trial.time_to_fall_s, 2, 's');
    $('st-push').textContent = pushText(trialRecord(trial));
    $('sim-clock').textContent = `replay t = ${fmt(t, 2, 's')} · live sim t = ${fmt(s.time_s, 2, 's')}`;
    this.renderCandidates_();
  }

  renderCandidates_() {
    const list = this.candidates_();
    const box = $('auto-candidates');
    const key = JSON.stringify(list);
    if (key === this.candidatesKey_) return;
    this.candidatesKey_ = key;
    box.classList.toggle('hidden', !list.length);
    const tbody = box.querySelector('tbody');
    tbody.textContent = '';
    list.forEach((c, i) => {
      const tr = document.createElement('tr');
      if (c.chosen) tr.classList.add('chosen');
      // The number labels the candidate's arrow in the 3D view; a shaped candidate says so (the
      // same action appears shaped and unshaped); one the planner does not trust, too.
      const action = `${c.action}${c.inertia_shaping ? ' + shaping' : ''}${c.trusted === false ? ' (untrusted)' : ''}`;
      for (const v of [String(i + 1), action, fmt(c.predicted_heading_deg, 0), fmt(c.clearance_m, 2), c.chosen ? '✔ chosen' : '']) {
        const td = document.createElement('td');
        td.textContent = v;
        tr.appendChild(td);
      }
      tbody.appendChild(tr);
    });
  }

  logEvent(ev) {
    const t = Number.isFinite(ev.t) ? ev.t : this.app_.live.latest?.time_s;
    const extra = ev.detail ? ` (${ev.detail})` : '';
    this.events.unshift(`t = ${fmt(t, 2, 's')}: ${ev.event.replaceAll('_', ' ')}${extra}`);
    this.events.length = Math.min(this.events.length, this.config_.eventLogLength);
    const ol = $('event-log');
    ol.textContent = '';
    for (const e of this.events) {
      const li = document.createElement('li');
      li.textContent = e;
      ol.appendChild(li);
    }
  }

  clearLastFall() {
    this.lastFall = null;
    $('last-fall').textContent = 'No fall yet: push the robot.';
    $('last-fall').dataset.measuredHeading = '';
  }

  // The result of the last live trial: measured vs predicted, the target and the error against it.
  setLastFall(r) {
    this.lastFall = r;
    const el = $('last-fall');
    const measured = r.fall_heading_deg;
    const predicted = r.predicted_heading_deg;
    const target = r.request?.controller?.target_heading_deg;
    const err = Number.isFinite(measured) && Number.isFinite(predicted) ? headingDistanceDeg(measured, predicted) : null;
    const terr = Number.isFinite(measured) && Number.isFinite(target) ? headingDistanceDeg(measured, target) : null;
    const hit = hitText(r);
    const id = r.id !== undefined ? ` (trial #${r.id})` : '';
    el.dataset.measuredHeading = Number.isFinite(measured) ? String(measured) : '';
    el.dataset.fell = String(r.fell ?? true);
    el.innerHTML = '';
    const lines = [
      [`Last fall${id}: `, r.fell === false ? 'did not fall' : `measured fall heading ${fmtHeading(measured)}`],
      ['Predicted: ', `${fmtHeading(predicted)}${err !== null ? ` (off by ${fmt(err, 1)}°)` : ''}`],
      ['Target: ', Number.isFinite(target) ? `${fmtHeading(target)}${terr !== null ? `, error ${fmt(terr, 1)}°` : ''}` : 'none'],
      ['Default (no action): ', fmtHeading(r.default_heading_deg)],
      ['Strategy: ', strategyText(r)],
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
  }
}
