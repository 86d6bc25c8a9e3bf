"""Writes the fuzzers' seed corpora, tests/fuzz/corpus/<target>/, from the
golden vectors (protocol/vectors/), the demo configs and the byte layouts
of the heads' tests. The corpora are checked in; rerun this after a layout
changes: .venv/bin/python tests/fuzz/make_corpus.py
"""

from __future__ import annotations

import io
import json
import shutil
import struct
from pathlib import Path

import numpy as np
from sonarsim import sonarsim_pb2 as pb
from sonarsim import wire

ROOT = Path(__file__).resolve().parents[2]
VECTORS = ROOT / "protocol" / "vectors"
CORPUS = Path(__file__).resolve().parent / "corpus"


def vector(name: str) -> bytes:
    return (VECTORS / name).read_bytes()


def envelope_of(name: str) -> pb.Envelope:
    return wire.parse_envelope(wire.check_frame(vector(name)))


# ---- the native protocol


def set_config_of(config_vector: str) -> bytes:
    """A SetConfig carrying every field of a vector's SonarConfig, as a client echoing get_config sends it."""
    m = pb.Envelope(request_id=7)
    m.set_config.config.CopyFrom(envelope_of(config_vector).sonar_config)
    return wire.encode_frame(m)


def native_framing() -> dict[str, bytes]:
    seeds = {
        f"{n}.bin": vector(f"{n}.bin")
        for n in ("hello", "set_config", "pose", "ping_request", "get_config", "subscribe", "sonar_frame_u8")
    }
    seeds |= {f"{n}.serial.bin": vector(f"{n}.serial.bin") for n in ("set_config", "pose")}
    seeds |= {f"{n}.bin": vector(f"bad/{n}.bin") for n in ("bad_crc", "bad_magic", "truncated", "unknown_message")}
    seeds["bad_cobs.serial.bin"] = vector("bad/bad_cobs.serial.bin")
    seeds |= {
        f"set_config_{kind}.bin": set_config_of(f"sonar_config{suffix}.bin")
        for kind, suffix in (("fls", ""), ("msis", "_msis"), ("sss", "_sss"))
    }
    seeds["two_frames.bin"] = vector("hello.bin") + vector("ping_request.bin")
    return seeds


def py_sonar_frame() -> dict[str, bytes]:
    return {
        f"{t}.pb": envelope_of(f"sonar_frame_{t}.bin").sonar_frame.SerializeToString()
        for t in ("f32", "f32_db", "u16", "u8")
    }


def py_recording() -> dict[str, bytes]:
    run = vector("server_info.bin") + vector("sonar_frame_u8.bin") + vector("sonar_frame_f32.bin")
    return {"run.ssrec": run, "cut_short.ssrec": run[:-9]}


def py_frame_file() -> dict[str, bytes]:
    data = np.arange(6, dtype=np.float32).reshape(2, 3) * 1e-3
    npy = io.BytesIO()
    np.save(npy, data)
    meta = {
        "shape": [2, 3],
        "beam_azimuths": [-0.1, 0.1],
        "bin_ranges": [1.0, 2.0, 3.0],
        "ping_number": 1,
        "timestamp": 0.5,
        "sound_speed": 1500.0,
        "frequency": 900e3,
        "beam_width": 0.01,
        "aperture": 0.3,
        "bin_length": 1.0,
        "sonar_pose": {"position": [0, 0, 5], "orientation_wxyz": [1, 0, 0, 0]},
    }
    return {"frame": json.dumps(meta).encode() + b"\0" + npy.getvalue()}


# ---- the Ping protocol: 'B' 'R', u16 length, u16 id, src, dst, payload, u16 byte sum


def ping(msg_id: int, payload: bytes = b"", src: int = 0, dst: int = 1) -> bytes:
    body = b"BR" + struct.pack("<HHBB", len(payload), msg_id, src, dst) + payload
    return body + struct.pack("<H", sum(body) & 0xFFFF)


def general_request(requested: int) -> bytes:
    return ping(6, struct.pack("<H", requested))


