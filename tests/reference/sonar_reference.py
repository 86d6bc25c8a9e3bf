"""A brute-force ray-traced forward-looking sonar: the reference the renderer is measured against.

It shares no code with the renderer. Its inputs are the scene's triangles as the daemon exports them
(``sonarsimd --export-scene``), the frame's own geometry (sonar pose, beam azimuths, bins) and the
formulas of server/src/acoustics/MODEL.md; Embree (PyPI embreex) finds the first hit of each ray.

Each beam's field, its azimuth span times the vertical aperture in true elevation, is cut into
n_az × n_el cells of equal angle. One ray goes through each cell's centre and carries the cell's
exact solid angle, Δaz (sin el₁ − sin el₀); a hit on a surface seen at incidence ψ (to the normal
the renderer shades with: the exported vertex normals, interpolated at the hit) returns
σ(ψ) dΩ / cos ψ (MODEL.md, "Backscatter" and "Materials"). Two more rays, through the cell's lower
and upper elevation edges (shared with the neighbouring cells), give the ranges the cell spans: when
one smooth surface spans the cell (the centre's range lies on the chord of the edges') the energy is
spread evenly between them, else it goes to the bin of the centre's range. With the default terms
(absorption on, 20 log TVG, no gain) the model's range factor is exactly 1, so this is the frame.
As the cells shrink, the sum converges to the integral of the echo over the field; accuracy.py
shows how fast.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from embreex import rtcore_scene
from embreex.mesh_construction import TriangleMesh

# MODEL.md, "Materials": the water's density (EOS-80, 10 °C, 35 ppt, surface).
WATER_DENSITY = 1026.95


@dataclass(frozen=True)
class Surface:
    """One surface's backscatter law (MODEL.md, "Materials")."""

    mu: float  # Lambert μ of the diffuse part
    reflection: float  # R, normal-incidence reflection coefficient
    roughness: float  # δ, RMS facet slope in rad; 0: no facet term

    @staticmethod
    def from_json(entry: dict, sound_speed: float) -> "Surface":
        r = 0.0
        if entry["density"] is not None and entry["sound_speed"] is not None:
            z = entry["density"] * entry["sound_speed"]
            zw = WATER_DENSITY * sound_speed
            r = (z - zw) / (z + zw)
        mu = entry["lambert_mu"] if entry["lambert_mu"] is not None else r * r
        return Surface(mu=mu, reflection=r, roughness=entry["roughness"])

    def patch_energy(self, cos_psi: np.ndarray, solid_angle: np.ndarray) -> np.ndarray:
        """σ(ψ) dΩ / cos ψ with σ = μ cos²ψ + R²/(8π δ² cos⁴ψ) exp(−tan²ψ / 2δ²)."""
        energy = self.mu * cos_psi * solid_angle
        if self.roughness > 0.0:
            c = np.maximum(cos_psi, 1e-12)
            tan2 = (1.0 - c * c) / (c * c)
            d2 = self.roughness**2
            facet = self.reflection**2 / (8 * math.pi * d2 * c**4) * np.exp(-tan2 / (2 * d2))
            energy = energy + np.where(cos_psi > 0, facet * solid_angle / c, 0.0)
        return energy


@dataclass(frozen=True)
class FrameGeometry:
    """What a frame says of itself: where the sonar is and how its beams and bins lie."""

    position: tuple[float, float, float]  # ENU, m
    orientation_wxyz: tuple[float, float, float, float]  # sonar (FLU) in the world
    azimuth_edges: np.ndarray  # beams + 1 edges, rad, + to starboard
    aperture: float  # rad, vertical, true elevation
    min_range: float
    bin_length: float
    bins: int

    @staticmethod
    def of(frame) -> "FrameGeometry":
        """From a sonarsim.Frame: beams are contiguous, each as wide as its spacing."""
        az = np.asarray(frame.azimuths, dtype=np.float64)
        spacing = (az[-1] - az[0]) / (len(az) - 1) if len(az) > 1 else frame.beam_width
        edges = np.concatenate([az - spacing / 2, [az[-1] + spacing / 2]])
        ranges = np.asarray(frame.ranges, dtype=np.float64)
        return FrameGeometry(
            position=tuple(frame.position),
            orientation_wxyz=tuple(frame.orientation_wxyz),
            azimuth_edges=edges,
            aperture=frame.aperture,
            min_range=float(ranges[0] - frame.bin_length / 2),
            bin_length=frame.bin_length,
            bins=len(ranges),
        )


def rotation(wxyz) -> np.ndarray:
    w, x, y, z = wxyz
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


