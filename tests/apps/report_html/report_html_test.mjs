// report.html of finished runs in headless Chromium (issue 7). Environment (set by CMake):
// HEXWEB_RUNS (folders fig06/ and web13k/ of report_html_run), HEXWEB_RENDER (bin/hexweb-render),
// HEXWEB_SHOTS (where screenshots go), HEXWEB_NPM_MODULES, optionally HEXWEB_CHROMIUM.
// Functional checks only: how fast a page loads is the benchmark `bench-report-load`
// (apps/bench/report_load.cmake), reported there and never asserted here.
// Without Chromium or playwright-core the test exits 77, which ctest reports as skipped
// (SKIP_RETURN_CODE in CMakeLists.txt), after printing what is missing.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const { launch, openReport, loadPlaywright } = await import(
  path.join(here, '..', '..', '..', 'io', 'viewer', 'render_still.mjs'));
{
  // The tools this test needs, as render_still.mjs looks for them.
  const missing = [];
  const chromium = process.env.HEXWEB_CHROMIUM || '/usr/bin/chromium';
  if (!fs.existsSync(chromium))
    missing.push(`Chromium (${chromium}; apt-get install chromium, scripts/install-deps.sh)`);
  try { loadPlaywright(); } catch (e) { missing.push(e.message); }
  if (missing.length) {
    console.log(`SKIPPED report_html_test.mjs: ${missing.join('; ')}`);
    process.exit(process.env.HEXWEB_REQUIRE_TEST_TOOLS ? 1 : 77);  // CI: a missing tool fails
  }
}
const runs = process.env.HEXWEB_RUNS;
const shots = process.env.HEXWEB_SHOTS || path.join(runs, 'shots');
const fig06 = path.join(runs, 'fig06', 'report.html');
const web13k = path.join(runs, 'web13k', 'report.html');
fs.mkdirSync(shots, { recursive: true });

// ---- a PNG decoder (8-bit RGB/RGBA, as Chromium writes them), to check pixels
function decodePng(buf) {
  assert.equal(buf.toString('latin1', 1, 4), 'PNG');
  let off = 8, w = 0, h = 0, type = 0;
  const idat = [];
  while (off < buf.length) {
    const len = buf.readUInt32BE(off), kind = buf.toString('latin1', off + 4, off + 8);
    const data = buf.subarray(off + 8, off + 8 + len);
    if (kind === 'IHDR') {
      w = data.readUInt32BE(0); h = data.readUInt32BE(4); type = data[9];
      assert.equal(data[8], 8, 'bit depth 8');
    } else if (kind === 'IDAT') idat.push(data);
    off += 12 + len;
  }
  const bpp = type === 6 ? 4 : type === 2 ? 3 : assert.fail(`PNG color type ${type}`);
  const raw = zlib.inflateSync(Buffer.concat(idat)), stride = w * bpp;
  const out = Buffer.alloc(w * h * 3);
  let prev = Buffer.alloc(stride);
  for (let y = 0; y < h; ++y) {
    const f = raw[y * (stride + 1)], line = Buffer.from(raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1)));
    for (let x = 0; x < stride; ++x) {
      const a = x >= bpp ? line[x - bpp] : 0, b = prev[x], c = x >= bpp ? prev[x - bpp] : 0;
      const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
      const pred = f === 0 ? 0 : f === 1 ? a : f === 2 ? b : f === 3 ? (a + b) >> 1
        : pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      line[x] = (line[x] + pred) & 255;
    }
    for (let x = 0; x < w; ++x) line.copy(out, 3 * (y * w + x), x * bpp, x * bpp + 3);
    prev = line;
  }
  return { w, h, rgb: out };
}
const rgbOf = (hex) => [1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16));
// Pixels within `tol` (max channel difference) of `color`.
function countNear(img, color, tol = 24) {
  let n = 0;
  for (let k = 0; k < img.w * img.h; ++k)
    if (Math.abs(img.rgb[3 * k] - color[0]) <= tol && Math.abs(img.rgb[3 * k + 1] - color[1]) <= tol &&
        Math.abs(img.rgb[3 * k + 2] - color[2]) <= tol) ++n;
  return n;
}
const background = [0xf4, 0xf4, 0xf2];
function nonBackground(img) { return img.w * img.h - countNear(img, background, 6); }

let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser?.close(); });

