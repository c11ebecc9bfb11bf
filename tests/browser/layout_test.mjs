// layout_test.mjs - checks the layout of the pages jibsim writes, in headless
// Chromium (Debian's /usr/bin/chromium, driven by playwright-core), at the window
// widths of a small laptop, a desktop and a wide screen (900, 1400 and 1920 px):
//
// - report.html of the paper's case, of a boom-tip-control run, of a crane with other
//   dimensions and of the crane on its vehicle (paper2020_stability), study.html of the combination study, and the pages of the load
//   chart, the working-range diagram and the lever arms (`jibsim chart ... --report`);
// - no text is clipped: no element of the page is wider inside than its box
//   (scrollWidth > clientWidth), nothing reaches past the window, the page does not
//   scroll sideways; every text of an SVG (the study's inline figure, each of the
//   report's figures/*.svg opened on its own) lies inside its SVG; every text drawn
//   on the crane's canvas lies inside the canvas;
// - no labels overlap: the boxes of the texts of each SVG, and of the texts on the
//   crane's canvas (pin letters, grid labels, time, scale) at five instants of the
//   run; no pin letter covers a pin or a part of the crane;
// - every figure (each SVG: the study's inline one, the report's figures/*.svg and the
//   charts' SVGs opened on their own) is readable: nothing drawn (a text, a legend's
//   sample, a marker) reaches past its viewport; the tick labels of each axis stand at
//   least kTickGap label heights apart, and an axis whose labels span 0 has a 0; no
//   legend entry (its text and sample) comes within kFrameGap label heights of a plot's
//   frame; no text lies on a marker (a point of a data set);
// - the study's table keeps each number cell (several numbers: "p1, p2, p3") on one
//   line in a window of kOneLineWidth px and wider;
// - the crane's drawing fills its canvas (at least kFill of its width and height);
// - the vehicle's top view (vehicle_top.svg) draws the support polygon and the path of the
//   machine's centre of gravity inside its plot's frame, the legend outside it;
// - the report's stylesheet is the study page's too (its body font is not the
//   browser's default serif).
//
// The canvas has no DOM text: report.js records every text it draws, with its box,
// in canvas.layout (see there).
//
// usage: node layout_test.mjs JIBSIM_BINARY WORK_DIR
// exit code 0 when every check passes; each failed check is printed with what it found.
import { spawnSync } from 'node:child_process';
import { readdirSync } from 'node:fs';
import { join, resolve, dirname } from 'node:path';
import { pathToFileURL, fileURLToPath } from 'node:url';
import { checks, freshDirectory, launchChromium, requireChromium } from './checks.mjs';

const [binary, workArg] = process.argv.slice(2);
if (!binary || !workArg) {
  console.error('usage: node layout_test.mjs JIBSIM_BINARY WORK_DIR');
  process.exit(2);
}
const work = resolve(workArg);
const repo = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
const kWidths = [900, 1400, 1920];  // window widths [CSS px]
const kFill = 0.75;                 // least share of the canvas the crane's drawing spans [-]
const kSlack = 1;                   // rounding of layout boxes [CSS px]
const kTickGap = 0.25;              // least gap between two tick labels of an axis [label heights]
const kFrameGap = 0.2;              // least gap between a legend entry and a plot's frame [label heights]
const kOneLineWidth = 1400;         // from this window width [CSS px] the study's number cells keep to one line

const { check, failures } = checks();

// the outputs: the paper's case, a boom-tip-control run, a crane of one's own, the study
freshDirectory(work);
function jibsim(args, what) {
  const r = spawnSync(binary, args, { encoding: 'utf8' });
  check(r.status === 0, `${what} exits 0 (got ${r.status}: ${(r.stderr || '').trim().slice(-300)})`);
}
const paper = join(work, 'paper'), tip = join(work, 'tip'), own = join(work, 'own'), study = join(work, 'study');
const stability = join(work, 'stability');
const charts = join(work, 'charts');
const kCharts = ['load_chart', 'range_chart', 'lever_chart'];
jibsim(['run', '-o', paper, '--report'], 'jibsim run --report');
// a crane of one's own: a longer first section, a heavier cargo, a higher supply
jibsim(['run', '-o', own, '--set', 'crane.l1=5', '--set', 'crane.m4=1000', '--set', 'hydraulics.pn=25e6', '--report'],
       'jibsim run --set crane.l1=5 ... --report');
jibsim(['run', join(repo, 'scenarios', 'paper2020_tip_control.toml'), '-o', tip, '--report'],
       'jibsim run paper2020_tip_control.toml --report');
