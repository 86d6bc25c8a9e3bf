"""The vehicle pose that the NMEA 2000 bus tells, in the project's frames.

NMEA 2000 gives attitude in NED/FRD: heading ψ clockwise from north, pitch θ positive bow up, roll φ
positive starboard down (aerospace Z-Y-X angles), and position as WGS 84 latitude and longitude.
The daemon takes a world ENU pose of a body FLU vehicle (protocol/README.md, "Units and frames").
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping, Sequence

# WGS 84 ellipsoid (NIMA TR8350.2, 3rd ed., table 3.1): semi-major axis (m) and flattening.
WGS84_A = 6378137.0
WGS84_F = 1 / 298.257223563
WGS84_E2 = WGS84_F * (2 - WGS84_F)  # first eccentricity squared


def wrap(angle: float) -> float:
    """`angle` (rad) in (−π, π]."""
    a = math.remainder(angle, 2 * math.pi)
    return math.pi if a == -math.pi else a


def enu_rpy(heading: float, pitch: float, roll: float) -> tuple[float, float, float]:
    """Roll, pitch, yaw (rad, about x, y, z of FLU, as sonarsim.pose3 takes them) of a vehicle whose
    NED/FRD attitude is `heading`, `pitch`, `roll` (rad).

    protocol/README.md: R_ENU←FLU = M · R_NED←FRD · D, with R_NED←FRD = Rz(ψ)·Ry(θ)·Rx(φ). As
    D = diag(1, −1, −1) = Rx(π), D·Rx(φ)·D = Rx(φ), D·Ry(θ)·D = Ry(−θ), D·Rz(ψ)·D = Rz(−ψ); and
    M·D = Rz(π/2). So R_ENU←FLU = Rz(π/2 − ψ)·Ry(−θ)·Rx(φ): each angle maps on its own.
    """
    return roll, -pitch, wrap(math.pi / 2 - heading)


def ned_attitude(rpy: Sequence[float]) -> tuple[float, float, float]:
    """The inverse of enu_rpy: heading, pitch, roll (rad, NED/FRD) from FLU roll, pitch, yaw."""
    roll, pitch, yaw = rpy
    return wrap(math.pi / 2 - yaw) % (2 * math.pi), -pitch, roll


def geodetic_to_enu(lat: float, lon: float, lat0: float, lon0: float) -> tuple[float, float]:
    """East and north (m) of (`lat`, `lon`) in the local tangent plane at (`lat0`, `lon0`) (degrees,
    WGS 84, both on the ellipsoid): geodetic → ECEF → ENU (e.g. Hofmann-Wellenhof et al., GNSS, 2008,
    §5.6.2 and §10.2.2). Exact, not a flat-earth approximation."""

    def ecef(phi: float, lam: float) -> tuple[float, float, float]:
        n = WGS84_A / math.sqrt(1 - WGS84_E2 * math.sin(phi) ** 2)  # prime vertical radius
        return (
            n * math.cos(phi) * math.cos(lam),
            n * math.cos(phi) * math.sin(lam),
            n * (1 - WGS84_E2) * math.sin(phi),
        )

    phi0, lam0 = math.radians(lat0), math.radians(lon0)
    p, o = ecef(math.radians(lat), math.radians(lon)), ecef(phi0, lam0)
    dx, dy, dz = (a - b for a, b in zip(p, o))
    east = -math.sin(lam0) * dx + math.cos(lam0) * dy
    north = -math.sin(phi0) * math.cos(lam0) * dx - math.sin(phi0) * math.sin(lam0) * dy + math.cos(phi0) * dz
    return east, north


def quaternion_rpy(q: Sequence[float]) -> tuple[float, float, float]:
    """Roll, pitch, yaw (rad, Z-Y-X as sonarsim.pose3 builds them) of the unit quaternion (w, x, y, z)."""
    w, x, y, z = q
    return (
        math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)),
        math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x)))),
        math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)),
    )


@dataclass
class VehiclePose:
    """The vehicle's pose as the bus last told it: position in the world (ENU, m) and NED attitude (rad).
    Each PGN updates only the fields it carries and has available; the rest keep their values."""

    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    heading: float = 0.0
    pitch: float = 0.0
    roll: float = 0.0

    def position(self) -> tuple[float, float, float]:
        return self.x, self.y, self.z

    def rpy(self) -> tuple[float, float, float]:
        return enu_rpy(self.heading, self.pitch, self.roll)

    def update(self, pgn: int, fields: Mapping[str, object], origin: tuple[float, float] | None) -> bool:
        """Take one decoded PGN (`fields`: canboat field id → value, rad and degrees, None when not
        available); returns whether the pose changed. `origin`: the (lat, lon) at world x = y = 0, or
        None to ignore positions."""
        before = (self.x, self.y, self.heading, self.pitch, self.roll)

        def number(key: str) -> float | None:
            v = fields.get(key)
            return float(v) if isinstance(v, (int, float)) and math.isfinite(v) else None

        if pgn == 127257:  # Attitude: yaw, pitch, roll (canboat: rad, resolution 1e-4)
            yaw, pitch, roll = number("yaw"), number("pitch"), number("roll")
            if yaw is not None:
                self.heading = yaw % (2 * math.pi)
            if pitch is not None:
                self.pitch = pitch
            if roll is not None:
                self.roll = roll
        elif pgn == 127250:  # Vessel Heading: heading, deviation, variation (rad, 1e-4), reference
            heading = number("heading")
            reference = fields.get("reference")
            if heading is not None and reference in ("True", "Magnetic"):
                if reference == "Magnetic":
                    # True = sensor heading + deviation + variation; either may be unknown, and the
                    # simulated world has no magnetic model, so an unknown one counts as 0.
                    heading += (number("deviation") or 0.0) + (number("variation") or 0.0)
                self.heading = heading % (2 * math.pi)
        elif pgn == 129025 and origin is not None:  # Position, Rapid Update: lat, lon (deg, 1e-7)
            lat, lon = number("latitude"), number("longitude")
            if lat is not None and lon is not None and abs(lat) <= 90 and abs(lon) <= 180:
                self.x, self.y = geodetic_to_enu(lat, lon, *origin)
        return (self.x, self.y, self.heading, self.pitch, self.roll) != before