test('fig06 report loads without console errors and shows the web in its family colors', async () => {
  const { page, errors } = await openReport(browser, fig06, 'color=family');
  const scene = await page.evaluate(() => window.hexwebScene);
  assert.deepEqual(errors, []);
  assert.equal(scene.mode, 'family');
  const file = path.join(shots, 'fig06-family.png');
  await page.screenshot({ path: file });
  const img = decodePng(fs.readFileSync(file));
  // The legend has one entry per family, L1 L2 L3, in the page's three distinct family colors,
  // and each color is on screen and is the color of every member of its family.
  const data = await page.evaluate(() => JSON.parse(document.getElementById('hexweb-data').textContent));
  const hex = (c) => '#' + c.map((x) => Math.round(x * 255).toString(16).padStart(2, '0')).join('');
  assert.equal(data.familyColors.length, 3);
  assert.deepEqual(scene.legend.colors, data.familyColors.map(hex));
  assert.equal(new Set(scene.legend.colors).size, 3, `distinct family colors ${scene.legend.colors}`);
  const entries = await page.$$eval('#legend div', (ds) => ds.map((d) =>
    ({ text: d.textContent.trim(), swatch: d.querySelector('.swatch')?.style.background })));
  assert.deepEqual(entries.map((e) => e.text), ['L1', 'L2', 'L3']);
  for (const [r, e] of entries.entries())
    assert.deepEqual(rgbOf(scene.legend.colors[r]), e.swatch.match(/\d+/g).map(Number), `L${r + 1} swatch`);
  for (const r of [1, 2, 3]) {
    const members = scene.polylines.filter((p) => p.family === r);
    assert.ok(members.length > 0, `L${r} has members`);
    for (const p of members) assert.equal(p.color, scene.legend.colors[r - 1], `L${r}(${p.index}) color`);
  }
  for (const [r, color] of scene.legend.colors.entries()) {
    const n = countNear(img, rgbOf(color), 30);
    assert.ok(n > 0.002 * img.w * img.h, `L${r + 1} (${color}) covers ${n} pixels`);
  }
  assert.ok(nonBackground(img) > 0.05 * img.w * img.h, 'the web and surface fill the view');

  // Toggling L1 off removes its color from the picture.
  await page.uncheck('#families input[data-family="1"]');
  await page.screenshot({ path: path.join(shots, 'fig06-no-L1.png') });
  const img2 = decodePng(fs.readFileSync(path.join(shots, 'fig06-no-L1.png')));
  const l1 = rgbOf(scene.legend.colors[0]);
  assert.ok(countNear(img2, l1) < 0.1 * countNear(img, l1), 'L1 hidden');
  assert.deepEqual(errors, []);
  await page.close();
});

