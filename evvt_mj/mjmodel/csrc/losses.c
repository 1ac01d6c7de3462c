/* losses.c: the gear meshes' losses (gears.mesh_efficiency < 1 only).
 *
 * Each mesh loses (1 - eta) of the power it transmits, as Modelica's LossyGear, in the
 * carrier frame (the basic-ratio method).  Member A of each mesh (the sun of a sun-planet
 * mesh, the ring of a planet-ring mesh) feels MuJoCo's own dry friction on its pitch arc
 * relative to the carrier (rs (th_s - th_c), resp. -rr (th_r - th_c): those joints'
 * coefficients in the mesh tendon): tendon frictionloss, a constraint row of the solver
 * whose force f lies in [-b, b] and holds the tendon still while it can, so it sticks.
 * F the mesh's own force along the pitch line [N] (the equality's, the limit's or the
 * spring's) and f the mesh's friction: member B (the planet) feels F, member A feels F + f.
 * The driver is the member that feels the larger force (A when f has the sign of F) and the
 * teeth carry the driver's force (the tooth_force sensor); the friction is (1 - eta) of it:
 *     b = (1 - eta) max(|F|, |F + f|).
 * Sliding, the driven member then gets eta of the driver's power whichever way the power
 * flows (A driven: |F + f| = eta |F|; B driven: |F| = eta |F + f|); stuck, the mesh holds
 * while |F_A - F_B| <= (1 - eta) max(|F_A|, |F_B|), the limits of both directions, so the
 * breakaway torques are those of the two sliding directions.  f is the previous solve's,
 * and so is F of a rigid mesh or one with play (a constraint force exists only after the
 * solve); an elastic mesh's F is the current spring and damper (with the previous solve's,
 * the friction of a driving member A feeds the mesh's fast mode a step late: a stick-slip
 * cycle at eta 0.8 with light mesh damping and dt at drivetrain.mesh_max_timestep).  On a
 * rigid mesh the friction's place does not change the motion: moving it from A's arc to
 * B's changes the generalised force by a multiple of the mesh's own Jacobian, which the
 * mesh constraint takes up (only F changes, by f).  On a compliant mesh it is a rigid
 * lossy mesh on A's side in series with the compliance (Modelica: LossyGear, then
 * ElastoBacklash).
 * Every sun-planet mesh has the same member A and so the same friction Jacobian (likewise
 * every planet-ring mesh): one friction row per member ("group") carries the sum of its
 * meshes' bounds (identical rows would only split the same force among themselves), and
 * each mesh's share of the row's force is its share of the bound (sliding, every mesh is
 * then at its own bound; stuck, the split is the solver's to choose, as it is statically
 * indeterminate in the gear set).
 * The previous solve's forces (they change little over one step) are stored in the loss
 * block of userdata (EVVT_LOSS_*), keyed by time, so a repeated mj_forward at one instant
 * (the simulator calls one after each batch of steps) sets the bounds the next step sets,
 * and an instant's forces are those of its first solve.
 *
 *   evvt_mesh_forces (mjcb_sensor, acceleration stage): reads each mesh's tooth force out
 *                     of the constraint solve just done and stores it; fills the model's
 *                     tooth_force_* user sensors.
 *   evvt_mesh_loss   (mjcb_control) then sets each mesh's dry-friction bound from the
 *                     stored forces. */
#include <math.h>

#include "evvt_internal.h"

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
static double mesh_own_force(const evvt_slot_t* s, const mjData* d, const evvt_mesh_t* g) {
  int r;
  switch (g->kind) {
  case EVVT_MESH_RIGID:
    r = tendon_row(d, g->tendon, mjCNSTR_EQUALITY, g->eq);
    return r < 0 ? 0.0 : d->efc_force[r];
  case EVVT_MESH_PLAY: {
    /* a limit row pushes away from its end: its Jacobian is +J at the lower end, -J at the
       upper (mj_instantiateLimit), its force >= 0 */
    r = tendon_row(d, g->tendon, mjCNSTR_LIMIT_TENDON, g->tendon);
    if (r < 0) return 0.0;
    double L = d->ten_length[g->tendon];
    return (L < 0.5 * (g->lo + g->hi) ? 1.0 : -1.0) * d->efc_force[r];
  }
  case EVVT_MESH_ELASTIC: {
    /* MuJoCo's tendon spring with a dead band (mj_passive), and the mesh damper as the
       dampers apply it: on the speed extrapolated to the step's instant (dampers.c) */
    double L = d->ten_length[g->tendon];
    double x = L > g->hi ? L - g->hi : (L < g->lo ? L - g->lo : 0.0);
    double v = 0.0;
    for (int j = 0; j < g->ncoef; j++)
      v += g->coef[j] * (1.5 * d->qvel[g->dof[j]] - 0.5 * s->udata[EVVT_UD_VPREV + g->dof[j]]);
    return -g->k * x - (s->damp_on ? g->c * v : 0.0);
  }
  }
  return 0.0;
}