# transducer (2601): mode, gain, angle, transmit_duration, sample_period, transmit_frequency,
# number_of_samples, transmit, reserved
TRANSDUCER = ping(2601, struct.pack("<BBHHHHHBB", 1, 0, 100, 32, 80, 740, 200, 1, 0))
# auto_transmit (2602): mode, gain, transmit_duration, sample_period, transmit_frequency,
# number_of_samples, start_angle, stop_angle, num_steps, delay
AUTO_TRANSMIT = ping(2602, struct.pack("<BBHHHHHHBB", 1, 1, 32, 80, 740, 200, 350, 50, 10, 0))


def ping360_head() -> dict[str, bytes]:
    handshake = general_request(5) + general_request(4) + general_request(2300)
    return {
        "ping_once": b"\x00\x03" + handshake + TRANSDUCER,
        "sweep_then_break": b"\x05\xc1" + AUTO_TRANSMIT + b"UUUU" + ping(2903),
        "settings": b"\x00\x02"
        + ping(2000, b"\x07\x00")
        + ping(2601, struct.pack("<BBHHHHHBB", 1, 2, 399, 1000, 40000, 1000, 1200, 0, 0))
        + ping(2600, b"\x00\x00")
        + ping(1, b"\x00\x00"),
    }


def ping1d_head() -> dict[str, bytes]:
    return {
        "requests": b"\x00\x03" + general_request(4) + ping(1211) + ping(1212) + ping(1300) + general_request(1210),
        "settings": b"\x07\x45"
        + ping(1001, struct.pack("<II", 500, 9000))
        + ping(1002, struct.pack("<I", 1480000))
        + ping(1003, b"\x00")
        + ping(1005, b"\x03")
        + ping(1004, struct.pack("<H", 50))
        + ping(1204),
        "stream": b"\x00\xc4"
        + ping(1400, struct.pack("<H", 1300))
        + ping(1006, b"\x00")
        + ping(1006, b"\x01")
        + ping(1401, struct.pack("<H", 1300))
        + ping(1100),
    }


def ping_protocol() -> dict[str, bytes]:
    return {
        "ping360": b"\x03" + TRANSDUCER + AUTO_TRANSMIT + ping(2300, bytes(14)),
        "ping1d": b"\x00" + ping(1300, bytes(26) + b"\x04\x00" + b"\x01\x02\x03\x04") + ping(1212, bytes(24)),
        "junk_between": b"\x01" + b"UUUBR\x02" + general_request(4) + b"\xffBR" + ping(2, b"\x06\x00no"),
    }


# ---- the Oculus: 16-byte header, SimpleFire v1 (53 bytes) / v2 (89)


def oculus_header(msg_id: int, payload_size: int, version: int = 0) -> bytes:
    return struct.pack("<HHHHHIH", 0x4F53, 0, 0, msg_id, version, payload_size, 0)


def simple_fire(
    mode: int,
    rate: int,
    flags: int,
    range_: float,
    gain: float = 50.0,
    sound_speed: float = 0.0,
    salinity: float = 35.0,
    version: int = 0,
) -> bytes:
    settings = struct.pack("<BBBBBdddd", mode, rate, 0xFF, 0, flags, range_, gain, sound_speed, salinity)
    if version == 2:
        settings += bytes(36)
    return oculus_header(0x15, len(settings), version) + settings


def oculus() -> dict[str, bytes]:
    result_v1 = (
        oculus_header(0x23, 114, 1)
        + struct.pack("<BBBBBdddd", 1, 0, 0xFF, 0, 0, 5.0, 50.0, 1500.0, 35.0)
        + struct.pack("<IIddddIBdHHIII", 0, 0, 1.2e6, 10.0, 0.0, 1500.0, 0, 0, 0.5, 2, 2, 126, 4, 130)
        + struct.pack("<hh", -100, 100)
        + bytes(4)
    )
    return {
        "fire_v1": b"\x00\x00" + simple_fire(1, 0, 0x01, 2.0) + simple_fire(1, 5, 0x01, 2.0),
        "fire_v2_frames": b"\x09\x81"
        + simple_fire(2, 2, 0x47, 1.5, version=2)
        + simple_fire(2, 2, 0x47, 1.5, version=2),
        "percent_and_junk": b"\x00\x80"
        + b"SO\x00"
        + simple_fire(1, 3, 0x00, 3.0, 80.0, 1480.0, 0.0)
        + oculus_header(0xFF, 0),
        "result_and_status": b"\x00\x00" + result_v1 + oculus_header(0, 126) + bytes(126),
    }


