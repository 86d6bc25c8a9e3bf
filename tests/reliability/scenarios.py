"""Load and fault scenarios against the real daemon, each returning its figures.

tests/integration/python/test_reliability.py runs them small and asserts on what they return;
tests/reliability/run.py runs them full size and writes reports/reliability.md. Each
scenario starts its own sonarsimd (the executable given) and stops it.
"""

from __future__ import annotations

import multiprocessing
import os
import random
import select
import signal
import socket
import struct
import subprocess
import sys
import threading
import time
import tty
import warnings
from pathlib import Path

import crc32c
import sonarsim
from sonarsim import sonarsim_pb2 as pb
from sonarsim import wire
from sonarsim.recording import TruncatedRecordingWarning, iter_recording

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "support"))
import oculus_wire  # noqa: E402  (tests/support: the Oculus wire, read independently of the daemon)

CLI = Path(sys.executable).parent / "sonarsim"
DEMO_WORLD = Path(__file__).resolve().parents[2] / "scenes" / "demo_fls" / "world.sdf"
DEMO_MOUNT = (0.8, 0.0, 0.2)  # scenes/demo_fls/sonar.yaml: the sonar in the vehicle


class Daemon:
    """sonarsimd on a free loopback port; every stdout and stderr line is kept in `lines`."""

    def __init__(self, exe, *args, timeout=60):
        self.proc = subprocess.Popen(
            [str(exe), "--listen", "tcp://127.0.0.1:0", *map(str, args)],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            bufsize=1,
        )
        self.lines: list[str] = []
        self._changed = threading.Condition()
        self._eof = False
        threading.Thread(target=self._pump, daemon=True).start()
        self.url = self.wait_for("listening on tcp://", timeout).split("listening on ", 1)[1].strip()

    def _pump(self):
        for line in self.proc.stdout:
            with self._changed:
                self.lines.append(line)
                self._changed.notify_all()
        with self._changed:
            self._eof = True
            self._changed.notify_all()

    def output(self) -> str:
        with self._changed:
            return "".join(self.lines)

    def wait_for(self, text, timeout=30) -> str:
        """The first line holding `text`; RuntimeError with the output if none comes in time."""
        deadline = time.monotonic() + timeout
        with self._changed:
            while True:
                for line in self.lines:
                    if text in line:
                        return line
                left = deadline - time.monotonic()
                if self._eof or left <= 0:
                    break
                self._changed.wait(left)
        raise RuntimeError(
            f"sonarsimd printed no line with {text!r} within {timeout} s "
            f"(exit status {self.proc.poll()}):\n{self.output()}"
        )

    @property
    def pid(self) -> int:
        return self.proc.pid

    @property
    def gl_renderer(self) -> str:
        return self.wait_for("GL_RENDERER:", 1).split(":", 1)[1].strip()

    def fds(self) -> int:
        return len(os.listdir(f"/proc/{self.pid}/fd"))

    def rss_kib(self) -> int:
        for line in Path(f"/proc/{self.pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
        raise RuntimeError("no VmRSS line")

    def signal(self, sig):
        self.signalled = time.monotonic()
        self.proc.send_signal(sig)

    def wait(self, timeout=30) -> tuple[int, float]:
        """Its exit status, and the seconds from signal() to its exit."""
        rc = self.proc.wait(timeout=timeout)
        return rc, time.monotonic() - self.signalled

    def __enter__(self) -> "Daemon":
        return self

    def __exit__(self, *exc):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()


def address(url):
    a = sonarsim.client.parse_url(url)
    return a.host, a.port


def envelope(request_id=0, **body) -> pb.Envelope:
    e = pb.Envelope()
    e.request_id = request_id
    for name, value in body.items():
        getattr(e, name).CopyFrom(value)
    return e


def split_frames(data: bytes) -> tuple[int, int]:
    """Checked from the framing spec alone: (whole frames at the start of `data`, bytes after them)."""
    frames, offset = 0, 0
    while offset + 8 <= len(data):
        magic, version, flags, length = struct.unpack_from("<2sBBI", data, offset)
        if (magic, version, flags) != (b"SN", 1, 0):
            raise ValueError(f"bad frame header at byte {offset}")
        end = offset + 8 + length
        if end + 4 > len(data):
            break
        (crc,) = struct.unpack_from("<I", data, end)
        if crc != crc32c.crc32c(data[offset:end]):
            raise ValueError(f"bad CRC in the frame at byte {offset}")
        frames, offset = frames + 1, end + 4
    return frames, len(data) - offset


def settle(value, target, timeout=20.0):
    """Polls value() until it is at most target, or timeout; returns the last value."""
    deadline = time.monotonic() + timeout
    v = value()
    while v > target and time.monotonic() < deadline:
        time.sleep(0.1)
        v = value()
    return v


class Subscriber:
    """A raw TCP subscriber recording (arrival time, ping number) for each frame; `read=False` never reads."""

    def __init__(self, url, mode=pb.STREAM_MODE_REALTIME, read=True, rcvbuf=None):
        self.sock = socket.socket()
        if rcvbuf:
            self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, rcvbuf)
        self.sock.connect(address(url))
        self.peer = "tcp://127.0.0.1:%d" % self.sock.getsockname()[1]
        self.arrivals: list[tuple[float, int]] = []
        self.sock.sendall(wire.encode_frame(envelope(subscribe=pb.Subscribe(mode=mode))))
        self._reader = threading.Thread(target=self._read, daemon=True) if read else None
        if self._reader:
            self._reader.start()

    def _read(self):
        decoder = wire.StreamDecoder()
        try:
            while data := self.sock.recv(1 << 20):
                decoder.feed(data)
                while (payload := decoder.next()) is not None:
                    m = wire.parse_envelope(payload)
                    if m.HasField("sonar_frame"):
                        self.arrivals.append((time.monotonic(), m.sonar_frame.ping_number))
        except OSError:
            pass

    def frames_between(self, t0, t1) -> int:
        return sum(1 for t, _ in self.arrivals if t0 <= t < t1)

    def unsubscribe(self):
        self.sock.sendall(wire.encode_frame(envelope(unsubscribe=pb.Unsubscribe())))

    def close(self):
        try:
            self.sock.shutdown(socket.SHUT_RDWR)  # wakes the reader's recv
        except OSError:
            pass
        self.sock.close()
        if self._reader:
            self._reader.join(timeout=10)


