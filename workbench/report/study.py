"""Running a study: where its inputs are, where its outputs go, and how they are recorded.

A study is a script ``analyses/<name>.py`` with a function ``run(ctx)``. The
:class:`StudyContext` it receives opens datasets, maps work over the parallel
map, opens the study's rerun recording, and saves tables, figures and text.
Everything is written into a staging folder of the run's own,
``reports/.<name>.<random>.partial``, and moved to ``reports/<name>/`` only
when ``run`` returns, so a failed study leaves the previous results (or
nothing) behind, never a half-written folder; the failure itself is recorded in
``reports/<name>.failed.json`` (its one-line error) until the study next runs
through.

Each study folder holds ``manifest.json``: the study's name, title, text,
tables (CSV, with the paper's values beside the reproduced ones where the paper
gives them) and figures, which :func:`workbench.report.build_report`
assembles. The manifest is also the mark of a folder the workbench wrote: a run
replaces ``reports/<name>/`` only if it holds the manifest of study ``<name>``,
and refuses, before any work, to touch a folder of that name that does not.

A study is named by its script's stem, an identifier; nothing else (no path)
is accepted as a study name.
"""

from __future__ import annotations

import contextlib
import importlib.util
import json
import os
import shutil
import sys
import time
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from types import ModuleType
from typing import Any

import pandas as pd

from workbench.data import Dataset, unique_folder, write_atomic
from workbench.errors import StudyError, StudyUsageError, error_line
from workbench.parallel import check_scheduler, default_n_jobs, parallel_map
from workbench.paths import project_root
from workbench.report.claims import Claim, Measured, claims_table
from workbench.report.figures import save_png
from workbench.report.parameters import parameter_defaults, resolve_parameters
from workbench.report.replicates import Variant, run_variants
from workbench.report.tables import check_kind
from workbench.viz.rerun import study_recording


def available_studies(root: Path | None = None) -> list[str]:
    """Names of the scripts in ``analyses/`` that define ``run`` (names that are identifiers)."""
    folder = (root or project_root()) / "analyses"
    names = []
    for script in sorted(folder.glob("*.py")):
        if (
            script.stem.isidentifier()
            and not script.name.startswith("_")
            and "def run(" in script.read_text()
        ):
            names.append(script.stem)
    return names


