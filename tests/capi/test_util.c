#include "test_util.h"

#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int g_failures = 0;

void CheckFailed(const char* file, int line, const char* what, const char* context) {
  ++g_failures;
  fprintf(stderr, "%s:%d: check failed: %s [%s] (last error: %s)\n", file, line, what,
          context ? context : "", csrbf_last_error_message());
}

void CheckStatus(const char* file, int line, csrbf_status got, csrbf_status expected,
                 const char* context) {
  if (got == expected) return;
  ++g_failures;
  fprintf(stderr, "%s:%d: status %d (%s), expected %d (%s) [%s]: %s\n", file, line, (int)got,
          csrbf_status_name(got), (int)expected, csrbf_status_name(expected),
          context ? context : "", csrbf_last_error_message());
}

void BufferAppend(Buffer* b, const char* bytes, size_t n) {
  if (b->size + n + 1 > b->capacity) {
    size_t cap = b->capacity ? b->capacity : 256;
    while (b->size + n + 1 > cap) cap *= 2;
    char* grown = (char*)realloc(b->data, cap);
    if (!grown) {
      fprintf(stderr, "test: out of memory\n");
      exit(1);
    }
    b->data = grown;
    b->capacity = cap;
  }
  if (n) memcpy(b->data + b->size, bytes, n);
  b->size += n;
  b->data[b->size] = '\0';
}

void BufferPrintf(Buffer* b, const char* format, ...) {
  char line[256];
  va_list args;
  int n;
  va_start(args, format);
  n = vsnprintf(line, sizeof line, format, args);
  va_end(args);
  if (n < 0 || (size_t)n >= sizeof line) {
    fprintf(stderr, "test: dump line too long\n");
    exit(1);
  }
  BufferAppend(b, line, (size_t)n);
}

void BufferFree(Buffer* b) {
  free(b->data);
  b->data = NULL;
  b->size = b->capacity = 0;
}

Buffer ReadFile(const char* path) {
  Buffer b = {NULL, 0, 0};
  char chunk[4096];
  size_t n;
  FILE* f = fopen(path, "rb");
  if (!f) return b;
  while ((n = fread(chunk, 1, sizeof chunk, f)) > 0) BufferAppend(&b, chunk, n);
  fclose(f);
  return b;
}

void ReplaceExtension(const char* path, const char* ext, char* out, size_t out_size) {
  const char* dot = strrchr(path, '.');
  size_t stem = dot ? (size_t)(dot - path) : strlen(path);
  snprintf(out, out_size, "%.*s%s", (int)stem, path, ext);
}

static uint64_t Bits64(double v) {
  uint64_t u;
  memcpy(&u, &v, sizeof u);
  return u;
}

static uint32_t Bits32(float v) {
  uint32_t u;
  memcpy(&u, &v, sizeof u);
  return u;
}

static void DumpPoints(Buffer* b, char tag, const double* xyz, size_t count) {
  size_t i;
  for (i = 0; i < count; ++i) {
    BufferPrintf(b, "%c %lu %016" PRIx64 " %016" PRIx64 " %016" PRIx64 "\n", tag, (unsigned long)i,
                 Bits64(xyz[3 * i]), Bits64(xyz[3 * i + 1]), Bits64(xyz[3 * i + 2]));
  }
}

Buffer CanonicalDump(const csrbf_decoded* d) {
  Buffer b = {NULL, 0, 0};
  csrbf_header h;
  size_t i, n = csrbf_decoded_point_count(d), m = csrbf_decoded_center_count(d);
  const uint8_t* halvings = csrbf_decoded_halvings(d);
  const float* lambda = csrbf_decoded_coefficients(d);
  h.struct_size = sizeof h;
  CHECK_STATUS(csrbf_decoded_get_header(d, &h), CSRBF_OK, "header for the dump");
  BufferPrintf(&b, "csrbf-dump 1\n");
  BufferPrintf(&b, "format_minor %u\n", (unsigned)h.format_minor);
  BufferPrintf(&b, "point_count %u\n", (unsigned)h.point_count);
  BufferPrintf(&b, "center_count %u\n", (unsigned)h.center_count);
  BufferPrintf(&b, "kernel %d\n", (int)h.kernel);
  BufferPrintf(&b, "position_scheme %d\n", (int)h.position_scheme);
  BufferPrintf(&b, "position_bits %d\n", (int)h.position_bits);
  BufferPrintf(&b, "normal_scheme %d\n", (int)h.normal_scheme);
  BufferPrintf(&b, "normal_bits %d\n", (int)h.normal_bits);
  BufferPrintf(&b, "coefficient_mode %d\n", (int)h.coefficient_mode);
  BufferPrintf(&b, "coefficient_bits %d\n", (int)h.coefficient_bits);
  BufferPrintf(&b, "ppm_order %d\n", (int)h.ppm_order);
  BufferPrintf(&b, "offsurface_rule %d\n", (int)h.offsurface_rule);
  BufferPrintf(&b, "sigma %016" PRIx64 "\n", Bits64(h.sigma));
  BufferPrintf(&b, "delta %016" PRIx64 "\n", Bits64(h.delta));
  BufferPrintf(&b, "bbox_min %016" PRIx64 " %016" PRIx64 " %016" PRIx64 "\n", Bits64(h.bbox_min[0]),
               Bits64(h.bbox_min[1]), Bits64(h.bbox_min[2]));
  BufferPrintf(&b, "bbox_extent %016" PRIx64 " %016" PRIx64 " %016" PRIx64 "\n",
               Bits64(h.bbox_extent[0]), Bits64(h.bbox_extent[1]), Bits64(h.bbox_extent[2]));
  DumpPoints(&b, 'p', csrbf_decoded_positions(d), n);
  DumpPoints(&b, 'n', csrbf_decoded_normals(d), n);
  for (i = 0; i < n; ++i) BufferPrintf(&b, "h %lu %u\n", (unsigned long)i, (unsigned)halvings[i]);
  DumpPoints(&b, 'c', csrbf_decoded_centers(d), m);
  for (i = 0; i < m; ++i)
    BufferPrintf(&b, "l %lu %08" PRIx32 "\n", (unsigned long)i, Bits32(lambda[i]));
  BufferPrintf(&b, "end\n");
  return b;
}

uint32_t SeedFromEnvironment(uint32_t default_seed) {
  const char* s = getenv("CSRBF_SEED");
  uint32_t seed = s ? (uint32_t)strtoul(s, NULL, 10) : default_seed;
  printf("CSRBF_SEED=%lu\n", (unsigned long)seed);
  return seed;
}

uint32_t NextRandom(uint32_t* state) {
  /* xorshift32: enough to vary split points; never 0 from a nonzero state. */
  uint32_t x = *state ? *state : 0x9e3779b9u;
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  return *state = x;
}
