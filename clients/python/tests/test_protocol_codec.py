"""The Python codec (sonarsim.wire) against the golden vectors of protocol/vectors,
and against checks that do not rely on the codec or its libraries."""

import random
import re
import shutil
import struct
import subprocess
import sys
from pathlib import Path

import cobs.cobs
import pytest
from google.protobuf import text_format

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / "clients" / "python"))

from sonarsim import sonarsim_pb2 as pb  # noqa: E402
from sonarsim import wire  # noqa: E402

VECTORS = ROOT / "protocol" / "vectors"
GOOD = sorted(p.name.removesuffix(".txtpb") for p in VECTORS.glob("*.txtpb"))
BAD = sorted(p.stem for p in (VECTORS / "bad").glob("*.txt"))
SERIAL_ONLY = {"bad_cobs"}


def load(name: str) -> pb.Envelope:
    return text_format.Parse((VECTORS / f"{name}.txtpb").read_text(), pb.Envelope())


def expected_code(name: str) -> int:
    return pb.ErrorCode.Value((VECTORS / "bad" / f"{name}.txt").read_text().split("\n")[0].strip())


def crc32c_bitwise(data: bytes) -> int:
    """CRC-32C written out bit by bit (reflected polynomial 0x82F63B78)."""
    crc = 0xFFFFFFFF
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = (crc >> 1) ^ (0x82F63B78 if crc & 1 else 0)
    return crc ^ 0xFFFFFFFF


def serial_decode_all(data: bytes) -> list:
    """Every payload (bytes) or ProtocolError a SerialDecoder gives for `data`."""
    decoder = wire.SerialDecoder()
    decoder.feed(data)
    results = []
    while True:
        try:
            payload = decoder.next()
        except wire.ProtocolError as e:
            results.append(e)
            continue
        if payload is None:
            return results
        results.append(payload)


# --- the vectors ---------------------------------------------------------------------------------


def test_every_envelope_body_has_a_vector():
    kinds = {load(name).WhichOneof("body") for name in GOOD}
    assert kinds == {f.name for f in pb.Envelope.DESCRIPTOR.oneofs_by_name["body"].fields}
    dtypes = {load(name).sonar_frame.dtype for name in GOOD if load(name).HasField("sonar_frame")}
    assert dtypes == {pb.DATA_TYPE_F32, pb.DATA_TYPE_U16, pb.DATA_TYPE_U8, pb.DATA_TYPE_F32_DB}


