"""An emulated Ping360 on a pseudo-terminal, driven by the real client (brping 0.2.5, unchanged).

The scene is scenes/demo_msis: posts every 4 m on a 5 × 5 grid (centre cell free), radius 0.15 m
(its README). The grid is symmetric, so the vehicle stands off its centre, at HEAD, for the scan to
show which side is which; the head is 3 m above the seabed.
"""

import math
import os
import re
import socket
import time
from pathlib import Path

import pytest
from brping import Ping360, definitions
from post_grid import INNER_RING, POST_RADIUS, bearing, expected_first_return

ROOT = os.fspath(Path(__file__).resolve().parents[3])
HEAD = (0.5, 1.0)  # m, the head in the world (ENU), level, facing +x
SAMPLES = 500
RANGE = 10.0  # m
SOUND_SPEED = 1500.0
# range = sample_period · 25 ns · samples · c / 2 (docs/wire-formats.md §1.3)
SAMPLE_PERIOD = round(2 * RANGE / (SAMPLES * SOUND_SPEED * 25e-9))
BIN = SAMPLE_PERIOD * 25e-9 * SOUND_SPEED / 2  # m a sample
BEAM_HALF_WIDTH = math.radians(1.0)  # the Ping360's 2° beam (sonar::ping360Config)


def bearing_grad(x, y):
    """The head angle (gradians, + starboard, 0 forward = +x) that points from HEAD at (x, y)."""
    return math.degrees(bearing(HEAD, x, y)) % 360 / 0.9


def assert_sees_what_geometry_says(angle, data):
    expected = expected_first_return(HEAD, math.radians(angle * 0.9), BEAM_HALF_WIDTH, RANGE)
    if expected == "unsure":
        return False
    r = first_return(data)
    if expected is None:
        assert r is None, (angle, r)
    else:
        assert r is not None and abs(r - expected) <= 1.5 * BIN, (angle, r, expected)
    return True


def start_head(daemon, tmp_path, transport, timing="fast"):
    """A daemon serving one Ping360 on `transport` ("pty" or "udp"), with `timing` ("fast" or
    "realistic"); returns (the head's address: a pty link path or (host, port), the discovery port)."""
    link = tmp_path / "ping360"
    listen = f"pty://{link}" if transport == "pty" else "udp://127.0.0.1:0"
    cfg = tmp_path / "heads.yaml"
    cfg.write_text(f"""
scene: {ROOT}/scenes/demo_msis/world.sdf
vehicle_pose: {{xyz: [{HEAD[0]}, {HEAD[1]}, 2.7], rpy_deg: [0, 0, 0]}}
heads:
  - name: ping360
    type: ping360
    mount: {{xyz: [0, 0, 0.3]}}
    listen: {listen}
    discovery: udp://127.0.0.1:0
    timing: {timing}
    baud: 115200
""")
    daemon("--config", cfg)
    # The heads open just after the TCP listener the fixture waits for.
    deadline = time.monotonic() + 10
    while "answers discovery on" not in daemon.output() and time.monotonic() < deadline:
        time.sleep(0.05)
    out = daemon.output()
    discovery = re.search(r"answers discovery on udp://127\.0\.0\.1:(\d+)", out)
    if transport == "pty":
        return str(link), int(discovery.group(1))
    head = re.search(r"\(Ping360\) on udp://127\.0\.0\.1:(\d+)", out)
    return ("127.0.0.1", int(head.group(1))), int(discovery.group(1))


def connect(transport, address):
    p = Ping360()
    if transport == "pty":
        p.connect_serial(address, 115200)
    else:
        p.connect_udp(*address)
    return p


@pytest.fixture(params=["pty", "udp"])
def ping360(request, daemon, tmp_path):
    address, _ = start_head(daemon, tmp_path, request.param)
    p = connect(request.param, address)
    assert p.initialize()
    p.set_number_of_samples(SAMPLES)
    p.set_sample_period(SAMPLE_PERIOD)
    yield p
    p.iodev.close()


def first_return(data):
    """The range (m) of the first sample with an echo, or None."""
    i = next((i for i, v in enumerate(data) if v > 0), None)
    return None if i is None else (i + 0.5) * BIN


def test_initialize_finds_a_ping360(ping360):
    info = ping360.get_device_information()
    assert info["device_type"] == 2
    assert (info["firmware_version_major"], info["firmware_version_minor"]) == (3, 3)
    version = ping360.get_protocol_version()
    assert version["version_major"] == 1


