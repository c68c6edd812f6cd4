// vdt's hand-tracking page. It stays thin: it finds the hand (MediaPipe Hands
// on the webcam image, or WebXR's hand joints on a headset, or a recorded
// landmark file with ?replay=NAME), sends one "landmarks" message per frame on
// the WebSocket /ws, and shows what vdt answers: the cell drawn from vdt's
// "scene" and "state" messages (cell.js), the status strip, the answers to
// its commands. Mapping the landmarks to the robot's hand and teaching happen
// in vdt (src/vdt/hand/landmarks.cpp, src/vdt/teach). Query options:
// token (required), mode=webcam|headset|none (none: no tracker, the cell and
// the commands only), replay=NAME, rate=R (replay speed),
// model=0|1 (MediaPipe's lite or full hand-landmark model; default 1),
// mapping=S,X,Y,Z (the workspace mapping's scale and offset in mm, sent to vdt
// once connected, as the page's mapping steps send theirs), view=WxH (the 3-D
// view's size in pixels; default 800x600), xr=emulate (an emulated headset
// with hand tracking, IWER, served by vdt: the headset mode without one),
// spin=DEG_S (the camera turns, every animation frame drawn: a frame-rate figure),
// pixels=R (pixels drawn per CSS pixel in the 3-D view; default 1, 0.5 on a
// software renderer).
'use strict';

const params = new URLSearchParams(location.search);
const token = params.get('token') || '';
const withToken = (path) => path + (path.includes('?') ? '&' : '?') + 'token=' + encodeURIComponent(token);
const $ = (id) => document.getElementById(id);

// MediaPipe's 21 landmarks joined as its drawing utilities join them.
const CONNECTIONS = [[0, 1], [1, 2], [2, 3], [3, 4], [0, 5], [5, 6], [6, 7], [7, 8], [5, 9], [9, 10],
  [10, 11], [11, 12], [9, 13], [13, 14], [14, 15], [15, 16], [13, 17], [0, 17], [17, 18], [18, 19], [19, 20]];
// WebXR's 25 joints in XRHand order.
const XR_JOINTS = ['wrist', 'thumb-metacarpal', 'thumb-phalanx-proximal', 'thumb-phalanx-distal', 'thumb-tip'];
for (const f of ['index-finger', 'middle-finger', 'ring-finger', 'pinky-finger'])
  for (const j of ['metacarpal', 'phalanx-proximal', 'phalanx-intermediate', 'phalanx-distal', 'tip'])
    XR_JOINTS.push(f + '-' + j);
const STATS_PERIOD_MS = 1000;  // how often the figures are updated and printed
const LATENCY_WINDOW = 120;    // latencies kept for the median
const LAST_ANSWERS_MS = 10000; // after a replay, how long to wait for vdt's last answers
const XR_HEIGHT_STEP_M = 0.05; // the headset's table height step [m]
// Keys of the page's commands (and the gripper's keys, sent with the next frame).
const COMMAND_KEYS = { r: 'record', s: 'stop', u: 'undo', v: 'verify', w: 'save' };

const state = {
  mode: params.get('replay') ? 'replay' : (params.get('mode') || 'webcam'),
  ws: null, open: false, frames: 0, sent: 0, asked: 0, acked: 0, latencies: [], inference: [],
  keys: new Set(), lastT: -Infinity, results: 0, fps: 0, lastStats: performance.now(),
  mapping: null,  // {scale, offset: [x, y, z] mm}: the last sent, or vdt's (see onAck)
  cell: null,     // the 3-D view (cell.js), once loaded
  pending: {},    // the last scene and state that came before the view was ready
  recorded: null, // while recording messages: the texts sent, one per line
  xrHeight: null, // the headset's table height [m]
  xrDevice: null, // the emulated headset (xr=emulate)
};
window.vdtPage = state;  // for the end-to-end tests (DevTools)

// ---------------------------------------------------------------- connection

