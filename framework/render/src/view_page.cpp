// The browser views' HTML and scripts (docs/view.md). The pages read their data from the
// JSON block `poiplan-data` (html_view.cpp writes it) and three.js from the inlined library.
// Written for three.js r111 (Debian 12's libjs-three): BufferGeometry.setAttribute,
// THREE.VertexColors, InstancedMesh without per-instance colours.
#include "view_page.hpp"

namespace poiplan::render::view_page {

const char* const kShell = R"html(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="generator" content="poiplan view">
<title>@TITLE@</title>
<style>
  html, body { margin: 0; height: 100%; font: 13px/1.35 sans-serif; color: #222; background: #fafaf7; }
  #title { position: absolute; left: 10px; top: 6px; font-weight: bold; font-size: 15px; z-index: 2;
           background: rgba(255,255,255,0.8); padding: 2px 6px; border-radius: 3px; }
  #view { position: absolute; left: 0; top: 0; right: 300px; bottom: 0; }
  #side { position: absolute; top: 0; right: 0; width: 300px; bottom: 0; overflow-y: auto;
          border-left: 1px solid #ccc; background: #fff; padding: 8px; box-sizing: border-box; }
  #side h3 { margin: 10px 0 4px; font-size: 13px; }
  .row { display: flex; align-items: center; gap: 6px; margin: 2px 0; }
  .sw { display: inline-block; width: 14px; height: 14px; border: 1px solid #888; flex: none; }
  .bar { height: 10px; border: 1px solid #888; margin: 2px 0; }
  .ticks { display: flex; justify-content: space-between; font-size: 11px; color: #555; }
  table.facts td { padding: 0 6px 0 0; vertical-align: top; font-size: 12px; }
  #pick { white-space: pre; font-family: monospace; font-size: 12px; background: #f3f3ee; padding: 4px; }
  #errors { display: none; position: absolute; left: 10px; bottom: 10px; z-index: 3; color: #fff;
            background: #b71c1c; padding: 6px; white-space: pre; max-width: 60%; }
  .failed { color: #b71c1c; cursor: pointer; font-size: 12px; margin: 2px 0; }
  #timebar { position: absolute; left: 10px; right: 310px; bottom: 8px; z-index: 2; display: flex;
             gap: 8px; align-items: center; background: rgba(255,255,255,0.85); padding: 4px 8px; }
  #timebar input[type=range] { flex: 1; }
  /* bench */
  body.bench #view, body.bench #side { position: static; width: auto; border: 0; overflow: visible; }
  body.bench #title { position: static; display: block; margin: 8px; background: none; }
  .charts { display: flex; flex-wrap: wrap; gap: 10px; padding: 0 8px; }
  .chart { border: 1px solid #ddd; background: #fff; }
  .chart text { font: 11px sans-serif; fill: #333; }
  .chart .pt:hover { stroke: #000; stroke-width: 2; }
  table.trials { border-collapse: collapse; margin: 8px; font-size: 12px; }
  table.trials th { cursor: pointer; background: #eee; position: sticky; top: 0; }
  table.trials th, table.trials td { border: 1px solid #ddd; padding: 2px 5px; text-align: right; }
  table.trials td.s { text-align: left; }
  table.trials tr.hl td { background: #fff3c4; }
</style>
</head>
<body>
<div id="title"></div>
<div id="view"></div>
<div id="side"></div>
<div id="errors"></div>
@BODY@
</body>
</html>
)html";

const char* const kCommon = R"js('use strict';
window.poiplanErrors = [];
function reportError(msg) {
  window.poiplanErrors.push(msg);
  var box = document.getElementById('errors');
  box.style.display = 'block';
  box.textContent += msg + '\n';
  if (window.console) console.error('poiplan view: ' + msg);
}
window.addEventListener('error', function (e) { reportError(String(e.message || e)); });
var DATA = JSON.parse(document.getElementById('poiplan-data').textContent);
document.getElementById('title').textContent = DATA.title;

function el(tag, attrs, text) {
  var e = document.createElement(tag);
  for (var k in attrs || {}) e.setAttribute(k, attrs[k]);
  if (text !== undefined) e.textContent = text;
  return e;
}
function fmt(x, d) { return (x === null || x === undefined || !isFinite(x)) ? '-' : Number(x).toFixed(d === undefined ? 2 : d); }
function norm3(a, i) { return Math.sqrt(a[i] * a[i] + a[i + 1] * a[i + 1] + a[i + 2] * a[i + 2]); }

/// Base64 -> bytes; packed points -> Float32Array of x, y, z (uint16 steps from an origin).
function decodeBase64(b64) {
  var s = atob(b64), out = new Uint8Array(s.length);
  for (var i = 0; i < s.length; ++i) out[i] = s.charCodeAt(i);
  return out;
}
function decodePoints(packed) {
  var bytes = decodeBase64(packed.b64), n = packed.n, out = new Float32Array(n * 3);
  for (var i = 0; i < 3 * n; ++i)
    out[i] = packed.origin[i % 3] + (bytes[2 * i] | (bytes[2 * i + 1] << 8)) * packed.scale;
  return out;
}

/// Colour ramps: t in [0, 1] -> [r, g, b] in [0, 1], linear between evenly spaced stops.
var RAMPS = {
  height: [[0.27, 0.00, 0.33], [0.23, 0.32, 0.55], [0.13, 0.57, 0.55], [0.37, 0.79, 0.38], [0.99, 0.91, 0.14]],
  speed: [[0.16, 0.25, 0.80], [0.05, 0.70, 0.85], [0.30, 0.75, 0.25], [0.98, 0.75, 0.10], [0.85, 0.12, 0.10]],
  distance: [[0.70, 0.09, 0.17], [0.96, 0.65, 0.51], [0.97, 0.97, 0.88], [0.57, 0.77, 0.87], [0.13, 0.40, 0.67]]
};
function ramp(name, t) {
  var s = RAMPS[name];
  t = Math.min(1, Math.max(0, isFinite(t) ? t : 0)) * (s.length - 1);
  var i = Math.min(s.length - 2, Math.floor(t)), f = t - i;
  return [0, 1, 2].map(function (k) { return s[i][k] * (1 - f) + s[i + 1][k] * f; });
}
function rampCss(name) {
  return 'linear-gradient(to right,' + RAMPS[name].map(function (c) {
    return 'rgb(' + c.map(function (x) { return Math.round(255 * x); }).join(',') + ')';
  }).join(',') + ')';
}
function hex(c) { return '#' + ('000000' + c.toString(16)).slice(-6); }

/// The side panel: sections of legend rows, colour bars and facts.
var Side = {
  box: document.getElementById('side'),
  heading: function (text) { this.box.appendChild(el('h3', {}, text)); },
  /// A legend row with a swatch, a label and, for a layer, a check box that shows and hides it.
  layer: function (label, colour, object, viewer, count, checked) {
    var row = el('div', { 'class': 'row' });
    if (object) {
      var box = el('input', { type: 'checkbox' });
      box.checked = checked !== false;
      object.visible = box.checked;
      box.addEventListener('change', function () { object.visible = box.checked; viewer.render(); });
      row.appendChild(box);
    }
    var sw = el('span', { 'class': 'sw' });
    sw.style.background = colour;
    row.appendChild(sw);
    row.appendChild(el('span', {}, label + (count !== undefined ? ' (' + count + ')' : '')));
    this.box.appendChild(row);
    return row;
  },
  colourBar: function (label, name, lo, hi, unit) {
    this.box.appendChild(el('div', { 'class': 'row' }, label));
    var bar = el('div', { 'class': 'bar' });
    bar.style.background = rampCss(name);
    this.box.appendChild(bar);
    var ticks = el('div', { 'class': 'ticks' });
    ticks.appendChild(el('span', {}, fmt(lo) + ' ' + unit));
    ticks.appendChild(el('span', {}, fmt((lo + hi) / 2) + ''));
    ticks.appendChild(el('span', {}, fmt(hi) + ' ' + unit));
    this.box.appendChild(ticks);
  },
  facts: function (facts) {
    if (!facts || !facts.length) return;
    var t = el('table', { 'class': 'facts' });
    facts.forEach(function (f) {
      var tr = el('tr');
      tr.appendChild(el('td', {}, f[0]));
      tr.appendChild(el('td', {}, f[1]));
      t.appendChild(tr);
    });
    this.box.appendChild(t);
  },
  text: function (id, text) {
    var d = el('div', { id: id }, text);
    this.box.appendChild(d);
    return d;
  }
};

/// ", 1 in k of N" when a layer was sub-sampled to n of N.
function sampled(n, total) {
  return n < total ? ', 1 in ' + Math.ceil(total / Math.max(1, n)) + ' of ' + total : '';
}
/// A 1-2-5 step near `x`.
function niceStep(x) {
  var p = Math.pow(10, Math.floor(Math.log10(x))), m = x / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

/// A text label as a sprite of `height` metres.
function makeLabel(text, height, colour) {
  var c = document.createElement('canvas'), g = c.getContext('2d');
  g.font = '48px sans-serif';
  c.width = Math.ceil(g.measureText(text).width) + 8;
  c.height = 60;
  g.font = '48px sans-serif';
  g.fillStyle = colour || '#333';
  g.textBaseline = 'middle';
  g.fillText(text, 4, 30);
  var tex = new THREE.CanvasTexture(c);
  tex.minFilter = THREE.LinearFilter;
  var s = new THREE.Sprite(new THREE.SpriteMaterial({ map: tex, depthTest: false }));
  s.scale.set(height * c.width / c.height, height, 1);
  return s;
}

/// The 3-D view: z up, orbit controls about the middle of `bounds`, a grid on the floor
/// with metre labels (the scale), axes at the lower corner. Renders on demand.
function Viewer(bounds) {
  var host = document.getElementById('view'), self = this;
  var lo = new THREE.Vector3().fromArray(bounds.min), hi = new THREE.Vector3().fromArray(bounds.max);
  var size = hi.clone().sub(lo), centre = lo.clone().add(hi).multiplyScalar(0.5);
  var diag = size.length();
  this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  this.renderer.setPixelRatio(window.devicePixelRatio || 1);
  this.renderer.setSize(host.clientWidth, host.clientHeight);
  host.appendChild(this.renderer.domElement);
  this.scene = new THREE.Scene();
  this.scene.background = new THREE.Color(0xf4f4f0);
  this.camera = new THREE.PerspectiveCamera(45, host.clientWidth / host.clientHeight, diag / 2000, diag * 20);
  this.camera.up.set(0, 0, 1);
  // From the south-west, above, far enough for the bounds' sphere to fill the view (fov 45 deg).
  var look = new THREE.Vector3(-0.3, -0.75, 0.6).normalize().multiplyScalar(0.5 * diag / Math.sin(22.5 * Math.PI / 180) * 0.85);
  this.camera.position.copy(centre).add(look);
  this.controls = new THREE.OrbitControls(this.camera, this.renderer.domElement);
  this.controls.target.copy(centre);
  this.controls.update();
  this.controls.addEventListener('change', function () { self.render(); });
  this.scene.add(new THREE.AmbientLight(0xffffff, 0.65));
  var sun = new THREE.DirectionalLight(0xffffff, 0.55);
  sun.position.set(0.4, -0.7, 1.0);
  this.scene.add(sun);

  // Grid on the floor: minor lines every `step`, major (labelled) every 5 steps.
  var step = niceStep(Math.max(size.x, size.y) / 25), major = 5 * step;
  this.gridStep = step;
  var x0 = Math.floor(lo.x / step) * step, x1 = Math.ceil(hi.x / step) * step;
  var y0 = Math.floor(lo.y / step) * step, y1 = Math.ceil(hi.y / step) * step;
  var minor = [], majors = [], z = lo.z;
  function isMajor(v) { return Math.abs(v / major - Math.round(v / major)) < 1e-6; }
  for (var x = x0; x <= x1 + 1e-9; x += step) (isMajor(x) ? majors : minor).push(x, y0, z, x, y1, z);
  for (var y = y0; y <= y1 + 1e-9; y += step) (isMajor(y) ? majors : minor).push(x0, y, z, x1, y, z);
  [[minor, 0xd6d6d0], [majors, 0xa8a8a0]].forEach(function (g) {
    var geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.Float32BufferAttribute(g[0], 3));
    self.scene.add(new THREE.LineSegments(geo, new THREE.LineBasicMaterial({ color: g[1] })));
  });
  var labelH = step * 0.6;
  for (var lx = Math.ceil(x0 / major) * major; lx <= x1 + 1e-9; lx += major) {
    var l = makeLabel(fmt(lx, 0), labelH);
    l.position.set(lx, y0 - labelH, z);
    this.scene.add(l);
  }
  for (var ly = Math.ceil(y0 / major) * major; ly <= y1 + 1e-9; ly += major) {
    var m = makeLabel(fmt(ly, 0), labelH);
    m.position.set(x0 - 1.5 * labelH, ly, z);
    this.scene.add(m);
  }
  var axisLength = Math.max(2 * step, 0.5 * size.z);
  var axes = new THREE.AxesHelper(axisLength);
  axes.position.copy(lo);
  this.scene.add(axes);
  ['x', 'y', 'z'].forEach(function (name, i) {
    var a = makeLabel(name, labelH, ['#c62828', '#2e7d32', '#1565c0'][i]);
    a.position.copy(lo);
    a.position.setComponent(i, lo.getComponent(i) + axisLength + labelH);
    self.scene.add(a);
  });
  window.addEventListener('resize', function () {
    self.camera.aspect = host.clientWidth / host.clientHeight;
    self.camera.updateProjectionMatrix();
    self.renderer.setSize(host.clientWidth, host.clientHeight);
    self.render();
  });
  this.host = host;
}
Viewer.prototype.render = function () { this.renderer.render(this.scene, this.camera); };
Viewer.prototype.add = function (object) { this.scene.add(object); return object; };
/// A click (a press and release within a few pixels, not a drag) at client coordinates.
Viewer.prototype.onClick = function (handler) {
  var down = null, canvas = this.renderer.domElement;
  canvas.addEventListener('pointerdown', function (e) { down = [e.clientX, e.clientY]; });
  canvas.addEventListener('pointerup', function (e) {
    if (down && Math.abs(e.clientX - down[0]) + Math.abs(e.clientY - down[1]) < 5) handler(e);
    down = null;
  });
};
/// The objects of `object` under the pointer, nearest the ray first.
Viewer.prototype.pick = function (event, object, threshold) {
  var r = this.renderer.domElement.getBoundingClientRect();
  var ndc = new THREE.Vector2(((event.clientX - r.left) / r.width) * 2 - 1,
                              -((event.clientY - r.top) / r.height) * 2 + 1);
  var ray = new THREE.Raycaster();
  ray.params.Points.threshold = threshold;
  ray.setFromCamera(ndc, this.camera);
  var hits = ray.intersectObject(object);
  hits.sort(function (a, b) { return a.distanceToRay - b.distanceToRay; });
  return hits;
};
/// Client coordinates of a world point (the browser test clicks there).
Viewer.prototype.project = function (x, y, z) {
  var v = new THREE.Vector3(x, y, z).project(this.camera);
  var r = this.renderer.domElement.getBoundingClientRect();
  return [r.left + (v.x + 1) / 2 * r.width, r.top + (1 - v.y) / 2 * r.height];
};

/// A slider in the side panel that hides everything of `objects` above a height (to look under
/// a ceiling or a canopy); window.poiplanCutAbove(z) sets it.
function heightCut(viewer, objects, lo, hi) {
  viewer.renderer.localClippingEnabled = true;
  var plane = new THREE.Plane(new THREE.Vector3(0, 0, -1), hi + 1);
  objects.forEach(function (o) { o.material.clippingPlanes = [plane]; });
  var row = el('div', { 'class': 'row' }), label = el('span', {}, '');
  var range = el('input', { type: 'range', min: lo, max: hi + 0.01, step: 0.05, value: hi + 0.01 });
  function set(z) {
    range.value = z;
    plane.constant = +z;
    label.textContent = +z > hi ? 'obstacles: all heights' : 'obstacles below z = ' + fmt(+z) + ' m';
    viewer.render();
  }
  range.addEventListener('input', function () { set(range.value); });
  row.appendChild(range);
  row.appendChild(label);
  Side.box.appendChild(row);
  set(hi + 0.01);
  window.poiplanCutAbove = set;
}
/// Points with per-point colours.
function pointCloud(positions, colours, size) {
  var g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  g.setAttribute('color', new THREE.BufferAttribute(colours, 3));
  return new THREE.Points(g, new THREE.PointsMaterial({ size: size, vertexColors: THREE.VertexColors }));
}
/// Colours of points by height over [lo, hi].
function heightColours(positions, lo, hi) {
  var n = positions.length / 3, c = new Float32Array(3 * n), span = Math.max(hi - lo, 1e-9);
  for (var i = 0; i < n; ++i) {
    var k = ramp('height', (positions[3 * i + 2] - lo) / span);
    c[3 * i] = k[0]; c[3 * i + 1] = k[1]; c[3 * i + 2] = k[2];
  }
  return c;
}
/// A polyline through [[x, y, z], ...] (or a flat array), one colour or per-vertex colours.
function polyline(points, colour, colours, dashed) {
  var flat = points.length && points[0].length === 3 ? [].concat.apply([], points) : points;
  var g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(flat, 3));
  var mat;
  if (colours) {
    g.setAttribute('color', new THREE.Float32BufferAttribute(colours, 3));
    mat = new THREE.LineBasicMaterial({ vertexColors: THREE.VertexColors, linewidth: 2 });
  } else if (dashed) {
    mat = new THREE.LineDashedMaterial({ color: colour, dashSize: dashed, gapSize: dashed * 0.6 });
  } else {
    mat = new THREE.LineBasicMaterial({ color: colour, linewidth: 2 });
  }
  var line = new THREE.Line(g, mat);
  if (dashed) line.computeLineDistances();
  return line;
}
/// A tube of `radius` through every `step`-th point of a flat x, y, z array (WebGL draws lines
/// one pixel wide); colours: one [r, g, b] per kept point, else one colour.
function tube(flat, radius, step, colour, colours) {
  var pts = [], keep = [];
  for (var i = 0; i < flat.length / 3; i += step) keep.push(i);
  if (keep[keep.length - 1] !== flat.length / 3 - 1) keep.push(flat.length / 3 - 1);
  keep.forEach(function (i) { pts.push(new THREE.Vector3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2])); });
  if (pts.length < 2) return new THREE.Group();
  var radial = 6, segs = pts.length - 1;
  var geo = new THREE.TubeBufferGeometry(new THREE.CatmullRomCurve3(pts, false, 'centripetal'), segs, radius, radial, false);
  var mat;
  if (colours) {
    var c = new Float32Array(3 * (segs + 1) * (radial + 1));
    for (var k = 0; k <= segs; ++k)
      for (var r = 0; r <= radial; ++r) c.set(colours(keep[k]), 3 * (k * (radial + 1) + r));
    geo.setAttribute('color', new THREE.BufferAttribute(c, 3));
    mat = new THREE.MeshLambertMaterial({ vertexColors: THREE.VertexColors });
  } else {
    mat = new THREE.MeshLambertMaterial({ color: colour });
  }
  return new THREE.Mesh(geo, mat);
}
function sphere(p, radius, colour) {
  var m = new THREE.Mesh(new THREE.SphereBufferGeometry(radius, 16, 12),
                         new THREE.MeshLambertMaterial({ color: colour }));
  m.position.set(p[0], p[1], p[2]);
  return m;
}
/// Cubes of edge `size` at packed centres, one draw call.
function voxelBoxes(centres, size, colour, opacity) {
  var n = centres.length / 3;
  var mesh = new THREE.InstancedMesh(new THREE.BoxBufferGeometry(size, size, size),
      new THREE.MeshLambertMaterial({ color: colour, transparent: opacity < 1, opacity: opacity }), n);
  var m = new THREE.Matrix4();
  for (var i = 0; i < n; ++i) {
    m.makeTranslation(centres[3 * i], centres[3 * i + 1], centres[3 * i + 2]);
    mesh.setMatrixAt(i, m);
  }
  mesh.instanceMatrix.needsUpdate = true;
  return mesh;
}
/// Sets the ready flag after the first frame is drawn.
function ready(viewer, counts) {
  if (viewer) viewer.render();
  requestAnimationFrame(function () {
    counts.kind = DATA.kind;
    counts.errors = window.poiplanErrors.length;
    counts.ready_ms = Math.round(performance.now());  // since the navigation started
    window.poiplanReady = counts;
  });
}
)js";

const char* const kPlan = R"js((function () {
var b = DATA.bounds, v = new Viewer(b);
window.poiplanViewer = v;
var zlo = b.min[2], zhi = b.max[2];

var pts = decodePoints(DATA.points);
var cloud = v.add(pointCloud(pts, heightColours(pts, zlo, zhi), Math.max(0.05, 0.7 * DATA.voxel_size)));
var vox = decodePoints(DATA.voxels);
var boxes = v.add(voxelBoxes(vox, DATA.voxel_size * 0.96, 0x8d6e63, 0.8));

// The distance slice: one texel a cell, red near an obstacle to blue at the band, grey invalid.
var slice = null;
if (DATA.slice) {
  var s = DATA.slice, bytes = decodeBase64(s.b64), rgba = new Uint8Array(4 * s.nx * s.ny);
  for (var i = 0; i < s.nx * s.ny; ++i) {
    var c = bytes[i] === 255 ? [0.62, 0.62, 0.62] : ramp('distance', bytes[i] / 254);
    rgba[4 * i] = 255 * c[0]; rgba[4 * i + 1] = 255 * c[1]; rgba[4 * i + 2] = 255 * c[2]; rgba[4 * i + 3] = 255;
  }
  var tex = new THREE.DataTexture(rgba, s.nx, s.ny, THREE.RGBAFormat);
  tex.magFilter = THREE.NearestFilter;
  tex.needsUpdate = true;
  slice = new THREE.Mesh(new THREE.PlaneBufferGeometry(s.nx * s.cell, s.ny * s.cell),
      new THREE.MeshBasicMaterial({ map: tex, side: THREE.DoubleSide, transparent: true, opacity: 0.85 }));
  slice.position.set(s.min_x + s.nx * s.cell / 2, s.min_y + s.ny * s.cell / 2, s.z);
  v.add(slice);
}

// POIs: within the band of the trajectory, or beyond it.
var band = [], beyond = [];
DATA.pois.forEach(function (p) { (p[3] ? beyond : band).push(p[0], p[1], p[2]); });
function poiCloud(list, colour) {
  var c = new THREE.Color(colour), cols = new Float32Array(list.length);
  for (var i = 0; i < list.length; i += 3) { cols[i] = c.r; cols[i + 1] = c.g; cols[i + 2] = c.b; }
  return v.add(pointCloud(new Float32Array(list), cols, 0.16));
}
var poiBand = poiCloud(band, 0xd81b60), poiBeyond = poiCloud(beyond, 0x00acc1);

var tubeRadius = Math.max(0.03, v.gridStep * 0.025);
var search = DATA.search.length ? v.add(tube([].concat.apply([], DATA.search), 0.7 * tubeRadius, 1, 0xff9800)) : null;

// The trajectory, coloured by speed, and its samples (clickable).
var S = DATA.samples, n = S.length, vmax = 1e-9;
S.forEach(function (r) { vmax = Math.max(vmax, norm3(r, 4)); });
var tp = new Float32Array(3 * n), tc = new Float32Array(3 * n);
S.forEach(function (r, i) {
  tp[3 * i] = r[1]; tp[3 * i + 1] = r[2]; tp[3 * i + 2] = r[3];
  var c = ramp('speed', norm3(r, 4) / vmax);
  tc[3 * i] = c[0]; tc[3 * i + 1] = c[1]; tc[3 * i + 2] = c[2];
});
var traj = n ? v.add(tube(tp, tubeRadius, 5, null, function (i) { return [tc[3 * i], tc[3 * i + 1], tc[3 * i + 2]]; })) : null;
var samples = v.add(pointCloud(tp, tc, 2.6 * tubeRadius));

v.add(sphere(DATA.start, 0.25, 0x2e7d32));
v.add(sphere(DATA.goal, 0.25, 0xc62828));
var marker = v.add(sphere([0, 0, 0], 0.14, 0x000000));
marker.visible = false;

Side.heading('Layers');
Side.layer('scene points' + sampled(DATA.points.n, DATA.points_total),
           rampCss('height'), cloud, v, DATA.points.n);
Side.layer('occupied voxels within ' + fmt(DATA.voxel_radius, 1) + ' m of the path', '#8d6e63', boxes, v, DATA.voxels.n);
if (slice) Side.layer('distance slice at z = ' + fmt(DATA.slice.z) + ' m', rampCss('distance'), slice, v, undefined, false);
Side.layer('POIs within the band of the paths', '#d81b60', poiBand, v, band.length / 3);
Side.layer('POIs beyond the band', '#00acc1', poiBeyond, v, beyond.length / 3);
if (search) Side.layer('search path', '#ff9800', search, v, DATA.search.length);
if (traj) Side.layer('trajectory (colour: speed)', rampCss('speed'), traj, v);
Side.layer('trajectory samples, 0.01 s apart (click one)', rampCss('speed'), samples, v, n);
Side.layer('start', '#2e7d32');
Side.layer('goal', '#c62828');
heightCut(v, [cloud, boxes], zlo, zhi);
Side.colourBar('height (points)', 'height', zlo, zhi, 'm');
Side.colourBar('speed (trajectory)', 'speed', 0, vmax, 'm/s');
if (slice) Side.colourBar('distance (slice; grey: no value)', 'distance', 0, DATA.slice.max_distance, 'm');
Side.text('scale', 'grid: ' + v.gridStep + ' m squares, labels every ' + 5 * v.gridStep + ' m; axes x red, y green, z blue');
Side.heading('Sample');
var info = Side.text('pick', 'click a trajectory sample');
Side.heading('Run');
Side.facts(DATA.facts);

function showSample(i) {
  var r = S[i];
  info.textContent = 'sample ' + i + ' of ' + n + '\nt          ' + fmt(r[0], 3) + ' s\nposition   ' +
      fmt(r[1]) + ', ' + fmt(r[2]) + ', ' + fmt(r[3]) + ' m\nspeed      ' + fmt(norm3(r, 4)) +
      ' m/s\nacceleration ' + fmt(norm3(r, 7)) + ' m/s^2\nclearance  ' + fmt(r[10]) + ' m';
  marker.position.set(r[1], r[2], r[3]);
  marker.visible = true;
  v.render();
  window.poiplanPicked = { index: i, t: r[0], speed: norm3(r, 4), acceleration: norm3(r, 7), clearance: r[10] };
}
v.onClick(function (e) {
  var hits = v.pick(e, samples, 0.25);
  if (hits.length) showSample(hits[0].index);
});
window.poiplanSampleOnScreen = function (i) { return v.project(S[i][1], S[i][2], S[i][3]); };
ready(v, { points: DATA.points.n, voxels: DATA.voxels.n, pois: DATA.pois.length,
           pois_band: band.length / 3, pois_beyond: beyond.length / 3, samples: n,
           search: DATA.search.length, slice: slice ? 1 : 0 });
})();
)js";

const char* const kFlight = R"js((function () {
var b = DATA.bounds, v = new Viewer(b);
window.poiplanViewer = v;
var zlo = b.min[2], zhi = b.max[2];

var vox = decodePoints(DATA.voxels);
var map = v.add(pointCloud(vox, heightColours(vox, zlo, zhi), Math.max(0.06, DATA.voxel_size)));
var truthPts = decodePoints(DATA.points), grey = new Float32Array(truthPts.length).fill(0.72);
var truth = v.add(pointCloud(truthPts, grey, 0.04));

var S = DATA.samples, n = S.length, vmax = 1e-9;
S.forEach(function (r) { vmax = Math.max(vmax, norm3(r, 4)); });
var fp = [], fc = [], rp = [];
S.forEach(function (r) {
  fp.push(r[1], r[2], r[3]);
  rp.push(r[7], r[8], r[9]);
  var c = ramp('speed', norm3(r, 4) / vmax);
  fc.push(c[0], c[1], c[2]);
});
var flown = n ? v.add(tube(fp, Math.max(0.03, v.gridStep * 0.025), 10, null, function (i) { return fc.slice(3 * i, 3 * i + 3); })) : null;
var reference = n ? v.add(polyline(rp, 0x424242, null, 0.3)) : null;

// Replan points: successful green, failed red (and listed with their message).
var ok = [], failed = [];
DATA.replans.forEach(function (r) { (r.ok ? ok : failed).push(r.p[0], r.p[1], r.p[2]); });
function cloudOf(list, colour, size) {
  var c = new THREE.Color(colour), cols = new Float32Array(list.length);
  for (var i = 0; i < list.length; i += 3) { cols[i] = c.r; cols[i + 1] = c.g; cols[i + 2] = c.b; }
  return v.add(pointCloud(new Float32Array(list), cols, size));
}
var okCloud = cloudOf(ok, 0x2e7d32, 0.22), failedCloud = cloudOf(failed, 0xd50000, 0.4);
v.add(sphere(DATA.start, 0.3, 0x2e7d32));
v.add(sphere(DATA.goal, 0.3, 0xc62828));

// The vehicle and its sensor's view: a frustum for a camera, the scanned band for a LiDAR.
var vehicle = new THREE.Group();
vehicle.add(new THREE.Mesh(new THREE.BoxBufferGeometry(0.5, 0.5, 0.12),
                           new THREE.MeshLambertMaterial({ color: 0x212121 })));
var nose = new THREE.Mesh(new THREE.ConeBufferGeometry(0.12, 0.4, 12), new THREE.MeshLambertMaterial({ color: 0xff6f00 }));
nose.rotation.z = -Math.PI / 2;
nose.position.x = 0.4;
vehicle.add(nose);
var C = DATA.cone, deg = Math.PI / 180, segs = [], R = C.range;
function dir(az, el) { return [R * Math.cos(el) * Math.cos(az), R * Math.cos(el) * Math.sin(az), R * Math.sin(el)]; }
var h = C.fov_h * deg / 2, e0 = C.el_min * deg, e1 = C.el_max * deg;
if (C.lidar) {
  for (var k = 0; k < 24; ++k) {
    var a0 = k / 24 * 2 * Math.PI, a1 = (k + 1) / 24 * 2 * Math.PI;
    [e0, e1].forEach(function (e) { segs.push.apply(segs, dir(a0, e).concat(dir(a1, e))); });
    if (k % 3 === 0) segs.push.apply(segs, dir(a0, e0).concat(dir(a0, e1)));
  }
} else {
  var corners = [dir(-h, e0), dir(h, e0), dir(h, e1), dir(-h, e1)];
  corners.forEach(function (c, i) {
    segs.push(0, 0, 0, c[0], c[1], c[2]);
    var d = corners[(i + 1) % 4];
    segs.push(c[0], c[1], c[2], d[0], d[1], d[2]);
  });
}
var coneGeo = new THREE.BufferGeometry();
coneGeo.setAttribute('position', new THREE.Float32BufferAttribute(segs, 3));
var cone = new THREE.LineSegments(coneGeo, new THREE.LineBasicMaterial({ color: 0xff6f00 }));
vehicle.add(cone);
v.add(vehicle);

Side.heading('Layers');
Side.layer('final map: occupied voxels' + sampled(DATA.voxels.n, DATA.voxels_total),
           rampCss('height'), map, v, DATA.voxels.n);
Side.layer('true obstacles (scene points' + sampled(DATA.points.n, DATA.points_total) + ')',
           '#b8b8b8', truth, v, DATA.points.n);
if (flown) Side.layer('flown path (colour: speed)', rampCss('speed'), flown, v, n);
if (reference) Side.layer('reference (dashed)', '#424242', reference, v);
Side.layer('replans', '#2e7d32', okCloud, v, ok.length / 3);
Side.layer('failed replans', '#d50000', failedCloud, v, failed.length / 3);
Side.layer('vehicle and ' + (C.lidar ? 'LiDAR' : 'camera') + ' view (' + fmt(R, 1) + ' m)', '#ff6f00', vehicle, v);
Side.layer('start', '#2e7d32');
Side.layer('goal', '#c62828');
heightCut(v, [map, truth], zlo, zhi);
Side.colourBar('height (map)', 'height', zlo, zhi, 'm');
Side.colourBar('speed (flown)', 'speed', 0, vmax, 'm/s');
Side.text('scale', 'grid: ' + v.gridStep + ' m squares, labels every ' + 5 * v.gridStep + ' m');
Side.heading('Vehicle');
var info = Side.text('pick', '');
Side.heading('Failed replans (' + failed.length / 3 + ')');

var bar = el('div', { id: 'timebar' });
var play = el('button', {}, 'play');
var slider = el('input', { type: 'range', min: 0, max: Math.max(0, n - 1), value: 0, step: 1 });
var clock = el('span', {}, '');
bar.appendChild(play); bar.appendChild(slider); bar.appendChild(clock);
document.body.appendChild(bar);

function showStep(i) {
  if (!n) return;
  i = Math.max(0, Math.min(n - 1, i | 0));
  var r = S[i];
  vehicle.position.set(r[1], r[2], r[3]);
  vehicle.rotation.set(0, 0, r[10]);
  slider.value = i;
  clock.textContent = 't = ' + fmt(r[0], 2) + ' s';
  info.textContent = 't          ' + fmt(r[0], 2) + ' s\nposition   ' + fmt(r[1]) + ', ' + fmt(r[2]) + ', ' +
      fmt(r[3]) + ' m\nspeed      ' + fmt(norm3(r, 4)) + ' m/s\nyaw        ' + fmt(r[10] / deg, 0) +
      ' deg\nclearance  ' + fmt(r[11]) + ' m';
  window.poiplanStep = { index: i, t: r[0], x: r[1], y: r[2], z: r[3] };
  v.render();
}
function stepAt(t) {
  var lo = 0, hi = n - 1;
  while (lo < hi) { var mid = (lo + hi) >> 1; if (S[mid][0] < t) lo = mid + 1; else hi = mid; }
  return lo;
}
slider.addEventListener('input', function () { showStep(+slider.value); });
var playing = null;
play.addEventListener('click', function () {
  if (playing) { cancelAnimationFrame(playing); playing = null; play.textContent = 'play'; return; }
  play.textContent = 'pause';
  var t0 = performance.now(), s0 = n ? S[+slider.value][0] : 0;
  function tick(now) {
    var i = stepAt(s0 + 2 * (now - t0) / 1000);
    showStep(i);
    if (i >= n - 1) { playing = null; play.textContent = 'play'; return; }
    playing = requestAnimationFrame(tick);
  }
  playing = requestAnimationFrame(tick);
});
DATA.replans.forEach(function (r) {
  if (r.ok) return;
  var d = el('div', { 'class': 'failed' }, 't = ' + fmt(r.t, 2) + ' s: ' + r.event + (r.message ? ': ' + r.message : ''));
  d.addEventListener('click', function () { showStep(stepAt(r.t)); });
  Side.box.appendChild(d);
});
Side.heading('Run');
Side.facts(DATA.facts);
window.poiplanShowStep = showStep;
showStep(Math.floor(n / 3));
ready(v, { voxels: DATA.voxels.n, points: DATA.points.n, samples: n, replans: DATA.replans.length, replans_ok: ok.length / 3,
           replans_failed: failed.length / 3 });
})();
)js";

