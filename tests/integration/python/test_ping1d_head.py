"""An emulated Ping1D (the Ping Sonar) looking straight down at a flat seabed, driven by the real
clients, unchanged: bluerobotics-ping 0.1.5 for the full Ping1D API (in a subprocess, its oracle
folder first on sys.path), and the venv's 0.2.5 for what its message-id collision leaves working
(docs/wire-formats.md §1.8); the calls the collision breaks are shown to fail in the client.

The seabed is the plane z = 0; the head is ALTITUDE above it, pitched 90° down (positive pitch is
nose down in FLU). The echo of a flat bottom seen through a 30° cone begins at the altitude (the
nadir) and is strongest there, at normal incidence.
"""

import json
import math
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest
from brping import Ping1D, definitions

ROOT = os.fspath(Path(__file__).resolve().parents[3])
ORACLE_015 = os.path.join(ROOT, ".venv", "oracles", "brping-0.1.5")
ALTITUDE = 2.87  # m; off the bin edges of the ranges used below
SEABED = (
    '<model name="seabed"><static>true</static><link name="l"><visual name="v"><geometry><plane>'
    "<normal>0 0 1</normal><size>200 200</size></plane></geometry>"
    "<sonarsim:reflectivity>0.3</sonarsim:reflectivity></visual></link></model>"
)
BOOT_BIN = 5000 / 200  # mm: auto mode's first range, 0-5 m, over a profile's 200 points


def start_head(daemon, tmp_path, world, timing="fast"):
    """A daemon with one Ping1D on a pty and on UDP; returns (the pty link, (host, UDP port))."""
    link = tmp_path / "ping1d"
    cfg = tmp_path / "heads.yaml"
    cfg.write_text(f"""
scene: {world(SEABED)}
vehicle_pose: {{xyz: [0, 0, {ALTITUDE}]}}
heads:
  - name: altimeter
    type: ping1d
    mount: {{xyz: [0, 0, 0], rpy_deg: [0, 90, 0]}}
    listen: [pty://{link}, udp://127.0.0.1:0]
    timing: {timing}
""")
    daemon("--config", cfg)
    deadline = time.monotonic() + 10
    while "(Ping1D) on udp://" not in daemon.output() and time.monotonic() < deadline:
        time.sleep(0.05)
    port = re.search(r"head 'altimeter' \(Ping1D\) on udp://127\.0\.0\.1:(\d+)", daemon.output()).group(1)
    return str(link), ("127.0.0.1", int(port))


@pytest.fixture
def altimeter(daemon, tmp_path, world):
    return start_head(daemon, tmp_path, world)


def connect(transport, altimeter):
    link, udp = altimeter
    p = Ping1D()
    if transport == "pty":
        p.connect_serial(link, 115200)
    else:
        p.connect_udp(*udp)
    return p


def frame(message_id, payload=b""):
    """A Ping protocol frame built by hand (docs/wire-formats.md §1.1)."""
    header = b"BR" + len(payload).to_bytes(2, "little") + message_id.to_bytes(2, "little") + b"\0\0"
    body = header + payload
    return body + (sum(body) & 0xFFFF).to_bytes(2, "little")


def assert_profile_shows_the_bottom(profile):
    """The profile is water (0) until the altitude; its peak is the bottom at normal incidence, in the
    bins from the altitude to where the cone's 15° edge meets the seabed (A / cos 15°, 2.97 m)."""
    data = list(profile["profile_data"])
    assert len(data) == 200
    start, step = profile["scan_start"], profile["scan_length"] / 200
    peak = max(range(200), key=lambda i: data[i])
    near, far = start + peak * step, start + (peak + 1) * step  # mm, the peak bin's edges
    assert ALTITUDE * 1000 - step <= near and far <= ALTITUDE * 1000 / math.cos(math.radians(15)) + step, (
        peak,
        data[peak - 3 : peak + 3],
    )
    assert not any(data[i] for i in range(200) if start + (i + 1) * step < ALTITUDE * 1000)


