// G-buffer pass, fragment stage. Writes only per-pixel geometry; all
// acoustics happen on the CPU from these values.
//   gbuffer       = (range m, cos(incidence), surface index, hit = 1); cleared to 0
//   rangeGradient = (d range / d column, d range / d row) at the pixel centre,
//                   m per pixel, so that the CPU knows the range anywhere
//                   inside the pixel
#version 130

// Index of the visual's surface in Scene::surfaces (an exact integer in a float).
uniform float surface;
// Size of one pixel on the image plane at unit focal length (du, dw).
uniform vec2 pixelStep;

in vec3 vEye;
in vec3 vNormal;
#if defined(REFRACTION) || defined(IMAGES)
in float vDepth;
#endif
#ifdef REFRACTION
in vec3 vRay;
in float vReached;
#endif

out vec4 gbuffer;
out vec2 rangeGradient;

void main()
{
    float range = length(vEye);
#if defined(REFRACTION) || defined(IMAGES)
    // Nothing above the sea surface echoes, nor hides what lies behind it.
    if (vDepth < 0.0) discard;
#endif
#ifdef REFRACTION
    // Nor does a shadow zone, which no eigenray reaches.
    if (vReached < 0.5) discard;
    // Drawn where the sonar sees it, the scatterer is met by the bent ray.
    vec3 ray = normalize(vRay);
#else
    vec3 ray = vEye / range;
#endif
    // Every geometry carries per-vertex normals (the scene loader sees to it).
    // Surfaces are two-sided: a ray can see either face of a thin plate.
    float cosIncidence = abs(dot(normalize(vNormal), ray));
    gbuffer = vec4(range, cosIncidence, surface, 1.0);

    // On the facet's plane the range along the ray d = (u, w, -1) is
    // r(d) = (n·P)|d| / (n·d) = -P.z |d| at this fragment; its derivative at
    // the pixel centre is exact and centred, unlike dFdx(range), which is a
    // one-sided difference over a 2×2 quad and is biased where range curves
    // fast (grazing incidence).
    vec3 facet = normalize(cross(dFdx(vEye), dFdy(vEye)));  // exact within a triangle
    vec3 d = vEye / -vEye.z;
    float len = length(d);
    rangeGradient = -vEye.z * (d.xy / len - len * facet.xy / dot(facet, d)) * pixelStep;
}
