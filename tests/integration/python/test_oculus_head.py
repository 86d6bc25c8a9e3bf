"""An emulated Oculus M750d / M1200d served by the real daemon: its UDP status, SimpleFire v1/v2 in
and SimplePingResult v1/v2 out over TCP, decoded by this test's own reading of the layouts
(docs/wire-formats.md §2) and cross-checked with PyPI oculus-python 0.0.2a1 (bps_oculus).

oculus-python's limits, as installed: `core.unpack_data_entry` reads v2 results only (its v1 path
raises TypeError: OculusSimpleFireMessage lacks `pack`), reads every image as 8-bit, and, with no
gains sent, uses `np.NAN`, which numpy 2 removed (restored below). So 8-bit v2 frames go through
`unpack_data_entry`; v1 and 16-bit frames are checked against its struct definitions (`FORMAT`)
and `process_raw`.

The scene is scenes/demo_fls: a manifold 22 m ahead of the vehicle's origin, turned 0.35 rad,
with rocks about (world.sdf). The vehicle is 5 m above the seabed, the head on the demo mount.
"""

import math
import re
import socket
import struct
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from oculus_wire import BEAMS512, BITS16, GAIN, METRES, SIMPLE, decode, fire
from sdf_surfaces import model_surfaces, rotation

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / ".venv" / "oracles" / "oculus"))
if not hasattr(np, "NAN"):
    np.NAN = np.nan  # bps_oculus 0.0.2a1 still uses the alias numpy 2 removed
from bps_oculus import core as bps_core  # noqa: E402
from bps_oculus import oculus as bps  # noqa: E402

WORLD = ROOT / "scenes" / "demo_fls" / "world.sdf"
VEHICLE = (0.0, 0.0, 5.0)
MOUNT_XYZ = (0.8, 0.0, 0.2)
MOUNT_PITCH_DEG = 20.0  # positive pitch = nose down in FLU

PING_HZ = {0: 10.0, 1: 15.0, 2: 40.0, 3: 5.0, 4: 2.0}  # Oculus.h PingRateType; 5 is standby
MAX_RANGE = {("m750d", 1): 120.0, ("m750d", 2): 40.0, ("m1200d", 1): 40.0, ("m1200d", 2): 10.0}


class OculusClient:
    """A TCP client of the head: sends fires, reads whole messages (syncing on 53 4F)."""

    def __init__(self, port, timeout=20.0):
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=timeout)
        self.buffer = b""

    def send(self, data):
        self.sock.sendall(data)

    def _fill(self, n):
        while len(self.buffer) < n:
            chunk = self.sock.recv(1 << 20)
            if not chunk:
                raise EOFError("the head closed the connection")
            self.buffer += chunk

    def message(self):
        self._fill(16)
        assert self.buffer[:2] == b"\x53\x4f", self.buffer[:16]
        size = 16 + struct.unpack_from("<I", self.buffer, 10)[0]
        self._fill(size)
        m, self.buffer = self.buffer[:size], self.buffer[size:]
        return m

    def close(self, abort=False):
        if abort:  # a reset, as when a client dies mid-stream
            self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))
        self.sock.close()


def start_head(daemon, tmp_path, model="m750d", status_port=None, timing="fast"):
    """A daemon serving one Oculus on the demo scene; returns its TCP port."""
    status = f"\n    status: udp://127.0.0.1:{status_port}" if status_port else ""
    cfg = tmp_path / "oculus.yaml"
    cfg.write_text(f"""
scene: {WORLD}
vehicle_pose: {{xyz: [{VEHICLE[0]}, {VEHICLE[1]}, {VEHICLE[2]}], rpy_deg: [0, 0, 0]}}
heads:
  - name: oculus
    type: oculus
    model: {model}
    mount: {{xyz: [{MOUNT_XYZ[0]}, {MOUNT_XYZ[1]}, {MOUNT_XYZ[2]}], rpy_deg: [0, {MOUNT_PITCH_DEG}, 0]}}
    listen: tcp://127.0.0.1:0{status}
    timing: {timing}
""")
    daemon("--config", cfg)
    label = "M750d" if model == "m750d" else "M1200d"
    pattern = rf"head 'oculus' \(Oculus {label}\) on tcp://127\.0\.0\.1:(\d+)"
    deadline = time.monotonic() + 10
    while not re.search(pattern, daemon.output()) and time.monotonic() < deadline:
        time.sleep(0.05)
    found = re.search(pattern, daemon.output())
    assert found, daemon.output()
    return int(found.group(1))


