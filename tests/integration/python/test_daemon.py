"""The daemon over real sockets and pseudo-terminals: modes, several clients, bad input."""

import math
import os
import select
import shutil
import socket
import struct
import time
import tty
from pathlib import Path

import cobs.cobs
import crc32c
import numpy as np
import pytest
import sonarsim
from sonarsim import sonarsim_pb2 as pb
from sonarsim import wire

DEMO_VEHICLE = (0.0, 0.0, 5.0)
DEMO_MOUNT = (0.8, 0.0, 0.2)  # scenes/demo_fls/sonar.yaml, tilted 20° down


def address(url):
    a = sonarsim.client.parse_url(url)
    return a.host, a.port


class Raw:
    """A bare TCP connection speaking frames, for sending what a client never would."""

    def __init__(self, url):
        self.sock = socket.create_connection(address(url), timeout=30)
        self.decoder = wire.StreamDecoder()

    def send_bytes(self, data):
        self.sock.sendall(data)

    def send(self, envelope):
        self.send_bytes(wire.encode_frame(envelope))

    def receive(self):
        while True:
            payload = self.decoder.next()
            if payload is not None:
                return wire.parse_envelope(payload)
            data = self.sock.recv(1 << 16)
            if not data:
                raise ConnectionError("closed")
            self.decoder.feed(data)

    def closed_by_peer(self, within=5.0):
        self.sock.settimeout(within)
        try:
            while self.sock.recv(1 << 16):
                pass
            return True
        except (ConnectionResetError, socket.timeout):
            return False

    def close(self):
        self.sock.close()


def envelope(**body):
    e = pb.Envelope()
    for name, value in body.items():
        if name == "request_id":
            e.request_id = value
        else:
            getattr(e, name).CopyFrom(value)
    return e


def hello():
    return envelope(request_id=1, hello=pb.Hello(protocol_major=1, client_name="raw"))


def assert_error(reply, code, text):
    assert reply.WhichOneof("body") == "error", reply
    assert reply.error.code == code, reply.error
    assert text in reply.error.text, reply.error.text


def test_hello_describes_the_server_and_its_sonar(daemon):
    with sonarsim.Client(daemon()) as c:
        assert c.info.protocol_major == 1
        assert {"lockstep", "stream.realtime", "stream.fast", "config.set"} <= set(c.info.capabilities)
        assert c.sonars == ["fls"]
        s = c.info.sonars[0]
        assert (s.beams, s.bins, s.min_range, s.max_range) == (256, 500, 0.5, 50.0)
        assert s.fov == pytest.approx(math.radians(120)) and s.frequency == 350e3
        assert c.info.gl_renderer and c.info.scene.endswith("world.sdf")


def test_a_lockstep_ping_is_the_frame_sonarsimd_once_writes(daemon, sonarsimd, run, tmp_path):
    with sonarsim.Client(daemon()) as c:
        frame = c.ping(stamp=12.5)
    assert run(sonarsimd, "--once", "--out", tmp_path / "f.npy").returncode == 0
    once = sonarsim.read_frame(tmp_path / "f.npy")
    assert frame.data.shape == (256, 500) and frame.data.max() > 0
    np.testing.assert_array_equal(frame.data, once.data)
    np.testing.assert_array_equal(frame.azimuths, once.azimuths)
    np.testing.assert_array_equal(frame.ranges, once.ranges)
    assert frame.stamp == 12.5 and frame.ping_number == 0
    # The sonar in the world: the vehicle's pose composed with the mount.
    assert frame.position == pytest.approx(np.add(DEMO_VEHICLE, DEMO_MOUNT))
    pitch = math.radians(20) / 2
    assert frame.orientation_wxyz == pytest.approx((math.cos(pitch), 0, math.sin(pitch), 0))


