// view3d_test.mjs - opens the report of the slewing crane's shipped scenario
// (scenarios/paper2020_slewing.toml, `jibsim run --report`) in headless Chromium and
// checks its 3-D view against the run's own trajectory.csv:
//
// - the page has no console errors; the readout shows the slew angle;
// - in the top view the cargo and the boom tip stand where the CSV puts them: the
//   cargo at (cargo_world_x, cargo_world_y), the tip at (r0 + tip_x)(cos phi, sin phi),
//   measured from the slewing axis's foot on the screen at the view's scale, at five
//   instants of the run (kTol px);
// - seen across the boom plane (elevation 0, azimuth phi - 90 degrees) the tip stands
//   at (r0 + tip_x, tip_y) from the axis, as in the side view;
// - a drag with the mouse turns the view (its azimuth and elevation change) and no
//   point or text of the drawing leaves the SVG's viewBox in any of the views.
//
// usage: node view3d_test.mjs JIBSIM_BINARY WORK_DIR
// exit code 0 when every check passes; each failed check is printed.
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join, resolve, dirname } from 'node:path';
import { pathToFileURL, fileURLToPath } from 'node:url';
import { checks, freshDirectory, launchChromium, requireChromium } from './checks.mjs';

const [binary, workArg] = process.argv.slice(2);
if (!binary || !workArg) {
  console.error('usage: node view3d_test.mjs JIBSIM_BINARY WORK_DIR');
  process.exit(2);
}
const work = resolve(workArg);
const repo = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
const kTol = 0.5;  // the projection against the CSV's values [CSS px of the viewBox]

const { check, failures } = checks();

freshDirectory(work);
const out = join(work, 'slewing');
const r = spawnSync(binary, ['run', join(repo, 'scenarios', 'paper2020_slewing.toml'), '-o', out, '--report'],
                    { encoding: 'utf8' });
check(r.status === 0, `jibsim run paper2020_slewing.toml --report exits 0 (got ${r.status}: ${(r.stderr || '').trim().slice(-300)})`);
if (r.status !== 0) process.exit(1);
requireChromium();

// the CSV: columns by name (the header's cells are name[unit])
const lines = readFileSync(join(out, 'trajectory.csv'), 'utf8').trim().split('\n');
const names = lines[0].split(',').map((c) => c.slice(0, c.indexOf('[')));
const csv = {};
names.forEach((name) => { csv[name] = []; });
for (const line of lines.slice(1)) line.split(',').forEach((v, i) => csv[names[i]].push(Number(v)));
const summary = JSON.parse(readFileSync(join(out, 'summary.json'), 'utf8'));
const r0 = summary.scenario.slewing.offset;
const rowAt = (t) => {
  let best = 0;
  for (let i = 0; i < csv.time.length; i++) if (Math.abs(csv.time[i] - t) < Math.abs(csv.time[best] - t)) best = i;
  return best;
};

const { context, close } = await launchChromium(work);
const page = context.pages()[0] || await context.newPage();
const errors = [];
page.on('console', (msg) => { if (msg.type() === 'error') errors.push(msg.text()); });
page.on('pageerror', (err) => errors.push(String(err)));

try {
  await page.goto(pathToFileURL(join(out, 'report.html')).href, { waitUntil: 'load' });
  await page.waitForTimeout(300);
  check(await page.locator('#crane3d').count() === 1, 'the report has the 3-D view');
  check(/φ slew/.test(await page.textContent('#readout')), 'the readout shows the slew angle');

  const nFrames = await page.evaluate(() => Number(document.getElementById('slider').max) + 1);
  const instants = [0, 0.25, 0.5, 0.75, 1].map((f) => Math.round(f * (nFrames - 1)));
  // the drawing at frame k: its layout and the frame's time
  const at = (k) => page.evaluate((k) => {
    const s = document.getElementById('slider');
    s.value = String(k);
    s.dispatchEvent(new Event('input'));
    const data = JSON.parse(document.getElementById('jibsim-data').textContent);
    return { layout: document.getElementById('crane3d').layout, t: data.frames.time[k] };
  }, k);
  const inside = (layout) => {
    const pts = Object.values(layout.points).concat(layout.texts.map((x) => [x.x, x.y]));
    return pts.every(([x, y]) => x >= 0 && x <= 640 && y >= 0 && y <= 480);
  };

  // the top view: x right, y up, at the view's scale from the axis's foot
  await page.click('#view-top');
  for (const k of instants) {
    const { layout, t } = await at(k);
    const i = rowAt(t);
    const [fx, fy] = layout.points.foot, s = layout.scale;
    const [cx, cy] = layout.points.cargo, [tx, ty] = layout.points.tip;
    const ec = Math.hypot(cx - (fx + s * csv.cargo_world_x[i]), cy - (fy - s * csv.cargo_world_y[i]));
    const R = r0 + csv.tip_x[i], phi = csv.phi[i];
    const et = Math.hypot(tx - (fx + s * R * Math.cos(phi)), ty - (fy - s * R * Math.sin(phi)));
    check(ec < kTol && et < kTol, `top view at t = ${t} s: cargo ${ec.toFixed(3)} px, tip ${et.toFixed(3)} px from the CSV's positions`);
    check(inside(layout), `top view at t = ${t} s: every point and text inside the SVG`);
  }

  // across the boom plane at the last frame: the tip at (r0 + tip_x, tip_y) from O's height on the axis
  {
    const k = nFrames - 1;
    await at(k);
    const t = (await at(k)).t, i = rowAt(t);
    await page.evaluate((phi) => document.getElementById('crane3d').setView(phi - Math.PI / 2, 0), csv.phi[i]);
    const layout = await page.evaluate(() => document.getElementById('crane3d').layout);
    const [ox, oy] = layout.points.top, s = layout.scale;  // the axis at 0.18 m above O's height
    const [tx, ty] = layout.points.tip;
    const e = Math.hypot(tx - (ox + s * (r0 + csv.tip_x[i])), ty - (oy - s * (csv.tip_y[i] - 0.18)));
    check(e < kTol, `across the boom plane at t = ${t} s: the tip ${e.toFixed(3)} px from (r0 + tip_x, tip_y)`);
    check(inside(layout), 'across the boom plane: every point and text inside the SVG');
  }

  // a drag turns the view, and the turned drawing stays inside the SVG
  await page.click('#view-turned');
  const before = await page.evaluate(() => document.getElementById('crane3d').layout);
  const box = await page.locator('#crane3d').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 120, box.y + box.height / 2 + 60, { steps: 6 });
  await page.mouse.up();
  const after = await page.evaluate(() => document.getElementById('crane3d').layout);
  check(after.azimuth !== before.azimuth && after.elevation !== before.elevation,
        `a drag turns the view (azimuth ${before.azimuth.toFixed(3)} -> ${after.azimuth.toFixed(3)}, ` +
        `elevation ${before.elevation.toFixed(3)} -> ${after.elevation.toFixed(3)})`);
  for (const k of instants) {
    const { layout, t } = await at(k);
    check(inside(layout), `turned view at t = ${t} s: every point and text inside the SVG`);
  }
  check(errors.length === 0, `no console errors (${errors.join('; ')})`);
} finally {
  await close();
}

if (failures.length) {
  console.log(`${failures.length} check(s) failed`);
  process.exit(1);
}
console.log('all checks passed');
