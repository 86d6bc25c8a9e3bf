"""The grid of posts of scenes/demo_msis (its README), and what one horizontal beam of a scanning
sonar must see in it, from geometry alone.

Positions are (x, y) in the world (ENU); bearings are in radians, positive to starboard (towards −y
for a head facing +x), 0 along +x, as a head reports them.
"""

import math

POSTS = [(x, y) for x in (-8, -4, 0, 4, 8) for y in (-8, -4, 0, 4, 8) if (x, y) != (0, 0)]
POST_RADIUS = 0.15
INNER_RING = [(x, y) for x, y in POSTS if abs(x) <= 4 and abs(y) <= 4]


def bearing(head, x, y):
    """The bearing from `head` (x, y) to the point (x, y)."""
    return math.atan2(-(y - head[1]), x - head[0])


def ray_hit(head, b, x, y):
    """Distance from `head` along the horizontal ray at bearing `b` to the post at (x, y), or None
    if it misses."""
    ux, uy = math.cos(b), -math.sin(b)
    dx, dy = x - head[0], y - head[1]
    along, across = dx * ux + dy * uy, dx * uy - dy * ux
    if along <= 0 or abs(across) >= POST_RADIUS:
        return None
    return along - math.sqrt(POST_RADIUS**2 - across**2)


def expected_first_return(head, b, half_width, max_range):
    """What the beam at bearing `b`, `half_width` either side, must see from `head` within
    `max_range`: the range (m) of the nearest post surface inside the beam, None for none, or
    "unsure" where a post grazes the beam's edge. The nearest point of a post is towards its centre
    if that bearing is inside the beam, else on the beam's edge ray nearer to it."""
    nearest, grazing = None, math.inf  # grazing: the nearest post that grazes the beam's edge
    for x, y in POSTS:
        offset = math.remainder(bearing(head, x, y) - b, 2 * math.pi)
        d = math.hypot(x - head[0], y - head[1])
        if d - POST_RADIUS > max_range or abs(offset) > math.pi / 2:
            continue
        if abs(offset) <= half_width:
            r = d - POST_RADIUS
        else:
            r = ray_hit(head, b + math.copysign(half_width, offset), x, y)
        # Within 5 cm of the beam's edge either way, the renderer's pixels decide.
        edge_gap = d * math.sin(abs(offset) - half_width) - POST_RADIUS
        if abs(edge_gap) < 0.05 or (r is not None and r > max_range):
            grazing = min(grazing, d - POST_RADIUS)
        elif r is not None:
            nearest = r if nearest is None else min(nearest, r)
    # A grazing post behind the nearest hit is in its shadow and changes nothing.
    return "unsure" if grazing < (max_range if nearest is None else nearest) else nearest
