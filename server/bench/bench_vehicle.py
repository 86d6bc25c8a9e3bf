"""make bench: a whole vehicle in one daemon, each stream timed from its own client.

One sonarsimd serves, on the demo scene, at once:
- the demo FLS (256 × 500 to 50 m), streamed in realtime to one subscriber: 15 pings a second;
- a Ping360 on a pty with realistic timing, in auto-transmit a gradian a step (brping);
- an NMEA 0183 depth sounder at 5 Hz over TCP;
- an Oculus M750d, 256 beams to 20 m, asked for 10 Hz by a SimpleFire;
while a navigation client sends the vehicle's pose at 50 Hz. Each stream's arrivals are counted
for a while after a warm-up. A stream holds its rate when it is within 2 % of the rate the real
device gives, and no ping is late by more than a period when no interval exceeds two periods.
Writes vehicle.json and vehicle.md.

    .venv/bin/python server/bench/bench_vehicle.py --daemon build/sonarsimd --out reports/bench
"""

import argparse
import json
import math
import os
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

from brping import Ping360, definitions

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "support"))
sys.path.insert(0, str(ROOT / "clients" / "python"))
import oculus_wire  # noqa: E402  (the wire as the protocol reference gives it, apart from the daemon's codec)
from bench_common import cpu_model, free_port  # noqa: E402
from bench_oculus import read_message  # noqa: E402
from sonarsim import Client  # noqa: E402

SOUND_SPEED = 1500.0
FLS_HZ = 15.0  # the demo's: min(max_ping_rate 15, c / 2R = 15)
NMEA_HZ = 5.0
OCULUS_RANGE = 20.0
OCULUS_RATE_10HZ = 0  # pingRate code: 10, 15, 40, 5, 2 Hz (docs/wire-formats.md)
OCULUS_HZ = min(10.0, SOUND_SPEED / (2 * OCULUS_RANGE))
PING360_SAMPLES = 500
PING360_RANGE = 10.0
# range = sample_period · 25 ns · samples · c / 2 (docs/wire-formats.md)
PING360_SAMPLE_PERIOD = round(2 * PING360_RANGE / (PING360_SAMPLES * SOUND_SPEED * 25e-9))
PING360_BAUD = 115200
PING360_MOTOR_S = 2.4 / 400  # a gradian: ping-viewer's 400 gradians in 2.4 s
POSE_HZ = 50.0


def ping360_period(message_bytes):
    """The emulated Ping360's time a ping in auto-transmit, a gradian a step. Each ping waits for the
    motor and the echo; its reply then waits for the line, 10 bits a byte, while the head turns and
    listens for the next (the daemon's model: a transmit buffer that holds the next ping back only
    when the line falls behind). A sweep so goes at the slower of the two."""
    range_m = PING360_SAMPLE_PERIOD * 25e-9 * PING360_SAMPLES * SOUND_SPEED / 2
    return max(PING360_MOTOR_S + 2 * range_m / SOUND_SPEED, message_bytes * 10 / PING360_BAUD)


class Stream:
    """Arrival times of one stream's pings, and the period the real device would keep."""

    def __init__(self, name, period=None):
        self.name, self.period, self.arrivals, self.error = name, period, [], None

    def summary(self, window):
        t = [a for a in self.arrivals if window[0] <= a <= window[1]]
        intervals = [b - a for a, b in zip(t, t[1:])]
        rate = (len(t) - 1) / (t[-1] - t[0]) if len(t) > 1 else 0.0
        promised = 1.0 / self.period if self.period else float("nan")
        worst = max(intervals) / self.period if intervals and self.period else float("nan")
        p95 = (
            sorted(intervals)[max(0, math.ceil(0.95 * len(intervals)) - 1)] / self.period if intervals else float("nan")
        )
        return {
            "stream": self.name,
            "promised_hz": promised,
            "pings": len(t),
            "hz": rate,
            "rate_error": rate / promised - 1.0 if promised == promised else float("nan"),
            "p95_interval_periods": p95,
            "max_interval_periods": worst,
            "error": self.error,
        }


