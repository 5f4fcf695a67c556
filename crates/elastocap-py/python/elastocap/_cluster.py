"""A grid sweep on a Dask cluster: the grid's lines in shards, one task each.

Each line of a grid is its own warm-started path (``elastocap sweep``), so a
shard of lines computes exactly what the serial call computes for them. The
shards interleave the lines as ``elastocap sweep --shard K/N`` does (shard k
holds lines k, k + N, k + 2N, ...), and the merge puts every row, fold and
line summary back at its line of the whole grid: the result is the serial
call's, point for point. The client is the user's own
``dask.distributed.Client`` (a LocalCluster, a dask-jobqueue SLURMCluster,
a cloud cluster); this module imports nothing from dask itself.
"""

import math
from typing import Any, Dict, List, Optional, Sequence, Tuple

# the native module is imported inside the task: a worker process imports
# the installed package itself


def spec_values(text: str) -> List[float]:
    """The values of ``START:END:COUNT[:log]``, exactly as the CLI's
    ``--vary`` makes them (START and END exact, the others rounded to 15
    significant digits)."""
    parts = text.split(":")
    if len(parts) not in (3, 4) or (len(parts) == 4 and parts[3] != "log"):
        raise ValueError(f"{text!r} is not START:END:COUNT[:log]")
    start, end, count = float(parts[0]), float(parts[1]), int(parts[2])
    log = len(parts) == 4
    if count < 2:
        raise ValueError(f"{text!r}: COUNT must be at least 2")

    def tidy(x: float) -> float:
        return float(f"{x:.14e}")

    out = []
    for k in range(count):
        if k == 0:
            out.append(start)
        elif k + 1 == count:
            out.append(end)
        else:
            t = k / (count - 1)
            if log:
                out.append(tidy(math.exp(math.log(start) + t * (math.log(end) - math.log(start)))))
            else:
                out.append(tidy(start + t * (end - start)))
    return out


def _shard_task(scene, path, outer_name, outer_values, log, through_folds):
    """One shard on a worker: the serial sweep of its lines, one thread (the
    cluster spreads the work), with the worker that ran it."""
    import elastocap

    try:
        from distributed import get_worker

        worker = get_worker().address
    except (ImportError, ValueError):
        worker = None
    sw = elastocap.sweep(
        scene, {path[0]: path[1], outer_name: outer_values},
        log=log, through_folds=through_folds, threads=1,
    )
    return sw.rows, sw.results, sw.folds, sw.lines, worker


def sweep_on_client(
    client: Any,
    scene: Any,
    pairs: Sequence[Tuple[str, Any]],
    log: bool,
    through_folds: bool,
    shards: Optional[int],
) -> Tuple[List[Dict[str, Any]], List[Any], List[Dict[str, Any]], List[Dict[str, Any]], List[str]]:
    """Rows, results, folds and line summaries of the grid ``pairs`` (the
    path, then the lines' parameter) computed on ``client`` in ``shards``
    shards (default: two per worker, at most one per line), merged in line
    order; with the addresses of the workers that ran them."""
    if len(pairs) != 2:
        raise ValueError(
            "client= spreads a grid's lines over the cluster; a 1-D sweep is one path, each "
            "point warm-started from the one before (a fold is only found walking up to it), "
            "so it is not split: give a second vary entry, or run the path without client"
        )
    path, (outer_name, outer) = pairs
    values = spec_values(outer) if isinstance(outer, str) else [float(v) for v in outer]
    workers = list(client.scheduler_info().get("workers", {}))
    if shards is None:
        shards = max(1, 2 * len(workers))
    if not isinstance(shards, int) or shards < 1:
        raise ValueError(f"shards = {shards!r}; allowed: a positive integer")
    n = min(shards, len(values))
    futures = []
    for k in range(n):
        mine = values[k::n]
        # round-robin over the workers, another one allowed if it is gone
        where = [workers[k % len(workers)]] if workers else None
        futures.append(client.submit(
            _shard_task, scene, path, outer_name, mine, log, through_folds,
            workers=where, allow_other_workers=True, pure=False,
        ))
    parts = client.gather(futures)
    rows: List[Tuple[Tuple[int, int], Dict[str, Any], Any]] = []
    folds: List[Dict[str, Any]] = []
    lines: List[Dict[str, Any]] = []
    ran_on: List[str] = []
    for k, (p_rows, p_results, p_folds, p_lines, worker) in enumerate(parts):
        ran_on.append(worker)
        glob = lambda local: k + n * local  # noqa: E731  (line k + n i of the grid)
        for r, res in zip(p_rows, p_results):
            r = dict(r)
            r["line"] = glob(r["line"])
            rows.append(((r["line"], r["point"]), r, res))
        for f in p_folds:
            f = dict(f)
            f["line"] = glob(f["line"])
            folds.append(f)
        for s in p_lines:
            s = dict(s)
            s["line"] = glob(s["line"])
            lines.append(s)
    rows.sort(key=lambda t: t[0])
    # the serial call lists folds and summaries in line order, each line's in its own order
    folds.sort(key=lambda f: f["line"])
    lines.sort(key=lambda s: s["line"])
    return [r for _, r, _ in rows], [res for _, _, res in rows], folds, lines, ran_on


__all__ = ["spec_values", "sweep_on_client"]
