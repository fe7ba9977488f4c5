"""An episode's Rerun recording: the run as ``omnitwin run`` records it (scene, poses, voltages,
summary), plus the environment's own series: each agent's action (along, across, turn) and
reward per control step, under ``/env/AGENT/``."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr

from omnitwin.io.recording import RerunRecorder
from omnitwin.io.recording.file import RrdFile
from omnitwin.io.recording.paths import indexes, recording_id
from omnitwin.io.recording.scene import default_blueprint
from omnitwin.scenario.schema import Scenario

RECORD_HZ = 50.0  # the run's fast signals, as `omnitwin run` records them; the env's series: every step
ACTION_AXES = ("along", "across", "turn")


def checked_record(record: str | Path | None) -> Path | None:
    """An environment's record=PATH, checked when the env is made (a ValueError, one line): a
    ``.rrd`` file name whose folder is, or can be made, a folder (its episodes are written beside it)."""
    if record is None:
        return None
    path = Path(record)
    if path.is_dir():
        raise ValueError(f"record: {record} is a folder; give a file name NAME.rrd (episodes are written as NAME.epE.rrd)")
    if path.suffix != ".rrd":
        raise ValueError(f"record: must end in .rrd, got {str(record)!r}")
    for parent in path.parents:
        if parent.exists():
            if not parent.is_dir():
                raise ValueError(f"record: {parent} is a file, not a folder")
            break
    return path


def episode_path(record: str | Path, episode: int) -> Path:
    path = Path(record)
    return path.with_name(f"{path.stem}.ep{episode}{path.suffix}")


class EpisodeRecording:
    """One episode's .rrd (the module docstring): the run's recorder on a file this object owns."""

    def __init__(self, path: Path, scenario: Scenario, engine: str, agents: list[str]) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        name = f"{scenario.name} on {engine}, seed {scenario.seed} (environment episode)"
        self.file = RrdFile(path, recording_id(scenario.name, engine, scenario.seed), default_blueprint(scenario), name)
        self.recorder = RerunRecorder(path, RECORD_HZ, file=self.file)
        self.agents = agents
        self.steps: list[int] = []
        self.times: list[float] = []
        self.actions: list[np.ndarray] = []
        self.rewards: list[np.ndarray] = []

    def log(self, step: int, t_s: float, actions: np.ndarray, rewards: np.ndarray) -> None:
        self.steps.append(step)
        self.times.append(t_s)
        self.actions.append(np.asarray(actions, dtype=float).reshape(len(self.agents), 3))
        self.rewards.append(np.asarray(rewards, dtype=float).reshape(len(self.agents)))

    def close(self) -> None:
        """Send the env's series and finish the file (after the run's recorder has ended)."""
        if self.file.closed:
            return
        try:
            if self.steps:
                rec, idx = self.file.stream, indexes(self.steps, self.times)
                actions, rewards = np.stack(self.actions), np.stack(self.rewards)
                for j, agent in enumerate(self.agents):
                    for k, axis in enumerate(ACTION_AXES):
                        rec.send_columns(f"/env/{agent}/action/{axis}", idx, rr.Scalars.columns(scalars=actions[:, j, k]))
                    rec.send_columns(f"/env/{agent}/reward", idx, rr.Scalars.columns(scalars=rewards[:, j]))
        finally:
            self.file.close()
