"""The packages of one run as learning agents: observations, actions, rewards and episode ends
on top of :class:`omnitwin.sim.runner.Simulation` (one member). Track-v0 uses it for one package,
the PettingZoo env for every package of a scenario.

Per package, in the *reference frame* (origin at the reference point B(t), x along the
reference's tangent, the heading of B'(t); at rest or past the curve's end the tangent at its
end), the observation holds (OBS_NAMES):

* the pose error: reference minus measured position [m] (2), yaw target minus measured yaw [rad];
* the reference velocity B'(t) [m/s] (2) and its preview B'(t + PREVIEW_S) (2), in that frame;
* the velocity estimate [m/s] (2) and the yaw rate estimate [rad/s] of the controllers' own
  FilteredDifferentiator (time constant: the scenario's ``fstc.derivative_filter_s``) on the
  measured poses only;
* the time to go to the curve's end and to the episode's end [s];
* the traction limit mu_c g [m/s^2] (the largest acceleration the rollers transmit without slip)
  and the speed limit k_v V_cap [m/s].

The action is a command in [-1, 1]^3 in the same frame: along and across the tangent, and a
turn; it is scaled to the drive limits (V_cap: the drive's voltage cap, else its rim speed cap /
k_v, else the paper's 10 V) and goes through :class:`PackageCommands` (u_c = V_cap R a_xy, u_yaw =
V_cap a_yaw / r, r the package's half diagonal).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from controllers.differentiator import FilteredDifferentiator
from controllers.traction import GRAVITY_M_PER_S2
from omnitwin.envs.record import EpisodeRecording
from omnitwin.model.geometry import rectangle_clearance, rectangle_corners
from omnitwin.model.params import parameter_set
from omnitwin.scenario.expect import DELIVERY_TOLERANCE_M
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.api import PackageCommands
from omnitwin.sim.runner import Simulation

OBS_NAMES = (
    "error_along_m",
    "error_across_m",
    "yaw_error_rad",
    "ref_velocity_along_m_s",
    "ref_velocity_across_m_s",
    "preview_velocity_along_m_s",
    "preview_velocity_across_m_s",
    "velocity_along_m_s",
    "velocity_across_m_s",
    "yaw_rate_rad_s",
    "time_to_go_s",
    "time_left_s",
    "traction_limit_m_s2",
    "speed_limit_m_s",
)
PREVIEW_S = 0.5
OBS_BOUND = 1e3  # every observation is clipped into [-OBS_BOUND, OBS_BOUND] (a finite Box)
PAPER_VOLTAGE_V = 10.0  # the paper's FSTC saturation: the cap when the drives set none
# reward (Track-v0's docstring): cost rates per second of tracking, yaw and effort
ERROR_SCALE_M = 0.1
YAW_SCALE_RAD = math.radians(10.0)
EFFORT_WEIGHT = 0.1
TERM_CAP = 100.0  # each squared, scaled error term is capped here
OFF_FLOOR_PENALTY = 100.0
COLLISION_PENALTY = 1.0  # per step in contact (PettingZoo env)
STOPPED_M_S = 0.05  # delivered: past the curve's end, within DELIVERY_TOLERANCE_M of it and slower than this


def wrap(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2 * np.pi) - np.pi


def to_frame(v: np.ndarray, heading: np.ndarray) -> np.ndarray:
    """(n, 2) world vectors in frames of heading (n,): R(-heading) v."""
    c, s = np.cos(heading), np.sin(heading)
    return np.stack([c * v[:, 0] + s * v[:, 1], -s * v[:, 0] + c * v[:, 1]], axis=1)


def from_frame(v: np.ndarray, heading: np.ndarray) -> np.ndarray:
    return to_frame(v, -heading)


def voltage_cap_v(max_voltage_v: float, max_rim_speed_m_per_s: float, k_v: float) -> float:
    caps = [c for c in (max_voltage_v, max_rim_speed_m_per_s / k_v) if c > 0]
    return min(caps) if caps else PAPER_VOLTAGE_V


class Tracker:
    """The tracked packages of one scenario run (one Simulation member) as agents."""

    def __init__(self, scenario: Scenario, engine: str, record: Path | None = None) -> None:
        """record: this episode's .rrd (omnitwin/envs/record.py), or None."""
        self.scenario, self.engine = scenario, engine
        self.agents = [i for i, p in enumerate(scenario.packages) if p.trajectory is not None]
        if not self.agents:
            raise ValueError(f"{scenario.name}: no package has a trajectory to track")
        params = parameter_set(scenario.parameter_set)
        names = [scenario.packages[i].body.name for i in self.agents]
        self.recording = EpisodeRecording(record, scenario, engine, names) if record is not None else None
        recording = self.recording
        self.sim = Simulation([scenario], engine, [params], recorders=(lambda b: (recording.recorder,)) if recording is not None else None)
        info = self.sim.info
        self.period, k_v = info.control_period_s, info.rim_speed_per_volt_m_per_s
        self.v_cap = voltage_cap_v(info.limits.max_voltage_v, info.limits.max_rim_speed_m_per_s, k_v)
        self.speed_limit = k_v * self.v_cap
        self.traction = params.friction.contact_friction * GRAVITY_M_PER_S2
        self.trajs = [tr for i in self.agents if (tr := scenario.packages[i].trajectory) is not None]
        if len(self.trajs) != len(self.agents):
            raise ValueError(f"{scenario.name}: every agent needs a trajectory")
        self.sizes = info.package_sizes_m
        self.arm = 0.5 * np.hypot(self.sizes[:, 0], self.sizes[:, 1])
        self.end_xy = np.array([tr.position(tr.duration_s) for tr in self.trajs])
        self.curve_s = np.array([tr.duration_s for tr in self.trajs])
        self.n_all = len(scenario.packages)

    # -- the reference frame -------------------------------------------------------------------
    def heading(self, t: float) -> np.ndarray:
        out = np.zeros(len(self.trajs))
        for j, tr in enumerate(self.trajs):
            v = tr.velocity(min(t, tr.duration_s))
            if np.hypot(*v) < 1e-9:
                v = np.asarray(tr.control_points_xy[-1]) - np.asarray(tr.control_points_xy[0])
            out[j] = math.atan2(v[1], v[0])
        return out

    def time_s(self) -> float:
        return self.sim.k * self.period

    # -- episode -------------------------------------------------------------------------------
    def reset(self) -> np.ndarray:
        obs = self.sim.reset()
        poses = obs.poses[0]
        self.yaw_target = poses[self.agents, 2].copy()
        self.unwrapped = poses[:, 2].copy()
        self.diff = FilteredDifferentiator(self.period, self.scenario.fstc.derivative_filter_s)
        self.rates = self.diff.update(np.column_stack([poses[:, :2], self.unwrapped]))
        self.poses = poses
        return self.observe()

    def command(self, actions: np.ndarray) -> PackageCommands:
        """(n_agents, 3) actions in [-1, 1] (clipped) -> PackageCommands for every package."""
        a = np.clip(np.asarray(actions, dtype=float).reshape(len(self.agents), 3), -1.0, 1.0)
        u = np.zeros((self.n_all, 3))
        u[self.agents, :2] = self.v_cap * from_frame(a[:, :2], self.heading(self.time_s()))
        u[self.agents, 2] = self.v_cap * a[:, 2] / self.arm[self.agents]
        return PackageCommands(u[None])

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, bool]:
        """Advance one control period: (observation, effort |a|^2 per agent, the run's end)."""
        a = np.clip(np.asarray(actions, dtype=float).reshape(len(self.agents), 3), -1.0, 1.0)
        obs = self.sim.step(self.command(a))
        poses = obs.poses[0]
        self.unwrapped = self.unwrapped + wrap(poses[:, 2] - self.poses[:, 2])
        self.poses = poses
        self.rates = self.diff.update(np.column_stack([poses[:, :2], self.unwrapped]))
        return self.observe(), np.sum(a**2, axis=1), bool(obs.done[0])

    def observe(self) -> np.ndarray:
        """(n_agents, len(OBS_NAMES)) float64 from the measured poses (module docstring)."""
        t = self.time_s()
        heading = self.heading(t)
        measured = self.poses[self.agents]
        ref = np.array([tr.position(t) for tr in self.trajs])
        ref_v = np.array([tr.velocity(t) for tr in self.trajs])
        preview = np.array([tr.velocity(t + PREVIEW_S) for tr in self.trajs])
        k = len(self.agents)
        obs = np.column_stack(
            [
                to_frame(ref - measured[:, :2], heading),
                wrap(self.yaw_target - measured[:, 2]),
                to_frame(ref_v, heading),
                to_frame(preview, heading),
                to_frame(self.rates[self.agents, :2], heading),
                self.rates[self.agents, 2],
                np.maximum(self.curve_s - t, 0.0),
                np.full(k, max(self.scenario.duration_s - t, 0.0)),
                np.full(k, self.traction),
                np.full(k, self.speed_limit),
            ]
        )
        return np.clip(obs, -OBS_BOUND, OBS_BOUND)

    # -- ground truth: reward and episode ends -------------------------------------------------
    def true_poses(self) -> np.ndarray:
        return self.sim.true_poses()[0]  # the plant's poses this step (the env's ground truth)

    def tracking_cost(self, effort: np.ndarray) -> np.ndarray:
        """(n_agents,) cost rate [1/s]: capped scaled squared errors of the true pose, and effort."""
        t, true = self.time_s(), self.true_poses()[self.agents]
        ref = np.array([tr.position(t) for tr in self.trajs])
        e = np.hypot(*(ref - true[:, :2]).T) / ERROR_SCALE_M
        y = wrap(self.yaw_target - true[:, 2]) / YAW_SCALE_RAD
        return np.minimum(e**2, TERM_CAP) + np.minimum(y**2, TERM_CAP) + EFFORT_WEIGHT * effort

    def delivered(self) -> np.ndarray:
        """Past its curve's end, within DELIVERY_TOLERANCE_M of the end point, and stopped."""
        true = self.true_poses()[self.agents, :2]
        speed = np.hypot(*self.sim.true_velocities()[0][self.agents].T)
        near = np.hypot(*(true - self.end_xy).T) <= DELIVERY_TOLERANCE_M
        return (self.time_s() >= self.curve_s) & near & (speed <= STOPPED_M_S)

    def off_floor(self) -> np.ndarray:
        """The true centre beyond the tiled floor (its margin included), or the run stopped as diverged."""
        f = self.scenario.floor
        x, y = self.true_poses()[self.agents, :2].T
        m = f.margin_m
        off = (x < -m) | (x > f.width_m + m) | (y < -m) | (y > f.height_m + m)
        aborted = self.sim.runs[0].aborted
        return off | (aborted is not None and aborted.startswith("diverged"))

    def contacts(self) -> np.ndarray:
        """(n_agents,) true where an agent's box overlaps any other box (true poses)."""
        true = self.true_poses()
        corners = [rectangle_corners(true[i : i + 1], self.sizes[i])[0] for i in range(self.n_all)]
        hit = np.zeros(self.n_all, dtype=bool)
        for i in range(self.n_all):
            for j in range(i + 1, self.n_all):
                if rectangle_clearance(corners[i][None], corners[j][None])[0] <= 0.0:
                    hit[i] = hit[j] = True
        return hit[self.agents]

    def metrics(self) -> dict:
        """The run's metrics so far, as ``omnitwin run`` writes metrics.json (the run ends here)."""
        return self.sim.metrics()[0]

    def log(self, actions: np.ndarray, rewards: np.ndarray) -> None:
        """The last step's actions and rewards into the episode's recording (if any)."""
        if self.recording is not None:
            k = self.sim.k - 1
            self.recording.log(k, k * self.period, np.clip(actions, -1.0, 1.0), rewards)

    def close(self) -> None:
        try:
            if self.recording is not None and self.sim.runs and self.sim.runs[0].recorded > 0:
                self.sim.run_results()  # the run's recorder ends: its summary (a run of no step has none)
        finally:
            self.sim.close()
            if self.recording is not None:
                self.recording.close()
