"""The frame a client sees: one ping of one sonar, its samples as numpy."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class FirstReturns:
    """Per beam, its first echo (protocol 1.4; an FLS's and an MSIS's frames; an MBES's sounding,
    with its depth): range 0 and confidence 0 where a beam has none."""

    ranges: np.ndarray  # m, along each beam
    intensities: np.ndarray  # echo energy of the return's first bin, linear (as an f32 frame's data)
    confidences: np.ndarray  # 0..1
    depths: np.ndarray | None = None  # m below the sonar (1.5; an MBES's frames), else None


@dataclass(frozen=True)
class Frame:
    """One ping. Angles in radians, ranges in metres (protocol/README.md)."""

    data: np.ndarray  # (beams, bins) float32 echo energy (u8/u16 frames: as sent, see .codes)
    azimuths: np.ndarray  # beam centres, positive to starboard
    ranges: np.ndarray  # bin centres, nearest first
    ping_number: int
    stamp: float  # s, time of transmission
    sound_speed: float  # m/s
    beam_width: float  # horizontal width of each beam
    aperture: float  # vertical (true-elevation) aperture
    bin_length: float  # m
    position: tuple  # sonar in the world (ENU), m
    orientation_wxyz: tuple  # sonar (FLU) in the world
    sonar: str = ""  # the sonar's name; "" in files from --once
    frequency: float = 0.0  # Hz
    codes: np.ndarray | None = field(default=None, compare=False)  # u8/u16/f32_db samples as sent, else None
    first_returns: FirstReturns | None = field(default=None, compare=False)  # None: the frame carries none

    @property
    def beams(self) -> int:
        return self.data.shape[0]

    @property
    def bins(self) -> int:
        return self.data.shape[1]