@pytest.fixture
def head(daemon, tmp_path):
    return start_head(daemon, tmp_path)


# --- Status ----------------------------------------------------------------------------------


@pytest.mark.parametrize("model, part", [("m750d", 1032), ("m1200d", 1042)])
def test_status_datagrams_announce_the_sonar(daemon, tmp_path, model, part):
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as udp:
        udp.bind(("127.0.0.1", 0))
        udp.settimeout(5)
        start_head(daemon, tmp_path, model, status_port=udp.getsockname()[1])
        first, _ = udp.recvfrom(4096)
        second, _ = udp.recvfrom(4096)
    for d in (first, second):
        assert len(d) == 142  # liboculus takes no other size
        (oculus_id,) = struct.unpack_from("<H", d, 0)
        device_type, part_number, status = struct.unpack_from("<HHI", d, 20)
        assert (oculus_id, device_type, part_number) == (0x4F53, 1, part)
        assert status & 0x07 == 3  # MainRun
        assert status & ((1 << 14) | (1 << 15) | (1 << 16)) == 0  # no temperature or transmit alarm
        assert d[52:56] == socket.inet_aton("127.0.0.1")  # ipAddr, where the client is to connect
        assert d[60:64] == bytes(4)  # connectedIpAddr: no one is connected yet


def test_the_status_names_the_connected_client_and_forgets_it_once_it_goes(daemon, tmp_path):
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as udp:
        udp.bind(("127.0.0.1", 0))
        udp.settimeout(5)
        port = start_head(daemon, tmp_path, status_port=udp.getsockname()[1])
        client = OculusClient(port)
        # A datagram sent before the connection was accepted may still be in the queue.
        statuses = [udp.recvfrom(4096)[0][60:64] for _ in range(3)]
        assert statuses[-1] == socket.inet_aton("127.0.0.1"), statuses
        client.close()
        deadline = time.monotonic() + 10
        while udp.recvfrom(4096)[0][60:64] != bytes(4):
            assert time.monotonic() < deadline, "the client's address stayed in the status"


# --- Fires and answers -----------------------------------------------------------------------


def check_answer(r, version, mode, flags, rng, beams, ping_id):
    assert r["version"] == (2 if version == 2 else 1)
    assert (r["mode"], r["flags"], r["ping_id"]) == (mode, flags, ping_id)
    assert r["n_beams"] == beams
    assert r["data_size"] == (1 if flags & BITS16 else 0)
    assert r["image"].dtype == (np.uint16 if flags & BITS16 else np.uint8)
    assert r["image"].shape == (r["n_ranges"], beams)
    assert r["n_ranges"] * r["range_resolution"] == pytest.approx(rng)
    assert (r["gains"] is not None) == bool(flags & GAIN)
    # Bearings in 0.01°, port (−) to starboard (+), beam centres across the 130° of the LF fan.
    spacing = 130.0 / beams
    expected = np.round((-65.0 + (np.arange(beams) + 0.5) * spacing) * 100).astype(int)
    assert np.array_equal(r["bearings"], expected)