@dataclass
class StudyContext:
    """What a study's ``run`` function gets: inputs, parameters, and output sinks.

    Parameters
    ----------
    name
        The study's name (the script's stem).
    root
        Project root (see :func:`workbench.paths.project_root`).
    seed
        Base seed; studies derive every random choice from it.
    n_jobs, scheduler
        Passed to :func:`workbench.parallel.parallel_map`.
    overrides
        Parameter values that replace the study's defaults (see :meth:`parameters`).
    dataset_folders
        Dataset name -> the folder :meth:`dataset` opens instead of ``datasets/<name>``
        (a replicate's datasets, made with another generator seed).
    replicate
        ``None`` for a study's own run; for a replicate run (``--replicates``), its
        number: it saves its tables but draws no figure and logs no rerun recording.
    """

    name: str
    root: Path
    seed: int = 0
    n_jobs: int | None = None
    scheduler: str | None = None
    overrides: dict[str, Any] = field(default_factory=dict)
    dataset_folders: dict[str, Path] = field(default_factory=dict)
    replicate: int | None = None
    manifest: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.manifest = {
            "study": self.name,
            "title": self.name,
            "seed": self.seed,
            "text": [],
            "tables": [],
            "figures": [],
            "datasets": {},
            "changed_parameters": {},
        }
        self.staging: Path | None = None
        self.claims_frame: pd.DataFrame | None = None
        self.started: float | None = None

    # -- inputs -----------------------------------------------------------------
    @property
    def datasets_dir(self) -> Path:
        return self.root / "datasets"

    @property
    def reports_dir(self) -> Path:
        return self.root / "reports"

    @property
    def out_dir(self) -> Path:
        """Where the study writes while it runs (moved to ``reports/<name>`` at the end)."""
        if self.staging is None:
            raise StudyError(
                f"study {self.name} writes outputs only while it runs (through run_study)"
            )
        return self.staging

    def dataset(self, name: str) -> Dataset:
        """Open ``datasets/<name>``, or say how to make it; the manifest records its provenance."""
        path = self.dataset_folders.get(name, self.datasets_dir / name)
        if not (path / "dataset.json").exists():
            raise StudyError(
                f"study {self.name} needs dataset {name!r}; make it with `workbench datasets make`",
                path=path,
            )
        dataset = Dataset.open(path)
        self.manifest["datasets"][name] = {
            "provenance": dataset.info.get("provenance") or {},
            "n_recordings": len(dataset),
        }
        return dataset

    def reference(self, file_name: str) -> pd.DataFrame:
        """A table transcribed from a paper, ``datasets/reference/<file_name>``."""
        path = self.datasets_dir / "reference" / file_name
        if not path.is_file():
            raise StudyError("reference table is missing", path=path)
        return pd.read_csv(path, comment="#")

    def parameters(self, declared: dict[str, Any]) -> dict[str, Any]:
        """The study's parameters: its defaults with this run's overrides, recorded in the manifest.

        ``declared`` maps each name to its default or a
        :class:`~workbench.report.parameters.Parameter`; see
        :func:`~workbench.report.parameters.resolve_parameters` for what an override must be.
        """
        merged = resolve_parameters(self.name, declared, self.overrides)
        defaults = parameter_defaults(declared)
        self.manifest["parameters"] = merged
        self.manifest["changed_parameters"] = {
            key: value for key, value in merged.items() if value != defaults[key]
        }
        return merged

    @property
    def workers(self) -> int:
        """Local workers of this run: ``n_jobs``, else the default (:func:`~workbench.parallel.default_n_jobs`).

        For a study that hands them to a library reading ``None`` as one (joblib, scikit-learn).
        """
        return self.n_jobs or default_n_jobs()

    def map(
        self,
        func: Callable[[Any], Any],
        items: Iterable[Any],
        desc: str,
        costs: Sequence[float] | None = None,
    ) -> list[Any]:
        """The parallel map with this run's ``n_jobs`` and ``scheduler`` (``costs``: see
        :func:`~workbench.parallel.parallel_map`)."""
        return parallel_map(
            func, items, n_jobs=self.n_jobs, scheduler=self.scheduler, desc=desc, costs=costs
        )

    def map_recordings(
        self,
        func: Callable[..., Any],
        dataset: Dataset,
        rows: pd.DataFrame,
        *args: Any,
        desc: str,
    ) -> list[Any]:
        """``func(recording, *args)`` for the recording of every catalog row, in the workers.

        Each worker opens ``dataset`` and reads the recording itself, so only
        the dataset's path and the recording id travel to it.

        Parameters
        ----------
        func
            A function of a :class:`~workbench.data.Recording` and ``args``.
        dataset
            The dataset the rows come from (see :meth:`dataset`).
        rows
            Rows of the dataset's catalog (its ``recording_id`` column is used), in the order
            of the results.
        *args
            Further arguments of ``func``, the same for every recording.
        desc
            Label of the progress bar.

        Returns
        -------
        list
            One result per row, in row order.
        """
        work = partial(_read_and_apply, func, str(dataset.path), args)
        return self.map(work, list(rows["recording_id"]), desc=desc)

    # -- outputs ----------------------------------------------------------------
    @contextlib.contextmanager
    def rerun(self) -> Iterator[Any]:
        """The study's rerun recording stream, saved as ``<name>.rrd`` (a replicate's is discarded)."""
        if self.replicate is not None:
            # written to the null device: nothing to keep, and a disabled stream warns at every call
            with study_recording(self.name, os.devnull) as stream:
                yield stream
            return
        with study_recording(self.name, self.out_dir / f"{self.name}.rrd") as stream:
            self.manifest["rerun"] = f"{self.name}.rrd"
            yield stream

    def title(self, title: str) -> None:
        """The study's heading in the report."""
        self.manifest["title"] = title

    def text(self, markdown: str) -> None:
        """A paragraph of the study's text (generated from the numbers)."""
        self.manifest["text"].append(markdown)

    def table(
        self,
        name: str,
        frame: pd.DataFrame,
        caption: str,
        *,
        index: bool = False,
        kind: str = "result",
    ) -> Path:
        """Save a table as ``<name>.csv`` and list it in the report.

        ``kind`` says how the report shows it: ``result`` (a reproduced table of a paper, or a
        summary: in full), ``detail`` (supporting: folded) or ``data`` (raw per-frame,
        per-sample or per-candidate values: a link to the CSV file only); see
        :mod:`workbench.report.tables`. A column ``paper_<name>`` is shown beside ``<name>``.

        Raises
        ------
        ValueError
            ``kind`` is none of these.
        """
        check_kind(kind)
        path = self.out_dir / f"{name}.csv"
        frame.to_csv(path, index=index, float_format="%.6g")
        self.manifest["tables"].append(
            {"name": name, "file": path.name, "caption": caption, "index": index, "kind": kind}
        )
        return path

    def claims(self, declared: Sequence[Claim], values: Mapping[str, float | Measured]) -> Path:
        """Save ``claims.csv``: every claim the study declares, its reproduced value and outcome.

        See :func:`workbench.report.claims.claims_table`; ``values`` gives one value per
        claim of ``declared`` (the study's ``CLAIMS``).
        """
        self.claims_frame = claims_table(declared, values)
        self.manifest["claims"] = "claims.csv"
        return self.table(  # the report's opening table shows them; here they are folded
            "claims",
            self.claims_frame,
            "The papers' claims this study tests, and their outcome",
            kind="detail",
        )

    def figure(
        self, name: str, figure: Any, caption: str, *, paper_ref: str = "", look_for: str = ""
    ) -> Path | None:
        """Save a matplotlib figure as ``<name>.png`` and list it in the report.

        Build figures with :class:`matplotlib.figure.Figure` (no pyplot state, any backend);
        it is saved by :func:`workbench.report.figures.save_png`. ``paper_ref`` names the
        paper's figure it reproduces (``"Fig. 18 of paper 003"``) and ``look_for`` says in one
        sentence what the reader should look for; both go into its caption.
        A replicate run saves no figure and returns ``None``.
        """
        if self.replicate is not None:
            return None
        path = self.out_dir / f"{name}.png"
        save_png(figure, path)
        self.manifest["figures"].append(
            {
                "name": name,
                "file": path.name,
                "caption": caption,
                "paper_ref": paper_ref,
                "look_for": look_for,
            }
        )
        return path

    # -- life cycle -------------------------------------------------------------
    @property
    def results_dir(self) -> Path:
        """``reports/<name>``, where the results are once the run is through."""
        return self.reports_dir / self.name

    @property
    def failure_file(self) -> Path:
        """``reports/<name>.failed.json``: the error of the last run, if it failed."""
        return self.reports_dir / f"{self.name}.failed.json"

    def _check_replaceable(self) -> None:
        """Refuse a ``reports/<name>`` that the workbench did not write (no manifest of this study)."""
        final = self.results_dir
        if not (final.exists() or final.is_symlink()):
            return
        if final.is_symlink() or not final.is_dir() or written_by_study(final) != self.name:
            raise StudyError(
                f"not replacing it with the results of study {self.name}: it holds no manifest.json of that "
                "study, so the workbench did not write it; move it away and run again",
                path=final,
            )

    def _begin(self) -> None:
        self._check_replaceable()
        self.reports_dir.mkdir(parents=True, exist_ok=True)
        self.staging = unique_folder(self.reports_dir, f".{self.name}.", ".partial")
        self.started = time.perf_counter()

    def _run_record(self) -> dict[str, Any]:
        """How the run went: its seconds, the machine's cores, the workers of its parallel map."""
        record = {
            "elapsed_s": (
                None if self.started is None else round(time.perf_counter() - self.started, 3)
            ),
            "cores": os.cpu_count(),
            "n_jobs": self.workers,
        }
        if self.scheduler:
            record["scheduler"] = self.scheduler
        return record

    def _commit(self) -> Path:
        self.manifest.update(self._run_record())
        (self.out_dir / "manifest.json").write_text(json.dumps(self.manifest, indent=2) + "\n")
        self._check_replaceable()
        final = self.results_dir
        if final.exists():
            old = unique_folder(self.reports_dir, f".{self.name}.", ".old")
            os.replace(final, old)  # onto the empty folder just made: a name no other run uses
            try:
                os.replace(self.out_dir, final)
            except BaseException:
                os.replace(old, final)  # the previous results stay where they were
                raise
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(self.out_dir, final)
        self.staging = None
        self.failure_file.unlink(missing_ok=True)
        return final

    def _abort(self, error: BaseException) -> None:
        if self.staging is not None:
            shutil.rmtree(self.staging, ignore_errors=True)
            self.staging = None
        if isinstance(error, Exception):  # not an interruption
            record = {
                "study": self.name,
                "title": self.manifest["title"],
                "error": error_line(error),
                **self._run_record(),
            }
            text = json.dumps(record, indent=2) + "\n"
            write_atomic(self.failure_file, lambda tmp: Path(tmp).write_text(text))