jibsim(['run', join(repo, 'scenarios', 'paper2020_stability.toml'), '-o', stability, '--report'],
       'jibsim run paper2020_stability.toml --report');
jibsim(['study', 'combinations', '-o', study], 'jibsim study combinations');
for (const [what, stem] of [['load', 'load_chart'], ['range', 'range_chart'], ['levers', 'lever_chart']])
  jibsim(['chart', what, '-o', charts, '--report'], `jibsim chart ${what} --report (${stem})`);
requireChromium();

// ---------------------------------------------------------------------------
// the checks that run in the page; each returns a list of problems as text

// text clipped or past the window, and the page scrolling sideways
function clippedText() {
  const problems = [];
  const vw = document.documentElement.clientWidth;
  const describe = (el) => {
    const own = el.id ? '#' + el.id : el.tagName.toLowerCase() + [...el.classList].map((c) => '.' + c).join('');
    const holder = el.closest('[id]');
    const text = (el.textContent || '').trim().replace(/\s+/g, ' ').slice(0, 40);
    return (holder && holder !== el ? '#' + holder.id + ' ' : '') + own + (text ? ` "${text}"` : '');
  };
  if (document.documentElement.scrollWidth > vw + 1)
    problems.push(`the page is ${document.documentElement.scrollWidth} px wide in a ${vw} px window`);
  for (const el of document.body.querySelectorAll('*')) {
    if (el.closest('pre, svg, script, style, details:not([open]) > :not(summary)')) continue;
    const cs = getComputedStyle(el);
    if (cs.display === 'none' || cs.display === 'inline' || cs.visibility === 'hidden') continue;
    if (el.clientWidth > 0 && el.scrollWidth > el.clientWidth + 1)
      problems.push(`${describe(el)}: content ${el.scrollWidth} px wide in a ${el.clientWidth} px box`);
    const r = el.getBoundingClientRect();
    if (r.width > 0 && (r.right > vw + 1 || r.left < -1))
      problems.push(`${describe(el)} spans ${Math.round(r.left)}..${Math.round(r.right)} px of a ${vw} px window`);
  }
  return problems;
}

// every text of every inline SVG inside its SVG, and no two of them overlapping
function svgTextProblems(slack) {
  const problems = [];
  document.querySelectorAll('svg').forEach((svg, n) => {
    if (svg.classList.contains('cursor')) return;  // the report's cursor layers have no text
    const box = svg.getBoundingClientRect();
    const texts = [...svg.querySelectorAll('text')]
      .map((t) => ({ text: t.textContent.trim(), r: t.getBoundingClientRect() }))
      .filter((t) => t.text && t.r.width > 0 && t.r.height > 0);
    for (const t of texts)
      if (t.r.left < box.left - slack || t.r.right > box.right + slack ||
          t.r.top < box.top - slack || t.r.bottom > box.bottom + slack)
        problems.push(`svg ${n}: "${t.text}" at ${Math.round(t.r.left - box.left)},${Math.round(t.r.top - box.top)} ` +
                      `(${Math.round(t.r.width)} x ${Math.round(t.r.height)}) is outside the ${Math.round(box.width)} x ` +
                      `${Math.round(box.height)} figure`);
    // (a label on a box is drawn twice at one place: the box's copy and the text)
    const same = (a, b) => a.text === b.text && Math.abs(a.r.left - b.r.left) < 0.5 && Math.abs(a.r.top - b.r.top) < 0.5;
    for (let i = 0; i < texts.length; i++)
      for (let j = i + 1; j < texts.length; j++) {
        const a = texts[i].r, b = texts[j].r;
        const w = Math.min(a.right, b.right) - Math.max(a.left, b.left);
        const h = Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top);
        if (w > slack && h > slack && !same(texts[i], texts[j]))
          problems.push(`svg ${n}: "${texts[i].text}" and "${texts[j].text}" overlap`);
      }
  });
  return problems;
}

