// vdt's virtual space drawn with three.js from vdt's own draw lists: a
// "scene" message gives every solid's shape, size and colour (and each mesh's
// triangles in its own frame, the table, the default camera), then "state"
// messages give every solid's and mesh's pose, the outlines, the auxiliary
// lines and the status
// (docs/hand.md, "Messages"). Nothing here knows what a robot is: whatever vdt
// draws, the page draws. World W is Z up, lengths in metres, colours sRGB.
'use strict';

const token = new URLSearchParams(location.search).get('token') || '';
const THREE = await import('./three/three.module.js?token=' + encodeURIComponent(token));

const OUTLINE_MM = 3;            // outline band around an outlined solid [mm]
const CYLINDER_SEGMENTS = 32;    // facets of a cylinder's side
const SPHERE_SEGMENTS = 24;      // facets of a sphere around its axis
const BACKGROUND = [0.80, 0.84, 0.88];  // vdt render's clear colour (RenderOptions::background)
const LIGHT_DIRECTION_W = [0.35, -0.45, -1.0];  // vdt render's key light (RenderOptions)
const HEMISPHERE_INTENSITY = 1.1;  // the sky / ground light's intensity (white / 0x707070)
const KEY_INTENSITY = 1.6;         // the key light's intensity
const ORBIT_RAD_PER_PX = 0.008;  // orbit camera: turn per pixel dragged [rad]
const ZOOM_PER_WHEEL = 0.0015;   // orbit camera: distance factor per wheel unit
const XR_TABLE_HEIGHT_M = 0.75;  // the cell's table above the floor in a headset [m] (default)
const XR_DISTANCE_M = 0.45;      // the robot's base in front of the operator in a headset [m]
const LINE_FACETS = 8;           // facets of an auxiliary line's cylinder
const XR_M_PER_PX = 0.0005;      // an auxiliary line's width in a headset per width_px [m]
// Drawn pixels per CSS pixel on a software renderer: a quarter of the
// pixels. At 1280 x 720 under SwiftShader (docs/hand.md) a frame took 24 ms of
// CPU time with every pixel drawn, 11 with a quarter, 8 with nothing drawn.
const SOFTWARE_PIXEL_RATIO = 0.5;
const MIN_FRAME_MS = 1000 / 60;  // the view is drawn at most this often (60 frames/s) [ms]
const RENDER_SHARE = 0.25;       // ... and takes at most this share of the page's time,
const SOFTWARE_RENDER_SHARE = 0.08;  // or this with a software renderer, whose work (in the GPU
                                     // process) is several times the page's share measured here

THREE.Object3D.DEFAULT_UP.set(0, 0, 1);

const srgb = (c) => new THREE.Color().setRGB(c[0], c[1], c[2], THREE.SRGBColorSpace);

// One shape's unit geometry, centred on its frame G (a cylinder along G's
// z); a solid's instance scales it by its size (scaleOf).
function unitGeometry(shape) {
  if (shape === 'cylinder')
    return new THREE.CylinderGeometry(0.5, 0.5, 1, CYLINDER_SEGMENTS).rotateX(Math.PI / 2);
  if (shape === 'sphere')
    return new THREE.SphereGeometry(0.5, SPHERE_SEGMENTS, SPHERE_SEGMENTS / 2);
  return new THREE.BoxGeometry(1, 1, 1);
}

// The scale of a solid's unit geometry, grown by `grow` [m] on each axis: a
// box's size; a cylinder's diameter (size x) and length (size z); a sphere's diameter.
function scaleOf(solid, grow, out) {
  const [sx, sy, sz] = solid.size;
  if (solid.shape === 'cylinder') return out.set(sx + grow, sx + grow, sz + grow);
  if (solid.shape === 'sphere') return out.set(sx + grow, sx + grow, sx + grow);
  return out.set(sx + grow, sy + grow, sz + grow);
}

