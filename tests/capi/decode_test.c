/* The decoding half of the C API, from C, linked against the decoder-only
 * library libcsrbfcodec_dec:
 *  - every valid vector of spec/vectors decodes to its .dump (the canonical
 *    dump of spec §12.2, which conformance_tests checks the C++ decoder
 *    against), written here from the C accessors, and f at its probe points
 *    matches within the relative 1e-9 of spec §12.3;
 *  - streamed in random splits, each gives the same dump;
 *  - every proper prefix fails with CSRBF_TRUNCATED (and a sample of them
 *    streamed, then finished);
 *  - every invalid vector fails with the error its .txt names, and the
 *    thread's last error reads as the C++ decoder's message and offset;
 *  - mesh extraction and coverage on a decoded sphere; limits; bad arguments.
 *
 * Usage: capi_decode_test --valid FILE.csrbf... --invalid FILE.csrbf... */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csrbf.h"
#include "test_util.h"

static Buffer Expected(const char* vector, const char* ext) {
  char path[4096];
  ReplaceExtension(vector, ext, path, sizeof path);
  return ReadFile(path);
}

static csrbf_decoded* DecodeOrFail(const Buffer* file, const char* name) {
  csrbf_decoded* d = NULL;
  CHECK_STATUS(csrbf_decode((const uint8_t*)file->data, file->size, NULL, &d), CSRBF_OK, name);
  return d;
}

/* f at the `probe x y z f` lines of the vector's .txt (spec §12.3). */
static void CheckProbes(const csrbf_decoded* d, const char* vector) {
  Buffer txt = Expected(vector, ".txt");
  csrbf_implicit* f = NULL;
  const char* line = txt.data;
  int probes = 0;
  CHECK(txt.size > 0, vector);
  CHECK_STATUS(csrbf_implicit_create(d, &f), CSRBF_OK, vector);
  while (f && line && *line) {
    double x[3], expected, value, gradient[3];
    if (sscanf(line, "probe %lf %lf %lf %lf", &x[0], &x[1], &x[2], &expected) == 4) {
      CHECK_STATUS(csrbf_implicit_evaluate(f, x, 1, &value, gradient), CSRBF_OK, vector);
      CHECK(fabs(value - expected) <= 1e-9 * (1 + fabs(expected)), vector);
      ++probes;
    }
    line = strchr(line, '\n');
    if (line) ++line;
  }
  CHECK(probes > 0, vector);
  csrbf_implicit_free(f);
  BufferFree(&txt);
}

/* Pushes the file in random pieces (empty ones included) and returns the
 * decoded file, checking every status on the way. */
static csrbf_decoded* StreamInPieces(const Buffer* file, uint32_t* rng, size_t max_piece,
                                     const char* name) {
  csrbf_stream* s = NULL;
  csrbf_decoded* d = NULL;
  csrbf_header h;
  size_t at = 0;
  h.struct_size = sizeof h;
  CHECK_STATUS(csrbf_stream_create(NULL, &s), CSRBF_OK, name);
  if (!s) return NULL;
  CHECK_STATUS(csrbf_stream_get_header(s, &h), CSRBF_NEED_MORE_INPUT, name);
  while (at < file->size) {
    size_t piece = NextRandom(rng) % (max_piece + 1);
    csrbf_status st;
    if (piece > file->size - at) piece = file->size - at;
    st = csrbf_stream_push(s, (const uint8_t*)file->data + at, piece);
    at += piece;
    CHECK_STATUS(st, at == file->size ? CSRBF_OK : CSRBF_NEED_MORE_INPUT, name);
    if (st != CSRBF_OK && st != CSRBF_NEED_MORE_INPUT) break;
  }
  CHECK_STATUS(csrbf_stream_get_header(s, &h), CSRBF_OK, name);
  CHECK_STATUS(csrbf_stream_finish(s, &d), CSRBF_OK, name);
  /* Spent: nothing more goes in or comes out. */
  CHECK_STATUS(csrbf_stream_push(s, (const uint8_t*)file->data, 1), CSRBF_INVALID_ARGUMENT, name);
  {
    csrbf_decoded* again = NULL;
    CHECK_STATUS(csrbf_stream_finish(s, &again), CSRBF_INVALID_ARGUMENT, name);
    CHECK(again == NULL, name);
  }
  csrbf_stream_free(s);
  return d;
}

