// hexapod console page: one WebSocket to hexapod-console (/ws), frames in, commands out.
// Units on the page: um and arcsec (the stream's x_um ... rz_arcsec); SI in the 3-D view.
'use strict';

const AXES = [
  { id: 'x', key: 'x_um', unit: 'um' }, { id: 'y', key: 'y_um', unit: 'um' },
  { id: 'z', key: 'z_um', unit: 'um' }, { id: 'rx', key: 'rx_arcsec', unit: 'arcsec' },
  { id: 'ry', key: 'ry_arcsec', unit: 'arcsec' }, { id: 'rz', key: 'rz_arcsec', unit: 'arcsec' },
];
const UM = 1e6;
const ARCSEC = 180 / Math.PI * 3600;
const CHART_POINTS = 150;        // 10 s at 15 Hz (every second frame)
const CHART_PERIOD_MS = 500;     // each chart redraws at 2 Hz (the numbers at the stream's rate)
const VIEW_PERIOD_MS = 66;       // the 3-D view at 15 Hz (a software-rendered WebGL costs)

const params = new URLSearchParams(window.location.search);
const token = params.get('token') || '';
const $ = (id) => document.getElementById(id);

// What the browser test reads: frames received and the pose's lag behind DDS (ms): the time the
// page shows a pose minus the sensor sample's source time (same host clock).
const stats = {
  frames: 0, lags: [], lastLagMs: NaN, lastSeq: 0, renderer: 'none', hello: null, jsMs: [], chartMs: [],
  // Where the lag goes, per frame (wall-clock ms): src (the pose's sensor sample), recv (the
  // console read it), built (the console built the frame), arrived (the page's message handler
  // starts), handled (the numbers are in the page), shown (the page's next rendering update,
  // requestAnimationFrame: the numbers are painted in it).
  parts: [],
};
window.consoleStats = stats;

let ws = null;
let canCommand = false;
let geometry = null;
let lastAckN = 0;
let lastFrame = null;
const SEEN = '{"type":"seen"}';

function nowMs() { return performance.timeOrigin + performance.now(); }
function fmt(v, digits) { return (typeof v === 'number' && isFinite(v)) ? v.toFixed(digits) : '-'; }
function setText(el, text) { if (el.textContent !== text) el.textContent = text; }

// ---- pose table, target fields, jog sliders -------------------------------------------------
function buildPoseRows() {
  const body = $('pose-rows');
  for (const a of AXES) {
    const tr = document.createElement('tr');
    tr.innerHTML =
      `<td class="name">${a.id} (${a.unit})</td>` +
      `<td data-testid="pose-${a.id}" id="pose-${a.id}">-</td>` +
      `<td id="commanded-${a.id}" data-testid="commanded-${a.id}">-</td>` +
      `<td id="target-now-${a.id}" data-testid="target-now-${a.id}">-</td>` +
      `<td id="truth-${a.id}" data-testid="truth-${a.id}">-</td>` +
      `<td><input type="number" step="any" value="0" id="target-${a.id}" data-testid="target-${a.id}"></td>` +
      `<td><input type="range" id="jog-${a.id}" data-testid="jog-${a.id}" min="-1" max="1" step="any" value="0">` +
      ` <span class="small" id="limit-${a.id}"></span></td>`;
    body.appendChild(tr);
    const slider = tr.querySelector(`#jog-${a.id}`);
    slider.addEventListener('input', () => { $(`target-${a.id}`).value = Number(slider.value).toFixed(1); });
  }
}

function setLimits(status) {
  if (!status || !status.limits) return;
  const l = status.limits;
  const t = l.workspace_translation_m || [0, 0, 0];
  const r = l.workspace_rotation_rad;
  AXES.forEach((a, i) => {
    const lim = i < 3 ? t[i] * UM : r * ARCSEC;
    if (!isFinite(lim) || lim <= 0) return;
    const s = $(`jog-${a.id}`);
    if (Number(s.max) !== lim) {
      s.min = String(-lim); s.max = String(lim);
      setText($(`limit-${a.id}`), `\u00b1${fmt(lim, 0)}`);
    }
  });
  setText($('workspace'), `\u00b1${fmt(t[0] * 1e3, 1)} / ${fmt(t[1] * 1e3, 1)} / ${fmt(t[2] * 1e3, 1)} mm, ` +
    `${fmt(r * 180 / Math.PI, 3)} deg (the planner checks the whole path before it moves)`);
}

