"""Track-v0 as a native Gymnasium VectorEnv: ``gymnasium.make_vec("omnitwin/Track-v0", num_envs=N,
vectorization_mode="vector_entry_point", engine=...)``.

The N envs are the N members of one :class:`omnitwin.sim.runner.Simulation` (one Tracker): on the
ideal engine one IdealPlant steps them in one vectorised call per physics step; on the twin the N
MjData step in ``threads`` threads (``mj_step`` releases the GIL). Each env has its own task, seed
and clock: when env i's episode ends, the next step restarts member i alone
(``Simulation.reset_member``) while the others step on.

Autoreset (``autoreset_mode=``, declared in ``metadata["autoreset_mode"]``):
``AutoresetMode.NEXT_STEP`` (the default, as Gymnasium 1.x's): the step after an env's episode
ended resets it and returns its first observation with reward 0, not terminated, not truncated;
``AutoresetMode.SAME_STEP`` (what stable-baselines3 and most PPO loops expect): the step that ends
an episode resets the env at once and returns the new episode's first observation, with the last
one and its info in ``infos["final_obs"]`` and ``infos["final_info"]``, as ``SyncVectorEnv`` does.
Seeding: ``reset(seed=s)`` seeds env i with s + i (a list seeds each env), as
``SyncVectorEnv`` does, so one vector step equals the N single envs' steps bit for bit (each
member's numbers do not depend on the others: the IdealPlant's reductions run per member in a
fixed order, and every other operation is elementwise along the member axis).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from omnitwin.envs.core import Tracker, checked_actions
from omnitwin.envs.record import checked_record, episode_path
from omnitwin.envs.track import TrackEnv, draw_task, track_step

STEP_INFO = ("measured_error_m", "delivered", "off_floor")


def masked(info: dict[str, np.ndarray], mask: np.ndarray) -> dict[str, np.ndarray]:
    """Batched infos as Gymnasium's vector envs give them: each key's values where ``mask`` (0
    elsewhere, in a fresh array), and the mask as ``_key``."""
    out: dict[str, np.ndarray] = {}
    for key, values in info.items():
        out[key] = np.where(mask, values, np.zeros((), dtype=np.asarray(values).dtype))
        out["_" + key] = mask.copy()
    return out


class TrackVectorEnv(VectorEnv):
    """N Track-v0 envs (the module docstring); keyword arguments as :class:`TrackEnv`'s (with
    ``record=PATH``, env i writes NAME.envI.epE.rrd), plus ``threads`` (default 2 on the twin, 1 on
    the ideal engine) and ``autoreset_mode`` (NEXT_STEP or SAME_STEP, or their values "NextStep",
    "SameStep")."""

    metadata: ClassVar[dict] = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}  # type: ignore[misc]  # Gymnasium reads metadata from the class

    def __init__(
        self,
        num_envs: int = 1,
        engine: str = "ideal",
        threads: int | None = None,
        render_mode: str | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        **kwargs: Any,
    ) -> None:
        if num_envs < 1:
            raise ValueError(f"num_envs must be >= 1, got {num_envs}")
        modes = (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP)
        mode = next((m for m in modes if autoreset_mode in (m, m.value)), None)
        if mode is None:
            raise ValueError(f"autoreset_mode must be one of {', '.join(m.value for m in modes)}, got {autoreset_mode!r}")
        self.autoreset_mode = mode
        self.metadata = {**type(self).metadata, "autoreset_mode": mode}  # type: ignore[misc]  # this instance's mode: Gymnasium reads env.metadata
        self.num_envs = num_envs
        record = checked_record(kwargs.pop("record", None))  # env i records as NAME.envI.epE.rrd
        self.records = [None if record is None else Path(record).with_name(f"{Path(record).stem}.env{i}{Path(record).suffix}") for i in range(num_envs)]
        self.spec_env = TrackEnv(engine=engine, render_mode=render_mode, **kwargs)  # checks the arguments; its spaces and tasks
        self.engine, self.tasks, self.start_offset_m = engine, self.spec_env.tasks, self.spec_env.start_offset_m
        self.threads = max(1, threads if threads is not None else (2 if engine == "mujoco" else 1))
        self.single_action_space = self.spec_env.action_space
        self.single_observation_space = self.spec_env.observation_space
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.render_mode = None
        self.tracker: Tracker | None = None
        self.rngs: list[np.random.Generator] = []
        self.episodes = np.zeros(num_envs, dtype=np.int64)
        self._ended = np.zeros(num_envs, dtype=bool)

    def _record(self, i: int) -> Path | None:
        path = self.records[i]
        return None if path is None else episode_path(path, int(self.episodes[i]))

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        if seed is None or (isinstance(seed, int | np.integer) and not isinstance(seed, bool)):
            seeds = [None if seed is None else int(seed) + i for i in range(self.num_envs)]
        elif isinstance(seed, list | tuple):
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"{len(seeds)} seeds for {self.num_envs} envs")
        else:
            raise ValueError(f"seed must be an int, a list of {self.num_envs} ints (or None) or None, got {type(seed).__name__}")
        if seed is not None:
            self._np_random, self._np_random_seed = gym.utils.seeding.np_random(seeds[0])
        if not self.rngs or seed is not None:  # as Env.reset: a seed reseeds, None keeps each env's stream
            self.rngs = [self.rngs[i] if self.rngs and s is None else gym.utils.seeding.np_random(s)[0] for i, s in enumerate(seeds)]
        if self.tracker is not None:
            self.tracker.close()
            self.tracker = None
        tasks = [draw_task(self.tasks, self.rngs[i], options, self.start_offset_m) for i in range(self.num_envs)]
        self.tracker = Tracker(tasks, self.engine, [self._record(i) for i in range(self.num_envs)], threads=self.threads)
        self.episodes += 1
        obs = self.tracker.reset()
        self._ended[:] = False
        return obs[:, 0].astype(np.float32), {"task": np.array([t.name for t in tasks], dtype=object), "_task": np.ones(self.num_envs, dtype=bool)}

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        tr = self.tracker
        if tr is None:
            raise RuntimeError("call reset() before step()")
        restart = np.flatnonzero(self._ended)
        self._end_episodes(tr, restart)  # their episodes ended last step: they sit this step out, then restart
        stepped = ~self._ended
        # an env that sits this step out ignores its action (Gymnasium's NEXT_STEP): it is not checked for NaN, and runs as 0
        a = np.where(stepped[:, None], checked_actions(actions, (self.num_envs, 3), "actions", rows=stepped), 0.0)
        obs, rewards, terminated, truncated, info = track_step(tr, a, stepped)
        infos: dict = {}
        for key in STEP_INFO:
            infos[key], infos["_" + key] = info[key], stepped.copy()
        if self.autoreset_mode == AutoresetMode.SAME_STEP:  # the episodes that end now restart now
            restart = np.flatnonzero(terminated | truncated)
            self._end_episodes(tr, restart)
            if restart.size:  # as SyncVectorEnv: the last observations, and the last infos batched
                ended = np.isin(np.arange(self.num_envs), restart)
                infos["final_obs"] = np.full(self.num_envs, None, dtype=object)
                for i in restart:
                    infos["final_obs"][i] = obs[i].astype(np.float32)
                infos["final_info"] = masked(info, ended)
                infos["_final_obs"], infos["_final_info"] = ended, ended.copy()
                for key in STEP_INFO:  # the env's info is now its reset's
                    infos["_" + key] &= ~ended
        if restart.size:
            names = np.full(self.num_envs, None, dtype=object)
            for i in restart:
                task = draw_task(self.tasks, self.rngs[i], None, self.start_offset_m)
                tr.reset_member(int(i), task, self._record(int(i)))
                self.episodes[i] += 1
                names[i] = task.name
            obs[restart] = tr.observe()[restart, 0]
            if self.autoreset_mode == AutoresetMode.NEXT_STEP:
                rewards[restart], terminated[restart], truncated[restart] = 0.0, False, False
            infos["task"], infos["_task"] = names, np.isin(np.arange(self.num_envs), restart)
        for key in STEP_INFO:  # as SyncVectorEnv: 0 where an env does not report a key, no key that none reports
            mask = infos.pop("_" + key)
            values = infos.pop(key)
            if mask.any():
                infos.update(masked({key: values}, mask))
        self._ended = (terminated | truncated) if self.autoreset_mode == AutoresetMode.NEXT_STEP else np.zeros(self.num_envs, dtype=bool)
        return obs.astype(np.float32), rewards, terminated, truncated, infos

    @staticmethod
    def _end_episodes(tr: Tracker, envs: np.ndarray) -> None:
        """Stop these envs' members until they restart; a recorded episode first gets its summary,
        on the episode's last state."""
        for i in envs:
            if tr.recordings[i] is not None:
                tr.sim.end_member(int(i))
            tr.sim.hold_member(int(i))

    def close_extras(self, **kwargs: Any) -> None:
        if self.tracker is not None:
            self.tracker.close()
            self.tracker = None
        self.spec_env.close()
