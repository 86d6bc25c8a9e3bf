"""Fan images of sonar frames: the polar beam × bin grid drawn in Cartesian.

    image = sonarsim.fan.fan_image(frame)        # BGR uint8, for cv2.imwrite

Conventions (those of ``sonarsimd --once --out x.png``): forward is up,
starboard is right; a pixel's intensity is its energy in dB below the
frame's peak over ``db_range`` dB, through ``cv2.COLORMAP_INFERNO``; zero
energy (and anything ``db_range`` or more below the peak) gets the darkest
colour of the map, which is not black; pixels outside the fan are exactly
black (0, 0, 0).

Geometry (see :func:`fan_layout`): the fan spans the beam edges
``azimuths[0] - beam_width/2 .. azimuths[-1] + beam_width/2`` and the bin
edges ``ranges[0] - bin_length/2 .. ranges[-1] + bin_length/2``. Its
bounding box in units of the maximum range (the apex included; for a field
of view over 180° the whole circle, so the apex is at the centre) is scaled
to ``size - 2 * margin`` pixels along its longer side and centred in the
image, whose sides are that box rounded up, plus ``margin`` on every side,
rounded up to even numbers (for video codecs). ``margin`` defaults to
``max(30, size // 12)`` with labels and 0 without.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from sonarsim.frame import Frame

BACKGROUND = (0, 0, 0)
GRID_COLOUR = (200, 200, 200)
TEXT_COLOUR = (230, 230, 230)
_FONT = cv2.FONT_HERSHEY_SIMPLEX


@dataclass(frozen=True)
class FanLayout:
    """Where a frame's fan lies in its image. Pixel (col, row) spans [col, col+1) × [row, row+1)."""

    width: int
    height: int
    apex: tuple  # (x, y) in pixels, continuous coordinates
    pixels_per_metre: float
    az_min: float  # rad, port edge of the fan
    az_max: float  # rad, starboard edge
    r_min: float  # m, near edge
    r_max: float  # m, far edge
    margin: int

    def pixel(self, range_m: float, azimuth: float) -> tuple:
        """Continuous image coordinates of a point at `range_m`, `azimuth` (rad, + starboard)."""
        k = self.pixels_per_metre
        return (self.apex[0] + range_m * k * math.sin(azimuth), self.apex[1] - range_m * k * math.cos(azimuth))


def _edges(frame: Frame) -> tuple:
    az = np.asarray(frame.azimuths, dtype=np.float64)
    rg = np.asarray(frame.ranges, dtype=np.float64)
    if az.size == 0 or rg.size == 0:
        raise ValueError("fan image of a frame without beams or bins")
    bw = frame.beam_width
    if not bw > 0:
        bw = float(np.mean(np.diff(az))) if az.size > 1 else 0.0
    bl = frame.bin_length
    if not bl > 0:
        bl = float(np.mean(np.diff(rg))) if rg.size > 1 else 0.0
    a0, a1 = float(az[0]) - bw / 2, float(az[-1]) + bw / 2
    if a1 - a0 > 2 * math.pi:  # rounding of a 360° fan's beam width
        c = (a0 + a1) / 2
        a0, a1 = c - math.pi, c + math.pi
    return a0, a1, max(0.0, float(rg[0]) - bl / 2), float(rg[-1]) + bl / 2


