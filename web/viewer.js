// tubewatch's 3-D flight viewer (issue 14). Bundled into report.html at build
// time with three.js (web/package.json pins it; cmake/Viewer.cmake embeds both),
// so the page works offline from file://: nothing is fetched when it opens.
//
// The data come from the page itself: <script type="application/json" id="tw-data">,
// written by src/report/viewer_data.cpp. Numbers travel as base64 little-endian typed
// arrays (Float32 positions and times, Uint16 millimetre boxes, Uint32 offsets, Uint8 verdicts), not as one
// element per box. Every tube box is already an outward hull in the file (bounds
// rounded outward, consecutive steps merged into their hull), so what the
// viewer draws contains what the monitor computed.
//
// Exports decode() for tests (web/test/decode.test.mjs runs it in Node on a report).

export function b64(s, Type) {
  if (!s) return new Type(0);
  const bin = typeof atob === 'function' ? atob(s) : Buffer.from(s, 'base64').toString('binary');
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return new Type(bytes.buffer);
}

// Boxes travel as Uint16 steps of `unit` metres from `origin`, already rounded
// outward (viewer_data.cpp); here back to metres.
function boxesOf(q, origin, unit) {
  const out = new Float32Array(q.length);
  for (let i = 0; i < q.length; ++i) out[i] = origin[i % 3] + q[i] * unit;
  return out;
}

// The page's data with every array decoded.
export function decode(json) {
  const d = typeof json === 'string' ? JSON.parse(json) : json;
  const out = {
    version: d.version, title: d.title, arena: d.arena, inflation: d.inflation,
    obstacles: d.obstacles, path: d.path, t0: d.t0, plans: d.plans || [], events: d.events || [],
    flight: { t: b64(d.flight.t, Float32Array), p: b64(d.flight.p, Float32Array) },
    trees: (d.trees || []).map((tr) => ({ name: tr.name, edges: b64(tr.edges, Float32Array) })),
    sets: d.sets.map((s) => ({
      horizon: s.horizon, mode: s.mode,
      start: b64(s.start, Float32Array),        // tube start time, s since t0
      offset: b64(s.offset, Uint32Array),       // tube k's boxes: [offset[k], offset[k+1])
      boxes: boxesOf(b64(s.boxes, Uint16Array), d.box_origin, d.box_unit), // 6 per box: lo x y z, hi x y z
      bt: b64(s.bt, Float32Array),              // end time of each box, s since t0
      verdict: b64(s.verdict, Uint8Array),      // 0 free, 1 may collide, 2 leaves the arena
      clearance: b64(s.clearance, Float32Array),// per tube: least distance to an inflated obstacle, m
      status: b64(s.status, Uint8Array),        // per tube: bit 0 alarm, bit 1 model failure
    })),
  };
  for (const s of out.sets) {
    const n = s.start.length;
    if (s.offset.length !== n + 1 || s.clearance.length !== n || s.status.length !== n ||
        s.boxes.length !== 6 * s.bt.length || s.verdict.length !== s.bt.length ||
        (n > 0 && s.offset[n] !== s.bt.length)) {
      throw new Error('tubewatch viewer: inconsistent tube set ' + s.mode + ' ' + s.horizon + ' s');
    }
  }
  return out;
}

// The tube of set s in force at time t: the last one started at or before t.
export function tubeAt(s, t) {
  let lo = 0, hi = s.start.length - 1, k = -1;
  while (lo <= hi) {
    const m = (lo + hi) >> 1;
    if (s.start[m] <= t) { k = m; lo = m + 1; } else { hi = m - 1; }
  }
  return k;
}