def drained(observer, readers, timeout=60.0) -> pb.Stats:
    """The daemon's Stats once every reader has what the daemon says it sent it, twice 0.5 s apart
    (so a frame still queued has had time to go); after `timeout` the last Stats, as it is."""
    deadline, agreed = time.monotonic() + timeout, 0
    while True:
        stats = observer.stats()
        same = all(len(r.arrivals) == client_stats(stats, r.peer).frames_sent for r in readers)
        agreed = agreed + 1 if same else 0
        if agreed == 2 or time.monotonic() > deadline:
            return stats
        time.sleep(0.5)


def client_stats(stats: pb.Stats, peer: str) -> pb.ClientStats:
    for c in stats.clients:
        if c.peer == peer:
            return c
    raise LookupError(f"no client {peer} in the daemon's Stats")


# --- graceful shutdown ---------------------------------------------------------------------------


def read_to_end(sock) -> tuple[bytes, bool]:
    """What `sock` receives until the peer's FIN, then closes it; and whether it was reset instead."""
    data = bytearray()
    try:
        while chunk := sock.recv(1 << 20):
            data += chunk
    except ConnectionResetError:
        return bytes(data), True
    finally:
        sock.close()
    return bytes(data), False


def shutdown(exe, workdir: Path, sig=signal.SIGTERM, beams=1024, bins=4096):
    """A fast subscriber that reads slowly (frames of beams × bins f32 in flight) and a pty line, then `sig`.

    The subscriber then reads to the end: how many whole frames it got and the bytes of a partial one."""
    link = Path(workdir) / f"line-{sig.name}"
    with Daemon(exe, "--listen", f"pty://{link}", "--beams", beams, "--bins", bins) as d:
        d.wait_for(f"listening on pty://{link}")
        linked = link.is_symlink()
        sock = socket.socket()
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 16)
        sock.connect(address(d.url))
        sock.sendall(wire.encode_frame(envelope(subscribe=pb.Subscribe(mode=pb.STREAM_MODE_FAST))))
        sock.settimeout(60)
        data = bytearray(sock.recv(1 << 16))  # a frame is being written to it now
        d.signal(sig)
        rest, reset = read_to_end(sock)
        data += rest
        rc, seconds = d.wait()
        frames, partial = split_frames(bytes(data))
        return {
            "signal": sig.name,
            "exit_status": rc,
            "seconds_to_exit": round(seconds, 2),
            "said_stopping": "sonarsimd: stopping" in d.output(),
            "pty_link_before": linked,
            "pty_link_after": os.path.lexists(link),
            "frames_received": frames,
            "partial_frame_bytes": partial,
            "connection_reset": reset,
            "frame_bytes": beams * bins * 4,
        }


