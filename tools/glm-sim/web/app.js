// glm-sim editor (thesis app. C.3): draw a world, place the robot, record a macro or a
// path, run the simulation on the server and step through its scans. No dependencies.
'use strict';

const $ = (id) => document.getElementById(id);
const DEG = Math.PI / 180;

// Field tables: [key, label, unit]; 'deg' fields are stored in radians and shown in
// degrees (a field keeps its exact stored value until the user edits it).
const LASER_FIELDS = [
  ['angle_min', 'angle min', 'deg'], ['angle_max', 'angle max', 'deg'],
  ['resolution', 'resolution', 'deg'], ['sigma', 'σ (m)', 'm'], ['max_range', 'max range (m)', 'm'],
  ['p_a', 'p_A (no return)', ''], ['p_b', 'p_B (short)', ''], ['p_c', 'p_C (normal)', ''],
];
const MOUNT_FIELDS = [['x', 'mount x (m)', 'm'], ['y', 'mount y (m)', 'm'], ['theta', 'mount θ', 'deg']];
const SONAR_FIELDS = [
  ['count', 'sonars', 'int'], ['radius', 'ring radius (m)', 'm'], ['offset', 'offset', 'deg'],
  ['cone', 'cone width', 'deg'], ['sigma', 'σ (m)', 'm'], ['max_range', 'max range (m)', 'm'],
];

const S = {
  walls: [], env: { w: 10, h: 10, grid: 0.5 },
  laser: null, extras: [], sonar: null, sonarDefault: null,
  start: { x: 1, y: 1, theta: 0 }, plan: 'macro', step: 0.1, turn: 10 * DEG,
  actions: [], waypoints: [], odometry: null,
  mode: 'select', selected: -1, recording: false,
  view: { scale: 50, ox: 40, oy: 500 },
  drag: null, poly: null, hover: null,
  planned: null, run: null, scan: 0, playing: null, runInputs: null,
};
window.glm = { state: S }; // read by the browser tests

// ---------- errors and status ----------
function showError(msg) { const e = $('error'); e.textContent = msg; e.hidden = false; }
function clearError() { $('error').hidden = true; $('error').textContent = ''; }
function status(msg) { $('status').textContent = msg; }
$('error').addEventListener('click', clearError);

async function api(method, path, body) {
  const opts = { method, headers: {} };
  if (body !== undefined) { opts.body = JSON.stringify(body); opts.headers['Content-Type'] = 'application/json'; }
  const res = await fetch(path, opts);
  const text = await res.text();
  let data = null;
  try { data = JSON.parse(text); } catch (_) { data = { error: text || res.statusText }; }
  if (!res.ok) { const err = new Error(data.error || res.statusText); err.data = data; err.status = res.status; throw err; }
  return data;
}

// ---------- files ----------
function worldFile() {
  return { walls: S.walls.map((w) => {
    const r = { label: w.label, x0: w.x0, y0: w.y0, x1: w.x1, y1: w.y1 };
    if (w.name) r.name = w.name;
    return r;
  }) };
}
function trajectoryFile() {
  const t = { start: { x: S.start.x, y: S.start.y, theta: S.start.theta } };
  if (S.plan === 'macro') t.macro = { step: S.step, turn: S.turn, actions: S.actions.slice() };
  else t.path = { waypoints: S.waypoints.map((p) => [p[0], p[1]]), step: S.step };
  if (S.odometry) t.odometry = S.odometry;
  return t;
}
function robotFile() {
  const r = { lasers: [{ mount: { x: 0, y: 0, theta: 0 }, laser: S.laser }].concat(S.extras) };
  if (S.sonar) r.sonar = S.sonar;
  return r;
}
function hasExtras() { return S.extras.length > 0 || S.sonar !== null; }
function runBody() {
  const b = { world: worldFile(), trajectory: trajectoryFile(), seed: Number($('seed').value), extractor: $('extractor').value };
  if (hasExtras()) b.robot = robotFile(); else b.laser = S.laser;
  return b;
}
function saveText(name, text, type) {
  const url = URL.createObjectURL(new Blob([text], { type: type || 'application/json' }));
  const a = document.createElement('a');
  a.href = url; a.download = name; document.body.appendChild(a); a.click(); a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}
const pretty = (o) => JSON.stringify(o, null, 2) + '\n';
$('save-world').onclick = () => saveText('world.json', pretty(worldFile()));
$('save-trajectory').onclick = () => saveText('trajectory.json', pretty(trajectoryFile()));
$('save-laser').onclick = () => saveText('laser.json', pretty(S.laser));
$('save-robot').onclick = () => saveText('robot.json', pretty(robotFile()));

async function download(file) {
  status(`simulating for ${file}…`);
  try {
    const res = await fetch(`/api/export/${file}`, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(runBody()) });
    const text = await res.text();
    if (!res.ok) { let m = text; try { m = JSON.parse(text).error; } catch (_) {} throw new Error(m); }
    saveText(file, text, file.endsWith('.json') ? 'application/json' : 'text/plain');
    status(`${file} downloaded`);
  } catch (e) { showError(`${file}: ${e.message}`); status(''); }
}
$('dl-dat').onclick = () => download('scans.dat');
$('dl-truth').onclick = () => download('truth.json');

