"""Recording an episode as a ROS bag that Foxglove, Lichtblick, PlotJuggler, ``ros2 bag``, rqt_bag and RViz open.

A :class:`Recording` observes an :class:`~mailsim.episode.Episode` (its ``observer``): it keeps the frames,
events and messages as they happen (:mod:`~mailsim.record.observe`) and changes nothing. Once the episode is
over, :func:`write_record` turns what it kept into standard ROS messages (:mod:`~mailsim.record.topics`,
:mod:`~mailsim.record.markers`) with rosbags' typestores (:mod:`~mailsim.record.store`), the frame topics'
packed straight into their bytes (:mod:`~mailsim.record.wire`), and writes them (:mod:`~mailsim.record.bag`):
``NAME.mcap`` a ROS 2 bag directory ``NAME/``, ``NAME.bag`` a ROS 1 bag. Writing needs the ``record`` extra
(rosbags); :func:`check_record` refuses a path before any episode runs.

>>> from mailsim import SeedController, World
>>> from mailsim.episode import run_episode
>>> world = World.load("galbraith")
>>> recording = Recording(world, world.config())
>>> result = run_episode(world, world.config(), [7], seed=1, controller=SeedController(), observer=recording)
>>> frames = recording.kept_frames()  # at the camera's 8 Hz, each on the first step at or after k / 8 s
>>> [frame.t for frame in frames[:3]], frames[-1].t == result.sim_time_s
([0.0, 0.14, 0.26], True)
"""

from __future__ import annotations

import importlib.util
from pathlib import Path
from typing import TYPE_CHECKING

from mailsim.errors import OutputError
from mailsim.files import check_output
from mailsim.record.observe import Recording

if TYPE_CHECKING:
    from mailsim.record.bag import Written

__all__ = ["RECORD_SUFFIXES", "Recording", "check_record", "check_record_folder", "recorder_available", "write_record"]

RECORD_SUFFIXES = (".mcap", ".bag")
"""``.mcap``: a ROS 2 bag (MCAP storage, in a bag directory); ``.bag``: a ROS 1 bag"""


def recorder_available() -> bool:
    """Whether rosbags (the ``record`` extra) is installed."""
    return importlib.util.find_spec("rosbags") is not None


def bag_path(path: Path) -> Path:
    """Where ``path`` puts its bag: ``NAME/`` for ``NAME.mcap`` (a ROS 2 bag directory), the file for a ``.bag``.

    >>> bag_path(Path("runs/ep1.mcap")), bag_path(Path("ep1.bag"))
    (PosixPath('runs/ep1'), PosixPath('ep1.bag'))
    """
    return path.with_suffix("") if path.suffix.lower() == ".mcap" else path


def check_record(path: Path, what: str = "") -> None:
    """Refuse, before any episode runs, a recording ``path`` that cannot be written (``what`` names its option).

    Raises:
        OutputError: not ``.mcap`` or ``.bag``; the ``record`` extra missing; a folder that does not exist or
            cannot be written; for ``NAME.mcap``, a ``NAME`` that is a file, or a folder holding more than an
            earlier recording (which is replaced).
    """
    name = f"{what} {path}" if what else str(path)
    suffix = path.suffix.lower()
    if suffix not in RECORD_SUFFIXES:
        raise OutputError(
            f"{name}: unsupported extension {path.suffix or '(none)'!r}; "
            "expected .mcap (a ROS 2 bag) or .bag (a ROS 1 bag)"
        )
    if not recorder_available():
        raise OutputError(f"{name}: writing a recording needs the 'record' extra: pip install 'mailsim[record]'")
    check_output(path, RECORD_SUFFIXES, what)
    bag = bag_path(path)
    if suffix == ".mcap" and bag.exists():
        if not bag.is_dir():
            raise OutputError(f"{name}: {bag} is a file; a ROS 2 bag is a folder of that name")
        others = sorted(p.name for p in bag.iterdir() if p.name not in {"metadata.yaml", f"{bag.name}.mcap"})
        if others:
            raise OutputError(
                f"{name}: folder {str(bag)!r} holds more than a recording ({', '.join(others[:3])}"
                f"{', ...' if len(others) > 3 else ''}); record elsewhere or remove it"
            )


def check_record_folder(folder: Path, what: str = "") -> None:
    """Refuse, before any episode runs, a folder that recordings cannot be written in (made if missing).

    Raises:
        OutputError: the ``record`` extra missing; a file of that name; a folder (or, for one still to be made,
            its parent) that does not exist or cannot be written.
    """
    name = f"{what} {folder}" if what else str(folder)
    if not recorder_available():
        raise OutputError(f"{name}: writing a recording needs the 'record' extra: pip install 'mailsim[record]'")
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"{name}: is a file; expected a folder for the recordings")
    # a recording's own check, on a name in the folder (or, for a folder still to be made, the folder's parent)
    probe = folder / "recording.mcap" if folder.is_dir() else folder.with_name(f"{folder.name}.mcap")
    try:
        check_output(probe, RECORD_SUFFIXES)
    except OutputError as exc:
        raise OutputError(f"{name}: {str(exc).partition(': ')[2]}") from None


def write_record(recording: Recording, path: Path, what: str = "") -> Written:
    """Write ``recording`` to ``path`` (``.mcap`` or ``.bag``; see the module's description); what was written.

    Raises:
        OutputError: it cannot be written there.
    """
    from mailsim.record.bag import write_bag

    return write_bag(recording, path, what)
