// The viewer of report.html (issue 7): the web of a hexweb run in 3D with orbit controls, its
// members colored by family or by a quality figure (legend with scale), the translucent
// reference surface, the boundary curve, fitted planes and circles as light curves over the web
// (paper Fig. 6), the Fig. 11 table and the Fig. 4 triviality picture (Z and its projections
// onto the planes). The data is the JSON that io/report_html.cpp embeds.
// ?still=top|front|iso[&color=KEY] renders one fixed view for a PNG (see render_still.mjs).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { LineSegments2 } from 'three/addons/lines/LineSegments2.js';
import { LineSegmentsGeometry } from 'three/addons/lines/LineSegmentsGeometry.js';
import { LineMaterial } from 'three/addons/lines/LineMaterial.js';

const tStart = performance.now();
const D = JSON.parse(document.getElementById('hexweb-data').textContent);
const tParsed = performance.now();
const params = new URLSearchParams(location.search);
const still = params.get('still');
if (still) document.body.classList.add('still');
const $ = (id) => document.getElementById(id);

// ---- geometry, centred on the web's bounding box (float32 precision for large coordinates)
// Coordinates come as integers in units of D.scale, distances in units of D.distanceScale.
const decode = (a, scale) => Float64Array.from(a, (x) => x * scale);
const V = decode(D.vertices, D.scale);
const nv = V.length / 3;
const vertexDistance = D.vertexDistance && decode(D.vertexDistance, D.distanceScale);
const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
for (let v = 0; v < nv; ++v)
  for (let c = 0; c < 3; ++c) {
    lo[c] = Math.min(lo[c], V[3 * v + c]);
    hi[c] = Math.max(hi[c], V[3 * v + c]);
  }
const center = lo.map((l, c) => (l + hi[c]) / 2);
const diag = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) || 1;
const pos = (v) => [V[3 * v] - center[0], V[3 * v + 1] - center[1], V[3 * v + 2] - center[2]];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const mul = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const unit = (a) => mul(a, 1 / (Math.hypot(a[0], a[1], a[2]) || 1));

// ---- colors: the same color codes as every other picture of hexweb (defined in C++)
const stops = D.colormap;
function cmap(t) {
  t = Math.min(1, Math.max(0, t));
  const n = stops.length - 1, x = t * n, k = Math.min(Math.floor(x), n - 1), f = x - k;
  return [0, 1, 2].map((c) => stops[k][c] * (1 - f) + stops[k + 1][c] * f);
}
const hex = (c) => '#' + c.map((x) => Math.round(Math.min(1, Math.max(0, x)) * 255)
  .toString(16).padStart(2, '0')).join('');
const GRAY = [0.74, 0.74, 0.74];
// Vertex colors are linear in three.js; the color codes are sRGB, as on screen.
const linear = (c) => c.map((x) => (x <= 0.04045 ? x / 12.92 : Math.pow((x + 0.055) / 1.055, 2.4)));

