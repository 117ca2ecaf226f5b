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
    metal::float3 n0_value;
    metal::float3 n2_scale;
    metal::packed_float3 n4_scale;
    float n4_lod;
    float n5_diffuse_percent;
    float n5_specular_percent;
    char _pad6[8];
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
, metal::texturecube<float, metal::access::sample> t0_ [[texture(0)]]
, metal::sampler t0_sampler [[sampler(0)]]
, metal::texturecube<float, metal::access::sample> t1_ [[texture(1)]]
, metal::sampler t1_sampler [[sampler(1)]]
) {
    const Varyings fragment_ = { clip_position, varyings_1.world_position, varyings_1.world_normal };
    metal::float3 world_position_1 = fragment_.world_position;
    metal::float3 b_normal_raw = fragment_.world_normal;
    metal::float3 b_normal = b_normal_raw * metal::rsqrt(metal::max(metal::dot(b_normal_raw, b_normal_raw), 0.000000000000000000000000000001));
    metal::float4 _e10 = frame.camera_position;
    metal::float3 b_view_dir = metal::normalize(_e10.xyz - world_position_1);
    metal::float3 n0_value = material.n0_value;
    metal::float4 _e19 = t0_.sample(t0_sampler, b_normal);
    metal::float3 _e23 = material.n2_scale;
    metal::float3 n2_color = _e19.xyz * _e23;
    metal::float3 n4_dir = metal::reflect(-(b_view_dir), b_normal);
    float _e31 = material.n4_lod;
    metal::float4 _e32 = t1_.sample(t1_sampler, n4_dir, metal::level(_e31));
    metal::float3 _e36 = material.n4_scale;
    metal::float3 n4_color = _e32.xyz * _e36;
    float _e41 = material.n5_diffuse_percent;
    metal::float3 n5_diffuse_mix = metal::mix(n0_value, n2_color * n0_value, _e41);
    float _e46 = material.n5_specular_percent;
    metal::float3 n5_color = metal::mix(n5_diffuse_mix, n4_color + n5_diffuse_mix, _e46);
    return fs_mainOutput { metal::float4(n5_color, 1.0) };
}
