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

With `Water` terms it adds, from the formulas of MODEL.md and nothing of the renderer's:
- multipath: the scene's triangles mirrored in the sea surface (order 1) and shifted down twice the
  water's depth (order 2, off the seabed then the surface), each traced like the scene; every pair of
  legs out and back but the direct echo's, at half the path's length, weighted by the legs' coherent
  reflection coefficients and (r_c / r_out)² (MODEL.md, "Multipath");
- the sea surface's own echo, the plane met by each cell's rays where the scene is not nearer,
  Chapman–Harris's σ (MODEL.md, "Reverberation");
- volume reverberation, s_v Ω Δr a bin.
Curved rays through a sound-speed profile are not traced yet.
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


@dataclass(frozen=True)
class Water:
    """The water column's terms a frame was made with (the sonar's acoustics: keys)."""

    surface_z: float
    frequency: float  # Hz
    sound_speed: float  # m/s, c_w
    surface_roughness: float = 0.0  # m RMS
    wind_speed: float | None = None  # m/s: the surface's echo
    order: int = 0  # multipath
    seabed_z: float | None = None
    seabed_density: float = 0.0  # kg/m³
    seabed_speed: float = 0.0  # m/s
    volume_db: float | None = None  # S_v

    def coherent(self, roughness: float, sin_grazing: np.ndarray) -> np.ndarray:
        """exp(−2 (k σ sin θ)²), Eckart's Kirchhoff coefficient of a rough plane."""
        k = 2 * math.pi * self.frequency / self.sound_speed
        return np.exp(-2 * (k * roughness * sin_grazing) ** 2)

    def seabed_reflection(self, sin_grazing: np.ndarray) -> np.ndarray:
        """Rayleigh's |R| of a lossless fluid seabed, times its roughness loss (none here)."""
        m = self.seabed_density / WATER_DENSITY
        n2 = (self.sound_speed / self.seabed_speed) ** 2
        root2 = n2 - (1 - sin_grazing**2)
        b = np.sqrt(np.maximum(root2, 0.0))
        r = np.abs((m * sin_grazing - b) / (m * sin_grazing + b))
        return np.where(root2 > 0, r, 1.0)

    def images(self) -> list[str]:
        return ["direct"] + (["surface"] if self.order >= 1 else []) + (["seabed-surface"] if self.order >= 2 else [])

    def image_z(self, image: str, z: np.ndarray) -> np.ndarray:
        """A world height's image: mirrored in the surface, or shifted down 2 D."""
        if image == "surface":
            return 2 * self.surface_z - z
        if image == "seabed-surface":
            return z - 2 * (self.surface_z - self.seabed_z)
        return z

    def true_z(self, image: str, z: np.ndarray) -> np.ndarray:
        """Where a height seen through `image` truly lies."""
        if image == "seabed-surface":
            return z + 2 * (self.surface_z - self.seabed_z)
        return self.image_z(image, z)  # a mirror is its own inverse

    def leg_energy(self, image: str, sin_grazing: np.ndarray) -> np.ndarray:
        if image == "direct":
            return np.ones_like(sin_grazing)
        e = self.coherent(self.surface_roughness, sin_grazing) ** 2
        if image == "seabed-surface":
            e = e * self.seabed_reflection(sin_grazing) ** 2
        return e


