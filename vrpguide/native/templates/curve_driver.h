#ifndef @GUARD@
#define @GUARD@

#ifdef __cplusplus
extern "C" {
#endif

#ifndef casadi_real
#define casadi_real double
#endif

#ifndef casadi_int
#define casadi_int long long int
#endif

#include "vrpguide_status.h" /* the status written to result[1] */

/* The size of a piece of a curved path (vrpguide.guidance.curves.PIECE_LAYOUT):
 *   [0..2]   start      p_0, the first point of the piece (m, NED)
 *   [3..5]   tangent    T_0, unit tangent at the start (NED)
 *   [6..8]   normal     N_0, unit principal normal at the start (NED)
 *   [9]      curvature  kappa >= 0 (1/m)
 *   [10]     torsion    tau (1/m)
 *   [11]     length     L > 0 (m): the particle's arclength varpi runs from 0 to L
 *   [12]     last       1 on the piece that ends the mission, else 0 */
#define @PREFIX_UPPER@_PIECE_SIZE @NLEG@

/* Work sizes of @PREFIX@_simulate_pieces: iw and w must hold at least *sz_iw and *sz_w entries. */
int @PREFIX@_simulate_pieces_work(casadi_int* sz_iw, casadi_int* sz_w);

/* Sizes of the closed-loop state, the per-step input, a log row, the parameter vector, a piece, the plant. */
int @PREFIX@_simulate_pieces_sizes(casadi_int* nx, casadi_int* nu, casadi_int* nlog, casadi_int* np,
                                   casadi_int* npiece, casadi_int* nplant);

/* Runs at most n periods of the closed loop from the state x0 along a curved path of any length.
 *
 * x0: the closed-loop state at the start (read only); x_final: the state after the last period run.
 * u: n rows of per-step inputs; p: parameters; plant: the plant's physical parameters (held over the run);
 * pieces: count rows of pieces (the mission: the path's pieces, and an extension piece when the run goes on
 * past the end), fed one row at a time to the step, starting with row first_piece.
 * states: n rows of the state at the start of each period (or NULL); log: n rows of the step's log;
 * legs: n entries, the active piece of each period (or NULL).
 * reached: n entries, the end of the piece reached in each period, its log row's flag as an integer (0 not
 * reached, 1 reached; 0 for a value outside -128..127 or NaN) (or NULL); saturated: n rows of saturated_count
 * entries, 1 where the log row's entry saturated_offset + i exceeds 0.5 (the allocation's saturation flags),
 * else 0 (or NULL).
 * result[0]: periods run; result[1]: status (VRPGUIDE_STATUS_*); result[2]: index of a non-finite
 * quantity (state index, or NX + log index), else -1; result[3]: the active piece after the run (pass it
 * as first_piece, and x_final as x0, to continue a run chunk by chunk).
 * The run stops at the first period whose status is not VRPGUIDE_STATUS_RUNNING.  On invalid input or a
 * state outside the model's domain (reported by the step itself) and on a non-finite value
 * (VRPGUIDE_STATUS_NON_FINITE), x_final is the state at the start of that period.  A piece index outside
 * the table is invalid input.  The piece advances after a period whose log reports its end reached (the
 * particle at the piece's length) while the mission goes on.
 * Returns 0, or 1 if the step function failed or the saturated entries lie outside a log row.  No
 * allocation, no global state. */
int @PREFIX@_simulate_pieces(const casadi_real* x0, casadi_real* x_final, const casadi_real* u,
                             const casadi_real* p, const casadi_real* plant, const casadi_real* pieces,
                             casadi_int count, casadi_int first_piece, casadi_int n, casadi_real* states,
                             casadi_real* log, casadi_int* legs, signed char* reached, unsigned char* saturated,
                             casadi_int saturated_offset, casadi_int saturated_count, casadi_int* iw,
                             casadi_real* w, casadi_int* result);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* @GUARD@ */
