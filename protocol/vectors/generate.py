#!/usr/bin/env python3
"""Regenerates the golden vectors of the native protocol (README.md here).

For every NAME.txtpb (a text-format sonarsim.v1.Envelope) it writes NAME.bin,
the frame, and NAME.serial.bin, the frame on a serial line (COBS, then 0x00),
with the Python codec (clients/python/sonarsim/wire.py). The negative vectors
in bad/ are built here from the get_config vector, each with one defect, with
NAME.txt naming the ErrorCode a receiver must answer.

    .venv/bin/python protocol/vectors/generate.py          # write the files
    .venv/bin/python protocol/vectors/generate.py --check  # exit 1 if any is stale
"""

from __future__ import annotations

import argparse
import struct
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "clients" / "python"))

import cobs.cobs  # noqa: E402
import crc32c  # noqa: E402
from google.protobuf import text_format  # noqa: E402
from sonarsim import sonarsim_pb2 as pb  # noqa: E402
from sonarsim import wire  # noqa: E402


def parse_txtpb(path: Path) -> pb.Envelope:
    return text_format.Parse(path.read_text(), pb.Envelope())


def frame(payload: bytes, magic: bytes = b"SN", version: int = 1, flags: int = 0, length: int | None = None) -> bytes:
    """A frame around any payload, its CRC right for whatever header it has."""
    body = struct.pack("<2sBBI", magic, version, flags, len(payload) if length is None else length) + payload
    return body + struct.pack("<I", crc32c.crc32c(body))


def bad_vectors(good: bytes) -> dict[str, tuple[bytes, str, str]]:
    """name -> (bytes, ErrorCode name, what is wrong); `good` is a valid frame."""
    payload = good[8:-4]
    # Envelope{request_id: 5, <field 99, length-delimited>: {1: "fls"}}: tag 99 << 3 | 2 = 794 = varint 9a 06.
    unknown = b"\x08\x05" + b"\x9a\x06\x05" + b"\x0a\x03fls"
    return {
        "bad_magic": (
            frame(payload, magic=b"SX"),
            "ERROR_CODE_BAD_MAGIC",
            "magic 'S' 'X' instead of 'S' 'N' (the CRC is right for these bytes)",
        ),
        "bad_version": (
            frame(payload, version=2),
            "ERROR_CODE_UNSUPPORTED_VERSION",
            "framing version 2 (the CRC is right for these bytes)",
        ),
        "bad_flags": (
            frame(payload, flags=0x01),
            "ERROR_CODE_BAD_MAGIC",
            "flags byte 0x01; it must be 0 (the CRC is right for these bytes)",
        ),
        "bad_crc": (
            good[:-4] + bytes([good[-4] ^ 0x01]) + good[-3:],
            "ERROR_CODE_BAD_CRC",
            "get_config.bin with the lowest bit of its CRC-32C flipped",
        ),
        "too_long": (
            frame(b"", length=0xFFFFFFFF),
            "ERROR_CODE_FRAME_TOO_LONG",
            "a header saying 0xFFFFFFFF payload bytes, then the header's CRC (12 bytes); "
            "a receiver must refuse it from the 8 header bytes alone",
        ),
        "truncated": (
            good[:-3],
            "ERROR_CODE_BAD_MAGIC",
            "get_config.bin less its last 3 bytes: shorter than its header says. A stream "
            "decoder waits for more bytes; a complete frame (check_frame, a serial line) is refused",
        ),
        "not_an_envelope": (
            frame(b"not an Envelope"),
            "ERROR_CODE_MALFORMED_MESSAGE",
            "valid framing around the ASCII bytes 'not an Envelope' (0x6e: wire type 6, " "which does not exist)",
        ),
        "empty_envelope": (
            frame(b""),
            "ERROR_CODE_MALFORMED_MESSAGE",
            "valid framing around an empty payload: an Envelope without a body",
        ),
        "unknown_message": (
            frame(unknown),
            "ERROR_CODE_UNKNOWN_MESSAGE",
            "valid framing around Envelope{request_id: 5} plus field 99 (length-delimited, "
            "0a 03 'fls'), a body this version does not know",
        ),
    }


def bad_serial_vectors() -> dict[str, tuple[bytes, str, str]]:
    """Serial-line-only defects: name -> (line bytes, ErrorCode name, what is wrong)."""
    return {
        "bad_cobs": (
            b"\x09SN\x01\x00",
            "ERROR_CODE_BAD_MAGIC",
            "COBS code byte 0x09 runs past the end of its 4-byte frame, then 0x00",
        ),
    }


def expected_files() -> dict[Path, bytes]:
    files: dict[Path, bytes] = {}
    for txtpb in sorted(HERE.glob("*.txtpb")):
        message = parse_txtpb(txtpb)
        files[txtpb.with_suffix(".bin")] = wire.encode_frame(message)
        files[txtpb.with_suffix(".serial.bin")] = wire.encode_serial_frame(message)
    good = files[HERE / "get_config.bin"]
    for name, (data, code, why) in bad_vectors(good).items():
        files[HERE / "bad" / f"{name}.bin"] = data
        # Its serial form: the same defect, COBS-encoded and delimited.
        files[HERE / "bad" / f"{name}.serial.bin"] = cobs.cobs.encode(data) + b"\0"
        files[HERE / "bad" / f"{name}.txt"] = f"{code}\n{why}\n".encode()
    for name, (data, code, why) in bad_serial_vectors().items():
        files[HERE / "bad" / f"{name}.serial.bin"] = data
        files[HERE / "bad" / f"{name}.txt"] = f"{code}\n{why} (serial line only)\n".encode()
    for path, data in files.items():
        if path.suffix == ".txt":
            assert data.split(b"\n")[0].decode() in pb.ErrorCode.keys(), path
    return files


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--check", action="store_true", help="write nothing; exit 1 if a file is missing or stale")
    args = parser.parse_args()
    stale = []
    for path, data in expected_files().items():
        if path.exists() and path.read_bytes() == data:
            continue
        stale.append(path)
        if not args.check:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(data)
    for path in stale:
        print(("stale: " if args.check else "wrote: ") + str(path.relative_to(HERE)))
    return 1 if args.check and stale else 0


if __name__ == "__main__":
    sys.exit(main())
