/* The encoding half of the C API, from C, linked against the shared library
 * libcsrbfcodec.so (as an application or a binding would use it): round
 * trips of a generated sphere through csrbf_encode and csrbf_decode, the
 * point-count goals, the coding options, and bad arguments. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csrbf.h"
#include "test_util.h"

enum { kSpherePoints = 600 };

/* kSpherePoints Fibonacci points on the unit sphere; normals = positions. */
static void MakeSphere(double* positions, double* normals) {
  const double golden = 3.14159265358979323846 * (3 - sqrt(5.0));
  int i;
  for (i = 0; i < kSpherePoints; ++i) {
    const double z = 1 - (2 * i + 1) / (double)kSpherePoints, r = sqrt(1 - z * z);
    double* p = positions + 3 * i;
    p[0] = r * cos(golden * i);
    p[1] = r * sin(golden * i);
    p[2] = z;
    memcpy(normals + 3 * i, p, 3 * sizeof *p);
  }
}

static csrbf_decoded* Decode(const uint8_t* data, size_t size) {
  csrbf_decoded* d = NULL;
  CHECK_STATUS(csrbf_decode(data, size, NULL, &d), CSRBF_OK, "decode what was encoded");
  return d;
}

/* Encodes with `o` (may be NULL), checks the buffer and report agree, and
 * returns the decoded file. */
static csrbf_decoded* RoundTrip(const double* p, const double* n, const csrbf_encode_options* o,
                                csrbf_encode_report* report, const char* what) {
  uint8_t* data = NULL;
  size_t size = 0;
  csrbf_decoded* d = NULL;
  report->struct_size = sizeof *report;
  CHECK_STATUS(csrbf_encode(p, n, kSpherePoints, o, &data, &size, report), CSRBF_OK, what);
  if (!data) return NULL;
  CHECK(size == report->file_bytes && size > 12 &&
            memcmp(data,
                   "\x89"
                   "CSRBF\r\n",
                   8) == 0,
        what);
  CHECK(report->input_points == kSpherePoints, what);
  CHECK(report->points == report->kept_points - report->merged_points, what);
  CHECK(report->position_bytes + report->normal_bytes + report->coefficient_bytes < size, what);
  CHECK(report->sigma > 0 && report->delta > 0 && report->delta < report->sigma, what);
  d = Decode(data, size);
  CHECK(csrbf_decoded_point_count(d) == report->points, what);
  CHECK(csrbf_decoded_file_bytes(d) == size, what);
  csrbf_free(data);
  return d;
}

/* Every decoded point is an input point up to half a quantization cell per
 * axis (spec §5.2), its normal a unit vector, and f vanishes there up to the
 * coefficient quantization. */
static void CheckDecodedSphere(const csrbf_decoded* d, const double* input, const char* what) {
  csrbf_header h;
  csrbf_implicit* f = NULL;
  const double* p = csrbf_decoded_positions(d);
  const double* n = csrbf_decoded_normals(d);
  size_t i, j, count = csrbf_decoded_point_count(d);
  double worst_cell = 0, worst_distance = 0, half_cell[3];
  int a;
  h.struct_size = sizeof h;
  CHECK_STATUS(csrbf_decoded_get_header(d, &h), CSRBF_OK, what);
  for (a = 0; a < 3; ++a) half_cell[a] = h.bbox_extent[a] / ldexp(1.0, h.position_bits) / 2;
  for (i = 0; i < count; ++i) {
    double best = INFINITY, len;
    for (j = 0; j < kSpherePoints; ++j) {
      double cells = 0;
      for (a = 0; a < 3; ++a) {
        const double c = fabs(p[3 * i + a] - input[3 * j + a]) / half_cell[a];
        if (c > cells) cells = c;
      }
      if (cells < best) best = cells;
    }
    if (best > worst_cell) worst_cell = best;
    len = sqrt(n[3 * i] * n[3 * i] + n[3 * i + 1] * n[3 * i + 1] + n[3 * i + 2] * n[3 * i + 2]);
    CHECK(fabs(len - 1) < 1e-12, what);
  }
  CHECK(worst_cell <= 1 + 1e-9, what);
  CHECK_STATUS(csrbf_implicit_create(d, &f), CSRBF_OK, what);
  for (i = 0; f && i < count; ++i) {
    double value, g[3], distance;
    CHECK_STATUS(csrbf_implicit_evaluate(f, p + 3 * i, 1, &value, g), CSRBF_OK, what);
    distance = fabs(value) / sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    if (distance > worst_distance) worst_distance = distance;
  }
  CHECK(worst_distance < 1e-3, what);
  csrbf_implicit_free(f);
}