function setWorld(file) {
  S.walls = file.walls.map((w) => ({ label: w.label, x0: w.x0, y0: w.y0, x1: w.x1, y1: w.y1, name: w.name || '' }));
  S.selected = -1;
  let w = S.env.w, h = S.env.h;
  for (const x of S.walls) { w = Math.max(w, x.x0, x.x1); h = Math.max(h, x.y0, x.y1); }
  S.env.w = Math.ceil(w); S.env.h = Math.ceil(h);
  $('env-width').value = S.env.w; $('env-height').value = S.env.h;
  clearRun(); renderWalls(); fit();
}
function setTrajectory(t) {
  S.start = { x: t.start.x, y: t.start.y, theta: t.start.theta };
  S.odometry = t.odometry || null;
  if (t.macro) { S.plan = 'macro'; S.step = t.macro.step; S.turn = t.macro.turn; S.actions = t.macro.actions.slice(); }
  else { S.plan = 'path'; S.step = t.path.step; S.waypoints = t.path.waypoints.map((p) => [p[0], p[1]]); }
  syncTrajectoryInputs(); trajectoryChanged();
}
function setLaser(l) { S.laser = Object.assign({}, l); buildLaserFields(); validateLaser(); }
function setRobot(r) {
  setLaser(r.lasers[0].laser);
  S.extras = r.lasers.slice(1).map((m) => ({ mount: Object.assign({}, m.mount), laser: Object.assign({}, m.laser) }));
  S.sonar = r.sonar ? Object.assign({ offset: 0 }, r.sonar) : null;
  buildExtras();
}

$('file-load').addEventListener('change', async (ev) => {
  const f = ev.target.files[0];
  ev.target.value = '';
  if (!f) return;
  try {
    const obj = JSON.parse(await f.text());
    if (obj.walls) { await api('POST', '/api/world', obj); setWorld(obj); status(`world ${f.name}: ${obj.walls.length} walls`); }
    else if (obj.start) { await api('POST', '/api/trajectory', obj); setTrajectory(obj); status(`trajectory ${f.name}`); }
    else if (obj.lasers) { await api('POST', '/api/robot', obj); setRobot(obj); status(`robot ${f.name}`); }
    else if (obj.angle_min !== undefined) { await api('POST', '/api/laser', obj); setLaser(obj); status(`laser ${f.name}`); }
    else throw new Error('not a world, trajectory, laser or robot file');
    clearError();
  } catch (e) { showError(`${f.name}: ${e.message}`); }
});

$('btn-benchmark').onclick = async () => {
  try {
    const b = await api('GET', '/api/benchmark');
    S.env.w = 0; S.env.h = 0; setWorld(b.world); setTrajectory(b.trajectory); setLaser(b.laser);
    S.extras = []; S.sonar = null; buildExtras();
    $('seed').value = b.seed; clearError(); status('benchmark loaded: 29 walls, 350 scans');
  } catch (e) { showError(`benchmark: ${e.message}`); }
};
$('btn-new').onclick = () => {
  S.walls = []; S.actions = []; S.waypoints = []; S.odometry = null; S.selected = -1;
  clearRun(); renderWalls(); syncTrajectoryInputs(); trajectoryChanged(); fit();
};

// ---------- view ----------
const canvas = $('canvas');
const ctx = canvas.getContext('2d');
const toScreen = (x, y) => [S.view.ox + x * S.view.scale, S.view.oy - y * S.view.scale];
const toWorld = (sx, sy) => [(sx - S.view.ox) / S.view.scale, (S.view.oy - sy) / S.view.scale];
window.glm.worldToClient = (x, y) => { const r = canvas.getBoundingClientRect(); const [sx, sy] = toScreen(x, y); return [r.left + sx, r.top + sy]; };
function resize() {
  const r = canvas.getBoundingClientRect(), d = window.devicePixelRatio || 1;
  canvas.width = Math.max(1, Math.round(r.width * d)); canvas.height = Math.max(1, Math.round(r.height * d));
  draw();
}
function fit() {
  const r = canvas.getBoundingClientRect();
  let x0 = 0, y0 = 0, x1 = S.env.w, y1 = S.env.h;
  for (const w of S.walls) { x0 = Math.min(x0, w.x0, w.x1); y0 = Math.min(y0, w.y0, w.y1); x1 = Math.max(x1, w.x0, w.x1); y1 = Math.max(y1, w.y0, w.y1); }
  const s = Math.min((r.width - 40) / Math.max(x1 - x0, 1e-3), (r.height - 40) / Math.max(y1 - y0, 1e-3));
  S.view.scale = Math.max(s, 1e-3);
  S.view.ox = (r.width - (x1 - x0) * S.view.scale) / 2 - x0 * S.view.scale;
  S.view.oy = (r.height + (y1 - y0) * S.view.scale) / 2 + y0 * S.view.scale;
  draw();
}
function zoom(f, sx, sy) {
  const r = canvas.getBoundingClientRect();
  if (sx === undefined) { sx = r.width / 2; sy = r.height / 2; }
  const [wx, wy] = toWorld(sx, sy);
  S.view.scale = Math.min(Math.max(S.view.scale * f, 1), 5000);
  S.view.ox = sx - wx * S.view.scale; S.view.oy = sy + wy * S.view.scale;
  draw();
}
$('zoom-in').onclick = () => zoom(1.25); $('zoom-out').onclick = () => zoom(0.8); $('zoom-fit').onclick = fit;
canvas.addEventListener('wheel', (ev) => { ev.preventDefault(); zoom(ev.deltaY < 0 ? 1.15 : 1 / 1.15, ev.offsetX, ev.offsetY); }, { passive: false });
window.addEventListener('resize', resize);

