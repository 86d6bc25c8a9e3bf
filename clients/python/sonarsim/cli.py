"""``sonarsim``: view, record, replay and inspect a sonarsim server.

    sonarsim view [URL] [--out FILE.png|FILE.mp4] [--frames N] [--mode realtime|fast] [--sonar NAME]
                  [--drive M_S] [--seabed-z Z]
    sonarsim view --recording FILE.ssrec --out x.mp4
    sonarsim record URL FILE.ssrec [--frames N] [--duration S] [--mode realtime|fast]
    sonarsim replay FILE.ssrec [--listen tcp://127.0.0.1:PORT] [--fast]
    sonarsim info [URL]

URL defaults to tcp://127.0.0.1:4750 (sonarsimd's default). A server with a
token (sonarsimd --token-file) is driven with --token-file FILE or
$SONARSIM_TOKEN; without it a client may only watch. Errors (no
server, an Error from it, a damaged recording) are one line on stderr and
exit status 1; bad arguments exit 2.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import signal
import sys
import threading
import time
from typing import Iterator

from sonarsim import sonarsim_pb2 as pb
from sonarsim import wire
from sonarsim.client import (
    DEFAULT_URL,
    Client,
    ServerError,
    decode_frame,
    enum_names,
    parse_url,
    ping_rate,
    rotate,
    token_from,
    vehicle_from_sonar,
)
from sonarsim.frame import Frame

PROG = "sonarsim"


class CliError(Exception):
    """An error for people: printed as one line, exit status 1."""


def _url(text: str) -> str:
    try:
        parse_url(text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None
    return text


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"{text} is not at least 1")
    return v


def _positive_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (v > 0 and math.isfinite(v)):
        raise argparse.ArgumentTypeError(f"{text} is not a positive number")
    return v


def _token(args: argparse.Namespace) -> str | None:
    try:
        return token_from(args.token_file)
    except ValueError as e:
        raise CliError(f"--token-file {e}") from None


def _connect(args: argparse.Namespace) -> Client:
    """Connects to args.url, retrying for args.wait seconds while nothing listens yet (a daemon starting)."""
    url, token = args.url, _token(args)
    deadline = time.monotonic() + args.wait
    while True:
        try:
            return Client(url, name="sonarsim-cli", token=token)
        except ConnectionRefusedError as e:
            if time.monotonic() >= deadline:
                raise CliError(f"cannot connect to {url}: {e.strerror or e}") from None
            time.sleep(0.2)
        except OSError as e:
            raise CliError(f"cannot connect to {url}: {e.strerror or e}") from None


class _Interrupts:
    """SIGTERM ends the command like Ctrl-C does (files are closed properly). Inside
    ``deferred()`` both wait until the block is done, so that a frame written is a frame
    counted: the recorder's summary then matches its file."""

    def __init__(self):
        self._deferring = False
        self._pending = False

    def _handler(self, signum, frame):
        if self._deferring:
            self._pending = True
        else:
            raise KeyboardInterrupt

    def install(self) -> "_Interrupts":
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGTERM, self._handler)
            signal.signal(signal.SIGINT, self._handler)
        return self

    @contextlib.contextmanager
    def deferred(self):
        self._deferring = True
        try:
            yield
        finally:
            self._deferring = False
            if self._pending:
                self._pending = False
                raise KeyboardInterrupt


def _terminate_as_interrupt() -> _Interrupts:
    return _Interrupts().install()


def _config_of(info: pb.ServerInfo, sonar: str) -> pb.SonarConfig | None:
    for c in info.sonars:
        if c.name == sonar or not sonar:
            return c
    return None


# --- view ----------------------------------------------------------------------------------------------------


def _has_display() -> bool:
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def _driven(client: Client, sonar: str, config: pb.SonarConfig, speed: float) -> Iterator[Frame]:
    """Lockstep pings, one per ping interval, of a vehicle driven level along its heading at `speed`
    m/s from where it is: the first ping's sonar pose less the sonar's mount."""
    first = client.ping(sonar)
    yield first
    m = config.mount
    start, q = vehicle_from_sonar(
        first.position,
        first.orientation_wxyz,
        (m.position.x, m.position.y, m.position.z),
        (m.orientation.w, m.orientation.x, m.orientation.y, m.orientation.z),
    )
    ahead = rotate(q, (1.0, 0.0, 0.0))
    level = math.hypot(ahead[0], ahead[1])
    if level < 1e-9:
        raise CliError("--drive: the vehicle points straight up or down; it has no heading")
    interval = 1.0 / ping_rate(config)
    vehicle = pb.Pose3()
    vehicle.orientation.w, vehicle.orientation.x, vehicle.orientation.y, vehicle.orientation.z = q
    k = 0
    while True:
        k += 1
        travelled = speed * interval * k
        vehicle.position.x = start[0] + travelled * ahead[0] / level
        vehicle.position.y = start[1] + travelled * ahead[1] / level
        vehicle.position.z = start[2]
        yield client.ping(sonar, vehicle=vehicle, stamp=first.stamp + interval * k)


