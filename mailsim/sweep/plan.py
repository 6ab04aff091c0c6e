"""A sweep's plan: every input checked, the cells' configs built, the spec written down.

:func:`prepare` does all the checking a sweep needs before its first episode, and nothing else: it
reads the map and the controller, parses the grid, builds one config per cell, and checks the output
paths, but it writes no file. Any problem is a one-line :class:`~mailsim.errors.MailsimError`.

Each cell's config is layered as ``mailsim run`` layers one: the defaults and the map's
``defaults:``, then ``--noise``, ``start.at=random`` (unless ``--noise``, ``--set`` or ``--vary`` give
``start.at``), each ``--set``, ``--max-time``, and last the cell's ``--vary`` values. So
:attr:`Plan.reproduce` is a ``mailsim run`` command that replays any row from its seed.
"""

from __future__ import annotations

import hashlib
import shlex
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from mailsim._version import __version__
from mailsim.config import Config, Setting, check_value, lookup, parse_setting
from mailsim.control.registry import ControllerSpec, check_planner
from mailsim.episode import check_targets
from mailsim.errors import ConfigError, OutputError, UsageError, param
from mailsim.files import check_output
from mailsim.frozen import frozen
from mailsim.layers import layered_settings, planner_setting
from mailsim.messages import Event
from mailsim.presets import NOISE_KEYS
from mailsim.record import check_record_folder
from mailsim.sim import World
from mailsim.source import read_text
from mailsim.sweep.backends import check_dask, check_runners
from mailsim.sweep.grid import Grid, format_value, json_value, parse_vary
from mailsim.sweep.plot import check_plot
from mailsim.sweep.table import SUFFIXES, TableFile, pyarrow_available
from mailsim.sweep.worker import Job
from mailsim.task import RandomTargets, Targets
from mailsim.world.bundled import resolve_map

__all__ = ["BATCH_DEFAULT", "Plan", "prepare"]

START_DEFAULT = Setting("start.at", "random", "sweep default")

BATCH_DEFAULT = 16
"""Episodes a worker advances in lock-step where the camera gathers with numpy, unless told otherwise: 16 at a
time share the gather's and the product's per-call overhead (benchmarks/bench_sweep.py measures it). With the
compiled gather a worker steps its episodes one by one whatever the batch
(:func:`~mailsim.sweep.worker.lockstep_pays`)."""


