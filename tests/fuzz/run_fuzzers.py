"""Runs every fuzz target for a bounded time, one after another, and reports.

    python tests/fuzz/run_fuzzers.py --build build-fuzz --seconds 60 --out reports

C++ targets are the libFuzzer binaries BUILD/fuzz_<name> (tests/fuzz/CMakeLists.txt);
Python targets the atheris scripts tests/fuzz/fuzz_py_<name>.py, target py_<name>.
Each starts from its checked-in seeds, tests/fuzz/corpus/<target>/, which it
only reads: what it finds new goes to BUILD/corpus/<target>/, kept between
runs, and a crashing input to BUILD/artifacts/<target>/. Writes
OUT/fuzz/<target>.json (time, executions, coverage, crashes) and OUT/fuzz.md;
exits 1 if any target crashed. A crash is fixed, then its input goes to
tests/fuzz/regressions/<target>/, which `make test` replays.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import subprocess
import sys
import time
from pathlib import Path

FUZZ = Path(__file__).resolve().parent
ROOT = FUZZ.parents[1]
# What libFuzzer writes for each kind of failure, as the artifact's name prefix.
FAILURES = ("crash", "leak", "timeout", "oom")


def targets(build: Path, python: str) -> dict[str, list[str]]:
    """Each target's command, C++ first."""
    found = {
        p.name[len("fuzz_") :]: [str(p)] for p in sorted(build.glob("fuzz_*")) if p.is_file() and os.access(p, os.X_OK)
    }
    for script in sorted(FUZZ.glob("fuzz_py_*.py")):
        found[script.stem[len("fuzz_") :]] = [python, str(script)]
    return found


def stat(log: str, name: str) -> float | None:
    m = re.search(rf"^stat::{name}:\s*(\d+)", log, re.M)
    return float(m.group(1)) if m else None


def last_status(log: str) -> dict[str, int]:
    """cov, ft and corp of libFuzzer's last status line (#N ... cov: C ft: F corp: U/...)."""
    lines = re.findall(r"^#\d+\s+\w+\s+(.*)$", log, re.M)
    out = {}
    for key in ("cov", "ft", "corp"):
        for line in reversed(lines):
            m = re.search(rf"\b{key}: (\d+)", line)
            if m:
                out[key] = int(m.group(1))
                break
    return out


def run_target(name: str, command: list[str], build: Path, seconds: int) -> dict:
    seeds = FUZZ / "corpus" / name
    corpus = build / "corpus" / name
    artifacts = build / "artifacts" / name
    logs = build / "logs"
    # The targets' scratch files (atheris ends by exit(), past Python's atexit clean-up) stay in BUILD.
    scratch = build / "tmp" / name
    for d in (corpus, artifacts, logs, scratch):
        d.mkdir(parents=True, exist_ok=True)
    before = {p.name for p in artifacts.iterdir()}
    argv = [
        *command,
        str(corpus),
        str(seeds),
        f"-max_total_time={seconds}",
        "-print_final_stats=1",
        "-timeout=10",
        "-rss_limit_mb=2048",
        f"-artifact_prefix={artifacts}/",
    ]
    start = time.monotonic()
    # The slack past -max_total_time: a last slow input and the final stats.
    try:
        proc = subprocess.run(
            argv,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            errors="replace",
            timeout=seconds + 120,
            cwd=ROOT,
            env={**os.environ, "TMPDIR": str(scratch)},
        )
        log, code = proc.stdout, proc.returncode
    except subprocess.TimeoutExpired as e:  # a hung target: its report says so, and the others still run
        out = e.stdout or ""
        log = (
            out.decode(errors="replace") if isinstance(out, bytes) else out
        ) + "\n=== ERROR: hung past the time allowed ===\n"
        code = None
    wall = time.monotonic() - start
    (logs / f"{name}.log").write_text(log)
    new = sorted(p for p in artifacts.iterdir() if p.name not in before and p.name.startswith(FAILURES))
    summary = re.findall(r"^SUMMARY: .*$|^=+ ERROR: .*$|^ === Uncaught Python exception: ===$", log, re.M)
    executions = stat(log, "number_of_executed_units")
    return {
        "target": name,
        "engine": "atheris" if name.startswith("py_") else "libFuzzer + ASan + UBSan",
        "seconds": round(wall, 1),
        "executions": int(executions) if executions is not None else None,
        "executions_per_second": round(executions / wall) if executions and wall > 0 else None,
        "coverage": last_status(log),
        "new_units": int(stat(log, "new_units_added") or 0),
        "peak_rss_mb": stat(log, "peak_rss_mb"),
        "seeds": len(list(seeds.iterdir())) if seeds.is_dir() else 0,
        "exit_code": code,
        "crashes": [
            {
                "file": str(p.relative_to(ROOT) if p.is_relative_to(ROOT) else p),
                "kind": next(k for k in FAILURES if p.name.startswith(k)),
            }
            for p in new
        ],
        "failure": summary[:3],
        "log": str((logs / f"{name}.log").relative_to(ROOT) if logs.is_relative_to(ROOT) else logs / f"{name}.log"),
    }


