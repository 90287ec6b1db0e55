// The GLSL 4.50 twins of tileshade's stages (stages/*.hpp), one string per stage.
// Same formulas, same constants; the SCENES.md uniforms are set by gl_scenes.cpp.
// Conventions: glClipControl(GL_UPPER_LEFT, GL_ZERO_TO_ONE), so gl_FragCoord is
// D3D's SV_Position (pixel centres at +0.5, y down, z in [0, 1]) and texture row 0
// is the top row, as in D3D: tileshade's uv formulas carry over unchanged.
#pragma once

#include <string>

namespace peer::glsl {

// ---- Mesh vertex stages (MeshVertex: position 0, normal 1, uv 2, tangent 3, binormal 4)

// stages/light_shader.hpp and stages/shadow_shader.hpp share this vertex stage.
inline constexpr const char* kLitVS = R"(#version 450 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
uniform mat4 uWorld;
uniform mat4 uViewProjection;
uniform mat3 uNormalMatrix;
out vec3 vWorldPosition;
out vec3 vNormal;
void main() {
    vec4 p = uWorld * vec4(aPosition, 1.0);
    vWorldPosition = p.xyz;
    vNormal = uNormalMatrix * aNormal;
    gl_Position = uViewProjection * p;
}
)";

// SCENES.md B1's pixel stage (stages/light_shader.hpp: ambient + Lambert per light).
inline constexpr const char* kLightFS = R"(#version 450 core
in vec3 vWorldPosition;
in vec3 vNormal;
uniform vec3 uLightPosition[2];
uniform vec3 uLightColour[2];
uniform float uAmbient;
layout(location = 0) out vec4 oColour;
void main() {
    vec3 n = normalize(vNormal);
    vec3 sum = vec3(uAmbient);
    for (int i = 0; i < 2; ++i) {
        vec3 toLight = normalize(uLightPosition[i] - vWorldPosition);
        sum += uLightColour[i] * max(dot(n, toLight), 0.0);
    }
    oColour = vec4(sum, 1.0);
}
)";

// stages/depth_shader.hpp: rgb = 1 (light passes untinted), a = depth.
inline constexpr const char* kDepthVS = R"(#version 450 core
layout(location = 0) in vec3 aPosition;
uniform mat4 uWorldViewProjection;
void main() { gl_Position = uWorldViewProjection * vec4(aPosition, 1.0); }
)";
inline constexpr const char* kDepthFS = R"(#version 450 core
layout(location = 0) out vec4 oColour;
void main() { oColour = vec4(1.0, 1.0, 1.0, gl_FragCoord.z); }
)";

// stages/shadow_shader.hpp's shadowTest + shadeWithShadows for SCENES.md's two
// lights: diffuse only (no specular, no attenuation, no per-light ambient: the
// main scene's lights have none), point-sampled maps, bias in [0, 1] depth.
inline constexpr const char* kShadeLibrary = R"(
uniform vec3 uLightPosition[2];
uniform vec3 uLightColour[2];
uniform vec3 uSceneAmbient;
uniform mat4 uShadowViewProjection[2];
uniform sampler2D uShadowMap[2];
uniform float uBias;
vec3 shadeWithShadows(vec3 p, vec3 n, vec3 albedo) {
    vec3 sum = albedo * uSceneAmbient;
    for (int i = 0; i < 2; ++i) {
        vec3 toLight = normalize(uLightPosition[i] - p);
        vec3 direct = albedo * uLightColour[i] * clamp(dot(n, toLight), 0.0, 1.0);
        vec4 c = uShadowViewProjection[i] * vec4(p, 1.0);
        bool front = c.w > 0.0;
        vec3 q = c.xyz / (front ? c.w : 1.0);
        bool inside = front && abs(q.x) <= 1.0 && abs(q.y) <= 1.0 && q.z >= 0.0 && q.z <= 1.0;
        vec4 texel = texture(uShadowMap[i], vec2(q.x * 0.5 + 0.5, q.y * -0.5 + 0.5));
        bool closer = q.z - uBias < texel.a;
        vec3 tint = (inside && closer) ? texel.rgb : vec3(1.0);
        sum += (!inside || closer) ? direct * tint : vec3(0.0);
    }
    return sum;
}
)";

// The model: stages/shadow_shader.hpp's ShadowShaderPS (rgb lit, a = depth).
inline constexpr const char* kShadowBody = R"(
in vec3 vWorldPosition;
in vec3 vNormal;
uniform vec3 uColour;
layout(location = 0) out vec4 oColour;
void main() {
    oColour = vec4(shadeWithShadows(vWorldPosition, normalize(vNormal), uColour), gl_FragCoord.z);
}
)";

