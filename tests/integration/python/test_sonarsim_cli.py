"""The `sonarsim` command (view, record, replay, info) and its helpers, against the real daemon over TCP."""

import math
import signal
import socket
import struct
import subprocess
import sys
import threading
import time
from pathlib import Path

import crc32c
import cv2
import numpy as np
import pytest
import sonarsim
import stdout_lines
from sonarsim import sonarsim_pb2 as pb
from sonarsim import wire
from sonarsim.fan import fan_image
from sonarsim.frame import Frame
from sonarsim.recording import Recorder, TruncatedRecordingWarning, read_recording
from sonarsim.replay import ReplayServer

CLI = Path(sys.executable).parent / "sonarsim"
SIZE = 600  # --size of the images the tests ask for


def cli(*args, timeout=60):
    return subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True, timeout=timeout)


def split_frames(data: bytes):
    """Frames of a byte string, decoded here from the framing spec alone: (offset, payload)."""
    out, offset = [], 0
    while offset < len(data):
        magic, version, flags, length = struct.unpack_from("<2sBBI", data, offset)
        assert (magic, version, flags) == (b"SN", 1, 0)
        end = offset + 8 + length
        (crc,) = struct.unpack_from("<I", data, end)
        assert crc == crc32c.crc32c(data[offset:end])
        out.append((offset, data[offset + 8 : end]))
        offset = end + 4
    assert offset == len(data)
    return out


