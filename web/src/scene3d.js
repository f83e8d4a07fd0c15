// The 3D scene: robot geoms from GET /api/v1/model, floor, grid, labelled world axes, the robot's
// left/right feet marked, lights, shadows, an orbit camera (perspective) and an orthographic top
// view; a scale bar in metres.
//
// Reads: the model (bodies, geoms in the BODY frame), body poses in the WORLD frame (from the
//   stream or a replay), both z-up; see frames.js.
// Writes: the canvas; picking helpers (robot hit, floor point) for the controls.
// Parameters: SceneConfig below.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

export const SceneConfig = {
  floorHalfSize_m: 5,      // used when the model's plane has size 0 (MuJoCo: infinite)
  gridMinor_m: 0.1,
  gridMajor_m: 1.0,
  shadowMapSize_px: 2048,
  shadowHalfExtent_m: 1.5, // the light's shadow camera covers ±this around the robot
  followRootBody: 'torso',
  floorColor: '#dfe4e8',
  cameraStart_m: [1.1, -0.9, 0.65],  // world frame, looking at the robot
  targetStart_m: [0.05, 0.0, 0.25],
  topHalfHeight_m: 0.6,    // orthographic top view: half the visible height at zoom 1
  axisLength_m: 0.25,
  scaleBarTarget_px: 90,   // the scale bar is the nice length closest to this
  footLabelOffset_m: 0.07, // L/R labels beside the feet, outward
  stillEpsilon: 1e-5,      // pose change (m, quaternion units) below which nothing is redrawn
  idleRedraw_ms: 400,      // a redraw at least this often
};

// Text as a sprite that always faces the camera, about height_m tall.
function textSprite(text, color, height_m = 0.035) {
  const c = document.createElement('canvas');
  const ctx = c.getContext('2d');
  const font = 'bold 48px system-ui, sans-serif';
  ctx.font = font;
  const w = Math.ceil(ctx.measureText(text).width) + 16;
  c.width = w;
  c.height = 64;
  ctx.font = font;
  ctx.fillStyle = 'rgba(255,255,255,0.85)';
  ctx.fillRect(0, 0, w, 64);
  ctx.fillStyle = color;
  ctx.textBaseline = 'middle';
  ctx.fillText(text, 8, 34);
  const tex = new THREE.CanvasTexture(c);
  tex.colorSpace = THREE.SRGBColorSpace;
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: tex, depthTest: false, transparent: true }));
  sprite.scale.set((height_m * w) / 64, height_m, 1);
  sprite.renderOrder = 30;
  sprite.raycast = () => {};  // labels are not picked
  sprite.userData.label = text;
  return sprite;
}

function disposeTree(obj) {
  obj.traverse((o) => {
    o.geometry?.dispose();
    for (const m of [o.material, o.userData?.solidMaterial, o.userData?.ghostMaterial]) {
      if (!m) continue;
      m.map?.dispose();
      m.dispose();
    }
  });
}

// 1, 2, 5 × 10^k closest to x.
function niceLength(x) {
  const e = 10 ** Math.floor(Math.log10(x));
  const f = x / e;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * e;
}

const kNumSegments = 24;

function colorOf(rgba) {
  const c = new THREE.Color().setRGB(rgba?.[0] ?? 0.7, rgba?.[1] ?? 0.7, rgba?.[2] ?? 0.7, THREE.SRGBColorSpace);
  return c;
}

