// Shared Playwright fixture: a page whose console errors, page errors and non-local requests
// are collected, plus helpers that drive demos only through window.pantin.
import { execFileSync } from 'node:child_process';
import { existsSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { test as base, expect, type Page } from '@playwright/test';

export interface Watch {
  consoleErrors: string[];
  pageErrors: string[];
  externalRequests: string[];
}

export const test = base.extend<{ watch: Watch }>({
  watch: async ({ page }, use) => {
    const w: Watch = { consoleErrors: [], pageErrors: [], externalRequests: [] };
    page.on('console', (m) => {
      if (m.type() === 'error') w.consoleErrors.push(m.text());
    });
    page.on('pageerror', (e) => w.pageErrors.push(e.stack ?? String(e))); // with the stack: a flaky failure says where
    page.on('request', (r) => {
      const u = new URL(r.url());
      if (!['127.0.0.1', 'localhost'].includes(u.hostname) && !['data:', 'blob:'].includes(u.protocol)) {
        w.externalRequests.push(r.url());
      }
    });
    await use(w);
  },
});
export { expect };

/** Load a URL and wait until the page (index or demo) is mounted. */
export async function load(page: Page, url: string): Promise<void> {
  await page.goto(url);
  await page.waitForFunction(() => typeof window.pantin !== 'undefined');
  await page.evaluate(() => window.pantin.ready());
}

/** Open a demo through the API, paused and reset, so steps are exactly the ones we ask for. */
export async function openPaused(page: Page, id: string, params: Record<string, unknown> = {}) {
  const r = await page.evaluate(
    async ([id, params]) => {
      const r = await window.pantin.open(id as string, params as Record<string, number>);
      window.pantin.pause();
      window.pantin.reset();
      return r;
    },
    [id, params] as const,
  );
  return r;
}

export function noErrors(w: Watch): void {
  expect(w.pageErrors, 'page errors').toEqual([]);
  expect(w.consoleErrors, 'console errors').toEqual([]);
}

const REPO = fileURLToPath(new URL('..', import.meta.url));

/** Runs the native CLI the browser is compared with (the newer of target/debug and
 * target/release) and parses the JSON it prints. */
export function pantinCli(args: string[]): Record<string, unknown> {
  const exes = ['debug', 'release'].map((p) => join(REPO, 'target', p, 'pantin')).filter(existsSync);
  if (!exes.length) throw new Error('native CLI target/debug/pantin is missing: run cargo build --bin pantin');
  const exe = exes.sort((a, b) => statSync(b).mtimeMs - statSync(a).mtimeMs)[0]!;
  return JSON.parse(execFileSync(exe, args, { encoding: 'utf8', maxBuffer: 64 << 20 }));
}
