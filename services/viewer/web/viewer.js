// quadsoccer viewer: draws what /api/state and /api/camera answer (served by
// quadsoccer-view). Plain JavaScript and Canvas, no build step. window.qsViewerState holds
// what was drawn last, for the browser tests (docs/viewer.md).
'use strict';

const $ = (id) => document.getElementById(id);
const ui = {
  field: $('field'), camera: $('camera'), seek: $('seek'), play: $('play'), rate: $('rate'),
  trails: $('trails'), beliefs: $('beliefs'),
};
const view = { info: null, state: null, selected: null, camera: null, playing: false,
  tick: 0, pending: false, wanted: null, waiters: [], robotsDrawn: [] };
const qs = window.qsViewerState = { ready: false, mode: null, tick: null, updates: 0,
  robots: [], ball: null, game: null, selected: null, camera: null, view: null };

const MARGIN = 0.16;  // m of floor drawn around the walls (the beacons stand outside)

function transform() {
  const f = view.info.field, c = ui.field;
  const w = f.length + 2 * (f.goal_depth + MARGIN), h = f.width + 2 * MARGIN;
  const scale = Math.min(c.width / w, c.height / h);
  return { scale, ox: c.width / 2, oy: c.height / 2 };
}
const px = (t, x, y) => [t.ox + x * t.scale, t.oy - y * t.scale];

function drawField(g, t) {
  const f = view.info.field, L = f.length / 2, W = f.width / 2, s = t.scale;
  g.fillStyle = '#2a2f35';
  g.fillRect(0, 0, ui.field.width, ui.field.height);
  // walls round the carpet, goals behind the goal lines
  const wt = Math.max(f.wall_thickness * s, 3);
  g.fillStyle = f.wall;
  let [x0, y0] = px(t, -L, W);
  g.fillRect(x0 - wt, y0 - wt, 2 * L * s + 2 * wt, 2 * W * s + 2 * wt);
  for (const goal of f.goals) {
    const dir = Math.sign(goal.x);
    const [gx, gy] = px(t, goal.x + (dir > 0 ? 0 : -f.goal_depth), f.goal_width / 2);
    g.fillStyle = f.wall;
    g.fillRect(gx - wt, gy - wt, f.goal_depth * s + 2 * wt, f.goal_width * s + 2 * wt);
    g.fillStyle = goal.colour;
    g.fillRect(gx, gy, f.goal_depth * s, f.goal_width * s);
  }
  g.fillStyle = f.carpet;
  g.fillRect(x0, y0, 2 * L * s, 2 * W * s);
  // centre line and circle (painted for orientation)
  g.strokeStyle = 'rgba(255,255,255,0.45)';
  g.lineWidth = 2;
  g.beginPath();
  g.moveTo(t.ox, y0); g.lineTo(t.ox, y0 + 2 * W * s);
  g.moveTo(t.ox + 0.25 * s, t.oy); g.arc(t.ox, t.oy, 0.25 * s, 0, 2 * Math.PI);
  g.stroke();
  // beacons: two bands seen from above as a split disc, the id beside
  for (const b of f.beacons) {
    const [bx, by] = px(t, b.x, b.y), r = Math.max(b.x === undefined ? 0 : f.beacon_radius * s, 6);
    g.fillStyle = b.top;
    g.beginPath(); g.arc(bx, by, r, Math.PI / 2, 3 * Math.PI / 2); g.fill();
    g.fillStyle = b.bottom;
    g.beginPath(); g.arc(bx, by, r, -Math.PI / 2, Math.PI / 2); g.fill();
    g.strokeStyle = '#111'; g.lineWidth = 1;
    g.beginPath(); g.arc(bx, by, r, 0, 2 * Math.PI); g.stroke();
    g.fillStyle = '#ccc'; g.font = '11px system-ui';
    g.textAlign = 'center';
    g.fillText(String(b.id), bx, by + (b.y > 0 ? -r - 4 : r + 12));
  }
}