static void TestValidVector(const char* vector, uint32_t* rng) {
  Buffer file = ReadFile(vector), dump = Expected(vector, ".dump"), got;
  csrbf_decoded* d;
  csrbf_header h;
  int split;
  CHECK(file.size > 0 && dump.size > 0, vector);
  d = DecodeOrFail(&file, vector);
  if (!d) goto done;
  got = CanonicalDump(d);
  CHECK(got.size == dump.size && memcmp(got.data, dump.data, dump.size) == 0, vector);
  BufferFree(&got);
  h.struct_size = sizeof h;
  CHECK_STATUS(csrbf_decoded_get_header(d, &h), CSRBF_OK, vector);
  CHECK(h.format_major == csrbf_format_version_major(), vector);
  CHECK(h.center_count == 2 * h.point_count, vector);
  CHECK(csrbf_decoded_point_count(d) == h.point_count, vector);
  CHECK(csrbf_decoded_center_count(d) == h.center_count, vector);
  CHECK(csrbf_decoded_file_bytes(d) == file.size, vector);
  CheckProbes(d, vector);
  csrbf_decoded_free(d);

  /* Random splits: mostly small pieces, some byte by byte, some large. */
  for (split = 0; split < 12; ++split) {
    const size_t max_piece = split < 4 ? 1 : split < 8 ? 17 : 600;
    csrbf_decoded* s = StreamInPieces(&file, rng, max_piece, vector);
    if (!s) continue;
    got = CanonicalDump(s);
    CHECK(got.size == dump.size && memcmp(got.data, dump.data, dump.size) == 0, vector);
    BufferFree(&got);
    csrbf_decoded_free(s);
  }
done:
  BufferFree(&file);
  BufferFree(&dump);
}

/* Every proper prefix of a valid file is a truncated file. */
static void TestTruncations(const char* vector) {
  Buffer file = ReadFile(vector);
  size_t n;
  for (n = 0; n < file.size; ++n) {
    csrbf_decoded* d = (csrbf_decoded*)&n; /* must be overwritten with NULL */
    csrbf_stream* s = NULL;
    csrbf_status st = csrbf_decode((const uint8_t*)file.data, n, NULL, &d);
    CHECK_STATUS(st, CSRBF_TRUNCATED, vector);
    CHECK(d == NULL, vector);
    CHECK(csrbf_last_error_message()[0] != '\0', vector);
    CHECK(csrbf_last_error_offset() <= n, vector);
    /* The same prefix streamed in two pieces, then finished: for a sample
     * of the prefixes (each costs a decode of the streams it completes). */
    if (n > 64 && n % 13 != 0) continue;
    CHECK_STATUS(csrbf_stream_create(NULL, &s), CSRBF_OK, vector);
    CHECK_STATUS(csrbf_stream_push(s, (const uint8_t*)file.data, n / 2), CSRBF_NEED_MORE_INPUT,
                 vector);
    CHECK_STATUS(csrbf_stream_push(s, (const uint8_t*)file.data + n / 2, n - n / 2),
                 CSRBF_NEED_MORE_INPUT, vector);
    CHECK_STATUS(csrbf_stream_finish(s, &d), CSRBF_TRUNCATED, vector);
    CHECK(d == NULL, vector);
    /* Sticky: the stream keeps saying so. */
    CHECK_STATUS(csrbf_stream_push(s, (const uint8_t*)file.data + n, 1), CSRBF_TRUNCATED, vector);
    csrbf_stream_free(s);
    if (g_failures > 20) break; /* one broken decoder need not print 10,000 lines */
  }
  BufferFree(&file);
}

/* The .txt names the error ("expect checksum mismatch") and what this
 * library's C++ decoder says ("# this decoder says: <name>: <message> (at
 * byte <offset>)"); the C API must report both. */