function target() {
  const t = {};
  for (const a of AXES) {
    const v = Number($(`target-${a.id}`).value);
    t[a.key] = isFinite(v) ? v : NaN;
  }
  return t;
}

// ---- commands ----------------------------------------------------------------------------------
function send(kind, extra) {
  if (!ws || ws.readyState !== WebSocket.OPEN) { showAck('NOT SENT', 'not connected'); return; }
  const m = Object.assign({ type: 'command', kind: kind }, extra || {});
  ws.send(JSON.stringify(m));
}

function showAck(result, reason) {
  setText($('ack'), reason ? `${result}: ${reason}` : result);
  $('ack').className = /REJECTED|FAILED|REFUSED|NOT SENT/.test(result) ? 'bad' : '';
}

function wireButtons() {
  $('move-button').addEventListener('click', () => {
    const t = target();
    for (const a of AXES) {
      if (!isFinite(t[a.key])) { showAck('NOT SENT', `target ${a.id} is not a number`); return; }
    }
    send('move', { relative: $('relative').checked, target: t });
  });
  $('enable-button').addEventListener('click', () => send('enable'));
  $('disable-button').addEventListener('click', () => send('disable'));
  $('home-button').addEventListener('click', () => send('home'));
  $('stop-button').addEventListener('click', () => send('stop'));
  $('clear-button').addEventListener('click', () => send('clear_fault'));
  $('abort-button').addEventListener('click', () => send('abort'));
  $('copy-button').addEventListener('click', () => {
    if (!lastFrame || !lastFrame.pose || !lastFrame.pose.user) return;
    for (const a of AXES) $(`target-${a.id}`).value = lastFrame.pose.user[a.key].toFixed(3);
  });
  $('recordings-refresh').addEventListener('click', listRecordings);
}

function setMode(hello) {
  canCommand = !!hello.can_command;
  const mode = $('mode');
  mode.textContent = canCommand ? `commanding as ${hello.sender}` : hello.read_only_reason;
  mode.className = canCommand ? 'mode' : 'mode readonly';
  for (const b of document.querySelectorAll('.controls button, #abort-button')) {
    if (b.id !== 'copy-button') b.disabled = !canCommand;
  }
}

// ---- 3-D view -------------------------------------------------------------------------------
const view = {
  mode: 'none', renderer: null, scene: null, camera: null, lines: null, ctx2d: null, fit: 1,
};

function webglAvailable() {
  try {
    const c = document.createElement('canvas');
    return !!(window.WebGLRenderingContext && (c.getContext('webgl') || c.getContext('experimental-webgl')));
  } catch (e) {
    return false;
  }
}

function initView(g) {
  const canvas = $('view');
  let size = 0;
  for (const set of [g.actuators, g.sensors]) {
    for (const p of set.base.concat(set.platform)) size = Math.max(size, Math.hypot(p[0], p[1], p[2]));
  }
  const home = g.home.position_m;
  size = Math.max(size, Math.hypot(home[0], home[1], home[2]), 1e-3);
  view.fit = size;
  if (window.THREE && webglAvailable()) {
    view.mode = 'webgl';
    view.renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: false });
    view.renderer.setSize(canvas.width, canvas.height, false);
    view.scene = new THREE.Scene();
    view.camera = new THREE.PerspectiveCamera(40, canvas.width / canvas.height, size / 100, size * 100);
    view.camera.up.set(0, 0, 1);
    view.camera.position.set(size * 2.2, -size * 2.6, size * 1.8 + home[2] / 2);
    view.camera.lookAt(0, 0, home[2] / 2);
    const mk = (color, n) => {
      const geo = new THREE.BufferGeometry();
      geo.setAttribute('position', new THREE.BufferAttribute(new Float32Array(n * 3), 3));
      const line = new THREE.LineSegments(geo, new THREE.LineBasicMaterial({ color: color }));
      view.scene.add(line);
      return line;
    };
    view.lines = {
      base: mk(0x999999, 24), platform: mk(0x33dd55, 24), actuators: mk(0xff9922, 12), sensors: mk(0x44aaff, 12),
    };
    const grid = new THREE.GridHelper(size * 3, 12, 0x444444, 0x333333);
    grid.rotation.x = Math.PI / 2;
    view.scene.add(grid);
  } else {
    view.mode = '2d';
    view.ctx2d = canvas.getContext('2d');
  }
  stats.renderer = view.mode;
  setText($('renderer'), view.mode === 'webgl' ? '(WebGL, three.js)' : '(2-D canvas: no WebGL here)');
}

