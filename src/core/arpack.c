/* What every user of ARPACK shares: its lock and its start vectors (include/gearrotor/core.h). */
#include "gearrotor/core.h"

#include <pthread.h>
#include <stdint.h>

static pthread_mutex_t arpack_mutex = PTHREAD_MUTEX_INITIALIZER;

void gr_arpack_lock(void) {
  pthread_mutex_lock(&arpack_mutex);
}

void gr_arpack_unlock(void) {
  pthread_mutex_unlock(&arpack_mutex);
}

void gr_arpack_start_vector(double *v, size_t n) {
  uint64_t x = 0x9E3779B97F4A7C15u;
  for (size_t i = 0; i < n; i++) {
    x ^= x >> 30;
    x *= 0xBF58476D1CE4E5B9u;
    x ^= x >> 27;
    x *= 0x94D049BB133111EBu;
    x ^= x >> 31;
    v[i] = 0.5 + (double)(x >> 11) / 9007199254740992.0; /* in [0.5, 1.5): every mode gets a share */
  }
}
