"""The Python client's fuzz targets: what each does with its bytes, and what counts as a bug.

Each atheris script (fuzz_py_<name>.py, target py_<name>) calls the function <name>;
tests/fuzz/test_regressions.py replays the seed corpora and every
crash found through the same functions, without atheris. A decoder's
documented refusal (wire.ProtocolError, ValueError) is caught here: bad
input must get exactly that. Any other exception escaping, or a broken
invariant (Violation), is a bug.
"""

from __future__ import annotations

import atexit
import shutil
import tempfile
import warnings
from pathlib import Path

import numpy as np
from google.protobuf.message import DecodeError
from sonarsim import sonarsim_pb2 as pb
from sonarsim import wire as sonarsim_wire  # the module; wire() is a target
from sonarsim.client import decode_frame
from sonarsim.frame_file import read_frame
from sonarsim.recording import TruncatedRecordingWarning, iter_recording

_SCRATCH = Path(tempfile.mkdtemp(prefix="sonarsim-fuzz-"))
atexit.register(shutil.rmtree, _SCRATCH, ignore_errors=True)


class Violation(AssertionError):
    """An invariant of a decoder that bytes broke."""


def require(ok: bool, what: str) -> None:
    if not ok:
        raise Violation(what)


def _decode_stream(decoder, data: bytes, chunk: int, stop_at_error: bool) -> list:
    """Each frame's payload, or its error's code, as `decoder` makes them of `data` fed in pieces."""
    out = []
    for at in range(0, len(data), chunk or len(data) + 1):
        decoder.feed(data[at : at + (chunk or len(data))])
        while True:
            try:
                payload = decoder.next()
            except sonarsim_wire.ProtocolError as e:
                out.append(e.code)
                if stop_at_error:  # a TCP stream that lost sync is closed
                    return out
                continue
            if payload is None:
                break
            out.append(payload)
    return out


def wire(data: bytes) -> None:
    """Input: a TCP byte stream, taken also as a serial line."""
    for limit in (sonarsim_wire.SERVER_MAX_PAYLOAD, sonarsim_wire.CLIENT_MAX_PAYLOAD):
        tcp = _decode_stream(sonarsim_wire.StreamDecoder(limit), data, 0, True)
        require(
            _decode_stream(sonarsim_wire.StreamDecoder(limit), data, 1, True) == tcp,
            "TCP framing depends on how the bytes were split",
        )
        serial = _decode_stream(sonarsim_wire.SerialDecoder(limit), data, 0, False)
        require(
            _decode_stream(sonarsim_wire.SerialDecoder(limit), data, 1, False) == serial,
            "serial framing depends on how the bytes were split",
        )
        for payload in tcp + serial:
            if isinstance(payload, bytes):
                try:
                    message = sonarsim_wire.parse_envelope(payload)
                except sonarsim_wire.ProtocolError:
                    continue
                again = sonarsim_wire.parse_envelope(sonarsim_wire.check_frame(sonarsim_wire.encode_frame(message)))
                require(again == message, "an Envelope changed through encode_frame")


def sonar_frame(data: bytes) -> None:
    """Input: a SonarFrame message's bytes."""
    message = pb.SonarFrame()
    try:
        message.ParseFromString(data)
    except DecodeError:
        return  # not a SonarFrame: parse_envelope's refusal, fuzzed by wire()
    try:
        frame = decode_frame(message)
    except sonarsim_wire.ProtocolError:
        return
    require(
        frame.data.shape == (message.beams, message.bins) and frame.data.dtype == np.float32,
        "a decoded frame's data is not float32 beams × bins",
    )


def recording(data: bytes) -> None:
    """Input: a recording file (.ssrec)."""
    path = _SCRATCH / "run.ssrec"
    path.write_bytes(data)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TruncatedRecordingWarning)
        try:
            for _, frame, envelope in iter_recording(path):
                require(
                    sonarsim_wire.parse_envelope(sonarsim_wire.check_frame(frame)) == envelope,
                    "a recording's frame does not decode to its Envelope",
                )
        except ValueError:
            return


def frame_file(data: bytes) -> None:
    """Input: a FRAME.npy.json sidecar's text, a zero byte, then FRAME.npy's bytes."""
    sidecar, _, npy = data.partition(b"\0")
    path = _SCRATCH / "frame.npy"
    path.write_bytes(npy)
    Path(str(path) + ".json").write_bytes(sidecar)
    try:
        frame = read_frame(path)
    except ValueError:
        return
    require(frame.data.dtype == np.float32 and frame.data.ndim == 2, "a frame file's data is not float32 beams × bins")
