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
 *   evvt_passive  (mjcb_passive): the model's dampers (see dampers()), and the cam
 *                  torque load on the sun, Fig. 5 / eq. (8), applied
 *                  as its exact mean over the camshaft-angle interval of one physics
 *                  step centred on the current angle (evvt_cam_torque_mean).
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
 *   [141] the speed command held over the last physics step [rad/s] (the governor's
 *       speed error over that step uses it)
 *   [142] time of the dampers' last step [s]   [143] 1 once [144...] hold a history
 *   [144 .. 144+nv) the speeds of the step before [rad/s], [144+nv .. 144+2nv) this step's
 *       (the dampers' extrapolation, see dampers())
 * and only with mesh losses (evvt_set_losses(); the model then reserves them), from
 * b = 144 + 2nv: [b] time of the newest stored solve [s], [b+1] 1 if valid, [b+2], [b+3]
 * the same of the one before, [b+4] count of solves whose friction rows or bounds were
 * missing, then per mesh F, f
 * [N] of the newest solve, then of the one before (mesh_loss()).
 * The event is located inside the physics step by linear interpolation of the camshaft
 * angle between the step's end points; the phase at the event is interpolated alike.
 *
 * Mesh losses (gears.mesh_efficiency < 1 only; see mesh_loss() below):
 *   evvt_sensor   (mjcb_sensor, acceleration stage): reads each mesh's tooth force out of
 *                  the constraint solve just done and stores it, keyed by time, in
 *                  userdata after the dampers' history (LOSS_* below); fills the model's
 *                  tooth_force_* user sensors.
 *   evvt_control  then sets each mesh's dry-friction bound from the stored forces.
 * These read mjData's layout (efc_* arrays, which live in the arena and move every step),
 * hence the MuJoCo headers; no mj_ function is called (the library is not linked).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stddef.h>
#include <mujoco/mujoco.h>   /* mjModel / mjData layout and mjVERSION_HEADER only */

#define EVVT_MAX_SLOTS 64
#define EVVT_MAX_LOBES 64
#define EVVT_EVENT_RING 64
enum { UD_ST = 8, UD_SCAM, UD_SPH, UD_SOK, UD_SN, UD_SBUF };
/* the speed command held over the last physics step [rad/s], after the event ring */
enum { UD_UHELD = UD_SBUF + 2 * EVVT_EVENT_RING,
       UD_VT,        /* time of the dampers' last new step [s] */
       UD_VOK,       /* 1 once UD_VPREV is valid (0 after a reset) */
       UD_VPREV };   /* nv speeds of the step before, then nv of this step [rad/s] */
#define EVVT_MAX_NV 32
#define EVVT_MAX_MESH 32
#define EVVT_MESH_COEF 4
/* how a mesh is built (GearParams.mesh_kind): a tendon equality, a two-sided tendon limit
   (the play), a tendon spring and damper (with a dead band of the play) */
enum { MESH_RIGID = 0, MESH_PLAY = 1, MESH_ELASTIC = 2 };
/* the loss block in userdata, from loss_base = UD_VPREV + 2 nv: the tooth forces of the
   newest solve ("cur") and of the one before ("prev"), each a time, a valid flag and
   2 numbers per mesh (F, f: see mesh_loss()); then a count of solves whose friction rows
   or bounds were missing */
enum { LOSS_TCUR = 0, LOSS_OKCUR, LOSS_TPREV, LOSS_OKPREV, LOSS_MISSING, LOSS_HEAD };

typedef struct {
  int kind;            /* MESH_RIGID / MESH_PLAY / MESH_ELASTIC */
  int eq;              /* the mesh's equality id (rigid), else -1 */
  int tendon;          /* the mesh tendon [m of pitch arc, relative to the carrier] */
  int group;           /* its friction row's group (the loss tendon of its member A) */
  int sensor_adr;      /* sensordata address of its tooth_force sensor, -1: none */
  double lo, hi;       /* play: the tendon's limit range; elastic: the spring's dead band [m] */
  double k, c;         /* elastic: stiffness [N/m] and damping [N s/m] along the pitch line */
  int ncoef;           /* the mesh tendon's joints (for the damper's speed) */
  int dof[EVVT_MESH_COEF];
  double coef[EVVT_MESH_COEF];
} mesh_t;

typedef struct {
  const void* volatile data;      /* mjData address; NULL = free slot */
  double* qpos; double* qvel; double* qfrc; double* ctrl; double* udata; const double* time;
  int nv;                          /* degrees of freedom */
  double damp[EVVT_MAX_NV * EVVT_MAX_NV];  /* damping matrix [N m s/rad], nv x nv row-major */
  int damp_on;
  int sun_qpos, sun_dof, carrier_dof, ctrl_vel, ctrl_ff, ring_qpos;
  double dt;                      /* physics step [s] (the model's timestep at registration) */
  /* cam position sensor: slot pitch [crank deg of camshaft angle]; slot 0 in udata[7] */
  int sensor_on;
  double pitch_deg;
  /* governor (35): V = kp e + ki I + kd s/(tau s + 1) e, in volts per rad/s */
  int gov_on, anti_windup;
  double kp, ki, kd, tau, vmax, vel_frac, ff_gain;
  double explicit_gain;           /* part of the velocity gain applied explicitly [N m s/rad] */
  double decay_dt;                /* exp(-dt/tau) */
  /* cam torque: friction + sum over lobes (sinusoid + preload steps) */
  int cam_on, nlobe;
  double friction, amplitude, preload, duration_deg, cam_offset_deg;
  double lobe_centre_deg[EVVT_MAX_LOBES];  /* crank degrees of camshaft angle */
  /* mesh losses (mesh_loss()): off unless evvt_set_losses() was called */
  int loss_on, nmesh, loss_base, ngroup;
  double eta;                     /* efficiency of each mesh [-] */
  mesh_t mesh[EVVT_MAX_MESH];
  int group_tendon[EVVT_MAX_MESH]; /* the loss tendon of each group */
  double bound[EVVT_MAX_MESH];    /* each mesh's bound as set for the current solve [N] */
  double group_bound[EVVT_MAX_MESH];
  double bound_t;                 /* the time they were set at [s]; NAN: not yet */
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

/* ---- mesh losses ---------------------------------------------------------------------
   Each mesh loses (1 - eta) of the power it transmits, as Modelica's LossyGear, in the
   carrier frame (the basic-ratio method).  Member A of each mesh (the sun of a sun-planet
   mesh, the ring of a planet-ring mesh) feels MuJoCo's own dry friction on its pitch arc
   relative to the carrier (rs (th_s - th_c), resp. -rr (th_r - th_c): those joints'
   coefficients in the mesh tendon): tendon frictionloss, a constraint row of the solver
   whose force f lies in [-b, b] and holds the tendon still while it can, so it sticks.
   F the mesh's own force along the pitch line [N] (the equality's, the limit's or the
   spring's) and f the mesh's friction: member B (the planet) feels F, member A feels F + f.
   The driver is the member that feels the larger force (A when f has the sign of F) and the
   teeth carry the driver's force (the tooth_force sensor); the friction is (1 - eta) of it:
       b = (1 - eta) max(|F|, |F + f|).
   Sliding, the driven member then gets eta of the driver's power whichever way the power
   flows (A driven: |F + f| = eta |F|; B driven: |F| = eta |F + f|); stuck, the mesh holds
   while |F_A - F_B| <= (1 - eta) max(|F_A|, |F_B|), the limits of both directions, so the
   breakaway torques are those of the two sliding directions.  f is the previous solve's,
   and so is F of a rigid mesh or one with play (a constraint force exists only after the
   solve); an elastic mesh's F is the current spring and damper (with the previous solve's,
   the friction of a driving member A feeds the mesh's fast mode a step late: a stick-slip
   cycle at eta 0.8 with light mesh damping and dt at drivetrain.mesh_max_timestep).  On a rigid mesh the
   friction's place does not change the motion: moving it from A's arc to B's changes the
   generalised force by a multiple of the mesh's own Jacobian, which the mesh constraint
   takes up (only F changes, by f).  On a compliant mesh it is a rigid lossy mesh on A's
   side in series with the compliance (Modelica: LossyGear, then ElastoBacklash).
   Every sun-planet mesh has the same member A and so the same friction Jacobian (likewise
   every planet-ring mesh): one friction row per member ("group") carries the sum of its
   meshes' bounds (identical rows would only split the same force among themselves), and
   each mesh's share of the row's force is its share of the bound (sliding, every mesh is
   then at its own bound; stuck, the split is the solver's to choose, as it is statically
   indeterminate in the gear set).
   The previous solve's forces (they change little over one step) are stored keyed by time,
   so a repeated mj_forward at one instant (the simulator calls one after each batch of
   steps) sets the bounds the next step sets, and an instant's forces are those of its first
   solve. */

/* the efc row of constraint `type` on object `id` that MuJoCo lists first for tendon `ten`
   (equality rows: the first ne rows are searched); -1 if there is none */
static int tendon_row(const mjData* d, int ten, int type, int id) {
  if (type == mjCNSTR_EQUALITY) {
    for (int i = 0; i < d->ne; i++)
      if (d->efc_type[i] == mjCNSTR_EQUALITY && d->efc_id[i] == id) return i;
    return -1;
  }
  int r = d->tendon_efcadr[ten];
  return (r >= 0 && r < d->nefc && d->efc_type[r] == type && d->efc_id[r] == id) ? r : -1;
}

/* the mesh's own force F along its tendon [N] (generalised force J^T F), this solve's */
static double mesh_own_force(const slot_t* s, const mjData* d, const mesh_t* g) {
  int r;
  switch (g->kind) {
  case MESH_RIGID:
    r = tendon_row(d, g->tendon, mjCNSTR_EQUALITY, g->eq);
    return r < 0 ? 0.0 : d->efc_force[r];
  case MESH_PLAY: {
    /* a limit row pushes away from its end: its Jacobian is +J at the lower end, -J at the
       upper (mj_instantiateLimit), its force >= 0 */
    r = tendon_row(d, g->tendon, mjCNSTR_LIMIT_TENDON, g->tendon);
    if (r < 0) return 0.0;
    double L = d->ten_length[g->tendon];
    return (L < 0.5 * (g->lo + g->hi) ? 1.0 : -1.0) * d->efc_force[r];
  }
  case MESH_ELASTIC: {
    /* MuJoCo's tendon spring with a dead band (mj_passive), and the mesh damper as the C
       dampers apply it: on the speed extrapolated to the step's instant (dampers()) */
    double L = d->ten_length[g->tendon];
    double x = L > g->hi ? L - g->hi : (L < g->lo ? L - g->lo : 0.0);
    double v = 0.0;
    for (int j = 0; j < g->ncoef; j++)
      v += g->coef[j] * (1.5 * d->qvel[g->dof[j]] - 0.5 * s->udata[UD_VPREV + g->dof[j]]);
    return -g->k * x - (s->damp_on ? g->c * v : 0.0);
  }
  }
  return 0.0;
}

/* mjcb_sensor: after the solve, each mesh's F and f into the loss block and its tooth
   force (the driver's: the larger of F and F + f) into its sensor */
void evvt_sensor(const mjModel* m, mjData* d, int stage) {
  (void)m;
  if (stage != mjSTAGE_ACC) return;
  slot_t* s = find(d);
  if (!s || !s->loss_on) return;
  int n = s->nmesh;
  double* L = s->udata + s->loss_base;
  double t = d->time;
  if (!(s->bound_t == t)) {           /* the control callback did not set this solve's bounds */
    L[LOSS_MISSING] += 1.0;
    return;
  }
  double fg[EVVT_MAX_MESH];
  for (int k = 0; k < s->ngroup; k++) {
    int ten = s->group_tendon[k];
    int r = tendon_row(d, ten, mjCNSTR_FRICTION_TENDON, ten);
    fg[k] = r < 0 ? 0.0 : d->efc_force[r];
  }
  double Ff[2 * EVVT_MAX_MESH];
  for (int j = 0; j < n; j++) {
    const mesh_t* g = &s->mesh[j];
    double F = mesh_own_force(s, d, g);
    double B = s->group_bound[g->group];
    double f = B > 0.0 ? fg[g->group] * (s->bound[j] / B) : 0.0;
    Ff[2 * j] = F; Ff[2 * j + 1] = f;
    if (g->sensor_adr >= 0) d->sensordata[g->sensor_adr] = fabs(F + f) > fabs(F) ? F + f : F;
  }
  double* cur = L + LOSS_HEAD;
  double* prev = cur + 2 * n;
  if (L[LOSS_OKCUR] != 0.0 && t == L[LOSS_TCUR]) return;   /* a repeated solve: keep the first */
  if (L[LOSS_OKCUR] != 0.0 && t > L[LOSS_TCUR]) {          /* a new instant: shift */
    for (int j = 0; j < 2 * n; j++) prev[j] = cur[j];
    L[LOSS_TPREV] = L[LOSS_TCUR]; L[LOSS_OKPREV] = 1.0;
  } else {
    L[LOSS_OKPREV] = 0.0;                                 /* a fresh start, or time went back */
  }
  for (int j = 0; j < 2 * n; j++) cur[j] = Ff[j];
  L[LOSS_TCUR] = t; L[LOSS_OKCUR] = 1.0;
}

/* from mjcb_control (after mj_makeConstraint, before the solve): each mesh's bound from
   the forces of the last solve before this instant (or of this instant's first solve, after
   a reset; none yet: no friction), each row's the sum over its group */
static void mesh_loss(slot_t* s, mjData* d) {
  double* L = s->udata + s->loss_base;
  const double* cur = L + LOSS_HEAD;
  const double* prev = cur + 2 * s->nmesh;
  const double* use = NULL;
  double t = d->time;
  if (L[LOSS_OKCUR] != 0.0 && L[LOSS_TCUR] < t) use = cur;
  else if (L[LOSS_OKCUR] != 0.0 && L[LOSS_TCUR] == t)
    use = (L[LOSS_OKPREV] != 0.0 && L[LOSS_TPREV] < t) ? prev : cur;
  for (int k = 0; k < s->ngroup; k++) s->group_bound[k] = 0.0;
  for (int j = 0; j < s->nmesh; j++) {
    const mesh_t* g = &s->mesh[j];
    /* the mesh's force: an elastic mesh's spring and damper are known before the solve
       (the positions and the dampers' speed history are this step's); a constraint's
       force only after it, so the last solve's */
    int now = g->kind == MESH_ELASTIC;
    double b = 0.0;
    if (use || now) {
      double F = now ? mesh_own_force(s, d, g) : use[2 * j];
      double f = use ? use[2 * j + 1] : 0.0;
      b = (1.0 - s->eta) * fmax(fabs(F), fabs(F + f));
    }
    s->bound[j] = b;
    s->group_bound[g->group] += b;
  }
  for (int k = 0; k < s->ngroup; k++) {
    int ten = s->group_tendon[k];
    int r = tendon_row(d, ten, mjCNSTR_FRICTION_TENDON, ten);
    if (r < 0) { L[LOSS_MISSING] += 1.0; continue; }
    d->efc_frictionloss[r] = s->group_bound[k];
    if (d->nisland > 0) d->iefc_frictionloss[d->map_efc2iefc[r]] = s->group_bound[k];
  }
  s->bound_t = t;
}

void evvt_control(const mjModel* m, mjData* d) {
  (void)m;
  slot_t* s = find(d);
  if (!s) return;
  if (s->loss_on) mesh_loss(s, d);
  if (s->sensor_on) sense(s);
  if (!s->gov_on) return;
  double* ud = s->udata;
  double t = *s->time, h = t - ud[4];
  double w = s->qvel[s->carrier_dof];
  double u = ud[0], e = u - w;
  if (h > 0) {
    /* advance the governor over the last physics step.  MuJoCo's semi-implicit Euler is
       the leapfrog scheme (positions at the step instants, velocities at the half steps
       between them: the speed w read now is the mean speed of the step just taken), so
       the speed error over that step is e = u_held - w, with the command that was held
       over it (UD_UHELD: a command set since acts from now on).  The integral is then
       advanced like a position (midpoint rule) and the filter exactly for that input. */
    double em = ud[UD_UHELD] - w;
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
  /* A command that changed at this instant (u differs from the one held over the step
     before) is a step in the force at the kick's instant: the kick, which stands for the
     half steps either side, takes the mean of the two (else the change acts half a step
     early: a lead of dt/2 in every speed-step response and closed loop). */
  double ukick = 0.5 * (u + ud[UD_UHELD]);
  ud[UD_UHELD] = u;
  /* The ff input is this step's kick: the integral and the filter state at the step's
     instant (leapfrog: forces at the positions' instants). */
  double Im = ud[1], Fm = ud[2];
  double rest = s->ki * Im - kf * Fm;
  double uv = s->vel_frac * ukick;
  s->ctrl[s->ctrl_vel] = uv;
  /* the velocity gain, explicitly, on the carrier speed at the step's instant extrapolated
     from the last two half-step speeds (the dampers' history, updated by the passive
     callback earlier in this mj_forward): see dampers() and evvt_mj/governor.py */
  double wk = 1.5 * w - 0.5 * ud[UD_VPREV + s->carrier_dof];
  s->ctrl[s->ctrl_ff] = s->ff_gain * rest + s->explicit_gain * (uv - wk);
}

/* The model's dampers (oil films, bearings; joint and fixed-tendon damping), taken out of
   the compiled model by Python and applied here as one matrix D: qfrc -= D v(t_k), with the
   speed at the step's instant extrapolated from the two half-step speeds before it,
   v(t_k) = 1.5 v_k - 0.5 v_(k-1) (second order).  MuJoCo's own implicit damping acts on
   the speed after the step (first order), and its implicit correction is applied after
   the constraint solve, so on a light body tied by gear constraints (the sun, 2.5e-5
   kg m^2, under the sun-ring oil film) it scatters the gear train's speeds within each
   step.  Explicit here: stable for every damping mode with D dt / J < 1 (J the gear
   train's inertia on that mode; the bench preset at -20 C: 0.018 at dt = 1e-4).
   history() keeps the speeds of the last two steps in userdata (state, reset with it). */
static void history(slot_t* s) {
  double* ud = s->udata;
  const double* v = s->qvel;
  int nv = s->nv;
  double t = *s->time;
  if (ud[UD_VOK] == 0.0 || t < ud[UD_VT]) {          /* a fresh start: no history */
    for (int i = 0; i < nv; i++) ud[UD_VPREV + i] = v[i];
    ud[UD_VOK] = 1.0; ud[UD_VT] = t;
  } else if (t > ud[UD_VT]) {                         /* a new step: shift the history */
    for (int i = 0; i < nv; i++) ud[UD_VPREV + i] = ud[UD_VPREV + nv + i];
    ud[UD_VT] = t;
  }
  /* the speeds seen at this instant, kept for the next step's history */
  for (int i = 0; i < nv; i++) ud[UD_VPREV + nv + i] = v[i];
}

static void dampers(slot_t* s) {
  const double* ud = s->udata;
  const double* v = s->qvel;
  int nv = s->nv;
  for (int i = 0; i < nv; i++) {
    double f = 0.0;
    const double* row = s->damp + i * nv;
    for (int j = 0; j < nv; j++) f += row[j] * (1.5 * v[j] - 0.5 * ud[UD_VPREV + j]);
    s->qfrc[i] -= f;
  }
}

void evvt_passive(const mjModel* m, mjData* d) {
  (void)m;
  slot_t* s = find(d);
  if (!s) return;
  history(s);
  if (s->damp_on) dampers(s);
  if (!s->cam_on) return;
  /* Camshaft angle in crank degrees (2 x the sun angle) at the step's instant and the
     angle a step sweeps, estimated as sun speed x dt.  In the leapfrog scheme the kick
     applied at the positions q_k stands for the impulse over the half steps either side
     of t_k, so the applied torque is the profile's exact mean over the interval centred
     on the current angle, cam - sweep/2 .. cam + sweep/2.  The forward interval
     cam .. cam + sweep leads the positions by half a step and left a first-order error in
     the mean torque the ripple rectifies (bench preset, 600 rpm, open loop: 0.041 crank
     deg between dt = 5e-5 and 2.5e-5 after 1 s; centred, 0.004).  No aliasing of the
     preload steps with rpm and dt. */
  double cam = s->qpos[s->sun_qpos] * (360.0 / M_PI) + s->cam_offset_deg;
  double sweep = s->qvel[s->sun_dof] * (360.0 / M_PI) * s->dt;
  double T = evvt_cam_torque_mean(s, cam - 0.5 * sweep, sweep);
  s->udata[6] = T;
  s->qfrc[s->sun_dof] -= T;                      /* a load on the sun, eq. (8) */
}

/* Register one mjData.  Returns the slot index, or -1 if the registry is full,
   -2 if the mjData is already registered, -3 if there are too many lobes, -4 if dt <= 0,
   -5 if nv > EVVT_MAX_NV.  gov = kp, ki, kd, tau, vmax, vel_frac, ff_gain, explicit_gain;
   damp the nv x nv damping matrix (row-major) the passive callback applies; dt the
   physics step [s]. */
int evvt_register(const void* data, double* qpos, double* qvel, double* qfrc,
                  const double* damp, int nv, double* ctrl,
                  double* udata, const double* time, const int* idx, const double* gov,
                  int gov_on, int anti_windup, int cam_on, const double* cam,
                  const double* lobes, int nlobe, const double* sensor, double dt) {
  if (find(data)) return -2;
  if (nlobe < 0 || nlobe > EVVT_MAX_LOBES) return -3;
  if (!(dt > 0.0)) return -4;
  if (nv < 0 || nv > EVVT_MAX_NV) return -5;
  for (int i = 0; i < EVVT_MAX_SLOTS; i++) {
    if (slots[i].data == NULL) {
      slot_t* s = &slots[i];
      s->qpos = qpos; s->qvel = qvel; s->qfrc = qfrc; s->ctrl = ctrl; s->udata = udata;
      s->nv = nv; s->damp_on = 0;
      for (int j = 0; j < nv * nv; j++) {
        s->damp[j] = damp[j];
        if (damp[j] != 0.0) s->damp_on = 1;
      }
      s->time = time;
      s->sun_qpos = idx[0]; s->sun_dof = idx[1]; s->carrier_dof = idx[2];
      s->ctrl_vel = idx[3]; s->ctrl_ff = idx[4]; s->ring_qpos = idx[5];
      s->pitch_deg = sensor[0]; s->sensor_on = sensor[0] > 0.0;
      s->kp = gov[0]; s->ki = gov[1]; s->kd = gov[2]; s->tau = gov[3]; s->vmax = gov[4];
      s->vel_frac = gov[5]; s->ff_gain = gov[6]; s->explicit_gain = gov[7];
      s->dt = dt;
      s->decay_dt = gov[3] > 0 ? exp(-dt / gov[3]) : 0.0;
      s->gov_on = gov_on; s->anti_windup = anti_windup; s->cam_on = cam_on;
      s->friction = cam[0]; s->amplitude = cam[1]; s->preload = cam[2];
      s->duration_deg = cam[3]; s->cam_offset_deg = cam[4];
      s->nlobe = nlobe;
      for (int j = 0; j < nlobe; j++) s->lobe_centre_deg[j] = lobes[j];
      s->loss_on = 0; s->nmesh = 0;              /* evvt_set_losses() turns them on */
      s->loss_base = UD_VPREV + 2 * nv;
      s->data = data;                            /* publish last */
      return i;
    }
  }
  return -1;
}

/* Turn on the mesh losses of a registered mjData (after evvt_register).  Per mesh,
   ints: kind, eq, tendon, loss (the loss tendon of its member A: meshes with one loss
   tendon share its friction row), sensor_adr, ncoef, dof[4]; doubles: lo, hi, k, c, coef[4]
   (mesh_t).  Returns 0, or -1 if the mjData is not registered, -2 if nmesh is outside
   1..EVVT_MAX_MESH, -3 if a mesh has more than 4 joints or an unknown kind, -4 if eta is not
   in (0, 1). */
int evvt_set_losses(const void* data, double eta, int nmesh, const int* ints,
                    const double* dbl) {
  slot_t* s = find(data);
  if (!s) return -1;
  if (nmesh < 1 || nmesh > EVVT_MAX_MESH) return -2;
  if (!(eta > 0.0 && eta < 1.0)) return -4;
  for (int j = 0; j < nmesh; j++) {
    const int* a = ints + 10 * j;
    if (a[5] < 0 || a[5] > EVVT_MESH_COEF || a[0] < MESH_RIGID || a[0] > MESH_ELASTIC) return -3;
  }
  s->loss_on = 0;
  s->ngroup = 0;
  for (int j = 0; j < nmesh; j++) {
    const int* a = ints + 10 * j;
    const double* x = dbl + 8 * j;
    mesh_t* g = &s->mesh[j];
    g->kind = a[0]; g->eq = a[1]; g->tendon = a[2]; g->sensor_adr = a[4];
    int k = 0;
    while (k < s->ngroup && s->group_tendon[k] != a[3]) k++;
    if (k == s->ngroup) s->group_tendon[s->ngroup++] = a[3];
    g->group = k;
    g->ncoef = a[5];
    g->lo = x[0]; g->hi = x[1]; g->k = x[2]; g->c = x[3];
    for (int i = 0; i < g->ncoef; i++) { g->dof[i] = a[6 + i]; g->coef[i] = x[4 + i]; }
  }
  s->eta = eta; s->nmesh = nmesh;
  s->bound_t = NAN;
  s->loss_on = 1;
  return 0;
}

/* userdata entries the loss block takes for nmesh meshes (after the dampers' history) */
int evvt_loss_size(int nmesh) { return LOSS_HEAD + 4 * nmesh; }

/* the MuJoCo version whose headers this file was compiled with (mjData's layout) */
int evvt_header_version(void) { return mjVERSION_HEADER; }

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
