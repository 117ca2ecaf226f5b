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
struct type_5 {
    metal::float4 inner[9];
};
struct Material {
    metal::float3 n0_value;
    type_5 n1_coefficients;
    float n1_scale;
    char _pad3[12];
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
    metal::float3 n1_paper = b_normal_raw * metal::rsqrt(metal::max(metal::dot(b_normal_raw, b_normal_raw), 0.000000000000000000000000000001));
    metal::float3 n0_value = material.n0_value;
    float n1_x = n1_paper.x;
    float n1_y = n1_paper.y;
    float n1_z = n1_paper.z;
    metal::float4 _e16 = material.n1_coefficients.inner[8];
    metal::float4 _e27 = material.n1_coefficients.inner[6];
    metal::float4 _e37 = material.n1_coefficients.inner[0];
    metal::float4 _e45 = material.n1_coefficients.inner[6];
    metal::float4 _e53 = material.n1_coefficients.inner[4];
    metal::float4 _e60 = material.n1_coefficients.inner[7];
    metal::float4 _e68 = material.n1_coefficients.inner[5];
    metal::float4 _e79 = material.n1_coefficients.inner[3];
    metal::float4 _e85 = material.n1_coefficients.inner[1];
    metal::float4 _e92 = material.n1_coefficients.inner[2];
    metal::float3 n1_value = ((((((0.429043 * _e16.xyz) * ((n1_x * n1_x) - (n1_y * n1_y))) + ((0.743125 * _e27.xyz) * (n1_z * n1_z))) + (0.886227 * _e37.xyz)) - (0.247708 * _e45.xyz)) + (0.858086 * (((_e53.xyz * (n1_x * n1_y)) + (_e60.xyz * (n1_x * n1_z))) + (_e68.xyz * (n1_y * n1_z))))) + (1.023328 * (((_e79.xyz * n1_x) + (_e85.xyz * n1_y)) + (_e92.xyz * n1_z)));
    float _e101 = material.n1_scale;
    metal::float3 n1_color = n1_value * _e101;
    metal::float3 n2_out = n0_value * n1_color;
    return fs_mainOutput { metal::float4(n2_out, 1.0) };
}