def first_return(line, ranges, threshold=0.5, min_snr_db=10.0, full_snr_db=30.0):
    """(range, intensity, confidence) of a beam's first return, by the rule protocol/README.md
    states (1.4), in numpy: the first bin at half the peak, the peak 10 dB over the median."""
    e = np.where(np.isfinite(line) & (line > 0), line, 0.0).astype(np.float64)
    peak, noise = e.max(), np.median(e)
    snr = 10 * math.log10(peak / noise) if noise > 0 else math.inf
    if peak <= 0 or snr < min_snr_db:
        return 0.0, 0.0, 0.0
    level = threshold * peak
    k = int(np.argmax(e >= level))
    spacing = ranges[1] - ranges[0]
    r0, e0 = (ranges[k - 1], e[k - 1]) if k > 0 else (ranges[0] - spacing, 0.0)
    r = r0 + (level - e0) / (e[k] - e0) * (ranges[k] - r0)
    if k == 0:
        r = max(r, ranges[0] - spacing / 2)
    end = k
    while end < len(e) and e[end] >= level:
        end += 1
    later = e[end:][e[end:] >= level]
    alone = max(0.0, 1 - (later.max() if later.size else 0.0) / e[k:end].max())
    sure = min(max((snr - min_snr_db) / (full_snr_db - min_snr_db), 0.0), 1.0)
    return r, line[k], sure * alone


def test_each_beam_carries_its_first_return_by_the_stated_rule(daemon):
    with sonarsim.Client(daemon()) as c:
        assert "frame.first_returns" in c.info.capabilities
        frame = c.ping()
    returns = frame.first_returns
    assert returns is not None and returns.ranges.shape == (frame.beams,)
    expected = np.array([first_return(frame.data[b], frame.ranges) for b in range(frame.beams)])
    np.testing.assert_allclose(returns.ranges, expected[:, 0], rtol=0, atol=1e-4)
    np.testing.assert_allclose(returns.intensities, expected[:, 1], rtol=1e-6)
    np.testing.assert_allclose(returns.confidences, expected[:, 2], rtol=0, atol=1e-5)
    # The demo's seabed and objects are in view of most beams, at ranges inside the window.
    found = returns.confidences > 0
    assert found.sum() > frame.beams // 2
    assert np.all((returns.ranges[found] >= frame.ranges[0] - frame.bin_length / 2) & (returns.ranges[found] <= 50.0))


def test_lockstep_is_byte_identical_across_daemons(daemon):
    poses = [((0, 0, 5), (0, 0, 0)), ((3, -2, 4), (0, 0.1, 0.4)), ((-5, 1, 6), (0.05, 0, -0.3))]

    def session():
        with sonarsim.Client(daemon()) as c:
            out = []
            for i, (xyz, rpy) in enumerate(poses):
                c.set_pose(xyz, rpy, stamp=float(i))
                e = pb.Envelope()
                e.request_id = 100 + i
                e.ping_request.stamp = float(i)
                c.send(e)
                out.append(c.receive().SerializeToString())
            return out

    first, second = session(), session()
    assert first == second
    assert len(set(first)) == 3  # three poses, three different frames


def test_poses_and_pings_are_taken_in_order(daemon):
    """Pings queued behind each other render at the pose in force when each arrived."""
    with sonarsim.Client(daemon()) as c:
        for i, z in enumerate((5.0, 7.0, 9.0)):
            c.set_pose((0, 0, z))
            e = pb.Envelope()
            e.request_id = 10 + i
            e.ping_request.SetInParent()
            c.send(e)
        heights = [c.receive().sonar_frame.sonar_pose.position.z for _ in range(3)]
        assert heights == pytest.approx([5.2, 7.2, 9.2])
        # High above the 50 m range there is nothing to see.
        assert c.ping(position=(0, 0, 500)).data.max() == 0


