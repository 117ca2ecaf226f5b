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
    metal::float3 n1_value;
    metal::float3 n5_value;
    metal::packed_float3 n9_value;
    float n13_strength;
    metal::float3 n14_scale;
    metal::packed_float3 n16_scale;
    float n16_lod;
    float n17_diffuse_percent;
    float n17_specular_percent;
    float n19_strength;
    char _pad10[4];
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
, metal::texturecube<float, metal::access::sample> t1_ [[texture(1)]]
, metal::sampler t1_sampler [[sampler(1)]]
, metal::texture2d<float, metal::access::sample> t2_ [[texture(2)]]
, metal::sampler t2_sampler [[sampler(2)]]
, metal::texturecube<float, metal::access::sample> t3_ [[texture(3)]]
, metal::sampler t3_sampler [[sampler(3)]]
, metal::texture2d<float, metal::access::sample> t4_ [[texture(4)]]
, metal::sampler t4_sampler [[sampler(4)]]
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
    metal::float3 n1_value = material.n1_value;
    float n2_x = fragment_.uv0_.x;
    float n2_y = fragment_.uv0_.y;
    metal::float3 n3_out = metal::float3(n2_x, n2_y, 1.0);
    float n4_out = metal::dot(n1_value, n3_out);
    metal::float3 n5_value = material.n5_value;
    float n6_out = metal::dot(n5_value, n3_out);
    metal::float2 n7_out = metal::float2(n4_out, n6_out);
    metal::float4 n8_rgba = t0_.sample(t0_sampler, n7_out);
    metal::float3 n8_rgb = n8_rgba.xyz;
    metal::float3 n9_value = material.n9_value;
    metal::float3 n10_out = n8_rgb * n9_value;
    metal::float4 _e53 = t2_.sample(t2_sampler, n7_out);
    metal::float3 n13_d = (_e53.xyz * 2.0) - metal::float3(1.0, 1.0, 1.0);
    float n13_s = material.n13_strength;
    metal::float3 n13_m = n13_d * metal::float3(n13_s, n13_s, 1.0);
    float n13_m2_ = metal::dot(n13_m, n13_m);
    metal::float3 n13_tangent_normal = ((metal::dot(n13_d, n13_d) >= 0.0001) & (n13_m2_ > 0.000000000001)) ? metal::normalize(n13_m) : metal::float3(0.0, 0.0, 1.0);
    metal::float3 n13_frame_b = b_tangent.w * metal::cross(b_normal, b_tangent.xyz);
    metal::float3 n13_frame_p = ((b_tangent.xyz * n13_tangent_normal.x) + (n13_frame_b * n13_tangent_normal.y)) + (b_normal * n13_tangent_normal.z);
    float n13_frame_p2_ = metal::dot(n13_frame_p, n13_frame_p);
    metal::float3 n13_normal = (n13_frame_p2_ > 0.000000000001) ? metal::normalize(n13_frame_p) : b_normal;
    metal::float4 _e101 = t1_.sample(t1_sampler, n13_normal);
    metal::float3 _e105 = material.n14_scale;
    metal::float3 n14_color = _e101.xyz * _e105;
    metal::float3 n16_dir = metal::reflect(-(b_view_dir), n13_normal);
    float _e113 = material.n16_lod;
    metal::float4 _e114 = t3_.sample(t3_sampler, n16_dir, metal::level(_e113));
    metal::float3 _e118 = material.n16_scale;
    metal::float3 n16_color = _e114.xyz * _e118;
    float _e123 = material.n17_diffuse_percent;
    metal::float3 n17_diffuse_mix = metal::mix(n10_out, n14_color * n10_out, _e123);
    float _e128 = material.n17_specular_percent;
    metal::float3 n17_color = metal::mix(n17_diffuse_mix, n16_color + n17_diffuse_mix, _e128);
    metal::float4 _e132 = t4_.sample(t4_sampler, n7_out);
    float n19_ao = _e132.x;
    float _e137 = material.n19_strength;
    float n19_v = metal::mix(1.0, metal::saturate(n19_ao), _e137);
    metal::float3 n19_color = n17_color * n19_v;
    return fs_mainOutput { metal::float4(n19_color, 1.0) };
}
