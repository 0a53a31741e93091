"""The ``workbench`` command.

Every subcommand takes ``--quiet`` (no progress output) and ``--debug`` (show
tracebacks) after its name. Errors are printed as one line on standard error,
``workbench: error: <file>, line <n>, field '<f>': <what>``, with exit status 1
for bad data and 2 for bad usage.
"""

from __future__ import annotations

import functools
import json
import math
import os
import subprocess
import sys
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click
from rich.console import Console
from rich.table import Table

from workbench import __version__
from workbench.errors import SchedulerError, UsageError, WorkbenchError, error_line
from workbench.progress import set_quiet


def _print_table(table: Table) -> None:
    """Print a table; off a terminal, wide enough that no cell is cut."""
    console = Console()
    if not console.is_terminal:
        console = Console(width=max(console.width, 400))
    console.print(table)


def _fail(message: str, code: int) -> None:
    click.echo(f"workbench: error: {message}", err=True)
    sys.exit(code)


def command_options(func: Callable[..., Any]) -> Callable[..., Any]:
    """Add ``--quiet`` and ``--debug`` to a subcommand and turn errors into one line."""

    @click.option("--debug", is_flag=True, help="Show the full traceback of an error.")
    @click.option("--quiet", is_flag=True, help="Print no progress output.")
    @functools.wraps(func)
    def wrapper(*args: Any, quiet: bool, debug: bool, **kwargs: Any) -> Any:
        set_quiet(quiet)
        try:
            return func(*args, **kwargs)
        except WorkbenchError as exc:
            if debug:
                raise
            _fail(str(exc), exc.exit_code)
        except KeyboardInterrupt:
            _fail("interrupted", 130)
        except (click.ClickException, click.exceptions.Exit, SystemExit):
            raise
        except Exception as exc:  # a defect: still one line unless --debug
            if debug:
                raise
            _fail(f"unexpected {error_line(exc)} (run again with --debug for the traceback)", 1)

    return wrapper


def _checked_scheduler(ctx: click.Context, param: click.Parameter, value: str | None) -> str | None:
    """The ``--scheduler`` value, once the scheduler has answered (bad usage, status 2, if it does not)."""
    from workbench.parallel import check_scheduler

    try:
        return check_scheduler(value or None)
    except SchedulerError as exc:
        raise click.BadParameter(exc.message, ctx=ctx, param=param) from None


def _parallel_options(func: Callable[..., Any]) -> Callable[..., Any]:
    """Add ``--seed``, ``--jobs`` and ``--scheduler`` (checked before the command runs)."""
    func = click.option(
        "--scheduler",
        envvar="WORKBENCH_SCHEDULER",
        default=None,
        callback=_checked_scheduler,
        help="Dask scheduler address (tcp://host:8786); default $WORKBENCH_SCHEDULER, else local processes.",
    )(func)
    func = click.option(
        "--jobs",
        "-j",
        type=click.IntRange(min=1),
        default=None,
        help="Local worker processes (default: CPUs).",
    )(func)
    return click.option("--seed", type=int, default=0, show_default=True, help="Base random seed.")(
        func
    )


def _pairs(values: tuple[str, ...], what: str) -> dict[str, str]:
    pairs = {}
    for value in values:
        key, sep, text = value.partition("=")
        if not sep or not key.strip():
            raise UsageError(f"{what} {value!r} is not key=value")
        pairs[key.strip()] = text.strip()
    return pairs


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, "--version", prog_name="workbench")
def app() -> None:
    """Experiments on human grasping and what they teach robot hands.

    Ingest glove, tactile, haptic and motion-capture recordings into datasets,
    run the studies in analyses/, and assemble reports/index.html.
    """


# -- datasets ---------------------------------------------------------------------
@app.group()
def datasets() -> None:
    """List, show and make datasets."""


@datasets.command("list")
@click.argument("folder", type=click.Path(path_type=Path), required=False)
@command_options
def datasets_list(folder: Path | None) -> None:
    """List the datasets in FOLDER (default: the project's datasets/)."""
    from workbench.data import Dataset
    from workbench.paths import project_root

    folder = folder or project_root() / "datasets"
    table = Table("dataset", "recordings", "modalities", "description")
    for info in sorted(folder.glob("*/dataset.json")):
        ds = Dataset.open(info.parent)
        modalities = ", ".join(sorted(set(ds.catalog["modality"])))
        table.add_row(ds.name, str(len(ds)), modalities, str(ds.info.get("description", ""))[:60])
    if not table.row_count:
        raise UsageError(f"no datasets in {folder}; make them with `workbench datasets make`")
    _print_table(table)