function drawTrails(g, t, trail) {
  if (!trail) return;
  const line = (pts, colour) => {
    if (pts.length < 2) return;
    g.strokeStyle = colour; g.lineWidth = 2; g.beginPath();
    pts.forEach((p, i) => { const [x, y] = px(t, p[0], p[1]); i ? g.lineTo(x, y) : g.moveTo(x, y); });
    g.stroke();
  };
  for (const [name, pts] of Object.entries(trail.robots || {}))
    line(pts, name.startsWith('red') ? 'rgba(255,110,100,0.55)' : 'rgba(120,160,255,0.55)');
  line(trail.ball || [], 'rgba(255,170,60,0.8)');
}

function teamColour(team) { return team === 'red' ? view.info.field.red : view.info.field.blue; }

function drawRobot(g, t, r, selected) {
  const [x, y] = px(t, r.x, r.y), s = t.scale;
  g.save();
  g.translate(x, y);
  g.rotate(-r.theta);
  // trunk 0.26 x 0.16 m, head toward +x
  g.fillStyle = teamColour(r.team);
  g.strokeStyle = selected ? '#ffd54a' : (r.fallen ? '#ff3b3b' : '#f4f4f4');
  g.lineWidth = selected ? 4 : 2;
  g.beginPath(); g.rect(-0.13 * s, -0.08 * s, 0.26 * s, 0.16 * s); g.fill(); g.stroke();
  g.fillStyle = '#f4f4f4';
  g.beginPath();
  g.moveTo(0.13 * s, -0.05 * s); g.lineTo(0.2 * s, 0); g.lineTo(0.13 * s, 0.05 * s);
  g.closePath(); g.fill();
  g.restore();
  g.fillStyle = '#fff'; g.font = 'bold 15px system-ui'; g.textAlign = 'center';
  g.fillText(String(r.number), x, y + 5);
  if (r.lost) { g.fillStyle = '#ff3b3b'; g.fillText('lost', x, y - 0.12 * s); }
}

function drawBelief(g, t, r, st) {
  const b = st && st.belief, s = t.scale;
  if (b) {
    const [bx, by] = px(t, b.x, b.y), [x, y] = px(t, r.x, r.y);
    g.strokeStyle = r.team === 'red' ? 'rgba(255,140,130,0.75)' : 'rgba(150,185,255,0.75)';
    g.setLineDash([5, 4]); g.lineWidth = 1.5;
    g.beginPath(); g.moveTo(x, y); g.lineTo(bx, by); g.stroke();
    // the uncertainty: 1 sigma of position (the status carries one sigma for both axes)
    g.beginPath(); g.ellipse(bx, by, Math.max(b.sigma * s, 3), Math.max(b.sigma * s, 3), 0, 0, 2 * Math.PI);
    g.stroke();
    g.setLineDash([]);
    g.beginPath(); g.moveTo(bx, by);
    g.lineTo(bx + Math.cos(b.theta) * 0.12 * s, by - Math.sin(b.theta) * 0.12 * s); g.stroke();
    g.beginPath(); g.arc(bx, by, 3, 0, 2 * Math.PI); g.fill();
  }
  if (st && st.ball) {  // the robot's believed ball
    const [qx, qy] = px(t, st.ball.x, st.ball.y);
    g.strokeStyle = teamColour(r.team); g.lineWidth = 2;
    g.beginPath(); g.arc(qx, qy, 6, 0, 2 * Math.PI); g.stroke();
    if (st.ball.sigma > 0) {  // its 1-sigma uncertainty
      g.setLineDash([3, 3]); g.lineWidth = 1;
      g.beginPath(); g.arc(qx, qy, Math.max(st.ball.sigma * s, 7), 0, 2 * Math.PI); g.stroke();
      g.setLineDash([]);
    }
  }
  for (const p of (st && st.players) || []) {  // players it perceives
    const [qx, qy] = px(t, p.x, p.y);
    g.strokeStyle = teamColour(r.team); g.lineWidth = 1.5;
    g.beginPath(); g.moveTo(qx - 5, qy - 5); g.lineTo(qx + 5, qy + 5);
    g.moveTo(qx + 5, qy - 5); g.lineTo(qx - 5, qy + 5); g.stroke();
  }
  if (st && st.role) {
    const [x, y] = px(t, r.x, r.y);
    g.fillStyle = '#fff'; g.font = '11px system-ui'; g.textAlign = 'center';
    g.fillText(st.role, x, y + 0.13 * s + 10);
  }
}

