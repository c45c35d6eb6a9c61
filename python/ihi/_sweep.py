"""Parameter sweeps: ihi.sweep() over a grid or Monte-Carlo samples, serial (the library's thread
pool) or on a Dask cluster (``client=``), resumable from a results folder."""
from __future__ import annotations

import hashlib
import json
import os
import sys
import tempfile
import time
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _ihi

__all__ = ["sweep", "sweep_cases", "Case"]

# Columns that change between identical runs: never in a sweep table.
_VOLATILE = ("performance",)


class Case:
    """One case of a sweep: its index, its name (``case_00042``) and its values as
    (dotted key, TOML value text, table cell) triples."""

    __slots__ = ("index", "name", "values")

    def __init__(self, index: int, name: str, values: Sequence[Tuple[str, str, str]]) -> None:
        self.index = index
        self.name = name
        self.values = [tuple(v) for v in values]

    @property
    def overrides(self) -> List[Tuple[str, str]]:
        """(key, TOML value text) pairs for the base scenario."""
        return [(k, t) for k, t, _ in self.values]

    @property
    def params(self) -> Dict[str, Any]:
        """The values as Python objects (float, int, bool or str)."""
        return {k: _python_value(t, c) for k, t, c in self.values}

    def __repr__(self) -> str:
        return f"Case({self.index}, {self.name!r}, {self.params!r})"


def _python_value(toml_text: str, cell: str) -> Any:
    if toml_text.startswith('"'):
        return cell
    if toml_text in ("true", "false"):
        return toml_text == "true"
    try:
        return int(toml_text)
    except ValueError:
        return float(toml_text)


def sweep_cases(base_scenario: Union[str, "os.PathLike[str]"], grid: Optional[Mapping[str, Iterable[Any]]] = None, *,
                samples: Optional[int] = None, distributions: Optional[Mapping[str, Tuple[str, float, float]]] = None,
                seed: int = 0) -> List[Case]:
    """The cases of a sweep, in order, without running them (see ihi.sweep)."""
    grid_d = None if grid is None else {str(k): list(v) for k, v in grid.items()}
    dist_d = None if distributions is None else {str(k): tuple(v) for k, v in distributions.items()}
    return [Case(*c) for c in _ihi._expand_sweep(os.fspath(base_scenario), grid_d, int(samples or 0), dist_d, int(seed))]


def _run_case(base: str, overrides: List[Tuple[str, str]]) -> Union[Dict[str, Any], str]:
    """Runs one case (on whichever process calls it: a Dask worker): its summary dict, or its error message."""
    return _ihi._run_cases(base, [overrides], 1)[0]


def _write_json(path: str, obj: Any) -> None:
    # Into a temporary sibling, then renamed: a case file is complete or absent.
    fd, tmp = tempfile.mkstemp(prefix=".", suffix=".incomplete", dir=os.path.dirname(path))
    try:
        with os.fdopen(fd, "w") as f:
            json.dump(obj, f)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def _case_record(case: Case, outcome: Union[Dict[str, Any], str]) -> Dict[str, Any]:
    ok = isinstance(outcome, dict)
    summary = {k: v for k, v in outcome.items() if k not in _VOLATILE} if ok else None
    return {"index": case.index, "name": case.name, "values": [list(v) for v in case.values],
            "summary": summary, "error": None if ok else outcome}