@datasets.command("show")
@click.argument("folder", type=click.Path(path_type=Path))
@click.option(
    "--query", "-q", default=None, help="pandas query on the catalog, e.g. \"subject == 's01'\"."
)
@click.option(
    "--columns",
    "-c",
    default="recording_id,modality,format,n_samples,sample_rate_hz,subject,object,grasp_type,task,trial",
    show_default=True,
    help="Catalog columns to show.",
)
@command_options
def datasets_show(folder: Path, query: str | None, columns: str) -> None:
    """Show the catalog of the dataset in FOLDER as a table."""
    import pandas as pd

    from workbench.data import Dataset

    ds = Dataset.open(folder)
    rows = ds.filter(query)
    wanted = [c.strip() for c in columns.split(",") if c.strip()]
    missing = [c for c in wanted if c not in rows.columns]
    if missing:
        raise UsageError(f"no catalog column {missing[0]!r}; columns: {', '.join(rows.columns)}")
    table = Table(*wanted, title=f"{ds.name}: {len(rows)} of {len(ds)} recordings")
    for _, row in rows[wanted].iterrows():
        table.add_row(*("" if pd.isna(v) else str(v) for v in row))
    _print_table(table)


@datasets.command("make")
@click.option(
    "--out",
    type=click.Path(path_type=Path),
    default=None,
    help="Folder for the datasets (default: datasets/).",
)
@click.option("--only", multiple=True, help="Make only these datasets (repeatable).")
@click.option(
    "--force", is_flag=True, help="Remake datasets that already exist, even as they were asked for."
)
@click.option(
    "--small",
    is_flag=True,
    help="Make the small versions (a few subjects and trials) for a quick look.",
)
@_parallel_options
@command_options
def datasets_make(
    out: Path | None,
    only: tuple[str, ...],
    force: bool,
    small: bool,
    seed: int,
    jobs: int | None,
    scheduler: str | None,
) -> None:
    """Generate the bundled synthetic datasets and ingest them."""
    from workbench.paths import project_root
    from workbench.synth import make_datasets

    out = out or project_root() / "datasets"
    made = make_datasets(
        out,
        seed=seed,
        only=list(only) or None,
        force=force,
        small=small,
        n_jobs=jobs,
        scheduler=scheduler,
    )
    for name, path in made.items():
        click.echo(f"{name}: {path}")


