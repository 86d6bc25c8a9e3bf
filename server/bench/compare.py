"""make bench-compare: before and after on one machine, in one run.

Builds an earlier commit (BASE, default 2d1c41c) in a worktree of its own, with this tree's
server/bench/bench_fls.cpp dropped into it, so that both builds time the very same workloads
(the bench uses only pipeline calls both commits have; headers moved since are forwarded).
Then runs the two sonarsim-bench back to back, and the Oculus head and whole-vehicle benches
against both daemons, for a few rounds in alternating order (a shared VM's speed drifts by tens
of percent over minutes), and writes compare.md and compare.json: each workload's median and p95
before and after (the median over the rounds of each round's figure), and the ratio of the medians.

    .venv/bin/python server/bench/compare.py --base 2d1c41c --out reports/bench
"""

import argparse
import json
import shutil
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import bench_oculus
import bench_vehicle
from bench_common import cpu_model

ROOT = Path(__file__).resolve().parents[2]


# Headers the bench includes that have moved since BASE: each new path, the old one, and the names
# that moved with it into sonarsim::sonar. Where BASE lacks the new path, a forwarding header is
# written into its worktree, so the bench still compiles the same calls against it.
MOVED_HEADERS = {
    "sonar/fls_pipeline.hpp": ("daemon/fls_pipeline.hpp", ["daemon::FlsPipeline", "daemon::StageTimings"]),
    "sonar/msis/msis_config.hpp": ("sonar/msis_config.hpp", []),
    "sonar/msis/scan_schedule.hpp": ("sonar/scan_schedule.hpp", []),
}


def forward_moved_headers(src):
    for new, (old, names) in MOVED_HEADERS.items():
        path = src / "server" / "src" / new
        if path.exists():
            continue
        path.parent.mkdir(parents=True, exist_ok=True)
        using = "".join(f"using {name};\n" for name in names)
        body = f"namespace sonarsim::sonar {{\n{using}}}\n" if names else ""
        path.write_text(f'#pragma once\n#include "{old}"\n{body}')


def build_base(base, work):
    src = work / "src"
    if not src.exists():
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(src), base], check=True)
    subprocess.run(["git", "-C", str(src), "checkout", "--detach", "--force", base], check=True)
    for name in ("bench_fls.cpp", "bench_support.hpp"):
        shutil.copy(ROOT / "server" / "bench" / name, src / "server" / "bench" / name)
    forward_moved_headers(src)
    build = src / "build"
    subprocess.run(
        ["cmake", "-S", str(src), "-B", str(build), "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release"],
        check=True,
        stdout=subprocess.DEVNULL,
    )
    subprocess.run(["cmake", "--build", str(build), "--target", "sonarsim-bench", "sonarsimd"], check=True)
    return build


def bench(build, frames, out):
    subprocess.run(
        [str(build / "sonarsim-bench"), "--frames", str(frames), "--out", str(out)],
        check=True,
        stdout=subprocess.DEVNULL,
    )
    return json.loads((out / "fls.json").read_text())


def combine(runs):
    """One bench report whose every timing is the median of the rounds' (the first round's layout)."""
    out = json.loads(json.dumps(runs[0]))
    for i, scene in enumerate(out["scenes"]):
        for stage, summary in scene["stages"].items():
            for key in summary:
                summary[key] = statistics.median([r["scenes"][i]["stages"][stage][key] for r in runs])
    for i, term in enumerate(out["acoustic_terms"]):
        for part in ("binning_ms", "end_to_end_ms"):
            for key in term[part]:
                term[part][key] = statistics.median([r["acoustic_terms"][i][part][key] for r in runs])
    for i, ping in enumerate(out["ping360"]["ranges"]):
        for stage, summary in ping["stages"].items():
            for key in summary:
                summary[key] = statistics.median([r["ping360"]["ranges"][i]["stages"][stage][key] for r in runs])
    return out


def combine_oculus(runs):
    out = json.loads(json.dumps(runs[0]))
    for i, row in enumerate(out):
        for key in ("pings_per_s", "median_interval_ms", "p95_interval_periods"):
            row[key] = statistics.median([r[i][key] for r in runs])
    return out


def combine_vehicle(runs):
    out = json.loads(json.dumps(runs[0]))
    out["daemon_cores"] = statistics.median([r["daemon_cores"] for r in runs])
    for i, row in enumerate(out["streams"]):
        for key in ("hz", "rate_error", "p95_interval_periods", "max_interval_periods"):
            row[key] = statistics.median([r["streams"][i][key] for r in runs])
        row["error"] = "; ".join(sorted({r["streams"][i]["error"] for r in runs if r["streams"][i]["error"]})) or None
    return out