def test_a_full_sweep_shows_the_posts_where_they_stand(ping360):
    scan = {}
    for angle in range(400):
        m = ping360.transmitAngle(angle)
        assert m is not None and m.message_id == definitions.PING360_DEVICE_DATA
        assert (m.angle, m.number_of_samples, len(m.data)) == (angle, SAMPLES, SAMPLES)
        scan[angle] = bytes(m.data)
    # Every beam sees what the geometry says: the posts at their ranges and bearings, and
    # nothing between them (the seabed is beyond the beam's lower edge: 3 m down at 12.5°, 13.5 m).
    checked = [angle for angle in range(400) if assert_sees_what_geometry_says(angle, scan[angle])]
    assert len(checked) > 300
    for x, y in INNER_RING:  # each post of the inner ring among them, on its own bearing
        assert round(bearing_grad(x, y)) % 400 in checked


def test_settings_are_taken_and_reported(ping360):
    ping360.set_gain_setting(1)
    ping360.set_transmit_frequency(800)
    angle = round(bearing_grad(4, -4))  # the post at (4, −4), to starboard
    ping360.set_angle(angle)
    m = ping360.transmit()
    assert (m.gain_setting, m.transmit_frequency, m.angle, m.sample_period) == (1, 800, angle, SAMPLE_PERIOD)
    assert assert_sees_what_geometry_says(angle, bytes(m.data))
    assert first_return(bytes(m.data)) is not None


def test_auto_transmit_streams_a_sector_until_motor_off(ping360):
    ping360.control_auto_transmit(1, 0, 32, SAMPLE_PERIOD, 740, SAMPLES, 0, 100, 10, 0)
    angles = []
    while len(angles) < 15:
        m = ping360.wait_message([definitions.PING360_AUTO_DEVICE_DATA], 4.0)
        assert m is not None, "no auto_device_data"
        assert (m.start_angle, m.stop_angle, m.num_steps) == (0, 100, 10)
        angles.append(m.angle)
        assert_sees_what_geometry_says(m.angle, bytes(m.data))
    # A sector sweep: 0, 10, ..., 100, then back.
    assert angles[:15] == [0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 90, 80, 70, 60]
    ping360.control_motor_off()
    ack = ping360.wait_message([definitions.COMMON_ACK], 4.0)
    assert ack is not None and ack.acked_id == definitions.PING360_MOTOR_OFF
    # The stream stops: what is still in flight drains, then nothing.
    while ping360.wait_message([definitions.PING360_AUTO_DEVICE_DATA], 0.5) is not None:
        pass
    assert ping360.wait_message([definitions.PING360_AUTO_DEVICE_DATA], 1.0) is None


def frame(message_id, payload=b""):
    """A Ping protocol frame built by hand (docs/wire-formats.md §1.1)."""
    header = b"BR" + len(payload).to_bytes(2, "little") + message_id.to_bytes(2, "little") + b"\0\0"
    body = header + payload
    return body + (sum(body) & 0xFFFF).to_bytes(2, "little")


@pytest.mark.parametrize(
    "junk",
    [
        b"\x00\xff garbage BR\x01",  # junk, and a false start
        frame(6, b"\x05\x00")[:-1] + b"\x00",  # a wrong checksum
        frame(2601, b"\x01\x00")[:7],  # a truncated frame
    ],
)
def test_junk_is_skipped_and_the_head_keeps_serving(ping360, junk):
    ping360.write(junk)
    assert ping360.initialize()
    assert ping360.transmitAngle(0).number_of_samples == SAMPLES


def test_unknown_ids_and_bad_values_get_a_nack(ping360):
    ping360.write(frame(4242))
    nack = ping360.wait_message([definitions.COMMON_NACK], 4.0)
    assert nack is not None and nack.nacked_id == 4242
    assert "unknown message id 4242" in bytes(nack.nack_message).decode()
    reply = ping360.set_number_of_samples(1300)  # outside 200..1200
    assert reply.message_id == definitions.COMMON_NACK
    assert "number_of_samples 1300 outside 200..1200" in bytes(reply.nack_message).decode()
    # Refused, it changed nothing.
    m = ping360.transmit()
    assert m.message_id == definitions.PING360_DEVICE_DATA and m.number_of_samples == SAMPLES


def test_discovery_answers_like_a_ping360(daemon, tmp_path):
    _, port = start_head(daemon, tmp_path, "udp")
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.settimeout(5)
        s.sendto(b"Hello?", ("127.0.0.1", port))  # not a discovery: no answer
        s.sendto(b"Discovery", ("127.0.0.1", port))
        reply, _ = s.recvfrom(1024)
    lines = reply.decode().split("\r\n")
    assert lines[0] == "SONAR PING360" and lines[1] == "Blue Robotics"
    assert lines[3] == "IP Address:- 127.000.000.001" and lines[4] == ""