def oculus_messages(data: bytes) -> tuple[list[bytes], int]:
    """Whole Oculus messages (16-byte header, payload size at offset 10) and the bytes after them."""
    messages, at = [], 0
    while at + 16 <= len(data):
        size = 16 + struct.unpack_from("<I", data, at + 10)[0]
        if at + size > len(data):
            break
        messages.append(data[at : at + size])
        at += size
    return messages, len(data) - at


def head_shutdown(exe, workdir: Path, sig=signal.SIGTERM, beams=512, rows=1000, hold=1.0):
    """An Oculus head's TCP client fires at 40 Hz (beams × rows of 16 bits and gains, about 1 MB a
    message), reads nothing for `hold` s through a 16 kB buffer, so the socket's buffers fill and the
    daemon's write blocks (most likely inside a message), then `sig`; the client reads to the end."""
    rng = rows * 0.005  # the head's 5 mm range resolution gives `rows` rows
    config = Path(workdir) / f"oculus-{sig.name}.yaml"
    config.write_text(
        f"scene: {DEMO_WORLD}\nheads:\n  - type: oculus\n    listen: tcp://127.0.0.1:0\n    timing: fast\n"
    )
    with Daemon(exe, "--config", config) as d:
        port = int(d.wait_for("head 'oculus' (Oculus M750d) on tcp://").rsplit(":", 1)[1])
        sock = socket.socket()
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 14)
        sock.connect(("127.0.0.1", port))
        sock.settimeout(30)
        flags = oculus_wire.METRES | oculus_wire.SIMPLE | oculus_wire.BITS16 | oculus_wire.GAIN | oculus_wire.BEAMS512
        sock.sendall(oculus_wire.fire(2, rate=2, flags=flags, rng=rng))
        data = sock.recv(1 << 16)
        time.sleep(hold)
        d.signal(sig)
        rest, reset = read_to_end(sock)
        rc, seconds = d.wait()
        messages, partial = oculus_messages(data + rest)
        shapes = {(m["n_beams"], m["n_ranges"]) for m in map(oculus_wire.decode, messages)}
        return {
            "signal": sig.name,
            "exit_status": rc,
            "seconds_to_exit": round(seconds, 2),
            "said_stopping": "sonarsimd: stopping" in d.output(),
            "gave_up": "still open after" in d.output(),
            "messages_received": len(messages),
            "message_bytes": len(messages[0]) if messages else 0,
            "shapes": sorted(shapes),
            "partial_message_bytes": partial,
            "connection_reset": reset,
        }


# --- recordings cut short ------------------------------------------------------------------------


