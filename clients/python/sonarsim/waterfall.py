"""The waterfall of a side-scan sonar (SSS): its pings, one line each, laid out in metres by how far
the sonar moved.

    fall = Waterfall(client.config("sss"), seabed_z=0.0)
    for frame in client.frames():
        fall.add(frame)
    fall.image                      # (rows, columns) echo energy
    image = waterfall_image(fall)   # BGR uint8, for cv2.imwrite

An SSS frame has two beams, port (azimuth −π/2) and starboard (+π/2), each a line of bins in
slant range (protocol/README.md).

- **Along-track**: row i is i · resolution metres travelled since the first ping. Each ping is
  placed by the distance its sonar moved since the previous ping, in the horizontal plane (the
  frames' sonar poses), so a vehicle that speeds up or slows down does not stretch or squeeze what
  it sees. The rows between two pings take the line of the nearer ping; a ping that lands on the
  row of the one before replaces it.
- **Across-track**: column centres ``across`` in metres from the track, port negative (left),
  starboard positive (right), out to max_range each side. Slant range by default: the bin at
  slant range r is drawn at ±r, the water column included. With ``seabed_z`` (the height, ENU z,
  of a flat seabed), ground range: a ping whose sonar is h = z − seabed_z above it draws slant
  range r at ±√(r² − h²), and the water column (r < h) is left out.

Each column holds the mean of the bins over the slant ranges it spans, each bin weighted by its
overlap, so columns coarser than the bins lose no echo and finer ones repeat their bin; columns
beyond the bins hold no echo (zeros).
"""

from __future__ import annotations

import collections
import itertools
import math

import cv2
import numpy as np

from sonarsim import sonarsim_pb2 as pb
from sonarsim.fan import TEXT_COLOUR, _db_grid, _nice_step, _text
from sonarsim.frame import Frame


class Waterfall:
    def __init__(
        self,
        config: pb.SonarConfig,
        resolution: float | None = None,
        seabed_z: float | None = None,
        keep: float | None = None,
    ):
        """`resolution`: metres per row and per column (default: the config's bin length); `keep`: metres
        of the latest track to hold (default: all of it; a viewer that runs for hours wants a bound)."""
        if config.type != pb.SONAR_TYPE_SSS:
            raise ValueError(f"sonar '{config.name}' is not an SSS (type {config.type})")
        self.resolution = resolution if resolution is not None else (config.max_range - config.min_range) / config.bins
        if not self.resolution > 0:
            raise ValueError(f"resolution must be > 0 m, got {self.resolution}")
        self.swath = config.max_range
        self.seabed_z = seabed_z
        side = math.ceil(self.swath / self.resolution - 1e-9)
        self.across = (np.arange(2 * side, dtype=np.float64) - side + 0.5) * self.resolution
        self.distance = 0.0  # m, along-track position of the latest ping
        self.last: Frame | None = None
        self._rows: collections.deque[np.ndarray] = collections.deque(
            maxlen=None if keep is None else max(1, math.ceil(keep / self.resolution))
        )
        self._first = 0  # rows dropped from the front, for `keep`
        self._row = -1  # the latest ping's row
        self._line: np.ndarray | None = None

    @property
    def image(self) -> np.ndarray:
        """(rows, columns) float32 echo energy; row 0 is the first ping, port on the left."""
        if not self._rows:
            return np.zeros((0, self.across.size), dtype=np.float32)
        return np.stack(self._rows)

    def latest(self, rows: int) -> np.ndarray:
        """The last `rows` rows (fewer if there are fewer), newest first: (rows, columns) float32."""
        if not self._rows:
            return np.zeros((0, self.across.size), dtype=np.float32)
        return np.stack(list(itertools.islice(reversed(self._rows), rows)))

    @property
    def along(self) -> np.ndarray:
        """Row centres: metres along-track from the first ping."""
        return (np.arange(len(self._rows), dtype=np.float64) + self._first) * self.resolution

    def line(self, frame: Frame) -> np.ndarray:
        """One ping across-track: (columns,) float32 energy."""
        if frame.beams != 2:
            raise ValueError(f"an SSS ping has two beams, this one has {frame.beams}")
        ranges = np.asarray(frame.ranges, dtype=np.float64)
        length = frame.bin_length if frame.bin_length > 0 else float(np.mean(np.diff(ranges)))
        edges = ranges[0] - length / 2 + length * np.arange(ranges.size + 1)
        # Each column's edges in distance from the track, then in slant range.
        near = np.abs(self.across) - self.resolution / 2
        far = near + self.resolution
        if self.seabed_z is not None:
            altitude = max(frame.position[2] - self.seabed_z, 0.0)
            near, far = np.hypot(near, altitude), np.hypot(far, altitude)
        port = int(np.argmin(frame.azimuths))
        out = np.empty(self.across.size, dtype=np.float64)
        for beam, columns in ((port, self.across < 0), (1 - port, self.across >= 0)):
            # The bins' running sum at any range, linear within a bin: the overlap-weighted sum.
            total = np.concatenate(([0.0], np.cumsum(frame.data[beam], dtype=np.float64)))
            summed = np.interp(far[columns], edges, total) - np.interp(near[columns], edges, total)
            out[columns] = summed * length / (far[columns] - near[columns])
        return out.astype(np.float32)

    def add(self, frame: Frame) -> None:
        """Places one ping's line by the distance its sonar moved since the previous ping."""
        line = self.line(frame)
        if self.last is not None:
            dx = frame.position[0] - self.last.position[0]
            dy = frame.position[1] - self.last.position[1]
            self.distance += math.hypot(dx, dy)
        row = round(self.distance / self.resolution)
        if row == self._row:
            self._rows[-1] = line
        else:
            gap = row - self._row
            for r in range(self._row + 1, row + 1):
                # The nearer ping's line; the first ping has no earlier one.
                nearer_new = self._line is None or 2 * (r - self._row) > gap
                if len(self._rows) == self._rows.maxlen:
                    self._first += 1
                self._rows.append(line if nearer_new else self._line)
        self._row = row
        self._line = line
        self.last = frame


