"""The trajectory record of a run on a curved path or with quaternion attitude (the variants of the step).

The time loop of a variant (:mod:`vrpguide.native.variants`) fills the same
arrays as the committed one; only the closed-loop state differs with a
quaternion (the vehicle state ``[nu, x, y, z, eta_q, eps1, eps2, eps3, ...]``).
:func:`trajectory` assembles the :class:`~vrpguide.simulation.trajectory.Trajectory`
as the committed record does (the rows the loop wrote into a
:class:`~vrpguide.simulation.simulate.Recording`, every k-th of them with
``keep_every``) and then:

* with a quaternion, the record's ``state`` holds the vehicle state with the
  ZYX Euler angles of the quaternion (:func:`quaternion_euler`, the canonical
  branch ``|theta| <= 90 deg``) in place of the quaternion, followed by the
  quaternion itself (``state_labels``: the vehicle's Euler labels, then
  ``eta_q, eps1, eps2, eps3``), so that every figure and metric reads the
  angles by name and the quaternion is kept;
* on a curved path the status detail speaks of the path's end (the particle's
  final arclength) instead of waypoints, and a stop at the Euler-angle pitch
  limit says so.
"""

import dataclasses
import math

import numpy as np

from vrpguide import kinematics
from vrpguide import status as statuses
from vrpguide.guidance import curves
from vrpguide.loop import closed_loop

QUATERNION_LABELS = ("eta_q", "eps1", "eps2", "eps3")


def quaternion_euler(quaternions):
    """``(n, 3)`` ZYX Euler angles (rad) of ``(n, 4)`` unit quaternions (scalar first), the canonical branch.

    The numpy twin of :func:`vrpguide.kinematics.quaternion_to_euler` (its gimbal-lock rule included).
    """
    q = np.atleast_2d(np.asarray(quaternions, dtype=float))
    eta, e1, e2, e3 = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    r11, r21 = 1 - 2 * (e2**2 + e3**2), 2 * (e1 * e2 + eta * e3)
    r12, r22 = 2 * (e1 * e2 - eta * e3), 1 - 2 * (e1**2 + e3**2)
    r31, r32, r33 = 2 * (e1 * e3 - eta * e2), 2 * (e2 * e3 + eta * e1), 1 - 2 * (e1**2 + e2**2)
    cosine = np.sqrt(r11**2 + r21**2)
    locked = cosine < kinematics.GIMBAL_LOCK
    return np.column_stack(
        [
            np.where(locked, 0.0, np.arctan2(r32, r33)),
            np.arctan2(-r31, cosine),
            np.where(locked, np.arctan2(-r12, r22), np.arctan2(r21, r11)),
        ]
    )


def _euler_rows(vehicle, rows):
    """The vehicle states ``rows`` (quaternion layout) in the Euler-angle layout, and the quaternions."""
    layout = vehicle.layout(kinematics.QUATERNION)
    first = layout.index("eta_q")
    quaternions = rows[:, first : first + 4]
    return np.hstack([rows[:, :first], quaternion_euler(quaternions), rows[:, first + 4 :]]), quaternions


def _to_euler(scenario, states):
    """Closed-loop states of the quaternion layout as states of the Euler-angle layout (same controller, applied)."""
    vehicle = scenario.vehicle
    parts = closed_loop.state_layout(vehicle, scenario.law, kinematics.QUATERNION).slices()
    euler, quaternions = _euler_rows(vehicle, states[:, parts["vehicle"]])
    return np.hstack([euler, states[:, parts["controller"]], states[:, parts["applied"]]]), quaternions


