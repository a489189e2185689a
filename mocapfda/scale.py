"""Cohort scale on Dask: many recordings to a Parquet dataset of curves, and f-PCA over it out of core.

Two steps, each a few Dask tasks over small pieces, so they run alike on one
laptop (``scheduler="threads"`` / ``"processes"``) and on a
``dask.distributed`` cluster (``scheduler="tcp://host:8786"`` or a
``distributed.Client``). Dask is imported only here, and only when called.

Files to curves: :func:`curves_dataset`
    One task per batch of files runs :func:`mocapfda.sessions.process_file`
    on each and writes the batch's rows itself, one Parquet file per subject,
    into a dataset partitioned by subject (hive layout,
    ``<root>/subject=<S>/part-<batch>.parquet``; ``pandas.read_parquet(root)``
    reads it back). Nothing but the small per-file reports travels back to the
    caller: the curves are never gathered in one process.

    * A bad file is reported with its name and the batch goes on with the
      others (as in-process ``mocapfda curves``).
    * Every write goes to a temporary name and is renamed when complete; a
      batch is *done* when its marker ``_batches/<batch>.json`` (the parts it
      wrote and its reports) is written, after its parts. A run that is
      interrupted and started again keeps the finished batches, deletes the
      parts of unfinished ones and runs only the files not yet done, so
      nothing is duplicated or half-written. Files whose reading failed are
      done too (their failure is kept); ``overwrite=True`` starts afresh.
    * On ``dask.distributed`` a worker that dies has its tasks rerun elsewhere
      by the scheduler (up to ``distributed.scheduler.allowed-failures``); a
      task that raises is retried once more (``retries=1``).

f-PCA over the dataset: :func:`filter_dataset` / :func:`fpca_dataset`
    ``pca_fd`` sees the curves only through their mean and their second moment
    (a K x K matrix for K basis functions). Pass 1 reads one subject partition
    per task, fits the session curves on the filter's basis (the linear map
    ``y2cmap`` of :func:`mocapfda.rfda.smooth_basis`) and returns the
    partition's count, mean and centred sum of squares; these are merged
    (Chan et al.'s pairwise update, no ``C'C - N m m'`` cancellation) and the
    small eigenproblem is solved once, by :func:`mocapfda.rfda.pca_fd` itself
    (through :class:`mocapfda.filter.FPCAFilter`) on 2K surrogate curves that
    have exactly the merged mean and second moment (see :func:`_surrogate`):
    no second copy of ``pca_fd``'s algebra. Pass 2 reads each partition again
    and writes its scores and filtered curves back, per partition. Memory per
    task is one partition, whatever the number of curves.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import sys
import urllib.parse
from collections.abc import Callable, Iterable, Mapping, Sequence
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

if TYPE_CHECKING:  # scikit-fda only where the filter runs: workers that only read files stay light
    from mocapfda.filter import Keep

__all__ = [
    "LOCAL_SCHEDULERS",
    "curves_dataset",
    "dataset_partitions",
    "filter_dataset",
    "fpca_dataset",
    "read_dataset",
    "write_dataset",
]

#: the local Dask schedulers; any other ``scheduler`` string is a dask.distributed address
LOCAL_SCHEDULERS = ("sync", "threads", "processes")

_RUN = "_mocapfda.json"  # the dataset's run description (model, format); pyarrow ignores "_" files
_BATCHES = "_batches"  # one marker per finished batch
_FORMAT = 1


# ---------------------------------------------------------------- dataset layout


def _part_dir(root: Path, subject: str) -> Path:
    # hive partition folder; the value is %-encoded, as pyarrow's reader decodes it
    return root / f"subject={urllib.parse.quote(str(subject), safe='')}"


def _atomic_parquet(table: pd.DataFrame, path: Path) -> None:
    tmp = path.with_name(f".{path.name}.part{os.getpid()}-{id(table)}")
    try:
        table.to_parquet(tmp, engine="pyarrow", index=False)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def _atomic_json(obj: Any, path: Path) -> None:
    tmp = path.with_name(f".{path.name}.part{os.getpid()}")
    try:
        tmp.write_text(json.dumps(obj, indent=1) + "\n")
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def dataset_partitions(root: str | os.PathLike[str]) -> list[tuple[str, Path]]:
    """(subject, folder) of each subject partition of a curves dataset, sorted by folder name."""
    p = Path(root)
    if not p.is_dir():
        raise ValueError(f"{p}: not a curves dataset (a folder of subject=<S> partitions)")
    parts = sorted(d for d in p.iterdir() if d.is_dir() and d.name.startswith("subject="))
    if not parts:
        raise ValueError(
            f"{p}: holds no subject=<S> partition; is it a dataset written by mocapfda curves --scheduler?"
        )
    return [(urllib.parse.unquote(d.name.split("=", 1)[1]), d) for d in parts]


def _read_partition(subject: str, folder: Path) -> pd.DataFrame:
    """One subject partition as a curves table (the subject column put back)."""
    from mocapfda.sessions import COLUMNS

    files = sorted(f for f in folder.glob("*.parquet") if not f.name.startswith((".", "_")))
    if not files:
        return pd.DataFrame({c: [] for c in COLUMNS})
    if not str(subject).strip():
        raise ValueError(f"{folder}: a partition with an empty subject; name the subject (subject=<S>) or remove it")
    parts = [pd.read_parquet(f, engine="pyarrow") for f in files]
    for f, part in zip(files, parts):  # a part lacking a column would read as NaN rows after concat
        lacking = [c for c in COLUMNS if c != "subject" and c not in part.columns]
        if lacking:
            raise ValueError(f"{f}: lacks column(s) {lacking}; it is not a part of a curves dataset, remove it")
    df = pd.concat(parts, ignore_index=True)
    df.insert(0, "subject", str(subject))
    for c in ("session", "trial", "joint", "angle"):
        df[c] = df[c].astype(str)
    return df[list(COLUMNS)]


def write_dataset(table: pd.DataFrame, root: str | os.PathLike[str], *, part: str = "part-0") -> Path:
    """Write a curves table as a dataset partitioned by subject (one ``<part>.parquet`` per subject, atomically).

    For tables made in memory (simulations, benchmarks) that the Dask paths
    should read; ``mocapfda curves --scheduler`` writes its datasets itself.

    Examples
    --------
    >>> import tempfile
    >>> table = pd.DataFrame({"subject": ["S1", "S1", "S2"], "session": "1", "trial": "", "cycle": -1,
    ...                       "joint": "knee", "angle": "flexion", "pct": [0.0, 100.0, 0.0], "value": [1.0, 2.0, 3.0]})
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     root = write_dataset(table, tmp)
    ...     names = [s for s, _ in dataset_partitions(root)]
    ...     back = read_dataset(root)
    >>> names, back["value"].tolist()
    (['S1', 'S2'], [1.0, 2.0, 3.0])
    """
    from mocapfda.sessions import COLUMNS, _check_table

    _check_table(table)
    out = Path(root)
    for subject, g in table[list(COLUMNS)].groupby("subject", sort=False):
        d = _part_dir(out, str(subject))
        d.mkdir(parents=True, exist_ok=True)
        _atomic_parquet(g.drop(columns="subject").reset_index(drop=True), d / f"{part}.parquet")
    return out


def read_dataset(root: str | os.PathLike[str]) -> pd.DataFrame:
    """A whole curves dataset as one curves table (in memory: for small datasets and tests)."""
    from mocapfda.sessions import COLUMNS, _check_table

    tables = [_read_partition(s, d) for s, d in dataset_partitions(root)]
    table = pd.concat(tables, ignore_index=True)[list(COLUMNS)]
    if table.empty:
        raise ValueError(f"{root}: the dataset's partitions hold no rows; rerun mocapfda curves --scheduler into it")
    _check_table(table, str(root))  # a copied part: every row twice
    return table


# ---------------------------------------------------------------- schedulers


class _Runner:
    """Map a function over argument tuples on a Dask scheduler, calling ``on_done`` as results arrive."""

    def __init__(self, scheduler: Any) -> None:
        self.client: Any = None
        self.own_client = False
        self.scheduler = scheduler
        if isinstance(scheduler, str) and scheduler in LOCAL_SCHEDULERS:
            import dask  # noqa: F401 - fail here, clearly, if dask is not installed

            return
        try:
            from distributed import Client
        except ImportError:
            raise ValueError(
                f"scheduler {scheduler!r}: a dask.distributed address needs the 'distributed' package "
                "(pip install 'mocapfda[dask]')"
            ) from None
        if isinstance(scheduler, Client):
            self.client = scheduler
        elif isinstance(scheduler, str):
            try:
                self.client = Client(scheduler, timeout="15s")
            except (OSError, TimeoutError, ValueError) as exc:
                raise ValueError(
                    f"--scheduler {scheduler}: cannot connect to a dask.distributed scheduler there ({exc}); "
                    f"give sync, threads, processes or a running scheduler's address (tcp://host:8786)"
                ) from None
            self.own_client = True
        else:
            raise TypeError(
                f"scheduler must be one of {', '.join(LOCAL_SCHEDULERS)}, an address string or a "
                f"distributed.Client; got {type(scheduler).__name__}"
            )

    def map(
        self,
        fn: Callable[..., Any],
        calls: Sequence[tuple[Any, ...]],
        on_done: Callable[[int, Any], None],
        on_error: Callable[[int, BaseException], None],
    ) -> None:
        if not calls:
            return
        if self.client is None:
            self._map_local(fn, calls, on_done, on_error)
            return
        from distributed import as_completed

        futures = [self.client.submit(fn, *args, pure=False, retries=1) for args in calls]
        index = {f.key: k for k, f in enumerate(futures)}
        for fut in as_completed(futures):
            k = index[fut.key]
            try:
                res = fut.result()
            except Exception as exc:  # noqa: BLE001 - a lost task costs its own items, never the run
                on_error(k, exc)
            else:
                on_done(k, res)
            fut.release()

    def _map_local(
        self,
        fn: Callable[..., Any],
        calls: Sequence[tuple[Any, ...]],
        on_done: Callable[[int, Any], None],
        on_error: Callable[[int, BaseException], None],
    ) -> None:
        import dask
        from dask.callbacks import Callback

        def guarded(args: _Opaque) -> tuple[bool, Any]:
            try:
                return True, fn(*args.value)
            except Exception as exc:  # noqa: BLE001 - reported per task
                return False, exc

        tasks = [dask.delayed(guarded, pure=False)(_Opaque(args)) for args in calls]
        index = {t.key: k for k, t in enumerate(tasks)}

        class _Done(Callback):  # type: ignore[misc]
            def _posttask(self, key: Any, result: Any, dsk: Any, state: Any, worker_id: Any) -> None:
                if key in index:
                    ok, value = result
                    (on_done if ok else on_error)(index[key], value)

        with _Done(), dask.config.set(_local_config(self.scheduler)):
            dask.compute(*tasks, scheduler=self.scheduler)

    def close(self) -> None:
        if self.own_client and self.client is not None:
            self.client.close()
        self.client = None


class _Opaque:
    """A task's arguments, hidden from ``dask.delayed``.

    Delayed walks every argument looking for Dask collections, into lists,
    dicts and dataclasses: through the marker model and the job lists that
    walk took 0.2 s of CPU for 8 tasks of 40 files (a third of the run's own
    CPU time), and none of them holds a collection.
    """

    __slots__ = ("value",)

    def __init__(self, value: tuple[Any, ...]) -> None:
        self.value = value

    def __reduce__(self) -> tuple[Any, ...]:  # picklable with __slots__ and no __dict__
        return (_Opaque, (self.value,))


def _local_config(scheduler: Any) -> dict[str, Any]:
    """Dask settings for a local run: ``processes`` dispatches one batch at a time and forks its workers on Linux.

    Dask's default start method, spawn, starts each worker as a fresh
    interpreter that imports numpy, pandas, scipy.signal and mocapfda again
    (about 1.5 s of CPU per worker, measured) before its first file: on two
    cores that start-up alone cost more than the whole in-process run of 40
    trials.  A forked worker inherits the imported modules and starts in
    milliseconds.  Fork is Linux only here (macOS' system libraries are not
    fork-safe); a ``multiprocessing.context`` set in Dask's configuration
    is kept.  The parent holds no lock a worker needs: OpenBLAS and Arrow
    re-create their thread pools after a fork.
    """
    import multiprocessing

    import dask

    if scheduler != "processes":
        return {}
    # one task per dispatch: a task here is a whole batch of files, and Dask's default for processes
    # (6 tasks per chunk) handed 6 of 8 batches to one worker while the other sat idle
    config: dict[str, Any] = {"chunksize": dask.config.get("chunksize", None) or 1}
    if (
        sys.platform.startswith("linux")
        and dask.config.get("multiprocessing.context", None) is None
        and "fork" in multiprocessing.get_all_start_methods()
    ):
        config["multiprocessing.context"] = "fork"
    return config


# ---------------------------------------------------------------- files -> dataset


def _identity(job: Mapping[str, str]) -> str:
    return json.dumps([job["file"], job["subject"], job["session"], job["trial"], job.get("static", "")])


def _batch_key(jobs: Sequence[Mapping[str, str]]) -> str:
    return hashlib.sha1("\n".join(_identity(j) for j in jobs).encode()).hexdigest()[:16]


_READERS: dict[tuple[int, int], Any] = {}  # (pid, thread) -> IsolatedReader, reused by the tasks of a thread


def _reader() -> Any:
    """The reader for a task: a child-process reader, so a crashing file costs that file, not the worker.

    One :class:`~mocapfda.io.IsolatedReader` per thread, reused by every task
    that thread runs (starting one costs a process). It starts its child with
    ``subprocess``, not ``multiprocessing``, so it works in Dask's distributed
    workers too, which are daemonic processes (``multiprocessing`` refuses
    children there). A child whose worker dies sees its pipe close and ends.
    """
    import threading

    from mocapfda.io import IsolatedReader

    key = (os.getpid(), threading.get_ident())
    if key not in _READERS:
        _READERS[key] = IsolatedReader()
    return _READERS[key]


def _close_readers() -> None:
    """Stop this process' reader children (the local schedulers' runs end with it)."""
    for key in [k for k in _READERS if k[0] == os.getpid()]:
        _READERS.pop(key).close()


def _run_batch(
    key: str,
    jobs: Sequence[Mapping[str, str]],
    model: Any,
    reader_options: Mapping[str, Any],
    root: str,
) -> dict[str, Any]:
    """A task: the files of one batch -> one Parquet part per subject, then the batch's marker."""
    from mocapfda._validate import job_error
    from mocapfda.sessions import process_job

    out = Path(root)
    tables: list[pd.DataFrame] = []
    reports: list[dict[str, Any]] = []
    failures: list[dict[str, str]] = []
    calibrations: dict[str, Any] = {}
    read = _reader()
    for job in jobs:
        try:
            table, report = process_job(
                job, model, calibrations=calibrations, reader_options=reader_options, reader=read
            )
        except Exception as exc:  # noqa: BLE001 - a bad file costs one line, never the batch
            text = job_error(job, exc)
            failures.append({"file": job["file"], "error": text})
            continue
        tables.append(table)
        reports.append(report)
    parts = []
    if tables:
        rows = pd.concat(tables, ignore_index=True)
        for subject, g in rows.groupby("subject", sort=False):
            d = _part_dir(out, str(subject))
            d.mkdir(parents=True, exist_ok=True)
            path = d / f"part-{key}.parquet"
            _atomic_parquet(g.drop(columns="subject").reset_index(drop=True), path)
            parts.append(path.relative_to(out).as_posix())
    marker = {
        "batch": key,
        "jobs": [_identity(j) for j in jobs],
        "parts": parts,
        "reports": reports,
        "failed": failures,
    }
    _atomic_json(marker, out / _BATCHES / f"{key}.json")
    return marker