// Quaternion helpers (w, x, y, z).
function qmul(a, b) {
  return [a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
    a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
    a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
    a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]];
}
function qconj(q) { return [q[0], -q[1], -q[2], -q[3]]; }
function qrot(q, v) {
  const r = qmul(qmul(q, [0, v[0], v[1], v[2]]), qconj(q));
  return [r[1], r[2], r[3]];
}
// The pose shown: home + k x (pose - home), the rotation from home's angle scaled by k.
function exaggerated(pose, home, k) {
  const p = pose.position_m, h = home.position_m;
  const pos = [h[0] + k * (p[0] - h[0]), h[1] + k * (p[1] - h[1]), h[2] + k * (p[2] - h[2])];
  let rel = qmul(pose.quaternion, qconj(home.quaternion));
  if (rel[0] < 0) rel = rel.map((v) => -v);
  const s = Math.hypot(rel[1], rel[2], rel[3]);
  let q = home.quaternion;
  if (s > 1e-15) {
    const angle = Math.min(2 * Math.atan2(s, rel[0]) * k, Math.PI / 4);  // at most 45 deg shown
    const f = Math.sin(angle / 2) / s;
    q = qmul([Math.cos(angle / 2), rel[1] * f, rel[2] * f, rel[3] * f], home.quaternion);
  }
  return { position_m: pos, quaternion: q };
}

function legPoints(set, pose) {
  const base = set.base;
  const plat = set.platform.map((p) => {
    const r = qrot(pose.quaternion, p);
    return [r[0] + pose.position_m[0], r[1] + pose.position_m[1], r[2] + pose.position_m[2]];
  });
  return { base: base, plat: plat };
}

let lastViewDraw = 0;
function drawView(frame) {
  if (!geometry || !frame.pose || !frame.pose.base) return;
  const t = nowMs();
  if (t - lastViewDraw < VIEW_PERIOD_MS || document.hidden) return;
  lastViewDraw = t;
  const k = Number($('exaggeration').value) || 1;
  const pose = exaggerated(frame.pose.base, geometry.home, k);
  const act = legPoints(geometry.actuators, pose);
  const sen = legPoints(geometry.sensors, pose);
  const segs = {
    base: [], platform: [], actuators: [], sensors: [],
  };
  for (let i = 0; i < 6; ++i) {
    const j = (i + 1) % 6;
    segs.base.push(act.base[i], act.base[j], sen.base[i], sen.base[j]);
    segs.platform.push(act.plat[i], act.plat[j], sen.plat[i], sen.plat[j]);
    segs.actuators.push(act.base[i], act.plat[i]);
    segs.sensors.push(sen.base[i], sen.plat[i]);
  }
  if (view.mode === 'webgl') {
    for (const name of Object.keys(segs)) {
      const attr = view.lines[name].geometry.getAttribute('position');
      segs[name].forEach((p, n) => attr.setXYZ(n, p[0], p[1], p[2]));
      attr.needsUpdate = true;
    }
    view.renderer.render(view.scene, view.camera);
  } else if (view.mode === '2d') {
    const c = view.ctx2d, w = c.canvas.width, h = c.canvas.height;
    c.fillStyle = '#111'; c.fillRect(0, 0, w, h);
    // An oblique projection: x right, y into the screen, z up.
    const s = Math.min(w, h) / (3 * view.fit);
    const px = (p) => [w / 2 + s * (p[0] + 0.45 * p[1]), h * 0.8 - s * (p[2] + 0.3 * p[1])];
    const colors = { base: '#999', platform: '#3d5', actuators: '#f92', sensors: '#4af' };
    for (const name of Object.keys(segs)) {
      c.strokeStyle = colors[name]; c.lineWidth = name === 'actuators' ? 3 : 1.5;
      c.beginPath();
      for (let n = 0; n < segs[name].length; n += 2) {
        const a = px(segs[name][n]), b = px(segs[name][n + 1]);
        c.moveTo(a[0], a[1]); c.lineTo(b[0], b[1]);
      }
      c.stroke();
    }
  }
}

