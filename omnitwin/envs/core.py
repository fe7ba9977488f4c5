"""The packages of B runs as learning agents: observations, actions, rewards and episode ends on
top of :class:`omnitwin.sim.runner.Simulation`, with its member axis. Track-v0 uses it for one
package of one member, its VectorEnv for one package of each of N members (each member its own
episode: :meth:`Tracker.reset_member` restarts one while the others run on), the PettingZoo env
for every package of one member.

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
from omnitwin.model.params import DriveLimits, parameter_set, voltage_cap_v
from omnitwin.model.trajectory import BezierTrajectory, Curves
from omnitwin.scenario.expect import DELIVERY_TOLERANCE_M
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.api import Observation, PackageCommands, real_array
from omnitwin.sim.drive import combine_limits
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


def action_voltage_cap_v(limits: DriveLimits, k_v: float) -> float:
    """The voltage an action of 1 stands for [V]: the drive's cap, or the paper's 10 V where none is set."""
    cap = voltage_cap_v(limits, k_v)
    return cap if math.isfinite(cap) else PAPER_VOLTAGE_V


def member_times(obs: Observation) -> np.ndarray:
    """(B,) each member's own time [s] (a Simulation's observations always carry them)."""
    if obs.member_time_s is None:
        raise ValueError("an Observation without member_time_s")
    return np.array(obs.member_time_s, dtype=float)


def checked_actions(actions, shape: tuple[int, ...], what: str = "action", rows: np.ndarray | None = None) -> np.ndarray:
    """actions as a float array of exactly shape, or a ValueError (one line) for another shape,
    values that are not real numbers, or NaN (in the given rows only, if any: the others are
    ignored): an env never guesses what a wrong action meant. Values beyond [-1, 1], inf
    included, are clipped where they are used."""
    a = real_array(actions, what)
    if a.shape != shape:
        raise ValueError(f"{what} has shape {a.shape}; expected {shape}")
    if np.isnan(a if rows is None else a[rows]).any():
        raise ValueError(f"{what} holds NaN")
    return a


class Tracker:
    """The tracked packages of B scenario runs (one Simulation, B members) as agents: arrays are
    (B, A, ...) for the A agents of each member, or (B, n, ...) for all n packages."""

    def __init__(self, scenarios: list[Scenario], engine: str, records: list[Path | None] | None = None, threads: int = 1) -> None:
        """records: each member's .rrd of this episode (omnitwin/envs/record.py), or None."""
        self.engine = engine
        self.scenarios = list(scenarios)
        first = self.scenarios[0]
        self.agents = [i for i, p in enumerate(first.packages) if p.trajectory is not None]
        if not self.agents:
            raise ValueError(f"{first.name}: no package has a trajectory to track")
        records = list(records) if records is not None else [None] * len(self.scenarios)
        self.recordings = [self._recording(s, r) for s, r in zip(self.scenarios, records, strict=True)]
        self.sim = Simulation(self.scenarios, engine, [parameter_set(s.parameter_set) for s in self.scenarios], recorders=self._recorders, threads=threads)
        self.period = self.sim.info.control_period_s
        self.sizes = self.sim.info.package_sizes_m
        self.arm = 0.5 * np.hypot(self.sizes[:, 0], self.sizes[:, 1])
        self.n_all = len(first.packages)
        self.members = len(self.scenarios)
        self.v_cap, self.speed_limit, self.traction, self.duration = (np.zeros(self.members) for _ in range(4))
        self.curves = Curves([self._trajectories(s)[j] for s in self.scenarios for j in range(len(self.agents))])
        self._heading: tuple[int, np.ndarray] | None = None  # (step, heading()): heading's cache
        for b, s in enumerate(self.scenarios):
            self._member_constants(b, s)

    def _recording(self, scenario: Scenario, path: Path | None) -> EpisodeRecording | None:
        return EpisodeRecording(path, scenario, self.engine, [scenario.packages[i].body.name for i in self.agents]) if path is not None else None

    def _recorders(self, b: int) -> tuple:
        recording = self.recordings[b]
        return (recording.recorder,) if recording is not None else ()

    def _trajectories(self, scenario: Scenario) -> list[BezierTrajectory]:
        agents = [i for i, p in enumerate(scenario.packages) if p.trajectory is not None]
        if agents != self.agents:
            raise ValueError(f"{scenario.name}: its tracked packages differ from the other members'")
        return [tr for i in agents if (tr := scenario.packages[i].trajectory) is not None]

    def _member_constants(self, b: int, scenario: Scenario) -> None:
        params = parameter_set(scenario.parameter_set)
        limits = combine_limits(scenario.limits, params.drive)
        k_v = params.rim_speed_per_volt_m_per_s
        self.v_cap[b] = action_voltage_cap_v(limits, k_v)
        self.speed_limit[b] = k_v * self.v_cap[b]
        self.traction[b] = params.friction.contact_friction * GRAVITY_M_PER_S2
        self.duration[b] = scenario.duration_s

    def _rows(self, b: int) -> slice:
        a = len(self.agents)
        return slice(b * a, (b + 1) * a)

    # -- the reference frame -------------------------------------------------------------------
    def times(self) -> np.ndarray:
        """(B,) each member's own time [s]."""
        return self.t

    def _agent_times(self) -> np.ndarray:
        return np.repeat(self.t, len(self.agents))

    def heading(self) -> np.ndarray:
        """(B, A) each agent's reference-frame heading at its member's time (once per step: the
        observation and the next command share it; a restart asks again)."""
        if self._heading is None or self._heading[0] != self.sim.k:
            self._heading = (self.sim.k, self.curves.heading(self._agent_times()).reshape(self.members, -1))
        return self._heading[1]

    # -- episodes ------------------------------------------------------------------------------
    def reset(self) -> np.ndarray:
        obs = self.sim.reset()
        self._heading = None
        self.t = member_times(obs)
        poses = obs.poses
        self.yaw_target = poses[:, self.agents, 2].copy()
        self.unwrapped = poses[:, :, 2].copy()
        self.diff = FilteredDifferentiator(self.period, self.scenarios[0].fstc.derivative_filter_s)
        self.rates = self.diff.update(np.concatenate([poses[..., :2], self.unwrapped[..., None]], axis=-1)).copy()
        self.poses = poses
        return self.observe()

    def reset_member(self, b: int, scenario: Scenario, record: Path | None = None) -> None:
        """Member b's next episode (scenario), started now; the others run on. Its previous
        episode's recording is finished."""
        if scenario.fstc.derivative_filter_s != self.scenarios[0].fstc.derivative_filter_s:
            raise ValueError(f"{scenario.name}: the members' fstc.derivative_filter_s differ")
        trajectories = self._trajectories(scenario)
        self.sim.check_restart(scenario)  # before the old recording is finished and a new one opened
        self._close_recording(b)
        self.recordings[b] = self._recording(scenario, record)
        self.sim.reset_member(b, scenario, self._recorders(b))
        self.scenarios[b] = scenario
        self._member_constants(b, scenario)
        self.curves.set(self._rows(b).start, trajectories)
        self._heading = None
        run = self.sim.runs[b]
        pose = run.measured
        self.t[b] = 0.0
        self.poses = self.poses.copy()
        self.poses[b] = pose
        self.yaw_target[b] = pose[self.agents, 2]
        self.unwrapped[b] = pose[:, 2]
        # the differentiator's first sample for this member: no history, derivative 0
        assert self.diff.previous is not None and self.diff.derivative is not None
        self.diff.previous[b] = np.column_stack([pose[:, :2], self.unwrapped[b]])
        self.diff.derivative[b] = 0.0
        self.rates[b] = 0.0

    def command(self, actions: np.ndarray) -> PackageCommands:
        """(B, A, 3) actions in [-1, 1] (clipped) -> PackageCommands for every package of every member."""
        a = np.clip(np.asarray(actions, dtype=float).reshape(self.members, len(self.agents), 3), -1.0, 1.0)
        u = np.zeros((self.members, self.n_all, 3))
        cap = self.v_cap[:, None]
        u[:, self.agents, :2] = cap[..., None] * from_frame(a[..., :2].reshape(-1, 2), self.heading().reshape(-1)).reshape(a[..., :2].shape)
        u[:, self.agents, 2] = cap * a[..., 2] / self.arm[self.agents]
        return PackageCommands(u)

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Advance one control period: (observations (B, A, 14), effort |a|^2 (B, A), each member's
        run at its end (B,): stopped, or at its duration, Simulation.at_end). Members whose run
        has ended ignore their actions."""
        a = np.clip(np.asarray(actions, dtype=float).reshape(self.members, len(self.agents), 3), -1.0, 1.0)
        obs = self.sim.step(self.command(a))
        self.t = member_times(obs)
        poses = obs.poses
        self.unwrapped = self.unwrapped + wrap(poses[..., 2] - self.poses[..., 2])
        self.poses = poses
        self.rates = self.diff.update(np.concatenate([poses[..., :2], self.unwrapped[..., None]], axis=-1)).copy()
        return self.observe(), np.sum(a**2, axis=-1), self.sim.at_end()

    def observe(self) -> np.ndarray:
        """(B, A, len(OBS_NAMES)) float64 from the measured poses (module docstring)."""
        t = self._agent_times()
        heading = self.heading().reshape(-1)
        measured = self.poses[:, self.agents].reshape(-1, 3)
        rates = self.rates[:, self.agents].reshape(-1, 3)
        ref, ref_v = (r[:, self.agents].reshape(-1, 2) for r in self.sim.references())  # the Simulation's B(t), B'(t)
        preview = self.curves.velocity(t + PREVIEW_S)
        per_agent = np.ones(len(self.agents))
        obs = np.column_stack(
            [
                to_frame(ref - measured[:, :2], heading),
                wrap(self.yaw_target.reshape(-1) - measured[:, 2]),
                to_frame(ref_v, heading),
                to_frame(preview, heading),
                to_frame(rates[:, :2], heading),
                rates[:, 2],
                np.maximum(self.curves.duration - t, 0.0),
                np.maximum(np.repeat(self.duration, len(self.agents)) - t, 0.0),
                np.outer(self.traction, per_agent).reshape(-1),
                np.outer(self.speed_limit, per_agent).reshape(-1),
            ]
        )
        return np.clip(obs, -OBS_BOUND, OBS_BOUND).reshape(self.members, len(self.agents), -1)

    # -- ground truth: reward and episode ends -------------------------------------------------
    def true_poses(self) -> np.ndarray:
        return self.sim.true_poses()  # (B, n, 3) the plant's poses this step (the env's ground truth)

    def tracking_cost(self, effort: np.ndarray) -> np.ndarray:
        """(B, A) cost rate [1/s]: capped scaled squared errors of the true pose, and effort."""
        true = self.true_poses()[:, self.agents].reshape(-1, 3)
        ref = self.sim.references()[0][:, self.agents].reshape(-1, 2)
        e = np.hypot(*(ref - true[:, :2]).T) / ERROR_SCALE_M
        y = wrap(self.yaw_target.reshape(-1) - true[:, 2]) / YAW_SCALE_RAD
        cost = np.minimum(e**2, TERM_CAP) + np.minimum(y**2, TERM_CAP)
        return cost.reshape(self.members, -1) + EFFORT_WEIGHT * effort

    def reward(self, effort: np.ndarray) -> np.ndarray:
        """(B, A) Track-v0's reward for the last step: -T_c times the cost rate, less OFF_FLOOR_PENALTY off the floor."""
        return -self.period * self.tracking_cost(effort) - OFF_FLOOR_PENALTY * self.off_floor()

    def delivered(self) -> np.ndarray:
        """(B, A) past its curve's end, within DELIVERY_TOLERANCE_M of the end point, and stopped."""
        true = self.true_poses()[:, self.agents].reshape(-1, 3)
        speed = np.hypot(*self.sim.true_velocities()[:, self.agents].reshape(-1, 2).T)
        near = np.hypot(*(true[:, :2] - self.curves.end).T) <= DELIVERY_TOLERANCE_M
        return ((self._agent_times() >= self.curves.duration) & near & (speed <= STOPPED_M_S)).reshape(self.members, -1)

    def off_floor(self) -> np.ndarray:
        """(B, A) the true centre beyond the tiled floor (its margin included), or the run stopped as diverged."""
        f = self.scenarios[0].floor
        x, y = np.moveaxis(self.true_poses()[:, self.agents, :2], -1, 0)
        m = f.margin_m
        off = (x < -m) | (x > f.width_m + m) | (y < -m) | (y > f.height_m + m)
        aborted = np.array([run.aborted is not None and run.aborted.startswith("diverged") for run in self.sim.runs])
        return off | aborted[:, None]

    def contacts(self) -> np.ndarray:
        """(B, A) true where an agent's box overlaps any other box (true poses)."""
        true = self.true_poses()
        hit = np.zeros((self.members, self.n_all), dtype=bool)
        for b in range(self.members):
            corners = [rectangle_corners(true[b, i : i + 1], self.sizes[i])[0] for i in range(self.n_all)]
            for i in range(self.n_all):
                for j in range(i + 1, self.n_all):
                    if rectangle_clearance(corners[i][None], corners[j][None])[0] <= 0.0:
                        hit[b, i] = hit[b, j] = True
        return hit[:, self.agents]

    def metrics(self, b: int = 0) -> dict:
        """Member b's metrics so far, as ``omnitwin run`` writes metrics.json (its run ends here)."""
        if self.sim.runs[b].recorded == 0:
            raise RuntimeError("metrics() needs at least one step() after reset()")
        return self.sim.end_member(b).metrics

    def log(self, b: int, actions: np.ndarray, rewards: np.ndarray) -> None:
        """Member b's last step's actions (A, 3) and rewards (A,) into its episode's recording (if any)."""
        recording = self.recordings[b]
        if recording is not None:
            k = self.sim.k - self.sim.runs[b].k0 - 1
            recording.log(k, k * self.period, np.clip(actions, -1.0, 1.0), rewards)

    def _close_recording(self, b: int) -> None:
        """Finish member b's recording: its run's summary first (a run of no step has none)."""
        recording = self.recordings[b]
        if recording is None:
            return
        try:
            if self.sim.runs and self.sim.runs[b].recorded > 0:
                self.sim.end_member(b)
        finally:
            recording.close()
            self.recordings[b] = None

    def close(self) -> None:
        try:
            for b in range(self.members):
                self._close_recording(b)
        finally:
            self.sim.close()
            for recording in self.recordings:
                if recording is not None:
                    recording.close()
