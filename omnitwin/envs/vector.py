"""Track-v0 as a native Gymnasium VectorEnv: ``gymnasium.make_vec("omnitwin/Track-v0", num_envs=N,
vectorization_mode="vector_entry_point", engine=...)``.

Each of the N envs is its own one-member Simulation with its own task and clock: a Simulation's
members share one control clock and reset together, while a VectorEnv resets each env when its
episode ends (autoreset). On the twin the N envs step in ``threads`` threads (``mj_step``
releases the GIL); on the ideal engine one after another.

Autoreset: ``AutoresetMode.NEXT_STEP`` (Gymnasium 1.x's default): the step after an env's episode
ended resets it and returns its first observation with reward 0, not terminated, not truncated.
Seeding: ``reset(seed=s)`` seeds env i with s + i (a list seeds each env), as
``SyncVectorEnv`` does, so one vector step equals the N single envs' steps bit for bit.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from omnitwin.envs.track import TrackEnv


class TrackVectorEnv(VectorEnv):
    """N Track-v0 envs (the module docstring); keyword arguments as :class:`TrackEnv`'s (with
    ``record=PATH``, env i writes NAME.envI.epE.rrd), plus ``threads`` (default 2 on the twin, 1 on
    the ideal engine)."""

    metadata: ClassVar[dict] = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}  # type: ignore[misc]  # Gymnasium reads metadata from the class

    def __init__(self, num_envs: int = 1, engine: str = "ideal", threads: int | None = None, render_mode: str | None = None, **kwargs: Any) -> None:
        if num_envs < 1:
            raise ValueError(f"num_envs must be >= 1, got {num_envs}")
        self.num_envs = num_envs
        record = kwargs.pop("record", None)  # env i records as NAME.envI.epE.rrd
        paths = [None if record is None else Path(record).with_name(f"{Path(record).stem}.env{i}{Path(record).suffix}") for i in range(num_envs)]
        self.envs = [TrackEnv(engine=engine, render_mode=render_mode, record=paths[i], **kwargs) for i in range(num_envs)]
        self.threads = max(1, threads if threads is not None else (2 if engine == "mujoco" else 1))
        self._pool = ThreadPoolExecutor(self.threads) if self.threads > 1 and num_envs > 1 else None
        self.single_action_space = self.envs[0].action_space
        self.single_observation_space = self.envs[0].observation_space
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.render_mode = None
        self._ended = np.zeros(num_envs, dtype=bool)

    def _map(self, fn, items):
        return list(self._pool.map(fn, items)) if self._pool is not None else [fn(x) for x in items]

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        if seed is None or isinstance(seed, int):
            seeds = [None if seed is None else seed + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"{len(seeds)} seeds for {self.num_envs} envs")
        if seed is not None:
            self._np_random, self._np_random_seed = gym.utils.seeding.np_random(seeds[0])
        results = self._map(lambda i: self.envs[i].reset(seed=seeds[i], options=options), range(self.num_envs))
        self._ended[:] = False
        infos: dict = {}
        for i, (_, info) in enumerate(results):
            infos = self._add_info(infos, info, i)
        return np.stack([obs for obs, _ in results]), infos

    def _step_one(self, i: int, action: np.ndarray) -> tuple:
        env = self.envs[i]
        if self._ended[i]:
            obs, info = env.reset()
            return obs, 0.0, False, False, info
        return env.step(action)

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        actions = np.asarray(actions)
        results = self._map(lambda i: self._step_one(i, actions[i]), range(self.num_envs))
        obs = np.stack([r[0] for r in results])
        rewards = np.array([r[1] for r in results], dtype=np.float64)
        terminated = np.array([r[2] for r in results], dtype=bool)
        truncated = np.array([r[3] for r in results], dtype=bool)
        infos: dict = {}
        for i, r in enumerate(results):
            infos = self._add_info(infos, r[4], i)
        self._ended = terminated | truncated
        return obs, rewards, terminated, truncated, infos

    def close_extras(self, **kwargs: Any) -> None:
        for env in self.envs:
            env.close()
        if self._pool is not None:
            self._pool.shutdown()