// what makes a gnuplot figure hard to read (see the file's head): gnuplot's SVG puts
// each data set in a group <g id="gnuplot_plot_N">, its legend title the text in it with
// a small sample beside it; a tick label is a number right after its tick mark (a path)
// outside those groups, an axis's labels sharing their anchor's x (a vertical axis) or
// their top (a horizontal one); a plot's frame is a closed rectangle outside them
function figureProblems([slack, tickGap, frameGap]) {
  const problems = [];
  const number = /^-?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$/i;
  document.querySelectorAll('svg').forEach((svg, n) => {
    if (svg.classList.contains('cursor')) return;  // the report's cursor layers
    const box = svg.getBoundingClientRect();
    const where = (r) => `${Math.round(r.left - box.left)},${Math.round(r.top - box.top)}`;
    const inSet = (el) => el.closest('g[id^="gnuplot_plot"]');
    const drawn = [...svg.querySelectorAll('path, use, rect, circle, polygon, polyline, line, image, text')]
      .filter((el) => !el.closest('defs') && el.parentNode !== svg.querySelector('defs'))
      .map((el) => ({ el, r: el.getBoundingClientRect() }))
      .filter((d) => d.r.width > 0 || d.r.height > 0);

    // nothing past the viewport
    for (const { el, r } of drawn)
      if (r.left < box.left - slack || r.right > box.right + slack ||
          r.top < box.top - slack || r.bottom > box.bottom + slack)
        problems.push(`svg ${n}: a ${el.tagName}${el.tagName === 'text' ? ` "${el.textContent.trim()}"` : ''} at ` +
                      `${where(r)} (${Math.round(r.width)} x ${Math.round(r.height)}) reaches past the ` +
                      `${Math.round(box.width)} x ${Math.round(box.height)} viewport`);

    const texts = drawn.filter((d) => d.el.tagName === 'text' && d.el.textContent.trim());
    // the tick labels by axis
    const axes = new Map();
    for (const t of texts) {
      const label = t.el.textContent.trim();
      const holder = t.el.closest('g[transform]');
      if (inSet(t.el) || !number.test(label) || holder?.previousElementSibling?.tagName !== 'path') continue;
      const anchor = t.el.closest('[text-anchor]')?.getAttribute('text-anchor') || 'start';
      const key = anchor === 'middle' ? `h ${Math.round(t.r.top)}`
                                      : `v ${anchor} ${Math.round(anchor === 'end' ? t.r.right : t.r.left)}`;
      if (!axes.has(key)) axes.set(key, []);
      axes.get(key).push({ label, value: Number(label), r: t.r });
    }
    for (const [key, labels] of axes) {
      if (labels.length < 2) continue;
      const vertical = key.startsWith('v');
      labels.sort((a, b) => (vertical ? a.r.top - b.r.top : a.r.left - b.r.left));
      for (let i = 1; i < labels.length; i++) {
        const a = labels[i - 1].r, b = labels[i].r;
        const gap = vertical ? b.top - a.bottom : b.left - a.right;
        const height = Math.min(a.height, b.height);
        if (gap < tickGap * height)
          problems.push(`svg ${n}: tick labels "${labels[i - 1].label}" and "${labels[i].label}" at ${where(a)} ` +
                        `stand ${gap.toFixed(1)} px apart (at least ${(tickGap * height).toFixed(1)})`);
      }
      const values = labels.map((l) => l.value);
      if (Math.min(...values) < 0 && Math.max(...values) > 0 && !values.includes(0))
        problems.push(`svg ${n}: an axis spans 0 without a 0 tick (${labels.map((l) => l.label).join(' ')})`);
    }

    // the frames, and the legend entries: a data set's title and its sample (the first
    // stretch of the set's first path, or its first marker) on the title's line
    const frames = drawn.filter((d) => d.el.tagName === 'path' && !inSet(d.el) &&
                                       /z\s*$/i.test(d.el.getAttribute('d') || '') && d.r.width > 20 && d.r.height > 20)
      .map((d) => d.r);
    const entries = [];
    for (const g of svg.querySelectorAll('g[id^="gnuplot_plot"]')) {
      const title = g.querySelector('text');
      if (!title || !title.textContent.trim()) continue;
      const t = title.getBoundingClientRect(), mid = (t.top + t.bottom) / 2;
      const after = [...g.querySelectorAll('path, use')]
        .filter((el) => title.compareDocumentPosition(el) & Node.DOCUMENT_POSITION_FOLLOWING);
      if (!after.length) continue;
      let r;
      if (after[0].tagName === 'use') {
        r = after[0].getBoundingClientRect();
      } else {
        const first = (after[0].getAttribute('d') || '').split(/M/i)[1] || '';
        const xy = first.match(/-?[\d.]+/g)?.map(Number) || [];
        const m = after[0].getScreenCTM(), pt = svg.createSVGPoint();
        const xs = [], ys = [];
        for (let i = 0; i + 1 < xy.length; i += 2) {
          pt.x = xy[i], pt.y = xy[i + 1];
          const q = pt.matrixTransform(m);
          xs.push(q.x), ys.push(q.y);
        }
        if (!xs.length) continue;
        r = { left: Math.min(...xs), right: Math.max(...xs), top: Math.min(...ys), bottom: Math.max(...ys) };
      }
      if (r.top > mid + t.height / 2 || r.bottom < mid - t.height / 2) continue;  // not on the title's line
      entries.push({ text: title.textContent.trim(), h: t.height, line: after[0].tagName === 'path',
                     sample: r.right - r.left, r: {
        left: Math.min(t.left, r.left), right: Math.max(t.right, r.right),
        top: Math.min(t.top, r.top), bottom: Math.max(t.bottom, r.bottom) } });
    }
    // a line's sample shorter than the others of its figure was cut at the edge
    const longest = Math.max(0, ...entries.filter((e) => e.line).map((e) => e.sample));
    for (const e of entries)
      if (e.line && e.sample > 0 && e.sample < longest - slack)
        problems.push(`svg ${n}: the legend sample of "${e.text}" is ${e.sample.toFixed(1)} px long, the longest ` +
                      `${longest.toFixed(1)} px: cut off`);
    for (const e of entries)
      for (const f of frames) {
        const g = frameGap * e.h;
        const l = e.r.left - g, r = e.r.right + g, t = e.r.top - g, b = e.r.bottom + g;
        const across = (x) => l < x && x < r && b > f.top && t < f.bottom;   // a vertical edge at x
        const along = (y) => t < y && y < b && r > f.left && l < f.right;     // a horizontal edge at y
        if (across(f.left) || across(f.right) || along(f.top) || along(f.bottom))
          problems.push(`svg ${n}: the legend entry "${e.text}" at ${where(e.r)} touches the frame ` +
                        `${where(f)} (${Math.round(f.width)} x ${Math.round(f.height)})`);
      }

    // no text on a marker (the legend's own samples are beside their texts)
    const markers = drawn.filter((d) => d.el.tagName === 'use');
    for (const t of texts)
      for (const m of markers) {
        const w = Math.min(t.r.right, m.r.right) - Math.max(t.r.left, m.r.left);
        const h = Math.min(t.r.bottom, m.r.bottom) - Math.max(t.r.top, m.r.top);
        if (w > slack && h > slack)
          problems.push(`svg ${n}: a marker at ${where(m.r)} covers "${t.el.textContent.trim()}"`);
      }
  });
  return problems;
}

