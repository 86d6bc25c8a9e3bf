"""Recordings: a sonarsim session's frames, losslessly, in a file (``.ssrec``).

A recording is the native TCP framing itself (protocol/README.md; each frame
``'S' 'N' | version | flags | length u32 LE | Envelope | CRC-32C``), the
frames concatenated with nothing between them: first an Envelope holding the
server's ServerInfo (its sonars' configs, scene, version), then one Envelope
holding a SonarFrame per ping, as the server sent it (request_id 0 for
streamed frames). So any StreamDecoder of the protocol, the C++ one
included, reads it, and every field of every frame is kept.

    with Recorder("run.ssrec", client.info) as rec:
        for m in client.frame_messages():
            rec.write(m)
    info, frames = read_recording("run.ssrec")   # frames: iterator of SonarFrame

Damage: a recording cut short while a frame was being written (the recorder
killed, the disk full) ends with a partial frame. :func:`read_recording`
skips it with a :class:`TruncatedRecordingWarning` naming the file and the
byte offset where it starts, after yielding every complete frame before it.
Anything else wrong (bad magic, bad CRC, a payload that is not an Envelope,
an Envelope that is neither ServerInfo first nor SonarFrame after) raises
ValueError naming the file and the byte offset of the frame at fault.
"""

from __future__ import annotations

import os
import warnings
from typing import BinaryIO, Iterator

from sonarsim import sonarsim_pb2 as pb
from sonarsim import wire


class TruncatedRecordingWarning(UserWarning):
    """The recording ends inside a frame; that frame was skipped."""


class Recorder:
    """Writes a recording: ``Recorder(path, server_info)``, then ``.write()`` each frame.

    `server_info` is a ServerInfo message (``Client.info``) or an Envelope
    holding one. Each write is flushed, so a killed recorder loses at most
    the frame it was writing.
    """

    def __init__(self, path: str | os.PathLike, server_info: pb.ServerInfo | pb.Envelope):
        if isinstance(server_info, pb.Envelope):
            if not server_info.HasField("server_info"):
                raise TypeError(
                    "Recorder needs a ServerInfo, got an Envelope of " + str(server_info.WhichOneof("body"))
                )
            envelope = server_info
        elif isinstance(server_info, pb.ServerInfo):
            envelope = pb.Envelope()
            envelope.server_info.CopyFrom(server_info)
        else:
            raise TypeError(f"Recorder needs a ServerInfo, got {type(server_info).__name__}")
        self.path = os.fspath(path)
        self.frames = 0
        self.bytes = 0
        self._file: BinaryIO = open(self.path, "wb")
        self._put(wire.encode_frame(envelope))

    def __enter__(self) -> "Recorder":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _put(self, data: bytes) -> None:
        self._file.write(data)
        self._file.flush()
        self.bytes += len(data)

    def write(self, message: pb.Envelope | pb.SonarFrame | bytes) -> None:
        """Append one frame: an Envelope holding a SonarFrame (as received, request_id kept),
        a SonarFrame (wrapped in an Envelope with request_id 0), or one complete wire frame's bytes."""
        if isinstance(message, (bytes, bytearray, memoryview)):
            data = bytes(message)
            envelope = wire.parse_envelope(wire.check_frame(data))  # checks it is a whole, valid frame
            if not envelope.HasField("sonar_frame"):
                raise ValueError(f"a recording holds SonarFrames, not {envelope.WhichOneof('body')}")
        elif isinstance(message, pb.Envelope):
            if not message.HasField("sonar_frame"):
                raise ValueError(f"a recording holds SonarFrames, not {message.WhichOneof('body')}")
            data = wire.encode_frame(message)
        elif isinstance(message, pb.SonarFrame):
            envelope = pb.Envelope()
            envelope.sonar_frame.CopyFrom(message)
            data = wire.encode_frame(envelope)
        else:
            raise TypeError(f"cannot record a {type(message).__name__}")
        self._put(data)
        self.frames += 1

    def close(self) -> None:
        if not self._file.closed:
            self._file.close()


def iter_frames(path: str | os.PathLike) -> Iterator[tuple[int, bytes, pb.Envelope]]:
    """Every complete frame of a file: (byte offset, the frame's bytes, its Envelope).

    A partial frame at the end is skipped with a TruncatedRecordingWarning;
    other damage raises ValueError (see the module's docstring).
    """
    path = os.fspath(path)
    with open(path, "rb") as f:
        offset = 0
        while True:
            header = f.read(wire.HEADER.size)
            if not header:
                return
            where = f"{path}: frame at byte {offset}"
            if len(header) < wire.HEADER.size:
                warnings.warn(
                    TruncatedRecordingWarning(
                        f"{where}: the file ends {len(header)} bytes into a frame header; skipped"
                    ),
                    stacklevel=2,
                )
                return
            try:
                length = wire.check_header(header, wire.CLIENT_MAX_PAYLOAD)
            except wire.ProtocolError as e:
                raise ValueError(f"{where}: {e}") from None
            rest = f.read(length + wire.TRAILER.size)
            if len(rest) < length + wire.TRAILER.size:
                warnings.warn(
                    TruncatedRecordingWarning(
                        f"{where}: the file ends {wire.HEADER.size + len(rest)} bytes into a frame of "
                        f"{wire.HEADER.size + length + wire.TRAILER.size} bytes (cut short while recording?); skipped"
                    ),
                    stacklevel=2,
                )
                return
            frame = header + rest
            try:
                envelope = wire.parse_envelope(wire.check_frame(frame))
            except wire.ProtocolError as e:
                raise ValueError(f"{where}: {e}") from None
            yield offset, frame, envelope
            offset += len(frame)


def iter_recording(path: str | os.PathLike) -> Iterator[tuple[int, bytes, pb.Envelope]]:
    """A recording's frames, checked: first the ServerInfo's, then each SonarFrame's (byte offset, the
    frame's bytes, its Envelope), read lazily, in order.

    Raises ValueError when the file is empty, does not start with a
    ServerInfo or holds anything but SonarFrames after it; a partial frame at
    the end is skipped with a TruncatedRecordingWarning (see the module's docstring).
    """
    path = os.fspath(path)
    first = True
    for offset, data, envelope in iter_frames(path):
        if first:
            if not envelope.HasField("server_info"):
                raise ValueError(
                    f"{path}: frame at byte 0 holds {envelope.WhichOneof('body')}, not the "
                    "ServerInfo a recording starts with"
                )
            first = False
        elif not envelope.HasField("sonar_frame"):
            raise ValueError(f"{path}: frame at byte {offset} holds {envelope.WhichOneof('body')}, " "not a SonarFrame")
        yield offset, data, envelope
    if first:
        raise ValueError(f"{path}: empty recording (no ServerInfo)")


def read_recording(path: str | os.PathLike) -> tuple[pb.ServerInfo, Iterator[pb.SonarFrame]]:
    """The recording's ServerInfo, and an iterator over its SonarFrames (read lazily, in order).

    Raises ValueError at once if the file does not start with a ServerInfo.
    """
    frames = iter_recording(path)
    _, _, first = next(frames)  # raises the ValueError of an empty recording itself
    return first.server_info, (envelope.sonar_frame for _, _, envelope in frames)
