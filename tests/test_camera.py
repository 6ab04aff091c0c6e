"""The synthetic downward camera on the shipped map: noise-free views, then each noise source."""

from __future__ import annotations

import itertools
import math
import shutil

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import mailsim.camera as camera_module
from mailsim.camera import IMAGE_WIDTH, Camera, CameraNoise, CameraReading
from mailsim.config import CameraConfig
from mailsim.rng import Gaussian, Uniform
from mailsim.sim import World

PX_PER_M = IMAGE_WIDTH / 0.24
"""Image columns per metre across the footprint (640 columns over the 0.24 m default width)."""

LINE_GREY = 255 * (1 - 0.03 / 0.24)
"""Mean of a view with the 3 cm black line across the 24 cm footprint: 223.125."""

# Poses (axle x, y, heading) on the shipped map, with the footprint 0.10-0.20 m ahead of the axle.
ON_LINE = (2.3, 0.0, 0.0)  # bottom side, between offices 0 (x 0.95-1.45) and 1 (x 3.15-3.65)
BARE_FLOOR = (2.3, 0.5, 0.0)  # inside the loop, nothing in view
IN_YELLOW = (1.05, 0.0, 0.0)  # footprint x 1.15-1.25 inside office 0


def noise(seed: int, gain: float = 1.0) -> CameraNoise:
    """Independent streams for each noise kind, all from ``seed``."""
    rgb, line, dropout, patch = (np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(4))
    return CameraNoise(
        gain=gain, rgb=Gaussian(rgb), line=Gaussian(line), dropout=Uniform(dropout), patch=Gaussian(patch)
    )


def quiet(**changes: float) -> CameraConfig:
    """A camera config with every noise source off, then ``changes``."""
    base = {"rgb_noise": 0.0, "line_noise": 0.0, "line_dropout": 0.0, "gain_noise": 0.0, "patch_noise": 0.0}
    return CameraConfig(**{**base, **changes})


@pytest.fixture(scope="module")
def camera(galbraith: World) -> Camera:
    return Camera(galbraith.floor, CameraConfig())


# --- the noise-free view ------------------------------------------------------------------------------


def test_centred_on_a_straight_line(camera: Camera) -> None:
    r, g, b, col = camera.sample(*ON_LINE)
    assert pytest.approx(223.1, abs=0.05) == LINE_GREY  # the seed's ~223
    assert (r, g, b) == pytest.approx((223.1, 223.1, 223.1), abs=0.5)
    assert (r, g, b) == pytest.approx((LINE_GREY,) * 3, abs=1e-3)
    assert col == pytest.approx(320.0, abs=0.01)


@settings(max_examples=40, deadline=None)
@given(d=st.floats(-0.1, 0.1), x=st.floats(1.5, 2.9))
def test_line_column_moves_with_the_lateral_offset(camera: Camera, d: float, x: float) -> None:
    # The robot d metres to the right of the line (y = -d) sees the line d metres to its left.
    r, g, b, col = camera.sample(x, -d, 0.0)
    assert col == pytest.approx(320.0 - d * PX_PER_M, abs=1.0)
    assert (r, g, b) == pytest.approx((LINE_GREY,) * 3, abs=1e-3)


def test_line_to_the_left_is_a_smaller_column(camera: Camera) -> None:
    left = camera.sample(2.3, -0.03, 0.0)[3]  # line 3 cm to the robot's left
    right = camera.sample(2.3, 0.03, 0.0)[3]
    assert left == pytest.approx(320 - 0.03 * PX_PER_M, abs=1.0)
    assert right == pytest.approx(320 + 0.03 * PX_PER_M, abs=1.0)
    assert left < 320 < right


@pytest.mark.parametrize(
    ("pose", "expected"),
    [
        ((2.3, -0.03, math.pi), 320 + 0.03 * PX_PER_M),  # heading -x: y = -0.03 puts the line on the right
        ((4.63, 1.7, math.pi / 2), 320 - 0.03 * PX_PER_M),  # right side heading +y: the line is to the left
        ((0.0, 3.0, -math.pi / 2), 320.0),  # left side heading -y
    ],
    ids=["bottom-backwards", "right-side", "left-side-backwards"],
)
def test_line_column_follows_the_heading(camera: Camera, pose: tuple[float, float, float], expected: float) -> None:
    assert camera.sample(*pose)[3] == pytest.approx(expected, abs=1.0)


def test_line_near_the_edge_of_view_and_beyond(camera: Camera) -> None:
    edge = camera.sample(2.3, -0.12, 0.0)  # line centre at the left edge of the footprint
    assert 0 < edge[3] < 40
    assert camera.sample(2.3, -0.14, 0.0) == (255.0, 255.0, 255.0, -1.0)
    assert camera.sample(2.3, 0.14, 0.0) == (255.0, 255.0, 255.0, -1.0)


