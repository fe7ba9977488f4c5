"""Continuous feed: packages enter at one edge, follow a lane, and leave at another.

A fixed pool of package slots is recycled. A slot waits off the floor (parked); at each release
time the next lane gets a package if a slot is free and the lane's entry is clear (no active
package within ``entry_clearance_m``); otherwise the release waits for the next control step.
A package is delivered when its lane's reference has ended and it is within ``exit_tolerance_m``
of the exit; one still short of it ``exit_grace_s`` later is counted as failed and removed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from controllers.conveyor import ControllerConfig
from controllers.pose import PosePackage
from omnitwin.model.geometry import parking_pose
from omnitwin.model.trajectory import BezierTrajectory
from omnitwin.scenario.schema import FeedSpec


class ShiftedReference:
    """A trajectory that starts at t0: B(t - t0), held at its start before t0."""

    def __init__(self, trajectory: BezierTrajectory, t0_s: float) -> None:
        self.trajectory = trajectory
        self.t0_s = t0_s

    def position(self, t_s: float) -> np.ndarray:
        return self.trajectory.position(max(t_s - self.t0_s, 0.0))

    def velocity(self, t_s: float) -> np.ndarray:
        return self.trajectory.velocity(max(t_s - self.t0_s, 0.0))

    def end_s(self) -> float:
        return self.t0_s + self.trajectory.duration_s


def lane_trajectory(start_xy, end_xy, speed_m_per_s: float) -> BezierTrajectory:
    """A straight lane as a 4th-order Bezier with evenly spaced control points (constant speed)."""
    a, b = np.asarray(start_xy, float), np.asarray(end_xy, float)
    points = tuple(tuple(a + (b - a) * k / 4) for k in range(5))
    return BezierTrajectory(points, float(np.linalg.norm(b - a)) / speed_m_per_s)


@dataclass
class FeedState:
    spec: FeedSpec
    first_slot: int  # index of the first feed slot among the scenario's packages
    next_release_s: float = 0.0
    released: int = 0
    delivered: int = 0
    failed: int = 0
    waits: int = 0  # control steps a due release waited for a free slot or a clear entry
    transit_s: list[float] = field(default_factory=list)
    active: dict[int, ShiftedReference] = field(default_factory=dict)
    _lane: int = 0

    def update(self, t_s: float, true_xyyaw: np.ndarray, plant, controller) -> None:
        spec = self.spec
        for slot, ref in list(self.active.items()):
            if t_s < ref.end_s():
                continue
            end: np.ndarray | tuple[float, float] = ref.trajectory.position(ref.trajectory.duration_s)
            arrived = math.dist(true_xyyaw[slot, :2], end) <= spec.exit_tolerance_m
            if arrived or t_s >= ref.end_s() + spec.exit_grace_s:
                if arrived:
                    self.delivered += 1
                    self.transit_s.append(t_s - ref.t0_s)
                else:
                    self.failed += 1
                plant.place_package(slot, parking_pose(slot))
                controller.release(slot)
                del self.active[slot]
        if t_s + 1e-9 < self.next_release_s:
            return
        free = [s for s in range(self.first_slot, self.first_slot + spec.pool) if s not in self.active]
        start, end = spec.lanes[self._lane % len(spec.lanes)]
        busy = any(math.dist(true_xyyaw[s, :2], start) < spec.entry_clearance_m for s in self.active)
        if not free or busy:
            self.waits += 1
            return
        slot = free[0]
        trajectory = lane_trajectory(start, end, spec.speed_m_per_s)
        yaw = math.atan2(end[1] - start[1], end[0] - start[0])
        plant.place_package(slot, (start[0], start[1], yaw))
        ref = ShiftedReference(trajectory, t_s)
        if spec.controller == "pose":  # the pose controller keeps its own reference time: it gets the lane and t0
            controller.assign(slot, PosePackage(trajectory, (spec.size_m[0], spec.size_m[1]), spec.mass_kg, "hold", start_s=t_s))
        else:
            controller.assign(slot, ControllerConfig(spec.controller, ref, (spec.size_m[0], spec.size_m[1])))
        self.active[slot] = ref
        self.released += 1
        self._lane += 1
        self.next_release_s += spec.interval_s

    def metrics(self, sim_time_s: float) -> dict:
        return {
            "released": self.released,
            "delivered": self.delivered,
            "failed": self.failed,
            "on_floor_at_end": len(self.active),
            "release_wait_steps": self.waits,
            "throughput_per_hour": self.delivered / sim_time_s * 3600.0 if sim_time_s > 0 else 0.0,
            "mean_transit_s": float(np.mean(self.transit_s)) if self.transit_s else None,
        }