static void TestInvalidVector(const char* vector) {
  Buffer file = ReadFile(vector), txt = Expected(vector, ".txt"), said = {NULL, 0, 0};
  csrbf_decoded* d = NULL;
  csrbf_status st;
  const char *expect, *says;
  CHECK(file.size > 0 && txt.size > 0, vector);
  st = csrbf_decode((const uint8_t*)file.data, file.size, NULL, &d);
  CHECK(st != CSRBF_OK && d == NULL, vector);
  expect = txt.data ? strstr(txt.data, "expect ") : NULL;
  CHECK(expect != NULL, vector);
  if (expect) {
    const char* name = csrbf_status_name(st);
    CHECK(strncmp(expect + 7, name, strlen(name)) == 0 && expect[7 + strlen(name)] == '\n', vector);
  }
  BufferPrintf(&said, "%s: %s", csrbf_status_name(st), csrbf_last_error_message());
  if (csrbf_last_error_offset() != CSRBF_NO_OFFSET)
    BufferPrintf(&said, " (at byte %lu)", (unsigned long)csrbf_last_error_offset());
  says = txt.data ? strstr(txt.data, "this decoder says: ") : NULL;
  CHECK(says != NULL, vector);
  if (says) {
    says += strlen("this decoder says: ");
    CHECK(strncmp(says, said.data, said.size) == 0 && says[said.size] == '\n', said.data);
  }
  BufferFree(&said);
  BufferFree(&file);
  BufferFree(&txt);
}

static int CompareU64(const void* a, const void* b) {
  const uint64_t x = *(const uint64_t*)a, y = *(const uint64_t*)b;
  return x < y ? -1 : x > y;
}

/* Centers c of the decoded file with |x - c| < sigma, counted over all of
 * them: what the coverage must equal. */
static uint32_t BruteCoverage(const csrbf_decoded* d, double sigma, const double* x) {
  const double* c = csrbf_decoded_centers(d);
  const size_t m = csrbf_decoded_center_count(d);
  uint32_t n = 0;
  size_t j;
  for (j = 0; j < m; ++j) {
    const double dx = x[0] - c[3 * j], dy = x[1] - c[3 * j + 1], dz = x[2] - c[3 * j + 2];
    n += dx * dx + dy * dy + dz * dz < sigma * sigma;
  }
  return n;
}

/* Coverage on the decoded unit sphere: the brute-force count at random
 * points around it, >= 1 at every center and near the surface, 0 (with f = 0
 * and grad f = 0) at the middle and far outside, and the values of
 * csrbf_implicit_evaluate unchanged. */