def waterfall_image(
    fall: Waterfall, size: int = 800, db_range: float = 50.0, labels: bool = True, length: float | None = None
) -> np.ndarray:
    """The latest `length` metres of the waterfall (default: as long as it is wide), BGR uint8:
    newest at the top, port on the left, dB below the peak over `db_range` through
    cv2.COLORMAP_INFERNO; `labels`: across-track metres and a header in a margin."""
    if not db_range > 0:
        raise ValueError(f"db_range must be > 0 dB, got {db_range}")
    columns = fall.across.size
    rows = math.ceil((length if length is not None else 2 * fall.swath) / fall.resolution - 1e-9)
    data = np.zeros((rows, columns), dtype=np.float32)
    image = fall.latest(rows)
    data[: image.shape[0]] = image
    grid = _db_grid(data, db_range)
    margin = max(30, size // 12) if labels else 0
    scale = (size - 2 * margin) / max(rows, columns)
    width, height = max(1, round(columns * scale)), max(1, round(rows * scale))
    body = cv2.resize(grid, (width, height), interpolation=cv2.INTER_AREA if scale < 1 else cv2.INTER_NEAREST)
    body = cv2.applyColorMap(np.clip(body, 0, 255).astype(np.uint8), cv2.COLORMAP_INFERNO)
    if not labels:
        return body
    img = np.zeros((height + 2 * margin, width + 2 * margin, 3), dtype=np.uint8)
    img[margin : margin + height, margin : margin + width] = body
    font = max(0.35, min(1.0, size / 1600))
    step = _nice_step(fall.swath)
    per_metre = width / (columns * fall.resolution)
    for k in range(-int(fall.swath / step + 1e-9), int(fall.swath / step + 1e-9) + 1):
        x = margin + width / 2 + k * step * per_metre
        cv2.line(img, (round(x), margin + height), (round(x), margin + height + 4), TEXT_COLOUR, 1)
        _text(img, f"{abs(k * step):g}", (x, margin + height + 6), font * 0.8, anchor=(0.5, 0))
    _text(img, "port", (margin, margin - 4), font * 0.8, anchor=(0, 1))
    _text(img, "starboard", (margin + width, margin - 4), font * 0.8, anchor=(1, 1))
    sonar = fall.last.sonar if fall.last is not None else ""
    ping = fall.last.ping_number if fall.last is not None else 0
    ground = "ground range" if fall.seabed_z is not None else "slant range"
    _text(
        img,
        f"{sonar}  ping {ping}  {fall.distance:.1f} m along-track  {ground}, m  {db_range:g} dB",
        (6, 6),
        font * 0.8,
        anchor=(0, 0),
    )
    return img