// ---- renderer, camera, lights
// On a software renderer (headless, no GPU) multisampling and fat lines cost seconds per frame:
// there the page draws GL lines without MSAA, except for stills. The context that tells is kept
// for the renderer when it is the one wanted (a second context costs ~0.1 s there).
function probeContext() {
  try {
    const canvas = document.createElement('canvas');
    const gl = canvas.getContext('webgl2', { antialias: false, preserveDrawingBuffer: true });
    if (!gl) return { software: false };
    const ext = gl.getExtension('WEBGL_debug_renderer_info');
    const name = String(gl.getParameter(ext ? ext.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
    const software = /swiftshader|llvmpipe|softpipe|software/i.test(name);
    if (software && !still) return { software, canvas, context: gl };
    const lose = gl.getExtension('WEBGL_lose_context');
    if (lose) lose.loseContext();
    return { software };
  } catch (e) {
    return { software: false };
  }
}
const probe = probeContext();
const software = probe.software;
const tProbed = performance.now();
const renderer = probe.context
  ? new THREE.WebGLRenderer({ canvas: probe.canvas, context: probe.context })
  : new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setSize(window.innerWidth, window.innerHeight);
renderer.setClearColor(0xf4f4f2, 1);
$('view').appendChild(renderer.domElement);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(35, window.innerWidth / window.innerHeight,
  diag * 1e-3, diag * 100);
scene.add(camera);
scene.add(new THREE.HemisphereLight(0xffffff, 0x777777, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.4);
sun.position.set(0.3, 0.5, 1);
camera.add(sun);
const controls = new OrbitControls(camera, renderer.domElement);

function setView(name) {
  const dirs = { top: [0, 0, 1], front: [0, -1, 0.0001], iso: [1, -1.2, 0.9] };
  const d = unit(dirs[name] || dirs.iso);
  const dist = (0.5 * diag) / Math.sin((camera.fov / 2) * Math.PI / 180) * 0.9 /
    Math.min(1, camera.aspect);
  camera.up.set(...(name === 'top' ? [0, 1, 0] : [0, 0, 1]));
  camera.position.set(...mul(d, dist));
  controls.target.set(0, 0, 0);
  controls.update();
}

// Segments as fat lines (LineSegments2, `width` pixels) or, for width <= 1, as GL lines: on a
// software renderer fat lines cost ~1 s per frame for a 13k-vertex web, GL lines ~0.1 s.
function lineObject(positions, colors, width, renderOrder, color) {
  let o;
  if (width > 1) {
    const g = new LineSegmentsGeometry();
    g.setPositions(positions);
    if (colors) g.setColors(colors);
    const m = new LineMaterial({ vertexColors: !!colors, linewidth: width, worldUnits: false,
      color: colors ? 0xffffff : color });
    m.resolution.set(window.innerWidth, window.innerHeight);
    o = new LineSegments2(g, m);
  } else {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(Float32Array.from(positions), 3));
    if (colors) g.setAttribute('color', new THREE.BufferAttribute(colors, 3));
    o = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ vertexColors: !!colors,
      color: colors ? 0xffffff : color }));
  }
  // Drawn with the translucent surface, after it (renderOrder): the web stays on top of its
  // reference instead of being tinted where the chords dip below it.
  o.material.transparent = true;
  o.renderOrder = renderOrder || 0;
  return o;
}
function setLineColors(o, colors) {
  if (o.isLineSegments2) o.geometry.setColors(colors);
  else o.geometry.attributes.color.needsUpdate = true;  // shares `colors`
}
// Segment index of a ray hit on a lineObject.
const hitSegment = (hit) => (hit.object.isLineSegments2 ? hit.faceIndex : Math.floor(hit.index / 2));

// ---- the web: one object per family, segment -> polyline kept for colors and picking
const polylines = D.polylines;
for (const pl of polylines) {
  let v = 0;
  pl.vertices = pl.vertexSteps.map((d) => (v += d));
}
const families = [1, 2, 3].map((f) => {
  const ids = [];
  polylines.forEach((pl, k) => { if (pl.family === f) ids.push(k); });
  const segs = [];
  const segPolyline = [];
  for (const k of ids) {
    const vs = polylines[k].vertices;
    const n = polylines[k].closed ? vs.length : vs.length - 1;
    for (let s = 0; s < n; ++s) {
      segs.push(vs[s], vs[(s + 1) % vs.length]);
      segPolyline.push(k);
    }
  }
  const positions = new Float32Array(segs.length * 3);
  segs.forEach((v, s) => positions.set(pos(v), 3 * s));
  const colors = new Float32Array(segs.length * 3);
  return { family: f, ids, segs, segPolyline, positions, colors, object: null,
    visible: segs.length > 0 };
});
function buildFamilyObjects() {
  for (const fam of families) {
    if (fam.object) { scene.remove(fam.object); fam.object.geometry.dispose(); fam.object = null; }
    if (!fam.segs.length) continue;
    fam.object = lineObject(fam.positions, fam.colors, lineWidth(), 1);
    fam.object.userData.family = fam.family;
    fam.object.visible = fam.visible;
    scene.add(fam.object);
  }
}