static void TestCoverage(const char* sphere_vector, uint32_t* rng) {
  Buffer file = ReadFile(sphere_vector);
  csrbf_decoded* d = DecodeOrFail(&file, sphere_vector);
  csrbf_implicit* f = NULL;
  csrbf_header h;
  enum { kRandom = 2000 };
  double* q = (double*)malloc(3 * kRandom * sizeof *q);
  double* values = (double*)malloc(kRandom * sizeof *values);
  double* plain = (double*)malloc(kRandom * sizeof *plain);
  double* gradients = (double*)malloc(3 * kRandom * sizeof *gradients);
  uint32_t* coverage = (uint32_t*)malloc(kRandom * sizeof *coverage);
  const double* centers = csrbf_decoded_centers(d);
  const size_t m = csrbf_decoded_center_count(d);
  size_t i, outside = 0;
  double nearest_to_middle = INFINITY;
  h.struct_size = sizeof h;
  CHECK_STATUS(csrbf_decoded_get_header(d, &h), CSRBF_OK, "coverage");
  CHECK_STATUS(csrbf_implicit_create(d, &f), CSRBF_OK, "coverage");
  CHECK(q && values && plain && gradients && coverage, "coverage setup");
  for (i = 0; i < m; ++i) {
    const double* c = centers + 3 * i;
    const double r = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    if (r < nearest_to_middle) nearest_to_middle = r;
  }
  /* So the middle of the sphere is beyond every support. */
  CHECK(nearest_to_middle > h.sigma, "sigma below the sphere's radius");
  if (q && values && plain && gradients && coverage && f) {
    for (i = 0; i < 3 * kRandom; ++i)
      q[i] = 3.0 * ((double)(NextRandom(rng) % 1000000) / 1e6) - 1.5;
    CHECK_STATUS(csrbf_implicit_evaluate_coverage(f, q, kRandom, values, gradients, coverage),
                 CSRBF_OK, "coverage");
    CHECK_STATUS(csrbf_implicit_evaluate(f, q, kRandom, plain, NULL), CSRBF_OK, "coverage");
    for (i = 0; i < kRandom; ++i) {
      CHECK(coverage[i] == BruteCoverage(d, h.sigma, q + 3 * i), "coverage = brute-force count");
      CHECK(memcmp(&values[i], &plain[i], sizeof(double)) == 0, "coverage changes no value");
      if (coverage[i] == 0) {
        CHECK(values[i] == 0 && gradients[3 * i] == 0 && gradients[3 * i + 1] == 0 &&
                  gradients[3 * i + 2] == 0,
              "f = 0 and grad f = 0 outside the supports");
        ++outside;
      }
    }
    CHECK(outside > 100 && outside < kRandom - 100, "random points both inside and outside");
    /* Every center, and each surface point moved 0.5 sigma along its normal. */
    for (i = 0; i < m; ++i) {
      double value;
      uint32_t covered = 0;
      CHECK_STATUS(csrbf_implicit_evaluate_coverage(f, centers + 3 * i, 1, &value, NULL, &covered),
                   CSRBF_OK, "coverage");
      CHECK(covered >= 1, "a center is covered");
    }
    for (i = 0; i < csrbf_decoded_point_count(d); ++i) {
      const double* p = csrbf_decoded_positions(d) + 3 * i;
      const double* n = csrbf_decoded_normals(d) + 3 * i;
      int side;
      for (side = -1; side <= 1; side += 2) {
        const double x[3] = {p[0] + side * 0.5 * h.sigma * n[0], p[1] + side * 0.5 * h.sigma * n[1],
                             p[2] + side * 0.5 * h.sigma * n[2]};
        double value;
        uint32_t covered = 0;
        CHECK_STATUS(csrbf_implicit_evaluate_coverage(f, x, 1, &value, NULL, &covered), CSRBF_OK,
                     "coverage");
        CHECK(covered >= 1, "near the surface is covered");
      }
    }
    {
      /* The middle of the unit sphere and a point far outside: no center
       * within sigma; a NaN point: 0. */
      const double far[9] = {0, 0, 0, 4, -3, 2, NAN, 0, 0};
      double value[3], gradient[9];
      uint32_t covered[3] = {7, 7, 7};
      CHECK_STATUS(csrbf_implicit_evaluate_coverage(f, far, 3, value, gradient, covered), CSRBF_OK,
                   "coverage");
      CHECK(covered[0] == 0 && covered[1] == 0 && covered[2] == 0, "uncovered");
      CHECK(value[0] == 0 && gradient[0] == 0 && value[1] == 0, "f = 0 uncovered");
    }
    /* The statuses of csrbf_implicit_evaluate; coverage may be NULL. */
    CHECK_STATUS(csrbf_implicit_evaluate_coverage(NULL, q, 1, values, NULL, coverage),
                 CSRBF_INVALID_ARGUMENT, "NULL f");
    CHECK_STATUS(csrbf_implicit_evaluate_coverage(f, NULL, 1, values, NULL, coverage),
                 CSRBF_INVALID_ARGUMENT, "NULL points");
    CHECK_STATUS(csrbf_implicit_evaluate_coverage(f, q, 1, NULL, NULL, coverage),
                 CSRBF_INVALID_ARGUMENT, "NULL values");
    CHECK_STATUS(csrbf_implicit_evaluate_coverage(f, q, 1, values, NULL, NULL), CSRBF_OK,
                 "NULL coverage");
  }
  free(q);
  free(values);
  free(plain);
  free(gradients);
  free(coverage);
  csrbf_implicit_free(f);
  csrbf_decoded_free(d);
  BufferFree(&file);
}

/* The support-weight floor of csrbf_mesh_extract_advanced: the default 1 is
 * csrbf_mesh_extract's, and on the well-sampled sphere 0 cuts nothing either
 * (every grid point near it has W well above 1); a floor above every grid
 * point's weight leaves no supported point, hence no triangle. */
static void TestMeshFloor(const csrbf_implicit* f, const csrbf_decoded* d, size_t triangles) {
  const double* p = csrbf_decoded_positions(d);
  const size_t n = csrbf_decoded_point_count(d);
  csrbf_mesh* m = NULL;
  CHECK_STATUS(csrbf_mesh_extract_advanced(f, p, n, 24, 1.0, &m), CSRBF_OK, "floor 1");
  CHECK(csrbf_mesh_triangle_count(m) == triangles, "floor 1 is the default");
  csrbf_mesh_free(m);
  m = NULL;
  CHECK_STATUS(csrbf_mesh_extract_advanced(f, p, n, 24, 0.0, &m), CSRBF_OK, "floor 0");
  CHECK(csrbf_mesh_triangle_count(m) == triangles, "floor 0 on the sphere");
  csrbf_mesh_free(m);
  m = NULL;
  CHECK_STATUS(csrbf_mesh_extract_advanced(f, p, n, 24, 1e9, &m), CSRBF_OK, "floor 1e9");
  CHECK(csrbf_mesh_triangle_count(m) == 0 && csrbf_mesh_vertex_count(m) == 0, "floor 1e9");
  csrbf_mesh_free(m);
}