const char* const kBench = R"js((function () {
document.body.className = 'bench';
/// RFC 4180 CSV: quoted fields may hold commas, quotes ("") and line breaks.
function parseCsv(text) {
  var rows = [], row = [], field = '', q = false;
  for (var i = 0; i < text.length; ++i) {
    var c = text[i];
    if (q) {
      if (c === '"') { if (text[i + 1] === '"') { field += '"'; ++i; } else q = false; }
      else field += c;
    } else if (c === '"') q = true;
    else if (c === ',') { row.push(field); field = ''; }
    else if (c === '\n' || c === '\r') {
      if (c === '\r' && text[i + 1] === '\n') ++i;
      row.push(field); rows.push(row); row = []; field = '';
    } else field += c;
  }
  if (field !== '' || row.length) { row.push(field); rows.push(row); }
  return rows;
}
var table = parseCsv(DATA.csv), header = table[0] || [], rows = [];
table.slice(1).forEach(function (r) {
  if (r.length < 2) return;
  var o = {};
  header.forEach(function (h, i) { o[h] = r[i] === undefined ? '' : r[i]; });
  rows.push(o);
});
function num(r, key) { var x = parseFloat(r[key]); return isFinite(x) ? x : null; }
// A scene's description ("forest (medium): 7 cylinders, ...; 12 x 12 x 4 m, seed 7; ...") varies
// with its seed; trials group by the generator and the size.
function sceneGroup(r) {
  var d = r.scene || '', size = d.match(/[0-9.]+ x [0-9.]+ x [0-9.]+ m/);
  return (d.split(':')[0].trim() || 'scene') + (size ? ', ' + size[0] : '');
}
var configs = [], scenes = [];
rows.forEach(function (r) {
  if (configs.indexOf(r.config) < 0) configs.push(r.config);
  if (scenes.indexOf(sceneGroup(r)) < 0) scenes.push(sceneGroup(r));
});
var palette = ['#1565c0', '#ef6c00', '#2e7d32', '#6a1b9a', '#c62828', '#00838f', '#5d4037', '#ad1457'];
var view = document.getElementById('view'), side = document.getElementById('side');
var METRICS = [['min_clearance', 'min clearance [m]'], ['mean_clearance', 'mean clearance [m]'],
               ['planning_ms', 'planning time [ms]'], ['loops', 'loops']].filter(function (m) {
  return header.indexOf(m[0]) >= 0;
});
var SVG = 'http://www.w3.org/2000/svg';
function svg(tag, attrs, text) {
  var e = document.createElementNS(SVG, tag);
  for (var k in attrs) e.setAttribute(k, attrs[k]);
  if (text !== undefined) e.textContent = text;
  return e;
}
function quantile(sorted, p) {
  var i = (sorted.length - 1) * p, lo = Math.floor(i), hi = Math.ceil(i);
  return sorted[lo] + (sorted[hi] - sorted[lo]) * (i - lo);
}
var drawn = 0, charts = 0;
/// One box plot: a box per configuration (quartiles, median, whiskers to the farthest value
/// within 1.5 IQR) over the successful trials, and every trial as a point (red: not success).
function boxPlot(parent, list, key, label) {
  var W = 90 + 80 * configs.length, H = 260, L = 56, T = 24, B = 46, ph = H - T - B;
  var s = svg('svg', { width: W, height: H, 'class': 'chart' });
  s.appendChild(svg('text', { x: 8, y: 15, 'font-weight': 'bold' }, label));
  var vals = [];
  list.forEach(function (r) { var x = num(r, key); if (x !== null) vals.push(x); });
  var lo = Math.min.apply(null, vals.concat([0])), hi = Math.max.apply(null, vals.concat([1e-9]));
  var step = niceStep((hi - lo) / 5 || 1);
  lo = Math.floor(lo / step) * step; hi = Math.ceil(hi / step) * step || step;
  function Y(x) { return T + ph - (x - lo) / (hi - lo) * ph; }
  for (var t = lo; t <= hi + step / 2; t += step) {
    s.appendChild(svg('line', { x1: L, x2: W - 8, y1: Y(t), y2: Y(t), stroke: '#eee' }));
    s.appendChild(svg('text', { x: L - 4, y: Y(t) + 4, 'text-anchor': 'end' }, fmt(t, step < 1 ? 2 : 0)));
  }
  configs.forEach(function (c, ci) {
    var cx = L + 40 + 80 * ci, colour = palette[ci % palette.length];
    var mine = list.filter(function (r) { return r.config === c; });
    var good = mine.filter(function (r) { return r.status === 'success' && num(r, key) !== null; })
                   .map(function (r) { return num(r, key); }).sort(function (a, b) { return a - b; });
    if (good.length) {
      var q1 = quantile(good, 0.25), q2 = quantile(good, 0.5), q3 = quantile(good, 0.75), iqr = q3 - q1;
      var wlo = good.filter(function (x) { return x >= q1 - 1.5 * iqr; })[0];
      var whi = good.filter(function (x) { return x <= q3 + 1.5 * iqr; }).pop();
      s.appendChild(svg('line', { x1: cx, x2: cx, y1: Y(wlo), y2: Y(whi), stroke: colour }));
      s.appendChild(svg('rect', { x: cx - 22, y: Y(q3), width: 44, height: Math.max(1, Y(q1) - Y(q3)),
                                  fill: colour, 'fill-opacity': 0.18, stroke: colour }));
      s.appendChild(svg('line', { x1: cx - 22, x2: cx + 22, y1: Y(q2), y2: Y(q2), stroke: colour, 'stroke-width': 2.5 }));
    }
    mine.forEach(function (r) {
      var x = num(r, key);
      if (x === null) return;
      var jitter = ((+r.trial * 0.618034) % 1 - 0.5) * 30;
      var p = svg('circle', { cx: cx + jitter, cy: Y(x), r: 3, 'class': 'pt', 'data-trial': r.trial,
                              fill: r.status === 'success' ? colour : '#d50000', 'fill-opacity': 0.75 });
      p.appendChild(svg('title', {}, c + ', trial ' + r.trial + ' (' + r.status + '): ' + x));
      p.addEventListener('click', function () { highlight(r); });
      s.appendChild(p);
      ++drawn;
    });
    var name = c.length > 13 ? c.slice(0, 12) + '\u2026' : c;
    s.appendChild(svg('text', { x: cx, y: H - B + 16, 'text-anchor': 'middle' }, name));
    s.appendChild(svg('text', { x: cx, y: H - B + 30, 'text-anchor': 'middle', fill: '#777' },
                      good.length + '/' + mine.length + ' ok'));
  });
  parent.appendChild(s);
  ++charts;
}
scenes.forEach(function (sc) {
  view.appendChild(el('h3', { style: 'margin: 8px' }, sc));
  var box = el('div', { 'class': 'charts' });
  var list = rows.filter(function (r) { return sceneGroup(r) === sc; });
  METRICS.forEach(function (m) { boxPlot(box, list, m[0], m[1]); });
  view.appendChild(box);
});

