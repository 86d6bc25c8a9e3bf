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
from sonar_reference import FrameGeometry, Reference, spread  # noqa: E402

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