/* A mesh of the decoded sphere: closed, oriented, V - E + F = 2, on f = 0. */
static void TestMesh(const char* sphere_vector) {
  Buffer file = ReadFile(sphere_vector);
  csrbf_decoded* d = DecodeOrFail(&file, sphere_vector);
  csrbf_implicit* f = NULL;
  csrbf_mesh* m = NULL;
  size_t v, t, i, edges_once = 0;
  const double* vertices;
  const uint32_t* triangles;
  uint64_t* edges;
  double* values;
  CHECK_STATUS(csrbf_implicit_create(d, &f), CSRBF_OK, "mesh");
  CHECK_STATUS(
      csrbf_mesh_extract(f, csrbf_decoded_positions(d), csrbf_decoded_point_count(d), 24, &m),
      CSRBF_OK, "mesh");
  v = csrbf_mesh_vertex_count(m);
  t = csrbf_mesh_triangle_count(m);
  vertices = csrbf_mesh_vertices(m);
  triangles = csrbf_mesh_triangles(m);
  CHECK(v > 100 && t > 100 && vertices && triangles && csrbf_mesh_normals(m), "mesh");
  /* Oriented and closed: each directed edge (a, b) once, and (b, a) also there. */
  edges = (uint64_t*)malloc(3 * t * sizeof *edges);
  for (i = 0; edges && i < 3 * t; ++i) {
    const uint64_t a = triangles[i], b = triangles[i % 3 == 2 ? i - 2 : i + 1];
    CHECK(a < v && a != b, "mesh index");
    edges[i] = a << 32 | b;
  }
  if (edges) qsort(edges, 3 * t, sizeof *edges, CompareU64);
  for (i = 0; edges && i < 3 * t; ++i) {
    const uint64_t reverse = (edges[i] & 0xFFFFFFFFu) << 32 | edges[i] >> 32;
    CHECK(i == 0 || edges[i] != edges[i - 1], "each directed edge once");
    CHECK(bsearch(&reverse, edges, 3 * t, sizeof *edges, CompareU64) != NULL, "edge in two faces");
    edges_once += (edges[i] >> 32) < (edges[i] & 0xFFFFFFFFu);
  }
  free(edges);
  CHECK((long)v - (long)edges_once + (long)t == 2, "mesh Euler characteristic");
  values = (double*)malloc(v * sizeof *values);
  CHECK_STATUS(csrbf_implicit_evaluate(f, vertices, v, values, NULL), CSRBF_OK, "mesh");
  for (i = 0; values && i < v; ++i) {
    const double* p = vertices + 3 * i;
    CHECK(fabs(values[i]) < 1e-3, "vertex on f = 0");
    CHECK(fabs(sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - 1) < 0.05, "vertex on the sphere");
  }
  free(values);
  /* Bad mesh arguments. */
  {
    csrbf_mesh* bad = (csrbf_mesh*)&v;
    const double nan_point[3] = {NAN, 0, 0};
    CHECK_STATUS(csrbf_mesh_extract(f, NULL, 0, CSRBF_MIN_MESH_RESOLUTION - 1, &bad),
                 CSRBF_INVALID_ARGUMENT, "low resolution");
    CHECK(bad == NULL, "out cleared");
    CHECK_STATUS(csrbf_mesh_extract(f, NULL, 0, CSRBF_MAX_MESH_RESOLUTION + 1, &bad),
                 CSRBF_INVALID_ARGUMENT, "high resolution");
    CHECK_STATUS(csrbf_mesh_extract(f, nan_point, 1, 32, &bad), CSRBF_INVALID_ARGUMENT, "NaN");
    CHECK_STATUS(csrbf_mesh_extract(f, NULL, 3, 32, &bad), CSRBF_INVALID_ARGUMENT, "NULL points");
    CHECK_STATUS(csrbf_mesh_extract(NULL, NULL, 0, 32, &bad), CSRBF_INVALID_ARGUMENT, "NULL f");
    CHECK_STATUS(csrbf_mesh_extract(f, NULL, 0, 32, NULL), CSRBF_INVALID_ARGUMENT, "NULL out");
    CHECK_STATUS(csrbf_mesh_extract_advanced(f, NULL, 0, 32, -1, &bad), CSRBF_INVALID_ARGUMENT,
                 "negative floor");
    CHECK_STATUS(csrbf_mesh_extract_advanced(f, NULL, 0, 32, NAN, &bad), CSRBF_INVALID_ARGUMENT,
                 "NaN floor");
    CHECK_STATUS(csrbf_mesh_extract_advanced(f, NULL, 0, 32, INFINITY, &bad),
                 CSRBF_INVALID_ARGUMENT, "infinite floor");
    CHECK(bad == NULL, "out cleared");
    CHECK(csrbf_mesh_vertex_count(NULL) == 0 && csrbf_mesh_vertices(NULL) == NULL, "NULL mesh");
    CHECK(csrbf_mesh_triangle_count(NULL) == 0 && csrbf_mesh_triangles(NULL) == NULL, "NULL mesh");
  }
  csrbf_mesh_free(m);
  TestMeshFloor(f, d, t);
  csrbf_implicit_free(f);
  csrbf_decoded_free(d);
  BufferFree(&file);
}

