// The viewer page: reads a .csrbf file (file input or drop), has worker.js
// decode and mesh it, draws the mesh with WebGL2 (shaded surface, optional
// decoded points and RBF centers) under an orbit camera, and shows the file's
// csrbf-info figures and the timings.
//
// For tests and scripts: document.body.dataset.state is "idle", "loading",
// "ready" (the mesh of the last file is drawn) or "error"; #triangles shows
// the mesh's triangle count.
'use strict';

const kBackground = [30 / 255, 36 / 255, 48 / 255];  // #1e2430, as the page's CSS

const $ = (id) => document.getElementById(id);

// --- small column-major 4x4 matrix helpers ---------------------------------
function perspective(fovY, aspect, near, far) {
  const f = 1 / Math.tan(fovY / 2);
  const nf = 1 / (near - far);
  return new Float32Array([f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) * nf, -1,
                           0, 0, 2 * far * near * nf, 0]);
}
function multiply(a, b) {
  const out = new Float32Array(16);
  for (let c = 0; c < 4; ++c)
    for (let r = 0; r < 4; ++r) {
      let s = 0;
      for (let k = 0; k < 4; ++k) s += a[k * 4 + r] * b[c * 4 + k];
      out[c * 4 + r] = s;
    }
  return out;
}
// The view of an orbit camera at `distance` from `target`, turned by yaw
// (about +y) and pitch (about the camera's x axis).
function orbitView(target, yaw, pitch, distance) {
  const cy = Math.cos(yaw), sy = Math.sin(yaw), cp = Math.cos(pitch), sp = Math.sin(pitch);
  // Rows of the rotation: the camera's right, up and back axes in world space.
  const right = [cy, 0, -sy];
  const up = [sy * sp, cp, cy * sp];
  const back = [sy * cp, -sp, cy * cp];
  const eye = target.map((t, i) => t + distance * back[i]);
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  return new Float32Array([right[0], up[0], back[0], 0, right[1], up[1], back[1], 0,
                           right[2], up[2], back[2], 0, -dot(right, eye), -dot(up, eye),
                           -dot(back, eye), 1]);
}

// --- WebGL2 ------------------------------------------------------------------
const kSurfaceVs = `#version 300 es
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 view, projection;
out vec3 viewNormal;
out vec3 viewPosition;
void main() {
  vec4 p = view * vec4(position, 1.0);
  viewPosition = p.xyz;
  viewNormal = mat3(view) * normal;  // the view is a rotation and translation
  gl_Position = projection * p;
}`;
const kSurfaceFs = `#version 300 es
precision highp float;
in vec3 viewNormal;
in vec3 viewPosition;
out vec4 color;
void main() {
  vec3 n = normalize(viewNormal);
  if (!gl_FrontFacing) n = -n;
  vec3 toEye = normalize(-viewPosition);
  // A headlight: diffuse and a little specular from the camera's direction.
  float diffuse = max(dot(n, toEye), 0.0);
  float specular = pow(max(dot(n, toEye), 0.0), 40.0);
  vec3 base = gl_FrontFacing ? vec3(0.80, 0.74, 0.62) : vec3(0.55, 0.35, 0.35);
  color = vec4(base * (0.18 + 0.82 * diffuse) + 0.25 * specular, 1.0);
}`;
const kPointsVs = `#version 300 es
layout(location = 0) in vec3 position;
uniform mat4 view, projection;
uniform float pointSize;
void main() {
  gl_Position = projection * view * vec4(position, 1.0);
  gl_PointSize = pointSize;
}`;
const kPointsFs = `#version 300 es
precision mediump float;
uniform vec3 tint;
out vec4 color;
void main() { color = vec4(tint, 1.0); }`;