function draw() {
  const st = view.state;
  if (!view.info || !st) return;
  const g = ui.field.getContext('2d'), t = transform();
  drawField(g, t);
  const truth = st.truth;
  if (ui.trails.checked) drawTrails(g, t, st.trail);
  const drawn = [];
  if (truth) {
    for (const r of truth.robots) {
      if (ui.beliefs.checked) drawBelief(g, t, r, st.status[r.robot]);
      drawRobot(g, t, r, r.robot === view.selected);
      const [x, y] = px(t, r.x, r.y);
      drawn.push({ robot: r.robot, team: r.team, number: r.number, x: r.x, y: r.y, theta: r.theta, px: x, py: y });
    }
    const [bx, by] = px(t, truth.ball.x, truth.ball.y);
    g.fillStyle = view.info.field.ball; g.strokeStyle = '#000'; g.lineWidth = 1;
    g.beginPath(); g.arc(bx, by, Math.max(view.info.field.ball_radius * t.scale, 5), 0, 2 * Math.PI);
    g.fill(); g.stroke();
    qs.ball = { x: truth.ball.x, y: truth.ball.y, px: bx, py: by };
  }
  view.robotsDrawn = drawn;
  Object.assign(qs, { robots: drawn, tick: st.tick, game: st.game, view: t, selected: view.selected });
}

function showHeader(st) {
  const gm = st.game;
  $('tick-text').textContent = st.tick === null ? '' : 'tick ' + st.tick;
  if (!gm) return;
  $('score-red').textContent = gm.score.red;
  $('score-blue').textContent = gm.score.blue;
  $('half').textContent = 'half ' + gm.half;
  $('clock').textContent = gm.time.toFixed(1) + ' / ' + gm.duration.toFixed(0) + ' s';
  $('phase').textContent = gm.phase;
}

function showTicker(events) {
  const ol = $('ticker'), key = events.map((e) => e.seq).join(',');
  if (key === view.tickerKey) return;  // unchanged: no DOM work
  view.tickerKey = key;
  ol.innerHTML = '';
  for (const e of events.slice().reverse()) {
    const li = document.createElement('li');
    li.className = e.kind;
    li.textContent = `${e.time.toFixed(1)} s  ${e.kind.replace('_', ' ')}  ${e.robot || e.team}` +
      (e.detail ? '  ' + e.detail : '');
    ol.appendChild(li);
  }
}

function showRobot() {
  const name = view.selected, st = view.state && view.state.status[name];
  const key = name + JSON.stringify(st || null);
  if (key === view.robotKey) return;  // unchanged: no DOM work
  view.robotKey = key;
  $('robot-title').textContent = name ? 'robot ' + name + (st ? ' · ' + st.role : '') : 'select a robot';
  const facts = $('robot-facts'), rules = $('rules');
  facts.innerHTML = ''; rules.innerHTML = '';
  if (!st) return;
  const row = (t, k, v) => { const tr = t.insertRow(); tr.insertCell().textContent = k;
    const c = tr.insertCell(); c.className = 'num'; c.textContent = v; return tr; };
  row(facts, 'touches', st.touches); row(facts, 'falls', st.falls); row(facts, 'goals', st.goals);
  row(facts, 'gait', st.gait);
  if (st.belief) row(facts, 'believed pose', `${st.belief.x.toFixed(2)}, ${st.belief.y.toFixed(2)} m, σ ${st.belief.sigma.toFixed(2)} m`);
  row(facts, 'believed ball', st.ball ? `${st.ball.x.toFixed(2)}, ${st.ball.y.toFixed(2)} m, σ ${(st.ball.sigma || 0).toFixed(2)} m, ${(st.ball.age || 0).toFixed(1)} s old` : '—');
  row(facts, 'players perceived', String((st.players || []).length));
  const max = Math.max(1, ...st.rules.map((r) => r.weight || 0));
  st.rules.forEach((r, i) => {
    const tr = row(rules, r.name, (r.weight || 0).toFixed(0));
    if (i === st.selected_rule) tr.className = 'selected-rule';
    const bar = tr.insertCell(), d = document.createElement('div');
    d.className = 'bar'; d.style.width = (100 * (r.weight || 0) / max).toFixed(0) + 'px';
    bar.appendChild(d);
  });
  if (!st.rules.length) row(rules, '(fixed program: no rules)', '');
}

