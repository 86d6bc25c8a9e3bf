"""The CAN bridge (clients/can, sonarsim-can): sonarsim as an NMEA 2000 node.

Codec tests check the bridge's PGNs against the reference's bytes (docs/wire-formats.md §5.3) and
decode them with PyPI ``nmea2000``; the pose tests check the NED/FRD → ENU/FLU conversion against
protocol/README.md's matrix formula and hand-worked cases. The bus tests run the real parts: the
virtual slcan bus (sonarsim-slcan-bus) with the bridge on one pty (python-can's slcan interface)
and, on another, a test node of python-can + nmea2000's decoder, against the real daemon.
"""

import asyncio
import math
import os
import re
import socket
import struct
import subprocess
import sys
import threading
import time
import tty
from pathlib import Path

import can
import numpy as np
import pynmea2
import pytest
import serial
import sonarsim
from nmea2000 import NMEA2000Decoder, State, backend, create_encoder
from nmea2000.input_formats import N2KFormat
from sonarsim_can import node, pose
from sonarsim_can.bridge import Bridge, Options
from sonarsim_can.depth import Reading, SentenceReader
from stdout_lines import wait_for_line

PYTHON = sys.executable
ROOT = os.fspath(Path(__file__).resolve().parents[3])
DEMO_VEHICLE = (0.0, 0.0, 5.0)  # scenes/demo_fls/sonar.yaml: level, facing +x (east)

# ---------------------------------------------------------------- CAN ids and frames, by hand


def can_id(pgn, source, priority, destination=255):
    """The 29-bit id (ISO 11783-3 / J1939-21): priority, data page + PDU format + PDU specific, source.
    PDU1 (PF < 240) carries the destination in PS; PDU2 (PF ≥ 240) has its group extension there."""
    pf = (pgn >> 8) & 0xFF
    ps = destination if pf < 240 else pgn & 0xFF
    return priority << 26 | (pgn & 0x3FF00 | ps) << 8 | source


def split_id(arbitration_id):
    """(priority, pgn, source, destination) of a 29-bit id."""
    pf, ps = (arbitration_id >> 16) & 0xFF, (arbitration_id >> 8) & 0xFF
    pgn = (arbitration_id >> 8) & 0x3FF00 | (ps if pf >= 240 else 0)
    return arbitration_id >> 26, pgn, arbitration_id & 0xFF, ps if pf < 240 else 255


def angle(a):
    """An int16 angle field of 1e-4 rad; None is "not available", 0x7FFF (canboat)."""
    return 0x7FFF if a is None else round(a / 1e-4)


def attitude_frame(yaw, pitch, roll):
    """PGN 127257 (canboat): SID, yaw, pitch, roll as int16 of 1e-4 rad, a reserved 0xFF byte."""
    return struct.pack("<BhhhB", 0, angle(yaw), angle(pitch), angle(roll), 0xFF)


def heading_frame(heading, reference, deviation=None, variation=None):
    """PGN 127250 (canboat): SID, heading u16 of 1e-4 rad, deviation and variation i16 of 1e-4 rad,
    reference in bits 0-1 (0 true, 1 magnetic, 2 error), 6 reserved bits set."""
    return struct.pack("<BHhhB", 0, round(heading / 1e-4), angle(deviation), angle(variation), 0xFC | reference)


def position_frame(lat, lon):
    """PGN 129025 (canboat): latitude, longitude as int32 of 1e-7 degrees."""
    return struct.pack("<ii", round(lat / 1e-7), round(lon / 1e-7))


def name_fields(name):
    """The ISO NAME's fields (canboat's PGN 60928 layout, bit offset/length): unique number 0/21,
    manufacturer 21/11, device instance 32/8, function 40/8, spare 48/1, class 49/7, system instance
    56/4, industry group 60/3, arbitrary address capable 63/1."""

    def bits(offset, length):
        return (name >> offset) & ((1 << length) - 1)

    return {
        "unique": bits(0, 21),
        "manufacturer": bits(21, 11),
        "instance": bits(32, 8),
        "function": bits(40, 8),
        "spare": bits(48, 1),
        "class": bits(49, 7),
        "system": bits(56, 4),
        "industry": bits(60, 3),
        "aac": bits(63, 1),
    }


# ---------------------------------------------------------------- codec: PGN 128267


def encode(message):
    return create_encoder(N2KFormat.PYTHON_CAN).encode(message)


def test_water_depth_is_the_references_frame():
    frames = encode(node.water_depth(0, 3.75, 0.5, 100.0, source=0x23))
    assert len(frames) == 1
    # docs/wire-formats.md §5.3: priority 3, PGN 128267, source 0x23.
    assert frames[0].arbitration_id == 0x0DF50B23 and frames[0].is_extended_id
    assert bytes(frames[0].data) == bytes.fromhex("00 77 01 00 00 F4 01 0A")
    decoded = NMEA2000Decoder().decode(frames[0])
    fields = {f.id: f.value for f in decoded.fields}
    assert decoded.PGN == 128267 and decoded.source == 0x23
    assert (fields["depth"], fields["offset"], fields["range"]) == (3.75, 0.5, 100)


def test_water_depth_resolutions_and_a_negative_offset():
    # 12.34 m → 1234 cm = 0x000004D2; −0.25 m → −250 mm = 0xFF06 (i16); 50 m → 5 tens of metres.
    data = bytes(encode(node.water_depth(7, 12.34, -0.25, 50.0, source=1))[0].data)
    assert data == bytes.fromhex("07 D2 04 00 00 06 FF 05")


def test_what_is_missing_or_out_of_range_is_sent_as_not_available():
    # N2K "data not available" is all bits set, 0x7FFF for a signed field (canboat).
    assert bytes(encode(node.water_depth(1, None, None, None, source=1))[0].data) == bytes.fromhex(
        "01 FF FF FF FF FF 7F FF"
    )
    # −1 m of depth, a 40 m offset (beyond ±32.767 m) and a NaN range cannot be sent.
    assert bytes(encode(node.water_depth(2, -1.0, 40.0, float("nan"), source=1))[0].data) == bytes.fromhex(
        "02 FF FF FF FF FF 7F FF"
    )
    # Only the field at fault is lost.
    assert bytes(encode(node.water_depth(3, 2.0, 40.0, 20.0, source=1))[0].data) == bytes.fromhex(
        "03 C8 00 00 00 FF 7F 02"
    )


