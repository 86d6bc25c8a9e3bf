"""Points on the surfaces of an SDF world's primitives (box, cylinder, sphere), read from the SDF
file alone, for tests that predict where a sonar must see each model.

Poses follow SDF: "x y z roll pitch yaw", a visual's relative to its model's (links at the model's
origin, as in the demo worlds), rotations R = Rz(yaw) · Ry(pitch) · Rx(roll). Planes (the seabed)
have no points.
"""

import math
import xml.etree.ElementTree as ET

import numpy as np


def rotation(roll, pitch, yaw):
    cr, sr, cp, sp, cy, sy = (
        math.cos(roll),
        math.sin(roll),
        math.cos(pitch),
        math.sin(pitch),
        math.cos(yaw),
        math.sin(yaw),
    )
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def _pose(text):
    v = [float(t) for t in (text or "0 0 0 0 0 0").split()]
    return np.array(v[:3]), rotation(*v[3:])


def _grid(length, step):
    return np.linspace(-length / 2, length / 2, max(2, int(round(length / step)) + 1))


def primitive_surface(geometry, step):
    """Points about `step` m apart on the primitive's surface, in its own frame; None for a plane."""
    if geometry.find("box") is not None:
        sx, sy, sz = (float(t) for t in geometry.find("box/size").text.split())
        faces = [
            (_grid(sx, step), _grid(sy, step), [-sz / 2, sz / 2]),
            (_grid(sx, step), [-sy / 2, sy / 2], _grid(sz, step)),
            ([-sx / 2, sx / 2], _grid(sy, step), _grid(sz, step)),
        ]
        return np.array([(x, y, z) for xs, ys, zs in faces for x in xs for y in ys for z in zs])
    if geometry.find("cylinder") is not None:
        r = float(geometry.find("cylinder/radius").text)
        length = float(geometry.find("cylinder/length").text)
        around = np.linspace(0, 2 * math.pi, max(8, int(2 * math.pi * r / step)), endpoint=False)
        return np.array([(r * math.cos(a), r * math.sin(a), z) for a in around for z in _grid(length, step)])
    if geometry.find("sphere") is not None:
        r = float(geometry.find("sphere/radius").text)
        n = max(8, int(2 * math.pi * r / step))
        return np.array(
            [
                (r * math.cos(a) * math.cos(e), r * math.sin(a) * math.cos(e), r * math.sin(e))
                for a in np.linspace(0, 2 * math.pi, n, endpoint=False)
                for e in np.linspace(-math.pi / 2, math.pi / 2, n // 2)
            ]
        )
    return None


def model_surfaces(sdf_path, step=0.1):
    """{model name: (N, 3) array of surface points in the world (ENU)} for every model with a primitive."""
    out = {}
    for model in ET.parse(sdf_path).getroot().iter("model"):
        model_t, model_r = _pose(model.findtext("pose"))
        parts = []
        for visual in model.iter("visual"):
            points = primitive_surface(visual.find("geometry"), step)
            if points is None:
                continue
            t, r = _pose(visual.findtext("pose"))
            parts.append((model_r @ (r @ points.T + t[:, None])).T + model_t)
        if parts:
            out[model.get("name")] = np.vstack(parts)
    return out
