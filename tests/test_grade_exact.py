"""Grading's rules against exact binomial figures: each rule's boundary, the tests of a paired comparison, and the
numbers docs/grading.md quotes."""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

import pytest

from mailsim.grade.exact import (
    binomial_tail,
    episodes_to_show,
    median,
    pass_chance,
    passes,
    passing_successes,
    sign_test,
)
from mailsim.grade.rubric import Beats, MedianTime, Success, WrongDeliveries
from mailsim.grade.verdict import judge, reason
from mailsim.sweep.stats import wilson


def test_the_binomial_tail_is_the_exact_sum_of_its_terms() -> None:
    # P(X >= 18) for n = 20, p = 4/5: C(20,18) 4^18 + C(20,19) 4^19 + 4^20, over 5^20
    exact = Fraction(190 * 4**18 + 20 * 4**19 + 4**20, 5**20)
    assert binomial_tail(18, 20, "0.8") == exact
    assert binomial_tail(18, 20, 0.8) == exact  # a float is read as the decimal it prints as
    assert binomial_tail(0, 7, "0.3") == 1
    assert binomial_tail(8, 7, "0.3") == 0
    assert binomial_tail(3, 3, Fraction(1, 2)) == Fraction(1, 8)


def test_the_issue_s_figures_hold() -> None:
    # "a node that truly succeeds 80% of the time still passes a >= 90% rule 21% of the time" (20 episodes)
    assert float(pass_chance("rate", 0.9, 20, "0.8")) == pytest.approx(0.2061, abs=1e-4)
    # "a flawless run shows >= 90% at 95% confidence only from 35 episodes on"
    assert episodes_to_show(0.9) == 35
    assert passes("proven", 35, 35, 0.9)
    assert not passes("proven", 34, 34, 0.9)
    # retrying until one pass of three passes a coin flip 87.5% of the time
    assert 1 - Fraction(1, 2) ** 3 == Fraction(7, 8)


@pytest.mark.parametrize(
    ("rule", "p", "n", "first"),
    [("rate", 0.9, 20, 18), ("rate", 0.8, 10, 8), ("proven", 0.9, 35, 35), ("proven", 0.8, 50, 46),
     ("plausible", 0.9, 20, 16), ("plausible", 0.5, 10, 2), ("proven", 0.9, 20, None)],
)  # fmt: skip
def test_each_rule_passes_from_the_first_count_whose_bound_reaches_p(
    rule: str, p: float, n: int, first: int | None
) -> None:
    def by_hand(k: int) -> bool:
        lo, hi = wilson(k, n)
        return {"rate": Fraction(k, n) >= Fraction(str(p)), "proven": lo >= p, "plausible": hi >= p}[rule]

    expected = next((k for k in range(n + 1) if by_hand(k)), None)
    assert expected == first
    assert passing_successes(rule, p, n) == first
    if first is not None:
        assert passes(rule, first, n, p)
        assert first == 0 or not passes(rule, first - 1, n, p)


def test_the_sign_test_is_exact() -> None:
    assert sign_test(5, 0) == 1 / 32
    assert sign_test(6, 2) == 37 / 256  # (C(8,6) + C(8,7) + C(8,8)) / 2^8
    assert sign_test(0, 4) == 1.0
    assert sign_test(0, 0) == 1.0


def test_the_median_counts_a_failure_as_never_finishing() -> None:
    assert median([5.0, 1.0, 3.0]) == 3.0
    assert median([1.0, 3.0]) == 2.0
    assert median([1.0, 2.0, math.inf]) == 2.0
    assert median([1.0, math.inf]) == math.inf


def rows(outcomes: str, times: list[float] | None = None, start: int = 0) -> list[dict[str, Any]]:
    """Rows of a test: ``s`` a success, ``w`` a wrong delivery, ``t`` a timeout, ``e`` a crash, one per episode."""
    out = []
    for i, o in enumerate(outcomes):
        t = times[i] if times else 200.0 + i
        out.append({
            "episode": i, "seed": start + i, "success": o == "s",
            "outcome": {"s": "success", "w": "wrong_delivery", "t": "timeout", "e": "error"}[o],
            "wrong": 1 if o == "w" else (None if o == "e" else 0), "missed": 0 if o in "sew" else 1,
            "sim_time_s": None if o == "e" else t, "error": "ControllerCrash: boom" if o == "e" else "",
        })  # fmt: skip
    return out


