/* dampers.c: the speed history in userdata and the model's dampers on the speed at the
 * step's instant.
 *
 * The model's dampers (oil films, bearings; joint and fixed-tendon damping), taken out of
 * the compiled model by the caller and applied here as one matrix D: qfrc -= D v(t_k),
 * with the speed at the step's instant extrapolated from the two half-step speeds before
 * it, v(t_k) = 1.5 v_k - 0.5 v_(k-1) (second order).  MuJoCo's own implicit damping acts
 * on the speed after the step (first order), and its implicit correction is applied after
 * the constraint solve, so on a light body tied by gear constraints (the sun, 2.5e-5
 * kg m^2, under the sun-ring oil film) it scatters the gear train's speeds within each
 * step.  Explicit here: stable for every damping mode with D dt / J < 1 (J the gear
 * train's inertia on that mode; the bench preset at -20 C: 0.018 at dt = 1e-4).
 * evvt_history() keeps the speeds of the last two steps in userdata (EVVT_UD_VPREV: state,
 * reset with it); the governor (governor.c) and an elastic mesh's damper (losses.c)
 * extrapolate their speeds from it alike. */
#include "evvt_internal.h"

void evvt_history(evvt_slot_t* s) {
  double* ud = s->udata;
  const double* v = s->qvel;
  int nv = s->nv;
  double t = *s->time;
  if (ud[EVVT_UD_VOK] == 0.0 || t < ud[EVVT_UD_VT]) {   /* a fresh start: no history */
    for (int i = 0; i < nv; i++) ud[EVVT_UD_VPREV + i] = v[i];
    ud[EVVT_UD_VOK] = 1.0; ud[EVVT_UD_VT] = t;
  } else if (t > ud[EVVT_UD_VT]) {                      /* a new step: shift the history */
    for (int i = 0; i < nv; i++) ud[EVVT_UD_VPREV + i] = ud[EVVT_UD_VPREV + nv + i];
    ud[EVVT_UD_VT] = t;
  }
  /* the speeds seen at this instant, kept for the next step's history */
  for (int i = 0; i < nv; i++) ud[EVVT_UD_VPREV + nv + i] = v[i];
}

void evvt_dampers(evvt_slot_t* s) {
  const double* ud = s->udata;
  const double* v = s->qvel;
  int nv = s->nv;
  double w[EVVT_MAX_NV];                               /* the speeds at the step's instant */
  for (int j = 0; j < nv; j++) w[j] = 1.5 * v[j] - 0.5 * ud[EVVT_UD_VPREV + j];
  for (int i = 0; i < nv; i++) {
    double f = 0.0;
    const double* row = s->damp + i * nv;
    for (int j = 0; j < nv; j++) f += row[j] * w[j];
    s->qfrc[i] -= f;
  }
}
