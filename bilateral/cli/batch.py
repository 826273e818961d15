"""``bilateral batch SCENARIO... [--set K=V] [--sweep K=V1,V2,...] [--out DIR]``: many runs.

Every scenario given is combined with every point of the sweep grid (the Cartesian product of
the ``--sweep`` keys); ``--set`` applies to all runs. The runs execute in compiled calls on
every core (:func:`bilateral.simulate_batch`), in chunks whose logged traces fit
``--max-memory`` (a run larger than that is a chunk of its own) and whose length is a multiple
of the worker count where it can be; one metrics row per run goes to ``DIR/batch.csv``, in run
order, and the runs' resolved settings to ``DIR/batch.json``. Both are written atomically,
``batch.csv`` last; ``DIR`` defaults to ``results/batch-<name of the first scenario>``.

Ctrl-C stops the batch within about a second and keeps every run that finished: ``batch.csv``
still has one row per run, those that did not finish with status ``interrupted`` (the time
reached in ``t_fail``, no metrics), and ``batch.json`` says ``"status": "interrupted"``, so the
folder is half-written (a rerun replaces it without ``--force``); the exit status is 130. On a
terminal, a line on stderr shows the runs done and the time left.

Output folder, ``--force`` and exit status follow the policy of every command
(``docs/cli.md``): 0 when every run completed, 3 when any diverged (``batch.csv`` is written
all the same, the diverged runs marked in its ``status`` column), 2 for bad input. More
``--workers`` than cores are capped at the cores, with a warning.
"""

from __future__ import annotations

import argparse
import csv
import io
import itertools
import json
import sys
from pathlib import Path

# Chunks of at most 32 MB of traces reuse the same memory from one chunk to the next: the C
# allocator keeps freed blocks up to 32 MB (glibc's largest mmap threshold) for reuse, while
# larger ones go back to the system and return as fresh pages, whose first touch can cost
# more than the simulation (measured: 32 runs of paper-fig4 in 1.5 s at 32 MB, 2.4-4 s at
# 512 MB, on the project's 2-core virtual machines).
DEFAULT_CHUNK_MB = 32.0

SWEEP_HELP = ("vary a scenario value over a list, e.g. --sweep controllers.slave.k_g=1,2,4 "
              "(values are TOML: 1e-3, \"sign\", [1, 2, 3]); several --sweep form a grid")

# metrics copied into the CSV, per-axis lists spread over columns _0.._2
_SCALARS = ("status", "cause", "t_fail", "steps", "duration_s", "rms_position_error_norm",
            "max_position_error", "rms_master_effort", "rms_slave_effort", "chattering_index",
            "wall_time_s")
_VECTORS = ("rms_position_error", "max_abs_position_error", "rms_velocity_error",
            "rms_force_error")


def register(sub) -> None:
    p = sub.add_parser("batch", help="run many scenarios or a parameter sweep on every core, "
                       "one metrics row per run")
    p.add_argument("scenarios", nargs="+", metavar="SCENARIO",
                   help="built-in names (see `bilateral list`) or .toml files")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a value in every run, e.g. --set simulation.duration=5")
    p.add_argument("--sweep", action="append", default=[], metavar="KEY=V1,V2,...",
                   help=SWEEP_HELP)
    p.add_argument("--out", default=None, help="results folder (batch.csv, batch.json; "
                   "default: results/batch-<name of the first scenario>)")
    p.add_argument("--workers", type=int, default=None,
                   help="worker threads (default and most: every core)")
    p.add_argument("--max-memory", type=float, default=DEFAULT_CHUNK_MB, metavar="MB",
                   help="memory for the logged traces of one chunk of runs [MB] "
                        f"(default {DEFAULT_CHUNK_MB:g}; see simulation.log_every)")
    p.add_argument("--force", action="store_true",
                   help="replace a batch the results folder holds (batch.csv)")
    # exit status 3 on divergence is the rule now; the option is accepted so that scripts
    # written for earlier versions still run
    p.add_argument("--fail-on-divergence", action="store_true", help=argparse.SUPPRESS)
    p.set_defaults(func=run)


