/* evvt_mj._native: per-physics-step callbacks of the EVVT model, in C.
 *
 * MuJoCo callbacks are process-global function pointers.  These functions look up the
 * mjData they are called with in a small registry, so several simulators (one
 * mjData each) can share them; an mjData that is not registered is left untouched.
 * No MuJoCo header is needed: Python registers raw pointers into the arrays of each
 * mjData (stable for the mjData's lifetime) and the indices the callbacks use.
 *
 *   evvt_control  (mjcb_control): speed governor, eq. (35), realised through the
 *                  dcmotor's on-board controller (see evvt_mj/governor.py).
 *   evvt_passive  (mjcb_passive): cam torque load on the sun, Fig. 5 / eq. (8), applied
 *                  as its exact mean over the camshaft-angle interval the coming physics
 *                  step sweeps (evvt_cam_torque_mean).
 *
 * The governor state lives in mjData.userdata (part of MuJoCo's physics state):
 *   [0] speed command u [rad/s]   [1] integral of the speed error [rad]
 *   [2] derivative filter state [rad/s]   [3] speed error at the last update [rad/s]
 *   [4] time of the last update [s]   [5] anti-windup hold flag
 *   [6] cam torque applied over the coming physics step [N m]: the step mean of Fig. 5's
 *       profile (see evvt_passive), written at every mj_forward
 *   [7] camshaft angle of sensor slot 0 [crank deg] (set by Python at reset)
 * and the cam position sensor's (an N-slot disc on the camshaft; an event when a slot
 * passes, i.e. when the camshaft angle in crank degrees crosses offset + j 720/N):
 *   [8] time at the previous call [s]   [9] camshaft angle then [crank deg]
 *   [10] cam phase then [crank deg]     [11] 1 once [8]-[10] are valid (0 after a reset)
 *   [12] number of events so far        [13 + 2 (n mod 64)] event time [s], [+1] its phase
 * The event is located inside the physics step by linear interpolation of the camshaft
 * angle between the step's end points; the phase at the event is interpolated alike.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stddef.h>

#define EVVT_MAX_SLOTS 64
#define EVVT_MAX_LOBES 64
#define EVVT_EVENT_RING 64
enum { UD_ST = 8, UD_SCAM, UD_SPH, UD_SOK, UD_SN, UD_SBUF };

typedef struct {
  const void* volatile data;      /* mjData address; NULL = free slot */
  double* qpos; double* qvel; double* qfrc; double* ctrl; double* udata; const double* time;
  int sun_qpos, sun_dof, carrier_dof, ctrl_vel, ctrl_ff, ring_qpos;
  double dt;                      /* physics step [s] (the model's timestep at registration) */
  /* cam position sensor: slot pitch [crank deg of camshaft angle]; slot 0 in udata[7] */
  int sensor_on;
  double pitch_deg;
  /* governor (35): V = kp e + ki I + kd s/(tau s + 1) e, in volts per rad/s */
  int gov_on, anti_windup;
  double kp, ki, kd, tau, vmax, vel_frac, ff_gain;
  double explicit_gain;           /* part of the velocity gain applied explicitly [N m s/rad] */
  double decay_dt, decay_half;    /* exp(-dt/tau), exp(-dt/(2 tau)) */
  /* cam torque: friction + sum over lobes (sinusoid + preload steps) */
  int cam_on, nlobe;
  double friction, amplitude, preload, duration_deg, cam_offset_deg;
  double lobe_centre_deg[EVVT_MAX_LOBES];  /* crank degrees of camshaft angle */
} slot_t;

static slot_t slots[EVVT_MAX_SLOTS];

static slot_t* find(const void* d) {
  for (int i = 0; i < EVVT_MAX_SLOTS; i++)
    if (slots[i].data == d) return &slots[i];
  return NULL;
}

/* Fig. 5 cam torque [N m] at a camshaft angle given in crank degrees. */
double evvt_cam_torque(const slot_t* s, double cam_crank_deg) {
  double T = s->friction, half = 0.5 * s->duration_deg;
  for (int j = 0; j < s->nlobe; j++) {
    double x = fmod(cam_crank_deg - s->lobe_centre_deg[j] + half, 720.0);
    if (x < 0) x += 720.0;
    if (x < s->duration_deg) {
      double f = x / s->duration_deg;           /* 0..1 across the lobe */
      double sn = sin(2.0 * M_PI * f);
      T += s->amplitude * sn + (f < 0.5 ? s->preload : -s->preload);
    }
  }
  return T;
}

/* Antiderivative [N m crank deg] of one lobe's torque at lobe-local angle x in [0, 720):
   x = 0 where the event opens.  Each lobe has zero mean (the sinusoid's integral over the
   event is 0, the preload steps +P and -P cancel), so the antiderivative is 0 outside the
   event and 720-periodic: the integral over any interval is G(end) - G(start) with both
   ends reduced mod 720.  Its kink at D/2 is the preload step from +P to -P. */
