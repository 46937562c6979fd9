// The JavaScript API of the WebAssembly .csrbf decoder (csrbf.js + csrbf.wasm).
//
//   const decoder = await CsrbfDecoder.create();       // loads csrbf.wasm
//   const model = decoder.decode(bytes);                // bytes: Uint8Array of a .csrbf file
//   model.points        Float64Array, 3 per decoded surface point (model units)
//   model.normals       Float64Array, 3 per point (unit normals)
//   model.centers       Float64Array, 3 per RBF center (2N: surface, then off-surface)
//   model.coefficients  Float32Array, one lambda per center, bit-exact as decoded
//   model.info          the figures of `csrbf-info --json` that need only the decoder
//   decoder.evaluate(queries)  queries: Float32Array or Float64Array, 3 per point;
//                              returns { values: Float64Array, gradients: Float64Array }
//   decoder.evaluate(queries, { coverage: true })
//                              also coverage: Uint32Array, the number of centers within
//                              sigma of each query. 0 = outside the union of the kernel
//                              supports, where f = 0 and grad f = 0 exactly (as on the
//                              surface) but say nothing; the sign of f (< 0 inside)
//                              means something only where coverage >= 1
//   decoder.evaluate(queries, { maxCenterTests })
//                              the batch's work limit: center tests in all (default
//                              16,384 per query, as csrbf-dec --eval); past it a
//                              CsrbfError with code 8 (limit exceeded)
//   decoder.mesh(resolution)   the zero set f = 0 meshed at `resolution` grid cells along
//                              the longest side (default 128); returns { positions, normals
//                              (Float32Array, 3 per vertex), indices (Uint32Array, 3 per
//                              triangle, counter-clockwise from outside), vertexCount,
//                              triangleCount }
//   decoder.dump()             the canonical dump (spec §12.2) as a string
//   decoder.release()          frees the decoded model (the decoder stays usable)
//   decoder.dispose()          frees everything; the decoder cannot be used again
//   decoder.heapInUse()        bytes allocated in the module's heap (for leak checks)
//
// Errors are thrown as CsrbfDecoder.Error (a CsrbfError): `code` is the
// library's ErrorCode value (spec §11.2), `codeName` its name ("truncated"),
// `offset` the byte offset of the problem in the file when one applies, and
// `message` the library's own text. A file is untrusted input: any bytes give
// a model or a CsrbfError, never a crash. Should the module itself stop (it
// ran out of its 2 GiB heap), the error has code 10 (out of memory) and that
// decoder is unusable from then on; create another.
//
// One decoder holds one decoded file at a time: decode() replaces it, and
// evaluate(), mesh() and dump() work on it. All returned arrays are copies the
// caller owns. Limits: create({ maxPoints }) bounds the points a file may
// declare (default 2^21, at most 2^24), and mesh(resolution, { maxCells,
// maxTriangles }) the mesh work (defaults 2^21 cells, 2^22 triangles); both
// are kLimitExceeded (code 8) past them. Not thread-safe: use one decoder per
// worker.
var CsrbfDecoder = (function () {
  'use strict';
  var kInvalidArgument = 9;
  var kOutOfMemory = 10;
  var isNode = typeof process === 'object' && process.versions != null &&
               process.versions.node != null && typeof window === 'undefined' &&
               typeof importScripts === 'undefined';
  var utf8 = new TextDecoder('utf-8');

  class CsrbfError extends Error {
    constructor(code, codeName, message, offset) {
      super(message);
      this.name = 'CsrbfError';
      this.code = code;
      this.codeName = codeName;
      if (offset !== undefined) this.offset = offset;
    }
  }

  function argumentError(what) {
    return new CsrbfError(kInvalidArgument, 'invalid argument', 'invalid argument: ' + what);
  }

  class Decoder {
    // options: maxPoints; wasmBinary (the bytes of csrbf.wasm) or locateFile
    // (emscripten's hook) to load the module from elsewhere than beside csrbf.js.
    static async create(options) {
      options = options || {};
      var maxPoints = options.maxPoints === undefined ? (1 << 21) : options.maxPoints;
      if (!Number.isInteger(maxPoints) || maxPoints < 1 || maxPoints > (1 << 24))
        throw argumentError('maxPoints must be an integer in 1..' + (1 << 24));
      var args = {};
      if (options.locateFile) args.locateFile = options.locateFile;
      if (options.wasmBinary) {
        args.wasmBinary = options.wasmBinary;
      } else if (isNode) {
        // Emscripten 3.1.6 would fetch() a file path under Node 18+, which fails.
        args.wasmBinary = require('fs').readFileSync(require('path').join(__dirname, 'csrbf.wasm'));
      }
      var module = await createCsrbfModule(args);
      return new Decoder(module, maxPoints);
    }

    constructor(module, maxPoints) {
      this._m = module;
      this._maxPoints = maxPoints;
      this._model = 0;
      this._stopped = null;
    }

    decode(bytes) {
      if (!(bytes instanceof Uint8Array)) throw argumentError('decode() takes a Uint8Array');
      return this._run(() => {
        this._freeModel();
        var m = this._m;
        var src = this._alloc(Math.max(bytes.length, 1));
        var out = this._alloc(4);
        try {
          m.HEAPU8.set(bytes, src);
          this._check(m._csrbf_decode(src, bytes.length, this._maxPoints, out));
          this._model = m.HEAPU32[out >> 2];
        } finally {
          m._free(src);
          m._free(out);
        }
        var model = this._model;
        var n = m._csrbf_model_points(model);
        var c = m._csrbf_model_centers(model);
        return {
          points: this._copy(Float64Array, m._csrbf_model_positions(model), 3 * n),
          normals: this._copy(Float64Array, m._csrbf_model_normals(model), 3 * n),
          centers: this._copy(Float64Array, m._csrbf_model_center_positions(model), 3 * c),
          coefficients: this._copy(Float32Array, m._csrbf_model_coefficients(model), c),
          info: JSON.parse(this._string(m._csrbf_model_info(model))),
        };
      });
    }

    evaluate(queries, options) {
      if (!(queries instanceof Float32Array || queries instanceof Float64Array) ||
          queries.length % 3 !== 0)
        throw argumentError('evaluate() takes a Float32Array or Float64Array of x, y, z triples');
      var withCoverage = !!(options && options.coverage);
      var maxCenterTests = options && options.maxCenterTests !== undefined ? options.maxCenterTests : 0;
      if (!Number.isSafeInteger(maxCenterTests) || maxCenterTests < 0)
        throw argumentError('maxCenterTests must be a non-negative integer');
      return this._run(() => {
        var model = this._requireModel();
        var m = this._m;
        var count = queries.length / 3;
        var q = this._alloc(Math.max(8 * queries.length, 8));
        var values = this._alloc(Math.max(8 * count, 8));
        var gradients = this._alloc(Math.max(8 * queries.length, 8));
        var coverage = withCoverage ? this._alloc(Math.max(4 * count, 4)) : 0;
        try {
          m.HEAPF64.set(queries, q >> 3);
          this._check(m._csrbf_evaluate(model, q, count, values, gradients, coverage, maxCenterTests));
          var out = {
            values: this._copy(Float64Array, values, count),
            gradients: this._copy(Float64Array, gradients, 3 * count),
          };
          if (withCoverage) out.coverage = this._copy(Uint32Array, coverage, count);
          return out;
        } finally {
          m._free(q);
          m._free(values);
          m._free(gradients);
          if (coverage) m._free(coverage);
        }
      });
    }

    mesh(resolution, options) {
      resolution = resolution === undefined ? 128 : resolution;
      options = options || {};
      var maxCells = options.maxCells === undefined ? 2 ** 21 : options.maxCells;
      var maxTriangles = options.maxTriangles === undefined ? 2 ** 22 : options.maxTriangles;
      if (!Number.isInteger(resolution)) throw argumentError('the mesh resolution must be an integer');
      if (!Number.isSafeInteger(maxCells) || !Number.isSafeInteger(maxTriangles) || maxCells < 0 ||
          maxTriangles < 0)
        throw argumentError('maxCells and maxTriangles must be non-negative integers');
      return this._run(() => {
        var model = this._requireModel();
        var m = this._m;
        var out = this._alloc(4);
        var mesh = 0;
        try {
          // The library bounds resolution, cells and triangles (csrbf/mesh.h).
          this._check(m._csrbf_mesh(model, Math.max(-1, Math.min(resolution, 1 << 30)), maxCells,
                                    maxTriangles, out));
          mesh = m.HEAPU32[out >> 2];
          var v = m._csrbf_mesh_vertices(mesh);
          var t = m._csrbf_mesh_triangles(mesh);
          return {
            positions: this._copy(Float32Array, m._csrbf_mesh_positions(mesh), 3 * v),
            normals: this._copy(Float32Array, m._csrbf_mesh_normals(mesh), 3 * v),
            indices: this._copy(Uint32Array, m._csrbf_mesh_indices(mesh), 3 * t),
            vertexCount: v,
            triangleCount: t,
          };
        } finally {
          if (mesh) m._csrbf_mesh_free(mesh);
          m._free(out);
        }
      });
    }

    dump() {
      return this._run(() => {
        var text = this._string(this._m._csrbf_model_dump(this._requireModel()));
        this._m._csrbf_release_dump();
        return text;
      });
    }

    release() {
      if (this._m && !this._stopped) this._freeModel();
    }

    dispose() {
      this.release();
      this._m = null;  // the WebAssembly instance and its heap go with the last reference
    }

    // Bytes allocated in the module's heap; for tests that check release().
    heapInUse() {
      return this._run(() => this._m._csrbf_heap_in_use());
    }

    _run(body) {
      if (this._stopped) throw this._stopped;
      if (!this._m) throw argumentError('the decoder was disposed');
      try {
        return body();
      } catch (e) {
        if (e instanceof CsrbfError) throw e;
        // The module aborted: it could not grow its heap (the only abort a file
        // can cause, since the library returns every error as a status). Its
        // state is lost, so this decoder stops here.
        this._model = 0;
        this._stopped = new CsrbfError(kOutOfMemory, 'out of memory',
            'out of memory: the WebAssembly module stopped (' + (e && e.message) +
            '); create a new decoder');
        throw this._stopped;
      }
    }

    _alloc(bytes) {
      var p = this._m._malloc(bytes);
      if (!p) throw new CsrbfError(kOutOfMemory, 'out of memory', 'out of memory: ' + bytes + ' bytes');
      return p;
    }

    _check(code) {
      if (code === 0) return;
      var m = this._m;
      var offset = m._csrbf_error_offset();
      throw new CsrbfError(code, this._string(m._csrbf_error_name(code)),
                           this._string(m._csrbf_error_text()), offset >= 0 ? offset : undefined);
    }

    _requireModel() {
      if (!this._model) throw argumentError('no file decoded yet');
      return this._model;
    }

    _freeModel() {
      if (this._model) this._m._csrbf_model_free(this._model);
      this._model = 0;
    }

    _copy(Type, pointer, length) {
      if (length === 0) return new Type(0);
      return new Type(this._m.HEAPU8.buffer, pointer, length).slice();
    }

    _string(pointer) {
      var heap = this._m.HEAPU8;
      return utf8.decode(heap.subarray(pointer, heap.indexOf(0, pointer)));
    }
  }

  Decoder.Error = CsrbfError;
  return Decoder;
})();

if (typeof module === 'object' && module.exports) {
  module.exports = CsrbfDecoder;
} else if (typeof globalThis === 'object') {
  globalThis.CsrbfDecoder = CsrbfDecoder;
}
