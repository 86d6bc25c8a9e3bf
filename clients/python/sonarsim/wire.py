"""Framing of the native protocol (protocol/README.md).

A frame is ``'S' 'N' | version u8 | flags u8 | length u32 LE | payload |
CRC-32C u32 LE``, the CRC over everything before it; the payload is one
``Envelope`` of protocol/sonarsim.proto. On serial lines each frame is COBS-
encoded and ends with a zero byte.
"""

from __future__ import annotations

import struct

import cobs.cobs
import crc32c
from google.protobuf import unknown_fields

from sonarsim import sonarsim_pb2 as pb

MAGIC = b"SN"
VERSION = pb.PROTOCOL_MAJOR
PROTOCOL_MINOR = pb.PROTOCOL_MINOR
HEADER = struct.Struct("<2sBBI")
TRAILER = struct.Struct("<I")
SERVER_MAX_PAYLOAD = 1 << 20
CLIENT_MAX_PAYLOAD = 256 << 20

# Errors after which a byte stream has lost its frame boundaries.
_LOSES_SYNC = {
    pb.ERROR_CODE_BAD_MAGIC,
    pb.ERROR_CODE_UNSUPPORTED_VERSION,
    pb.ERROR_CODE_BAD_CRC,
    pb.ERROR_CODE_FRAME_TOO_LONG,
}


class CodedError(Exception):
    """An error with an ErrorCode of the schema (``code``) and a text for people."""

    def __init__(self, code: int, text: str):
        super().__init__(f"{pb.ErrorCode.Name(code)}: {text}")
        self.code = code
        self.text = text


class ProtocolError(CodedError):
    """A frame or message that breaks the protocol."""

    @property
    def loses_sync(self) -> bool:
        return self.code in _LOSES_SYNC


def encode_frame(message: pb.Envelope) -> bytes:
    payload = message.SerializeToString()
    body = HEADER.pack(MAGIC, VERSION, 0, len(payload)) + payload
    return body + TRAILER.pack(crc32c.crc32c(body))


def encode_serial_frame(message: pb.Envelope) -> bytes:
    return cobs.cobs.encode(encode_frame(message)) + b"\0"


def check_header(header: bytes, max_payload: int) -> int:
    magic, version, flags, length = HEADER.unpack(header)
    if magic != MAGIC:
        raise ProtocolError(pb.ERROR_CODE_BAD_MAGIC, f"bad magic {magic!r} (expected {MAGIC!r})")
    if version != VERSION:
        raise ProtocolError(
            pb.ERROR_CODE_UNSUPPORTED_VERSION, f"framing version {version} (this side speaks {VERSION})"
        )
    if flags != 0:
        raise ProtocolError(pb.ERROR_CODE_BAD_MAGIC, f"flags byte {flags:#04x} (must be 0)")
    if length > max_payload:
        raise ProtocolError(
            pb.ERROR_CODE_FRAME_TOO_LONG, f"frame length {length} exceeds the limit of {max_payload} bytes"
        )
    return length


def _check_crc(frame: bytes | memoryview, length: int) -> None:
    end = HEADER.size + length
    (expected,) = TRAILER.unpack_from(frame, end)
    actual = crc32c.crc32c(bytes(frame[:end]))
    if expected != actual:
        raise ProtocolError(pb.ERROR_CODE_BAD_CRC, f"CRC-32C mismatch: frame says {expected}, bytes give {actual}")


def check_frame(frame: bytes, max_payload: int = CLIENT_MAX_PAYLOAD) -> bytes:
    """The payload of one complete frame, after checking header, length and CRC."""
    if len(frame) < HEADER.size + TRAILER.size:
        raise ProtocolError(
            pb.ERROR_CODE_BAD_MAGIC,
            f"frame of {len(frame)} bytes is shorter than the " f"{HEADER.size + TRAILER.size}-byte minimum",
        )
    length = check_header(frame[: HEADER.size], max_payload)
    if len(frame) != HEADER.size + length + TRAILER.size:
        raise ProtocolError(
            pb.ERROR_CODE_BAD_MAGIC,
            f"frame of {len(frame)} bytes, but its header says " f"{HEADER.size + length + TRAILER.size}",
        )
    _check_crc(frame, length)
    return bytes(frame[HEADER.size : HEADER.size + length])


def parse_envelope(payload: bytes) -> pb.Envelope:
    message = pb.Envelope()
    try:
        message.ParseFromString(payload)
    except Exception as e:  # protobuf's DecodeError; its text says little
        raise ProtocolError(
            pb.ERROR_CODE_MALFORMED_MESSAGE, f"payload of {len(payload)} bytes is not a valid Envelope"
        ) from e
    if message.WhichOneof("body") is None:
        unknown = unknown_fields.UnknownFieldSet(message)
        if len(unknown):
            raise ProtocolError(
                pb.ERROR_CODE_UNKNOWN_MESSAGE,
                f"unknown message type (Envelope field {unknown[0].field_number}) "
                f"in protocol {VERSION}.{PROTOCOL_MINOR}",
            )
        raise ProtocolError(pb.ERROR_CODE_MALFORMED_MESSAGE, "Envelope without a body")
    return message


class _Decoder:
    def __init__(self, max_payload: int = CLIENT_MAX_PAYLOAD):
        self.max_payload = max_payload
        self._buffer = bytearray()

    def feed(self, data: bytes) -> None:
        self._buffer += data


class StreamDecoder(_Decoder):
    """Splits a byte stream (TCP) into payloads; after a ProtocolError the stream is lost."""

    def next(self) -> bytes | None:
        if len(self._buffer) < HEADER.size:
            return None
        length = check_header(bytes(self._buffer[: HEADER.size]), self.max_payload)
        total = HEADER.size + length + TRAILER.size
        if len(self._buffer) < total:
            return None
        frame = memoryview(self._buffer)[:total]
        try:
            _check_crc(frame, length)
            payload = bytes(frame[HEADER.size : HEADER.size + length])
        finally:
            frame.release()
        del self._buffer[:total]
        return payload


class SerialDecoder(_Decoder):
    """Splits a serial byte stream at zero bytes; a damaged frame costs only itself."""

    def __init__(self, max_payload: int = CLIENT_MAX_PAYLOAD):
        super().__init__(max_payload)
        frame = HEADER.size + max_payload + TRAILER.size
        self._limit = frame + frame // 254 + 2  # COBS adds at most one byte in 254
        self._skipping = False  # dropping an overlong frame up to its delimiter

    def next(self) -> bytes | None:
        while True:
            end = self._buffer.find(b"\0")
            if end < 0:
                if len(self._buffer) > self._limit:
                    self._buffer.clear()
                    self._skipping = True
                    raise ProtocolError(pb.ERROR_CODE_FRAME_TOO_LONG, f"no frame delimiter within {self._limit} bytes")
                return None
            if self._skipping:
                del self._buffer[: end + 1]
                self._skipping = False
                continue
            encoded = bytes(self._buffer[:end])
            del self._buffer[: end + 1]
            if not encoded:
                continue  # idle delimiters
            try:
                frame = cobs.cobs.decode(encoded)
            except cobs.cobs.DecodeError as e:
                raise ProtocolError(pb.ERROR_CODE_BAD_MAGIC, f"COBS: {e}") from e
            return check_frame(frame, self.max_payload)
