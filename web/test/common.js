// Where the web tests find what they test. scripts/test-web.sh sets these:
//   CSRBF_WEB_DIR        the built site (<wasm build>/web: csrbf.js, csrbf.wasm, the page)
//   CSRBF_NATIVE_TOOLS   the native build's tools/ (csrbf-dec, csrbf-info, csrbf-enc)
//   CSRBF_NATIVE_BENCH   the native csrbf-wasm-bench-native (bench.js only)
//   CSRBF_SHARED_DATA_DIR  the shared models (browser test and bench.js)
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { execFileSync, spawnSync } = require('child_process');

const repo = path.resolve(__dirname, '..', '..');
const webDir = path.resolve(process.env.CSRBF_WEB_DIR || path.join(repo, 'build', 'wasm', 'web'));
const nativeTools = path.resolve(process.env.CSRBF_NATIVE_TOOLS ||
                                 path.join(repo, 'build', 'release', 'tools'));
const vectorsDir = path.join(repo, 'spec', 'vectors');

function loadDecoderClass() {
  return require(path.join(webDir, 'csrbf.js'));
}

function tool(name) {
  const p = path.join(nativeTools, name);
  if (!fs.existsSync(p)) throw new Error(`${p} not found: build the native tools first (CSRBF_NATIVE_TOOLS)`);
  return p;
}

// Runs a native tool; returns { status, stdout, stderr } (stdout as a Buffer).
function run(name, args) {
  const r = spawnSync(tool(name), args, { maxBuffer: 1 << 28 });
  return { status: r.status, stdout: r.stdout, stderr: r.stderr.toString() };
}

function tempDir() {
  return fs.mkdtempSync(path.join(os.tmpdir(), 'csrbf-web-'));
}

// The vectors of one group: [{ name, file, bytes, txt }].
function vectors(group) {
  const dir = path.join(vectorsDir, group);
  return fs.readdirSync(dir).filter((f) => f.endsWith('.csrbf')).sort().map((f) => ({
    name: f,
    file: path.join(dir, f),
    bytes: new Uint8Array(fs.readFileSync(path.join(dir, f))),
    txt: fs.readFileSync(path.join(dir, f.replace(/\.csrbf$/, '.txt')), 'utf8'),
  }));
}

// A deterministic generator (xorshift32) for the sweeps; the seed comes from
// CSRBF_SEED when set, and is printed.
function rng(defaultSeed) {
  let s = (Number(process.env.CSRBF_SEED) || defaultSeed) >>> 0 || 1;
  console.log(`# seed ${s} (set CSRBF_SEED to change)`);
  return () => {
    s ^= s << 13; s >>>= 0;
    s ^= s >>> 17;
    s ^= s << 5; s >>>= 0;
    return s / 4294967296;
  };
}

module.exports = { repo, webDir, nativeTools, vectorsDir, loadDecoderClass, tool, run, tempDir, vectors, rng,
                   execFileSync };