def test_configure_changes_the_frame_and_invalid_values_are_named(daemon):
    with sonarsim.Client(daemon()) as c:
        cfg = c.configure(beams=64, bins=100, dtype="u16", db_min=-90.0, db_max=-30.0, gain_db=3.0)
        assert (cfg.beams, cfg.bins, cfg.dtype, cfg.max_range) == (64, 100, pb.DATA_TYPE_U16, 50.0)
        frame = c.ping()
        assert frame.data.shape == (64, 100) and frame.codes.dtype == np.uint16
        assert frame.codes.max() > 0
        # Decoded codes are the energy to within half a code step in dB.
        nz = frame.codes > 0
        db = 10 * np.log10(frame.data[nz])
        assert np.all((db >= -90 - 1e-3) & (db <= -30 + 1e-3))
        for fields, text in [
            ({"bins": 0}, "bins: must be within [1, 16384], got 0"),
            ({"min_range": -1.0}, "min_range: must be within [0, 1000] m, got -1"),
            ({"fov": 0.0}, "fov_deg: must be within [0.1, 360] degrees, got 0"),
            ({"max_range": 0.2}, "max_range: must be greater than min_range"),
            ({"db_max": -95.0}, "db_max: must be finite and above db_min"),
        ]:
            with pytest.raises(sonarsim.ServerError) as e:
                c.configure(**fields)
            assert e.value.code == pb.ERROR_CODE_INVALID_CONFIG and text in e.value.text
        # Refused values changed nothing.
        assert c.config().bins == 100 and c.ping().data.shape == (64, 100)


def test_two_clients_share_the_vehicle(daemon):
    url = daemon()
    with sonarsim.Client(url) as watcher, sonarsim.Client(url) as driver:
        watcher.subscribe()
        driver.set_pose((0, 0, 30))
        mine = driver.ping()
        assert mine.position[2] == pytest.approx(30.2)
        # The watcher's stream follows the driver's pose.
        for frame in watcher.frames():
            if frame.position[2] == pytest.approx(30.2):
                break
        clients = driver.stats().clients
        assert len(clients) == 2 and all(c.frames_sent >= 1 for c in clients)


def test_realtime_streams_keep_to_the_ping_rate_and_the_clients_rate(daemon):
    url = daemon()
    with sonarsim.Client(url) as c, sonarsim.Client(url) as slow:
        c.configure(max_ping_rate=8.0)
        c.subscribe()
        slow.subscribe(rate=2.0)
        frames = c.frames()
        start = time.monotonic()
        numbers = [next(frames).ping_number]
        while time.monotonic() - start < 2.0:
            numbers.append(next(frames).ping_number)
        elapsed = time.monotonic() - start
        # At most 8 Hz (plus the first and a boundary frame), and not far below.
        assert elapsed * 8 / 2 <= len(numbers) <= elapsed * 8 + 2
        assert numbers == sorted(numbers)
        stats = c.stats()
        assert stats.sonars[0].ping_rate == 8.0
        # The 2 Hz client (connected second, so listed second) got at most 2 a second.
        assert [s.id for s in stats.clients] == sorted(s.id for s in stats.clients)
        assert 1 <= stats.clients[1].frames_sent <= (time.monotonic() - start) * 2 + 2


def test_a_client_that_does_not_read_loses_old_frames_not_new_ones(daemon):
    url = daemon()
    sock = socket.socket()
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    sock.connect(address(url))
    sub = pb.Envelope()
    sub.subscribe.mode = pb.STREAM_MODE_FAST
    sock.sendall(wire.encode_frame(sub))
    with sonarsim.Client(url) as other:
        # Fast frames pile up behind a reader that does not read, until its queue drops them.
        deadline = time.monotonic() + 30
        while not (lagging := [s for s in other.stats().clients if s.frames_dropped > 0]):
            assert time.monotonic() < deadline, "no frame was dropped"
            time.sleep(0.1)
        assert other.stats().frames_dropped >= lagging[0].frames_dropped
        # The daemon still serves everyone else.
        assert other.ping().data.shape == (256, 500)
    # The frames the slow reader gets jump ahead: dropped ones leave gaps.
    decoder, numbers = wire.StreamDecoder(), []
    sock.settimeout(10)
    while not any(b - a > 1 for a, b in zip(numbers, numbers[1:])):
        assert len(numbers) < 2000, "no gap in the ping numbers"
        data = sock.recv(1 << 20)
        assert data, "the daemon closed the connection"
        decoder.feed(data)
        while (payload := decoder.next()) is not None:
            numbers.append(wire.parse_envelope(payload).sonar_frame.ping_number)
    sock.close()