# The full Ping1D API of brping 0.1.5, its results as JSON on the last line.
FULL_API = r"""
import json, sys, time
from brping import Ping1D, definitions, pingmessage

transport, where = sys.argv[1], sys.argv[2]
p = Ping1D()
if transport == "pty":
    p.connect_serial(where, 115200)
else:
    host, port = where.split(":")
    p.connect_udp(host, int(port))
out = {"brping": pingmessage.__file__, "initialize": p.initialize()}
for name in ("firmware_version", "speed_of_sound", "distance", "distance_simple", "general_info", "device_id",
             "voltage_5", "processor_temperature", "pcb_temperature", "ping_enable", "mode_auto"):
    out[name] = getattr(p, "get_" + name)()
out["set_mode_auto"] = p.set_mode_auto(0)
out["set_range"] = p.set_range(1000, 4000)
out["range"] = p.get_range()
out["transmit_duration"] = p.get_transmit_duration()
out["set_ping_interval"] = p.set_ping_interval(50)
out["ping_interval"] = p.get_ping_interval()
out["set_gain_setting"] = p.set_gain_setting(3)
out["gain_setting"] = p.get_gain_setting()
out["set_speed_of_sound"] = p.set_speed_of_sound(1480000)
out["speed_of_sound_set"] = p.get_speed_of_sound()
out["set_speed_of_sound_air"] = p.set_speed_of_sound(343000)
out["speed_of_sound_after"] = p.get_speed_of_sound()
profile = p.get_profile()
profile["profile_data"] = list(profile["profile_data"])
out["profile"] = profile
out["distance_simple_set"] = p.get_distance_simple()


def control(message_id, streamed):  # 0.1.5 has no control_continuous_*: the message by hand
    m = pingmessage.PingMessage(message_id)
    m.id = streamed
    m.pack_msg_data()
    p.write(m.msg_data)


control(definitions.PING1D_CONTINUOUS_START, definitions.PING1D_PROFILE)
stream = []
start = time.monotonic()
while len(stream) < 6:
    m = p.wait_message([definitions.PING1D_PROFILE], 2.0)
    if m is None:
        break
    stream.append([time.monotonic() - start, m.ping_number, m.distance])
out["stream"] = stream
control(definitions.PING1D_CONTINUOUS_STOP, definitions.PING1D_PROFILE)
while p.wait_message([definitions.PING1D_PROFILE], 0.5) is not None:
    pass
out["streaming_after_stop"] = p.wait_message([definitions.PING1D_PROFILE], 1.0) is not None
out["set_device_id"] = p.set_device_id(43)
out["set_ping_enable"] = p.set_ping_enable(True)
print(json.dumps(out))
"""


