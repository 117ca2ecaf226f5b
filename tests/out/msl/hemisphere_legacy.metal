// language: metal2.1
#include <metal_stdlib>
#include <simd/simd.h>

using metal::uint;

struct Light {
    metal::float4 position;
    metal::float4 color;
    metal::float4 spot;
};
struct type_2 {
    Light inner[4];
};
struct Frame {
    metal::float4x4 view_proj;
    metal::float4x4 view;
    metal::float4x4 model;
    metal::float4x4 normal_matrix;
    metal::float4 camera_position;
    type_2 lights;
};
struct Material {
    metal::float3 n0_value;
    metal::float3 n1_sky_color;
    metal::float3 n1_ground_color;
    metal::float3 n1_sky_direction;
};
struct Varyings {
    metal::float4 clip_position;
    metal::float3 world_normal;
};

struct vs_mainInput {
    metal::float3 vertex_position [[attribute(0)]];
    metal::float3 vertex_normal [[attribute(1)]];
};
struct vs_mainOutput {
    metal::float4 clip_position [[position]];
    metal::float3 world_normal [[user(loc0), center_perspective]];
};
vertex vs_mainOutput vs_main(
  vs_mainInput varyings [[stage_in]]
, constant Frame& frame [[buffer(0)]]
) {
    const auto vertex_position = varyings.vertex_position;
    const auto vertex_normal = varyings.vertex_normal;
    Varyings out = {};
    metal::float4x4 _e5 = frame.model;
    metal::float4 world_position4_ = _e5 * metal::float4(vertex_position, 1.0);
    metal::float4x4 _e11 = frame.normal_matrix;
    metal::float3 world_normal = metal::normalize((_e11 * metal::float4(vertex_normal, 0.0)).xyz);
    metal::float4x4 _e20 = frame.view_proj;
    out.clip_position = _e20 * world_position4_;
    out.world_normal = world_normal;
    Varyings _e23 = out;
    const auto _tmp = _e23;
    return vs_mainOutput { _tmp.clip_position, _tmp.world_normal };
}


struct fs_mainInput {
    metal::float3 world_normal [[user(loc0), center_perspective]];
};
struct fs_mainOutput {
    metal::float4 member_1 [[color(0)]];
};
fragment fs_mainOutput fs_main(
  fs_mainInput varyings_1 [[stage_in]]
, metal::float4 clip_position [[position]]
, constant Material& material [[buffer(1)]]
) {
    const Varyings fragment_ = { clip_position, varyings_1.world_normal };
    metal::float3 b_normal_raw = fragment_.world_normal;
    metal::float3 b_normal = b_normal_raw * metal::rsqrt(metal::max(metal::dot(b_normal_raw, b_normal_raw), 0.000000000000000000000000000001));
    metal::float3 n0_value = material.n0_value;
    metal::float3 _e12 = material.n1_sky_direction;
    float n1_cos = metal::dot(b_normal, _e12);
    float n1_sin = metal::sqrt(metal::max(1.0 - (n1_cos * n1_cos), 0.0));
    float n1_sky_weight = (n1_cos >= 0.0) ? (1.0 - (0.5 * n1_sin)) : (0.5 * n1_sin);
    metal::float3 _e31 = material.n1_ground_color;
    metal::float3 _e34 = material.n1_sky_color;
    metal::float3 n1_color = metal::mix(_e31, _e34, n1_sky_weight);
    metal::float3 n2_out = n0_value * n1_color;
    return fs_mainOutput { metal::float4(n2_out, 1.0) };
}
