"""The Gymnasium environments: the checker, determinism, the planner seam, pictures, options, vectors."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

from gymnasium.utils.env_checker import check_env  # noqa: E402 - only once gymnasium is known to be there

from mailsim.control.registry import load_planner  # noqa: E402
from mailsim.control.seed import SeedController  # noqa: E402
from mailsim.episode import run_episode  # noqa: E402
from mailsim.errors import ConfigError, UsageError  # noqa: E402
from mailsim.gym import AgentAction, MailDeliveryEnv, SurrogateDeliveryEnv, bundled_transitions  # noqa: E402
from mailsim.gym.common import world  # noqa: E402
from mailsim.layers import layered_settings  # noqa: E402
from mailsim.messages import DecisionKind  # noqa: E402
from mailsim.render.marks import BODY  # noqa: E402
from mailsim.world.bundled import bundled_maps  # noqa: E402

FULL_IDS = ("mailsim/LineFollow-v0", "mailsim/MailDelivery-v0")
"""the environments over the full simulation (the surrogate replays one map's table: tested on its own)"""
SHORT = {"mailsim/LineFollow-v0": {"max_time": 2.0}, "mailsim/MailDelivery-v0": {"max_time": 60.0}}
"""time limits that keep the checker's episodes to seconds of wall time"""


@pytest.mark.parametrize("env_id", FULL_IDS)
@pytest.mark.parametrize("map_name", sorted(bundled_maps()))
def test_the_checker_passes_for_every_bundled_map(env_id: str, map_name: str) -> None:
    env = gym.make(env_id, map=map_name, **SHORT[env_id])
    check_env(env.unwrapped)  # warnings are errors in this suite, so a warning fails here too
    env.close()


def test_the_flattened_observation_passes_the_checker_too() -> None:
    env = gym.make("mailsim/MailDelivery-v0", flatten=True, max_time=60.0)
    check_env(env.unwrapped)
    assert env.observation_space.shape == (2 + 4 + 11 + 11,)


def test_the_module_prefixed_id_needs_no_import() -> None:
    env = gym.make("mailsim.gym:mailsim/LineFollow-v0", max_time=1.0)
    assert env.unwrapped.metadata["render_fps"] == 50
    env.close()


def _rollout(env_id: str, seed: int, actions: np.random.Generator, **kwargs: Any) -> list[Any]:
    env = gym.make(env_id, **kwargs)
    out: list[Any] = [env.reset(seed=seed)]
    env.action_space.seed(int(actions.integers(2**31)))
    done = False
    while not done:
        step = env.step(env.action_space.sample())
        out.append(step)
        done = step[2] or step[3]
    env.close()
    return out


@pytest.mark.parametrize(
    ("env_id", "kwargs"),
    [("mailsim/LineFollow-v0", {"max_time": 3.0}), ("mailsim/MailDelivery-v0", {"max_time": 200.0, "noise": "seed"})],
)
def test_the_same_seed_and_actions_give_the_same_episode_to_the_bit(env_id: str, kwargs: dict[str, Any]) -> None:
    from gymnasium.utils.env_checker import data_equivalence

    a = _rollout(env_id, 7, np.random.default_rng(1), **kwargs)
    b = _rollout(env_id, 7, np.random.default_rng(1), **kwargs)
    c = _rollout(env_id, 8, np.random.default_rng(1), **kwargs)
    assert len(a) > 3
    assert data_equivalence(a, b, exact=True)
    assert not data_equivalence(a, c, exact=True)


def test_resets_without_a_seed_replay_from_the_first_seed() -> None:
    env = MailDeliveryEnv(max_time=60.0)
    first = [env.reset(seed=3)[1]["targets"], *(env.reset()[1]["targets"] for _ in range(3))]
    again = [env.reset(seed=3)[1]["targets"], *(env.reset()[1]["targets"] for _ in range(3))]
    assert first == again
    assert env.reset()[1]["episode_index"] == 4


@pytest.mark.parametrize(("planner", "targets"), [("loop", (7, 9, 0)), ("likely", (1,))])
def test_an_agent_that_answers_as_a_planner_gives_that_planners_episode(planner: str, targets: tuple[int, ...]) -> None:
    galbraith = world("galbraith")
    config = galbraith.config(layered_settings(start=2.5, settings=[f"controller.planner={planner}"]))
    expected = run_episode(galbraith, config, targets, seed=5, controller=SeedController(), record_trajectory=False)

    env = MailDeliveryEnv(targets=targets, start=2.5)
    env.reset(seed=5)
    assert env.episode is not None
    rule = load_planner(planner)(env.episode.context)
    kinds = {DecisionKind.DRIVE_ON: AgentAction.DRIVE_ON, DecisionKind.TURN_AROUND: AgentAction.TURN_AROUND}
    terminated = truncated = False
    turned = 0
    while not (terminated or truncated):
        assert env.situation is not None
        decision = rule.decide(env.situation)
        turned += decision.kind is DecisionKind.TURN_AROUND
        _, _, terminated, truncated, info = env.step(kinds.get(decision.kind, AgentAction.DELIVER))
    got = env.result()
    assert info["outcome"] == str(expected.outcome) == "success"
    assert (planner == "likely") == (turned > 0)  # the second case exercises the U-turn
    strip = ("wall_time_s", "controller", "config")
    assert {k: v for k, v in got.to_json().items() if k not in strip} == {
        k: v for k, v in expected.to_json().items() if k not in strip
    }


def test_rewards_are_minus_seconds_plus_the_delivery_bonus() -> None:
    env = MailDeliveryEnv(targets=(1,), start=0.5, right_bonus=100.0, wrong_penalty=1000.0)
    _, info = env.reset(seed=2)
    t, total = info["t"], 0.0
    done = False
    while not done:
        action = AgentAction.DELIVER if info["true_office"] == 1 else AgentAction.DRIVE_ON  # an oracle
        _, reward, terminated, truncated, info = env.step(action)
        total += reward
        done = terminated or truncated
    assert info["outcome"] == "success"
    assert info["right"] == 1
    assert total == pytest.approx(100.0 - (info["t"] - t))

    _, info = env.reset(seed=2, options={"targets": (3,)})
    assert info["true_office"] == 1
    _, reward, terminated, _, info = env.step(AgentAction.DELIVER)  # at office 1, for office 3: wrong
    assert terminated
    assert info["wrong"] == 1
    assert info["outcome"] == "wrong_delivery"
    assert reward < -1000.0


def test_the_observation_says_what_the_controller_measured_and_believes() -> None:
    env = MailDeliveryEnv(targets=(4, 6), start=0.5, noise="none")
    obs, _ = env.reset(seed=1)
    situation = env.situation
    assert situation is not None
    assert obs["colour"].argmax() == situation.colour
    assert obs["colour"].sum() == 1.0
    assert obs["direction"] == 0
    np.testing.assert_allclose(obs["belief"], situation.belief, rtol=1e-6)
    assert obs["pending"].tolist() == [0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0]
    obs, *_ = env.step(AgentAction.TURN_AROUND)
    assert obs["direction"] == 1


def test_line_follow_rewards_progress_and_penalises_losing_the_line() -> None:
    env = gym.make("mailsim/LineFollow-v0", start=0.5, noise="none", max_time=10.0)
    obs, info = env.reset(seed=0)
    assert obs.shape == (4,)
    assert 0 < obs[3] <= 640  # the line is in view at the start
    s0 = info["s"]
    rewards = [env.step(np.array([0.5, 0.0], np.float32))[1] for _ in range(50)]
    assert all(r > 0.45 for r in rewards[1:])  # half speed along a straight: about 0.5 of top speed a step
    _, _, _, _, info = env.step(np.array([0.0, 0.0], np.float32))
    assert info["s"] - s0 == pytest.approx(50 * 0.5 * 0.26 * 0.02, rel=0.02)
    for _ in range(60):  # turn away from the line
        obs, reward, *_ = env.step(np.array([0.0, 1.0], np.float32))
    assert obs[3] == 0
    assert reward == pytest.approx(-1.0)


def test_line_follow_history_and_frame_skip() -> None:
    env = gym.make("mailsim/LineFollow-v0", history=3, frame_skip=5, max_time=1.0)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (12,)
    assert np.array_equal(obs[:4], obs[8:])  # the first reading fills the history
    n = 0
    done = False
    while not done:
        _, _, terminated, truncated, info = env.step(env.action_space.sample())
        n += 1
        done = terminated or truncated
    assert truncated
    assert n == 10  # 1 s of 0.02 s steps, 5 a step
    assert info["t"] == pytest.approx(1.0)


def test_options_set_the_start_and_unknown_ones_are_refused() -> None:
    env = gym.make("mailsim/LineFollow-v0", max_time=1.0)
    _, a = env.reset(seed=0, options={"start": 2.5, "noise": "none"})
    _, b = env.reset(seed=1, options={"start": 2.5, "noise": "none"})
    assert a["s"] == b["s"]
    _, c = env.reset(seed=0, options={"map": "lab-2022", "start": 0.5})
    assert c["s"] != a["s"]
    with pytest.raises(UsageError, match="unknown option 'colour'"):
        env.reset(options={"colour": 1})


@pytest.mark.parametrize("env_id", FULL_IDS)
def test_rgb_array_draws_the_robot_where_it_is(env_id: str) -> None:
    env = gym.make(env_id, render_mode="rgb_array", **SHORT[env_id])
    env.reset(seed=0)
    before = env.render()
    env.step(env.action_space.sample())
    after = env.render()
    assert before.dtype == np.uint8
    assert before.ndim == 3
    assert before.shape[2] == 3
    assert (before == BODY).all(axis=2).sum() > 20  # the robot's body is drawn in its own colour
    assert not np.array_equal(before, after)
    env.close()
    env.close()  # closing twice is allowed
    plain = gym.make(env_id, **SHORT[env_id])
    plain.reset(seed=0)
    assert plain.render() is None  # no render mode: nothing drawn


def test_close_ends_the_episode_and_reset_starts_another() -> None:
    env = MailDeliveryEnv(max_time=60.0)
    env.reset(seed=0)
    env.close()
    assert env.episode is None
    assert env.reset(seed=0)[1]["t"] > 0


@pytest.mark.parametrize("mode", ["sync", "async"])
def test_make_vec_runs_each_env_as_alone(mode: str) -> None:
    envs = gym.make_vec("mailsim/MailDelivery-v0", num_envs=2, vectorization_mode=mode, max_time=120.0)
    obs, _ = envs.reset(seed=[4, 5])
    for _ in range(2):
        obs, reward, *_ = envs.step(np.array([0, 0]))
    envs.close()
    alone = MailDeliveryEnv(max_time=120.0)
    alone.reset(seed=5)
    for _ in range(2):
        single, single_reward, *_ = alone.step(0)
    assert obs["belief"][1].tolist() == single["belief"].tolist()
    assert reward[1] == single_reward


def test_a_config_the_map_cannot_carry_is_mailsims_own_error() -> None:
    from mailsim.errors import MailsimError

    with pytest.raises(MailsimError, match=r"camera\.rgb_nosie.*Did you mean 'camera\.rgb_noise'"):
        MailDeliveryEnv(settings=("camera.rgb_nosie=1",))


def test_the_examples_run_as_their_docstrings_say() -> None:
    import runpy

    from support import ROOT

    random_agent = runpy.run_path(str(ROOT / "examples" / "gym_random.py"))
    ((_, steps, info),) = random_agent["run"]("mailsim/LineFollow-v0", 1, 0, max_time=1.0)
    assert steps == 50
    assert info["t"] == pytest.approx(1.0)
    tabular = runpy.run_path(str(ROOT / "examples" / "gym_tabular.py"))
    q, times, wins, _ = tabular["train"](50, seed=0)  # in the surrogate: milliseconds an episode
    assert q.shape == (110, 3)
    assert (q != 100.0).sum() > 10  # the table learned from the episodes' rewards
    assert len(times) == len(wins) == 50
    ran = tabular["run"](tabular["greedy"](q), MailDeliveryEnv(targets=1, max_time=60.0), 1, 5)  # the full simulation
    assert ran["times"][0] <= 60.0
    assert ran["outcomes"][0] in {"success", "wrong_delivery", "timeout", "left_map"}
    lo, hi = tabular["wilson"](200, 200)
    assert 0.98 < lo < hi == pytest.approx(1.0)


def test_the_surrogate_passes_the_checker_and_is_deterministic() -> None:
    from gymnasium.utils.env_checker import data_equivalence

    for flatten in (False, True):
        env = gym.make("mailsim/MailDeliverySurrogate-v0", flatten=flatten)
        check_env(env.unwrapped)  # warnings are errors here too
        env.close()
    a = _rollout("mailsim/MailDeliverySurrogate-v0", 7, np.random.default_rng(1), targets=3)
    b = _rollout("mailsim/MailDeliverySurrogate-v0", 7, np.random.default_rng(1), targets=3)
    c = _rollout("mailsim/MailDeliverySurrogate-v0", 8, np.random.default_rng(1), targets=3)
    assert len(a) > 3
    assert data_equivalence(a, b, exact=True)
    assert not data_equivalence(a, c, exact=True)
    # the same seed draws the same targets as the full simulation's episode
    assert a[0][1]["targets"] == MailDeliveryEnv(targets=3, max_time=1.0).reset(seed=7)[1]["targets"]


def test_the_surrogate_refuses_a_map_its_table_was_not_recorded_on(tmp_path: Path) -> None:
    from support import ROOT

    from mailsim.gym.surrogate import bundled_transitions

    copy = tmp_path / "mine.yaml"  # the same layout under another name: the table holds for it
    copy.write_text((ROOT / "maps" / "galbraith.yaml").read_text(encoding="utf-8"), encoding="utf-8")
    gym.make("mailsim/MailDeliverySurrogate-v0", map=str(copy)).close()
    table = bundled_transitions()
    table.map = str(tmp_path / "gone.yaml")  # a saved table knows its layout even when its map file has gone
    assert table.layout is None  # the shipped table is found by its map's name
    assert table.made_on() is None
    table.layout = bundled_transitions().made_on()
    for other in ("lab-2022", "galbraith-2020-starter"):  # 11 offices and 4 colours too, laid out otherwise
        for outcomes in (None, table):
            with pytest.raises(UsageError, match="laid out or coloured otherwise: record a table on it"):
                gym.make("mailsim/MailDeliverySurrogate-v0", map=other, outcomes=outcomes)


def test_the_surrogate_replays_what_the_full_simulation_does_now() -> None:
    """Each office-to-office step of a full-simulation episode lands where the shipped table says that
    step lands, in as many physics steps (within 2%) as it recorded: a change to the controller's timings
    or the noise that the table has not been sampled again for fails here."""
    table = bundled_transitions()
    assert table.map == "galbraith"
    assert table.noise == "default"
    env = MailDeliveryEnv(targets=1, noise="default")
    obs, info = env.reset(seed=11)
    checked, done, k = 0, False, 0
    while not done:
        action = AgentAction.TURN_AROUND if k == 2 else AgentAction.DRIVE_ON
        here = info["true_office"]  # -1 off every patch, as the table marks it
        key = (here, int(obs["direction"]), int(action))
        t0 = info["t"]
        obs, _, terminated, truncated, info = env.step(action)
        done, k = terminated or truncated or k >= 6, k + 1
        recorded = table.moves[key]
        steps = round((info["t"] - t0) / table.dt)
        assert info["true_office"] in {o.office for o in recorded}
        lo, hi = min(o.steps for o in recorded), max(o.steps for o in recorded)
        assert 0.98 * lo <= steps <= 1.02 * hi, (key, steps, lo, hi)
        checked += 1
    assert checked == 7
    env.close()
    # the surrogate's belief is the seed controller's filter fed the drawn colour
    from mailsim.localize import BayesLocalizer

    sur = SurrogateDeliveryEnv(targets=1)
    obs, _ = sur.reset(seed=11)
    spec, config = sur.world.spec, sur.world.config()
    filtered = BayesLocalizer(config.localizer, spec.office_colours, len(spec.colour_names))
    expected = filtered.step("forward", int(np.flatnonzero(obs["colour"])[0]))
    assert np.array_equal(obs["belief"], expected.astype(np.float32))


def test_an_environment_s_own_start_and_time_limit_give_way_to_the_settings() -> None:
    def start_at(**kwargs: Any) -> float:
        env = MailDeliveryEnv(**kwargs)
        env.reset(seed=1)
        return float(env.episode.sim.start_at)

    drawn = start_at()
    assert drawn == start_at(start="random")
    assert drawn not in (0.5, 3.0)
    assert start_at(settings=["start.at=3"]) == 3.0  # as --set start.at=3 does
    assert start_at(settings="start.at=3") == 3.0  # one setting given alone, not its characters
    with pytest.raises(ConfigError, match=r"start: start\.at is also set by settings start\.at; give it in one place"):
        start_at(start=2, settings=["start.at=3"])  # as --start 2 --set start.at=3 is
    assert start_at(start=None) == 0.5  # the map's own start
    line = gym.make("mailsim/LineFollow-v0", settings=["sim.max_time=5"]).unwrapped
    assert line._config.sim.max_time == 5.0
    assert gym.make("mailsim/LineFollow-v0").unwrapped._config.sim.max_time == 60.0


@pytest.mark.parametrize("name", ["mailsim/MailDelivery-v0", "mailsim/MailDeliverySurrogate-v0"])
def test_targets_are_taken_as_a_caller_gives_them_and_a_count_below_one_is_refused(name: str) -> None:
    def targets(value: object) -> tuple[int, ...]:
        env = gym.make(name, targets=value)
        return tuple(env.reset(seed=1)[1]["targets"])

    two = targets(2)
    assert len(two) == 2
    assert targets(np.int64(2)) == targets("random:2") == two
    assert targets("7 9") == targets([7, 9]) == (7, 9)
    for count in (0, -1):
        with pytest.raises(UsageError, match=f"targets {count}: expected a number of targets >= 1"):
            gym.make(name, targets=count)
    with pytest.raises(UsageError, match="targets 0: expected a number of targets >= 1"):
        gym.make(name).reset(seed=1, options={"targets": 0})


def test_the_surrogate_checks_its_time_limit_option_as_the_full_environment_does() -> None:
    from mailsim.errors import ConfigError

    env = gym.make("mailsim/MailDeliverySurrogate-v0")
    for bad in (-5, None, "x"):
        with pytest.raises(ConfigError, match="max_time: expected a number > 0"):
            env.reset(seed=1, options={"max_time": bad})
    env = gym.make("mailsim/MailDeliverySurrogate-v0")  # (the checker's wrapper minds a reset that raised)
    _, info = env.reset(seed=1, options={"max_time": 30})
    while True:
        _, _, terminated, truncated, info = env.step(0)
        if terminated or truncated:
            break
    assert truncated
    assert 30.0 <= info["t"] < 60.0  # the limit is the option's, not the config's 900 s
