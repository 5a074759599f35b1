// bench_report_load.mjs REPORT.html [LOADS]: opens REPORT.html LOADS times (default 7, at least
// 5) in one headless Chromium (io/viewer/render_still.mjs: each load a new page, timed from
// navigation until window.hexwebScene.ready) and prints every load time and the median.
// A benchmark: the 2 s budget of issue 7 is reported, not enforced (exit 0 either way).
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const { launch, openReport } = await import(
  path.join(here, '..', '..', 'io', 'viewer', 'render_still.mjs'));
const [file, loadsArg] = process.argv.slice(2);
if (!file) {
  console.error('usage: bench_report_load.mjs REPORT.html [LOADS]');
  process.exit(2);
}
const loads = Math.max(5, Number(loadsArg || 7));
const browser = await launch();
const times = [];
let vertices = 0;
try {
  for (let k = 0; k < loads; ++k) {
    const { page, errors, ms } = await openReport(browser, file, '');
    vertices = await page.evaluate(() => window.hexwebScene.vertices);
    if (errors.length) console.log(`load ${k + 1}: console errors: ${errors.join(' | ')}`);
    times.push(ms);
    await page.close();
  }
} finally {
  await browser.close();
}
const sorted = [...times].sort((a, b) => a - b);
const n = sorted.length;
const median = n % 2 ? sorted[(n - 1) / 2] : (sorted[n / 2 - 1] + sorted[n / 2]) / 2;
console.log(`report.html, ${vertices} vertices: ${n} loads (ms): ${times.join(', ')}`);
console.log(`median ${median} ms, min ${sorted[0]} ms, max ${sorted[n - 1]} ms ` +
            `(budget 2000 ms: ${median < 2000 ? 'within' : 'over'})`);