def _model_fingerprint(model: Any) -> str:
    src = Path(str(getattr(model, "source", "")))
    text = src.read_bytes() if src.is_file() else repr(model).encode()
    return hashlib.sha1(text).hexdigest()


def _prepare_root(root: Path, model: Any, overwrite: bool) -> dict[str, dict[str, Any]]:
    """Create or reopen the dataset folder; returns the markers of finished batches, after clean-up."""
    if root.exists() and not root.is_dir():
        if not overwrite:
            raise ValueError(
                f"{root}: exists and is a file (an in-process run's table); pass --overwrite or pick another --out"
            )
        root.unlink()
    if overwrite and root.exists():
        shutil.rmtree(root)
    (root / _BATCHES).mkdir(parents=True, exist_ok=True)
    run = {"format": _FORMAT, "model": str(getattr(model, "source", "")), "model_sha1": _model_fingerprint(model)}
    meta = root / _RUN
    if meta.is_file():
        try:
            old = json.loads(meta.read_text())
        except ValueError:
            old = None
        if old != run:
            raise ValueError(
                f"{root}: was started with another model or format ({old}); pass --overwrite to start afresh"
            )
    else:
        _atomic_json(run, meta)
    done: dict[str, dict[str, Any]] = {}
    for m in sorted((root / _BATCHES).glob("*.json")):
        try:
            marker = json.loads(m.read_text())
            done[marker["batch"]] = marker
        except (ValueError, KeyError):
            m.unlink()  # cannot happen with atomic writes; a damaged marker is an unfinished batch
    keep = {p for marker in done.values() for p in marker["parts"]}
    for f in list(root.rglob("*")):
        if not f.is_file() or (f.parent == root and not f.name.startswith(".")):
            continue
        if f.name.startswith("."):
            f.unlink()  # a temporary of a write that did not finish
        elif f.parent.name != _BATCHES and f.relative_to(root).as_posix() not in keep:
            f.unlink()  # a part of a batch that did not finish: it runs again
    return done


