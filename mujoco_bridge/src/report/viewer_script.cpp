#include "viewer_script.hpp"

namespace colloco::report::detail {

const char* viewerScript() {
  return R"js(
(function () {
  'use strict';
  var statusEl = document.getElementById('viewer-status');
  function say(text) { statusEl.textContent = text; }
  var selftestEl = document.getElementById('viewer-selftest');
  var hash = window.location.hash || '';
  var selftest = /(^#|&)selftest(&|$)/.test(hash.replace(/^#/, '#'));
  function fail(text) {
    say(text);
    if (selftest) selftestEl.textContent = 'webgl=no result=' + text.replace(/\s+/g, '_');
  }
  if (typeof THREE === 'undefined') { fail('three.js did not load'); return; }
  var data;
  try {
    data = JSON.parse(document.getElementById('viewer-data').textContent);
  } catch (e) { fail('the viewer data cannot be read: ' + e.message); return; }
  var canvas = document.getElementById('viewer-canvas');
  var renderer;
  try {
    renderer = new THREE.WebGLRenderer({canvas: canvas, antialias: true,
                                        preserveDrawingBuffer: true});
  } catch (e) { fail('WebGL is not available: ' + e.message); return; }
  if (!renderer.getContext()) { fail('WebGL is not available'); return; }
  var W = canvas.width, H = canvas.height;
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(W, H, false);

  var background = new THREE.Color(0xdfe7ef);
  var scene = new THREE.Scene();
  scene.background = background;
  var r = data.radius, c = new THREE.Vector3(data.center[0], data.center[1], data.center[2]);
  var hemi = new THREE.HemisphereLight(0xffffff, 0x556070, 0.6);
  hemi.position.set(0, 0, 1);
  scene.add(hemi);
  var key = new THREE.DirectionalLight(0xffffff, 0.55);
  key.position.set(c.x + 2 * r, c.y - 3 * r, c.z + 4 * r);
  scene.add(key);

  // the floor: a plane with a grid, in MuJoCo's x-y plane (z up)
  var floorSize = data.floor.size;
  var floor = new THREE.Mesh(new THREE.PlaneBufferGeometry(floorSize, floorSize),
                             new THREE.MeshLambertMaterial({color: 0x9aa3ab}));
  floor.position.set(data.floor.center[0], data.floor.center[1], data.floor.z);
  scene.add(floor);
  var cells = Math.max(4, Math.min(200, Math.round(floorSize / Math.max(0.05, r / 2))));
  var grid = new THREE.GridHelper(floorSize, cells, 0x6f7880, 0x7d868e);
  grid.rotation.x = Math.PI / 2;
  grid.position.set(data.floor.center[0], data.floor.center[1], data.floor.z + 1e-3 * r);
  scene.add(grid);

  function shape(g) {
    var s = g.size, geo;
    switch (g.type) {
      case 'box': return [new THREE.BoxBufferGeometry(2 * s[0], 2 * s[1], 2 * s[2])];
      case 'sphere': return [new THREE.SphereBufferGeometry(s[0], 24, 16)];
      case 'ellipsoid':
        geo = new THREE.SphereBufferGeometry(1, 24, 16);
        geo.scale(s[0], s[1], s[2]);
        return [geo];
      case 'cylinder':
        geo = new THREE.CylinderBufferGeometry(s[0], s[0], 2 * s[1], 24);
        geo.rotateX(Math.PI / 2);
        return [geo];
      case 'capsule':
        geo = new THREE.CylinderBufferGeometry(s[0], s[0], 2 * s[1], 20, 1, true);
        geo.rotateX(Math.PI / 2);
        var top = new THREE.SphereBufferGeometry(s[0], 20, 12);
        top.translate(0, 0, s[1]);
        var bottom = new THREE.SphereBufferGeometry(s[0], 20, 12);
        bottom.translate(0, 0, -s[1]);
        return [geo, top, bottom];
      case 'mesh':
        var m = data.meshes[g.mesh];
        geo = new THREE.BufferGeometry();
        geo.setAttribute('position', new THREE.Float32BufferAttribute(m.v, 3));
        geo.setIndex(m.f);
        geo.computeVertexNormals();
        return [geo];
    }
    return [];
  }
  var shapes = data.geoms.map(shape);
  var nb = data.sim.length ? data.sim[0].length / 7 : 0;
  var tint = new THREE.Color(0.3, 0.6, 1.0);

  function build(ghost) {
    var bodies = [];
    for (var j = 0; j < nb; ++j) {
      bodies.push(new THREE.Group());
      scene.add(bodies[j]);
    }
    data.geoms.forEach(function (g, k) {
      var color = new THREE.Color(g.rgba[0], g.rgba[1], g.rgba[2]);
      var material;
      if (ghost) {
        color.lerp(tint, 0.5);
        material = new THREE.MeshLambertMaterial({color: color, transparent: true,
                                                  opacity: 0.35 * g.rgba[3], depthWrite: false});
      } else {
        material = new THREE.MeshPhongMaterial({color: color, shininess: 30,
                                                transparent: g.rgba[3] < 1, opacity: g.rgba[3],
                                                side: g.type === 'mesh' ? THREE.DoubleSide
                                                                        : THREE.FrontSide});
      }
      var holder = new THREE.Group();
      holder.position.set(g.pos[0], g.pos[1], g.pos[2]);
      holder.quaternion.set(g.quat[1], g.quat[2], g.quat[3], g.quat[0]);
      shapes[k].forEach(function (geo) { holder.add(new THREE.Mesh(geo, material)); });
      bodies[g.b].add(holder);
    });
    return bodies;
  }
  var robot = build(false);
  var ghost = data.plan ? build(true) : null;
  // the muscles: a cylinder per segment of each tendon's path, coloured by activation from blue
  // at rest to red (as the video draws them)
  var tendons = (data.tendons || []).map(function (td) {
    var material = new THREE.MeshLambertMaterial({color: 0x264cf2});
    var segments = [];
    for (var i = 0; i + 1 < td.n; ++i) {
      var mesh = new THREE.Mesh(new THREE.CylinderGeometry(td.w, td.w, 1, 10), material);
      scene.add(mesh);
      segments.push(mesh);
    }
    return {material: material, segments: segments};
  });
  var yAxis = new THREE.Vector3(0, 1, 0);
  function poseTendons(k) {
    var p = data.ten ? data.ten[k] : null, o = 0;
    if (!p) return;
    tendons.forEach(function (t, i) {
      var a = data.act ? Math.max(0, Math.min(1, data.act[k][i])) : 0;
      t.material.color.setRGB(0.15 + 0.8 * a, 0.3 - 0.2 * a, 0.95 - 0.87 * a);
      t.segments.forEach(function (mesh) {
        var from = new THREE.Vector3(p[o], p[o + 1], p[o + 2]);
        var d = new THREE.Vector3(p[o + 3], p[o + 4], p[o + 5]).sub(from), len = d.length();
        mesh.position.copy(from).addScaledVector(d, 0.5);
        mesh.scale.set(1, Math.max(len, 1e-6), 1);
        if (len > 0) mesh.quaternion.setFromUnitVectors(yAxis, d.divideScalar(len));
        o += 3;
      });
      o += 3;  // the path's last point
    });
  }
  function pose(bodies, p) {
    for (var j = 0; j < bodies.length; ++j) {
      var o = 7 * j;
      bodies[j].position.set(p[o], p[o + 1], p[o + 2]);
      bodies[j].quaternion.set(p[o + 4], p[o + 5], p[o + 6], p[o + 3]);
    }
  }

  // the camera: from the robot's left (−y), a little above, looking at the swept box's centre
  var camera = new THREE.PerspectiveCamera(40, W / H, 0.01 * r, 400 * r);
  camera.up.set(0, 0, 1);
  var dir = new THREE.Vector3(0.35, -1, 0.45).normalize();
  camera.position.copy(c).addScaledVector(dir, 1.25 * r / Math.sin(20 * Math.PI / 180));
  var controls = new THREE.OrbitControls(camera, canvas);
  controls.target.copy(c);
  controls.update();

  var slider = document.getElementById('viewer-time');
  var label = document.getElementById('viewer-label');
  var playButton = document.getElementById('viewer-play');
  var ghostBox = document.getElementById('viewer-ghost');
  var followBox = document.getElementById('viewer-follow');
  // following the root link: the camera and its target move with it over the floor
  var followed = null;
  function rootAt(k) {
    var o = 7 * data.follow;
    return new THREE.Vector3(data.sim[k][o], data.sim[k][o + 1], 0);
  }
  if (data.follow >= 0) followed = rootAt(0); else followBox.disabled = true;
  function follow() {
    if (!followed || !followBox.checked) return;
    var now = rootAt(frame), delta = now.clone().sub(followed);
    camera.position.add(delta);
    controls.target.add(delta);
    controls.update();
    followed = now;
  }
  var last = data.t.length - 1;
  slider.min = 0;
  slider.max = last;
  slider.step = 1;
  var frame = 0;
  function draw() { renderer.render(scene, camera); }
  function setFrame(k) {
    frame = Math.max(0, Math.min(last, k | 0));
    pose(robot, data.sim[frame]);
    if (ghost) pose(ghost, data.plan[frame]);
    poseTendons(frame);
    follow();
    slider.value = frame;
    label.textContent = 't = ' + data.t[frame].toFixed(3) + ' s';
    draw();
  }
  function frameAt(t) {
    var best = 0;
    for (var k = 1; k <= last; ++k)
      if (Math.abs(data.t[k] - t) < Math.abs(data.t[best] - t)) best = k;
    return best;
  }
  controls.addEventListener('change', draw);
  followBox.addEventListener('change', function () {
    if (followed) followed = rootAt(frame);
  });
  slider.addEventListener('input', function () { stop(); setFrame(parseInt(slider.value, 10)); });
  if (ghost) {
    ghostBox.addEventListener('change', function () {
      ghost.forEach(function (b) { b.visible = ghostBox.checked; });
      draw();
    });
  } else {
    ghostBox.disabled = true;
  }

  // play: real time, from the current frame, looping at the end
  var playing = false, startWall = 0, startT = 0;
  function tick(now) {
    if (!playing) return;
    var t = startT + (now - startWall) / 1000;
    if (t > data.t[last]) { startWall = now; startT = data.t[0]; t = startT; }
    setFrame(frameAt(t));
    window.requestAnimationFrame(tick);
  }
  function stop() { playing = false; playButton.textContent = 'Play'; }
  playButton.addEventListener('click', function () {
    if (playing) { stop(); return; }
    playing = true;
    playButton.textContent = 'Pause';
    startWall = window.performance.now();
    startT = frame === last ? data.t[0] : data.t[frame];
    window.requestAnimationFrame(tick);
  });

  var start = 0, m = /(?:^#|&)t=([^&]*)/.exec(hash);
  if (m) start = m[1] === 'end' ? last : frameAt(parseFloat(m[1]) || 0);
  setFrame(start);
  say(data.t.length + ' frames, ' + data.t[0].toFixed(3) + '–' + data.t[last].toFixed(3) + ' s' +
      (ghost ? '; the translucent blue robot is the plan' : '; no plan poses (no ghost)'));

  if (selftest) {
    var gl = renderer.getContext();
    var bw = gl.drawingBufferWidth, bh = gl.drawingBufferHeight;
    function pixels() {
      var px = new Uint8Array(4 * bw * bh);
      gl.readPixels(0, 0, bw, bh, gl.RGBA, gl.UNSIGNED_BYTE, px);
      return px;
    }
    function moveSlider(k) {
      slider.value = k;
      slider.dispatchEvent(new Event('input'));
    }
    moveSlider(0);
    var a = pixels();
    moveSlider(last);
    var b = pixels();
    var bg = [background.r * 255, background.g * 255, background.b * 255];
    var drawn = 0, changed = 0;
    for (var i = 0; i < a.length; i += 4) {
      if (Math.abs(a[i] - bg[0]) > 8 || Math.abs(a[i + 1] - bg[1]) > 8 ||
          Math.abs(a[i + 2] - bg[2]) > 8) ++drawn;
      if (Math.abs(a[i] - b[i]) > 16 || Math.abs(a[i + 1] - b[i + 1]) > 16 ||
          Math.abs(a[i + 2] - b[i + 2]) > 16) ++changed;
    }
    var n = bw * bh;
    var result = drawn < 0.01 * n ? 'blank' : changed < 0.001 * n ? 'unchanged' : 'ok';
    selftestEl.textContent = 'webgl=yes frames=' + data.t.length + ' drawn=' + drawn +
                             ' changed=' + changed + ' slider=' + slider.value + ' result=' + result;
  }
})();
)js";
}

}  // namespace colloco::report::detail