@pytest.mark.parametrize(
    "name, data, code, text, closes",
    [
        ("bad magic", b"XX\x01\x00\x00\x00\x00\x00", pb.ERROR_CODE_BAD_MAGIC, "bad magic 0x58 0x58", True),
        (
            "4 GiB length",
            b"SN\x01\x00\xff\xff\xff\xff",
            pb.ERROR_CODE_FRAME_TOO_LONG,
            "frame length 4294967295 exceeds the limit of 1048576 bytes",
            True,
        ),
        ("other version", b"SN\x07\x00\x00\x00\x00\x00", pb.ERROR_CODE_UNSUPPORTED_VERSION, "framing version 7", True),
        ("wrong CRC", None, pb.ERROR_CODE_BAD_CRC, "CRC-32C mismatch", True),
        ("malformed payload", None, pb.ERROR_CODE_MALFORMED_MESSAGE, "is not a valid Envelope", False),
        ("unknown message", None, pb.ERROR_CODE_UNKNOWN_MESSAGE, "Envelope field 99", False),
    ],
)
def test_bad_frames_get_an_error_and_others_are_still_served(daemon, name, data, code, text, closes):
    url = daemon()
    bystander = sonarsim.Client(url)
    good = wire.encode_frame(hello())
    if name == "wrong CRC":
        data = good[:-1] + bytes([good[-1] ^ 0x01])
    elif name == "malformed payload":
        junk = b"\xff\xff\xff\xff"
        body = struct.pack("<2sBBI", b"SN", 1, 0, len(junk)) + junk
        data = body + struct.pack("<I", crc32c.crc32c(body))
    elif name == "unknown message":
        body = b"\x9a\x06\x00"  # field 99, length-delimited, empty
        head = struct.pack("<2sBBI", b"SN", 1, 0, len(body)) + body
        data = head + struct.pack("<I", crc32c.crc32c(head))
    raw = Raw(url)
    raw.send_bytes(data)
    assert_error(raw.receive(), code, text)
    if closes:
        assert raw.closed_by_peer()
    else:
        raw.send(hello())
        assert raw.receive().WhichOneof("body") == "server_info"
    raw.close()
    assert bystander.ping().data.max() > 0
    bystander.close()


def test_invalid_values_are_named_and_the_connection_goes_on(daemon):
    url = daemon()
    raw = Raw(url)
    nan_pose = envelope(request_id=5, pose=pb.Pose(vehicle=sonarsim.pose3((0, float("nan"), 5))))
    raw.send(nan_pose)
    reply = raw.receive()
    assert_error(reply, pb.ERROR_CODE_INVALID_POSE, "vehicle.position: must be finite")
    assert reply.request_id == 5
    zero_q = pb.Pose3()
    zero_q.position.z = 5
    raw.send(envelope(request_id=6, ping_request=pb.PingRequest(vehicle=zero_q)))
    assert_error(raw.receive(), pb.ERROR_CODE_INVALID_POSE, "vehicle.orientation: quaternion norm is 0.000000, not 1")
    raw.send(envelope(request_id=7, get_config=pb.GetConfig(sonar="sss")))
    assert_error(raw.receive(), pb.ERROR_CODE_UNKNOWN_SONAR, "no sonar named 'sss' (this server has: fls)")
    raw.send(envelope(request_id=8, sonar_frame=pb.SonarFrame()))
    assert_error(raw.receive(), pb.ERROR_CODE_NOT_SUPPORTED, "SonarFrame is sent by servers, not to them")
    raw.send(envelope(request_id=9, subscribe=pb.Subscribe(rate=-1, mode=pb.STREAM_MODE_REALTIME)))
    assert_error(
        raw.receive(), pb.ERROR_CODE_INVALID_CONFIG, "rate: must be 0 (no cap) or a finite rate of at least 0.001 Hz"
    )
    # The NaN pose was not taken: the vehicle is where the config put it.
    raw.send(envelope(request_id=10, ping_request=pb.PingRequest()))
    assert raw.receive().sonar_frame.sonar_pose.position.z == pytest.approx(5.2)
    raw.send(envelope(request_id=11, get_stats=pb.GetStats()))
    assert raw.receive().stats.clients[0].errors == 5
    raw.close()