static void TestDefaults(const double* p, const double* n) {
  csrbf_encode_report r;
  csrbf_decoded* d = RoundTrip(p, n, NULL, &r, "defaults");
  csrbf_header h;
  csrbf_implicit* f = NULL;
  csrbf_mesh* m = NULL;
  size_t i;
  if (!d) return;
  CHECK(r.kept_points == kSpherePoints, "defaults keep every point");
  CHECK(r.psnr_db > 40, "PSNR measured by default");
  CHECK(r.seconds > 0, "time");
  h.struct_size = sizeof h;
  CHECK_STATUS(csrbf_decoded_get_header(d, &h), CSRBF_OK, "header");
  CHECK(h.kernel == CSRBF_KERNEL_C2 && h.position_bits == 12 && h.normal_bits == 4, "defaults");
  /* Every point kept: the interpolating fit, whose default B is 16 (14 with
   * least squares). */
  CHECK(h.coefficient_mode == CSRBF_COEF_LOSSY_ADAPTIVE && h.coefficient_bits == 16, "defaults");
  CheckDecodedSphere(d, p, "defaults");
  /* The decoded function meshes into the unit sphere. */
  CHECK_STATUS(csrbf_implicit_create(d, &f), CSRBF_OK, "mesh");
  CHECK_STATUS(
      csrbf_mesh_extract(f, csrbf_decoded_positions(d), csrbf_decoded_point_count(d), 32, &m),
      CSRBF_OK, "mesh");
  CHECK(csrbf_mesh_triangle_count(m) > 500, "mesh");
  for (i = 0; i < csrbf_mesh_vertex_count(m); ++i) {
    const double* v = csrbf_mesh_vertices(m) + 3 * i;
    CHECK(fabs(sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) - 1) < 0.02, "mesh on the sphere");
  }
  csrbf_mesh_free(m);
  csrbf_implicit_free(f);
  csrbf_decoded_free(d);
}

static void TestCodingOptions(const double* p, const double* n) {
  csrbf_encode_options* o = NULL;
  csrbf_encode_report r;
  csrbf_decoded* d;
  csrbf_header h;
  CHECK_STATUS(csrbf_encode_options_create(&o), CSRBF_OK, "options");
  CHECK_STATUS(csrbf_encode_options_set_kernel(o, CSRBF_KERNEL_C4), CSRBF_OK, "kernel");
  CHECK_STATUS(csrbf_encode_options_set_position_bits(o, 10), CSRBF_OK, "position bits");
  CHECK_STATUS(csrbf_encode_options_set_normal_bits(o, 6), CSRBF_OK, "normal bits");
  CHECK_STATUS(csrbf_encode_options_set_coefficients(o, CSRBF_COEF_LOSSLESS_ZSTD, 0), CSRBF_OK,
               "coefficients");
  CHECK_STATUS(csrbf_encode_options_set_measure_quality(o, 0), CSRBF_OK, "no PSNR");
  d = RoundTrip(p, n, o, &r, "coding options");
  h.struct_size = sizeof h;
  CHECK_STATUS(csrbf_decoded_get_header(d, &h), CSRBF_OK, "header");
  CHECK(h.kernel == CSRBF_KERNEL_C4 && h.position_bits == 10 && h.normal_bits == 6, "options");
  CHECK(h.coefficient_mode == CSRBF_COEF_LOSSLESS_ZSTD && h.coefficient_bits == 0, "options");
  CHECK(r.psnr_db == 0, "PSNR not measured");
  CheckDecodedSphere(d, p, "coding options");
  csrbf_decoded_free(d);

  CHECK_STATUS(csrbf_encode_options_set_coefficients(o, CSRBF_COEF_LOSSY_UNIFORM, 14), CSRBF_OK,
               "lossy");
  d = RoundTrip(p, n, o, &r, "lossy uniform");
  CHECK_STATUS(csrbf_decoded_get_header(d, &h), CSRBF_OK, "header");
  CHECK(h.coefficient_mode == CSRBF_COEF_LOSSY_UNIFORM && h.coefficient_bits == 14, "lossy");
  csrbf_decoded_free(d);
  csrbf_encode_options_free(o);
}