// ---- reference surface, boundary curve
let surface = null;
if (D.surface && D.surface.triangles.length) {
  const sv = decode(D.surface.vertices, D.scale), p = new Float32Array(sv.length);
  for (let k = 0; k < sv.length; ++k) p[k] = sv[k] - center[k % 3];
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(p, 3));
  g.setIndex(D.surface.triangles);
  g.computeVertexNormals();
  surface = new THREE.Mesh(g, new THREE.MeshLambertMaterial({
    color: 0xaab8c8, transparent: true, opacity: 0.35, side: THREE.DoubleSide, depthWrite: false,
    polygonOffset: true, polygonOffsetFactor: 2, polygonOffsetUnits: 2,
    forceSinglePass: true }));  // one pipeline, not back then front: ~0.3 s less on software GL
  surface.renderOrder = -1;  // before the web
  scene.add(surface);
}
// The boundary curve and the curves on the web (an evolution's guides): one layer.
let boundary = null;
{
  const segs = [];
  for (const curve of [D.boundary, ...(D.guides || [])]) {
    if (!curve || curve.points.length < 2) continue;
    const b = decode(curve.points, D.scale), n = b.length / 3;
    const m = curve.closed ? n : n - 1;
    for (let s = 0; s < m; ++s) {
      const a = s, c = (s + 1) % n;
      segs.push(b[3 * a] - center[0], b[3 * a + 1] - center[1], b[3 * a + 2] - center[2],
        b[3 * c] - center[0], b[3 * c + 1] - center[1], b[3 * c + 2] - center[2]);
    }
  }
  if (segs.length) {
    boundary = lineObject(segs, null, 3, 2, 0x7b2d8e);
    scene.add(boundary);
  }
}

// The margin past the boundary curve (a trimmed run): the untrimmed web's edges that the
// trimmed web does not have, gray, off at first.
let margin = null;
if (D.margin && D.margin.segments.length > 3) {
  const m = decode(D.margin.segments, D.scale);
  for (let k = 0; k < m.length; ++k) m[k] -= center[k % 3];
  margin = lineObject(m, null, 1, 0, 0x9a9a9a);
  margin.visible = false;
  scene.add(margin);
}

// ---- fitted planes / circles: the polyline projected onto its fit, a light curve
function fitCurve(pl) {
  const pts = pl.vertices.map(pos);
  if (pl.closed) pts.push(pts[0]);
  const c = mul(center, 1);
  if (pl.plane) {
    const n = pl.plane.slice(0, 3), d = pl.plane[3] - dot(n, c);
    return pts.map((p) => sub(p, mul(n, dot(n, p) - d)));
  }
  if (pl.circle && pl.circle[6] > 0 && isFinite(pl.circle[6])) {
    const o = sub(pl.circle.slice(0, 3), c), a = unit(pl.circle.slice(3, 6)), r = pl.circle[6];
    const onCircle = (p) => {
      const q = sub(p, o), w = sub(q, mul(a, dot(q, a)));
      return add(o, mul(unit(w), r));
    };
    const out = [];
    for (let k = 0; k + 1 < pts.length; ++k)
      for (let s = 0; s < 4; ++s) out.push(onCircle(add(mul(pts[k], 1 - s / 4), mul(pts[k + 1], s / 4))));
    out.push(onCircle(pts[pts.length - 1]));
    return out;
  }
  return null;
}
function curveSegments(curves) {
  const segs = [];
  for (const cv of curves)
    for (let k = 0; k + 1 < cv.length; ++k) segs.push(...cv[k], ...cv[k + 1]);
  return segs;
}
let fitsObject = null;
function updateFits() {
  if (fitsObject) { scene.remove(fitsObject); fitsObject.geometry.dispose(); fitsObject = null; }
  if (!$('showFits').checked) return;
  const curves = [];
  for (const fam of families)
    if (fam.visible) for (const k of fam.ids) { const c = fitCurve(polylines[k]); if (c) curves.push(c); }
  if (!curves.length) return;
  fitsObject = lineObject(curveSegments(curves), null, lineWidth() * 0.5, 4, 0xfdfdf5);
  scene.add(fitsObject);
}