export async function startViewer(THREE, root, data) {
  const VERDICT_COLOURS = [0xe8c547, 0xe8692e, 0x8a4fd1];
  const el = (tag, attrs = {}, parent = null) => {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
    if (parent) parent.appendChild(e);
    return e;
  };
  root.innerHTML = '';
  const bar = el('div', { class: 'tw-bar' }, root);
  const view = el('div', { class: 'tw-view' }, root);
  const info = el('div', { class: 'tw-info' }, root);
  const timeline = el('canvas', { class: 'tw-timeline', width: '900', height: '160' }, root);

  const renderer = new THREE.WebGLRenderer({ antialias: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  view.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xffffff);
  const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 500);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.AmbientLight(0xffffff, 0.8));
  const sun = new THREE.DirectionalLight(0xffffff, 0.8);
  sun.position.set(3, -4, 6);
  scene.add(sun);

  const [alo, ahi] = data.arena;
  // The camera frames the flight (trajectory and path), not the whole arena.
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  const grow = (x, y, z) => { const p = [x, y, z]; for (let i = 0; i < 3; ++i) { lo[i] = Math.min(lo[i], p[i]); hi[i] = Math.max(hi[i], p[i]); } };
  for (let i = 0; i + 2 < data.flight.p.length; i += 3) grow(data.flight.p[i], data.flight.p[i + 1], data.flight.p[i + 2]);
  for (const p of data.path) grow(p[0], p[1], p[2]);
  if (!(lo[0] <= hi[0])) { for (let i = 0; i < 3; ++i) { lo[i] = alo[i]; hi[i] = ahi[i]; } }
  const centre = new THREE.Vector3((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
  const size = Math.max(1.0, hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);

  const layers = {};
  const group = (name) => { const g = new THREE.Group(); g.name = name; scene.add(g); layers[name] = g; return g; };
  const boxEdges = (lo, hi, colour, dashed) => {
    const g = new THREE.BoxGeometry(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
    const e = new THREE.EdgesGeometry(g);
    const m = dashed ? new THREE.LineDashedMaterial({ color: colour, dashSize: 0.05, gapSize: 0.04 })
                     : new THREE.LineBasicMaterial({ color: colour });
    const l = new THREE.LineSegments(e, m);
    l.position.set((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
    if (dashed) l.computeLineDistances();
    return l;
  };
  group('arena').add(boxEdges(alo, ahi, 0x333333, false));
  {
    // A 0.5 m grid on the arena's floor, for orientation.
    const n = Math.ceil(Math.max(ahi[0] - alo[0], ahi[1] - alo[1]) / 0.5);
    const grid = new THREE.GridHelper(0.5 * n, n, 0xcccccc, 0xe6e6e6);
    grid.rotation.x = Math.PI / 2;
    grid.position.set((alo[0] + ahi[0]) / 2, (alo[1] + ahi[1]) / 2, alo[2]);
    layers.arena.add(grid);
  }
  const raw = group('obstacles'), inflated = group('inflated');
  for (const o of data.obstacles) {
    const g = new THREE.BoxGeometry(o.hi[0] - o.lo[0], o.hi[1] - o.lo[1], o.hi[2] - o.lo[2]);
    const m = new THREE.Mesh(g, new THREE.MeshLambertMaterial({ color: 0x7a8799, transparent: true, opacity: 0.55 }));
    m.position.set((o.lo[0] + o.hi[0]) / 2, (o.lo[1] + o.hi[1]) / 2, (o.lo[2] + o.hi[2]) / 2);
    raw.add(m);
    const r = data.inflation;
    inflated.add(boxEdges(o.lo.map((v) => v - r), o.hi.map((v) => v + r), 0x555555, true));
  }
  const line = (pts, colour) => {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(pts, 3));
    return new THREE.Line(g, new THREE.LineBasicMaterial({ color: colour }));
  };
  if (data.path.length) {
    const pts = new Float32Array(data.path.flat());
    const p = group('path');
    p.add(line(pts, 0x1f6fd1));
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(pts, 3));
    p.add(new THREE.Points(g, new THREE.PointsMaterial({ color: 0x1f6fd1, size: 0.05 })));
  }
  group('trajectory').add(line(data.flight.p, 0xd12f2f));
  // A mission's plans and replans, in order, lighter the older.
  if (data.plans.length > 1) {
    const g = group('plans');
    data.plans.forEach((pl, i) => {
      const l = line(new Float32Array(pl.flat()), 0x7a4fd1);
      l.material.transparent = true;
      l.material.opacity = 0.3 + 0.7 * (i + 1) / data.plans.length;
      g.add(l);
    });
  }
  for (const tr of data.trees) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(tr.edges, 3));
    const l = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: 0x2e9e5b, transparent: true, opacity: 0.5 }));
    group('tree ' + tr.name).add(l);
    layers['tree ' + tr.name].visible = false;
  }
  const marker = new THREE.Mesh(new THREE.SphereGeometry(0.03, 16, 12), new THREE.MeshLambertMaterial({ color: 0xd12f2f }));
  scene.add(marker);
  const tubeGroup = group('tube');

  // Controls: orbit (left drag), pan (right drag or shift), zoom (wheel) around a target.
  const target = centre.clone();
  let radius = 2.0 * size, theta = -Math.PI / 2.4, phi = Math.PI / 3.2;
  const place = () => {
    camera.position.set(target.x + radius * Math.sin(phi) * Math.cos(theta),
                        target.y + radius * Math.sin(phi) * Math.sin(theta),
                        target.z + radius * Math.cos(phi));
    camera.lookAt(target);
    draw();
  };
  let drag = null;
  renderer.domElement.addEventListener('contextmenu', (e) => e.preventDefault());
  renderer.domElement.addEventListener('pointerdown', (e) => { drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey }; });
  window.addEventListener('pointerup', () => { drag = null; });
  window.addEventListener('pointermove', (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX; drag.y = e.clientY;
    if (drag.pan) {
      const right = new THREE.Vector3().subVectors(camera.position, target).cross(camera.up).normalize();
      const up = new THREE.Vector3().crossVectors(right, new THREE.Vector3().subVectors(camera.position, target)).normalize();
      const k = radius * 0.0015;
      target.addScaledVector(right, dx * k).addScaledVector(up, dy * k);
    } else {
      theta -= dx * 0.008;
      phi = Math.min(Math.PI - 0.05, Math.max(0.05, phi - dy * 0.008));
    }
    place();
  });
  renderer.domElement.addEventListener('wheel', (e) => {
    e.preventDefault();
    radius = Math.min(100, Math.max(0.2, radius * Math.exp(e.deltaY * 0.001)));
    place();
  }, { passive: false });

  // The bar: set (mode and horizon), time slider, play, layers.
  const setSel = el('select', { 'aria-label': 'tube set' }, bar);
  if (!data.sets.length) setSel.style.display = 'none';
  data.sets.forEach((s, i) => { const o = el('option', { value: String(i) }, setSel); o.textContent = s.mode + ', ' + s.horizon + ' s'; });
  const play = el('button', { type: 'button' }, bar);
  play.textContent = 'play';
  const tEnd = data.flight.t.length ? data.flight.t[data.flight.t.length - 1] : 0;
  const slider = el('input', { type: 'range', min: '0', max: String(tEnd), step: '0.01', value: '0', 'aria-label': 'time' }, bar);
  slider.style.width = '40%';
  const layerBox = el('span', { class: 'tw-layers' }, bar);
  for (const name of Object.keys(layers)) {
    const lab = el('label', {}, layerBox);
    const cb = el('input', { type: 'checkbox' }, lab);
    cb.checked = layers[name].visible;
    cb.addEventListener('change', () => { layers[name].visible = cb.checked; draw(); });
    lab.appendChild(document.createTextNode(' ' + name + ' '));
  }

  // A tube is drawn with one instanced mesh (its boxes, translucent) and one set
  // of line segments (their edges), both rebuilt only when the tube changes.
  const unit = new THREE.BoxGeometry(1, 1, 1);
  const boxMaterial = new THREE.MeshLambertMaterial({ transparent: true, opacity: 0.18, depthWrite: false });
  const edgeMaterial = new THREE.LineBasicMaterial({ vertexColors: true, transparent: true, opacity: 0.7 });
  // The 12 edges of a unit box as 24 corner indices (corner c: x = c & 1, y = c & 2, z = c & 4).
  const EDGES = [0, 1, 2, 3, 4, 5, 6, 7, 0, 2, 1, 3, 4, 6, 5, 7, 0, 4, 1, 5, 2, 6, 3, 7];
  let shownTube = -2, shownSet = -1;
  const showTube = (si, k) => {
    if (si === shownSet && k === shownTube) return;
    shownSet = si; shownTube = k;
    for (const c of [...tubeGroup.children]) { tubeGroup.remove(c); if (c.geometry && c.geometry !== unit) c.geometry.dispose(); if (c.dispose) c.dispose(); }
    if (k < 0) return;
    const s = data.sets[si];
    const a = s.offset[k], b = s.offset[k + 1];
    const n = b - a;
    const mesh = new THREE.InstancedMesh(unit, boxMaterial, n);
    const m = new THREE.Matrix4(), q = new THREE.Quaternion(), p = new THREE.Vector3(), sc = new THREE.Vector3();
    const colour = new THREE.Color();
    const pos = new Float32Array(n * 24 * 3), col = new Float32Array(n * 24 * 3);
    const B = s.boxes;
    // A tube the flight left (a measurement outside it: the model failed) has black edges.
    const failed = (s.status[k] & 2) !== 0;
    const black = new THREE.Color(0x111111);
    for (let j = 0; j < n; ++j) {
      const o = 6 * (a + j);
      p.set((B[o] + B[o + 3]) / 2, (B[o + 1] + B[o + 4]) / 2, (B[o + 2] + B[o + 5]) / 2);
      sc.set(Math.max(B[o + 3] - B[o], 1e-4), Math.max(B[o + 4] - B[o + 1], 1e-4), Math.max(B[o + 5] - B[o + 2], 1e-4));
      m.compose(p, q, sc);
      mesh.setMatrixAt(j, m);
      colour.setHex(VERDICT_COLOURS[s.verdict[a + j]] ?? 0x999999);
      mesh.setColorAt(j, colour);
      for (let e = 0; e < 24; ++e) {
        const c = EDGES[e], v = 3 * (24 * j + e);
        pos[v] = B[o + (c & 1 ? 3 : 0)];
        pos[v + 1] = B[o + 1 + (c & 2 ? 3 : 0)];
        pos[v + 2] = B[o + 2 + (c & 4 ? 3 : 0)];
        const ec = failed ? black : colour;
        col[v] = ec.r; col[v + 1] = ec.g; col[v + 2] = ec.b;
      }
    }
    tubeGroup.add(mesh);
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    g.setAttribute('color', new THREE.BufferAttribute(col, 3));
    tubeGroup.add(new THREE.LineSegments(g, edgeMaterial));
  };

  const fmt = (x, d = 3) => (Number.isFinite(x) ? x.toFixed(d) : '-');
  const sampleAt = (t) => {
    const T = data.flight.t;
    let lo = 0, hi = T.length - 1;
    while (lo < hi) { const m = (lo + hi + 1) >> 1; if (T[m] <= t) lo = m; else hi = m - 1; }
    return lo;
  };
  // Open on the first tube of the first set (or its first alarm), so a tube shows.
  let now = 0;
  if (data.sets.length && data.sets[0].start.length) {
    const s0 = data.sets[0];
    let k = s0.status.findIndex((st) => st & 1);
    if (k < 0) k = 0;
    now = s0.start[k];
  }
  const update = () => {
    const si = Number(setSel.value), s = data.sets[si];
    const k = s ? tubeAt(s, now) : -1;
    showTube(si, k);
    root.dataset.tube = String(k);
    const i = sampleAt(now), P = data.flight.p;
    if (P.length) marker.position.set(P[3 * i], P[3 * i + 1], P[3 * i + 2]);
    const st = k >= 0 ? s.status[k] : 0;
    let last = null;
    for (const e of data.events) if (e.t <= now) last = e;
    info.textContent = 't = ' + fmt(now, 2) + ' s' + (k >= 0
      ? ' | tube from ' + fmt(s.start[k], 2) + ' s, ' + (s.offset[k + 1] - s.offset[k]) + ' boxes, clearance ' +
        fmt(s.clearance[k]) + ' m' + (st & 1 ? ', collision possible' : ', safe') + (st & 2 ? ', left the model' : '')
      : (s ? ' | no tube yet' : '')) + (last ? ' | last event: ' + last.kind + ' at ' + fmt(last.t, 2) + ' s: ' + last.detail : '');
    draw();
    drawTimeline();
  };
  slider.addEventListener('input', () => { now = Number(slider.value); update(); });
  setSel.addEventListener('change', update);
  let playing = false, last = 0;
  // Frames drawn while playing, for the browser test.
  let frames = 0;
  const tick = (ts) => {
    if (!playing) return;
    if (last) now += (ts - last) / 1000;
    last = ts;
    if (now > tEnd) { now = tEnd; playing = false; play.textContent = 'play'; }
    slider.value = String(now);
    update();
    root.dataset.frames = String(++frames);
    if (playing) requestAnimationFrame(tick);
  };
  play.addEventListener('click', () => {
    playing = !playing; last = 0; play.textContent = playing ? 'pause' : 'play';
    if (playing) { if (now >= tEnd) now = 0; requestAnimationFrame(tick); }
  });

  // The timeline: per horizon of the selected mode, each tube's clearance against
  // its start time; alarms (red) and model failures (black) ticked below.
  const HCOL = ['#1f6fd1', '#2e9e5b', '#d18a1f', '#8a4fd1', '#555555'];
  const tl = timeline.getContext('2d');
  // The curves and ticks of a mode are drawn once into an offscreen canvas; a
  // frame copies it and adds the cursor (a 10-minute flight has 6000 tubes a set).
  const cache = new Map();
  const L = 44, R = 8, T = 8, Bm = 34;
  const X = (t) => L + (timeline.width - L - R) * (tEnd > 0 ? t / tEnd : 0);
  const background = (mode) => {
    if (cache.has(mode)) return cache.get(mode);
    const W = timeline.width, H = timeline.height;
    const c = document.createElement('canvas');
    c.width = W; c.height = H;
    const g = c.getContext('2d');
    const sets = data.sets.filter((s) => s.mode === mode);
    // Events (a mission's plans, replans, alarms, ...) as ticks on the top edge.
    const EV = { plan: '#1f6fd1', replan: '#7a4fd1', alarm: '#d12f2f', 'model-failure': '#000000' };
    for (const e of data.events) {
      g.fillStyle = EV[e.kind] || '#999999';
      g.fillRect(X(e.t) - 1, T - 6, 3, 14);
    }
    if (data.events.length) g.fillText('events: plan (blue), replan (violet), alarm (red), model failure (black)', L + 4, T + 20);
    let cmax = 0.05;
    for (const s of sets) for (const v of s.clearance) if (Number.isFinite(v)) cmax = Math.max(cmax, v);
    const Y = (v) => T + (H - T - Bm) * (1 - Math.min(v, cmax) / cmax);
    g.strokeStyle = '#999'; g.strokeRect(L, T, W - L - R, H - T - Bm);
    g.fillStyle = '#333'; g.font = '11px sans-serif';
    g.fillText(cmax.toFixed(2) + ' m', 2, T + 9); g.fillText('0', 30, H - Bm);
    g.fillText(sets.length ? 'clearance of the tube to the nearest inflated obstacle (' + mode + '); ticks: alarms (red), model failures (black)'
                           : 'time (s): the mission\'s events', L + 4, H - 4);
    sets.forEach((s, j) => {
      g.strokeStyle = HCOL[j % HCOL.length]; g.beginPath();
      for (let k = 0; k < s.start.length; ++k) {
        const x = X(s.start[k]), y = Y(s.clearance[k]);
        if (k === 0) g.moveTo(x, y); else g.lineTo(x, y);
      }
      g.stroke();
      g.fillStyle = HCOL[j % HCOL.length]; g.fillText(s.horizon + ' s', W - R - 40, T + 12 + 13 * j);
      for (let k = 0; k < s.start.length; ++k) {
        const x = X(s.start[k]);
        if (s.status[k] & 1) { g.fillStyle = '#d12f2f'; g.fillRect(x, H - Bm + 3 + 5 * j, 1.5, 4); }
        if (s.status[k] & 2) { g.fillStyle = '#000'; g.fillRect(x, H - Bm + 3 + 5 * j, 1.5, 4); }
      }
    });
    cache.set(mode, c);
    return c;
  };
  const drawTimeline = () => {
    const H = timeline.height;
    tl.clearRect(0, 0, timeline.width, H);
    const cur = data.sets[Number(setSel.value)];
    tl.drawImage(background(cur ? cur.mode : ''), 0, 0);
    tl.strokeStyle = '#d12f2f'; tl.beginPath(); tl.moveTo(X(now), T); tl.lineTo(X(now), H - Bm); tl.stroke();
  };
  timeline.addEventListener('click', (e) => {
    const r = timeline.getBoundingClientRect();
    const x = (e.clientX - r.left) * (timeline.width / r.width);
    now = Math.min(tEnd, Math.max(0, ((x - L) / (timeline.width - L - R)) * tEnd));
    slider.value = String(now);
    update();
  });

  function draw() { renderer.render(scene, camera); }

  // The drawn frame's pixels (read in the same task as the draw, so no
  // preserveDrawingBuffer is needed): the share not near white, and a checksum.
  function pixels() {
    draw();
    const gl = renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const px = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    let painted = 0, sum = 0;
    for (let i = 0; i < px.length; i += 4) {
      if (px[i] < 235 || px[i + 1] < 235 || px[i + 2] < 235) ++painted;
      sum = (sum * 31 + px[i] + 7 * px[i + 1] + 13 * px[i + 2]) % 1000000007;
    }
    return { painted: painted / (w * h), sum };
  }

  function selfTest() {
    const out = { sets: data.sets.length };
    const s = data.sets[0];
    if (!s || s.start.length < 2) return { ...out, painted: pixels().painted, note: 'no tubes to step through' };
    const step = (t) => { slider.value = String(t); slider.dispatchEvent(new Event('input')); return { tube: shownTube, ...pixels() }; };
    // Times just after two tubes' starts (the slider snaps to its 0.01 s step).
    const n = s.start.length;
    const a = step(s.start[Math.floor(n / 4)] + 0.011);
    const b = step(s.start[Math.floor((3 * n) / 4)] + 0.011);
    out.painted = a.painted;
    out.tube_before = a.tube;
    out.tube_after = b.tube;
    out.tube_changed = a.tube !== b.tube;
    out.pixels_changed = a.sum !== b.sum;
    return out;
  }
  const resize = () => {
    const w = view.clientWidth || 900, h = Math.round(w * 0.6);
    renderer.setSize(w, h, false);
    renderer.domElement.style.width = '100%';
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    draw();
  };
  window.addEventListener('resize', resize);
  resize();
  slider.value = String(now);
  place();
  update();
  root.dataset.ready = 'true';
  root.dataset.tube = String(shownTube);
  const hash = typeof location !== 'undefined' ? location.hash : '';
  // report.html#tw-selftest: the browser test's checks, in the page (results in
  // data-selftest as JSON): the canvas is painted, and a slider step to a later
  // tube changes the tube drawn and the pixels.
  if (hash.includes('tw-selftest')) root.dataset.selftest = JSON.stringify(selfTest());
  // report.html#tw-play starts playing at once (the browser test uses it).
  if (hash.includes('tw-play')) play.click();
  return { scene, layers, update };
}
