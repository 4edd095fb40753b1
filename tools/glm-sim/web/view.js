// glm-sim editor: the drawing area (view, drawing, modes and mouse) and the wall list.
// Loaded after app.js, whose state S and helpers it uses.
'use strict';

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