// ---- Fig. 4 triviality test: Z (red) and its projections onto the planes (yellow), with rays
// from the polylines to them; for an ideal Z one segment per plane along the direction. A
// trivial web: the projections concentrate in Z, the segments are all parallel.
const T = D.triviality;
let trivialityObjects = [];
function centred(a) {
  const x = decode(a, D.scale), out = new Float32Array(x.length);
  for (let k = 0; k < x.length; ++k) out[k] = x[k] - center[k % 3];
  return out;
}
function pointsObject(positions, color, size) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  const o = new THREE.Points(g, new THREE.PointsMaterial({ color, size, sizeAttenuation: false,
    depthTest: false, transparent: true }));
  o.renderOrder = 8;  // over the web: the picture is about where they lie, not what hides them
  return o;
}
function updateTriviality() {
  for (const o of trivialityObjects) { scene.remove(o); o.geometry.dispose(); }
  trivialityObjects = [];
  const shown = !!T && $('showTriviality').checked;
  sceneState.triviality = T ? { shown, finite: T.finite, trivial: T.trivial, planes: T.planes,
    points: 0, segments: 0 } : null;
  if (!shown) return;
  const segs = centred(T.segments);
  if (segs.length) {
    const o = lineObject(segs, null, T.finite ? 1 : Math.max(1.5, lineWidth() * 0.6), 7,
      T.finite ? 0xc9a400 : 0xf2b705);
    trivialityObjects.push(o);
    sceneState.triviality.segments = segs.length / 6;
  }
  if (T.finite) {
    trivialityObjects.push(pointsObject(centred(T.projections), 0xf2c200, 5));
    trivialityObjects.push(pointsObject(centred(T.Z), 0xd62020, 10));
    sceneState.triviality.points = T.projections.length / 3 + 1;
  }
  for (const o of trivialityObjects) scene.add(o);
}
function trivialityPanel() {
  const el = $('triviality');
  el.textContent = '';
  if (!T) {
    el.textContent = 'Fig. 4 triviality test: does not apply (no planes of two families).';
    return;
  }
  const head = document.createElement('div');
  head.textContent = `Fig. 4: ${T.trivial ? 'TRIVIAL' : 'not trivial'}: spread of
    ${Math.round(100 * T.quantile)}% of the ${T.planes} planes ${fmt(T.quantileSpread)}
    (tolerance ${fmt(T.tolerance)}, max ${fmt(T.maxSpread)}), Z ${T.finite
    ? `${fmt(T.distanceDiagonals)} diagonals from the web` : 'at infinity'}`;
  if (T.trivial) head.className = 'warn';
  head.title = T.text;
  el.appendChild(head);
  if (T.warning) {
    const w = document.createElement('div');
    w.className = 'warn';
    w.textContent = T.warning;
    el.appendChild(w);
  }
}

// ---- color modes
const figures = D.figures.filter((f) => polylines.some((pl) => pl.values[f.key] != null));
const select = $('colorBy');
select.add(new Option('family', 'family'));
for (const f of figures) select.add(new Option(f.label, f.key));
// Repetition classes of the exported members (io/cad/repetition.h), when the run exported them.
const R = D.repetition;
if (R) select.add(new Option('repetition class', 'class'));
const wanted = params.get('color');
if (wanted && [...select.options].some((o) => o.value === wanted)) select.value = wanted;
else if (still && figures.length) select.value = figures[0].key;
const askedOnly = $('askedOnly');

function lineWidth() { return parseFloat($('lineWidth').value); }

const sceneState = {
  ready: false, loadMs: 0, frames: 0, mode: 'family', still, legend: null, polylines: [],
  vertices: nv, colormap: stops.map(hex),
};
window.hexwebScene = sceneState;

// One color per class: hues a golden angle apart (classes in the order of first appearance).
function classColor(k) {
  const h = ((k * 137.508) % 360) / 60, s = 0.7, l = k % 2 ? 0.45 : 0.58;
  const c = (1 - Math.abs(2 * l - 1)) * s, x = c * (1 - Math.abs((h % 2) - 1)), m = l - c / 2;
  const [r, g, b] = h < 1 ? [c, x, 0] : h < 2 ? [x, c, 0] : h < 3 ? [0, c, x] : h < 4 ? [0, x, c]
    : h < 5 ? [x, 0, c] : [c, 0, x];
  return [r + m, g + m, b + m];
}