// the number cells of the study's table that take more than one line
function wrappedCells() {
  const problems = [];
  document.querySelectorAll('#study-table td.num').forEach((td) => {
    const range = document.createRange();
    range.selectNodeContents(td);
    const tops = new Set([...range.getClientRects()].map((r) => Math.round(r.top)));
    if (tops.size > 1) problems.push(`"${td.textContent.trim()}" takes ${tops.size} lines`);
  });
  return problems;
}

// the texts on the crane's canvas (recorded by report.js) inside it and apart, and the
// drawing spanning the canvas
function canvasProblems([slack, fill]) {
  const canvas = document.getElementById('crane');
  const layout = canvas && canvas.layout;
  if (!layout || !layout.drawing) return ['the crane canvas records no layout (canvas.layout)'];
  const problems = [];
  const w = canvas.clientWidth, h = canvas.clientHeight;
  const t = layout.texts;
  for (const a of t)
    if (a.left < -slack || a.top < -slack || a.right > w + slack || a.bottom > h + slack)
      problems.push(`"${a.text}" at ${Math.round(a.left)}..${Math.round(a.right)}, ${Math.round(a.top)}..` +
                    `${Math.round(a.bottom)} is cut off by the ${w} x ${h} canvas`);
  for (let i = 0; i < t.length; i++)
    for (let j = i + 1; j < t.length; j++) {
      const a = t[i], b = t[j];
      const ow = Math.min(a.right, b.right) - Math.max(a.left, b.left);
      const oh = Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top);
      if (ow > slack && oh > slack) problems.push(`"${a.text}" and "${b.text}" overlap`);
    }
  // a pin letter covers no pin, no part of the crane (a segment of its width)
  const touchesDot = (b, d) => {
    const x = Math.max(b.left, Math.min(b.right, d.x)), y = Math.max(b.top, Math.min(b.bottom, d.y));
    return Math.hypot(x - d.x, y - d.y) < d.r - slack;
  };
  const touchesSegment = (b, s) => {
    // the segment sampled every pixel against the box grown by half the line's width
    const g = s.w / 2 - slack, len = Math.hypot(s.x2 - s.x1, s.y2 - s.y1);
    for (let i = 0; i <= Math.ceil(len); i++) {
      const u = len > 0 ? i / Math.ceil(len) : 0;
      const x = s.x1 + u * (s.x2 - s.x1), y = s.y1 + u * (s.y2 - s.y1);
      if (x > b.left - g && x < b.right + g && y > b.top - g && y < b.bottom + g) return true;
    }
    return false;
  };
  for (const a of t.filter((x) => x.kind === 'pin')) {
    if (layout.dots.some((d) => touchesDot(a, d))) problems.push(`pin letter "${a.text}" covers a pin`);
    if (layout.segments.some((s) => touchesSegment(a, s))) problems.push(`pin letter "${a.text}" covers a part of the crane`);
  }
  const d = layout.drawing;
  const fx = (d.right - d.left) / w, fy = (d.bottom - d.top) / h;
  if (fx < fill || fy < fill)
    problems.push(`the crane's drawing spans ${Math.round(100 * fx)} % of the canvas's width and ` +
                  `${Math.round(100 * fy)} % of its height (at least ${Math.round(100 * fill)} % each)`);
  return problems;
}