def fan_geometry(fov, size=SIZE, labels=True):
    """The documented layout of a fan centred on forward (fov <= 180°):
    (width, height, apex x, apex y, px per r_max)."""
    margin = max(30, size // 12) if labels else 0
    half = fov / 2
    xspan, yspan = 2 * math.sin(min(half, math.pi / 2)), 1 - min(0.0, math.cos(half))
    s = (size - 2 * margin) / max(xspan, yspan)
    w = math.ceil(xspan * s - 1e-6) + 2 * margin
    h = math.ceil(yspan * s - 1e-6) + 2 * margin
    w, h = w + w % 2, h + h % 2
    return w, h, w / 2, h / 2 + (1 + min(0.0, math.cos(half))) / 2 * s, s


def at(img, apex_x, apex_y, s, r, bearing_deg):
    """The pixel at r (in units of max range) and bearing (deg, + starboard)."""
    b = math.radians(bearing_deg)
    return img[int(apex_y - r * s * math.cos(b)), int(apex_x + r * s * math.sin(b))]


def wait_for_line(proc, text, timeout=30):
    """The first line of proc's stdout that holds `text`, within `timeout` s; a thread keeps reading the rest."""
    try:
        return stdout_lines.wait_for_line(proc, text, timeout)
    except TimeoutError as e:
        pytest.fail(str(e))
    except EOFError:
        proc.wait(timeout=10)
        pytest.fail(f"exited {proc.returncode} before a line with {text!r}: {proc.stderr.read()}")


def refused_port():
    """A loopback socket bound to a port but not listening: connecting to its port is refused, and no one
    else can take the port while it is open."""
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    return s


def record_demo(daemon, tmp_path, frames=5, name="run.ssrec"):
    url = daemon()
    path = tmp_path / name
    r = cli("record", url, path, "--frames", frames)
    assert r.returncode == 0, r.stderr
    return path


def synthetic(fov, beams=64, bins=100, r0=1.0, r1=40.0):
    bw = fov / beams
    bl = (r1 - r0) / bins
    return Frame(
        data=np.zeros((beams, bins), np.float32),
        azimuths=-fov / 2 + bw / 2 + np.arange(beams) * bw,
        ranges=r0 + bl / 2 + np.arange(bins) * bl,
        ping_number=7,
        stamp=2.5,
        sound_speed=1500.0,
        beam_width=bw,
        aperture=0.3,
        bin_length=bl,
        position=(0, 0, 0),
        orientation_wxyz=(1, 0, 0, 0),
    )


def test_view_writes_png_of_the_live_fan(daemon, tmp_path):
    url = daemon()
    with sonarsim.Client(url) as c:
        cfg = c.info.sonars[0]
    out = tmp_path / "view.png"
    r = cli("view", url, "--out", out, "--size", SIZE)
    assert r.returncode == 0, r.stderr
    assert f"wrote {out}" in r.stdout
    img = cv2.imread(str(out))
    fov_deg = math.degrees(cfg.fov)
    w, h, ax, ay, s = fan_geometry(cfg.fov)
    assert img.shape == (h, w, 3)
    black = (0, 0, 0)
    # Below the apex: background.
    assert tuple(img[int(ay) + 4, int(ax)]) == black and tuple(img[int(ay) + 4, int(ax) - 20]) == black
    for r_ in (0.15, 0.3, 0.6, 0.9):
        # Just inside both straight edges: a colour of the map (never pure black).
        assert any(at(img, ax, ay, s, r_, -fov_deg / 2 + 8)), r_
        assert any(at(img, ax, ay, s, r_, fov_deg / 2 - 8)), r_
        # Just outside the port edge (the range labels are on the starboard side): background.
        assert tuple(at(img, ax, ay, s, r_, -fov_deg / 2 - 8)) == black, r_
    # Beyond the maximum range, between bearing labels: background; just within it: inside.
    assert tuple(at(img, ax, ay, s, 1.03, -45)) == black
    assert tuple(at(img, ax, ay, s, 1.03, 45)) == black
    assert any(at(img, ax, ay, s, 0.98, -45)) and any(at(img, ax, ay, s, 0.98, 44))
    # The demo scene's echoes are there: the brightest colours of INFERNO (peak = 0 dB) occur.
    inferno_top = cv2.applyColorMap(np.array([[255]], np.uint8), cv2.COLORMAP_INFERNO)[0, 0]
    assert np.any(np.all(np.abs(img.astype(int) - inferno_top.astype(int)) <= 40, axis=2))


def test_fan_image_orientation_and_geometry():
    fov = math.radians(120)
    f = synthetic(fov)
    f.data[0, :] = 1.0  # the port-most beam
    f.data[:, -1] = 1.0  # the farthest bin
    img = fan_image(f, size=SIZE, rings=False, labels=False)
    w, h, ax, ay, s = fan_geometry(fov, labels=False)
    assert img.shape == (h, w, 3)
    top = cv2.applyColorMap(np.array([[255]], np.uint8), cv2.COLORMAP_INFERNO)[0, 0]
    floor = cv2.applyColorMap(np.array([[0]], np.uint8), cv2.COLORMAP_INFERNO)[0, 0]
    r1 = 40.0
    # Beam 0 is on the left (port), the far bin at the top (forward), the rest is the floor colour.
    assert (at(img, ax, ay, s, 0.5, -59.5) == top).all()
    assert (at(img, ax, ay, s, 0.5, 59.5) == floor).all()
    assert (at(img, ax, ay, s, 0.998, 0) == top).all()
    assert (at(img, ax, ay, s, 0.9, 0) == floor).all()
    # Every pixel: exactly background outside the fan, never background inside (a 1.5 px band excepted).
    yy, xx = np.mgrid[0:h, 0:w]
    east, north = (xx + 0.5 - ax), (ay - yy - 0.5)
    rad = np.hypot(east, north)
    bearing = np.arctan2(east, north)
    r0_px, r1_px = 1.0 / r1 * s, s
    edge_px = rad * np.sin(np.abs(bearing) - fov / 2)  # distance to the straight edges, outside positive
    outside = (rad < r0_px - 1.5) | (rad > r1_px + 1.5) | (edge_px > 1.5)
    inside = (rad > r0_px + 1.5) & (rad < r1_px - 1.5) & (np.abs(bearing) < fov / 2) & (edge_px < -1.5)
    assert not img[outside].any()
    assert img[inside].any(axis=1).all()
    # Deterministic.
    assert np.array_equal(img, fan_image(f, size=SIZE, rings=False, labels=False))

    # The grid only adds to the same image: same size (margin 0), the pixels that differ all lie on the range
    # rings (every 10 m of this 40 m fan) or the bearing lines (every 30 deg of its 120, the edges included).
    def near_grid(rad, bearing, s):
        k = s / r1  # px per m
        tol = 2.5
        on_ring = np.zeros(rad.shape, bool)
        for rr in (10, 20, 30, 40):
            on_ring |= np.abs(rad - rr * k) <= tol
        on_line = np.zeros(rad.shape, bool)
        for b in np.radians([-60, -30, 0, 30, 60]):
            d = bearing - b
            on_line |= (np.abs(rad * np.sin(d)) <= tol) & (np.cos(d) > 0) & (rad <= s + tol)
        return on_ring | on_line

    grid = fan_image(f, size=SIZE, rings=True, labels=False, margin=0)
    assert grid.shape == img.shape
    changed = (grid != img).any(axis=2)
    assert changed.sum() > 1000  # rings and lines were drawn
    assert not (changed & ~near_grid(rad, bearing, s)).any()
    assert np.array_equal(grid[~near_grid(rad, bearing, s)], img[~near_grid(rad, bearing, s)])

    # With labels, in the same margin: the labels are only outside the fan (in the margin), the fan is as above.
    margin = max(30, SIZE // 12)
    plain = fan_image(f, size=SIZE, rings=False, labels=False, margin=margin)
    labelled = fan_image(f, size=SIZE, margin=margin)
    w, h, ax, ay, s = fan_geometry(fov, labels=True)
    assert plain.shape == labelled.shape == (h, w, 3)
    yy, xx = np.mgrid[0:h, 0:w]
    east, north = (xx + 0.5 - ax), (ay - yy - 0.5)
    rad = np.hypot(east, north)
    bearing = np.arctan2(east, north)
    edge_px = rad * np.sin(np.abs(bearing) - fov / 2)
    outside = (rad < 1.0 / r1 * s - 1.5) | (rad > s + 1.5) | (edge_px > 1.5)
    changed = (labelled != plain).any(axis=2)
    assert (changed & outside).sum() > 100  # labels and the header were drawn
    assert not (changed & ~outside & ~near_grid(rad, bearing, s)).any()


def test_fan_image_360_puts_the_apex_at_the_centre():
    f = synthetic(2 * math.pi, beams=90)
    f.data[45, 50] = 1.0  # beam 45 looks (just starboard of) forward
    img = fan_image(f, size=400, rings=False, labels=False)
    assert img.shape == (400, 400, 3)
    c = 200
    assert not img[c - 2 : c + 2, c - 2 : c + 2].any()  # within min range: background
    s = 200
    for bearing in range(-180, 180, 15):  # inside all the way round
        assert at(img, c, c, s, 0.5, bearing + 3).any(), bearing
    assert not img[0, 0].any() and not img[-1, -1].any()  # the corners are beyond max range
    # The echo: about half-way out, forward (up).
    ys, xs = np.nonzero((img.astype(int).sum(axis=2)) > 300)
    assert ys.size and abs(xs.mean() - c) < 10 and 0.4 * s < c - ys.mean() < 0.65 * s


def test_view_writes_mp4_of_n_frames(daemon, tmp_path):
    url = daemon()
    out = tmp_path / "view.mp4"
    r = cli("view", url, "--out", out, "--frames", 8, "--mode", "fast", "--size", SIZE)
    assert r.returncode == 0, r.stderr
    w, h, *_ = fan_geometry(math.radians(120))
    cap = cv2.VideoCapture(str(out))
    n = 0
    while True:
        ok, frame = cap.read()
        if not ok:
            break
        assert frame.shape == (h, w, 3)
        n += 1
    cap.release()
    assert n == 8


def test_record_then_read_and_view_the_recording(daemon, tmp_path):
    url = daemon()
    path = tmp_path / "run.ssrec"
    r = cli("record", url, path, "--frames", 6)
    assert r.returncode == 0, r.stderr
    data = path.read_bytes()
    assert f"recorded 6 frames, {len(data)} bytes" in r.stdout
    with sonarsim.Client(url) as c:
        live_info = c.info

    info, frames = read_recording(path)
    frames = list(frames)
    assert info == live_info
    assert len(frames) == 6
    # A second decode, from the framing spec alone: the same Envelopes, byte for byte.
    raw = split_frames(data)
    assert len(raw) == 7
    first = pb.Envelope.FromString(raw[0][1])
    assert first.server_info == info
    for (_, payload), m in zip(raw[1:], frames):
        e = pb.Envelope.FromString(payload)
        assert e.request_id == 0 and e.sonar_frame == m
        assert pb.Envelope(sonar_frame=m).SerializeToString() == payload
    cfg = info.sonars[0]
    pings = [m.ping_number for m in frames]
    assert all(b > a for a, b in zip(pings, pings[1:]))
    for m in frames:
        assert (m.sonar, m.beams, m.bins, m.dtype) == (cfg.name, cfg.beams, cfg.bins, pb.DATA_TYPE_F32)
        assert (m.frequency, m.sound_speed) == (cfg.frequency, cfg.sound_speed)
        assert len(m.beam_azimuths) == cfg.beams and len(m.ranges) == cfg.bins
        assert len(m.data) == cfg.beams * cfg.bins * 4
        assert m.HasField("sonar_pose") and m.sonar_pose.orientation.w != 0
        f = sonarsim.decode_frame(m)
        assert f.data.shape == (cfg.beams, cfg.bins) and f.data.max() > 0

    # Cut short mid-frame: the complete frames, and a warning naming the file and where the cut frame starts.
    cut = tmp_path / "cut.ssrec"
    cut.write_bytes(data[:-100])
    with pytest.warns(TruncatedRecordingWarning, match=rf"cut\.ssrec: frame at byte {raw[6][0]}\b"):
        info2, it = read_recording(cut)
        assert [m.SerializeToString() for m in it] == [m.SerializeToString() for m in frames[:5]]
    # A damaged byte inside frame 3: ValueError naming the file and that frame's offset.
    bad = bytearray(data)
    bad[raw[3][0] + 1000] ^= 0xFF
    (tmp_path / "bad.ssrec").write_bytes(bytes(bad))
    with pytest.raises(ValueError, match=rf"bad\.ssrec: frame at byte {raw[3][0]}: ERROR_CODE_BAD_CRC"):
        list(read_recording(tmp_path / "bad.ssrec")[1])

    # view --recording: every frame into the video.
    out = tmp_path / "rec.mp4"
    r = cli("view", "--recording", path, "--out", out, "--size", SIZE)
    assert r.returncode == 0, r.stderr
    cap = cv2.VideoCapture(str(out))
    n = 0
    while cap.read()[0]:
        n += 1
    assert n == 6
    r = cli("view", "--recording", cut, "--out", tmp_path / "last.png", "--frames", 5, "--size", SIZE)
    assert r.returncode == 0 and f"ping {frames[4].ping_number}," in r.stdout, r.stderr


def test_recorder_writes_the_bytes_as_received(daemon, tmp_path):
    url = daemon()
    host, port = url[len("tcp://") :].rsplit(":", 1)
    sock = socket.create_connection((host, int(port)), timeout=30)
    hello = pb.Envelope(request_id=1, hello=pb.Hello(protocol_major=1, client_name="test"))
    sub = pb.Envelope(subscribe=pb.Subscribe(mode=pb.STREAM_MODE_FAST))
    sock.sendall(wire.encode_frame(hello) + wire.encode_frame(sub))
    received = b""
    while len(split_frames_prefix(received)) < 5:
        chunk = sock.recv(1 << 16)
        assert chunk
        received += chunk
    sock.close()
    frames = split_frames_prefix(received)[:5]  # ServerInfo, then 4 SonarFrames, as the daemon sent them
    path = tmp_path / "raw.ssrec"
    with Recorder(path, pb.Envelope.FromString(frames[0][1][8:-4])) as rec:
        for _, raw_frame in frames[1:3]:
            rec.write(pb.Envelope.FromString(raw_frame[8:-4]))  # an Envelope
        rec.write(pb.Envelope.FromString(frames[3][1][8:-4]).sonar_frame)  # a bare SonarFrame
        rec.write(frames[4][1])  # the frame's bytes
    assert path.read_bytes() == b"".join(f for _, f in frames)


def split_frames_prefix(data: bytes):
    """Complete frames at the start of data: (offset, the frame's bytes)."""
    out, offset = [], 0
    while len(data) - offset >= 8:
        (length,) = struct.unpack_from("<I", data, offset + 4)
        if len(data) - offset < 12 + length:
            break
        out.append((offset, data[offset : offset + 12 + length]))
        offset += 12 + length
    return out


def test_replay_serves_the_recording(daemon, tmp_path):
    url = daemon()
    path = tmp_path / "run.ssrec"
    assert cli("record", url, path, "--frames", 5).returncode == 0
    info, frames = read_recording(path)
    frames = list(frames)

    proc = subprocess.Popen(
        [str(CLI), "replay", path, "--listen", "tcp://127.0.0.1:0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        line = wait_for_line(proc, "listening on")
        replay_url = line.split("listening on", 1)[1].strip()
        assert replay_url.startswith("tcp://127.0.0.1:")

        with sonarsim.Client(replay_url) as c:
            assert c.info == info
            assert c.config() == info.sonars[0]
            for m in frames:  # lockstep: the recorded frames in order, then the first again
                f = c.ping()
                assert f.ping_number == m.ping_number and f.data.tobytes() == m.data
                assert np.array_equal(f.azimuths, np.asarray(m.beam_azimuths, dtype=np.float64))
            c.send(pb.Envelope(request_id=77, ping_request=pb.PingRequest()))
            e = c.receive()
            assert e.request_id == 77 and e.sonar_frame.SerializeToString() == frames[0].SerializeToString()
            with pytest.raises(sonarsim.ServerError) as err:
                c.configure(gain_db=3.0)
            assert err.value.code == pb.ERROR_CODE_NOT_SUPPORTED and "SetConfig" in err.value.text
            with pytest.raises(sonarsim.ServerError) as err:
                c.config("nope")
            assert err.value.code == pb.ERROR_CODE_UNKNOWN_SONAR
            assert c.ping().ping_number == frames[1].ping_number  # still serving after the Errors
            stats = c.stats()
            assert [s.sonar for s in stats.sonars] == [info.sonars[0].name]
            assert stats.sonars[0].pings == 7 and stats.clients[0].frames_sent == 7 and stats.clients[0].errors == 2

        with sonarsim.Client(replay_url) as c:  # streaming: the recorded frames byte-identical, then again
            c.subscribe(mode="fast")
            got = [m.SerializeToString() for _, m in zip(range(7), c.frame_messages())]
            expected = [m.SerializeToString() for m in frames]
            assert got == expected + expected[:2]

        # Garbage: an Error, then the connection is closed; the server serves others on.
        host, port = replay_url[len("tcp://") :].rsplit(":", 1)
        with socket.create_connection((host, int(port)), timeout=10) as s:
            s.sendall(b"GARBAGE! not a frame at all")
            data = b""
            while True:
                chunk = s.recv(4096)
                if not chunk:
                    break
                data += chunk
        ((_, payload),) = split_frames(data)
        e = pb.Envelope.FromString(payload)
        assert e.error.code == pb.ERROR_CODE_BAD_MAGIC

        r = cli("info", replay_url)
        assert r.returncode == 0, r.stderr
        assert f"sonar {info.sonars[0].name} (FLS): 256 beams x 500 bins" in r.stdout

        proc.send_signal(signal.SIGTERM)
        assert proc.wait(timeout=10) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def test_replay_paces_realtime_streams(daemon, tmp_path):
    url = daemon()
    path = tmp_path / "run.ssrec"
    assert cli("record", url, path, "--frames", 4).returncode == 0
    info, frames = read_recording(path)
    assert all(m.stamp == 0 for m in frames)  # the daemon streams without pose stamps: the ping period paces
    period = 1 / min(info.sonars[0].max_ping_rate, info.sonars[0].sound_speed / (2 * info.sonars[0].max_range))
    elapsed = {}
    for pace, mode in (("recorded", "realtime"), ("fast", "realtime"), ("recorded", "fast")):
        with ReplayServer(path, pace=pace) as server, sonarsim.Client(server.address) as c:
            c.subscribe(mode=mode)
            messages = c.frame_messages()
            next(messages)
            start = time.monotonic()  # from the first frame: 6 gaps follow
            for _ in range(6):
                next(messages)
            elapsed[pace, mode] = time.monotonic() - start
    paced = elapsed["recorded", "realtime"]
    assert paced >= 6 * period * 0.9, elapsed
    # Unpaced: compared with the paced stream on the same machine, not with a fixed time.
    assert elapsed["fast", "realtime"] < paced / 2, elapsed
    assert elapsed["recorded", "fast"] < paced / 2, elapsed


def test_info_prints_the_server(daemon):
    url = daemon()
    with sonarsim.Client(url) as c:
        c.ping()
        info = c.info
    r = cli("info", url)
    assert r.returncode == 0, r.stderr
    assert "sonar fls (FLS): 256 beams x 500 bins" in r.stdout
    assert "field of view 120 deg" in r.stdout and "frequency 350 kHz" in r.stdout
    assert f"sonarsim {info.server_version}, protocol 1.{pb.PROTOCOL_MINOR}" in r.stdout
    assert f"GL renderer: {info.gl_renderer}" in r.stdout and f"scene: {info.scene}" in r.stdout
    assert "sonar fls: 1 pings" in r.stdout and "mean ms: render" in r.stdout
    assert " frames sent, 0 dropped" in r.stdout


def test_errors_are_one_line_and_exit_1(tmp_path):
    with refused_port() as s:  # bound, never listening: connections to it are refused while it stays open
        port = s.getsockname()[1]
        for args in (
            ("info", f"tcp://127.0.0.1:{port}"),
            ("view", f"tcp://127.0.0.1:{port}", "--out", tmp_path / "x.png"),
            ("record", f"tcp://127.0.0.1:{port}", tmp_path / "x.ssrec"),
        ):
            r = cli(*args)
            assert r.returncode == 1, (args, r.stderr)
            assert r.stderr.count("\n") == 1 and "Traceback" not in r.stderr
            assert r.stderr.startswith(
                f"sonarsim {args[0]}: cannot connect to tcp://127.0.0.1:{port}: " "Connection refused"
            ), r.stderr
    assert not (tmp_path / "x.png").exists()
    r = cli("replay", tmp_path / "missing.ssrec", "--listen", "tcp://127.0.0.1:0")
    assert r.returncode == 1 and "missing.ssrec" in r.stderr and r.stderr.count("\n") == 1
    for args in (("view", "--frames", "0"), ("info", "http://x"), ("record",), ("frobnicate",)):
        assert cli(*args).returncode == 2, args


def test_replay_refuses_rates_the_protocol_does_not_allow(daemon, tmp_path):
    url = daemon()
    path = tmp_path / "run.ssrec"
    assert cli("record", url, path, "--frames", 3).returncode == 0
    text = "rate: must be 0 (no cap) or a finite rate of at least 0.001 Hz"
    with ReplayServer(path, pace="fast") as server:
        for target in (server.address, url):  # the replay answers as the daemon does
            with sonarsim.Client(target) as c:
                for rate in (1e-12, 0.0009, -1.0, math.inf, math.nan):
                    c.subscribe(mode="fast", rate=rate)
                    with pytest.raises(sonarsim.ServerError) as err:
                        next(c.frame_messages())
                    assert err.value.code == pb.ERROR_CODE_INVALID_CONFIG, (target, rate)
                    assert err.value.text == text, (target, rate)
                c.subscribe(mode="fast", rate=0.001)  # the lowest allowed: the first frame comes at once
                assert next(c.frame_messages()).sonar == c.sonars[0]
                assert c.stats().sonars  # still served


def test_replay_refuses_frames_of_a_sonar_its_server_info_does_not_list(daemon, tmp_path):
    path = record_demo(daemon, tmp_path, frames=2)
    info, frames = read_recording(path)
    frames = list(frames)
    ghost = tmp_path / "ghost.ssrec"
    with Recorder(ghost, info) as rec:
        rec.write(frames[0])
        frames[1].sonar = "ghost"
        rec.write(frames[1])
    with pytest.raises(
        ValueError,
        match=r"ghost\.ssrec: frames of sonar 'ghost', which the recorded ServerInfo " r"does not list \(it has: fls\)",
    ):
        ReplayServer(ghost)
    r = cli("replay", ghost, "--listen", "tcp://127.0.0.1:0")
    assert r.returncode == 1 and r.stderr.count("\n") == 1 and "'ghost'" in r.stderr, r.stderr
    with pytest.raises(ValueError, match="tcp://HOST:PORT"):
        ReplayServer(path, listen="serial:///dev/ttyS0?baud=115200")


def test_replay_close_ends_its_threads_before_the_file(daemon, tmp_path):
    path = record_demo(daemon, tmp_path, frames=3)
    server = ReplayServer(path, pace="fast")
    server.start()
    host, port = server.address[len("tcp://") :].rsplit(":", 1)
    socks = []
    try:
        for _ in range(3):  # streaming fast to clients that do not read: the streams block in sendall
            s = socket.create_connection((host, int(port)), timeout=10)
            hello = pb.Envelope(request_id=1, hello=pb.Hello(protocol_major=1, client_name="test"))
            sub = pb.Envelope(subscribe=pb.Subscribe(mode=pb.STREAM_MODE_FAST))
            s.sendall(wire.encode_frame(hello) + wire.encode_frame(sub))
            socks.append(s)
        deadline = time.monotonic() + 10
        while sum(t.name.startswith("replay-stream") for t in threading.enumerate()) < 3:
            assert time.monotonic() < deadline, "the streams did not start"
            time.sleep(0.05)
        time.sleep(0.3)
        start = time.monotonic()
        server.close()
        assert time.monotonic() - start < 5
        alive = [t.name for t in threading.enumerate() if t.name.startswith("replay-stream")]
        assert not alive
        assert server._fd == -1
    finally:
        for s in socks:
            s.close()


def test_replay_lingers_after_an_error_that_closes(daemon, tmp_path):
    """A Hello of another major version, and bad framing: the Error, then FIN; the server keeps reading
    (so unread input cannot reset the connection and lose the Error) until the client closes too, or 2 s."""
    path = record_demo(daemon, tmp_path, frames=2)
    more = wire.encode_frame(pb.Envelope(request_id=2, get_stats=pb.GetStats())) * 20000  # ~ 200 kB
    with ReplayServer(path) as server, sonarsim.Client(server.address) as watcher:
        host, port = server.address[len("tcp://") :].rsplit(":", 1)
        for first, code in (
            (
                wire.encode_frame(pb.Envelope(request_id=1, hello=pb.Hello(protocol_major=2))),
                pb.ERROR_CODE_UNSUPPORTED_VERSION,
            ),
            (b"GARBAGE!" * 4, pb.ERROR_CODE_BAD_MAGIC),
        ):
            with socket.create_connection((host, int(port)), timeout=10) as s:
                peer = "tcp://{}:{}".format(*s.getsockname())
                sent = time.monotonic()
                s.sendall(first + more)
                data = b""
                while True:
                    chunk = s.recv(1 << 16)
                    if not chunk:
                        break
                    data += chunk
                ((_, payload),) = split_frames_prefix_payloads(data)
                assert pb.Envelope.FromString(payload).error.code == code
                # Half-closed by the server, still read by it: the connection is there for 2 s after the Error.
                time.sleep(max(0.0, sent + 1.2 - time.monotonic()))
                assert peer in [c.peer for c in watcher.stats().clients], code
            deadline = time.monotonic() + 5  # the client has closed: so does the server, at once
            while peer in [c.peer for c in watcher.stats().clients]:
                assert time.monotonic() < deadline, code
                time.sleep(0.05)


def split_frames_prefix_payloads(data: bytes):
    return [(offset, frame[8:-4]) for offset, frame in split_frames_prefix(data)]


def test_record_duration_ends_a_stalled_stream(daemon, tmp_path):
    path = record_demo(daemon, tmp_path, frames=3)
    out = tmp_path / "slow.ssrec"
    with ReplayServer(path) as server:
        start = time.monotonic()
        # At 0.01 Hz the first frame comes at once, the next after 100 s: --duration ends the run before.
        r = cli("record", server.address, out, "--rate", 0.01, "--duration", 1.5)
        elapsed = time.monotonic() - start
    assert r.returncode == 0, r.stderr
    assert 1.4 < elapsed < 20, elapsed
    assert "recorded 1 frames" in r.stdout, r.stdout
    info, frames = read_recording(out)
    assert len(list(frames)) == 1
