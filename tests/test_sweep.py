"""`omnitwin sweep` and the executor: sweep-file validation, overrides, a failing run, resume after
SIGKILL, and a real two-node Ray cluster. Ideal engine, 1-2 s runs."""

import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest
import ray
from ray.cluster_utils import Cluster

from omnitwin.analysis.reliability import dead_wheel_case, dropout_case, latency_case
from omnitwin.analysis.sweep import run_sweep
from omnitwin.analysis.sweep_file import load_sweep
from omnitwin.analysis.sweep_summary import quantile_ci, wilson
from omnitwin.cli.main import main
from omnitwin.scenario.limits import run_log_bytes
from omnitwin.scenario.load import ScenarioError, load_scenario
from omnitwin.scenario.overrides import load_with_overrides
from omnitwin.sim.batch import BATCH_LOG_BUDGET_BYTES
from omnitwin.sim.executor import RunSpec, execute_spec
from omnitwin.sim.many import SpecBatch, plan_spec_batches, run_many

from .conftest import ROOT

NOISE = ROOT / "scenarios" / "paper" / "two_packages_noise.toml"
HEADER = f'[sweep]\nscenarios = ["{NOISE}"]\n'  # engines: ideal by default


@pytest.fixture(autouse=True)
def _workers_import_omnitwin(monkeypatch):
    # Ray workers inherit the environment of the process that starts Ray: let them import
    # omnitwin and tests from this work tree whether or not it is installed.
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")])))
    monkeypatch.setenv("RAY_USAGE_STATS_ENABLED", "0")


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "s.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    ("body", "key", "reason"),
    [
        ("bogus = 1\n", "sweep.bogus", "unknown key"),
        ('engines = ["ideal", "warp"]\n', "sweep.engines[1]", "unknown engine 'warp'"),
        ('parameter_sets = ["heavy"]\n', "sweep.parameter_sets[0]", "unknown parameter set"),
        ("seeds = [0, -1]\n", "sweep.seeds[1]", "expected an integer"),
        ("seeds = { first = 0 }\n", "sweep.seeds.count", "required key is missing"),
        ("members = 0\n", "sweep.members", ">= 1"),
        ("duration_s = -1.0\n", "sweep.duration_s", "must be > 0"),
        ('[sweep.vary]\n"sensing.noise_sd_m" = [0.1]\n', 'sweep.vary."sensing.noise_sd_m"', "sensing.noise_sd_m: unknown key; valid keys: "),
        ('[sweep.vary]\n"packages.*.mass_kg" = [2.0, -5.0]\n', 'sweep.vary."packages.*.mass_kg"', "-5.0 in"),
        ('[sweep.vary]\n"packages.7.mass_kg" = [2.0]\n', 'sweep.vary."packages.7.mass_kg"', "a list of 2"),
        ('[sweep.vary]\n"seed" = [1, 2]\n', 'sweep.vary."seed"', "use sweep.seeds"),
        ('[sweep.vary]\n"sensing.noise_std_m" = 0.1\n', 'sweep.vary."sensing.noise_std_m"', "non-empty list"),
        ('[sweep.vary]\n"controller" = ["pose", "lqr"]\n', 'sweep.vary."controller"', "'lqr' in"),
    ],
)
def test_bad_sweep_file_is_one_line_exit_2(tmp_path, capsys, body, key, reason):
    header, _, rest = (HEADER + body).partition("[sweep.vary]")
    path = _write(tmp_path, header + ("[sweep.vary]" + rest if rest else ""))
    assert main(["sweep", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"omnitwin: error: {path}: {key}: ") and reason in err, err
    assert not (tmp_path / "out").exists()  # nothing is created for bad input


@pytest.mark.parametrize(
    ("text", "key"),
    [
        ("[sweep\n", "(file)"),
        ('[sweep]\nscenarios = ["no/such/*.toml"]\n', "sweep.scenarios[0]"),
        ('[sweep]\nscenarios = ["no_such.toml"]\n', "sweep.scenarios[0]"),
        ("[other]\n", "other"),
    ],
)
def test_bad_sweep_file_structure(tmp_path, text, key):
    with pytest.raises(ScenarioError) as info:
        load_sweep(_write(tmp_path, text))
    assert info.value.key == key


def test_overrides_map_dotted_keys_before_validation():
    s = load_with_overrides(NOISE, {"sensing.noise_std_m": 0.05, "packages.*.mass_kg": 5.0, "packages.1.fica": False, "duration_s": 1.0})
    assert s.sensing.noise_std_m == 0.05 and [p.body.mass_kg for p in s.packages] == [5.0, 5.0]
    assert [p.fica for p in s.packages] == [True, False] and s.duration_s == 1.0
    assert load_with_overrides(NOISE, {"limits.max_voltage_v": 12.0}).limits.max_voltage_v == 12.0  # a table the file leaves out


def test_the_controller_key_switches_every_tracked_package():
    pose = load_with_overrides(NOISE, {"controller": "pose", "duration_s": 1.0})
    assert {p.controller for p in pose.packages} == {"pose"}
    outcome = execute_spec(RunSpec(str(NOISE), "ideal", overrides={"controller": "pose", "duration_s": 0.5}))
    assert outcome.status == "ok" and {p["controller"] for p in outcome.metrics["packages"]} == {"pose"}


def test_sweep_controller_flag_is_given_once(tmp_path, capsys):
    path = _write(tmp_path, HEADER + '[sweep.vary]\n"controller" = ["fstc", "pose"]\n')
    assert main(["sweep", str(path), "--out", str(tmp_path / "out"), "--controller", "pose"]) == 2
    assert "give the controller once" in capsys.readouterr().err


def test_expansion_is_the_full_factorial(tmp_path):
    text = HEADER + 'engines = ["ideal", "mujoco"]\nseeds = {first = 3, count = 2}\n'
    text += '[sweep.vary]\n"sensing.noise_std_m" = [0.0, 0.1, 0.2]\n"packages.*.mass_kg" = [2.0, 5.0]\n'
    specs = load_sweep(_write(tmp_path, text)).specs()
    assert len(specs) == 2 * 2 * 3 * 2 and len({s.run_id for s in specs}) == len(specs)
    assert {s.seed for s in specs} == {3, 4} and {s.engine for s in specs} == {"ideal", "mujoco"}


def test_intervals():
    assert wilson(0, 100)[0] == pytest.approx(0.0, abs=1e-12) and wilson(0, 100)[1] == pytest.approx(0.037, abs=1e-3)  # the rule of three, a little wider
    assert wilson(50, 100) == pytest.approx((0.404, 0.596), abs=1e-3)
    est, lo, hi = quantile_ci(list(range(1, 101)), 0.5)
    assert est == 50 and lo == 40 and hi == 61  # ranks 40 and 61: the binomial(100, 0.5) 2.5 % and 97.5 % points + 1
    assert quantile_ci([1.0, math.inf, math.inf], 0.9)[0] == math.inf


FAIL_MARKER = "OMNITWIN_TEST_FLAKY_MARKER"


def flaky_task(spec: RunSpec):
    """seed 1 raises, seed 2 kills its worker, seed 3 fails once only; the others run. The killer
    waits 1 s first: seed 3, beside it, has failed by then (else its failure could be lost with the
    broken pool, and its retry would count as its first attempt: a race the loaded machine lost)."""
    if spec.seed == 1:
        raise RuntimeError("boom")
    if spec.seed == 2:
        time.sleep(1.0)
        os._exit(3)
    marker = Path(os.environ[FAIL_MARKER])
    if spec.seed == 3 and not marker.exists():
        marker.touch()
        raise RuntimeError("first attempt only")
    return execute_spec(spec)


@pytest.mark.slow
def test_failing_runs_become_failed_rows_after_one_retry(tmp_path, monkeypatch):
    monkeypatch.setenv(FAIL_MARKER, str(tmp_path / "flaky-marker"))
    sweep = load_sweep(_write(tmp_path, HEADER + "seeds = [0, 1, 2, 3, 4]\nduration_s = 1.0\n"))
    out = tmp_path / "out"
    out.mkdir()
    report = run_sweep(sweep, out, workers=2, task=flaky_task)
    rows = {r["seed"]: r for r in pq.read_table(out / "results.parquet").to_pylist()}
    assert report.failed == 2 and sorted(rows) == [0, 1, 2, 3, 4]
    assert rows[1]["status"] == "failed" and rows[1]["error"] == "RuntimeError: boom" and rows[1]["attempts"] == 2
    assert rows[2]["status"] == "failed" and rows[2]["attempts"] == 2 and "Worker" in rows[2]["error"]
    assert rows[3]["status"] == "ok" and rows[3]["attempts"] == 2
    assert rows[0]["status"] == rows[4]["status"] == "ok" and rows[0]["attempts"] == 1
    assert rows[0]["P1.final_path_error_m"] > 0 and rows[0]["collisions"] == 0
    assert "5 runs: 3 ok, 0 diverged, 2 failed." in (out / "summary.md").read_text()


@pytest.mark.slow
@pytest.mark.parametrize("backend", ["process", "ray"])
def test_a_run_that_kills_its_worker_gets_one_retry_on_every_backend(backend, tmp_path, monkeypatch):
    """A dead worker breaks a ProcessPoolExecutor for every run in it: only the killer may fail."""
    monkeypatch.setenv(FAIL_MARKER, str(tmp_path / "flaky-marker"))
    specs = [RunSpec(str(NOISE), "ideal", seed=k, overrides={"duration_s": 0.5}) for k in range(6)]
    outcomes = {o.spec.seed: o for o in run_many(specs, backend, workers=2, batch=False, task=flaky_task)}
    assert outcomes[2].status == "failed" and outcomes[2].attempts == 2  # killed its worker twice
    assert outcomes[1].status == "failed" and outcomes[1].attempts == 2 and outcomes[1].error == "RuntimeError: boom"
    assert outcomes[3].status == "ok" and outcomes[3].attempts == 2
    for k in (0, 4, 5):  # beside the killer, or after it: they finish, with no attempt spent
        assert outcomes[k].status == "ok" and outcomes[k].attempts == 1


@pytest.mark.slow
def test_batched_sweep_rows_equal_runs_made_one_at_a_time(tmp_path):
    text = HEADER + 'seeds = [0, 1, 2]\nmembers = 2\nduration_s = 1.0\n[sweep.vary]\n"sensing.noise_std_m" = [0.0, 0.1]\n"packages.0.mass_kg" = [2.0, 5.0]\n'
    sweep = load_sweep(_write(tmp_path, text))
    tables = {}
    for batch in (True, False):
        out = tmp_path / f"out_{batch}"
        out.mkdir()
        run_sweep(sweep, out, workers=2, batch=batch)
        tables[batch] = pq.read_table(out / "results.parquet").to_pylist()
    timing = ("wall_time_s", "run_wall_time_s", "real_time_factor", "node", "host")
    batched, alone = ([{k: v for k, v in r.items() if k not in timing} for r in tables[b]] for b in (True, False))
    assert len(batched) == 24 and batched == alone and all(r["status"] == "ok" for r in batched)


def test_a_spec_batch_steps_its_runs_together_and_each_gets_its_own_row(monkeypatch):
    import omnitwin.sim.many as spec_batch  # noqa: PLC0415  (to count the batch's calls)

    calls = []
    real = spec_batch.run_batch
    monkeypatch.setattr(spec_batch, "run_batch", lambda scenarios, engine: calls.append(len(scenarios)) or real(scenarios, engine))
    noise = {"duration_s": 1.0, "sensing.noise_std_m": 0.1}
    specs = [RunSpec(str(NOISE), "ideal", seed=k, member=m, overrides=noise) for k in (0, 1) for m in (0, 2)]
    specs.append(RunSpec(str(NOISE), "ideal", overrides={**noise, "controller": "pose"}))  # not batchable: alone
    specs.append(RunSpec(str(NOISE), "ideal", overrides={**noise, "duration_s": 0.5}))  # another batch key
    outcome = spec_batch.execute_batch(spec_batch.SpecBatch(tuple(specs)))
    assert sorted(calls) == [1, 4]  # the four 1 s runs as one batch, the 0.5 s run in its own
    timing = ("wall_time_s", "real_time_factor")
    for spec, got in zip(specs, spec_batch.unpack(outcome), strict=True):
        alone = execute_spec(spec)
        assert got.spec == spec and got.status == alone.status == "ok"
        assert {k: v for k, v in got.metrics.items() if k not in timing} == {k: v for k, v in alone.metrics.items() if k not in timing}


def test_sweep_plan_keeps_pose_runs_alone_and_batches_within_the_log_budget():
    specs = [RunSpec(str(NOISE), "ideal", seed=k) for k in range(40)] + [RunSpec(str(NOISE), "ideal", overrides={"controller": "pose"})]
    units = plan_spec_batches(specs, workers=2)
    assert [len(u.specs) if isinstance(u, SpecBatch) else 1 for u in units] == [20, 20, 1]  # ceil(40 / 2) each (<= MAX_BATCH_RUNS); the pose run alone
    hour = [RunSpec(str(NOISE), "ideal", seed=k, overrides={"duration_s": 36_000.0}) for k in range(16)]
    per_run = run_log_bytes(load_scenario(NOISE).with_overrides(duration_s=36_000.0))  # 3.6e6 steps x 2 packages
    sizes = [len(u.specs) for u in plan_spec_batches(hour, workers=1)]
    assert sum(sizes) == 16 and max(sizes) * per_run <= BATCH_LOG_BUDGET_BYTES < 16 * per_run


@pytest.mark.slow
def test_reliability_cases_batched_equal_each_run_alone():
    two = str(ROOT / "scenarios" / "paper" / "two_packages.toml")
    cases = [dead_wheel_case(1), latency_case(0.04), dropout_case(0.1), {}]
    specs = [RunSpec(two, "ideal", "physical", overrides={**c, "duration_s": 2.0}) for c in cases]
    batched = run_many(specs, "ray", workers=1)
    timing = ("wall_time_s", "real_time_factor")
    assert [o.spec for o in batched] == specs
    for spec, outcome in zip(specs, batched, strict=True):
        alone = execute_spec(spec)
        assert outcome.status == alone.status == "ok"
        assert {k: v for k, v in outcome.metrics.items() if k not in timing} == {k: v for k, v in alone.metrics.items() if k not in timing}


def _descendants(pid: int) -> list[int]:
    """Every living process below pid (from /proc): the sweep's Ray processes, which we started."""
    children: dict[int, list[int]] = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                ppid = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children.setdefault(ppid, []).append(int(entry.name))
    out, todo = [], [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            out.append(child)
            todo.append(child)
    return out


def _kill(pids: list[int]) -> None:
    for pid in pids:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


@pytest.mark.slow
def test_sigkill_then_resume_loses_no_finished_run_and_repeats_none(tmp_path):
    # 40 ideal runs on 2 workers go as batches of 16, 16 and 8 (omnitwin/sim/spec_batch.py)
    path = _write(tmp_path, HEADER + "seeds = { first = 0, count = 40 }\nduration_s = 2.0\n")
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "omnitwin.cli.main", "sweep", str(path), "--out", str(out), "--workers", "2"]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 150
        while len(list((out / "parts").glob("*.parquet"))) < 3 and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.1)
        below = _descendants(proc.pid)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    finally:
        _kill(_descendants(proc.pid) if proc.poll() is None else [])
    _kill(below)  # the killed sweep's Ray processes (by pid)
    before = {p.name: p.stat().st_mtime_ns for p in (out / "parts").glob("*.parquet")}
    assert 3 <= len(before) < 40, "the kill came too late to test resuming"
    assert not (out / "results.parquet").exists()
    resumed = subprocess.run([*cmd, "--resume"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    assert f"({len(before)} done before, {40 - len(before)} run now" in resumed.stdout
    after = {p.name: p.stat().st_mtime_ns for p in (out / "parts").glob("*.parquet")}
    assert {k: after[k] for k in before} == before  # no finished run repeated
    rows = pq.read_table(out / "results.parquet").to_pylist()
    assert sorted(r["seed"] for r in rows) == list(range(40)) and all(r["status"] == "ok" for r in rows)
    again = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert again.returncode == 2 and "--resume" in again.stderr  # a folder with rows needs --resume


@pytest.fixture
def two_node_cluster(monkeypatch):
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")])))
    cluster = Cluster(initialize_head=True, head_node_args={"num_cpus": 1, "include_dashboard": False})
    try:
        cluster.add_node(num_cpus=1)
        cluster.wait_for_nodes()
        yield cluster
    finally:
        if ray.is_initialized():
            ray.shutdown()
        cluster.shutdown()


@pytest.mark.slow
def test_sweep_on_a_two_node_cluster(tmp_path, two_node_cluster, capsys):
    path = _write(tmp_path, HEADER + "seeds = { first = 0, count = 8 }\nduration_s = 1.0\n")
    assert main(["sweep", str(path), "--out", str(tmp_path / "out"), "--address", two_node_cluster.address]) == 0, capsys.readouterr().err
    rows = pq.read_table(tmp_path / "out" / "results.parquet").to_pylist()
    nodes = {n["NodeID"] for n in ray.nodes()} if ray.is_initialized() else set()
    assert len(rows) == 8 and all(r["status"] == "ok" for r in rows)
    assert len({r["node"] for r in rows}) == 2  # both nodes ran runs
    assert not nodes  # the sweep shut down its own connection
