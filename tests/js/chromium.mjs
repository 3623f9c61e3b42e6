// Headless Chromium for the browser-side checks (three_load.mjs, view_check.mjs): the Debian
// chromium package driven by npm playwright-core (tests/js/package-lock.json, scripts/js-deps).
// WebGL runs on SwiftShader, the CPU renderer, so no GPU or display is needed:
//   --use-angle=swiftshader --enable-unsafe-swiftshader  (Chromium 137+ refuses software WebGL
//   without the second flag), --no-sandbox (the tests may run as root, where the sandbox refuses).
// $SMD_CHROMIUM overrides the browser's path.
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));

export const chromiumFlags = ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
                              '--disable-gpu-sandbox', '--mute-audio'];

export function chromiumPath() {
  const candidates = [process.env.SMD_CHROMIUM, '/usr/bin/chromium', '/usr/bin/chromium-browser'];
  for (const candidate of candidates) if (candidate && fs.existsSync(candidate)) return candidate;
  return null;
}

// The three.js smd-view embeds (tools/smd-view/js/package-lock.json), so that both load glTF alike.
export const threeDir = path.resolve(here, '../../tools/smd-view/js/node_modules/three');
export const threeFiles = {
  three: path.join(threeDir, 'build/three.min.js'),
  gltfLoader: path.join(threeDir, 'examples/js/loaders/GLTFLoader.js'),
};

// Exits with `code` after printing why, for a missing browser or npm package.
export function missing(tool, what, code = 1) {
  console.error(`${tool}: ${what}`);
  process.exit(code);
}

export async function launch(tool) {
  let chromium;
  try {
    ({ chromium } = await import('playwright-core'));
  } catch (e) {
    missing(tool, 'npm package playwright-core is missing; run scripts/js-deps');
  }
  const executablePath = chromiumPath();
  if (!executablePath) missing(tool, 'chromium is missing (Debian package chromium; scripts/deps installs it)');
  return chromium.launch({ executablePath, args: chromiumFlags, headless: true });
}

// Collects what the page reports as errors: console.error lines and uncaught exceptions.
export function watch(page) {
  const report = { console_errors: [], console_warnings: [], page_errors: [], requests: [] };
  page.on('console', (message) => {
    if (message.type() === 'error') report.console_errors.push(message.text());
    else if (message.type() === 'warning') report.console_warnings.push(message.text());
  });
  page.on('pageerror', (error) => report.page_errors.push(String(error && error.stack ? error.stack : error)));
  page.on('request', (request) => {
    const url = request.url();
    if (!/^(data|blob|about|file):/.test(url)) report.requests.push(url);
  });
  return report;
}

// A blank page in `browser` with three.js, its GLTFLoader and page_glb.js (window.smdLoadGlb)
// loaded, watched for errors: { page, report }.
export async function threePage(browser) {
  const page = await browser.newPage();
  const report = watch(page);
  await page.setContent('<!DOCTYPE html><html><head><meta charset="utf-8"></head><body></body></html>');
  await page.addScriptTag({ path: threeFiles.three });
  await page.addScriptTag({ path: threeFiles.gltfLoader });
  await page.addScriptTag({ path: path.join(here, 'page_glb.js') });
  return { page, report };
}

// Runs `fn(arg)` in a fresh threePage and closes the browser: the function's result (an object;
// { error } when it threw) with the page's console_errors, console_warnings and page_errors.
export async function inThreePage(tool, fn, arg) {
  const browser = await launch(tool);
  let result;
  let report;
  try {
    const opened = await threePage(browser);
    report = opened.report;
    result = await opened.page.evaluate(fn, arg);
  } catch (e) {
    result = { error: String(e && e.message ? e.message : e) };
  } finally {
    await browser.close();
  }
  return {
    ...result,
    console_errors: report ? report.console_errors : [],
    console_warnings: report ? report.console_warnings : [],
    page_errors: report ? report.page_errors : [],
  };
}

// The bytes of the .glb a test page loads, once three.js is known to be installed; exits (through
// `missing`) naming what is absent.
export function readGlb(tool, file) {
  for (const f of Object.values(threeFiles))
    if (!fs.existsSync(f)) missing(tool, `${f} is missing; run scripts/js-deps`);
  try {
    return fs.readFileSync(file);
  } catch (e) {
    return missing(tool, `${file}: cannot read: ${e.message}`);
  }
}
