/* libFuzzer target: the unit parser. The first byte picks the quantity, the rest is the value text. */
#include "fuzz_check.h"

#include <math.h>
#include <string.h>

#include "gearrotor/config.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size == 0)
    return 0;
  const gr_quantity q = (gr_quantity)(data[0] % GR_Q_COUNT);
  char *text = malloc(size);
  if (!text)
    return 0;
  memcpy(text, data + 1, size - 1);
  text[size - 1] = '\0';

  double si = NAN;
  char why[160];
  const gr_status st = gr_units_parse(text, q, &si, why, sizeof why);
  FUZZ_CHECK(st == GR_OK || st == GR_E_INPUT);
  FUZZ_CHECK(memchr(why, '\0', sizeof why) != NULL);
  if (st == GR_OK)
    FUZZ_CHECK(isfinite(si)); /* SI values leave the loader finite or not at all */
  else
    FUZZ_CHECK(why[0] != '\0');

  /* A short reason buffer must be truncated, never overrun. */
  char tiny[4];
  (void)gr_units_parse(text, q, &si, tiny, sizeof tiny);
  FUZZ_CHECK(memchr(tiny, '\0', sizeof tiny) != NULL);
  free(text);
  return 0;
}