// Diffuse (Lambert) shading lit per vertex: the hemisphere and key lights of
// the constructor, computed as three.js's MeshLambertMaterial computes them
// per pixel (diffuse / pi times the irradiance), which with these lights
// differs only inside a curved face. A software renderer (SwiftShader) draws
// it several times faster. Instances scale the unit shapes; vertex colours
// (the meshes' triangles) multiply the colour.
const LAMBERT_VERTEX = `
#include <common>
uniform vec3 diffuse, sky, ground, keyColor, keyDirection, up;
varying vec3 vShade;
void main() {
  vec3 n = normal;
  mat4 model = modelMatrix;
#ifdef USE_INSTANCING
  mat3 im = mat3(instanceMatrix);
  n /= vec3(dot(im[0], im[0]), dot(im[1], im[1]), dot(im[2], im[2]));
  n = im * n;
  model = modelMatrix * instanceMatrix;
#endif
  n = normalize(mat3(modelMatrix) * n);
  vec3 base = diffuse;
#ifdef USE_INSTANCING_COLOR
  base *= instanceColor;
#endif
#ifdef USE_COLOR
  base *= color;
#endif
  vec3 irradiance = mix(ground, sky, 0.5 * dot(n, up) + 0.5) + max(dot(n, keyDirection), 0.0) * keyColor;
  vShade = base * irradiance * RECIPROCAL_PI;
  gl_Position = projectionMatrix * viewMatrix * model * vec4(position, 1.0);
}`;
const LAMBERT_FRAGMENT = `
uniform float opacity;
varying vec3 vShade;
void main() {
  gl_FragColor = vec4(vShade, opacity);
#include <colorspace_fragment>
}`;

// The lights (as the constructor adds them for the headset's hands), shared
// by every material lambertOf makes.
const LIGHTS = {
  sky: new THREE.Color(0xffffff).multiplyScalar(HEMISPHERE_INTENSITY),
  ground: new THREE.Color(0x707070).multiplyScalar(HEMISPHERE_INTENSITY),
  keyColor: new THREE.Color(0xffffff).multiplyScalar(KEY_INTENSITY),
  keyDirection: new THREE.Vector3(...LIGHT_DIRECTION_W).negate().normalize(),
  up: new THREE.Vector3(0, 0, 1),
};

// The material of a solid of colour `color` (sRGB with alpha; white for
// instances, which carry their own colour), with vertex colours or not.
function lambertOf(color, vertexColors = false) {
  const uniforms = { diffuse: { value: srgb(color) }, opacity: { value: color[3] } };
  for (const [name, value] of Object.entries(LIGHTS)) uniforms[name] = { value };
  const m = new THREE.ShaderMaterial({
    uniforms, vertexShader: LAMBERT_VERTEX, fragmentShader: LAMBERT_FRAGMENT, vertexColors,
  });
  if (color[3] < 1) { m.transparent = true; m.depthWrite = false; }
  return m;
}

// Whether WebGL runs on a software renderer (SwiftShader, llvmpipe).
function softwareRenderer() {
  const gl = document.createElement('canvas').getContext('webgl2');
  if (!gl) return true;
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const name = info ? String(gl.getParameter(info.UNMASKED_RENDERER_WEBGL)) : '';
  gl.getExtension('WEBGL_lose_context')?.loseContext();
  return /swiftshader|llvmpipe|software/i.test(name);
}

// The auxiliary lines as thin cylinders, width_px wide on the screen at
// their middle (WebGL draws its lines 1 px wide whatever the width): one
// instanced mesh, its instances refitted to the camera before each frame,
// grown (doubled) only when a state has more lines than it holds.
class Lines {
  constructor(parent) {
    this.parent = parent;
    this.lines = [];
    this.mesh = null;
    this.grow(16);
  }

