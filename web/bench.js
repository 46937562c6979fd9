// The WebAssembly decoder's speed against the native decoder, in one run:
// each shared model is encoded at 5,000 points (csrbf-enc defaults), then
// decoded and meshed at resolution 128 by the module under Node (through the
// JavaScript API, copies into JavaScript arrays included) and by
// csrbf-wasm-bench-native (the same C++ functions, natively), in alternating
// rounds.
// Writes wasm/BENCHMARKS.md (or the file given as the first argument).
//
//   node web/bench.js [OUT.md]     (after scripts/build-web.sh and a native
//                                   Release build; environment as in test/common.js)
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { repo, webDir, nativeTools, loadDecoderClass, run, tempDir, execFileSync } = require('./test/common');

const kPoints = 5000;
const kResolution = 128;
// Rounds alternate native and WebAssembly; each round times kDecodes decodes
// and one mesh on each side. On a shared machine the minimum is the figure
// least disturbed by other jobs; the median is given too.
const kRounds = Number(process.env.CSRBF_BENCH_ROUNDS) || 3;
const kDecodes = 10;
const dataDir = process.env.CSRBF_SHARED_DATA_DIR || path.join(repo, '..', 'shared', 'data');
const nativeBench = process.env.CSRBF_NATIVE_BENCH ||
                    path.join(nativeTools, '..', 'wasm', 'csrbf-wasm-bench-native');
const out = process.argv[2] || path.join(repo, 'wasm', 'BENCHMARKS.md');

const median = (v) => [...v].sort((a, b) => a - b)[Math.floor(v.length / 2)];
const min = (v) => Math.min(...v);
const f1 = (v) => v.toFixed(1);

async function main() {
  const CsrbfDecoder = loadDecoderClass();
  const models = fs.readdirSync(dataDir).filter((f) => f.endsWith('.ply')).sort();
  if (!models.length) throw new Error(`no .ply models in ${dataDir} (CSRBF_SHARED_DATA_DIR)`);
  const load = os.loadavg()[0];
  const dir = tempDir();
  const rows = [];
  for (const m of models) {
    const file = path.join(dir, m.replace(/\.ply$/, '.csrbf'));
    const enc = run('csrbf-enc', [path.join(dataDir, m), '--points', String(kPoints), '-o', file, '-q']);
    if (enc.status !== 0) throw new Error(`csrbf-enc ${m}: ${enc.stderr}`);
    const bytes = new Uint8Array(fs.readFileSync(file));

    // Cold: a fresh module's first decode and mesh (compilation and tier-up included).
    const t0 = performance.now();
    const decoder = await CsrbfDecoder.create();
    const t1 = performance.now();
    decoder.decode(bytes);
    const t2 = performance.now();
    decoder.mesh(kResolution);
    const t3 = performance.now();
    const cold = { instantiate: t1 - t0, decode: t2 - t1, mesh: t3 - t2 };

    const wasm = { decode: [], mesh: [] }, native = { decode: [], mesh: [] };
    let triangles = 0, nativeTriangles = 0, info = null;
    for (let r = 0; r < kRounds; ++r) {
      const n = JSON.parse(execFileSync(nativeBench, [file, String(kResolution), String(kDecodes), '1']).toString());
      native.decode.push(...n.decode_ms);
      native.mesh.push(...n.mesh_ms);
      nativeTriangles = n.triangles;
      for (let k = 0; k < kDecodes; ++k) {
        const a = performance.now();
        info = decoder.decode(bytes).info;
        wasm.decode.push(performance.now() - a);
      }
      const b = performance.now();
      triangles = decoder.mesh(kResolution).triangleCount;
      wasm.mesh.push(performance.now() - b);
    }
    decoder.dispose();
    if (triangles !== nativeTriangles) throw new Error(`${m}: ${triangles} triangles, native ${nativeTriangles}`);
    const stats = (v) => ({ min: min(v), median: median(v) });
    const row = {
      model: m.replace(/\.ply$/, ''), points: info.points, bytes: bytes.length, triangles, cold,
      native: { decode: stats(native.decode), mesh: stats(native.mesh) },
      wasm: { decode: stats(wasm.decode), mesh: stats(wasm.mesh) },
    };
    rows.push(row);
    console.log(`${row.model}: decode min ${f1(row.wasm.decode.min)} ms (native ${f1(row.native.decode.min)}), ` +
                `mesh min ${f1(row.wasm.mesh.min)} ms (native ${f1(row.native.mesh.min)})`);
  }
  fs.rmSync(dir, { recursive: true });

  const emcc = fs.readFileSync('/usr/share/emscripten/emscripten-version.txt', 'utf8').trim().replace(/"/g, '');
  const cpu = (os.cpus()[0] || { model: 'unknown' }).model;
  const cell = (r, step) => `${f1(r.native[step].min)} / ${f1(r.native[step].median)} | ` +
      `${f1(r.wasm[step].min)} / ${f1(r.wasm[step].median)} | ${(r.wasm[step].min / r.native[step].min).toFixed(2)}`;
  const total = (r, side) => r[side].decode.min + r[side].mesh.min;
  const lines = [
    '# The WebAssembly decoder against the native decoder',
    '',
    `Written by \`node web/bench.js\` (${new Date().toISOString().slice(0, 10)}). Each shared model is`,
    `encoded by csrbf-enc at ${kPoints} points (defaults), then decoded (decode(): DecodeFile and`,
    `MakeImplicit, plus the copies into JavaScript arrays) and meshed at resolution ${kResolution}`,
    '(mesh(): ExtractMesh with normals and refined vertices, plus the float32 copies) by',
    'csrbf.wasm under Node and by csrbf-wasm-bench-native (the same C++ functions, gcc -O3), in',
    `${kRounds} alternating rounds of ${kDecodes} decodes and one mesh on each side, all warm (the`,
    'native process after an untimed decode and mesh, the module after its cold run). Times in ms',
    'as min / median; ratio = WebAssembly min / native min.',
    '',
    `Machine: ${cpu}, ${os.cpus().length} cores, load average ${load.toFixed(1)} at the start` +
        ' (shared with other jobs, so medians are inflated and noisy; minima are the steadier figure);' +
        ` Node ${process.version}, Emscripten ${emcc} (-O3).`,
    '',
    '| model | points | file bytes | triangles | decode native | decode wasm | ratio | mesh native | mesh wasm | ratio | decode + mesh ratio | cold: instantiate / decode / mesh |',
    '|---|---|---|---|---|---|---|---|---|---|---|---|',
    ...rows.map((r) => `| ${r.model} | ${r.points} | ${r.bytes} | ${r.triangles} | ${cell(r, 'decode')} | ` +
        `${cell(r, 'mesh')} | ${(total(r, 'wasm') / total(r, 'native')).toFixed(2)} | ` +
        `${f1(r.cold.instantiate)} / ${f1(r.cold.decode)} / ${f1(r.cold.mesh)} |`),
    '',
  ];
  const sizes = ['csrbf.wasm', 'csrbf.js'].map((f) => {
    const b = fs.readFileSync(path.join(webDir, f));
    return `${f} ${b.length} bytes (${require('zlib').gzipSync(b, { level: 9 }).length} gzip -9)`;
  });
  lines.push(`Module size: ${sizes.join(', ')}.`, '');
  fs.writeFileSync(out, lines.join('\n'));
  console.log(`wrote ${out}`);
}

main().catch((e) => {
  console.error(e.stack || e);
  process.exit(1);
});