// the vehicle's top view (vehicle_top.svg): the data sets titled "supports" (the polygon) and
// "machine's cg" (the machine's centre of gravity) each have a drawn path (not the
// legend's sample) inside the plot's frame, and no legend title lies inside the frame
function topViewProblems(slack) {
  const problems = [];
  const svg = document.querySelector('svg');
  // the frame's closed rectangle (gnuplot draws it again over the labels: one place)
  const frames = [...new Map([...svg.querySelectorAll('path')]
    .filter((el) => !el.closest('g[id^="gnuplot_plot"]') && /z\s*$/i.test(el.getAttribute('d') || ''))
    .map((el) => el.getBoundingClientRect()).filter((r) => r.width > 20 && r.height > 20)
    .map((r) => [[r.left, r.top, r.width, r.height].map(Math.round).join(' '), r])).values()];
  if (frames.length !== 1) return [`${frames.length} plot frames, expected 1`];
  const f = frames[0];
  const inside = (r) => r.left >= f.left - slack && r.right <= f.right + slack &&
                        r.top >= f.top - slack && r.bottom <= f.bottom + slack;
  for (const want of ['supports', "machine's cg"]) {
    const g = [...svg.querySelectorAll('g[id^="gnuplot_plot"]')]
      .find((s) => s.querySelector('text')?.textContent.trim() === want);
    if (!g) { problems.push(`no data set "${want}"`); continue; }
    // the set's points in page coordinates, but the first stretch of its first path (the
    // legend's sample beside the title)
    const xs = [], ys = [];
    [...g.querySelectorAll('path')].forEach((el, i) => {
      const m = el.getScreenCTM(), pt = svg.createSVGPoint();
      (el.getAttribute('d') || '').split(/M/i).slice(i === 0 ? 2 : 1).forEach((stretch) => {
        const xy = stretch.match(/-?[\d.]+/g)?.map(Number) || [];
        for (let k = 0; k + 1 < xy.length; k += 2) {
          pt.x = xy[k], pt.y = xy[k + 1];
          const q = pt.matrixTransform(m);
          xs.push(q.x), ys.push(q.y);
        }
      });
    });
    const curve = xs.length ? { left: Math.min(...xs), right: Math.max(...xs), top: Math.min(...ys),
                                bottom: Math.max(...ys) } : null;
    if (!curve || curve.right - curve.left < 2 || curve.bottom - curve.top < 2) problems.push(`"${want}": no curve drawn`);
    else if (!inside(curve)) problems.push(`"${want}": its curve reaches outside the plot's frame`);
    else if (getComputedStyle(g).visibility === 'hidden' || getComputedStyle(g).display === 'none')
      problems.push(`"${want}": hidden`);
  }
  for (const g of svg.querySelectorAll('g[id^="gnuplot_plot"]')) {
    const title = g.querySelector('text');
    if (!title || !title.textContent.trim()) continue;
    const r = title.getBoundingClientRect();
    if (r.right > f.left && r.left < f.right && r.bottom > f.top && r.top < f.bottom)
      problems.push(`the legend's "${title.textContent.trim()}" lies inside the plot's frame`);
  }
  return problems;
}

