/* ccore_run: step the EVVT model with the C core and no Python (tests/test_ccore.py).
 *
 *   ccore_run MODEL ARGS NSTEP
 *
 * MODEL: an MJCF file (.xml, e.g. from `evvt model --export`) or a binary model (.mjb,
 * mj_saveModel).  ARGS: whitespace-separated numbers, what evvt_register and
 * evvt_set_losses take besides the mjData's arrays (evvt_mj.mjmodel.native.Installed.
 * register_arguments), then the start state (mjSTATE_INTEGRATION):
 *
 *   clock_adr  idx[6]  gov[8]  gov_on anti_windup cam_on  cam[5]  nlobe lobes[nlobe]
 *   sensor_pitch  dt  nv damping[nv*nv]  nmesh [eta ints[nmesh*EVVT_MESH_NINT]
 *   doubles[nmesh*EVVT_MESH_NDBL]]  nstate state[nstate]
 *
 * The model's own dampers are zeroed (the damping matrix carries them, as the Python
 * simulator does).  Each of NSTEP steps is mj_step, then mj_forward (as
 * evvt_mj.sim.simulator.Simulator.step(1)); after each the program prints
 * "phase <t> <phase>" (eq. (3): 2 x (sun - ring) [crank deg]), at the end
 * "state <n> <values>" (mjSTATE_INTEGRATION), all with 17 significant digits. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "evvt_core.h"

static FILE* args;

static double num(void) {
  double x;
  if (fscanf(args, "%lf", &x) != 1) {
    fprintf(stderr, "ccore_run: ARGS ends early\n");
    exit(2);
  }
  return x;
}

static void nums(double* out, int n) { for (int i = 0; i < n; i++) out[i] = num(); }

static void ints(int* out, int n) { for (int i = 0; i < n; i++) out[i] = (int)num(); }

int main(int argc, char** argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: ccore_run MODEL ARGS NSTEP\n");
    return 2;
  }
  if (evvt_header_version() != mj_version()) {
    fprintf(stderr, "ccore_run: core built for MuJoCo %d, library %d\n",
            evvt_header_version(), mj_version());
    return 2;
  }
  char err[1000] = "";
  size_t len = strlen(argv[1]);
  mjModel* m = len > 4 && strcmp(argv[1] + len - 4, ".mjb") == 0
                   ? mj_loadModel(argv[1], NULL)
                   : mj_loadXML(argv[1], NULL, err, sizeof err);
  if (!m) {
    fprintf(stderr, "ccore_run: cannot load %s: %s\n", argv[1], err);
    return 1;
  }
  mjData* d = mj_makeData(m);
  args = fopen(argv[2], "r");
  if (!args) {
    fprintf(stderr, "ccore_run: cannot open %s\n", argv[2]);
    return 1;
  }
  int clock_adr = (int)num();
  int idx[6];
  double gov[8], cam[5], lobes[EVVT_MAX_LOBES];
  ints(idx, 6);
  nums(gov, 8);
  int gov_on = (int)num(), anti_windup = (int)num(), cam_on = (int)num();
  nums(cam, 5);
  int nlobe = (int)num();
  if (nlobe < 0 || nlobe > EVVT_MAX_LOBES) return 2;
  nums(lobes, nlobe);
  double sensor = num(), dt = num();
  int nv = (int)num();
  if (nv != (int)m->nv) {
    fprintf(stderr, "ccore_run: ARGS for nv = %d, the model has %d\n", nv, (int)m->nv);
    return 2;
  }
  double* damp = malloc(sizeof(double) * (size_t)(nv * nv + 1));
  nums(damp, nv * nv);
  int nmesh = (int)num();
  double eta = 1.0;
  int* mesh_ints = NULL;
  double* mesh_dbl = NULL;
  if (nmesh > 0) {
    eta = num();
    mesh_ints = malloc(sizeof(int) * (size_t)(nmesh * EVVT_MESH_NINT));
    mesh_dbl = malloc(sizeof(double) * (size_t)(nmesh * EVVT_MESH_NDBL));
    ints(mesh_ints, nmesh * EVVT_MESH_NINT);
    nums(mesh_dbl, nmesh * EVVT_MESH_NDBL);
  }
  int nstate = (int)num();
  if (nstate != mj_stateSize(m, mjSTATE_INTEGRATION)) {
    fprintf(stderr, "ccore_run: a state of %d numbers, the model's has %d\n", nstate,
            mj_stateSize(m, mjSTATE_INTEGRATION));
    return 2;
  }
  double* state = malloc(sizeof(double) * (size_t)nstate);
  nums(state, nstate);
  fclose(args);
  if (m->nuserdata < evvt_userdata_size(nv, nmesh)) {
    fprintf(stderr, "ccore_run: nuserdata = %d, the core needs %d\n", (int)m->nuserdata,
            evvt_userdata_size(nv, nmesh));
    return 2;
  }

  for (int i = 0; i < m->nv; i++) m->dof_damping[i] = 0.0;
  for (int i = 0; i < m->ntendon; i++) m->tendon_damping[i] = 0.0;
  int rc = evvt_register(d, d->qpos, d->qvel, d->qfrc_passive, damp, nv, d->ctrl,
                         d->userdata, d->sensordata + clock_adr, idx, gov, gov_on,
                         anti_windup, cam_on, cam, lobes, nlobe, &sensor, dt);
  if (rc < 0) {
    fprintf(stderr, "ccore_run: evvt_register refused (code %d)\n", rc);
    return 1;
  }
  if (nmesh > 0 && (rc = evvt_set_losses(d, eta, nmesh, mesh_ints, mesh_dbl)) < 0) {
    fprintf(stderr, "ccore_run: evvt_set_losses refused (code %d)\n", rc);
    return 1;
  }
  evvt_install_callbacks(nmesh > 0);

  mj_setState(m, d, state, mjSTATE_INTEGRATION);
  int nstep = atoi(argv[3]);
  for (int k = 0; k < nstep; k++) {
    mj_step(m, d);
    mj_forward(m, d);
    double phase = (d->qpos[idx[0]] - d->qpos[idx[5]]) * (360.0 / M_PI);
    printf("phase %.17g %.17g\n", d->time, phase);
  }
  mj_getState(m, d, state, mjSTATE_INTEGRATION);
  printf("state %d", nstate);
  for (int i = 0; i < nstate; i++) printf(" %.17g", state[i]);
  printf("\n");

  evvt_remove_callbacks();
  evvt_unregister(d);
  free(state); free(mesh_dbl); free(mesh_ints); free(damp);
  mj_deleteData(d);
  mj_deleteModel(m);
  return 0;
}