// three.js geometry of one MuJoCo geom (sizes per MuJoCo: sphere [r], capsule [r, half-length]
// along local z, cylinder [r, half-height] along local z, box half-sizes, ellipsoid radii,
// plane [hx, hy, spacing]); null for unsupported types.
export function geometryOfGeom(type, size, config = SceneConfig) {
  const s = size ?? [];
  switch (type) {
    case 'sphere':
      return new THREE.SphereGeometry(s[0], kNumSegments, kNumSegments / 2);
    case 'ellipsoid': {
      const g = new THREE.SphereGeometry(1, kNumSegments, kNumSegments / 2);
      g.scale(s[0], s[1] ?? s[0], s[2] ?? s[0]);
      return g;
    }
    case 'capsule': {
      const g = new THREE.CapsuleGeometry(s[0], 2 * (s[1] ?? 0), 8, kNumSegments);
      g.rotateX(Math.PI / 2);  // three's capsule is along y; MuJoCo's along z
      return g;
    }
    case 'cylinder': {
      const g = new THREE.CylinderGeometry(s[0], s[0], 2 * (s[1] ?? 0), kNumSegments);
      g.rotateX(Math.PI / 2);
      return g;
    }
    case 'box':
      return new THREE.BoxGeometry(2 * s[0], 2 * (s[1] ?? s[0]), 2 * (s[2] ?? s[0]));
    case 'plane': {
      const hx = s[0] > 0 ? s[0] : config.floorHalfSize_m;
      const hy = s[1] > 0 ? s[1] : config.floorHalfSize_m;
      return new THREE.PlaneGeometry(2 * hx, 2 * hy);  // in local xy, normal +z: as MuJoCo
    }
    default:
      return null;
  }
}

export class Scene3D {
  constructor(canvas, config = SceneConfig) {
    this.config_ = { ...SceneConfig, ...config };
    this.canvas = canvas;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.shadowMap.enabled = true;
    this.renderer.shadowMap.type = THREE.PCFShadowMap;
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xe8edf2);

    // World root: z-up world coordinates inside, y-up three.js outside (docs/architecture.md *Conventions*).
    this.root = new THREE.Group();
    this.root.name = 'WorldRoot';
    this.root.rotation.x = -Math.PI / 2;
    this.scene.add(this.root);

    this.perspective_ = new THREE.PerspectiveCamera(45, 1, 0.02, 100);
    const h = this.config_.topHalfHeight_m;
    this.ortho_ = new THREE.OrthographicCamera(-h, h, h, -h, 0.01, 50);
    this.camera = this.perspective_;
    this.camera.position.copy(this.toThree_(this.config_.cameraStart_m));
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.target.copy(this.toThree_(this.config_.targetStart_m));
    this.controls.enableDamping = true;
    this.controls.update();
    this.needsRender_ = true;
    this.follow = true;
    this.lastFollowPoint_ = null;

    this.addLights_();
    this.addGrid_();