@frozen(eq=False)
class Plan:
    """A checked sweep, ready to run (seed aside: it may come from the table being resumed)."""

    job: Job
    world: World
    grid: Grid
    episodes: int
    table: TableFile
    backend: str
    workers: int
    address: str | None
    plot: Path | None
    spec_base: dict[str, Any]
    """the spec without its seed"""
    run_args: tuple[str, ...]
    """``mailsim run`` arguments shared by every cell"""
    labels: tuple[dict[str, str], ...] = ()
    """each cell's label columns (a grade's ``target`` and ``test``), when the cells are not the grid's"""
    cell_episodes: tuple[int, ...] = ()
    """each cell's episodes, when they differ (a grade's tests); empty: :attr:`episodes` each"""
    seed_cells: tuple[int, ...] = ()
    """each cell's seed key, episode ``e`` taking :func:`~mailsim.sweep.seeds.episode_seed` (root, key, e): cells
    that differ only in their controller (the controller axis of a grade: its targets and baselines on one test)
    share one, so that they meet the same episodes and can be compared pair by pair; empty: each cell's own
    index"""
    seed_secret: bool = False
    """the spec kept beside the table holds the root seed's hash, not the seed (a grader's secret seed)"""
    isolated: bool = False
    """episodes run in worker processes even with one worker, so that a node's parent process holds nothing of
    the command that started it (its command line, the rubric's seeds)"""

    @property
    def cells(self) -> int:
        return len(self.labels) if self.labels else len(self.grid)

    def episodes_in(self, cell: int) -> int:
        return self.cell_episodes[cell] if self.cell_episodes else self.episodes

    def seed_cell(self, cell: int) -> int:
        """The seed key of ``cell``'s episodes."""
        return self.seed_cells[cell] if self.seed_cells else cell

    def values(self, cell: int) -> dict[str, Any]:
        """The cell's label and varied values, as its rows hold them."""
        varied = dict(zip(self.grid.keys, self.grid.values(cell), strict=True)) if len(self.grid.axes) else {}
        return {**(self.labels[cell] if self.labels else {}), **varied}

    @property
    def total(self) -> int:
        return sum(self.episodes_in(cell) for cell in range(self.cells))

    def spec(self, seed: int) -> dict[str, Any]:
        if self.seed_secret:
            return {**self.spec_base, "seed": {"sha256": hashlib.sha256(str(seed).encode()).hexdigest()}}
        return {**self.spec_base, "seed": seed}

    def title(self) -> str:
        """What every cell shares, for the plot's title: the map, the targets, the episodes per cell and the
        noise (``--noise``, else the defaults or the map's own), then any other option the cells all run with.

        Random starts, the sweep's own default, go unsaid.
        """
        args = list(self.run_args)
        given: list[str] = []
        noise = "the map's" if any(s.key in NOISE_KEYS for s in self.world.spec.defaults) else "default"
        i = 0
        while i < len(args):
            flag, value = args[i], args[i + 1]
            i += 2
            if flag == "--deliver":  # its values run to the next option
                while i < len(args) and not args[i].startswith("--"):
                    i += 1
            elif flag == "--noise":
                noise = value
            elif (flag, value) != ("--start", "random") and flag != "--map":
                given += [flag, value]
        targets = self.job.targets
        deliver = str(targets) if isinstance(targets, RandomTargets) else " ".join(map(str, targets))
        head = f"{Path(self.job.map_name).name}: deliver {deliver}, {self.episodes} episodes per cell, noise {noise}"
        return f"{head}\n{shlex.join(given)}" if given else head

    def reproduce(self, cell: int | None = None, seed: int | str = "SEED") -> str:
        """The ``mailsim run`` command that replays an episode of ``cell`` from its ``seed`` column."""
        args = list(self.run_args)
        if cell is not None:
            for key, value in zip(self.grid.keys, self.grid.values(cell), strict=True):
                args += ["--set", f"{key}={format_value(value)}"]
        args += ["--seed", str(seed)]
        return shlex.join(["mailsim", "run", *args])


