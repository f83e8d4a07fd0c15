// 3D overlays of the fall mechanics, drawn in the world frame (z-up, inside the scene root).
//
// Reads: snapshots (support_polygon, cop, capture_point, com, controller.predicted/target
//   heading, push), body positions for the push arrow, replay tracks.
// Writes: three.js objects under the world root; each overlay toggles with setVisible(key).
// Parameters: OverlayConfig below (colours, sizes, trace length).

import * as THREE from 'three';
import { directionFromHeadingDeg } from './frames.js';

export const OverlayConfig = {
  traceMaxPoints: 4000,
  traceMinStep_m: 0.002,
  directionArrowLength_m: 0.45,
  pushArrowLength_m: 0.30,   // at pushArrowRefForce_N; scales with force
  pushArrowRefForce_N: 40,
  pushArrowBody: 'torso',
  markerRadius_m: 0.018,
  candidateLabelRadius_m: 0.2,   // auto's candidate labels, inside the other direction labels
  candidateLabelMerge_deg: 20,   // candidates predicted this close share one label
};

// Overlay keys, colours (CSS hex) and legend text; the page's legend is generated from this.
export const kOverlays = [
  { key: 'support', color: '#2f80ed', label: 'Support polygon' },
  { key: 'cop', color: '#e03131', label: 'Centre of pressure (CoP)' },
  { key: 'capture', color: '#ae3ec9', label: 'Capture point' },
  { key: 'com', color: '#f08c00', label: 'CoM + ground projection' },
  { key: 'trace', color: '#d9480f', label: 'CoM ground trace' },
  { key: 'default', color: '#868e96', label: 'Fall direction without action' },
  { key: 'predicted', color: '#fab005', label: 'Predicted fall direction' },
  { key: 'target', color: '#2b8a3e', label: 'Target fall direction' },
  { key: 'push', color: '#c92a2a', label: 'Push force (while acting)' },
  { key: 'candidates', color: '#0c8599', label: 'auto: candidates weighed (chosen: bold)' },
  { key: 'objects', color: '#868e96', label: 'Objects to avoid' },
  { key: 'fsr', color: '#1c7ed6', label: 'Foot pressure (FSR) bars' },
];

const kLift_m = { support: 0.003, cop: 0.005, capture: 0.006, com: 0.004, trace: 0.0035 };

function colorOf(key) {
  return new THREE.Color(kOverlays.find((o) => o.key === key).color);
}

function flatMaterial(key, opacity = 1) {
  return new THREE.MeshBasicMaterial({
    color: colorOf(key),
    transparent: opacity < 1,
    opacity,
    side: THREE.DoubleSide,
    depthWrite: opacity >= 1,
  });
}

// A small camera-facing text label (world units), for arrows whose colour alone would not say what they are.
export function labelSprite(text, color, height_m = 0.028) {
  const c = document.createElement('canvas');
  const ctx = c.getContext('2d');
  ctx.font = 'bold 40px system-ui, sans-serif';
  const w = Math.ceil(ctx.measureText(text).width) + 12;
  c.width = w;
  c.height = 52;
  ctx.font = 'bold 40px system-ui, sans-serif';
  ctx.fillStyle = 'rgba(255,255,255,0.8)';
  ctx.fillRect(0, 0, w, 52);
  ctx.fillStyle = color;
  ctx.textBaseline = 'middle';
  ctx.fillText(text, 6, 28);
  const tex = new THREE.CanvasTexture(c);
  tex.colorSpace = THREE.SRGBColorSpace;
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: tex, depthTest: false, transparent: true }));
  sprite.scale.set((height_m * w) / 52, height_m, 1);
  sprite.raycast = () => {};
  sprite.userData.label = text;
  return sprite;
}

