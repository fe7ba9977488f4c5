"""Track-v0: one package follows a 4th-order Bezier reference on the conveyor and stops at its end."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np

from omnitwin.envs.core import OBS_BOUND, OBS_NAMES, Tracker, checked_actions
from omnitwin.envs.record import checked_record, episode_path
from omnitwin.envs.tasks import TaskSource
from omnitwin.scenario.limits import check_engine_limits
from omnitwin.scenario.load import ENGINES
from omnitwin.scenario.members import member_scenario
from omnitwin.scenario.schema import Scenario

__all__ = ["TrackEnv"]


class TrackEnv(gym.Env):
    """
    ## Description
    A box of 0.8 x 0.4 m, 2 kg, rests on an omnidirectional conveyor floor of hexagonal omni-wheel
    modules (the paper's). It must follow a 4th-order Bezier reference B(t) and stop at its end.
    The physics is either the paper's ideal model (``engine="ideal"``: eq. 1-4, no slip, no
    rotation) or the twin (``engine="mujoco"``: the box on real roller contact). The agent sees
    only what a camera measures, like every controller of omnitwin.

    ## Action Space
    ``Box(-1, 1, (3,), float32)``: a command in the reference frame (x along the reference's
    tangent): along, across, and turn. It is scaled to the drive limits, V_cap (the drive's
    voltage cap, else its rim speed cap / k_v, else the paper's 10 V), and applied as eq. 16's
    u_c = V_cap R(heading) a[:2] with the yaw term V_cap a[2] / r (r: the box's half diagonal)
    through :class:`omnitwin.PackageCommands`; the drive applies faults and limits afterwards.

    | Num | Action | Unit of the scaled command |
    |-----|--------|------|
    | 0 | command along the tangent | V |
    | 1 | command across the tangent | V |
    | 2 | turn command | V / m |

    ## Observation Space
    ``Box(-1000, 1000, (14,), float32)`` (clipped), from measured poses only (``OBS_NAMES``), in the reference
    frame: pose error (reference minus measured x, y [m]; yaw target minus measured yaw [rad],
    the target being the start yaw), the reference velocity B'(t) and its preview B'(t + 0.5 s)
    [m/s], the velocity and yaw-rate estimate of the controllers' own FilteredDifferentiator
    [m/s, rad/s], the time to go to the curve's end and to the episode's end [s], the traction
    limit mu_c g [m/s^2] and the speed limit k_v V_cap [m/s].

    ## Rewards
    Per control step of T_c seconds, from the *true* pose: ``reward = -T_c * (min((|e|/0.1 m)^2,
    100) + min((e_yaw/10 deg)^2, 100) + 0.1 |a|^2)``, e the position error to B(t), e_yaw the yaw
    error to the start yaw, a the action. Leaving the floor costs a further 100 (OFF_FLOOR_PENALTY).
    ``info`` carries ``measured_error_m`` (from the observation), ``delivered`` and ``off_floor``.

    ## Starting State
    From ``scenario=PATH`` (a single-package scenario file: the same task at every reset, as
    ensemble member ``options={"member": k}`` of the file, default 0, the file as written: its
    start perturbation and its sensing noise are the member's, as ``omnitwin run --member k``
    has them, so that an env's episode and a controller's run of one member compare; the reset's
    seed draws only the start offset, ``start_offset_m``: vary ``member`` for varied noise), or
    from the seeded generator (omnitwin/envs/tasks.py): each reset draws a task seed from the
    env's ``np_random`` (or takes ``options={"task_seed": s}``) and builds the task's scenario:
    a start at rest inside the 10 x 10 m floor, a curve 2 to 6 m long at 0.3 to 0.8 m/s. Split
    ``"heldout"`` draws from a disjoint stream; its seeds 0, 1, 2 are the held-out tasks.

    ## Episode End
    Termination: the box is *delivered* (past the curve's end, within the project's delivery
    tolerance, 0.1 m, of its end point, and slower than 0.05 m/s), or it leaves the tiled floor
    (or the run stops as diverged). Truncation: at the task's duration (the curve's duration
    plus 3 s for generated tasks).

    ## Arguments
    ``gymnasium.make("omnitwin/Track-v0", engine="ideal", params=None, scenario=None,
    split="train", scenario_keys=None, record=None, duration_s=None, start_offset_m=0.0)``

    | Parameter | Default | Description |
    |-----------|---------|-------------|
    | engine | "ideal" | "ideal" (eq. 1-4) or "mujoco" (the twin) |
    | params | None | "paper" or "physical"; default the task's own (generated tasks: "paper") |
    | scenario | None | a scenario file with one tracked package, or None for the generator |
    | split | "train" | the generator's split, "train" or "heldout" |
    | scenario_keys | None | scenario tables merged over the task's: noise and latency (``sensing``), faults, drive ``limits`` |
    | record | None | a ``.rrd`` path: episode e is recorded as NAME.epE.rrd, with the actions and rewards as series |
    | duration_s | None | the episode's length [s] (truncation); default the task's; curves keep their durations |
    | start_offset_m | 0.0 | each task's start moved by up to this distance [m] (Starting State) |

    ## Version History
    * v0: initial version (omnitwin 0.1.0, Gymnasium 1.4).
    """

    metadata: ClassVar[dict] = {"render_modes": [], "render_fps": 100}  # type: ignore[misc]  # Gymnasium reads metadata from the class, as its own envs set it

    def __init__(
        self,
        engine: str = "ideal",
        params: str | None = None,
        scenario: str | Path | None = None,
        split: str = "train",
        scenario_keys: dict | None = None,
        record: str | Path | None = None,
        duration_s: float | None = None,
        render_mode: str | None = None,
        start_offset_m: float = 0.0,
    ) -> None:
        if engine not in ENGINES:
            raise ValueError(f"unknown engine {engine!r}; valid: {', '.join(ENGINES)}")
        if render_mode is not None:
            raise ValueError("Track-v0 does not render; record=PATH writes a Rerun recording")
        if isinstance(start_offset_m, bool) or not isinstance(start_offset_m, int | float | np.integer | np.floating) or not 0 <= start_offset_m < np.inf:
            raise ValueError(f"start_offset_m must be a finite distance >= 0 [m], got {start_offset_m!r}")
        self.engine, self.start_offset_m = engine, float(start_offset_m)
        self.tasks = TaskSource(scenario, split, scenario_keys, params, duration_s)
        record = checked_record(record)
        if self.tasks.fixed is not None:
            tracked = [p for p in self.tasks.fixed.packages if p.trajectory is not None]
            if len(self.tasks.fixed.packages) != 1 or len(tracked) != 1:
                raise ValueError(f"{scenario}: Track-v0 takes a scenario with one package that has a trajectory")
            check_engine_limits(self.tasks.fixed, engine)
        self.record = record
        self.episodes = 0
        self.tracker: Tracker | None = None
        self.action_space = gym.spaces.Box(-1.0, 1.0, (3,), np.float32)
        self.observation_space = gym.spaces.Box(-OBS_BOUND, OBS_BOUND, (len(OBS_NAMES),), np.float32)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        if self.tracker is not None:
            self.tracker.close()
            self.tracker = None  # a reset that fails below leaves no closed episode behind
        task = draw_task(self.tasks, self.np_random, options, self.start_offset_m)
        self.tracker = Tracker([task], self.engine, [episode_path(self.record, self.episodes) if self.record is not None else None])
        self.episodes += 1
        obs = self.tracker.reset()
        return obs[0, 0].astype(np.float32), {"task": task.name}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        if self.tracker is None:
            raise RuntimeError("call reset() before step()")
        tr = self.tracker
        obs, rewards, terminated, truncated, info = track_step(tr, checked_actions(action, (3,))[None])
        return obs[0].astype(np.float32), float(rewards[0]), bool(terminated[0]), bool(truncated[0]), {k: v[0].item() for k, v in info.items()}

    def episode_metrics(self) -> dict:
        """This episode's metrics, as ``omnitwin run`` writes metrics.json (delivered, rms error,
        yaw error, contact loss); it ends the episode: call reset() next."""
        if self.tracker is None:
            raise RuntimeError("call reset() first")
        return self.tracker.metrics(0)

    def close(self) -> None:
        if self.tracker is not None:
            self.tracker.close()
            self.tracker = None


OPTIONS = ("member", "task_seed")  # reset(options=...): the ensemble member, and the generator's task seed
MAX_TASK_SEED = 2**31 - 2


def checked_options(options: Any) -> dict[str, int]:
    """reset()'s options, checked (a ValueError, one line): a dict of OPTIONS, each an integer >= 0."""
    if options is None:
        return {}
    if not isinstance(options, dict):
        raise ValueError(f"options must be a dict of {', '.join(OPTIONS)}, got {type(options).__name__}")
    unknown = sorted(str(k) for k in options if k not in OPTIONS)
    if unknown:
        raise ValueError(f"options: unknown {', '.join(unknown)}; valid: {', '.join(OPTIONS)}")
    out = {}
    for key, value in options.items():
        if isinstance(value, bool) or not isinstance(value, int | np.integer) or not 0 <= value <= MAX_TASK_SEED:
            raise ValueError(f"options: {key} must be an integer in 0..{MAX_TASK_SEED}, got {value!r}")
        out[key] = int(value)
    return out