def test_another_major_version_is_refused_and_closed(daemon):
    raw = Raw(daemon())
    raw.send(envelope(request_id=3, hello=pb.Hello(protocol_major=2)))
    assert_error(
        raw.receive(),
        pb.ERROR_CODE_UNSUPPORTED_VERSION,
        f"protocol 2.x is not served; this server speaks 1.{pb.PROTOCOL_MINOR}",
    )
    assert raw.closed_by_peer()


def test_too_many_queued_pings_are_busy(daemon):
    raw = Raw(daemon())
    # One write, so that the daemon reads all 20 before any frame is done.
    raw.send_bytes(
        b"".join(wire.encode_frame(envelope(request_id=i + 1, ping_request=pb.PingRequest())) for i in range(20))
    )
    replies = {r.request_id: r for r in (raw.receive() for _ in range(20))}
    assert all(replies[i].HasField("sonar_frame") for i in range(1, 9))
    for i in range(9, 21):
        assert_error(replies[i], pb.ERROR_CODE_BUSY, "8 pings already queued for this client")
    raw.close()


def test_clients_that_vanish_mid_frame_leave_the_daemon_serving(daemon):
    url = daemon()
    with sonarsim.Client(url) as c:
        c.configure(beams=1024, bins=4096)  # 16 MiB frames
    # One leaves halfway through sending a frame ...
    half = Raw(url)
    half.send_bytes(wire.encode_frame(hello())[:9])
    half.close()
    # ... others while frames are being written to them.
    for mode in (pb.STREAM_MODE_FAST, None):
        raw = Raw(url)
        if mode:
            raw.send(envelope(subscribe=pb.Subscribe(mode=mode)))
        else:
            raw.send(envelope(request_id=1, ping_request=pb.PingRequest()))
        assert len(raw.sock.recv(1000)) > 0
        raw.sock.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))  # reset, not FIN
        raw.close()
    with sonarsim.Client(url) as c:
        assert c.ping().data.shape == (1024, 4096)
        assert c.stats().connections == 5


def test_the_native_protocol_over_a_pseudo_terminal(daemon, tmp_path):
    link = tmp_path / "sonar"
    daemon("--listen", f"pty://{link}")
    deadline = time.monotonic() + 10  # the pty opens just after the TCP listener the fixture waits for
    while not os.path.islink(link) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert os.path.islink(link)
    with sonarsim.Client(f"serial://{link}?baud=115200", timeout=30) as c:
        assert c.sonars == ["fls"]
        c.configure(beams=32, bins=50)
        frame = c.ping()
        assert frame.data.shape == (32, 50) and frame.data.max() > 0
        # Line noise and a damaged frame cost only themselves.
        damaged = bytearray(wire.encode_frame(hello()))
        damaged[-1] ^= 0x01  # its CRC
        c._link.send(b"\x13\x37 noise \x00" + cobs.cobs.encode(bytes(damaged)) + b"\x00")
        assert [c.receive().error.code for _ in range(2)] == [pb.ERROR_CODE_BAD_MAGIC, pb.ERROR_CODE_BAD_CRC]
        assert c.ping().data.shape == (32, 50)
        # A line has no connection to close: another version is refused, and the line goes on.
        c.send(envelope(request_id=9, hello=pb.Hello(protocol_major=2)))
        assert_error(c.receive(), pb.ERROR_CODE_UNSUPPORTED_VERSION, "protocol 2.x is not served")
        assert c.ping().data.shape == (32, 50)


