"""The ray-traced reference (tests/reference/sonar_reference.py) against a closed form, and the
scene export it reads (sonarsimd --export-scene).

A level sonar h above a flat seabed of Lambert μ: a ground point at range r is seen at cos ψ = h / r,
and dΩ = cos ψ dA / r², so a beam of azimuth span Δφ collects
    E = μ ∫ cos²ψ / r² dA = μ h² Δφ ∫ dr / r³ = μ h² Δφ (1/r₀² − 1/r₁²) / 2
from the ranges [r₀, r₁] of a bin, wherever the seabed is inside the aperture: r ≥ h / sin(aperture/2).
"""

import dataclasses
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "reference"))
from sonar_reference import FrameGeometry, Reference, Water, spread  # noqa: E402

H, MU = 2.0, 0.3
SEABED = (
    '<?xml version="1.0"?><sdf version="1.9" xmlns:sonarsim="urn:sonarsim:sdf"><world name="w">'
    '<model name="seabed"><static>true</static><link name="l"><visual name="v"><geometry><plane>'
    "<normal>0 0 1</normal><size>200 200</size></plane></geometry>"
    f"<sonarsim:reflectivity>{MU}</sonarsim:reflectivity></visual></link></model></world></sdf>"
)


@pytest.fixture
def seabed(sonarsimd, tmp_path):
    (tmp_path / "world.sdf").write_text(SEABED)
    prefix = tmp_path / "scene"
    r = subprocess.run(
        [str(sonarsimd), "--scene", tmp_path / "world.sdf", "--export-scene", prefix],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    return prefix


def test_the_export_holds_the_scenes_triangles_and_surfaces(seabed):
    triangles = np.load(f"{seabed}.triangles.npy")
    assert triangles.dtype == np.float64 and triangles.shape == (2, 3, 3)
    # The 200 m square plane at z = 0, corners at ±100 m.
    np.testing.assert_array_equal(np.unique(triangles[:, :, :2]), [-100.0, 100.0])
    np.testing.assert_array_equal(triangles[:, :, 2], 0.0)
    normals = np.load(f"{seabed}.normals.npy")
    assert normals.shape == (2, 3, 3)
    np.testing.assert_allclose(normals, np.broadcast_to([0.0, 0.0, 1.0], (2, 3, 3)), atol=1e-12)  # up, at every vertex
    assert np.load(f"{seabed}.surfaces.npy").tolist() == [0, 0]
    surfaces = json.loads(Path(f"{seabed}.surfaces.json").read_text())
    assert len(surfaces) == 1 and surfaces[0]["lambert_mu"] == pytest.approx(MU) and surfaces[0]["density"] is None


def geometry(beams=16, fov=math.radians(40), aperture=math.radians(20), bins=120, min_range=0.5, max_range=30.0):
    return FrameGeometry(
        position=(0.0, 0.0, H),
        orientation_wxyz=(1.0, 0.0, 0.0, 0.0),
        azimuth_edges=np.linspace(-fov / 2, fov / 2, beams + 1),
        aperture=aperture,
        min_range=min_range,
        bin_length=(max_range - min_range) / bins,
        bins=bins,
    )


def closed_form(g: FrameGeometry) -> np.ndarray:
    edges = g.min_range + g.bin_length * np.arange(g.bins + 1)
    nearest = H / math.sin(g.aperture / 2)
    r0, r1 = np.maximum(edges[:-1], nearest), np.maximum(edges[1:], nearest)
    return np.outer(np.diff(g.azimuth_edges), MU * H * H * (1 / r0**2 - 1 / r1**2) / 2)


def test_the_reference_converges_to_the_closed_form_on_a_flat_seabed(seabed):
    g = geometry()
    exact = closed_form(g)
    ref = Reference(seabed, 1500.0)
    signal = exact > 0
    errors = []
    for n_el in (250, 1000):
        e = ref.frame(g, 2, n_el)
        assert (e[~signal] == 0).all()  # nothing nearer than the aperture reaches
        errors.append(np.abs(e[signal] / exact[signal] - 1).max())
    # Second order: 4× the cells, about 16× less error (measured 22×); a first-order scheme gives 4×.
    assert errors[1] < 2e-3
    assert errors[0] / errors[1] > 10
    # The whole echo, whatever the sampling: the integral over all bins.
    assert e.sum() == pytest.approx(exact.sum(), rel=1e-5)


def test_the_reference_follows_the_sonar_anywhere(seabed):
    """Moved 1e7 m east with the seabed out of reach, nothing returns; the scene is re-centred in
    float64 so that float32 rays keep their millimetres."""
    ref = Reference(seabed, 1500.0)
    far = dataclasses.replace(geometry(), position=(1e7, 0.0, H))
    assert ref.frame(far, 1, 50).sum() == 0.0
    near = ref.frame(geometry(), 1, 1000)
    assert near.sum() == pytest.approx(closed_form(geometry()).sum(), rel=1e-5)


def test_spread_splits_an_interval_by_overlap():
    out = spread(np.array([0.25, 1.0, 0.0]), np.array([1.25, 1.0, 3.0]), np.array([1.0, 2.0, 3.0]), 0.0, 1.0, 4)
    np.testing.assert_allclose(out, [0.75 + 1.0, 0.25 + 2.0 + 1.0, 1.0, 0.0])


# --- the water column's terms ------------------------------------------------------------------

DEPTH = 4.0  # the sonar below the surface
WIND, FREQUENCY = 5.0, 200e3


def chapman_harris(grazing_deg: np.ndarray) -> np.ndarray:
    """σ of Chapman & Harris (1962) at WIND m/s and FREQUENCY, worked from their formula."""
    beta = 158 * (WIND / 0.514444 * FREQUENCY ** (1 / 3)) ** -0.58
    return 10 ** ((3.3 * beta * np.log10(grazing_deg / 30) - 42.4 * np.log10(beta) + 2.6) / 10)


def test_the_references_surface_echo_is_sigma_delta_phi_delta_r_over_r(seabed):
    """A level sonar DEPTH under the surface: the strip of surface at range r, Δφ r Δr, is met at
    grazing asin(DEPTH / r) and returns σ Δφ Δr / r (MODEL.md, "Reverberation"), from where the
    surface enters the aperture on. The seabed below it is the same with and without."""
    g = geometry(aperture=math.radians(40))
    ref = Reference(seabed, 1500.0)
    water = Water(surface_z=H + DEPTH, frequency=FREQUENCY, sound_speed=1500.0, wind_speed=WIND)
    still = dataclasses.replace(water, wind_speed=None)
    echo = ref.frame(g, 2, 2000, water) - ref.frame(g, 2, 2000, still)
    edges = g.min_range + g.bin_length * np.arange(g.bins + 1)
    nearest = DEPTH / math.sin(g.aperture / 2)
    exact = np.zeros(g.bins)
    for k in range(g.bins):
        r = np.linspace(max(edges[k], nearest), max(edges[k + 1], nearest), 401)
        f = chapman_harris(np.degrees(np.arcsin(DEPTH / r))) / r
        exact[k] = np.sum((f[1:] + f[:-1]) / 2 * np.diff(r))
    exact = np.outer(np.diff(g.azimuth_edges), exact)
    signal = exact > 0
    assert (echo[~signal] == 0).all()
    np.testing.assert_allclose(echo[signal], exact[signal], rtol=2e-3)


def test_the_renderer_agrees_with_the_reference_through_every_water_term(sonarsimd, tmp_path):
    """The flat seabed under a surface 4 m above the sonar, with multipath to order 2 off the surface
    and a sand seabed, the surface's echo and volume reverberation: the daemon's frame against the
    reference's, two implementations of MODEL.md that share no code (accuracy.py, "terms")."""
    from sonarsim.frame_file import read_frame

    (tmp_path / "world.sdf").write_text(SEABED)
    config = tmp_path / "sonar.yaml"
    config.write_text(
        "scene: world.sdf\nvehicle_pose: {xyz: [0, 0, 2]}\nsonars:\n"
        "  - {name: s, fov_deg: 40, aperture_deg: 40, beams: 16, bins: 120, min_range: 0.5, max_range: 40,\n"
        "     sound_speed: 1500, frequency: 200000, acoustics: {surface: {z: 6, roughness: 0.002, wind_speed: 5},\n"
        "     seabed: {z: 0, material: sand}, multipath: {order: 2}, volume_scattering_db: -80}}\n"
    )
    prefix = tmp_path / "scene"
    for args in (["--export-scene", prefix], ["--once", "--out", tmp_path / "frame.npy"]):
        r = subprocess.run([str(sonarsimd), "--config", config, *args], capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r.stdout + r.stderr
    frame = read_frame(tmp_path / "frame.npy")
    water = Water(
        surface_z=6.0,
        frequency=frame.frequency,
        sound_speed=frame.sound_speed,
        surface_roughness=0.002,
        wind_speed=5.0,
        order=2,
        seabed_z=0.0,
        seabed_density=1900.0,  # the built-in sand's
        seabed_speed=1650.0,
        volume_db=-80.0,
    )
    reference = Reference(prefix, frame.sound_speed).frame(FrameGeometry.of(frame), 2, 500, water)
    data = frame.data.astype(np.float64)
    assert data.sum() == pytest.approx(reference.sum(), rel=0.01)
    signal = reference >= reference.max() * 1e-6
    ratio_db = 10 * np.log10(np.maximum(data[signal], 1e-30) / reference[signal])
    assert np.sqrt(np.mean(ratio_db**2)) < 0.5
    # Without the water terms the frame is more than a fifth lighter: the checks above see them.
    assert Reference(prefix, frame.sound_speed).frame(FrameGeometry.of(frame), 2, 500).sum() < 0.8 * reference.sum()
