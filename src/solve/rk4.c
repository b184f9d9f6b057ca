/* Classic fixed-step fourth-order Runge-Kutta on y = [x; v] (the paper's method). */
#include "solve_internal.h"

#include <stdlib.h>
#include <string.h>

gr_status gr__rk4(gr__ode_t *ode, const gr_solver_options_t *opt, double t0, double *x, double *v,
                  const double *t_out, size_t n_out, gr_output_fn out, void *user, gr_solve_stats_t *stats,
                  gr_error_t *err) {
  size_t n = ode->n, m = 2 * n;
  /* One block for y, the four stages and the stage state: nothing is allocated per step. */
  double *work = gr_calloc(6 * m, sizeof(double), err);
  if (!work)
    return GR_E_NOMEM;
  double *y = work, *k1 = work + m, *k2 = work + 2 * m, *k3 = work + 3 * m, *k4 = work + 4 * m,
         *ys = work + 5 * m;
  memcpy(y, x, n * sizeof(double));
  memcpy(y + n, v, n * sizeof(double));
  gr_status st = GR_OK;
  double t = t0;
  for (size_t io = 0; io < n_out; ++io) {
    double t_next = t_out[io];
    if (t_next > t) {
      long steps = gr__substeps(t, t_next, opt->step);
      double t_start = t, dt = (t_next - t_start) / (double)steps;
      for (long s = 0; s < steps; ++s) {
        /* Stage times from the interval start, and the last step ends exactly on t_next, so
         * round-off does not accumulate in t. */
        double ta = t_start + (double)s * dt, h = dt, hh = 0.5 * dt;
        double tb = (s + 1 == steps) ? t_next : t_start + (double)(s + 1) * dt;
        gr__ode_rhs(ode, ta, y, k1);
        for (size_t i = 0; i < m; ++i)
          ys[i] = y[i] + hh * k1[i];
        gr__ode_rhs(ode, ta + hh, ys, k2);
        for (size_t i = 0; i < m; ++i)
          ys[i] = y[i] + hh * k2[i];
        gr__ode_rhs(ode, ta + hh, ys, k3);
        for (size_t i = 0; i < m; ++i)
          ys[i] = y[i] + h * k3[i];
        gr__ode_rhs(ode, tb, ys, k4);
        for (size_t i = 0; i < m; ++i)
          y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        gr__stats_step(stats, h);
        t = tb;
        if (!gr__all_finite(y, m)) {
          /* x, v keep the last output state: the caller reports from there. */
          st = gr_error_add(err, GR_E_NUMERIC, "non-finite state at t = %.9g s (solver rk4, step %ld)", t,
                            stats->steps);
          goto done;
        }
      }
      t = t_next;
    }
    memcpy(x, y, n * sizeof(double));
    memcpy(v, y + n, n * sizeof(double));
    if (out && out(user, io, t_next, x, v)) {
      stats->stopped = true;
      break;
    }
  }
done:
  stats->rhs_evals = ode->rhs_evals;
  stats->jac_evals = ode->jac_evals;
  free(work);
  return st;
}
