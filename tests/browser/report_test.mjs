// report_test.mjs - opens a report.html made by `jibsim run --report` in headless
// Chromium (Debian's /usr/bin/chromium, driven by playwright-core) from disk and
// checks what a person would: no console errors and no network requests, the
// status and tables (loads and energy too) are there, every figure of the paper's
// model and the crane are drawn (not blank),
// moving the time slider redraws the crane and moves the figures' cursors, and
// Play advances the time.
//
// usage: node report_test.mjs JIBSIM_BINARY WORK_DIR [--screenshot PNG]
// exit code 0 when every check passes; each failed check is printed.
import { spawnSync } from 'node:child_process';
import { existsSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { decodePng, inkStats } from './png.mjs';
import { checks, freshDirectory, launchChromium, requireChromium } from './checks.mjs';

const [binary, workArg, ...rest] = process.argv.slice(2);
if (!binary || !workArg) {
  console.error('usage: node report_test.mjs JIBSIM_BINARY WORK_DIR [--screenshot PNG]');
  process.exit(2);
}
const shotArg = rest.indexOf('--screenshot');
const docShot = shotArg >= 0 ? resolve(rest[shotArg + 1]) : null;
const work = resolve(workArg);

const { check, failures } = checks();

// a fresh run of the paper's case with its report
freshDirectory(work);
const outDir = join(work, 'out');
const run = spawnSync(binary, ['run', '-o', outDir, '--report'], { encoding: 'utf8' });
check(run.status === 0, `jibsim run --report exits 0 (got ${run.status}: ${run.stderr.trim()})`);
const reportPath = join(outDir, 'report.html');
if (!existsSync(reportPath)) {
  console.error('no report.html; giving up');
  process.exit(1);
}
requireChromium();

// Chromium with a fresh profile and no background traffic
const { context, close } = await launchChromium(work);
const page = context.pages()[0] || await context.newPage();
const consoleErrors = [];
const requests = [];
page.on('console', (msg) => { if (msg.type() === 'error') consoleErrors.push(msg.text()); });
page.on('pageerror', (err) => consoleErrors.push(String(err)));
page.on('request', (req) => {
  const url = req.url();
  if (!url.startsWith('file:') && !url.startsWith('data:')) requests.push(url);
});

try {
  await page.goto(pathToFileURL(reportPath).href, { waitUntil: 'load' });
  await page.waitForTimeout(300);

  // the page's text parts
  check(/Completed/.test(await page.textContent('#status')), 'status says Completed');
  check(await page.locator('#paper-table tbody tr').count() >= 6, "the paper's table has its rows");
  check(await page.locator('#solver-table tr').count() >= 8, 'the solver statistics are shown');
  check(await page.locator('#readout tr').count() >= 10, 'the readout beside the crane is filled');
  check(await page.locator('#loads-cylinders tbody tr').count() === 3, 'the loads table has the three cylinders');
  check(await page.locator('#energy-table tbody tr').count() === 4, 'the energy table has the cylinders and the total');

  // every figure loaded and has ink
  const figures = page.locator('.fig .plot');
  const nFig = await figures.count();
  // Fig. 3-7, cargo path, outreach and energy; the chamber figures are for the compressible model
  check(nFig === 8, `eight figures (got ${nFig})`);
  for (let i = 0; i < nFig; i++) {
    const id = await figures.nth(i).evaluate((el) => el.parentElement.dataset.fig);
    const loaded = await figures.nth(i).locator('img').evaluate((img) => img.complete && img.naturalWidth > 0);
    const stats = inkStats(decodePng(await figures.nth(i).screenshot()));
    check(loaded && stats.ink > 0.02 && stats.ink < 0.6 && stats.colours > 8,
          `figure ${id} is drawn (ink ${(100 * stats.ink).toFixed(1)} %, ${stats.colours} colours)`);
  }

  // the crane is drawn
  const canvasStats = async () => inkStats(decodePng(await page.locator('#crane').screenshot()));
  const crane0 = await page.locator('#crane').screenshot();
  const s0 = inkStats(decodePng(crane0));
  check(s0.ink > 0.03 && s0.colours > 20, `the crane is drawn (ink ${(100 * s0.ink).toFixed(1)} %, ${s0.colours} colours)`);

  // the whole page as a person sees it
  const fullShot = join(work, 'report_full.png');
  await page.screenshot({ path: fullShot, fullPage: true });
  const sFull = inkStats(decodePng(await page.screenshot({ fullPage: true })));
  check(sFull.ink > 0.05, `the page is not blank (ink ${(100 * sFull.ink).toFixed(1)} %)`);

  // moving the slider redraws the crane and moves the cursors
  const cursorX = (id = 'fig3_angles') => page.evaluate((id) => document.querySelector(`.fig[data-fig="${id}"] svg.cursor line`).getAttribute('x1'), id);
  const time0 = await page.textContent('#time');
  const x0 = await cursorX();
  const e0 = await cursorX('energy');
  const slider = page.locator('#slider');
  await slider.focus();
  const max = Number(await slider.getAttribute('max'));
  await slider.evaluate((el, v) => { el.value = String(v); el.dispatchEvent(new Event('input', { bubbles: true })); },
                        Math.round(0.45 * max));
  await page.waitForTimeout(100);
  const time1 = await page.textContent('#time');
  const crane1 = await page.locator('#crane').screenshot();
  check(time1 !== time0, `the slider changes the time (${time0} -> ${time1})`);
  check(!crane1.equals(crane0) && (await canvasStats()).ink > 0.03, 'the crane drawing changed with the slider');
  const x1 = await cursorX();
  check(Number(x1) > Number(x0), `the cursor on Fig. 3 moved right (${x0} -> ${x1})`);
  const e1 = await cursorX('energy');
  check(Number(e1) > Number(e0), `the cursor on the energy figure moved right (${e0} -> ${e1})`);
  await slider.press('ArrowRight');
  check((await page.textContent('#time')) !== time1, 'the arrow key steps the slider');

  // the screenshot for the docs: the crane part way through the run
  if (docShot) await page.screenshot({ path: docShot });

  // Play advances the time, Pause stops it
  await page.selectOption('#speed', '2');
  await page.click('#play');
  await page.waitForTimeout(600);
  await page.click('#play');
  const time2 = await page.textContent('#time');
  check(time2 !== time1 && (await page.textContent('#play')) === 'Play', `Play advanced the time (${time1} -> ${time2}), Pause stopped it`);

  // clicking on a figure jumps to that time
  const plot7 = page.locator('.fig[data-fig="fig7_cargo_angle"] .plot');
  const box = await plot7.boundingBox();
  await plot7.click({ position: { x: box.width * 0.3, y: box.height * 0.5 } });
  check((await page.textContent('#time')) !== time2, 'a click on Fig. 7 moves the time');

  check(consoleErrors.length === 0, `no console errors${consoleErrors.length ? ': ' + consoleErrors.join(' | ') : ''}`);
  check(requests.length === 0, `no network requests${requests.length ? ': ' + requests.join(' ') : ''}`);
  console.log(`screenshot: ${fullShot}`);
} catch (err) {
  check(false, `the test ran through: ${err && err.stack || err}`);
} finally {
  await close();
}

writeFileSync(join(work, 'result.txt'), failures.length ? failures.join('\n') + '\n' : 'ok\n');
if (failures.length) {
  console.error(`${failures.length} check(s) failed`);
  process.exit(1);
}
console.log('all browser checks passed');