def split_values(text: str) -> list[str]:
    """Split ``"1, [2, 3], 'a,b'"`` at the commas outside brackets and quotes."""
    parts, depth, quote, cur = [], 0, "", []
    for ch in text:
        if quote:
            quote = "" if ch == quote else quote
        elif ch in "\"'":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append("".join(cur).strip())
            cur = []
            continue
        cur.append(ch)
    parts.append("".join(cur).strip())
    return parts


def parse_sweeps(items: list[str]) -> list[tuple[str, list]]:
    """``["a.b=1,2", ...]`` as ``[("a.b", [1, 2]), ...]`` (values parsed as TOML)."""
    from ..errors import ScenarioError
    from ..scenario import parse_override_value as _parse_override_value

    out = []
    for item in items:
        if "=" not in item:
            raise ScenarioError(f"--sweep {item}: expected key=v1,v2,..., for example "
                                "controllers.slave.k_g=1,2,4")
        key, text = item.split("=", 1)
        values = [v for v in split_values(text) if v != ""]
        if not key.strip() or not values:
            raise ScenarioError(f"--sweep {item}: expected key=v1,v2,..., for example "
                                "controllers.slave.k_g=1,2,4")
        out.append((key.strip(), [_parse_override_value(v) for v in values]))
    keys = [k for k, _ in out]
    if len(set(keys)) != len(keys):
        raise ScenarioError(f"--sweep: each key once, got {', '.join(keys)}")
    return out


def build_runs(sources, overrides, sweeps) -> list[tuple[str, dict, object]]:
    """Every (source, sweep point) pair as ``(source, point, Scenario)``, validated up front."""
    from ..scenario import load_scenario, parse_overrides

    base = parse_overrides(overrides)
    keys = [k for k, _ in sweeps]
    grid = list(itertools.product(*[v for _, v in sweeps])) if sweeps else [()]
    runs = []
    for source in sources:
        for values in grid:
            point = dict(zip(keys, values))
            runs.append((source, point, load_scenario(source, {**base, **point})))
    return runs


def _chunks(runs, max_bytes: float, workers: int):
    """Consecutive runs whose traces fit ``max_bytes``, trimmed to a multiple of ``workers``
    (so that no thread idles at the end of a chunk) unless that would leave fewer."""
    from ..batch import log_bytes

    i = 0
    while i < len(runs):
        j, size = i, 0
        while j < len(runs) and (j == i or size + log_bytes(runs[j][2]) <= max_bytes):
            size += log_bytes(runs[j][2])
            j += 1
        if j - i > workers and j < len(runs):
            j = i + (j - i) // workers * workers
        yield runs[i:j]
        i = j


def _row(index, source, point, keys, scenario, metrics) -> dict:
    row = {"run": index, "scenario": scenario.name, "source": str(source)}
    for k in keys:
        v = point[k]
        row[k] = json.dumps(v) if isinstance(v, (list, dict)) else v
    for k in _SCALARS:
        row[k] = metrics[k]
    for k in _VECTORS:
        vals = metrics[k] or [None, None, None]
        for i, v in enumerate(vals):
            row[f"{k}_{i}"] = v
    row["scenario_sha256"] = scenario.sha256()
    return row


def worker_count(asked: int | None) -> int:
    """The worker threads for ``--workers asked``: every core if ``None``; more than the cores
    are capped at the cores, with a warning (they would only take turns)."""
    import warnings

    from ..batch import default_workers
    from ..errors import BilateralWarning

    cores = default_workers()
    if asked is None:
        return cores
    if asked > cores:
        warnings.warn(f"--workers {asked}: this machine runs {cores} threads at once (its "
                      f"cores); using {cores}", BilateralWarning, stacklevel=2)
        return cores
    return asked


def _interrupted_row(index, source, point, keys, scenario, trace) -> dict:
    """The row of a run the interrupt stopped (``trace``) or left without a result (``None``):
    status ``interrupted``, the time reached in ``t_fail``, no metrics."""
    row = _row(index, source, point, keys, scenario, {k: None for k in (*_SCALARS, *_VECTORS)})
    row["status"] = "interrupted"
    if trace is None:
        row["cause"], row["steps"] = "the batch was interrupted before this run finished", 0
    else:
        row["cause"], row["t_fail"], row["steps"] = trace.cause, trace.t_fail, trace.n_rows
    return row


