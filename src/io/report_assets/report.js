// report.js - the live parts of a jibsim report page (embedded into report.html).
//
// Reads the run's thinned frames from the JSON block #jibsim-data, draws the crane
// to scale on a canvas (pins placed in C++ from the linkage triangles, in metres,
// origin at the pivot O, y up), plays the frames in simulated time at a chosen
// speed, and keeps a cursor on every gnuplot figure at the shown time.
(function () {
  'use strict';

  const data = JSON.parse(document.getElementById('jibsim-data').textContent);
  const fr = data.frames;
  const n = fr.time.length;
  const t0 = fr.time[0];
  const t1 = fr.time[n - 1];

  const canvas = document.getElementById('crane');
  const ctx = canvas.getContext('2d');
  const slider = document.getElementById('slider');
  const playButton = document.getElementById('play');
  const speedSelect = document.getElementById('speed');
  const timeOut = document.getElementById('time');
  const labelsBox = document.getElementById('labels');
  const trailBox = document.getElementById('trail');
  const readout = document.querySelector('#readout tbody');

  // a pin of frame k as {x, y} in metres
  function pin(name, k) {
    if (name === 'O' || name === 'A') return { x: data.fixed[name][0], y: data.fixed[name][1] };
    const a = fr[name];
    return { x: a[2 * k], y: a[2 * k + 1] };
  }

  // ---------------------------------------------------------------------------
  // the world box over all frames, so that the scale never changes

  const column = { half: 0.14, foot: data.fixed.A[1] - 0.6 };
  const world = { xmin: -0.8, xmax: 0.8, ymin: column.foot - 0.2, ymax: 0.6 };
  for (const name of ['B', 'E', 'D', 'C', 'F', 'G', 'S', 'T', 'tip', 'cargo']) {
    const a = fr[name];
    for (let i = 0; i < a.length; i += 2) {
      if (a[i] === null || a[i + 1] === null) continue;
      world.xmin = Math.min(world.xmin, a[i]);
      world.xmax = Math.max(world.xmax, a[i]);
      world.ymin = Math.min(world.ymin, a[i + 1]);
      world.ymax = Math.max(world.ymax, a[i + 1]);
    }
  }
  const pad = 0.45;
  world.xmin -= pad; world.xmax += pad; world.ymin -= pad; world.ymax += pad;

  // the fixed barrel length of each cylinder: a little shorter than its shortest length
  function minOf(a) { let m = Infinity; for (const v of a) if (v !== null && v < m) m = v; return m; }
  const barrel1 = 0.62 * minOf(fr.u1);
  const barrel2 = 0.62 * minOf(fr.u2);

  // ---------------------------------------------------------------------------
  // drawing

  let view = { s: 1, ox: 0, oy: 0, w: 0, h: 0 };

  function fitCanvas() {
    const ratio = window.devicePixelRatio || 1;
    const w = canvas.clientWidth;
    const h = canvas.clientHeight;
    canvas.width = Math.max(1, Math.round(w * ratio));
    canvas.height = Math.max(1, Math.round(h * ratio));
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    // one scale for both axes: the crane is drawn to scale
    const s = Math.min(w / (world.xmax - world.xmin), h / (world.ymax - world.ymin));
    view = {
      s: s, w: w, h: h,
      ox: (w - s * (world.xmax - world.xmin)) / 2 - s * world.xmin,
      oy: (h - s * (world.ymax - world.ymin)) / 2 + s * world.ymax,
    };
  }

  function px(p) { return [view.ox + view.s * p.x, view.oy - view.s * p.y]; }

  // a bar of width w [m] from p to q
  function bar(p, q, w, fill, stroke) {
    const [x1, y1] = px(p);
    const [x2, y2] = px(q);
    ctx.save();
    ctx.lineCap = 'round';
    ctx.strokeStyle = stroke;
    ctx.lineWidth = Math.max(2, w * view.s) + 2;
    ctx.beginPath(); ctx.moveTo(x1, y1); ctx.lineTo(x2, y2); ctx.stroke();
    ctx.strokeStyle = fill;
    ctx.lineWidth = Math.max(1, w * view.s);
    ctx.beginPath(); ctx.moveTo(x1, y1); ctx.lineTo(x2, y2); ctx.stroke();
    ctx.restore();
  }

  function line(p, q, width, color, dash) {
    const [x1, y1] = px(p);
    const [x2, y2] = px(q);
    ctx.save();
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    if (dash) ctx.setLineDash(dash);
    ctx.beginPath(); ctx.moveTo(x1, y1); ctx.lineTo(x2, y2); ctx.stroke();
    ctx.restore();
  }

  // a hydraulic cylinder from its anchor p to its rod eye q: barrel, then rod
  function cylinder(p, q, barrelLength) {
    const len = Math.hypot(q.x - p.x, q.y - p.y);
    const f = Math.min(1, barrelLength / len);
    const m = { x: p.x + f * (q.x - p.x), y: p.y + f * (q.y - p.y) };
    bar(m, q, 0.045, '#c9ced6', '#59606b');
    bar(p, m, 0.11, '#3b4a5e', '#222a35');
  }

  function dot(p, r, fill, stroke) {
    const [x, y] = px(p);
    ctx.beginPath();
    ctx.arc(x, y, Math.max(2.5, r * view.s), 0, 2 * Math.PI);
    ctx.fillStyle = fill; ctx.fill();
    ctx.lineWidth = 1.2; ctx.strokeStyle = stroke; ctx.stroke();
  }

  function label(p, text, dx, dy) {
    const [x, y] = px(p);
    ctx.fillStyle = '#1d2430';
    ctx.font = '12px "DejaVu Sans", sans-serif';
    ctx.fillText(text, x + dx, y + dy);
  }

  // a metre grid with labels and a scale bar
  function drawGrid() {
    ctx.save();
    ctx.strokeStyle = '#e6e9ee';
    ctx.lineWidth = 1;
    ctx.fillStyle = '#8a93a0';
    ctx.font = '11px "DejaVu Sans", sans-serif';
    for (let x = Math.ceil(world.xmin); x <= world.xmax; x++) {
      const [X] = px({ x: x, y: 0 });
      ctx.beginPath(); ctx.moveTo(X, 0); ctx.lineTo(X, view.h); ctx.stroke();
      ctx.fillText(x + ' m', X + 3, view.h - 6);
    }
    for (let y = Math.ceil(world.ymin); y <= world.ymax; y++) {
      const [, Y] = px({ x: 0, y: y });
      ctx.beginPath(); ctx.moveTo(0, Y); ctx.lineTo(view.w, Y); ctx.stroke();
      ctx.fillText(y + ' m', 4, Y - 3);
    }
    ctx.restore();
  }

  function drawColumn() {
    const A = pin('A', 0);
    const h = column.half;
    const [x1, y1] = px({ x: -h, y: 0.18 });
    const [x2, y2] = px({ x: h, y: column.foot });
    ctx.fillStyle = '#8c96a3';
    ctx.strokeStyle = '#4a525d';
    ctx.lineWidth = 1.5;
    ctx.fillRect(x1, y1, x2 - x1, y2 - y1);
    ctx.strokeRect(x1, y1, x2 - x1, y2 - y1);
    // the base plate and the lug that carries A
    const [bx1, by1] = px({ x: -0.45, y: column.foot });
    const [bx2, by2] = px({ x: 0.45, y: column.foot - 0.1 });
    ctx.fillStyle = '#6b7480';
    ctx.fillRect(bx1, by1, bx2 - bx1, by2 - by1);
    const lug = [{ x: h, y: A.y + 0.16 }, { x: A.x + 0.06, y: A.y + 0.05 },
                 { x: A.x + 0.06, y: A.y - 0.05 }, { x: h, y: A.y - 0.16 }];
    ctx.beginPath();
    lug.forEach((p, i) => { const [x, y] = px(p); if (i) ctx.lineTo(x, y); else ctx.moveTo(x, y); });
    ctx.closePath();
    ctx.fillStyle = '#8c96a3';
    ctx.fill();
    ctx.stroke();
  }

  function drawTrail(k) {
    const a = fr.cargo;
    ctx.save();
    ctx.lineWidth = 1.5;
    ctx.strokeStyle = 'rgba(214, 39, 40, 0.18)';
    ctx.beginPath();
    for (let i = 0; i < n; i++) {
      const [x, y] = px({ x: a[2 * i], y: a[2 * i + 1] });
      if (i === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
    }
    ctx.stroke();
    ctx.strokeStyle = 'rgba(214, 39, 40, 0.65)';
    ctx.beginPath();
    for (let i = 0; i <= k; i++) {
      const [x, y] = px({ x: a[2 * i], y: a[2 * i + 1] });
      if (i === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
    }
    ctx.stroke();
    ctx.restore();
  }

  // the cargo: a box hanging from the rope, turned with it
  function drawCargo(tip, cargo) {
    const [xt, yt] = px(tip);
    const [xc, yc] = px(cargo);
    const angle = Math.atan2(xc - xt, yc - yt);
    const side = 0.36 * view.s;
    ctx.save();
    ctx.translate(xc, yc);
    ctx.rotate(-angle);
    ctx.fillStyle = '#a0522d';
    ctx.strokeStyle = '#5a2d14';
    ctx.lineWidth = 1.5;
    ctx.fillRect(-side / 2, -side / 2, side, side);
    ctx.strokeRect(-side / 2, -side / 2, side, side);
    ctx.restore();
  }

  function draw(k) {
    ctx.clearRect(0, 0, view.w, view.h);
    drawGrid();
    if (trailBox.checked) drawTrail(k);
    drawColumn();

    const O = pin('O', k), A = pin('A', k), B = pin('B', k), E = pin('E', k), D = pin('D', k);
    const C = pin('C', k), F = pin('F', k), G = pin('G', k), S = pin('S', k), T = pin('T', k);
    const tip = pin('tip', k), cargo = pin('cargo', k);

    // first section O-E with the lugs that carry B, C and D
    bar(O, E, 0.2, '#f2b01e', '#8a5a00');
    line(O, B, 4, '#8a5a00');
    line(D, C, 4, '#8a5a00');
    // second section from the knuckle, its lever E-G, telescope and cylinder 3 inside
    bar(E, S, 0.16, '#f5c24a', '#8a5a00');
    line(E, G, 5, '#8a5a00');
    line(E, T, 2, '#222a35', [5, 3]);
    bar(T, tip, 0.1, '#ffe08a', '#8a5a00');
    // the four-bar linkage E-D-F-G: rocker D-F and coupler F-G
    bar(D, F, 0.05, '#7b8794', '#38404a');
    bar(F, G, 0.05, '#7b8794', '#38404a');
    // cylinders 1 (A-B) and 2 (C-F)
    cylinder(A, B, barrel1);
    cylinder(C, F, barrel2);
    // rope and cargo
    line(tip, cargo, 1.5, '#222');
    drawCargo(tip, cargo);

    for (const p of [O, A, B, C, D, E, F, G, tip]) dot(p, 0.035, '#fff', '#222');
    if (labelsBox.checked) {
      const names = { O: O, A: A, B: B, C: C, D: D, E: E, F: F, G: G };
      for (const key in names) label(names[key], key, 6, -6);
      label(tip, 'tip', 6, -6);
      label(cargo, 'cargo', 14, 16);
    }

    // a scale bar of one metre and the time
    const [sx, sy] = [view.w - 20 - view.s, 24];
    ctx.fillStyle = '#1d2430';
    ctx.fillRect(sx, sy, view.s, 3);
    ctx.font = '12px "DejaVu Sans", sans-serif';
    ctx.fillText('1 m', sx + view.s / 2 - 10, sy - 5);
    ctx.font = '14px "DejaVu Sans", sans-serif';
    ctx.fillStyle = 'rgba(251, 252, 253, 0.85)';
    ctx.fillRect(6, 6, 118, 24);
    ctx.fillStyle = '#1d2430';
    ctx.fillText('t = ' + fr.time[k].toFixed(3) + ' s', 12, 23);
  }

  // ---------------------------------------------------------------------------
  // the readout beside the canvas

  const deg = 180 / Math.PI;
  const rows = [
    ['t [s]', (k) => fr.time[k].toFixed(3)],
    ['α [deg]', (k) => fmt(fr.alpha[k] * deg, 2)],
    ['β [deg]', (k) => fmt(fr.beta[k] * deg, 2)],
    ['U3 telescope [m]', (k) => fmt(fr.u3[k], 4)],
    ['ν cargo [deg]', (k) => fmt(fr.nu[k] * deg, 2)],
    ['U1 [m]', (k) => fmt(fr.u1[k], 4)],
    ['U2 [m]', (k) => fmt(fr.u2[k], 4)],
    ['p1 [MPa]', (k) => fmt(fr.p1[k] * 1e-6, 3)],
    ['p2 [MPa]', (k) => fmt(fr.p2[k] * 1e-6, 3)],
    ['p3 [MPa]', (k) => fmt(fr.p3[k] * 1e-6, 3)],
    ['cargo x [m]', (k) => fmt(fr.cargo[2 * k], 3)],
    ['cargo y [m]', (k) => fmt(fr.cargo[2 * k + 1], 3)],
  ];
  function fmt(v, digits) { return v === null || !isFinite(v) ? '-' : v.toFixed(digits); }
  const cells = rows.map(([name]) => {
    const tr = document.createElement('tr');
    const th = document.createElement('th');
    th.textContent = name;
    const td = document.createElement('td');
    td.className = 'num';
    tr.append(th, td);
    readout.append(tr);
    return td;
  });

  // ---------------------------------------------------------------------------
  // cursors on the figures

  const SVG = 'http://www.w3.org/2000/svg';
  const cursors = data.figures.map((f) => {
    const box = document.querySelector('.fig[data-fig="' + f.id + '"]');
    if (!box) return null;
    box.dataset.kind = f.kind;
    const plot = box.querySelector('.plot');
    const svg = document.createElementNS(SVG, 'svg');
    svg.setAttribute('class', 'cursor');
    svg.setAttribute('viewBox', '0 0 ' + f.width + ' ' + f.height);
    svg.setAttribute('preserveAspectRatio', 'none');
    let mark;
    if (f.kind === 'time') {
      mark = document.createElementNS(SVG, 'line');
      mark.setAttribute('y1', f.top);
      mark.setAttribute('y2', f.bottom);
      mark.setAttribute('stroke', '#d62728');
      mark.setAttribute('stroke-width', '1.5');
      // a click on a time figure jumps to that time
      plot.addEventListener('click', (ev) => {
        const r = plot.getBoundingClientRect();
        const x = (ev.clientX - r.left) / r.width * f.width;
        const t = f.x_min + (x - f.left) / (f.right - f.left) * (f.x_max - f.x_min);
        seekTime(Math.min(t1, Math.max(t0, t)));
      });
    } else {
      mark = document.createElementNS(SVG, 'circle');
      mark.setAttribute('r', '6');
      mark.setAttribute('fill', 'none');
      mark.setAttribute('stroke', '#d62728');
      mark.setAttribute('stroke-width', '2.5');
    }
    svg.append(mark);
    plot.append(svg);
    return { f: f, mark: mark };
  });

  function placeCursors(k) {
    const t = fr.time[k];
    for (const c of cursors) {
      if (!c) continue;
      const f = c.f;
      const X = (x) => f.left + (x - f.x_min) / (f.x_max - f.x_min) * (f.right - f.left);
      const Y = (y) => f.bottom - (y - f.y_min) / (f.y_max - f.y_min) * (f.bottom - f.top);
      if (f.kind === 'time') {
        const x = X(t);
        c.mark.setAttribute('x1', x);
        c.mark.setAttribute('x2', x);
      } else {
        c.mark.setAttribute('cx', X(fr.cargo[2 * k]));
        c.mark.setAttribute('cy', Y(fr.cargo[2 * k + 1]));
      }
    }
  }

  // ---------------------------------------------------------------------------
  // playback in simulated time

  let shown = 0;
  let simTime = t0;
  let playing = false;
  let lastWall = 0;

  // the last frame at or before t
  function frameAt(t) {
    let lo = 0, hi = n - 1;
    if (t >= fr.time[hi]) return hi;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (fr.time[mid] <= t) lo = mid; else hi = mid;
    }
    return lo;
  }

  function show(k) {
    shown = k;
    slider.value = String(k);
    timeOut.textContent = 't = ' + fr.time[k].toFixed(3) + ' s';
    rows.forEach(([, get], i) => { cells[i].textContent = get(k); });
    draw(k);
    placeCursors(k);
  }

  function seekTime(t) {
    simTime = t;
    show(frameAt(t));
  }

  function setPlaying(on) {
    playing = on;
    playButton.textContent = on ? 'Pause' : 'Play';
    if (on) {
      if (shown >= n - 1) simTime = t0;  // play again from the start
      lastWall = performance.now();
      requestAnimationFrame(tick);
    }
  }

  function tick(now) {
    if (!playing) return;
    simTime += (now - lastWall) / 1000 * Number(speedSelect.value);
    lastWall = now;
    if (simTime >= t1) {
      simTime = t1;
      show(n - 1);
      setPlaying(false);
      return;
    }
    const k = frameAt(simTime);
    if (k !== shown) show(k);
    requestAnimationFrame(tick);
  }

  // ---------------------------------------------------------------------------
  // controls

  slider.max = String(n - 1);
  slider.addEventListener('input', () => {
    const k = Number(slider.value);
    simTime = fr.time[k];
    show(k);
  });
  playButton.addEventListener('click', () => setPlaying(!playing));
  labelsBox.addEventListener('change', () => draw(shown));
  trailBox.addEventListener('change', () => draw(shown));
  document.addEventListener('keydown', (ev) => {
    const tag = ev.target && ev.target.tagName;
    if (ev.code === 'Space' && tag !== 'BUTTON' && tag !== 'SELECT' && tag !== 'INPUT') {
      ev.preventDefault();
      setPlaying(!playing);
    }
  });
  window.addEventListener('resize', () => { fitCanvas(); draw(shown); });

  fitCanvas();
  show(0);
})();