def draw_task(tasks: TaskSource, rng: np.random.Generator, options: dict[str, Any] | None, start_offset_m: float) -> Scenario:
    """The next episode's task (Starting State): the scenario file's or a generated one, its start
    moved by start_offset_m's draw, as member ``options["member"]`` (default 0)."""
    options = checked_options(options)
    member = options.get("member", 0)
    task = tasks.task(rng, options)
    if start_offset_m != 0.0:
        distance = rng.uniform(0.0, start_offset_m)
        angle = rng.uniform(-np.pi, np.pi)
        spec = task.packages[0]
        x, y, yaw = spec.body.start_xyyaw
        x = float(np.clip(x + distance * np.cos(angle), 0.0, task.floor.width_m))
        y = float(np.clip(y + distance * np.sin(angle), 0.0, task.floor.height_m))
        body = replace(spec.body, start_xyyaw=(x, y, yaw))
        task = replace(task, packages=(replace(spec, body=body), *task.packages[1:]))
    return member_scenario(task, member)


StepArrays = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, np.ndarray]]


def track_step(tr: Tracker, actions: np.ndarray, stepped: np.ndarray | None = None) -> StepArrays:
    """One Track-v0 step of every member of tr: (B, 14) observations, (B,) rewards, terminated,
    truncated, and the info arrays (Rewards, Episode End). The actions and reward of each member
    that stepped (``stepped``, default all; a held member ignores its action) go into its recording."""
    a = np.asarray(actions, dtype=float).reshape(tr.members, 1, 3)
    obs, effort, ended = tr.step(a)
    off, delivered = tr.off_floor()[:, 0], tr.delivered()[:, 0]
    rewards = tr.reward(effort)[:, 0]
    if any(recording is not None for recording in tr.recordings):
        for b in np.flatnonzero(stepped if stepped is not None else np.ones(tr.members, dtype=bool)):
            tr.log(int(b), a[b], rewards[b : b + 1])
    terminated = off | delivered
    truncated = ended & ~terminated
    error = np.hypot(obs[:, 0, 0], obs[:, 0, 1])
    return obs[:, 0], rewards, terminated, truncated, {"measured_error_m": error, "delivered": delivered, "off_floor": off}