def _read_and_apply(
    func: Callable[..., Any], dataset_path: str, args: tuple[Any, ...], recording_id: str
) -> Any:
    """The work of :meth:`StudyContext.map_recordings` on one recording."""
    return func(Dataset.open(dataset_path).read(recording_id), *args)


def run_variant(name: str, root: Path, n_jobs: int, variant: Variant) -> pd.DataFrame:
    """Run one replicate or ablation of study ``name`` (a :class:`Variant`); its claims table.

    ``n_jobs`` is the run's own parallel map: 1 when variants run side by side,
    every worker when only one is left.
    """
    module = load_study_module(name, root)
    ctx = StudyContext(
        name=name,
        root=root,
        seed=variant.seed,
        n_jobs=n_jobs,
        overrides=dict(variant.overrides),
        dataset_folders=dict(variant.folders),
        replicate=variant.replicate,
    )
    ctx.staging = unique_folder(
        ctx.reports_dir, f".{name}.{variant.setting}-{variant.replicate}.", ".partial"
    )
    try:
        module.run(ctx)
        if ctx.claims_frame is None:
            raise StudyUsageError(f"study {name} declares no claims: variants have nothing to keep")
        return ctx.claims_frame
    finally:
        shutil.rmtree(ctx.staging, ignore_errors=True)
        ctx.staging = None


