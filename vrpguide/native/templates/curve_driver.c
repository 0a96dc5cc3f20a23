#include <math.h>
#include <string.h>

#include "@STEP_HEADER@"
#include "@PREFIX@_driver.h"

#if defined(__GNUC__)
#define VRPGUIDE_EXPORT __attribute__((visibility("default")))
#else
#define VRPGUIDE_EXPORT
#endif

#define NX @NX@
#define NU @NU@
#define NLOG @NLOG@
#define NP @NP@
#define NLEG @NLEG@
#define NPLANT @NPLANT@
#define STATUS @STATUS@   /* index of the status in a log row */
#define REACHED @REACHED@ /* index of the end-of-piece flag in a log row */

VRPGUIDE_EXPORT int @PREFIX@_simulate_pieces_work(casadi_int* sz_iw, casadi_int* sz_w) {
  casadi_int sz_arg, sz_res;
  int flag = @STEP@_work(&sz_arg, &sz_res, sz_iw, sz_w);
  if (sz_arg > @STEP@_SZ_ARG || sz_res > @STEP@_SZ_RES) return 1;
  *sz_w += 2 * NX;
  return flag;
}

VRPGUIDE_EXPORT int @PREFIX@_simulate_pieces_sizes(casadi_int* nx, casadi_int* nu, casadi_int* nlog, casadi_int* np,
                                                   casadi_int* npiece, casadi_int* nplant) {
  *nx = NX;
  *nu = NU;
  *nlog = NLOG;
  *np = NP;
  *npiece = NLEG;
  *nplant = NPLANT;
  return 0;
}

VRPGUIDE_EXPORT int @PREFIX@_simulate_pieces(const casadi_real* x0, casadi_real* x_final, const casadi_real* u,
                                             const casadi_real* p, const casadi_real* plant,
                                             const casadi_real* pieces, casadi_int count, casadi_int first_piece,
                                             casadi_int n, casadi_real* states, casadi_real* log, casadi_int* legs,
                                             signed char* reached, unsigned char* saturated,
                                             casadi_int saturated_offset, casadi_int saturated_count,
                                             casadi_int* iw, casadi_real* w, casadi_int* result) {
  const casadi_real* arg[@STEP@_SZ_ARG];
  casadi_real* res[@STEP@_SZ_RES];
  casadi_real* x = w;
  casadi_real* x_next = w + NX;
  casadi_real* work = w + 2 * NX;
  casadi_int k, i, index = first_piece;
  if (saturated && (saturated_offset < 0 || saturated_count < 0 || saturated_offset + saturated_count > NLOG)) {
    return 1;
  }
  memcpy(x, x0, NX * sizeof(casadi_real));
  result[0] = 0;
  result[1] = VRPGUIDE_STATUS_RUNNING;
  result[2] = -1;
  result[3] = index;
  for (k = 0; k < n; ++k) {
    casadi_real* row = log + k * NLOG;
    if (states) memcpy(states + k * NX, x, NX * sizeof(casadi_real));
    if (legs) legs[k] = index;
    if (count < 1 || index < 0 || index >= count) { /* the mission manager: row `index` of the table */
      result[1] = VRPGUIDE_STATUS_INVALID_INPUT;
      break;
    }
    arg[0] = x;
    arg[1] = u + k * NU;
    arg[2] = p;
    arg[3] = pieces + index * NLEG;
    arg[4] = plant;
    res[0] = x_next;
    res[1] = row;
    if (@STEP@(arg, res, iw, work, 0)) return 1;
    result[0] = k + 1;
    /* The record's flags, from the row while it is at hand: the end of the piece (0, 1) and saturation. */
    if (reached) reached[k] = (row[REACHED] >= -128.0 && row[REACHED] <= 127.0) ? (signed char)row[REACHED] : 0;
    if (saturated) {
      for (i = 0; i < saturated_count; ++i) saturated[k * saturated_count + i] = row[saturated_offset + i] > 0.5;
    }
    /* Invalid input and a state outside the model's domain outrank everything else: stop, x unchanged. */
    if (row[STATUS] == VRPGUIDE_STATUS_INVALID_INPUT || row[STATUS] == VRPGUIDE_STATUS_MODEL_DOMAIN) {
      result[1] = (casadi_int)row[STATUS];
      break;
    }
    for (i = 0; i < NLOG; ++i) {
      if (!isfinite(row[i])) {
        result[1] = VRPGUIDE_STATUS_NON_FINITE;
        result[2] = NX + i;
        break;
      }
    }
    if (result[1] != VRPGUIDE_STATUS_RUNNING) break;
    for (i = 0; i < NX; ++i) {
      if (!isfinite(x_next[i])) {
        result[1] = VRPGUIDE_STATUS_NON_FINITE;
        result[2] = i;
        break;
      }
    }
    if (result[1] != VRPGUIDE_STATUS_RUNNING) break;
    memcpy(x, x_next, NX * sizeof(casadi_real));
    if (row[STATUS] != VRPGUIDE_STATUS_RUNNING) {
      result[1] = (casadi_int)row[STATUS];
      break;
    }
    if (row[REACHED] != 0 && index + 1 < count) ++index;
  }
  result[3] = index;
  memcpy(x_final, x, NX * sizeof(casadi_real));
  return 0;
}