def test_the_sid_counts_0_to_252_and_wraps():
    sids = [bytes(encode(node.water_depth(n, 1.0, 0.0, 10.0, source=1))[0].data)[0] for n in (0, 252, 253, 254)]
    assert sids == [0, 252, 0, 1]


# ---------------------------------------------------------------- the node: NAME, product information


class CapturingClient:
    """An N2KClient that connects at once and keeps what the device sends."""

    def __init__(self):
        self.sent = []
        self.state = State.DISCONNECTED
        self._status = None

    def set_receive_callback(self, callback):
        pass

    def set_status_callback(self, callback):
        self._status = callback

    async def connect(self):
        self.state = State.CONNECTED
        await self._status(State.CONNECTED)

    async def close(self):
        self.state = State.CLOSED

    async def send(self, message):
        self.sent.append(message)


def run_device(tmp_path, seconds, address=35):
    async def main():
        client = CapturingClient()
        device = node.make_device(client, address=address, state=tmp_path / "state.json", heartbeat=60)
        await device.start()
        await asyncio.sleep(seconds)
        await device.close()
        return device, client.sent

    return asyncio.run(main())


def test_the_name_says_a_marine_bottom_depth_sounder(tmp_path):
    device, _ = run_device(tmp_path, 0)
    f = name_fields(device.own_name)
    assert f["manufacturer"] == 2046  # unallocated (node.py)
    assert (f["class"], f["function"]) == (60, 130)  # Navigation, Bottom Depth (NMEA 2000 App. B.6)
    assert f["industry"] == 4 and f["aac"] == 1  # Marine; can move to another address
    assert (f["instance"], f["system"]) == (0, 0)
    assert f["spare"] == 0  # reserved, and sent as 0 (docs/wire-formats.md §5)
    # The unique number is kept: a second start claims with the same NAME.
    again, _ = run_device(tmp_path, 0)
    assert again.own_name == device.own_name


def test_product_information_is_a_fast_packet_that_nmea2000_reassembles(tmp_path):
    # ISO 11783-5: 1 s of listening, then the claim, which stands after 250 ms unchallenged; the
    # product information follows (3 s leaves a loaded machine room for all of it).
    device, sent = run_device(tmp_path, 3.0)
    assert [m.PGN for m in sent][:2] == [59904, 60928]
    claim = {f.id: f.value for f in sent[1].fields}
    assert claim["spare"] == 0 and claim["uniqueNumber"] == name_fields(device.own_name)["unique"]
    info = next(m for m in sent if m.PGN == 126996)
    frames = encode(info)
    # 134 bytes (canboat: 2 + 2 + 4 × 32 + 1 + 1): frame 0 carries 6 of them after the sequence/frame
    # counter byte and the length byte, each later frame 7 after its counter byte: 1 + ⌈128 / 7⌉ = 20.
    assert len(frames) == 20
    counters = [f.data[0] for f in frames]
    sequence = counters[0] >> 5
    assert counters == [sequence << 5 | i for i in range(20)]
    assert frames[0].data[1] == 134
    payload = bytes(frames[0].data[2:]) + b"".join(bytes(f.data[1:]) for f in frames[1:])
    assert payload[4:16] == b"sonarsim-can"  # model id, bytes 4-35
    decoder = NMEA2000Decoder()
    decoded = [decoder.decode(f) for f in frames]
    assert decoded[:-1] == [None] * 19
    fields = {f.id: f.value for f in decoded[-1].fields}
    assert fields["modelId"] == "sonarsim-can" and fields["productCode"] == node.PRODUCT_CODE


# ---------------------------------------------------------------- pose: NED/FRD → ENU/FLU

M = np.array([[0, 1, 0], [1, 0, 0], [0, 0, -1]])
D = np.diag([1, -1, -1])


def rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def matrix(q):
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def pose3_matrix(rpy):
    q = sonarsim.pose3((0, 0, 0), rpy).orientation
    return matrix((q.w, q.x, q.y, q.z))


def enu_of(heading, pitch, roll):
    """protocol/README.md: R_ENU←FLU = M · R_NED←FRD · D, R_NED←FRD = Rz(ψ)·Ry(θ)·Rx(φ)."""
    return M @ rz(heading) @ ry(pitch) @ rx(roll) @ D


@pytest.mark.parametrize("heading_deg, yaw_deg", [(0, 90), (90, 0), (180, -90), (270, 180), (45, 45)])
def test_a_heading_clockwise_from_north_is_an_enu_yaw(heading_deg, yaw_deg):
    roll, pitch, yaw = pose.enu_rpy(math.radians(heading_deg), 0.0, 0.0)
    assert (roll, pitch) == (0.0, -0.0)
    assert math.degrees(yaw) == pytest.approx(yaw_deg)
    # The bow (FLU x) points sin ψ east, cos ψ north.
    psi = math.radians(heading_deg)
    assert pose3_matrix((roll, pitch, yaw)) @ [1, 0, 0] == pytest.approx([math.sin(psi), math.cos(psi), 0], abs=1e-12)


def test_bow_up_and_starboard_down():
    # Heading east (the world's x), bow 10° up: the bow points up out of the x-y plane.
    bow = pose3_matrix(pose.enu_rpy(math.pi / 2, math.radians(10), 0.0)) @ [1, 0, 0]
    assert bow == pytest.approx([math.cos(math.radians(10)), 0, math.sin(math.radians(10))], abs=1e-12)
    # Heading east, 10° starboard down: starboard (FLU −y) is world −y (south), tilted down.
    starboard = pose3_matrix(pose.enu_rpy(math.pi / 2, 0.0, math.radians(10))) @ [0, -1, 0]
    assert starboard == pytest.approx([0, -math.cos(math.radians(10)), -math.sin(math.radians(10))], abs=1e-12)


def test_the_conversion_is_the_readmes_matrix_formula():
    rng = np.random.default_rng(7)
    for heading, pitch, roll in zip(
        rng.uniform(0, 2 * math.pi, 50), rng.uniform(-1.4, 1.4, 50), rng.uniform(-math.pi, math.pi, 50)
    ):
        assert pose3_matrix(pose.enu_rpy(heading, pitch, roll)) == pytest.approx(
            enu_of(heading, pitch, roll), abs=1e-12
        )
        assert pose.ned_attitude(pose.enu_rpy(heading, pitch, roll)) == pytest.approx((heading, pitch, roll))