/* from mjcb_sensor: after the solve, each mesh's F and f into the loss block and its tooth
   force (the driver's: the larger of F and F + f) into its sensor */
void evvt_mesh_forces(evvt_slot_t* s, mjData* d) {
  int n = s->nmesh;
  double* L = s->udata + s->loss_base;
  double t = d->time;
  if (!(s->bound_t == t)) {           /* the control callback did not set this solve's bounds */
    L[EVVT_LOSS_MISSING] += 1.0;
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
    const evvt_mesh_t* g = &s->mesh[j];
    double F = mesh_own_force(s, d, g);
    double B = s->group_bound[g->group];
    double f = B > 0.0 ? fg[g->group] * (s->bound[j] / B) : 0.0;
    Ff[2 * j] = F; Ff[2 * j + 1] = f;
    if (g->sensor_adr >= 0) d->sensordata[g->sensor_adr] = fabs(F + f) > fabs(F) ? F + f : F;
  }
  double* cur = L + EVVT_LOSS_HEAD;
  double* prev = cur + 2 * n;
  if (L[EVVT_LOSS_OKCUR] != 0.0 && t == L[EVVT_LOSS_TCUR]) return;  /* a repeated solve: keep the first */
  if (L[EVVT_LOSS_OKCUR] != 0.0 && t > L[EVVT_LOSS_TCUR]) {         /* a new instant: shift */
    for (int j = 0; j < 2 * n; j++) prev[j] = cur[j];
    L[EVVT_LOSS_TPREV] = L[EVVT_LOSS_TCUR]; L[EVVT_LOSS_OKPREV] = 1.0;
  } else {
    L[EVVT_LOSS_OKPREV] = 0.0;                            /* a fresh start, or time went back */
  }
  for (int j = 0; j < 2 * n; j++) cur[j] = Ff[j];
  L[EVVT_LOSS_TCUR] = t; L[EVVT_LOSS_OKCUR] = 1.0;
}

/* from mjcb_control (after mj_makeConstraint, before the solve): each mesh's bound from
   the forces of the last solve before this instant (or of this instant's first solve, after
   a reset; none yet: no friction), each row's the sum over its group */
void evvt_mesh_loss(evvt_slot_t* s, mjData* d) {
  double* L = s->udata + s->loss_base;
  const double* cur = L + EVVT_LOSS_HEAD;
  const double* prev = cur + 2 * s->nmesh;
  const double* use = NULL;
  double t = d->time;
  if (L[EVVT_LOSS_OKCUR] != 0.0 && L[EVVT_LOSS_TCUR] < t) use = cur;
  else if (L[EVVT_LOSS_OKCUR] != 0.0 && L[EVVT_LOSS_TCUR] == t)
    use = (L[EVVT_LOSS_OKPREV] != 0.0 && L[EVVT_LOSS_TPREV] < t) ? prev : cur;
  for (int k = 0; k < s->ngroup; k++) s->group_bound[k] = 0.0;
  for (int j = 0; j < s->nmesh; j++) {
    const evvt_mesh_t* g = &s->mesh[j];
    /* the mesh's force: an elastic mesh's spring and damper are known before the solve
       (the positions and the dampers' speed history are this step's); a constraint's
       force only after it, so the last solve's */
    int now = g->kind == EVVT_MESH_ELASTIC;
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
    if (r < 0) { L[EVVT_LOSS_MISSING] += 1.0; continue; }
    d->efc_frictionloss[r] = s->group_bound[k];
    if (d->nisland > 0) d->iefc_frictionloss[d->map_efc2iefc[r]] = s->group_bound[k];
  }
  s->bound_t = t;
}

int evvt_set_losses(const void* data, double eta, int nmesh, const int* ints,
                    const double* dbl) {
  evvt_slot_t* s = evvt_find(data);
  if (!s) return -1;
  if (nmesh < 1 || nmesh > EVVT_MAX_MESH) return -2;
  if (!(eta > 0.0 && eta < 1.0)) return -4;
  for (int j = 0; j < nmesh; j++) {
    const int* a = ints + EVVT_MESH_NINT * j;
    if (a[5] < 0 || a[5] > EVVT_MESH_COEF || a[0] < EVVT_MESH_RIGID || a[0] > EVVT_MESH_ELASTIC)
      return -3;
  }
  s->loss_on = 0;
  s->ngroup = 0;
  for (int j = 0; j < nmesh; j++) {
    const int* a = ints + EVVT_MESH_NINT * j;
    const double* x = dbl + EVVT_MESH_NDBL * j;
    evvt_mesh_t* g = &s->mesh[j];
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
