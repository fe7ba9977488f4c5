"""A Track-v0 policy as numpy arrays (no torch): the observation scaling the training used, the MLP's
forward pass (deterministic mean action), and an episode runner that returns a run's metrics.

Shared by examples/train_track.py (its learning curve evaluates this very forward pass) and
examples/evaluate_track.py. The .npz holds ``obs_scale`` (14,), ``obs_clip``, the hidden layers
``w0, b0, w1, b1, ...`` (tanh), the action layer ``w_out, b_out``, ``log_std`` (the training
policy's exploration noise, unused here) and ``obs_names`` (Track-v0's OBS_NAMES, checked on load).
Optionally ``action_speed_m_s``: the network's two translation outputs are then velocities in units
of that speed, and become Track-v0's actions divided by the observed speed limit (to_track_action);
without it they are Track-v0's actions as they are.
"""

from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np

from omnitwin.envs.core import OBS_NAMES
from omnitwin.scenario.expect import DELIVERY_TOLERANCE_M

# Fixed observation scales (not running statistics: the traction and speed limits are constant
# within the training tasks, and a running variance of ~0 would blow them up on another parameter
# set). Errors in 0.5 m / 0.5 rad, velocities in 1 m/s, times in 10 s, mu_c g in 10 m/s^2, the
# speed limit in 5 m/s; then clipped into [-OBS_CLIP, OBS_CLIP].
OBS_SCALE = np.array([0.5, 0.5, 0.5, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 10.0, 10.0, 10.0, 5.0])
OBS_CLIP = 10.0
assert len(OBS_SCALE) == len(OBS_NAMES)


def scale_obs(obs: np.ndarray, scale: np.ndarray = OBS_SCALE, clip: float = OBS_CLIP) -> np.ndarray:
    return np.clip(np.asarray(obs, dtype=np.float64) / scale, -clip, clip)


SPEED_LIMIT = OBS_NAMES.index("speed_limit_m_s")


def to_track_action(y: np.ndarray, obs: np.ndarray, action_speed_m_s: float | None) -> np.ndarray:
    """(..., 3) network outputs in [-1, 1] -> Track-v0's actions in [-1, 1]. With an action speed,
    the translation outputs are velocities in units of it [m/s]: Track-v0 scales an action by the
    speed limit (obs[..., SPEED_LIMIT]), so they are divided by that (and clipped), and one network
    output means one velocity on every parameter set. The turn output is passed through."""
    if action_speed_m_s is None:
        return y
    a = np.array(y, dtype=np.float64)
    limit = np.asarray(obs, dtype=np.float64)[..., SPEED_LIMIT : SPEED_LIMIT + 1]
    a[..., :2] = np.clip(a[..., :2] * action_speed_m_s / limit, -1.0, 1.0)
    return a


class PolicyError(ValueError):
    """The policy, not the task, failed (evaluate_track.py names the policy file)."""


