#!/usr/bin/env node
// PNG heat maps of a report.html (issue 7): the page's own fixed views (?still=VIEW) rendered in
// headless Chromium (Debian's chromium, driven by playwright-core from
// scripts/install-viewer-deps.sh), so a still has exactly the page's color code and legend.
//
//   hexweb-render REPORT.html OUT_PREFIX (or node render_still.mjs ...) [--views top,front,iso] [--color KEY]
//        [--size 1200x900] [--fits] [--width PX]
// writes OUT_PREFIX-<view>.png for each view (OUT_PREFIX.png when OUT_PREFIX ends in .png and
// one view is asked). KEY: family, planarity, kappa_g, circularity, distance, fairness_ii,
// fairness_iii (default: the page's first figure). Exit 2 on bad arguments, 1 on failure.
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import fs from 'node:fs';

const here = path.dirname(fileURLToPath(import.meta.url));
// HEXWEB_NPM_MODULES, else node_modules beside this file (build tree, install prefix: see
// bin/hexweb-render), else the source tree's .deps/npm (scripts/install-viewer-deps.sh).
const modulesDir = process.env.HEXWEB_NPM_MODULES ||
  [path.join(here, 'node_modules'), path.join(here, '..', '..', '.deps', 'npm', 'node_modules')]
    .find((d) => fs.existsSync(path.join(d, 'playwright-core'))) ||
  path.join(here, 'node_modules');

export const usage = `usage: hexweb-render REPORT.html OUT_PREFIX [options]

PNG stills of a hexweb report.html (written by hexweb run, planar, deform) in headless Chromium:
the page's own fixed views, with its colour code and legend. Writes OUT_PREFIX-<view>.png per
view, or OUT_PREFIX itself when it ends in .png and one view is asked.

options:
  --views LIST   comma-separated views among top, front, iso (default iso)
  --color KEY    family, planarity, kappa_g, circularity, distance, fairness_ii, fairness_iii
                 (default: the page's first figure)
  --size WxH     image size in pixels (default 1200x900)
  --width PX     line width in pixels
  --fits         draw the fitted planes / circles
  -h, --help     this text

Needs node, Chromium (/usr/bin/chromium, or HEXWEB_CHROMIUM) and playwright-core
(HEXWEB_NPM_MODULES, else found beside the script). Exit 0 on success, 2 on bad arguments,
1 on failure.
`;

export const chromiumArgs = ['--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader',
  '--disable-quic', '--no-first-run', '--disable-background-networking',
  '--disable-component-update', '--disable-sync'];

export function loadPlaywright() {
  const require = createRequire(path.join(modulesDir, 'noop.js'));
  try {
    return require('playwright-core');
  } catch (e) {
    throw new Error(`playwright-core not found in ${modulesDir}: run bash scripts/install-viewer-deps.sh`);
  }
}

export async function launch() {
  const { chromium } = loadPlaywright();
  const executablePath = process.env.HEXWEB_CHROMIUM || '/usr/bin/chromium';
  if (!fs.existsSync(executablePath))
    throw new Error(`${executablePath} not found: apt-get install chromium (scripts/install-deps.sh)`);
  // A new empty profile each time (playwright's default).
  return chromium.launch({ executablePath, args: chromiumArgs });
}

// Opens report.html with query `q`, waits for window.hexwebScene.ready; returns the page and
// the console errors seen.
export async function openReport(browser, file, q, size) {
  const page = await browser.newPage({ viewport: size || { width: 1200, height: 900 } });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  const url = pathToFileURL(path.resolve(file)).href + (q ? '?' + q : '');
  const t0 = Date.now();
  await page.goto(url);
  await page.waitForFunction(() => window.hexwebScene && window.hexwebScene.ready, null,
    { timeout: 60000 });
  return { page, errors, ms: Date.now() - t0 };
}

async function main(argv) {
  const pos = [], opt = { views: 'iso', size: '1200x900' };
  for (let k = 0; k < argv.length; ++k) {
    const a = argv[k];
    if (a === '--help' || a === '-h') { process.stdout.write(usage); return 0; }
    if (a === '--fits') opt.fits = true;
    else if (a.startsWith('--')) {
      if (k + 1 >= argv.length) throw Object.assign(new Error(`${a}: missing value`), { code: 2 });
      opt[a.slice(2)] = argv[++k];
    } else pos.push(a);
  }
  if (pos.length !== 2) {
    console.error(usage);
    return 2;
  }
  const [file, out] = pos;
  if (!fs.existsSync(file)) { console.error(`${file}: no such file`); return 2; }
  const views = opt.views.split(',');
  for (const v of views)
    if (!['top', 'front', 'iso'].includes(v)) { console.error(`--views: unknown view '${v}'`); return 2; }
  const m = /^(\d+)x(\d+)$/.exec(opt.size);
  if (!m) { console.error(`--size: expected WxH, got '${opt.size}'`); return 2; }
  const browser = await launch();
  try {
    for (const view of views) {
      const q = new URLSearchParams({ still: view });
      if (opt.color) q.set('color', opt.color);
      if (opt.width) q.set('width', opt.width);
      if (opt.fits) q.set('fits', '1');
      const { page, errors } = await openReport(browser, file, q.toString(),
        { width: +m[1], height: +m[2] });
      if (errors.length) throw new Error(`${file}: ${errors.join('; ')}`);
      if (opt.color) {
        const mode = await page.evaluate(() => window.hexwebScene.mode);
        if (mode !== opt.color) throw Object.assign(new Error(`--color: '${opt.color}' is not shown by ${file} (has ${mode})`), { code: 2 });
      }
      const target = out.endsWith('.png') && views.length === 1 ? out : `${out.replace(/\.png$/, '')}-${view}.png`;
      await page.screenshot({ path: target });
      await page.close();
      console.log(target);
    }
  } finally {
    await browser.close();
  }
  return 0;
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  main(process.argv.slice(2)).then((c) => process.exit(c), (e) => {
    console.error(`hexweb-render: ${e.message}`);
    process.exit(e.code === 2 ? 2 : 1);
  });
}
