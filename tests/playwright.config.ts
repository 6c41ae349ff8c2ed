// Playwright in Debian's Chromium (Playwright cannot download browsers here) with the
// SwiftShader WebGPU flags of DESIGN.md. The tests run against the built site in dist/,
// served by a plain `python3 -m http.server`, which also proves dist/ works from any static host.
import { defineConfig } from '@playwright/test';
import { findChromium, webgpuChromiumArgs } from '../scripts/find-chromium.mjs';

const PORT = Number(process.env.PANTIN_TEST_PORT ?? 4317);

export default defineConfig({
  testDir: '.',
  testMatch: /.*\.spec\.ts$/,
  timeout: 120_000,
  expect: { timeout: 20_000 },
  fullyParallel: false,
  workers: 1,
  retries: 0,
  reporter: [['list']],
  outputDir: '../test-results',
  use: {
    baseURL: `http://127.0.0.1:${PORT}/`,
    viewport: { width: 1280, height: 800 },
    launchOptions: { executablePath: findChromium(), args: webgpuChromiumArgs() },
    trace: 'off',
    screenshot: 'only-on-failure',
  },
  webServer: {
    command: `python3 -m http.server ${PORT} --bind 127.0.0.1 --directory ${process.env.PANTIN_DIST ?? 'dist'}`,
    cwd: '..',
    url: `http://127.0.0.1:${PORT}/index.html`,
    reuseExistingServer: false,
    stdout: 'ignore',
    stderr: 'ignore', // http.server logs every request there
    timeout: 30_000,
  },
});