def written_by_study(folder: Path) -> str | None:
    """The study whose results ``folder`` holds, from its ``manifest.json``; ``None`` if it holds none."""
    try:
        manifest = json.loads((folder / "manifest.json").read_text())
    except (OSError, ValueError):
        return None
    study = manifest.get("study") if isinstance(manifest, dict) else None
    return study if isinstance(study, str) else None


def study_script(name: str, root: Path | None = None) -> Path:
    """``analyses/<name>.py`` of a study in the project.

    Raises
    ------
    StudyUsageError
        ``name`` is not the name of a study in ``analyses/`` (a path, or an unknown name);
        the message lists the studies there.
    """
    root = root or project_root()
    known = available_studies(root)
    if name not in known:
        what = (
            f"no study named {name!r}"
            if name.isidentifier()
            else (
                f"{name!r} is not a study name: a study is named by its script in analyses/, "
                "an identifier without a path"
            )
        )
        raise StudyUsageError(f"{what} (known studies: {', '.join(known) or 'none'})")
    return root / "analyses" / f"{name}.py"


def load_study_module(name: str, root: Path | None = None) -> ModuleType:
    """The module of ``analyses/<name>.py``, with its ``run(ctx)`` function."""
    script = study_script(name, root)
    spec = importlib.util.spec_from_file_location(f"analyses.{name}", script)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    _pickle_by_value(module)
    if not callable(getattr(module, "run", None)):
        raise StudyError("study script defines no run(ctx) function", path=script)
    return module