function recolor() {
  const mode = select.value;
  const byClass = mode === 'class' && !!R;
  const fig = figures.find((f) => f.key === mode);
  const anyAsked = fig && polylines.some((pl) => pl.asked.includes(mode));
  askedOnly.disabled = !anyAsked;
  const counts = (pl) => !fig || !anyAsked || !askedOnly.checked || pl.asked.includes(mode);
  let max = 0;
  if (fig)
    for (const fam of families)
      if (fam.visible)
        for (const k of fam.ids) {
          const v = polylines[k].values[mode];
          if (v != null && counts(polylines[k])) max = Math.max(max, v);
        }
  const colorOf = (k) => {
    const pl = polylines[k];
    if (byClass) return pl.class ? classColor(pl.class - 1) : GRAY;
    if (!fig) return D.familyColors[pl.family - 1];
    const v = pl.values[mode];
    if (v == null || !counts(pl)) return GRAY;
    return cmap(max > 0 ? v / max : 0);
  };
  const perVertex = mode === 'distance' && vertexDistance;
  sceneState.polylines = [];
  for (const fam of families) {
    if (!fam.object) continue;
    fam.segPolyline.forEach((k, s) => {
      let a = colorOf(k), b = a;
      if (perVertex && a !== GRAY && max > 0) {
        a = cmap(vertexDistance[fam.segs[2 * s]] / max);
        b = cmap(vertexDistance[fam.segs[2 * s + 1]] / max);
      }
      fam.colors.set(linear(a), 6 * s);
      fam.colors.set(linear(b), 6 * s + 3);
    });
    setLineColors(fam.object, fam.colors);
    for (const k of fam.ids) {
      const pl = polylines[k];
      sceneState.polylines.push({ family: pl.family, index: pl.index, part: pl.part,
        value: fig ? pl.values[mode] : byClass ? pl.class : null, counted: counts(pl),
        visible: fam.visible,
        color: hex(colorOf(k)) });
    }
  }
  sceneState.mode = mode;
  sceneState.legend = byClass ? { key: 'class', classes: R.memberClasses.length,
    members: R.members, colors: R.memberClasses.map((c, k) => hex(classColor(k))) }
    : fig ? { key: mode, label: fig.label, min: 0, max, top: hex(cmap(1)),
      bottom: hex(cmap(0)) } : { key: 'family', colors: D.familyColors.map(hex) };
  if (byClass) drawClassLegend();
  else drawLegend(fig, max);
  render();
}

function fmt(v) {
  if (v == null || !isFinite(v)) return '–';
  if (v === 0) return '0';
  const a = Math.abs(v);
  return a < 1e-3 || a >= 1e5 ? v.toExponential(2) : v.toPrecision(3);
}

function drawClassLegend() {
  const order = R.memberClasses.map((c, k) => k).sort((a, b) =>
    R.memberClasses[b].count - R.memberClasses[a].count || a - b);
  const shown = order.slice(0, 12);
  $('legend').innerHTML = `<b>Repetition classes</b><div>${R.memberClasses.length} classes for
    ${R.members} members${R.ribs ? `, ${R.ribClasses.length} for ${R.ribs} ribs` : ''}
    (tolerance ${fmt(R.tolerance)}${D.units ? ' ' + D.units : ''}${R.mirror ? ', mirror images alike' : ''})</div>`
    + shown.map((k) => `<div><span class="swatch" style="background:${hex(classColor(k))}"></span>
    ${R.memberClasses[k].name} × ${R.memberClasses[k].count}</div>`).join('')
    + (order.length > shown.length ? `<div>… ${order.length - shown.length} more</div>` : '');
}

function drawLegend(fig, max) {
  const el = $('legend');
  if (!fig) {
    el.innerHTML = '<b>Families</b>' + D.familyColors.map((c, r) =>
      `<div><span class="swatch" style="background:${hex(c)}"></span> L${r + 1}</div>`).join('');
    return;
  }
  const grad = stops.map((c, k) => `${hex(c)} ${(100 * k) / (stops.length - 1)}%`).join(',');
  const unitText = fig.unit ? ` ${fig.unit}` : '';
  el.innerHTML = `<b>${fig.label}</b>${fig.perVertex && vertexDistance ? ' (per vertex)' : ''}
    <div class="bar" style="background:linear-gradient(to right,${grad})"></div>
    <div class="ticks"><span>0</span><span>${fmt(max / 2)}</span><span>${fmt(max)}${unitText}</span></div>
    <div class="rel">relative (bbox diagonal 1): 0 … ${fmt(max * fig.scale)}</div>`;
}