def recording_interrupted(exe, workdir: Path, sig=signal.SIGKILL, min_frames=3, beams=512, bins=4096, name=""):
    """`sonarsim record` of a fast stream, stopped by `sig` once it holds `min_frames` frames.

    What the spec alone finds in the file (whole frames, bytes after them) against what
    sonarsim.recording reads from it."""
    path = Path(workdir) / f"{name or sig.name}.ssrec"
    rng = random.Random(name)
    with Daemon(exe, "--beams", beams, "--bins", bins) as d:
        rec = subprocess.Popen(
            [str(CLI), "record", d.url, str(path), "--mode", "fast"],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        deadline = time.monotonic() + 120
        while not (path.exists() and split_frames(path.read_bytes())[0] >= 1 + min_frames):
            if time.monotonic() > deadline or rec.poll() is not None:
                rec.kill()
                out, err = rec.communicate()
                raise RuntimeError(f"sonarsim record wrote no {min_frames} frames (exit {rec.returncode}): {err}")
            time.sleep(0.05)
        time.sleep(rng.uniform(0.0, 0.5))  # at any point of its receive-and-write cycle
        rec.send_signal(sig)
        out, err = rec.communicate(timeout=60)
    whole, tail = split_frames(path.read_bytes())
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        read = sum(1 for _ in iter_recording(path)) - 1  # less the ServerInfo
    said = [line for line in out.splitlines() if line.startswith("recorded ")]
    return {
        "signal": sig.name,
        "exit_status": rec.returncode,
        "frames_in_file": whole - 1,
        "bytes_after_last_frame": tail,
        "frames_read": read,
        "truncation_warnings": sum(issubclass(w.category, TruncatedRecordingWarning) for w in caught),
        "said": said[0] if said else "",
        "stderr": err.strip(),
        "frame_bytes": beams * bins * 4,
    }


# --- serial line noise ---------------------------------------------------------------------------


def line_noise(exe, workdir: Path, frames=300, max_burst=64, into_frame=0.1, seed=1):
    """GetConfig requests 1..frames on a pty line, a burst of random bytes before each.

    A burst that ends in a delimiter (0x00) costs only its own pieces; one that runs straight into
    the next frame (a share `into_frame` of them) costs that frame too. The expected errors are the
    non-empty pieces between zeros, counted here from the bytes sent."""
    rng = random.Random(seed)
    link = Path(workdir) / "noisy-line"
    with Daemon(exe, "--listen", f"pty://{link}") as d:
        d.wait_for(f"listening on pty://{link}")
        fd = os.open(link, os.O_RDWR | os.O_NOCTTY)
        tty.setraw(fd)
        replies, errors, done = [], [], threading.Event()

        def read():
            decoder = wire.SerialDecoder()
            while not done.is_set():
                if not select.select([fd], [], [], 0.1)[0]:
                    continue
                decoder.feed(os.read(fd, 1 << 16))
                while (payload := decoder.next()) is not None:
                    m = wire.parse_envelope(payload)
                    (errors if m.HasField("error") else replies).append(m)

        reader = threading.Thread(target=read, daemon=True)
        reader.start()
        expected_errors, hit, noise_bytes, out = 0, [], 0, bytearray()
        for i in range(1, frames + 1):
            noise = bytearray(rng.randbytes(rng.randint(1, max_burst)))
            if rng.random() < into_frame:
                noise[-1] = rng.randint(1, 255)  # no delimiter before the frame: they merge
                expected_errors += sum(1 for piece in bytes(noise).split(b"\0")[:-1] if piece) + 1
                hit.append(i)
            else:
                noise.append(0)
                expected_errors += sum(1 for piece in bytes(noise).split(b"\0")[:-1] if piece)
            noise_bytes += len(noise)
            out += noise + wire.encode_serial_frame(envelope(request_id=i, get_config=pb.GetConfig()))
            if len(out) >= 4096 or i == frames:
                view = memoryview(out)
                while view:
                    view = view[os.write(fd, view) :]
                out = bytearray()
        deadline = time.monotonic() + 60
        while len(replies) + len(errors) < frames - len(hit) + expected_errors and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(0.5)  # anything more than expected would come now
        done.set()
        reader.join()
        os.close(fd)
        with sonarsim.Client(d.url) as c:
            line = client_stats(c.stats(), f"pty://{link}")
    return {
        "frames_sent": frames,
        "noise_bytes": noise_bytes,
        "bursts_into_frames": len(hit),
        "hit_ids": hit,
        "reply_ids": [m.request_id for m in replies],
        "replies_ok": all(m.HasField("sonar_config") for m in replies),
        "expected_errors": expected_errors,
        "errors_received": len(errors),
        "error_codes": sorted({pb.ErrorCode.Name(m.error.code) for m in errors}),
        "errors_in_stats": line.errors,
        "seed": seed,
    }


# --- client churn --------------------------------------------------------------------------------


def _cycle(url, kind, rng):
    """One connection that leaves in one of the ways clients leave."""
    if kind == "hello":
        sonarsim.Client(url).close()
        return
    sock = socket.create_connection(address(url), timeout=30)
    if kind == "stream_reset":  # subscribed, gone with a RST halfway through a frame
        sock.sendall(wire.encode_frame(envelope(subscribe=pb.Subscribe(mode=pb.STREAM_MODE_FAST))))
        sock.recv(rng.randint(1, 1 << 16))
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))
    elif kind == "ping_then_close":  # gone before its lockstep frame comes
        sock.sendall(wire.encode_frame(envelope(request_id=1, ping_request=pb.PingRequest())))
    elif kind == "half_frame":  # gone in the middle of sending a frame
        frame = wire.encode_frame(envelope(request_id=1, get_stats=pb.GetStats()))
        sock.sendall(frame[: rng.randint(1, len(frame) - 1)])
    elif kind == "garbage":  # a framing error: the daemon closes it
        sock.sendall(rng.randbytes(64))
    sock.close()


