// The WebAssembly decoder under Node against the native decoder: every
// conformance vector decodes to the same canonical dump as `csrbf-dec --dump`,
// every invalid vector and every truncation or bit flip of a valid one gives
// a CsrbfError (the native tool's error, on a sample), never a crash, and
// release() gives back every byte.
'use strict';
const assert = require('node:assert/strict');
const fs = require('fs');
const path = require('path');
const test = require('node:test');
const zlib = require('zlib');
const { webDir, loadDecoderClass, run, tempDir, vectors, rng, execFileSync } = require('./common');

const CsrbfDecoder = loadDecoderClass();
const valid = vectors('valid');
const invalid = vectors('invalid');
let decoder;

test.before(async () => {
  decoder = await CsrbfDecoder.create();
});

// decode() of hostile bytes: a CsrbfError or a model, nothing else.
function decodeOutcome(bytes) {
  try {
    decoder.decode(bytes);
    return { ok: true };
  } catch (e) {
    assert.ok(e instanceof CsrbfDecoder.Error, `not a CsrbfError: ${e && e.stack}`);
    assert.ok(Number.isInteger(e.code) && e.code > 1 && e.code <= 12, `code ${e.code}`);
    assert.ok(e.message.startsWith(e.codeName + ': '), e.message);
    return { ok: false, error: e };
  }
}

// What csrbf-dec says about a file: its dump, or its error line.
function native(file) {
  const r = run('csrbf-dec', [file, '--dump', '-', '-q']);
  return r.status === 0 ? { ok: true, dump: r.stdout.toString() } : { ok: false, stderr: r.stderr };
}

// csrbf-dec prints the library's error with the file name as context.
function nativeErrorLine(e, file) {
  return `csrbf-dec: ${e.codeName}: ${file}: ${e.message.slice(e.codeName.length + 2)}\n`;
}

test('every valid vector: the dump is csrbf-dec --dump byte for byte', () => {
  for (const v of valid) {
    const model = decoder.decode(v.bytes);
    const dump = decoder.dump();
    const n = native(v.file);
    assert.ok(n.ok, `${v.name}: csrbf-dec failed: ${n.stderr}`);
    assert.ok(dump === n.dump, `${v.name}: the WebAssembly dump differs from csrbf-dec's`);
    assert.equal(dump, fs.readFileSync(v.file.replace(/\.csrbf$/, '.dump'), 'utf8'), v.name);
    const N = model.info.points;
    assert.equal(model.points.length, 3 * N);
    assert.equal(model.normals.length, 3 * N);
    assert.equal(model.centers.length, 6 * N);
    assert.equal(model.coefficients.length, 2 * N);
  }
  // Every coefficient mode is among them, the zstd one (spec §10.6) included.
  const modes = new Set(valid.map((v) => decoder.decode(v.bytes).info.coefficient_mode));
  assert.deepEqual([...modes].sort(), ['lossless-ppm', 'lossless-zstd', 'lossy-adaptive', 'lossy-uniform', 'predicted']);
});

test('info has csrbf-info --json figures', () => {
  for (const v of valid) {
    const info = decoder.decode(v.bytes).info;
    const ref = JSON.parse(run('csrbf-info', [v.file, '--json']).stdout.toString());
    for (const key of Object.keys(info)) {
      if (key === 'streams') continue;
      assert.deepEqual(info[key], ref[key], `${v.name}: ${key}`);
    }
    assert.deepEqual(info.streams, ref.streams, v.name);
  }
});

// CRC-32C (spec §3.5), bitwise: only these tests' forged chunks need it.
function crc32c(bytes) {
  let c = 0xffffffff;
  for (const b of bytes) {
    c ^= b;
    for (let k = 0; k < 8; ++k) c = (c >>> 1) ^ (0x82f63b78 & -(c & 1));
  }
  return (c ^ 0xffffffff) >>> 0;
}

