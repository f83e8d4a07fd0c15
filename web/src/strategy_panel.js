// Fall strategy panel: support action, inertia shaping, fall control on/off, target heading
// (dial, field, "no target").
//
// Reads: GET /api/v1/controller, the controller op's reply. Writes: the `controller` op with the
//   full config (the last one read from the server, changed fields replaced).

import { $ } from './ui.js';
import { httpJson } from './connection.js';
import { HeadingDial } from './widgets.js';

export class StrategyPanel {
  constructor(app) {
    this.app_ = app;
    this.config = null;  // the controller config in force (the server's)
    this.dial = new HeadingDial($('target-dial'), (v) => {
      $('target-heading').value = String(v);
      this.send();
    });
    this.dial.setEnabled(!$('target-none').checked);
    $('target-heading').disabled = $('target-none').checked;
    for (const id of ['support-action', 'inertia-shaping', 'controller-enabled', 'target-heading']) {
      $(id).addEventListener('change', () => {
        if (id === 'target-heading') this.dial.set(Number($('target-heading').value), false);
        this.send();
      });
    }
    $('target-none').addEventListener('change', () => {
      const none = $('target-none').checked;
      this.dial.setEnabled(!none);
      $('target-heading').disabled = none;
      this.send();
    });
  }

  async load() {
    try {
      this.show(await httpJson('GET', '/api/v1/controller'));
    } catch (e) {
      this.app_.ui.toast(`Could not read the controller config: ${e.message}`);
    }
  }

  // Shows the config in force on the server.
  show(cfg) {
    if (!cfg) return;
    this.config = cfg;
    $('support-action').value = cfg.support_action;
    $('inertia-shaping').checked = !!cfg.inertia_shaping;
    $('controller-enabled').checked = cfg.enabled !== false;
    const none = cfg.target_heading_deg === null;
    $('target-none').checked = none;
    if (!none) {
      $('target-heading').value = String(cfg.target_heading_deg);
      this.dial.set(cfg.target_heading_deg, false);
    }
    this.dial.setEnabled(!none);
    $('target-heading').disabled = none;
    $('controller-config').textContent = `In force on the server: ${cfg.support_action}, inertia shaping ${cfg.inertia_shaping ? 'on' : 'off'}, ` +
      `target ${none ? 'none' : `${cfg.target_heading_deg}°`}, trigger at ${cfg.trigger_lean_deg}° lean` +
      `${cfg.enabled === false ? ', fall control OFF' : ''}.`;
  }

  fromPanel() {
    const none = $('target-none').checked;
    return {
      ...(this.config ?? {}),
      support_action: $('support-action').value,
      inertia_shaping: $('inertia-shaping').checked,
      target_heading_deg: none ? null : Number($('target-heading').value),
      enabled: $('controller-enabled').checked,
    };
  }

  async send() {
    const r = await this.app_.ui.op('controller', this.fromPanel());
    this.show(r ?? this.config);
  }
}