CYCLE_KINDS = ("hello", "stream_reset", "ping_then_close", "half_frame", "garbage")


def churn(exe, cycles=200, warmup=25, seed=2):
    """`cycles` connections, each of a kind in CYCLE_KINDS in turn; the daemon's fds and RSS after
    `warmup` cycles (its buffers and arenas grown) and after all of them, once it has settled."""
    rng = random.Random(seed)
    with Daemon(exe) as d:
        with sonarsim.Client(d.url) as observer:
            for i in range(warmup):
                _cycle(d.url, CYCLE_KINDS[i % len(CYCLE_KINDS)], rng)
            time.sleep(1.0)
            fds0 = d.fds()
            rss0 = d.rss_kib()
            connections0 = observer.stats().connections
            start = time.monotonic()
            for i in range(cycles):
                _cycle(d.url, CYCLE_KINDS[i % len(CYCLE_KINDS)], rng)
            seconds = time.monotonic() - start
            fds1 = settle(d.fds, fds0)
            rss1 = d.rss_kib()
            stats = observer.stats()
            alive = observer.ping().data.shape
    return {
        "cycles": cycles,
        "seconds": round(seconds, 1),
        "fds_before": fds0,
        "fds_after": fds1,
        "rss_before_kib": rss0,
        "rss_after_kib": rss1,
        "connections_counted": stats.connections - connections0,
        "clients_left": len(stats.clients),
        "observer_ping_shape": list(alive),
    }


# --- many subscribers, one stalled ---------------------------------------------------------------


