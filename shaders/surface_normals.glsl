// The shading normal of a surface point: the ONE definition, for rasterised surfaces
// (gbuffer.frag) and for ray hits on blended ones (transparent_common.glsl), so a blended
// surface lit in front of an opaque one of the same material shades alike.
#ifndef VOLTEX_SURFACE_NORMALS_GLSL
#define VOLTEX_SURFACE_NORMALS_GLSL

// ng: the unit geometric normal, already turned toward the viewer. interpolated: the
// interpolated vertex normal in world space (any length; zero where the mesh has none).
// tangent: world xyz (zero where none), w the bitangent sign. mapped: the material has a
// normal texture, whose sample is tn (xyz * 2 - 1, tangent space) and scale normalTexture.scale.
//
// The shading frame is reversed where the interpolated normal points away from the side seen
// (a back face, or a file whose normals disagree with its winding), and the tangent frame is
// re-orthogonalised against the normal (skinned meshes bend both, not exactly alike). A
// normal (interpolated or mapped) that points below the surface seen is pulled back just
// above it: lighting from behind the geometry the shadow rays leave would be a leak.
vec3 surfaceShadingNormal(vec3 ng, vec3 interpolated, vec4 tangent, bool mapped, vec3 tn, float scale) {
    vec3 ns = length(interpolated) > 0.0 ? normalize(interpolated) : ng;
    const bool reversed = dot(ns, ng) < 0.0;
    if (mapped && dot(tangent.xyz, tangent.xyz) > 0.0) {
        vec3 t = normalize(tangent.xyz - ns * dot(ns, tangent.xyz));
        vec3 b = cross(ns, t) * (tangent.w < 0.0 ? -1.0 : 1.0);
        tn.xy *= scale;
        vec3 perturbed = t * tn.x + b * tn.y + ns * tn.z;
        if (dot(perturbed, perturbed) > 1e-12) ns = normalize(perturbed);
    }
    if (reversed) ns = -ns;
    const float below = dot(ns, ng);
    if (below < 0.0) ns = normalize(ns - ng * (below * 1.01));
    return ns;
}

#endif