static double lobe_integral(const slot_t* s, double x) {
  double D = s->duration_deg;
  if (x >= D) return 0.0;
  double f = x / D;
  return s->amplitude * D * (1.0 - cos(2.0 * M_PI * f)) / (2.0 * M_PI)
       + s->preload * (f < 0.5 ? x : D - x);
}

static double wrap720(double x) {
  x = fmod(x, 720.0);
  return x < 0 ? x + 720.0 : x;
}

/* Mean [N m] of the Fig. 5 cam torque over the camshaft angles cam .. cam + sweep [crank
   deg] (sweep of either sign): the exact impulse over a physics step divided by the step,
   when the camshaft turns at constant speed over it.  A sweep below 1e-9 crank deg (shaft
   at rest) gives the point value at cam. */
double evvt_cam_torque_mean(const slot_t* s, double cam_crank_deg, double sweep_deg) {
  if (fabs(sweep_deg) < 1e-9) return evvt_cam_torque(s, cam_crank_deg);
  double T = 0.0, half = 0.5 * s->duration_deg;
  for (int j = 0; j < s->nlobe; j++) {
    double x0 = wrap720(cam_crank_deg - s->lobe_centre_deg[j] + half);
    T += lobe_integral(s, wrap720(x0 + sweep_deg)) - lobe_integral(s, x0);
  }
  return s->friction + T / sweep_deg;
}

/* Cam position sensor: record every slot passage since the previous call. */
static void sense(slot_t* s) {
  double* ud = s->udata;
  double t = *s->time;
  double cam = s->qpos[s->sun_qpos] * (360.0 / M_PI);
  double ph = (s->qpos[s->sun_qpos] - s->qpos[s->ring_qpos]) * (360.0 / M_PI);
  if (ud[UD_SOK] != 0.0 && t > ud[UD_ST]) {
    double c0 = ud[UD_SCAM];
    double k0 = floor((c0 - ud[7]) / s->pitch_deg);
    double k1 = floor((cam - ud[7]) / s->pitch_deg);
    for (double k = k0 + 1.0; k <= k1; k += 1.0) {      /* forward rotation only */
      double a = (ud[7] + k * s->pitch_deg - c0) / (cam - c0);
      int n = (int)ud[UD_SN] % EVVT_EVENT_RING;
      ud[UD_SBUF + 2 * n] = ud[UD_ST] + a * (t - ud[UD_ST]);
      ud[UD_SBUF + 2 * n + 1] = ud[UD_SPH] + a * (ph - ud[UD_SPH]);
      ud[UD_SN] += 1.0;
    }
  } else if (ud[UD_SOK] != 0.0 && t == ud[UD_ST]) {
    return;                                  /* a repeated call at the same time */
  }
  ud[UD_ST] = t; ud[UD_SCAM] = cam; ud[UD_SPH] = ph; ud[UD_SOK] = 1.0;
}

void evvt_control(const void* m, void* d) {
  (void)m;
  slot_t* s = find(d);
  if (!s) return;
  if (s->sensor_on) sense(s);
  if (!s->gov_on) return;
  double* ud = s->udata;
  double t = *s->time, h = t - ud[4];
  double w = s->qvel[s->carrier_dof];
  double u = ud[0], e = u - w;
  if (h > 0) {
    /* advance the governor over the last physics step, error taken as the mean of
       its end values (trapezoid); the filter is integrated exactly for that input */
    double em = 0.5 * (ud[3] + e);
    double a = fabs(h - s->dt) <= 1e-12 * s->dt ? s->decay_dt : exp(-h / s->tau);
    ud[2] = em + (ud[2] - em) * a;
    if (ud[5] == 0.0) ud[1] += h * em;
    ud[4] = t;
  } else if (h < 0) {
    ud[4] = t;   /* time was reset: restart the clock, keep the state */
  }
  double kf = s->kd / s->tau;
  double V = (s->kp + kf) * e + s->ki * ud[1] - kf * ud[2];   /* the voltage (35) asks for */
  int hold = s->anti_windup && fabs(V) > s->vmax && V * e > 0;
  ud[5] = hold ? 1.0 : 0.0;
  ud[3] = e;
  /* The ff input is held over the coming step: take the integral and the filter state at
     the step's midpoint (error held at e), which makes their contribution second-order
     accurate in dt instead of first (a zero-order hold of the start values lags by dt/2). */
  double Im = ud[1] + (hold ? 0.0 : 0.5 * s->dt * e);
  double Fm = e + (ud[2] - e) * s->decay_half;
  double rest = s->ki * Im - kf * Fm;
  double uv = s->vel_frac * u;
  s->ctrl[s->ctrl_vel] = uv;
  /* the explicitly applied share of the stiff velocity gain, on the start-of-step speed
     (the split that makes the carrier's fast governor pole exact: evvt_mj/governor.py) */
  s->ctrl[s->ctrl_ff] = s->ff_gain * rest + s->explicit_gain * (uv - w);
}

