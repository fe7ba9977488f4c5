"""A PettingZoo ParallelEnv: every tracked package of a scenario is an agent (``omnitwin.envs.
conveyor_parallel_env(scenario=PATH, engine=...)``).

Each agent sees Track-v0's observation (omnitwin/envs/core.py) followed by its ``neighbours``
nearest other boxes (by measured centre distance; fewer are zero-padded): per neighbour, the
measured relative position and the relative velocity estimate in the agent's reference frame
[m, m/s] and a presence flag. It acts as in Track-v0. Its reward is Track-v0's, less
COLLISION_PENALTY for every step its true footprint overlaps another box's. An agent leaves
``agents`` when it is delivered or leaves the floor (terminated) or at the scenario's duration
(truncated); a departed package is held with a zero command and stays on the floor as an obstacle.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from omnitwin.envs.core import COLLISION_PENALTY, OBS_BOUND, OBS_NAMES, Tracker, checked_actions, to_frame
from omnitwin.envs.record import checked_record, episode_path
from omnitwin.envs.tasks import TaskSource
from omnitwin.scenario.limits import check_engine_limits
from omnitwin.scenario.load import ENGINES

NEIGHBOUR_FIELDS = 5  # relative x, y [m], relative velocity x, y [m/s], present


class ConveyorParallelEnv(ParallelEnv):
    """The module docstring. Arguments: scenario (a file), engine ("ideal" or "mujoco"), params,
    scenario_keys (tables merged over the file's, as Track-v0's), neighbours, record, duration_s
    (the episode's length [s]; the curves keep their durations)."""

    metadata: ClassVar[dict] = {"name": "omnitwin_conveyor_v0", "render_modes": [], "is_parallelizable": True}

    def __init__(
        self,
        scenario: str | Path,
        engine: str = "ideal",
        params: str | None = None,
        scenario_keys: dict | None = None,
        neighbours: int = 2,
        record: str | Path | None = None,
        duration_s: float | None = None,
    ) -> None:
        if engine not in ENGINES:
            raise ValueError(f"unknown engine {engine!r}; valid: {', '.join(ENGINES)}")
        if isinstance(neighbours, bool) or not isinstance(neighbours, int | np.integer) or neighbours < 0:
            raise ValueError(f"neighbours must be an integer >= 0, got {neighbours!r}")
        self.engine, self.neighbours = engine, int(neighbours)
        self.task = TaskSource(scenario, "train", scenario_keys, params, duration_s).fixed
        assert self.task is not None
        check_engine_limits(self.task, engine)
        self.possible_agents = [p.body.name for p in self.task.packages if p.trajectory is not None]
        if not self.possible_agents:
            raise ValueError(f"{scenario}: no package has a trajectory to track")
        self.agents: list[str] = []
        self.record = checked_record(record)
        self._seeds: np.random.Generator | None = None  # the task seeds of resets without a seed
        self.episodes = 0
        self.tracker: Tracker | None = None
        size = len(OBS_NAMES) + NEIGHBOUR_FIELDS * self.neighbours
        self._obs_space = spaces.Box(-OBS_BOUND, OBS_BOUND, (size,), np.float32)
        self._act_space = spaces.Box(-1.0, 1.0, (3,), np.float32)
        self.render_mode = None

    def observation_space(self, agent: str) -> spaces.Box:
        return self._obs_space

    def action_space(self, agent: str) -> spaces.Box:
        return self._act_space

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        if self.tracker is not None:
            self.tracker.close()
            self.tracker = None  # a reset that fails below leaves no closed episode behind
        assert self.task is not None  # set in __init__
        # the task's seed (its noise): reset(seed=s) takes s; a reset without one continues the
        # stream of the last seeded reset, or of the file's own seed (the first reset is the file's)
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0):
            raise ValueError(f"seed must be an integer >= 0 or None, got {seed!r}")
        if seed is not None:
            self._seeds, task_seed = np.random.default_rng(seed), int(seed)
        elif self._seeds is None:
            self._seeds, task_seed = np.random.default_rng(self.task.seed), self.task.seed
        else:
            task_seed = int(self._seeds.integers(0, 2**31 - 1))
        task = self.task.with_overrides(seed=task_seed)
        self.tracker = Tracker([task], self.engine, [episode_path(self.record, self.episodes) if self.record is not None else None])
        self.episodes += 1
        self.agents = list(self.possible_agents)
        obs = self._observations(self.tracker.reset()[0])
        return obs, {a: {} for a in self.agents}

    def _observations(self, own: np.ndarray) -> dict[str, np.ndarray]:
        tr = self.tracker
        assert tr is not None
        heading = tr.heading()[0]
        xy, v = tr.poses[0, :, :2], tr.rates[0, :, :2]
        out = {}
        for j, name in enumerate(self.possible_agents):
            if name not in self.agents:
                continue
            me = tr.agents[j]
            others = [i for i in range(tr.n_all) if i != me]
            others.sort(key=lambda i: float(np.hypot(*(xy[i] - xy[me]))))
            near = np.zeros((self.neighbours, NEIGHBOUR_FIELDS))
            for slot, i in enumerate(others[: self.neighbours]):
                h = heading[j : j + 1]
                near[slot] = [*to_frame((xy[i] - xy[me])[None], h)[0], *to_frame((v[i] - v[me])[None], h)[0], 1.0]
            out[name] = np.clip(np.concatenate([own[j], near.ravel()]), -OBS_BOUND, OBS_BOUND).astype(np.float32)
        return out

    def step(self, actions: dict[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        tr = self.tracker
        if tr is None or not self.agents:
            raise RuntimeError("call reset() before step(), and not after every agent has left")
        unknown = sorted(str(name) for name in actions if name not in self.possible_agents)
        if unknown:
            raise ValueError(f"actions for unknown agents {', '.join(unknown)}; the agents are {', '.join(self.possible_agents)}")
        a = np.zeros((len(self.possible_agents), 3))
        for j, name in enumerate(self.possible_agents):
            if name in self.agents and name in actions:
                a[j] = checked_actions(actions[name], (3,), f"the action of {name}")
        own, effort, done = tr.step(a[None])
        off, delivered = tr.off_floor()[0], tr.delivered()[0]
        reward = tr.reward(effort)[0] - COLLISION_PENALTY * tr.contacts()[0]
        ended = bool(done[0])
        tr.log(0, a, reward)
        obs = self._observations(own[0])
        rewards, terms, truncs, infos = {}, {}, {}, {}
        for j, name in enumerate(self.possible_agents):
            if name not in self.agents:
                continue
            rewards[name] = float(reward[j])
            terms[name] = bool(off[j] or delivered[j])
            truncs[name] = bool(ended and not terms[name])
            infos[name] = {"delivered": bool(delivered[j]), "off_floor": bool(off[j])}
        self.agents = [a for a in self.agents if not (terms[a] or truncs[a])]
        return obs, rewards, terms, truncs, infos

    def close(self) -> None:
        if self.tracker is not None:
            self.tracker.close()
            self.tracker = None