static void TestLimits(const char* vector) {
  Buffer file = ReadFile(vector);
  csrbf_decode_options* o = NULL;
  csrbf_decoded* d = NULL;
  csrbf_stream* s = NULL;
  csrbf_header h;
  h.struct_size = sizeof h;
  CHECK_STATUS(csrbf_decode_options_create(&o), CSRBF_OK, "options");
  CHECK_STATUS(csrbf_decode_options_set_max_points(o, 0), CSRBF_INVALID_ARGUMENT, "0 points");
  CHECK_STATUS(csrbf_decode_options_set_max_points(o, (1u << 24) + 1), CSRBF_INVALID_ARGUMENT,
               "2^24 + 1 points");
  CHECK_STATUS(csrbf_decode_options_set_max_chunk_payload(o, 0), CSRBF_INVALID_ARGUMENT, "0 bytes");
  CHECK_STATUS(csrbf_decode_options_set_max_points(NULL, 5), CSRBF_INVALID_ARGUMENT, "NULL");
  /* Below the file's N = 300: refused as over the caller's limit. */
  CHECK_STATUS(csrbf_decode_options_set_max_points(o, 299), CSRBF_OK, "299 points");
  CHECK_STATUS(csrbf_decode((const uint8_t*)file.data, file.size, o, &d), CSRBF_LIMIT_EXCEEDED,
               "over max_points");
  CHECK(csrbf_last_error_offset() != CSRBF_NO_OFFSET, "limit has an offset");
  CHECK_STATUS(csrbf_decode_options_set_max_points(o, 300), CSRBF_OK, "300 points");
  CHECK_STATUS(csrbf_decode_options_set_max_chunk_payload(o, 64), CSRBF_OK, "64 bytes");
  CHECK_STATUS(csrbf_decode((const uint8_t*)file.data, file.size, o, &d), CSRBF_LIMIT_EXCEEDED,
               "over max_chunk_payload");
  /* The stream copies its options: freeing them changes nothing. */
  CHECK_STATUS(csrbf_decode_options_set_max_chunk_payload(o, 1u << 30), CSRBF_OK, "2^30 bytes");
  CHECK_STATUS(csrbf_stream_create(o, &s), CSRBF_OK, "stream");
  csrbf_decode_options_free(o);
  CHECK_STATUS(csrbf_stream_push(s, (const uint8_t*)file.data, file.size), CSRBF_OK, "stream");
  CHECK_STATUS(csrbf_stream_get_header(s, &h), CSRBF_OK, "stream header");
  CHECK(h.point_count == 300, "stream header");
  /* Bytes after DONE: the stream's error, sticky. */
  CHECK_STATUS(csrbf_stream_push(s, (const uint8_t*)file.data, 1), CSRBF_CORRUPT, "after DONE");
  CHECK_STATUS(csrbf_stream_get_header(s, &h), CSRBF_CORRUPT, "sticky for the header");
  CHECK_STATUS(csrbf_stream_finish(s, &d), CSRBF_CORRUPT, "sticky for finish");
  csrbf_stream_free(s);
  BufferFree(&file);
}