void evvt_passive(const void* m, void* d) {
  (void)m;
  slot_t* s = find(d);
  if (!s || !s->cam_on) return;
  /* Camshaft angle in crank degrees (2 x the sun angle) at the start of the step and the
     angle the step sweeps, estimated as sun speed x dt: the applied torque is the profile's
     exact mean over that interval, i.e. the exact impulse of the step when the camshaft
     speed is constant over it (MuJoCo's semi-implicit Euler then moves the sun by dt times
     the step's end speed).  No aliasing of the preload steps with rpm and dt. */
  double cam = s->qpos[s->sun_qpos] * (360.0 / M_PI) + s->cam_offset_deg;
  double sweep = s->qvel[s->sun_dof] * (360.0 / M_PI) * s->dt;
  double T = evvt_cam_torque_mean(s, cam, sweep);
  s->udata[6] = T;
  s->qfrc[s->sun_dof] -= T;                      /* a load on the sun, eq. (8) */
}

/* Register one mjData.  Returns the slot index, or -1 if the registry is full,
   -2 if the mjData is already registered, -3 if there are too many lobes, -4 if dt <= 0.
   gov = kp, ki, kd, tau, vmax, vel_frac, ff_gain, explicit_gain; dt the physics step [s]. */
int evvt_register(const void* data, double* qpos, double* qvel, double* qfrc, double* ctrl,
                  double* udata, const double* time, const int* idx, const double* gov,
                  int gov_on, int anti_windup, int cam_on, const double* cam,
                  const double* lobes, int nlobe, const double* sensor, double dt) {
  if (find(data)) return -2;
  if (nlobe < 0 || nlobe > EVVT_MAX_LOBES) return -3;
  if (!(dt > 0.0)) return -4;
  for (int i = 0; i < EVVT_MAX_SLOTS; i++) {
    if (slots[i].data == NULL) {
      slot_t* s = &slots[i];
      s->qpos = qpos; s->qvel = qvel; s->qfrc = qfrc; s->ctrl = ctrl; s->udata = udata;
      s->time = time;
      s->sun_qpos = idx[0]; s->sun_dof = idx[1]; s->carrier_dof = idx[2];
      s->ctrl_vel = idx[3]; s->ctrl_ff = idx[4]; s->ring_qpos = idx[5];
      s->pitch_deg = sensor[0]; s->sensor_on = sensor[0] > 0.0;
      s->kp = gov[0]; s->ki = gov[1]; s->kd = gov[2]; s->tau = gov[3]; s->vmax = gov[4];
      s->vel_frac = gov[5]; s->ff_gain = gov[6]; s->explicit_gain = gov[7];
      s->dt = dt;
      s->decay_dt = gov[3] > 0 ? exp(-dt / gov[3]) : 0.0;
      s->decay_half = gov[3] > 0 ? exp(-0.5 * dt / gov[3]) : 0.0;
      s->gov_on = gov_on; s->anti_windup = anti_windup; s->cam_on = cam_on;
      s->friction = cam[0]; s->amplitude = cam[1]; s->preload = cam[2];
      s->duration_deg = cam[3]; s->cam_offset_deg = cam[4];
      s->nlobe = nlobe;
      for (int j = 0; j < nlobe; j++) s->lobe_centre_deg[j] = lobes[j];
      s->data = data;                            /* publish last */
      return i;
    }
  }
  return -1;
}

int evvt_unregister(const void* data) {
  slot_t* s = find(data);
  if (!s) return 0;
  s->data = NULL;
  return 1;
}

int evvt_registered(void) {
  int n = 0;
  for (int i = 0; i < EVVT_MAX_SLOTS; i++) n += slots[i].data != NULL;
  return n;
}

/* Evaluate the C cam torque for tests: same code path as the callback.  The point value
   at `angle` (sweep 0 exactly) or the mean over angle .. angle + sweep. */
static void cam_slot(slot_t* s, const double* cam, const double* lobes, int nlobe) {
  s->friction = cam[0]; s->amplitude = cam[1]; s->preload = cam[2]; s->duration_deg = cam[3];
  s->nlobe = nlobe > EVVT_MAX_LOBES ? EVVT_MAX_LOBES : nlobe;
  for (int j = 0; j < s->nlobe; j++) s->lobe_centre_deg[j] = lobes[j];
}

double evvt_cam_torque_eval(const double* cam, const double* lobes, int nlobe, double angle) {
  slot_t s = {0};
  cam_slot(&s, cam, lobes, nlobe);
  return evvt_cam_torque(&s, angle);
}

double evvt_cam_torque_mean_eval(const double* cam, const double* lobes, int nlobe,
                                 double angle, double sweep) {
  slot_t s = {0};
  cam_slot(&s, cam, lobes, nlobe);
  return evvt_cam_torque_mean(&s, angle, sweep);
}

/* A CPython module so that the library is built and installed like any extension;
   its functions are called through ctypes (evvt_mj/native.py). */
static struct PyModuleDef moddef = {PyModuleDef_HEAD_INIT, "_native",
  "C callbacks of the EVVT model (loaded through ctypes by evvt_mj.native).", -1, NULL};
PyMODINIT_FUNC PyInit__native(void) { return PyModule_Create(&moddef); }