// Headings (degrees) in clusters: sorted around the circle, a neighbour within merge_deg joins
// the cluster (across ±180° too). items: [{heading, ...}].
function clusterByHeading(items, merge_deg) {
  const norm = (h) => ((h % 360) + 360) % 360;
  const sorted = [...items].sort((a, b) => norm(a.heading) - norm(b.heading));
  const clusters = [];
  for (const it of sorted) {
    const last = clusters[clusters.length - 1];
    if (last && norm(it.heading) - norm(last[last.length - 1].heading) <= merge_deg) last.push(it);
    else clusters.push([it]);
  }
  if (clusters.length > 1) {
    const first = clusters[0], last = clusters[clusters.length - 1];
    if (norm(first[0].heading) + 360 - norm(last[last.length - 1].heading) <= merge_deg) clusters[0] = [...clusters.pop(), ...first];
  }
  return clusters;
}

function meanHeadingDeg(headings) {
  let x = 0, y = 0;
  for (const h of headings) {
    x += Math.cos(h / 57.29577951308232);
    y += Math.sin(h / 57.29577951308232);
  }
  return Math.atan2(y, x) * 57.29577951308232;
}

class GrowingLine {
  constructor(maxPoints, color, opacity = 1) {
    this.max_ = maxPoints;
    this.positions_ = new Float32Array(maxPoints * 3);
    this.geometry = new THREE.BufferGeometry();
    this.geometry.setAttribute('position', new THREE.BufferAttribute(this.positions_, 3));
    this.geometry.setDrawRange(0, 0);
    this.object = new THREE.Line(this.geometry, new THREE.LineBasicMaterial({ color, transparent: opacity < 1, opacity }));
    this.object.frustumCulled = false;
    this.count = 0;
  }

  clear() {
    this.count = 0;
    this.geometry.setDrawRange(0, 0);
  }

  // Sets all points at once: [[x, y, z], ...].
  set(points) {
    const n = Math.min(points.length, this.max_);
    for (let i = 0; i < n; i++) this.positions_.set(points[i], 3 * i);
    this.count = n;
    this.geometry.attributes.position.needsUpdate = true;
    this.geometry.setDrawRange(0, n);
  }

  push(p) {
    if (this.count >= this.max_) {
      // Drop the oldest half: amortised O(1), keeps the recent trace.
      const keep = Math.floor(this.max_ / 2);
      this.positions_.copyWithin(0, (this.count - keep) * 3, this.count * 3);
      this.count = keep;
    }
    this.positions_.set(p, 3 * this.count);
    this.count += 1;
    this.geometry.attributes.position.needsUpdate = true;
    this.geometry.setDrawRange(0, this.count);
  }

  last() {
    if (!this.count) return null;
    const i = 3 * (this.count - 1);
    return [this.positions_[i], this.positions_[i + 1], this.positions_[i + 2]];
  }
}