def guarded(stream, stop, body):
    def run():
        try:
            body(stream, stop)
        except Exception as e:  # noqa: BLE001  (a stream that fails is reported, the others go on)
            stream.error = f"{type(e).__name__}: {e}"

    return threading.Thread(target=run, daemon=True)


def fls(url):
    def body(stream, stop):
        with Client(url, timeout=10) as c:
            c.subscribe("fls", "realtime")
            for _ in c.frame_messages():
                stream.arrivals.append(time.monotonic())
                if stop.is_set():
                    return

    return body


def poses(url):
    def body(stream, stop):
        with Client(url, timeout=10) as c:
            start = time.monotonic()
            k = 0
            while not stop.is_set():
                # A slow turn, so that every ping sees a new view.
                c.set_pose((0.0, 0.0, 5.0), (0.0, 0.0, 0.1 * k / POSE_HZ))
                stream.arrivals.append(time.monotonic())
                k += 1
                time.sleep(max(0.0, start + k / POSE_HZ - time.monotonic()))

    return body


def ping360(link):
    def body(stream, stop):
        p = Ping360()
        p.connect_serial(str(link), PING360_BAUD)
        if not p.initialize():
            raise RuntimeError("the Ping360 did not answer")
        p.control_auto_transmit(1, 0, 32, PING360_SAMPLE_PERIOD, 740, PING360_SAMPLES, 0, 399, 1, 0)
        while not stop.is_set():
            m = p.wait_message([definitions.PING360_AUTO_DEVICE_DATA], 2.0)
            if m is None:
                raise RuntimeError("no auto_device_data for 2 s")
            stream.arrivals.append(time.monotonic())
            stream.period = ping360_period(len(m.msg_data))
        p.control_motor_off()
        p.iodev.close()

    return body


def nmea(port):
    def body(stream, stop):
        with socket.create_connection(("127.0.0.1", port), timeout=5) as s:
            buffer = b""
            while not stop.is_set():
                buffer += s.recv(4096)
                *lines, buffer = buffer.split(b"\r\n")
                stream.arrivals.extend(time.monotonic() for line in lines if b"DBT," in line)

    return body


def oculus(port):
    def body(stream, stop):
        with socket.create_connection(("127.0.0.1", port), timeout=30) as s:
            s.sendall(
                oculus_wire.fire(
                    version=2,
                    mode=1,
                    rate=OCULUS_RATE_10HZ,
                    flags=oculus_wire.METRES | oculus_wire.SIMPLE,
                    rng=OCULUS_RANGE,
                    sound_speed=SOUND_SPEED,
                )
            )
            while not stop.is_set():
                if read_message(s) == 0x23:
                    stream.arrivals.append(time.monotonic())

    return body


