#version 460
#extension GL_GOOGLE_include_directive : require
// IBL precompute 5: the split-sum BRDF LUT, the second half of the split sum (Karis 2013).
// For u = N.V and v = roughness at texel centres:
//   A = integral (1 - Fc) f/F n.l dl,  B = integral Fc f/F n.l dl,  Fc = (1 - v.h)^5,
// with f the GGX / Smith-Schlick (k = alpha / 2) specular BRDF, so that the directional
// albedo is F0 * A + B. Written as packHalf2x16(A, B) into a buffer that is then copied
// into the RG16F image: RG16F storage images would need shaderStorageImageExtendedFormats.
#include "shared/ibl.h"
#include "ibl_common.glsl"

layout(local_size_x = VOLTEX_IBL_WORKGROUP, local_size_y = VOLTEX_IBL_WORKGROUP) in;
layout(std430, set = 0, binding = VOLTEX_BINDING_IBL_TARGET) writeonly buffer Lut { uint lut[]; };
layout(push_constant) uniform Push { IblPushConstants pc; };

float smithSchlickG1(float NdotX, float k) { return NdotX / (NdotX * (1.0 - k) + k); }

void main() {
    uvec2 id = gl_GlobalInvocationID.xy;
    uint size = pc.config.y;
    if (id.x >= size || id.y >= size) return;
    float NdotV = (float(id.x) + 0.5) / float(size);
    float roughness = (float(id.y) + 0.5) / float(size);
    float alpha = roughness * roughness;
    float k = alpha * 0.5;
    vec3 v = vec3(sqrt(1.0 - NdotV * NdotV), 0.0, NdotV);
    uint count = pc.config.x;
    float a = 0.0, b = 0.0;
    for (uint i = 0u; i < count; ++i) {
        // In the local frame, phi measured from the plane of v: the Hammersley set is then
        // mirror-symmetric about that plane, like the integrand, which halves the error at
        // grazing N.V compared with a rotated frame (0.005 against 0.017 at 1024 samples).
        vec3 h = sampleGGXLocal(hammersley(i, count), alpha);
        float VdotH = dot(v, h);
        vec3 l = 2.0 * VdotH * h - v;
        float NdotL = l.z;
        if (NdotL <= 0.0) continue;
        float NdotH = max(h.z, 0.0);
        VdotH = max(VdotH, 0.0);
        // f n.l / pdf with pdf = D (n.h) / (4 v.h): D cancels, leaving G v.h / (n.h n.v).
        float g = smithSchlickG1(NdotV, k) * smithSchlickG1(NdotL, k);
        float gVis = g * VdotH / (NdotH * NdotV);
        float fc = pow(1.0 - VdotH, 5.0);
        a += (1.0 - fc) * gVis;
        b += fc * gVis;
    }
    lut[id.y * size + id.x] = packHalf2x16(vec2(a, b) / float(count));
}