def cross_check_with_oculus_python(m, r):
    """What bps_oculus reads from the same bytes."""
    if r["version"] == 1:
        fields = struct.unpack(bps.OculusSimplePingResult.FORMAT, m[: bps.OculusSimplePingResult.size()])
        fire_fields = fields[7:16]
        (
            ping_id,
            status,
            frequency,
            temperature,
            pressure,
            sound_speed,
            start,
            data_size,
            resolution,
            n_ranges,
            n_beams,
            image_offset,
            image_size,
            message_size,
        ) = fields[16:]
        assert fire_fields == (
            r["mode"],
            r["rate"],
            r["network_speed"],
            r["gamma"],
            r["flags"],
            r["range"],
            r["gain"],
            r["sound_speed"],
            r["salinity"],
        )
        assert (ping_id, frequency, sound_speed, start, data_size, resolution, n_ranges, n_beams) == (
            r["ping_id"],
            r["frequency"],
            r["sound_speed_used"],
            r["ping_start_time"],
            r["data_size"],
            r["range_resolution"],
            r["n_ranges"],
            r["n_beams"],
        )
        assert (image_offset, image_size, message_size) == (r["image_offset"], r["image_size"], len(m))
        return
    result = bps_core.process_raw(m)
    assert isinstance(result, bps.OculusSimplePingResult2)
    assert (result.fireMessage.masterMode, result.fireMessage.flags, result.fireMessage.rangePercent) == (
        r["mode"],
        r["flags"],
        r["range"],
    )
    assert (
        result.pingId,
        result.nRanges,
        result.nBeams,
        result.rangeResolution,
        result.speedOfSoundUsed,
        result.pingStartTime,
    ) == (r["ping_id"], r["n_ranges"], r["n_beams"], r["range_resolution"], r["sound_speed_used"], r["ping_start_time"])
    assert result.imageOffset + result.imageSize == len(m)
    if r["data_size"] != 0:
        return  # bps_oculus reads every image as 8-bit
    _, polar, _ = bps_core.unpack_data_entry(m)
    assert np.array_equal(polar.polar_image, r["image"])
    assert np.allclose(np.degrees(polar.bearing_table) * 100, r["bearings"], atol=1e-6)
    # Its range of row k is (k + 1) · rangeResolution: row 0 nearest.
    assert polar.ranging_table[0] == pytest.approx(r["range_resolution"])
    assert polar.ranging_table[-1] == pytest.approx(r["n_ranges"] * r["range_resolution"])
    if r["gains"] is not None:
        # bps_oculus reads the row gain as uint32; liboculus (and this head) as float32.
        assert np.array_equal(polar.gain_table.astype("<u4").view("<f4"), r["gains"])


@pytest.mark.parametrize(
    "version, flags, rng",
    [
        (1, METRES | SIMPLE, 20.0),  # v1, 8-bit, 256 beams, no gains
        (1, METRES | SIMPLE | BITS16 | GAIN | BEAMS512, 30.0),
        (2, METRES | SIMPLE | GAIN | BEAMS512, 25.0),  # v2, 8-bit: through unpack_data_entry
        (2, METRES | SIMPLE, 12.0),
        (2, SIMPLE | BITS16 | BEAMS512, 25.0),  # range 25 % of LF's 120 m
    ],
)
def test_fires_are_answered_as_asked_and_decode_alike_in_oculus_python(head, version, flags, rng):
    client = OculusClient(head)
    client.send(fire(version, mode=1, rate=2, flags=flags, rng=rng))
    metres = rng if flags & METRES else rng / 100 * MAX_RANGE[("m750d", 1)]
    beams = 512 if flags & BEAMS512 else 256
    for ping_id in range(3):
        m = client.message()
        r = decode(m)
        check_answer(r, version, 1, flags, metres, beams, ping_id)
        assert r["range"] == pytest.approx(rng)
        assert r["frequency"] == 750e3  # the M750d's LF
        assert r["sound_speed_used"] == 1500.0
        cross_check_with_oculus_python(m, r)
        if r["gains"] is not None:
            # G_r: the receiver's gain per row (20 log r TVG and the user gain, 0 dB at 50 %):
            # it grows with range, and at 10 m is 20 dB plus a little absorption.
            assert np.all(np.diff(r["gains"]) > 0)
            k = int(10.0 / r["range_resolution"])
            assert 20.0 < 10 * math.log10(r["gains"][k]) < 26.0
    client.close()