/* The center weight reaches the fit: 4 is the default's file, 1 another,
 * and a huge weight comes back to the interpolating fit. `o` is set to
 * least squares on 200 points; it is left at the default weight. */
static void TestLeastSquaresWeight(csrbf_encode_options* o, const double* p, const double* n,
                                   const csrbf_encode_report* interpolated,
                                   const csrbf_encode_report* fitted) {
  csrbf_encode_report r;
  csrbf_decoded* d;
  double heavy;
  CHECK_STATUS(csrbf_encode_options_set_least_squares_weight(o, 4), CSRBF_OK, "weight 4");
  d = RoundTrip(p, n, o, &r, "weight 4");
  csrbf_decoded_free(d);
  CHECK(r.psnr_db == fitted->psnr_db && r.file_bytes == fitted->file_bytes, "4 is the default");
  CHECK_STATUS(csrbf_encode_options_set_least_squares_weight(o, 1), CSRBF_OK, "weight 1");
  d = RoundTrip(p, n, o, &r, "weight 1");
  csrbf_decoded_free(d);
  CHECK(r.psnr_db != fitted->psnr_db, "weight 1 fits differently");
  CHECK_STATUS(csrbf_encode_options_set_least_squares_weight(o, 1e6), CSRBF_OK, "weight 1e6");
  d = RoundTrip(p, n, o, &r, "weight 1e6");
  csrbf_decoded_free(d);
  heavy = r.psnr_db;
  CHECK(fabs(heavy - interpolated->psnr_db) < fabs(fitted->psnr_db - interpolated->psnr_db),
        "a huge weight comes back to interpolation");
  CHECK_STATUS(csrbf_encode_options_set_least_squares_weight(o, 0), CSRBF_INVALID_ARGUMENT, "0");
  CHECK_STATUS(csrbf_encode_options_set_least_squares_weight(o, -1), CSRBF_INVALID_ARGUMENT, "-1");
  CHECK_STATUS(csrbf_encode_options_set_least_squares_weight(o, NAN), CSRBF_INVALID_ARGUMENT,
               "NaN");
  CHECK_STATUS(csrbf_encode_options_set_least_squares_weight(o, INFINITY), CSRBF_INVALID_ARGUMENT,
               "infinite");
  CHECK_STATUS(csrbf_encode_options_set_least_squares_weight(NULL, 4), CSRBF_INVALID_ARGUMENT,
               "NULL options");
  CHECK_STATUS(csrbf_encode_options_set_least_squares_weight(o, 4), CSRBF_OK, "back to 4");
}

/* Kept to 200 of the sphere's points, the least-squares fit over all of
 * them must measure better than interpolating the 200. */
static void TestLeastSquaresFit(const double* p, const double* n) {
  csrbf_encode_options* o = NULL;
  csrbf_encode_options* defaults = NULL;
  csrbf_encode_report interpolated, fitted, automatic, by_default;
  csrbf_decoded* d;
  CHECK_STATUS(csrbf_encode_options_create(&o), CSRBF_OK, "options");
  CHECK_STATUS(csrbf_encode_options_set_point_count(o, 200), CSRBF_OK, "200 points");
  CHECK_STATUS(csrbf_encode_options_set_fit(o, CSRBF_FIT_INTERPOLATE), CSRBF_OK, "interpolate");
  d = RoundTrip(p, n, o, &interpolated, "interpolate");
  csrbf_decoded_free(d);
  CHECK_STATUS(csrbf_encode_options_set_fit(o, CSRBF_FIT_LEAST_SQUARES), CSRBF_OK, "fit");
  d = RoundTrip(p, n, o, &fitted, "least squares");
  CheckDecodedSphere(d, p, "least squares");
  csrbf_decoded_free(d);
  CHECK(fitted.psnr_db > interpolated.psnr_db + 1, "least squares follows every point");
  /* Automatic: least squares here (stored coefficients, 200 of the points). */
  CHECK_STATUS(csrbf_encode_options_set_fit(o, CSRBF_FIT_AUTOMATIC), CSRBF_OK, "automatic");
  d = RoundTrip(p, n, o, &automatic, "automatic");
  csrbf_decoded_free(d);
  CHECK(automatic.psnr_db == fitted.psnr_db && automatic.file_bytes == fitted.file_bytes,
        "automatic fits least squares");
  /* Automatic is the default. */
  CHECK_STATUS(csrbf_encode_options_create(&defaults), CSRBF_OK, "default options");
  CHECK_STATUS(csrbf_encode_options_set_point_count(defaults, 200), CSRBF_OK, "200 points");
  d = RoundTrip(p, n, defaults, &by_default, "default fit");
  csrbf_decoded_free(d);
  csrbf_encode_options_free(defaults);
  CHECK(by_default.psnr_db == automatic.psnr_db && by_default.file_bytes == automatic.file_bytes,
        "the default fit is automatic");
  TestLeastSquaresWeight(o, p, n, &interpolated, &fitted);
  CHECK_STATUS(csrbf_encode_options_set_fit(o, (csrbf_fit)3), CSRBF_INVALID_ARGUMENT, "fit 3");
  CHECK_STATUS(csrbf_encode_options_set_fit(o, (csrbf_fit)-1), CSRBF_INVALID_ARGUMENT, "fit -1");
  CHECK_STATUS(csrbf_encode_options_set_fit(NULL, CSRBF_FIT_INTERPOLATE), CSRBF_INVALID_ARGUMENT,
               "NULL options");
  csrbf_encode_options_free(o);
}