def prepare(
    *,
    map_path: str | Path,
    targets: Targets,
    episodes: int,
    out: str | Path,
    vary: Sequence[str] = (),
    sets: Sequence[str] = (),
    noise: str | None = None,
    max_time: float | None = None,
    controller: str = "seed",
    planner: str | None = None,
    resume: bool = False,
    backend: str = "local",
    workers: int | None = None,
    address: str | None = None,
    plot: str | Path | None = None,
    batch: int = BATCH_DEFAULT,
    record_failures: str | Path | None = None,
    log_line: Callable[[Event], str | None] | None = None,
) -> Plan:
    """Check every input of a sweep and build its :class:`Plan`; writes nothing."""
    if isinstance(episodes, bool) or not isinstance(episodes, int) or episodes < 1:
        raise UsageError(f"{param('episodes')} {episodes}: expected at least 1 episode per cell")
    n_workers = check_runners(backend, address, workers)
    if isinstance(batch, bool) or not isinstance(batch, int) or batch < 1:
        raise UsageError(f"{param('batch')} {batch}: expected at least 1 episode per batch")

    spec = ControllerSpec.parse(controller)
    spec.make()  # fails here, not in every episode
    source = resolve_map(map_path)
    map_text = read_text(source)  # read once: the world and the spec's hash come from the same bytes
    world = World.from_text(map_text, str(source))
    map_hash = hashlib.sha256(map_text.encode("utf-8")).hexdigest()
    checked = check_targets(world, targets)
    grid = parse_vary(vary)

    user_sets = [*(parse_setting(text) for text in sets), *planner_setting(planner)]
    for setting in user_sets:
        if setting.key in grid.keys:
            varied = f"{param('vary')} {setting.key}; give it in one place"
            if setting.where != param("settings"):  # a flag that sets the key (--planner), named as run names it
                raise ConfigError(f"{setting.where}: {setting.key} is also varied by {varied}")
            raise ConfigError(f"{param('settings')} {setting.key}: also varied by {varied}")
    if max_time is not None and "sim.max_time" in grid.keys:
        raise ConfigError(
            f"{param('max_time')}: sim.max_time is also varied by {param('vary')} sim.max_time; give it in one place"
        )
    base = layered_settings(
        noise=noise, settings=user_sets, max_time=max_time, fallbacks=[START_DEFAULT], given=grid.keys
    )
    start_given = START_DEFAULT not in base
    configs = tuple(_cell_config(world, base, grid, cell) for cell in range(len(grid)))
    for cell, config in enumerate(configs):  # fails here, not in every episode
        check_planner(config, [*world.spec.defaults, *base, *grid.settings(cell)])

    out_path = Path(out)
    check_output(out_path, SUFFIXES, param("out"))
    if out_path.suffix.lower() == ".parquet" and not pyarrow_available():
        raise OutputError(
            "Parquet output needs pyarrow (pip install 'mailsim[parquet]'); or use .csv or .jsonl",
            param="out",
            value=out_path,
        )
    table = TableFile(out_path, grid, ("targets",) if isinstance(checked, RandomTargets) else ())
    if table.exists() and not resume:
        raise OutputError(f"{param('out')} {out_path}: exists; pass {param('resume')} to continue it or remove it")
    plot_path = None if plot is None else Path(plot)
    if plot_path is not None:
        check_output(plot_path, (".png",), param("plot"))
        check_plot()
    if backend == "dask":
        check_dask()
    folder = None if record_failures is None else Path(record_failures)
    if folder is not None:
        check_record_folder(folder, param("record_failures"))

    job = Job(
        map_text=map_text,
        map_name=str(map_path),
        map_sha256=map_hash,
        targets=checked,
        controller=spec.portable().text,
        configs=configs,
        batch=batch,
        record_failures=None if folder is None else str(folder.resolve()),
        log_line=log_line,
    )
    spec_base = {
        "version": __version__,
        "map": {"path": str(map_path), "sha256": map_hash},
        "deliver": str(checked) if isinstance(checked, RandomTargets) else list(checked),
        "episodes": episodes,
        "vary": grid.to_json(),
        "settings": [[s.key, json_value(_checked(s))] for s in base],
        "controller": {"spec": controller, "sha256": spec.sha256()},
    }
    planner_files = _planner_files(configs)
    if planner_files:  # so that a resumed sweep refuses an edited planner file, as it does a controller file
        spec_base["planners"] = planner_files
    deliver = [str(checked)] if isinstance(checked, RandomTargets) else [str(t) for t in checked]
    run_args = ["--map", str(map_path), "--deliver", *deliver]
    if noise:
        run_args += ["--noise", noise]
    for text in sets:
        run_args += ["--set", text]
    if planner is not None:
        run_args += ["--planner", planner]
    if not start_given:
        run_args += ["--start", "random"]
    if max_time is not None:
        run_args += ["--max-time", format_value(float(max_time))]
    if controller != "seed":
        run_args += ["--controller", controller]
    return Plan(
        job=job,
        world=world,
        grid=grid,
        episodes=episodes,
        table=table,
        backend=backend,
        workers=n_workers,
        address=address,
        plot=plot_path,
        spec_base=spec_base,
        run_args=tuple(run_args),
    )


def _planner_files(configs: Sequence[Config]) -> dict[str, str]:
    """The hash of each planner file the cells run (``path/to/file.py:Class``), by the planner as given."""
    hashes: dict[str, str] = {}
    for config in configs:
        planner = config.controller.planner
        if ":" in planner and planner not in hashes:
            digest = ControllerSpec.parse(planner).sha256()
            if digest is not None:
                hashes[planner] = digest
    return hashes


def _cell_config(world: World, base: list[Setting], grid: Grid, cell: int) -> Config:
    return world.config([*base, *grid.settings(cell)])


def _checked(setting: Setting) -> Any:
    return check_value(lookup(setting.key, setting.origin), setting.value, setting.origin)
