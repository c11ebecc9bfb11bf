// report.js - the live parts of a jibsim report page (embedded into report.html).
//
// Reads the run's thinned frames from the JSON block #jibsim-data, draws the crane
// to scale on a canvas (pins placed in C++ from the linkage triangles, in metres,
// origin at the pivot O, y up), plays the frames in simulated time at a chosen
// speed, and keeps a cursor on every gnuplot figure at the shown time. Under the
// boom-tip law (docs/CONTROL.md) it draws the commanded and the actual tip path
// over the crane. A slewing crane's run gets a second drawing: the crane in three
// dimensions, which the user turns by dragging, and a top view with the cargo's path.
//
// The canvas keeps margins for the grid's labels, its height follows the drawing's
// proportions, and each pin letter goes where it covers no other text, pin or part.
// What it drew is left in canvas.layout for the browser test (tests/browser/
// layout_test.mjs): every text with its box and kind ('pin', 'grid', 'time',
// 'scale'), the pins and the parts as dots and segments, and the drawing's box,
// all in CSS px of the canvas.
(function () {
  'use strict';

  const data = JSON.parse(document.getElementById('jibsim-data').textContent);
  const fr = data.frames;
  const n = fr.time.length;
  const t0 = fr.time[0];
  const t1 = fr.time[n - 1];
  const hasTipCommand = Array.isArray(fr.tip_command);

  const canvas = document.getElementById('crane');
  const ctx = canvas.getContext('2d');
  const slider = document.getElementById('slider');
  const playButton = document.getElementById('play');
  const speedSelect = document.getElementById('speed');
  const timeOut = document.getElementById('time');
  const labelsBox = document.getElementById('labels');
  const trailBox = document.getElementById('trail');
  const tipPathBox = document.getElementById('tip-path');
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
  const moving = ['B', 'E', 'D', 'C', 'F', 'G', 'S', 'T', 'tip', 'cargo'].concat(hasTipCommand ? ['tip_command'] : []);
  for (const name of moving) {
    const a = fr[name];
    for (let i = 0; i < a.length; i += 2) {
      if (a[i] === null || a[i + 1] === null) continue;
      world.xmin = Math.min(world.xmin, a[i]);
      world.xmax = Math.max(world.xmax, a[i]);
      world.ymin = Math.min(world.ymin, a[i + 1]);
      world.ymax = Math.max(world.ymax, a[i + 1]);
    }
  }
  const pad = 0.45;  // room around the drawing for the pin letters and the cargo [m]
  world.xmin -= pad; world.xmax += pad; world.ymin -= pad; world.ymax += pad;

  // the fixed barrel length of each cylinder: a little shorter than its shortest length
  function minOf(a) { let m = Infinity; for (const v of a) if (v !== null && v < m) m = v; return m; }
  const barrel1 = 0.62 * minOf(fr.u1);
  const barrel2 = 0.62 * minOf(fr.u2);

  // ---------------------------------------------------------------------------
  // the canvas: margins for the grid's labels (left, bottom) and the time and scale
  // (top) [CSS px]; the height follows the world's proportions within bounds

  const margin = { left: 44, right: 12, top: 34, bottom: 24 };
  const kMinHeight = 320;  // [CSS px]
  let view = { s: 1, ox: 0, oy: 0, w: 0, h: 0 };

  function fitCanvas() {
    const ratio = window.devicePixelRatio || 1;
    const aspect = (world.ymax - world.ymin) / (world.xmax - world.xmin);
    const room = canvas.parentElement.clientWidth;
    const maxHeight = Math.max(kMinHeight, 0.8 * window.innerHeight);
    // as wide as the stage, as high as that width needs; narrower when too high
    let w = room;
    let h = margin.top + margin.bottom + aspect * (w - margin.left - margin.right);
    if (h > maxHeight) {
      h = maxHeight;
      w = Math.min(room, margin.left + margin.right + (h - margin.top - margin.bottom) / aspect);
    }
    h = Math.max(kMinHeight, Math.round(h));
    w = Math.round(w);
    canvas.style.width = w + 'px';
    canvas.style.height = h + 'px';
    canvas.width = Math.max(1, Math.round(w * ratio));
    canvas.height = Math.max(1, Math.round(h * ratio));
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    // one scale for both axes: the crane is drawn to scale
    const iw = w - margin.left - margin.right, ih = h - margin.top - margin.bottom;
    const s = Math.min(iw / (world.xmax - world.xmin), ih / (world.ymax - world.ymin));
    view = {
      s: s, w: w, h: h,
      ox: margin.left + (iw - s * (world.xmax - world.xmin)) / 2 - s * world.xmin,
      oy: margin.top + (ih - s * (world.ymax - world.ymin)) / 2 + s * world.ymax,
    };
  }

  function px(p) { return [view.ox + view.s * p.x, view.oy - view.s * p.y]; }

  // what was drawn, for the layout checks and the placing of the pin letters
  let layout = { texts: [], dots: [], segments: [], drawing: null };
  canvas.layout = layout;

  function text(str, x, y, kind) {
    const m = ctx.measureText(str);
    ctx.fillText(str, x, y);
    const box = { text: str, kind: kind, left: x - m.actualBoundingBoxLeft, right: x + m.actualBoundingBoxRight,
                  top: y - m.actualBoundingBoxAscent, bottom: y + m.actualBoundingBoxDescent };
    layout.texts.push(box);
    return box;
  }

  function segment(p, q, width) {
    const [x1, y1] = px(p);
    const [x2, y2] = px(q);
    layout.segments.push({ x1: x1, y1: y1, x2: x2, y2: y2, w: width });
  }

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
    segment(p, q, Math.max(2, w * view.s) + 2);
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
    segment(p, q, width);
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
    const R = Math.max(2.5, r * view.s);
    ctx.beginPath();
    ctx.arc(x, y, R, 0, 2 * Math.PI);
    ctx.fillStyle = fill; ctx.fill();
    ctx.lineWidth = 1.2; ctx.strokeStyle = stroke; ctx.stroke();
    layout.dots.push({ x: x, y: y, r: R + 0.6 });
  }

  // ---------------------------------------------------------------------------
  // placing the pin letters: the first of the places around the pin, nearest first,
  // where the letter stays on the canvas and covers no text, pin or part

  function overlaps(a, b) {
    return Math.min(a.right, b.right) > Math.max(a.left, b.left) && Math.min(a.bottom, b.bottom) > Math.max(a.top, b.top);
  }
  // whether the segment s, a line of width s.w, comes within `gap` of the box b: the
  // segment clipped to the box grown by half the width and the gap (Liang-Barsky)
  function boxTouchesSegment(b, s, gap) {
    const g = s.w / 2 + gap;
    const dx = s.x2 - s.x1, dy = s.y2 - s.y1;
    let u0 = 0, u1 = 1;
    for (const [p, q] of [[-dx, s.x1 - (b.left - g)], [dx, b.right + g - s.x1],
                          [-dy, s.y1 - (b.top - g)], [dy, b.bottom + g - s.y1]]) {
      if (p === 0) { if (q < 0) return false; continue; }
      const u = q / p;
      if (p < 0) u0 = Math.max(u0, u); else u1 = Math.min(u1, u);
      if (u0 > u1) return false;
    }
    return true;
  }
  function boxTouchesDot(b, d, gap) {
    const x = Math.max(b.left, Math.min(b.right, d.x)), y = Math.max(b.top, Math.min(b.bottom, d.y));
    return Math.hypot(x - d.x, y - d.y) < d.r + gap;
  }
  const kGap = 1.5;  // clearance of a pin letter from the parts [CSS px]

  // the letter `str` beside the point p [m], whose mark has the radius r0 [CSS px]
  function pinLabel(p, str, r0) {
    const [x, y] = px(p);
    const m = ctx.measureText(str);
    const w = m.actualBoundingBoxRight + m.actualBoundingBoxLeft;
    const asc = m.actualBoundingBoxAscent, desc = m.actualBoundingBoxDescent;
    let best = null;
    for (const r of [7, 11, 16, 22, 30].map((d) => d + r0)) {
      for (let a = 0; a < 16; a++) {
        const phi = -Math.PI / 4 + a * Math.PI / 8;  // from up-right, clockwise on screen
        const cx = x + r * Math.cos(phi), cy = y + r * Math.sin(phi);
        const box = { left: cx - w / 2, right: cx + w / 2, top: cy - (asc + desc) / 2, bottom: cy + (asc + desc) / 2 };
        const free = box.left >= 0 && box.top >= 0 && box.right <= view.w && box.bottom <= view.h &&
          !layout.texts.some((t) => overlaps(box, t)) && !layout.dots.some((d) => boxTouchesDot(box, d, kGap)) &&
          !layout.segments.some((s) => boxTouchesSegment(box, s, kGap));
        if (free) { best = box; break; }
      }
      if (best) break;
    }
    if (!best) best = { left: x + 6, top: y - 6 - asc };  // nowhere free: the test will say so
    ctx.fillStyle = '#1d2430';
    text(str, best.left + m.actualBoundingBoxLeft, best.top + asc, 'pin');
  }

  // ---------------------------------------------------------------------------
  // the parts of the drawing

  // a metre grid with its labels in the margins
  function drawGrid() {
    ctx.save();
    ctx.strokeStyle = '#e6e9ee';
    ctx.lineWidth = 1;
    ctx.fillStyle = '#6b7480';
    ctx.font = '11px "DejaVu Sans", sans-serif';
    const [left, top] = px({ x: world.xmin, y: world.ymax });
    const [right, bottom] = px({ x: world.xmax, y: world.ymin });
    let lastRight = -Infinity;
    for (let x = Math.ceil(world.xmin); x <= world.xmax; x++) {
      const [X] = px({ x: x, y: 0 });
      ctx.beginPath(); ctx.moveTo(X, top); ctx.lineTo(X, bottom); ctx.stroke();
      // centred under its line, and only where it fits beside the last one
      const str = x + ' m';
      const w = ctx.measureText(str).width;
      const at = Math.min(view.w - w - 2, Math.max(2, X - w / 2));
      if (at > lastRight + 4) lastRight = text(str, at, view.h - 8, 'grid').right;
    }
    let lastTop = Infinity;
    for (let y = Math.ceil(world.ymin); y <= world.ymax; y++) {
      const [, Y] = px({ x: 0, y: y });
      ctx.beginPath(); ctx.moveTo(left, Y); ctx.lineTo(right, Y); ctx.stroke();
      const str = y + ' m';
      const w = ctx.measureText(str).width;
      if (Y + 4 < lastTop - 4) lastTop = text(str, margin.left - 6 - w, Y + 4, 'grid').top;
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
    segment({ x: 0, y: 0.18 }, { x: 0, y: column.foot }, x2 - x1);
    // the base plate and the lug that carries A
    const [bx1, by1] = px({ x: -0.45, y: column.foot });
    const [bx2, by2] = px({ x: 0.45, y: column.foot - 0.1 });
    ctx.fillStyle = '#6b7480';
    ctx.fillRect(bx1, by1, bx2 - bx1, by2 - by1);
    segment({ x: -0.45, y: column.foot - 0.05 }, { x: 0.45, y: column.foot - 0.05 }, by2 - by1);
    const lug = [{ x: h, y: A.y + 0.16 }, { x: A.x + 0.06, y: A.y + 0.05 },
                 { x: A.x + 0.06, y: A.y - 0.05 }, { x: h, y: A.y - 0.16 }];
    ctx.beginPath();
    lug.forEach((p, i) => { const [x, y] = px(p); if (i) ctx.lineTo(x, y); else ctx.moveTo(x, y); });
    ctx.closePath();
    ctx.fillStyle = '#8c96a3';
    ctx.fill();
    ctx.stroke();
    segment({ x: h, y: A.y }, { x: A.x + 0.06, y: A.y }, 0.3 * view.s);
  }

  // the path of the pin series `name` over every frame (faint) and up to frame k
  function drawPath(name, k, faint, strong, width, dash) {
    const a = fr[name];
    ctx.save();
    ctx.lineWidth = width;
    if (dash) ctx.setLineDash(dash);
    for (const [color, last] of [[faint, n - 1], [strong, k]]) {
      if (!color) continue;
      ctx.strokeStyle = color;
      ctx.beginPath();
      let open = false;
      for (let i = 0; i <= last; i++) {
        if (a[2 * i] === null || a[2 * i + 1] === null) { open = false; continue; }
        const [x, y] = px({ x: a[2 * i], y: a[2 * i + 1] });
        if (open) ctx.lineTo(x, y); else ctx.moveTo(x, y);
        open = true;
      }
      ctx.stroke();
    }
    ctx.restore();
  }

  // the commanded tip: its whole path dashed, where it is now a ring with a cross
  function drawTipCommand(k) {
    drawPath('tip_command', k, 'rgba(0, 114, 178, 0.9)', null, 2, [7, 4]);
    drawPath('tip', k, null, 'rgba(213, 94, 0, 0.95)', 2.5);
    const c = pin('tip_command', k);
    if (c.x === null || c.y === null) return;
    const [x, y] = px(c);
    ctx.save();
    ctx.strokeStyle = '#0072b2';
    ctx.lineWidth = 2;
    ctx.beginPath(); ctx.arc(x, y, 6, 0, 2 * Math.PI); ctx.stroke();
    ctx.beginPath(); ctx.moveTo(x - 9, y); ctx.lineTo(x + 9, y); ctx.moveTo(x, y - 9); ctx.lineTo(x, y + 9); ctx.stroke();
    ctx.restore();
    layout.dots.push({ x: x, y: y, r: 9 });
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
    layout.dots.push({ x: xc, y: yc, r: side * Math.SQRT1_2 });
    return side * Math.SQRT1_2;
  }

  function draw(k) {
    layout = { texts: [], dots: [], segments: [], drawing: null };
    canvas.layout = layout;
    ctx.clearRect(0, 0, view.w, view.h);
    const [dl, dt] = px({ x: world.xmin + pad, y: world.ymax - pad });
    const [dr, db] = px({ x: world.xmax - pad, y: world.ymin + pad });
    layout.drawing = { left: dl, top: dt, right: dr, bottom: db };

    // the time and a scale bar of one metre in the top margin
    ctx.font = '14px "DejaVu Sans", sans-serif';
    ctx.fillStyle = '#1d2430';
    text('t = ' + fr.time[k].toFixed(3) + ' s', 10, 22, 'time');
    const [sx, sy] = [view.w - margin.right - view.s, 22];
    ctx.fillRect(sx, sy - 3, view.s, 3);
    ctx.font = '12px "DejaVu Sans", sans-serif';
    const mw = ctx.measureText('1 m').width;
    text('1 m', sx - mw - 6, sy, 'scale');

    drawGrid();
    if (trailBox.checked) drawPath('cargo', k, 'rgba(214, 39, 40, 0.18)', 'rgba(214, 39, 40, 0.65)', 1.5);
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
    const cargoRadius = drawCargo(tip, cargo);

    for (const p of [O, A, B, C, D, E, F, G, tip]) dot(p, 0.035, '#fff', '#222');
    // the tip law's commanded path, and the tip's own, over the crane
    if (hasTipCommand && tipPathBox && tipPathBox.checked) drawTipCommand(k);
    if (labelsBox.checked) {
      ctx.font = '12px "DejaVu Sans", sans-serif';
      const names = { O: O, A: A, B: B, C: C, D: D, E: E, F: F, G: G, tip: tip, cargo: cargo };
      for (const key in names) pinLabel(names[key], key, key === 'cargo' ? cargoRadius : 0);
    }
  }

  // ---------------------------------------------------------------------------
  // the slewing crane in three dimensions (data.slew; docs/OUTPUTS.md "report.html"):
  // the pins of the boom plane turned by the slew angle about the slewing axis, the
  // cargo at its world position, in an orthographic projection drawn as SVG that the
  // user turns by dragging. World frame: Z up, origin on the slewing axis at O's
  // height; a pin (x, y) of the boom plane is at (r0 + x) e_r + y Z. What it drew is
  // left in svg.layout for the browser test: the view's angles, the projection's
  // scale and centre, and every named point in CSS px of the SVG's viewBox.

  const slew = data.slew || null;
  const svg3 = document.getElementById('crane3d');
  const view3 = { azimuth: -Math.PI / 3, elevation: Math.PI / 7, w: 640, h: 480 };
  let world3 = null;
  // the pins of the boom plane the 3-D view draws
  const pins3 = ['O', 'A', 'B', 'E', 'D', 'C', 'F', 'G', 'S', 'T', 'tip'];

  function worldPin(name, k) {
    const p = pin(name, k);
    if (p.x === null || p.y === null) return null;
    const phi = slew.phi[k], r = slew.offset + p.x;
    return [r * Math.cos(phi), r * Math.sin(phi), p.y];
  }
  function worldCargo(k) {
    const c = slew.cargo_world;
    if (c[3 * k] === null || c[3 * k + 1] === null || c[3 * k + 2] === null) return null;
    return [c[3 * k], c[3 * k + 1], c[3 * k + 2]];
  }

  // the box of every point of every frame: its centre and half diagonal fix the scale,
  // so that no turn of the view takes the drawing out of the SVG
  function worldBox3() {
    const lo = [0, 0, column.foot], hi = [0, 0, 0.2];
    const grow = (q) => { if (q) for (let i = 0; i < 3; i++) { lo[i] = Math.min(lo[i], q[i]); hi[i] = Math.max(hi[i], q[i]); } };
    for (let k = 0; k < n; k++) {
      for (const name of pins3) grow(worldPin(name, k));
      grow(worldCargo(k));
    }
    // the ground ring: the largest horizontal reach about the slewing axis
    let reach = 0.5;
    for (let k = 0; k < n; k++) {
      for (const q of [worldPin('tip', k), worldCargo(k)]) if (q) reach = Math.max(reach, Math.hypot(q[0], q[1]));
    }
    grow([-reach, -reach, column.foot]);
    grow([reach, reach, column.foot]);
    const centre = [0, 1, 2].map((i) => 0.5 * (lo[i] + hi[i]));
    const radius = 0.5 * Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
    return { centre: centre, radius: radius, reach: reach };
  }

  // orthographic projection: screen right r = (-sin a, cos a, 0), screen up
  // u = (-sin e cos a, -sin e sin a, cos e), the viewer along (cos e cos a, cos e sin a, sin e)
  function project(q) {
    const a = view3.azimuth, e = view3.elevation, c = world3.centre;
    const d = [q[0] - c[0], q[1] - c[1], q[2] - c[2]];
    const right = -Math.sin(a) * d[0] + Math.cos(a) * d[1];
    const up = -Math.sin(e) * Math.cos(a) * d[0] - Math.sin(e) * Math.sin(a) * d[1] + Math.cos(e) * d[2];
    return [view3.w / 2 + world3.scale * right, view3.h / 2 - world3.scale * up];
  }

  function svgEl(name, attrs, parent) {
    const el = document.createElementNS('http://www.w3.org/2000/svg', name);
    for (const key in attrs) el.setAttribute(key, attrs[key]);
    parent.append(el);
    return el;
  }
  function polyline3(points, attrs, parent) {
    const runs = [];
    let cur = [];
    for (const q of points) {
      if (!q) { if (cur.length > 1) runs.push(cur); cur = []; continue; }
      const [x, y] = project(q);
      cur.push(x.toFixed(1) + ',' + y.toFixed(1));
    }
    if (cur.length > 1) runs.push(cur);
    for (const r of runs) svgEl('polyline', Object.assign({ points: r.join(' '), fill: 'none' }, attrs), parent);
  }

  function draw3d(k) {
    if (!slew || !svg3) return;
    while (svg3.firstChild) svg3.removeChild(svg3.firstChild);
    const layout3 = { azimuth: view3.azimuth, elevation: view3.elevation, scale: world3.scale,
                      centre: [view3.w / 2, view3.h / 2], points: {}, texts: [] };
    svg3.layout = layout3;
    const g = svgEl('g', {}, svg3);
    // the ground ring under the crane at the column's foot, and the axes x, y on it
    const ring = [];
    for (let i = 0; i <= 96; i++) {
      const t = 2 * Math.PI * i / 96;
      ring.push([world3.reach * Math.cos(t), world3.reach * Math.sin(t), column.foot]);
    }
    polyline3(ring, { stroke: '#c5ccd6', 'stroke-width': 1 }, g);
    for (const [axis, label] of [[[1, 0, 0], 'x'], [[0, 1, 0], 'y']]) {
      const end = [axis[0] * world3.reach, axis[1] * world3.reach, column.foot];
      polyline3([[0, 0, column.foot], end], { stroke: '#8c96a3', 'stroke-width': 1, 'stroke-dasharray': '4 3' }, g);
      const [x, y] = project(end);
      const t = svgEl('text', { x: (x + 4).toFixed(1), y: (y - 4).toFixed(1), 'font-size': 12, fill: '#4a525d' }, g);
      t.textContent = label;
      layout3.texts.push({ text: label, x: x + 4, y: y - 4 });
    }
    // the cargo's and the tip's paths over every frame (faint) and up to frame k
    if (trailBox.checked) {
      const cargoPath = [], tipPath = [];
      for (let i = 0; i < n; i++) { cargoPath.push(worldCargo(i)); tipPath.push(worldPin('tip', i)); }
      polyline3(cargoPath, { stroke: 'rgba(214, 39, 40, 0.2)', 'stroke-width': 1.5 }, g);
      polyline3(cargoPath.slice(0, k + 1), { stroke: 'rgba(214, 39, 40, 0.7)', 'stroke-width': 1.5 }, g);
      polyline3(tipPath, { stroke: 'rgba(0, 114, 178, 0.25)', 'stroke-width': 1 }, g);
    }
    // the slewing column on its axis, the arm out to O, and the jib system in its plane
    const P = {};
    for (const name of pins3) P[name] = worldPin(name, k);
    P.cargo = worldCargo(k);
    P.foot = [0, 0, column.foot];
    P.top = [0, 0, 0.18];
    const parts = [
      ['foot', 'top', '#4a525d', 7], ['top', 'O', '#4a525d', 5], ['O', 'A', '#4a525d', 4],
      ['O', 'E', '#f2b01e', 6], ['O', 'B', '#8a5a00', 3], ['D', 'C', '#8a5a00', 3],
      ['E', 'S', '#f5c24a', 5], ['E', 'G', '#8a5a00', 3], ['T', 'tip', '#e0b94a', 4],
      ['D', 'F', '#38404a', 2], ['F', 'G', '#38404a', 2],
      ['A', 'B', '#222a35', 3], ['C', 'F', '#222a35', 3], ['tip', 'cargo', '#222', 1.2]];
    for (const [a, b, color, width] of parts)
      if (P[a] && P[b]) polyline3([P[a], P[b]], { stroke: color, 'stroke-width': width, 'stroke-linecap': 'round' }, g);
    if (P.cargo) {
      const [x, y] = project(P.cargo);
      svgEl('circle', { cx: x.toFixed(1), cy: y.toFixed(1), r: 6, fill: '#a0522d', stroke: '#5a2d14', 'stroke-width': 1.5 }, g);
    }
    for (const name in P) if (P[name]) layout3.points[name] = project(P[name]);
  }

  function setView3(azimuth, elevation) {
    view3.azimuth = azimuth;
    view3.elevation = Math.max(-Math.PI / 2, Math.min(Math.PI / 2, elevation));
    draw3d(shown);
  }

  if (slew && svg3) {
    world3 = worldBox3();
    world3.scale = (Math.min(view3.w, view3.h) / 2 - 16) / world3.radius;
    svg3.setAttribute('viewBox', '0 0 ' + view3.w + ' ' + view3.h);
    let drag = null;
    svg3.addEventListener('pointerdown', (ev) => {
      drag = { x: ev.clientX, y: ev.clientY, a: view3.azimuth, e: view3.elevation };
      svg3.setPointerCapture(ev.pointerId);
    });
    svg3.addEventListener('pointermove', (ev) => {
      if (!drag) return;
      // a drag across the whole drawing turns the view by about a half turn
      const r = svg3.getBoundingClientRect(), per = Math.PI / Math.max(1, r.width);
      setView3(drag.a - (ev.clientX - drag.x) * per, drag.e + (ev.clientY - drag.y) * per);
    });
    const stop = () => { drag = null; };
    svg3.addEventListener('pointerup', stop);
    svg3.addEventListener('pointercancel', stop);
    document.getElementById('view-top').addEventListener('click', () => setView3(-Math.PI / 2, Math.PI / 2));
    document.getElementById('view-turned').addEventListener('click', () => setView3(-Math.PI / 3, Math.PI / 7));
    svg3.setView = setView3;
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
  if (hasTipCommand) rows.push(['tip error [mm]', (k) => fmt(fr.tip_error[k] * 1e3, 1)]);
  if (data.slew) {
    rows.push(['φ slew [deg]', (k) => fmt(data.slew.phi[k] * deg, 2)]);
    rows.push(['ψ cargo out of plane [deg]', (k) => fmt(data.slew.psi[k] * deg, 2)]);
    rows.push(['rope angle [deg]', (k) => fmt(data.slew.rope_angle[k] * deg, 2)]);
  }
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
        c.mark.setAttribute('cx', X(f.cursor[2 * k]));
        c.mark.setAttribute('cy', Y(f.cursor[2 * k + 1]));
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
    draw3d(k);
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
  trailBox.addEventListener('change', () => { draw(shown); draw3d(shown); });
  if (tipPathBox) tipPathBox.addEventListener('change', () => draw(shown));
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
