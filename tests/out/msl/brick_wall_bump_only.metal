// language: metal2.1
#include <metal_stdlib>
#include <simd/simd.h>

using metal::uint;

struct Light {
    metal::float4 position;
    metal::float4 color;
    metal::float4 spot;
};
struct type_3 {
    Light inner[4];
};
struct Frame {
    metal::float4x4 view_proj;
    metal::float4x4 view;
    metal::float4x4 model;
    metal::float4x4 normal_matrix;
    metal::float4 camera_position;
    type_3 lights;
};
struct Material {
    float n1_strength;
    char _pad1[12];
    metal::packed_float3 n4_specular_color;
    float n4_exponent;
    metal::float3 n4_ambient;
};
struct Varyings {
    metal::float4 clip_position;
    metal::float3 world_position;
    metal::float3 world_normal;
    metal::float4 world_tangent;
    metal::float2 uv0_;
    char _pad5[8];
};

struct vs_mainInput {
    metal::float3 vertex_position [[attribute(0)]];
    metal::float3 vertex_normal [[attribute(1)]];
    metal::float4 vertex_tangent [[attribute(2)]];
    metal::float2 vertex_uv0_ [[attribute(3)]];
};
struct vs_mainOutput {
    metal::float4 clip_position [[position]];
    metal::float3 world_position [[user(loc0), center_perspective]];
    metal::float3 world_normal [[user(loc1), center_perspective]];
    metal::float4 world_tangent [[user(loc2), center_perspective]];
    metal::float2 uv0_ [[user(loc3), center_perspective]];
};
vertex vs_mainOutput vs_main(
  vs_mainInput varyings [[stage_in]]
, constant Frame& frame [[buffer(0)]]
) {
    const auto vertex_position = varyings.vertex_position;
    const auto vertex_normal = varyings.vertex_normal;
    const auto vertex_tangent = varyings.vertex_tangent;
    const auto vertex_uv0_ = varyings.vertex_uv0_;
    Varyings out = {};
    metal::float4x4 _e7 = frame.model;
    metal::float4 world_position4_ = _e7 * metal::float4(vertex_position, 1.0);
    metal::float3 world_position = world_position4_.xyz;
    metal::float4x4 _e14 = frame.normal_matrix;
    metal::float3 world_normal = metal::normalize((_e14 * metal::float4(vertex_normal, 0.0)).xyz);
    metal::float4x4 _e22 = frame.model;
    metal::float3 world_tangent_xyz_raw = (_e22 * metal::float4(vertex_tangent.xyz, 0.0)).xyz;
    metal::float3 world_tangent_xyz = world_tangent_xyz_raw * metal::rsqrt(metal::max(metal::dot(world_tangent_xyz_raw, world_tangent_xyz_raw), 0.000000000000000000000000000001));
    metal::float4 world_tangent = metal::float4(world_tangent_xyz, vertex_tangent.w);
    metal::float4x4 _e38 = frame.view_proj;
    out.clip_position = _e38 * world_position4_;
    out.world_position = world_position;
    out.world_normal = world_normal;
    out.world_tangent = world_tangent;
    out.uv0_ = vertex_uv0_;
    Varyings _e44 = out;
    const auto _tmp = _e44;
    return vs_mainOutput { _tmp.clip_position, _tmp.world_position, _tmp.world_normal, _tmp.world_tangent, _tmp.uv0_ };
}