def _view(args) -> int:
    try:
        import cv2
    except ImportError:
        raise CliError(
            "sonarsim view needs OpenCV, an optional part of the client: pip install 'sonarsim[view]'"
        ) from None

    from sonarsim.fan import fan_image
    from sonarsim.scan import Scan
    from sonarsim.waterfall import Waterfall, waterfall_image

    _terminate_as_interrupt()
    window = args.out is None and _has_display()
    out = args.out
    if out is None and not window:
        out = "sonarsim-view.png"
        print(f"no display (neither DISPLAY nor WAYLAND_DISPLAY is set): writing {out}", flush=True)
    video = out is not None and out.lower().endswith(".mp4")
    frames_wanted = args.frames if args.frames is not None else (50 if video else 1 if out else None)

    client = None
    if args.recording and args.drive is not None:
        raise CliError("--drive needs a server; a recording's poses are fixed")
    if args.recording:
        from sonarsim.recording import read_recording

        info, recorded = read_recording(args.recording)
        names = [c.name for c in info.sonars]
        sonar = args.sonar or (names[0] if names else "")
        if args.sonar and args.sonar not in names:
            raise CliError(f"{args.recording}: no sonar named '{args.sonar}' (it has: {', '.join(names)})")
        frames: Iterator[Frame] = (decode_frame(m) for m in recorded if m.sonar == sonar)
        source = args.recording
        config = _config_of(info, sonar)
    else:
        client = _connect(args)
        info = client.info
        sonar = args.sonar
        config = _config_of(info, sonar)
        if args.drive is not None and config is not None:
            frames = _driven(client, sonar, config, args.drive)
        else:
            client.subscribe(sonar, mode=args.mode)
            frames = (decode_frame(m) for m in client.frame_messages())
        source = args.url
    fps = args.fps or (ping_rate(config) if config is not None else 15.0)
    # An MSIS is drawn as its scan: each ping adds its line, and a still image waits until every head
    # angle has one. A fast stream may drop frames, so that takes more pings than a turn has; at most
    # four turns' worth are read.
    scan = Scan(config) if config is not None and config.type == pb.SONAR_TYPE_MSIS else None
    whole_scan = scan is not None and args.frames is None and out and not video
    if whole_scan:
        frames_wanted = 4 * scan.slots
    # An SSS is drawn as its waterfall; a still image of a driven vehicle waits until it is as long as it is wide.
    sss = config is not None and config.type == pb.SONAR_TYPE_SSS
    # Twice what the image shows (as long as it is wide) is kept, so a long run stays bounded.
    fall = Waterfall(config, seabed_z=args.seabed_z, keep=4 * config.max_range) if sss else None
    if fall is not None and args.drive and args.frames is None and out and not video:
        frames_wanted = math.ceil(2 * fall.swath / (args.drive / ping_rate(config)) - 1e-9) + 1

    def draw(shown: Frame):
        if fall is not None:
            return waterfall_image(fall, size=args.size, db_range=args.db_range, labels=not args.no_grid)
        return fan_image(shown, size=args.size, db_range=args.db_range, rings=not args.no_grid, labels=not args.no_grid)

    writer = None
    size = None
    last = None
    count = 0
    try:
        for frame in frames:
            if fall is not None:
                fall.add(frame)
            shown = scan.add(frame) if scan is not None else frame
            count += 1
            if window:
                cv2.imshow(f"sonarsim {source}", draw(shown))
                key = cv2.waitKey(1) & 0xFF
                if key in (ord("q"), 27):
                    break
            elif video:
                image = draw(shown)
                if writer is None:
                    size = (image.shape[1], image.shape[0])
                    writer = cv2.VideoWriter(out, cv2.VideoWriter_fourcc(*"mp4v"), fps, size)
                    if not writer.isOpened():
                        raise CliError(f"cannot write {out} (no mp4v encoder?)")
                if (image.shape[1], image.shape[0]) != size:
                    image = cv2.resize(image, size, interpolation=cv2.INTER_AREA)
                writer.write(image)
            else:
                last = shown  # a still image is drawn once, from the last frame
            if (frames_wanted is not None and count >= frames_wanted) or (whole_scan and scan.complete):
                break
    except KeyboardInterrupt:
        pass
    finally:
        if writer is not None:
            writer.release()
        if client is not None:
            client.close()
        if window:
            cv2.destroyAllWindows()
    if count == 0:
        raise CliError(f"{source}: no frames" + (f" of sonar '{sonar}'" if sonar else ""))
    if video:
        print(f"wrote {out}: {count} frames, {size[0]}x{size[1]} at {fps:g} fps", flush=True)
    elif out is not None:
        image = draw(last)
        if not cv2.imwrite(out, image):
            raise CliError(f"cannot write {out}")
        print(f"wrote {out}: ping {frame.ping_number}, " f"{image.shape[1]}x{image.shape[0]}", flush=True)
    if whole_scan and not scan.complete:
        print(f"{PROG} view: {source}: {int(scan.filled.sum())} of {scan.slots} head angles seen", file=sys.stderr)
    elif frames_wanted is not None and count < frames_wanted and not whole_scan:
        print(f"{PROG} view: {source} ended after {count} of {frames_wanted} frames", file=sys.stderr)
    return 0