def test_a_success_criterion_counts_a_crash_as_a_failure() -> None:
    result = judge(Success(0.9), rows("s" * 17 + "e" + "ss"))
    assert result.passed  # 19/20
    assert result.figures["successes"] == 19
    assert result.figures["episodes"] == 20
    assert [f.episode for f in result.failures] == [17]
    assert result.failures[0].reason == "crashed: boom"
    assert not judge(Success(0.9), rows("s" * 17 + "eet")).passed  # 17/20
    assert result.summary == "19/20 = 95.0% (95% CI 76.4%-99.1%), needs >= 90.0% (rate)"


def test_proven_and_plausible_judge_the_interval() -> None:
    assert judge(Success(0.9, "proven"), rows("s" * 35)).passed
    assert not judge(Success(0.9, "proven"), rows("s" * 34)).passed
    assert judge(Success(0.9, "plausible"), rows("s" * 16 + "tttt")).passed
    assert not judge(Success(0.9, "plausible"), rows("s" * 15 + "ttttt")).passed


def test_wrong_deliveries_and_median_time() -> None:
    assert judge(WrongDeliveries(1), rows("sswss")).passed
    assert not judge(WrongDeliveries(1), rows("swwss")).passed
    assert judge(WrongDeliveries(0), rows("eeees")).passed  # a crash delivers at no wrong office
    none_ended = judge(WrongDeliveries(0), rows("eeee"))  # but a target that never ran shows no right ones either
    assert not none_ended.passed
    assert none_ended.summary == "no episode of 4 ran to its end (each ended in an error), needs <= 0"
    assert [f.episode for f in none_ended.failures] == [0, 1, 2, 3]
    timed = rows("ssstt", [100.0, 300.0, 200.0, 0.0, 0.0])
    assert judge(MedianTime(300), timed).figures["median_s"] == 300.0  # 100, 200, 300, never, never
    assert judge(MedianTime(300), timed).passed
    assert not judge(MedianTime(299), timed).passed
    assert not judge(MedianTime(1000), rows("sttt")).passed  # most never finished


def test_beats_by_success_is_mcnemar_s_exact_test_on_the_discordant_pairs() -> None:
    mine = rows("ssssss" + "ssss")
    theirs = rows("tttttt" + "ssss")  # 6 discordant pairs, all mine: p = 1/64
    result = judge(Beats("base"), mine, theirs)
    assert result.passed
    assert result.figures["p"] == 1 / 64
    assert result.figures["wins"] == 6
    assert result.figures["losses"] == 0
    mixed = judge(Beats("base"), rows("sssssts"), rows("ttttsst"))  # 5 wins, 1 loss: p = 7/64
    assert not mixed.passed
    assert mixed.figures["p"] == 7 / 64
    assert [f.episode for f in mixed.failures] == [5]
    # pairs are matched by seed, not by position
    assert judge(Beats("base"), mine, list(reversed(theirs))).figures["p"] == 1 / 64


def test_beats_by_time_is_the_sign_test_with_failures_never_finishing() -> None:
    mine = rows("sssst", [100.0, 100.0, 100.0, 100.0, 0.0])
    theirs = rows("ssstt", [150.0, 150.0, 90.0, 0.0, 0.0])  # faster 3 (one where they failed), slower 1, tie 1
    result = judge(Beats("base", by="time"), mine, theirs)
    assert (result.figures["wins"], result.figures["losses"]) == (3, 1)
    assert result.figures["p"] == 5 / 16
    assert not result.passed
    assert [f.episode for f in result.failures] == [2]


def test_reasons_read_as_a_person_would_say_them() -> None:
    assert reason(rows("w")[0]) == "delivered at a wrong office"
    hung = "ControllerCrash: mailsim: stopped node drive: thread 'MainThread' ran 1 s without waiting"
    assert reason({"outcome": "error", "error": hung}) == (
        "hung: stopped node drive: it ran 1 s (ros.wall_guard) without waiting on ROS time"
    )
    crash = (
        'ControllerCrash: Traceback (most recent call last): File "/s/team/node.py", line 12, in cb '
        "return 1 / 0 ZeroDivisionError: division by zero"
    )
    assert reason({"outcome": "error", "error": crash}) == "crashed at node.py:12: ZeroDivisionError: division by zero"
    contract = "ContractError: controller 'x': act() returned None; expected an Action"
    assert reason({"outcome": "error", "error": contract}).startswith("broke the contract: controller 'x'")