// ---------- drawing ----------
function line(x0, y0, x1, y1) { const a = toScreen(x0, y0), b = toScreen(x1, y1); ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke(); }
function dot(x, y, r) { const a = toScreen(x, y); ctx.beginPath(); ctx.arc(a[0], a[1], r, 0, 2 * Math.PI); ctx.fill(); }
function robotGlyph(x, y, th, color) {
  const a = toScreen(x, y), r = Math.max(5, 0.2 * S.view.scale);
  ctx.strokeStyle = color; ctx.fillStyle = color; ctx.lineWidth = 2;
  ctx.beginPath(); ctx.arc(a[0], a[1], r, 0, 2 * Math.PI); ctx.stroke();
  ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(a[0] + 1.8 * r * Math.cos(th), a[1] - 1.8 * r * Math.sin(th)); ctx.stroke();
}
function compose(p, x, y) { const c = Math.cos(p[2]), s = Math.sin(p[2]); return [p[0] + c * x - s * y, p[1] + s * x + c * y]; }
function draw() {
  const d = window.devicePixelRatio || 1;
  ctx.setTransform(d, 0, 0, d, 0, 0);
  const r = canvas.getBoundingClientRect();
  ctx.clearRect(0, 0, r.width, r.height);
  // Environment and grid.
  const g = S.env.grid;
  ctx.lineWidth = 1;
  if (g > 0 && g * S.view.scale >= 4 && S.env.w / g < 5000 && S.env.h / g < 5000) {
    ctx.strokeStyle = '#e7ebf0';
    for (let i = 0; i * g <= S.env.w + 1e-9; i++) line(i * g, 0, i * g, S.env.h);
    for (let j = 0; j * g <= S.env.h + 1e-9; j++) line(0, j * g, S.env.w, j * g);
  }
  ctx.strokeStyle = '#9aa6b2'; ctx.setLineDash([6, 4]);
  line(0, 0, S.env.w, 0); line(S.env.w, 0, S.env.w, S.env.h); line(S.env.w, S.env.h, 0, S.env.h); line(0, S.env.h, 0, 0);
  ctx.setLineDash([]);
  // Walls.
  ctx.font = '10px system-ui';
  S.walls.forEach((w, i) => {
    const sel = i === S.selected;
    ctx.strokeStyle = sel ? '#f08c00' : (S.run ? '#5d6873' : '#1d232b'); ctx.lineWidth = sel ? 4 : 2.2;
    line(w.x0, w.y0, w.x1, w.y1);
    if (S.view.scale > 25) { ctx.fillStyle = '#6b7580'; const a = toScreen((w.x0 + w.x1) / 2, (w.y0 + w.y1) / 2); ctx.fillText(String(w.label), a[0] + 3, a[1] - 3); }
    if (sel) { ctx.fillStyle = '#f08c00'; dot(w.x0, w.y0, 5); dot(w.x1, w.y1, 5); }
  });
  // Planned trajectory.
  if (S.planned) {
    ctx.strokeStyle = 'rgba(47,111,208,0.55)'; ctx.lineWidth = 1.5;
    const p = S.planned.path;
    ctx.beginPath();
    p.forEach((q, i) => { const a = toScreen(q[0], q[1]); if (i) ctx.lineTo(a[0], a[1]); else ctx.moveTo(a[0], a[1]); });
    ctx.stroke();
    ctx.fillStyle = 'rgba(47,111,208,0.7)';
    for (const q of S.planned.shots) dot(q[0], q[1], 1.6);
  }
  if (S.plan === 'path') {
    ctx.fillStyle = '#2f6fd0'; ctx.font = '11px system-ui';
    S.waypoints.forEach((q, i) => { dot(q[0], q[1], 4); const a = toScreen(q[0], q[1]); ctx.fillText(String(i + 1), a[0] + 6, a[1] - 6); });
  }
  // Scan of the run.
  drawScan();
  // Line or polygon in progress.
  ctx.strokeStyle = '#2f6fd0'; ctx.lineWidth = 2; ctx.setLineDash([5, 3]);
  if (S.drag && S.drag.kind === 'line') line(S.drag.a[0], S.drag.a[1], S.drag.b[0], S.drag.b[1]);
  if (S.poly) {
    const v = S.poly.concat(S.hover ? [S.hover] : []);
    for (let i = 1; i < v.length; i++) line(v[i - 1][0], v[i - 1][1], v[i][0], v[i][1]);
    ctx.fillStyle = '#2f6fd0'; for (const p of S.poly) dot(p[0], p[1], 3.5);
  }
  ctx.setLineDash([]);
  // Start pose (or the drag that sets it).
  const st = S.drag && S.drag.kind === 'robot' ? S.drag.pose : S.start;
  robotGlyph(st.x, st.y, st.theta, '#1f8f4e');
}
function drawScan() {
  const run = S.run;
  if (!run || !run.shots.length) return;
  const shot = run.shots[S.scan];
  const lasers = run.robot.lasers;
  shot.lasers.forEach((ls, li) => {
    const L = lasers[li].laser;
    for (let k = 0; k < ls.ranges.length; k++) {
      const rg = ls.ranges[k], a = L.angle_min + k * L.resolution;
      const p = compose(ls.pose, rg * Math.cos(a), rg * Math.sin(a));
      const c = ls.cases[k];
      ctx.fillStyle = li > 0 ? '#8e44ad' : c === 'A' ? '#b4bcc5' : c === 'B' ? '#e08a00' : '#1565c0';
      dot(p[0], p[1], c === 'C' ? 2.1 : 1.7);
    }
  });
  if (run.robot.sonar) {
    const R = run.robot.sonar;
    ctx.fillStyle = 'rgba(0,150,136,0.16)'; ctx.strokeStyle = 'rgba(0,150,136,0.6)'; ctx.lineWidth = 1;
    shot.sonar.forEach((rg, j) => {
      const a = R.offset + j * 2 * Math.PI / R.count;
      const o = compose(shot.robot, R.radius * Math.cos(a), R.radius * Math.sin(a));
      const th = shot.robot[2] + a, c = toScreen(o[0], o[1]);
      ctx.beginPath(); ctx.moveTo(c[0], c[1]);
      ctx.arc(c[0], c[1], rg * S.view.scale, -(th + R.cone / 2), -(th - R.cone / 2));
      ctx.closePath(); ctx.fill(); ctx.stroke();
    });
  }
  ctx.strokeStyle = 'rgba(211,32,32,0.9)'; ctx.lineWidth = 3.5; ctx.lineCap = 'round';
  for (const l of shot.lines) line(l[0], l[1], l[2], l[3]);
  robotGlyph(shot.robot[0], shot.robot[1], shot.robot[2], '#0b5d2c');
}