# --- record --------------------------------------------------------------------------------------------------


def _record(args) -> int:
    from sonarsim.recording import Recorder

    interrupts = _terminate_as_interrupt()
    client = _connect(args)
    try:
        with Recorder(args.file, client.info) as rec:
            client.subscribe(args.sonar, mode=args.mode, rate=args.rate)
            start = time.monotonic()
            deadline = start + args.duration if args.duration else None
            timeout = client.timeout  # a stalled stream still ends the run with an error after it
            messages = client.frame_messages()
            try:
                while True:
                    at_deadline = False  # whether a read timing out now means the deadline has come
                    if deadline is not None:
                        left = deadline - time.monotonic()
                        if left <= 0:
                            break
                        at_deadline = timeout is None or left <= timeout
                        client.timeout = left if at_deadline else timeout
                    try:
                        m = next(messages)
                    except TimeoutError:
                        if at_deadline:
                            break  # --duration is up, whether frames came or not
                        raise
                    with interrupts.deferred():
                        rec.write(m)
                    if args.frames and rec.frames >= args.frames:
                        break
            except KeyboardInterrupt:
                pass
            elapsed = time.monotonic() - start
            print(f"recorded {rec.frames} frames, {rec.bytes} bytes to {args.file} in {elapsed:.1f} s", flush=True)
    finally:
        client.close()
    return 0


# --- replay --------------------------------------------------------------------------------------------------


def _replay(args) -> int:
    from sonarsim.replay import ReplayServer

    stop = threading.Event()

    def handler(signum, frame):
        stop.set()

    signal.signal(signal.SIGINT, handler)
    signal.signal(signal.SIGTERM, handler)
    try:
        server = ReplayServer(
            args.file, listen=args.listen, pace="fast" if args.fast else "recorded", loop=not args.no_loop
        )
    except FileNotFoundError as e:
        raise CliError(f"{args.file}: {e.strerror}") from None
    counts = {k: len(v) for k, v in server.frames.items()}
    with server:
        print(f"replaying {args.file}: " + ", ".join(f"{n} frames of {k}" for k, n in counts.items()), flush=True)
        print(f"listening on {server.address}", flush=True)
        while not stop.wait(0.5):
            pass
    return 0


# --- info ----------------------------------------------------------------------------------------------------


def _rpy_deg(q: pb.Quaternion) -> tuple:
    w, x, y, z = q.w, q.x, q.y, q.z
    if w == x == y == z == 0:
        w = 1.0
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return tuple(math.degrees(a) for a in (roll, pitch, yaw))


