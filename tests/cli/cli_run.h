/* Running the built CLI from a cmocka test: the command line's exit status and its captured output.
 * Header-only, because each test is its own executable; GR_CLI_PATH is the test target's definition. */
#ifndef GR_TESTS_CLI_RUN_H
#define GR_TESTS_CLI_RUN_H

#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>

typedef struct {
  int status;
  char *out;
} run_t;

/* Runs the CLI with arguments (a shell fragment), capturing stdout, and stderr too when asked (else it
 * is discarded). */
static inline run_t run_as(const char *args, bool with_stderr) {
  char cmd[4096];
  snprintf(cmd, sizeof cmd, "'%s' %s %s", GR_CLI_PATH, args, with_stderr ? "2>&1" : "2>/dev/null");
  FILE *p = popen(cmd, "r");
  assert_non_null(p);
  size_t cap = 1 << 16, len = 0;
  char *buf = malloc(cap);
  size_t got;
  while ((got = fread(buf + len, 1, cap - len - 1, p)) > 0) {
    len += got;
    if (cap - len < 1024)
      buf = realloc(buf, cap *= 2);
  }
  buf[len] = '\0';
  int st = pclose(p);
  return (run_t){.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1, .out = buf};
}

/* The CLI's stdout only. */
static inline run_t run(const char *args) {
  return run_as(args, false);
}

#endif