function compile(gl, vs, fs) {
  const program = gl.createProgram();
  for (const [type, source] of [[gl.VERTEX_SHADER, vs], [gl.FRAGMENT_SHADER, fs]]) {
    const shader = gl.createShader(type);
    gl.shaderSource(shader, source);
    gl.compileShader(shader);
    if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS))
      throw new Error('shader: ' + gl.getShaderInfoLog(shader));
    gl.attachShader(program, shader);
  }
  gl.linkProgram(program);
  if (!gl.getProgramParameter(program, gl.LINK_STATUS))
    throw new Error('program: ' + gl.getProgramInfoLog(program));
  const uniforms = {};
  for (let i = 0; i < gl.getProgramParameter(program, gl.ACTIVE_UNIFORMS); ++i) {
    const name = gl.getActiveUniform(program, i).name;
    uniforms[name] = gl.getUniformLocation(program, name);
  }
  return { program, uniforms };
}

class Renderer {
  constructor(canvas) {
    this.canvas = canvas;
    const gl = canvas.getContext('webgl2', { antialias: true, preserveDrawingBuffer: true });
    if (!gl) throw new Error('this browser has no WebGL2');
    this.gl = gl;
    this.surfaceProgram = compile(gl, kSurfaceVs, kSurfaceFs);
    this.pointsProgram = compile(gl, kPointsVs, kPointsFs);
    this.surface = null;
    this.points = null;
    this.centers = null;
    this.show = { surface: true, points: false, centers: false };
    this.camera = { target: [0, 0, 0], radius: 1, yaw: 0.6, pitch: -0.35, zoom: 2.6 };
    this.pending = false;
  }

  buffer(target, data) {
    const gl = this.gl;
    const b = gl.createBuffer();
    gl.bindBuffer(target, b);
    gl.bufferData(target, data, gl.STATIC_DRAW);
    return b;
  }

  // Replaces what is drawn; frames the camera on the points' bounding box.
  setModel(mesh, points, centers) {
    const gl = this.gl;
    for (const old of [this.surface, this.points, this.centers]) {
      if (!old) continue;
      gl.deleteVertexArray(old.vao);
      for (const b of old.buffers) gl.deleteBuffer(b);
    }
    this.surface = this.makeVao([[0, mesh.positions], [1, mesh.normals]], mesh.indices);
    this.surface.count = mesh.indices.length;
    this.points = this.makeVao([[0, points]]);
    this.points.count = points.length / 3;
    this.centers = this.makeVao([[0, centers]]);
    this.centers.count = centers.length / 3;
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (let i = 0; i < points.length; i += 3)
      for (let a = 0; a < 3; ++a) {
        lo[a] = Math.min(lo[a], points[i + a]);
        hi[a] = Math.max(hi[a], points[i + a]);
      }
    if (points.length === 0) lo.fill(-1), hi.fill(1);
    this.camera.target = lo.map((l, a) => (l + hi[a]) / 2);
    this.camera.radius = Math.max(1e-9, Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / 2);
    this.camera.zoom = 2.6;
    this.redraw();
  }

  makeVao(attributes, indices) {
    const gl = this.gl;
    const vao = gl.createVertexArray();
    const buffers = [];
    gl.bindVertexArray(vao);
    for (const [location, data] of attributes) {
      buffers.push(this.buffer(gl.ARRAY_BUFFER, data));
      gl.enableVertexAttribArray(location);
      gl.vertexAttribPointer(location, 3, gl.FLOAT, false, 0, 0);
    }
    if (indices) buffers.push(this.buffer(gl.ELEMENT_ARRAY_BUFFER, indices));
    gl.bindVertexArray(null);
    return { vao, buffers };
  }