class _Progress:
    """Cases done / total and failures so far: a tqdm bar when tqdm is importable (Debian:
    python3-tqdm), else a plain line on stderr per case."""

    def __init__(self, total: int, enabled: bool) -> None:
        self.total, self.done, self.failed, self.start = total, 0, 0, time.monotonic()
        self.bar = None
        self.enabled = enabled and total > 0
        if self.enabled:
            try:
                from tqdm import tqdm  # optional
                self.bar = tqdm(total=total, desc="ihi.sweep", unit="case", file=sys.stderr)
            except ImportError:
                self.bar = None

    def update(self, name: str, ok: bool) -> None:
        self.done += 1
        self.failed += 0 if ok else 1
        if not self.enabled:
            return
        if self.bar is not None:
            self.bar.set_postfix(failed=self.failed, refresh=False)
            self.bar.update(1)
            return
        elapsed = time.monotonic() - self.start
        left = elapsed / self.done * (self.total - self.done)
        print(f"ihi.sweep: [{self.done}/{self.total}] {name} {'ok' if ok else 'failed'} "
              f"({self.failed} failed, {elapsed:.0f} s elapsed, ~{left:.0f} s left)", file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _table(cases: List[Case], records: Dict[int, Dict[str, Any]]) -> Any:
    keys: List[str] = []
    for c in cases:
        for k, _, _ in c.values:
            if k not in keys:
                keys.append(k)
    summary_cols: List[str] = []
    index_cols: List[str] = []
    for c in cases:
        s = records[c.index]["summary"]
        if s is None:
            continue
        for k, v in s.items():
            if isinstance(v, (int, float)) and not isinstance(v, bool) and k not in summary_cols:
                summary_cols.append(k)
        for k in s.get("indices", {}):
            if "index." + k not in index_cols:
                index_cols.append("index." + k)
    cols: Dict[str, List[Any]] = {"case": [], "name": []}
    for k in keys:
        cols[k] = []
    cols["error"] = []
    for k in summary_cols + index_cols:
        cols[k] = []
    for c in cases:
        r = records[c.index]
        cols["case"].append(c.index)
        cols["name"].append(c.name)
        p = c.params
        for k in keys:
            cols[k].append(p.get(k))
        cols["error"].append(r["error"])
        s = r["summary"] or {}
        for k in summary_cols:
            cols[k].append(float(s.get(k, np.nan)))
        for k in index_cols:
            cols[k].append(float(s.get("indices", {}).get(k[len("index."):], np.nan)))
    try:
        import pandas as pd
    except ImportError:
        return {k: np.asarray(v) for k, v in cols.items()}
    return pd.DataFrame(cols)


def sweep(base_scenario: Union[str, "os.PathLike[str]"], grid: Optional[Mapping[str, Iterable[Any]]] = None, *,
          samples: Optional[int] = None, distributions: Optional[Mapping[str, Tuple[str, float, float]]] = None,
          seed: int = 0, client: Any = None, results_dir: Union[None, str, "os.PathLike[str]"] = None,
          threads: int = 0, progress: bool = False) -> Any:
    """A parameter study over a base scenario file.

    ``grid``: {dotted key: values}, every combination (the last key varies fastest), e.g.
    ``{"ice.thickness": [0.03, 0.04], "manoeuvre.drift_deg": [0, 10, 20]}``; or ``samples=N``
    Monte-Carlo cases drawn with ``seed`` from ``distributions``: {key: ("uniform", low, high) or
    ("normal", mean, std)}. Any scenario, ice or option key can be swept (``options.breaking_factor``).
    Each case is a deterministic, named sub-run (``case_00000``, ...): its values depend only on
    the sweep and its index.

    ``client``: a ``dask.distributed.Client`` to run the cases on its cluster (LocalCluster,
    dask-jobqueue's SLURMCluster, dask-kubernetes...); None runs them here on ``threads`` threads
    of the library's pool (0: one per core). The results are identical and in case order whatever
    the scheduling; a worker that dies has its cases recomputed by the scheduler.

    ``results_dir``: each finished case is written to ``results_dir/cases/NAME.json``; cases found
    there are not run again (resume), except those that failed, which run again. A folder of
    another sweep raises ValueError.

    ``progress``: cases done / total and failures so far on stderr (a tqdm bar when tqdm is
    installed, else a line per case).

    Returns a table (a pandas DataFrame, else a dict of numpy arrays), one row per case: ``case``,
    ``name``, the swept keys, ``error`` (None, or the case's error message: a failed case does not
    stop the sweep) and the summary statistics (``X_total_mean_N``, ..., ``index.NAME`` for the
    manoeuvre indices of free runs)."""
    base = os.path.abspath(os.fspath(base_scenario))
    cases = sweep_cases(base, grid, samples=samples, distributions=distributions, seed=seed)
    records: Dict[int, Dict[str, Any]] = {}
    case_dir = None
    if results_dir is not None:
        case_dir = os.path.join(os.fspath(results_dir), "cases")
        os.makedirs(case_dir, exist_ok=True)
        for c in cases:
            path = os.path.join(case_dir, c.name + ".json")
            if os.path.exists(path):
                with open(path) as f:
                    rec = json.load(f)
                if rec.get("index") != c.index or [tuple(v) for v in rec.get("values", [])] != c.values:
                    raise ValueError(f"{path}: a case of another sweep (its values differ); use a new results_dir")
                if rec.get("error") is None:  # a failed case runs again
                    records[c.index] = rec
    pending = [c for c in cases if c.index not in records]
    bar = _Progress(len(pending), progress)

    def finished(case: Case, outcome: Union[Dict[str, Any], str]) -> None:
        rec = _case_record(case, outcome)
        records[case.index] = rec
        if case_dir is not None:
            _write_json(os.path.join(case_dir, case.name + ".json"), rec)
        bar.update(case.name, rec["error"] is None)

    if client is None:
        _ihi._run_cases(base, [c.overrides for c in pending], int(threads),
                        lambda i, outcome: finished(pending[i], outcome))
    elif pending:
        from distributed import as_completed

        token = hashlib.sha1(json.dumps([base, [c.values for c in cases]]).encode()).hexdigest()[:12]
        futures = client.map(_run_case, [base] * len(pending), [c.overrides for c in pending],
                             key=[f"ihi-sweep-{token}-{c.name}" for c in pending], pure=False)
        by_key = {f.key: c for f, c in zip(futures, pending)}
        for fut in as_completed(futures):
            finished(by_key[fut.key], fut.result())
    bar.close()
    return _table(cases, records)