test('members are colored by their figures; the largest value gets the top legend color', async () => {
  const { page, errors } = await openReport(browser, fig06, '');
  const quality = JSON.parse(fs.readFileSync(path.join(runs, 'fig06', 'quality.json'), 'utf8'));
  const data = await page.evaluate(() => JSON.parse(document.getElementById('hexweb-data').textContent));
  const options = await page.$$eval('#colorBy option', (os) => os.map((o) => o.value));
  for (const key of ['planarity', 'fairness_iii', 'distance', 'kappa_g'])
    assert.ok(options.includes(key), `color by ${key} offered (${options})`);
  const hexOf = (t) => {
    const s = data.colormap, n = s.length - 1, x = Math.min(1, Math.max(0, t)) * n;
    const k = Math.min(Math.floor(x), n - 1), f = x - k;
    return '#' + [0, 1, 2].map((c) => Math.round((s[k][c] * (1 - f) + s[k + 1][c] * f) * 255)
      .toString(16).padStart(2, '0')).join('');
  };
  for (const key of options.filter((o) => o !== 'family')) {
    await page.selectOption('#colorBy', key);
    const scene = await page.evaluate(() => window.hexwebScene);
    assert.equal(scene.mode, key);
    const counted = scene.polylines.filter((p) => p.counted && p.visible && p.value != null);
    assert.ok(counted.length > 0, key);
    const max = Math.max(...counted.map((p) => p.value));
    assert.ok(Math.abs(scene.legend.max - max) <= 1e-12 * Math.max(1, max), `${key} legend max`);
    const top = counted.filter((p) => p.value === max);
    for (const p of top) assert.equal(p.color, scene.legend.top, `${key}: L${p.family}(${p.index}) is the max`);
    for (const p of counted) assert.equal(p.color, hexOf(max > 0 ? p.value / max : 0), `${key}: color of ${p.value}`);
    if (key === 'planarity') {
      // The page's per-polyline maxima are the run's Fig. 11 figures per family.
      for (const r of [1, 2, 3]) {
        const fam = counted.filter((p) => p.family === r);
        const want = quality.figures.planarity.per_family[`L${r}`].absolute;
        const got = Math.max(...fam.map((p) => p.value));
        assert.ok(Math.abs(got - want) <= 1e-6 * want, `planarity L${r}: page ${got}, quality.json ${want}`);
      }
      const file = path.join(shots, 'fig06-planarity.png');
      await page.screenshot({ path: file });
      const img = decodePng(fs.readFileSync(file));
      assert.ok(countNear(decodePng(fs.readFileSync(file)), rgbOf(scene.legend.top), 30) >= 10,
        'the top color is on screen');
      assert.ok(nonBackground(img) > 0.05 * img.w * img.h);
    }
  }
  // A click on a member selects it and shows its fitted plane (the Fig. 6 job fits planes).
  const box = await page.locator('#view canvas').boundingBox();
  let selected = null;
  for (let k = 0; k < 60 && !selected; ++k) {
    const x = box.x + box.width * (0.4 + 0.2 * ((k * 7) % 10) / 10);
    const y = box.y + box.height * (0.4 + 0.2 * Math.floor(k / 10) / 6);
    await page.mouse.click(x, y);
    selected = await page.evaluate(() => window.hexwebScene.selected);
  }
  assert.ok(selected, 'a click near the middle of the web selects a polyline');
  assert.equal(selected.fit, 'plane');
  assert.ok(selected.objects >= 3, 'highlight, fitted curve and plane patch');
  assert.match(await page.textContent('#selection'), /plane n=/);
  // Fitted planes as light curves over the web, and the quality table.
  await page.check('#showFits');
  const rows = await page.$$eval('#table tr', (tr) => tr.length);
  assert.ok(rows >= 4, `quality table rows: ${rows}`);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the Fig. 4 layer shows Z and its projections onto the planes, as quality.json has them', async () => {
  const quality = JSON.parse(fs.readFileSync(path.join(runs, 'fig06', 'quality.json'), 'utf8'));
  const t = quality.triviality;
  assert.ok(t, 'the Fig. 6 job has planes of three families');
  const { page, errors } = await openReport(browser, fig06, 'triviality=1');
  const scene = await page.evaluate(() => window.hexwebScene.triviality);
  assert.equal(scene.shown, true);
  assert.equal(scene.trivial, t.trivial);
  assert.equal(scene.finite, t.finite);
  assert.equal(scene.planes, t.planes);
  assert.equal(scene.segments, t.planes, 'one ray or segment per plane');
  assert.equal(scene.points, t.finite ? t.planes + 1 : 0, 'Z and its projections');
  const text = await page.textContent('#triviality');
  assert.match(text, t.trivial ? /TRIVIAL/ : /not trivial/);
  if (t.trivial) assert.match(text, /trivial planar web/);
  const yellow = rgbOf(t.finite ? '#c9a400' : '#f2b705');
  const on = path.join(shots, 'fig06-triviality.png'), off = path.join(shots, 'fig06-no-triviality.png');
  await page.screenshot({ path: on });
  await page.uncheck('#showTriviality');
  assert.equal((await page.evaluate(() => window.hexwebScene.triviality)).segments, 0);
  await page.screenshot({ path: off });
  const withLayer = countNear(decodePng(fs.readFileSync(on)), yellow, 30);
  const without = countNear(decodePng(fs.readFileSync(off)), yellow, 30);
  assert.ok(withLayer > without + 200, `layer pixels: ${withLayer} with, ${without} without`);
  assert.deepEqual(errors, []);
  await page.close();
});

// Functional only: the 13k-vertex page finishes loading (window.hexwebScene.ready) without
// console errors and shows every vertex of the run. Its load time is the benchmark
// `cmake --build build --target bench-report-load` (median of repeated loads, not asserted).
test('a 13k-vertex report loads without errors and shows the whole web', async () => {
  const web = JSON.parse(fs.readFileSync(path.join(runs, 'web13k', 'web.json'), 'utf8'));
  const vertices = web.vertices.length;
  assert.ok(vertices >= 13000, `web.json has ${vertices} vertices`);
  const { page, errors } = await openReport(browser, web13k, '');
  const scene = await page.evaluate(() => window.hexwebScene);
  assert.deepEqual(errors, []);
  assert.equal(scene.vertices, vertices);
  await page.close();
});

test('hexweb-render writes PNG stills of the fixed views in the page colors', () => {
  const prefix = path.join(shots, 'still');
  const out = execFileSync(process.env.HEXWEB_RENDER, [fig06, prefix, '--views', 'top,front,iso',
    '--color', 'planarity', '--size', '640x480'], { encoding: 'utf8' });
  const data = JSON.parse(/id="hexweb-data">(.*?)<\/script>/s.exec(fs.readFileSync(fig06, 'utf8'))[1]);
  const top = data.colormap.at(-1).map((c) => Math.round(c * 255));
  for (const view of ['top', 'front', 'iso']) {
    const file = `${prefix}-${view}.png`;
    assert.ok(out.includes(file));
    const img = decodePng(fs.readFileSync(file));
    assert.equal(img.w, 640);
    assert.ok(nonBackground(img) > 0.03 * img.w * img.h, `${view}: web visible`);
    assert.ok(countNear(img, top, 30) > 0, `${view}: top legend color present`);
  }
  // Bad input is exit code 2 with a message naming the option.
  assert.throws(() => execFileSync(process.env.HEXWEB_RENDER, [fig06, prefix, '--views', 'side'],
    { stdio: 'pipe' }), (e) => e.status === 2 && /--views/.test(String(e.stderr)));
});
