"""The environments vectorised (Gymnasium's sync and async vector envs, 2 sub-environments) for whole
episodes: every step batches, and each sub-environment runs exactly the episodes it runs alone."""

from __future__ import annotations

import threading
import warnings
from typing import Any

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

import mailsim.gym  # noqa: E402, F401 - registers the environments

CASES = {
    # id: (make's keyword arguments, the sub-environments' seeds, steps at least, whole episodes at least each)
    "mailsim/LineFollow-v0": ({"max_time": 8.0}, (1, 2), 1000, 2),
    "mailsim/MailDelivery-v0": ({"targets": 1}, (4, 3), 0, 2),
    "mailsim/MailDeliverySurrogate-v0": ({"targets": 1}, (11, 12), 0, 20),
}
"""seeds whose episodes put a sub-environment off every office patch at some step (seed 3's and 11's at the
reset already), where another's is on one"""


def actions(env_id: str, seed: int) -> Any:
    """An endless, seeded stream of one sub-environment's actions: random (v, w) for LineFollow-v0, mostly
    drive on for the delivery task (so that its episodes visit several offices before a delivery ends them)."""
    rng = np.random.default_rng(seed)
    while True:
        if env_id == "mailsim/LineFollow-v0":
            yield rng.uniform(-0.3, 1.0, 2).astype(np.float32)
        else:
            yield np.int64(rng.choice(3, p=[0.7, 0.2, 0.1]))


def sub_info(info: dict[str, Any], i: int) -> dict[str, Any]:
    """Sub-environment ``i``'s part of a batched info dict (the keys its ``_key`` mask marks present)."""
    return {key: value[i] for key, value in info.items() if not key.startswith("_") and info[f"_{key}"][i]}


def vectorised(
    env_id: str, mode: str, kwargs: dict[str, Any], seeds: tuple[int, ...], steps: int, episodes: int
) -> list[list[Any]]:
    """Each sub-environment's (observation, reward, terminated, truncated, info) after the reset and each
    step, and the actions it was given, until each has run ``episodes`` whole episodes in ``steps`` steps."""
    envs = gym.make_vec(env_id, num_envs=len(seeds), vectorization_mode=mode, **kwargs)
    streams = [actions(env_id, seed) for seed in seeds]
    records: list[list[Any]] = [[] for _ in seeds]
    try:
        obs, info = envs.reset(seed=list(seeds))
        for i in range(len(seeds)):
            records[i].append((_part(obs, i), 0.0, False, False, sub_info(info, i), None))
        done = [0] * len(seeds)
        n = 0
        while n < steps or min(done) < episodes:
            chosen = [next(s) for s in streams]
            obs, reward, terminated, truncated, info = envs.step(np.stack(chosen))
            n += 1
            for i in range(len(seeds)):
                ended = bool(terminated[i] or truncated[i])
                records[i].append(
                    (
                        _part(obs, i),
                        float(reward[i]),
                        bool(terminated[i]),
                        bool(truncated[i]),
                        sub_info(info, i),
                        chosen[i],
                    )
                )
                done[i] += ended
            assert n < 20_000, "the episodes never ended"
    finally:
        envs.close()
    return records


def alone(env_id: str, kwargs: dict[str, Any], seed: int, record: list[Any]) -> list[Any]:
    """The same sub-environment run by itself with the same actions, reset as the vector env resets it (on
    the step after an episode ends, whose action is not taken)."""
    env = gym.make(env_id, **kwargs)
    obs, info = env.reset(seed=seed)
    out = [(obs, 0.0, False, False, info, None)]
    ended = False
    for *_, action in record[1:]:
        if ended:
            obs, info = env.reset()
            out.append((obs, 0.0, False, False, info, action))
            ended = False
            continue
        obs, reward, terminated, truncated, info = env.step(action)
        out.append((obs, float(reward), terminated, truncated, info, action))
        ended = terminated or truncated
    env.close()
    return out


def _part(obs: Any, i: int) -> Any:
    return {key: value[i] for key, value in obs.items()} if isinstance(obs, dict) else obs[i]


def same(a: Any, b: Any) -> bool:
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    return bool(np.array_equal(np.asarray(a), np.asarray(b)))


@pytest.mark.parametrize("mode", ["sync", "async"])
@pytest.mark.parametrize("env_id", sorted(CASES))
def test_each_sub_environment_runs_its_whole_episodes_as_it_runs_them_alone(env_id: str, mode: str) -> None:
    kwargs, seeds, steps, episodes = CASES[env_id]
    records = vectorised(env_id, mode, kwargs, seeds, steps, episodes)
    on = {bool(step[4]["on_office"]) for record in records for step in record}
    assert on == {False, True}  # on a patch at some steps, off every one at others
    for seed, record in zip(seeds, records, strict=True):
        expected = alone(env_id, kwargs, seed, record)
        kinds: dict[str, set[type]] = {}
        for *_, info, _ in expected:
            for key, value in info.items():
                kinds.setdefault(key, set()).add(type(value))
        assert {key: len(types) for key, types in kinds.items()} == dict.fromkeys(kinds, 1), kinds  # reset's too
        assert len(expected) == len(record)
        for k, (got, want) in enumerate(zip(record, expected, strict=True)):
            obs, reward, terminated, truncated, info, _ = got
            assert same(obs, want[0]), (seed, k)
            assert reward == want[1], (seed, k)
            assert (terminated, truncated) == (want[2], want[3]), (seed, k)
            assert info.keys() == want[4].keys(), (seed, k)
            assert all(same(info[key], want[4][key]) for key in info), (seed, k, info, want[4])


def test_an_async_vector_env_closes_after_a_sub_environment_fails() -> None:
    envs = gym.make_vec("mailsim/MailDeliverySurrogate-v0", num_envs=2, vectorization_mode="async")
    envs.reset(seed=[1, 2])
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")  # Gymnasium reports a worker's error as a warning, then raises it
        with pytest.raises(ValueError, match="7 is not a valid AgentAction"):
            envs.step(np.array([0, 7]))
    assert any("Received the following error from Worker-1" in str(w.message) for w in said)
    closing = threading.Thread(target=envs.close, daemon=True)
    closing.start()
    closing.join(60)
    assert not closing.is_alive(), "close() hung"