  grow(capacity) {
    if (this.mesh) { this.parent.remove(this.mesh); this.mesh.dispose(); }
    const unit = new THREE.CylinderGeometry(1, 1, 1, LINE_FACETS, 1, true);  // along y, radius 1, length 1
    this.mesh = new THREE.InstancedMesh(unit, new THREE.MeshBasicMaterial(), capacity);
    this.mesh.frustumCulled = false;
    this.mesh.count = 0;
    this.capacity = capacity;
    this.parent.add(this.mesh);
  }

  // A state's lines: [ax, ay, az, bx, by, bz, width_px, r, g, b, a] each.
  set(lines) {
    if (lines.length > this.capacity) this.grow(Math.max(lines.length, 2 * this.capacity));
    this.lines = lines;
    this.mesh.count = lines.length;
    const c = new THREE.Color();
    lines.forEach((l, i) => this.mesh.setColorAt(i, c.setRGB(l[7], l[8], l[9], THREE.SRGBColorSpace)));
    if (this.mesh.instanceColor) this.mesh.instanceColor.needsUpdate = true;
  }

  // Each line's cylinder for `camera` drawing `heightPx` pixels high; in a
  // headset (camera null), XR_M_PER_PX a pixel of width.
  fit(camera, heightPx) {
    const a = new THREE.Vector3(), b = new THREE.Vector3(), mid = new THREE.Vector3();
    const q = new THREE.Quaternion(), scale = new THREE.Vector3(), m = new THREE.Matrix4();
    const along = new THREE.Vector3(), Y = new THREE.Vector3(0, 1, 0);
    const perPx = camera ? 2 * Math.tan(camera.fov * Math.PI / 360) / heightPx : 0;
    this.lines.forEach((l, i) => {
      a.set(l[0], l[1], l[2]); b.set(l[3], l[4], l[5]);
      mid.addVectors(a, b).multiplyScalar(0.5);
      along.subVectors(b, a);
      const length = along.length();
      q.setFromUnitVectors(Y, length > 0 ? along.divideScalar(length) : Y);
      const mPerPx = camera ? perPx * camera.position.distanceTo(mid) : XR_M_PER_PX;
      const r = 0.5 * l[6] * mPerPx;
      this.mesh.setMatrixAt(i, m.compose(mid, q, scale.set(r, length, r)));
    });
    this.mesh.instanceMatrix.needsUpdate = true;
  }
}

