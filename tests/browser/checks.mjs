// checks.mjs - what the browser tests share: a list of named checks printed as they
// pass or fail, and a fresh working directory.
import { mkdirSync, rmSync } from 'node:fs';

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
