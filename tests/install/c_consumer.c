/* A C99 program using the installed C API (csrbf.h): encodes a sphere,
 * decodes the file, evaluates f and meshes f = 0. Given a FILE.csrbf
 * argument it decodes that file instead. Built with -DCSRBF_DECODE_ONLY it
 * uses only the decoding half and links libcsrbfcodec_dec.
 *
 *   cc -std=c99 c_consumer.c $(pkg-config --cflags --libs csrbfcodec) -lm
 *   ./c_consumer [FILE.csrbf] */
#include <csrbf.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int Fail(const char* what, csrbf_status status) {
  fprintf(stderr, "%s: %s: %s\n", what, csrbf_status_name(status), csrbf_last_error_message());
  return 1;
}

static unsigned char* ReadAll(const char* path, size_t* size) {
  unsigned char* data = NULL;
  long n;
  FILE* f = fopen(path, "rb");
  if (!f) return NULL;
  if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) > 0 && fseek(f, 0, SEEK_SET) == 0) {
    data = (unsigned char*)malloc((size_t)n);
    if (data && fread(data, 1, (size_t)n, f) != (size_t)n) {
      free(data);
      data = NULL;
    }
    *size = (size_t)n;
  }
  fclose(f);
  return data;
}

int main(int argc, char** argv) {
  uint8_t* file = NULL;
  size_t size = 0, n;
  csrbf_decoded* decoded = NULL;
  csrbf_implicit* f = NULL;
  csrbf_mesh* mesh = NULL;
  csrbf_header header;
  csrbf_status st;
  double value, gradient[3];
  const double* p;

  printf("libcsrbfcodec %s (format %u.%u)\n", csrbf_version_string(), csrbf_format_version_major(),
         csrbf_format_version_minor());
  if (csrbf_version_number() != CSRBF_VERSION_NUMBER) {
    fprintf(stderr, "header and library versions differ\n");
    return 1;
  }
  if (argc == 2) {
    file = ReadAll(argv[1], &size);
    if (!file) {
      fprintf(stderr, "%s: cannot read\n", argv[1]);
      return 1;
    }
  } else {
#ifdef CSRBF_DECODE_ONLY
    fprintf(stderr, "usage: %s FILE.csrbf\n", argv[0]);
    return 2;
#else
    enum { kPoints = 400 };
    static double positions[3 * kPoints];
    csrbf_encode_options* options = NULL;
    csrbf_encode_report report;
    int i;
    for (i = 0; i < kPoints; ++i) { /* a Fibonacci sphere; normal = position */
      const double z = 1 - (2 * i + 1) / (double)kPoints, r = sqrt(1 - z * z), t = 2.39996323 * i;
      positions[3 * i] = r * cos(t);
      positions[3 * i + 1] = r * sin(t);
      positions[3 * i + 2] = z;
    }
    if ((st = csrbf_encode_options_create(&options)) != CSRBF_OK) return Fail("options", st);
    if ((st = csrbf_encode_options_set_point_count(options, 150)) != CSRBF_OK)
      return Fail("point count", st);
    report.struct_size = sizeof report;
    st = csrbf_encode(positions, positions, kPoints, options, &file, &size, &report);
    csrbf_encode_options_free(options);
    if (st != CSRBF_OK) return Fail("encode", st);
    printf("encoded %u of %u points into %lu bytes, PSNR %.1f dB\n", (unsigned)report.points,
           (unsigned)report.input_points, (unsigned long)size, report.psnr_db);
#endif
  }

  st = csrbf_decode(file, size, NULL, &decoded);
#ifdef CSRBF_DECODE_ONLY
  free(file);
#else
  if (argc == 2)
    free(file);
  else
    csrbf_free(file);
#endif
  if (st != CSRBF_OK) return Fail("decode", st);
  header.struct_size = sizeof header;
  if ((st = csrbf_decoded_get_header(decoded, &header)) != CSRBF_OK) return Fail("header", st);
  if ((st = csrbf_implicit_create(decoded, &f)) != CSRBF_OK) return Fail("implicit", st);
  n = csrbf_decoded_point_count(decoded);
  p = csrbf_decoded_positions(decoded);
  if ((st = csrbf_implicit_evaluate(f, p, 1, &value, gradient)) != CSRBF_OK)
    return Fail("evaluate", st);
  printf("decoded %lu points, kernel %d, sigma %g; f(p0) = %.2g\n", (unsigned long)n,
         (int)header.kernel, header.sigma, value);
  if ((st = csrbf_mesh_extract(f, p, n, 32, &mesh)) != CSRBF_OK) return Fail("mesh", st);
  printf("mesh: %lu vertices, %lu triangles\n", (unsigned long)csrbf_mesh_vertex_count(mesh),
         (unsigned long)csrbf_mesh_triangle_count(mesh));
  st = fabs(value) < 1e-3 * header.sigma && csrbf_mesh_triangle_count(mesh) > 0 ? CSRBF_OK
                                                                                : CSRBF_CORRUPT;
  csrbf_mesh_free(mesh);
  csrbf_implicit_free(f);
  csrbf_decoded_free(decoded);
  return st == CSRBF_OK ? 0 : 1;
}