def machine() -> str:
    model = next(
        (
            line.split(":", 1)[1].strip()
            for line in Path("/proc/cpuinfo").read_text().splitlines()
            if line.startswith("model name")
        ),
        platform.processor(),
    )
    return f"{os.cpu_count()} × {model}, {platform.system()} {platform.release()}"


def markdown(results: list[dict]) -> str:
    lines = [
        "# Fuzzing",
        "",
        f"`make fuzz`: each target in turn for FUZZ_SECONDS (column s), one process at a time, on {machine()}.",
        "Written by tests/fuzz/run_fuzzers.py; per-target figures in reports/fuzz/<target>.json.",
        "",
        "| target | engine | s | executions | exec/s | coverage (cov / ft) | corpus | crashes |",
        "| --- | --- | ---: | ---: | ---: | --- | ---: | --- |",
    ]
    for r in results:
        cov = r["coverage"]
        crashes = ", ".join(f"{c['kind']}: `{c['file']}`" for c in r["crashes"]) or "none"
        if r["exit_code"] != 0 and not r["crashes"]:
            crashes = f"exit {r['exit_code']}, no artifact (see {r['log']})"
        lines.append(
            f"| {r['target']} | {r['engine']} | {r['seconds']} | {r['executions'] or 0:,} | "
            f"{r['executions_per_second'] or 0:,} | {cov.get('cov', '?')} / {cov.get('ft', '?')} | "
            f"{cov.get('corp', '?')} | {crashes} |"
        )
    fixed = sorted(p.relative_to(ROOT) for p in (FUZZ / "regressions").glob("*/*") if p.is_file())
    lines += ["", "Crashes found earlier, fixed, and replayed by `make test` (tests/fuzz/regressions/):", ""]
    lines += [f"- `{p}`" for p in fixed] or ["- none"]
    return "\n".join(lines) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", type=Path, default=ROOT / "build-fuzz")
    ap.add_argument("--seconds", type=int, default=60, help="per target")
    ap.add_argument("--python", default=sys.executable, help="the interpreter with atheris and sonarsim")
    ap.add_argument("--out", type=Path, default=ROOT / "reports")
    ap.add_argument("only", nargs="*", help="targets to run (default: all)")
    args = ap.parse_args()
    build = args.build.resolve()
    found = targets(build, args.python)
    unknown = set(args.only) - set(found)
    if unknown:
        print(f"unknown targets: {', '.join(sorted(unknown))} (known: {', '.join(found)})", file=sys.stderr)
        return 2
    (args.out / "fuzz").mkdir(parents=True, exist_ok=True)
    results = []
    for name, command in found.items():
        if args.only and name not in args.only:
            continue
        print(f"fuzz {name}: {args.seconds} s", flush=True)
        r = run_target(name, command, build, args.seconds)
        print(f"  {r['executions'] or 0:,} executions, {len(r['crashes'])} crashes, exit {r['exit_code']}", flush=True)
        (args.out / "fuzz" / f"{name}.json").write_text(json.dumps(r, indent=2) + "\n")
        results.append(r)
    # The summary covers every target with a report, this run's or an earlier one's.
    every = {r["target"]: r for r in (json.loads(p.read_text()) for p in sorted((args.out / "fuzz").glob("*.json")))}
    order = list(found)
    (args.out / "fuzz.md").write_text(
        markdown(sorted(every.values(), key=lambda r: order.index(r["target"]) if r["target"] in order else len(order)))
    )
    return 1 if any(r["crashes"] or r["exit_code"] != 0 for r in results) else 0


if __name__ == "__main__":
    sys.exit(main())
