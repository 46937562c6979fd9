// The viewer page in a real browser: headless Chromium (Debian's, driven by
// playwright-core) opens the page, loads a .csrbf file made from a shared
// model through the file input, waits for the mesh, takes a screenshot
// (kept: CSRBF_TEST_ARTIFACTS, default <wasm build>/test-artifacts), and
// checks that the model is drawn and shaded in the middle of the view, that
// the triangle count shown is the native library's, that the points toggle
// draws the points, and that a damaged file dropped on the view shows the
// decoder's error.
//
// WebGL2 without a GPU: Chromium's SwiftShader, asked for explicitly
// (--use-angle=swiftshader --enable-unsafe-swiftshader); the renderer string
// is printed. Skips, saying why, when Chromium (CSRBF_CHROMIUM, default
// /usr/bin/chromium) or the shared models are missing.
'use strict';
const assert = require('node:assert/strict');
const fs = require('fs');
const path = require('path');
const test = require('node:test');
const zlib = require('zlib');
const { webDir, run, tempDir } = require('./common');
const { serve } = require('./serve');

const chromiumPath = process.env.CSRBF_CHROMIUM || '/usr/bin/chromium';
const model = path.join(process.env.CSRBF_SHARED_DATA_DIR || '', 'bunny.ply');
const artifacts = path.resolve(process.env.CSRBF_TEST_ARTIFACTS ||
                               path.join(webDir, '..', 'test-artifacts'));
const kResolution = '96';
const kBackground = [30, 36, 48];  // web/index.html's #1e2430
const kPointTint = [89, 217, 255];  // web/viewer.js's points colour

// PNG (8-bit RGB or RGBA, not interlaced, as Chromium writes) -> RGBA pixels.
function decodePng(png) {
  assert.equal(png.readUInt32BE(0), 0x89504e47, 'not a PNG');
  let at = 8, width = 0, height = 0, channels = 0;
  const idat = [];
  while (at < png.length) {
    const len = png.readUInt32BE(at), type = png.toString('latin1', at + 4, at + 8);
    const body = png.subarray(at + 8, at + 8 + len);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      assert.equal(body[8], 8, 'bit depth');
      channels = { 2: 3, 6: 4 }[body[9]];
      assert.ok(channels && body[12] === 0, 'colour type or interlace');
    } else if (type === 'IDAT') {
      idat.push(body);
    }
    at += 12 + len;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels, out = Buffer.alloc(width * height * 4);
  let prev = Buffer.alloc(stride);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (stride + 1)];
    const line = Buffer.from(raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1)));
    for (let i = 0; i < stride; ++i) {
      const a = i >= channels ? line[i - channels] : 0, b = prev[i];
      const c = i >= channels ? prev[i - channels] : 0;
      const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
      const predictor = [0, a, b, (a + b) >> 1, pa <= pb && pa <= pc ? a : pb <= pc ? b : c][filter];
      line[i] = (line[i] + predictor) & 255;
    }
    for (let x = 0; x < width; ++x) {
      for (let k = 0; k < 3; ++k) out[(y * width + x) * 4 + k] = line[x * channels + k];
      out[(y * width + x) * 4 + 3] = channels === 4 ? line[x * channels + 3] : 255;
    }
    prev = line;
  }
  return { width, height, data: out };
}

// Figures of the pixels inside `box` (CSS pixels = screenshot pixels here).
function measure(image, box, isModel) {
  let count = 0, sum = 0, sum2 = 0;
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  for (let y = Math.ceil(box.y); y < Math.floor(box.y + box.height); ++y)
    for (let x = Math.ceil(box.x); x < Math.floor(box.x + box.width); ++x) {
      const i = (y * image.width + x) * 4;
      const rgb = [image.data[i], image.data[i + 1], image.data[i + 2]];
      if (!isModel(rgb)) continue;
      ++count;
      const lum = 0.3 * rgb[0] + 0.59 * rgb[1] + 0.11 * rgb[2];
      sum += lum;
      sum2 += lum * lum;
      x0 = Math.min(x0, x); x1 = Math.max(x1, x);
      y0 = Math.min(y0, y); y1 = Math.max(y1, y);
    }
  const mean = sum / Math.max(count, 1);
  return { count, fraction: count / (box.width * box.height), x0, y0, x1, y1,
           lumStd: Math.sqrt(Math.max(0, sum2 / Math.max(count, 1) - mean * mean)) };
}

const near = (a, b, tolerance) => a.every((v, k) => Math.abs(v - b[k]) <= tolerance);
const skip = !fs.existsSync(chromiumPath) ? `no Chromium at ${chromiumPath}`
           : !fs.existsSync(model) ? `no shared model at ${model} (CSRBF_SHARED_DATA_DIR)`
           : false;
if (skip) console.log(`# SKIP browser test: ${skip}`);

