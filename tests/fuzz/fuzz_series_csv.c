/* libFuzzer target: the CSV reader of `analyze`, asked for a fixed column and for the header's last. */
#include "fuzz_check.h"

#include <math.h>
#include <string.h>

#include "gearrotor/analysis.h"

static void parse(const uint8_t *data, size_t size, const char *column) {
  gr_series_t s;
  gr_error_t err;
  gr_error_init(&err);
  const gr_status st = gr_series_csv_parse((const char *)data, size, "fuzz.csv", column, &s, &err);
  if (st == GR_OK) {
    FUZZ_CHECK(s.n > 0 && s.x != NULL);
    for (size_t i = 0; i < s.n; ++i)
      FUZZ_CHECK(isfinite(s.x[i]));
    FUZZ_CHECK(!s.has_time || (isfinite(s.t0) && (s.n < 2 || (isfinite(s.rate) && s.rate > 0))));
    FUZZ_CHECK(memchr(s.column_name, '\0', sizeof s.column_name) != NULL);
    FUZZ_CHECK(memchr(s.time_name, '\0', sizeof s.time_name) != NULL);
  } else {
    FUZZ_CHECK(s.x == NULL && s.n == 0);
    FUZZ_CHECK(err.count > 0 && strstr(err.text, "fuzz.csv") != NULL);
  }
  gr_series_free(&s);
}

/* The last field of the first line, trimmed of blanks, so real files select a column that exists. */
static void last_header_field(const uint8_t *data, size_t size, char *name, size_t cap) {
  const uint8_t *nl = memchr(data, '\n', size);
  size_t end = nl ? (size_t)(nl - data) : size, start = end;
  while (start > 0 && data[start - 1] != ',')
    --start;
  while (start < end && (data[start] == ' ' || data[start] == '\t'))
    ++start;
  while (end > start && (data[end - 1] == ' ' || data[end - 1] == '\t' || data[end - 1] == '\r'))
    --end;
  size_t n = end - start < cap - 1 ? end - start : cap - 1;
  memcpy(name, data + start, n);
  name[n] = '\0';
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  parse(data, size, "x");
  char column[64];
  last_header_field(data, size, column, sizeof column);
  if (column[0])
    parse(data, size, column);
  return 0;
}