@pytest.mark.parametrize("transport", ["pty", "udp"])
def test_realistic_timing_waits_for_the_motor_the_echo_and_the_line(daemon, tmp_path, transport):
    address, _ = start_head(daemon, tmp_path, transport, timing="realistic")
    p = connect(transport, address)
    assert p.initialize()
    p.set_number_of_samples(SAMPLES)
    p.set_sample_period(SAMPLE_PERIOD)
    p.transmitAngle(0)
    start = time.monotonic()
    for angle in range(20, 220, 20):  # 10 pings, 20 gradians apart
        assert p.transmitAngle(angle).angle == angle
    elapsed = time.monotonic() - start
    # Per ping: the motor, 6 ms a gradian (ping-viewer's 400 grad / 2400 ms); the echo, 2R/c;
    # on a pty the reply's 10 + 14 + SAMPLES bytes at 10 bits a byte and 115200 baud.
    per_ping = 20 * 2.4 / 400 + 2 * RANGE / SOUND_SPEED + (transport == "pty") * (24 + SAMPLES) * 10 / 115200
    assert elapsed >= 10 * per_ping * 0.95
    p.iodev.close()


def test_reopening_the_port_is_a_break_that_stops_auto_transmit(daemon, tmp_path):
    import serial

    address, _ = start_head(daemon, tmp_path, "pty")
    p = connect("pty", address)
    assert p.initialize()
    p.control_auto_transmit(1, 0, 32, SAMPLE_PERIOD, 740, SAMPLES, 0, 399, 1, 0)
    assert p.wait_message([definitions.PING360_AUTO_DEVICE_DATA], 4.0) is not None
    p.iodev.close()
    time.sleep(0.5)  # closed: the daemon's reads fail, as a line's would in a break
    # A plain reopen, without the break and 'U' brping sends: nothing is streamed any more.
    with serial.Serial(address, 115200, timeout=1.5) as port:
        port.reset_input_buffer()
        data = port.read(4096)
    assert b"BR" not in data


def test_a_ping360_on_a_serial_device(daemon, tmp_path):
    """serial:// opens a device as a bench would (termios, the configured baud, 8N1): here a pty's
    slave, with this test as the far end of the cable on the master."""
    import select
    import tty

    master, slave = os.openpty()
    tty.setraw(slave)
    name = os.ttyname(slave)
    cfg = tmp_path / "heads.yaml"
    cfg.write_text(f"""
scene: {ROOT}/scenes/demo_msis/world.sdf
heads: [{{name: bench, listen: "serial://{name}?baud=921600", timing: fast}}]
""")
    daemon("--config", cfg)
    deadline = time.monotonic() + 10
    while f"on serial://{name}" not in daemon.output() and time.monotonic() < deadline:
        time.sleep(0.05)
    try:
        # general_request(protocol_version), the bytes brping sends (docs/wire-formats.md §1.1).
        os.write(master, b"UUUU" + bytes.fromhex("42 52 02 00 06 00 00 00 05 00 a1 00"))
        reply = b""
        while len(reply) < 14:
            assert select.select([master], [], [], max(0.0, deadline + 10 - time.monotonic()))[0], reply
            reply += os.read(master, 64)
        # protocol_version 1.0.0 from device 1: 'B' 'R', 4 payload bytes, id 5, src 1, dst 0.
        assert reply[:8] == bytes.fromhex("42 52 04 00 05 00 01 00") and reply[8] == 1
        assert int.from_bytes(reply[12:14], "little") == sum(reply[:12]) & 0xFFFF
    finally:
        os.close(master)
        os.close(slave)


def test_each_ping_is_rendered_at_the_vehicle_pose_of_its_instant(daemon, tmp_path):
    """The vehicle simulation moves the vehicle over the native protocol while the driver pings:
    a post dead ahead comes nearer by just as much as the vehicle moved."""
    import sonarsim

    address, _ = start_head(daemon, tmp_path, "pty")
    tcp = re.search(r"listening on (tcp://\S+)", daemon.output()).group(1)
    p = connect("pty", address)
    assert p.initialize()
    p.set_number_of_samples(SAMPLES)
    p.set_sample_period(SAMPLE_PERIOD)
    with sonarsim.Client(tcp) as sim:
        for x in (0.5, 1.5, 2.5):
            sim.set_pose((x, 0.0, 2.7), stamp=x)
            sim.stats()  # a reply: the pose has been taken
            r = first_return(bytes(p.transmitAngle(0).data))  # ahead: the post at (4, 0)
            assert r == pytest.approx(4 - x - POST_RADIUS, abs=1.5 * BIN), x
    p.iodev.close()