# -- ingest -----------------------------------------------------------------------
@app.command()
@click.argument("modality", metavar="[glove|tactile|haptic|mocap]", required=False)
@click.argument("paths", nargs=-1, metavar="PATHS...", type=click.Path(path_type=Path))
@click.option(
    "--dataset",
    "dataset_dir",
    type=click.Path(path_type=Path),
    help="Dataset folder (created if missing); required unless --inspect.",
)
@click.option(
    "--inspect",
    is_flag=True,
    help="Print what format detection sees in each file (layout, columns, units, candidate "
    "formats and the option that settles them) and ingest nothing; the modality may be left out.",
)
@click.option(
    "--format", "format_id", default=None, help="Format id (detected from the content if left out)."
)
@click.option(
    "--meta",
    multiple=True,
    help="Label for every file, key=value (subject, object, grasp_type, trial, task, device).",
)
@click.option(
    "--manifest",
    type=click.Path(path_type=Path),
    default=None,
    help="CSV with a file column and label columns.",
)
@click.option(
    "--name-pattern",
    default=None,
    help="Labels from file names, e.g. '{subject}_{object}_{grasp_type}_t{trial}'.",
)
@click.option(
    "--option",
    "-o",
    "reader_options",
    multiple=True,
    help="Reader option key=value (see datasets/FORMATS.md).",
)
@click.option(
    "--jobs",
    "-j",
    type=click.IntRange(min=1),
    default=1,
    show_default=True,
    help="Files read in parallel.",
)
@click.option(
    "--wait",
    "wait_s",
    type=click.FloatRange(min=0),
    default=None,
    help="Seconds to wait while another process writes to the same dataset, then fail [default: 300]",
)
@click.option(
    "--replace",
    is_flag=True,
    help="Read files already in the dataset (same bytes) again and replace their recordings, "
    "e.g. after fixing a column map or calibration; without it they are skipped.",
)
@command_options
def ingest(
    modality: str | None,
    paths: tuple[Path, ...],
    dataset_dir: Path | None,
    inspect: bool,
    format_id: str | None,
    meta: tuple[str, ...],
    manifest: Path | None,
    name_pattern: str | None,
    reader_options: tuple[str, ...],
    jobs: int,
    wait_s: float | None,
    replace: bool,
) -> None:
    """Read MODALITY recordings from PATHS into a dataset, all or nothing.

    A name pattern that splits a file name in more than one way is settled by
    the grasp taxonomy's type names, else the file is refused. With a manifest,
    every file needs a row; rows that match no file are reported. A file that
    is already in the dataset is skipped, or with --replace read again in place
    of its old recording; the summary counts the added, replaced and skipped.
    Warnings about the files' values (a saturated glove sensor, a small range
    stretched by calibration=session) follow it, one line each.

    With --inspect, nothing is read into a dataset: for each file, what
    detection sees and the option that settles an undecided one
    (`workbench ingest --inspect FILE`, or with a modality to consider only its formats).
    """
    from workbench.data import DEFAULT_WAIT_S, MODALITIES, Dataset
    from workbench.errors import IngestWarning
    from workbench.io import common_format, get_format, ingest_files, parse_options
    from workbench.io.ingest import meta_resolver

    if modality is None:
        raise UsageError("no file given")
    if modality not in MODALITIES:
        if not inspect:
            raise UsageError(
                f"unknown modality {modality!r}; expected one of {', '.join(MODALITIES)}"
            )
        paths, modality = (Path(modality), *paths), None  # the first argument is a file
    if not paths:
        raise UsageError("no file given")
    if inspect:
        _inspect(paths, modality)
        return
    if dataset_dir is None:
        raise UsageError("--dataset is required to ingest (or --inspect to look at the files)")

    options: dict[str, Any] = {}
    if reader_options:
        # without --format, the options are for the one format every file is detected as
        reader = get_format(format_id, modality) if format_id else common_format(paths, modality)
        options = parse_options(reader, _pairs(reader_options, "reader option"))
    vocabularies = _grasp_types() if name_pattern else None
    labels = meta_resolver(
        list(paths),
        meta_pairs=list(meta),
        manifest=manifest,
        name_pattern=name_pattern,
        vocabularies=vocabularies,
    )
    # written by the ingest's commit, left as it was if it fails
    dataset = Dataset.open_or_new(dataset_dir)
    wait_s = DEFAULT_WAIT_S if wait_s is None else wait_s
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", IngestWarning)
        result = ingest_files(
            list(paths),
            modality,
            dataset,
            format=format_id,
            meta_for=labels,
            options=options,
            n_jobs=jobs,
            replace=replace,
            wait_s=wait_s,
        )
    click.echo(f"{dataset.path}: {result.summary()}")
    for warning in labels.warnings:
        click.echo(f"workbench: warning: {warning}", err=True)
    for found in caught:
        if issubclass(found.category, IngestWarning):
            click.echo(f"workbench: warning: {found.message}", err=True)
        else:
            warnings.showwarning(found.message, found.category, found.filename, found.lineno)


def _inspect(paths: tuple[Path, ...], modality: str | None) -> None:
    """Print :func:`workbench.io.inspection.inspection_lines` for each file, a blank line between."""
    from workbench.io.inspection import inspection_lines

    for k, path in enumerate(paths):
        if k:
            click.echo("")
        click.echo("\n".join(inspection_lines(path, modality)))


def _grasp_types() -> dict[str, tuple[str, ...]]:
    """The grasp taxonomy's type ids, human and robot, for settling ambiguous file names."""
    from workbench.data.grasp_types import HUMAN_GRASP_TYPES, ROBOT_GRASP_TYPES

    return {"grasp_type": HUMAN_GRASP_TYPES + ROBOT_GRASP_TYPES}