@pytest.mark.parametrize(
    "lat0, lon0, dlat, dlon, east, north",
    [
        # Lengths of a degree on WGS 84 (Wikipedia, "Latitude" and "Longitude", their tables): of latitude
        # at the equator 110 574 m, of longitude at the equator 111 320 m and at 60° 55 800 m. Over 0.001°
        # the tangent plane departs from them by well under a millimetre.
        (0.0, 0.0, 0.001, 0.0, 0.0, 110.574),
        (0.0, 10.0, 0.0, 0.001, 111.320, 0.0),
        (60.0, -3.0, 0.0, -0.001, -55.800, 0.0),
    ],
)
def test_latitude_and_longitude_become_east_and_north(lat0, lon0, dlat, dlon, east, north):
    assert pose.geodetic_to_enu(lat0 + dlat, lon0 + dlon, lat0, lon0) == pytest.approx((east, north), abs=1e-3)


def _quaternion_of(r):
    """A unit quaternion (w, x, y, z) of the rotation matrix r (its trace is > −1 here)."""
    w = math.sqrt(1 + r[0, 0] + r[1, 1] + r[2, 2]) / 2
    return w, (r[2, 1] - r[1, 2]) / (4 * w), (r[0, 2] - r[2, 0]) / (4 * w), (r[1, 0] - r[0, 1]) / (4 * w)


def test_the_vehicle_is_the_sonar_without_its_mount():
    rv, rm = rz(0.3) @ ry(-0.2) @ rx(0.1), rz(0.05) @ ry(math.radians(20))
    tv, tm = np.array([1.0, -2.0, 3.0]), np.array([0.8, 0.1, 0.2])
    # sonar = vehicle · mount (protocol/README.md)
    position, q = sonarsim.client.vehicle_from_sonar(tv + rv @ tm, _quaternion_of(rv @ rm), tm, _quaternion_of(rm))
    assert position == pytest.approx(tuple(tv), abs=1e-12)
    assert matrix(q) == pytest.approx(rv, abs=1e-12)
    assert pose.quaternion_rpy(q) == pytest.approx((0.1, -0.2, 0.3), abs=1e-12)


def decoded(pgn, data, source=50):
    message = NMEA2000Decoder().decode(can.Message(arbitration_id=can_id(pgn, source, 2), data=data))
    return {f.id: f.value for f in message.fields}


def test_the_pgns_move_only_what_they_carry():
    v = pose.VehiclePose(x=1.0, y=2.0, z=-3.0, heading=0.5, pitch=0.0, roll=0.0)
    # Attitude with yaw not available: pitch and roll change, the heading stays.
    assert v.update(127257, decoded(127257, attitude_frame(None, 0.1, -0.2)), None)
    assert (v.heading, v.pitch, v.roll) == pytest.approx((0.5, 0.1, -0.2))
    # A true heading replaces it.
    assert v.update(127250, decoded(127250, heading_frame(math.radians(200), 0)), None)
    assert v.heading == pytest.approx(math.radians(200), abs=1e-4)
    # A magnetic one has deviation and variation added: 100° + 2° − 5° = 97° true.
    v.update(127250, decoded(127250, heading_frame(math.radians(100), 1, math.radians(2), math.radians(-5))), None)
    assert math.degrees(v.heading) == pytest.approx(97, abs=0.01)
    # With no variation known, magnetic north is the simulated world's north.
    v.update(127250, decoded(127250, heading_frame(math.radians(100), 1)), None)
    assert math.degrees(v.heading) == pytest.approx(100, abs=0.01)
    # Reference "error" (2): not a heading.
    assert not v.update(127250, decoded(127250, heading_frame(math.radians(10), 2)), None)
    # Positions need an origin; z is never theirs.
    assert not v.update(129025, decoded(129025, position_frame(0.001, 0.0)), None)
    assert v.update(129025, decoded(129025, position_frame(0.001, 0.0)), (0.0, 0.0))
    assert (v.x, v.y, v.z) == pytest.approx((0.0, 110.574, -3.0), abs=0.02)
    # The same again is no change.
    assert not v.update(129025, decoded(129025, position_frame(0.001, 0.0)), (0.0, 0.0))


class FakeDaemon:
    """The DaemonLink's calls, kept: a vehicle at (1, 2, 3), level, facing east."""

    def __init__(self):
        self.poses = []

    def vehicle_pose(self):
        return (1.0, 2.0, 3.0), (0.0, 0.0, 0.0)

    def set_pose(self, position, rpy, stamp):
        self.poses.append((time.monotonic(), position, rpy))

    def close(self):
        pass


def test_poses_go_out_on_change_at_most_at_the_pose_rate_and_the_last_one_always():
    async def main():
        b = Bridge(Options(pose_rate=5.0))
        b.link = fake = FakeDaemon()
        loop = asyncio.create_task(b._pose_loop())
        await asyncio.sleep(0.2)
        assert fake.poses == []  # nothing has changed yet
        decoder = NMEA2000Decoder()
        start = time.monotonic()
        for i in range(1, 101):  # 100 headings over a second or so
            frame = can.Message(arbitration_id=can_id(127250, 50, 2), data=heading_frame(math.radians(i), 0))
            await b._on_message(decoder.decode(frame))
            await asyncio.sleep(0.01)
        changing = time.monotonic() - start
        await asyncio.sleep(0.5)
        # An identical frame is no change.
        await b._on_message(decoder.decode(frame))
        await asyncio.sleep(0.5)
        loop.cancel()
        return fake.poses, changing

    poses, changing = asyncio.run(main())
    times = [t for t, _, _ in poses]
    assert 2 <= len(poses) <= changing * 5 + 2  # at most 5 a second; a loaded machine may send fewer
    assert min(b - a for a, b in zip(times, times[1:])) >= 0.19
    assert poses[-1][1] == (1.0, 2.0, 3.0)
    assert math.degrees(poses[-1][2][2]) == pytest.approx(90 - 100, abs=0.01)


# ---------------------------------------------------------------- the depth source's sentences


def dpt(depth, offset, max_range):
    return str(pynmea2.DPT("SD", "DPT", (depth, offset, max_range)))


def dbt(metres):
    return str(pynmea2.DBT("SD", "DBT", ("", "f", metres, "M", "", "F")))


def test_dpt_is_read_and_dbt_only_from_a_talker_without_dpt():
    s = SentenceReader()
    assert s.feed(dbt("4.20") + "\r\n") == Reading(4.2)
    assert s.feed(dpt("3.75", "0.50", "100.0") + "\r\n") == Reading(3.75, 0.5, 100.0)
    assert s.feed(dbt("4.20")) is None  # DPT has been seen: DBT would say it twice
    assert s.feed(dpt("", "0.50", "")) == Reading(None, 0.5, None)  # no bottom: not available


