/* The C API's thread-safety promises (csrbf.h, "THREAD-SAFETY", "ERROR
 * DETAILS"), from C with POSIX threads: each thread reads back its own last
 * error while the others fail differently, and one csrbf_implicit evaluated
 * by all threads at once gives every thread the single-threaded values.
 *
 * Usage: capi_threads_test VECTOR.csrbf */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "csrbf.h"
#include "test_util.h"

enum { kThreads = 4, kRounds = 300, kQueries = 64 };

typedef struct Job {
  int index;
  const Buffer* file;
  const csrbf_implicit* f;
  const double* queries;
  const double* expected;
  int failures;
} Job;

static void* Work(void* arg) {
  Job* job = (Job*)arg;
  /* Thread k cuts the file at a length of its own, so its truncation offset
   * differs from every other thread's. */
  const size_t cut = job->file->size - 1 - 40 * (size_t)job->index;
  int round;
  for (round = 0; round < kRounds; ++round) {
    csrbf_decoded* d = NULL;
    double values[kQueries];
    csrbf_status st = csrbf_decode((const uint8_t*)job->file->data, cut, NULL, &d);
    if (round % 2 == 1) {
      /* Interleave a successful call: it clears this thread's error only. */
      job->failures +=
          csrbf_implicit_evaluate(job->f, job->queries, kQueries, values, NULL) != CSRBF_OK;
      job->failures += memcmp(values, job->expected, sizeof values) != 0;
      job->failures += csrbf_last_error_message()[0] != '\0';
      st = csrbf_decode((const uint8_t*)job->file->data, cut, NULL, &d);
    }
    job->failures += st != CSRBF_TRUNCATED || d != NULL;
    job->failures += csrbf_last_error_offset() != cut;
    job->failures += strstr(csrbf_last_error_message(), "ends") == NULL;
  }
  return NULL;
}

int main(int argc, char** argv) {
  Buffer file;
  csrbf_decoded* d = NULL;
  csrbf_implicit* f = NULL;
  double queries[3 * kQueries], expected[kQueries];
  pthread_t threads[kThreads];
  Job jobs[kThreads];
  int i;
  if (argc != 2) {
    fprintf(stderr, "usage: capi_threads_test VECTOR.csrbf\n");
    return 2;
  }
  file = ReadFile(argv[1]);
  CHECK(file.size > 200, argv[1]);
  CHECK_STATUS(csrbf_decode((const uint8_t*)file.data, file.size, NULL, &d), CSRBF_OK, argv[1]);
  CHECK_STATUS(csrbf_implicit_create(d, &f), CSRBF_OK, argv[1]);
  if (!f) return 1;
  for (i = 0; i < 3 * kQueries; ++i) queries[i] = 0.9 * csrbf_decoded_positions(d)[i] + 0.01;
  CHECK_STATUS(csrbf_implicit_evaluate(f, queries, kQueries, expected, NULL), CSRBF_OK, "values");
  csrbf_decoded_free(d);

  for (i = 0; i < kThreads; ++i) {
    Job j = {0, NULL, NULL, NULL, NULL, 0};
    j.index = i;
    j.file = &file;
    j.f = f;
    j.queries = queries;
    j.expected = expected;
    jobs[i] = j;
    CHECK(pthread_create(&threads[i], NULL, Work, &jobs[i]) == 0, "pthread_create");
  }
  for (i = 0; i < kThreads; ++i) {
    CHECK(pthread_join(threads[i], NULL) == 0, "pthread_join");
    CHECK(jobs[i].failures == 0, "a thread saw another's error or other values");
  }
  csrbf_implicit_free(f);
  BufferFree(&file);
  printf("capi_threads_test: %d threads x %d rounds, %d failures\n", kThreads, kRounds, g_failures);
  return g_failures == 0 ? 0 : 1;
}
