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
    metal::float3 n1_scale;
};
struct Varyings {
    metal::float4 clip_position;
    metal::float3 world_position;
    metal::float3 world_normal;
};

struct vs_mainInput {
    metal::float3 vertex_position [[attribute(0)]];
    metal::float3 vertex_normal [[attribute(1)]];
};
struct vs_mainOutput {
    metal::float4 clip_position [[position]];
    metal::float3 world_position [[user(loc0), center_perspective]];
    metal::float3 world_normal [[user(loc1), center_perspective]];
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
    metal::float3 world_position = world_position4_.xyz;
    metal::float4x4 _e12 = frame.normal_matrix;
    metal::float3 world_normal = metal::normalize((_e12 * metal::float4(vertex_normal, 0.0)).xyz);
    metal::float4x4 _e21 = frame.view_proj;
    out.clip_position = _e21 * world_position4_;
    out.world_position = world_position;
    out.world_normal = world_normal;
    Varyings _e25 = out;
    const auto _tmp = _e25;
    return vs_mainOutput { _tmp.clip_position, _tmp.world_position, _tmp.world_normal };
}


struct fs_mainInput {
    metal::float3 world_position [[user(loc0), center_perspective]];
    metal::float3 world_normal [[user(loc1), center_perspective]];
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
) {
    const Varyings fragment_ = { clip_position, varyings_1.world_position, varyings_1.world_normal };
    metal::float3 world_position_1 = fragment_.world_position;
    metal::float3 b_normal_raw = fragment_.world_normal;
    metal::float3 b_normal = b_normal_raw * metal::rsqrt(metal::max(metal::dot(b_normal_raw, b_normal_raw), 0.000000000000000000000000000001));
    metal::float4 _e10 = frame.camera_position;
    metal::float3 b_view_dir = metal::normalize(_e10.xyz - world_position_1);
    metal::float3 n1_dir = metal::reflect(-(b_view_dir), b_normal);
    float n1_uv_x = n1_dir.x + ((n1_dir.x < 0.0) ? -0.000000000000000000000000000001 : 0.000000000000000000000000000001);
    float n1_uv_h = 0.5 / static_cast<float>(metal::uint2(t0_.get_width(0), t0_.get_height(0)).y);
    metal::float2 n1_uv = metal::float2(0.5 + (metal::atan2(n1_dir.z, n1_uv_x) * 0.15915494), metal::clamp(0.5 - (metal::asin(metal::clamp(n1_dir.y, -1.0, 1.0)) * 0.31830987), n1_uv_h, 1.0 - n1_uv_h));
    float n1_texel_u2_ = metal::fract(n1_uv.x + 0.5);
    metal::float2 n1_texel_dx = metal::dfdx(n1_uv);
    metal::float2 n1_texel_dy = metal::dfdy(n1_uv);
    float n1_texel_dx2_ = metal::dfdx(n1_texel_u2_);
    float n1_texel_dy2_ = metal::dfdy(n1_texel_u2_);
    float n1_texel_c = metal::sin(3.1415927 * n1_uv.y);
    metal::float2 n1_texel_gx = metal::float2(((metal::abs(n1_texel_dx2_) < metal::abs(n1_texel_dx.x)) ? n1_texel_dx2_ : n1_texel_dx.x) * n1_texel_c, n1_texel_dx.y);
    metal::float2 n1_texel_gy = metal::float2(((metal::abs(n1_texel_dy2_) < metal::abs(n1_texel_dy.x)) ? n1_texel_dy2_ : n1_texel_dy.x) * n1_texel_c, n1_texel_dy.y);
    metal::float4 n1_texel = t0_.sample(t0_sampler, n1_uv, metal::gradient2d(n1_texel_gx, n1_texel_gy));
    metal::float3 _e86 = material.n1_scale;
    metal::float3 n1_color = n1_texel.xyz * _e86;
    return fs_mainOutput { metal::float4(n1_color, 1.0) };
}