// A chunk (spec §3.1): tag, length, payload, CRC-32C of the three.
function chunk(tag, payload) {
  const out = new Uint8Array(12 + payload.length);
  const view = new DataView(out.buffer);
  out.set(Buffer.from(tag, 'ascii'), 0);
  view.setUint32(4, payload.length, true);
  out.set(payload, 8);
  view.setUint32(8 + payload.length, crc32c(out.subarray(0, 8 + payload.length)), true);
  return out;
}

test('info lists optional chunks: unknown tags under "other", repeats summed', () => {
  const v = valid[0];
  const done = v.bytes.length - 12;  // DONE is the last chunk, 12 bytes (spec §3.3)
  const extra = [chunk('xtra', new Uint8Array(5)), chunk('meta', Buffer.from('a=1\n')),
                 chunk('zzzz', new Uint8Array(0)), chunk('meta', Buffer.from('b=2\n'))];
  const bytes = Buffer.concat([v.bytes.subarray(0, done), ...extra, v.bytes.subarray(done)]);
  const file = path.join(tempDir(), 'optional.csrbf');
  fs.writeFileSync(file, bytes);
  const ref = JSON.parse(run('csrbf-info', [file, '--json']).stdout.toString());
  const info = decoder.decode(new Uint8Array(bytes)).info;
  assert.equal(info.file_bytes, v.bytes.length + 4 * 12 + 13);
  assert.deepEqual(info.streams.other, { bytes: 5, bits_per_point: info.streams.other.bits_per_point,
                                         crc_ok: true, chunks: 2 });
  const meta = decoder.decode(v.bytes).info.streams.meta || { bytes: 0, chunks: 0 };
  assert.equal(info.streams.meta.bytes, meta.bytes + 8);
  assert.equal(info.streams.meta.chunks, meta.chunks + 2);
  assert.deepEqual(info.streams, ref.streams);
});

test('evaluate() gives the vectors\' probe values (spec §12.3)', () => {
  let probes = 0;
  for (const v of valid) {
    const lines = v.txt.split('\n').filter((l) => l.startsWith('probe '));
    const q = new Float64Array(3 * lines.length);
    const want = lines.map((l, i) => {
      const [x, y, z, f] = l.split(/\s+/).slice(1).map(Number);
      q.set([x, y, z], 3 * i);
      return f;
    });
    decoder.decode(v.bytes);
    const { values, gradients } = decoder.evaluate(q);
    assert.equal(gradients.length, q.length);
    want.forEach((f, i) => {
      assert.ok(Math.abs(values[i] - f) <= 1e-9 * Math.max(1, Math.abs(f)),
                `${v.name} probe ${i}: ${values[i]} against ${f}`);
    });
    probes += want.length;
  }
  assert.ok(probes > 0);
});

test('evaluate() with coverage: centers within sigma, counted as over every center', () => {
  const random = rng(11);
  for (const v of valid.filter((x) => /sphere-300|torus-c6/.test(x.name))) {
    const model = decoder.decode(v.bytes);
    const sigma = model.info.sigma;
    const c = model.centers;
    const count = 600;
    const q = new Float64Array(3 * count);
    for (let i = 0; i < 3 * count; ++i) q[i] = i < 3 * 200 ? c[i] : 3 * random() - 1.5;
    const withCoverage = decoder.evaluate(q, { coverage: true });
    const plain = decoder.evaluate(q);
    assert.equal(plain.coverage, undefined);
    assert.deepEqual(withCoverage.values, plain.values, v.name);
    assert.equal(withCoverage.coverage.length, count);
    let outside = 0;
    for (let i = 0; i < count; ++i) {
      let n = 0;
      for (let j = 0; j < c.length; j += 3) {
        const dx = q[3 * i] - c[j], dy = q[3 * i + 1] - c[j + 1], dz = q[3 * i + 2] - c[j + 2];
        if (dx * dx + dy * dy + dz * dz < sigma * sigma) ++n;
      }
      assert.equal(withCoverage.coverage[i], n, `${v.name} query ${i}`);
      if (i < 200) assert.ok(n >= 1, `${v.name}: center ${i} is covered`);
      if (n === 0) {
        assert.equal(withCoverage.values[i], 0);
        ++outside;
      }
    }
    assert.ok(outside > 10, `${v.name}: some queries outside the supports`);
  }
});