function connect() {
  const scheme = location.protocol === 'https:' ? 'wss://' : 'ws://';
  const ws = new WebSocket(scheme + location.host + withToken('/ws'));
  state.ws = ws;
  ws.onopen = () => {
    state.open = true;
    setText('conn', 'connected to vdt', 'ok');
    if (params.get('mapping')) {
      const [scale, ...offset] = params.get('mapping').split(',').map(Number);
      state.mapping = { scale, offset };
      sendMapping();
    }
  };
  ws.onclose = () => { state.open = false; setText('conn', 'closed (is vdt running?)', 'bad'); };
  ws.onerror = () => setText('conn', 'error', 'bad');
  ws.onmessage = (event) => onMessage(JSON.parse(event.data));
}

// What vdt sends: answers to each message ("ack", "status" at opening), the
// cell ("scene", "state"), answers to commands ("verify", "answer").
function onMessage(m) {
  if (m.type === 'ack' || m.type === 'status') onAck(m);
  else if (m.type === 'scene' || m.type === 'state') showCell(m);
  else if (m.type === 'verify') showProblems(m);
  else if (m.type === 'answer') setText('answer', `${m.command}: ${m.message}`, m.ok ? 'ok' : 'bad');
}

function showCell(m) {
  state[m.type === 'scene' ? 'lastScene' : 'lastState'] = m;  // for the tests (DevTools)
  if (!state.cell) { state.pending[m.type] = m; if (m.type === 'scene') delete state.pending.state; return; }
  if (m.type === 'scene') state.cell.setScene(m);
  else state.cell.setState(m);
}

// The status strip, from a state's status.
function showStatus(s) {
  setText('s-bound', s.bound ? 'bound to your hand' : 'free', s.bound ? 'ok' : '');
  setText('s-held', s.held || 'nothing');
  setText('s-gripper', `${s.gripper.closed ? 'closed' : 'open'} (${s.gripper.opening_mm.toFixed(1)} mm)`);
  setText('s-recording', s.recording ? 'recording' : 'stopped', s.recording ? 'ok' : 'wait');
  setText('s-waypoints', String(s.waypoints));
  setText('s-problems', String(s.problems), s.problems ? 'bad' : 'ok');
  setText('s-refused', s.refused ? `${s.refused.cause} at ${s.refused.t.toFixed(2)} s: ${s.refused.reason}` : 'none',
    s.rejecting ? 'bad' : '');
}

// The answer to "verify": the problems, each showing its time when clicked.
function showProblems(m) {
  const list = $('problems');
  list.textContent = '';
  setText('answer', `verify at ${m.t.toFixed(2)} s: ${m.problems.length} problem(s)`, m.problems.length ? 'bad' : 'ok');
  setText('problem-detail', '');
  for (const p of m.problems) {
    const li = document.createElement('li');
    li.textContent = `${p.kind}: ${p.message}`;
    li.onclick = () => setText('problem-detail', `${p.kind} at t = ${Number(p.t).toFixed(3)} s` +
      (p.waypoint >= 0 ? ` (waypoint ${p.waypoint})` : '') + `: ${p.message}`);
    list.appendChild(li);
  }
}

// A teaching command (record, stop, undo, verify, save); vdt answers it.
function sendCommand(command) {
  sendText(JSON.stringify({ type: 'command', command }));
}

// One message to vdt, kept when messages are being recorded.
function sendText(text) {
  if (!state.open) return;
  state.ws.send(text);
  state.asked++;
  if (state.recorded) state.recorded.push(text);
}

// A frame time that always increases (the device clock vdt uses) [s].
function frameTime(t) {
  const next = Math.max(t, state.lastT + 1e-6);
  state.lastT = next;
  return next;
}

function send(message, landmarksAt) {
  if (!state.open) return;
  if (state.keys.size) { message.keys = [...state.keys]; state.keys.clear(); }
  message.sent_ms = landmarksAt;
  sendText(JSON.stringify(message));
  state.sent++;
}