// ---- strip charts ---------------------------------------------------------------------------
// Drawn by hand on a 2-D canvas, not with Chart.js: four Chart.js charts took the page's one
// thread 50-90 ms per redraw on a loaded 2-CPU machine (the frames arriving meanwhile waited:
// the page's lag p99 went past 100 ms), these take a few ms. Each chart redraws at 2 Hz in its
// own task, the four spread over the half second, so a frame never waits behind more than one.
const COLORS = ['#e41a1c', '#377eb8', '#4daf4a', '#984ea3', '#ff7f00', '#a65628'];
class StripChart {
  constructor(canvas, title, labels, yTitle) {
    this.canvas = canvas;
    this.title = title;
    this.labels = labels;
    this.yTitle = yTitle;
    this.data = labels.map(() => new Float64Array(CHART_POINTS).fill(NaN));
    this.n = 0;  // points pushed so far (the ring's write position is n % CHART_POINTS)
  }

  push(values) {
    const i = this.n % CHART_POINTS;
    this.data.forEach((d, k) => { const v = values[k]; d[i] = (typeof v === 'number') ? v : NaN; });
    this.n += 1;
  }

  draw() {
    const c = this.canvas;
    const w = c.clientWidth, h = c.clientHeight;
    if (!w || !h) return;
    if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
    const g = c.getContext('2d');
    g.fillStyle = '#fff'; g.fillRect(0, 0, w, h);
    const count = Math.min(this.n, CHART_POINTS);
    let lo = Infinity, hi = -Infinity;
    for (const d of this.data) {
      for (let k = 0; k < count; ++k) {
        const v = d[k];
        if (v < lo) lo = v;
        if (v > hi) hi = v;
      }
    }
    if (!(hi >= lo)) { lo = -1; hi = 1; }
    if (hi - lo < 1e-9) { lo -= 0.5; hi += 0.5; }
    const pad = (hi - lo) * 0.05;
    lo -= pad; hi += pad;
    const left = 58, right = 6, top = 18, bottom = 6;
    const pw = w - left - right, ph = h - top - bottom;
    const y = (v) => top + ph * (hi - v) / (hi - lo);
    g.font = '11px sans-serif';
    g.fillStyle = '#222'; g.textBaseline = 'top'; g.textAlign = 'left';
    g.fillText(`${this.title} [${this.yTitle}]`, left, 2);
    let x = w - right;
    for (let k = this.labels.length - 1; k >= 0; --k) {  // the legend, right-aligned
      const t = this.labels[k];
      x -= g.measureText(t).width + 16;
      g.fillStyle = COLORS[k % COLORS.length]; g.fillRect(x, 5, 10, 3);
      g.fillStyle = '#222'; g.fillText(t, x + 12, 2);
    }
    g.strokeStyle = '#ddd'; g.lineWidth = 1; g.textAlign = 'right'; g.textBaseline = 'middle';
    for (let k = 0; k <= 4; ++k) {
      const v = lo + (hi - lo) * k / 4;
      const yy = Math.round(y(v)) + 0.5;
      g.beginPath(); g.moveTo(left, yy); g.lineTo(w - right, yy); g.stroke();
      g.fillStyle = '#666'; g.fillText(fmtAxis(v, hi - lo), left - 4, yy);
    }
    const first = this.n - count;  // the oldest point shown, at the left edge of a full chart
    const dx = pw / (CHART_POINTS - 1);
    this.data.forEach((d, k) => {
      g.strokeStyle = COLORS[k % COLORS.length]; g.lineWidth = 1;
      g.beginPath();
      let pen = false;
      for (let j = 0; j < count; ++j) {
        const v = d[(first + j) % CHART_POINTS];
        if (!isFinite(v)) { pen = false; continue; }
        const xx = left + (CHART_POINTS - count + j) * dx, yy = y(v);
        if (pen) g.lineTo(xx, yy); else g.moveTo(xx, yy);
        pen = true;
      }
      g.stroke();
    });
  }
}
function fmtAxis(v, span) {
  const digits = span >= 100 ? 0 : span >= 1 ? 1 : span >= 0.01 ? 3 : 5;
  if (Math.abs(v) < span * 1e-6) v = 0;  // no "-0.0"
  return Math.abs(v) >= 1e5 ? v.toExponential(2) : v.toFixed(digits);
}

