// Mouse and touch on the 3D view: drag on the robot to push it; in place mode (or with Shift) drag
// an object to move it and click the floor to place one. A plain click never changes the scene. Orbiting (left drag elsewhere), panning (right drag) and zooming
// (wheel) stay with OrbitControls.
//
// Reads: pointer events on the viewport; scene picking (scene3d.js).
// Writes: calls hooks.push(heading_deg) on a robot drag, objects.move/add; a drag arrow and a
//   hint label while dragging.
// Parameters: InteractionConfig below.

import * as THREE from 'three';
import { headingDegFromVector, headingName, fmt } from './frames.js';

export const InteractionConfig = {
  clickMaxMove_px: 5,
  clickMaxTime_ms: 400,
  minPushDrag_m: 0.03,
};

export class Interaction {
  // hooks: {push(heading_deg), canEditObjects(pointerEvent) → place mode on or Shift held,
  //         addObject(x_m, y_m, size), moveObject(name, x_m, y_m),
  //         newObjectSize() → {radius_m, height_m}, pushForceLabel() → string, isReplaying()}
  constructor(viewport, scene, overlays, objects, hooks, config = InteractionConfig) {
    this.config_ = { ...InteractionConfig, ...config };
    this.scene_ = scene;
    this.overlays_ = overlays;
    this.objects_ = objects;
    this.hooks_ = hooks;
    this.hint_ = document.getElementById('drag-hint');
    this.drag_ = null;
    this.arrow_ = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.1, 0xc92a2a, 0.05, 0.035);
    this.arrow_.visible = false;
    scene.root.add(this.arrow_);
    // Capture phase on the viewport: runs before OrbitControls' listener on the canvas.
    viewport.addEventListener('pointerdown', (e) => this.onDown_(e), { capture: true });
    viewport.addEventListener('pointermove', (e) => this.onMove_(e));
    viewport.addEventListener('pointerup', (e) => this.onUp_(e));
    viewport.addEventListener('pointercancel', () => this.cancel_());
    this.canvas_ = scene.canvas;
  }

  get dragging() {
    return this.drag_ !== null;
  }

  onDown_(e) {
    if (e.button !== 0 || e.target !== this.canvas_) return;
    this.down_ = { x: e.clientX, y: e.clientY, at: performance.now() };
    if (this.hooks_.isReplaying?.()) return;
    // An object under the pointer?
    if (this.overlays_.isVisible('objects') && this.hooks_.canEditObjects?.(e)) {
      const hits = this.scene_.pick(e, this.objects_.group);
      if (hits.length) {
        const name = hits[0].object.userData.objectName;
        const o = this.objects_.objects.find((q) => q.name === name);
        const grab = this.scene_.pointOnPlane(e, 0);
        if (o && grab) {
          // Keep the offset between the grab point and the centre while dragging.
          this.startDrag_(e, { kind: 'object', name, offset: [o.x_m - grab[0], o.y_m - grab[1]] });
          return;
        }
        return;
      }
    }
    const hit = this.scene_.pickRobot(e);
    if (hit) {
      this.startDrag_(e, { kind: 'push', from: hit.point_W, body: hit.body });
    }
  }

  startDrag_(e, drag) {
    this.drag_ = drag;
    this.scene_.controls.enabled = false;
    this.canvas_.setPointerCapture?.(e.pointerId);
    e.stopPropagation();
    e.preventDefault();
  }

  onMove_(e) {
    const d = this.drag_;
    if (!d) {
      this.hover_(e);
      return;
    }
    if (d.kind === 'object') {
      const q = this.scene_.pointOnPlane(e, 0);
      if (q) {
        const p = [q[0] + d.offset[0], q[1] + d.offset[1]];
        d.to = p;
        this.objects_.preview(d.name, p[0], p[1]);
        this.showHint_(e, `${d.name}: x ${fmt(p[0], 2)} m, y ${fmt(p[1], 2)} m`);
      }
    } else if (d.kind === 'push') {
      const p = this.scene_.pointOnPlane(e, d.from[2]);
      if (!p) return;
      d.to = p;
      const dx = p[0] - d.from[0], dy = p[1] - d.from[1];
      const len = Math.hypot(dx, dy);
      if (len < this.config_.minPushDrag_m) {
        this.arrow_.visible = false;
        this.showHint_(e, 'drag in the push direction');
        return;
      }
      this.arrow_.position.set(d.from[0], d.from[1], d.from[2]);
      this.arrow_.setDirection(new THREE.Vector3(dx / len, dy / len, 0));
      this.arrow_.setLength(Math.max(len, 0.06), 0.05, 0.035);
      this.arrow_.visible = true;
      const h = headingDegFromVector(dx, dy);
      this.showHint_(e, `push toward ${h.toFixed(0)}° (${headingName(h)}), ${this.hooks_.pushForceLabel?.() ?? ''}`);
    }
  }

  hover_(e) {
    if (e.target !== this.canvas_ || e.buttons) return;
    const onRobot = !this.hooks_.isReplaying?.() && this.scene_.pickRobot(e);
    this.canvas_.style.cursor = onRobot ? 'grab' : '';
  }

  async onUp_(e) {
    const d = this.drag_;
    this.drag_ = null;
    this.scene_.controls.enabled = true;
    this.arrow_.visible = false;
    this.hint_.classList.add('hidden');
    if (d) {
      if (d.kind === 'object' && d.to) {
        await this.hooks_.moveObject(d.name, d.to[0], d.to[1]);
      } else if (d.kind === 'push' && d.to) {
        const dx = d.to[0] - d.from[0], dy = d.to[1] - d.from[1];
        if (Math.hypot(dx, dy) >= this.config_.minPushDrag_m) this.hooks_.push?.(headingDegFromVector(dx, dy));
      }
      return;
    }
    // A click (no drag) on the floor places an object.
    const down = this.down_;
    this.down_ = null;
    if (!down || e.button !== 0 || e.target !== this.canvas_) return;
    const moved = Math.hypot(e.clientX - down.x, e.clientY - down.y);
    if (moved > this.config_.clickMaxMove_px || performance.now() - down.at > this.config_.clickMaxTime_ms) return;
    if (!this.hooks_.canEditObjects?.(e)) return;
    const p = this.scene_.pointOnPlane(e, 0);
    if (!p) return;
    const size = this.hooks_.newObjectSize?.() ?? {};
    await this.hooks_.addObject(p[0], p[1], size);
  }

  cancel_() {
    this.drag_ = null;
    this.scene_.controls.enabled = true;
    this.arrow_.visible = false;
    this.hint_.classList.add('hidden');
  }

  showHint_(e, text) {
    const r = this.canvas_.getBoundingClientRect();
    this.hint_.style.left = `${e.clientX - r.left}px`;
    this.hint_.style.top = `${e.clientY - r.top}px`;
    this.hint_.textContent = text;
    this.hint_.classList.remove('hidden');
  }
}
