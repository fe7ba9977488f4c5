"""Gymnasium and PettingZoo environments on both engines (docs/envs.md).

* ``omnitwin/Track-v0`` (:class:`omnitwin.envs.track.TrackEnv`): one package follows a 4th-order
  Bezier reference and stops at its end; ``gymnasium.make_vec(..., vectorization_mode=
  "vector_entry_point")`` gives the native :class:`omnitwin.envs.vector.TrackVectorEnv`.
* :func:`conveyor_parallel_env`: a PettingZoo ParallelEnv, one agent per package of a scenario.

``import omnitwin.envs`` registers Track-v0 (Gymnasium 1.x loads no plugins by itself), and so
does ``gymnasium.make("omnitwin.envs:omnitwin/Track-v0")``. Names load on first use.
"""

from __future__ import annotations

from typing import Any

TRACK_ID = "omnitwin/Track-v0"


def register_envs() -> None:
    """Register omnitwin/Track-v0 with Gymnasium (idempotent); the ``gymnasium.envs`` entry point."""
    import gymnasium  # noqa: PLC0415  (an optional extra: [envs])

    if TRACK_ID not in gymnasium.registry:
        gymnasium.register(
            id=TRACK_ID,
            entry_point="omnitwin.envs.track:TrackEnv",
            vector_entry_point="omnitwin.envs.vector:TrackVectorEnv",
            disable_env_checker=False,
        )


def conveyor_parallel_env(**kwargs: Any):
    """A PettingZoo ParallelEnv: one agent per tracked package of a scenario (omnitwin/envs/conveyor.py)."""
    from omnitwin.envs.conveyor import ConveyorParallelEnv  # noqa: PLC0415  (pettingzoo: an optional extra)

    return ConveyorParallelEnv(**kwargs)


register_envs()