def test_the_native_protocol_on_a_serial_device(daemon):
    master, slave = os.openpty()
    tty.setraw(slave)  # as a serial device is: no echo, no line editing
    name = os.ttyname(slave)
    daemon("--listen", f"serial://{name}?baud=230400")
    deadline = time.monotonic() + 10  # the port opens just after the TCP listener the fixture waits for
    while f"listening on serial://{name}" not in daemon.output() and time.monotonic() < deadline:
        time.sleep(0.05)
    decoder = wire.SerialDecoder()
    try:
        os.write(master, wire.encode_serial_frame(hello()))
        deadline = time.monotonic() + 20
        payload = None
        while payload is None:
            assert select.select([master], [], [], max(0.0, deadline - time.monotonic()))[0], "no reply"
            decoder.feed(os.read(master, 4096))
            payload = decoder.next()
        assert wire.parse_envelope(payload).server_info.sonars[0].name == "fls"
    finally:
        os.close(master)
        os.close(slave)


def test_listening_beyond_the_loopback_must_be_asked_for(sonarsimd, run):
    p = run(sonarsimd, "--listen", "tcp://0.0.0.0:0")
    assert p.returncode == 2
    assert "--listen: tcp://0.0.0.0:0 is reachable beyond this machine; pass --allow-remote" in p.stderr
    p = run(sonarsimd, "--listen", "tcp://example.org:80")
    assert p.returncode == 2 and "'example.org' is not a numeric IP address" in p.stderr


def test_the_cpp_example_program_talks_to_the_daemon(daemon, run, sonarsimd):
    p = run(sonarsimd.parent / "sonarsim-client-example", daemon(), 3)
    assert p.returncode == 0, p.stderr
    assert "sonar 'fls': 256 beams x 500 bins, 0.5-50.0 m" in p.stdout
    assert "lockstep ping 0: 256 x 500" in p.stdout
    assert p.stdout.count("stream ping ") == 3


def test_a_config_that_cannot_be_built_leaves_the_old_one(daemon, tmp_path):
    shaders = tmp_path / "shaders"
    shutil.copytree(Path(__file__).resolve().parents[3] / "shaders", shaders)
    with sonarsim.Client(daemon("--shader-dir", shaders)) as c:
        before = c.ping(stamp=1.0)
        shutil.rmtree(shaders)
        with pytest.raises(sonarsim.ServerError) as e:
            c.configure(beams=64)  # a new geometry needs the shaders again
        assert e.value.code == pb.ERROR_CODE_RENDER_FAILED
        assert "cannot apply the config of 'fls': shader not found" in e.value.text
        assert "the previous config stays" in e.value.text
        assert c.config().beams == 256 and c.ping().data.shape == (256, 500)
        # Gain, frequency and output change in place: no shaders needed.
        cfg = c.configure(gain_db=10.0, frequency=720e3)
        assert (cfg.gain_db, cfg.frequency) == (10.0, 720e3)
        after = c.ping(stamp=1.0)
        assert after.frequency == 720e3
        np.testing.assert_allclose(after.data, before.data * np.float32(10.0), rtol=1e-6)


def test_a_client_that_half_closes_still_gets_its_replies(daemon):
    raw = Raw(daemon())
    raw.send(envelope(request_id=1, ping_request=pb.PingRequest()))
    raw.send(envelope(request_id=2, get_stats=pb.GetStats()))
    raw.sock.shutdown(socket.SHUT_WR)
    replies = sorted((raw.receive() for _ in range(2)), key=lambda r: r.request_id)
    assert replies[0].HasField("sonar_frame") and replies[1].HasField("stats")
    assert raw.closed_by_peer()


def test_absurd_stream_rates_are_refused(daemon):
    raw = Raw(daemon())
    for rate in (1e-12, float("inf"), float("nan")):
        raw.send(envelope(request_id=1, subscribe=pb.Subscribe(rate=rate, mode=pb.STREAM_MODE_REALTIME)))
        assert_error(raw.receive(), pb.ERROR_CODE_INVALID_CONFIG, "rate: must be 0 (no cap)")
    raw.close()