def run_brping_015(transport, where):
    env = dict(os.environ, PYTHONPATH=ORACLE_015)
    proc = subprocess.run(
        [sys.executable, "-c", FULL_API, transport, where], capture_output=True, text=True, timeout=120, env=env
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("transport", ["pty", "udp"])
def test_brping_015_drives_the_whole_ping1d_api(altimeter, transport):
    link, (host, port) = altimeter
    r = run_brping_015(transport, link if transport == "pty" else f"{host}:{port}")
    assert r["brping"].startswith(ORACLE_015)  # the 0.1.5 oracle, not the venv's 0.2.5
    assert r["initialize"]
    assert r["firmware_version"] == {
        "device_type": 1,
        "device_model": 1,
        "firmware_version_major": 3,
        "firmware_version_minor": 29,
    }
    assert r["speed_of_sound"] == {"speed_of_sound": 1500000}
    # The first ping, at auto mode's first range (0-5 m): the bottom within a bin, sure of it.
    d = r["distance"]
    assert abs(d["distance"] - ALTITUDE * 1000) <= BOOT_BIN
    assert d["confidence"] >= 90
    assert (d["scan_start"], d["scan_length"], d["gain_setting"], d["ping_number"]) == (0, 5000, 6, 1)
    # 4.8 % of the scan's 5000 mm in whole cycles of 1500000 / 115000 mm: 18; 18 / 115 kHz = 156.5 µs.
    assert d["transmit_duration"] == 156
    assert abs(r["distance_simple"]["distance"] - ALTITUDE * 1000) <= BOOT_BIN
    assert r["distance_simple"]["confidence"] >= 90
    assert r["general_info"] == {
        "firmware_version_major": 3,
        "firmware_version_minor": 29,
        "voltage_5": 5000,
        "ping_interval": 100,
        "gain_setting": 6,
        "mode_auto": 1,
    }
    assert r["device_id"] == {"device_id": 1}
    assert r["voltage_5"] == {"voltage_5": 5000}
    assert r["processor_temperature"] == {"processor_temperature": 3400}
    assert r["pcb_temperature"] == {"pcb_temperature": 3870}
    assert r["ping_enable"] == {"ping_enabled": 1}
    assert r["mode_auto"] == {"mode_auto": 1}
    # Settings, each verified by reading it back.
    assert r["set_mode_auto"] and r["set_range"] and r["range"] == {"scan_start": 1000, "scan_length": 4000}
    # floor(0.048 · 5000 / 13.04) = 18 cycles again: 5000 mm is still the scan's far end.
    assert r["transmit_duration"] == {"transmit_duration": 156}
    assert r["set_ping_interval"] and r["ping_interval"] == {"ping_interval": 50}
    assert r["set_gain_setting"] and r["gain_setting"] == {"gain_setting": 3}
    assert r["set_speed_of_sound"] and r["speed_of_sound_set"] == {"speed_of_sound": 1480000}
    # Air is refused (nacked): the water's value stays.
    assert not r["set_speed_of_sound_air"] and r["speed_of_sound_after"] == {"speed_of_sound": 1480000}
    # The profile over 1-5 m: 20 mm points, water, then the bottom at the altitude.
    profile = r["profile"]
    assert (profile["scan_start"], profile["scan_length"], profile["gain_setting"]) == (1000, 4000, 3)
    assert abs(profile["distance"] - ALTITUDE * 1000) <= 20 and profile["confidence"] >= 90
    assert_profile_shows_the_bottom(profile)
    assert abs(r["distance_simple_set"]["distance"] - ALTITUDE * 1000) <= 20
    # The stream: profiles one after another, numbered on, 50 ms apart at least; none after the stop.
    stream = r["stream"]
    assert len(stream) == 6
    numbers = [n for _, n, _ in stream]
    assert numbers == list(range(numbers[0], numbers[0] + 6))
    assert stream[-1][0] - stream[0][0] >= 5 * 0.050 * 0.9
    assert all(abs(dist - ALTITUDE * 1000) <= 20 for _, _, dist in stream)
    assert not r["streaming_after_stop"]
    assert r["set_device_id"] and r["set_ping_enable"]


@pytest.fixture(params=["pty", "udp"])
def ping1d(request, altimeter):
    p = connect(request.param, altimeter)
    assert p.initialize()
    yield p
    p.iodev.close()


def test_brping_025_measures_with_what_its_collision_leaves(ping1d):
    p = ping1d
    d = p.get_distance()  # 1212: no collision
    assert abs(d["distance"] - ALTITUDE * 1000) <= BOOT_BIN and d["confidence"] >= 90
    assert p.get_general_info() == {
        "firmware_version_major": 3,
        "firmware_version_minor": 29,
        "voltage_5": 5000,
        "ping_interval": 100,
        "gain_setting": 6,
        "mode_auto": 1,
    }
    assert p.get_device_id() == {"device_id": 1}
    assert p.get_voltage_5() == {"voltage_5": 5000}
    assert p.get_pcb_temperature() == {"pcb_temperature": 3870}
    assert p.get_ping_enable() == {"ping_enabled": 1}
    assert p.set_mode_auto(0) and p.get_mode_auto() == {"mode_auto": 0}
    assert p.set_ping_enable(1)
    assert_profile_shows_the_bottom(p.get_profile())
    # A distance stream, then none.
    p.control_continuous_start(definitions.PING1D_DISTANCE)
    for _ in range(3):
        m = p.wait_message([definitions.PING1D_DISTANCE], 2.0)
        assert m is not None and abs(m.distance - ALTITUDE * 1000) <= BOOT_BIN
    p.control_continuous_stop(definitions.PING1D_DISTANCE)
    while p.wait_message([definitions.PING1D_DISTANCE], 0.5) is not None:
        pass
    assert p.wait_message([definitions.PING1D_DISTANCE], 1.0) is None


def test_brping_025_collisions_fail_in_the_client(ping1d):
    """0.2.5 reads ids 1203, 1211, 1204, 1200, 1206, 1207 and 1213 with S500's layouts (§1.8). Our replies
    arrive, and their values land in S500's field names; Ping1D's getters then fail or read stale fields.
    Called on a client that has only initialized, so no other message has set Ping1D's names."""
    p = ping1d
    s500 = {i: definitions.payload_dict_all[i]["name"] for i in (1200, 1203, 1204, 1206, 1207, 1211, 1213)}
    assert s500 == {
        1200: "fw_version",
        1203: "speed_of_sound",
        1204: "range",
        1206: "ping_rate_msec",
        1207: "gain_index",
        1211: "altitude",
        1213: "processor_degC",
    }
    with pytest.raises(AttributeError, match="_speed_of_sound"):
        p.get_speed_of_sound()
    assert p._sos_mm_per_sec == 1500000
    with pytest.raises(AttributeError, match="_distance"):
        p.get_distance_simple()
    assert abs(p._altitude_mm - ALTITUDE * 1000) <= BOOT_BIN and p._quality >= 90
    assert p.set_mode_auto(0)
    with pytest.raises(AttributeError, match="_scan_start"):
        p.set_range(1000, 4000)  # taken; its read-back is the collision's
    assert (p._start_mm, p._length_mm) == (1000, 4000)
    # firmware_version's type and model land in names both layouts share; its versions go to S500's
    # names (protocol_version's, 1.0, until now), and Ping1D's getter reads general_info's.
    assert p.get_firmware_version() is not None
    assert (p._device_type, p._device_model, p._version_major, p._version_minor) == (1, 1, 3, 29)
    assert not p.set_ping_interval(50)  # verified against general_info's stale 100
    assert p._msec_per_ping == 50
    assert not p.set_gain_setting(3)
    assert p._gain_index == 3
    # S500's processor_degC is a u32; our u16 (ping1d.json) cannot be unpacked by it: no reply at all.
    assert definitions.payload_dict_ping1d[1213]["format"] == "H"
    assert p.get_processor_temperature() is None
    # Not a broken device: the settings took, as 0.2.5's uncollided messages show.
    d = p.get_distance()
    assert (d["scan_start"], d["scan_length"], d["gain_setting"]) == (1000, 4000, 3)


@pytest.mark.parametrize(
    "junk",
    [
        b"\x00\xff garbage BR\x01",  # junk, and a false start
        frame(1210)[:-1] + b"\x00",  # a wrong checksum
        frame(1001, (1000).to_bytes(4, "little"))[:9],  # a frame cut short
        b"BR\xff\xff\xba\x04\x00\x00" + b"\x00" * 32,  # a length past any Ping1D message's
    ],
)
def test_bad_input_is_skipped_and_the_head_keeps_serving(ping1d, junk):
    ping1d.write(junk)
    assert ping1d.initialize()
    assert abs(ping1d.get_distance()["distance"] - ALTITUDE * 1000) <= BOOT_BIN


def test_unknown_ids_and_bad_payloads_are_nacked(ping1d):
    p = ping1d
    p.write(frame(4242))
    nack = p.wait_message([definitions.COMMON_NACK], 4.0)
    assert nack is not None and nack.nacked_id == 4242
    assert bytes(nack.nack_message).decode() == "unknown message id 4242"
    p.write(frame(1001, (1000).to_bytes(4, "little")))  # set_range with scan_start only
    nack = p.wait_message([definitions.COMMON_NACK], 4.0)
    assert nack.nacked_id == 1001 and bytes(nack.nack_message).decode() == "set_range: payload is 4 bytes, expected 8"
    p.write(frame(1005, b"\x09"))
    nack = p.wait_message([definitions.COMMON_NACK], 4.0)
    assert bytes(nack.nack_message).decode() == "set_gain_setting: gain_setting 9 outside 0..6"
    # Refused, they changed nothing.
    d = p.get_distance()
    assert d["gain_setting"] == 6 and abs(d["distance"] - ALTITUDE * 1000) <= BOOT_BIN


def test_closing_the_port_mid_stream_stops_it_and_the_port_serves_again(altimeter):
    import serial

    p = connect("pty", altimeter)
    assert p.initialize()
    p.control_continuous_start(definitions.PING1D_PROFILE)
    assert p.wait_message([definitions.PING1D_PROFILE], 4.0) is not None
    p.iodev.close()
    time.sleep(0.5)  # closed: the daemon's reads fail, the line is lost
    with serial.Serial(altimeter[0], 115200, timeout=1.5) as port:
        port.reset_input_buffer()
        assert b"BR" not in port.read(4096)
        port.write(frame(1212))  # a legacy distance request: still answered
        reply = port.read(34)
    assert reply[:8] == b"BR\x18\x00\xbc\x04\x01\x00"  # 24 bytes of distance from device 1 to host 0
    assert abs(int.from_bytes(reply[8:12], "little") - ALTITUDE * 1000) <= BOOT_BIN


def test_realistic_timing_waits_for_the_echo_and_the_line(daemon, tmp_path, world):
    link, _ = start_head(daemon, tmp_path, world, timing="realistic")
    p = connect("pty", (link, None))
    assert p.initialize()
    assert p.set_mode_auto(0)
    p.get_profile()
    start = time.monotonic()
    for _ in range(10):
        assert p.get_profile() is not None
    elapsed = time.monotonic() - start
    # Each profile waits for the echo from 5 m, 2 · 5 / 1500 s, and its 236 bytes at 10 bits a byte
    # and 115200 baud.
    assert elapsed >= 10 * (2 * 5.0 / 1500 + 236 * 10 / 115200) * 0.95
    p.iodev.close()