// The floor: stages/normal_shadow_shader.hpp (diffuse map, tangent-space normal map).
inline constexpr const char* kNormalShadowVS = R"(#version 450 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
layout(location = 3) in vec3 aTangent;
layout(location = 4) in vec3 aBinormal;
uniform mat4 uWorld;
uniform mat4 uViewProjection;
uniform mat3 uNormalMatrix;
out vec3 vWorldPosition;
out vec2 vUv;
out vec3 vNormal;
out vec3 vTangent;
out vec3 vBinormal;
void main() {
    vec4 p = uWorld * vec4(aPosition, 1.0);
    mat3 w3 = mat3(uWorld);
    vWorldPosition = p.xyz;
    vUv = aUv;
    vNormal = uNormalMatrix * aNormal;
    vTangent = w3 * aTangent;
    vBinormal = w3 * aBinormal;
    gl_Position = uViewProjection * p;
}
)";
inline constexpr const char* kNormalShadowBody = R"(
in vec3 vWorldPosition;
in vec2 vUv;
in vec3 vNormal;
in vec3 vTangent;
in vec3 vBinormal;
uniform sampler2D uDiffuseMap;
uniform sampler2D uNormalMap;
layout(location = 0) out vec4 oColour;
void main() {
    vec4 albedo = texture(uDiffuseMap, vUv);
    vec3 nt = texture(uNormalMap, vUv).xyz * 2.0 - 1.0;
    vec3 n = normalize(normalize(vTangent) * nt.x + normalize(vBinormal) * nt.y + normalize(vNormal) * nt.z);
    oColour = vec4(shadeWithShadows(vWorldPosition, n, albedo.rgb), gl_FragCoord.z);
}
)";
// The two lit fragment stages: the version line, the shared library, the body.
inline std::string shadowFS() { return std::string("#version 450 core\n") + kShadeLibrary + kShadowBody; }
inline std::string normalShadowFS() { return std::string("#version 450 core\n") + kShadeLibrary + kNormalShadowBody; }

// ---- The magic sphere (stages/magic_sphere_stages.hpp): 4-point quad patches,
// every factor F, the bilinear point on the face pushed onto the sphere.

inline constexpr const char* kSphereVS = R"(#version 450 core
layout(location = 0) in vec3 aCorner;
out vec3 vCorner;
void main() { vCorner = aCorner; }
)";
inline constexpr const char* kSphereTCS = R"(#version 450 core
layout(vertices = 4) out;
in vec3 vCorner[];
out vec3 tcCorner[];
uniform float uTessFactor;
void main() {
    tcCorner[gl_InvocationID] = vCorner[gl_InvocationID];
    if (gl_InvocationID == 0) {
        gl_TessLevelOuter[0] = uTessFactor;
        gl_TessLevelOuter[1] = uTessFactor;
        gl_TessLevelOuter[2] = uTessFactor;
        gl_TessLevelOuter[3] = uTessFactor;
        gl_TessLevelInner[0] = uTessFactor;
        gl_TessLevelInner[1] = uTessFactor;
    }
}
)";
// Corners in the quad domain's row order: (u,v) = (0,0), (1,0), (0,1), (1,1); the
// faces have du x dv outward, so triangles counter-clockwise in (u, v) are
// counter-clockwise seen from outside, like every mesh of the scene.
inline constexpr const char* kSphereTES = R"(#version 450 core
layout(quads, equal_spacing, ccw) in;
in vec3 tcCorner[];
uniform mat4 uViewProjection;
uniform vec3 uCentre;
uniform float uRadius;
out vec3 teNormal;
void main() {
    float u = gl_TessCoord.x, v = gl_TessCoord.y;
    vec3 onFace = mix(mix(tcCorner[0], tcCorner[1], u), mix(tcCorner[2], tcCorner[3], u), v);
    vec3 n = normalize(onFace);
    teNormal = n;
    gl_Position = uViewProjection * vec4(n * uRadius + uCentre, 1.0);
}
)";
// stages/tess_colour_shader.hpp (also the shadow maps' transmission tint).
inline constexpr const char* kTessColourFS = R"(#version 450 core
in vec3 teNormal;
uniform vec3 uTint;
layout(location = 0) out vec4 oColour;
void main() { oColour = vec4(uTint, gl_FragCoord.z); }
)";
// stages/tess_normal_shader.hpp (SCENES.md B2's PS: N * 0.5 + 0.5).
inline constexpr const char* kTessNormalFS = R"(#version 450 core
in vec3 teNormal;
layout(location = 0) out vec4 oColour;
void main() { oColour = vec4(normalize(teNormal) * 0.5 + 0.5, gl_FragCoord.z); }
)";