static void TestBadArguments(const char* vector) {
  Buffer file = ReadFile(vector);
  const uint8_t* data = (const uint8_t*)file.data;
  csrbf_decoded* d = NULL;
  csrbf_implicit* f = NULL;
  csrbf_stream* s = NULL;
  csrbf_header h;
  double point[3] = {0.1, 0.2, 0.3}, value = 0, gradient[3];
  size_t meta_size = 7;

  CHECK_STATUS(csrbf_decode(NULL, 10, NULL, &d), CSRBF_INVALID_ARGUMENT, "NULL data");
  CHECK(csrbf_last_error_message()[0] != '\0', "a message");
  CHECK(csrbf_last_error_offset() == CSRBF_NO_OFFSET, "no offset");
  CHECK_STATUS(csrbf_decode(data, file.size, NULL, NULL), CSRBF_INVALID_ARGUMENT, "NULL out");
  CHECK_STATUS(csrbf_decode(NULL, 0, NULL, &d), CSRBF_TRUNCATED, "empty input");
  CHECK_STATUS(csrbf_decode(data, file.size, NULL, &d), CSRBF_OK, "decode");
  CHECK(csrbf_last_error_message()[0] == '\0', "OK clears the message");
  CHECK(csrbf_last_error_offset() == CSRBF_NO_OFFSET, "OK clears the offset");

  /* Header struct sizes: too small is refused, a larger (newer) one gets a zeroed tail. */
  h.struct_size = sizeof h - 1;
  CHECK_STATUS(csrbf_decoded_get_header(d, &h), CSRBF_INVALID_ARGUMENT, "small header");
  CHECK_STATUS(csrbf_decoded_get_header(d, NULL), CSRBF_INVALID_ARGUMENT, "NULL header");
  h.struct_size = sizeof h;
  CHECK_STATUS(csrbf_decoded_get_header(NULL, &h), CSRBF_INVALID_ARGUMENT, "NULL decoded");
  {
    unsigned char bigger[sizeof(csrbf_header) + 16];
    csrbf_header* hb = (csrbf_header*)(void*)bigger;
    size_t i;
    int tail_zero = 1;
    memset(bigger, 0xAB, sizeof bigger);
    hb->struct_size = sizeof bigger;
    CHECK_STATUS(csrbf_decoded_get_header(d, hb), CSRBF_OK, "bigger header");
    for (i = sizeof(csrbf_header); i < sizeof bigger; ++i) tail_zero &= bigger[i] == 0;
    CHECK(tail_zero && hb->point_count == csrbf_decoded_point_count(d), "bigger header");
  }

  /* Accessors on NULL: 0 and NULL, never a crash. */
  CHECK(csrbf_decoded_point_count(NULL) == 0 && csrbf_decoded_center_count(NULL) == 0, "NULL");
  CHECK(csrbf_decoded_positions(NULL) == NULL && csrbf_decoded_normals(NULL) == NULL, "NULL");
  CHECK(csrbf_decoded_centers(NULL) == NULL && csrbf_decoded_coefficients(NULL) == NULL, "NULL");
  CHECK(csrbf_decoded_halvings(NULL) == NULL && csrbf_decoded_file_bytes(NULL) == 0, "NULL");
  CHECK(csrbf_decoded_meta(NULL, &meta_size) == NULL && meta_size == 0, "NULL meta");
  CHECK(csrbf_decoded_meta(d, NULL) != NULL, "meta without size");

  /* The implicit outlives its decoded file. */
  CHECK_STATUS(csrbf_implicit_create(NULL, &f), CSRBF_INVALID_ARGUMENT, "NULL decoded");
  CHECK_STATUS(csrbf_implicit_create(d, NULL), CSRBF_INVALID_ARGUMENT, "NULL out");
  CHECK_STATUS(csrbf_implicit_create(d, &f), CSRBF_OK, "implicit");
  csrbf_decoded_free(d);
  CHECK_STATUS(csrbf_implicit_evaluate(f, point, 1, &value, gradient), CSRBF_OK, "evaluate");
  CHECK(isfinite(value) && isfinite(gradient[0]), "evaluate");
  CHECK_STATUS(csrbf_implicit_evaluate(f, NULL, 1, &value, NULL), CSRBF_INVALID_ARGUMENT, "points");
  CHECK_STATUS(csrbf_implicit_evaluate(f, point, 1, NULL, NULL), CSRBF_INVALID_ARGUMENT, "values");
  CHECK_STATUS(csrbf_implicit_evaluate(NULL, point, 1, &value, NULL), CSRBF_INVALID_ARGUMENT, "f");
  CHECK_STATUS(csrbf_implicit_evaluate(f, NULL, 0, NULL, NULL), CSRBF_OK, "0 points");
  point[0] = NAN;
  CHECK_STATUS(csrbf_implicit_evaluate(f, point, 1, &value, NULL), CSRBF_OK, "NaN point");
  CHECK(isnan(value), "NaN point gives NaN");
  csrbf_implicit_free(f);

  CHECK_STATUS(csrbf_stream_create(NULL, NULL), CSRBF_INVALID_ARGUMENT, "NULL out");
  CHECK_STATUS(csrbf_stream_push(NULL, data, 1), CSRBF_INVALID_ARGUMENT, "NULL stream");
  CHECK_STATUS(csrbf_stream_get_header(NULL, &h), CSRBF_INVALID_ARGUMENT, "NULL stream");
  CHECK_STATUS(csrbf_stream_finish(NULL, &d), CSRBF_INVALID_ARGUMENT, "NULL stream");
  CHECK_STATUS(csrbf_stream_create(NULL, &s), CSRBF_OK, "stream");
  CHECK_STATUS(csrbf_stream_push(s, NULL, 1), CSRBF_INVALID_ARGUMENT, "NULL data");
  /* A bad argument is not the stream's error: it still decodes. */
  CHECK_STATUS(csrbf_stream_push(s, NULL, 0), CSRBF_NEED_MORE_INPUT, "empty push");
  CHECK_STATUS(csrbf_stream_get_header(s, &h), CSRBF_NEED_MORE_INPUT, "no header yet");
  CHECK_STATUS(csrbf_stream_get_header(s, NULL), CSRBF_INVALID_ARGUMENT, "NULL header first");
  CHECK_STATUS(csrbf_stream_push(s, data, file.size), CSRBF_OK, "stream");
  CHECK_STATUS(csrbf_stream_get_header(s, NULL), CSRBF_INVALID_ARGUMENT, "NULL header");
  CHECK_STATUS(csrbf_stream_finish(s, NULL), CSRBF_INVALID_ARGUMENT, "NULL out");
  CHECK_STATUS(csrbf_stream_finish(s, &d), CSRBF_OK, "finish after a bad call");
  csrbf_decoded_free(d);
  csrbf_stream_free(s);

  CHECK_STATUS(csrbf_decode_options_create(NULL), CSRBF_INVALID_ARGUMENT, "NULL out");
  /* Every free function takes NULL. */
  csrbf_decoded_free(NULL);
  csrbf_stream_free(NULL);
  csrbf_implicit_free(NULL);
  csrbf_mesh_free(NULL);
  csrbf_decode_options_free(NULL);
  BufferFree(&file);
}

