"""Frames written by ``sonarsimd --once --out FRAME.npy``.

FRAME.npy holds the data, float32, shape (beams, bins), beam-major; FRAME.npy.json
holds the metadata in SI units (see protocol/README.md).
"""

from __future__ import annotations

import json
import math
import os
import tokenize
from pathlib import Path

import numpy as np

from sonarsim.frame import Frame


def read_frame(path: str | Path) -> Frame:
    """Read FRAME.npy and its FRAME.npy.json sidecar.

    A damaged or mismatched pair raises ValueError naming the file (a missing one, OSError).
    """
    path = Path(path)
    sidecar = Path(str(path) + ".json")
    try:
        meta = json.loads(sidecar.read_text())
        shape = tuple(int(n) for n in meta["shape"])
        pose = meta["sonar_pose"]
        fields = dict(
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
    except (ValueError, KeyError, TypeError, OverflowError) as e:  # JSON's errors are ValueErrors
        raise ValueError(f"{sidecar}: not a frame's metadata ({type(e).__name__}: {e})") from None
    if len(shape) != 2:
        raise ValueError(f"{sidecar}: shape {list(shape)} is not [beams, bins]")
    return Frame(data=_read_samples(path, shape), **fields)


def _read_samples(path: Path, shape: tuple[int, int]) -> np.ndarray:
    """FRAME.npy's float32 array of `shape`; its header is checked before any sample is read,
    so a damaged header cannot ask for more memory than the file holds."""
    with open(path, "rb") as f:
        try:
            version = np.lib.format.read_magic(f)
            read_header = (
                np.lib.format.read_array_header_1_0 if version == (1, 0) else np.lib.format.read_array_header_2_0
            )
            stored, fortran_order, dtype = read_header(f)
        # numpy's header parsing; TypeError: a header dict whose keys it cannot sort (b'' and '')
        except (ValueError, EOFError, SyntaxError, TypeError, tokenize.TokenError) as e:
            raise ValueError(f"{path}: not a .npy file ({type(e).__name__}: {e})") from None
        if dtype != np.float32 or stored != shape or fortran_order:
            raise ValueError(
                f"{path}: expected float32 {shape}, got {dtype} {stored}"
                f"{' in Fortran order' if fortran_order else ''}"
            )
        count = math.prod(shape)
        left = os.fstat(f.fileno()).st_size - f.tell()
        if left != count * 4:
            raise ValueError(f"{path}: {left} bytes of samples, expected {count * 4} for {shape}")
        return np.fromfile(f, dtype=np.float32, count=count).reshape(shape)
