/* vrpguide generated code: do not edit.
 * Source: vrpguide/native/templates/driver.c
 * Regenerate: python -m codegen
 * vrpguide 0.3.0, CasADi 3.8.2
 *
 * vrpguide_npsauv_simulate:
 *   runs periods of vrpguide_npsauv_closed_loop_step in a loop along a mission of any length, feeding
 *   its legs, logging each period, and stops at the end of the mission, on divergence,
 *   on invalid input, outside the model's domain or at the first non-finite value.
 */
#ifndef VRPGUIDE_NPSAUV_DRIVER_H
#define VRPGUIDE_NPSAUV_DRIVER_H

#ifdef __cplusplus
extern "C" {
#endif

#ifndef casadi_real
#define casadi_real double
#endif

#ifndef casadi_int
#define casadi_int long long int
#endif

#include "vrpguide_status.h"  /* the status written to result[1] */
#include "vrpguide_mission.h" /* the mission manager that feeds the legs */

/* Work sizes of vrpguide_npsauv_simulate: iw and w must hold at least *sz_iw and *sz_w entries. */
int vrpguide_npsauv_simulate_work(casadi_int* sz_iw, casadi_int* sz_w);

/* Sizes of the closed-loop state, the per-step input, a log row, the parameter vector, a leg, the plant. */
int vrpguide_npsauv_simulate_sizes(casadi_int* nx, casadi_int* nu, casadi_int* nlog, casadi_int* np, casadi_int* nleg,
                            casadi_int* nplant);

/* Runs at most n periods of the closed loop from the state x0 along a mission of any length.
 *
 * x0: the closed-loop state at the start (read only); x_final: the state after the last period run.
 * u: n rows of per-step inputs; p: parameters; plant: the plant's physical parameters (model uncertainty,
 * held over the run); waypoints: count rows of NED waypoints (m), fed one
 * leg at a time by vrpguide_mission_leg, starting with leg first_leg; continue_after_last: go on
 * along the extension after the last waypoint instead of completing the mission there.
 * states: n rows of the state at the start of each period (or NULL); log: n rows of the step's log;
 * legs: n entries, the active leg of each period (or NULL).
 * reached: n entries, the end of the leg reached in each period, its log row's flag as an integer (0 not
 * reached, 1 sphere, 2 passing plane; 0 for a value outside -128..127 or NaN) (or NULL); saturated: n rows of saturated_count entries, 1 where the log row's entry
 * saturated_offset + i exceeds 0.5 (the allocation's saturation flags), else 0 (or NULL).
 * result[0]: periods run; result[1]: status (VRPGUIDE_STATUS_*); result[2]: index of a non-finite
 * quantity (state index, or NX + log index), else -1; result[3]: the active leg after the run (pass it
 * as first_leg, and x_final as x0, to continue a run chunk by chunk).
 * The run stops at the first period whose status is not VRPGUIDE_STATUS_RUNNING.  On invalid input or a
 * state outside the model's domain (reported by the step itself) and on a non-finite value
 * (VRPGUIDE_STATUS_NON_FINITE), x_final is the state at the start of that period.  A leg index outside
 * the mission is invalid input.  The leg advances after a period whose log reports its end reached
 * (sphere or passing plane) while the mission goes on.
 * Returns 0, or 1 if the step function failed or the saturated entries lie outside a log row.  No
 * allocation, no global state. */
int vrpguide_npsauv_simulate(const casadi_real* x0, casadi_real* x_final, const casadi_real* u, const casadi_real* p,
                      const casadi_real* plant, const casadi_real* waypoints, casadi_int count,
                      casadi_int continue_after_last,
                      casadi_int first_leg, casadi_int n, casadi_real* states, casadi_real* log,
                      casadi_int* legs, signed char* reached, unsigned char* saturated,
                      casadi_int saturated_offset, casadi_int saturated_count, casadi_int* iw, casadi_real* w,
                      casadi_int* result);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* VRPGUIDE_NPSAUV_DRIVER_H */
