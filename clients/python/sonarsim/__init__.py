"""Thin Python client for sonarsim, the headless sonar simulator.

``Client`` speaks the native protocol (protocol/README.md) over TCP or a
serial line; ``read_frame`` reads the files ``sonarsimd --once`` writes.
"""

from sonarsim.client import Client, ServerError, decode_frame, pose3
from sonarsim.frame import FirstReturns, Frame
from sonarsim.frame_file import read_frame
from sonarsim.wire import ProtocolError

__all__ = ["Client", "FirstReturns", "Frame", "ProtocolError", "ServerError", "decode_frame", "pose3", "read_frame"]