const charts = {};
function initCharts() {
  const mk = (id, title, labels, yTitle) => new StripChart($(id), title, labels, yTitle);
  charts.error = mk('chart-error', 'pose error (setpoint vs estimate)', ['um', 'arcsec'], 'um / arcsec');
  charts.sensors = mk('chart-sensors', 'sensor lengths - first shown', ['1', '2', '3', '4', '5', '6'], 'um');
  charts.forces = mk('chart-forces', 'actuator forces', ['1', '2', '3', '4', '5', '6'], 'N');
  charts.latency = mk('chart-latency', 'loop latency sensor -> command', ['last', 'max'], 'us');
  // Each chart in its own slot of the half second.
  Object.values(charts).forEach((c, k, all) => {
    setTimeout(() => setInterval(() => {
      if (document.hidden) return;
      const t0 = performance.now();
      c.draw();
      stats.chartMs.push(performance.now() - t0);
      if (stats.chartMs.length > 10000) stats.chartMs.shift();
    }, CHART_PERIOD_MS), (CHART_PERIOD_MS * k) / all.length);
  });
}
let homeSensorLengths = null;
let chartFrame = 0;
function updateCharts(f) {
  if (++chartFrame % 2) return;
  if (f.pose_error) charts.error.push([f.pose_error.translation_um, f.pose_error.rotation_arcsec]);
  if (f.sensors) {
    if (!homeSensorLengths) homeSensorLengths = f.sensors.length_m.slice();
    charts.sensors.push(f.sensors.length_m.map((v, i) => (v - homeSensorLengths[i]) * UM));
  }
  if (f.actuators) charts.forces.push(f.actuators.force_n);
  if (f.latency_us) charts.latency.push([f.latency_us.last, f.latency_us.max]);
}

// ---- frames ---------------------------------------------------------------------------------
function showPose(prefix, u) {
  for (const a of AXES) setText($(`${prefix}-${a.id}`), u ? fmt(u[a.key], 3) : '-');
}

function onFrame(f) {
  lastFrame = f;
  stats.frames += 1;
  stats.lastSeq = f.seq;
  if (f.pose && f.pose.user) showPose('pose', f.pose.user);
  const s = f.status;
  if (s) {
    setText($('state'), s.state);
    setText($('in-position'), s.in_position ? 'yes' : 'no');
    setText($('faults'), s.fault_count ? `${s.fault_count}: ${s.faults}` : 'none');
    $('faults').className = s.fault_count ? 'bad' : 'good';
    showPose('commanded', s.commanded);
    showPose('target-now', s.target);
    setLimits(s);
  }
  showPose('truth', f.truth ? f.truth.user : null);
  if (f.pose_error) {
    setText($('pose-error'), `${fmt(f.pose_error.translation_um, 3)} um, ${fmt(f.pose_error.rotation_arcsec, 3)} arcsec`);
  }
  // Acks of this console's commands (the page may have missed frames: each is numbered).
  for (const a of f.acks || []) {
    if (a.n <= lastAckN) continue;
    lastAckN = a.n;
    showAck(a.result, a.reason);
    const li = document.createElement('li');
    li.textContent = `${a.kind} ${a.command_id}: ${a.result}${a.reason ? ': ' + a.reason : ''}` +
      (a.result === 'ACK_ACCEPTED' ? ` (${fmt(a.planned_duration_s, 2)} s)` : '');
    $('acks').prepend(li);
    while ($('acks').children.length > 50) $('acks').lastChild.remove();
  }
  const ev = $('events');
  const evText = (f.events || []).slice().reverse().map((e) => `${e.from} -> ${e.to}: ${e.text}`).join('\n');
  if (ev.dataset.text !== evText) {
    ev.dataset.text = evText;
    ev.innerHTML = '';
    for (const line of evText ? evText.split('\n') : []) {
      const li = document.createElement('li'); li.textContent = line; ev.appendChild(li);
    }
  }
  showHealth(f.health || []);
  updateCharts(f);
  drawView(f);
  if (f.pose && f.pose.source_time_ns) {
    // Date.now(): the wall clock itself (performance.timeOrigin + now() drifts from it).
    const lag = Date.now() - f.pose.source_time_ns / 1e6;
    stats.lastLagMs = lag;
    stats.lags.push(lag);
    if (stats.lags.length > 100000) stats.lags.shift();
    setText($('lag'), `${fmt(lag, 1)} ms`);
  }
}

