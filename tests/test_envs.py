"""The Gymnasium and PettingZoo environments (omnitwin/envs): the libraries' own checkers on both
engines, determinism, the native VectorEnv against N single envs, tasks, episode ends, options."""

import json

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test

from omnitwin.cli.main import main
from omnitwin.envs import TRACK_ID, conveyor_parallel_env
from omnitwin.envs.core import COLLISION_PENALTY, OFF_FLOOR_PENALTY, to_frame
from omnitwin.envs.tasks import HELD_OUT_SEEDS, build_task, generated_task
from omnitwin.envs.track import TrackEnv
from omnitwin.envs.vector import TrackVectorEnv
from omnitwin.scenario.members import member_scenario
from omnitwin.scenario.schema import ScenarioError

from .conftest import ROOT
from .test_recording import read, series, verify

CASE1 = ROOT / "scenarios" / "paper" / "fstc_case1.toml"
TWO = ROOT / "scenarios" / "paper" / "two_packages.toml"
SHORT = 0.2  # 20 control steps: episodes end (truncated) within a test


def _rollout(env: gym.Env, seed: int, actions: np.ndarray) -> list[np.ndarray]:
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, *_ = env.step(a)
        out.append(obs)
    return out


def test_check_env_ideal():
    check_env(gym.make(TRACK_ID, engine="ideal", duration_s=SHORT).unwrapped)


@pytest.mark.slow
def test_check_env_twin():
    check_env(gym.make(TRACK_ID, engine="mujoco", duration_s=SHORT).unwrapped)


def test_make_and_make_vec_by_id():
    env = gym.make(TRACK_ID, engine="ideal", duration_s=SHORT)
    assert isinstance(env.unwrapped, TrackEnv)
    venv = gym.make_vec(TRACK_ID, num_envs=2, vectorization_mode="vector_entry_point", engine="ideal", duration_s=SHORT)
    assert isinstance(venv, TrackVectorEnv) and venv.metadata["autoreset_mode"] == gym.vector.AutoresetMode.NEXT_STEP
    env.close()
    venv.close()


def test_same_seed_and_actions_give_the_same_observations():
    actions = np.random.default_rng(3).uniform(-1, 1, (15, 3)).astype(np.float32)
    a = _rollout(TrackEnv(engine="ideal"), 7, actions)
    b = _rollout(TrackEnv(engine="ideal"), 7, actions)
    c = _rollout(TrackEnv(engine="ideal"), 8, actions)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not np.array_equal(a[0], c[0])  # another seed: another task


def _same_info(x, y) -> bool:
    """Batched infos equal key for key, dtype for dtype, value for value (final_obs: per env)."""
    if isinstance(x, dict):
        return isinstance(y, dict) and x.keys() == y.keys() and all(_same_info(x[k], y[k]) for k in x)
    x, y = np.asarray(x), np.asarray(y)
    if x.dtype == object:
        pairs = zip(x, y, strict=True)
        return x.shape == y.shape and all((u is None and v is None) or (u is not None and v is not None and np.array_equal(u, v)) for u, v in pairs)
    return x.dtype == y.dtype and np.array_equal(x, y)


def _vector_equals_sync(
    engine: str, n: int, steps: int, threads: int | None = None, mode=gym.vector.AutoresetMode.NEXT_STEP, vectorization: str = "sync", **kwargs
) -> int:
    """Step the native VectorEnv and Gymnasium's SyncVectorEnv (or AsyncVectorEnv: vectorization
    "async", one process per env) of n single envs side by side, in autoreset mode `mode`; the
    number of episodes that ended (so autoreset was exercised)."""
    native = gym.make_vec(TRACK_ID, num_envs=n, vectorization_mode="vector_entry_point", engine=engine, threads=threads, autoreset_mode=mode, **kwargs)
    sync = gym.make_vec(TRACK_ID, num_envs=n, vectorization_mode=vectorization, vector_kwargs={"autoreset_mode": mode}, engine=engine, **kwargs)
    try:
        assert native.metadata["autoreset_mode"] == sync.metadata["autoreset_mode"] == mode
        rng = np.random.default_rng(0)
        a, b = native.reset(seed=11), sync.reset(seed=11)
        assert np.array_equal(a[0], b[0])
        ended = 0
        for _ in range(steps):
            act = rng.uniform(-1, 1, (n, 3)).astype(np.float32)
            a, b = native.step(act), sync.step(act)
            for x, y in zip(a[:4], b[:4], strict=True):
                assert np.array_equal(x, y)
            assert _same_info(a[4], b[4]), (a[4], b[4])
            ended += int(np.sum(a[2] | a[3]))
    finally:  # an async env's workers end even when a check fails
        native.close()
        sync.close(**({"terminate": True} if vectorization == "async" else {}))
    return ended