// ---------- modes and mouse ----------
function setMode(m) {
  S.mode = m; S.poly = null; S.drag = null;
  for (const b of document.querySelectorAll('#modes button')) b.classList.toggle('active', b.dataset.mode === m);
  draw();
}
for (const b of document.querySelectorAll('#modes button')) b.onclick = () => setMode(b.dataset.mode);
function snap(p) {
  if (!$('snap').checked || !(S.env.grid > 0)) return p;
  const g = S.env.grid, r = (v) => Math.round(Math.round(v / g) * g * 1e9) / 1e9;
  return [r(p[0]), r(p[1])];
}
function eventWorld(ev) { return toWorld(ev.offsetX, ev.offsetY); }
function segDistPx(w, sx, sy) {
  const a = toScreen(w.x0, w.y0), b = toScreen(w.x1, w.y1);
  const ex = b[0] - a[0], ey = b[1] - a[1], ee = ex * ex + ey * ey;
  const t = ee > 0 ? Math.min(1, Math.max(0, ((sx - a[0]) * ex + (sy - a[1]) * ey) / ee)) : 0;
  return Math.hypot(a[0] + t * ex - sx, a[1] + t * ey - sy);
}
function nextLabel() { return S.walls.reduce((m, w) => Math.max(m, w.label + 1), 0); }
function addWall(a, b) {
  if (a[0] === b[0] && a[1] === b[1]) { showError('zero-length wall: both endpoints coincide (press, drag, then release)'); return false; }
  S.walls.push({ label: nextLabel(), x0: a[0], y0: a[1], x1: b[0], y1: b[1], name: '' });
  return true;
}
canvas.addEventListener('contextmenu', (ev) => ev.preventDefault());
canvas.addEventListener('auxclick', (ev) => ev.preventDefault());
canvas.addEventListener('pointerdown', (ev) => {
  canvas.focus();
  const p = eventWorld(ev), q = snap(p);
  if (ev.button === 1) ev.preventDefault();
  if (ev.shiftKey || (S.mode !== 'polygon' && ev.button === 1)) { S.drag = { kind: 'pan', sx: ev.offsetX, sy: ev.offsetY, ox: S.view.ox, oy: S.view.oy }; return; }
  if (S.mode === 'polygon') {
    if (ev.button === 0) { if (!S.poly) S.poly = []; const last = S.poly[S.poly.length - 1]; if (!last || last[0] !== q[0] || last[1] !== q[1]) S.poly.push(q); }
    else if (ev.button === 2) closePolygon();
    else if (ev.button === 1) { S.poly = null; status('polygon cancelled'); }
    draw(); return;
  }
  if (ev.button !== 0) { if (S.mode === 'waypoint' && ev.button === 2) { S.waypoints.pop(); trajectoryChanged(); } return; }
  canvas.setPointerCapture(ev.pointerId);
  if (S.mode === 'line') S.drag = { kind: 'line', a: q, b: q };
  else if (S.mode === 'robot') S.drag = { kind: 'robot', pose: { x: q[0], y: q[1], theta: S.start.theta } };
  else if (S.mode === 'waypoint') { S.waypoints.push(q); trajectoryChanged(); }
  else if (S.mode === 'select') {
    const w = S.walls[S.selected];
    if (w) {
      for (const end of [0, 1]) {
        const e = toScreen(end ? w.x1 : w.x0, end ? w.y1 : w.y0);
        if (Math.hypot(e[0] - ev.offsetX, e[1] - ev.offsetY) < 7) { S.drag = { kind: 'end', end, from: q }; return; }
      }
    }
    let best = -1, bd = 7;
    S.walls.forEach((x, i) => { const d = segDistPx(x, ev.offsetX, ev.offsetY); if (d < bd) { bd = d; best = i; } });
    select(best);
    if (best >= 0) { const x = S.walls[best]; S.drag = { kind: 'move', from: q, orig: [x.x0, x.y0, x.x1, x.y1] }; }
    else S.drag = { kind: 'pan', sx: ev.offsetX, sy: ev.offsetY, ox: S.view.ox, oy: S.view.oy };
  }
  draw();
});
canvas.addEventListener('pointermove', (ev) => {
  const p = eventWorld(ev), q = snap(p);
  $('cursor').textContent = `x ${p[0].toFixed(2)}  y ${p[1].toFixed(2)}`;
  S.hover = q;
  const d = S.drag;
  if (d) {
    if (d.kind === 'pan') { S.view.ox = d.ox + ev.offsetX - d.sx; S.view.oy = d.oy + ev.offsetY - d.sy; }
    else if (d.kind === 'line') d.b = q;
    else if (d.kind === 'robot') { const dx = p[0] - d.pose.x, dy = p[1] - d.pose.y; if (Math.hypot(dx, dy) * S.view.scale > 4) d.pose.theta = Math.atan2(dy, dx); }
    else if (d.kind === 'move') {
      const w = S.walls[S.selected], dx = q[0] - d.from[0], dy = q[1] - d.from[1];
      [w.x0, w.y0, w.x1, w.y1] = [d.orig[0] + dx, d.orig[1] + dy, d.orig[2] + dx, d.orig[3] + dy];
      d.moved = true;
    } else if (d.kind === 'end') {
      const w = S.walls[S.selected];
      if (d.end) { w.x1 = q[0]; w.y1 = q[1]; } else { w.x0 = q[0]; w.y0 = q[1]; }
      d.moved = true;
    }
  }
  draw();
});
canvas.addEventListener('pointerup', (ev) => {
  const d = S.drag;
  S.drag = null;
  if (!d || ev.button !== 0 && d.kind !== 'pan') { draw(); return; }
  if (d.kind === 'line') { if (addWall(d.a, d.b)) { clearError(); renderWalls(); } }
  else if (d.kind === 'robot') { S.start = d.pose; syncTrajectoryInputs(); trajectoryChanged(); }
  else if ((d.kind === 'move' || d.kind === 'end') && d.moved) { renderWalls(); worldChanged(); }
  draw();
});
function closePolygon() {
  const v = S.poly || [];
  S.poly = null;
  if (v.length < 3) { showError('a polygon needs at least 3 vertices (secondary button closes it)'); return; }
  for (let i = 0; i < v.length; i++) addWall(v[i], v[(i + 1) % v.length]);
  clearError(); renderWalls(); status(`polygon of ${v.length} walls`);
}
function select(i) { S.selected = i; for (const tr of document.querySelectorAll('#walls tbody tr')) tr.classList.toggle('selected', Number(tr.dataset.i) === i); draw(); }
function deleteWall(i) { if (i < 0 || i >= S.walls.length) return; S.walls.splice(i, 1); S.selected = -1; renderWalls(); draw(); }
$('delete-wall').onclick = () => deleteWall(S.selected);