  redraw() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.draw();
    });
  }

  draw() {
    const gl = this.gl, canvas = this.canvas;
    const ratio = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(canvas.clientWidth * ratio));
    const h = Math.max(1, Math.round(canvas.clientHeight * ratio));
    if (canvas.width !== w || canvas.height !== h) canvas.width = w, canvas.height = h;
    gl.viewport(0, 0, w, h);
    gl.clearColor(kBackground[0], kBackground[1], kBackground[2], 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    if (!this.surface) return;
    gl.enable(gl.DEPTH_TEST);
    const c = this.camera;
    const distance = c.radius * c.zoom;
    const view = orbitView(c.target, c.yaw, c.pitch, distance);
    const projection = perspective(Math.PI / 4, w / h, distance / 100, distance + 4 * c.radius);
    if (this.show.surface && this.surface.count) {
      const p = this.surfaceProgram;
      gl.useProgram(p.program);
      gl.uniformMatrix4fv(p.uniforms.view, false, view);
      gl.uniformMatrix4fv(p.uniforms.projection, false, projection);
      gl.bindVertexArray(this.surface.vao);
      gl.drawElements(gl.TRIANGLES, this.surface.count, gl.UNSIGNED_INT, 0);
    }
    const p = this.pointsProgram;
    gl.useProgram(p.program);
    gl.uniformMatrix4fv(p.uniforms.view, false, view);
    gl.uniformMatrix4fv(p.uniforms.projection, false, projection);
    gl.uniform1f(p.uniforms.pointSize, 3 * ratio);
    for (const [key, tint] of [['points', [0.35, 0.85, 1.0]], ['centers', [1.0, 0.45, 0.3]]]) {
      const vao = this[key];
      if (!this.show[key] || !vao.count) continue;
      gl.uniform3fv(p.uniforms.tint, tint);
      gl.bindVertexArray(vao.vao);
      gl.drawArrays(gl.POINTS, 0, vao.count);
    }
    gl.bindVertexArray(null);
  }
}

// --- page --------------------------------------------------------------------
const state = { renderer: null, worker: null, requestId: 0, bytes: null, name: '' };

function setState(s, status) {
  document.body.dataset.state = s;
  if (status !== undefined) $('status').textContent = status;
}

function fillTable(table, rows) {
  table.replaceChildren(...rows.map(([k, v]) => {
    const tr = document.createElement('tr');
    for (const text of [k, v]) {
      const td = document.createElement('td');
      td.textContent = text;
      tr.appendChild(td);
    }
    return tr;
  }));
}

const fmt = (v, digits = 4) => (typeof v === 'number' ? Number(v.toPrecision(digits)).toString() : v);

// The figures csrbf-info prints, from the module's info object.
function infoRows(info) {
  const rows = [
    ['format', info.format_version],
    ['kernel', 'Wendland ' + info.kernel],
    ['points', info.points.toLocaleString('en')],
    ['centers', info.centers.toLocaleString('en')],
    ['sigma', fmt(info.sigma, 6)],
    ['delta', fmt(info.delta, 6)],
    ['positions', info.position_bits + ' bits/axis (' + info.position_scheme + ')'],
    ['normals', info.normal_bits + ' bits (' + info.normal_scheme + ')'],
    ['coefficients', info.coefficient_mode + (info.coefficient_bits ? ', ' + info.coefficient_bits + ' bits' : '') +
                     (info.coefficient_mode === 'lossless-ppm' ? ', order ' + info.ppm_order : '')],
    ['off-surface rule', info.offsurface_rule],
    ['file', info.file_bytes.toLocaleString('en') + ' bytes'],
    ['total', fmt(info.bits_per_point, 4) + ' bits/point'],
  ];
  for (const [name, s] of Object.entries(info.streams))
    rows.push(['  ' + name, s.bytes.toLocaleString('en') + ' B, ' + fmt(s.bits_per_point, 3) + ' b/pt']);
  return rows;
}

function requestDecode() {
  if (!state.bytes) return;
  const id = ++state.requestId;
  const resolution = Number($('resolution').value);
  setState('loading', 'Decoding ' + state.name + ' ...');
  $('error').textContent = '';
  const copy = state.bytes.slice(0);  // the worker takes ownership of its copy
  state.sent = performance.now();
  state.worker.postMessage({ id, bytes: copy, resolution }, [copy]);
}

