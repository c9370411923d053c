// popup view: the page's script. Reads the JSON data element `popup-data`
// (see src/cli/view/data.rs for its fields), draws the scene with three.js
// (global THREE) and replays the planned and simulated motions.
// URL fragment: #t=SECONDS (time), &run=K (simulated run shown), &play=1,
// &slider=SECONDS (moves the slider as a user would: an `input` event),
// &violation=K (clicks the K-th violation of the list), &az=DEG&el=DEG&zoom=F
// (the view: azimuth about z from +x, elevation, distance / the fitted one).
(function () {
  'use strict';
  var D = JSON.parse(document.getElementById('popup-data').textContent);
  (window.popupEarlyErrors || []).forEach(function (m) { window.popupError(m); });
  if (typeof THREE === 'undefined') { throw new Error('three.js did not load'); }

  // ---- renderer, scene, lights -------------------------------------------
  var host = document.getElementById('view');
  var renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  host.appendChild(renderer.domElement);
  var scene = new THREE.Scene();
  scene.background = new THREE.Color(0xdde4ec);
  var camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 0.75));
  var sun = new THREE.DirectionalLight(0xffffff, 0.65);
  sun.position.set(3, -4, 6);
  scene.add(sun);

  // ---- shapes --------------------------------------------------------------
  function setPose(obj, p) {
    obj.position.set(p[0], p[1], p[2]);
    obj.quaternion.set(p[3], p[4], p[5], p[6]);
  }
  function geometryOf(s, fine) {
    var g;
    switch (s.type) {
      case 'box': g = new THREE.BoxGeometry(s.size[0], s.size[1], s.size[2]); break;
      case 'cylinder': g = new THREE.CylinderGeometry(s.radius, s.radius, s.length, 24, fine ? 24 : 1); g.rotateX(Math.PI / 2); break;
      case 'sphere': g = new THREE.SphereGeometry(s.radius, 24, 16); break;
      case 'capsule': g = new THREE.CapsuleGeometry(s.radius, s.length, 8, 24); g.rotateX(Math.PI / 2); break;
      case 'mesh':
        g = new THREE.BufferGeometry();
        g.setAttribute('position', new THREE.Float32BufferAttribute(s.vertices, 3));
        g.setIndex(s.triangles);
        g.computeVertexNormals();
        break;
      default: throw new Error('unknown shape type ' + s.type);
    }
    return g;
  }
  function material(rgba) {
    return new THREE.MeshStandardMaterial({
      color: new THREE.Color(rgba[0], rgba[1], rgba[2]), roughness: 0.75, metalness: 0.05,
      transparent: rgba[3] < 1, opacity: rgba[3], depthWrite: rgba[3] >= 1
    });
  }
  function partMesh(part, mat) {
    var m = new THREE.Mesh(geometryOf(part.shape, false), mat || material(part.color));
    setPose(m, part.pose);
    return m;
  }

  // ---- scene bodies ----------------------------------------------------------
  var bodyGroup = new THREE.Group();
  scene.add(bodyGroup);
  var carried = [];
  D.bodies.forEach(function (b) {
    var g = new THREE.Group();
    g.name = b.name;
    setPose(g, b.pose);
    b.parts.forEach(function (p) { g.add(partMesh(p)); });
    if (b.carried_by === null || b.carried_by === undefined) { bodyGroup.add(g); } else { carried.push([b.carried_by, g]); }
  });

  // ---- arms ------------------------------------------------------------------
  var ratioColor = function (r) {
    var c0 = new THREE.Color(0x2e9d4a), c1 = new THREE.Color(0xe3c21b), c2 = new THREE.Color(0xd7261e);
    var x = Math.max(0, Math.min(1, r));
    return x < 0.5 ? c0.lerp(c1, x * 2) : c1.lerp(c2, (x - 0.5) * 2);
  };
  // A tube part drawn in the link frame with its vertices kept, to be bent.
  function tubeMesh(part, tube, mat) {
    var g = geometryOf(part.shape, true);
    var m4 = new THREE.Matrix4().compose(
      new THREE.Vector3(part.pose[0], part.pose[1], part.pose[2]),
      new THREE.Quaternion(part.pose[3], part.pose[4], part.pose[5], part.pose[6]),
      new THREE.Vector3(1, 1, 1));
    g.applyMatrix4(m4);
    var mesh = new THREE.Mesh(g, mat);
    mesh.userData.rest = Float32Array.from(g.attributes.position.array);
    mesh.userData.tube = tube;
    return mesh;
  }
  // Bend a tube into a circular arc of its length (root fixed): `v` is the
  // bend vector of the data (direction across the tube, length the turning
  // angle); each section is carried along the arc and turned with it.
  function bendMesh(mesh, v) {
    var t = mesh.userData.tube, rest = mesh.userData.rest;
    var pos = mesh.geometry.attributes.position;
    var phi = Math.hypot(v[0], v[1], v[2]);
    var a = new THREE.Vector3().fromArray(t.axis), root = new THREE.Vector3().fromArray(t.root);
    var n = phi > 1e-9 ? new THREE.Vector3(v[0] / phi, v[1] / phi, v[2] / phi) : new THREE.Vector3();
    var k = new THREE.Vector3().crossVectors(a, n);
    var p = new THREE.Vector3(), r = new THREE.Vector3();
    for (var i = 0; i < pos.count; i++) {
      p.set(rest[3 * i], rest[3 * i + 1], rest[3 * i + 2]);
      var along = r.copy(p).sub(root).dot(a);
      var u = Math.max(0, Math.min(t.length, along));
      if (phi <= 1e-9 || along <= 0) { pos.setXYZ(i, p.x, p.y, p.z); continue; }
      // offset from the centre line's point at u (across, plus any axial overhang)
      r.copy(p).sub(root).addScaledVector(a, -u);
      var th = phi * u / t.length, c = Math.cos(th), sn = Math.sin(th), rho = t.length / phi;
      var kr = k.dot(r), kx = k.y * r.z - k.z * r.y, ky = k.z * r.x - k.x * r.z, kz = k.x * r.y - k.y * r.x;
      pos.setXYZ(i,
        root.x + rho * (sn * a.x + (1 - c) * n.x) + r.x * c + kx * sn + k.x * kr * (1 - c),
        root.y + rho * (sn * a.y + (1 - c) * n.y) + r.y * c + ky * sn + k.y * kr * (1 - c),
        root.z + rho * (sn * a.z + (1 - c) * n.z) + r.z * c + kz * sn + k.z * kr * (1 - c));
    }
    pos.needsUpdate = true;
    mesh.geometry.computeVertexNormals();
  }
  // kind: 'planned' (the URDF colours) or 'simulated' (translucent, tubes by moment ratio).
  function makeArm(kind) {
    var arm = { root: new THREE.Group(), links: [], tubeMats: {}, tubeMeshes: {} };
    var ghost = new THREE.MeshStandardMaterial({ color: 0x3d7fd6, transparent: true, opacity: 0.45, depthWrite: false, roughness: 0.6 });
    D.links.forEach(function (l, i) {
      var g = new THREE.Group();
      g.name = kind + ':' + l.name;
      if (kind === 'simulated' && l.tube) {
        var tm = new THREE.MeshStandardMaterial({ color: 0x2e9d4a, transparent: true, opacity: 0.8, depthWrite: false, roughness: 0.6 });
        arm.tubeMats[i] = tm;
        arm.tubeMeshes[i] = [];
        l.parts.forEach(function (p) { var m = tubeMesh(p, l.tube, tm); arm.tubeMeshes[i].push(m); g.add(m); });
      } else {
        l.parts.forEach(function (p) { g.add(partMesh(p, kind === 'simulated' ? ghost : null)); });
      }
      arm.links.push(g);
      arm.root.add(g);
    });
    scene.add(arm.root);
    return arm;
  }
  function placeArm(arm, pose) {
    for (var i = 0; i < arm.links.length; i++) {
      var o = 7 * i;
      arm.links[i].position.set(pose[o], pose[o + 1], pose[o + 2]);
      arm.links[i].quaternion.set(pose[o + 3], pose[o + 4], pose[o + 5], pose[o + 6]);
    }
  }
  var planned = makeArm('planned');
  carried.forEach(function (c) { planned.links[c[0]].add(c[1]); });
  var simulated = D.runs.length ? makeArm('simulated') : null;

  // ---- EE traces, camera frustum --------------------------------------------
  function line(points, color, dashed) {
    var g = new THREE.BufferGeometry().setFromPoints(points.map(function (p) { return new THREE.Vector3(p[0], p[1], p[2]); }));
    var m = dashed ? new THREE.LineDashedMaterial({ color: color, dashSize: 0.02, gapSize: 0.015 }) : new THREE.LineBasicMaterial({ color: color });
    var l = new THREE.Line(g, m);
    if (dashed) { l.computeLineDistances(); }
    return l;
  }
  function dot(color, r) {
    return new THREE.Mesh(new THREE.SphereGeometry(r, 16, 12), new THREE.MeshBasicMaterial({ color: color }));
  }
  var plannedTrace = line(D.planned.ee, 0x1d3557, false);
  scene.add(plannedTrace);
  var simTrace = null;
  var frustum = null;
  function frustumAt(shot) {
    var c = D.camera, r = c.max_range, x = r * Math.tan(c.fov_x / 2), y = r * Math.tan(c.fov_y / 2);
    var o = [0, 0, 0], k = [[x, y, r], [-x, y, r], [-x, -y, r], [x, -y, r]];
    var pts = [];
    k.forEach(function (p, i) { pts.push(o, p, p, k[(i + 1) % 4]); });
    var g = new THREE.BufferGeometry().setFromPoints(pts.map(function (p) { return new THREE.Vector3(p[0], p[1], p[2]); }));
    var f = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: 0x8e24aa }));
    setPose(f, shot.pose);
    f.userData.shot = shot;
    return f;
  }

  // ---- camera fit and orbit control (drag: rotate, shift/right drag: pan, wheel: zoom)
  var box = new THREE.Box3();
  placeArm(planned, D.planned.poses[0]);
  scene.updateMatrixWorld(true);
  box.expandByObject(planned.root);
  box.expandByObject(bodyGroup);
  D.planned.ee.forEach(function (p) { box.expandByPoint(new THREE.Vector3(p[0], p[1], p[2])); });
  var size = Math.max(box.getSize(new THREE.Vector3()).length(), 0.1);
  var fitDist = size * 1.5;
  var orbit = { target: box.getCenter(new THREE.Vector3()), dist: fitDist, az: -Math.PI / 3, el: 0.42 };
  camera.near = size / 500;
  camera.far = size * 50;
  function placeCamera() {
    var ce = Math.cos(orbit.el);
    camera.position.set(
      orbit.target.x + orbit.dist * ce * Math.cos(orbit.az),
      orbit.target.y + orbit.dist * ce * Math.sin(orbit.az),
      orbit.target.z + orbit.dist * Math.sin(orbit.el));
    camera.lookAt(orbit.target);
    camera.updateProjectionMatrix();
  }
  var drag = null;
  renderer.domElement.addEventListener('contextmenu', function (e) { e.preventDefault(); });
  renderer.domElement.addEventListener('pointerdown', function (e) {
    drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey };
    renderer.domElement.setPointerCapture(e.pointerId);
  });
  renderer.domElement.addEventListener('pointerup', function () { drag = null; });
  renderer.domElement.addEventListener('pointermove', function (e) {
    if (!drag) { return; }
    var dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX; drag.y = e.clientY;
    if (drag.pan) {
      var k = orbit.dist / renderer.domElement.clientHeight;
      var right = new THREE.Vector3().setFromMatrixColumn(camera.matrixWorld, 0);
      var up = new THREE.Vector3().setFromMatrixColumn(camera.matrixWorld, 1);
      orbit.target.addScaledVector(right, -dx * k).addScaledVector(up, dy * k);
    } else {
      orbit.az -= dx * 0.008;
      orbit.el = Math.max(-1.55, Math.min(1.55, orbit.el + dy * 0.008));
    }
    dirty = true;
  });
  renderer.domElement.addEventListener('wheel', function (e) {
    e.preventDefault();
    orbit.dist *= Math.exp(e.deltaY * 0.001);
    dirty = true;
  }, { passive: false });

  // ---- panels ----------------------------------------------------------------
  function esc(s) { return String(s).replace(/[&<>"]/g, function (c) { return { '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c]; }); }
  function fmt(x, n) { return Number(x).toFixed(n === undefined ? 2 : n); }
  var info = document.getElementById('info'), side = document.getElementById('side');
  var runIndex = 0;
  function infoHtml() {
    var h = '<h1>' + esc(D.plan) + '</h1><div>' + esc(D.robot) + ', plan ' + fmt(D.duration, 1) + ' s</div>';
    h += '<div><span class="key" style="background:#e9e6dc;border:1px solid #888"></span>planned arm (URDF colours)';
    h += ' &nbsp;<span class="key" style="background:#1d3557"></span>planned EE</div>';
    if (simulated) {
      h += '<div><span class="key" style="background:#3d7fd6;opacity:.6"></span>simulated arm; tubes by moment / M_w:</div>';
      h += '<div id="ratiobar"></div><div style="display:flex;justify-content:space-between;font-size:11px"><span>0</span><span>0.5</span><span>&ge; 1</span></div>';
      h += '<div><span class="key" style="background:#f57c00"></span>simulated EE</div>';
    }
    if (D.camera) { h += '<div><span class="key" style="background:#8e24aa"></span>EE camera field of view (' + esc(D.camera.frame) + ', ' + fmt(D.camera.max_range, 1) + ' m)</div>'; }
    h += '<div id="now"></div>';
    if (D.notes.length) { h += '<ul class="notes">' + D.notes.map(function (n) { return '<li>' + esc(n) + '</li>'; }).join('') + '</ul>'; }
    return h;
  }
  function sideHtml() {
    var h = '<label><input type="checkbox" id="showPlanned" checked> planned arm</label>';
    if (simulated) {
      h += '<br><label><input type="checkbox" id="showSim" checked> simulated arm</label>';
      h += '<div>run <select id="run">' + D.runs.map(function (r, i) { return '<option value="' + i + '">' + esc(r.name) + '</option>'; }).join('') + '</select></div>';
      var r = D.runs[runIndex];
      h += '<div>verdict: <span class="' + (r.verdict === 'pass' ? 'pass' : 'fail') + '">' + esc(r.verdict.toUpperCase()) + '</span></div>';
      h += '<div><b>violations</b> (' + r.violations.length + ')</div><ul id="violations">';
      r.violations.forEach(function (v, i) {
        h += '<li data-i="' + i + '" data-t="' + v.t_worst + '">' + esc(v.kind) + ' at ' + esc(v.at) + ': ' + fmt(v.t_start) + '&ndash;' + fmt(v.t_end) + ' s, worst ' + fmt(v.value, 3) + ' (limit ' + fmt(v.limit, 3) + ') at ' + fmt(v.t_worst) + ' s</li>';
      });
      h += '</ul>';
    } else {
      h += '<div class="notes">no verify report: run <code>popup view PLAN --report DIR</code> with the folder of <code>popup verify</code> for the simulated arm.</div>';
    }
    return h;
  }
  function buildPanels() {
    info.innerHTML = infoHtml();
    side.innerHTML = sideHtml();
    document.getElementById('showPlanned').addEventListener('change', function (e) { planned.root.visible = e.target.checked; dirty = true; });
    if (simulated) {
      var s = document.getElementById('showSim');
      s.addEventListener('change', function (e) { simulated.root.visible = e.target.checked; if (simTrace) { simTrace.visible = e.target.checked; } dirty = true; });
      var sel = document.getElementById('run');
      sel.value = String(runIndex);
      sel.addEventListener('change', function (e) { selectRun(Number(e.target.value)); });
      Array.prototype.forEach.call(document.querySelectorAll('#violations li'), function (li) {
        li.addEventListener('click', function () { setTime(Number(li.getAttribute('data-t'))); });
      });
    }
  }

  // ---- timeline ----------------------------------------------------------------
  var slider = document.getElementById('slider'), track = document.getElementById('track');
  var tEnd = Math.max(D.t_end, 1e-6);
  slider.max = String(tEnd);
  slider.step = 'any';
  // Labels of nearby marks go on a second row (below the slider).
  var rowEnds = [];
  function addMark(t, label, color) {
    var m = document.createElement('div');
    m.className = 'mark';
    m.style.left = (100 * t / tEnd) + '%';
    m.style.background = color;
    m.title = label + ' (t = ' + fmt(t) + ' s)';
    var x = (track.clientWidth || 1000) * t / tEnd, w = 6 * label.length + 8, row = 0;
    while (rowEnds[row] !== undefined && rowEnds[row] > x && row < 1) { row += 1; }
    rowEnds[row] = x + w;
    m.innerHTML = '<span style="top:' + (row ? 30 : -2) + 'px">' + esc(label) + '</span>';
    m.addEventListener('click', function () { setTime(t); });
    track.appendChild(m);
  }
  function buildMarks() {
    Array.prototype.forEach.call(track.querySelectorAll('.mark, .vband'), function (m) { m.remove(); });
    rowEnds = [];
    var marks = D.phases.map(function (p) { return [p, '#1d3557']; });
    var r = simulated ? D.runs[runIndex] : null;
    if (r) { marks = marks.concat(r.phases.map(function (p) { return [p, '#8e24aa']; })); }
    marks.sort(function (a, b) { return a[0].t - b[0].t; });
    marks.forEach(function (m) { addMark(m[0].t, m[0].label, m[1]); });
    if (!r) { return; }
    r.violations.forEach(function (v) {
      var b = document.createElement('div');
      b.className = 'vband';
      b.style.left = (100 * v.t_start / tEnd) + '%';
      b.style.width = (100 * Math.max(v.t_end - v.t_start, 0) / tEnd) + '%';
      b.title = v.kind + ' at ' + v.at;
      b.addEventListener('click', function () { setTime(v.t_worst); });
      track.appendChild(b);
    });
  }
  var speeds = [0.5, 1, 2, 5, 10, 20, 50, 100];
  var speedSel = document.getElementById('speed');
  speeds.forEach(function (s) { var o = document.createElement('option'); o.value = String(s); o.textContent = s + '\u00d7'; speedSel.appendChild(o); });
  speedSel.value = String(speeds.reduce(function (a, b) { return Math.abs(Math.log(b * 20 / tEnd)) < Math.abs(Math.log(a * 20 / tEnd)) ? b : a; }));

  // ---- state -----------------------------------------------------------------------
  var now = 0, playing = false, dirty = true;
  function frameAt(ts, t) { // the last frame at or before t (the first before it starts)
    var lo = 0, hi = ts.length - 1;
    if (t <= ts[0]) { return 0; }
    while (lo < hi) { var mid = (lo + hi + 1) >> 1; if (ts[mid] <= t) { lo = mid; } else { hi = mid - 1; } }
    return lo;
  }
  function selectRun(i) {
    runIndex = Math.max(0, Math.min(D.runs.length - 1, i));
    if (simTrace) { scene.remove(simTrace); }
    simTrace = line(D.runs[runIndex].track.ee, 0xf57c00, false);
    scene.add(simTrace);
    buildPanels();
    buildMarks();
    placeFrustum();
    update();
  }
  function placeFrustum() {
    if (frustum) { scene.remove(frustum); frustum = null; }
    if (!D.camera) { return; }
    var shot = (simulated && D.runs[runIndex].camera) || D.camera.planned;
    frustum = frustumAt(shot);
    scene.add(frustum);
  }
  function update() {
    var i = frameAt(D.planned.t, now);
    placeArm(planned, D.planned.poses[i]);
    var h = 'plan frame t = ' + fmt(D.planned.t[i]) + ' s';
    if (simulated) {
      var r = D.runs[runIndex], k = frameAt(r.track.t, now);
      placeArm(simulated, r.track.poses[k]);
      r.tubes.forEach(function (li, j) {
        simulated.tubeMats[li].color.copy(ratioColor(r.ratio[k][j]));
        var b = r.bend[k].slice(3 * j, 3 * j + 3);
        simulated.tubeMeshes[li].forEach(function (m) { bendMesh(m, b); });
      });
      h += '<br>simulated t = ' + fmt(r.track.t[k]) + ' s: ' + r.tubes.map(function (li, j) {
        return esc(D.links[li].name) + ' M/M_w ' + fmt(r.ratio[k][j], 3) + ', tip ' + fmt(1000 * r.tip[k][j], 1) + ' mm';
      }).join('; ');
    }
    if (frustum) { h += '<br>camera view at ' + esc(frustum.userData.shot.label) + ' (t = ' + fmt(frustum.userData.shot.t) + ' s)'; }
    var el = document.getElementById('now');
    if (el) { el.innerHTML = h; }
    slider.value = String(now);
    document.getElementById('time').textContent = 't = ' + fmt(now) + ' / ' + fmt(tEnd) + ' s';
    dirty = true;
  }
  function setTime(t) {
    now = Math.max(0, Math.min(tEnd, Number(t) || 0));
    update();
    render();
  }
  function render() {
    var w = host.clientWidth || 800, hgt = host.clientHeight || 600;
    if (renderer.domElement.width !== Math.floor(w * renderer.getPixelRatio()) || renderer.domElement.height !== Math.floor(hgt * renderer.getPixelRatio())) {
      renderer.setSize(w, hgt, false);
    }
    camera.aspect = w / hgt;
    placeCamera();
    renderer.render(scene, camera);
    dirty = false;
    // What the page loaded besides itself (0: all inline); read by the tests.
    var loaded = window.performance && performance.getEntriesByType ? performance.getEntriesByType('resource').length : -1;
    document.documentElement.setAttribute('data-resources', String(loaded));
  }
  function setPlaying(p) {
    playing = p && now < tEnd;
    document.getElementById('play').innerHTML = playing ? '&#10074;&#10074;' : '&#9654;';
    last = null;
  }
  slider.addEventListener('input', function () { setPlaying(false); setTime(slider.value); });
  document.getElementById('play').addEventListener('click', function () {
    if (!playing && now >= tEnd) { now = 0; }
    setPlaying(!playing);
  });
  document.addEventListener('keydown', function (e) {
    if (e.code === 'Space' && e.target.tagName !== 'SELECT') { e.preventDefault(); document.getElementById('play').click(); }
  });
  window.addEventListener('resize', function () { dirty = true; });
  var last = null;
  function loop(ts) {
    if (playing) {
      if (last !== null) {
        now = Math.min(tEnd, now + (ts - last) / 1000 * Number(speedSel.value));
        update();
        if (now >= tEnd) { setPlaying(false); }
      }
      last = ts;
    }
    if (dirty) { render(); }
    requestAnimationFrame(loop);
  }
  function fromHash() {
    var q = {};
    location.hash.replace(/^#/, '').split('&').forEach(function (kv) {
      var p = kv.split('=');
      if (p[0]) { q[decodeURIComponent(p[0])] = decodeURIComponent(p[1] || ''); }
    });
    if (q.run !== undefined && simulated) { selectRun(Number(q.run)); }
    if (q.t !== undefined) { setTime(q.t); }
    if (q.slider !== undefined) { slider.value = q.slider; slider.dispatchEvent(new Event('input')); }
    var items = document.querySelectorAll('#violations li');
    if (q.violation !== undefined && items[Number(q.violation)]) { items[Number(q.violation)].click(); }
    if (q.az !== undefined) { orbit.az = Number(q.az) * Math.PI / 180 || 0; }
    if (q.el !== undefined) { orbit.el = Number(q.el) * Math.PI / 180 || 0; }
    if (q.zoom !== undefined) { orbit.dist = fitDist * (Number(q.zoom) || 1); }
    dirty = true;
    if (q.play === '1') { setPlaying(true); }
  }
  window.addEventListener('hashchange', fromHash);

  // ---- start -------------------------------------------------------------------------
  if (simulated) { selectRun(0); } else { buildPanels(); buildMarks(); placeFrustum(); }
  setTime(0);
  fromHash();
  render();
  window.popupView = { setTime: setTime, selectRun: selectRun, data: D, time: function () { return now; } };
  document.documentElement.setAttribute('data-status', 'ready');
  requestAnimationFrame(loop);
})();
