// Overlays panel and the 3D view's legend: one toggle per overlay; objects to avoid (place mode,
// size of a new one, the list with ×, Remove all, Undo). Any object change rebuilds the server's
// scene and restarts the robot in its pose: the page says so.
//
// Reads: kOverlays, the object list. Writes: overlay visibility, #legend, #object-list; the
//   `objects` op (through ObjectLayer).

import { $ } from './ui.js';
import { fmt } from './frames.js';
import { kOverlays } from './overlays.js';

export class OverlayPanel {
  constructor(app) {
    this.app_ = app;
    for (const o of kOverlays) {
      const label = document.createElement('label');
      label.className = 'check';
      const cb = document.createElement('input');
      cb.type = 'checkbox';
      cb.checked = true;
      cb.id = `ov-${o.key}`;
      cb.addEventListener('change', () => {
        app.overlays.setVisible(o.key, cb.checked);
        app.scene.markDirty();
        if (o.key === 'fsr') $('fsr-box').classList.toggle('hidden', !cb.checked);
        this.renderLegend();
      });
      const sw = document.createElement('span');
      sw.className = 'swatch';
      sw.style.background = o.color;
      label.append(cb, sw, o.label);
      $('overlay-toggles').appendChild(label);
    }
    app.objects.onChange((list) => {
      this.renderObjects_(list);
      app.scene.markDirty();
    });
    $('objects-clear').addEventListener('click', () => this.change_(() => app.objects.clear(), 'Removed all objects'));
    $('objects-undo').addEventListener('click', () => this.undo());
    $('place-objects').addEventListener('change', () => this.renderPlaceMode_());
    this.renderLegend();
    this.renderPlaceMode_();
  }

  get placeMode() {
    return $('place-objects').checked;
  }

  setPlaceMode(on) {
    $('place-objects').checked = on;
    this.renderPlaceMode_();
  }

  renderPlaceMode_() {
    $('place-banner').classList.toggle('hidden', !this.placeMode);
    $('viewport').classList.toggle('placing', this.placeMode);
  }

  // Runs one object change; on success says that the simulation restarted.
  async change_(fn, what) {
    try {
      await fn();
      this.app_.ui.toast(`${what}: the simulation restarted (robot back in ${this.app_.state.pose}, t = 0).`, 'info');
    } catch (e) {
      this.app_.ui.toast(`${what.split(':')[0]} failed: ${e.apiMessage ?? e.message}`);
      this.app_.objects.set(this.app_.objects.objects);  // undo a drag preview
    }
    $('objects-undo').disabled = !this.app_.objects.canUndo;
  }

  add(x_m, y_m, size) {
    return this.change_(() => this.app_.objects.add(x_m, y_m, size.radius_m, size.height_m), `Placed an object at x ${fmt(x_m, 2)} m, y ${fmt(y_m, 2)} m`);
  }

  move(name, x_m, y_m) {
    return this.change_(() => this.app_.objects.move(name, x_m, y_m), `Moved ${name}`);
  }

  undo() {
    if (!this.app_.objects.canUndo) return Promise.resolve();
    return this.change_(() => this.app_.objects.undo(), 'Undid the last object change');
  }

  renderLegend() {
    const legend = $('legend');
    legend.textContent = '';
    for (const o of kOverlays) {
      if (!this.app_.overlays.isVisible(o.key)) continue;
      const d = document.createElement('div');
      d.innerHTML = `<span class="swatch" style="background:${o.color}"></span>`;
      d.append(o.label);
      legend.appendChild(d);
    }
    if (this.app_.trials.replay) {
      const d = document.createElement('div');
      d.innerHTML = '<span class="swatch" style="background:#5f3dc4"></span>';
      d.append('Replayed CoM track');
      legend.appendChild(d);
    }
    const g = document.createElement('div');
    g.className = 'muted';
    g.textContent = 'Grid: 0.1 m squares, 1 m lines; L / R: the robot\'s feet';
    legend.appendChild(g);
  }

  renderObjects_(list) {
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
      span.textContent = `${o.name}: x ${fmt(o.x_m, 2)} m, y ${fmt(o.y_m, 2)} m, r ${fmt(o.radius_m, 2)} m, h ${fmt(o.height_m, 2)} m`;
      const rm = document.createElement('button');
      rm.className = 'small';
      rm.textContent = '×';
      rm.title = `Remove ${o.name}`;
      rm.addEventListener('click', () => this.change_(() => this.app_.objects.remove(o.name), `Removed ${o.name}`));
      li.append(span, rm);
      ul.appendChild(li);
    }
    $('objects-undo').disabled = !this.app_.objects.canUndo;
  }
}