export class Overlays {
  constructor(root, config = OverlayConfig) {
    this.config_ = { ...OverlayConfig, ...config };
    this.group = new THREE.Group();
    this.group.name = 'Overlays';
    root.add(this.group);
    this.groups_ = {};
    for (const o of kOverlays) {
      const g = new THREE.Group();
      g.name = o.key;
      this.groups_[o.key] = g;
      this.group.add(g);
    }
    const r = this.config_.markerRadius_m;

    // Support polygon: outline + translucent fill.
    this.supportLine_ = new GrowingLine(64, colorOf('support'));
    this.supportLine_.object.renderOrder = 2;
    this.supportFill_ = new THREE.Mesh(new THREE.BufferGeometry(), flatMaterial('support', 0.22));
    this.groups_.support.add(this.supportLine_.object, this.supportFill_);

    // CoP: solid disc.
    this.cop_ = new THREE.Mesh(new THREE.CircleGeometry(r, 24), flatMaterial('cop'));
    this.groups_.cop.add(this.cop_);

    // Capture point: ring with a cross.
    this.capture_ = new THREE.Group();
    this.capture_.add(new THREE.Mesh(new THREE.RingGeometry(r * 0.9, r * 1.4, 32), flatMaterial('capture')));
    const crossGeom = new THREE.BufferGeometry().setFromPoints([
      new THREE.Vector3(-2 * r, 0, 0), new THREE.Vector3(2 * r, 0, 0),
      new THREE.Vector3(0, -2 * r, 0), new THREE.Vector3(0, 2 * r, 0),
    ]);
    this.capture_.add(new THREE.LineSegments(crossGeom, new THREE.LineBasicMaterial({ color: colorOf('capture') })));
    this.groups_.capture.add(this.capture_);

    // CoM: sphere at the CoM, disc on the floor, a vertical line between.
    this.comBall_ = new THREE.Mesh(new THREE.SphereGeometry(r * 1.1, 16, 12),
      new THREE.MeshBasicMaterial({ color: colorOf('com'), depthTest: false, transparent: true, opacity: 0.9 }));
    this.comBall_.renderOrder = 10;
    this.comGround_ = new THREE.Mesh(new THREE.CircleGeometry(r * 0.9, 24), flatMaterial('com'));
    this.comDrop_ = new GrowingLine(2, colorOf('com'), 0.8);
    this.groups_.com.add(this.comBall_, this.comGround_, this.comDrop_.object);

    // CoM ground trace.
    this.trace_ = new GrowingLine(this.config_.traceMaxPoints, colorOf('trace'));
    this.groups_.trace.add(this.trace_.object);

    // Direction arrows from the CoM ground projection.
    const L = this.config_.directionArrowLength_m;
    const zero = new THREE.Vector3();
    this.predicted_ = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), zero, L, colorOf('predicted'), 0.08, 0.05);
    this.target_ = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), zero, L * 0.85, colorOf('target'), 0.08, 0.05);
    this.default_ = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), zero, L * 0.7, colorOf('default'), 0.07, 0.045);
    this.groups_.default.add(this.default_);
    this.groups_.predicted.add(this.predicted_);
    this.groups_.target.add(this.target_);
    // Text at each arrow's head: colour is not the only cue.
    this.arrowLabels_ = new Map([
      [this.default_, [labelSprite('no action', '#495057'), L * 0.7]],
      [this.predicted_, [labelSprite('predicted', '#e67700'), L]],
      [this.target_, [labelSprite('target', '#2b8a3e'), L * 0.85]],
    ]);
    for (const [arrow, [label]] of this.arrowLabels_) arrow.parent.add(label);

    // Push arrow: points toward the push heading, its head at the pushed body.
    this.push_ = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), zero, 0.3, colorOf('push'), 0.07, 0.05);
    this.groups_.push.add(this.push_);

    // auto's candidates: one thin arrow per candidate action toward its predicted heading, the
    // chosen one long and bold; each labelled with its action (built in setCandidates).
    this.candidates_ = [];

    // Replay: the whole CoM ground track of the trial and a marker at the scrubber time.
    this.replayGroup = new THREE.Group();
    this.replayGroup.name = 'Replay';
    this.replayTrack_ = new GrowingLine(20000, new THREE.Color('#5f3dc4'));
    this.replayTrack3d_ = new GrowingLine(20000, new THREE.Color('#9775fa'), 0.7);
    this.replayMarker = new THREE.Mesh(new THREE.SphereGeometry(r * 1.3, 16, 12),
      new THREE.MeshBasicMaterial({ color: '#5f3dc4', depthTest: false, transparent: true }));
    this.replayMarker.renderOrder = 11;
    this.replayGround_ = new THREE.Mesh(new THREE.CircleGeometry(r * 1.2, 24), new THREE.MeshBasicMaterial({ color: '#5f3dc4' }));
    this.replayGroup.add(this.replayTrack_.object, this.replayTrack3d_.object, this.replayMarker, this.replayGround_);
    this.replayGroup.visible = false;
    this.group.add(this.replayGroup);

    // Markers on the floor sit under the soles: draw the overlays on top of the robot so that the
    // support polygon, CoP and capture point stay visible (objects stay solid, depth-tested).
    for (const [key, g] of Object.entries(this.groups_)) {
      if (key === 'objects') continue;
      g.traverse((o) => {
        if (!o.material) return;
        o.material.depthTest = false;
        o.material.transparent = true;
        o.renderOrder = key === 'support' ? 20 : 21;
      });
    }
    this.replayGroup.traverse((o) => {
      if (!o.material) return;
      o.material.depthTest = false;
      o.material.transparent = true;
      o.renderOrder = 22;
    });

    this.traceTime_s = null;
    this.visible_ = {};
    for (const o of kOverlays) this.setVisible(o.key, true);
    this.hideDynamic_();
  }

  // The group of one overlay (objects are managed by objects.js inside groups('objects')).
  groupOf(key) {
    return this.groups_[key];
  }

  setVisible(key, visible) {
    this.visible_[key] = visible;
    if (this.groups_[key]) this.groups_[key].visible = visible;
  }

  isVisible(key) {
    return !!this.visible_[key];
  }

  hideDynamic_() {
    this.cop_.visible = false;
    this.capture_.visible = false;
    this.predicted_.visible = false;
    this.default_.visible = false;
    this.target_.visible = false;
    this.push_.visible = false;
    for (const [label] of this.arrowLabels_.values()) label.visible = false;
  }

  clearTrace() {
    this.trace_.clear();
    this.traceTime_s = null;
  }

  // auto's candidates [{action, inertia_shaping, predicted_heading_deg, clearance_m, chosen}] from
  // the CoM ground point origin_W (or [] to hide them). Each arrow is labelled with its number in
  // the status panel's table (✔ the chosen one, with its clearance); candidates predicted within
  // candidateLabelMerge_deg of each other share one label ("✔4·9·2"): up to ten names at one
  // heading were unreadable on top of each other. The labels sit at candidateLabelRadius_m, inside
  // the no-action / predicted / target labels.
  setCandidates(list, origin_W) {
    const g = this.groups_.candidates;
    const o = origin_W ?? [0, 0];
    g.position.set(o[0], o[1], 0);  // the arrows start at the CoM ground point
    const key = JSON.stringify(list ?? []);
    if (key === this.candidatesKey_) return;
    this.candidatesKey_ = key;
    for (const c of [...this.candidates_, ...(this.candidateLabels_ ?? [])]) {
      c.traverse((q) => { q.geometry?.dispose(); q.material?.map?.dispose(); q.material?.dispose(); });
      c.removeFromParent();
    }
    this.candidates_ = [];
    this.candidateLabels_ = [];
    const shown = [];
    (list ?? []).forEach((c, i) => {
      if (!Number.isFinite(c.predicted_heading_deg)) return;
      const [dx, dy] = directionFromHeadingDeg(c.predicted_heading_deg);
      const L = this.config_.directionArrowLength_m * (c.chosen ? 1.0 : 0.65);
      const a = new THREE.ArrowHelper(new THREE.Vector3(dx, dy, 0), new THREE.Vector3(0, 0, 0.012), L,
        c.chosen ? '#0b7285' : '#66d9e8', c.chosen ? 0.09 : 0.05, c.chosen ? 0.06 : 0.03);
      const group = new THREE.Group();
      group.add(a);
      group.userData.action = c.action;
      group.userData.shaping = !!c.inertia_shaping;
      group.userData.number = i + 1;
      group.userData.chosen = !!c.chosen;
      g.add(group);
      this.candidates_.push(group);
      shown.push({ n: i + 1, chosen: !!c.chosen, heading: c.predicted_heading_deg, clearance_m: c.clearance_m });
    });
    for (const cluster of clusterByHeading(shown, this.config_.candidateLabelMerge_deg)) {
      cluster.sort((p, q) => (q.chosen - p.chosen) || (p.n - q.n));
      // The chosen one carries its predicted clearance (issue 15: the chosen direction and its
      // clearance in the overlay); the others' are in the status table.
      const chosen = cluster[0].chosen && Number.isFinite(cluster[0].clearance_m)
        ? ` ${cluster[0].clearance_m.toFixed(2)} m` : '';
      const text = cluster.map((c) => `${c.chosen ? '✔' : ''}${c.n}`).join('·') + chosen;
      const label = labelSprite(text, cluster[0].chosen ? '#0b7285' : '#1098ad');
      const [dx, dy] = directionFromHeadingDeg(meanHeadingDeg(cluster.map((c) => c.heading)));
      const R = this.config_.candidateLabelRadius_m;
      label.position.set(dx * R, dy * R, 0.03);
      label.userData.numbers = cluster.map((c) => c.n);
      g.add(label);
      this.candidateLabels_.push(label);
    }
    g.traverse((q) => {
      if (!q.material) return;
      q.material.depthTest = false;
      q.material.transparent = true;
      q.renderOrder = 23;
    });
  }

  candidateArrows() {
    return this.candidates_.map((c) => ({ action: c.userData.action, shaping: c.userData.shaping, number: c.userData.number, chosen: c.userData.chosen }));
  }

  // Every direction label shown (no action, predicted, target, auto's candidates): the sprites.
  directionLabels() {
    const visible = (o) => { for (let q = o; q; q = q.parent) if (!q.visible) return false; return true; };
    return [...[...this.arrowLabels_.values()].map(([label]) => label), ...(this.mergedLabels_?.values() ?? []),
      ...(this.candidateLabels_ ?? [])].filter(visible);
  }

  // Updates every live overlay from one (interpolated) snapshot.
  // bodyPosition(name) → world position of a body, for the push arrow.
  update(s, bodyPosition) {
    const lift = kLift_m;
    // Support polygon.
    const poly = Array.isArray(s.support_polygon) ? s.support_polygon.filter((p) => p && p.length >= 2) : [];
    if (poly.length >= 2) {
      const pts = poly.map((p) => [p[0], p[1], lift.support]);
      pts.push(pts[0]);
      this.supportLine_.set(pts);
      this.supportLine_.object.visible = true;
      if (poly.length >= 3) {
        const shape = new THREE.Shape(poly.map((p) => new THREE.Vector2(p[0], p[1])));
        this.supportFill_.geometry.dispose();
        this.supportFill_.geometry = new THREE.ShapeGeometry(shape);
        this.supportFill_.position.z = lift.support - 0.0005;
        this.supportFill_.visible = true;
      } else {
        this.supportFill_.visible = false;
      }
    } else {
      this.supportLine_.object.visible = false;
      this.supportFill_.visible = false;
    }

    // CoP (null when no foot touches the floor).
    if (Array.isArray(s.cop) && s.cop.length >= 2) {
      this.cop_.position.set(s.cop[0], s.cop[1], lift.cop);
      this.cop_.visible = true;
    } else {
      this.cop_.visible = false;
    }

    if (Array.isArray(s.capture_point) && s.capture_point.length >= 2) {
      this.capture_.position.set(s.capture_point[0], s.capture_point[1], lift.capture);
      this.capture_.visible = true;
    } else {
      this.capture_.visible = false;
    }

    const com = Array.isArray(s.com) && s.com.length >= 3 ? s.com : null;
    this.groups_.com.visible = this.visible_.com && !!com;
    if (com) {
      this.comBall_.position.set(com[0], com[1], com[2]);
      this.comGround_.position.set(com[0], com[1], lift.com);
      this.comDrop_.set([[com[0], com[1], lift.com], [com[0], com[1], com[2]]]);
      // Sim time going back is a reset: the trace starts again (no segment back to the old fall).
      if (Number.isFinite(s.time_s)) {
        if (this.traceTime_s !== null && s.time_s < this.traceTime_s) this.trace_.clear();
        this.traceTime_s = s.time_s;
      }
      const last = this.trace_.last();
      if (!last || Math.hypot(last[0] - com[0], last[1] - com[1]) >= this.config_.traceMinStep_m) {
        this.trace_.push([com[0], com[1], lift.trace]);
      }
    }

    const c = s.controller ?? {};
    const origin = com ? new THREE.Vector3(com[0], com[1], 0.008) : new THREE.Vector3(0, 0, 0.008);
    this.setArrow_(this.default_, origin.clone().setZ(0.006), c.default_heading_deg);
    this.setArrow_(this.predicted_, origin, c.predicted_heading_deg);
    this.setArrow_(this.target_, origin.clone().setZ(0.010), c.target_heading_deg);
    this.mergeArrowLabels_([[this.predicted_, c.predicted_heading_deg], [this.target_, c.target_heading_deg],
      [this.default_, c.default_heading_deg]]);

    // Push arrow while a push acts: head at the pushed body, pointing toward the push heading.
    const push = s.push;
    if (push && push.active && Number.isFinite(push.heading_deg)) {
      const at = Array.isArray(push.p_W_application) ? push.p_W_application : bodyPosition(push.body ?? this.config_.pushArrowBody);
      if (at) {
        const [dx, dy] = directionFromHeadingDeg(push.heading_deg);
        const len = this.config_.pushArrowLength_m *
          Math.max(0.4, Math.min(2.5, (push.force_N ?? this.config_.pushArrowRefForce_N) / this.config_.pushArrowRefForce_N));
        const dir = new THREE.Vector3(dx, dy, 0);
        const z = at[2];
        const tail = new THREE.Vector3(at[0] - dx * (len + 0.06), at[1] - dy * (len + 0.06), z);
        this.push_.position.copy(tail);
        this.push_.setDirection(dir);
        this.push_.setLength(len, 0.07, 0.05);
        this.push_.visible = true;
      } else {
        this.push_.visible = false;
      }
    } else {
      this.push_.visible = false;
    }
  }

  // Arrows pointing within candidateLabelMerge_deg of each other share one label at the longest
  // one's head ("predicted · target"): their own labels lay on top of each other.
  mergeArrowLabels_(arrows) {
    this.mergedLabels_ ??= new Map();
    for (const m of this.mergedLabels_.values()) m.visible = false;
    const items = arrows.filter(([a, h]) => a.visible && Number.isFinite(h)).map(([arrow, heading]) => ({ arrow, heading }));
    for (const cluster of clusterByHeading(items, this.config_.candidateLabelMerge_deg)) {
      if (cluster.length < 2) continue;
      const order = arrows.map(([a]) => a);
      cluster.sort((p, q) => order.indexOf(p.arrow) - order.indexOf(q.arrow));
      const anchor = this.arrowLabels_.get(cluster[0].arrow)[0];
      const text = cluster.map((q) => this.arrowLabels_.get(q.arrow)[0].userData.label).join(' · ');
      let merged = this.mergedLabels_.get(text);
      if (!merged) {
        merged = labelSprite(text, '#495057');
        merged.material.depthTest = false;
        merged.renderOrder = 21;
        this.mergedLabels_.set(text, merged);
      }
      if (merged.parent !== anchor.parent) anchor.parent.add(merged);
      merged.position.copy(anchor.position);
      merged.visible = true;
      for (const q of cluster) this.arrowLabels_.get(q.arrow)[0].visible = false;
    }
  }

  setArrow_(arrow, origin, heading_deg) {
    const [label, L] = this.arrowLabels_.get(arrow);
    if (heading_deg === null || heading_deg === undefined || !Number.isFinite(heading_deg)) {
      arrow.visible = false;
      label.visible = false;
      return;
    }
    const [dx, dy] = directionFromHeadingDeg(heading_deg);
    arrow.position.copy(origin);
    arrow.setDirection(new THREE.Vector3(dx, dy, 0));
    arrow.visible = true;
    label.position.set(origin.x + dx * (L + 0.05), origin.y + dy * (L + 0.05), 0.03);
    label.visible = true;
  }

  // Replay: track = [[t, x, y, z], ...] (com_track of a trial) or null to leave replay.
  setReplayTrack(track) {
    if (!track) {
      this.replayGroup.visible = false;
      this.replayTrack_.clear();
      this.replayTrack3d_.clear();
      return;
    }
    this.replayTrack_.set(track.map((r) => [r[1], r[2], 0.005]));
    this.replayTrack3d_.set(track.map((r) => [r[1], r[2], r[3]]));
    this.replayGroup.visible = true;
  }

  setReplayMarker(p) {
    if (!p) return;
    this.replayMarker.position.set(p[0], p[1], p[2]);
    this.replayGround_.position.set(p[0], p[1], 0.006);
  }
}