// ---- Full-screen passes (raster/fullscreen.hpp): one triangle over the viewport.

inline constexpr const char* kFullscreenVS = R"(#version 450 core
void main() {
    gl_Position = vec4(gl_VertexID == 2 ? 3.0 : -1.0, gl_VertexID == 1 ? 3.0 : -1.0, 0.0, 1.0);
}
)";

// stages/blur_shader.hpp, bilinear taps: 16 taps at the shared corners of the 2x2
// blocks of the footprint x footprint box around the output pixel's footprint centre.
inline constexpr const char* kBlurFS = R"(#version 450 core
uniform sampler2D uSource;   // bilinear, clamp
const float kRatio = 2.0;    // SCENES.md B3: half-size output,
const int kBlocks = 4;       // an 8x8 box = 4x4 blocks of 2x2 texels
layout(location = 0) out vec4 oColour;
void main() {
    vec2 invSize = 1.0 / vec2(textureSize(uSource, 0));
    vec2 centre = gl_FragCoord.xy * kRatio;
    float halfBox = float(kBlocks);
    vec4 sum = vec4(0.0);
    for (int j = 0; j < kBlocks; ++j)
        for (int i = 0; i < kBlocks; ++i)
            sum += texture(uSource, (centre + vec2(2.0 * float(i) + 1.0 - halfBox, 2.0 * float(j) + 1.0 - halfBox)) * invSize);
    oColour = sum * (1.0 / float(kBlocks * kBlocks));
}
)";

// stages/blend_shader.hpp: where the sphere is in front, the scene behind it read at
// an offset by the sphere's view-space normal, lerped with the sphere's colour.
inline constexpr const char* kBlendFS = R"(#version 450 core
uniform sampler2D uScene;          // bilinear, clamp (texelFetch ignores it)
uniform sampler2D uSphereColour;
uniform sampler2D uSphereNormals;
uniform mat3 uWorldToView;
uniform float uRefraction;
uniform float uOpacity;
layout(location = 0) out vec4 oColour;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 s = texelFetch(uScene, p, 0);
    vec4 c = texelFetch(uSphereColour, p, 0);
    vec3 nWorld = texelFetch(uSphereNormals, p, 0).xyz * 2.0 - 1.0;
    vec3 nView = uWorldToView * nWorld;
    vec2 uv = gl_FragCoord.xy / vec2(textureSize(uScene, 0)) + vec2(nView.x, -nView.y) * uRefraction;
    vec4 behind = (nView.x == 0.0 && nView.y == 0.0) ? s : texture(uScene, uv);
    vec4 blended = vec4(mix(behind.rgb, c.rgb, uOpacity), c.a);
    oColour = c.a < s.a ? blended : s;
}
)";

// stages/depth_of_field_shader.hpp: lerp sharp/blurred by the view-distance
// difference from the screen centre's, saturate, subtract fog; drawn straight into
// the view (alpha 1), as the frame's final view does.
inline constexpr const char* kDepthOfFieldFS = R"(#version 450 core
uniform sampler2D uSharp;
uniform sampler2D uBlurred;   // bilinear, clamp
uniform float uNear;
uniform float uFar;
uniform float uFocusScale;
uniform float uFogPerUnit;
layout(location = 0) out vec4 oColour;
float viewDistance(float d) { return uNear * uFar / (uFar - d * (uFar - uNear)); }
void main() {
    ivec2 size = textureSize(uSharp, 0);
    float centreDepth = viewDistance(texelFetch(uSharp, size / 2, 0).a);
    vec4 s = texelFetch(uSharp, ivec2(gl_FragCoord.xy), 0);
    float depth = viewDistance(s.a);
    vec4 b = texture(uBlurred, gl_FragCoord.xy / vec2(size));
    vec4 blended = clamp(mix(s, b, abs(centreDepth - depth) * uFocusScale), 0.0, 1.0);
    float fog = uFogPerUnit * depth;
    oColour = vec4(clamp(blended.rgb - fog, 0.0, 1.0), 1.0);  // straight into the opaque view
}
)";

}  // namespace peer::glsl