// ---- selection: highlight, values, fitted plane patch or circle
let selectionObjects = [];
function clearSelection() {
  for (const o of selectionObjects) { scene.remove(o); o.geometry.dispose(); }
  selectionObjects = [];
}
function selectPolyline(k) {
  clearSelection();
  const pl = polylines[k];
  const pts = pl.vertices.map(pos);
  if (pl.closed) pts.push(pts[0]);
  const hl = lineObject(curveSegments([pts]), null, lineWidth() + 3, 0, 0x111111);
  selectionObjects.push(hl);
  const fit = fitCurve(pl);
  if (fit) {
    const fl = lineObject(curveSegments([fit]), null, Math.max(1.5, lineWidth() * 0.6), 5, 0xffffff);
    selectionObjects.push(fl);
  }
  if (pl.plane) {
    // A patch of the fitted plane around the polyline.
    const n = pl.plane.slice(0, 3);
    const e1 = unit(sub(fit[fit.length - 1], fit[0]));
    const e2 = unit(cross(n, e1));
    const o = fit.reduce((s, p) => add(s, mul(p, 1 / fit.length)), [0, 0, 0]);
    let a0 = Infinity, a1 = -Infinity, b0 = Infinity, b1 = -Infinity;
    for (const p of fit) {
      const q = sub(p, o), a = dot(q, e1), b = dot(q, e2);
      a0 = Math.min(a0, a); a1 = Math.max(a1, a); b0 = Math.min(b0, b); b1 = Math.max(b1, b);
    }
    const m = 0.1 * (a1 - a0) + 1e-9;
    a0 -= m; a1 += m; b0 -= m; b1 += m;
    const corner = (a, b) => add(o, add(mul(e1, a), mul(e2, b)));
    const quad = [corner(a0, b0), corner(a1, b0), corner(a1, b1), corner(a0, b1)];
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(quad.flat()), 3));
    g.setIndex([0, 1, 2, 0, 2, 3]);
    const patch = new THREE.Mesh(g, new THREE.MeshBasicMaterial({ color: 0xffe9a8,
      transparent: true, opacity: 0.45, side: THREE.DoubleSide, depthWrite: false }));
    patch.renderOrder = 6;
    selectionObjects.push(patch);
  } else if (pl.circle && pl.circle[6] > 0 && isFinite(pl.circle[6])) {
    const o = sub(pl.circle.slice(0, 3), center), a = unit(pl.circle.slice(3, 6)), r = pl.circle[6];
    const u = unit(cross(a, Math.abs(a[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0])), w = cross(a, u);
    const ring = [];
    for (let s = 0; s <= 128; ++s) {
      const t = (2 * Math.PI * s) / 128;
      ring.push(add(o, add(mul(u, r * Math.cos(t)), mul(w, r * Math.sin(t)))));
    }
    const cl = lineObject(curveSegments([ring]), null, 1.5, 5, 0xffcc55);
    selectionObjects.push(cl);
  }
  for (const o of selectionObjects) scene.add(o);
  sceneState.selected = { family: pl.family, index: pl.index, part: pl.part,
    fit: pl.plane ? 'plane' : pl.circle ? 'circle' : null, objects: selectionObjects.length };
  const rows = figures.map((f) => `<tr><td>${f.label}</td><td>${fmt(pl.values[f.key])}</td>
    <td>${fmt(pl.values[f.key] != null ? pl.values[f.key] * f.scale : null)}</td></tr>`).join('');
  const classText = R ? `<br>class: ${pl.class ? R.memberClasses[pl.class - 1].name : '–'}${
    pl.ribClass ? `, rib ${R.ribClasses[pl.ribClass - 1].name}` : ''}` : '';
  const fitText = pl.plane ? `plane n=(${pl.plane.slice(0, 3).map(fmt)}), d=${fmt(pl.plane[3])}`
    : pl.circle ? `circle c=(${pl.circle.slice(0, 3).map(fmt)}), r=${fmt(pl.circle[6])}` : 'no fit';
  $('selection').innerHTML = `<b>L${pl.family}(${pl.index})${pl.part ? ' part ' + pl.part : ''}</b>,
    ${pl.vertices.length} vertices${pl.closed ? ', closed' : ''}<br>asked: ${pl.properties.join(', ') || '–'}
    ${classText}<br>${fitText}<table><tr><th></th><th>abs.</th><th>rel.</th></tr>${rows}</table>
    <button id="unselect">clear</button>`;
  $('unselect').onclick = () => {
    clearSelection();
    sceneState.selected = null;
    $('selection').textContent = '';
    render();
  };
  render();
}
const raycaster = new THREE.Raycaster();
raycaster.params.Line.threshold = 0.002 * diag;
let down = null;
renderer.domElement.addEventListener('pointerdown', (e) => { down = [e.clientX, e.clientY]; });
renderer.domElement.addEventListener('pointerup', (e) => {
  if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return;
  const r = renderer.domElement.getBoundingClientRect();
  raycaster.setFromCamera(new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1,
    -((e.clientY - r.top) / r.height) * 2 + 1), camera);
  const objs = families.filter((f) => f.visible && f.object).map((f) => f.object);
  const hit = raycaster.intersectObjects(objs, false)[0];
  if (!hit) return;
  const fam = families[hit.object.userData.family - 1];
  selectPolyline(fam.segPolyline[hitSegment(hit)]);
});