static void TestVersionsAndNames(void) {
  CHECK(csrbf_version_number() == CSRBF_VERSION_NUMBER, "header matches library");
  CHECK(strchr(csrbf_version_string(), '.') != NULL, csrbf_version_string());
  CHECK(csrbf_format_version_major() == 1, "format 1");
  CHECK(strcmp(csrbf_status_name(CSRBF_OK), "ok") == 0, "ok");
  CHECK(strcmp(csrbf_status_name(CSRBF_CHECKSUM_MISMATCH), "checksum mismatch") == 0, "name");
  CHECK(strcmp(csrbf_status_name(CSRBF_NUMERICAL_FAILURE), "numerical failure") == 0, "name");
  CHECK(strcmp(csrbf_status_name((csrbf_status)99), "unknown error") == 0, "unknown");
}

int main(int argc, char** argv) {
  int i, group = 0, valid = 0, invalid = 0;
  uint32_t rng = SeedFromEnvironment(20261214u);
  const char* sphere = NULL;
  TestVersionsAndNames();
  for (i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--valid") == 0) {
      group = 1;
    } else if (strcmp(argv[i], "--invalid") == 0) {
      group = 2;
    } else if (group == 1) {
      TestValidVector(argv[i], &rng);
      TestTruncations(argv[i]);
      if (strstr(argv[i], "003-sphere-300")) sphere = argv[i];
      ++valid;
    } else if (group == 2) {
      TestInvalidVector(argv[i]);
      ++invalid;
    }
  }
  CHECK(valid >= 9 && invalid >= 9, "the vectors of spec/vectors were given");
  CHECK(sphere != NULL, "003-sphere-300 is among them");
  if (sphere) {
    TestMesh(sphere);
    TestCoverage(sphere, &rng);
    TestLimits(sphere);
    TestBadArguments(sphere);
  }
  printf("capi_decode_test: %d valid and %d invalid vectors, %d failures\n", valid, invalid,
         g_failures);
  return g_failures == 0 ? 0 : 1;
}