def _claim(out, force: bool):
    """:func:`~bilateral.results.claim_out_dir` for a batch: a ``batch.csv`` that an
    interrupted batch kept (its ``batch.json`` says ``"status": "interrupted"``) is no complete
    result and is replaced without ``force``."""
    from pathlib import Path

    from ..results import _read_json_dict, claim_out_dir

    old = _read_json_dict(Path(out) / "batch.json") if (Path(out) / "batch.json").is_file() else None
    interrupted = bool(old) and old.get("status") == "interrupted"
    return claim_out_dir(out, "batch.csv", "a batch", force=force or interrupted)


def _write_csv(path, rows) -> None:
    from ..results import atomic_write_text

    buf = io.StringIO()
    names = list(dict.fromkeys(k for row in rows for k in row))  # chain arms: d columns each
    writer = csv.DictWriter(buf, fieldnames=names, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: ("" if row.get(k) is None else row[k]) for k in names})
    atomic_write_text(path, buf.getvalue())


def run(args) -> int:
    from ..batch import simulate_batch
    from ..errors import ScenarioError, SimulationInterrupted
    from ..metrics import compute_metrics, provenance
    from ..results import atomic_write_json, remove_file
    from .main import EXIT_DIVERGED, EXIT_INTERRUPTED, EXIT_OK
    from .progress import RunsProgress

    sweeps = parse_sweeps(args.sweep)
    runs = build_runs(args.scenarios, args.overrides, sweeps)
    if args.workers is not None and args.workers < 1:
        raise ScenarioError(f"--workers: expected an integer >= 1, got {args.workers}")
    if not args.max_memory > 0:
        raise ScenarioError(f"--max-memory: expected a value > 0 [MB], got {args.max_memory}")
    workers = worker_count(args.workers)
    out = _claim(args.out or f"results/batch-{runs[0][2].name}", args.force)
    remove_file(out / "batch.json")  # until this batch completes, the folder holds no result
    keys = [k for k, _ in sweeps]
    rows, index, stopped = [], 0, None
    with RunsProgress("batch", [sc.simulation.n_steps for _, _, sc in runs]) as progress:
        try:
            for chunk in _chunks(runs, args.max_memory * 1e6, workers):
                try:
                    traces = simulate_batch([sc for _, _, sc in chunk], workers=workers,
                                            progress=progress.chunk(index, len(chunk)))
                except SimulationInterrupted as exc:
                    traces, stopped = exc.traces, exc
                for (source, point, scenario), trace in zip(chunk, traces):
                    if trace.status == "interrupted":
                        rows.append(_interrupted_row(index, source, point, keys, scenario,
                                                     trace))
                    else:
                        rows.append(_row(index, source, point, keys, scenario,
                                         compute_metrics(trace).to_json_dict()))
                    index += 1
                del traces
                if stopped is not None:
                    break
        except KeyboardInterrupt as exc:  # between two chunks, or while measuring the runs
            stopped = exc
    for source, point, scenario in runs[index:]:  # the chunks never started
        rows.append(_interrupted_row(index, source, point, keys, scenario, None))
        index += 1
    finished = [r["run"] for r in rows if r["status"] != "interrupted"]
    manifest = {
        "status": "interrupted" if stopped is not None else "complete",
        "provenance": provenance(None),
        "command": ["bilateral", "batch", *sys.argv[2:]] if sys.argv[1:2] == ["batch"] else None,
        "overrides": list(args.overrides),
        "sweeps": {k: v for k, v in sweeps},
        "runs": [{"run": i, "source": str(src), "point": pt, "scenario": sc.resolved()}
                 for i, (src, pt, sc) in enumerate(runs)],
    }
    if stopped is not None:
        manifest["finished_runs"] = finished
    atomic_write_json(out / "batch.json", manifest)
    _write_csv(out / "batch.csv", rows)
    diverged = sum(1 for r in rows if r["status"] not in ("ok", "interrupted"))
    if stopped is not None:
        print(f"bilateral: interrupted; the {len(finished)} of {len(rows)} runs that finished "
              f"are in {out / 'batch.csv'} (the others: status interrupted; batch.json: status "
              "interrupted, a rerun replaces it)", file=sys.stderr)
        return EXIT_INTERRUPTED
    print(f"batch: {len(rows)} runs, {len(rows) - diverged} ok, {diverged} diverged; "
          f"results in {out / 'batch.csv'}")
    return EXIT_DIVERGED if diverged else EXIT_OK
