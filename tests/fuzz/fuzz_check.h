/* Shared by the libFuzzer targets and their corpus replay tests. */
#ifndef GR_FUZZ_CHECK_H
#define GR_FUZZ_CHECK_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* A broken contract must stop the run loudly: libFuzzer records the input as a crash and the replay
 * test fails, where a silent return would let the bug pass. */
#define FUZZ_CHECK(cond)                                                                                     \
  do {                                                                                                       \
    if (!(cond)) {                                                                                           \
      fprintf(stderr, "%s:%d: fuzz contract violated: %s\n", __FILE__, __LINE__, #cond);                     \
      abort();                                                                                               \
    }                                                                                                        \
  } while (0)

#endif
