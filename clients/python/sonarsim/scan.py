"""The scan of a mechanical scanning sonar (MSIS): its one-beam pings, one per head angle, as one
many-beam Frame that :func:`sonarsim.fan.fan_image` draws.

    scan = Scan(client.config("msis"))
    for frame in client.frames():
        image = fan_image(scan.add(frame))

The scan has a slot per head position of its SonarConfig (protocol/README.md): continuous, a full
circle from sector_start in steps of `step`; sector, sector_start to the last whole step before
sector_stop. Each ping fills the slot nearest its azimuth and stays until the head comes round
again; slots not yet pinged hold no echo (zeros).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from sonarsim import sonarsim_pb2 as pb
from sonarsim.frame import Frame

_EPS = 1e-9  # relative slack for "a whole number of steps", as the daemon's ScanSchedule


class Scan:
    def __init__(self, config: pb.SonarConfig):
        if config.type != pb.SONAR_TYPE_MSIS:
            raise ValueError(f"sonar '{config.name}' is not an MSIS (type {config.type})")
        self.step = config.step
        self.start = config.sector_start
        self.continuous = config.scan_mode != pb.SCAN_MODE_SECTOR
        if self.continuous:
            self.slots = math.ceil(2 * math.pi / self.step * (1 - _EPS))
        else:
            self.slots = int(math.floor((config.sector_stop - self.start) / self.step + _EPS)) + 1
        self.azimuths = self.start + self.step * np.arange(self.slots, dtype=np.float64)
        self.lines: np.ndarray | None = None
        self.filled = np.zeros(self.slots, dtype=bool)
        self.last: Frame | None = None

    @property
    def complete(self) -> bool:
        """Whether every slot holds a ping: a whole turn (or sweep) seen, even where frames were dropped."""
        return bool(self.filled.all())

    def slot(self, azimuth: float) -> int:
        """The slot of a ping at `azimuth` (rad, + starboard)."""
        offset = math.remainder(azimuth - self.start, 2 * math.pi)
        if self.continuous:
            return round((offset % (2 * math.pi)) / self.step) % self.slots
        return min(max(round(offset / self.step), 0), self.slots - 1)

    def add(self, frame: Frame) -> Frame:
        """Takes one ping; returns the scan so far, with the ping's pose, stamp and number."""
        if frame.beams != 1:
            raise ValueError(f"an MSIS ping has one beam, this one has {frame.beams}")
        if self.lines is None or self.lines.shape[1] != frame.bins:
            self.lines = np.zeros((self.slots, frame.bins), dtype=np.float32)  # new ranges: a new scan
            self.filled[:] = False
        slot = self.slot(float(frame.azimuths[0]))
        self.lines[slot] = frame.data[0]
        self.filled[slot] = True
        self.last = frame
        return dataclasses.replace(
            frame, data=self.lines.copy(), azimuths=self.azimuths.copy(), beam_width=self.step, codes=None
        )
