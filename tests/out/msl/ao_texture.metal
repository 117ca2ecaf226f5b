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
    float n4_strength;
};
struct Varyings {
    metal::float4 clip_position;
    metal::float3 world_normal;
    metal::float2 uv1_;
    char _pad3[8];
};

struct vs_mainInput {
    metal::float3 vertex_position [[attribute(0)]];
    metal::float3 vertex_normal [[attribute(1)]];
    metal::float2 vertex_uv1_ [[attribute(2)]];
};
struct vs_mainOutput {
    metal::float4 clip_position [[position]];
    metal::float3 world_normal [[user(loc0), center_perspective]];
    metal::float2 uv1_ [[user(loc1), center_perspective]];
};
vertex vs_mainOutput vs_main(
  vs_mainInput varyings [[stage_in]]
, constant Frame& frame [[buffer(0)]]
) {
    const auto vertex_position = varyings.vertex_position;
    const auto vertex_normal = varyings.vertex_normal;
    const auto vertex_uv1_ = varyings.vertex_uv1_;
    Varyings out = {};
    metal::float4x4 _e6 = frame.model;
    metal::float4 world_position4_ = _e6 * metal::float4(vertex_position, 1.0);
    metal::float4x4 _e12 = frame.normal_matrix;
    metal::float3 world_normal = metal::normalize((_e12 * metal::float4(vertex_normal, 0.0)).xyz);
    metal::float4x4 _e21 = frame.view_proj;
    out.clip_position = _e21 * world_position4_;
    out.world_normal = world_normal;
    out.uv1_ = vertex_uv1_;
    Varyings _e25 = out;
    const auto _tmp = _e25;
    return vs_mainOutput { _tmp.clip_position, _tmp.world_normal, _tmp.uv1_ };
}


struct fs_mainInput {
    metal::float3 world_normal [[user(loc0), center_perspective]];
    metal::float2 uv1_ [[user(loc1), center_perspective]];
};
struct fs_mainOutput {
    metal::float4 member_1 [[color(0)]];
};
fragment fs_mainOutput fs_main(
  fs_mainInput varyings_1 [[stage_in]]
, metal::float4 clip_position [[position]]
, constant Material& material [[buffer(1)]]
, metal::texture2d<float, metal::access::sample> t0_ [[texture(0)]]
, metal::sampler t0_sampler [[sampler(0)]]
) {
    const Varyings fragment_ = { clip_position, varyings_1.world_normal, varyings_1.uv1_ };
    metal::float3 b_normal_raw = fragment_.world_normal;
    metal::float3 b_normal = b_normal_raw * metal::rsqrt(metal::max(metal::dot(b_normal_raw, b_normal_raw), 0.000000000000000000000000000001));
    metal::float2 b_uv1_ = fragment_.uv1_;
    metal::float3 _e10 = material.n0_sky_direction;
    float n0_cos = metal::dot(b_normal, _e10);
    float n0_sky_weight = 0.5 + (0.5 * n0_cos);
    metal::float3 _e18 = material.n0_ground_color;
    metal::float3 _e21 = material.n0_sky_color;
    metal::float3 n0_color = metal::mix(_e18, _e21, n0_sky_weight);
    metal::float3 n1_value = material.n1_value;
    metal::float3 n2_out = n0_color * n1_value;
    metal::float4 _e29 = t0_.sample(t0_sampler, b_uv1_);
    float n4_ao = _e29.x;
    float _e34 = material.n4_strength;
    float n4_v = metal::mix(1.0, metal::saturate(n4_ao), _e34);
    metal::float3 n4_color = n2_out * n4_v;
    return fs_mainOutput { metal::float4(n4_color, 1.0) };
}