def curves_dataset(
    jobs: Iterable[Mapping[str, str]],
    model: Any,
    root: str | os.PathLike[str],
    *,
    scheduler: Any = "threads",
    batch_size: int | None = None,
    reader_options: Mapping[str, Any] | None = None,
    overwrite: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> dict[str, Any]:
    """Files -> cycles -> a Parquet curves dataset partitioned by subject, on Dask.

    Parameters
    ----------
    jobs : iterable of dict
        ``file``, ``subject``, ``session``, ``trial`` and optionally ``static``
        per recording (what ``mocapfda curves`` makes of a manifest). Paths
        must be readable by the workers (a shared file system on a cluster).
    model : MarkerModel
        :func:`mocapfda.model.load_model`'s result.
    root : path
        The dataset folder (created). The workers write there.
    scheduler : {"sync", "threads", "processes"}, address str or distributed.Client
        A local Dask scheduler, or a running ``dask.distributed`` scheduler.
    batch_size : int, optional
        Files per task; default about 4 tasks per core (1 to 32 files).
    reader_options : dict, optional
        ``units`` / ``rate`` for wide CSV tables.
    overwrite : bool
        Delete what ``root`` holds and start afresh; otherwise a run in the
        same folder continues where an earlier one stopped.
    progress : callable(done, total), optional
        Called as batches finish.

    Returns
    -------
    dict
        ``dataset`` (path), ``files``, ``processed``, ``failed`` (file, error),
        ``per_file`` (the reports of :func:`mocapfda.sessions.process_file`),
        ``batches`` (run now), ``resumed`` (batches found done).
    """
    work: list[dict[str, str]] = [dict(j) for j in jobs]
    for j in work:
        for k in ("file", "subject", "session", "trial"):
            if k not in j:
                raise ValueError(f"a job lacks {k!r}: each needs file, subject, session, trial[, static]")
        j["file"] = str(Path(j["file"]).absolute())  # workers may run elsewhere
        j["static"] = str(Path(j["static"]).absolute()) if j.get("static") else ""
    if batch_size is not None and (isinstance(batch_size, bool) or not isinstance(batch_size, int) or batch_size < 1):
        raise ValueError(f"batch_size must be a positive integer, got {batch_size!r}")
    out = Path(root)
    runner = _Runner(scheduler)  # checks the scheduler before touching the folder
    try:
        done = _prepare_root(out, model, overwrite)
        finished = {i for marker in done.values() for i in marker["jobs"]}
        todo = [j for j in work if _identity(j) not in finished]
        if batch_size is None:
            cores = os.cpu_count() or 1
            if runner.client is not None:
                cores = max(1, sum(runner.client.nthreads().values()))
            batch_size = int(min(32, max(1, -(-len(todo) // (4 * cores)))))
        # the files of one static trial stay together where they can: it is read once per batch
        todo.sort(key=lambda j: (j.get("static", ""), j["subject"], j["session"]))
        batches = [todo[k : k + batch_size] for k in range(0, len(todo), batch_size)]
        markers: list[dict[str, Any]] = list(done.values())
        lost: list[dict[str, str]] = []
        count = [0]

        def on_done(k: int, marker: dict[str, Any]) -> None:
            markers.append(marker)
            count[0] += 1
            if progress is not None:
                progress(count[0], len(batches))

        def on_error(k: int, exc: BaseException) -> None:
            text = " ".join(str(exc).split()) or type(exc).__name__
            for j in batches[k]:
                lost.append(
                    {"file": j["file"], "error": f"{j['file']}: the task failed ({type(exc).__name__}: {text})"}
                )
            count[0] += 1
            if progress is not None:
                progress(count[0], len(batches))

        calls = [(_batch_key(b), b, model, dict(reader_options or {}), str(out)) for b in batches]
        runner.map(_run_batch, calls, on_done, on_error)
    finally:
        runner.close()
        _close_readers()
    wanted = {_identity(j) for j in work}
    reports = [r for m in markers for r in m["reports"]]
    failed = [f for m in markers for f in m["failed"]] + lost
    return {
        "dataset": str(out),
        "files": len(wanted),
        "processed": len(reports),
        "failed": failed,
        "per_file": reports,
        "batches": len(batches),
        "resumed": len(done),
    }


# ---------------------------------------------------------------- f-PCA over the dataset


@lru_cache(maxsize=8)
def _fit_map(grid: tuple[float, ...], n_basis: int | None) -> tuple[Any, NDArray[np.float64], NDArray[np.float64]]:
    """The filter's default basis on this grid, smooth_basis' map values -> coefficients, and the basis matrix."""
    from mocapfda import rfda
    from mocapfda.filter import default_basis, default_n_basis

    g = np.asarray(grid, dtype=np.float64)
    basis = default_basis((float(g[0]), float(g[-1])), default_n_basis(g.size) if n_basis is None else n_basis)
    par = rfda.fdpar(basis, lambda_=0.0)
    # y2cmap depends on the grid and the basis only: any values give it
    y2cmap = np.asarray(rfda.smooth_basis(g, np.zeros((g.size, 2)), par).y2cmap, dtype=np.float64)
    phi = np.asarray(rfda.basis_matrix(basis, g), dtype=np.float64)
    return basis, y2cmap, phi


def _session_grids(table: pd.DataFrame, where: str) -> dict[str, Any]:
    """{variable: FDataGrid of the session curves} of one partition (NaN curves refused)."""
    from mocapfda.sessions import curves_to_fdatagrid, session_curves, variables_of

    sess = session_curves(table)
    out = {}
    for var in variables_of(sess):
        fd = curves_to_fdatagrid(sess, var)
        if np.isnan(fd.data_matrix).any():
            raise ValueError(f"{where}, {var}: a session curve has NaN (no cycle kept at some points)")
        out[var] = fd
    return out


def _merge(a: tuple[int, Any, Any] | None, b: tuple[int, Any, Any]) -> tuple[int, Any, Any]:
    """Chan et al.'s pairwise update of (count, mean, centred sum of squares)."""
    if a is None:
        return b
    na, ma, sa = a
    nb, mb, sb = b
    n = na + nb
    d = mb - ma
    mean = ma + d * (nb / n)
    # a K x K sum of squares (coefficients) or one per point (values)
    ss = sa + sb + (np.multiply.outer(d, d) if np.ndim(sa) == 2 else d * d) * (na * nb / n)
    return n, mean, ss


def _moments(x: NDArray[np.float64], outer: bool) -> tuple[int, Any, Any]:
    m = x.mean(axis=0)
    c = x - m
    return x.shape[0], m, (c.T @ c if outer else (c * c).sum(axis=0))


def _pass1(subject: str, folder: str, n_basis: int | None) -> dict[str, Any]:
    """A task: per variable, the moments of the partition's basis coefficients; and the grid."""
    grids = _session_grids(_read_partition(subject, Path(folder)), f"subject {subject!r}")
    out = {}
    for var, fd in grids.items():
        grid = tuple(float(v) for v in fd.grid_points[0])
        _, y2cmap, _ = _fit_map(grid, n_basis)
        coef = fd.data_matrix[..., 0] @ y2cmap.T  # (n_sessions, K)
        out[var] = {"grid": grid, "coef": _moments(coef, outer=True), "values": _moments(fd.data_matrix[..., 0], False)}
    return out


def _surrogate(n: int, mean: NDArray[np.float64], ss: NDArray[np.float64]) -> NDArray[np.float64]:
    """2K coefficient vectors whose mean is ``mean`` and whose second moment about it is ``ss / n``.

    With ``ss / n = U diag(s) U'``, the rows ``mean +- sqrt(K s_k) u_k``
    average to ``mean`` and give ``sum_k s_k u_k u_k' = ss / n``, so
    ``pca_fd`` on them has the cohort's harmonics and eigenvalues (it sees
    curves only through these two moments) without the cohort in memory.
    """
    k = mean.size
    s, u = np.linalg.eigh((ss + ss.T) / (2.0 * n))
    half = u * np.sqrt(np.clip(s, 0.0, None) * k)  # columns sqrt(K s_k) u_k
    return np.vstack([mean + half.T, mean - half.T])


def fpca_dataset(
    root: str | os.PathLike[str],
    *,
    n_components: int | float = 1,
    keep: Keep = "dominant",
    scheduler: Any = "threads",
    n_basis: int | None = None,
) -> dict[str, Any]:
    """Pass 1 of :func:`filter_dataset`: one f-PCA filter per variable over all session curves of a dataset.

    Returns
    -------
    dict
        ``{variable: {"filter": fitted FPCAFilter, "n": sessions, "grid": ...}}``;
        ``filter.pca_`` is what :func:`mocapfda.rfda.pca_fd` returns on the
        whole set's coefficients (its ``scores`` are those of the surrogate:
        pass 2 computes the real ones).
    """
    from skfda import FDataBasis

    from mocapfda.filter import FPCAFilter

    parts = dataset_partitions(root)
    acc: dict[str, dict[str, Any]] = {}

    def on_done(k: int, res: dict[str, Any]) -> None:
        for var, r in res.items():
            a = acc.setdefault(var, {"grid": r["grid"], "coef": None})
            if tuple(a["grid"]) != tuple(r["grid"]):
                raise ValueError(f"{var}: subject {parts[k][0]!r} is sampled on another grid; time-normalise alike")
            a["coef"] = _merge(a["coef"], r["coef"])

    errors: list[str] = []
    runner = _Runner(scheduler)
    try:
        runner.map(_pass1, [(s, str(d), n_basis) for s, d in parts], on_done, lambda k, e: errors.append(str(e)))
    finally:
        runner.close()
    if errors:
        raise ValueError(errors[0])
    fitted = {}
    for var, a in acc.items():
        n, mean, ss = a["coef"]
        n_avail = min(mean.size, n - 1)
        if n < 2:
            raise ValueError(f"{var}: {n} session(s) in the dataset; the filter needs at least 2")
        if (
            isinstance(n_components, (int, np.integer))
            and not isinstance(n_components, bool)
            and n_components > n_avail
        ):
            raise ValueError(f"{var}: n_components={n_components} but only {n_avail} modes exist ({n} sessions)")
        basis, _, _ = _fit_map(tuple(a["grid"]), n_basis)
        filt = FPCAFilter(n_components=n_components, keep=keep).fit(FDataBasis(basis, _surrogate(n, mean, ss)))
        fitted[var] = {"filter": filt, "n": int(n), "grid": a["grid"]}
    return fitted


def _pass2(subject: str, folder: str, fitted: Mapping[str, Any], out: str, n_basis: int | None) -> dict[str, Any]:
    """A task: the partition's scores and filtered session curves, written to ``out``; moments for the summary."""
    from skfda import FDataBasis

    from mocapfda.sessions import SESSION_CYCLE, SESSION_TRIAL

    grids = _session_grids(_read_partition(subject, Path(folder)), f"subject {subject!r}")
    rows, scores, moments = [], [], {}
    for var, fd in grids.items():
        filt = fitted[var]["filter"]
        basis, y2cmap, phi = _fit_map(tuple(float(v) for v in fd.grid_points[0]), n_basis)
        data = fd.data_matrix[..., 0]
        coef = data @ y2cmap.T
        residual = data - coef @ phi.T  # the grid residual FPCAFilter keeps (keep_residual=True)
        x = FDataBasis(basis, coef)
        kept = np.asarray(filt.transform(x).coefficients, dtype=np.float64)
        values = kept @ phi.T + residual
        s = filt.project(x)
        sessions = [name.split("/", 1)[1] for name in fd.sample_names]
        joint, angle = var.split(".", 1)
        n, p = values.shape
        pct = np.asarray(fd.grid_points[0], dtype=np.float64)
        rows.append(
            pd.DataFrame(
                {
                    "session": np.repeat(sessions, p),
                    "trial": SESSION_TRIAL,
                    "cycle": SESSION_CYCLE,
                    "joint": joint,
                    "angle": angle,
                    "pct": np.tile(pct, n),
                    "value": values.reshape(-1),
                }
            )
        )
        scores.append(
            pd.DataFrame(
                {
                    "session": np.repeat(sessions, s.shape[1]),
                    "joint": joint,
                    "angle": angle,
                    "component": np.tile(np.arange(1, s.shape[1] + 1), n),
                    "score": s.reshape(-1),
                }
            )
        )
        moments[var] = {"before": _moments(data, False), "after": _moments(values, False)}
    root = Path(out)
    for name, parts in (("curves.parquet", rows), ("scores.parquet", scores)):
        if parts:
            d = _part_dir(root / name, subject)
            d.mkdir(parents=True, exist_ok=True)
            _atomic_parquet(pd.concat(parts, ignore_index=True), d / "part-0.parquet")
    return moments


def filter_dataset(
    root: str | os.PathLike[str],
    out: str | os.PathLike[str],
    *,
    n_components: int | float = 1,
    keep: Keep = "dominant",
    by: str = "none",
    scheduler: Any = "threads",
    n_basis: int | None = None,
) -> dict[str, Any]:
    """The f-PCA filter over a curves dataset, on Dask, one subject partition per task.

    Parameters
    ----------
    root : path
        A dataset written by :func:`curves_dataset` (cycle or session rows).
    out : path
        Folder for ``curves.parquet/`` (filtered session curves) and, with
        ``by="none"``, ``scores.parquet/`` (subject, session, joint, angle,
        component, score), each partitioned by subject like the input.
    n_components, keep
        As :class:`mocapfda.filter.FPCAFilter`'s ``n_components`` and ``keep``.
    by : {"none", "subject"}
        ``"none"``: one filter per variable over every session of the
        dataset, out of core (two passes, see the module's notes); equals
        :func:`mocapfda.commands.filter.filter_table` with ``by="none"`` on
        the whole table. ``"subject"``: each partition filtered on its own
        (each task runs ``filter_table``; no scores are written).
    scheduler
        As :func:`curves_dataset`.
    n_basis : int, optional
        Size of the filter's default B-spline basis.

    Returns
    -------
    dict
        The summary (as ``mocapfda filter``'s summary.json).
    """
    if by not in ("none", "subject"):
        raise ValueError(f"by must be 'none' or 'subject', got {by!r}")
    dest = Path(out)
    parts = dataset_partitions(root)
    for name in ("curves.parquet", "scores.parquet"):
        if (dest / name).exists():
            shutil.rmtree(dest / name) if (dest / name).is_dir() else (dest / name).unlink()
    summary: dict[str, Any] = {"n_components": n_components, "keep": keep, "by": by, "variables": {}}
    errors: list[str] = []
    if by == "subject":
        results: dict[int, Any] = {}
        runner = _Runner(scheduler)
        try:
            runner.map(
                _filter_partition,
                [(s, str(d), n_components, keep, str(dest)) for s, d in parts],
                lambda k, r: results.__setitem__(k, r),
                lambda k, e: errors.append(str(e)),
            )
        finally:
            runner.close()
        if errors:
            raise ValueError(errors[0])
        for k in sorted(results):
            for var, groups in results[k]["variables"].items():
                summary["variables"].setdefault(var, {}).update(groups)
        return summary
    fitted = fpca_dataset(root, n_components=n_components, keep=keep, scheduler=scheduler, n_basis=n_basis)
    acc: dict[str, dict[str, Any]] = {}

    def on_done(k: int, res: dict[str, Any]) -> None:
        for var, r in res.items():
            a = acc.setdefault(var, {"before": None, "after": None})
            a["before"] = _merge(a["before"], r["before"])
            a["after"] = _merge(a["after"], r["after"])

    runner = _Runner(scheduler)
    try:
        runner.map(
            _pass2,
            [(s, str(d), fitted, str(dest), n_basis) for s, d in parts],
            on_done,
            lambda k, e: errors.append(str(e)),
        )
    finally:
        runner.close()
    if errors:
        raise ValueError(errors[0])
    for var, a in acc.items():
        filt = fitted[var]["filter"]
        n = a["before"][0]
        before = float(np.mean(a["before"][2] / (n - 1)))  # metrics.between_session_variance, ddof=1
        after = float(np.mean(a["after"][2] / (n - 1)))
        summary["variables"][var] = {
            "all": {
                "sessions": int(n),
                "variance_before": before,
                "variance_after": after,
                "reduction_pct": 100.0 * (1.0 - after / before) if before > 0 else None,
                "n_components": int(filt.n_components_),
                "explained_variance_ratio": [float(v) for v in filt.explained_variance_ratio_],
            }
        }
    return summary


def _filter_partition(subject: str, folder: str, n_components: Any, keep: Keep, out: str) -> dict[str, Any]:
    """A task of ``by="subject"``: the in-memory filter on one partition, written back."""
    from mocapfda.pipeline import filter_table

    table = _read_partition(subject, Path(folder))
    filtered, summary = filter_table(table, n_components, "subject", keep)
    d = _part_dir(Path(out) / "curves.parquet", subject)
    d.mkdir(parents=True, exist_ok=True)
    _atomic_parquet(filtered.drop(columns="subject"), d / "part-0.parquet")
    return summary
