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
    metal::float3 n0_sky_color;
    metal::float3 n0_ground_color;
    metal::float3 n0_sky_direction;
    metal::packed_float3 n1_value;
    float n7_strength;
};
struct Varyings {
    metal::float4 clip_position;
    metal::float3 world_position;
    metal::packed_float3 world_normal;
    float occlusion;
};

struct vs_mainInput {
    metal::float3 vertex_position [[attribute(0)]];
    metal::float3 vertex_normal [[attribute(1)]];
    float vertex_occlusion [[attribute(2)]];
};
struct vs_mainOutput {
    metal::float4 clip_position [[position]];
    metal::float3 world_position [[user(loc0), center_perspective]];
    metal::float3 world_normal [[user(loc1), center_perspective]];
    float occlusion [[user(loc2), center_perspective]];
};
vertex vs_mainOutput vs_main(
  vs_mainInput varyings [[stage_in]]
, constant Frame& frame [[buffer(0)]]
) {
    const auto vertex_position = varyings.vertex_position;
    const auto vertex_normal = varyings.vertex_normal;
    const auto vertex_occlusion = varyings.vertex_occlusion;
    Varyings out = {};
    metal::float4x4 _e6 = frame.model;
    metal::float4 world_position4_ = _e6 * metal::float4(vertex_position, 1.0);
    metal::float3 world_position = world_position4_.xyz;
    metal::float4x4 _e13 = frame.normal_matrix;
    metal::float3 world_normal = metal::normalize((_e13 * metal::float4(vertex_normal, 0.0)).xyz);
    metal::float4x4 _e22 = frame.view_proj;
    out.clip_position = _e22 * world_position4_;
    out.world_position = world_position;
    out.world_normal = world_normal;
    out.occlusion = vertex_occlusion;
    Varyings _e27 = out;
    const auto _tmp = _e27;
    return vs_mainOutput { _tmp.clip_position, _tmp.world_position, _tmp.world_normal, _tmp.occlusion };
}


struct fs_mainInput {
    metal::float3 world_position [[user(loc0), center_perspective]];
    metal::float3 world_normal [[user(loc1), center_perspective]];
    float occlusion [[user(loc2), center_perspective]];
};
struct fs_mainOutput {
    metal::float4 member_1 [[color(0)]];
};
fragment fs_mainOutput fs_main(
  fs_mainInput varyings_1 [[stage_in]]
, metal::float4 clip_position [[position]]
, constant Frame& frame [[buffer(0)]]
, constant Material& material [[buffer(1)]]
) {
    const Varyings fragment_ = { clip_position, varyings_1.world_position, varyings_1.world_normal, varyings_1.occlusion };
    metal::float3 world_position_1 = fragment_.world_position;
    metal::float3 b_normal_raw = fragment_.world_normal;
    metal::float3 b_normal = b_normal_raw * metal::rsqrt(metal::max(metal::dot(b_normal_raw, b_normal_raw), 0.000000000000000000000000000001));
    float n7_ao = fragment_.occlusion;
    metal::float4 b_light_dir0_light = frame.lights.inner[0].position;
    metal::float3 b_light_dir0_raw = b_light_dir0_light.xyz - (world_position_1 * b_light_dir0_light.w);
    metal::float3 b_light_dir0_ = b_light_dir0_raw * metal::rsqrt(metal::max(metal::dot(b_light_dir0_raw, b_light_dir0_raw), 0.000000000000000000000000000001));
    metal::float4 _e27 = frame.lights.inner[0].color;
    metal::float3 b_light_color0_ = _e27.xyz;
    metal::float3 _e31 = material.n0_sky_direction;
    float n0_cos = metal::dot(b_normal, _e31);
    float n0_sky_weight = 0.5 + (0.5 * n0_cos);
    metal::float3 _e39 = material.n0_ground_color;
    metal::float3 _e42 = material.n0_sky_color;
    metal::float3 n0_color = metal::mix(_e39, _e42, n0_sky_weight);
    metal::float3 n1_value = material.n1_value;
    metal::float3 n2_out = n0_color * n1_value;
    float n3_out = metal::dot(b_normal, b_light_dir0_);
    float n4_out = metal::max(n3_out, 0.0);
    metal::float3 n5_out = b_light_color0_ * n4_out;
    metal::float3 n6_out = n5_out * n1_value;
    float _e56 = material.n7_strength;
    float n7_v = metal::mix(1.0, metal::saturate(n7_ao), _e56);
    metal::float3 n7_color = (n2_out * n7_v) + n6_out;
    return fs_mainOutput { metal::float4(n7_color, 1.0) };
}