function drawCamera(cam) {
  const c = ui.camera, g = c.getContext('2d');
  qs.camera = null;
  if (!cam) { g.fillStyle = '#000'; g.fillRect(0, 0, c.width, c.height);
    $('camera-caption').textContent = view.selected ? 'no camera image yet' : ''; return; }
  const img = new Image();
  img.onload = () => {
    if (view.camera !== cam) return;
    const sx = c.width / cam.width, sy = c.height / cam.height;
    g.imageSmoothingEnabled = false;
    g.drawImage(img, 0, 0, c.width, c.height);
    let boxes = 0;
    g.font = 'bold 12px system-ui'; g.textAlign = 'left';
    for (const o of cam.objects || []) {
      const [x0, y0, x1, y1] = o.box;
      g.strokeStyle = o.too_close ? '#ff3b3b' : '#ffff00'; g.lineWidth = 2;
      g.strokeRect(x0 * sx, y0 * sy, (x1 - x0 + 1) * sx, (y1 - y0 + 1) * sy);
      const label = (o.label === 'beacon' ? 'beacon ' + o.beacon : o.label.replace('_', ' ')) +
        (o.distance === null ? '' : ' ' + o.distance.toFixed(2) + ' m');
      g.fillStyle = 'rgba(0,0,0,0.6)';
      g.fillRect(x0 * sx, Math.max(0, y0 * sy - 15), g.measureText(label).width + 6, 15);
      g.fillStyle = '#ffff00';
      g.fillText(label, x0 * sx + 3, Math.max(11, y0 * sy - 3));
      boxes++;
    }
    $('camera-caption').textContent = `frame ${cam.frame} at tick ${cam.tick}: ${boxes} objects`;
    qs.camera = { robot: cam.robot, frame: cam.frame, tick: cam.tick, objects: (cam.objects || []).length, boxes };
  };
  img.src = 'data:image/bmp;base64,' + cam.bmp;
}

async function fetchCamera() {
  if (!view.selected) return;
  const q = `/api/camera?robot=${encodeURIComponent(view.selected)}` +
    (view.info.mode === 'recording' ? `&tick=${view.state ? view.state.tick : 0}` : '');
  const cam = await (await fetch(q)).json();
  if (cam && view.camera && cam.frame === view.camera.frame && cam.robot === view.camera.robot) return;
  view.camera = cam;
  drawCamera(cam);
}

function show(st) {
  view.state = st;
  qs.updates++;
  qs.lastUpdateMs = performance.now();
  draw(); showHeader(st); showTicker(st.events || []); showRobot();
  if (view.info.mode === 'recording') { ui.seek.value = st.tick; view.tick = Math.max(view.tick, 0); }
}

// recordings: one request in flight at a time; the newest wanted tick wins. The promise
// resolves once that tick (or a later wish) was drawn.
function requestTick(tick) {
  tick = Math.round(Math.min(Math.max(tick, view.info.first_tick), view.info.last_tick));
  view.wanted = tick;
  const done = new Promise((resolve) => view.waiters.push(resolve));
  if (!view.pending) pump();
  return done;
}

async function pump() {
  view.pending = true;
  while (view.wanted !== null) {
    const t = view.wanted; view.wanted = null;
    const st = await (await fetch(`/api/state?tick=${t}&trail=${ui.trails.checked ? 5 : 0}`)).json();
    show(st);
    if (view.selected) await fetchCamera();
  }
  view.pending = false;
  qs.tick = view.state.tick;
  const waiters = view.waiters; view.waiters = [];
  waiters.forEach((resolve) => resolve());
}