// ---------- wall list ----------
function renderWalls() {
  const tb = document.querySelector('#walls tbody');
  tb.textContent = '';
  S.walls.forEach((w, i) => {
    const tr = document.createElement('tr');
    tr.dataset.i = i;
    if (i === S.selected) tr.className = 'selected';
    for (const k of ['label', 'x0', 'y0', 'x1', 'y1', 'name']) {
      const td = document.createElement('td'), inp = document.createElement('input');
      inp.type = k === 'name' ? 'text' : 'number'; inp.step = 'any'; inp.value = w[k];
      if (k === 'name') inp.className = 'name';
      inp.dataset.k = k;
      inp.addEventListener('focus', () => select(i));
      inp.addEventListener('change', () => {
        if (k === 'name') w.name = inp.value;
        else { const v = Number(inp.value); if (inp.value.trim() === '' || !Number.isFinite(v)) { inp.classList.add('invalid'); showError(`wall ${w.label}: ${k} is not a number`); return; } w[k] = v; }
        inp.classList.remove('invalid'); worldChanged(); draw();
      });
      td.appendChild(inp); tr.appendChild(td);
    }
    const td = document.createElement('td'), del = document.createElement('button');
    del.textContent = '✕'; del.title = 'delete this wall'; del.className = 'del';
    del.onclick = () => deleteWall(i);
    td.appendChild(del); tr.appendChild(td);
    tr.addEventListener('click', (ev) => { if (ev.target.tagName !== 'INPUT' && ev.target.tagName !== 'BUTTON') select(i); });
    tb.appendChild(tr);
  });
  $('wall-count').textContent = `(${S.walls.length})`;
  worldChanged();
}
let worldTimer = null;
function worldChanged() {
  clearTimeout(worldTimer);
  if (!S.walls.length) return;
  worldTimer = setTimeout(async () => {
    try { await api('POST', '/api/world', worldFile()); $('err-env').textContent = ''; }
    catch (e) { showError(`world: ${e.message}`); }
  }, 150);
}