def _path_detail(scenario, traj, status, steps, final_leg, final_varpi):
    """The status detail of a run on a curved path, or None to keep the record's (``final_varpi``: the particle's
    arclength on the piece ``final_leg`` after the last period, m)."""
    route = scenario.path
    h = scenario.settings.step
    where = f"step {steps - 1} (t = {(steps - 1) * h:.2f} s)"
    lengths = route.segment_lengths
    if status == statuses.COMPLETE:
        return (
            f"the particle reached the end of the path ({route.length:.6g} m of arclength over "
            f"{route.piece_count} piece(s)) at {where}"
        )
    if status == statuses.RUNNING and traj.mission_complete:
        return (
            f"the particle passed the end of the path ({route.length:.6g} m) and went on along the extension to "
            f"the time limit of {scenario.duration} s"
        )
    if status == statuses.RUNNING:
        done = float(np.sum(lengths[:final_leg])) + final_varpi
        return (
            f"time limit of {scenario.duration} s reached after {steps} steps on piece {final_leg} of "
            f"{route.piece_count}: the path is not complete (the particle at {done:.6g} of {route.length:.6g} m)"
        )
    return None


def _pitch_detail(scenario, final, steps):
    """The detail of a stop at the Euler-angle pitch limit (curved paths), or None for another cause.

    ``final`` is the state at the start of the period that stopped (Euler-angle layout): the stop is the
    pitch's when the vehicle's model has no other domain, or when that pitch is within 5 deg of the limit.
    """
    if scenario.attitude != kinematics.EULER or scenario.structure != curves.CURVES:
        return None
    vehicle = scenario.vehicle
    parts = closed_loop.state_layout(vehicle, scenario.law).slices()
    theta = float(final[parts["vehicle"]][vehicle.state_layout.index("theta")])
    limit = closed_loop.EULER_PITCH_LIMIT
    if vehicle.domain_of is not None and abs(math.cos(theta)) > math.cos(limit - math.radians(5.0)):
        return None
    h = scenario.settings.step
    return (
        f"the pitch passed {math.degrees(limit):.4g} deg in the period of step {steps - 1} (t = {(steps - 1) * h:.2f}"
        f" s; {math.degrees(theta):.4g} deg at its start), where the Euler-angle rates of eq. 2b (1 / cos theta) "
        'become singular; set [simulation] attitude = "quaternion" to fly through +-90 deg of pitch'
    )


def trajectory(scenario, seed, *, states, final, steps, status, final_leg, **record):
    """The :class:`~vrpguide.simulation.trajectory.Trajectory` of a variant run (see the module docstring).

    The keywords are those of the committed record (``simulate.committed_record``,
    which :func:`vrpguide.simulation.simulate.record_trajectory` and
    :func:`vrpguide.simulation.simulate.make_trajectory` call): ``states`` the
    kept rows of the closed-loop state (the variant's layout), ``final`` the
    state after the last period run.  With a quaternion the record's states
    are fresh arrays in the Euler-angle layout; the other columns are as the
    committed record makes them (views of the recording's rows unless ``copy``).
    """
    from vrpguide.simulation import simulate

    quaternion = scenario.attitude == kinematics.QUATERNION
    final_view, quaternions = np.asarray(final), None
    if quaternion:
        states, quaternions = _to_euler(scenario, np.asarray(states))
        final_rows, final_quaternion = _to_euler(scenario, final_view[None, :])
        final_view = final_rows[0]
    traj = simulate.committed_record(
        scenario, seed, states=states, final=final_view, steps=steps, status=status,
        final_leg=final_leg, **record,
    )  # fmt: skip
    changes = {}
    if quaternion:
        vehicle_size = scenario.vehicle.state_layout.size
        changes["state"] = np.hstack([traj.state, quaternions])
        changes["final_state"] = np.concatenate([final_view[:vehicle_size], final_quaternion[0]])
        changes["state_labels"] = traj.state_labels + QUATERNION_LABELS
    if scenario.structure == curves.CURVES:
        parts = closed_loop.state_layout(scenario.vehicle, scenario.law).slices()
        final_varpi = float(final_view[parts["controller"]][0])  # the particle's arclength on piece final_leg
        detail = _path_detail(scenario, traj, status, steps, final_leg, final_varpi)
        if status == statuses.MODEL_DOMAIN:
            detail = _pitch_detail(scenario, final_view, steps) or detail
        if detail is not None:
            changes["status_detail"] = detail
    return dataclasses.replace(traj, **changes) if changes else traj