test('mesh() is the native mesh: same triangle count, valid indices, unit normals', () => {
  const dir = tempDir();
  for (const v of valid.filter((x) => /sphere-300|torus-c6/.test(x.name))) {
    decoder.decode(v.bytes);
    const mesh = decoder.mesh(48);
    const ply = path.join(dir, 'mesh.ply');
    const r = run('csrbf-dec', [v.file, '--mesh', ply, '--resolution', '48', '-f']);
    assert.equal(r.status, 0, r.stderr);
    const header = fs.readFileSync(ply).subarray(0, 1024).toString('latin1');
    assert.equal(mesh.triangleCount, Number(/element face (\d+)/.exec(header)[1]), v.name);
    assert.equal(mesh.vertexCount, Number(/element vertex (\d+)/.exec(header)[1]), v.name);
    assert.ok(mesh.triangleCount > 100);
    assert.equal(mesh.indices.length, 3 * mesh.triangleCount);
    assert.ok(mesh.indices.every((i) => i < mesh.vertexCount));
    for (let i = 0; i < mesh.normals.length; i += 3) {
      const len = Math.hypot(mesh.normals[i], mesh.normals[i + 1], mesh.normals[i + 2]);
      assert.ok(Math.abs(len - 1) < 1e-5, `normal ${i / 3} has length ${len}`);
    }
  }
  fs.rmSync(dir, { recursive: true });
});

test('every invalid vector: the error spec/vectors names, with the native message', () => {
  for (const v of invalid) {
    const expect = /^expect (.+)$/m.exec(v.txt)[1];
    const says = /^# this decoder says: (.+)$/m.exec(v.txt);
    const out = decodeOutcome(v.bytes);
    assert.ok(!out.ok, `${v.name} was accepted`);
    assert.equal(out.error.codeName, expect, v.name);
    if (says) assert.equal(out.error.message, says[1], v.name);
    const n = native(v.file);
    assert.ok(!n.ok);
    assert.equal(n.stderr, nativeErrorLine(out.error, v.file), v.name);
  }
});

test('every truncation of every valid vector is a clean error', () => {
  let count = 0;
  for (const v of valid) {
    for (let len = 0; len < v.bytes.length; ++len) {
      const out = decodeOutcome(v.bytes.subarray(0, len));
      assert.ok(!out.ok, `${v.name} cut to ${len} bytes was accepted`);
      ++count;
    }
  }
  console.log(`# ${count} truncations rejected`);
});

test('bit flips: clean errors, and on a sample the native decoder\'s own error', () => {
  const random = rng(19);
  const dir = tempDir();
  const file = path.join(dir, 'flipped.csrbf');
  let flips = 0, accepted = 0, compared = 0;
  for (const v of valid) {
    const bits = 8 * v.bytes.length;
    // Every bit of the small vectors, 1,500 random bits of the others.
    const positions = bits <= 4000 ? [...Array(bits).keys()]
                                   : Array.from({ length: 1500 }, () => Math.floor(random() * bits));
    positions.forEach((bit, k) => {
      const bytes = v.bytes.slice();
      bytes[bit >> 3] ^= 1 << (bit & 7);
      const out = decodeOutcome(bytes);
      ++flips;
      if (out.ok) ++accepted;
      if (k % 100 === 0) {  // the same verdict as csrbf-dec, word for word
        fs.writeFileSync(file, bytes);
        const n = native(file);
        assert.equal(out.ok, n.ok, `${v.name} bit ${bit}`);
        if (out.ok) assert.equal(decoder.dump(), n.dump, `${v.name} bit ${bit}`);
        else assert.equal(n.stderr, nativeErrorLine(out.error, file), `${v.name} bit ${bit}`);
        ++compared;
      }
    });
  }
  fs.rmSync(dir, { recursive: true });
  console.log(`# ${flips} bit flips, ${accepted} accepted, ${compared} compared with csrbf-dec`);
  // The decoder still works after all of them.
  decoder.decode(valid[2].bytes);
  assert.equal(decoder.dump(), fs.readFileSync(valid[2].file.replace(/\.csrbf$/, '.dump'), 'utf8'));
});

