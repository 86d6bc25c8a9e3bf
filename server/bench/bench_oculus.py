"""make bench: an emulated Oculus M750d timed from a client over TCP, as liboculus drives one.

One SimpleFire (low frequency, 512 beams, 8-bit, range in metres, pingRate 2: up to 40 Hz) and
then the pings the head streams, counted for a while after a warm-up. The real head gives
min(40 Hz, c / 2R): 25 pings a second at 30 m, 40 at 10 m. Writes oculus.json and oculus.md.

    .venv/bin/python server/bench/bench_oculus.py --daemon build/sonarsimd --out reports/bench
"""

import argparse
import json
import socket
import statistics
import struct
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "support"))
import oculus_wire  # noqa: E402  (the wire as the protocol reference gives it, apart from the daemon's codec)
from bench_common import cpu_model, free_port, running_daemon  # noqa: E402

RATE_40HZ = 2  # pingRate code: 10, 15, 40, 5, 2 Hz
SOUND_SPEED = 1500.0


def read_message(sock):
    header = b""
    while len(header) < 16:
        chunk = sock.recv(16 - len(header))
        if not chunk:
            raise ConnectionError("the head closed the connection")
        header += chunk
    _, _, _, msg_id, _, payload, _ = struct.unpack("<5HIH", header)
    body = bytearray()
    while len(body) < payload:
        chunk = sock.recv(min(1 << 20, payload - len(body)))
        if not chunk:
            raise ConnectionError("the head closed the connection")
        body += chunk
    return msg_id


def run(daemon, rng, warmup_s, seconds, workdir):
    port = free_port()
    cfg = workdir / f"oculus-{rng:g}.yaml"
    cfg.write_text(f"""
scene: {ROOT}/scenes/demo_fls/world.sdf
vehicle_pose: {{xyz: [0, 0, 5]}}
listen: tcp://127.0.0.1:0
heads: [{{name: oculus, type: oculus, model: m750d, mount: {{xyz: [0.8, 0, 0.2], rpy_deg: [0, 20, 0]}},
          listen: "tcp://127.0.0.1:{port}", status: ""}}]
""")
    with running_daemon(daemon, cfg, "(Oculus M750d) on") as renderer:
        with socket.create_connection(("127.0.0.1", port), timeout=30) as sock:
            flags = oculus_wire.METRES | oculus_wire.SIMPLE | oculus_wire.BEAMS512
            sock.sendall(
                oculus_wire.fire(version=2, mode=1, rate=RATE_40HZ, flags=flags, rng=rng, sound_speed=SOUND_SPEED)
            )
            arrivals, start = [], time.monotonic()
            while time.monotonic() - start < warmup_s + seconds:
                if read_message(sock) == 0x23:
                    now = time.monotonic()
                    if now - start >= warmup_s:
                        arrivals.append(now)
    intervals = sorted(b - a for a, b in zip(arrivals, arrivals[1:]))
    promised = min(40.0, SOUND_SPEED / (2 * rng))
    p95 = intervals[max(0, int(0.95 * len(intervals)) - 1)] if intervals else float("nan")
    return {
        "range_m": rng,
        "promised_hz": promised,
        "pings": len(arrivals),
        "pings_per_s": (len(arrivals) - 1) / (arrivals[-1] - arrivals[0]) if len(arrivals) > 1 else 0.0,
        "median_interval_ms": 1e3 * statistics.median(intervals) if intervals else float("nan"),
        "p95_interval_periods": p95 * promised,
        "renderer": renderer,
    }


def measure(daemon, seconds=20.0, warmup_s=3.0):
    with tempfile.TemporaryDirectory() as tmp:
        return [run(daemon, rng, warmup_s, seconds, Path(tmp)) for rng in (30.0, 10.0)]


def table(rows):
    out = [
        "| range | promised pings/s | pings/s | median interval ms | p95 interval, periods |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        out.append(
            f"| {r['range_m']:g} m | {r['promised_hz']:g} | {r['pings_per_s']:.1f} | "
            f"{r['median_interval_ms']:.1f} | {r['p95_interval_periods']:.2f} |"
        )
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--daemon", default=str(ROOT / "build" / "sonarsimd"))
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--out", type=Path, default=ROOT / "reports" / "bench")
    args = ap.parse_args()
    rows = measure(args.daemon, args.seconds)
    args.out.mkdir(parents=True, exist_ok=True)
    date = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    (args.out / "oculus.json").write_text(
        json.dumps({"date": date, "cpu": cpu_model(), "ranges": rows}, indent=2) + "\n"
    )
    md = [
        "# Oculus M750d head benchmark",
        "",
        f"- date: {date}",
        f"- machine: {cpu_model()}",
        f"- GL renderer: {rows[0]['renderer']}",
        "- one SimpleFire v2: low frequency, 512 beams, 8-bit, pingRate 40 Hz; the preset's terms "
        f"(beam pattern, absorption, 20 log TVG); {args.seconds:g} s counted after 3 s",
        "",
    ] + table(rows)
    (args.out / "oculus.md").write_text("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