def test_one_vector_step_equals_n_single_steps_across_autoresets():
    assert _vector_equals_sync("ideal", 3, 50, duration_s=SHORT) >= 3


def test_same_step_autoreset_equals_sync_vector_env():
    # SAME_STEP: the step that ends an episode returns the next one's first observation, the last
    # one in infos["final_obs"]; generated tasks of different lengths end at different steps
    assert _vector_equals_sync("ideal", 3, 50, mode=gym.vector.AutoresetMode.SAME_STEP, duration_s=SHORT) >= 3
    with pytest.raises(ValueError, match="autoreset_mode"):
        TrackVectorEnv(num_envs=2, autoreset_mode="Disabled")


@pytest.mark.slow
@pytest.mark.parametrize("mode", [gym.vector.AutoresetMode.NEXT_STEP, gym.vector.AutoresetMode.SAME_STEP])
def test_twin_vector_in_two_threads_equals_n_single_steps(mode):
    assert _vector_equals_sync("mujoco", 2, 25, duration_s=SHORT, threads=2, mode=mode) >= 2


@pytest.mark.slow
def test_twin_envs_in_two_processes_equal_the_native_vector_env():
    """Gymnasium's AsyncVectorEnv over single twin envs (bench's processes row: how the twin's envs
    use two cores) runs exactly the native VectorEnv's episodes."""
    assert _vector_equals_sync("mujoco", 2, 25, duration_s=SHORT, vectorization="async") >= 2


def test_vector_env_records_each_env_apart(tmp_path):
    venv = TrackVectorEnv(num_envs=2, engine="ideal", duration_s=0.05, record=tmp_path / "v.rrd")
    venv.reset(seed=0)
    for _ in range(7):  # 6 steps end the first episodes; the 7th resets them
        venv.step(np.zeros((2, 3), np.float32))
    venv.close()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["v.env0.ep0.rrd", "v.env0.ep1.rrd", "v.env1.ep0.rrd", "v.env1.ep1.rrd"]


def test_generated_tasks_stay_on_the_floor_and_splits_are_disjoint():
    train = [generated_task(s, "train") for s in range(60)]
    for d in train:  # the loader rejects a curve or a start off the floor
        build_task(d, ROOT / "x.toml", None, None)
    held = [generated_task(s, "heldout") for s in HELD_OUT_SEEDS]
    train_curves = {str(d["packages"][0]["trajectory"]) for d in train}
    assert not train_curves & {str(d["packages"][0]["trajectory"]) for d in held}
    assert generated_task(5, "train") == generated_task(5, "train")


def _tracking_action(obs: np.ndarray) -> np.ndarray:
    """Feed-forward plus proportional, in Track-v0's reference frame (obs and action units)."""
    speed_limit = obs[13]
    return np.clip(np.array([obs[3] + 2.0 * obs[0], obs[4] + 2.0 * obs[1], 0.0]) / speed_limit, -1, 1)


def test_a_tracking_controller_is_delivered_and_terminates():
    env = TrackEnv(engine="ideal", scenario=CASE1, duration_s=23.0)  # 3 s beyond the curve's 20 s to stop in
    obs, _ = env.reset(seed=0)
    for _ in range(2400):
        obs, _, terminated, truncated, info = env.step(_tracking_action(obs))
        if terminated or truncated:
            break
    assert terminated and not truncated and info["delivered"] and not info["off_floor"]
    assert env.tracker is not None and env.tracker.times()[0] >= 20.0 - 1e-9  # not before the curve's end
    end_state = np.hypot(*(env.tracker.curves.end[0] - env.tracker.true_poses()[0, 0, :2]))
    metrics = env.episode_metrics()["packages"][0]
    assert metrics["delivered"] is True  # the project's definition agrees
    assert metrics["final_error_m"] == pytest.approx(end_state, abs=1e-12)  # on the state the episode ended in, not the step before


def test_leaving_the_floor_terminates_with_the_penalty():
    env = TrackEnv(engine="ideal")
    env.reset(seed=1)
    for _ in range(1000):
        _, reward, terminated, truncated, info = env.step(np.array([1.0, 0.0, 0.0], np.float32))
        if terminated or truncated:
            break
    assert terminated and info["off_floor"] and not info["delivered"] and reward < -OFF_FLOOR_PENALTY


