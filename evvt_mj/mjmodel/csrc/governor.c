/* governor.c: the speed governor, eq. (35), realised through the dcmotor's on-board
 * controller (evvt_mj/physics/governor.py): its state in userdata (EVVT_UD_CMD ..
 * EVVT_UD_HOLD, EVVT_UD_UHELD), its outputs the motor's velocity and feed-forward inputs. */
#include <math.h>

#include "evvt_internal.h"

/* from mjcb_control */
void evvt_governor(evvt_slot_t* s) {
  double* ud = s->udata;
  double t = *s->time, h = t - ud[EVVT_UD_TIME];
  double w = s->qvel[s->carrier_dof];
  double u = ud[EVVT_UD_CMD], e = u - w;
  if (h > 0) {
    /* advance the governor over the last physics step.  MuJoCo's semi-implicit Euler is
       the leapfrog scheme (positions at the step instants, velocities at the half steps
       between them: the speed w read now is the mean speed of the step just taken), so
       the speed error over that step is e = u_held - w, with the command that was held
       over it (EVVT_UD_UHELD: a command set since acts from now on).  The integral is
       then advanced like a position (midpoint rule) and the filter exactly for that
       input. */
    double em = ud[EVVT_UD_UHELD] - w;
    double a = fabs(h - s->dt) <= 1e-12 * s->dt ? s->decay_dt : exp(-h / s->tau);
    ud[EVVT_UD_FILT] = em + (ud[EVVT_UD_FILT] - em) * a;
    if (ud[EVVT_UD_HOLD] == 0.0) ud[EVVT_UD_INT] += h * em;
    ud[EVVT_UD_TIME] = t;
  } else if (h < 0) {
    ud[EVVT_UD_TIME] = t;   /* time was reset: restart the clock, keep the state */
  }
  double kf = s->kd / s->tau;
  double V = (s->kp + kf) * e + s->ki * ud[EVVT_UD_INT] - kf * ud[EVVT_UD_FILT];   /* (35) */
  int hold = s->anti_windup && fabs(V) > s->vmax && V * e > 0;
  ud[EVVT_UD_HOLD] = hold ? 1.0 : 0.0;
  ud[EVVT_UD_ERR] = e;
  /* A command that changed at this instant (u differs from the one held over the step
     before) is a step in the force at the kick's instant: the kick, which stands for the
     half steps either side, takes the mean of the two (else the change acts half a step
     early: a lead of dt/2 in every speed-step response and closed loop). */
  double ukick = 0.5 * (u + ud[EVVT_UD_UHELD]);
  ud[EVVT_UD_UHELD] = u;
  /* The ff input is this step's kick: the integral and the filter state at the step's
     instant (leapfrog: forces at the positions' instants). */
  double Im = ud[EVVT_UD_INT], Fm = ud[EVVT_UD_FILT];
  double rest = s->ki * Im - kf * Fm;
  double uv = s->vel_frac * ukick;
  s->ctrl[s->ctrl_vel] = uv;
  /* the velocity gain, explicitly, on the carrier speed at the step's instant extrapolated
     from the last two half-step speeds (the dampers' history, updated by the passive
     callback earlier in this mj_forward): see dampers.c and evvt_mj/physics/governor.py */
  double wk = 1.5 * w - 0.5 * ud[EVVT_UD_VPREV + s->carrier_dof];
  s->ctrl[s->ctrl_ff] = s->ff_gain * rest + s->explicit_gain * (uv - wk);
}