class NumpyPolicy:
    """An exported MLP policy: ``policy(obs)`` -> the deterministic action in [-1, 1]^3."""

    def __init__(self, arrays: dict[str, np.ndarray]) -> None:
        """arrays: obs_names, obs_scale (14,), obs_clip (a number), w0 (h0, 14), b0 (h0,), ... w_out
        (3, h), b_out (3,), all finite; anything else is a ValueError naming the array."""
        names = tuple(str(n) for n in np.asarray(arrays["obs_names"]).reshape(-1))
        if names != OBS_NAMES:
            raise ValueError(f"obs_names: {names} differ from Track-v0's {OBS_NAMES}")

        def real(key: str, shape: tuple[int | None, ...]) -> np.ndarray:
            a = np.asarray(arrays[key])
            if a.dtype.kind not in "biuf" or a.ndim != len(shape) or any(want is not None and got != want for got, want in zip(a.shape, shape, strict=True)):
                expected = ", ".join("*" if n is None else str(n) for n in shape)
                raise ValueError(f"{key}: {a.dtype} array of shape {a.shape}; expected real numbers of shape ({expected})")
            if not np.all(np.isfinite(a)):
                raise ValueError(f"{key}: holds NaN or inf")
            return a.astype(np.float64)

        self.obs_scale = real("obs_scale", (len(OBS_NAMES),))
        self.obs_clip = float(real("obs_clip", ()))
        hidden = sorted((k for k in arrays if k.startswith("w") and k[1:].isdigit()), key=lambda k: int(k[1:]))
        width: int | None = len(OBS_NAMES)
        self.hidden = []
        for k in hidden:
            w = real(k, (None, width))
            self.hidden.append((w, real("b" + k[1:], (w.shape[0],))))
            width = w.shape[0]
        self.out = (real("w_out", (3, width)), real("b_out", (3,)))
        self.action_speed_m_s = float(real("action_speed_m_s", ())) if "action_speed_m_s" in arrays else None
        if self.action_speed_m_s is not None and not self.action_speed_m_s > 0:
            raise ValueError(f"action_speed_m_s: {self.action_speed_m_s}; expected a speed > 0 m/s")

    @classmethod
    def load(cls, path: str | Path) -> NumpyPolicy:
        """The policy in an .npz file (a ValueError or KeyError saying what is wrong with it)."""
        try:
            data = np.load(path, allow_pickle=False)
        except ValueError:  # numpy's word for a file it cannot parse as an array or archive (it suggests pickle: never)
            raise ValueError("not an .npz archive of arrays") from None
        except (zipfile.BadZipFile, EOFError) as exc:
            raise ValueError(f"not an .npz archive ({exc or type(exc).__name__})") from None
        if not isinstance(data, np.lib.npyio.NpzFile):
            raise ValueError("a single .npy array, not an .npz archive of the policy's arrays")
        with data:
            return cls({k: data[k] for k in data.files})

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """(..., 14) raw Track-v0 observations -> (..., 3) actions (the mean, clipped into [-1, 1])."""
        h = scale_obs(obs, self.obs_scale, self.obs_clip)
        for w, b in self.hidden:
            h = np.tanh(h @ w.T + b)
        w, b = self.out
        return to_track_action(np.clip(h @ w.T + b, -1.0, 1.0), obs, self.action_speed_m_s)


def run_episode(env, policy: NumpyPolicy, options: dict | None = None, seed: int = 0) -> tuple[dict, float]:
    """One episode of a single Track-v0 env under the policy: (the run's metrics dict, the return)."""
    obs, _ = env.reset(seed=seed, options=options)
    total, done = 0.0, False
    while not done:
        action = policy(obs)
        if not np.all(np.isfinite(action)):
            raise PolicyError(f"its action holds NaN or inf at observation {obs.tolist()}")
        obs, reward, terminated, truncated, _ = env.step(action.astype(np.float32))
        total += float(reward)
        done = terminated or truncated
    return env.unwrapped.episode_metrics(), total


def at_end(package: dict) -> bool:
    """Ended within the delivery tolerance of the reference's end point (final_error_m: to B(t) at
    the last step, the end point once the curve is over). Stricter than the project's "delivered"
    (final *path* error <= 0.1 m), which a box left at rest at a curve's start also meets."""
    return package["final_error_m"] is not None and package["final_error_m"] <= DELIVERY_TOLERANCE_M


def package_summary(metrics: list[dict]) -> dict:
    """The issue's figures over members' metrics (one tracked package each): rates and medians."""
    pkgs = [m["packages"][0] for m in metrics]
    conv = [p["convergence_time_s"] for p in pkgs if p["convergence_time_s"] is not None]
    loss = [p.get("contact_loss_fraction") for p in pkgs if p.get("contact_loss_fraction") is not None]
    return {
        "members": len(pkgs),
        "delivery_rate": float(np.mean([bool(p["delivered"]) for p in pkgs])),
        "at_end_rate": float(np.mean([at_end(p) for p in pkgs])),
        "rms_error_median_m": float(np.median([p["rms_error_m"] for p in pkgs])),
        "convergence_time_median_s": float(np.median(conv)) if conv else None,
        "converged": len(conv),
        "yaw_error_max_deg": float(max(p["yaw_error_max_deg"] for p in pkgs)),
        "contact_loss_fraction_max": float(max(loss)) if loss else None,
    }