def chapman_harris_db(grazing: np.ndarray, wind_speed: float, frequency: float) -> np.ndarray:
    """Chapman & Harris (1962): S = 3.3 β log10(θ/30°) − 42.4 log10 β + 2.6, β = 158 (v f^⅓)^−0.58,
    v in knots (1852 m per hour)."""
    knots = wind_speed * 3600 / 1852
    beta = 158 * (knots * frequency ** (1 / 3)) ** -0.58
    deg = np.degrees(grazing)
    with np.errstate(divide="ignore"):
        return np.where(deg > 0, 3.3 * beta * np.log10(deg / 30) - 42.4 * math.log10(beta) + 2.6, -np.inf)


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
        self.scenes: dict = {}

    def _centre(self, position: np.ndarray) -> None:
        if self.origin is not None and np.abs(position - self.origin).max() < 1e3:
            return
        self.origin = position.copy()
        self.scenes = {}

    def _scene(self, image: str, water: Water | None):
        """The Embree scene of the triangles as drawn through `image`."""
        if image not in self.scenes:
            t = self.triangles.copy()
            if water is not None:
                t[..., 2] = water.image_z(image, t[..., 2])
            scene = rtcore_scene.EmbreeScene()
            TriangleMesh(scene, (t - self.origin).astype(np.float32))
            self.scenes[image] = scene
        return self.scenes[image]

    def frame(self, g: FrameGeometry, n_az: int, n_el: int, water: Water | None = None) -> np.ndarray:
        """The (beams, bins) echo energy, from n_az × n_el cells a beam."""
        position = np.asarray(g.position, dtype=np.float64)
        self._centre(position)
        rot = rotation(g.orientation_wxyz)
        beams = len(g.azimuth_edges) - 1
        el_edges = np.linspace(-g.aperture / 2, g.aperture / 2, n_el + 1)
        el = 0.5 * (el_edges[:-1] + el_edges[1:])
        d_sin = np.diff(np.sin(el_edges))
        images = water.images() if water is not None else ["direct"]
        out = np.zeros((beams, g.bins))
        for b in range(beams):
            a_edges = np.linspace(g.azimuth_edges[b], g.azimuth_edges[b + 1], n_az + 1)
            az = 0.5 * (a_edges[:-1] + a_edges[1:])
            omega = np.outer(np.diff(a_edges), d_sin)
            direct = None
            for back in images:
                centre = self._trace(az, el, rot, position, back, water)
                edge = self._trace(az, el_edges, rot, position, back, water)
                if back == "direct":
                    direct = centre
                for out_image in images:
                    if back == "direct" and out_image == "direct":
                        out[b] += self._bin(centre, edge, omega, g)
                    else:
                        out[b] += self._bin(centre, edge, omega, g, water, position, out_image, back)
            if water is not None and water.wind_speed is not None:
                out[b] += self._surface_echo(direct, az, el_edges, rot, omega, position, g, water)
        if water is not None and water.volume_db is not None:
            # s_v Ω Δr a bin, Ω the beam's Δφ · 2 sin(aperture / 2) (MODEL.md, "Reverberation").
            widths = np.diff(g.azimuth_edges)
            out += (10 ** (water.volume_db / 10) * widths * 2 * math.sin(g.aperture / 2) * g.bin_length)[:, None]
        return out

    def _trace(self, az, el, rot, position, image: str = "direct", water: Water | None = None) -> dict:
        A, E = np.meshgrid(az, el, indexing="ij")
        # FLU: forward, port, up; azimuth is positive to starboard.
        flu = np.stack([np.cos(E) * np.cos(A), -np.cos(E) * np.sin(A), np.sin(E)], axis=-1).reshape(-1, 3)
        dirs = flu @ rot.T
        offset = (position - self.origin).astype(np.float32)
        origins = np.broadcast_to(offset, dirs.shape).astype(np.float32)
        hit = self._scene(image, water).run(origins, dirs.astype(np.float32), output=1)
        shape = A.shape
        return {
            "prim": hit["primID"].reshape(shape),
            "range": hit["tfar"].astype(np.float64).reshape(shape),
            "u": hit["u"].astype(np.float64).reshape(shape),
            "v": hit["v"].astype(np.float64).reshape(shape),
            "dirs": dirs.reshape(*shape, 3),
        }

    def _path(self, t: dict, ok: np.ndarray, position, water: Water, out_image: str, back: str):
        """Per hit of `back`'s image: the path's range and its weight (0 where the scatterer would lie
        above the surface), from the true point and its `out_image` image. Edge rays that miss give inf."""
        r_back = np.where(t["prim"][ok] >= 0, t["range"][ok], np.inf)
        seen = position + t["dirs"][ok] * r_back[:, None]  # the image point
        true_z = water.true_z(back, seen[:, 2])
        out_point = seen.copy()
        out_point[:, 2] = water.image_z(out_image, true_z)
        r_out = np.linalg.norm(out_point - position, axis=1)
        r_c = 0.5 * (r_out + r_back)
        with np.errstate(invalid="ignore"):  # an edge's miss: inf / inf, never used
            weight = (
                water.leg_energy(back, np.abs(seen[:, 2] - position[2]) / r_back)
                * water.leg_energy(out_image, np.abs(out_point[:, 2] - position[2]) / r_out)
                * (r_c / r_out) ** 2
            )
        return r_c, np.where(true_z <= water.surface_z, weight, 0.0)

    def _bin(self, centre, edge, omega, g: FrameGeometry, water=None, position=None, out_image=None, back=None):
        """Each hit cell's energy, spread evenly over the ranges between its two elevation edges when
        one smooth surface spans the cell, else put at the centre's range."""
        prim = centre["prim"]
        ok = prim >= 0
        p = prim[ok]
        # The normal the renderer shades with: the vertex normals, interpolated at the hit (as drawn:
        # an image in the surface mirrors its z).
        u, v = centre["u"][ok][:, None], centre["v"][ok][:, None]
        n = (1 - u - v) * self.vertex_normals[p, 0] + u * self.vertex_normals[p, 1] + v * self.vertex_normals[p, 2]
        if back == "surface":
            n = n * np.array([1.0, 1.0, -1.0])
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
        if out_image is not None:
            rc, weight = self._path(centre, ok, position, water, out_image, back)
            energy = energy * weight
            # Each edge ray's own path range (a miss is caught by `smooth`).
            e0 = {k: x[:, :-1] for k, x in edge.items()}
            e1 = {k: x[:, 1:] for k, x in edge.items()}
            r0 = self._path(e0, ok, position, water, out_image, back)[0]
            r1 = self._path(e1, ok, position, water, out_image, back)[0]
            r = rc
        start = np.where(smooth, np.minimum(r0, r1), r)
        stop = np.where(smooth, np.maximum(r0, r1), r)
        return spread(start, stop, energy, g.min_range, g.bin_length, g.bins)

    def _surface_echo(self, direct, az, el_edges, rot, omega, position, g: FrameGeometry, water: Water):
        """The sea surface's own echo: each cell's centre ray meets the plane at d / u (u its up
        component), unless the scene is nearer; σ dΩ / cos ψ with cos ψ = u, spread over the ranges
        at which its elevation edges meet the plane."""
        depth = water.surface_z - position[2]
        up = direct["dirs"][..., 2]
        with np.errstate(divide="ignore"):
            r = np.where(up > 0, depth / up, np.inf)
        seen = (up > 0) & ((direct["prim"] < 0) | (direct["range"] > r))
        sigma = 10 ** (chapman_harris_db(np.arcsin(np.clip(up, 0, 1)), water.wind_speed, water.frequency) / 10)
        energy = np.where(seen, sigma * omega / np.where(up > 0, up, 1.0), 0.0)
        A, E = np.meshgrid(az, el_edges, indexing="ij")
        edge_up = (np.stack([np.cos(E) * np.cos(A), -np.cos(E) * np.sin(A), np.sin(E)], axis=-1) @ rot.T)[..., 2]
        with np.errstate(divide="ignore"):
            re = np.where(edge_up > 0, depth / edge_up, np.inf)
        r0, r1 = re[:, :-1], re[:, 1:]
        both = np.isfinite(r0) & np.isfinite(r1)
        start = np.where(both, np.minimum(r0, r1), r)[seen]
        stop = np.where(both, np.maximum(r0, r1), r)[seen]
        return spread(start, stop, energy[seen], g.min_range, g.bin_length, g.bins)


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