test('limits: maxPoints and the mesh limits are limit-exceeded errors', async () => {
  const small = await CsrbfDecoder.create({ maxPoints: 100 });
  assert.throws(() => small.decode(valid[2].bytes), (e) => e.codeName === 'limit exceeded');
  small.dispose();
  decoder.decode(valid[2].bytes);
  assert.throws(() => decoder.mesh(64, { maxTriangles: 1000 }), (e) => e.code === 8);
  assert.throws(() => decoder.mesh(64, { maxCells: 10 }), (e) => e.code === 8);
  // evaluate(): the batch's center tests, by default 16,384 per query.
  const near = new Float64Array(decoder.decode(valid[2].bytes).centers.slice(0, 30));
  assert.throws(() => decoder.evaluate(near, { maxCenterTests: 1 }), (e) => e.code === 8);
  assert.equal(decoder.evaluate(near, { maxCenterTests: 2 ** 40 }).values.length, 10);
  assert.equal(decoder.evaluate(near).values.length, 10);
  assert.throws(() => decoder.evaluate(near, { maxCenterTests: -1 }), (e) => e.code === 9);
  await assert.rejects(CsrbfDecoder.create({ maxPoints: 0 }), (e) => e.code === 9);
});

test('misuse is an invalid-argument CsrbfError', async () => {
  const d = await CsrbfDecoder.create();
  const invalidArgument = (e) => e instanceof CsrbfDecoder.Error && e.code === 9;
  assert.throws(() => d.evaluate(new Float64Array(3)), invalidArgument);  // nothing decoded
  assert.throws(() => d.mesh(), invalidArgument);
  assert.throws(() => d.decode([1, 2, 3]), invalidArgument);
  d.decode(valid[2].bytes);
  assert.throws(() => d.evaluate(new Float64Array(4)), invalidArgument);
  assert.throws(() => d.mesh(4), invalidArgument);      // below kMinMeshResolution
  assert.throws(() => d.mesh(5000), invalidArgument);   // above kMaxMeshResolution
  assert.throws(() => d.mesh(64.5), invalidArgument);
  assert.equal(d.evaluate(new Float32Array(0)).values.length, 0);
  d.dispose();
  assert.throws(() => d.decode(valid[2].bytes), invalidArgument);
});

test('release() returns every byte the decoded model and its meshes took', async () => {
  const d = await CsrbfDecoder.create();
  const round = () => {
    for (const v of valid) {
      d.decode(v.bytes);
      d.mesh(32);
      d.evaluate(new Float64Array([0, 0, 0, 1, 1, 1]));
      d.dump();
    }
    for (const v of invalid) assert.throws(() => d.decode(v.bytes));
  };
  // What stays between calls is bounded: the text of the last error.
  round();
  d.release();
  const baseline = d.heapInUse();
  for (let r = 0; r < 3; ++r) {
    round();
    d.decode(valid[2].bytes);
    assert.ok(d.heapInUse() > baseline + 10000);
    d.release();
    assert.equal(d.heapInUse(), baseline, `round ${r}: bytes still allocated after release()`);
  }
  d.dispose();
});

test('a decoder whose heap runs out stops with an out-of-memory CsrbfError; a new one works', async () => {
  const d = await CsrbfDecoder.create();
  d.decode(valid[2].bytes);
  // White box: fill the 2 GiB heap from outside so that the mesher's next
  // allocation fails inside C++ (which aborts the module).
  const m = d._m, blocks = [];
  for (const size of [64 << 20, 1 << 20, 64 << 10]) {
    for (let p; (p = m._malloc(size)); ) blocks.push(p);
  }
  assert.ok(m.HEAPU8.length > 1.9 * 2 ** 30, `heap only ${m.HEAPU8.length} bytes`);
  const outOfMemory = (e) => e instanceof CsrbfDecoder.Error && e.code === 10 && e.codeName === 'out of memory';
  assert.throws(() => d.mesh(128), (e) => outOfMemory(e) && /module stopped/.test(e.message));
  assert.throws(() => d.decode(valid[2].bytes), (e) => outOfMemory(e) && /module stopped/.test(e.message));
  d.dispose();
  const fresh = await CsrbfDecoder.create();
  fresh.decode(valid[2].bytes);
  assert.ok(fresh.mesh(32).triangleCount > 0);
  fresh.dispose();
});