def test_no_line_on_bare_floor(camera: Camera) -> None:
    assert camera.sample(*BARE_FLOOR) == (255.0, 255.0, 255.0, -1.0)


@pytest.mark.parametrize("x", [0.87, 1.05, 1.23], ids=["entering", "middle", "leaving"])
def test_inside_an_office_reads_its_code_and_no_line(camera: Camera, galbraith: World, x: float) -> None:
    r, g, b, col = camera.sample(x, 0.0, 0.0)
    assert galbraith.office_under(x + 0.1, 0.0) == galbraith.office_under(x + 0.2, 0.0) == 0
    assert col == -1.0
    assert (r, g, b) == (255.0, 255.0, 0.0)  # yellow


def test_every_office_reads_its_palette_code(camera: Camera, galbraith: World) -> None:
    spec = galbraith.spec
    for office in spec.offices:
        # Axle 0.15 m behind the office centre, facing along the line: the footprint is centred on it.
        x, y, h = spec.loop.at(office.s - 0.15)
        r, g, b, col = camera.sample(x, y, h)
        assert col == -1.0
        # float32 averaging leaves ~1e-5 of rounding on codes like 145 (see the report); colours are exact
        # in the raster itself (test_raster).
        assert (r, g, b) == pytest.approx(spec.palette[office.colour], abs=1e-3)


def test_partly_over_an_office_mixes_colours_and_still_sees_the_line(camera: Camera) -> None:
    r, g, b, col = camera.sample(0.8, 0.0, 0.0)  # footprint x 0.90-1.00, patch starts at 0.95
    assert 0 < b < LINE_GREY < r
    assert g == r  # yellow and the grey line and white floor share red = green
    assert col == pytest.approx(320.0, abs=5.0)


# --- read: the noisy frame ----------------------------------------------------------------------------


def test_noise_free_read_is_the_sample(galbraith: World) -> None:
    cam = Camera(galbraith.floor, quiet())
    cam.reset(noise(1))
    for pose in (ON_LINE, (2.3, -0.05, 0.0), BARE_FLOOR, IN_YELLOW):
        r, g, b, col = cam.sample(*pose)
        reading = cam.read(*pose)
        assert isinstance(reading, CameraReading)
        assert reading.rgb == (r, g, b)
        assert reading.line_idx == (0 if col < 0 else round(col))


def test_rgb_noise_is_the_streams_draws_times_sigma(galbraith: World) -> None:
    cam = Camera(galbraith.floor, quiet(rgb_noise=5.0))
    cam.reset(noise(3))
    expected = noise(3).rgb
    for _ in range(5):
        reading = cam.read(*ON_LINE)
        assert reading.rgb == pytest.approx(tuple(LINE_GREY + 5.0 * expected() for _ in range(3)), abs=1e-3)


def test_rgb_noise_sigma_per_channel(galbraith: World) -> None:
    sigma = 6.0
    cam = Camera(galbraith.floor, quiet(rgb_noise=sigma))
    cam.reset(noise(11))
    frames = np.array([cam.read(*ON_LINE).rgb for _ in range(3000)])
    assert frames.std(axis=0) == pytest.approx([sigma] * 3, rel=0.1)
    assert frames.mean(axis=0) == pytest.approx([LINE_GREY] * 3, abs=0.5)
    # The three channels draw separately: no correlation between them.
    corr = np.corrcoef(frames.T)
    assert np.abs(corr[np.triu_indices(3, 1)]).max() < 0.1


def test_gain_scales_the_whole_view(galbraith: World) -> None:
    cam = Camera(galbraith.floor, quiet())
    cam.reset(noise(0, gain=0.9))
    assert cam.read(*ON_LINE).rgb == pytest.approx((0.9 * LINE_GREY,) * 3, abs=1e-3)
    assert cam.read(*BARE_FLOOR).rgb == pytest.approx((0.9 * 255,) * 3, abs=1e-3)


def test_rgb_is_clipped_to_0_255(galbraith: World) -> None:
    cam = Camera(galbraith.floor, quiet(rgb_noise=300.0))
    cam.reset(noise(5))
    values = np.array([cam.read(*BARE_FLOOR).rgb for _ in range(500)]).ravel()
    assert values.min() == 0.0
    assert values.max() == 255.0
    assert np.mean(values == 255.0) > 0.4  # white floor + symmetric noise: about half clip high
    assert np.mean(values == 0.0) > 0.05
    assert np.any((values > 0) & (values < 255))