class Reference:
    """The scene in Embree, placed relative to one sonar position so that float32 keeps millimetres
    at any world coordinate (the scene is re-centred when the sonar moves more than 1 km)."""

    def __init__(self, prefix: Path | str, sound_speed: float):
        prefix = str(prefix)
        self.triangles = np.load(prefix + ".triangles.npy")
        self.vertex_normals = np.load(prefix + ".normals.npy")
        self.surface_of = np.load(prefix + ".surfaces.npy")
        with open(prefix + ".surfaces.json") as f:
            self.surfaces = [Surface.from_json(e, sound_speed) for e in json.load(f)]
        self.origin = None
        self.scene = None

    def _centre(self, position: np.ndarray) -> None:
        if self.origin is not None and np.abs(position - self.origin).max() < 1e3:
            return
        self.origin = position.copy()
        self.scene = rtcore_scene.EmbreeScene()
        TriangleMesh(self.scene, (self.triangles - self.origin).astype(np.float32))

    def frame(self, g: FrameGeometry, n_az: int, n_el: int) -> np.ndarray:
        """The (beams, bins) echo energy, from n_az × n_el cells a beam."""
        position = np.asarray(g.position, dtype=np.float64)
        self._centre(position)
        offset = (position - self.origin).astype(np.float32)
        rot = rotation(g.orientation_wxyz)
        beams = len(g.azimuth_edges) - 1
        el_edges = np.linspace(-g.aperture / 2, g.aperture / 2, n_el + 1)
        el = 0.5 * (el_edges[:-1] + el_edges[1:])
        d_sin = np.diff(np.sin(el_edges))
        out = np.zeros((beams, g.bins))
        for b in range(beams):
            a_edges = np.linspace(g.azimuth_edges[b], g.azimuth_edges[b + 1], n_az + 1)
            az = 0.5 * (a_edges[:-1] + a_edges[1:])
            omega = np.outer(np.diff(a_edges), d_sin)
            centre = self._trace(az, el, rot, offset)
            edge = self._trace(az, el_edges, rot, offset)
            out[b] = self._bin(centre, edge, omega, g)
        return out

    def _trace(self, az: np.ndarray, el: np.ndarray, rot: np.ndarray, offset: np.ndarray) -> dict:
        A, E = np.meshgrid(az, el, indexing="ij")
        # FLU: forward, port, up; azimuth is positive to starboard.
        flu = np.stack([np.cos(E) * np.cos(A), -np.cos(E) * np.sin(A), np.sin(E)], axis=-1).reshape(-1, 3)
        dirs = flu @ rot.T
        origins = np.broadcast_to(offset, dirs.shape).astype(np.float32)
        hit = self.scene.run(origins, dirs.astype(np.float32), output=1)
        shape = A.shape
        return {
            "prim": hit["primID"].reshape(shape),
            "range": hit["tfar"].astype(np.float64).reshape(shape),
            "u": hit["u"].astype(np.float64).reshape(shape),
            "v": hit["v"].astype(np.float64).reshape(shape),
            "dirs": dirs.reshape(*shape, 3),
        }

    def _bin(self, centre: dict, edge: dict, omega: np.ndarray, g: FrameGeometry) -> np.ndarray:
        """Each hit cell's energy, spread evenly over the ranges between its two elevation edges when
        one smooth surface spans the cell, else put at the centre's range."""
        prim = centre["prim"]
        ok = prim >= 0
        p = prim[ok]
        # The normal the renderer shades with: the vertex normals, interpolated at the hit.
        u, v = centre["u"][ok][:, None], centre["v"][ok][:, None]
        n = (1 - u - v) * self.vertex_normals[p, 0] + u * self.vertex_normals[p, 1] + v * self.vertex_normals[p, 2]
        n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-30)
        cos_psi = np.abs(np.einsum("ij,ij->i", n, centre["dirs"][ok]))
        energy = np.zeros(len(p))
        surfaces = self.surface_of[p]
        for i, surface in enumerate(self.surfaces):
            m = surfaces == i
            energy[m] = surface.patch_energy(cos_psi[m], omega[ok][m])
        r = centre["range"][ok]
        lo_prim, hi_prim = edge["prim"][:, :-1][ok], edge["prim"][:, 1:][ok]
        r0, r1 = edge["range"][:, :-1][ok], edge["range"][:, 1:][ok]
        # One smooth surface across the cell: both edges hit, and the centre lies on the chord between
        # them (a silhouette or a step breaks that; a crease between two facets of a mesh does not).
        smooth = (lo_prim >= 0) & (hi_prim >= 0) & (np.abs(r0 + r1 - 2 * r) <= 0.25 * np.abs(r1 - r0) + 1e-6 * r)
        start = np.where(smooth, np.minimum(r0, r1), r)
        stop = np.where(smooth, np.maximum(r0, r1), r)
        return spread(start, stop, energy, g.min_range, g.bin_length, g.bins)


def spread(
    start: np.ndarray, stop: np.ndarray, energy: np.ndarray, min_range: float, bin_length: float, bins: int
) -> np.ndarray:
    """Bin energy spread evenly over [start, stop] m (a point where start == stop)."""
    x0 = (start - min_range) / bin_length
    x1 = (stop - min_range) / bin_length
    out = np.zeros(bins + 2)  # one guard bin each side, dropped at the end
    point = x1 - x0 < 1e-12
    k = np.floor(x0[point]).astype(np.int64)
    inside = (k >= 0) & (k < bins)
    out[1:-1] += np.bincount(k[inside], weights=energy[point][inside], minlength=bins)
    x0, x1, e = x0[~point], x1[~point], energy[~point]
    density = e / (x1 - x0)
    first = np.floor(x0).astype(np.int64)
    last = np.floor(x1).astype(np.int64)
    for j in range(int((last - first).max(initial=-1)) + 1):
        k = first + j
        covered = np.clip(np.minimum(x1, k + 1) - np.maximum(x0, k), 0, None)
        take = (k <= last) & (k >= 0) & (k < bins) & (covered > 0)
        out[1:-1] += np.bincount(k[take], weights=(density * covered)[take], minlength=bins)
    return out[1:-1]
