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
window.addEventListener('DOMContentLoaded', async function init() {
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
});
