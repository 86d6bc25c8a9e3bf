"""make bench: an emulated Ping360 timed from the real client (brping 0.2.5) over a pty.

One gradian a ping, 1200 samples out to 10 m, on scenes/demo_msis, in both timings of the
daemon: realistic (the motor, the echo and the line at 115200 baud, as a real head takes) and
fast (as soon as it is rendered). Writes ping360.json and ping360.md, naming the machine and the
GL renderer.

    .venv/bin/python server/bench/bench_ping360.py --daemon build/sonarsimd --out reports/bench
"""

import argparse
import json
import re
import statistics
import tempfile
import time
from pathlib import Path

from bench_common import cpu_model, running_daemon
from brping import Ping360

ROOT = Path(__file__).resolve().parents[2]
SAMPLES, RANGE, SOUND_SPEED, BAUD = 1200, 10.0, 1500.0, 115200
SAMPLE_PERIOD = round(2 * RANGE / (SAMPLES * SOUND_SPEED * 25e-9))
MOTOR_PER_GRADIAN = 2.4 / 400  # s, ping-viewer's 400 gradians in 2.4 s (docs/wire-formats.md §1.3)


def run(daemon, timing, pings, workdir):
    link = workdir / f"ping360-{timing}"
    cfg = workdir / f"{timing}.yaml"
    cfg.write_text(f"""
scene: {ROOT}/scenes/demo_msis/world.sdf
vehicle_pose: {{xyz: [0.5, 1.0, 2.7], rpy_deg: [0, 0, 0]}}
listen: tcp://127.0.0.1:0
heads: [{{name: ping360, mount: {{xyz: [0, 0, 0.3]}}, listen: "pty://{link}", timing: {timing}, baud: {BAUD}}}]
""")
    with running_daemon(daemon, cfg, "(Ping360) on") as renderer:
        p = Ping360()
        p.connect_serial(str(link), BAUD)
        assert p.initialize()
        p.set_number_of_samples(SAMPLES)
        p.set_sample_period(SAMPLE_PERIOD)
        for angle in range(10):  # warm-up
            p.transmitAngle(angle)
        times = []
        for i in range(pings):
            t0 = time.perf_counter()
            m = p.transmitAngle((10 + i) % 400)
            times.append((time.perf_counter() - t0) * 1000)
            assert m is not None and len(m.data) == SAMPLES
        p.iodev.close()
        return renderer, times


def summary(times):
    ordered = sorted(times)
    return {
        "median_ms": statistics.median(ordered),
        "p95_ms": ordered[int(0.95 * len(ordered)) - 1],
        "mean_ms": statistics.fmean(ordered),
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--daemon", default=str(ROOT / "build" / "sonarsimd"))
    parser.add_argument("--pings", type=int, default=100)
    parser.add_argument("--out", default="reports/bench")
    args = parser.parse_args()

    reply_bytes = 10 + 14 + SAMPLES
    expected = MOTOR_PER_GRADIAN + 2 * RANGE / SOUND_SPEED + reply_bytes * 10 / BAUD
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for timing in ("realistic", "fast"):
            renderer, times = run(args.daemon, timing, args.pings, Path(tmp))
            results[timing] = summary(times)
    report = {
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "machine": {
            "cpu": cpu_model(),
            "cores": len(re.findall(r"^processor", Path("/proc/cpuinfo").read_text(), re.M)),
        },
        "gl_renderer": renderer,
        "client": "brping 0.2.5 Ping360.transmitAngle over a pty, one gradian a ping",
        "samples": SAMPLES,
        "range_m": RANGE,
        "baud": BAUD,
        "pings": args.pings,
        "realistic_expected_ms": expected * 1000,
        "timings": results,
    }
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "ping360.json").write_text(json.dumps(report, indent=2) + "\n")
    md = [
        "# Ping360 benchmark\n",
        f"- date: {report['date']}",
        f"- machine: {report['machine']['cpu']}, {report['machine']['cores']} cores",
        f"- GL renderer: {renderer}",
        f"- {report['client']}; {SAMPLES} samples to {RANGE:g} m on scenes/demo_msis, {args.pings} pings\n",
        "| timing | median ms | p95 ms | mean ms |",
        "|---|---|---|---|",
    ]
    for timing, s in results.items():
        md.append(f"| {timing} | {s['median_ms']:.2f} | {s['p95_ms']:.2f} | {s['mean_ms']:.2f} |")
    md.append(
        f"\nRealistic, from the hardware's numbers: motor {MOTOR_PER_GRADIAN * 1000:.1f} ms a gradian + echo "
        f"{2 * RANGE / SOUND_SPEED * 1000:.1f} ms + the {reply_bytes}-byte reply at {BAUD} baud "
        f"{reply_bytes * 10 / BAUD * 1000:.1f} ms = {expected * 1000:.1f} ms a ping. Fast is the round trip "
        "through the client, the pty and the renderer."
    )
    (out / "ping360.md").write_text("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
