// Objects to avoid (the paper's obstacles): cylinders on the floor, edited in the browser.
//
// Reads: `objects` of GET /api/v1/model or of the objects op's reply:
//   [{name, x_m, y_m, radius_m, height_m}].
// Writes: cylinders in the overlay group 'objects'; the full list via the WebSocket `objects` op
//   (the server's reply is the truth and is redrawn).
// Parameters: ObjectConfig (defaults of a new object).

import * as THREE from 'three';

export const ObjectConfig = {
  newRadius_m: 0.08,
  newHeight_m: 0.30,
  namePrefix: 'object',
};

export class ObjectLayer {
  constructor(group, connection, config = ObjectConfig) {
    this.config_ = { ...ObjectConfig, ...config };
    this.group = group;
    this.connection_ = connection;
    this.objects = [];
    this.hit_ = new Set();
    this.meshes_ = new Map();
    this.listeners_ = [];
    this.undo_ = [];  // lists before each change made here, most recent last
    this.queue_ = Promise.resolve();
  }

  get canUndo() {
    return this.undo_.length > 0;
  }

  onChange(fn) {
    this.listeners_.push(fn);
  }

  // Replaces the drawn objects by `objects` (from the server).
  set(objects) {
    this.objects = (objects ?? []).map((o) => ({ ...o }));
    this.redraw_();
    for (const fn of this.listeners_) fn(this.objects);
  }

  setHit(names) {
    this.hit_ = new Set(names ?? []);
    this.redraw_();
  }

  redraw_() {
    for (const m of this.meshes_.values()) {
      m.geometry.dispose();
      m.removeFromParent();
    }
    this.meshes_.clear();
    for (const o of this.objects) {
      const h = o.height_m > 0 ? o.height_m : this.config_.newHeight_m;
      const geometry = new THREE.CylinderGeometry(o.radius_m, o.radius_m, h, 32);
      geometry.rotateX(Math.PI / 2);  // along world z
      const hit = this.hit_.has(o.name);
      const mesh = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial({
        color: hit ? '#e03131' : '#adb5bd', roughness: 0.6, transparent: true, opacity: 0.85,
      }));
      mesh.position.set(o.x_m, o.y_m, h / 2);
      mesh.castShadow = true;
      mesh.receiveShadow = true;
      mesh.userData.objectName = o.name;
      this.group.add(mesh);
      this.meshes_.set(o.name, mesh);
    }
  }

  // Moves a drawn object without telling the server (during a drag).
  preview(name, x_m, y_m) {
    const m = this.meshes_.get(name);
    if (m) m.position.set(x_m, y_m, m.position.z);
  }

  uniqueName_() {
    const used = new Set(this.objects.map((o) => o.name));
    for (let i = 0; ; i++) {
      const n = `${this.config_.namePrefix}${i}`;
      if (!used.has(n)) return n;
    }
  }

  // Sends a new list to the server; resolves with the list the server holds. Changes run one at a
  // time, in order; the list before each goes on the undo stack (not when undoing).
  send_(objects, undoable = true) {
    const run = async () => {
      const before = this.objects.map((o) => ({ ...o }));
      const list = typeof objects === 'function' ? objects(this.objects) : objects;
      const result = await this.connection_.request('objects', { objects: list });
      if (undoable) this.undo_.push(before);
      if (this.undo_.length > 50) this.undo_.shift();
      this.set(result?.objects ?? list);
      return this.objects;
    };
    const p = this.queue_.then(run, run);
    this.queue_ = p.catch(() => {});
    return p;
  }

  // Restores the list before the last change made here.
  undo() {
    return this.send_(() => {
      const prev = this.undo_.pop();
      if (!prev) throw new Error('nothing to undo');
      this.undone_ = prev;
      return prev;
    }, false).catch((e) => {
      if (this.undone_) this.undo_.push(this.undone_);
      this.undone_ = null;
      throw e;
    }).then((r) => {
      this.undone_ = null;
      return r;
    });
  }

  add(x_m, y_m, radius_m = this.config_.newRadius_m, height_m = this.config_.newHeight_m) {
    return this.send_((list) => [...list, { name: this.uniqueName_(), x_m, y_m, radius_m, height_m }]);
  }

  move(name, x_m, y_m) {
    return this.send_((list) => list.map((o) => (o.name === name ? { ...o, x_m, y_m } : o)));
  }

  remove(name) {
    return this.send_((list) => list.filter((o) => o.name !== name));
  }

  clear() {
    return this.send_([]);
  }
}