// ---------- environment ----------
for (const id of ['env-width', 'env-height', 'env-grid']) {
  $(id).addEventListener('change', () => {
    const w = Number($('env-width').value), h = Number($('env-height').value), g = Number($('env-grid').value);
    if (!(w > 0 && h > 0 && Number.isFinite(w) && Number.isFinite(h))) { $('err-env').textContent = 'size must be > 0'; return; }
    if (!(g > 0 && Number.isFinite(g))) { $('err-env').textContent = 'grid must be > 0'; return; }
    $('err-env').textContent = '';
    S.env = { w, h, grid: g }; draw();
  });
}

// ---------- numeric field groups (laser, mounts, sonar) ----------
function fieldGroup(container, fields, obj, prefix, onChange) {
  container.textContent = '';
  for (const [k, label, unit] of fields) {
    const row = document.createElement('div'); row.className = 'field';
    const lab = document.createElement('label'); lab.textContent = label + (unit === 'deg' ? ' (°)' : ''); lab.htmlFor = `${prefix}-${k}`;
    const inp = document.createElement('input'); inp.type = 'number'; inp.step = 'any'; inp.id = `${prefix}-${k}`;
    const v = obj[k];
    inp.value = unit === 'deg' ? +(v / DEG).toPrecision(12) : v;
    const err = document.createElement('span'); err.className = 'err'; err.id = `err-${prefix}-${k}`;
    inp.addEventListener('input', () => {
      const n = Number(inp.value);
      if (inp.value.trim() === '' || !Number.isFinite(n)) { setFieldError(prefix, k, 'must be a finite number'); return; }
      if (unit === 'int' && !Number.isInteger(n)) { setFieldError(prefix, k, 'must be a whole number'); return; }
      obj[k] = unit === 'deg' ? n * DEG : n;
      setFieldError(prefix, k, '');
      onChange();
    });
    row.append(lab, inp, err); container.appendChild(row);
  }
}
function setFieldError(prefix, k, msg) {
  const e = $(`err-${prefix}-${k}`), i = $(`${prefix}-${k}`);
  if (e) e.textContent = msg;
  if (i) i.classList.toggle('invalid', !!msg);
}
function clearFieldErrors(prefix, fields) { for (const [k] of fields) setFieldError(prefix, k, ''); }
function buildLaserFields() { fieldGroup($('laser-fields'), LASER_FIELDS, S.laser, 'laser', validateLaser); }
let laserTimer = null;
function validateLaser() {
  clearTimeout(laserTimer);
  laserTimer = setTimeout(async () => {
    try {
      const r = await api('POST', '/api/laser', S.laser);
      clearFieldErrors('laser', LASER_FIELDS);
      $('laser-beams').textContent = `${r.beams} beams per scan`;
    } catch (e) {
      clearFieldErrors('laser', LASER_FIELDS);
      const f = e.data && e.data.field;
      if (f) setFieldError('laser', f, e.message.replace(/^invalid laser field \w+: /, ''));
      else showError(`laser: ${e.message}`);
      $('laser-beams').textContent = 'invalid laser';
    }
  }, 120);
}
function buildExtras() {
  const c = $('extra-lasers');
  c.textContent = '';
  S.extras.forEach((m, i) => {
    const box = document.createElement('div'); box.className = 'extra';
    const head = document.createElement('div'); head.className = 'row';
    head.textContent = `laser ${i + 1} `;
    const rm = document.createElement('button'); rm.textContent = 'remove';
    rm.onclick = () => { S.extras.splice(i, 1); buildExtras(); };
    head.appendChild(rm);
    const mount = document.createElement('div'), las = document.createElement('div');
    fieldGroup(mount, MOUNT_FIELDS, m.mount, `mount${i + 1}`, validateRobot);
    fieldGroup(las, LASER_FIELDS, m.laser, `laser${i + 1}`, validateRobot);
    box.append(head, mount, las); c.appendChild(box);
  });
  $('sonar-on').checked = S.sonar !== null;
  if (S.sonar) fieldGroup($('sonar-fields'), SONAR_FIELDS, S.sonar, 'sonar', validateRobot);
  else $('sonar-fields').textContent = '';
  validateRobot();
}
$('add-laser').onclick = () => {
  S.extras.push({ mount: { x: -0.2, y: 0, theta: Math.PI }, laser: Object.assign({}, S.laser) });
  buildExtras();
};
$('sonar-on').onchange = () => { S.sonar = $('sonar-on').checked ? Object.assign({}, S.sonarDefault) : null; buildExtras(); };
let robotTimer = null;
function validateRobot() {
  clearTimeout(robotTimer);
  robotTimer = setTimeout(async () => {
    if (!hasExtras()) { $('err-robot').textContent = ''; return; }
    try { await api('POST', '/api/robot', robotFile()); $('err-robot').textContent = ''; clearFieldErrors('sonar', SONAR_FIELDS); }
    catch (e) {
      $('err-robot').textContent = e.message;
      if (e.data && e.data.part === 'sonar' && e.data.field) setFieldError('sonar', e.data.field, e.message.replace(/^invalid sonar field \w+: /, ''));
    }
  }, 120);
}

