"""Train PPO (stable-baselines3, the [rl] extra) on Track-v0's ideal VectorEnv; export the policy to numpy.

    pip install -e ".[rl]" --extra-index-url https://download.pytorch.org/whl/cpu
    python examples/train_track.py --out examples/policies/track_ppo.npz \
        --curve docs/policy/track_ppo_curve

Writes OUT (the MLP's weights and the observation scaling, read by examples/track_policy.py with
numpy only), CURVE.json (timesteps vs the held-out mean episode return and delivery rate, and the
training episodes' mean return) and CURVE.png. One core (torch.set_num_threads(1)); seeded: the
same --seed gives the same policy on one machine.

Training tasks: the generator's "train" split with each start moved up to --start-offset m away
from its curve (Track-v0's start_offset_m), so the policy also learns to converge from away, as
the paper's cases start 3.2 m off their reference; env i uses parameter set i of --params, cycled
(default physical, the set the twin is measured on: its 1.5 m/s rim speed cap and mu_c 0.8; with
"paper,physical" the two sets' speed and traction limits are told apart by the observation, and
--action-speed makes one network output one velocity on both: docs/envs.md). The learning curve is evaluated on the
generator's "heldout" split, task seeds CURVE_SEEDS (10..15): disjoint from training, and
disjoint from the report's held-out tasks (HELD_OUT_SEEDS 0, 1, 2), which nothing here selects on.

The turn command (``--turn``): the ideal engine has no rotation (eq. 1), so nothing it simulates
rewards or punishes Track-v0's third action; a policy that learns it there keeps whatever bias it
starts with, and that bias turns the box on the twin (docs/results.md, the policy entry). By
default (``--turn zero``) the policy learns the two translation commands only and is exported with
a turn output of exactly 0 (a zero row in ``w_out``); ``--turn learn`` trains all three.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch
from gymnasium.vector import AutoresetMode
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import VecEnv, VecNormalize

import omnitwin.envs

sys.path.insert(0, str(Path(__file__).resolve().parent))
from track_policy import OBS_CLIP, OBS_SCALE, NumpyPolicy, at_end, run_episode, scale_obs, to_track_action

CURVE_SEEDS = tuple(range(10, 16))  # held-out split tasks of the learning curve (not the report's 0, 1, 2)


class TrackSB3VecEnv(VecEnv):
    """An SB3 VecEnv over Track-v0's native Gymnasium VectorEnv in SAME_STEP autoreset mode (SB3's
    own convention: the step that ends an episode returns the next one's first observation, the
    last one in ``info["terminal_observation"]``, and ``TimeLimit.truncated`` for a truncation,
    which PPO bootstraps). Env slot i uses parameter set i of ``params`` (cycled): one native
    VectorEnv per parameter set, its envs seeded seed + i for the slots i it holds, so slot i's
    numbers are those of a single Track-v0 env seeded seed + i. Observations are scaled by
    OBS_SCALE (track_policy.py), as the exported policy scales them.
    """

    def __init__(self, num_envs: int, seed: int, params: tuple[str, ...], learn_turn: bool = True, action_speed_m_s: float | None = None, **env_kwargs) -> None:
        self.slots = [np.arange(p, num_envs, len(params)) for p in range(min(len(params), num_envs))]
        self.natives = [
            gym.make_vec(
                "omnitwin/Track-v0",
                num_envs=len(slots),
                vectorization_mode="vector_entry_point",
                engine="ideal",
                params=params[p],
                autoreset_mode=AutoresetMode.SAME_STEP,
                **env_kwargs,
            )
            for p, slots in enumerate(self.slots)
        ]
        space = gym.spaces.Box(-OBS_CLIP, OBS_CLIP, (len(OBS_SCALE),), np.float32)
        self.learn_turn = learn_turn  # False: the policy's actions are (along, across), the turn is 0
        actions = self.natives[0].single_action_space if learn_turn else gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
        super().__init__(num_envs, space, actions)
        self.base_seed = seed
        self.actions = np.zeros((num_envs, 3), np.float32)
        self.action_speed_m_s = action_speed_m_s  # the policy's outputs are velocities in this unit (track_policy.to_track_action)
        self.raw_obs = np.zeros((num_envs, len(OBS_SCALE)))  # the last observations, unscaled (their speed limits)
        self.returns = np.zeros(num_envs)
        self.lengths = np.zeros(num_envs, dtype=int)

    def reset(self):
        obs = np.zeros((self.num_envs, len(OBS_SCALE)), np.float32)
        for native, slots in zip(self.natives, self.slots, strict=True):
            obs[slots] = native.reset(seed=[self.base_seed + int(i) for i in slots])[0]
        self.raw_obs = obs.astype(np.float64)
        self._reset_seeds()
        self.returns[:] = 0.0
        self.lengths[:] = 0
        return scale_obs(obs).astype(np.float32)

    def step_async(self, actions: np.ndarray) -> None:
        a = np.asarray(actions, dtype=np.float32).reshape(self.num_envs, -1)
        a = a if self.learn_turn else np.concatenate([a, np.zeros((self.num_envs, 1), np.float32)], axis=1)
        self.actions = to_track_action(a, self.raw_obs, self.action_speed_m_s).astype(np.float32)

    def step_wait(self):
        obs = np.zeros((self.num_envs, len(OBS_SCALE)), np.float32)
        rewards = np.zeros(self.num_envs, np.float32)
        dones = np.zeros(self.num_envs, bool)
        infos: list[dict] = [{} for _ in range(self.num_envs)]
        for native, slots in zip(self.natives, self.slots, strict=True):
            o, r, term, trunc, info = native.step(self.actions[slots])
            for j, i in enumerate(slots):
                self.returns[i] += r[j]
                self.lengths[i] += 1
                if term[j] or trunc[j]:
                    final = scale_obs(info["final_obs"][j]).astype(np.float32)
                    infos[i] = {"terminal_observation": final, "TimeLimit.truncated": bool(trunc[j] and not term[j])}
                    infos[i]["episode"] = {"r": float(self.returns[i]), "l": int(self.lengths[i])}
                    self.returns[i], self.lengths[i] = 0.0, 0
                self.raw_obs[i] = o[j]
                obs[i], rewards[i], dones[i] = scale_obs(o[j]), r[j], bool(term[j] or trunc[j])
        return obs, rewards, dones, infos

    def close(self) -> None:
        for native in self.natives:
            native.close()

    def _native(self, i: int):
        return self.natives[i % len(self.natives)]  # slot i's native VectorEnv

    def get_attr(self, attr_name, indices=None):
        return [getattr(self._native(i), attr_name) for i in self._get_indices(indices)]

    def set_attr(self, attr_name, value, indices=None) -> None:
        for i in self._get_indices(indices):
            setattr(self._native(i), attr_name, value)

    def env_method(self, method_name, *method_args, indices=None, **method_kwargs):
        return [getattr(self._native(i), method_name)(*method_args, **method_kwargs) for i in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False for _ in self._get_indices(indices)]


def export_policy(model: PPO, action_speed_m_s: float | None = None) -> dict[str, np.ndarray]:
    """The PPO MLP's actor as numpy arrays (track_policy.py's layout); a policy of the two
    translation commands gets a turn output of exactly 0 (a zero row, zero bias)."""
    policy = model.policy
    linears = [m for m in policy.mlp_extractor.policy_net if isinstance(m, torch.nn.Linear)]
    acts = [m for m in policy.mlp_extractor.policy_net if not isinstance(m, torch.nn.Linear)]
    assert all(isinstance(a, torch.nn.Tanh) for a in acts), "the export assumes tanh hidden layers"
    out: dict[str, np.ndarray] = {}
    for k, lin in enumerate(linears):
        out[f"w{k}"] = lin.weight.detach().numpy().astype(np.float32)
        out[f"b{k}"] = lin.bias.detach().numpy().astype(np.float32)
    out["w_out"] = policy.action_net.weight.detach().numpy().astype(np.float32)
    out["b_out"] = policy.action_net.bias.detach().numpy().astype(np.float32)
    out["log_std"] = policy.log_std.detach().numpy().astype(np.float32)
    if out["w_out"].shape[0] == 2:
        out["w_out"] = np.vstack([out["w_out"], np.zeros((1, out["w_out"].shape[1]), np.float32)])
        out["b_out"], out["log_std"] = np.append(out["b_out"], np.float32(0.0)), np.append(out["log_std"], np.float32(-np.inf))
    out["obs_scale"], out["obs_clip"] = OBS_SCALE.astype(np.float64), np.array(OBS_CLIP)
    out["obs_names"] = np.array(omnitwin.envs.core.OBS_NAMES)
    if action_speed_m_s is not None:
        out["action_speed_m_s"] = np.array(action_speed_m_s)
    return out


def heldout_curve_point(policy: NumpyPolicy, params: tuple[str, ...]) -> dict:
    """Mean episode return and delivery rate of the deterministic policy on the CURVE_SEEDS tasks
    (delivered: at the curve's end point, track_policy.at_end; the project's path-error delivery
    also counts a box that never moved from its curve's start)."""
    envs = [gym.make("omnitwin/Track-v0", engine="ideal", split="heldout", params=p) for p in params]
    returns, delivered = [], []
    for k, s in enumerate(CURVE_SEEDS):
        metrics, ret = run_episode(envs[k % len(envs)], policy, {"task_seed": s})
        returns.append(ret)
        delivered.append(at_end(metrics["packages"][0]))
    for env in envs:
        env.close()
    return {"heldout_mean_return": float(np.mean(returns)), "heldout_delivery_rate": float(np.mean(delivered))}


class CurveCallback(BaseCallback):
    """Every `every` timesteps: the exported policy on the held-out curve tasks, and training returns."""

    def __init__(self, every: int, params: tuple[str, ...], action_speed_m_s: float | None) -> None:
        super().__init__()
        self.every, self.next, self.points, self.params = every, 0, [], params
        self.action_speed_m_s = action_speed_m_s
        self.start = time.perf_counter()

    def point(self) -> None:
        row = {"timesteps": int(self.num_timesteps), "wall_s": round(time.perf_counter() - self.start, 1)}
        row.update(heldout_curve_point(NumpyPolicy(export_policy(self.model, self.action_speed_m_s)), self.params))
        eps = [e["r"] for e in self.model.ep_info_buffer]
        row["train_mean_return"] = float(np.mean(eps)) if eps else None
        self.points.append(row)
        print(json.dumps(row), flush=True)

    def _on_step(self) -> bool:
        if self.num_timesteps >= self.next:
            self.point()
            self.next += self.every
        return True


def write_curve(points: list[dict], meta: dict, stem: Path) -> None:
    stem.parent.mkdir(parents=True, exist_ok=True)
    stem.with_suffix(".json").write_text(json.dumps({**meta, "points": points}, indent=1))
    import matplotlib  # noqa: PLC0415

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    t = [p["timesteps"] for p in points]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(8, 3), dpi=90)
    ax1.plot(t, [p["heldout_mean_return"] for p in points], "o-", label="held-out tasks (deterministic)")
    ax1.plot(t, [p["train_mean_return"] if p["train_mean_return"] is not None else np.nan for p in points], "s--", label="training episodes")
    ax1.set_xlabel("env steps")
    ax1.set_ylabel("mean episode return")
    ax1.legend(fontsize=7)
    ax2.plot(t, [p["heldout_delivery_rate"] for p in points], "o-")
    ax2.set_xlabel("env steps")
    ax2.set_ylabel(f"delivered at end ({len(CURVE_SEEDS)} held-out)")
    ax2.set_ylim(-0.05, 1.05)
    sets = meta.get("params", [])
    fig.suptitle(f"PPO on Track-v0, ideal engine ({' and '.join(sets)} set{'s' if len(sets) != 1 else ''})", fontsize=9, y=0.99)
    fig.tight_layout()
    fig.savefig(stem.with_suffix(".png"))
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--timesteps", type=int, default=1_600_000, help="total env steps (default 1600000)")
    ap.add_argument("--num-envs", type=int, default=8)
    ap.add_argument("--n-steps", type=int, default=256, help="rollout length per env per update")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--start-offset", type=float, default=4.0, help="training starts moved up to this far [m]")
    ap.add_argument("--params", default="physical", help="parameter sets, cycled over the envs (and the curve's tasks); default physical")
    ap.add_argument("--eval-every", type=int, default=100_000, help="learning-curve period [env steps]")
    ap.add_argument("--out", type=Path, default=Path("examples/policies/track_ppo.npz"))
    ap.add_argument("--curve", type=Path, default=Path("runs/track_ppo_curve"), help="writes CURVE.json and CURVE.png")
    ap.add_argument("--save-zip", action="store_true", help="also save SB3's zip beside OUT")
    ap.add_argument(
        "--action-speed",
        type=float,
        default=1.5,
        help="the network outputs velocities in this unit [m/s], divided by the task's speed limit into Track-v0's action (default 1.5; 0: Track-v0's actions)",
    )
    ap.add_argument("--turn", choices=("zero", "learn"), default="zero", help="zero (default): learn the translation commands, export turn 0; learn: all three")
    args = ap.parse_args(argv)
    if args.timesteps < 1 or args.num_envs < 1 or args.n_steps < 2:
        ap.error("--timesteps, --num-envs must be >= 1 and --n-steps >= 2")
    if not 0 <= args.action_speed < float("inf"):
        ap.error(f"--action-speed: {args.action_speed}; expected a finite speed >= 0 m/s")
    params = tuple(args.params.split(","))
    if not set(params) <= {"paper", "physical"}:
        ap.error(f"--params: valid sets are paper and physical, got {args.params!r}")
    torch.set_num_threads(1)
    action_speed = args.action_speed if args.action_speed > 0 else None
    envs = TrackSB3VecEnv(args.num_envs, args.seed, params, learn_turn=args.turn == "learn", action_speed_m_s=action_speed, start_offset_m=args.start_offset)
    venv = VecNormalize(envs, norm_obs=False, norm_reward=True, gamma=0.99)
    model = PPO(
        "MlpPolicy",
        venv,
        n_steps=args.n_steps,
        batch_size=256,
        n_epochs=10,
        learning_rate=3e-4,
        gamma=0.99,
        gae_lambda=0.95,
        clip_range=0.2,
        ent_coef=0.0,
        policy_kwargs={"net_arch": {"pi": [64, 64], "vf": [64, 64]}, "log_std_init": -1.0},
        seed=args.seed,
        device="cpu",
        verbose=0,
    )
    curve = CurveCallback(args.eval_every, params, action_speed)
    t0 = time.perf_counter()
    model.learn(total_timesteps=args.timesteps, callback=curve)
    train_s = time.perf_counter() - t0
    curve.point()
    arrays = export_policy(model, action_speed)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(args.out, **arrays)
    if args.save_zip:
        model.save(args.out.with_suffix(".zip"))
    meta = {"timesteps": int(model.num_timesteps), "train_wall_s": round(train_s, 1), "seed": args.seed, "num_envs": args.num_envs, "n_steps": args.n_steps}
    meta.update(params=list(params), turn=args.turn, action_speed_m_s=action_speed)
    meta.update(start_offset_m=args.start_offset, curve_seeds=list(CURVE_SEEDS), torch=torch.__version__, policy=str(args.out))
    write_curve(curve.points, meta, args.curve)
    print(json.dumps(meta))
    venv.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