static void TestGoals(const double* p, const double* n) {
  csrbf_encode_options* o = NULL;
  csrbf_encode_report r, first;
  csrbf_decoded* d;
  CHECK_STATUS(csrbf_encode_options_create(&o), CSRBF_OK, "options");

  CHECK_STATUS(csrbf_encode_options_set_point_count(o, 200), CSRBF_OK, "200 points");
  d = RoundTrip(p, n, o, &r, "200 points");
  CHECK(r.kept_points == 200, "200 points");
  CheckDecodedSphere(d, p, "200 points");
  csrbf_decoded_free(d);
  first = r;

  /* A later goal replaces the earlier one. */
  CHECK_STATUS(csrbf_encode_options_set_point_ratio(o, 0.25), CSRBF_OK, "ratio");
  d = RoundTrip(p, n, o, &r, "ratio 0.25");
  CHECK(r.kept_points == kSpherePoints / 4, "ratio 0.25");
  csrbf_decoded_free(d);

  /* The best PSNR within the size of the 200-point file: at most that size. */
  CHECK_STATUS(csrbf_encode_options_set_target_size(o, first.file_bytes), CSRBF_OK, "size");
  d = RoundTrip(p, n, o, &r, "target size");
  CHECK(r.file_bytes <= first.file_bytes && r.psnr_db > 0, "target size");
  csrbf_decoded_free(d);

  /* The smallest file reaching that encode's PSNR less 3 dB. */
  CHECK_STATUS(csrbf_encode_options_set_target_psnr(o, first.psnr_db - 3), CSRBF_OK, "psnr");
  d = RoundTrip(p, n, o, &r, "target PSNR");
  CHECK(r.psnr_db >= first.psnr_db - 3, "target PSNR reached");
  csrbf_decoded_free(d);

  /* Unreachable targets are the caller's problem. */
  {
    uint8_t* data = (uint8_t*)&r;
    size_t size = 5;
    CHECK_STATUS(csrbf_encode_options_set_target_psnr(o, 299), CSRBF_OK, "psnr");
    CHECK_STATUS(csrbf_encode(p, n, kSpherePoints, o, &data, &size, NULL), CSRBF_INVALID_ARGUMENT,
                 "unreachable PSNR");
    CHECK(data == NULL && size == 0, "no output on failure");
    CHECK(strstr(csrbf_last_error_message(), "dB") != NULL, "the message names the best PSNR");
    CHECK_STATUS(csrbf_encode_options_set_target_size(o, 20), CSRBF_OK, "size");
    CHECK_STATUS(csrbf_encode(p, n, kSpherePoints, o, &data, &size, NULL), CSRBF_INVALID_ARGUMENT,
                 "unreachable size");
  }

  CHECK_STATUS(csrbf_encode_options_set_all_points(o), CSRBF_OK, "all points");
  d = RoundTrip(p, n, o, &r, "all points again");
  CHECK(r.kept_points == kSpherePoints, "all points again");
  csrbf_decoded_free(d);
  csrbf_encode_options_free(o);
}