def test_noise_and_latency_are_scenario_keys():
    clean = _rollout(TrackEnv(engine="ideal"), 4, np.zeros((5, 3), np.float32))
    noisy = _rollout(TrackEnv(engine="ideal", scenario_keys={"sensing": {"noise_std_m": 0.01, "latency_s": 0.02}}), 4, np.zeros((5, 3), np.float32))
    assert not np.array_equal(clean[-1][:2], noisy[-1][:2])
    assert np.array_equal(clean[-1][3:7], noisy[-1][3:7])  # the reference does not see the camera


def test_member_option_runs_the_checks_member_and_start_offset_moves_the_start():
    env = TrackEnv(engine="ideal", scenario=CASE1, duration_s=SHORT)
    starts = []
    for m in (0, 1, 2):
        env.reset(seed=0, options={"member": m})
        assert env.tracker is not None
        starts.append(env.tracker.scenarios[0].packages[0].body.start_xyyaw)
        assert env.tracker.scenarios[0] == member_scenario(env.tasks.fixed, m)  # the member of `omnitwin check`
    assert starts[0] == (0.0, 4.0, 0.0) and len(set(starts)) == 3
    with pytest.raises(ValueError, match="member"):
        env.reset(seed=0, options={"member": -1})
    moved = TrackEnv(engine="ideal", split="heldout", start_offset_m=3.0)
    plain = TrackEnv(engine="ideal", split="heldout")
    d = []
    for seed in range(8):
        moved.reset(seed=seed, options={"task_seed": 0})
        plain.reset(seed=seed, options={"task_seed": 0})
        assert moved.tracker is not None and plain.tracker is not None
        a, b = (np.array(e.tracker.scenarios[0].packages[0].body.start_xyyaw) for e in (moved, plain))
        assert a[2] == b[2] and 0.0 <= a[0] <= 10.0 and 0.0 <= a[1] <= 10.0
        d.append(np.hypot(*(a[:2] - b[:2])))
    assert max(d) <= 3.0 and min(d) < max(d) and max(d) > 0.5
    with pytest.raises(ValueError, match="start_offset_m"):
        TrackEnv(engine="ideal", start_offset_m=-1.0)


def test_bad_input_is_refused_with_one_line():
    with pytest.raises(ScenarioError, match=r"sensing\.noise_std_m"):
        TrackEnv(engine="ideal", scenario=CASE1, scenario_keys={"sensing": {"noise_std_m": -1.0}})
    with pytest.raises(ValueError, match="one package"):
        TrackEnv(engine="ideal", scenario=TWO)
    with pytest.raises(ValueError, match="unknown engine"):
        TrackEnv(engine="bullet")


def test_arguments_options_and_record_paths_are_checked_when_given(tmp_path):
    """They were coerced (member 1.7 ran member 1, an unknown option was ignored), failed only at
    reset() with a raw error, or wrote beside an existing folder (record=FOLDER wrote FOLDER.ep0)."""
    (tmp_path / "folder").mkdir()
    (tmp_path / "file").write_text("")
    for record, says in (
        (tmp_path / "folder", "is a folder"),
        (tmp_path / "t.txt", "must end in .rrd"),
        (tmp_path / "file" / "x.rrd", "is a file, not a folder"),
    ):
        for make in (lambda r: TrackEnv(engine="ideal", record=r), lambda r: TrackVectorEnv(num_envs=2, engine="ideal", record=r)):
            with pytest.raises(ValueError, match=f"record: .*{says}"):
                make(record)
        with pytest.raises(ValueError, match="record: "):
            conveyor_parallel_env(scenario=TWO, engine="ideal", record=record)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file", "folder"]
    with pytest.raises(ValueError, match="start_offset_m"):
        TrackEnv(engine="ideal", start_offset_m=float("inf"))
    env = TrackEnv(engine="ideal", scenario=CASE1)
    for options, says in (
        ([1], "must be a dict"),
        ({"membr": 3}, "unknown membr"),
        ({"member": 1.7}, "member must be an integer"),
        ({"member": True}, "member"),
        ({"member": -1}, "member"),
        ({"task_seed": "2"}, "task_seed"),
    ):
        with pytest.raises(ValueError, match=says):
            env.reset(seed=0, options=options)
    with pytest.raises(RuntimeError, match="call reset"):  # no closed episode is left behind (it was an IndexError)
        env.episode_metrics()
    vec = TrackVectorEnv(num_envs=2, engine="ideal", scenario=CASE1)
    with pytest.raises(ValueError, match="seed must be an int, a list of 2 ints"):
        vec.reset(seed="x")
    with pytest.raises(ValueError, match="neighbours must be an integer >= 0"):
        conveyor_parallel_env(scenario=TWO, engine="ideal", neighbours=1.5)
    par = conveyor_parallel_env(scenario=TWO, engine="ideal", duration_s=SHORT)
    par.reset(seed=0)
    with pytest.raises(ValueError, match="unknown agents ghost"):
        par.step({"ghost": np.zeros(3)})


