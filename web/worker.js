// The viewer's decoding thread: the WebAssembly decoder runs here so that a
// large file never blocks the page. One request at a time:
//   in:  { id, bytes: ArrayBuffer of a .csrbf file, resolution }
//   out: { id, ok: true, info, points, centers (Float32Array, 3 per point),
//          mesh: { positions, normals, indices, vertexCount, triangleCount },
//          timings: { decodeMs, meshMs } }
//     or { id, ok: false, error: { code, codeName, message, offset } }
// All arrays are transferred, not copied.
importScripts('csrbf.js');

let decoder = CsrbfDecoder.create();

onmessage = async (event) => {
  const { id, bytes, resolution } = event.data;
  try {
    const d = await decoder;
    const t0 = performance.now();
    const model = d.decode(new Uint8Array(bytes));
    const t1 = performance.now();
    const mesh = d.mesh(resolution);
    const t2 = performance.now();
    d.release();
    // WebGL draws float32; the decoded binary64 values round once here.
    const points = Float32Array.from(model.points);
    const centers = Float32Array.from(model.centers);
    postMessage({
      id, ok: true, info: model.info, points, centers, mesh,
      timings: { decodeMs: t1 - t0, meshMs: t2 - t1 },
    }, [points.buffer, centers.buffer, mesh.positions.buffer, mesh.normals.buffer,
        mesh.indices.buffer]);
  } catch (e) {
    // A decoder that ran out of memory has stopped; the next file gets a new one.
    if (e && e.code === 10) decoder = CsrbfDecoder.create();
    postMessage({
      id, ok: false,
      error: e instanceof CsrbfDecoder.Error
        ? { code: e.code, codeName: e.codeName, message: e.message, offset: e.offset }
        : { code: -1, codeName: 'internal error', message: String(e && e.message || e) },
    });
  }
};
