// G-buffer pass, fragment stage. Writes only per-pixel geometry; all
// acoustics happen on the CPU from these values.
//   gbuffer   = (range m, cos(incidence), reflectivity, hit = 1); cleared to 0
//   footprint = range spread across this pixel, m
#version 130

uniform float reflectivity;

in vec3 vEye;
in vec3 vNormal;

out vec4 gbuffer;
out float footprint;

void main()
{
    float range = length(vEye);
    // Meshes without normals get the facet normal from screen derivatives.
    vec3 n = dot(vNormal, vNormal) > 1e-12 ? normalize(vNormal)
                                            : normalize(cross(dFdx(vEye), dFdy(vEye)));
    // Surfaces are two-sided: a ray can see either face of a thin plate.
    float cosIncidence = abs(dot(n, vEye / range));
    gbuffer = vec4(range, cosIncidence, reflectivity, 1.0);
    footprint = fwidth(range);
}
