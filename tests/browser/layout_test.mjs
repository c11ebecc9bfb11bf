// layout_test.mjs - checks the layout of the pages jibsim writes, in headless
// Chromium (Debian's /usr/bin/chromium, driven by playwright-core), at the window
// widths of a small laptop, a desktop and a wide screen (900, 1400 and 1920 px):
//
// - report.html of the paper's case, of a boom-tip-control run and of a crane with
//   other dimensions, and study.html of the combination study;
// - no text is clipped: no element of the page is wider inside than its box
//   (scrollWidth > clientWidth), nothing reaches past the window, the page does not
//   scroll sideways; every text of an SVG (the study's inline figure, each of the
//   report's figures/*.svg opened on its own) lies inside its SVG; every text drawn
//   on the crane's canvas lies inside the canvas;
// - no labels overlap: the boxes of the texts of each SVG, and of the texts on the
//   crane's canvas (pin letters, grid labels, time, scale) at five instants of the
//   run; no pin letter covers a pin or a part of the crane;
// - the crane's drawing fills its canvas (at least kFill of its width and height);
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

const { check, failures } = checks();

// the outputs: the paper's case, a boom-tip-control run, a crane of one's own, the study
freshDirectory(work);
function jibsim(args, what) {
  const r = spawnSync(binary, args, { encoding: 'utf8' });
  check(r.status === 0, `${what} exits 0 (got ${r.status}: ${(r.stderr || '').trim().slice(-300)})`);
}
const paper = join(work, 'paper'), tip = join(work, 'tip'), own = join(work, 'own'), study = join(work, 'study');
jibsim(['run', '-o', paper, '--report'], 'jibsim run --report');
// a crane of one's own: a longer first section, a heavier cargo, a higher supply
jibsim(['run', '-o', own, '--set', 'crane.l1=5', '--set', 'crane.m4=1000', '--set', 'hydraulics.pn=25e6', '--report'],
       'jibsim run --set crane.l1=5 ... --report');
jibsim(['run', join(repo, 'scenarios', 'paper2020_tip_control.toml'), '-o', tip, '--report'],
       'jibsim run paper2020_tip_control.toml --report');
jibsim(['study', 'combinations', '-o', study], 'jibsim study combinations');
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
    for (let i = 0; i < texts.length; i++)
      for (let j = i + 1; j < texts.length; j++) {
        const a = texts[i].r, b = texts[j].r;
        const w = Math.min(a.right, b.right) - Math.max(a.left, b.left);
        const h = Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top);
        if (w > slack && h > slack) problems.push(`svg ${n}: "${texts[i].text}" and "${texts[j].text}" overlap`);
      }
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
    for (const [name, dir] of [['paper', paper], ['tip', tip], ['own crane', own]]) {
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
    const font = await page.evaluate(() => getComputedStyle(document.body).fontFamily);
    check(/^"?DejaVu Sans/.test(font),
          `study.html at ${width} px has the report's font (${font})`);
  }

  // every figure of both reports, opened on its own at its own size
  for (const [name, dir] of [['paper', paper], ['tip', tip]]) {
    const figs = readdirSync(join(dir, 'figures')).filter((f) => f.endsWith('.svg')).sort();
    check(figs.length >= 8, `${name}: ${figs.length} SVG figures`);
    for (const f of figs) {
      await page.goto(pathToFileURL(join(dir, 'figures', f)).href, { waitUntil: 'load' });
      report(`${name} figures/${f}: its labels inside it and apart`, await page.evaluate(svgTextProblems, kSlack));
    }
  }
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