def test_line_dropout_probability(galbraith: World) -> None:
    cam = Camera(galbraith.floor, quiet(line_dropout=0.3))
    cam.reset(noise(21))
    idx = np.array([cam.read(*ON_LINE).line_idx for _ in range(4000)])
    assert np.mean(idx == 0) == pytest.approx(0.3, abs=0.03)
    assert set(idx[idx != 0].tolist()) == {320}


@pytest.mark.parametrize(("p", "lost"), [(0.0, 0.0), (1.0, 1.0)], ids=["never", "always"])
def test_line_dropout_extremes(galbraith: World, p: float, lost: float) -> None:
    cam = Camera(galbraith.floor, quiet(line_dropout=p, line_noise=2.0))
    cam.reset(noise(2))
    assert np.mean([cam.read(*ON_LINE).line_idx == 0 for _ in range(500)]) == lost


def test_line_noise_sigma(galbraith: World) -> None:
    cam = Camera(galbraith.floor, quiet(line_noise=8.0))
    cam.reset(noise(8))
    idx = np.array([cam.read(*ON_LINE).line_idx for _ in range(3000)])
    assert idx.std() == pytest.approx(8.0, rel=0.1)
    assert idx.mean() == pytest.approx(320.0, abs=0.6)


@pytest.mark.parametrize(
    ("pose", "sigma"),
    [(ON_LINE, 500.0), ((2.3, -0.12, 0.0), 30.0), ((2.3, 0.12, 0.0), 30.0), (BARE_FLOOR, 500.0)],
    ids=["wild-noise", "near-left-edge", "near-right-edge", "no-line"],
)
def test_line_idx_is_always_an_int_in_0_to_640(
    galbraith: World, pose: tuple[float, float, float], sigma: float
) -> None:
    cam = Camera(galbraith.floor, quiet(line_noise=sigma, line_dropout=0.1))
    cam.reset(noise(13))
    seen = set()
    for _ in range(400):
        idx = cam.read(*pose).line_idx
        assert type(idx) is int
        assert 0 <= idx <= IMAGE_WIDTH
        seen.add(idx)
    if pose == BARE_FLOOR:
        assert seen == {0}
    else:
        assert 0 in seen  # the dropouts
        assert (1 in seen) or (IMAGE_WIDTH in seen)  # the clipped extremes are reached
        assert len(seen) > 10


# --- patch noise: one offset per visit ----------------------------------------------------------------


def purple_pose(galbraith: World, ahead_of_centre: float) -> tuple[float, float, float]:
    """Axle pose on the top side whose footprint centre is ``ahead_of_centre`` past office 5's centre."""
    spec = galbraith.spec
    office = spec.offices[5]
    return spec.loop.at(office.s + ahead_of_centre - 0.15)


def test_patch_noise_is_one_offset_per_visit(galbraith: World) -> None:
    sigma = 20.0
    cam = Camera(galbraith.floor, quiet(patch_noise=sigma))
    cam.reset(noise(4))
    draws = noise(4).patch
    code = galbraith.spec.palette["purple"]
    assert galbraith.spec.offices[5].colour == "purple"

    def visit() -> list[tuple[float, float, float]]:
        before = cam.read(*purple_pose(galbraith, -0.6))  # well before the patch: no office in view
        assert before.rgb == pytest.approx((LINE_GREY,) * 3, abs=1e-3)
        return [cam.read(*purple_pose(galbraith, u)).rgb for u in (-0.1, 0.0, 0.05, 0.1)]  # fully inside

    first, second = visit(), visit()
    offsets = [tuple(sigma * draws() for _ in range(3)) for _ in range(2)]
    for frames, offset in zip((first, second), offsets, strict=True):
        expected = tuple(min(max(c + o, 0.0), 255.0) for c, o in zip(code, offset, strict=True))
        for rgb in frames:
            assert rgb == pytest.approx(expected, abs=1e-3)
    # The two visits got different offsets (red and green are far from the clipping limits).
    assert first[0][:2] != pytest.approx(second[0][:2], abs=1.0)


