/* Replays a fuzz target's committed corpus (seeds and the inputs of past findings) in every build, so a
 * regression shows up in the ordinary and sanitizer test runs, not only when someone fuzzes. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_check.h"

#ifndef FUZZ_CORPUS
#error "FUZZ_CORPUS must name the corpus folder"
#endif

static int by_name(const void *a, const void *b) {
  return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Sorted file names of the folder, so failures are reported in a stable order. */
static size_t list_files(const char *dir, char ***names) {
  DIR *d = opendir(dir);
  assert_non_null(d);
  size_t n = 0, cap = 16;
  char **v = malloc(cap * sizeof *v);
  assert_non_null(v);
  for (struct dirent *e; (e = readdir(d)) != NULL;) {
    if (e->d_name[0] == '.')
      continue;
    if (n == cap) {
      cap *= 2;
      v = realloc(v, cap * sizeof *v);
      assert_non_null(v);
    }
    v[n] = strdup(e->d_name);
    assert_non_null(v[n]);
    ++n;
  }
  closedir(d);
  qsort(v, n, sizeof *v, by_name);
  *names = v;
  return n;
}

static void feed(const char *path) {
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  assert_int_equal(fseek(f, 0, SEEK_END), 0);
  const long size = ftell(f);
  assert_true(size >= 0);
  rewind(f);
  /* An exact-size heap copy, so ASan catches a read one byte past the input. */
  uint8_t *data = malloc(size > 0 ? (size_t)size : 1);
  assert_non_null(data);
  assert_int_equal(fread(data, 1, (size_t)size, f), (size_t)size);
  fclose(f);
  assert_int_equal(LLVMFuzzerTestOneInput(data, (size_t)size), 0);
  free(data);
}

static void test_corpus(void **state) {
  (void)state;
  char **names = NULL;
  const size_t n = list_files(FUZZ_CORPUS, &names);
  /* An empty or missing corpus would make this test pass without testing anything. */
  assert_true(n >= 3);
  for (size_t i = 0; i < n; ++i) {
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", FUZZ_CORPUS, names[i]);
    printf("  %s\n", names[i]);
    feed(path);
    free(names[i]);
  }
  free(names);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_corpus)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