// ---------- trajectory ----------
function syncTrajectoryInputs() {
  $('start-x').value = +S.start.x.toPrecision(12); $('start-y').value = +S.start.y.toPrecision(12);
  $('start-theta').value = +(S.start.theta / DEG).toPrecision(12);
  $('traj-step').value = S.step; $('traj-turn').value = +(S.turn / DEG).toPrecision(12);
  for (const r of document.querySelectorAll('input[name=plan]')) r.checked = r.value === S.plan;
  $('macro-panel').hidden = S.plan !== 'macro'; $('path-panel').hidden = S.plan !== 'path';
}
const numberInput = (id, set) => $(id).addEventListener('change', () => {
  const v = Number($(id).value);
  if ($(id).value.trim() === '' || !Number.isFinite(v)) { $('err-trajectory').textContent = `${id}: not a number`; return; }
  set(v); trajectoryChanged();
});
numberInput('start-x', (v) => { S.start.x = v; });
numberInput('start-y', (v) => { S.start.y = v; });
numberInput('start-theta', (v) => { S.start.theta = v * DEG; });
numberInput('traj-step', (v) => { S.step = v; });
numberInput('traj-turn', (v) => { S.turn = v * DEG; });
for (const r of document.querySelectorAll('input[name=plan]')) r.onchange = () => { S.plan = r.value; syncTrajectoryInputs(); trajectoryChanged(); };
function addAction(a) {
  S.actions.push(a);
  if (a !== 'fire' && $('auto-fire').checked) S.actions.push('fire');
  trajectoryChanged();
}
for (const b of document.querySelectorAll('[data-action]')) b.onclick = () => addAction(b.dataset.action);
$('rec').onclick = () => {
  S.recording = !S.recording;
  $('rec').classList.toggle('recording', S.recording);
  $('rec').textContent = S.recording ? '■ Stop' : '● Record';
  if (S.recording) { S.plan = 'macro'; syncTrajectoryInputs(); canvas.focus(); }
};
$('undo-action').onclick = () => { S.actions.pop(); trajectoryChanged(); };
$('clear-actions').onclick = () => { S.actions = []; trajectoryChanged(); };
$('clear-waypoints').onclick = () => { S.waypoints = []; trajectoryChanged(); };
let trajTimer = null;
function trajectoryChanged() {
  $('actions').value = S.actions.join(' ');
  $('waypoint-count').textContent = `${S.waypoints.length} waypoints`;
  clearTimeout(trajTimer);
  trajTimer = setTimeout(async () => {
    try {
      const r = await api('POST', '/api/trajectory', trajectoryFile());
      S.planned = r; $('traj-info').textContent = `${r.scans} scans planned`; $('traj-info').dataset.scans = r.scans;
      $('err-trajectory').textContent = '';
    } catch (e) { S.planned = null; $('err-trajectory').textContent = e.message; $('traj-info').textContent = ''; }
    draw();
  }, 100);
  draw();
}