// vdt's answer to a message ("ack"), or its status when the socket opens ("status").
function onAck(ack) {
  if (ack.type === 'ack') state.acked++;
  if (typeof ack.sent_ms === 'number') {
    state.latencies.push(performance.now() - ack.sent_ms);
    if (state.latencies.length > LATENCY_WINDOW) state.latencies.shift();
  }
  const progress = Math.round(100 * (ack.progress || 0));
  setText('calib', ack.calibrated ? 'done: your palm is on the robot\'s hand'
    : `hold still, open hand, 50 cm from the camera (${progress} %)`, ack.calibrated ? 'ok' : 'wait');
  document.querySelector('#bar div').style.width = (ack.calibrated ? 100 : progress) + '%';
  setText('depth', ack.depth_mm ? ack.depth_mm.toFixed(0) + ' mm' : '-');
  setText('counts', `${ack.used} / ${ack.dropped}`);
  $('error').textContent = ack.error || '';
  // The mapping in force, as vdt has it (the URI's options at first). The
  // steps go on from the page's own last mapping (answers to earlier steps
  // may still be on their way), and from vdt's when it opens or refuses one.
  if (Array.isArray(ack.offset_mm)) {
    if (ack.type === 'status' || ack.error || !state.mapping)
      state.mapping = { scale: ack.scale, offset: ack.offset_mm };
    setText('scale-value', ack.scale.toFixed(2));
    ack.offset_mm.forEach((v, i) => setText(`offset${i}-value`, v.toFixed(0) + ' mm'));
  }
}

// The workspace mapping's steps: the changed mapping goes to vdt, which
// checks and applies it (a bad value is refused there and its reason comes
// back in the answer); the display follows vdt's answer.
const SCALE_STEP = 0.1;      // [-]
const OFFSET_STEP_MM = 10;   // [mm]
function stepMapping(axis, step) {
  if (!state.mapping) return;
  const m = { scale: state.mapping.scale, offset: [...state.mapping.offset] };
  if (axis === 'scale') m.scale = Math.round(10 * (m.scale + step * SCALE_STEP)) / 10;
  else m.offset[Number(axis)] += step * OFFSET_STEP_MM;
  state.mapping = m;
  sendMapping();
}

function sendMapping() {
  sendText(JSON.stringify({ type: 'mapping', scale: state.mapping.scale, offset_mm: state.mapping.offset }));
}

// Recording the messages sent: a JSON Lines file that ?replay= plays.
function toggleRecording() {
  if (!state.recorded) {
    state.recorded = [];
    $('rec-messages').textContent = 'Stop recording';
    $('download').hidden = true;
    return;
  }
  const blob = new Blob([state.recorded.map((l) => l + '\n').join('')], { type: 'text/plain' });
  const a = $('download');
  a.href = URL.createObjectURL(blob);
  a.download = `vdt-messages-${new Date().toISOString().replace(/[:.]/g, '-')}.jsonl`;
  a.textContent = `download ${state.recorded.length} messages`;
  a.hidden = false;
  state.recorded = null;
  $('rec-messages').textContent = 'Record messages';
  a.click();
}

// ---------------------------------------------------------------- figures

function median(values) {
  if (!values.length) return NaN;
  const s = [...values].sort((a, b) => a - b);
  return s[Math.floor(s.length / 2)];
}

function stats() {
  const now = performance.now();
  const elapsed = now - state.lastStats;
  state.fps = 1000 * state.frames / elapsed;
  state.frames = 0;
  state.lastStats = now;
  const latency = median(state.latencies), inference = median(state.inference);
  const view = state.cell ? state.cell.figures() : { frames: 0, frame_ms: NaN };
  const viewFps = 1000 * view.frames / elapsed;
  setText('frametime', `${viewFps.toFixed(1)} frames/s, ${isNaN(view.frame_ms) ? '-' : view.frame_ms.toFixed(1)} ms a frame`);
  setText('fps', state.fps.toFixed(1) + ' frames/s');
  setText('latency', isNaN(latency) ? '-' : `landmarks → vdt → page ${latency.toFixed(1)} ms` +
    (isNaN(inference) ? '' : `; camera → landmarks ${inference.toFixed(1)} ms`));
  console.log(`vdt-page: mode=${state.mode} fps=${state.fps.toFixed(1)} latency_ms=${isNaN(latency) ? 'nan' : latency.toFixed(2)} ` +
    `inference_ms=${isNaN(inference) ? 'nan' : inference.toFixed(1)} sent=${state.sent} acked=${state.acked} ` +
    `view_fps=${viewFps.toFixed(1)} frame_ms=${isNaN(view.frame_ms) ? 'nan' : view.frame_ms.toFixed(2)} ` +
    `scenes=${state.cell ? state.cell.scenes : 0} states=${state.cell ? state.cell.states : 0}`);
}