def test_vectors_are_up_to_date():
    result = subprocess.run([sys.executable, str(VECTORS / "generate.py"), "--check"], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


@pytest.mark.parametrize("name", GOOD)
def test_encode_matches_vector(name):
    assert wire.encode_frame(load(name)) == (VECTORS / f"{name}.bin").read_bytes()


@pytest.mark.parametrize("name", GOOD)
def test_decode_matches_text(name):
    decoder = wire.StreamDecoder()
    decoder.feed((VECTORS / f"{name}.bin").read_bytes())
    payload = decoder.next()
    assert payload is not None
    assert decoder.next() is None
    assert wire.parse_envelope(payload) == load(name)
    assert wire.parse_envelope(wire.check_frame((VECTORS / f"{name}.bin").read_bytes())) == load(name)


@pytest.mark.parametrize("name", GOOD)
def test_serial_encode_matches_vector(name):
    assert wire.encode_serial_frame(load(name)) == (VECTORS / f"{name}.serial.bin").read_bytes()


@pytest.mark.parametrize("name", GOOD)
def test_serial_decode_matches_text(name):
    line = (VECTORS / f"{name}.serial.bin").read_bytes()
    assert line.endswith(b"\0") and line.count(0) == 1
    [payload] = serial_decode_all(line)
    assert wire.parse_envelope(payload) == load(name)


def test_vectors_cover_the_cobs_edge_cases():
    frames = {name: (VECTORS / f"{name}.bin").read_bytes() for name in GOOD}
    assert max(frame.count(0) for frame in frames.values()) >= 40  # sonar_frame_f32: empty bins
    assert any(len(frame) > 254 for frame in frames.values())
    # error_long ends with a run of exactly 254 non-zero bytes: a full COBS block at the end.
    long = frames["error_long"]
    assert len(long) - 1 - long.rfind(0) == 254


@pytest.mark.parametrize("name", [n for n in BAD if n not in SERIAL_ONLY])
def test_bad_vector_gives_its_code(name):
    data = (VECTORS / "bad" / f"{name}.bin").read_bytes()
    with pytest.raises(wire.ProtocolError) as e:
        wire.parse_envelope(wire.check_frame(data, wire.SERVER_MAX_PAYLOAD))
    assert e.value.code == expected_code(name)
    framing = e.value.code not in (pb.ERROR_CODE_MALFORMED_MESSAGE, pb.ERROR_CODE_UNKNOWN_MESSAGE)
    assert e.value.loses_sync == framing

    # A stream decoder gives the same, except that it waits for the rest of a truncated frame.
    decoder = wire.StreamDecoder(wire.SERVER_MAX_PAYLOAD)
    decoder.feed(data)
    if name == "truncated":
        assert decoder.next() is None
        return
    with pytest.raises(wire.ProtocolError) as e:
        payload = decoder.next()
        assert payload is not None
        wire.parse_envelope(payload)
    assert e.value.code == expected_code(name)


@pytest.mark.parametrize("name", BAD)
def test_bad_serial_vector_gives_its_code(name):
    results = serial_decode_all((VECTORS / "bad" / f"{name}.serial.bin").read_bytes())
    assert len(results) == 1
    if isinstance(results[0], bytes):
        with pytest.raises(wire.ProtocolError) as e:
            wire.parse_envelope(results[0])
        results[0] = e.value
    assert isinstance(results[0], wire.ProtocolError)
    assert results[0].code == expected_code(name)


def test_unknown_message_vector_by_hand():
    # Envelope{request_id: 5} and field 99 (wire type 2) holding {1: "fls"}; 99 << 3 | 2 = 794 -> 9a 06.
    body = tag(1, 2) + varint(3) + b"fls"
    assert tag(99, 2) == b"\x9a\x06"
    payload = wire.check_frame((VECTORS / "bad" / "unknown_message.bin").read_bytes())
    assert payload == tag(1, 0) + varint(5) + tag(99, 2) + varint(len(body)) + body


# --- checks independent of the codec --------------------------------------------------------------


def test_crc32c_check_value():
    assert crc32c_bitwise(b"123456789") == 0xE3069283
    import crc32c

    assert crc32c.crc32c(b"123456789") == 0xE3069283


def test_one_vector_by_hand():
    frame = (VECTORS / "sonar_frame_f32.bin").read_bytes()
    magic, version, flags, length = struct.unpack_from("<2sBBI", frame)
    assert (magic, version, flags) == (b"SN", 1, 0)
    payload = frame[8:-4]
    assert length == len(payload) == len(frame) - 12
    assert struct.unpack("<I", frame[-4:])[0] == crc32c_bitwise(frame[:-4])
    # The data field (18, wire type 2: tag 0x92 0x01, length 48) ends the payload.
    data = struct.pack("<12f", 0, 0, 0.0125, 0, 0, 0.003, 0.25, 0, 0, 0, 0.0078125, 0)
    assert payload.endswith(b"\x92\x01\x30" + data)


def varint(n: int) -> bytes:
    out = bytearray()
    while True:
        out.append(n & 0x7F | (0x80 if n > 0x7F else 0))
        n >>= 7
        if not n:
            return bytes(out)


def tag(field: int, wire_type: int) -> bytes:
    return varint(field << 3 | wire_type)


def test_envelope_bytes_by_hand():
    # Envelope{request_id: 7, get_config{sonar: "fls"}} from the wire-format rules.
    get_config = tag(1, 2) + varint(3) + b"fls"
    expected = tag(1, 0) + varint(7) + tag(12, 2) + varint(len(get_config)) + get_config
    assert expected == bytes.fromhex("0807 6205 0a03 666c73")
    message = pb.Envelope(request_id=7, get_config=pb.GetConfig(sonar="fls"))
    frame = wire.encode_frame(message)
    assert frame[8:-4] == expected
    assert frame[:8] == b"SN\x01\x00" + struct.pack("<I", len(expected))
    assert frame[-4:] == struct.pack("<I", crc32c_bitwise(frame[:-4]))
    assert wire.parse_envelope(expected) == message


def test_varint_field_over_one_byte_by_hand():
    # Envelope{request_id: 300, get_stats{}}: 300 = 0b10_0101100 -> ac 02; field 20 -> tag a2 01.
    message = pb.Envelope(request_id=300, get_stats=pb.GetStats())
    assert message.SerializeToString() == bytes.fromhex("08ac02 a20100")


# --- decoders -----------------------------------------------------------------------------------


def test_stream_decoder_byte_by_byte():
    stream = b"".join((VECTORS / f"{name}.bin").read_bytes() for name in GOOD)
    whole = wire.StreamDecoder()
    whole.feed(stream)
    expected = []
    while (payload := whole.next()) is not None:
        expected.append(payload)
    assert len(expected) == len(GOOD)

    decoder = wire.StreamDecoder()
    got = []
    for b in stream:
        decoder.feed(bytes([b]))
        while (payload := decoder.next()) is not None:
            got.append(payload)
    assert got == expected
    assert [wire.parse_envelope(p) for p in got] == [load(name) for name in GOOD]


def test_serial_decoder_byte_by_byte():
    stream = b"".join((VECTORS / f"{name}.serial.bin").read_bytes() for name in GOOD)
    decoder = wire.SerialDecoder()
    got = []
    for b in stream:
        decoder.feed(bytes([b]))
        while (payload := decoder.next()) is not None:
            got.append(payload)
    assert [wire.parse_envelope(p) for p in got] == [load(name) for name in GOOD]


def test_serial_decoder_resyncs_after_noise():
    rng = random.Random(1234)
    noise = bytes(rng.randrange(1, 256) for _ in range(300))  # line noise, then a delimiter
    frame = bytearray((VECTORS / "sonar_frame_u16.bin").read_bytes())
    frame[40] ^= 0x10  # one flipped bit in the payload: valid COBS, wrong CRC
    damaged = cobs.cobs.encode(bytes(frame)) + b"\0"
    good = (VECTORS / "stats.serial.bin").read_bytes()
    results = serial_decode_all(noise + b"\0" + damaged + b"\0\0" + good)
    assert len(results) == 3  # the noise, the damaged frame, the good frame
    assert isinstance(results[0], wire.ProtocolError) and results[0].loses_sync
    assert isinstance(results[1], wire.ProtocolError) and results[1].code == pb.ERROR_CODE_BAD_CRC
    assert wire.parse_envelope(results[2]) == load("stats")


def test_serial_decoder_noise_without_delimiter_costs_the_next_frame_only():
    # Garbage glued to the front of a frame ruins that frame; the one after decodes.
    rng = random.Random(99)
    garbage = bytes(rng.randrange(1, 256) for _ in range(17))
    line = garbage + (VECTORS / "hello.serial.bin").read_bytes() + (VECTORS / "get_config.serial.bin").read_bytes()
    results = serial_decode_all(line)
    assert len(results) == 2
    assert isinstance(results[0], wire.ProtocolError) and results[0].loses_sync
    assert wire.parse_envelope(results[1]) == load("get_config")


# --- COBS ---------------------------------------------------------------------------------------

COBS_CASES = {
    "empty": b"",
    "one zero": b"\0",
    "all zeros": b"\0" * 300,
    "253 run": b"\x01" * 253,
    "254 run": b"\x02" * 254,
    "255 run": b"\x03" * 255,
    "256 run": b"\x04" * 256,
    "508 run": b"\x05" * 508,
    "254 run then zero": b"\x06" * 254 + b"\0",
    "zero then 254 run": b"\0" + b"\x07" * 254,
    "254 run, zero, 254 run": b"\x08" * 254 + b"\0" + b"\x09" * 254,
    "all byte values": bytes(range(256)) * 3,
}


def cobs_by_hand(data: bytes) -> bytes:
    """COBS without the trailing empty block after a final full one (as the `cobs` package)."""
    out = bytearray()
    blocks = data.split(b"\0")
    for i, block in enumerate(blocks):
        while len(block) >= 254:
            out += b"\xff" + block[:254]
            block = block[254:]
            if not block and i == len(blocks) - 1:
                return bytes(out)
        out += bytes([len(block) + 1]) + block
    return bytes(out)


@pytest.mark.parametrize("case", COBS_CASES)
def test_cobs_library_edge_cases(case):
    data = COBS_CASES[case]
    encoded = cobs.cobs.encode(data)
    assert encoded == cobs_by_hand(data)
    assert 0 not in encoded
    assert len(encoded) <= len(data) + len(data) // 254 + 1
    assert cobs.cobs.decode(encoded) == data


@pytest.mark.parametrize("case", COBS_CASES)
def test_wire_serial_frame_edge_cases(case):
    # The run inside a frame: SonarFrame.data ends the payload, so the CRC follows it.
    message = pb.Envelope(sonar_frame=pb.SonarFrame(dtype=pb.DATA_TYPE_U8, data=COBS_CASES[case]))
    frame = wire.encode_frame(message)
    line = wire.encode_serial_frame(message)
    assert line == cobs_by_hand(frame) + b"\0"
    assert line == cobs.cobs.encode(frame) + b"\0"
    [payload] = serial_decode_all(line)
    assert wire.parse_envelope(payload) == message


def test_wire_serial_frame_ending_in_a_full_block():
    frame = (VECTORS / "error_long.bin").read_bytes()
    line = (VECTORS / "error_long.serial.bin").read_bytes()
    assert line == cobs_by_hand(frame) + b"\0"
    assert line[-256:-255] == b"\xff" and len(line) == len(frame) + 2  # no empty block after the full one


def test_cobs_decode_accepts_the_trailing_empty_block():
    # Cheshire & Baker's encoder ends a final full block with an empty one (0x01); both forms must decode.
    data = b"\x02" * 254
    assert cobs.cobs.decode(b"\xff" + data + b"\x01") == data
    assert cobs.cobs.decode(b"\xff" + data) == data


# --- the generated code -------------------------------------------------------------------------


def test_generated_python_matches_the_schema(tmp_path):
    protoc = shutil.which("protoc")
    if protoc is None:
        pytest.fail("protoc is not on PATH (Debian: apt-get install protobuf-compiler)")
    version = subprocess.run([protoc, "--version"], capture_output=True, text=True, check=True).stdout
    if not re.match(r"libprotoc 3\.21\.", version):
        pytest.skip(f"sonarsim_pb2.py is generated by libprotoc 3.21 (Debian), not {version.strip()}")
    subprocess.run(
        [protoc, f"-I{ROOT / 'protocol'}", f"--python_out={tmp_path}", str(ROOT / "protocol" / "sonarsim.proto")],
        check=True,
    )
    generated = (tmp_path / "sonarsim_pb2.py").read_bytes()
    committed = (ROOT / "clients" / "python" / "sonarsim" / "sonarsim_pb2.py").read_bytes()
    assert generated == committed, (
        "clients/python/sonarsim/sonarsim_pb2.py is stale: cd clients/python/sonarsim && "
        "protoc -I../../../protocol --python_out=. ../../../protocol/sonarsim.proto"
    )


# --- decoding samples, the header limit, overlong serial frames --------------------------------


@pytest.mark.parametrize("name, top", [("sonar_frame_u16", 65535), ("sonar_frame_u8", 255)])
def test_quantised_samples_decode_by_the_spec_formula(name, top):
    from sonarsim import decode_frame

    m = load(name).sonar_frame
    frame = decode_frame(m)
    width = 2 if top == 65535 else 1
    codes = [int.from_bytes(m.data[i : i + width], "little") for i in range(0, len(m.data), width)]
    # protocol/README.md: E = 10^((db_min + c/(2^n − 1)·(db_max − db_min))/10) for c > 0, else 0.
    expected = [10 ** ((m.db_min + c / top * (m.db_max - m.db_min)) / 10) if c else 0.0 for c in codes]
    assert frame.data.shape == (m.beams, m.bins)
    assert frame.data.ravel().tolist() == pytest.approx(expected, rel=1e-6)
    assert frame.codes.ravel().tolist() == codes and 0 in codes and max(codes) > 0


def test_f32_db_samples_decode_by_the_spec_formula():
    from sonarsim import decode_frame

    m = load("sonar_frame_f32_db").sonar_frame
    db = struct.unpack(f"<{m.beams * m.bins}f", m.data)
    # protocol/README.md: E = 10^(v/10) for v > db_min, else 0 (db_min stands for no echo).
    expected = [10 ** (v / 10) if v > m.db_min else 0.0 for v in db]
    frame = decode_frame(m)
    assert frame.data.ravel().tolist() == pytest.approx(expected, rel=1e-6)
    assert frame.codes.ravel().tolist() == list(db) and m.db_min in db


def test_an_absurd_length_is_refused_from_the_header_alone():
    decoder = wire.StreamDecoder(wire.SERVER_MAX_PAYLOAD)
    decoder.feed(b"SN\x01\x00" + struct.pack("<I", 0xFFFFFFFF))  # 8 bytes: no payload, no CRC
    with pytest.raises(wire.ProtocolError) as e:
        decoder.next()
    assert e.value.code == pb.ERROR_CODE_FRAME_TOO_LONG


def test_a_serial_line_without_delimiters_is_bounded():
    decoder = wire.SerialDecoder(max_payload=100)
    decoder.feed(b"\x11" * 200)  # more than any 100-byte frame's COBS form, and no zero
    with pytest.raises(wire.ProtocolError) as e:
        decoder.next()
    assert e.value.code == pb.ERROR_CODE_FRAME_TOO_LONG
    # The rest of that frame is skipped up to its delimiter; the next frame decodes.
    decoder.feed(b"\x22" * 50 + b"\0" + (VECTORS / "hello.serial.bin").read_bytes())
    assert wire.parse_envelope(decoder.next()) == load("hello")
