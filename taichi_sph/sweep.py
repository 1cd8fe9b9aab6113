"""``taichi-sph sweep``: run a set of beach cases, several at once, and gather their breaker
indices into one table (breakers.csv) and the paper's Figs. 3, 9 and 10.

Each condition is an ordinary run (``taichi-sph run CASE --set ... --out DIR``) in its own
process with one thread, so N of them share N cores. A sweep that is interrupted resumes: a
condition whose run directory says ``completed`` is not rerun, an ``interrupted`` one resumes
from its checkpoint. Given ``--scheduler ADDRESS`` the same runs go to a Dask distributed
cluster (the optional extra ``pip install -e '.[cluster]'``) instead of local processes.
"""

import itertools
import json
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from .case.loading import apply_override, load_case
from .case.schema import CaseError, defaults


def conditions(cases: list[str], grid: dict[str, list[float]], base: str,
               common: list[str] = ()) -> list[dict]:
    """The sweep's runs: each named case as it is, then every combination of the grid's
    values applied to the base case; ``common`` overrides go to all. A condition is
    {name, case, overrides}."""
    out = [{"name": Path(c).stem, "case": c, "overrides": list(common)} for c in cases]
    keys = sorted(grid)
    for values in itertools.product(*(grid[k] for k in keys)) if keys else ():
        overrides = [f"{k}={v!r}" for k, v in zip(keys, values)] + list(common)
        named = [(k, v) for k, v in zip(keys, values) if len(grid[k]) > 1] or \
            list(zip(keys, values))  # name a condition by the values that vary
        tag = "_".join(f"{k.split('.')[-1]}{v:g}" for k, v in named)
        out.append({"name": f"{Path(base).stem}_{tag}", "case": base, "overrides": overrides})
    return out


def parse_grid(items: list[str]) -> dict[str, list[float]]:
    """``--grid wave.H0=0.06,0.08 geometry.beach_slope=0.1,0.2`` as {key: [values]}."""
    grid = {}
    for item in items:
        if "=" not in item:
            raise CaseError(f"--grid '{item}': expected section.key=v1,v2,...")
        key, values = item.split("=", 1)
        try:
            grid[key] = [float(v) for v in values.split(",") if v]
        except ValueError:
            raise CaseError(f"--grid '{item}': values must be numbers") from None
        apply_override(defaults(), f"{key}={grid[key][0]}")  # the key must exist
    return grid


def run_condition(condition: dict, out_dir: str) -> dict:
    """Run (or resume, or skip) one condition in a subprocess; return its summary's status.
    A plain function of plain data, so that a Dask worker can run it as well."""
    run_dir = Path(out_dir) / condition["name"]
    summary_path = run_dir / "summary.json"
    status = json.loads(summary_path.read_text())["status"] if summary_path.exists() else None
    if status == "completed":
        return {"name": condition["name"], "status": status, "skipped": True}
    cmd = [sys.executable, "-m", "taichi_sph.cli", "run", condition["case"], "--out",
           str(run_dir), "--threads", "1", "--quiet"]
    for o in condition["overrides"]:
        cmd += ["--set", o]
    if status in ("interrupted", "running") and (run_dir / "checkpoint" / "state.npz").exists():
        cmd.append("--resume")
    log = Path(out_dir) / f"{condition['name']}.log"
    with open(log, "w") as f:
        code = subprocess.call(cmd, stdout=f, stderr=subprocess.STDOUT)
    status = json.loads(summary_path.read_text())["status"] if summary_path.exists() else "failed"
    return {"name": condition["name"], "status": status, "exit": code, "log": str(log)}


def run_sweep(conds: list[dict], out_dir: Path, jobs: int,
              scheduler: str | None = None) -> list[dict]:
    """Run every condition (``jobs`` at once, or on a Dask cluster), then gather."""
    for c in conds:  # a bad condition fails here, before anything runs
        load_case(c["case"], c["overrides"])
    out_dir.mkdir(parents=True, exist_ok=True)
    if scheduler:
        from dask.distributed import Client

        with Client(scheduler) as client:
            futures = client.map(run_condition, conds, out_dir=str(out_dir), pure=False)
            results = client.gather(futures)
    else:
        with ThreadPoolExecutor(max_workers=jobs) as pool:
            results = list(pool.map(lambda c: run_condition(c, str(out_dir)), conds))
    gather(out_dir, [out_dir / c["name"] for c in conds])
    return results


def gather(out_dir: Path, run_dirs: list[Path]) -> Path:
    """breakers.csv and the figures from every completed run with a breaker analysis."""
    from .viz.breaker_plots import cases_from_runs, classification_chart, indices_plot, write_table

    done = [d for d in run_dirs if (d / "summary.json").exists()
            and "breaker" in json.loads((d / "summary.json").read_text())]
    rows = cases_from_runs(done)
    table = out_dir / "breakers.csv"
    write_table(rows, table)
    if rows:
        classification_chart(rows, out_dir / "classification.png")
        indices_plot(rows, out_dir / "breaker_indices.png")
    return table