def fan_layout(frame: Frame, size: int = 800, labels: bool = True, margin: int | None = None) -> FanLayout:
    """The image size and the fan's place in it, as :func:`fan_image` draws it."""
    a0, a1, r0, r1 = _edges(frame)
    if margin is None:
        margin = max(30, size // 12) if labels else 0
    if a1 - a0 > math.pi:
        x_min, x_max, y_min, y_max = -1.0, 1.0, -1.0, 1.0
    else:
        angles = [a0, a1] + [q * math.pi / 2 for q in range(-8, 9) if a0 < q * math.pi / 2 < a1]
        xs = [0.0] + [math.sin(a) for a in angles]
        ys = [0.0] + [math.cos(a) for a in angles]
        x_min, x_max, y_min, y_max = min(xs), max(xs), min(ys), max(ys)
    span = max(x_max - x_min, y_max - y_min, 1e-9)
    s = (size - 2 * margin) / span  # pixels per max range
    if s <= 0:
        raise ValueError(f"size {size} leaves no room inside a margin of {margin}")
    width = math.ceil((x_max - x_min) * s - 1e-6) + 2 * margin
    height = math.ceil((y_max - y_min) * s - 1e-6) + 2 * margin
    width, height = width + width % 2, height + height % 2
    apex = (width / 2 - (x_max + x_min) / 2 * s, height / 2 + (y_max + y_min) / 2 * s)
    return FanLayout(width, height, apex, s / r1, a0, a1, r0, r1, margin)


def _db_grid(data: np.ndarray, db_range: float) -> np.ndarray:
    """0..255 (float32): energy in dB below the peak, mapped over db_range."""
    data = np.asarray(data, dtype=np.float64)
    peak = float(data.max()) if data.size else 0.0
    out = np.zeros(data.shape, dtype=np.float32)
    if peak > 0:
        positive = data > 0
        rel = 10.0 * np.log10(data[positive] / peak)
        out[positive] = 255.0 * np.clip(1.0 + rel / db_range, 0.0, 1.0)
    return out


def _nice_step(span: float, steps=(1, 2, 2.5, 5), most: int = 6) -> float:
    if span <= 0:
        return 1.0
    exp = 10 ** math.floor(math.log10(span))
    for scale in (exp / 10, exp, exp * 10):
        for st in steps:
            if span / (st * scale) <= most:
                return st * scale
    return span


def _fmt(v: float) -> str:
    return f"{v:g}"


def _text(img, text, xy, scale, anchor=(0.5, 0.5)):
    (w, h), base = cv2.getTextSize(text, _FONT, scale, 1)
    x = int(round(xy[0] - anchor[0] * w))
    y = int(round(xy[1] - anchor[1] * h + h))  # putText's origin is the baseline
    cv2.putText(img, text, (x, y), _FONT, scale, TEXT_COLOUR, 1, cv2.LINE_AA)
    return x, y, w, h


def _degrees_label(img, deg: float, xy, scale):
    x, y, w, h = _text(img, _fmt(deg), (xy[0] - 2, xy[1]), scale)
    r = max(1, int(round(h / 5)))
    cv2.circle(img, (x + w + r + 1, y - h + r), r, TEXT_COLOUR, 1, cv2.LINE_AA)


def fan_image(
    frame: Frame,
    size: int = 800,
    db_range: float = 50.0,
    rings: bool = True,
    labels: bool = True,
    margin: int | None = None,
) -> np.ndarray:
    """The frame as a fan, BGR uint8 (height, width, 3); see the module's docstring for the geometry.

    `rings`: range rings and bearing lines; `labels`: their values (m, deg)
    and a header with the sonar, ping number and stamp, in the margin.
    A pure function of the frame and the arguments.
    """
    if not db_range > 0:
        raise ValueError(f"db_range must be > 0 dB, got {db_range}")
    lay = fan_layout(frame, size, labels, margin)
    a0, a1, r0, r1 = lay.az_min, lay.az_max, lay.r_min, lay.r_max
    k = lay.pixels_per_metre
    az = np.asarray(frame.azimuths, dtype=np.float64)
    rg = np.asarray(frame.ranges, dtype=np.float64)

    cols = (np.arange(lay.width, dtype=np.float64) + 0.5 - lay.apex[0]) / k  # m to starboard
    rows = (lay.apex[1] - np.arange(lay.height, dtype=np.float64) - 0.5) / k  # m forward
    east, north = np.meshgrid(cols, rows)
    r = np.hypot(east, north)
    a = np.arctan2(east, north)
    centre = (a0 + a1) / 2
    da = np.mod(a - centre + np.pi, 2 * np.pi) - np.pi
    inside = (r >= r0) & (r <= r1) & (np.abs(da) <= (a1 - a0) / 2 + 1e-12)
    a = centre + da
    beam = np.interp(a, az, np.arange(az.size, dtype=np.float64)) if az.size > 1 else np.zeros_like(a)
    bin_ = np.interp(r, rg, np.arange(rg.size, dtype=np.float64)) if rg.size > 1 else np.zeros_like(r)
    map_x = np.where(inside, bin_, -10.0).astype(np.float32)
    map_y = np.where(inside, beam, -10.0).astype(np.float32)

    grid = _db_grid(frame.data, db_range)
    fan = cv2.remap(grid, map_x, map_y, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    img = cv2.applyColorMap(np.clip(fan, 0, 255).astype(np.uint8), cv2.COLORMAP_INFERNO)
    img[~inside] = BACKGROUND

    full = a1 - a0 >= 2 * math.pi - 1e-6
    font = max(0.35, min(1.0, size / 1600))
    shift = 4  # sub-pixel bits for the drawing calls
    one = 1 << shift

    def fix(p):
        return (int(round(p[0] * one)), int(round(p[1] * one)))

    if rings:
        step = _nice_step(r1)
        ring_ranges = [step * i for i in range(1, int(r1 / step + 1e-9) + 1) if step * i > r0]
        for rr in ring_ranges:
            centre_px = fix(lay.apex)
            axes = (int(round(rr * k * one)), int(round(rr * k * one)))
            cv2.ellipse(
                img,
                centre_px,
                axes,
                0,
                math.degrees(a0) - 90,
                math.degrees(a1) - 90,
                GRID_COLOUR,
                1,
                cv2.LINE_AA,
                shift,
            )
        span_deg = math.degrees(a1 - a0)
        bstep = math.radians(next((st for st in (1, 2, 5, 10, 15, 30, 45, 60, 90) if span_deg / st <= 6), 90))
        first = math.ceil((a0 - 1e-9) / bstep)
        bearings = []
        i = first
        while i * bstep <= a1 + 1e-9:
            b = i * bstep
            if not (full and b > a0 + 2 * math.pi - 1e-6 - bstep / 2 and b >= a1 - 1e-9):
                bearings.append(b)
            i += 1
        if not full:
            bearings = sorted(set([round(b, 12) for b in bearings] + [a0, a1]))
        for b in bearings:
            cv2.line(img, fix(lay.pixel(r0, b)), fix(lay.pixel(r1, b)), GRID_COLOUR, 1, cv2.LINE_AA, shift)
        if labels:
            gap = 8 + 10 * font
            for rr in ring_ranges:
                if full:
                    x, y = lay.pixel(rr, 0.0)
                    _text(img, f"{_fmt(rr)} m", (x + 4, y - 4), font * 0.8, anchor=(0, 1))
                else:
                    x, y = lay.pixel(rr, a1)
                    nx, ny = math.sin(a1 + math.pi / 2), -math.cos(a1 + math.pi / 2)
                    _text(
                        img,
                        f"{_fmt(rr)} m",
                        (x + nx * gap, y + ny * gap),
                        font * 0.8,
                        anchor=(0.5 - 0.5 * nx, 0.5 - 0.5 * ny),
                    )
            for b in bearings:
                if not full and b not in (a0, a1) and (b - a0 < bstep / 3 or a1 - b < bstep / 3):
                    continue  # too close to an edge's label
                deg = math.degrees(math.remainder(b, 2 * math.pi))
                x, y = lay.pixel(r1 + 1.6 * gap / k, b)
                _degrees_label(img, round(deg, 1), (x, y), font * 0.8)
    if labels:
        head = f"{frame.sonar}  ping {frame.ping_number}  t={frame.stamp:.3f} s  {db_range:g} dB"
        _text(img, head, (6, 6), font * 0.8, anchor=(0, 0))
    return img