function onWorkerMessage(event) {
  const msg = event.data;
  if (msg.id !== state.requestId) return;  // superseded by a newer file or resolution
  if (!msg.ok) {
    const e = msg.error;
    setState('error', 'Could not open ' + state.name + '.');
    $('error').textContent = e.message + (e.code >= 0 ? ' [code ' + e.code + ']' : '');
    return;
  }
  const roundTrip = performance.now() - state.sent;
  const t0 = performance.now();
  state.renderer.setModel(msg.mesh, msg.points, msg.centers);
  $('triangles').textContent = String(msg.mesh.triangleCount);
  $('vertices').textContent = String(msg.mesh.vertexCount);
  fillTable($('info'), infoRows(msg.info));
  requestAnimationFrame(() => {
    const upload = performance.now() - t0;
    fillTable($('timings'), [
      ['read file', fmt(state.readMs, 3)],
      ['decode (worker)', fmt(msg.timings.decodeMs, 3)],
      ['mesh (worker)', fmt(msg.timings.meshMs, 3)],
      ['worker round trip', fmt(roundTrip, 3)],
      ['upload + first frame', fmt(upload, 3)],
    ]);
    setState('ready', state.name + ': ' + msg.info.points.toLocaleString('en') + ' points, ' +
             msg.mesh.triangleCount.toLocaleString('en') + ' triangles at resolution ' +
             $('resolution').value + '.');
  });
}

async function openFile(file) {
  if (!file) return;
  const t0 = performance.now();
  state.bytes = await file.arrayBuffer();
  state.readMs = performance.now() - t0;
  state.name = file.name;
  requestDecode();
}

function bindCamera(canvas, renderer) {
  let drag = null;
  canvas.addEventListener('pointerdown', (e) => {
    drag = { x: e.clientX, y: e.clientY };
    canvas.setPointerCapture(e.pointerId);
    canvas.style.cursor = 'grabbing';
  });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag) return;
    const c = renderer.camera;
    c.yaw -= (e.clientX - drag.x) * 0.01;
    c.pitch = Math.max(-1.55, Math.min(1.55, c.pitch - (e.clientY - drag.y) * 0.01));
    drag = { x: e.clientX, y: e.clientY };
    renderer.redraw();
  });
  const end = () => { drag = null; canvas.style.cursor = 'grab'; };
  canvas.addEventListener('pointerup', end);
  canvas.addEventListener('pointercancel', end);
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    const c = renderer.camera;
    c.zoom = Math.max(1.05, Math.min(50, c.zoom * Math.exp(e.deltaY * 0.001)));
    renderer.redraw();
  }, { passive: false });
}

function main() {
  try {
    state.renderer = new Renderer($('canvas'));
  } catch (e) {
    setState('error', '');
    $('error').textContent = e.message;
    return;
  }
  const r = state.renderer;
  r.redraw();
  if (location.protocol === 'file:') {
    // Browsers refuse a Worker and a .wasm fetch from file:// pages.
    setState('error', '');
    $('error').textContent = 'Open this page over http://, for example: python3 -m http.server -d ' +
                             '<this folder> 8000, then http://localhost:8000/';
    return;
  }
  window.addEventListener('resize', () => r.redraw());
  bindCamera($('canvas'), r);
  state.worker = new Worker('worker.js');
  state.worker.onmessage = onWorkerMessage;
  state.worker.onerror = (e) => {
    setState('error', '');
    $('error').textContent = 'the decoder worker failed: ' + (e.message || 'could not load csrbf.js');
  };
  $('file').addEventListener('change', (e) => openFile(e.target.files[0]));
  $('resolution').addEventListener('change', requestDecode);
  for (const key of ['surface', 'points', 'centers'])
    $('show-' + key).addEventListener('change', (e) => {
      r.show[key] = e.target.checked;
      r.redraw();
    });
  const view = $('view');
  view.addEventListener('dragover', (e) => {
    e.preventDefault();
    document.body.classList.add('dragging');
  });
  view.addEventListener('dragleave', () => document.body.classList.remove('dragging'));
  view.addEventListener('drop', (e) => {
    e.preventDefault();
    document.body.classList.remove('dragging');
    $('drop-hint').hidden = true;
    openFile(e.dataTransfer.files[0]);
  });
  $('file').addEventListener('change', () => { $('drop-hint').hidden = true; });
}

main();