// Each service's Health: the rows are made when the set of services changes, otherwise only the
// cells whose text changed are written (a new table per frame cost a layout of it each time).
let healthNames = '';
function showHealth(list) {
  const hb = $('health');
  const names = list.map((h) => h.service).join('\n');
  if (names !== healthNames) {
    healthNames = names;
    hb.innerHTML = list.map((h) => `<tr><td class="name">${escapeHtml(h.service)}</td><td></td>` +
      '<td class="name"></td><td></td><td></td></tr>').join('');
  }
  list.forEach((h, i) => {
    const tr = hb.rows[i];
    const cls = h.stale ? 'stale' : '';
    if (tr.className !== cls) tr.className = cls;
    setText(tr.cells[1], h.state);
    setText(tr.cells[2], h.text);
    setText(tr.cells[3], fmt(h.loop_rate_hz, 0));
    setText(tr.cells[4], fmt(h.age_s, 2));
  });
}

function escapeHtml(s) {
  return String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
}

let pendingShown = [];
function onShown() {
  const t = Date.now();
  for (const p of pendingShown) p.shown = t;
  pendingShown = [];
}

function onMessage(ev) {
  const arrived = Date.now();
  let m;
  try { m = JSON.parse(ev.data); } catch (e) { return; }
  if (m.type === 'frame') {
    const t0 = performance.now();
    onFrame(m);
    stats.jsMs.push(performance.now() - t0);
    if (stats.jsMs.length > 100000) stats.jsMs.shift();
    ws.send(SEEN);  // the server sends the next frame once this one is shown (flow control)
    if (m.pose && m.pose.source_time_ns) {
      const p = {
        src: m.pose.source_time_ns / 1e6, recv: m.pose.recv_time_ns / 1e6, built: m.time_ns / 1e6,
        arrived: arrived, handled: Date.now(), shown: NaN,
      };
      stats.parts.push(p);
      if (stats.parts.length > 20000) stats.parts.shift();
      if (!pendingShown.length) requestAnimationFrame(onShown);
      pendingShown.push(p);
    }
  }
  else if (m.type === 'hello') {
    stats.hello = m;
    geometry = m.geometry;
    setMode(m);
    if (view.mode === 'none') initView(geometry);
  } else if (m.type === 'sent') showAck('SENT', `${m.kind} (command ${m.command_id}), waiting for the planner`);
  else if (m.type === 'refused') showAck('REFUSED', m.reason);
}

function connect() {
  const proto = window.location.protocol === 'https:' ? 'wss:' : 'ws:';
  ws = new WebSocket(`${proto}//${window.location.host}/ws?token=${encodeURIComponent(token)}`);
  ws.onopen = () => { setText($('connection'), 'connected'); $('connection').className = 'good'; };
  ws.onmessage = onMessage;
  ws.onclose = () => {
    setText($('connection'), 'disconnected, retrying'); $('connection').className = 'bad';
    setTimeout(connect, 1000);
  };
}

