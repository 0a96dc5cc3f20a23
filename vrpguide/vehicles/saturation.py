"""A clip that never turns a non-finite value into a limit (SX), for the models' saturations and the allocations."""

import casadi as ca


def clip(value, low, high):
    """``value`` clipped to ``[low, high]``; a NaN or infinite ``value`` passes through unchanged.

    ``fmin``/``fmax`` follow C99 and drop a NaN argument (``fmin(fmax(NaN, -1), 1)``
    is ``-1``), so a NaN rudder command would act as the limit.  For every
    finite ``value`` the result is exactly ``fmin(fmax(value, low), high)``
    (``high = inf``: a lower bound only).
    """
    return ca.if_else(ca.fabs(value) < ca.inf, ca.fmin(ca.fmax(value, low), high), value)


def symmetric(value, limit):
    """``value`` clipped to ``[-limit, limit]`` (MSS ``sat``), a NaN or infinite ``value`` passing unchanged."""
    return clip(value, -limit, limit)