function setText(id, text, cls) {
  const el = $(id);
  el.textContent = text;
  if (cls !== undefined) el.className = cls;
}

// ---------------------------------------------------------------- drawing

const canvas = $('view');
const ctx = canvas.getContext('2d');

// Image landmarks (x, y in [0, 1]) over whatever the canvas shows.
function drawLandmarks(image) {
  const w = canvas.width, h = canvas.height;
  ctx.strokeStyle = '#7ddc7d';
  ctx.lineWidth = 3;
  for (const [a, b] of CONNECTIONS) {
    ctx.beginPath();
    ctx.moveTo(image[a][0] * w, image[a][1] * h);
    ctx.lineTo(image[b][0] * w, image[b][1] * h);
    ctx.stroke();
  }
  ctx.fillStyle = '#ff5a5a';
  for (const p of image) {
    ctx.beginPath();
    ctx.arc(p[0] * w, p[1] * h, 4, 0, 2 * Math.PI);
    ctx.fill();
  }
}

const xyz = (l) => [l.x, l.y, l.z];

// ---------------------------------------------------------------- webcam

async function startWebcam() {
  setText('tracker', 'loading MediaPipe Hands from vdt', 'wait');
  await loadScript(withToken('mp/hands.js'));
  const hands = new Hands({ locateFile: (file) => withToken('mp/' + file) });
  hands.setOptions({ maxNumHands: 1, modelComplexity: Number(params.get('model') || 1), minDetectionConfidence: 0.5,
    minTrackingConfidence: 0.5, selfieMode: false });
  let sentAt = 0;
  hands.onResults((results) => onHandResults(results, sentAt));
  await hands.initialize();
  setText('tracker', 'MediaPipe Hands ready', 'ok');
  console.log('vdt-page: mediapipe ready');
  const video = document.createElement('video');
  video.muted = true;
  video.playsInline = true;
  video.srcObject = await navigator.mediaDevices.getUserMedia({ video: { width: 640, height: 480 } });
  await video.play();
  const step = async () => {
    sentAt = performance.now();
    await hands.send({ image: video });
    requestAnimationFrame(step);
  };
  requestAnimationFrame(step);
}

function onHandResults(results, sentAt) {
  const now = performance.now();
  if (state.results++ === 0)
    console.log(`vdt-page: first mediapipe result after ${(now - sentAt).toFixed(0)} ms`);
  state.frames++;
  state.inference.push(now - sentAt);
  if (state.inference.length > LATENCY_WINDOW) state.inference.shift();
  canvas.width = results.image.width;
  canvas.height = results.image.height;
  ctx.drawImage(results.image, 0, 0);
  const t = frameTime(now / 1000);
  if (!results.multiHandLandmarks || !results.multiHandLandmarks.length) {
    setText('hand', 'no hand in view', 'wait');
    send({ type: 'lost', t }, now);
    return;
  }
  const image = results.multiHandLandmarks[0].map(xyz);
  drawLandmarks(image);
  // MediaPipe labels hands as if the image were mirrored; this one is not.
  const label = results.multiHandedness[0].label;
  const handedness = label === 'Left' ? 'right' : 'left';
  setText('hand', handedness + ' hand', 'ok');
  send({ type: 'landmarks', t, source: 'mediapipe', handedness,
    joints: results.multiHandWorldLandmarks[0].map(xyz), image,
    image_size: [results.image.width, results.image.height] }, now);
}