test('zstd in the module: frames from the zstd tool, and broken ones', () => {
  // The module's zstd.h (wasm/zstd) against frames libzstd's own CLI wrote.
  const m = decoder._m;  // white box: the raw exports under the API
  const random = rng(7);
  const dir = tempDir();
  const probe = (frame, capacity) => {
    const src = m._malloc(frame.length + 1), dst = m._malloc(capacity + 1), out = m._malloc(24);
    m.HEAPU8.set(frame, src);
    m._csrbf_test_zstd(src, frame.length, dst, capacity, out);
    const r = Array.from(new Float64Array(m.HEAPU8.buffer, out, 3));
    const data = m.HEAPU8.slice(dst, dst + Math.max(0, r[2]));
    for (const p of [src, dst, out]) m._free(p);
    return { contentSize: r[0], frameSize: r[1], result: r[2], data };
  };
  for (const size of [0, 1, 100, 5000, 300000]) {
    // Compressible but not trivial: small random integers.
    const plain = Buffer.from(Array.from({ length: size }, () => Math.floor(random() * 16)));
    fs.writeFileSync(path.join(dir, 'plain'), plain);
    for (const flags of [['--check'], ['--no-check'], ['--check', '--ultra', '-22']]) {
      execFileSync('zstd', ['-q', '-f', ...flags, path.join(dir, 'plain'), '-o', path.join(dir, 'z')]);
      const frame = new Uint8Array(fs.readFileSync(path.join(dir, 'z')));
      const what = `${size} bytes, zstd ${flags.join(' ')}`;
      const ok = probe(frame, size);
      assert.equal(ok.contentSize, size, what);
      assert.equal(ok.frameSize, frame.length, what);
      assert.equal(ok.result, size, what);
      assert.ok(Buffer.from(ok.data).equals(plain), what);
      assert.equal(probe(frame, Math.max(0, size - 1)).result, size ? -70 : 0, what);  // dst too small
      assert.equal(probe(frame.subarray(0, frame.length - 1), size).result, -72, what);  // truncated
      const extra = new Uint8Array(frame.length + 1);
      extra.set(frame);
      assert.equal(probe(extra, size).result, -72, what);  // a byte after the frame
      if (flags.includes('--check')) {
        const bad = frame.slice();
        bad[bad.length - 1] ^= 0x40;
        assert.equal(probe(bad, size).result, -22, `${what}: checksum`);
      }
    }
  }
  // A frame declaring one byte more than it holds is corrupt, not short output.
  const plain = Buffer.alloc(4000, 7);
  fs.writeFileSync(path.join(dir, 'plain'), plain);
  execFileSync('zstd', ['-q', '-f', '--no-check', path.join(dir, 'plain'), '-o', path.join(dir, 'z')]);
  const frame = new Uint8Array(fs.readFileSync(path.join(dir, 'z')));
  assert.equal(frame[4] >> 6, 1, 'expected a 2-byte content size field');
  const longer = frame.slice();
  longer[5] += 1;
  assert.equal(probe(longer, 4001).result, -20);
  assert.equal(probe(new Uint8Array([1, 2, 3, 4, 5, 6]), 10).contentSize, -2);  // no magic
  fs.rmSync(dir, { recursive: true });
});

test('module size: decoder and mesher under 300 KB gzip', () => {
  let total = 0;
  for (const f of ['csrbf.wasm', 'csrbf.js']) {
    const bytes = fs.readFileSync(path.join(webDir, f));
    const gz = zlib.gzipSync(bytes, { level: 9 }).length;
    console.log(`# ${f}: ${bytes.length} bytes, ${gz} gzip -9`);
    total += gz;
  }
  console.log(`# module total ${total} bytes gzip`);
  assert.ok(total < 300 * 1024, `${total} bytes gzip`);
});
