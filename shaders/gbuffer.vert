// G-buffer pass, vertex stage: eye-space position and normal per vertex.
// GLSL 1.30 with the compatibility built-ins, which Debian's GL2 build of OSG feeds.
#version 130

out vec3 vEye;
out vec3 vNormal;

void main()
{
    vec4 eye = gl_ModelViewMatrix * gl_Vertex;
    vEye = eye.xyz;
    vNormal = gl_NormalMatrix * gl_Normal;
    gl_Position = gl_ProjectionMatrix * eye;
}