# -- studies ----------------------------------------------------------------------
def _ablations_option(func: Callable[..., Any]) -> Callable[..., Any]:
    """``--ablations``: run each study under the settings of its ``ABLATIONS`` too."""
    return click.option(
        "--ablations",
        is_flag=True,
        help="Also run under each setting of the study's ABLATIONS, on every replicate's data; "
        "writes ablations.csv.",
    )(func)


def _replicates_option(func: Callable[..., Any]) -> Callable[..., Any]:
    """``--replicates N``: run each study on N realisations of its synthetic datasets."""
    return click.option(
        "--replicates",
        type=click.IntRange(min=1),
        default=1,
        show_default=True,
        help="Run on N realisations of the synthetic datasets (generator seeds seed+0..N-1); "
        "claims.csv gets their mean, sd, range and how often each claim holds.",
    )(func)


@app.command("run")
@click.argument("study")
@click.option(
    "--set",
    "settings",
    multiple=True,
    help="Override a study parameter, key=value (value read as JSON, else text).",
)
@_replicates_option
@_ablations_option
@_parallel_options
@command_options
def run(
    study: str,
    settings: tuple[str, ...],
    replicates: int,
    ablations: bool,
    seed: int,
    jobs: int | None,
    scheduler: str | None,
) -> None:
    """Run the study STUDY (the name of a script in analyses/); results go to reports/STUDY/."""
    from workbench.report import run_study
    from workbench.report.study_processes import watch_starter

    watch_starter()

    overrides = {key: _literal(text) for key, text in _pairs(settings, "parameter").items()}
    folder = run_study(
        study,
        seed=seed,
        n_jobs=jobs,
        scheduler=scheduler,
        overrides=overrides,
        replicates=replicates,
        ablations=ablations,
    )
    click.echo(f"{study}: {folder}")


def _literal(text: str) -> Any:
    """A parameter value from the command line: JSON (numbers, true/false, lists), else the text."""
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


@app.command()
@click.option("--force-datasets", is_flag=True, help="Remake the datasets even if they exist.")
@click.option(
    "--small",
    is_flag=True,
    help="Use the datasets' small versions (a quick look, not the papers' sizes).",
)
@click.option(
    "--studies-at-once",
    type=click.IntRange(min=1),
    default=1,
    show_default=True,
    help="Run this many studies side by side, each in a process of its own with --jobs workers "
    "(their results are the same; the serial parts of one overlap another's work).",
)
@_replicates_option
@_ablations_option
@_parallel_options
@command_options
def reproduce(
    force_datasets: bool,
    small: bool,
    studies_at_once: int,
    replicates: int,
    ablations: bool,
    seed: int,
    jobs: int | None,
    scheduler: str | None,
) -> None:
    """Make the bundled datasets if missing (or made with another seed or size), run every study, build the report.

    A study that fails does not stop the others: the report marks it with its error,
    and the command exits with status 1 once every study has run.
    """
    from workbench.errors import StudyError
    from workbench.paths import project_root
    from workbench.report import available_studies, build_report, declares_ablations
    from workbench.report.study_processes import run_studies
    from workbench.synth import make_datasets

    root = project_root()
    make_datasets(
        root / "datasets",
        seed=seed,
        force=force_datasets,
        small=small,
        n_jobs=jobs,
        scheduler=scheduler,
    )
    studies = available_studies(root)
    failed = []
    for outcome in run_studies(
        studies,
        root=root,
        at_once=studies_at_once,
        seed=seed,
        jobs=jobs,
        scheduler=scheduler,
        replicates=replicates,
        ablations={study: ablations and declares_ablations(study, root) for study in studies},
    ):
        if outcome.error is None:
            click.echo(f"{outcome.study}: {outcome.folder}")
        else:  # recorded for the report; the other studies still run
            failed.append(outcome.study)
            click.echo(f"{outcome.study}: failed: {outcome.error}")
    page = build_report(root / "reports")
    click.echo(f"report: {page}")
    if failed:
        raise StudyError(
            f"{len(failed)} of {len(studies)} studies failed ({', '.join(failed)}); see {page}"
        )