    this.robot = new THREE.Group();  // one child group per body, named by body name
    this.robot.name = 'Robot';
    this.root.add(this.robot);
    this.bodyGroups = new Map();
    this.worldMeshes = [];
    this.pickPlane_ = new THREE.Plane(new THREE.Vector3(0, 1, 0), 0);  // three.js y-up floor
    this.raycaster_ = new THREE.Raycaster();
    this.ghost = false;  // robot drawn translucent (replay without body frames)
    this.view = 'iso';
    this.footLabels = [];
    this.needsRender_ = true;
    this.lastRender_ms_ = 0;
    this.onResize_();
    new ResizeObserver(() => this.onResize_()).observe(canvas.parentElement);
  }

  toThree_(p) {
    return new THREE.Vector3(p[0], p[2], -p[1]);
  }

  addLights_() {
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.2));
    const sun = new THREE.DirectionalLight(0xffffff, 2.0);
    sun.castShadow = true;
    sun.shadow.mapSize.set(this.config_.shadowMapSize_px, this.config_.shadowMapSize_px);
    const e = this.config_.shadowHalfExtent_m;
    Object.assign(sun.shadow.camera, { left: -e, right: e, top: e, bottom: -e, near: 0.1, far: 10 });
    sun.shadow.bias = -0.0005;
    this.sun = sun;
    this.sunOffset_ = new THREE.Vector3(1.5, 3.0, 1.0);  // three.js frame, relative to the target
    sun.position.copy(this.sunOffset_);
    this.scene.add(sun);
    this.scene.add(sun.target);
  }

  addGrid_() {
    const size = 2 * this.config_.floorHalfSize_m;
    const minor = new THREE.GridHelper(size, Math.round(size / this.config_.gridMinor_m), 0xb8c0c8, 0xc8d0d8);
    minor.position.y = 0.0005;
    minor.material.transparent = true;
    minor.material.opacity = 0.6;
    const major = new THREE.GridHelper(size, Math.round(size / this.config_.gridMajor_m), 0x7a8794, 0x7a8794);
    major.position.y = 0.001;
    this.scene.add(minor, major);
    // World axes at the origin: x red (forward), y green (left).
    // Labelled: colour is not the only cue.
    const axes = new THREE.Group();
    axes.name = 'WorldAxes';
    const L = this.config_.axisLength_m;
    const mk = (dir, color, label) => {
      const a = new THREE.ArrowHelper(new THREE.Vector3(...dir), new THREE.Vector3(0, 0, 0.002), L, color, 0.05, 0.03);
      axes.add(a);
      const t = textSprite(label, `#${new THREE.Color(color).getHexString()}`);
      t.position.set(dir[0] * (L + 0.06), dir[1] * (L + 0.06), 0.02);
      axes.add(t);
    };
    mk([1, 0, 0], 0xd04040, 'x forward');
    mk([0, 1, 0], 0x40a040, 'y left');
    this.root.add(axes);
    this.axes = axes;
  }

  onResize_() {
    this.needsRender_ = true;
    const parent = this.canvas.parentElement;
    const w = Math.max(1, parent.clientWidth);
    const h = Math.max(1, parent.clientHeight);
    this.renderer.setSize(w, h, false);
    this.perspective_.aspect = w / h;
    this.perspective_.updateProjectionMatrix();
    const hh = this.config_.topHalfHeight_m;
    Object.assign(this.ortho_, { left: (-hh * w) / h, right: (hh * w) / h, top: hh, bottom: -hh });
    this.ortho_.updateProjectionMatrix();
  }

  // Metres per CSS pixel at the orbit target (exact in the orthographic top view).
  metresPerPixel() {
    const h = Math.max(1, this.canvas.getBoundingClientRect().height);
    if (this.camera.isOrthographicCamera) return (this.ortho_.top - this.ortho_.bottom) / this.ortho_.zoom / h;
    const d = this.camera.position.distanceTo(this.controls.target);
    return (2 * d * Math.tan((this.perspective_.fov * Math.PI) / 360)) / h;
  }

  // A scale bar: {length_m, px} of a nice length near scaleBarTarget_px.
  scaleBar() {
    const mpp = this.metresPerPixel();
    const length_m = niceLength(mpp * this.config_.scaleBarTarget_px);
    return { length_m, px: length_m / mpp, exact: !!this.camera.isOrthographicCamera };
  }

  // GPU resources alive (three.js counts), for the browser tests.
  memory() {
    return { ...this.renderer.info.memory };
  }

  // Builds the robot and the floor from GET /api/v1/model; replaces a previous build.
  // Objects (model.objects) are static cylinder geoms of the world body in the server's model,
  // named `object:<name>`; they are drawn by objects.js (editable), so those geoms are skipped
  // here. (Models without geom names: world cylinders matching an object's x, y and radius.)
  buildFromModel(model) {
    const objects = model.objects ?? [];
    const isObjectGeom = (g) => (typeof g.name === 'string' && g.name !== ''
      ? g.name.startsWith('object:') || objects.some((o) => o.name === g.name)
      : g.type === 'cylinder' && objects.some((o) =>
        Math.abs((g.pos?.[0] ?? 0) - o.x_m) < 2e-3 && Math.abs((g.pos?.[1] ?? 0) - o.y_m) < 2e-3 &&
        Math.abs((g.size?.[0] ?? 0) - o.radius_m) < 2e-3));
    // Free the previous build's GPU buffers (geometries, materials, ghost copies).
    for (const g of this.bodyGroups.values()) {
      disposeTree(g);
      g.removeFromParent();
    }
    for (const m of this.worldMeshes) {
      disposeTree(m);
      m.removeFromParent();
    }
    this.footLabels = [];
    this.bodyGroups.clear();
    this.worldMeshes = [];
    const worldBodies = new Set(['world']);
    for (const b of model.bodies ?? []) {
      if (b.name === 'world' || b.parent === undefined || b.parent === null || b.parent === '') worldBodies.add(b.name);
    }
    let unsupported = 0;
    for (const geom of model.geoms ?? []) {
      const isWorld = worldBodies.has(geom.body);
      if (isWorld && isObjectGeom(geom)) continue;
      const rgba = geom.rgba ?? [0.7, 0.7, 0.7, 1];
      if (rgba[3] === 0) continue;
      const geometry = geometryOfGeom(geom.type, geom.size, this.config_);
      if (!geometry) {
        unsupported += 1;
        continue;
      }
      const isPlane = geom.type === 'plane';
      // The floor's look comes from a MuJoCo texture the API does not carry: draw it light and
      // let the grid show the metres.
      const material = isPlane
        ? new THREE.MeshStandardMaterial({ color: this.config_.floorColor, roughness: 0.95, metalness: 0 })
        : new THREE.MeshStandardMaterial({
            color: colorOf(rgba),
            roughness: 0.55,
            metalness: 0.05,
            transparent: rgba[3] < 1,
            opacity: rgba[3],
          });
      const mesh = new THREE.Mesh(geometry, material);
      const p = geom.pos ?? [0, 0, 0];
      const q = geom.quat ?? [1, 0, 0, 0];
      mesh.position.set(p[0], p[1], p[2]);
      mesh.quaternion.set(q[1], q[2], q[3], q[0]);
      mesh.name = geom.name ?? `${geom.body}:${geom.type}`;
      mesh.userData.body = geom.body;
      if (isPlane || isWorld) {
        mesh.receiveShadow = true;
        mesh.castShadow = !isPlane;
        if (isPlane) mesh.position.z -= 0.001;  // keep the grid visible on top
        this.root.add(mesh);
        this.worldMeshes.push(mesh);
        continue;
      }
      mesh.castShadow = true;
      mesh.receiveShadow = true;
      this.bodyGroup_(geom.body).add(mesh);
    }
    this.unsupportedGeoms = unsupported;
    this.addFootLabels_();
    this.needsRender_ = true;
  }

  // "L" and "R" beside the robot's feet: which side is its left in any view.
  addFootLabels_() {
    const names = [...this.bodyGroups.keys()];
    const foot = (side) => names.find((n) => new RegExp(`^${side}.*(ankle|foot|sole)`, 'i').test(n)) ??
      names.find((n) => new RegExp(`^${side === 'l' ? 'L' : 'R'}[A-Z].*Ankle`).test(n));
    for (const [side, text, sign] of [['l', 'L', 1], ['r', 'R', -1]]) {
      const name = foot(side);
      if (!name) continue;
      const t = textSprite(text, side === 'l' ? '#2b8a3e' : '#c92a2a', 0.04);
      t.position.set(0.0, sign * this.config_.footLabelOffset_m, 0.0);
      t.userData.side = text;
      this.bodyGroups.get(name).add(t);
      this.footLabels.push(t);
    }
  }

  bodyGroup_(name) {
    let g = this.bodyGroups.get(name);
    if (!g) {
      g = new THREE.Group();
      g.name = name;
      g.userData.body = name;
      this.robot.add(g);
      this.bodyGroups.set(name, g);
    }
    return g;
  }

  // Poses bodies from [{name, pos, quat (w,x,y,z)}] in the world frame.
  setBodyPoses(bodies) {
    const eps = this.config_.stillEpsilon;
    for (const b of bodies) {
      const g = this.bodyGroups.get(b.name);
      if (!g) continue;
      const p = g.position, q = g.quaternion;
      if (!this.needsRender_ && (Math.abs(p.x - b.pos[0]) > eps || Math.abs(p.y - b.pos[1]) > eps || Math.abs(p.z - b.pos[2]) > eps ||
        Math.abs(q.w - b.quat[0]) > eps || Math.abs(q.x - b.quat[1]) > eps || Math.abs(q.y - b.quat[2]) > eps || Math.abs(q.z - b.quat[3]) > eps)) {
        this.needsRender_ = true;
      }
      p.set(b.pos[0], b.pos[1], b.pos[2]);
      q.set(b.quat[1], b.quat[2], b.quat[3], b.quat[0]);
    }
  }

  // Something drawn changed (overlays, objects, visibility): render the next frame.
  markDirty() {
    this.needsRender_ = true;
  }

  // Draws the robot translucent (replay without body frames) or solid.
  setRobotGhost(ghost) {
    this.ghost = ghost;
    this.needsRender_ = true;
    this.robot.traverse((o) => {
      if (!o.isMesh) return;
      if (ghost) {
        if (!o.userData.solidMaterial) o.userData.solidMaterial = o.material;
        if (!o.userData.ghostMaterial) {
          o.userData.ghostMaterial = o.material.clone();
          o.userData.ghostMaterial.transparent = true;
          o.userData.ghostMaterial.opacity = 0.25;
          o.userData.ghostMaterial.depthWrite = false;
        }
        o.material = o.userData.ghostMaterial;
        o.castShadow = false;
      } else if (o.userData.solidMaterial) {
        o.material = o.userData.solidMaterial;
        o.castShadow = true;
      }
    });
  }

  // World position of a body (or null).
  bodyPosition(name) {
    const g = this.bodyGroups.get(name) ?? this.bodyGroups.values().next().value;
    return g ? [g.position.x, g.position.y, g.position.z] : null;
  }

  // Moves the camera with the robot: the orbit target follows the followed point horizontally.
  followPoint(p_W) {
    if (!this.follow || !p_W) {
      this.lastFollowPoint_ = null;
      return;
    }
    const now = this.toThree_([p_W[0], p_W[1], 0]);
    if (this.lastFollowPoint_) {
      const d = now.clone().sub(this.lastFollowPoint_);
      this.camera.position.add(d);
      this.controls.target.add(d);
    }
    this.lastFollowPoint_ = now;
  }

  // Perspective or the orthographic camera (the top view); OrbitControls follows the camera.
  useCamera_(ortho) {
    const cam = ortho ? this.ortho_ : this.perspective_;
    if (this.camera !== cam) {
      this.camera = cam;
      this.controls.object = cam;
      if (ortho) this.ortho_.zoom = 1;
      cam.updateProjectionMatrix();
    }
    this.controls.enableRotate = !ortho;
  }

  resetCamera() {
    this.useCamera_(false);
    this.view = 'iso';
    const c = this.bodyPosition(this.config_.followRootBody) ?? [0, 0, 0];
    const s = this.config_.cameraStart_m;
    const t = this.config_.targetStart_m;
    this.camera.position.copy(this.toThree_([c[0] + s[0], c[1] + s[1], s[2]]));
    this.controls.target.copy(this.toThree_([c[0] + t[0], c[1] + t[1], t[2]]));
    this.lastFollowPoint_ = null;
    this.controls.update();
    this.needsRender_ = true;
  }

  setView(name) {
    const c = this.bodyPosition(this.config_.followRootBody) ?? [0, 0, 0];
    const views = {
      top: [-0.0005, 0, 3.0],  // orthographic, from (almost exactly) above: forward = screen up, right = screen right
      front: [1.6, 0, 0.4],
      side: [0, -1.6, 0.4],
      iso: this.config_.cameraStart_m,
    };
    const v = views[name] ?? views.iso;
    this.view = views[name] ? name : 'iso';
    this.useCamera_(this.view === 'top');
    this.camera.position.copy(this.toThree_([c[0] + v[0], c[1] + v[1], v[2]]));
    this.controls.target.copy(this.toThree_([c[0], c[1], name === 'top' ? 0 : 0.3]));
    this.lastFollowPoint_ = null;
    this.controls.update();
    this.needsRender_ = true;
  }

  // Puts the camera at p_W looking at target_W (world frame).
  lookAt(p_W, target_W) {
    this.useCamera_(false);
    this.camera.position.copy(this.toThree_(p_W));
    this.controls.target.copy(this.toThree_(target_W));
    this.lastFollowPoint_ = null;
    this.controls.update();
    this.needsRender_ = true;
  }

  // Normalised device coordinates of a pointer event.
  ndc_(ev) {
    const r = this.canvas.getBoundingClientRect();
    return new THREE.Vector2(((ev.clientX - r.left) / r.width) * 2 - 1, -((ev.clientY - r.top) / r.height) * 2 + 1);
  }

  // First robot hit under the pointer: {body, point_W} or null.
  pickRobot(ev) {
    this.raycaster_.setFromCamera(this.ndc_(ev), this.camera);
    const hits = this.raycaster_.intersectObject(this.robot, true);
    if (!hits.length) return null;
    const p = this.root.worldToLocal(hits[0].point.clone());
    return { body: hits[0].object.userData.body, point_W: [p.x, p.y, p.z] };
  }

  // Objects of `group` under the pointer (three.js intersections).
  pick(ev, group) {
    this.raycaster_.setFromCamera(this.ndc_(ev), this.camera);
    return this.raycaster_.intersectObject(group, true);
  }

  // World point where the pointer ray meets the horizontal plane z = height_m (or null).
  pointOnPlane(ev, height_m = 0) {
    this.raycaster_.setFromCamera(this.ndc_(ev), this.camera);
    this.pickPlane_.constant = -height_m;
    const p = new THREE.Vector3();
    if (!this.raycaster_.ray.intersectPlane(this.pickPlane_, p)) return null;
    return [p.x, -p.z, p.y];
  }

  // Client (CSS pixel) coordinates of a world point.
  screenOf(p_W) {
    const v = this.toThree_(p_W).project(this.camera);
    const r = this.canvas.getBoundingClientRect();
    return { x: r.left + ((v.x + 1) / 2) * r.width, y: r.top + ((1 - v.y) / 2) * r.height };
  }

  // The page rectangle a camera-facing text sprite covers (its centre ± half its size along the
  // camera's right and up axes), for the browser tests' overlap checks.
  spriteRect(sprite) {
    this.camera.updateMatrixWorld();
    const c = sprite.getWorldPosition(new THREE.Vector3());
    const right = new THREE.Vector3().setFromMatrixColumn(this.camera.matrixWorld, 0).multiplyScalar(sprite.scale.x / 2);
    const up = new THREE.Vector3().setFromMatrixColumn(this.camera.matrixWorld, 1).multiplyScalar(sprite.scale.y / 2);
    const r = this.canvas.getBoundingClientRect();
    const xs = [], ys = [];
    for (const [a, b] of [[1, 1], [1, -1], [-1, 1], [-1, -1]]) {
      const v = c.clone().addScaledVector(right, a).addScaledVector(up, b).project(this.camera);
      xs.push(r.left + ((v.x + 1) / 2) * r.width);
      ys.push(r.top + ((1 - v.y) / 2) * r.height);
    }
    return { left: Math.min(...xs), right: Math.max(...xs), top: Math.min(...ys), bottom: Math.max(...ys) };
  }

  // Renders when something changed (camera, poses, markDirty) or every idleRedraw_ms: a still
  // robot costs almost nothing (software WebGL on a small machine stays responsive).
  render(now_ms = performance.now()) {
    const moved = this.controls.update();
    if (!moved && !this.needsRender_ && now_ms - this.lastRender_ms_ < this.config_.idleRedraw_ms) return;
    this.needsRender_ = false;
    this.lastRender_ms_ = now_ms;
    // Keep the shadow camera around the orbit target.
    this.sun.target.position.copy(this.controls.target);
    this.sun.position.copy(this.controls.target).add(this.sunOffset_);
    this.renderer.render(this.scene, this.camera);
  }
}