// ---------- keys ----------
document.addEventListener('keydown', (ev) => {
  const t = ev.target.tagName;
  if (t === 'INPUT' || t === 'TEXTAREA' || t === 'SELECT') return;
  const keyActions = { ArrowUp: 'forward', ArrowDown: 'backward', ArrowLeft: 'turn_ccw', ArrowRight: 'turn_cw', ' ': 'fire' };
  if (S.recording && keyActions[ev.key]) { ev.preventDefault(); addAction(keyActions[ev.key]); return; }
  const modes = { s: 'select', l: 'line', p: 'polygon', r: 'robot', w: 'waypoint' };
  if (modes[ev.key]) setMode(modes[ev.key]);
  else if (ev.key === 'Delete' || ev.key === 'Backspace') { ev.preventDefault(); deleteWall(S.selected); }
  else if (ev.key === 'Escape') { S.poly = null; S.drag = null; draw(); }
  else if (ev.key === 'Enter' && S.poly) closePolygon();
  else if (ev.key === '+' || ev.key === '=') zoom(1.25);
  else if (ev.key === '-') zoom(0.8);
  else if (ev.key === '0') fit();
  else if (ev.key === ',') showScan(S.scan - 1);
  else if (ev.key === '.') showScan(S.scan + 1);
});

// ---------- run ----------
function clearRun() {
  S.run = null; S.scan = 0; stopPlay();
  $('scan-slider').max = 0; $('scan-label').textContent = 'no run'; $('run-info').textContent = '';
  delete $('run-info').dataset.scans;
}
function showScan(k) {
  if (!S.run || !S.run.shots.length) return;
  S.scan = Math.min(Math.max(k, 0), S.run.shots.length - 1);
  $('scan-slider').value = S.scan;
  $('scan-label').textContent = `scan ${S.scan + 1} / ${S.run.shots.length}`;
  draw();
}
function stopPlay() { if (S.playing) clearInterval(S.playing); S.playing = null; $('play').textContent = 'Play'; }
$('play').onclick = () => {
  if (S.playing) return stopPlay();
  if (!S.run) return;
  if (S.scan >= S.run.shots.length - 1) showScan(0);
  $('play').textContent = 'Pause';
  S.playing = setInterval(() => { if (S.scan >= S.run.shots.length - 1) stopPlay(); else showScan(S.scan + 1); }, 80);
};
$('prev').onclick = () => showScan(S.scan - 1);
$('next').onclick = () => showScan(S.scan + 1);
$('scan-slider').oninput = () => showScan(Number($('scan-slider').value));
window.glm.showScan = showScan;
$('run').onclick = async () => {
  stopPlay(); clearError();
  const btn = $('run'); btn.disabled = true;
  $('progress').value = 0; $('progress-text').textContent = 'starting…';
  try {
    const res = await fetch('/api/run', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(runBody()) });
    if (!res.ok) {
      const text = await res.text(); let d = { error: text };
      try { d = JSON.parse(text); } catch (_) {}
      if (d.part === 'laser' && d.field) setFieldError('laser', d.field, d.error.replace(/^invalid laser field \w+: /, ''));
      throw new Error(`${d.part ? d.part + ': ' : ''}${d.error}`);
    }
    const reader = res.body.getReader(), dec = new TextDecoder();
    let buf = '', result = null;
    for (;;) {
      const { value, done } = await reader.read();
      if (value) buf += dec.decode(value, { stream: true });
      let nl;
      while ((nl = buf.indexOf('\n')) >= 0) {
        const msg = JSON.parse(buf.slice(0, nl)); buf = buf.slice(nl + 1);
        if (msg.progress) {
          const p = msg.progress; $('progress').value = p.total ? p.done / p.total : 1;
          $('progress-text').textContent = `${p.phase} ${p.done}/${p.total}`;
        } else if (msg.result) result = msg.result;
        else if (msg.error) throw new Error(msg.error);
      }
      if (done) break;
    }
    if (!result) throw new Error('the run ended without a result');
    S.run = result;
    $('scan-slider').max = Math.max(0, result.scans - 1);
    const c = result.cases;
    $('run-info').textContent = `${result.scans} scans (seed ${result.seed}); readings A ${c.A}, B ${c.B}, C ${c.C}` + (result.extractor ? `; lines by ${result.extractor}` : '');
    $('run-info').dataset.scans = result.scans;
    $('progress').value = 1; $('progress-text').textContent = 'done';
    if (result.scans) showScan(0); else { $('scan-label').textContent = 'the trajectory fires no scan'; draw(); }
  } catch (e) { showError(`run: ${e.message}`); $('progress-text').textContent = 'failed'; }
  btn.disabled = false;
};

// ---------- start ----------
(async function init() {
  setMode('select');
  resize();
  try {
    const info = await api('GET', '/api/info');
    const sel = $('extractor');
    const none = document.createElement('option'); none.value = 'none'; none.textContent = '(none)'; sel.appendChild(none);
    for (const n of info.extractors) { const o = document.createElement('option'); o.value = n; o.textContent = n; sel.appendChild(o); }
    sel.value = info.default_extractor;
    S.sonarDefault = info.defaults.sonar;
    $('seed').value = info.defaults.seed;
    setLaser(info.defaults.laser);
    const w = await api('GET', '/api/world');
    if (w.world) { setWorld(w.world); status(`world: ${w.world.walls.length} walls`); }
    else fit();
    renderWalls(); syncTrajectoryInputs(); trajectoryChanged(); buildExtras();
    document.body.dataset.ready = '1';
  } catch (e) { showError(`cannot reach the server: ${e.message}`); }
})();
