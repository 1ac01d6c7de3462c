/* layout.c: the sizes of the userdata the callbacks use, and evvt_core.h's constants as
 * a table for callers that do not read C headers (evvt_mj.mjmodel.native). */
#include <stddef.h>

#include "evvt_core.h"

int evvt_loss_base(int nv) { return EVVT_UD_BASE + 2 * nv; }

int evvt_loss_size(int nmesh) { return EVVT_LOSS_HEAD + EVVT_LOSS_PER_MESH * nmesh; }

int evvt_userdata_size(int nv, int nmesh) {
  return evvt_loss_base(nv) + (nmesh > 0 ? evvt_loss_size(nmesh) : 0);
}

int evvt_header_version(void) { return mjVERSION_HEADER; }

#define ENTRY(name) {#name, name}
static const struct { const char* name; int value; } layout[] = {
  ENTRY(EVVT_MAX_SLOTS), ENTRY(EVVT_MAX_LOBES), ENTRY(EVVT_EVENT_RING),
  ENTRY(EVVT_MAX_NV), ENTRY(EVVT_MAX_MESH), ENTRY(EVVT_MESH_COEF),
  ENTRY(EVVT_MESH_NINT), ENTRY(EVVT_MESH_NDBL),
  ENTRY(EVVT_UD_CMD), ENTRY(EVVT_UD_INT), ENTRY(EVVT_UD_FILT), ENTRY(EVVT_UD_ERR),
  ENTRY(EVVT_UD_TIME), ENTRY(EVVT_UD_HOLD), ENTRY(EVVT_UD_CAM), ENTRY(EVVT_UD_SLOT0),
  ENTRY(EVVT_UD_ST), ENTRY(EVVT_UD_SCAM), ENTRY(EVVT_UD_SPH), ENTRY(EVVT_UD_SOK),
  ENTRY(EVVT_UD_SN), ENTRY(EVVT_UD_SBUF), ENTRY(EVVT_UD_UHELD), ENTRY(EVVT_UD_VT),
  ENTRY(EVVT_UD_VOK), ENTRY(EVVT_UD_VPREV), ENTRY(EVVT_UD_BASE),
  ENTRY(EVVT_LOSS_TCUR), ENTRY(EVVT_LOSS_OKCUR), ENTRY(EVVT_LOSS_TPREV),
  ENTRY(EVVT_LOSS_OKPREV), ENTRY(EVVT_LOSS_MISSING), ENTRY(EVVT_LOSS_HEAD),
  ENTRY(EVVT_LOSS_PER_MESH),
  ENTRY(EVVT_MESH_RIGID), ENTRY(EVVT_MESH_PLAY), ENTRY(EVVT_MESH_ELASTIC),
  ENTRY(EVVT_RI_CRANK), ENTRY(EVVT_RI_PHASE), ENTRY(EVVT_RI_STOPS), ENTRY(EVVT_RI_TORQUE),
  ENTRY(EVVT_RI_DRIVE), ENTRY(EVVT_RI_RING), ENTRY(EVVT_RI_CARRIER), ENTRY(EVVT_RI_SUN),
  ENTRY(EVVT_RI_MOTOR), ENTRY(EVVT_RI_RINGCTRL), ENTRY(EVVT_RI_GOV), ENTRY(EVVT_RI_CAM),
  ENTRY(EVVT_RI_NV), ENTRY(EVVT_RI_NMESH), ENTRY(EVVT_RI_N),
  ENTRY(EVVT_RD_HALFDT), ENTRY(EVVT_RD_K), ENTRY(EVVT_RD_RK), ENTRY(EVVT_RD_KDM),
  ENTRY(EVVT_RD_VMAX), ENTRY(EVVT_RD_FREE), ENTRY(EVVT_RD_N),
  ENTRY(EVVT_RO_TIME), ENTRY(EVVT_RO_CRANK), ENTRY(EVVT_RO_PHASE), ENTRY(EVVT_RO_PHASER),
  ENTRY(EVVT_RO_DRIVE), ENTRY(EVVT_RO_RING), ENTRY(EVVT_RO_CARRIER), ENTRY(EVVT_RO_SUN),
  ENTRY(EVVT_RO_VOLTAGE), ENTRY(EVVT_RO_CURRENT), ENTRY(EVVT_RO_CAM),
  ENTRY(EVVT_RO_RINGCMD), ENTRY(EVVT_RO_WARNINGS), ENTRY(EVVT_RO_MESH),
  ENTRY(EVVT_RO_SPEED),
};
#undef ENTRY

int evvt_layout_count(void) { return (int)(sizeof layout / sizeof layout[0]); }

const char* evvt_layout_name(int i) {
  return i >= 0 && i < evvt_layout_count() ? layout[i].name : NULL;
}

int evvt_layout_value(int i) { return i >= 0 && i < evvt_layout_count() ? layout[i].value : -1; }
