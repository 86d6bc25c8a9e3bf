"""Frames written by ``sonarsimd --once --out FRAME.npy``.

FRAME.npy holds the data, float32, shape (beams, bins), beam-major; FRAME.npy.json
holds the metadata in SI units (see protocol/README.md).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from sonarsim.frame import Frame


def read_frame(path: str | Path) -> Frame:
    """Read FRAME.npy and its FRAME.npy.json sidecar."""
    path = Path(path)
    meta = json.loads(Path(str(path) + ".json").read_text())
    data = np.load(path, allow_pickle=False)
    if data.dtype != np.float32 or data.shape != tuple(meta["shape"]):
        raise ValueError(f"{path}: expected float32 {tuple(meta['shape'])}, got {data.dtype} {data.shape}")
    pose = meta["sonar_pose"]
    return Frame(
        data=data,
        azimuths=np.asarray(meta["beam_azimuths"], dtype=np.float64),
        ranges=np.asarray(meta["bin_ranges"], dtype=np.float64),
        ping_number=int(meta["ping_number"]),
        stamp=float(meta["timestamp"]),
        sound_speed=float(meta["sound_speed"]),
        frequency=float(meta["frequency"]),
        beam_width=float(meta["beam_width"]),
        aperture=float(meta["aperture"]),
        bin_length=float(meta["bin_length"]),
        position=tuple(pose["position"]),
        orientation_wxyz=tuple(pose["orientation_wxyz"]),
    )
