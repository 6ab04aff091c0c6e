"""Named random streams: deterministic, independent by name, and blind to numpy's global RNG."""

from __future__ import annotations

import numpy as np
import pytest

from mailsim.rng import STREAMS, Gaussian, Uniform, fresh_seed, seed_sequence, streams


def first_draws(gens: dict[str, np.random.Generator], n: int = 8) -> dict[str, list[float]]:
    return {name: gen.random(n).tolist() for name, gen in gens.items()}


def test_one_stream_per_name_in_order() -> None:
    assert list(streams(0)) == list(STREAMS)
    assert len(set(STREAMS)) == len(STREAMS)
    assert STREAMS[:2] == ("start", "start_noise")


def test_same_seed_same_draws() -> None:
    assert first_draws(streams(1234)) == first_draws(streams(1234))


def test_an_int_seed_is_the_entropy_of_a_seed_sequence() -> None:
    assert first_draws(streams(99)) == first_draws(streams(np.random.SeedSequence(99)))


def test_different_seeds_differ() -> None:
    a, b = first_draws(streams(1)), first_draws(streams(2))
    assert all(a[name] != b[name] for name in STREAMS)


def test_names_give_independent_streams() -> None:
    draws = first_draws(streams(7))
    values = [tuple(v) for v in draws.values()]
    assert len(set(values)) == len(STREAMS)
    # Not merely shifted copies of one sequence either: no stream's first draw appears in another's.
    firsts = {v[0] for v in values}
    assert len(firsts) == len(STREAMS)
    longer = {name: gen.random(1000) for name, gen in streams(7).items()}
    for name in STREAMS[1:]:
        assert abs(np.corrcoef(longer["start"], longer[name])[0, 1]) < 0.15


def test_streams_are_the_spawned_children_in_order() -> None:
    # Stream i is child i of the seed's SeedSequence, so appending a name leaves the others unchanged.
    children = np.random.SeedSequence(5).spawn(len(STREAMS))
    expected = {
        name: np.random.Generator(np.random.PCG64(c)).random(4).tolist()
        for name, c in zip(STREAMS, children, strict=True)
    }
    assert first_draws(streams(5), 4) == expected


def test_a_passed_seed_sequence_is_not_mutated() -> None:
    ss = np.random.SeedSequence(42)
    before = (ss.entropy, ss.spawn_key, ss.n_children_spawned, ss.generate_state(4).tolist())
    a = first_draws(streams(ss))
    b = first_draws(streams(ss))
    assert a == b
    assert (ss.entropy, ss.spawn_key, ss.n_children_spawned, ss.generate_state(4).tolist()) == before
    # Spawning from it afterwards gives what it would have given anyway.
    assert ss.spawn(1)[0].spawn_key == (0,)


def test_spawned_children_of_one_root_differ() -> None:
    root = np.random.SeedSequence(2024)
    kids = root.spawn(3)
    draws = [first_draws(streams(kid)) for kid in kids]
    for name in STREAMS:
        assert len({tuple(d[name]) for d in draws}) == 3
    # ...and none of them is the root's own streams.
    own = first_draws(streams(np.random.SeedSequence(2024)))
    assert all(d["motion_speed"] != own["motion_speed"] for d in draws)
    # A child is reproducible from its entropy and spawn key alone (what a sweep worker receives).
    again = np.random.SeedSequence(root.entropy, spawn_key=kids[1].spawn_key)
    assert first_draws(streams(again)) == draws[1]


def test_streams_do_not_touch_the_global_rng() -> None:
    before = np.random.get_state(legacy=False)  # noqa: NPY002 - the legacy global state is what is checked
    for gen in streams(3).values():
        gen.random(10)
    after = np.random.get_state(legacy=False)  # noqa: NPY002
    assert np.array_equal(after["state"]["key"], before["state"]["key"])
    assert after["state"]["pos"] == before["state"]["pos"]
    assert (after["has_gauss"], after["gauss"]) == (before["has_gauss"], before["gauss"])


@pytest.mark.parametrize("seed", [-1, 1.5, True, "3", None], ids=["negative", "float", "bool", "str", "none"])
def test_bad_seeds_are_refused(seed: object) -> None:
    with pytest.raises(ValueError, match=r"^seed must be a non-negative integer; got "):
        seed_sequence(seed)  # type: ignore[arg-type]


def test_seed_sequence_passes_a_seed_sequence_through() -> None:
    ss = np.random.SeedSequence(8)
    assert seed_sequence(ss) is ss
    assert seed_sequence(8).entropy == 8


def test_fresh_seed_is_a_32_bit_int() -> None:
    seeds = {fresh_seed() for _ in range(20)}
    assert all(isinstance(s, int) and 0 <= s < 2**32 for s in seeds)
    assert len(seeds) > 1


# --- buffered draws -----------------------------------------------------------------------------------


@pytest.mark.parametrize("block", [1, 7, 1024], ids=["block-1", "block-7", "default-block"])
def test_gaussian_draws_are_the_generators_sequence(block: int) -> None:
    draw = Gaussian(np.random.default_rng(3), block=block)
    got = [draw() for _ in range(50)]
    assert got == np.random.default_rng(3).standard_normal(50).tolist()


@pytest.mark.parametrize("block", [1, 7, 1024], ids=["block-1", "block-7", "default-block"])
def test_uniform_draws_are_the_generators_sequence(block: int) -> None:
    draw = Uniform(np.random.default_rng(3), block=block)
    got = [draw() for _ in range(50)]
    assert got == np.random.default_rng(3).random(50).tolist()
    assert all(0.0 <= u < 1.0 for u in got)


def test_buffered_draws_cross_block_boundaries_in_order() -> None:
    # 2.5 blocks: the refills continue the generator's sequence rather than restart it.
    draw = Gaussian(np.random.default_rng(11), block=4)
    got = [draw() for _ in range(10)]
    ref = np.random.default_rng(11)
    expected = ref.standard_normal(4).tolist() + ref.standard_normal(4).tolist() + ref.standard_normal(4).tolist()
    assert got == expected[:10]


def test_draws_are_python_floats() -> None:
    assert type(Gaussian(np.random.default_rng(0))()) is float
    assert type(Uniform(np.random.default_rng(0))()) is float


def test_gaussian_moments() -> None:
    draw = Gaussian(np.random.default_rng(5))
    values = np.array([draw() for _ in range(20_000)])
    assert values.mean() == pytest.approx(0.0, abs=0.03)
    assert values.std() == pytest.approx(1.0, abs=0.02)