function loadScript(src) {
  return new Promise((resolve, reject) => {
    const s = document.createElement('script');
    s.src = src;
    s.onload = resolve;
    s.onerror = () => reject(new Error('cannot load ' + src.split('?')[0] + ' (run scripts/install-deps.sh)'));
    document.head.appendChild(s);
  });
}

// ---------------------------------------------------------------- headset

async function startHeadset() {
  if (params.get('xr') === 'emulate') await emulateHeadset();
  if (!navigator.xr) throw new Error('this browser has no WebXR (navigator.xr); use a headset browser over https');
  const arOk = await navigator.xr.isSessionSupported('immersive-ar').catch(() => false);
  const mode = arOk ? 'immersive-ar' : 'immersive-vr';
  const session = await navigator.xr.requestSession(mode,
    { requiredFeatures: ['hand-tracking'], optionalFeatures: ['local-floor'] });
  while (!state.cell) await sleep(20);
  state.xrHeight = state.cell.xrTableHeight;
  $('xr-height').hidden = false;
  setText('xr-height-value', state.xrHeight.toFixed(2) + ' m');
  setText('tracker', mode + ' with hand-tracking', 'ok');
  console.log('vdt-page: xr session ' + mode);
  session.addEventListener('end', () => setText('tracker', 'headset session ended', 'wait'));
  state.xrFrames = 0;
  await state.cell.enterXr(session, state.xrHeight, (time, frame, space) => onXrFrame(session, time, frame, space));
}

// One headset frame: the tracked hand's joints drawn and sent to vdt.
function onXrFrame(session, time, frame, space) {
  state.frames++;
  state.xrFrames++;
  const now = performance.now();
  const t = frameTime(time / 1000);
  const source = [...session.inputSources].find((s) => s.hand);
  const poses = source && XR_JOINTS.map((name) => frame.getJointPose(source.hand.get(name), space));
  if (!poses || poses.some((p) => !p)) { send({ type: 'lost', t }, now); return; }
  const joints = poses.map((p) => [p.transform.position.x, p.transform.position.y, p.transform.position.z]);
  state.cell.showHandJoints(joints);
  send({ type: 'landmarks', t, source: 'webxr', handedness: source.handedness === 'left' ? 'left' : 'right',
    joints, orientations: poses.map((p) => [p.transform.orientation.w, p.transform.orientation.x,
      p.transform.orientation.y, p.transform.orientation.z]) }, now);
}

// IWER's emulated headset (a Quest 3 with hand tracking), from vdt's files,
// with two more hand poses besides its own: "open" (the fingers straight) and
// "fist" (each finger bent at its three joints), so that an emulated hand
// can calibrate and grasp as a real one does. vdtPage.xrDevice drives it.
async function emulateHeadset() {
  await loadScript(withToken('xr/iwer.min.js'));
  const device = new IWER.XRDevice(IWER.metaQuest3);
  device.installRuntime({ forceInstall: true });
  device.primaryInputMode = 'hand';
  for (const hand of [device.hands.left, device.hands.right]) {
    const poses = hand[IWER.P_HAND_INPUT].poses;
    poses.open = bentPose(poses.default, 0);
    poses.fist = bentPose(poses.default, 1);
  }
  state.xrDevice = device;
}

// 4 x 4 column-major rigid transforms (IWER's offset matrices).
function mul(a, b) {
  const out = new Array(16).fill(0);
  for (let c = 0; c < 4; ++c)
    for (let r = 0; r < 4; ++r)
      for (let k = 0; k < 4; ++k) out[4 * c + r] += a[4 * k + r] * b[4 * c + k];
  return out;
}
function invRigid(m) {
  const out = [m[0], m[4], m[8], 0, m[1], m[5], m[9], 0, m[2], m[6], m[10], 0, 0, 0, 0, 1];
  for (let r = 0; r < 3; ++r) out[12 + r] = -(out[r] * m[12] + out[4 + r] * m[13] + out[8 + r] * m[14]);
  return out;
}
function rotX(a) {
  const c = Math.cos(a), s = Math.sin(a);
  return [1, 0, 0, 0, 0, c, s, 0, 0, -s, c, 0, 0, 0, 0, 1];
}
// Each finger's joint angle of a pose `bend` (0: straight, 1: a fist) [rad],
// at its proximal, intermediate and distal joints (the thumb's three).
const FIST_RAD = [1.5, 1.6, 1.2];
const FINGER_JOINTS = ['metacarpal', 'phalanx-proximal', 'phalanx-intermediate', 'phalanx-distal', 'tip'];
const THUMB_JOINTS = ['metacarpal', 'phalanx-proximal', 'phalanx-distal', 'tip'];

