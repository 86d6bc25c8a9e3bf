"""Thin Python client for sonarsim: read the frames the daemon writes."""

from sonarsim.frame_file import Frame, read_frame

__all__ = ["Frame", "read_frame"]