def test_an_env_that_sits_a_step_out_ignores_its_action_even_nan():
    """NEXT_STEP: the step after an episode's end ignores that env's action (Gymnasium), so it is not refused."""
    vec = TrackVectorEnv(num_envs=2, engine="ideal", scenario=CASE1, duration_s=0.05)
    vec.reset(seed=0)
    for _ in range(5):
        _, _, _, truncated, _ = vec.step(np.zeros((2, 3)))
    assert truncated.all()
    _, rewards, _, _, _ = vec.step(np.full((2, 3), np.nan))  # both sit out and restart
    assert np.array_equal(rewards, [0.0, 0.0])
    with pytest.raises(ValueError, match="actions holds NaN"):
        vec.step(np.full((2, 3), np.nan))


def test_the_parallel_env_continues_its_seed_stream_without_a_seed():
    """reset() without a seed went back to the file's seed: every unseeded episode had the same noise."""
    noisy = ROOT / "scenarios/paper/two_packages_noise.toml"

    def first_obs(env, seed=None):
        return env.reset(seed=seed)[0]["P1"]

    a, b = conveyor_parallel_env(scenario=noisy, engine="ideal", duration_s=SHORT), conveyor_parallel_env(scenario=noisy, engine="ideal", duration_s=SHORT)
    plain = first_obs(a)  # the file as written
    assert np.array_equal(plain, first_obs(b))
    later = [first_obs(a) for _ in range(2)]
    assert not np.array_equal(later[0], plain) and not np.array_equal(later[0], later[1])
    assert np.array_equal(later[0], first_obs(b))  # the stream is deterministic
    seeded = first_obs(a, 5), first_obs(a)
    assert np.array_equal(seeded[0], first_obs(b, 5)) and np.array_equal(seeded[1], first_obs(b)) and not np.array_equal(seeded[0], seeded[1])


def test_an_episode_is_truncated_at_its_duration_not_a_step_after():
    """0.5 s was 51 steps: the 51st left the box where it was (the run had ended) and still cost its action."""
    env = TrackEnv(engine="ideal", scenario=CASE1, duration_s=0.5)
    env.reset(seed=0)
    flags = [env.step(np.ones(3, np.float32))[3] for _ in range(50)]
    assert flags == [False] * 49 + [True]
    metrics = env.episode_metrics()
    assert metrics["aborted"] is None and metrics["sim_time_s"] == pytest.approx(0.5)


def test_a_bad_action_is_refused_not_reshaped_and_nan_is_no_reward():
    """A NaN action gave a NaN reward and a false "off the floor"; (3, 1) or (9,) actions were reshaped."""
    env = TrackEnv(engine="ideal", scenario=CASE1)
    env.reset(seed=1)
    bad = (([np.nan, 0.0, 0.0], "holds NaN"), (np.zeros((1, 3)), r"shape \(1, 3\)"), (np.zeros((3, 1)), "shape"), (["a", "b", "c"], "not real numbers"))
    for action, says in bad:
        with pytest.raises(ValueError, match=says):
            env.step(action)
    _, reward, terminated, _, info = env.step(np.array([np.inf, 0.0, 0.0]))  # beyond [-1, 1]: clipped
    assert np.isfinite(reward) and not terminated and not info["off_floor"]
    vec = TrackVectorEnv(num_envs=3, engine="ideal", scenario=CASE1)
    vec.reset(seed=0)
    for actions in (np.zeros(9), np.zeros((1, 9)), np.zeros((9, 1)), np.full((3, 3), np.nan)):
        with pytest.raises(ValueError, match="actions"):
            vec.step(actions)
    par = conveyor_parallel_env(scenario=TWO, engine="ideal", duration_s=SHORT)
    par.reset(seed=0)
    with pytest.raises(ValueError, match="the action of P1 holds NaN"):
        par.step({"P1": np.full(3, np.nan), "P2": np.zeros(3)})


