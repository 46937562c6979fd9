/* Helpers of the C API tests (C99): checks that count failures, files,
 * the canonical dump of spec §12.2 written from the C accessors, a seeded
 * generator. */
#ifndef CSRBF_TESTS_CAPI_TEST_UTIL_H_
#define CSRBF_TESTS_CAPI_TEST_UTIL_H_

#include <stddef.h>
#include <stdint.h>

#include "csrbf.h"

/* Failed checks so far; main returns 1 when it is not 0. */
extern int g_failures;

void CheckFailed(const char* file, int line, const char* what, const char* context);
/* Records a failure (with the thread's last error) unless cond holds. */
#define CHECK(cond, context) ((cond) ? (void)0 : CheckFailed(__FILE__, __LINE__, #cond, context))
/* CHECK(status == expected), printing both names. */
void CheckStatus(const char* file, int line, csrbf_status got, csrbf_status expected,
                 const char* context);
#define CHECK_STATUS(got, expected, context) \
  CheckStatus(__FILE__, __LINE__, (got), (expected), context)

/* A growable byte buffer. */
typedef struct Buffer {
  char* data;
  size_t size, capacity;
} Buffer;
void BufferAppend(Buffer* b, const char* bytes, size_t n);
void BufferPrintf(Buffer* b, const char* format, ...);
void BufferFree(Buffer* b);

/* The whole file, or size 0 and data NULL when it cannot be read. */
Buffer ReadFile(const char* path);
/* `path` with its extension (after the last '.') replaced by `ext` (".dump"). */
void ReplaceExtension(const char* path, const char* ext, char* out, size_t out_size);

/* The canonical dump (spec §12.2) of a decoded file, built from the C
 * accessors only. */
Buffer CanonicalDump(const csrbf_decoded* d);

/* A small generator with a printed seed (CSRBF_SEED overrides the default). */
uint32_t SeedFromEnvironment(uint32_t default_seed);
uint32_t NextRandom(uint32_t* state);

#endif /* CSRBF_TESTS_CAPI_TEST_UTIL_H_ */