// ---------------------------------------------------------------------------

function report(what, problems) {
  const unique = [...new Set(problems)];
  check(unique.length === 0, `${what}${unique.length ? ':\n       ' + unique.slice(0, 12).join('\n       ') +
        (unique.length > 12 ? `\n       ... and ${unique.length - 12} more` : '') : ''}`);
}

// Chromium with a fresh profile and no background traffic
const { context, close } = await launchChromium(work);
const page = context.pages()[0] || await context.newPage();

try {
  for (const width of kWidths) {
    await page.setViewportSize({ width, height: 1000 });
    for (const [name, dir] of [['paper', paper], ['tip', tip], ['own crane', own], ['stability', stability]]) {
      await page.goto(pathToFileURL(join(dir, 'report.html')).href, { waitUntil: 'load' });
      await page.waitForTimeout(200);
      report(`${name} report at ${width} px: no text clipped`, await page.evaluate(clippedText));
      // the crane at five instants of the run
      const max = Number(await page.getAttribute('#slider', 'max'));
      const problems = [];
      for (const share of [0, 0.25, 0.5, 0.75, 1]) {
        await page.evaluate((v) => {
          const s = document.getElementById('slider');
          s.value = String(v);
          s.dispatchEvent(new Event('input', { bubbles: true }));
        }, Math.round(share * max));
        const t = await page.textContent('#time');
        problems.push(...(await page.evaluate(canvasProblems, [kSlack, kFill])).map((p) => `${t}: ${p}`));
      }
      report(`${name} report at ${width} px: the crane's labels inside the canvas, apart, the drawing filling it`,
             problems);
    }
    await page.goto(pathToFileURL(join(study, 'study.html')).href, { waitUntil: 'load' });
    await page.waitForTimeout(100);
    report(`study.html at ${width} px: no text clipped`, await page.evaluate(clippedText));
    report(`study.html at ${width} px: the figure's labels inside it and apart`,
           await page.evaluate(svgTextProblems, kSlack));
    report(`study.html at ${width} px: the figure readable (ticks, legend, markers, viewport)`,
           await page.evaluate(figureProblems, [kSlack, kTickGap, kFrameGap]));
    if (width >= kOneLineWidth)
      report(`study.html at ${width} px: every number cell on one line`, await page.evaluate(wrappedCells));
    for (const stem of kCharts) {
      await page.goto(pathToFileURL(join(charts, stem + '.html')).href, { waitUntil: 'load' });
      await page.waitForTimeout(100);
      report(`${stem}.html at ${width} px: no text clipped`, await page.evaluate(clippedText));
    }
    const font = await page.evaluate(() => getComputedStyle(document.body).fontFamily);
    check(/^"?DejaVu Sans/.test(font),
          `study.html at ${width} px has the report's font (${font})`);
  }

  // every figure of the reports and every chart, opened on its own at its own size
  const figures = [];
  for (const [name, dir] of [['paper', paper], ['tip', tip], ['own crane', own], ['stability', stability]]) {
    const figs = readdirSync(join(dir, 'figures')).filter((f) => f.endsWith('.svg')).sort();
    check(figs.length >= 8, `${name}: ${figs.length} SVG figures`);
    for (const f of figs) figures.push([`${name} figures/${f}`, join(dir, 'figures', f)]);
  }
  for (const stem of kCharts) figures.push([`chart ${stem}.svg`, join(charts, stem + '.svg')]);
  for (const [what, file] of figures) {
    await page.goto(pathToFileURL(file).href, { waitUntil: 'load' });
    report(`${what}: its labels inside it and apart`, await page.evaluate(svgTextProblems, kSlack));
    report(`${what}: readable (ticks, legend, markers, viewport)`,
           await page.evaluate(figureProblems, [kSlack, kTickGap, kFrameGap]));
  }
  // the vehicle's top view: the support polygon and the path of the machine's centre of
  // gravity drawn inside the plot's frame, the legend's texts outside it
  await page.goto(pathToFileURL(join(stability, 'figures', 'vehicle_top.svg')).href, { waitUntil: 'load' });
  report('stability figures/vehicle_top.svg: the polygon and the centre of gravity drawn, apart from the legend',
         await page.evaluate(topViewProblems, kSlack));
} catch (err) {
  check(false, `the test ran through: ${err && err.stack || err}`);
} finally {
  await close();
}

if (failures.length) {
  console.error(`${failures.length} layout check(s) failed`);
  process.exit(1);
}
console.log('all layout checks passed');