def _describe_sonar(c: pb.SonarConfig) -> list[str]:
    kind = pb.SonarType.Name(c.type).replace("SONAR_TYPE_", "")
    dtype = pb.DataType.Name(c.dtype).replace("DATA_TYPE_", "").lower()
    p = c.mount.position
    r, pt, y = _rpy_deg(c.mount.orientation)
    lines = [
        f"sonar {c.name} ({kind}): {c.beams} beams x {c.bins} bins",
        f"  field of view {math.degrees(c.fov):g} deg, aperture {math.degrees(c.aperture):g} deg",
        f"  range {c.min_range:g} to {c.max_range:g} m, sound speed {c.sound_speed:g} m/s",
        f"  frequency {c.frequency / 1e3:g} kHz, gain {c.gain_db:g} dB, seed {c.seed}",
        f"  ping rate {ping_rate(c):g} Hz (max {c.max_ping_rate:g} Hz)",
        f"  data {dtype}"
        + (
            f" over {c.db_min:g} to {c.db_max:g} dB"
            if c.dtype != pb.DATA_TYPE_F32
            else f" (u8/u16 would span {c.db_min:g} to {c.db_max:g} dB)"
        ),
        f"  mount x {p.x:g} y {p.y:g} z {p.z:g} m, roll {r:.4g} pitch {pt:.4g} yaw {y:.4g} deg",
    ]
    a = c.acoustics
    terms = [
        n
        for n, on in (
            ("absorption", a.absorption),
            ("beam pattern", a.beam_pattern),
            ("speckle", a.speckle),
            ("noise floor", a.noise_floor),
        )
        if on
    ]
    lines.append(
        f"  acoustics {pb.EchoLaw.Name(a.law).replace('ECHO_LAW_', '').lower()}, "
        f"tvg {pb.Tvg.Name(a.tvg).replace('TVG_', '').lower()}"
        + (f", pulse {a.pulse_length * 1e6:g} us" if a.pulse_length else "")
        + (", " + ", ".join(terms) if terms else "")
    )
    if c.type == pb.SONAR_TYPE_SSS:
        lines[1] = (
            f"  port and starboard beams {math.degrees(c.fov):g} x {math.degrees(c.aperture):g} deg "
            f"(along x across track), tilted {math.degrees(c.tilt):g} deg down"
        )
    if c.type == pb.SONAR_TYPE_MSIS:
        lines[1] = f"  beam {math.degrees(c.fov):g} x {math.degrees(c.aperture):g} deg"
        sector = "" if c.scan_mode != pb.SCAN_MODE_SECTOR else f" to {math.degrees(c.sector_stop):g}"
        lines.insert(
            2,
            f"  scan {pb.ScanMode.Name(c.scan_mode).replace('SCAN_MODE_', '').lower()} from "
            f"{math.degrees(c.sector_start):g}{sector} deg in {math.degrees(c.step):g} deg steps, "
            f"{c.motor_step_time * 1e3:g} ms a step",
        )
    return lines


def _info(args) -> int:
    client = _connect(args)
    try:
        info = client.info
        stats = client.stats()
    finally:
        client.close()
    out = [
        f"server {args.url}: sonarsim {info.server_version}, protocol {info.protocol_major}.{info.protocol_minor}",
        f"GL renderer: {info.gl_renderer or '-'}",
        f"scene: {info.scene or '-'}",
        f"capabilities: {', '.join(info.capabilities) or '-'}",
    ]
    for c in info.sonars:
        out += _describe_sonar(c)
    out.append(
        f"stats: up {stats.uptime:.1f} s, {stats.connections} connections, " f"{stats.frames_dropped} frames dropped"
    )
    for s in stats.sonars:
        t = s.mean
        out.append(
            f"  sonar {s.sonar}: {s.pings} pings, {s.ping_rate:g} Hz; mean ms: render {t.render_ms:.2f}, "
            f"readback {t.readback_ms:.2f}, binning {t.binning_ms:.2f}, encode {t.encode_ms:.2f}, "
            f"total {t.total_ms:.2f}"
        )
    for c in stats.clients:
        out.append(
            f"  client {c.id} {c.peer}: {c.frames_sent} frames sent, {c.frames_dropped} dropped, "
            f"{c.bytes_sent} bytes, {c.errors} errors"
        )
    print("\n".join(out), flush=True)
    return 0