struct fs_mainInput {
    metal::float3 world_position [[user(loc0), center_perspective]];
    metal::float3 world_normal [[user(loc1), center_perspective]];
    metal::float4 world_tangent [[user(loc2), center_perspective]];
    metal::float2 uv0_ [[user(loc3), center_perspective]];
};
struct fs_mainOutput {
    metal::float4 member_1 [[color(0)]];
};
fragment fs_mainOutput fs_main(
  fs_mainInput varyings_1 [[stage_in]]
, metal::float4 clip_position [[position]]
, constant Frame& frame [[buffer(0)]]
, constant Material& material [[buffer(1)]]
, metal::texture2d<float, metal::access::sample> t0_ [[texture(0)]]
, metal::sampler t0_sampler [[sampler(0)]]
, metal::texture2d<float, metal::access::sample> t1_ [[texture(1)]]
, metal::sampler t1_sampler [[sampler(1)]]
) {
    const Varyings fragment_ = { clip_position, varyings_1.world_position, varyings_1.world_normal, varyings_1.world_tangent, varyings_1.uv0_ };
    metal::float3 world_position_1 = fragment_.world_position;
    metal::float3 b_normal_raw = fragment_.world_normal;
    metal::float3 b_normal = b_normal_raw * metal::rsqrt(metal::max(metal::dot(b_normal_raw, b_normal_raw), 0.000000000000000000000000000001));
    metal::float3 b_tangent_xyz_raw = fragment_.world_tangent.xyz;
    metal::float3 b_tangent_xyz = b_tangent_xyz_raw * metal::rsqrt(metal::max(metal::dot(b_tangent_xyz_raw, b_tangent_xyz_raw), 0.000000000000000000000000000001));
    metal::float4 b_tangent = metal::float4(b_tangent_xyz, (fragment_.world_tangent.w >= 0.0) ? 1.0 : -1.0);
    metal::float2 b_uv0_ = fragment_.uv0_;
    metal::float4 _e26 = frame.camera_position;
    metal::float3 b_view_dir = metal::normalize(_e26.xyz - world_position_1);
    metal::float4 b_light_dir0_light = frame.lights.inner[0].position;
    metal::float3 b_light_dir0_raw = b_light_dir0_light.xyz - (world_position_1 * b_light_dir0_light.w);
    metal::float3 b_light_dir0_ = b_light_dir0_raw * metal::rsqrt(metal::max(metal::dot(b_light_dir0_raw, b_light_dir0_raw), 0.000000000000000000000000000001));
    metal::float4 _e48 = frame.lights.inner[0].color;
    metal::float3 b_light_color0_ = _e48.xyz;
    metal::float4 _e52 = t0_.sample(t0_sampler, b_uv0_);
    metal::float3 n1_d = (_e52.xyz * 2.0) - metal::float3(1.0, 1.0, 1.0);
    float n1_s = material.n1_strength;
    metal::float3 n1_m = n1_d * metal::float3(n1_s, n1_s, 1.0);
    float n1_m2_ = metal::dot(n1_m, n1_m);
    metal::float3 n1_tangent_normal = ((metal::dot(n1_d, n1_d) >= 0.0001) & (n1_m2_ > 0.000000000001)) ? metal::normalize(n1_m) : metal::float3(0.0, 0.0, 1.0);
    metal::float3 n1_frame_b = b_tangent.w * metal::cross(b_normal, b_tangent.xyz);
    metal::float3 n1_frame_p = ((b_tangent.xyz * n1_tangent_normal.x) + (n1_frame_b * n1_tangent_normal.y)) + (b_normal * n1_tangent_normal.z);
    float n1_frame_p2_ = metal::dot(n1_frame_p, n1_frame_p);
    metal::float3 n1_normal = (n1_frame_p2_ > 0.000000000001) ? metal::normalize(n1_frame_p) : b_normal;
    metal::float4 n3_rgba = t1_.sample(t1_sampler, b_uv0_);
    metal::float3 n3_rgb = n3_rgba.xyz;
    float n4_e = material.n4_exponent;
    float n4_ndl0_ = metal::dot(n1_normal, b_light_dir0_);
    float n4_c0_ = metal::dot(metal::reflect(-(b_light_dir0_), n1_normal), b_view_dir);
    float n4_s0_ = ((n4_ndl0_ > 0.0) & (n4_c0_ > 0.0)) ? metal::pow(metal::max(n4_c0_, 0.0), n4_e) : 0.0;
    metal::float3 n4_diffuse = n3_rgb * (b_light_color0_ * metal::max(n4_ndl0_, 0.0));
    metal::float3 _e125 = material.n4_specular_color;
    metal::float3 n4_specular = _e125 * (b_light_color0_ * n4_s0_);
    metal::float3 _e130 = material.n4_ambient;
    metal::float3 n4_color = ((_e130 * n3_rgb) + n4_diffuse) + n4_specular;
    return fs_mainOutput { metal::float4(n4_color, 1.0) };
}
