// Opens a page written by smd-view in headless Chromium (file:// URL), waits until it reports ready
// (window.smdViewReady: the glb loaded and a frame drawn), lets it play, saves a screenshot and
// checks the page: no console or page errors, no request leaving the page (it must be
// self-contained), and not blank — enough pixels of the 3D view differ from its background.
// Prints a JSON report on stdout: { page, screenshot, ready, error, stats (the page's
// window.smdView.stats), non_background_fraction, blank, console_errors, page_errors, requests }.
// Exits 1 when any check fails, 2 on usage errors.
//   node tests/js/view_check.mjs [--timeout SECONDS] [--play SECONDS] [--at SECONDS] PAGE.html OUT.png
// (--at: the screenshot shows the animation paused at that time instead of after playing)
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { pathToFileURL } from 'node:url';
import { launch, watch } from './chromium.mjs';

const usage = 'usage: node view_check.mjs [--timeout SECONDS] [--play SECONDS] [--at SECONDS] PAGE.html OUT.png';
const args = process.argv.slice(2);
let timeout = 120;
let play = 1.5;
let at = null;
const files = [];
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--timeout') timeout = Number(args[++i]);
  else if (args[i] === '--play') play = Number(args[++i]);
  else if (args[i] === '--at') at = Number(args[++i]);
  else if (args[i] === '--help' || args[i] === '-h') {
    console.log(usage);
    process.exit(0);
  } else files.push(args[i]);
}
if (files.length !== 2 || !(timeout > 0) || !(play >= 0)) {
  console.error(usage);
  process.exit(2);
}
const [pageFile, pngFile] = files;
if (!fs.existsSync(pageFile)) {
  console.error(`view_check.mjs: ${pageFile}: no such file`);
  process.exit(1);
}

const background = [0x1d, 0x21, 0x27]; // viewer.css / viewer.js
const minFraction = 0.02;

// The pixels of an 8-bit, non-interlaced greyscale / RGB / RGBA PNG (what Chromium writes).
function decodePng(buffer) {
  if (buffer.readUInt32BE(0) !== 0x89504e47) throw new Error('not a PNG');
  let at = 8;
  let width = 0, height = 0, depth = 0, type = 0, interlace = 0;
  const idat = [];
  while (at < buffer.length) {
    const length = buffer.readUInt32BE(at);
    const kind = buffer.toString('latin1', at + 4, at + 8);
    const body = buffer.subarray(at + 8, at + 8 + length);
    if (kind === 'IHDR') {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      depth = body[8];
      type = body[9];
      interlace = body[12];
    } else if (kind === 'IDAT') idat.push(body);
    else if (kind === 'IEND') break;
    at += 12 + length;
  }
  const channels = { 0: 1, 2: 3, 4: 2, 6: 4 }[type];
  if (depth !== 8 || !channels || interlace) throw new Error(`unsupported PNG (depth ${depth}, type ${type})`);
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const pixels = Buffer.alloc(stride * height);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const out = pixels.subarray(y * stride, (y + 1) * stride);
    const prev = y > 0 ? pixels.subarray((y - 1) * stride, y * stride) : Buffer.alloc(stride);
    for (let x = 0; x < stride; ++x) {
      const a = x >= channels ? out[x - channels] : 0;
      const b = prev[x];
      const c = x >= channels ? prev[x - channels] : 0;
      let v = line[x];
      if (filter === 1) v += a;
      else if (filter === 2) v += b;
      else if (filter === 3) v += (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      out[x] = v & 255;
    }
  }
  return { width, height, channels, pixels };
}

// Fraction of the pixels in the rectangle that differ from the background by more than 24 in a channel.
function nonBackground(image, rect) {
  const { width, channels, pixels } = image;
  let differ = 0, total = 0;
  for (let y = rect.y0; y < rect.y1; ++y)
    for (let x = rect.x0; x < rect.x1; ++x) {
      const i = (y * width + x) * channels;
      const rgb = channels >= 3 ? [pixels[i], pixels[i + 1], pixels[i + 2]] : [pixels[i], pixels[i], pixels[i]];
      ++total;
      if (rgb.some((v, k) => Math.abs(v - background[k]) > 24)) ++differ;
    }
  return total ? differ / total : 0;
}

const browser = await launch('view_check.mjs');
const report = { page: path.resolve(pageFile), screenshot: path.resolve(pngFile), ready: false, error: null };
let watched;
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  watched = watch(page);
  await page.goto(pathToFileURL(path.resolve(pageFile)).href, { timeout: timeout * 1000 });
  try {
    await page.waitForFunction(() => window.smdViewReady === true || window.smdViewError, null,
                               { timeout: timeout * 1000 });
  } catch (e) {
    report.error = `not ready after ${timeout} s`;
  }
  report.error = (await page.evaluate(() => window.smdViewError || null)) || report.error;
  report.ready = await page.evaluate(() => window.smdViewReady === true);
  if (report.ready && at !== null) {
    await page.evaluate((t) => window.smdView.seek(t), at);
    await page.waitForTimeout(500);
  } else if (report.ready) await page.waitForTimeout(play * 1000);
  report.stats = await page.evaluate(() => (window.smdView ? window.smdView.stats : null));
  // The 3D view is what lies above the timeline panel.
  const panelTop = await page.evaluate(() => {
    const panel = document.getElementById('panel');
    return panel ? Math.floor(panel.getBoundingClientRect().top) : window.innerHeight;
  });
  const png = await page.screenshot();
  fs.writeFileSync(pngFile, png);
  const image = decodePng(png);
  const ratio = image.width / 1280;
  report.non_background_fraction = Number(
    nonBackground(image, { x0: 0, y0: 0, x1: image.width, y1: Math.min(image.height, Math.floor(panelTop * ratio)) }).toFixed(4));
  report.blank = report.non_background_fraction < minFraction;
} catch (e) {
  report.error = report.error || String(e && e.message ? e.message : e);
} finally {
  await browser.close();
}
Object.assign(report, watched || { console_errors: [], console_warnings: [], page_errors: [], requests: [] });
console.log(JSON.stringify(report, null, 2));
const ok = report.ready && !report.error && report.blank === false && report.console_errors.length === 0 &&
           report.page_errors.length === 0 && report.requests.length === 0;
process.exit(ok ? 0 : 1);