# --- main ----------------------------------------------------------------------------------------------------


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog=PROG, description="View, record, replay and inspect a sonarsim server.")
    p.add_argument(
        "--wait",
        type=float,
        default=0.0,
        metavar="S",
        help="keep trying to connect for S seconds while the server starts (default 0)",
    )
    p.add_argument(
        "--token-file",
        metavar="FILE",
        help="file holding the server's token, needed to drive it (set poses, ping in lockstep); "
        "default: $SONARSIM_TOKEN",
    )
    sub = p.add_subparsers(dest="command", metavar="COMMAND", required=True)
    modes = enum_names(pb.StreamMode, "STREAM_MODE_")

    v = sub.add_parser(
        "view",
        help="draw fan images: a window, a PNG or an MP4",
        description="Subscribe and draw fan images (forward up, starboard right, dB below the "
        "peak). With a display and no --out: a window (q or Esc quits). Otherwise: "
        "--out FILE.png gets the last of --frames (default 1; an MSIS: a whole scan) frames; FILE.mp4 a "
        "video of --frames (default 50). A side-scan sonar is drawn as its waterfall, "
        "in metres along-track (port left, newest on top).",
    )
    v.add_argument("url", nargs="?", type=_url, default=DEFAULT_URL, help=f"server (default {DEFAULT_URL})")
    v.add_argument("--recording", metavar="FILE", help="view a recording instead of a server")
    v.add_argument("--out", metavar="FILE", help="write FILE.png (or any image cv2 writes) or FILE.mp4")
    v.add_argument("--frames", type=_positive_int, metavar="N", help="frames to draw")
    v.add_argument("--mode", choices=modes, default="realtime", help="stream mode (default realtime)")
    v.add_argument("--sonar", default="", metavar="NAME", help="sonar (default: the first)")
    v.add_argument("--size", type=_positive_int, default=800, metavar="PX", help="longer side of the image")
    v.add_argument("--db-range", type=_positive_float, default=50.0, metavar="DB", help="dB shown (default 50)")
    v.add_argument("--fps", type=_positive_float, help="MP4 frame rate (default: the sonar's ping rate)")
    v.add_argument("--no-grid", action="store_true", help="no range rings, bearing lines or labels")
    v.add_argument(
        "--drive",
        type=_positive_float,
        metavar="M_S",
        help="ping in lockstep while driving the vehicle level along its heading at M_S m/s from "
        "where it is (a still image of an SSS: until its waterfall is as long as it is wide)",
    )
    v.add_argument(
        "--seabed-z",
        type=float,
        metavar="Z",
        help="SSS: draw ground range over a flat seabed at height Z (ENU, m) instead of slant range",
    )
    v.set_defaults(func=_view)

    r = sub.add_parser(
        "record",
        help="record frames losslessly to a file",
        description="Subscribe and record every frame, as received, until --frames, --duration " "or Ctrl-C.",
    )
    r.add_argument("url", type=_url, help=f"server, e.g. {DEFAULT_URL}")
    r.add_argument("file", help="recording to write (.ssrec)")
    r.add_argument("--frames", type=_positive_int, metavar="N", help="stop after N frames")
    r.add_argument("--duration", type=_positive_float, metavar="S", help="stop after S seconds")
    r.add_argument("--mode", choices=modes, default="realtime", help="stream mode (default realtime)")
    r.add_argument("--sonar", default="", metavar="NAME", help="sonar (default: the first)")
    r.add_argument("--rate", type=float, default=0.0, metavar="HZ", help="most frames a second (0 = no cap)")
    r.set_defaults(func=_record)

    p_replay = sub.add_parser(
        "replay",
        help="serve a recording like sonarsimd",
        description="Serve a recording over TCP until SIGINT or SIGTERM.",
    )
    p_replay.add_argument("file", help="recording (.ssrec)")
    p_replay.add_argument(
        "--listen",
        type=_url,
        default=DEFAULT_URL,
        metavar="URL",
        help=f"tcp://HOST:PORT (default {DEFAULT_URL}; port 0: any free one)",
    )
    p_replay.add_argument(
        "--fast", action="store_true", help="stream as fast as clients read, not at the " "recorded pace"
    )
    p_replay.add_argument("--no-loop", action="store_true", help="end streams after the last frame")
    p_replay.set_defaults(func=_replay)

    i = sub.add_parser("info", help="the server's version, sonars and stats")
    i.add_argument("url", nargs="?", type=_url, default=DEFAULT_URL, help=f"server (default {DEFAULT_URL})")
    i.set_defaults(func=_info)
    return p


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return args.func(args)
    except CliError as e:
        message = str(e)
    except ServerError as e:
        message = f"the server refused: {e}"
    except wire.ProtocolError as e:
        message = f"protocol error: {e}"
    except ValueError as e:  # damaged recordings, bad values
        message = str(e)
    except OSError as e:  # ConnectionError included
        message = f"{str(e.filename) + ': ' if e.filename else ''}{e.strerror or e}"
    except KeyboardInterrupt:
        return 130
    print(f"{PROG} {args.command}: {message}", file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