def subscribers(exe, count=32, seconds=6.0, beams=64, bins=250, mode=pb.STREAM_MODE_REALTIME):
    """`count` subscribers, the first never reading. Over `seconds`: each reader's frame rate
    against the sonar's pings; afterwards, once each has unsubscribed and drained, its frames
    against the daemon's frames_sent and frames_dropped for it."""
    with Daemon(exe, "--beams", beams, "--bins", bins) as d:
        with sonarsim.Client(d.url) as observer:
            rss0 = d.rss_kib()
            stalled = Subscriber(d.url, mode, read=False, rcvbuf=4096)
            readers = [Subscriber(d.url, mode) for _ in range(count - 1)]
            time.sleep(1.0)  # everyone subscribed and streaming
            t0, pings0 = time.monotonic(), observer.stats().sonars[0].pings
            time.sleep(seconds)
            t1, stats = time.monotonic(), observer.stats()
            pings1, ping_rate = stats.sonars[0].pings, stats.sonars[0].ping_rate
            rss1 = d.rss_kib()
            for r in readers:
                r.unsubscribe()
            stats = drained(observer, readers)
            held = client_stats(stats, stalled.peer)
            per_reader = []
            for r in readers:
                s = client_stats(stats, r.peer)
                numbers = [n for _, n in r.arrivals]
                per_reader.append(
                    {
                        "rate": r.frames_between(t0, t1) / (t1 - t0),
                        "received": len(r.arrivals),
                        "frames_sent": s.frames_sent,
                        "frames_dropped": s.frames_dropped,
                        "ping_span": numbers[-1] - numbers[0] + 1 if numbers else 0,
                    }
                )
            for r in readers:
                r.close()
            stalled.close()
    rates = sorted(r["rate"] for r in per_reader)
    return {
        "subscribers": count,
        "seconds": seconds,
        "frame": [beams, bins],
        "mode": pb.StreamMode.Name(mode),
        "ping_rate_configured": ping_rate,
        "pings_per_s": (pings1 - pings0) / (t1 - t0),
        "reader_rate_min": rates[0],
        "reader_rate_median": rates[len(rates) // 2],
        "reader_rate_max": rates[-1],
        "readers": per_reader,
        "stalled_frames_sent": held.frames_sent,
        "stalled_frames_dropped": held.frames_dropped,
        "frames_dropped_total": stats.frames_dropped,
        "rss_before_kib": rss0,
        "rss_during_kib": rss1,
    }


# --- pose flood ----------------------------------------------------------------------------------


def flood_z(n: int) -> float:
    """The vehicle's z in the flood's pose n: 5 m up, 10 µm higher each pose (2 m at 200 000)."""
    return 5.0 + 1e-5 * n


def _flood(url, rate, seconds, sent):
    """Pose messages at `rate` Hz, in batches every 10 ms; pose n is at z = flood_z(n), in the scene."""
    sock = socket.create_connection(address(url))
    per_batch = max(1, round(rate / 100))
    start, n = time.monotonic(), 0
    while time.monotonic() - start < seconds:
        batch = bytearray()
        for _ in range(per_batch):
            pose = pb.Pose(stamp=n * 1e-4, vehicle=sonarsim.client.pose3((0.0, 0.0, flood_z(n))))
            batch += wire.encode_frame(envelope(pose=pose))
            n += 1
        sock.sendall(batch)
        time.sleep(max(0.0, start + n / rate - time.monotonic()))
    sock.close()
    sent.value = n


def pose_flood(exe, rate=10000.0, seconds=3.0):
    """Lockstep pings and a realtime stream, each for `seconds` without and then with a process
    sending `rate` poses a second; then one ping shows the last pose of the flood is the one in force."""
    with Daemon(exe) as d:
        with sonarsim.Client(d.url) as pinger:

            def lockstep():
                n, start = 0, time.monotonic()
                while time.monotonic() - start < seconds:
                    pinger.ping()
                    n += 1
                return n / (time.monotonic() - start)

            def streamed():
                s = Subscriber(d.url)
                time.sleep(1.0)
                t0 = time.monotonic()
                time.sleep(seconds)
                fps = s.frames_between(t0, time.monotonic()) / seconds
                s.close()
                return fps

            pinger.ping()  # the first frame compiles the shaders
            quiet = {"lockstep_per_s": lockstep(), "stream_per_s": streamed()}
            sent = multiprocessing.Value("q", 0)
            flooder = multiprocessing.Process(target=_flood, args=(d.url, rate, 2 * seconds + 1.5, sent))
            flooder.start()
            time.sleep(0.5)
            flooded = {"lockstep_per_s": lockstep(), "stream_per_s": streamed()}
            flooder.join(timeout=60)
            last_z = flood_z(sent.value - 1) + DEMO_MOUNT[2]
            deadline = time.monotonic() + 10  # for the daemon to read the flood's last bytes
            while abs((last := pinger.ping()).position[2] - last_z) > 1e-6 and time.monotonic() < deadline:
                time.sleep(0.2)
    return {
        "rate_asked": rate,
        "seconds": seconds,
        "poses_sent": sent.value,
        "flood_seconds": 2 * seconds + 1.5,
        "poses_per_s": sent.value / (2 * seconds + 1.5),
        "quiet": quiet,
        "flooded": flooded,
        "last_ping_z": last.position[2],
        "last_pose_z": last_z,
    }
