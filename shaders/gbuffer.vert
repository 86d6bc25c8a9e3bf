// G-buffer pass, vertex stage: eye-space position and normal per vertex.
// GLSL 1.30 with the compatibility built-ins, which Debian's GL2 build of OSG feeds.
//
// REFRACTION (defined by the loader for a sonar in layered water): each
// vertex is drawn where the sonar would place it (render/refraction_table.hpp):
// at its true azimuth, its eigenray's launch elevation, and the range c0·t of
// its travel time. The eye sits at the sonar, so eye space is centred there.
//
// IMAGES (defined for a sonar with multipath): views may draw the scene
// through an image (render/view_spec.hpp, VerticalImage), mirrored in the
// sea surface or shifted, the image sources of paths that bounce off the
// surface and the seabed (MODEL.md, "Multipath"). The image is in the view
// matrix; this stage recovers each point's true depth, to drop what lies
// above the surface.
#version 130

out vec3 vEye;
out vec3 vNormal;

#if defined(REFRACTION) || defined(IMAGES)
uniform vec3 upInEye;  // the world's up, in this view's eye coordinates
out float vDepth;      // true depth below the sea surface, m
#endif

#ifdef IMAGES
uniform float sonarDepth;  // m below the surface
uniform vec2 imageDepth;   // a point drawn at depth d lies truly at depth x·d + y
#endif

#ifdef REFRACTION
uniform sampler2D refractionTable;
uniform vec3 refractionGrid;  // (node step m, first row's depth m, sonar depth m)
out vec3 vRay;                // the bent ray's direction of travel where it meets the scatterer
out float vReached;           // 1, or 0 in a shadow zone

// Bilinear between nodes, in full float (a texture unit's filter weights have 8 bits).
vec4 refractionAt(vec2 node)
{
    ivec2 last = textureSize(refractionTable, 0) - 1;
    vec2 p = clamp(node, vec2(0.0), vec2(last));
    ivec2 i = min(ivec2(floor(p)), last - 1);
    vec2 f = p - vec2(i);
    vec4 a = texelFetch(refractionTable, i, 0);
    vec4 b = texelFetch(refractionTable, i + ivec2(1, 0), 0);
    vec4 c = texelFetch(refractionTable, i + ivec2(0, 1), 0);
    vec4 d = texelFetch(refractionTable, i + ivec2(1, 1), 0);
    return mix(mix(a, b, f.x), mix(c, d, f.x), f.y);
}
#endif

void main()
{
    vec4 eye = gl_ModelViewMatrix * gl_Vertex;
    vNormal = gl_NormalMatrix * gl_Normal;
#ifdef IMAGES
    vDepth = imageDepth.x * (sonarDepth - dot(eye.xyz, upInEye)) + imageDepth.y;
#endif
#ifdef REFRACTION
    float height = dot(eye.xyz, upInEye);
    vec3 level = eye.xyz - height * upInEye;
    float distance = length(level);
    vec3 across = distance > 1e-6 ? level / distance : vec3(0.0);
    float straight = atan(height, distance);
    float step = refractionGrid.x;
    vec4 w = refractionAt(vec2(distance / step, (refractionGrid.z - height - refractionGrid.y) / step));
    float range = length(eye.xyz) + w.x;
    float launch = straight + w.y;
    float arrival = straight + w.z;
    eye.xyz = range * (cos(launch) * across + sin(launch) * upInEye);
    vRay = cos(arrival) * across + sin(arrival) * upInEye;
    vReached = w.w;
    vDepth = refractionGrid.z - height;
#endif
    vEye = eye.xyz;
    gl_Position = gl_ProjectionMatrix * eye;
}