// A hand pose with every finger straight along its first bone, then bent by
// `bend` of FIST_RAD about each joint's x axis (WebXR: across the finger).
function bentPose(base, bend) {
  const pose = { jointTransforms: {} };
  for (const [name, j] of Object.entries(base.jointTransforms))
    pose.jointTransforms[name] = { offsetMatrix: [...j.offsetMatrix], radius: j.radius };
  const chains = [THUMB_JOINTS.map((j) => 'thumb-' + j)];
  for (const f of ['index-finger', 'middle-finger', 'ring-finger', 'pinky-finger'])
    chains.push(FINGER_JOINTS.map((j) => f + '-' + j));
  for (const chain of chains) {
    const m = chain.map((n) => base.jointTransforms[n].offsetMatrix);
    let parent = m[1];  // the proximal joint keeps its place and direction
    const bones = chain.length - 2;
    for (let i = 2; i < chain.length; ++i) {
      // The bone's length along -z of the joint before (WebXR: -z to the tip).
      const length = Math.hypot(m[i][12] - m[i - 1][12], m[i][13] - m[i - 1][13], m[i][14] - m[i - 1][14]);
      const angle = (i - 2 < bones ? FIST_RAD[Math.min(i - 2, 2)] : 0) * bend;
      const bent = mul(parent, rotX(-angle));
      const child = mul(bent, [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -length, 1]);
      pose.jointTransforms[chain[i]].offsetMatrix = child;
      parent = child;
    }
  }
  return pose;
}

function stepXrHeight(step) {
  if (state.xrHeight === null) return;
  state.xrHeight = Math.round(100 * (state.xrHeight + step * XR_HEIGHT_STEP_M)) / 100;
  state.cell.placeInXr(state.xrHeight);
  setText('xr-height-value', state.xrHeight.toFixed(2) + ' m');
}

// ---------------------------------------------------------------- replay

// A recorded landmark file (JSON Lines of the messages above) served by vdt
// from its --replay-dir, sent at its own times (rate=R: R times as fast).
async function startReplay(name) {
  const rate = Number(params.get('rate') || 1);
  setText('tracker', 'replaying ' + name, 'wait');
  const response = await fetch(withToken('replay/' + encodeURIComponent(name)));
  if (!response.ok) throw new Error('replay file ' + name + ': HTTP ' + response.status);
  const messages = (await response.text()).split('\n').filter((l) => l.trim()).map((l) => JSON.parse(l));
  while (!state.open) await sleep(20);
  const start = performance.now();
  const t0 = messages.length ? messages[0].t || 0 : 0;
  let at = t0;  // a message without a time (mapping, command) goes after the one before it
  for (const m of messages) {
    if (typeof m.t === 'number') at = m.t;
    const due = start + 1000 * (at - t0) / rate;
    await sleep(due - performance.now());
    const now = performance.now();
    state.frames++;
    ctx.fillStyle = '#202020';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    if (m.image) drawLandmarks(m.image);
    setText('hand', m.type === 'landmarks' ? m.handedness + ' hand (recorded)' : 'no hand', 'ok');
    if (m.type === 'landmarks' || m.type === 'lost') send(m, now);
    else sendText(JSON.stringify(m));
  }
  const fps = 1000 * messages.length / (performance.now() - start);
  setText('tracker', 'replay of ' + name + ' finished', 'ok');
  // The last answers: wait until every message sent (frames and mappings) is
  // answered (a loaded machine answers late), or LAST_ANSWERS_MS.
  const waitUntil = performance.now() + LAST_ANSWERS_MS;
  while (state.acked < state.asked && state.open && performance.now() < waitUntil) await sleep(20);
  const latency = median(state.latencies);
  console.log(`vdt-page: replay finished fps=${fps.toFixed(1)} latency_ms=${latency.toFixed(2)} ` +
    `sent=${state.sent} acked=${state.acked}`);
}

