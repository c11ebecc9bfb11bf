// checks.mjs - what the browser tests share: a list of named checks printed as they
// pass or fail, a fresh working directory, and headless Chromium with a fresh profile.
import { existsSync, mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import { join } from 'node:path';
import { chromium } from 'playwright-core';

// Debian's Chromium, or the one CHROMIUM names
export const executablePath = process.env.CHROMIUM || '/usr/bin/chromium';

// check(ok, what) prints "ok" or "FAIL" and the check; failures lists the failed ones
export function checks() {
  const failures = [];
  const check = (ok, what) => {
    console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
    if (!ok) failures.push(what);
  };
  return { check, failures };
}

// an empty directory at `dir`, whatever was there
export function freshDirectory(dir) {
  rmSync(dir, { recursive: true, force: true });
  mkdirSync(dir, { recursive: true });
}

// exits 1 with the package to install when there is no Chromium
export function requireChromium() {
  if (!existsSync(executablePath)) {
    console.error(`no Chromium at ${executablePath} (apt-get install chromium)`);
    process.exit(1);
  }
}

// headless Chromium with a fresh profile under `work` and no background traffic;
// close() ends it and removes the profile
export async function launchChromium(work) {
  const profile = mkdtempSync(join(work, 'profile-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath,
    headless: true,
    viewport: { width: 1400, height: 1000 },
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  const close = async () => {
    await context.close();
    rmSync(profile, { recursive: true, force: true });
  };
  return { context, close };
}