def test_the_mode_picks_the_fan_and_percent_is_of_its_longest_range(daemon, tmp_path):
    client = OculusClient(start_head(daemon, tmp_path, "m1200d"))
    client.send(fire(2, mode=2, flags=SIMPLE, rng=50.0))  # HF: 50 % of 10 m
    r = decode(client.message())
    assert r["frequency"] == 2.1e6
    assert r["n_ranges"] * r["range_resolution"] == pytest.approx(5.0)
    # HF's fan: the preset's 60° (as remembered, presets.cpp) in 256 beams, not LF's 130°.
    assert r["bearings"][0] == round((-30.0 + 60.0 / 512) * 100)
    client.close()


def test_gain_and_sound_speed_come_from_the_fire(head):
    client = OculusClient(head)
    client.send(fire(2, rng=25.0, gain=20.0, sound_speed=1450.0))
    low = decode(client.message())
    client.send(fire(2, rng=25.0, gain=80.0, sound_speed=1450.0))
    while (high := decode(client.message()))["gain"] != 80.0:
        pass
    assert low["sound_speed_used"] == high["sound_speed_used"] == 1450.0
    # 0.4 dB a percent: 60 % is 24 dB, 24 / 80 of the 8-bit window's 255 codes = 76.5.
    both = (low["image"] > 0) & (low["image"] < 255) & (high["image"] > 0) & (high["image"] < 255)
    assert both.sum() > 10000
    shift = high["image"][both].astype(int) - low["image"][both].astype(int)
    assert shift.min() >= 76 and shift.max() <= 77
    client.send(fire(2, rng=25.0, sound_speed=0.0, salinity=35.0))
    while (computed := decode(client.message()))["sound_speed"] != 0.0:
        pass
    # 0: Mackenzie (1981) at 35 ppt and the head water's 10 °C, 10 m, worked by hand.
    assert computed["sound_speed_used"] == pytest.approx(1489.9664167, abs=1e-6)
    client.close()


def test_ping_rate_and_start_times_follow_the_fire(head):
    client = OculusClient(head)
    client.send(fire(2, rate=4, rng=2.0))  # lowest: 2 Hz
    starts, arrivals = [], []
    for _ in range(5):
        r = decode(client.message())
        starts.append(r["ping_start_time"])
        arrivals.append(time.monotonic())
    assert starts == pytest.approx([0.0, 0.5, 1.0, 1.5, 2.0])
    # The daemon starts no two pings closer than the rate allows; an answer comes a render after
    # its start, so three intervals apart arrive at least two apart (a bound, not a timing; the
    # first ping, which builds the renderer, is left out).
    assert arrivals[4] - arrivals[1] >= 2 * 0.5
    client.send(fire(2, rate=2, rng=2.0))  # highest: 40 Hz
    while (r := decode(client.message()))["rate"] != 2:
        pass
    starts = [r["ping_start_time"]] + [decode(client.message())["ping_start_time"] for _ in range(7)]
    assert np.allclose(np.diff(starts), 1 / 40)
    client.send(fire(2, rate=5, rng=2.0))  # standby: the stream stops
    client.sock.settimeout(1.5)
    late = 0
    with pytest.raises(socket.timeout):
        while late < 10:  # what was in flight when standby came
            client.message()
            late += 1
    client.close()


# --- The fan shows the scene -----------------------------------------------------------------


def sonar_polar(points):
    """(slant range m, azimuth deg + starboard) of world points, seen from the mounted head."""
    position = np.array(VEHICLE) + np.array(MOUNT_XYZ)  # the vehicle is level and faces +x
    axes = rotation(0.0, math.radians(MOUNT_PITCH_DEG), 0.0)  # columns: forward, left, up
    d = (points - position) @ axes
    return np.linalg.norm(d, axis=1), np.degrees(np.arctan2(-d[:, 1], d[:, 0]))