# ---- config and scene files

HEADS_CONFIG = b"""scene: world.sdf
sonars:
  - {name: fls, type: fls, beams: 64, bins: 128, max_range: 20, dtype: u8}
heads:
  - {name: p360, type: ping360, listen: udp://127.0.0.1:0, discovery: udp://127.0.0.1:30303, timing: fast}
  - {name: alt, type: ping1d, listen: [pty:///tmp/p1d, udp://127.0.0.1:0], db_min: -90, db_max: -10}
  - {name: m750d, type: oculus, model: m1200d, status: udp://127.0.0.1:52102}
  - {name: depth, type: nmea0183, send_to: udp://127.0.0.1:10110, talker: SD, offset: -0.5, rate: 2}
materials:
  sand: {lambert_mu_db: -27}
  rubber: {lambert_mu: 0.02, density: 1100, sound_speed: 1600, roughness: 0.1}
"""


def run_config() -> dict[str, bytes]:
    seeds = {f"{d.name}.yaml": (d / "sonar.yaml").read_bytes() for d in sorted((ROOT / "scenes").iterdir())}
    seeds["heads.yaml"] = HEADS_CONFIG
    return seeds


SDF_HEAD = b'<?xml version="1.0"?>\n<sdf version="1.9" xmlns:sonarsim="urn:sonarsim:sdf">'


def sdf_world() -> dict[str, bytes]:
    shapes = (
        b'<world name="w"><model name="outer"><static>true</static><pose>1 2 3 0 0 1.57</pose>'
        b'<model name="inner"><pose relative_to="__model__">1 0 0 0 0 0</pose><link name="l">'
        b'<visual name="steel_pipe"><geometry><cylinder><radius>0.2</radius><length>3</length></cylinder>'
        b'</geometry></visual><visual name="b"><pose>0 1 0 0 0 0</pose><geometry><box><size>1 2 3</size>'
        b"</box></geometry><sonarsim:material>rock</sonarsim:material></visual></link></model>"
        b'<link name="l"><visual name="s"><geometry><sphere><radius>0.5</radius></sphere></geometry>'
        b'<sonarsim:reflectivity>0.3</sonarsim:reflectivity></visual><visual name="floor"><geometry><plane>'
        b"<normal>0 0 1</normal><size>50 50</size></plane></geometry><material><script>"
        b"<name>Gazebo/Sand</name></script></material></visual></link></model></world></sdf>\n"
    )
    model = (
        b'<model name="m"><static>true</static><link name="l"><visual name="v"><geometry><mesh>'
        b"<uri>model://missing/mesh.stl</uri><scale>2 2 2</scale></mesh></geometry></visual></link></model>"
        b"</sdf>\n"
    )
    return {"shapes.sdf": SDF_HEAD + shapes, "mesh_model.sdf": SDF_HEAD + model}


TARGETS = {
    "native_framing": native_framing,
    "ping_protocol": ping_protocol,
    "ping360_head": ping360_head,
    "ping1d_head": ping1d_head,
    "oculus": oculus,
    "run_config": run_config,
    "sdf_world": sdf_world,
    "py_wire": native_framing,
    "py_sonar_frame": py_sonar_frame,
    "py_recording": py_recording,
    "py_frame_file": py_frame_file,
}


def main() -> None:
    for target, seeds in TARGETS.items():
        folder = CORPUS / target
        shutil.rmtree(folder, ignore_errors=True)
        folder.mkdir(parents=True)
        for name, data in seeds().items():
            (folder / name).write_bytes(data)
        print(
            f"{folder.relative_to(ROOT)}: {len(list(folder.iterdir()))} seeds, "
            f"{sum(f.stat().st_size for f in folder.iterdir())} bytes"
        )


if __name__ == "__main__":
    main()
