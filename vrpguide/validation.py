"""Checks of numeric input: every failure is a ``ValueError`` naming the argument and the allowed range."""

import math

import numpy as np

QUATERNION_NORM_TOLERANCE = 1e-6  # |‖q‖ - 1| allowed for a unit quaternion (-)
PITCH_SINGULARITY_MARGIN = 1e-6  # closest approach of theta to +-pi/2 (rad), where J2 (eq. 2b) is singular


def vector(value, name: str, sizes: int | tuple, labels: tuple | dict | None = None) -> np.ndarray:
    """``value`` as a 1-D float64 array whose length is one of ``sizes``, every entry finite.

    ``labels`` (optional) name the entries in messages, e.g. ``("u", "v", ...)``,
    or map each allowed length to such names.
    """
    sizes = (sizes,) if isinstance(sizes, int) else tuple(sizes)
    text = _first_text(value)
    if text is not None:
        raise ValueError(f"{name} must be a vector of numbers, got the string {text!r} in {value!r}")
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{name} must be a vector of numbers, got {value!r}") from error
    if array.ndim != 1 or array.shape[0] not in sizes:
        wanted = " or ".join(str(s) for s in sizes)
        raise ValueError(f"{name} must be a vector with {wanted} entries, got shape {array.shape}")
    if isinstance(labels, dict):
        labels = labels.get(array.shape[0])
    finite(array, name, labels)
    return array


def _first_text(value):
    """The first string (or bytes) inside the nested lists or tuples ``value``, or None (numpy would parse it)."""
    if isinstance(value, (str, bytes)):
        return value
    if isinstance(value, (list, tuple)):
        for entry in value:
            text = _first_text(entry)
            if text is not None:
                return text
    return None


def finite(array, name: str, labels: tuple | None = None) -> np.ndarray:
    """Raise if any entry of ``array`` is NaN or infinite, naming the first such entry."""
    array = np.asarray(array, dtype=float)
    bad = np.flatnonzero(~np.isfinite(array))
    if bad.size:
        k = int(bad[0])
        label = f" ({labels[k]})" if labels is not None and k < len(labels) else ""
        raise ValueError(f"{name}[{k}]{label} must be finite, got {array.flat[k]}")
    return array


def scalar(
    value,
    name: str,
    low: float = -math.inf,
    high: float = math.inf,
    low_open: bool = False,
    high_open: bool = False,
    unit: str = "",
) -> float:
    """``value`` as a finite float in the interval ``[low, high]`` (ends open on request)."""
    if isinstance(value, (str, bytes)):
        raise ValueError(f"{name} must be a number, got the string {value!r}")
    try:
        number = float(value)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{name} must be a number, got {value!r}") from error
    below = number <= low if low_open else number < low
    above = number >= high if high_open else number > high
    if not math.isfinite(number) or below or above:
        interval = _interval_text(low, high, low_open, high_open, unit)
        raise ValueError(f"{name} must be a finite number{' ' + interval if interval else ''}, got {value}")
    return number


def angle(value, name):
    """``value`` as a finite angle (rad) in ``[-2 pi, 2 pi]``; a larger one is taken for degrees given by mistake."""
    number = scalar(value, name, unit="rad")  # a finite number
    if abs(number) > 2 * math.pi:
        raise ValueError(
            f"{name} must be an angle in radians in [-2 pi, 2 pi], got {value!r} "
            f"(degrees? convert with math.radians: {math.radians(number):.6g} rad)"
        )
    return number


def degrees(
    value, name: str, low: float = -360.0, high: float = 360.0, low_open: bool = False, unit: str = "deg"
) -> float:
    """``value``, an angle (or angular rate) as written in degrees (a ``*_deg`` field), in ``[low, high]`` deg.

    Checked before the conversion to radians, so that a message names the
    ``_deg`` field and its range in degrees; by default one turn either way.
    """
    return scalar(value, name, low, high, low_open=low_open, unit=unit)


def _interval_text(low, high, low_open, high_open, unit):
    suffix = f" {unit}" if unit else ""
    if low == -math.inf and high == math.inf:
        return ""
    if high == math.inf:
        return f"{'>' if low_open else '>='} {low}{suffix}"
    if low == -math.inf:
        return f"{'<' if high_open else '<='} {high}{suffix}"
    return f"in {'(' if low_open else '['}{low}, {high}{')' if high_open else ']'}{suffix}"


def unit_quaternion(q, name: str) -> None:
    """Raise unless the 4-vector ``q`` has unit norm to within ``QUATERNION_NORM_TOLERANCE``."""
    norm = float(np.linalg.norm(q))
    if abs(norm - 1.0) > QUATERNION_NORM_TOLERANCE:
        raise ValueError(
            f"{name} must be a unit quaternion (|norm - 1| <= {QUATERNION_NORM_TOLERANCE}), got norm {norm!r}"
        )


def regular_pitch(theta: float, name: str) -> None:
    """Raise if the pitch ``theta`` (rad) is within ``PITCH_SINGULARITY_MARGIN`` of +-pi/2."""
    if abs(math.cos(theta)) < math.sin(PITCH_SINGULARITY_MARGIN):
        raise ValueError(
            f"{name} (theta) must stay at least {PITCH_SINGULARITY_MARGIN} rad away from +-pi/2, "
            f"where the Euler-angle rate matrix J2 (eq. 2b) is singular; got {float(theta)!r} rad"
        )