def cpu_seconds(pid):
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def measure(daemon, seconds, warmup_s, workdir):
    native, oculus_port, nmea_port = free_port(), free_port(), free_port()
    link = workdir / "ping360"
    cfg = workdir / "vehicle.yaml"
    demo = (ROOT / "scenes" / "demo_fls" / "sonar.yaml").read_text()
    sonars = demo[demo.index("sonars:") :]
    cfg.write_text(f"""
scene: {ROOT}/scenes/demo_fls/world.sdf
vehicle_pose: {{xyz: [0, 0, 5]}}
listen: tcp://127.0.0.1:{native}
{sonars}
heads:
  - {{name: ping360, type: ping360, mount: {{xyz: [0, 0, 0.3]}}, listen: "pty://{link}", timing: realistic,
     baud: {PING360_BAUD}}}
  - {{name: depth, type: nmea0183, mount: {{rpy_deg: [0, 90, 0]}}, listen: "tcp://127.0.0.1:{nmea_port}",
     rate: {NMEA_HZ:g}}}
  - {{name: oculus, type: oculus, model: m750d, mount: {{xyz: [0.8, 0, 0.2], rpy_deg: [0, 20, 0]}},
     listen: "tcp://127.0.0.1:{oculus_port}", status: ""}}
""")
    proc = subprocess.Popen([daemon, "--config", str(cfg)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    log, renderer, ready = [], "", threading.Event()

    def drain():
        nonlocal renderer
        for line in proc.stdout:
            log.append(line.rstrip())
            if line.startswith("GL_RENDERER"):
                renderer = line.split(":", 1)[1].strip()
            if "(Oculus M750d) on" in line:
                ready.set()

    threading.Thread(target=drain, daemon=True).start()
    try:
        if not ready.wait(60):
            raise RuntimeError("the daemon did not open its heads:\n" + "\n".join(log))
        url = f"tcp://127.0.0.1:{native}"
        streams = [
            Stream("FLS, 256 × 500 to 50 m, realtime", 1 / FLS_HZ),
            Stream("Ping360 on a pty, realistic"),
            Stream("NMEA 0183 sounder, TCP", 1 / NMEA_HZ),
            Stream("Oculus M750d, 256 beams to 20 m", 1 / OCULUS_HZ),
        ]
        pose = Stream("vehicle pose, 50 Hz", 1 / POSE_HZ)
        stop = threading.Event()
        threads = [
            guarded(s, stop, b)
            for s, b in zip(
                streams + [pose], (fls(url), ping360(link), nmea(nmea_port), oculus(oculus_port), poses(url))
            )
        ]
        for t in threads:
            t.start()
        time.sleep(warmup_s)
        cpu0, t0 = cpu_seconds(proc.pid), time.monotonic()
        time.sleep(seconds)
        cpu1, t1 = cpu_seconds(proc.pid), time.monotonic()
        stop.set()
        for t in threads:
            t.join(timeout=10)
        return {
            "renderer": renderer,
            "seconds": seconds,
            "daemon_cores": (cpu1 - cpu0) / (t1 - t0),
            "streams": [s.summary((t0, t1)) for s in streams],
            "pose": pose.summary((t0, t1)),
            "daemon_errors": [line for line in log if "error" in line.lower()],
        }
    finally:
        proc.terminate()
        proc.wait(timeout=30)


def held(s):
    return abs(s["rate_error"]) <= 0.02 and s["max_interval_periods"] <= 2.0 and not s["error"]


def table(result):
    out = [
        "| stream | promised pings/s | pings/s | rate error | p95 interval, periods | "
        "longest interval, periods | holds |",
        "|---|---|---|---|---|---|---|",
    ]
    for s in result["streams"]:
        out.append(
            f"| {s['stream']} | {s['promised_hz']:.2f} | {s['hz']:.2f} | {100 * s['rate_error']:+.1f} % | "
            f"{s['p95_interval_periods']:.2f} | {s['max_interval_periods']:.2f} | "
            f"{'yes' if held(s) else 'no' + (' (' + s['error'] + ')' if s['error'] else '')} |"
        )
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--daemon", default=str(ROOT / "build" / "sonarsimd"))
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--warmup", type=float, default=5.0)
    ap.add_argument("--out", type=Path, default=ROOT / "reports" / "bench")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        result = measure(args.daemon, args.seconds, args.warmup, Path(tmp))
    args.out.mkdir(parents=True, exist_ok=True)
    date = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    result.update(date=date, cpu=cpu_model())
    (args.out / "vehicle.json").write_text(json.dumps(result, indent=2) + "\n")
    md = [
        "# A whole vehicle in one daemon",
        "",
        f"- date: {date}",
        f"- machine: {cpu_model()}, {os.cpu_count()} cores",
        f"- GL renderer: {result['renderer']}",
        f"- {args.seconds:g} s counted after {args.warmup:g} s; the vehicle's pose arrives at "
        f"{result['pose']['hz']:.1f} Hz; the daemon used {result['daemon_cores']:.2f} cores",
        "- holds: within 2 % of the promised rate, and no interval over two periods (no ping a period late)",
        f"- the daemon logged {len(result['daemon_errors'])} errors",
        "",
    ] + table(result)
    (args.out / "vehicle.md").write_text("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
