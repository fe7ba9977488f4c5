"""Evaluate a Track-v0 policy (an .npz of examples/train_track.py; numpy only, no torch) on ensemble members.

    python examples/evaluate_track.py examples/policies/track_ppo.npz --scenario scenarios/paper/fstc_case1.toml \
        --engine mujoco --members 4 --json runs/policy_case1.json
    python examples/evaluate_track.py examples/policies/track_ppo.npz --heldout-seed 0 --engine ideal --members 4 --json OUT

Runs the deterministic policy (the MLP's mean action) through Track-v0 (``scenario=FILE``, or the
generator's held-out task ``--heldout-seed S``) as ensemble members 0..N-1: member m is the task as
``omnitwin check`` runs member m (omnitwin/scenario/members.py: a start perturbation within 2 mm and
1 degree, the member's own sensing-noise stream; member 0 is the file as written), so the members
are those of the FSTC, PID and pose ensembles of the same file. Each episode ends as Track-v0's do
(delivered, off the floor, or the task's duration) and its metrics are the run's metrics.json
(``env.unwrapped.episode_metrics()``). Prints and writes (``--json OUT``), over the members:

* ``delivery_rate``: the project's delivery (final path error <= 0.1 m, metrics' ``delivered``);
* ``at_end_rate``: ended within 0.1 m of the reference's end point (final_error_m; stricter);
* ``rms_error_median_m``: the median of the members' rms error to the reference B(t);
* ``convergence_time_median_s``: over the members that converge (``converged`` counts them);
* ``yaw_error_max_deg``, ``contact_loss_fraction_max`` (twin only; null on the ideal engine).

``--record PATH.rrd`` writes member m's episode as a Rerun recording, PATH.epM.rrd (Track-v0's
naming), with the actions and rewards as series. Bad input exits 2 with one line naming the file or flag.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import gymnasium as gym

import omnitwin.envs  # noqa: F401  (registers omnitwin/Track-v0)
from omnitwin.cli.args import Parser, ensemble_size, int_in_range, output_file
from omnitwin.envs.tasks import HELD_OUT_SEEDS
from omnitwin.scenario.schema import ScenarioError

sys.path.insert(0, str(Path(__file__).resolve().parent))
from track_policy import NumpyPolicy, PolicyError, package_summary, run_episode

# each member's figures kept in the JSON (of its metrics' package entry)
MEMBER_KEYS = (
    "delivered",
    "final_error_m",
    "final_path_error_m",
    "rms_error_m",
    "convergence_time_s",
    "yaw_error_max_deg",
    "contact_loss_fraction",
    "max_slip_m_per_s",
)


class TurnMasked:
    """A policy with its turn command (action 2) set to 0."""

    def __init__(self, policy: NumpyPolicy) -> None:
        self.policy = policy

    def __call__(self, obs):
        a = self.policy(obs)
        a[..., 2] = 0.0
        return a


def evaluate(
    policy: NumpyPolicy,
    engine: str,
    members: int,
    scenario: str | None = None,
    heldout_seed: int | None = None,
    params: str | None = None,
    record: Path | None = None,
    no_turn: bool = False,
) -> dict:
    """The summary (package_summary's keys) and each member's metrics of the policy's episodes.
    no_turn: the policy's turn command zeroed (a diagnostic: the ideal engine has no rotation, so
    that output acts there only through the wheels' allocation, and training barely shaped it)."""
    if no_turn:
        policy = TurnMasked(policy)
    kwargs = {"scenario": scenario} if scenario is not None else {"split": "heldout"}
    env = gym.make("omnitwin/Track-v0", engine=engine, params=params, record=record, **kwargs)
    runs, t0 = [], time.perf_counter()
    try:
        for m in range(members):
            options = {"member": m} if heldout_seed is None else {"member": m, "task_seed": heldout_seed}
            metrics, ret = run_episode(env, policy, options)
            pkg = metrics["packages"][0]
            runs.append({"member": m, "return": ret, "sim_time_s": metrics["sim_time_s"], **{k: pkg.get(k) for k in MEMBER_KEYS}, "_metrics": metrics})
    finally:
        env.close()
    out = {
        "task": scenario if scenario is not None else f"heldout task {heldout_seed}",
        "engine": engine,
        "params": runs[0]["_metrics"]["parameter_set"],
        "no_turn": no_turn,
    }
    out.update(package_summary([r.pop("_metrics") for r in runs]))
    out["wall_s"] = round(time.perf_counter() - t0, 1)
    out["member_runs"] = runs
    return out


def main(argv: list[str] | None = None) -> int:
    ap = Parser(prog="evaluate_track", description=__doc__.split("\n\n")[0])
    ap.add_argument("policy", type=Path, help="a policy .npz (examples/train_track.py)")
    task = ap.add_mutually_exclusive_group(required=True)
    task.add_argument("--scenario", type=Path, help="a scenario file with one tracked package")
    seeds = ", ".join(map(str, HELD_OUT_SEEDS))
    task.add_argument("--heldout-seed", type=int_in_range("--heldout-seed", 0, 2**31 - 2), help=f"a held-out generator task (the report's: {seeds})")
    ap.add_argument("--engine", choices=("ideal", "mujoco"), default="ideal")
    ap.add_argument("--members", type=ensemble_size("--members"), default=1)
    ap.add_argument("--params", choices=("paper", "physical"), default=None, help="parameter set (default: the task's own)")
    ap.add_argument("--json", type=output_file("--json"), default=None, help="write the summary and each member's figures here")
    ap.add_argument("--no-turn", action="store_true", help="zero the policy's turn command (diagnostic)")
    ap.add_argument("--record", type=output_file("--record"), default=None, help="a .rrd path: each member's episode as NAME.epM.rrd")
    args = ap.parse_args(argv)
    try:
        policy = NumpyPolicy.load(args.policy)
    except (OSError, ValueError, KeyError) as exc:
        ap.error(f"{args.policy}: (file): not a Track-v0 policy .npz: {exc}")
    if args.scenario is not None and not args.scenario.is_file():
        ap.error(f"{args.scenario}: (file): no such file")
    if args.record is not None and args.record.suffix != ".rrd":
        ap.error(f"--record: must end in .rrd, got {args.record}")
    try:
        result = evaluate(
            policy, args.engine, args.members, None if args.scenario is None else str(args.scenario), args.heldout_seed, args.params, args.record, args.no_turn
        )
    except ScenarioError as exc:
        ap.error(str(exc))
    except PolicyError as exc:
        ap.error(f"{args.policy}: (policy): {exc}")
    except ValueError as exc:  # Track-v0's own checks: e.g. not one tracked package (its message names the file)
        ap.error(str(exc) if str(exc).startswith(str(args.scenario)) else f"{args.scenario}: (scenario): {exc}")
    except OSError as exc:  # the recording's files
        ap.error(f"--record: cannot write {exc.filename or args.record}: {exc.strerror or exc}")
    summary = {k: v for k, v in result.items() if k != "member_runs"}
    print(json.dumps(summary, indent=1))
    if args.json is not None:
        try:
            args.json.write_text(json.dumps({"policy": str(args.policy), **result}, indent=1, default=float))
        except OSError as exc:
            ap.error(f"--json: cannot write {args.json}: {exc.strerror or exc} (the summary above is the evaluation's)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
