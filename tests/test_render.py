"""Episode pictures: what is drawn where, checked against the episode itself.

The replay is checked frame by frame (the robot at its true pose, the camera ahead of it, the trail so
far, belief bars as tall as the belief, the state, targets and events), the GIF against those frames,
and the summary picture by the marks it places. One demo episode serves every test.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from support import GALBRAITH, SMALL_MAP, CliResult

from mailsim.config import apply_settings, parse_setting
from mailsim.control.seed import SeedController
from mailsim.episode import DeliveryRecord, EpisodeResult, Event, run_episode
from mailsim.errors import OutputError, UsageError
from mailsim.render import MapView, Replay, Summary, Timeline, draw_map, frame_times, render_gif, render_png
from mailsim.render import replay as replay_module
from mailsim.render.mapimage import Label, map_labels, overlap, world_to_image
from mailsim.render.marks import BAD, BODY, CAMERA, GOOD, HEADING, INK, STATE_COLOURS, TRAIL
from mailsim.render.panel import BARS_HEIGHT
from mailsim.robot import AXLE_TO_CENTRE, FOOTPRINT
from mailsim.sim import World
from mailsim.world.bundled import bundled_maps
from mailsim.world.generate import generate_map

RGB = tuple[int, int, int]


@pytest.fixture(scope="module")
def demo(galbraith: World) -> EpisodeResult:
    """The README demo: deliver to 7, 9 and 0 from the bottom middle, seed 1 (about 231 s)."""
    return run_episode(galbraith, galbraith.config(), [7, 9, 0], 1, SeedController())


@pytest.fixture(scope="module")
def replay(demo: EpisodeResult, galbraith: World) -> Replay:
    return Replay(demo, galbraith, speedup=20)


def colour_mask(image: Image.Image, colour: RGB) -> np.ndarray:
    """(rows, cols) True where ``image`` has exactly ``colour``."""
    return np.all(np.asarray(image.convert("RGB")) == colour, axis=2)


def near(mask: np.ndarray, centre: tuple[float, float], radius: float) -> np.ndarray:
    """(N, 2) [col, row] of the mask's pixels within ``radius`` of ``centre``."""
    rows, cols = np.nonzero(mask)
    pts = np.column_stack([cols + 0.5, rows + 0.5])
    return pts[np.hypot(*(pts - centre).T) <= radius]


def at(image: Image.Image, xy: tuple[float, float]) -> RGB:
    value = image.convert("RGB").getpixel((math.floor(xy[0]), math.floor(xy[1])))
    assert isinstance(value, tuple)
    return (int(value[0]), int(value[1]), int(value[2]))


def pose_at(result: EpisodeResult, t: float) -> tuple[float, float, float]:
    x, y, th = result.trajectory[round(t / result.dt)]
    return float(x), float(y), float(th)


def ahead(pose: tuple[float, float, float], d: float) -> tuple[float, float]:
    x, y, th = pose
    return x + d * math.cos(th), y + d * math.sin(th)


def with_wrong_colour(result: EpisodeResult, index: int) -> EpisodeResult:
    """``result`` with its ``index``-th measurement marked as a wrong colour."""
    target = result.measurements[index]
    events = tuple(
        dataclasses.replace(e, data={**e.data, "correct": False, "true_colour": "purple"}) if e is target else e
        for e in result.events
    )
    return dataclasses.replace(result, events=events)


def with_wrong_first_delivery(result: EpisodeResult, office: int) -> EpisodeResult:
    """``result`` with its first delivery made at ``office`` (wrongly) instead of its target's."""
    first = result.deliveries[0]
    wrong = dataclasses.replace(first, office=office, correct=False)
    events = tuple(
        Event(e.t, e.kind, wrong.fields()) if e.kind == "delivered" and e.t == first.t else e for e in result.events
    )
    deliveries: tuple[DeliveryRecord, ...] = (wrong, *result.deliveries[1:])
    return dataclasses.replace(result, deliveries=deliveries, events=events, outcome="wrong_delivery")