def test_patch_offset_is_scaled_by_the_patch_in_view(galbraith: World) -> None:
    # Sliding into the patch without leaving it: one offset, weighted by how much of the view is patch.
    sigma = 20.0
    cam = Camera(galbraith.floor, quiet(patch_noise=sigma))
    cam.reset(noise(9))
    z = noise(9).patch
    offset = (sigma * z(), sigma * z())
    plain = Camera(galbraith.floor, quiet())
    weights = []
    for u in np.linspace(-0.32, -0.18, 15):  # the footprint's leading 10 cm crosses the entry edge
        pose = purple_pose(galbraith, float(u))
        r, g, _, _ = plain.sample(*pose)
        reading = cam.read(*pose)
        wr = (reading.rgb[0] - r) / offset[0]
        wg = (reading.rgb[1] - g) / offset[1]
        assert wr == pytest.approx(wg, abs=1e-4)  # the same visit's offset on both channels
        weights.append(wr)
    assert weights[0] == pytest.approx(0.0, abs=1e-6)
    assert weights[-1] == pytest.approx(1.0, abs=1e-6)
    assert all(0.0 <= w <= 1.0 + 1e-6 for w in weights)
    assert all(b >= a - 1e-6 for a, b in itertools.pairwise(weights))
    assert any(0.1 < w < 0.9 for w in weights)


def test_the_cameras_sums_are_exact_integers_so_readings_do_not_depend_on_blas(galbraith: World) -> None:
    # Table entries and weights are integers, so the matrix product's sums are exact in any order.
    camera = Camera(galbraith.floor, CameraConfig())
    rng = np.random.default_rng(5)
    covers = []
    for _ in range(50):
        s = float(rng.uniform(0, galbraith.spec.loop.length))
        x, y, heading = galbraith.spec.loop.at(s)
        sums, moment = camera._gather(x + rng.normal(0, 0.03), y + rng.normal(0, 0.03), heading + rng.normal(0, 0.3))
        assert all(float(v).is_integer() for v in [*sums, moment])
        covers.append(sums[3])
    assert sum(c > 0 for c in covers) > 25  # most see the line: the moments are not all trivially zero


def test_rotating_the_footprint_is_exact_so_no_cpu_can_round_it_differently(galbraith: World) -> None:
    # Offsets in 1/1024 pixel and a rotation in 2**-30 make every product of the complex multiply an
    # exact double, so fused and unfused multiply-adds agree to the bit.
    camera = Camera(galbraith.floor, CameraConfig())
    grid = camera._grid
    assert np.all(np.abs(grid.real * 1024) < 2**22)
    assert np.all(np.abs(grid.imag * 1024) < 2**22)
    assert np.array_equal(np.round(grid.real * 1024), grid.real * 1024)
    assert np.array_equal(np.round(grid.imag * 1024), grid.imag * 1024)
    q = 2.0**30
    for theta in np.linspace(-4, 4, 97):
        c, s = round(math.cos(theta) * q) / q, round(math.sin(theta) * q) / q
        z = grid * complex(c, -s)
        assert np.array_equal(z.real, grid.real * c + grid.imag * s)
        assert np.array_equal(z.imag, grid.imag * c - grid.real * s)


def _poses_near_the_loop(world: World, count: int, seed: int) -> list[tuple[float, float, float]]:
    rng = np.random.default_rng(seed)
    poses = []
    for _ in range(count):
        x, y, heading = world.spec.loop.at(float(rng.uniform(0, world.spec.loop.length)))
        poses.append((x + rng.normal(0, 0.05), y + rng.normal(0, 0.05), heading + rng.uniform(-math.pi, math.pi)))
    return poses


@pytest.mark.skipif(not camera_module.COMPILED, reason="the compiled gather is not built here (no C compiler)")
def test_the_compiled_gather_gives_numpys_sums_to_the_bit(galbraith: World, monkeypatch: pytest.MonkeyPatch) -> None:
    camera = Camera(galbraith.floor, CameraConfig())
    poses = _poses_near_the_loop(galbraith, 3000, seed=8)
    compiled = [camera._gather(*pose) for pose in poses]
    monkeypatch.setattr(camera_module, "_footprint_sums", None)
    with_numpy = [camera._gather(*pose) for pose in poses]
    assert compiled == with_numpy
    assert sum(sums[3] > 0 for sums, _ in compiled) > 1000  # most of them see the line


@pytest.mark.skipif(not camera_module.COMPILED, reason="the compiled gather is not built here (no C compiler)")
def test_the_compiled_gather_refuses_a_footprint_off_the_floor(galbraith: World) -> None:
    camera = Camera(galbraith.floor, CameraConfig())
    with pytest.raises(IndexError, match="falls off the floor table"):
        camera._gather(galbraith.floor.x0 - 1.0, galbraith.floor.y1 - 0.5, 0.0)


@pytest.mark.skipif(shutil.which("cc") is None and shutil.which("gcc") is None, reason="no C compiler here")
def test_with_a_c_compiler_the_install_builds_the_compiled_gather() -> None:
    # setup.py marks the extension optional, so a failed build would only slow every episode down.
    assert camera_module.COMPILED, "_mailsim_camera was not built: see the install's build_ext warnings"