test('the viewer decodes, meshes and draws a shared model in headless Chromium', { skip }, async () => {
  const { chromium } = require('playwright-core');
  const dir = tempDir();
  const file = path.join(dir, 'bunny-5k.csrbf');
  const enc = run('csrbf-enc', [model, '--points', '5000', '-o', file, '-q']);
  assert.equal(enc.status, 0, enc.stderr);
  const ply = path.join(dir, 'mesh.ply');
  const dec = run('csrbf-dec', [file, '--mesh', ply, '--resolution', kResolution, '-f']);
  assert.equal(dec.status, 0, dec.stderr);
  const nativeTriangles =
      Number(/element face (\d+)/.exec(fs.readFileSync(ply).subarray(0, 1024).toString('latin1'))[1]);

  const site = await serve(webDir);
  const browser = await chromium.launch({
    executablePath: chromiumPath,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync',
           '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  try {
    const page = await browser.newPage({ viewport: { width: 1100, height: 760 } });
    const problems = [];
    page.on('pageerror', (e) => problems.push(e.message));
    page.on('requestfailed', (r) => problems.push('request failed: ' + r.url()));
    page.on('request', (r) => { if (!r.url().startsWith(site.url)) problems.push('outside request: ' + r.url()); });
    await page.goto(site.url);
    const renderer = await page.evaluate(() => {
      const gl = document.createElement('canvas').getContext('webgl2');
      if (!gl) return null;
      const debug = gl.getExtension('WEBGL_debug_renderer_info');
      return gl.getParameter(debug ? debug.UNMASKED_RENDERER_WEBGL : gl.RENDERER);
    });
    console.log(`# WebGL2: ${renderer}`);
    assert.ok(renderer, 'no WebGL2 in this Chromium');

    await page.selectOption('#resolution', kResolution);
    await page.setInputFiles('#file', file);
    await page.waitForFunction(() => ['ready', 'error'].includes(document.body.dataset.state),
                               null, { timeout: 300000 });
    assert.equal(await page.textContent('#error'), '');
    assert.equal(await page.evaluate(() => document.body.dataset.state), 'ready');
    const shown = Number(await page.textContent('#triangles'));
    assert.equal(shown, nativeTriangles, 'triangle count shown against csrbf-dec --mesh');
    const info = await page.textContent('#info');
    assert.match(info, /points5,000/);
    assert.match(await page.textContent('#timings'), /decode \(worker\)[0-9.]+/);

    fs.mkdirSync(artifacts, { recursive: true });
    const shot = path.join(artifacts, 'viewer-bunny-5k.png');
    await page.screenshot({ path: shot });
    console.log(`# screenshot: ${shot}`);
    const image = decodePng(fs.readFileSync(shot));
    const box = await page.locator('#canvas').boundingBox();
    const drawn = measure(image, box, (rgb) => !near(rgb, kBackground, 6));
    console.log(`# model covers ${(100 * drawn.fraction).toFixed(1)}% of the view, ` +
                `luminance spread ${drawn.lumStd.toFixed(1)}`);
    // Framed by the camera: a large part of the view, centred, inside it with a margin.
    assert.ok(drawn.fraction > 0.12 && drawn.fraction < 0.8, `covers ${drawn.fraction}`);
    const cx = (drawn.x0 + drawn.x1) / 2 - box.x, cy = (drawn.y0 + drawn.y1) / 2 - box.y;
    assert.ok(Math.abs(cx / box.width - 0.5) < 0.15 && Math.abs(cy / box.height - 0.5) < 0.15,
              `model centred at (${cx}, ${cy}) in ${box.width} x ${box.height}`);
    assert.ok(drawn.x0 > box.x + 5 && drawn.x1 < box.x + box.width - 5 &&
              drawn.y0 > box.y + 5 && drawn.y1 < box.y + box.height - 5, 'model clipped by the view');
    assert.ok(drawn.lumStd > 15, 'the surface is not shaded');
    const outside = measure(image, { x: 0, y: 0, width: box.x, height: 40 }, (rgb) => near(rgb, kPointTint, 30));
    assert.equal(outside.count, 0);

    // The points toggle draws the decoded points in their colour.
    const tint = (rgb) => near(rgb, kPointTint, 30);
    assert.equal(measure(image, box, tint).count, 0);
    await page.check('#show-points');
    await page.waitForTimeout(300);
    const withPoints = path.join(artifacts, 'viewer-bunny-5k-points.png');
    await page.screenshot({ path: withPoints });
    const points = measure(decodePng(fs.readFileSync(withPoints)), box, tint);
    assert.ok(points.count > 500, `${points.count} point-coloured pixels`);

    // A damaged file dropped on the view: the decoder's error, shown.
    const bytes = fs.readFileSync(file).subarray(0, 1000).toString('base64');
    await page.evaluate((b64) => {
      const data = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
      const dt = new DataTransfer();
      dt.items.add(new File([data], 'cut.csrbf'));
      document.getElementById('view').dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true }));
    }, bytes);
    await page.waitForFunction(() => document.body.dataset.state === 'error', null, { timeout: 60000 });
    assert.match(await page.textContent('#error'), /^truncated: .* \[code 2\]$/);
    assert.deepEqual(problems, []);
  } finally {
    await browser.close();
    await site.close();
    fs.rmSync(dir, { recursive: true });
  }
});