# --- frame times ---------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("duration", "fps", "speedup", "count"),
    [(230.86, 10, 20, 117), (4.0, 1, 2, 3), (5.0, 1, 2, 4), (0.0, 10, 20, 1), (1.0, 10, 1, 11)],
)
def test_frame_count_is_ceil_of_duration_over_step_plus_one(
    duration: float, fps: float, speedup: float, count: int
) -> None:
    times = frame_times(duration, fps, speedup)
    assert len(times) == count == math.ceil(duration * fps / speedup - 1e-9) + 1
    assert times[0] == 0.0
    assert times[-1] == duration
    assert np.allclose(np.diff(times)[:-1], speedup / fps)


@pytest.mark.parametrize(("fps", "speedup", "name"), [(0, 20, "fps"), (10, -1, "speedup"), (math.inf, 20, "fps")])
def test_frame_rate_and_speedup_must_be_positive(fps: float, speedup: float, name: str) -> None:
    with pytest.raises(UsageError, match=f"^{name}: expected a number > 0"):
        frame_times(10.0, fps, speedup)


# --- the timeline --------------------------------------------------------------------------------------


def test_timeline_reads_belief_and_state_from_the_events(demo: EpisodeResult) -> None:
    timeline = Timeline(demo, 11)
    first, second = demo.measurements[:2]
    assert np.allclose(timeline.belief(first.t - 0.01), np.full(11, 1 / 11))
    assert np.allclose(timeline.belief(first.t), first.data["belief"])
    assert np.allclose(timeline.belief((first.t + second.t) / 2), first.data["belief"])
    assert timeline.state(0.0) == "following"
    assert timeline.state(first.t - 0.5) == "measuring"
    assert timeline.state(demo.deliveries[0].t + 1) == "delivering"
    assert timeline.state(demo.sim_time_s) == "done"
    assert [e.kind for e in timeline.log(first.t)] == ["measured"]
    assert [s.delivered for s in timeline.targets(demo.deliveries[0].t)] == [True, False, False]


def test_rendering_needs_the_trajectory(demo: EpisodeResult, galbraith: World, tmp_path: Path) -> None:
    bare = dataclasses.replace(demo, trajectory=np.empty((0, 3)))
    with pytest.raises(OutputError, match="record_trajectory=True"):
        render_png(bare, galbraith, tmp_path / "x.png")


# --- the replay's map ----------------------------------------------------------------------------------


@pytest.mark.parametrize("t", [0.0, 50.0, 124.0, 230.86], ids=["start", "following", "delivering", "end"])
def test_robot_is_drawn_at_its_true_pose(replay: Replay, demo: EpisodeResult, t: float) -> None:
    frame = replay.frame_at(t)
    view = replay.view
    pose = pose_at(demo, t)
    axle = view.to_image(pose[0], pose[1])
    assert replay.robot_pixel(t) == pytest.approx(axle)
    assert at(frame, axle) == BODY
    centre = view.to_image(*ahead(pose, AXLE_TO_CENTRE))
    half_diagonal = view.meters(math.hypot(*FOOTPRINT) / 2)
    body = near(colour_mask(frame, BODY)[:, : view.size[0]], centre, 1e9)
    assert len(body) > 0.6 * view.meters(FOOTPRINT[0]) * view.meters(FOOTPRINT[1])
    assert np.hypot(*(body - centre).T).max() <= half_diagonal + 1.5, "body colour drawn away from the robot"
    assert np.allclose(body.mean(axis=0), centre, atol=1.5)
    # The heading mark is in front of the axle, along the heading (image rows grow downwards).
    mark = near(colour_mask(frame, HEADING), axle, half_diagonal)
    forward = np.array([math.cos(pose[2]), -math.sin(pose[2])])
    assert (mark.mean(axis=0) - axle) @ forward > view.meters(0.02)