def on_model(cells, points, mirror=False, range_tol=0.3, bearing_tol=1.5):
    """For each (range, bearing) cell, whether some point of the model is that close to it."""
    r, b = sonar_polar(points)
    b = -b if mirror else b
    return np.array([np.any((np.abs(r - cr) <= range_tol) & (np.abs(b - cb) <= bearing_tol)) for cr, cb in cells])


def test_the_fan_shows_the_manifold_where_it_is(head):
    client = OculusClient(head)
    client.send(fire(2, flags=METRES | SIMPLE | GAIN | BEAMS512, rng=30.0))
    m = client.message()
    client.close()
    r = decode(m)
    _, polar, _ = bps_core.unpack_data_entry(m)  # the oracle's image, rows and bearings
    image = polar.polar_image.astype(int)
    assert np.array_equal(image, r["image"])
    strongest = np.argsort(image.ravel(), kind="stable")[-500:]
    rows, beams = np.unravel_index(strongest, image.shape)
    cells = list(zip((rows + 0.5) * r["range_resolution"], np.degrees(polar.bearing_table)[beams]))
    models = model_surfaces(WORLD)
    manifold = on_model(cells, models["manifold"])
    rocks = on_model(cells, models["rocks"])
    # Every strong echo is on something the world has there, most of them on the manifold; with
    # port and starboard swapped the manifold (turned 0.35 rad, so not symmetric) does not fit.
    assert np.mean(manifold | rocks) >= 0.98
    assert manifold.sum() >= 250
    assert on_model(cells, models["manifold"], mirror=True).sum() < manifold.sum() / 2
    # And the manifold stands out of the seabed around it: the strongest echo at its range and
    # bearings is well above the median of the fan there.
    rng, brg = sonar_polar(models["manifold"])
    inside = (np.abs(np.degrees(polar.bearing_table))[None, :] < 10) & (
        np.abs((np.arange(r["n_ranges"])[:, None] + 0.5) * r["range_resolution"] - np.median(rng)) < 3
    )
    assert image[inside].max() - np.median(image[inside]) > 40


# --- Bad input -------------------------------------------------------------------------------


def first_range(client):
    r = decode(client.message())
    return r["n_ranges"] * r["range_resolution"]


@pytest.mark.parametrize(
    "junk",
    [
        b"\x00\xffgarbage\x53\x00\x4f\x53",  # junk and false syncs
        fire(rng=7.0)[:30],  # a truncated fire
        struct.pack("<5HIH", 0x4F53, 0, 0, 0x15, 0, 0x7FFFFFF0, 0),  # an oversized payloadSize
        fire(rng=7.0, msg_id=0x55)[:16] + b"\x00" * 37,  # a wrong msgId
        fire(rng=float("nan")),  # an absurd range
    ],
)
def test_bad_input_is_skipped_and_the_head_keeps_serving(head, junk):
    client = OculusClient(head)
    client.send(junk + fire(rng=4.0))
    assert first_range(client) == pytest.approx(4.0)
    # Bad input while pinging changes nothing.
    client.send(junk)
    for _ in range(2):
        assert first_range(client) == pytest.approx(4.0)
    client.close()


def test_a_client_leaving_mid_stream_does_not_stop_the_others(head):
    leaving, staying = OculusClient(head), OculusClient(head)
    leaving.send(fire(rng=6.0, rate=2))
    staying.send(fire(2, rng=3.0, rate=2))
    assert first_range(leaving) == pytest.approx(6.0)
    assert first_range(staying) == pytest.approx(3.0)
    leaving.close(abort=True)  # a reset while its pings are still coming
    ids = [decode(staying.message())["ping_id"] for _ in range(5)]
    assert ids == list(range(ids[0], ids[0] + 5))
    late = OculusClient(head)
    late.send(fire(rng=5.0))
    assert first_range(late) == pytest.approx(5.0)
    late.close()
    staying.close()
