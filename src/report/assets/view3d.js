// vantage view3d.html: the audit in 3D (three.js, inline). The scene arrives as one base64 buffer
// (report/view3d.hpp): uint16 quantised positions, uint32 faces, uint16 count and GSD (mm) per
// face, and when measured uint16 revisit bin and reconstructability q per face. Coordinates are the local ENU frame (x east, y north, z up) shifted to the scene's
// centre so that float32 keeps centimetres. URL hash options (for links and tests):
// view=top|oblique|camera:K, colour=count|gsd|revisit|recon, shade=off, frusta=off, probe=x,y,z;x,y,z… (local
// metres: the page writes where each point lands in the view, as fractions of its width and
// height, into body[data-probe]).
(function () {
  'use strict';
  var body = document.body;
  function $(id) { return document.getElementById(id); }
  function el(tag, cls, parent, text) {
    var e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }
  function message(text) {
    var m = $('v3d-message');
    m.textContent = text;
    m.hidden = false;
  }
  var spec = JSON.parse($('v3d-spec').textContent);
  var hash = {};
  location.hash.replace(/^#/, '').split('&').forEach(function (kv) {
    var p = kv.split('=');
    if (p[0]) hash[p[0]] = p.length > 1 ? decodeURIComponent(p[1]) : '1';
  });
  $('v3d-title').textContent = spec.title;
  var note = spec.faces + ' triangles' + (spec.decimation ? ' (decimated from ' + spec.source_triangles + ': ' + spec.decimation + ')' : '') +
    ', ' + spec.cameras.length + ' cameras' + (spec.crs ? ', ' + spec.crs : '') + '. Press H for the keys.';
  $('v3d-note').textContent = note;
  if (typeof THREE === 'undefined' || !THREE.OrbitControls) {
    message('three.js did not load: the 3D view cannot be shown.');
    return;
  }

  // --- the buffer -------------------------------------------------------------------------
  var raw = atob($('v3d-buffer').textContent.trim());
  var bytes = new Uint8Array(raw.length);
  for (var i = 0; i < raw.length; ++i) bytes[i] = raw.charCodeAt(i);
  var V = spec.vertices, F = spec.faces;
  var q = new Uint16Array(bytes.buffer, 0, 3 * V);
  var idx = new Uint32Array(bytes.buffer, spec.index_offset, 3 * F);
  var cnt = new Uint16Array(bytes.buffer, spec.count_offset, F);
  var gsdmm = new Uint16Array(bytes.buffer, spec.gsd_offset, F);
  var RV = spec.revisit, RQ = spec.recon;
  var revbin = RV ? new Uint16Array(bytes.buffer, RV.offset, F) : null;
  var reconq = RQ ? new Uint16Array(bytes.buffer, RQ.offset, F) : null;
  var o = spec.origin, st = spec.step;
  var centre = [o[0] + st[0] * 32767.5, o[1] + st[1] * 32767.5, o[2] + st[2] * 32767.5];
  var half = [st[0] * 32767.5, st[1] * 32767.5, st[2] * 32767.5];
  var R = Math.max(1, Math.sqrt(half[0] * half[0] + half[1] * half[1] + half[2] * half[2]));
  function local(p) { return new THREE.Vector3(p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]); }

  var positions = new Float32Array(9 * F), colours = new Uint8Array(9 * F);
  for (var f = 0; f < F; ++f)
    for (var k = 0; k < 3; ++k) {
      var v = idx[3 * f + k];
      for (var a = 0; a < 3; ++a) positions[9 * f + 3 * k + a] = q[3 * v + a] * st[a] + o[a] - centre[a];
    }
  function rgb(h) { return [parseInt(h.substr(1, 2), 16), parseInt(h.substr(3, 2), 16), parseInt(h.substr(5, 2), 16)]; }
  var C = spec.counts, countRGB = C.colours.map(rgb), neverRGB = rgb(C.never_seen), neutralRGB = rgb(C.neutral);
  var G = spec.gsd, gsdRGB = G ? G.stops.map(rgb) : [];
  var reconRGB = RQ ? RQ.stops.map(rgb) : [], missingRGB = RQ ? rgb(RQ.missing) : null;
  function faceColour(f, mode) {
    var c = cnt[f];
    if (c === 0xffff) return neutralRGB;
    if (c === 0) return neverRGB;
    if (mode === 'revisit') {
      // revisit.png: bin b in the count palette's colour b; not seen over the horizon as never seen.
      var b = revbin[f];
      if (b === 0xffff) return neutralRGB;
      return b === 0 ? neverRGB : countRGB[Math.min(b, countRGB.length) - 1];
    }
    if (mode === 'recon') {
      // reconstructability.png: q on the 256-step ramp from lo to hi (clamped), under 2 views magenta.
      var v = reconq[f];
      if (v === 0xffff) return missingRGB;
      var u = Math.min(1, Math.max(0, (v * RQ.unit - RQ.lo) / Math.max(1e-9, RQ.hi - RQ.lo)));
      return reconRGB[Math.floor(u * 255 + 0.5)];
    }
    if (mode === 'gsd') {
      var g = gsdmm[f];
      if (g === 0xffff) return neutralRGB;
      var t = Math.min(1, Math.max(0, (g / 10 - G.lo_cm) / Math.max(1e-9, G.hi_cm - G.lo_cm)));
      return gsdRGB[Math.round(t * (gsdRGB.length - 1))];
    }
    return countRGB[Math.min(c, countRGB.length) - 1];
  }

  // --- the scene --------------------------------------------------------------------------
  var view = $('v3d-view');
  // The context made here rather than by three.js, which logs an error when it cannot: a browser
  // without WebGL gets a message instead.
  var canvas = document.createElement('canvas'), attrs = { antialias: true, preserveDrawingBuffer: true };
  var gl = canvas.getContext('webgl', attrs) || canvas.getContext('experimental-webgl', attrs);
  if (!gl) {
    message('WebGL is not available in this browser: the 3D view needs it (the 2D maps of the report do not).');
    body.dataset.ready = 'no-webgl';
    return;
  }
  var renderer = new THREE.WebGLRenderer({ canvas: canvas, context: gl });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xf4f4f4);
  view.appendChild(renderer.domElement);
  var scene = new THREE.Scene();
  var camera = new THREE.PerspectiveCamera(45, 1, R / 2000, R * 40);
  camera.up.set(0, 0, 1);
  var controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.screenSpacePanning = true;
  controls.enableKeys = false;
  // Mostly ambient: a lit face keeps close to its legend colour (a face up gets 0.75 + 0.24), the
  // sun only tells the walls and slopes apart.
  scene.add(new THREE.AmbientLight(0xffffff, 0.75));
  var sun = new THREE.DirectionalLight(0xffffff, 0.3);
  sun.position.set(-0.5, 0.6, 1);  // from the north-west, as the 2D maps' hillshade
  scene.add(sun);

  var geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  var colourAttr = new THREE.BufferAttribute(colours, 3, true);
  geometry.setAttribute('color', colourAttr);
  var lit = new THREE.MeshLambertMaterial({ vertexColors: THREE.VertexColors, flatShading: true, side: THREE.DoubleSide });
  var flat = new THREE.MeshBasicMaterial({ vertexColors: THREE.VertexColors, side: THREE.DoubleSide });
  var surface = new THREE.Mesh(geometry, hash.shade === 'off' ? flat : lit);
  scene.add(surface);
  // The colour modes this audit has, in the switch's order.
  var modes = ['count'].concat(G ? ['gsd'] : [], RV ? ['revisit'] : [], RQ ? ['recon'] : []);
  var modeNames = { count: 'multiplicity', gsd: 'best GSD', revisit: 'revisit', recon: 'reconstructability' };
  var mode = modes.indexOf(hash.colour) >= 0 ? hash.colour : 'count';
  function paint() {
    for (var f = 0; f < F; ++f) {
      var c = faceColour(f, mode);
      for (var k = 0; k < 3; ++k) colours.set(c, 9 * f + 3 * k);
    }
    colourAttr.needsUpdate = true;
  }
  paint();

  function lines(points, colour, segments) {
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(points), 3));
    var m = new THREE.LineBasicMaterial({ color: colour });
    return segments ? new THREE.LineSegments(g, m) : new THREE.Line(g, m);
  }
  function flatten(list) {
    var out = [];
    list.forEach(function (p) { var v = local(p); out.push(v.x, v.y, v.z); });
    return out;
  }
  // Holes: their outlines a little above the cells.
  if (spec.holes.length) {
    var hp = [];
    for (var h = 0; h < spec.holes.length; h += 3) {
      var v3 = local([spec.holes[h], spec.holes[h + 1], spec.holes[h + 2] + R * 0.002]);
      hp.push(v3.x, v3.y, v3.z);
    }
    scene.add(lines(hp, 0xffffff, true));
  }
  // One aircraft: the path orange; a fleet: each path in its aircraft's colour (spec.aircraft).
  function pathColour(k) {
    if (!spec.aircraft || !spec.path_aircraft) return '#ff8c00';
    return spec.aircraft[spec.path_aircraft[k] - 1].colour;
  }
  spec.paths.forEach(function (p, k) { if (p.length > 1) scene.add(lines(flatten(p), new THREE.Color(pathColour(k)), false)); });
  if (spec.sight_lost.length) {
    var lp = [];
    for (var s2 = 0; s2 < spec.sight_lost.length; s2 += 3) {
      var w3 = local([spec.sight_lost[s2], spec.sight_lost[s2 + 1], spec.sight_lost[s2 + 2]]);
      lp.push(w3.x, w3.y, w3.z);
    }
    scene.add(lines(lp, 0xd62728, true));
  }
  var wpGeom = new THREE.BufferGeometry();
  wpGeom.setAttribute('position', new THREE.BufferAttribute(new Float32Array(flatten(spec.waypoints)), 3));
  scene.add(new THREE.Points(wpGeom, new THREE.PointsMaterial({ color: 0x000000, size: 6, sizeAttenuation: false })));

  // Cameras: small frusta (or cones), L metres long.
  // Cameras along a track (video, tours) stand a few metres apart: their cones shrink to a third
  // of the median spacing, or they would merge into one black tube.
  var L = Math.max(2, R * 0.025), gaps = [];
  for (var c = 1; c < spec.cameras.length; ++c) gaps.push(local(spec.cameras[c].p).distanceTo(local(spec.cameras[c - 1].p)));
  gaps.sort(function (x, y) { return x - y; });
  if (gaps.length) L = Math.max(0.5, Math.min(L, gaps[Math.floor(gaps.length / 2)] / 3));
  var shape = spec.shape;
  function camRays(c) {
    var fw = new THREE.Vector3().fromArray(c.f), up = new THREE.Vector3().fromArray(c.u);
    var right = new THREE.Vector3().crossVectors(fw, up);
    var rays = [];
    if (shape.kind === 'frustum') {
      [[-1, 1], [1, 1], [1, -1], [-1, -1]].forEach(function (s) {
        rays.push(fw.clone().addScaledVector(right, s[0] * shape.tan_right).addScaledVector(up, s[1] * shape.tan_up));
      });
    } else {
      var a = shape.half_angle_deg * Math.PI / 180;
      for (var k = 0; k < 12; ++k) {
        var t = 2 * Math.PI * k / 12;
        rays.push(fw.clone().multiplyScalar(Math.cos(a)).addScaledVector(right, Math.sin(a) * Math.cos(t)).addScaledVector(up, Math.sin(a) * Math.sin(t)).divideScalar(Math.cos(a)));
      }
    }
    return rays;
  }
  function frustumPoints(c, out) {
    var p = local(c.p), rays = camRays(c);
    rays.forEach(function (r, k) {
      var e = p.clone().addScaledVector(r, L), n = p.clone().addScaledVector(rays[(k + 1) % rays.length], L);
      out.push(p.x, p.y, p.z, e.x, e.y, e.z, e.x, e.y, e.z, n.x, n.y, n.z);
    });
  }
  var fp = [];
  spec.cameras.forEach(function (c) { frustumPoints(c, fp); });
  var frusta = lines(fp, 0x202020, true);
  frusta.visible = hash.frusta !== 'off';
  scene.add(frusta);
  var picked = new THREE.Group();
  scene.add(picked);
  var obsGeom = new THREE.OctahedronBufferGeometry(L * 0.6);
  spec.observers.forEach(function (ob) {
    var m = new THREE.Mesh(obsGeom, new THREE.MeshBasicMaterial({ color: 0x00bcd4 }));
    m.position.copy(local(ob.p));
    scene.add(m);
  });

  // --- labels (waypoint numbers, observers) ---------------------------------------------------
  var labels = [];
  var every = Math.max(1, Math.ceil(spec.waypoints.length / spec.numbered));
  spec.waypoints.forEach(function (w, k) {
    if (k % every === 0) labels.push({ p: local(w), e: el('div', 'v3d-label', view, String(k + 1)) });
  });
  spec.observers.forEach(function (ob) { labels.push({ p: local(ob.p), e: el('div', 'v3d-label obs', view, ob.label) }); });
  var showNumbers = true;
  var tmp = new THREE.Vector3();
  function toScreen(p) {
    tmp.copy(p).project(camera);
    var w = view.clientWidth, h = view.clientHeight;
    return { x: (tmp.x + 1) / 2 * w, y: (1 - tmp.y) / 2 * h, front: tmp.z < 1 && tmp.z > -1 };
  }
  function overlays() {
    labels.forEach(function (l) {
      var s = toScreen(l.p);
      l.e.hidden = !showNumbers || !s.front;
      l.e.style.left = s.x + 'px';
      l.e.style.top = s.y + 'px';
    });
    // North arrow: where north points on screen at the view's centre.
    var c0 = toScreen(controls.target), c1 = toScreen(controls.target.clone().add(new THREE.Vector3(0, R * 0.05, 0)));
    var ang = Math.atan2(c1.x - c0.x, -(c1.y - c0.y)) * 180 / Math.PI;
    $('v3d-north-arrow').setAttribute('transform', 'rotate(' + ang.toFixed(1) + ')');
    // Scale bar: metres per pixel at the orbit centre's distance.
    var scale = $('v3d-scale');
    scale.hidden = eye !== null;
    if (eye === null) {
      var d = camera.position.distanceTo(controls.target);
      var mpp = 2 * d * Math.tan(camera.fov * Math.PI / 360) / Math.max(1, view.clientHeight);
      var target = 110 * mpp, p10 = Math.pow(10, Math.floor(Math.log10(target))), len = p10;
      [2, 5, 10].forEach(function (m) { if (p10 * m <= target) len = p10 * m; });
      $('v3d-scale-bar').style.width = Math.round(len / mpp) + 'px';
      $('v3d-scale-text').textContent = (len >= 1000 ? len / 1000 + ' km' : len + ' m') + ' (at the centre)';
    }
    if (hash.probe)
      body.dataset.probe = hash.probe.split(';').map(function (p) {
        var sp = toScreen(local(p.split(',').map(Number)));
        return (sp.x / view.clientWidth).toFixed(5) + ',' + (sp.y / view.clientHeight).toFixed(5);
      }).join(';');
    body.dataset.viewPx = view.clientWidth + 'x' + view.clientHeight + ' ' + window.innerWidth + 'x' + window.innerHeight;
  }
  function render() {
    renderer.render(scene, camera);
    overlays();
  }
  controls.addEventListener('change', render);

  // --- views ----------------------------------------------------------------------------------
  var eye = null;
  function resize() {
    var w = view.clientWidth, h = view.clientHeight;
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
  }
  function leaveEye() {
    if (eye === null) return;
    eye = null;
    camera.up.set(0, 0, 1);
    camera.fov = 45;
    controls.enabled = true;
  }
  function oblique() {
    leaveEye();
    controls.target.set(0, 0, 0);
    // From the south-west, looking north-east; farther on a narrow (portrait) screen.
    var k = Math.max(1, 1.3 / Math.max(0.1, camera.aspect));
    camera.position.set(-1.3 * R * k, -1.5 * R * k, 1.4 * R * k);
    controls.update();
  }
  function top() {
    leaveEye();
    resize();
    var t = Math.tan(camera.fov * Math.PI / 360);
    var h = 1.05 * Math.max(half[1], half[0] / camera.aspect) / t + half[2];
    controls.target.set(0, 0, 0);
    camera.position.set(0, -h * 1e-4, h);  // a hair south of straight above: north stays up
    controls.update();
  }
  function lookThrough(k) {
    var c = spec.cameras[k];
    if (!c) return;
    select(k);
    eye = k;
    controls.enabled = false;
    resize();
    var fw = new THREE.Vector3().fromArray(c.f);
    camera.position.copy(local(c.p));
    camera.up.fromArray(c.u);
    camera.fov = shape.kind === 'frustum' ? 2 * Math.atan(shape.tan_up) * 180 / Math.PI : 2 * shape.half_angle_deg;
    camera.updateProjectionMatrix();
    camera.lookAt(camera.position.clone().add(fw));
    render();
  }

  // --- picking and the info panel -------------------------------------------------------------
  var info = $('v3d-info');
  function fmt(x, d) { return x === undefined ? '–' : Number(x).toFixed(d); }
  function select(k) {
    while (picked.children.length) picked.remove(picked.children[0]);
    var c = spec.cameras[k];
    var pts = [];
    frustumPoints(c, pts);
    picked.add(lines(pts, 0x00e5ff, true));
    info.innerHTML = '';
    el('b', '', info, 'camera ' + (k + 1) + ' of ' + spec.cameras.length);
    var rows = [['placed by', c.source || '–'], ['x, y, z (m, local)', fmt(c.p[0], 1) + ', ' + fmt(c.p[1], 1) + ', ' + fmt(c.p[2], 1)],
      ['yaw / pitch / roll (°)', fmt(c.yaw, 1) + ' / ' + fmt(c.pitch, 1) + ' / ' + fmt(c.roll, 1)],
      ['sees (m²)', fmt(c.seen_m2, 0)], ['only it sees (m²)', fmt(c.unique_m2, 0)]];
    var t = el('table', '', info);
    rows.forEach(function (r) { var tr = el('tr', '', t); el('td', '', tr, r[0]); el('td', '', tr, r[1]); });
    var b = el('button', '', info, 'look through it (C)');
    b.onclick = function () { lookThrough(k); };
    var x = el('button', '', info, 'close');
    x.onclick = function () { info.hidden = true; picked.remove(picked.children[0]); render(); };
    info.hidden = false;
    $('v3d-help').hidden = true;
    current = k;
    render();
  }
  var current = -1, down = null;
  renderer.domElement.addEventListener('pointerdown', function (e) { down = [e.clientX, e.clientY]; });
  renderer.domElement.addEventListener('pointerup', function (e) {
    if (!down || Math.abs(e.clientX - down[0]) + Math.abs(e.clientY - down[1]) > 4) return;
    var r = renderer.domElement.getBoundingClientRect(), best = -1, bestD = 14 * 14;
    spec.cameras.forEach(function (c, k) {
      var s = toScreen(local(c.p));
      if (!s.front) return;
      var dx = s.x - (e.clientX - r.left), dy = s.y - (e.clientY - r.top);
      if (dx * dx + dy * dy < bestD) bestD = dx * dx + dy * dy, best = k;
    });
    if (best >= 0) select(best);
  });

  // --- legend, buttons, keys ------------------------------------------------------------------
  function legend() {
    var lg = $('v3d-legend');
    lg.innerHTML = '';
    function row(colour, label, share) {
      var r = el('div', 'row', lg);
      el('span', 'sw', r).style.background = colour;
      el('span', '', r, label);
      if (share !== undefined) el('span', 'share', r, (100 * share).toFixed(1) + ' %');
    }
    function ramp(stops, lo, hi) {
      el('div', 'ramp', lg).style.background = 'linear-gradient(to right,' + stops.join(',') + ')';
      var ends = el('div', 'ends', lg);
      el('span', '', ends, lo.toFixed(2));
      el('span', '', ends, hi.toFixed(2) + '+');
    }
    if (mode === 'gsd') {
      el('b', '', lg, 'best GSD (cm)');
      ramp(G.stops, G.lo_cm, G.hi_cm);
      row(C.never_seen, 'never seen');
    } else if (mode === 'revisit') {
      el('b', '', lg, 'revisit interval (the worst of each face\'s samples), as revisit.png');
      RV.rows.forEach(function (r) { row(r.colour, r.label); });
      row(C.never_seen, RV.never);
    } else if (mode === 'recon') {
      el('b', '', lg, 'reconstructability q (the least of each face\'s samples; target ' + RQ.target + ')');
      ramp(RQ.stops, RQ.lo, RQ.hi);
      row(RQ.missing, RQ.missing_label);
      row(C.never_seen, 'never seen');
    } else {
      el('b', '', lg, spec.target === 'surface' ? 'cameras seeing each face (median over its samples); share of the target area by sample'
                                                : 'cameras seeing each cell, share of the target');
      C.rows.forEach(function (r) { row(r.colour, r.label, r.share); });
    }
    row(C.neutral, spec.target === 'surface' ? 'not in the target' : 'not in the target (facades, outside the area)');
    var r;
    if (spec.paths.length && spec.aircraft) {
      spec.aircraft.forEach(function (a) {
        r = el('div', 'row', lg);
        r.dataset.aircraft = String(a.uav);
        el('span', 'sw', r).style.cssText = 'background:' + a.colour + ';height:3px;border:0';
        el('span', '', r, 'aircraft ' + a.uav + ' path');
      });
    } else if (spec.paths.length) {
      r = el('div', 'row', lg);
      el('span', 'sw', r).style.cssText = 'background:#ff8c00;height:3px;border:0';
      el('span', '', r, 'flight path');
    }
    if (spec.sight_lost.length) {
      r = el('div', 'row', lg);
      el('span', 'sw', r).style.cssText = 'background:#d62728;height:3px;border:0';
      el('span', '', r, 'path out of the pilots\' line of sight');
    }
    if (spec.observers.length) row('#00bcd4', 'pilot / antenna');
    if (spec.holes.length) {
      r = el('div', 'row', lg);
      el('span', 'sw', r).style.cssText = 'background:#fff;border:2px solid #fff;outline:1px solid #666;height:8px';
      el('span', '', r, 'hole outline (largest ' + spec.holes_outlined + ')');
    }
  }
  var buttons = $('v3d-buttons');
  function button(text, action) { var b = el('button', '', buttons, text); b.onclick = action; return b; }
  var colourButton = modes.length > 1 ? button('', function () { toggleColour(); }) : null;
  function colourLabel() {
    if (colourButton) colourButton.textContent = 'colour: ' + modeNames[mode] + ' (G)';
    body.dataset.colour = mode;
  }
  colourLabel();
  // G steps through the modes; V and Q go to revisit and reconstructability directly.
  function toggleColour(to) {
    var next = to || modes[(modes.indexOf(mode) + 1) % modes.length];
    if (modes.indexOf(next) < 0 || next === mode) return;
    mode = next;
    colourLabel();
    paint();
    legend();
    render();
  }
  button('reset (R)', function () { oblique(); render(); });
  button('top (T)', function () { top(); render(); });
  button('camera view (C)', function () { lookThrough(current >= 0 ? current : 0); });
  button('keys (H)', function () { var h = $('v3d-help'); h.hidden = !h.hidden; info.hidden = true; });
  var help = $('v3d-help');
  el('b', '', help, 'Keys and mouse');
  var ht = el('table', '', help);
  [['drag / one finger', 'orbit'], ['right-drag, shift-drag / two fingers', 'pan'], ['wheel / pinch', 'zoom'],
   ['click a camera', 'its index, pose and what it sees'], ['R', 'reset the view'], ['T', 'top view, north up'],
   ['C', 'look through the selected camera (the first when none)'], ['N / P', 'next / previous camera view'],
   ['Esc', 'leave the camera view'], ['G', 'colour: the next of ' + modes.map(function (m) { return modeNames[m]; }).join(', ')]]
   .concat(RV ? [['V', 'colour: revisit']] : [], RQ ? [['Q', 'colour: reconstructability']] : [])
   .concat([['F', 'cameras on / off'],
   ['W', 'waypoint numbers on / off'], ['L', 'lighting on / off (flat colours)'], ['H', 'this list']]).forEach(function (r) {
    var tr = el('tr', '', ht);
    el('kbd', '', el('td', '', tr), r[0]);
    el('td', '', tr, r[1]);
  });
  window.addEventListener('keydown', function (e) {
    var k = e.key.toLowerCase(), n = spec.cameras.length;
    if (k === 'r') oblique();
    else if (k === 't') top();
    else if (k === 'c') return lookThrough(current >= 0 ? current : 0);
    else if (k === 'n' && n) return lookThrough(((eye === null ? current : eye) + 1 + n) % n);
    else if (k === 'p' && n) return lookThrough(((eye === null ? current : eye) - 1 + n) % n);
    else if (k === 'escape') { leaveEye(); oblique(); }
    else if (k === 'g') return toggleColour();
    else if (k === 'v') return toggleColour('revisit');
    else if (k === 'q') return toggleColour('recon');
    else if (k === 'f') frusta.visible = !frusta.visible;
    else if (k === 'w') showNumbers = !showNumbers;
    else if (k === 'l') surface.material = surface.material === lit ? flat : lit;
    else if (k === 'h') { help.hidden = !help.hidden; info.hidden = true; }
    else return;
    render();
  });
  function onResize() {
    resize();
    render();
  }
  window.addEventListener('resize', onResize);
  if (window.ResizeObserver) new ResizeObserver(onResize).observe(view);

  legend();
  resize();
  var start = hash.view || 'oblique';
  if (start === 'top') top();
  else oblique();
  if (/^camera:\d+$/.test(start)) lookThrough(Number(start.split(':')[1]) - 1);
  render();
  body.dataset.ready = '1';
  // Embedded in a report of the same origin (--single-file): the report's iframe says so too.
  if (window.frameElement) window.frameElement.dataset.view3dReady = '1';
})();