def test_camera_footprint_is_drawn_ahead_of_the_axle(replay: Replay, demo: EpisodeResult) -> None:
    t = 124.0  # turned towards office 7's door, so the footprint is off the line
    frame = replay.frame_at(t)
    pose = pose_at(demo, t)
    centre = replay.view.to_image(*ahead(pose, demo.config.camera.ahead))
    outline = near(colour_mask(frame, CAMERA), centre, replay.view.meters(0.2))
    assert len(outline) > 20
    assert np.allclose(outline.mean(axis=0), centre, atol=2.0)


def test_trail_shows_the_path_driven_so_far(replay: Replay, demo: EpisodeResult) -> None:
    frame = replay.frame_at(100.0)
    driven = replay.view.to_image(*pose_at(demo, 40.0)[:2])
    ahead_of_robot = replay.view.to_image(*pose_at(demo, 150.0)[:2])
    assert at(frame, driven) == TRAIL
    assert at(frame, ahead_of_robot) != TRAIL
    assert at(replay.frame_at(160.0), ahead_of_robot) == TRAIL


def test_delivered_targets_are_badged_green_on_the_map(replay: Replay, demo: EpisodeResult) -> None:
    x, y = replay.view.label_at(7)
    inside_badge = (x - replay.view.meters(0.09) + 3, y)
    t = demo.deliveries[0].t
    assert at(replay.frame_at(t - 1), inside_badge) != GOOD
    assert at(replay.frame_at(t + 1), inside_badge) == GOOD


# --- the replay's panel --------------------------------------------------------------------------------


@pytest.mark.parametrize("index", [None, 1, 4])
def test_belief_bars_are_as_tall_as_the_belief(
    replay: Replay, demo: EpisodeResult, galbraith: World, index: int | None
) -> None:
    if index is None:
        t, belief = 5.0, [1 / 11] * 11  # before the first measurement: uniform
    else:
        event = demo.measurements[index]
        t, belief = event.t + 1.0, event.data["belief"]
    bars = replay.bars(t)
    assert [b.p for b in bars] == pytest.approx(belief)
    assert [b.height for b in bars] == [round(p * BARS_HEIGHT) for p in belief]
    frame = np.asarray(replay.frame_at(t))
    for bar, office in zip(bars, galbraith.spec.offices, strict=True):
        colour = galbraith.spec.palette[office.colour]
        column = frame[bar.top - 5 : bar.bottom + 5, math.floor(bar.centre)]
        drawn = int(np.all(column == colour, axis=1).sum())
        assert drawn == bar.height, f"office {office.id}: {drawn} px drawn for p = {bar.p:.3f}"


def test_panel_shows_the_controller_state(replay: Replay, demo: EpisodeResult) -> None:
    left, top = replay.panel.box[:2]
    chip = (left + 17, top + 88)
    first = demo.measurements[0]
    assert at(replay.frame_at(1.0), chip) == STATE_COLOURS["following"]
    assert at(replay.frame_at(first.t - 1.0), chip) == STATE_COLOURS["measuring"]
    assert at(replay.frame_at(demo.deliveries[0].t + 1.0), chip) == STATE_COLOURS["delivering"]


def test_panel_marks_the_office_under_the_robot(replay: Replay, demo: EpisodeResult, galbraith: World) -> None:
    t = demo.measurements[3].t
    x, y, _ = pose_at(demo, t)
    office = galbraith.office_under(x, y)
    assert office is not None
    frame = replay.frame_at(t)
    marked = [k for k in range(11) if at(frame, (replay.panel.slot_centre(k), replay.panel.robot_y + 2)) == BODY]
    assert marked == [office]
    assert galbraith.office_under(*pose_at(demo, 20.0)[:2]) is None
    off = replay.frame_at(20.0)
    assert not any(at(off, (replay.panel.slot_centre(k), replay.panel.robot_y + 2)) == BODY for k in range(11))