// The table: a useful subset of trials.csv's columns (all with the check box), sortable.
var SHOWN = ['config', 'trial', 'scene_seed', 'query_seed', 'status', 'loops', 'planning_ms', 'search_ms',
             'optimize_ms', 'path_length', 'min_clearance', 'mean_clearance', 'pois', 'max_speed', 'message']
            .filter(function (h) { return header.indexOf(h) >= 0; });
var all = false, sortKey = null, sortDir = 1;
var tableBox = el('div');
side.appendChild(el('h3', { style: 'margin: 8px' }, 'Trials (' + rows.length + '): click a column to sort'));
var allBox = el('label', { style: 'margin: 8px' });
var allCheck = el('input', { type: 'checkbox' });
allBox.appendChild(allCheck);
allBox.appendChild(document.createTextNode(' all ' + header.length + ' columns'));
side.appendChild(allBox);
side.appendChild(tableBox);
allCheck.addEventListener('change', function () { all = allCheck.checked; drawTable(); });
var highlighted = null;
function highlight(r) { highlighted = r; drawTable(); }
function drawTable() {
  var cols = all ? header : SHOWN;
  var t = el('table', { 'class': 'trials', id: 'trials' }), head = el('tr');
  cols.forEach(function (h) {
    var th = el('th', {}, h + (sortKey === h ? (sortDir > 0 ? ' \u25b2' : ' \u25bc') : ''));
    th.addEventListener('click', function () {
      sortDir = sortKey === h ? -sortDir : 1;
      sortKey = h;
      drawTable();
    });
    head.appendChild(th);
  });
  t.appendChild(head);
  var sorted = rows.slice();
  if (sortKey) {
    sorted.sort(function (a, b) {
      var x = num(a, sortKey), y = num(b, sortKey);
      if (x !== null && y !== null) return sortDir * (x - y);
      if (x !== null || y !== null) return x !== null ? -1 : 1;
      return sortDir * String(a[sortKey]).localeCompare(String(b[sortKey]));
    });
  }
  sorted.forEach(function (r) {
    var tr = el('tr', highlighted === r ? { 'class': 'hl' } : {});
    cols.forEach(function (h) {
      var x = num(r, h), isNum = x !== null && /^[-+0-9.eE]+$/.test(r[h]);
      tr.appendChild(el('td', isNum ? {} : { 'class': 's' }, isNum ? String(+x.toPrecision(6)) : r[h]));
    });
    t.appendChild(tr);
  });
  tableBox.innerHTML = '';
  tableBox.appendChild(t);
  window.poiplanTableOrder = sorted.map(function (r) { return r.config + '#' + r.trial; });
}
drawTable();
var factsBox = el('div', { style: 'margin: 8px' });
side.appendChild(factsBox);
Side.box = factsBox;
Side.facts(DATA.facts);
ready(null, { trials: rows.length, configs: configs.length, scenes: scenes.length, charts: charts,
              points: drawn });
})();
)js";

}  // namespace poiplan::render::view_page