static void TestBadArguments(double* p, double* n) {
  csrbf_encode_options* o = NULL;
  csrbf_encode_report r;
  uint8_t* data = NULL;
  size_t size = 0;

  CHECK_STATUS(csrbf_encode(NULL, n, kSpherePoints, NULL, &data, &size, NULL),
               CSRBF_INVALID_ARGUMENT, "NULL positions");
  CHECK_STATUS(csrbf_encode(p, NULL, kSpherePoints, NULL, &data, &size, NULL),
               CSRBF_INVALID_ARGUMENT, "NULL normals");
  CHECK_STATUS(csrbf_encode(p, n, kSpherePoints, NULL, NULL, &size, NULL), CSRBF_INVALID_ARGUMENT,
               "NULL out_data");
  CHECK_STATUS(csrbf_encode(p, n, kSpherePoints, NULL, &data, NULL, NULL), CSRBF_INVALID_ARGUMENT,
               "NULL out_size");
  CHECK_STATUS(csrbf_encode(p, n, 0, NULL, &data, &size, NULL), CSRBF_INVALID_ARGUMENT, "N = 0");
  /* Checked before the arrays are read: they need not be that long here. */
  CHECK_STATUS(csrbf_encode(p, n, (1u << 24) + 1, NULL, &data, &size, NULL), CSRBF_LIMIT_EXCEEDED,
               "N > 2^24");
  memset(&r, 0x5A, sizeof r);
  r.struct_size = sizeof r - 8;
  CHECK_STATUS(csrbf_encode(p, n, kSpherePoints, NULL, &data, &size, &r), CSRBF_INVALID_ARGUMENT,
               "small report");
  r.struct_size = sizeof r;
  p[3 * 7 + 1] = NAN;
  CHECK_STATUS(csrbf_encode(p, n, kSpherePoints, NULL, &data, &size, &r), CSRBF_INVALID_ARGUMENT,
               "NaN position");
  CHECK(strstr(csrbf_last_error_message(), "point 7") != NULL, "names the point");
  p[3 * 7 + 1] = INFINITY;
  CHECK_STATUS(csrbf_encode(p, n, kSpherePoints, NULL, &data, &size, NULL), CSRBF_INVALID_ARGUMENT,
               "infinite position");
  p[3 * 7 + 1] = 0.5;
  n[3 * 9] = n[3 * 9 + 1] = n[3 * 9 + 2] = 0;
  CHECK_STATUS(csrbf_encode(p, n, kSpherePoints, NULL, &data, &size, NULL), CSRBF_INVALID_ARGUMENT,
               "zero normal");
  n[3 * 9] = NAN;
  CHECK_STATUS(csrbf_encode(p, n, kSpherePoints, NULL, &data, &size, NULL), CSRBF_INVALID_ARGUMENT,
               "NaN normal");
  CHECK(data == NULL && size == 0, "no output on failure");
  CHECK(r.input_points == 0x5A5A5A5Au, "report untouched on failure");

  CHECK_STATUS(csrbf_encode_options_create(NULL), CSRBF_INVALID_ARGUMENT, "NULL out");
  CHECK_STATUS(csrbf_encode_options_create(&o), CSRBF_OK, "options");
  CHECK_STATUS(csrbf_encode_options_set_point_count(o, 0), CSRBF_INVALID_ARGUMENT, "0 points");
  CHECK_STATUS(csrbf_encode_options_set_point_count(o, (1u << 24) + 1), CSRBF_INVALID_ARGUMENT,
               "2^24 + 1 points");
  CHECK_STATUS(csrbf_encode_options_set_point_ratio(o, 0), CSRBF_INVALID_ARGUMENT, "ratio 0");
  CHECK_STATUS(csrbf_encode_options_set_point_ratio(o, 1.5), CSRBF_INVALID_ARGUMENT, "ratio 1.5");
  CHECK_STATUS(csrbf_encode_options_set_point_ratio(o, NAN), CSRBF_INVALID_ARGUMENT, "ratio NaN");
  CHECK_STATUS(csrbf_encode_options_set_target_psnr(o, -1), CSRBF_INVALID_ARGUMENT, "PSNR -1");
  CHECK_STATUS(csrbf_encode_options_set_target_psnr(o, NAN), CSRBF_INVALID_ARGUMENT, "PSNR NaN");
  CHECK_STATUS(csrbf_encode_options_set_target_psnr(o, INFINITY), CSRBF_INVALID_ARGUMENT, "inf");
  CHECK_STATUS(csrbf_encode_options_set_target_size(o, 0), CSRBF_INVALID_ARGUMENT, "0 bytes");
  CHECK_STATUS(csrbf_encode_options_set_kernel(o, (csrbf_kernel)4), CSRBF_INVALID_ARGUMENT, "k4");
  CHECK_STATUS(csrbf_encode_options_set_kernel(o, (csrbf_kernel)-1), CSRBF_INVALID_ARGUMENT, "-1");
  CHECK_STATUS(csrbf_encode_options_set_position_bits(o, 0), CSRBF_INVALID_ARGUMENT, "V 0");
  CHECK_STATUS(csrbf_encode_options_set_position_bits(o, 25), CSRBF_INVALID_ARGUMENT, "V 25");
  CHECK_STATUS(csrbf_encode_options_set_normal_bits(o, 1), CSRBF_INVALID_ARGUMENT, "normal 1");
  CHECK_STATUS(csrbf_encode_options_set_normal_bits(o, 17), CSRBF_INVALID_ARGUMENT, "normal 17");
  CHECK_STATUS(csrbf_encode_options_set_coefficients(o, CSRBF_COEF_LOSSY_UNIFORM, 1),
               CSRBF_INVALID_ARGUMENT, "B 1");
  CHECK_STATUS(csrbf_encode_options_set_coefficients(o, CSRBF_COEF_LOSSY_ADAPTIVE, 25),
               CSRBF_INVALID_ARGUMENT, "B 25");
  CHECK_STATUS(csrbf_encode_options_set_coefficients(o, CSRBF_COEF_LOSSLESS_PPM, 8),
               CSRBF_INVALID_ARGUMENT, "lossless with bits");
  CHECK_STATUS(csrbf_encode_options_set_coefficients(o, (csrbf_coefficient_mode)4, 0),
               CSRBF_INVALID_ARGUMENT, "mode 4");
  CHECK_STATUS(csrbf_encode_options_set_point_count(NULL, 5), CSRBF_INVALID_ARGUMENT, "NULL");
  CHECK_STATUS(csrbf_encode_options_set_point_ratio(NULL, 0.5), CSRBF_INVALID_ARGUMENT, "NULL");
  CHECK_STATUS(csrbf_encode_options_set_target_psnr(NULL, 50), CSRBF_INVALID_ARGUMENT, "NULL");
  CHECK_STATUS(csrbf_encode_options_set_target_size(NULL, 50), CSRBF_INVALID_ARGUMENT, "NULL");
  CHECK_STATUS(csrbf_encode_options_set_all_points(NULL), CSRBF_INVALID_ARGUMENT, "NULL");
  CHECK_STATUS(csrbf_encode_options_set_kernel(NULL, CSRBF_KERNEL_C0), CSRBF_INVALID_ARGUMENT,
               "NULL");
  CHECK_STATUS(csrbf_encode_options_set_position_bits(NULL, 12), CSRBF_INVALID_ARGUMENT, "NULL");
  CHECK_STATUS(csrbf_encode_options_set_normal_bits(NULL, 8), CSRBF_INVALID_ARGUMENT, "NULL");
  CHECK_STATUS(csrbf_encode_options_set_coefficients(NULL, CSRBF_COEF_LOSSLESS_PPM, 0),
               CSRBF_INVALID_ARGUMENT, "NULL");
  CHECK_STATUS(csrbf_encode_options_set_measure_quality(NULL, 1), CSRBF_INVALID_ARGUMENT, "NULL");
  csrbf_encode_options_free(o);
  csrbf_encode_options_free(NULL);
  csrbf_free(NULL);
}

int main(void) {
  static double positions[3 * kSpherePoints], normals[3 * kSpherePoints];
  MakeSphere(positions, normals);
  TestDefaults(positions, normals);
  TestCodingOptions(positions, normals);
  TestLeastSquaresFit(positions, normals);
  TestGoals(positions, normals);
  TestBadArguments(positions, normals);
  printf("capi_encode_test: %d failures\n", g_failures);
  return g_failures == 0 ? 0 : 1;
}