def test_panel_badges_targets_and_flags_a_wrong_delivery(demo: EpisodeResult, galbraith: World) -> None:
    wrong = with_wrong_first_delivery(demo, office=6)
    right_replay, wrong_replay = Replay(demo, galbraith), Replay(wrong, galbraith)
    panel = right_replay.panel

    def badge_colour(replay: Replay, office: int, t: float) -> RGB:
        return at(replay.frame_at(t), (panel.slot_centre(office) - 5, panel.id_y))

    t = demo.deliveries[0].t
    assert badge_colour(right_replay, 7, t - 1) != GOOD
    assert badge_colour(right_replay, 7, t + 1) == GOOD
    assert badge_colour(wrong_replay, 7, t + 1) != GOOD
    assert badge_colour(wrong_replay, 6, t + 1) == BAD
    assert badge_colour(right_replay, 6, t + 1) != BAD


def test_event_list_flags_a_wrong_colour(demo: EpisodeResult, galbraith: World) -> None:
    wrong = with_wrong_colour(demo, 1)
    t = demo.measurements[1].t + 1.0
    replay = Replay(wrong, galbraith)
    left, _, right, bottom = replay.panel.box
    events = slice(replay.panel.events_y, bottom), slice(left, right)
    assert colour_mask(Replay(demo, galbraith).frame_at(t), BAD)[events].sum() == 0
    assert colour_mask(replay.frame_at(t), BAD)[events].sum() > 20
    assert colour_mask(replay.frame_at(demo.measurements[1].t - 1.0), BAD)[events].sum() == 0


# --- files ---------------------------------------------------------------------------------------------


def test_gif_has_the_stated_frames_and_shows_the_replay(demo: EpisodeResult, galbraith: World, tmp_path: Path) -> None:
    path = tmp_path / "replay.gif"
    n = render_gif(demo, galbraith, path, fps=1, speedup=60)
    assert n == math.ceil(demo.sim_time_s / 60) + 1 == 5
    reference = Replay(demo, galbraith, speedup=60, frame_step=60)
    with Image.open(path) as gif:
        assert gif.n_frames == n
        assert gif.size == reference.size
        assert gif.info["loop"] == 0
        gif.seek(2)
        assert gif.info["duration"] == 1000
        frame = gif.convert("RGB")
    expected = reference.frame_at(120.0)
    assert at(frame, reference.robot_pixel(120.0)) == BODY
    # The palette keeps every drawn colour exact; other pixels (anti-aliased edges and text) move to a
    # near colour, which may be one of those.
    for colour in (BODY, CAMERA, TRAIL, GOOD, *galbraith.spec.palette.values()):
        assert not (colour_mask(expected, colour) & ~colour_mask(frame, colour)).any(), colour
    error = np.abs(np.asarray(frame).astype(int) - np.asarray(expected)).max(axis=2)
    assert (error > 16).mean() < 0.002