const sleep = (ms) => new Promise((r) => setTimeout(r, Math.max(0, ms)));

// ---------------------------------------------------------------- start

function start(mode) {
  state.mode = mode;
  setText('mode', mode);
  if (mode === 'none') { setText('tracker', 'none (the cell and the commands only)'); return; }
  const run = mode === 'replay' ? startReplay(params.get('replay'))
    : mode === 'headset' ? startHeadset() : startWebcam();
  run.catch((e) => {
    $('error').textContent = e.message;
    setText('tracker', 'failed', 'bad');
    console.log('vdt-page: error ' + e.message);
  });
}

// The 3-D view: three.js and cell.js from vdt; the messages that came first are drawn then.
async function startCell() {
  const canvas = $('cell');
  const view = (params.get('view') || '').match(/^(\d+)x(\d+)$/);
  if (view) { canvas.width = Number(view[1]); canvas.height = Number(view[2]);
    canvas.style.width = view[1] + 'px'; canvas.style.height = view[2] + 'px';
    $('strip').style.width = (Number(view[1]) - 20) + 'px'; }
  const { Cell } = await import('./' + withToken('cell.js'));
  state.cell = new Cell(canvas, showStatus, Number(params.get('pixels')) || null);
  if (state.pending.scene) state.cell.setScene(state.pending.scene);
  if (state.pending.state) state.cell.setState(state.pending.state);
  state.pending = {};
  window.vdtCell = state.cell;  // for the tests' DevTools (poses and pixels the page draws)
  console.log('vdt-page: cell ready');
  // spin=DEG_S turns the camera at DEG_S, drawing every animation frame (the
  // frame-rate figure of docs/hand.md).
  const spin = Number(params.get('spin') || 0) * Math.PI / 180;
  state.cell.fullRate = spin !== 0;
  let last = performance.now();
  const animate = (now) => {
    if (spin) state.cell.spin(spin * (now - last) / 1000);
    last = now;
    state.cell.animate();
    requestAnimationFrame(animate);
  };
  requestAnimationFrame(animate);
}

document.addEventListener('keydown', (e) => {
  if (e.ctrlKey || e.altKey || e.metaKey) return;
  if (e.key === 'c') state.keys.add('grip_close');
  if (e.key === 'o') state.keys.add('grip_open');
  if (e.key === 'k') $('recalibrate').click();
  if (COMMAND_KEYS[e.key]) sendCommand(COMMAND_KEYS[e.key]);
});
$('close').onclick = () => state.keys.add('grip_close');
$('open').onclick = () => state.keys.add('grip_open');
$('recalibrate').onclick = () => sendText(JSON.stringify({ type: 'calibrate' }));
for (const [key, command] of Object.entries(COMMAND_KEYS)) $(command).onclick = () => sendCommand(command);
$('rec-messages').onclick = toggleRecording;
for (const b of document.querySelectorAll('#workspace button'))
  b.onclick = () => stepMapping(b.dataset.axis, Number(b.dataset.step));
for (const b of document.querySelectorAll('#xr-height button'))
  b.onclick = () => stepXrHeight(Number(b.dataset.xrStep));
$('webcam').onclick = () => start('webcam');
$('headset').onclick = () => start('headset');
setInterval(stats, STATS_PERIOD_MS);
connect();
startCell().catch((e) => {
  $('error').textContent = 'the 3-D view: ' + e.message;
  console.log('vdt-page: error cell ' + e.message);
});
// A headset needs a click to enter its session (an emulated one does not);
// webcam and replay start at once.
if (state.mode === 'headset' && params.get('xr') !== 'emulate') setText('mode', 'headset: press "Headset (WebXR)"');
else start(state.mode);