def test_noise_and_bad_checksums_are_no_readings():
    s = SentenceReader()
    good = dpt("3.75", "0.50", "100.0")
    bad = good[:-2] + ("00" if good[-2:] != "00" else "01")
    for line in (bad, "garbage", "$SDDPT", "", "$" + "9" * 100, "\x00\xff$SDDPT,1,2,3", "$GPGGA,,,,,,0,,,,,,,,*66"):
        assert s.feed(line) is None, line


# ---------------------------------------------------------------- on the bus: the real parts


def start_bus(links):
    """sonarsim-slcan-bus with a port at each of `links`, once it is ready."""
    proc = subprocess.Popen(
        [PYTHON, "-m", "sonarsim_can.slcan_bus", *(a for link in links for a in ("--link", link))],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        wait_for_line(proc, "slcan bus ready", 10)
    except BaseException:
        proc.kill()
        proc.wait()
        raise
    return proc


def stop(proc):
    proc.terminate()
    try:
        proc.wait(10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


@pytest.fixture
def can_bus(tmp_path):
    """The virtual slcan bus with three ports: the bridge's, the test node's and a raw one."""
    links = [tmp_path / f"can{i}" for i in range(3)]
    proc = start_bus(links)
    yield links
    stop(proc)


class BusNode:
    """Another node on the bus: python-can's slcan interface and nmea2000's decoder. A thread keeps
    every frame it receives, with its decoding (None for a fast-packet frame before the last)."""

    def __init__(self, channel):
        self.bus = can.Bus(interface="slcan", channel=str(channel), bitrate=250000, sleep_after_open=0)
        self.decoder = NMEA2000Decoder()
        self.frames = []  # (time.monotonic(), can.Message, NMEA2000Message | None)
        self._lock = threading.Condition()
        self._running = True
        self._thread = threading.Thread(target=self._pump, daemon=True)
        self._thread.start()

    def _pump(self):
        while self._running:
            m = self.bus.recv(0.05)
            if m is None or not m.is_extended_id:
                continue
            with self._lock:
                self.frames.append((time.monotonic(), m, self.decoder.decode(m)))
                self._lock.notify_all()

    def expect(self, predicate, timeout=10.0, after=0):
        """The first decoded message from index `after` on that satisfies `predicate`, and its index."""
        deadline = time.monotonic() + timeout
        i = after
        with self._lock:
            while True:
                while i < len(self.frames):
                    message = self.frames[i][2]
                    if message is not None and predicate(message):
                        return message, i
                    i += 1
                if not self._lock.wait(deadline - time.monotonic()):
                    seen = [(m.PGN, m.source) for _, _, m in self.frames if m is not None]
                    pytest.fail(f"no such message within {timeout} s; seen (PGN, source): {seen[-40:]}")

    def messages(self, after=0):
        with self._lock:
            return [(t, m) for t, _, m in self.frames[after:] if m is not None]

    def send(self, pgn, data, source, priority=6, destination=255):
        self.bus.send(can.Message(arbitration_id=can_id(pgn, source, priority, destination), data=data))

    def claim(self, name, address):
        self.send(60928, name.to_bytes(8, "little"), address, priority=6)

    def request(self, pgn, source, destination=255):
        self.send(59904, pgn.to_bytes(3, "little"), source, priority=6, destination=destination)

    def send_fast(self, pgn, payload, source, priority=3, destination=255):
        """`payload` as one fast packet (NMEA 2000: frame 0 has the counter byte, the length and 6
        bytes, each later frame its counter byte and 7; the last is padded with 0xFF)."""
        sequence = 1
        chunks = [payload[:6]] + [payload[i : i + 7] for i in range(6, len(payload), 7)]
        for i, chunk in enumerate(chunks):
            head = bytes([sequence << 5 | i]) + (bytes([len(payload)]) if i == 0 else b"")
            data = (head + chunk).ljust(8, b"\xff")
            self.send(pgn, data, source, priority=priority, destination=destination)

    def request_group_function(self, pgn, source, destination, interval=0xFFFFFFFF):
        """PGN 126208 Request (function 0) for `pgn`: canboat's layout, function code, PGN (3 bytes),
        transmission interval (4, ms; all ones: no change), interval offset (2) and no parameters."""
        payload = bytes([0]) + pgn.to_bytes(3, "little") + interval.to_bytes(4, "little") + b"\xff\xff" + b"\x00"
        self.send_fast(126208, payload, source, destination=destination)

    def close(self):
        if self.bus is None:
            return
        self._running = False
        self._thread.join()
        self.bus.shutdown()
        self.bus = None


def fields(message):
    return {f.id: f.value for f in message.fields}


class DepthServer:
    """A stand-in NMEA 0183 depth source that can go away: DPT lines from pynmea2 at 20 Hz to whoever
    connects."""

    def __init__(self):
        self.sock = socket.create_server(("127.0.0.1", 0))
        self.url = f"tcp://127.0.0.1:{self.sock.getsockname()[1]}"
        self.line = (dpt("3.75", "0.50", "100.0") + "\r\n").encode()
        self.connections = 0
        self._conn = None
        self._running = True
        threading.Thread(target=self._serve, daemon=True).start()

    def _serve(self):
        while self._running:
            try:
                conn, _ = self.sock.accept()
            except OSError:
                return
            self.connections += 1
            self._conn = conn
            try:
                while self._running and self._conn is conn:
                    conn.sendall(self.line)
                    time.sleep(0.05)
            except OSError:
                pass
            conn.close()

    def drop(self):
        """Close the connection, as a source that goes away; the next one is accepted."""
        conn, self._conn = self._conn, None
        if conn is not None:
            conn.shutdown(socket.SHUT_RDWR)

    def close(self):
        self._running = False
        self.drop()
        self.sock.close()


@pytest.fixture
def depth_server():
    server = DepthServer()
    yield server
    server.close()


ALTITUDE = 5.0  # m: the vehicle over scenes/demo_fls's flat seabed (its README)
BIN = 30.0 / 200  # m: the depth sounder's range resolution (sonar::echoSounderBeam: 200 bins over 30 m)
SOUNDER_OFFSET = 0.5  # m, the head's DPT offset (transducer to waterline)


@pytest.fixture
def sounder(daemon, tmp_path):
    """The daemon with an nmea0183 head looking straight down from the demo's vehicle: level, facing
    east, ALTITUDE over the flat seabed. Returns (the native URL, the head's URL)."""
    return start_sounder(daemon, tmp_path)


def start_sounder(daemon, tmp_path, *options):
    cfg = tmp_path / "sounder.yaml"
    cfg.write_text(f"""
scene: {ROOT}/scenes/demo_fls/world.sdf
vehicle_pose: {{xyz: {list(DEMO_VEHICLE)}, rpy_deg: [0, 0, 0]}}
heads:
  - name: sounder
    type: nmea0183
    mount: {{xyz: [0, 0, 0], rpy_deg: [0, 90, 0]}}  # positive pitch is down in FLU
    listen: tcp://127.0.0.1:0
    offset: {SOUNDER_OFFSET}
    rate: 10
""")
    url = daemon("--config", cfg, *options)
    deadline = time.monotonic() + 10
    while (m := re.search(r"\(NMEA 0183 depth sounder\) on (tcp://127\.0\.0\.1:\d+)", daemon.output())) is None:
        assert time.monotonic() < deadline, daemon.output()
        time.sleep(0.05)
    return url, m.group(1)


@pytest.fixture
def bridge(tmp_path):
    """A factory: start sonarsim-can on a pty of the bus, wait for its claim; returns the process.
    Each must still be running at the end of the test (it keeps serving) and exit 0 on SIGTERM."""
    started = []

    def start(channel, daemon, depth_from, *args):
        log = tmp_path / f"bridge-{len(started)}.log"
        proc = subprocess.Popen(
            [
                PYTHON,
                "-m",
                "sonarsim_can",
                "--daemon",
                daemon,
                "--depth-from",
                depth_from,
                "--interface",
                "slcan",
                "--channel",
                str(channel),
                "--heartbeat",
                "1",
                "--state",
                str(tmp_path / "state.json"),
                *map(str, args),
            ],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        started.append((proc, log))
        try:
            wait_for_line(proc, "node at address", 30, copy_to=log)
        except (TimeoutError, EOFError):
            stop(proc)
            pytest.fail("the bridge claimed no address:\n" + log.read_text())
        return proc

    yield start
    alive = [proc.poll() is None for proc, _ in started]
    for proc, _ in started:
        stop(proc)
    for (proc, log), was_alive in zip(started, alive):
        assert was_alive and proc.returncode == 0, log.read_text()


@pytest.fixture
def bus_node(can_bus):
    n = BusNode(can_bus[1])
    yield n
    n.close()


BRIDGE_ADDRESS = 35


def test_the_bridge_claims_announces_and_sends_the_sounders_depth(can_bus, bus_node, bridge, sounder):
    bridge(can_bus[0], *sounder, "--address", BRIDGE_ADDRESS)
    # ISO 11783-5: a request for address claims from the null address (254), then the claim.
    request, i = bus_node.expect(lambda m: m.PGN == 59904 and m.source == 254)
    assert fields(request)["pgn"] == 60928 and request.destination == 255
    claim, i = bus_node.expect(lambda m: m.PGN == 60928, after=i)
    assert claim.source == BRIDGE_ADDRESS
    name = int.from_bytes(bus_node.frames[i][1].data, "little")
    f = name_fields(name)
    assert (f["manufacturer"], f["class"], f["function"], f["industry"], f["aac"]) == (2046, 60, 130, 4, 1)
    # Product information, a fast packet: its frames count up, the first gives the length.
    info, j = bus_node.expect(lambda m: m.PGN == 126996, after=i)
    assert info.source == BRIDGE_ADDRESS and fields(info)["modelId"] == "sonarsim-can"
    raw = [m for _, m, _ in bus_node.frames[i + 1 : j + 1] if split_id(m.arbitration_id)[1] == 126996]
    assert len(raw) == 20 and raw[0].data[1] == 134
    assert [m.data[0] & 0x1F for m in raw] == list(range(20))
    assert len({m.data[0] >> 5 for m in raw}) == 1
    # Water depth: the sounder's, the altitude to within a bin, its offset and its 30 m range; SIDs
    # count up by one.
    depths = []
    k = j
    while len(depths) < 5:
        m, k = bus_node.expect(lambda m: m.PGN == 128267, after=k + 1)
        depths.append(fields(m))
    raw = bus_node.frames[k][1]
    assert split_id(raw.arbitration_id) == (3, 128267, BRIDGE_ADDRESS, 255) and len(raw.data) == 8
    assert [d["depth"] for d in depths] == [pytest.approx(ALTITUDE, abs=BIN)] * 5
    assert [(d["offset"], d["range"]) for d in depths] == [(SOUNDER_OFFSET, 30)] * 5
    sids = [d["sid"] for d in depths]
    assert sids == list(range(sids[0], sids[0] + 5))
    # A heartbeat every second (--heartbeat 1), its sequence counting up.
    beats = []
    while len(beats) < 3:
        m, k = bus_node.expect(lambda m: m.PGN == 126993, after=k + 1, timeout=3)
        beats.append((bus_node.frames[k][0], fields(m)))
    assert [b["dataTransmitOffset"] for _, b in beats] == [1.0] * 3
    assert [b["sequenceCounter"] for _, b in beats] == list(
        range(beats[0][1]["sequenceCounter"], beats[0][1]["sequenceCounter"] + 3)
    )
    # Not faster than the interval (how much later they come is the machine's).
    assert all(t1 - t0 > 0.5 for (t0, _), (t1, _) in zip(beats, beats[1:])), beats


TEST_NAME = 0x8000_0000_0000_0000  # the test node's, on an address of its own
TEST_ADDRESS = 60


def wait_claimed(bus_node, after=0):
    claim, i = bus_node.expect(lambda m: m.PGN == 60928 and m.source != TEST_ADDRESS, after=after)
    return claim.source, int.from_bytes(bus_node.frames[i][1].data, "little"), i


def test_iso_requests_are_answered(can_bus, bus_node, bridge, sounder):
    bridge(can_bus[0], *sounder)
    address, _, _ = wait_claimed(bus_node)
    bus_node.claim(TEST_NAME, TEST_ADDRESS)
    n = len(bus_node.frames)
    # For the address claim, to everyone: the bridge claims again.
    bus_node.request(60928, TEST_ADDRESS)
    bus_node.expect(lambda m: m.PGN == 60928 and m.source == address, after=n)
    # For product information, to the bridge alone.
    n = len(bus_node.frames)
    bus_node.request(126996, TEST_ADDRESS, destination=address)
    info, _ = bus_node.expect(lambda m: m.PGN == 126996, after=n)
    assert info.source == address and fields(info)["modelId"] == "sonarsim-can"
    # For a PGN it does not send: a NAK (ISO acknowledgement 59392, control 1) to the requester.
    n = len(bus_node.frames)
    bus_node.request(130312, TEST_ADDRESS, destination=address)
    nak, _ = bus_node.expect(lambda m: m.PGN == 59392, after=n)
    assert (nak.source, nak.destination) == (address, TEST_ADDRESS)
    assert fields(nak)["pgn"] == 130312 and fields(nak)["control"] == "NAK"
    # A request to another node is not the bridge's to answer.
    n = len(bus_node.frames)
    bus_node.request(126996, TEST_ADDRESS, destination=address + 1)
    time.sleep(1.0)
    assert {m.PGN for _, m in bus_node.messages(n) if m.source == address} <= {128267, 126993}


def test_configuration_information_and_a_request_group_function_are_answered(can_bus, bus_node, bridge, sounder):
    bridge(can_bus[0], *sounder)
    address, _, _ = wait_claimed(bus_node)
    bus_node.claim(TEST_NAME, TEST_ADDRESS)
    bus_node.expect(lambda m: m.PGN == 128267 and m.source == address)  # a depth to answer with
    # PGN 126998, in the node's transmit list, is answered rather than NAKed.
    n = len(bus_node.frames)
    bus_node.request(126998, TEST_ADDRESS, destination=address)
    config, _ = bus_node.expect(lambda m: m.PGN in (126998, 59392) and m.source == address, after=n)
    assert config.PGN == 126998 and fields(config)["manufacturerInformation"] == node.MANUFACTURER_INFORMATION
    # A Request group function for Water Depth: the depth, and an Acknowledge with codes 0.
    n = len(bus_node.frames)
    bus_node.request_group_function(128267, TEST_ADDRESS, destination=address)
    ack, i = bus_node.expect(lambda m: m.PGN == 126208 and m.source == address, after=n)
    assert ack.destination == TEST_ADDRESS
    assert {k: v for k, v in fields(ack).items() if k != "parameter"} == {
        "functionCode": "Acknowledge",
        "pgn": 128267,
        "pgnErrorCode": "Acknowledge",
        "transmissionIntervalPriorityErrorCode": "Acknowledge",
        "numberOfParameters": 0,
    }
    # The depth goes out just before the acknowledgement (the 20 Hz stream may come in between).
    assert any(m.PGN == 128267 and m.source == address for _, m in bus_node.messages(n)[: i - n])
    # Another interval cannot be kept: interval code 1, the PGN still acknowledged.
    n = len(bus_node.frames)
    bus_node.request_group_function(128267, TEST_ADDRESS, destination=address, interval=500)
    ack, _ = bus_node.expect(lambda m: m.PGN == 126208 and m.source == address, after=n)
    assert fields(ack)["pgnErrorCode"] == "Acknowledge"
    assert fields(ack)["transmissionIntervalPriorityErrorCode"] == "Transmit Interval/Priority not supported"
    # A PGN it does not send: "PGN not supported".
    n = len(bus_node.frames)
    bus_node.request_group_function(130312, TEST_ADDRESS, destination=address)
    ack, _ = bus_node.expect(lambda m: m.PGN == 126208 and m.source == address, after=n)
    assert (fields(ack)["pgn"], fields(ack)["pgnErrorCode"]) == (130312, "PGN not supported")


# PGN 126208 Request for Water Depth, no interval change, no parameters (canboat's layout).
WATER_DEPTH_REQUEST = bytes([0]) + (128267).to_bytes(3, "little") + b"\xff\xff\xff\xff" + b"\xff\xff\x00"


def group_function(payload, destination):
    message = backend.decode(126208, payload, TEST_ADDRESS, destination, 3)
    message.source, message.destination = TEST_ADDRESS, destination
    return message


def test_a_request_before_any_depth_is_temporarily_not_available_and_a_broadcast_one_unacknowledged():
    (ack,) = node.depth_request_reply(group_function(WATER_DEPTH_REQUEST, 35), None, source=35)
    assert (ack.PGN, ack.source, ack.destination) == (126208, 35, TEST_ADDRESS)
    assert backend.encode(ack) == bytes([2]) + (128267).to_bytes(3, "little") + bytes([0x02, 0]) + b"\xf0"
    depth = node.water_depth(0, 3.75, 0.5, 100.0, source=35)
    assert node.depth_request_reply(group_function(WATER_DEPTH_REQUEST, 255), depth, 35) == [depth]
    assert node.depth_request_reply(group_function(WATER_DEPTH_REQUEST, 255), None, 35) == []
    # A command (function 1), or a request for another PGN, is left to nmea2000.
    command = bytes([1]) + (128267).to_bytes(3, "little") + b"\x08\x00"
    assert node.depth_request_reply(group_function(command, 35), depth, 35) is None
    other = bytes([0]) + (130312).to_bytes(3, "little") + WATER_DEPTH_REQUEST[4:]
    assert node.depth_request_reply(group_function(other, 35), depth, 35) is None


def test_a_higher_priority_name_takes_the_address_and_a_lower_one_does_not(can_bus, bus_node, bridge, sounder):
    bridge(can_bus[0], *sounder, "--address", BRIDGE_ADDRESS)
    address, name, i = wait_claimed(bus_node)
    assert address == BRIDGE_ADDRESS
    # ISO 11783-5: of two NAMEs claiming one address, the lower NAME wins; the loser, being
    # arbitrary-address capable, claims another address.
    n = len(bus_node.frames)
    bus_node.claim(name - 1, BRIDGE_ADDRESS)
    moved, i = bus_node.expect(lambda m: m.PGN == 60928 and m.source != BRIDGE_ADDRESS, after=n)
    assert int.from_bytes(bus_node.frames[i][1].data, "little") == name
    new = moved.source
    assert new not in (BRIDGE_ADDRESS, 254, 255)
    depth, _ = bus_node.expect(lambda m: m.PGN == 128267, after=i + 1)
    assert depth.source == new
    # A higher NAME claiming the bridge's new address loses: the bridge claims it again and stays.
    n = len(bus_node.frames)
    bus_node.claim(name + 1, new)
    again, i = bus_node.expect(lambda m: m.PGN == 60928 and m.source == new, after=n)
    assert int.from_bytes(bus_node.frames[i][1].data, "little") == name
    time.sleep(1.0)
    assert {m.source for _, m in bus_node.messages(i) if m.PGN in (128267, 126993)} == {new}


def ping_pose(url, token=None):
    """The daemon's sonar pose (position, rotation matrix) from one lockstep ping, and the mount."""
    with sonarsim.Client(url, token=token) as c:
        frame = c.ping()
        mount = c.config().mount
    return (
        np.array(frame.position),
        matrix(frame.orientation_wxyz),
        np.array([mount.position.x, mount.position.y, mount.position.z]),
        matrix((mount.orientation.w, mount.orientation.x, mount.orientation.y, mount.orientation.z)),
    )


def wait_for_pose(url, expected_t, expected_r, timeout=10.0, token=None):
    deadline = time.monotonic() + timeout
    while True:
        t, r, tm, rm = ping_pose(url, token)
        want_t, want_r = expected_t + expected_r @ tm, expected_r @ rm  # sonar = vehicle · mount
        if np.allclose(t, want_t, atol=0.02) and np.allclose(r, want_r, atol=1e-3):
            return
        if time.monotonic() > deadline:
            pytest.fail(f"sonar at {t}, {r.tolist()}; expected {want_t}, {want_r.tolist()}")
        time.sleep(0.2)


def test_attitude_heading_and_position_from_the_bus_move_the_vehicle(can_bus, bus_node, bridge, sounder):
    url = sounder[0]
    bridge(can_bus[0], *sounder, "--origin", "0,10")
    # Before anything comes from the bus the daemon's pose stands.
    wait_for_pose(url, np.array(DEMO_VEHICLE), np.eye(3))
    # Attitude without a yaw: bow 5° up, 10° starboard down; heading 30° true; 0.0001° N, 0.0002° E
    # of the origin on the equator: 11.0574 m north, 22.264 m east (test_latitude_and_...).
    heading, pitch, roll = math.radians(30), math.radians(5), math.radians(10)
    bus_node.send(127257, attitude_frame(None, pitch, roll), 50, 2)
    bus_node.send(127250, heading_frame(heading, 0), 50, 2)
    bus_node.send(129025, position_frame(0.0001, 10.0002), 50, 2)
    at = np.array([22.264, 11.0574, ALTITUDE])
    wait_for_pose(url, at, enu_of(round(heading / 1e-4) * 1e-4, pitch, roll))
    # A magnetic heading of 100° with 2° deviation and −5° variation: 97° true.
    bus_node.send(127250, heading_frame(math.radians(100), 1, math.radians(2), math.radians(-5)), 50, 2)
    wait_for_pose(url, at, enu_of(math.radians(97), pitch, roll))


def test_a_daemon_with_a_token_takes_the_poses_of_a_bridge_with_it(can_bus, bus_node, bridge, daemon, tmp_path):
    token = tmp_path / "token"
    token.write_text("s3cret\n")
    url, head = start_sounder(daemon, tmp_path, "--token-file", token)
    bridge(can_bus[0], url, head, "--token-file", token)
    # Setting the pose is control: without the token the daemon would refuse it, unseen.
    heading = math.radians(30)
    bus_node.send(127250, heading_frame(heading, 0), 50, 2)
    wait_for_pose(url, np.array(DEMO_VEHICLE), enu_of(round(heading / 1e-4) * 1e-4, 0, 0), token="s3cret")


def test_the_sounder_follows_the_vehicle_the_bridge_sets(can_bus, bus_node, bridge, sounder):
    # --z puts the vehicle 3 m higher: the sounder, in the daemon, reads the new altitude, and the
    # bridge puts it on the bus. The bus's heading turns the vehicle, which a sounder looking
    # straight down does not see.
    bridge(can_bus[0], *sounder, "--z", ALTITUDE + 3)
    bus_node.expect(lambda m: m.PGN == 128267 and abs(fields(m)["depth"] - ALTITUDE - 3) <= BIN)
    bus_node.send(127250, heading_frame(math.radians(10), 0), 50, 2)
    wait_for_pose(sounder[0], np.array([0.0, 0.0, ALTITUDE + 3]), enu_of(math.radians(10), 0.0, 0.0))
    n = len(bus_node.frames)
    for _ in range(3):
        depth, n = bus_node.expect(lambda m: m.PGN == 128267, after=n + 1)
        assert fields(depth)["depth"] == pytest.approx(ALTITUDE + 3, abs=BIN)


def test_no_bottom_in_range_is_a_depth_not_available(can_bus, bus_node, bridge, sounder):
    # 40 m up, beyond the sounder's 30 m: its DPT has an empty depth, and 128267 says not available.
    bridge(can_bus[0], *sounder, "--z", 40)
    n = 0
    for _ in range(10):  # past the sentences of the pings before the pose arrived
        depth, n = bus_node.expect(lambda m: m.PGN == 128267, after=n + 1)
    assert bytes(bus_node.frames[n][1].data)[1:5] == b"\xff" * 4
    assert (fields(depth)["depth"], fields(depth)["offset"], fields(depth)["range"]) == (None, SOUNDER_OFFSET, 30)


def slcan_line(pgn, data, source, priority=6, destination=255):
    """A Lawicel frame line: T, the 29-bit id in 8 hex digits, the DLC, the data (CANUSB manual)."""
    return f"T{can_id(pgn, source, priority, destination):08X}{len(data)}{data.hex().upper()}\r".encode()


def test_bad_input_on_the_bus_is_ignored_and_the_bridge_keeps_serving(can_bus, bus_node, bridge, sounder):
    url = sounder[0]
    bridge(can_bus[0], *sounder)
    address, _, _ = wait_claimed(bus_node)
    # A third host speaking Lawicel itself, to put on the bus what python-can never would.
    raw = serial.Serial(str(can_bus[2]), timeout=0.2)
    raw.write(b"C\rS5\rO\r")
    turn = attitude_frame(0.0, math.radians(20), 0.0)  # heading north, bow 20° up
    for line in [
        b"garbage\r",
        b"T0DF50B2\r",
        b"T0DF50B238007701\r",
        b"\xff\xfe\r",  # refused by the bus (BELL)
        slcan_line(127257, turn[:3], 50, 2),  # truncated: 3 of its 8 bytes
        slcan_line(127257, b"", 50, 2),
        slcan_line(0x1FF00 | 0x42, bytes(8), 50),  # a PGN canboat does not know
        b"t12380102030405060708\r",
        b"R0DF50B238\r",  # an 11-bit frame, a remote frame
    ]:
        raw.write(line)
    # Fast packets from another node: out of order and a frame short, one that never goes on, one
    # longer than a fast packet can be (223 bytes), and a frame of a sequence that never began.
    fragments = [bytes([0x40 | i]) + bytes(range(7 * i, 7 * i + 7)) for i in range(20)]
    fragments[0] = bytes([0x40, 134]) + bytes(6)
    for i in [3, 1, 0, 2] + list(range(5, 20)):
        raw.write(slcan_line(126996, fragments[i], 51))
    for frame in (bytes([0x60, 134]) + bytes(6), bytes([0x20, 255]) + bytes(6), bytes([0xA7]) + bytes(7)):
        raw.write(slcan_line(126996, frame, 51))
    time.sleep(1.0)
    # The adapter's answers: BELL to C on a closed channel, CR to S5 and O, BELL to each bad line.
    assert raw.read(4096).startswith(b"\a\r\r" + b"\a" * 4 + b"Z\r")
    # Nothing of it moved the vehicle, and the bridge goes on: depth, heartbeats, answers.
    wait_for_pose(url, np.array(DEMO_VEHICLE), np.eye(3))
    n = len(bus_node.frames)
    bus_node.expect(lambda m: m.PGN == 128267 and m.source == address, after=n)
    bus_node.expect(lambda m: m.PGN == 126993 and m.source == address, after=n, timeout=3)
    bus_node.request(126996, TEST_ADDRESS, destination=address)
    bus_node.expect(lambda m: m.PGN == 126996 and m.source == address, after=n)
    # The whole attitude frame does move it.
    raw.write(slcan_line(127257, turn, 50, 2))
    wait_for_pose(url, np.array(DEMO_VEHICLE), enu_of(0.0, math.radians(20), 0.0))
    raw.close()


def test_the_bridge_outlives_its_peers(can_bus, bus_node, bridge, daemon, depth_server):
    url = daemon()
    bridge(can_bus[0], url, depth_server.url)
    address, _, _ = wait_claimed(bus_node)
    # The depth source goes away and comes back: water depth resumes.
    depth_server.drop()
    deadline = time.monotonic() + 10
    while depth_server.connections < 2 and time.monotonic() < deadline:
        time.sleep(0.05)
    assert depth_server.connections == 2
    n = len(bus_node.frames)
    depth, _ = bus_node.expect(lambda m: m.PGN == 128267 and m.source == address, after=n)
    assert (fields(depth)["depth"], fields(depth)["offset"], fields(depth)["range"]) == (3.75, 0.5, 100)
    # The other node leaves the bus and another comes: it is answered.
    bus_node.close()
    newcomer = BusNode(can_bus[1])
    try:
        newcomer.request(60928, 254)
        newcomer.expect(lambda m: m.PGN == 60928 and m.source == address)
        # The daemon goes away: the bus still gets water depth and heartbeats, and poses are kept
        # for a daemon that is not there.
        daemon.stop_all()
        newcomer.send(127257, attitude_frame(1.0, 0.1, 0.1), 50, 2)
        n = len(newcomer.frames)
        newcomer.expect(lambda m: m.PGN == 128267 and m.source == address, after=n)
        newcomer.expect(lambda m: m.PGN == 126993 and m.source == address, after=n, timeout=3)
    finally:
        newcomer.close()


def test_noise_from_the_adapter_itself_is_dropped(tmp_path, bridge, sounder):
    """Line noise that reaches python-can's slcan (from an adapter, not the virtual bus, which
    filters it) makes its recv() raise; the bridge drops the line and keeps its port."""
    url = sounder[0]
    master, slave = os.openpty()
    tty.setraw(master)
    adapter = tmp_path / "adapter"
    os.symlink(os.ttyname(slave), adapter)
    bridge(adapter, *sounder, "--address", 70)
    os.set_blocking(master, False)
    for line in (b"Tzzzzzzzz8\r", b"T0DF5\r", b"T0DF50B23X\r", b"t12\r", slcan_line(127257, b"\x00\x01", 50, 2)):
        os.write(master, line)
    os.write(master, slcan_line(127257, attitude_frame(0.0, 0.0, math.radians(15)), 50, 2))
    wait_for_pose(url, np.array(DEMO_VEHICLE), enu_of(0.0, 0.0, math.radians(15)))
    # It still sends water depth from its address.
    want = f"T{can_id(128267, 70, 3):08X}8".encode()
    deadline, got = time.monotonic() + 5, b""
    while want not in got and time.monotonic() < deadline:
        try:
            got += os.read(master, 4096)
        except BlockingIOError:
            time.sleep(0.05)
    assert want in got
    os.close(slave)
    os.close(master)


def test_the_bridge_reopens_its_port_when_the_adapter_comes_back(tmp_path, bridge, sounder):
    links = [tmp_path / "can0", tmp_path / "can1"]
    bus = start_bus(links)
    try:
        bridge(links[0], *sounder)
        # Unplugged: its pty goes, and the bridge's reads fail. Plugged in again at the same path.
        stop(bus)
        time.sleep(1.0)
        bus = start_bus(links)
        node = BusNode(links[1])
        try:
            claim, i = node.expect(lambda m: m.PGN == 60928, timeout=30)
            node.expect(lambda m: m.PGN == 128267 and m.source == claim.source, after=i)
        finally:
            node.close()
    finally:
        stop(bus)


@pytest.mark.parametrize(
    "args, complaint",
    [
        (["--address", "254"], "--address: '254': an address must be within [0, 253]"),  # 254: the null address
        (["--origin", "91,0"], "--origin: '91,0': latitude within ±90°"),
        (["--origin", "43.3"], "--origin: '43.3': expected LAT,LON in degrees"),
        (["--depth-from", "udp://127.0.0.1:10110"], "--depth-from: 'udp://127.0.0.1:10110': expected tcp://HOST:PORT"),
        (["--daemon", "http://x"], "--daemon: 'http://x': expected tcp://HOST:PORT or serial://"),
        (["--heartbeat", "70"], "--heartbeat: '70': the interval must be within [0.1, 65.532]"),
        (["--pose-rate", "nan"], "--pose-rate: 'nan': the rate must be within"),
        (["--token-file", "/nonexistent/token"], "--token-file /nonexistent/token: No such file or directory"),
    ],
)
def test_bad_arguments_exit_2_naming_the_option(args, complaint):
    r = subprocess.run([PYTHON, "-m", "sonarsim_can", *args], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and complaint in r.stderr, r.stderr