// ---- recordings -----------------------------------------------------------------------------
// The recorder's files (GET /api/recordings); a file's topics, a topic's numeric fields and one
// field against time (GET /api/recording/{topics,fields,series}), plotted with Debian's Chart.js
// (drawn once per request: off the live path).
function api(path, params) {
  const q = new URLSearchParams(params || {}).toString();
  return fetch(`/api/${path}${q ? '?' + q : ''}`).then((r) => r.json().catch(() => ({})).then((j) => {
    if (!r.ok) throw new Error(j.error || `${r.status} ${r.statusText}`);
    return j;
  }));
}
function recordingStatus(text, bad) {
  setText($('recording-status'), text);
  $('recording-status').className = bad ? 'small bad' : 'small';
}
function fillSelect(sel, items) {
  sel.innerHTML = '';
  for (const it of items) {
    const o = document.createElement('option');
    o.value = it.value; o.textContent = it.text;
    sel.appendChild(o);
  }
}
function listRecordings() {
  return api('recordings').then((j) => {
    const ul = $('recordings');
    ul.innerHTML = '';
    const files = (j.files || []).filter((f) => /\.hxr$/.test(f.name));
    for (const f of j.files || []) {
      const li = document.createElement('li');
      li.textContent = `${f.name} (${(f.size_bytes / 1048576).toFixed(2)} MiB)`;
      ul.appendChild(li);
    }
    if (!(j.files || []).length) ul.innerHTML = '<li>no recordings</li>';
    fillSelect($('recording-file'), files.map((f) => ({ value: f.name, text: f.name })));
    if (files.length) return loadTopics();
    return null;
  }).catch((e) => recordingStatus(`recordings: ${e.message}`, true));
}
function loadTopics() {
  const file = $('recording-file').value;
  recordingStatus(`reading ${file} ...`);
  return api('recording/topics', { file: file }).then((j) => {
    fillSelect($('recording-topic'), j.topics.map((t) => ({ value: t.name, text: `${t.name} (${t.samples})` })));
    recordingStatus(`${file}: ${j.topics.length} topics`);
    if (j.topics.length) return loadFields();
    return null;
  }).catch((e) => recordingStatus(`${file}: ${e.message}`, true));
}
function loadFields() {
  const file = $('recording-file').value, topic = $('recording-topic').value;
  return api('recording/fields', { file: file, topic: topic }).then((j) => {
    fillSelect($('recording-field'), j.fields.map((f) => ({ value: f.path, text: f.unit ? `${f.path} (${f.unit})` : f.path })));
  }).catch((e) => recordingStatus(`${topic}: ${e.message}`, true));
}
let recordingChart = null;
function plotRecording() {
  const file = $('recording-file').value, topic = $('recording-topic').value, field = $('recording-field').value;
  if (!file || !topic || !field) { recordingStatus('pick a file, a topic and a field', true); return null; }
  recordingStatus(`reading ${topic} ${field} ...`);
  return api('recording/series', { file: file, topic: topic, field: field }).then((j) => {
    const points = j.t_s.map((t, i) => ({ x: t, y: j.v[i] }));
    const label = j.unit ? `${field} (${j.unit})` : field;
    if (recordingChart) recordingChart.destroy();
    recordingChart = window.Chart ? new Chart($('recording-plot'), {
      type: 'line',
      data: { datasets: [{ label: label, data: points, borderColor: COLORS[1], borderWidth: 1, pointRadius: 0 }] },
      options: {
        animation: false, responsive: true, maintainAspectRatio: false, parsing: true,
        plugins: { title: { display: true, text: `${file}: ${topic}` } },
        scales: { x: { type: 'linear', title: { display: true, text: 'time since the recording\'s first sample (s)' } },
          y: { title: { display: true, text: label } } },
      },
    }) : null;
    const finite = j.v.filter((v) => typeof v === 'number');
    const lo = Math.min(...finite), hi = Math.max(...finite);
    recordingStatus(`${points.length} points of ${j.samples} samples (every ${j.every}): ${topic} ${label}, ` +
      `${fmt(lo, 9)} .. ${fmt(hi, 9)}`);
    stats.recordingPlot = { points: points.length, samples: j.samples, min: lo, max: hi, unit: j.unit };
  }).catch((e) => recordingStatus(`${topic} ${field}: ${e.message}`, true));
}
function wireRecordings() {
  $('recording-file').addEventListener('change', loadTopics);
  $('recording-topic').addEventListener('change', loadFields);
  $('recording-plot-button').addEventListener('click', plotRecording);
}

buildPoseRows();
wireButtons();
wireRecordings();
initCharts();
connect();