// ---- panels
$('summary').textContent = `${D.quality.numVertices} vertices, ${D.quality.numTriangles} triangles,
  ${polylines.length} polylines; bbox diagonal ${fmt(D.quality.bboxDiagonal)} ${D.units}`;
$('families').innerHTML = families.map((f) => `<label><input type="checkbox" data-family="${f.family}"
  ${f.segs.length ? 'checked' : 'disabled'}> <span class="swatch" style="background:${hex(D.familyColors[f.family - 1])}">
  </span> L${f.family}</label>`).join('');
for (const box of document.querySelectorAll('#families input'))
  box.addEventListener('change', () => {
    const fam = families[+box.dataset.family - 1];
    fam.visible = box.checked;
    if (fam.object) fam.object.visible = box.checked;
    updateFits();
    recolor();
  });
const q = D.quality;
$('table').innerHTML = `<b>Quality (paper Fig. 11)</b><table><tr><th></th><th>L1</th><th>L2</th>
  <th>L3</th><th>max</th><th>relative</th></tr>${q.rows.map((r) => `<tr><td>${r.label}</td>
  ${r.family.map((v) => `<td>${fmt(v)}</td>`).join('')}<td>${fmt(r.absolute)}</td>
  <td>${fmt(r.relative)}</td></tr>`).join('')}</table>
  <div class="rel">relative: lengths ÷ bbox diagonal, curvatures × it</div>`;
select.addEventListener('change', recolor);
askedOnly.checked = true;
askedOnly.addEventListener('change', recolor);
$('showSurface').addEventListener('change', () => { if (surface) surface.visible = $('showSurface').checked; render(); });
$('showBoundary').addEventListener('change', () => { if (boundary) boundary.visible = $('showBoundary').checked; render(); });
$('showMargin').addEventListener('change', () => { if (margin) margin.visible = $('showMargin').checked; render(); });
$('showFits').addEventListener('change', () => { updateFits(); render(); });
$('showTriviality').addEventListener('change', () => { updateTriviality(); render(); });
$('showTriviality').disabled = !T;
if (params.get('triviality') === '1' && T) $('showTriviality').checked = true;
trivialityPanel();
$('showSurface').disabled = !surface;
$('showBoundary').disabled = !boundary;
$('showMargin').disabled = !margin;
if (!margin) $('showMargin').parentElement.style.display = 'none';
$('lineWidth').addEventListener('input', () => {
  const fat = families.some((f) => f.object && f.object.isLineSegments2);
  if (fat !== lineWidth() > 1) buildFamilyObjects();
  for (const f of families) if (f.object && f.object.isLineSegments2) f.object.material.linewidth = lineWidth();
  updateFits();
  updateTriviality();
  recolor();
});
for (const b of document.querySelectorAll('[data-view]'))
  b.addEventListener('click', () => setView(b.dataset.view));
if (params.get('fits') === '1') $('showFits').checked = true;
$('lineWidth').value = params.get('width') || (software && !still ? '1' : '2.5');
sceneState.softwareRenderer = software;
buildFamilyObjects();

function render() {
  renderer.render(scene, camera);
  sceneState.frames += 1;
}
controls.addEventListener('change', render);
window.addEventListener('resize', () => {
  camera.aspect = window.innerWidth / window.innerHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(window.innerWidth, window.innerHeight);
  render();
});

const tBuilt = performance.now();
setView(still || 'iso');
updateFits();
updateTriviality();
recolor();
const tDrawn = performance.now();
// Ready once the first frame has been presented (two animation frames later).
requestAnimationFrame(() => requestAnimationFrame(() => {
  sceneState.loadMs = performance.now();
  // Milliseconds since navigation: module start, data parsed, scene built, first frame
  // submitted, first frame presented.
  sceneState.timings = { ...window.hexwebLoad, start: tStart, parsed: tParsed, probed: tProbed,
    built: tBuilt, drawn: tDrawn, presented: sceneState.loadMs };
  sceneState.ready = true;
}));