def rows(before, after):
    """(workload, stage, before, after) for every scene stage and acoustic-term row both have."""
    out = []
    old = {s["name"]: s for s in before["scenes"]}
    for s in after["scenes"]:
        if s["name"] in old:
            for stage in ("render", "readback", "binning", "end_to_end"):
                out.append((s["name"], stage, old[s["name"]]["stages"][stage], s["stages"][stage]))
    old_terms = {t["terms"]: t for t in before["acoustic_terms"]}
    for t in after["acoustic_terms"]:
        if t["terms"] in old_terms:
            b, a = old_terms[t["terms"]]["end_to_end_ms"], t["end_to_end_ms"]
            out.append(
                (
                    f"terms: {t['terms']}",
                    "end_to_end",
                    {"median_ms": b["median"], "p95_ms": b["p95"]},
                    {"median_ms": a["median"], "p95_ms": a["p95"]},
                )
            )
    for b, a in zip(before["ping360"]["ranges"], after["ping360"]["ranges"]):
        out.append(
            (
                f"Ping360 ping to {a['max_range']:g} m",
                "end_to_end",
                b["stages"]["end_to_end"],
                a["stages"]["end_to_end"],
            )
        )
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", default="2d1c41c")
    ap.add_argument("--work", type=Path, default=ROOT / "build-base")
    ap.add_argument("--frames", type=int, default=100)
    ap.add_argument("--oculus-seconds", type=float, default=10.0)
    ap.add_argument("--vehicle-seconds", type=float, default=30.0)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--out", type=Path, default=ROOT / "reports" / "bench")
    args = ap.parse_args()
    base_build = build_base(args.base, args.work)
    head = subprocess.run(
        ["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True, text=True, check=True
    ).stdout.strip()
    builds = {"after": ROOT / "build", "before": base_build}
    runs = {"after": [], "before": []}
    oculus = {"after": [], "before": []}
    vehicle = {"after": [], "before": []}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.rounds):
            for name in ("after", "before") if r % 2 == 0 else ("before", "after"):
                runs[name].append(bench(builds[name], args.frames, Path(tmp) / f"{name}{r}"))
                oculus[name].append(bench_oculus.measure(str(builds[name] / "sonarsimd"), args.oculus_seconds))
                vehicle[name].append(
                    bench_vehicle.measure(str(builds[name] / "sonarsimd"), args.vehicle_seconds, 5.0, Path(tmp))
                )
    after, before = combine(runs["after"]), combine(runs["before"])
    oculus_after, oculus_before = combine_oculus(oculus["after"]), combine_oculus(oculus["before"])
    vehicle_after, vehicle_before = combine_vehicle(vehicle["after"]), combine_vehicle(vehicle["before"])

    date = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    table = rows(before, after)
    md = [
        "# Before and after",
        "",
        f"- date: {date}",
        f"- machine: {cpu_model()}, {after['machine']['cores']} cores",
        f"- GL: {after['gl']['backend']}, {after['gl']['renderer']}",
        f"- before: {args.base}; after: {head} (its working tree); the same bench source, "
        f"{args.frames} frames a scene ({args.frames // 2} for the terrain and the Oculus fan), "
        f"{args.rounds} rounds in alternating order, each figure the median of the rounds'",
        f"- peak RSS of `sonarsimd --once` on the demo: {before['daemon_peak_rss_mb']:.1f} MB before, "
        f"{after['daemon_peak_rss_mb']:.1f} MB after",
        "",
        "| workload | stage | before median ms | before p95 | after median ms | after p95 | speed-up |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, stage, b, a in table:
        md.append(
            f"| {name} | {stage} | {b['median_ms']:.3f} | {b['p95_ms']:.3f} | {a['median_ms']:.3f} | "
            f"{a['p95_ms']:.3f} | {b['median_ms'] / a['median_ms']:.2f}× |"
        )
    md += [
        "",
        "## Oculus M750d head over TCP (one SimpleFire at 40 Hz, 512 beams; the preset's terms)",
        "",
        "| range | promised pings/s | before pings/s | before p95 interval, periods | after pings/s | "
        "after p95 interval, periods |",
        "|---|---|---|---|---|---|",
    ]
    for b, a in zip(oculus_before, oculus_after):
        md.append(
            f"| {a['range_m']:g} m | {a['promised_hz']:g} | {b['pings_per_s']:.1f} | "
            f"{b['p95_interval_periods']:.2f} | {a['pings_per_s']:.1f} | {a['p95_interval_periods']:.2f} |"
        )
    md += [
        "",
        f"## A whole vehicle in one daemon ({args.vehicle_seconds:g} s a round; server/bench/bench_vehicle.py)",
        "",
        f"The daemon used {vehicle_before['daemon_cores']:.2f} cores before, "
        f"{vehicle_after['daemon_cores']:.2f} after. "
        "Holds: within 2 % of the promised rate, no interval over two periods.",
        "",
        "| stream | promised pings/s | before pings/s | before longest interval, periods | after pings/s | "
        "after longest interval, periods | holds after |",
        "|---|---|---|---|---|---|---|",
    ]
    for b, a in zip(vehicle_before["streams"], vehicle_after["streams"]):
        md.append(
            f"| {a['stream']} | {a['promised_hz']:.2f} | {b['hz']:.2f} | {b['max_interval_periods']:.2f} | "
            f"{a['hz']:.2f} | {a['max_interval_periods']:.2f} | {'yes' if bench_vehicle.held(a) else 'no'} |"
        )
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "compare.json").write_text(
        json.dumps(
            {
                "date": date,
                "base": args.base,
                "head": head,
                "before": before,
                "after": after,
                "oculus_before": oculus_before,
                "oculus_after": oculus_after,
                "vehicle_before": vehicle_before,
                "vehicle_after": vehicle_after,
            },
            indent=2,
        )
        + "\n"
    )
    (args.out / "compare.md").write_text("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
