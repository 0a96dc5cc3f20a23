"""Building blocks of control allocations: a saturated inverse gain and a saturation with its flag (SX)."""

import casadi as ca

from vrpguide.vehicles import saturation


def inverse_gain(demand, gain, limit) -> tuple[ca.SX, ca.SX]:
    """``demand / gain`` saturated at ``+-limit``; ``gain >= 0``; no division when ``gain = 0``.

    Returns the value and a flag (1.0 when ``|demand| > limit * gain``, so that a
    vanishing gain, e.g. a fin at zero speed, saturates instead of dividing by zero).
    """
    saturated = ca.fabs(demand) > limit * gain
    safe_gain = ca.if_else(gain > 0, gain, 1.0)
    value = ca.if_else(saturated, ca.sign(demand) * limit, demand / safe_gain)
    return value, saturated


def saturate(value, limit) -> tuple[ca.SX, ca.SX]:
    """``value`` clipped to ``[-limit, limit]`` and a flag (1.0 when it was outside); NaN stays NaN (not a limit)."""
    return saturation.symmetric(value, limit), ca.fabs(value) > limit
