"""A diagnostic of what the policy's ideal-twin gap is made of (docs/results.md, issue 24): the
committed policy on the twin with a proportional yaw loop on its turn command, which the policy
itself leaves at 0 (the ideal engine cannot teach it): turn = clip(GAIN x yaw_error_rad, -1, 1).
The translation commands are the policy's own. Prints one JSON line per held-out task.

    PYTHONPATH=. python scripts/policy_yaw_hold.py [--gain 2] [--members 4] [--engine mujoco]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))
from evaluate_track import evaluate  # noqa: E402
from track_policy import NumpyPolicy  # noqa: E402

from omnitwin.envs.core import OBS_NAMES  # noqa: E402
from omnitwin.envs.tasks import HELD_OUT_SEEDS  # noqa: E402

YAW_ERROR = OBS_NAMES.index("yaw_error_rad")


class YawHeld:
    """The policy, its turn command replaced by a P loop on the observed yaw error."""

    def __init__(self, policy: NumpyPolicy, gain: float) -> None:
        self.policy, self.gain = policy, gain

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        a = np.array(self.policy(obs), dtype=np.float64)
        a[..., 2] = np.clip(self.gain * np.asarray(obs)[..., YAW_ERROR], -1.0, 1.0)
        return a


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--gain", type=float, default=2.0)
    ap.add_argument("--members", type=int, default=4)
    ap.add_argument("--engine", choices=("ideal", "mujoco"), default="mujoco")
    ap.add_argument("--policy", type=Path, default=ROOT / "examples/policies/track_ppo.npz")
    args = ap.parse_args()
    policy = YawHeld(NumpyPolicy.load(args.policy), args.gain)
    for seed in HELD_OUT_SEEDS:
        d = evaluate(policy, args.engine, args.members, heldout_seed=seed, params="physical")  # type: ignore[arg-type]  # any callable policy
        keys = ("rms_error_median_m", "yaw_error_max_deg", "contact_loss_fraction_max", "delivery_rate", "at_end_rate")
        row = {"gain": args.gain, "task": seed, **{k: d[k] for k in keys}, "slip_max_m_s": max(r["max_slip_m_per_s"] for r in d["member_runs"])}
        print(json.dumps(row), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