def test_mp4_needs_the_video_extra(
    demo: EpisodeResult, galbraith: World, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(replay_module, "video_writer_available", lambda: False)
    path = tmp_path / "replay.mp4"
    with pytest.raises(OutputError, match=r"\.mp4 needs the 'video' extra: pip install 'mailsim\[video\]'"):
        render_gif(demo, galbraith, path)
    assert not path.exists()


def test_mp4_replay_has_the_frames_and_rate_asked_for(demo: EpisodeResult, galbraith: World, tmp_path: Path) -> None:
    imageio = pytest.importorskip("imageio.v2", reason="the video extra is not installed")
    path = tmp_path / "replay.mp4"
    frames = render_gif(demo, galbraith, path, fps=5, speedup=60)
    reader = imageio.get_reader(path)
    try:
        assert reader.count_frames() == frames == math.ceil(demo.sim_time_s * 5 / 60) + 1
        assert reader.get_meta_data()["fps"] == 5
        first = reader.get_data(0)
    finally:
        reader.close()
    width, height = Replay(demo, galbraith).size
    assert first.shape[:2] == (height + -height % 16, width + -width % 16)  # padded to whole 16-pixel blocks


@pytest.mark.parametrize(
    ("render", "name", "expected"),
    [(render_gif, "x.png", ".gif, .mp4"), (render_png, "x.gif", ".png"), (render_png, "x", ".png")],
)
def test_output_suffix_is_checked(
    render: Callable[..., object], name: str, expected: str, demo: EpisodeResult, galbraith: World, tmp_path: Path
) -> None:
    with pytest.raises(OutputError, match=f"unsupported extension .*; expected {expected}$"):
        render(demo, galbraith, tmp_path / name)


def test_pictures_get_the_usual_file_mode(demo: EpisodeResult, galbraith: World, tmp_path: Path) -> None:
    path = tmp_path / "summary.png"
    render_png(demo, galbraith, path)
    plain = tmp_path / "plain"
    plain.write_bytes(b"")
    assert path.stat().st_mode & 0o777 == plain.stat().st_mode & 0o777


def test_unwritable_output_is_an_output_error(demo: EpisodeResult, galbraith: World, tmp_path: Path) -> None:
    with pytest.raises(OutputError, match=r"folder .* does not exist"):
        render_png(demo, galbraith, tmp_path / "missing" / "x.png")
    (tmp_path / "taken.png").mkdir()
    with pytest.raises(OutputError, match="is a directory"):
        render_png(demo, galbraith, tmp_path / "taken.png")


def test_summary_png_marks_path_measurements_deliveries_and_confidence(
    demo: EpisodeResult, galbraith: World, tmp_path: Path
) -> None:
    path = tmp_path / "summary.png"
    render_png(demo, galbraith, path)
    summary = Summary(demo, galbraith)
    with Image.open(path) as png:
        assert png.format == "PNG"
        image = png.convert("RGB")
    assert image.size == summary.size
    assert at(image, summary.view.to_image(*pose_at(demo, 100.0)[:2])) == TRAIL
    assert len(summary.marks) == len(demo.measurements) == 11
    for mark in summary.marks:
        assert mark.colour == galbraith.spec.palette[mark.event.data["colour"]]
        assert at(image, mark.centre) == mark.colour
        assert at(image, (mark.centre[0] + mark.radius + 1.5, mark.centre[1])) != BAD
    for m in demo.measurements:
        assert at(image, summary.plot.point(m.t, m.data["confidence"])) == galbraith.spec.palette[m.data["colour"]]
    for target in (7, 9, 0):
        x, y = summary.view.label_at(target)
        assert at(image, (x - summary.view.meters(0.09) + 3, y)) == GOOD


def test_summary_flags_wrong_colours_and_deliveries(demo: EpisodeResult, galbraith: World) -> None:
    result = with_wrong_first_delivery(with_wrong_colour(demo, 2), office=6)
    summary = Summary(result, galbraith)
    image = summary.image()
    flagged = [m for m in summary.marks if not m.correct]
    assert [m.event.t for m in flagged] == [demo.measurements[2].t]
    ring = (flagged[0].centre[0] + flagged[0].radius + 1.5, flagged[0].centre[1])
    assert at(image, ring) == BAD
    x, y = summary.view.label_at(6)
    assert at(image, (x - summary.view.meters(0.09) + 3, y)) == BAD


def test_small_map_renders_too(write_map: Callable[..., Path], tmp_path: Path) -> None:
    world = World.load(write_map(SMALL_MAP))
    config = apply_settings(world.config(), [parse_setting("sim.max_time=40")])
    result = run_episode(world, config, [2], 3, SeedController())
    replay = Replay(result, world)
    frame = replay.frame_at(30.0)
    assert at(frame, replay.robot_pixel(30.0)) == BODY
    assert len(replay.bars(30.0)) == 4
    assert render_gif(result, world, tmp_path / "small.gif", fps=2, speedup=20) == 5
    render_png(result, world, tmp_path / "small.png")


# --- the map picture -----------------------------------------------------------------------------------


def test_map_view_agrees_with_the_floor_transform(galbraith: World) -> None:
    view = MapView.full(galbraith, 0.5)
    for x, y in [(0.0, 0.0), (4.6, 1.2), (2.3, 4.6)]:
        assert view.to_image(x, y) == pytest.approx(world_to_image(galbraith, x, y, 0.5))
    fit = MapView.fit(galbraith, 600)
    assert max(fit.size) == 600
    assert fit.to_image(0.0, 4.6) == pytest.approx((fit.meters(0.35), fit.meters(0.35)))


def test_render_command_still_draws_the_map(cli: Callable[..., CliResult], galbraith: World, tmp_path: Path) -> None:
    out = tmp_path / "map.png"
    done = cli("render", "--map", GALBRAITH, "--out", out)
    assert done.code == 0, done.err
    with Image.open(out) as png:
        drawn = np.asarray(png.convert("RGB"))
    assert drawn.shape[:2] == galbraith.floor.shape
    assert np.array_equal(drawn, np.asarray(draw_map(galbraith, start_at=0.5)))


def test_a_run_without_render_never_loads_the_drawing_code() -> None:
    code = (
        "import sys; from mailsim.cli import main; "
        f"code = main(['run', '--map', {str(GALBRAITH)!r}, '--deliver', '7', '--seed', '1', '-q', '--max-time', '5']); "
        "print(code, 'mailsim.render' in sys.modules)"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.splitlines()[-1] == "1 False"


# --- what pictures say about the controller, and how they end ------------------------------------------


class _Away:
    """Curves off the line and off the map's right-hand side in 5 s (from office 2.5); no threshold."""

    def reset(self, ctx: object) -> None:
        pass

    def act(self, reading: object, t: float) -> object:
        from mailsim.messages import Action

        return Action(0.2, -0.3)


@pytest.fixture(scope="module")
def away(galbraith: World) -> EpisodeResult:
    config = apply_settings(galbraith.config(), [parse_setting("start.at=2.5")])
    return run_episode(galbraith, config, [7], 0, _Away())  # type: ignore[arg-type]


def dashed_row(image: Image.Image, summary: Summary, p: float) -> int:
    """INK pixels on the plot's row of belief ``p``."""
    left, _, right, _ = summary.plot.box
    y = math.floor(summary.plot.point(0, p)[1])
    row = np.asarray(image)[y, math.ceil(left) + 1 : math.floor(right) - 1]
    return int(np.all(row == INK, axis=1).sum())


def test_the_threshold_drawn_is_the_controllers(galbraith: World, demo: EpisodeResult, away: EpisodeResult) -> None:
    from examples.eager_planner import EagerController  # a planner delivering at 0.8

    eager = run_episode(galbraith, galbraith.config(), [7, 9, 0], 7, EagerController())
    assert (demo.delivery_confidence, eager.delivery_confidence, away.delivery_confidence) == (0.92, 0.8, None)
    assert Replay(eager, galbraith).panel.threshold == 0.8
    assert Replay(away, galbraith).panel.threshold is None
    # A dashed line has over a hundred dark pixels on its row; the belief's step line crosses a row in a few.
    drawn, seed = Summary(eager, galbraith), Summary(demo, galbraith)
    assert dashed_row(seed.image(), seed, 0.92) > 100
    assert dashed_row(drawn.image(), drawn, 0.8) > 100
    assert dashed_row(drawn.image(), drawn, 0.92) < 10
    bare = Summary(away, galbraith)
    assert dashed_row(bare.image(), bare, 0.92) < 10


def test_leaving_the_map_stays_on_the_map_is_marked_and_the_last_frame_shows_it(
    galbraith: World, away: EpisodeResult
) -> None:
    assert away.outcome == "left_map"
    replay = Replay(away, galbraith)
    last = replay.frame_at(away.sim_time_s)
    w, h = replay.view.size
    x, y = replay.view.to_image(*away.trajectory[-1, :2])
    assert x > w  # the robot ended beside the map, where the panel is: it is not drawn there
    beside = np.asarray(last)[round(y) - 40 : round(y) + 40, w : w + 100]
    assert not np.all(beside == BODY, axis=2).any()
    left, top = replay.panel.box[:2]
    assert at(last, (left + 17, top + 88)) == BAD  # the state chip says the outcome
    spot = (min(max(x, 14), w - 14), min(max(y, 14), h - 14))
    assert len(near(colour_mask(last, BAD), spot, 10)) > 20  # the cross where it left
    summary = Summary(away, galbraith)
    image = summary.image()
    beside = np.asarray(image)[round(y) - 40 : round(y) + 40, w : w + 100]
    assert not np.all(beside == BODY, axis=2).any()
    assert len(near(colour_mask(image, BAD), spot, 10)) > 20


def test_every_replay_ends_on_its_outcome(replay: Replay, demo: EpisodeResult) -> None:
    left, top = replay.panel.box[:2]
    wide = (left + 14 + 110, top + 80)  # inside the chip "ended: success", right of "delivering"'s
    assert at(replay.frame_at(demo.sim_time_s), wide) == GOOD
    assert at(replay.frame_at(demo.sim_time_s - 1), wide) != GOOD


def test_the_summary_plots_the_belief_in_the_true_office(demo: EpisodeResult, galbraith: World) -> None:
    summary = Summary(demo, galbraith)
    image = summary.image()
    first, last = demo.measurements[0], demo.measurements[-1]
    for m in (first, last):
        p = m.data["belief"][m.data["true_office"]]
        x, y = summary.plot.point(m.t + 8.0, p)  # the step line after the measurement, past its disc
        assert at(image, (x, y)) == GOOD or at(image, (x, y + 1)) == GOOD


def test_render_grid_shows_metres_a_scale_bar_and_office_points(
    cli: Callable[..., CliResult], galbraith: World, tmp_path: Path
) -> None:
    plain, gridded = tmp_path / "plain.png", tmp_path / "grid.png"
    assert cli("render", "--map", GALBRAITH, "--out", plain).code == 0
    assert cli("render", "--map", GALBRAITH, "--out", gridded, "--grid").code == 0
    with Image.open(plain) as a, Image.open(gridded) as b:
        before, after = a.convert("RGB"), b.convert("RGB")
    view = MapView.full(galbraith)
    from mailsim.render.mapimage import GRID, GRID_MAJOR

    col = math.floor(view.to_image(2.0, 0.0)[0])  # the x = 2 m line, down the empty middle of the loop
    middle = view.to_image(2.0, 2.3)[1]
    assert at(after, (col + 0.5, middle)) == GRID_MAJOR
    assert at(before, (col + 0.5, middle)) != GRID_MAJOR
    assert at(after, (math.floor(view.to_image(2.5, 0.0)[0]) + 0.5, middle)) == GRID
    bar = np.asarray(after)[round(view.size[1] - 14)]
    dark = np.flatnonzero(np.all(bar == (40, 40, 40), axis=1))
    assert dark.max() - dark.min() == pytest.approx(view.meters(1.0), abs=3)  # the 1 m scale bar
    x, y, _ = galbraith.spec.loop.at(galbraith.spec.offices[3].s)
    c, r = view.to_image(x, y)
    assert at(after, (c + 3, r)) == (40, 40, 40)  # the cross at office 3's centre


@pytest.mark.parametrize("scale", [1.0, 0.5])
@pytest.mark.parametrize("name", ["galbraith", "l-building", "generated"])
def test_render_grid_writes_no_text_over_other_text(name: str, scale: float, tmp_path: Path) -> None:
    # an office's [x, y] drawn to the right of its patch overprinted an id drawn there (galbraith 8, 9, 10),
    # and the top edge's "0 m" the title
    if name == "generated":
        path = tmp_path / "m.yaml"
        path.write_text(generate_map(offices=20, colours=5, seed=3, name="m"), encoding="utf-8")
        world = World.load(path)
    else:
        world = World.load(bundled_maps()[name])
    view = MapView.full(world, scale)
    labels = map_labels(view, grid=True)
    for a, b in itertools.combinations(labels, 2):
        assert not overlap(a.box, b.box), (a.text, b.text)
    w, h = view.size
    for left, top, right, bottom in (label.box for label in labels):  # all inside the picture
        assert min(left, top) >= 0
        assert right <= w
        assert bottom <= h
    texts = [label.text for label in labels]
    spec = world.spec
    for office in spec.offices:  # every id and every centre is there
        x, y, _ = spec.loop.at(office.s)
        assert str(office.id) in texts
        assert f"[{x:.2f}, {y:.2f}]" in texts
    assert sum(t.endswith(" m") for t in texts) >= 6  # metres along both edges, and the scale bar's
    assert np.array_equal(np.asarray(draw_map(world, scale=scale, grid=True)), _drawn(view, labels))


def _drawn(view: MapView, labels: list[Label]) -> np.ndarray:
    """The grid picture drawn from its parts: the floor, the grid's lines, then the labels over them."""
    from PIL import ImageDraw

    from mailsim.render.mapimage import draw_grid

    image = view.floor_image()
    draw = ImageDraw.Draw(image)
    draw_grid(draw, view)
    for label in labels:
        label.draw(draw)
    return np.asarray(image)


def test_sigterm_while_rendering_leaves_no_file_and_exits_143(tmp_path: Path) -> None:
    # `timeout`, a CI runner or a batch scheduler stop a command with SIGTERM: the half-written picture goes
    import os
    import signal
    import time

    out = tmp_path / "long.gif"
    command = [sys.executable, "-m", "mailsim", "run", "--map", str(GALBRAITH), "--deliver", "7", "9", "0"]
    proc = subprocess.Popen(
        [*command, "--seed", "1", "--render", str(out), "-q"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        preexec_fn=lambda: signal.signal(signal.SIGTERM, signal.SIG_DFL),
    )
    try:
        deadline = time.monotonic() + 120
        while not any(p.name.startswith(".long.gif.") for p in tmp_path.iterdir()):  # the picture is being written
            assert proc.poll() is None, "the run ended before its picture was begun"
            assert time.monotonic() < deadline
            time.sleep(0.005)
        os.kill(proc.pid, signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert (proc.returncode, err.decode()) == (143, "mailsim: terminated\n")
    assert list(tmp_path.iterdir()) == []


def test_a_long_controller_name_is_cut_in_the_middle_to_fit_the_panel() -> None:
    from PIL import ImageDraw

    from mailsim.render.mapimage import font
    from mailsim.render.summary import fitted

    draw, face = ImageDraw.Draw(Image.new("RGB", (10, 10))), font(13)
    line = "controller ros:/home/student/ROS project/catkin_ws/src/mail/scripts/node_2022.py"
    cut = fitted(draw, line, face, 250)
    assert draw.textlength(cut, font=face) <= 250 < draw.textlength(line, font=face)
    assert cut.startswith("controller ros")
    assert cut.endswith("node_2022.py")
    assert "…" in cut
    assert fitted(draw, "controller seed", face, 250) == "controller seed"


class _Drawn:
    """What a drawing call list did: its texts, and how many of its lines were the plot's thick peak line."""

    def __init__(self) -> None:
        self.texts: list[str] = []
        self.thick = 0

    def text(self, xy: object, text: str, **kwargs: object) -> None:
        self.texts.append(text)

    def line(self, xy: object, fill: object = None, width: int = 1) -> None:
        self.thick += width == 4

    def rectangle(self, *args: object, **kwargs: object) -> None:
        pass

    ellipse = polygon = rectangle


def test_the_belief_panel_of_a_controller_that_reported_no_belief_says_so(
    demo: EpisodeResult, galbraith: World
) -> None:
    from mailsim.render.summary import ConfidencePlot

    plot = ConfidencePlot((0, 0, 300, 100), demo.sim_time_s)
    believed, unsaid = _Drawn(), _Drawn()
    plot.draw(believed, demo, galbraith)  # type: ignore[arg-type]
    plot.draw(
        unsaid, dataclasses.replace(demo, events=tuple(e for e in demo.events if e.kind != "measured")), galbraith
    )  # type: ignore[arg-type]
    assert believed.thick == 1
    assert "the controller reported no belief" not in believed.texts
    assert unsaid.thick == 0
    assert "the controller reported no belief" in unsaid.texts