def test_parallel_api_and_agents_leave_when_done():
    env = conveyor_parallel_env(scenario=TWO, engine="ideal", duration_s=SHORT)
    parallel_api_test(env, num_cycles=30)
    obs, _ = env.reset(seed=0)
    assert set(obs) == {"P1", "P2"} and obs["P1"].shape == env.observation_space("P1").shape
    assert obs["P1"][-5 * 2 + 4] == 1.0  # the other package is the nearest neighbour, present
    for _ in range(20):  # truncated at the duration: 0.2 s is 20 steps, not 21 (the 21st only logged the last state)
        obs, rewards, terms, truncs, _ = env.step({a: np.zeros(3, np.float32) for a in env.agents})
    assert env.agents == [] and all(truncs.values()) and not any(terms.values()) and set(rewards) == {"P1", "P2"}


def test_collision_is_penalised():
    env = conveyor_parallel_env(scenario=TWO, engine="ideal", duration_s=4.0)
    env.reset(seed=0)
    tr = env.tracker
    assert tr is not None
    for _ in range(400):  # each package driven at full command toward the other's measured centre
        toward = tr.poses[0, [1, 0], :2] - tr.poses[0, :, :2]
        local = to_frame(toward / np.linalg.norm(toward, axis=1, keepdims=True), tr.heading()[0])
        actions = np.append(local, np.zeros((2, 1)), axis=1).astype(np.float32)
        _, rewards, *_ = env.step({name: actions[j] for j, name in enumerate(env.possible_agents)})
        if tr.contacts().any():
            break
    assert tr.contacts().all()
    cost = tr.period * tr.tracking_cost(np.sum(actions.astype(float) ** 2, axis=1)[None])[0]
    assert [rewards[n] for n in env.possible_agents] == pytest.approx(list(-cost - COLLISION_PENALTY), rel=1e-12)


def test_record_writes_one_rrd_per_episode_with_actions_and_rewards(tmp_path):
    env = TrackEnv(engine="ideal", duration_s=0.1, record=tmp_path / "track.rrd")
    rewards = []
    for episode in range(2):
        env.reset(seed=episode)
        truncated = False
        while not truncated:
            _, reward, _, truncated, _ = env.step(np.array([0.5, -0.25, 0.0], np.float32))
            rewards.append(reward)
    env.close()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["track.ep0.rrd", "track.ep1.rrd"]
    verify(tmp_path / "track.ep1.rrd")
    chunks = read(tmp_path / "track.ep1.rrd")
    step, _, logged = series(chunks, "/env/P1/reward")
    assert len(rewards) == 20  # 0.1 s is 10 steps per episode
    assert list(step) == list(range(10)) and np.array_equal(logged[:, 0], rewards[10:])
    assert np.array_equal(series(chunks, "/env/P1/action/across")[2][:, 0], np.full(10, -0.25))


@pytest.mark.slow
def test_twin_same_seed_and_actions_and_parallel_api():
    actions = np.random.default_rng(5).uniform(-1, 1, (10, 3)).astype(np.float32)
    a = _rollout(TrackEnv(engine="mujoco", duration_s=SHORT), 2, actions)
    b = _rollout(TrackEnv(engine="mujoco", duration_s=SHORT), 2, actions)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    parallel_api_test(conveyor_parallel_env(scenario=TWO, engine="mujoco", duration_s=0.1), num_cycles=12)


@pytest.mark.slow
def test_bench_envs_writes_its_rows(tmp_path):
    out = tmp_path / "envs.json"
    assert main(["bench", "--envs", "--env-steps", "1", "--env-warmup", "2", "--json", str(out)]) == 0
    rows = json.loads(out.read_text())["envs"]["rows"]
    expected = [("ideal", 1, 1, 1), ("ideal", 64, 1, 1), ("ideal", 1024, 1, 1), ("mujoco", 2, 1, 1), ("mujoco", 2, 2, 1), ("mujoco", 2, 1, 2)]
    assert [(r["engine"], r["num_envs"], r["threads"], r["processes"]) for r in rows] == expected
    assert all(r["steps_per_s"] > 0 and r["warmup_steps"] == 2 for r in rows)
    one_thread = rows[3]  # the twin's mj_step share is measured (inside the wall time), and bounds 2 threads
    assert 0.0 < one_thread["mj_step_fraction"] < 1.0
    assert one_thread["two_thread_bound"] == pytest.approx(1.0 / (1.0 - one_thread["mj_step_fraction"] / 2.0))
    assert 0.0 < rows[4]["mj_step_fraction"] < 2.0 and "two_thread_bound" not in rows[4]
    assert "mj_step_fraction" not in rows[5]  # the worker processes' mj_step is not seen from here