def declares_ablations(name: str, root: Path | None = None) -> bool:
    """Whether the study ``name`` lists settings in ``ABLATIONS``."""
    return bool(getattr(load_study_module(name, root), "ABLATIONS", ()))


def load_study(name: str, root: Path | None = None) -> Callable[[StudyContext], None]:
    """The ``run`` function of ``analyses/<name>.py``."""
    return load_study_module(name, root).run


def _pickle_by_value(module: Any) -> None:
    """Let worker processes receive the study's own functions (the script is not importable there)."""
    import cloudpickle

    cloudpickle.register_pickle_by_value(module)


def run_study(
    name: str,
    *,
    root: Path | None = None,
    seed: int = 0,
    n_jobs: int | None = None,
    scheduler: str | None = None,
    overrides: dict[str, Any] | None = None,
    replicates: int = 1,
    ablations: bool = False,
) -> Path:
    """Run one study and return its results folder ``reports/<name>``.

    Before any work, the name, the overrides (against the script's ``PARAMETERS``), the
    scheduler and the results folder are checked. A study that fails leaves its previous
    results as they were and its one-line error in ``reports/<name>.failed.json``.

    With ``replicates`` N > 1 the study runs again on N - 1 other realisations of its
    synthetic datasets, and with ``ablations`` under each setting of its ``ABLATIONS`` on
    every replicate's data (:mod:`workbench.report.replicates`), before its results are
    saved. Where its datasets cannot be realised again (not made by a generator), the
    study's own results are saved and the variants refused with a StudyUsageError.

    Raises
    ------
    StudyUsageError
        An unknown study, an override the study's parameters do not accept (its own or an
        ablation's), fewer than one replicate, ablations of a study that declares none, or
        replicates of datasets that no generator made.
    SchedulerError
        The scheduler (argument or ``$WORKBENCH_SCHEDULER``) does not answer.
    StudyError
        ``reports/<name>`` exists but was not written by the workbench, or the study failed.
    """
    if isinstance(replicates, bool) or not isinstance(replicates, int) or replicates < 1:
        raise StudyUsageError(f"replicates must be a whole number, at least 1; got {replicates!r}")
    root = root or project_root()
    module = load_study_module(name, root)
    ctx = StudyContext(
        name=name,
        root=root,
        seed=seed,
        n_jobs=n_jobs,
        scheduler=scheduler,
        overrides=dict(overrides or {}),
    )
    declared = getattr(module, "PARAMETERS", {})
    resolve_parameters(name, declared, ctx.overrides)
    chosen = tuple(getattr(module, "ABLATIONS", ())) if ablations else ()
    if ablations and not chosen:
        raise StudyUsageError(f"study {name} declares no ABLATIONS")
    for ablation in chosen:
        resolve_parameters(name, declared, {**ctx.overrides, **ablation.parameters})
    check_scheduler(scheduler)
    refused = None
    try:
        ctx._begin()
        module.run(ctx)
        if replicates > 1 or chosen:
            try:
                run_variants(ctx, replicates, chosen, run_variant)
            except StudyUsageError as error:  # the study's own results are still worth keeping
                refused = error
        final = ctx._commit()
    except BaseException as error:
        ctx._abort(error)
        raise
    if refused is not None:
        raise refused
    return final