export class Cell {
  // Draws into `canvas`; `onStatus(status)` gets each state's status.
  // `pixelRatio`: drawn pixels per CSS pixel (default 1, SOFTWARE_PIXEL_RATIO
  // on a software renderer).
  constructor(canvas, onStatus, pixelRatio = null) {
    this.canvas = canvas;
    this.onStatus = onStatus || (() => {});
    // The view keeps its size in CSS pixels whatever the pixels drawn.
    if (!canvas.style.width) { canvas.style.width = canvas.width + 'px'; canvas.style.height = canvas.height + 'px'; }
    this.cssSize = [canvas.width, canvas.height];
    // Multisampling only on a GPU: a software renderer (SwiftShader) is
    // several times slower with it; and there fewer pixels (its time goes
    // into filling them: the table alone took most of a frame).
    this.software = softwareRenderer();
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: !this.software, preserveDrawingBuffer: true });
    this.pixelRatio = pixelRatio || (this.software ? SOFTWARE_PIXEL_RATIO : 1);
    this.renderer.setPixelRatio(this.pixelRatio);
    this.renderer.outputColorSpace = THREE.SRGBColorSpace;
    this.three = new THREE.Scene();
    this.three.background = srgb(BACKGROUND);
    this.three.add(new THREE.HemisphereLight(0xffffff, 0x707070, HEMISPHERE_INTENSITY));
    const key = new THREE.DirectionalLight(0xffffff, KEY_INTENSITY);
    key.position.set(-LIGHT_DIRECTION_W[0], -LIGHT_DIRECTION_W[1], -LIGHT_DIRECTION_W[2]);
    this.three.add(key);
    this.world = new THREE.Group();  // W: the cell, placed 1:1 in a headset
    this.three.add(this.world);
    this.solids = [];     // [{solid, instances, index, mesh, outline}] in the scene message's order
    this.meshes = [];     // a THREE.Mesh a mesh of the scene message, in its order
    this.shapes = {};     // shape name: {mesh (instanced), count} of the opaque solids
    this.lines = null;
    this.camera = new THREE.PerspectiveCamera(40, canvas.width / canvas.height, 0.01, 20);
    this.orbit = { target: new THREE.Vector3(0, 0.2, 0.3), dragging: false };
    this.frameMs = [];     // CPU time of the last renders [ms]
    this.frames = 0;       // renders since the figures were last read
    this.dirty = true;     // something changed since the last render
    this.fullRate = false; // draw every animation frame (spin mode: the frame-rate figure)
    this.lastRender = -Infinity;  // when the last render began [ms]
    this.scenes = 0;       // scene messages drawn
    this.states = 0;       // state messages drawn
    this.xrTableHeight = XR_TABLE_HEIGHT_M;  // the table above a headset's floor [m]
    this.hands = new THREE.Group();  // a headset's tracked hands (joint spheres)
    this.three.add(this.hands);
    this.bindOrbit();
  }

  // A "scene" message: the solids, meshes, table and camera, built anew.
  // The opaque solids are drawn as one instanced mesh a shape (a few draw
  // calls in all: a software renderer pays for each); a translucent one (the
  // grasp zone) as a mesh of its own, drawn after them.
  setScene(message) {
    for (const child of [...this.world.children]) {
      this.world.remove(child);
      child.traverse((o) => { if (o.geometry) o.geometry.dispose(); if (o.material) o.material.dispose(); });
    }
    this.shapes = {};
    for (const solid of message.solids) {
      if (solid.color[3] < 1) continue;
      const shape = this.shapes[solid.shape] || (this.shapes[solid.shape] = { count: 0 });
      shape.count++;
    }
    for (const [name, shape] of Object.entries(this.shapes)) {
      shape.mesh = new THREE.InstancedMesh(unitGeometry(name), lambertOf([1, 1, 1, 1]), shape.count);
      shape.mesh.frustumCulled = false;  // its instances move
      shape.count = 0;
      this.world.add(shape.mesh);
    }
    this.solids = message.solids.map((solid) => this.addSolid(solid));
    for (const shape of Object.values(this.shapes)) shape.mesh.instanceColor.needsUpdate = true;
    if (message.table) this.addTable(message.table);
    if (message.triangles.positions.length) this.addTriangles(message.triangles);
    this.meshes = (message.meshes || []).map((mesh) => this.addMesh(mesh));
    this.lines = new Lines(this.world);
    if (this.scenes++ === 0) this.setCamera(message.camera);
    this.changed();
  }

  // A solid: an instance of its shape's mesh, or (translucent) a mesh of
  // its own; and its outline: the solid grown by OUTLINE_MM, its back faces
  // only, drawn in the outline's colour behind the solid (hidden unless
  // outlined).
  addSolid(solid) {
    const record = { solid, mesh: null, instances: null, index: -1 };
    if (solid.color[3] < 1) {
      record.mesh = new THREE.Mesh(unitGeometry(solid.shape), lambertOf(solid.color));
      scaleOf(solid, 0, record.mesh.scale);
      this.world.add(record.mesh);
    } else {
      const shape = this.shapes[solid.shape];
      record.instances = shape.mesh;
      record.index = shape.count++;
      shape.mesh.setColorAt(record.index, srgb(solid.color));
    }
    record.outline = new THREE.Mesh(record.instances ? record.instances.geometry : record.mesh.geometry,
      new THREE.MeshBasicMaterial({ side: THREE.BackSide }));
    record.outline.matrixAutoUpdate = false;
    record.outline.visible = false;
    this.world.add(record.outline);
    return record;
  }

  addTable(table) {
    const [w, h] = table.size_xy;
    const plane = new THREE.Mesh(new THREE.PlaneGeometry(w, h), lambertOf(table.color));
    plane.position.set(table.center_xy[0], table.center_xy[1], 0);
    this.world.add(plane);
    if (table.grid_spacing > 0) {
      const points = [];
      const [x0, y0] = [table.center_xy[0] - w / 2, table.center_xy[1] - h / 2];
      for (let x = Math.ceil(x0 / table.grid_spacing) * table.grid_spacing; x <= x0 + w; x += table.grid_spacing)
        points.push(x, y0, 1e-4, x, y0 + h, 1e-4);
      for (let y = Math.ceil(y0 / table.grid_spacing) * table.grid_spacing; y <= y0 + h; y += table.grid_spacing)
        points.push(x0, y, 1e-4, x0 + w, y, 1e-4);
      const grid = new THREE.BufferGeometry();
      grid.setAttribute('position', new THREE.Float32BufferAttribute(points, 3));
      this.world.add(new THREE.LineSegments(grid, new THREE.LineBasicMaterial({ color: srgb(table.grid_color) })));
    }
  }

  addTriangles(triangles) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(triangles.positions, 3));
    const colors = [];
    for (let i = 0; i < triangles.colors.length; i += 3) {
      const c = srgb(triangles.colors.slice(i, i + 3));
      for (let k = 0; k < 3; ++k) colors.push(c.r, c.g, c.b);  // each corner of the triangle
    }
    geometry.setAttribute('color', new THREE.Float32BufferAttribute(colors, 3));
    geometry.computeVertexNormals();
    this.world.add(new THREE.Mesh(geometry, lambertOf([1, 1, 1, 1], true)));
  }

  // A mesh: its triangles in its own frame, built once a scene (flat
  // normals); each state sets its matrix (setState).
  addMesh(mesh) {
    const indexed = new THREE.BufferGeometry();
    indexed.setAttribute('position', new THREE.Float32BufferAttribute(mesh.vertices, 3));
    indexed.setIndex(mesh.triangles);
    const geometry = indexed.toNonIndexed();
    indexed.dispose();
    geometry.computeVertexNormals();
    const object = new THREE.Mesh(geometry, lambertOf([...mesh.color.slice(0, 3), 1]));
    object.matrixAutoUpdate = false;
    this.world.add(object);
    return object;
  }

  // The default camera of the scene message (vdt render's iso view).
  setCamera(camera) {
    this.camera.fov = camera.fov_y_deg;
    this.camera.near = camera.near;
    this.camera.far = camera.far;
    this.camera.up.set(...camera.up);
    this.camera.position.set(...camera.eye);
    this.orbit.target.set(...camera.target);
    this.camera.lookAt(this.orbit.target);
    this.camera.updateProjectionMatrix();
  }

  // A "state" message: poses (of the solids, then of the meshes), outlines,
  // lines; then drawn at once (a
  // screenshot taken without animation frames shows it).
  setState(message) {
    const poses = message.poses;
    const p = new THREE.Vector3(), q = new THREE.Quaternion(), scale = new THREE.Vector3();
    const m = new THREE.Matrix4();
    for (let i = 0; i < this.solids.length; ++i) {
      const k = 7 * i;
      const record = this.solids[i];
      p.set(poses[k], poses[k + 1], poses[k + 2]);
      q.set(poses[k + 4], poses[k + 5], poses[k + 6], poses[k + 3]);
      if (record.instances) record.instances.setMatrixAt(record.index, m.compose(p, q, scaleOf(record.solid, 0, scale)));
      else { record.mesh.position.copy(p); record.mesh.quaternion.copy(q); }
      record.outline.matrix.compose(p, q, scaleOf(record.solid, 2e-3 * OUTLINE_MM, scale));
      record.outline.visible = false;
    }
    for (const shape of Object.values(this.shapes || {})) shape.mesh.instanceMatrix.needsUpdate = true;
    const meshPoses = message.mesh_poses || [];
    this.meshes.forEach((mesh, i) => {
      const k = 7 * i;
      if (k + 6 >= meshPoses.length) return;
      p.set(meshPoses[k], meshPoses[k + 1], meshPoses[k + 2]);
      q.set(meshPoses[k + 4], meshPoses[k + 5], meshPoses[k + 6], meshPoses[k + 3]);
      mesh.matrix.compose(p, q, scale.set(1, 1, 1));
      mesh.matrixWorldNeedsUpdate = true;
    });
    for (const [i, r, g, b] of message.outlines) {
      if (!this.solids[i]) continue;
      this.solids[i].outline.visible = true;
      this.solids[i].outline.material.color = srgb([r, g, b]);
    }
    if (this.lines) this.lines.set(message.lines);
    this.states++;
    this.onStatus(message.status);
    this.changed();
  }

  // Something to draw: at once when the last frame is long enough ago
  // (due()), else at a later animation frame; so a page without animation
  // frames (a screenshot's virtual time) shows the latest state, and a slow
  // renderer (SwiftShader on a loaded machine) leaves the page time to send.
  changed() {
    this.dirty = true;
    if (this.due()) this.render();
  }

  // Each animation frame: draws when something changed and a frame is due.
  animate() {
    if (this.dirty && this.due()) this.render();
  }

  // A frame is due MIN_FRAME_MS after the last, or later when frames are
  // slow: at most RENDER_SHARE of the time goes to drawing.
  due() {
    const s = [...this.frameMs].sort((a, b) => a - b);
    const typical = s.length ? s[Math.floor(s.length / 2)] : 0;
    if (this.fullRate) return true;
    const share = this.software ? SOFTWARE_RENDER_SHARE : RENDER_SHARE;
    return performance.now() - this.lastRender >= Math.max(MIN_FRAME_MS, typical / share);
  }

  // Draws one frame.
  render() {
    if (this.renderer.xr.isPresenting) return;  // the headset's frame loop draws
    // The view's size in CSS pixels (as made before it is laid out).
    const w = this.canvas.clientWidth || this.cssSize[0], h = this.canvas.clientHeight || this.cssSize[1];
    const size = this.renderer.getSize(new THREE.Vector2());
    if (size.x !== w || size.y !== h) this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    const start = performance.now();
    this.lastRender = start;
    this.dirty = false;
    if (this.lines) this.lines.fit(this.camera, h);
    this.renderer.render(this.three, this.camera);
    this.frameMs.push(performance.now() - start);
    if (this.frameMs.length > 120) this.frameMs.shift();
    this.frames++;
  }

  // Where the W point p lands in the view [CSS px] (x right, y down), for tests.
  project(p) {
    const v = new THREE.Vector3(...p).applyMatrix4(this.world.matrixWorld).project(this.camera);
    const size = this.renderer.getSize(new THREE.Vector2());
    return [(v.x + 1) / 2 * size.x, (1 - v.y) / 2 * size.y];
  }

  // Turns the camera about the target by `rad` (the page's spin mode).
  spin(rad) {
    const offset = this.camera.position.clone().sub(this.orbit.target);
    offset.applyAxisAngle(new THREE.Vector3(0, 0, 1), rad);
    this.camera.position.copy(this.orbit.target).add(offset);
    this.camera.lookAt(this.orbit.target);
    this.changed();
  }

  // The orbit camera: drag to turn about the target, wheel to come nearer.
  bindOrbit() {
    const c = this.canvas;
    c.addEventListener('pointerdown', (e) => { this.orbit.dragging = true; this.orbit.x = e.clientX; this.orbit.y = e.clientY; c.setPointerCapture(e.pointerId); });
    c.addEventListener('pointerup', () => { this.orbit.dragging = false; });
    c.addEventListener('pointermove', (e) => {
      if (!this.orbit.dragging) return;
      const dx = e.clientX - this.orbit.x, dy = e.clientY - this.orbit.y;
      this.orbit.x = e.clientX; this.orbit.y = e.clientY;
      const offset = this.camera.position.clone().sub(this.orbit.target);
      const s = new THREE.Spherical().setFromCartesianCoords(offset.x, offset.z, -offset.y);
      s.theta -= dx * ORBIT_RAD_PER_PX;
      s.phi = Math.min(Math.PI - 0.05, Math.max(0.05, s.phi - dy * ORBIT_RAD_PER_PX));
      const v = new THREE.Vector3().setFromSpherical(s);
      this.camera.position.copy(this.orbit.target).add(new THREE.Vector3(v.x, -v.z, v.y));
      this.camera.lookAt(this.orbit.target);
      this.changed();
    });
    c.addEventListener('wheel', (e) => {
      e.preventDefault();
      const offset = this.camera.position.clone().sub(this.orbit.target);
      offset.multiplyScalar(Math.exp(e.deltaY * ZOOM_PER_WHEEL));
      this.camera.position.copy(this.orbit.target).add(offset);
      this.changed();
    }, { passive: false });
  }

  // A headset's session: the same cell at 1:1, its table `tableHeight` [m]
  // above the floor, the robot's base XR_DISTANCE_M in front of the operator;
  // `onFrame(time, frame, space)` runs in each of its frames.
  async enterXr(session, tableHeight, onFrame) {
    this.renderer.xr.enabled = true;
    this.renderer.xr.setReferenceSpaceType('local-floor');
    await this.renderer.xr.setSession(session);
    this.placeInXr(tableHeight);
    this.renderer.setAnimationLoop((time, frame) => {
      if (frame) onFrame(time, frame, this.renderer.xr.getReferenceSpace());
      const start = performance.now();
      if (this.lines) this.lines.fit(null, 0);
      this.renderer.render(this.three, this.camera);
      this.frameMs.push(performance.now() - start);
      if (this.frameMs.length > 120) this.frameMs.shift();
      this.frames++;
    });
    session.addEventListener('end', () => { this.renderer.setAnimationLoop(null); this.placeInXr(null); });
  }

  // W in the headset's space (Y up, -Z ahead): W's z up, W's +y (the
  // robot's front) towards the operator; null: back to W itself.
  placeInXr(tableHeight) {
    this.world.matrixAutoUpdate = false;
    if (tableHeight === null) { this.world.matrix.identity(); this.hands.clear(); return; }
    const m = new THREE.Matrix4().makeBasis(new THREE.Vector3(-1, 0, 0), new THREE.Vector3(0, 0, 1), new THREE.Vector3(0, 1, 0));
    m.setPosition(0, tableHeight, -XR_DISTANCE_M);
    this.world.matrix.copy(m);
    this.world.matrixWorldNeedsUpdate = true;
  }

  // A headset's tracked hand joints (positions in its space) drawn as spheres.
  showHandJoints(positions) {
    while (this.hands.children.length < positions.length)
      this.hands.add(new THREE.Mesh(new THREE.SphereGeometry(0.006, 8, 6), new THREE.MeshLambertMaterial({ color: 0x7ddc7d })));
    this.hands.children.forEach((s, i) => { s.visible = i < positions.length; if (s.visible) s.position.set(...positions[i]); });
  }

  // Figures since the last call: renders and the median CPU time of one [ms].
  figures() {
    const s = [...this.frameMs].sort((a, b) => a - b);
    const out = { frames: this.frames, frame_ms: s.length ? s[Math.floor(s.length / 2)] : NaN };
    this.frames = 0;
    return out;
  }
}