@app.command()
@click.option(
    "--self-contained/--no-self-contained",
    default=True,
    show_default=True,
    help="Embed the figures in the page, or write them into reports/index_files/ beside it.",
)
@command_options
def report(self_contained: bool) -> None:
    """Rebuild reports/index.html from the studies' results."""
    from workbench.paths import project_root
    from workbench.report import build_report

    click.echo(str(build_report(project_root() / "reports", self_contained=self_contained)))


@app.command()
@click.argument("first", type=click.Path(path_type=Path))
@click.argument("second", type=click.Path(path_type=Path))
@click.option(
    "--ignore",
    multiple=True,
    metavar="COLUMN",
    help="Leave this column out in every table (e.g. wall-clock seconds such as planner_s).",
)
@command_options
def compare(first: Path, second: Path, ignore: tuple[str, ...]) -> None:
    """Compare the tables of two report folders (FIRST/STUDY/*.csv against SECOND/STUDY/*.csv).

    Prints one row per table; exits 1 when any table differs or is in one folder only.
    """
    from workbench.errors import StudyError
    from workbench.report import compare_reports

    result = compare_reports(first, second, ignore)
    table = Table(*result.columns)
    for row in result.itertuples(index=False):
        largest = "" if math.isnan(row.max_abs_difference) else f"{row.max_abs_difference:.3g}"
        table.add_row(row.table, row.status, row.columns, largest)
    _print_table(table)
    different = int((result.status != "identical").sum())
    if different:
        raise StudyError(f"{different} of {len(result)} tables are not identical")


@app.command()
@click.argument("study")
@click.option(
    "--web",
    is_flag=True,
    help="Serve rerun's web viewer on 127.0.0.1 with the recording and print its URL (no display needed).",
)
@click.option(
    "--port",
    type=click.IntRange(0, 65535),
    default=0,
    show_default=True,
    help="HTTP port of the web viewer with --web (0 picks a free one).",
)
@command_options
def view(study: str, web: bool, port: int) -> None:
    """Open reports/STUDY/STUDY.rrd in the rerun viewer (needs a display), or in a browser with --web."""
    from workbench.errors import StudyError
    from workbench.paths import project_root
    from workbench.report.study import study_script

    root = project_root()
    study_script(study, root)
    path = root / "reports" / study / f"{study}.rrd"
    if not path.is_file():
        raise StudyError(f"no rerun recording; run `workbench run {study}` first", path=path)
    if web:
        _serve_web(path, port)
        return
    if not _has_display():
        raise UsageError(
            f"no display to open the viewer on (neither DISPLAY nor WAYLAND_DISPLAY is set); run "
            f"`workbench view {study} --web` and open the URL it prints in a browser, inspect the recording "
            f"with `rerun rrd stats {path}` or `rerun rrd print {path}`, or copy it to a machine with a display "
            "and open it there with `rerun FILE`"
        )
    code = subprocess.call([sys.executable, "-m", "rerun", str(path)])
    if code:
        raise UsageError(f"the rerun viewer exited with status {code} (is there a display?)")


def _serve_web(path: Path, port: int) -> None:
    """Serve the web viewer until it stops or Ctrl-C."""
    from workbench.viz.rerun import serve_web_viewer

    process, url = serve_web_viewer(path, port=port)
    click.echo(f"rerun web viewer of {path} at {url} (Ctrl-C stops it)", nl=True)
    sys.stdout.flush()
    try:
        code = process.wait()
    except KeyboardInterrupt:
        process.terminate()
        process.wait()
        return
    if code:
        raise UsageError(f"the rerun web viewer exited with status {code}")


def _has_display() -> bool:
    """Whether a window can open: always on macOS and Windows, with an X11 or Wayland display elsewhere."""
    if sys.platform == "darwin" or sys.platform.startswith("win"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``workbench`` command: usage errors as one line, exit status 2."""
    try:
        result = app.main(args=argv, prog_name="workbench", standalone_mode=False)
    except click.UsageError as exc:
        hint = f" (see `{exc.ctx.command_path} --help`)" if exc.ctx is not None else ""
        _fail(f"{exc.format_message()}{hint}", 2)
    except click.ClickException as exc:
        _fail(exc.format_message(), exc.exit_code)
    except click.exceptions.Abort:
        _fail("aborted", 130)
    return result if isinstance(result, int) else 0