function seek(tick) { view.tick = tick; return requestTick(tick); }
window.qsViewerSeek = seek;  // for the tests and the console
window.qsViewerSelect = select;

async function jump(kind) {
  const r = await (await fetch(`/api/next?kind=${kind}&tick=${Math.round(view.tick)}`)).json();
  if (r.tick !== null) seek(r.tick);
}

function setPlaying(on) { view.playing = on; ui.play.textContent = on ? '❚❚' : '▶'; }

function select(name) {
  view.selected = view.selected === name ? null : name;
  view.camera = null;
  qs.camera = null;
  draw(); showRobot(); drawCamera(null);
  return fetchCamera();
}

function robotAt(ev) {
  const rect = ui.field.getBoundingClientRect();
  const x = (ev.clientX - rect.left) * ui.field.width / rect.width;
  const y = (ev.clientY - rect.top) * ui.field.height / rect.height;
  let best = null, bestD = 30;
  for (const r of view.robotsDrawn) {
    const d = Math.hypot(r.px - x, r.py - y);
    if (d < bestD) { best = r.robot; bestD = d; }
  }
  return best;
}

function keys(ev) {
  if (ev.target.tagName === 'INPUT' && ev.target.type !== 'checkbox' && ev.target.type !== 'range') return;
  const sec = Math.round(1 / view.info.tick_s);
  if (ev.key >= '1' && ev.key <= '9' && view.robotsDrawn[ev.key - 1]) select(view.robotsDrawn[ev.key - 1].robot);
  if (view.info.mode !== 'recording') return;
  if (ev.key === ' ') { setPlaying(!view.playing); ev.preventDefault(); }
  else if (ev.key === 'ArrowRight') { setPlaying(false); seek(view.tick + (ev.shiftKey ? sec : 1)); ev.preventDefault(); }
  else if (ev.key === 'ArrowLeft') { setPlaying(false); seek(view.tick - (ev.shiftKey ? sec : 1)); ev.preventDefault(); }
  else if (ev.key === 'Home') seek(view.info.first_tick);
  else if (ev.key === 'End') seek(view.info.last_tick);
  else if (ev.key === 'g') jump('goal');
  else if (ev.key === 't') jump('ball_touched');
  else if (ev.key === 'f') jump('robot_fallen');
}

function startRecording() {
  ui.seek.min = view.info.first_tick; ui.seek.max = view.info.last_tick;
  ui.seek.addEventListener('input', () => { setPlaying(false); seek(Number(ui.seek.value)); });
  ui.play.addEventListener('click', () => setPlaying(!view.playing));
  document.querySelectorAll('[data-next]').forEach((b) => b.addEventListener('click', () => jump(b.dataset.next)));
  let last = performance.now();
  setInterval(() => {
    const now = performance.now(), dt = (now - last) / 1000;
    last = now;
    if (!view.playing) return;
    view.tick += Number(ui.rate.value) * dt / view.info.tick_s;
    if (view.tick >= view.info.last_tick) { view.tick = view.info.last_tick; setPlaying(false); }
    requestTick(view.tick);
  }, 40);
  return seek(view.info.first_tick);
}

function startLive() {
  document.querySelector('footer').classList.add('live');
  const open = () => {
    const es = new EventSource(`/api/stream?trail=${ui.trails.checked ? 5 : 0}`);
    es.onmessage = (m) => show(JSON.parse(m.data));
    es.onerror = () => { es.close(); setTimeout(open, 500); };
    ui.trails.onchange = () => { es.close(); open(); };
  };
  open();
  setInterval(fetchCamera, 200);
}

async function main() {
  view.info = await (await fetch('/api/info')).json();
  qs.mode = view.info.mode;
  $('mode').textContent = view.info.mode;
  ui.field.addEventListener('click', (ev) => { const r = robotAt(ev); if (r) select(r); });
  document.addEventListener('keydown', keys);
  ui.beliefs.addEventListener('change', draw);
  if (view.info.mode === 'recording') {
    ui.trails.addEventListener('change', () => requestTick(view.tick));
    await startRecording();
  } else startLive();
  qs.ready = true;
}

main();
