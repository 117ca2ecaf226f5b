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
    metal::float2 uv0_;
    char _pad4[8];
};

metal::float3 sl_perturb_normal_cotangent(
    metal::float3 n,
    metal::float3 normal,
    metal::float3 dp1_,
    metal::float3 dp2_,
    metal::float2 duv1_,
    metal::float2 duv2_
) {
    float sp = metal::max(metal::dot(dp1_, dp1_), metal::dot(dp2_, dp2_));
    float su = metal::max(metal::dot(duv1_, duv1_), metal::dot(duv2_, duv2_));
    float kp = (sp > 0.0000000000000000000000000000000000001) ? metal::rsqrt(metal::max(sp, 0.0000000000000000000000000000000000001)) : 0.0;
    float ku = (su > 0.0000000000000000000000000000000000001) ? metal::rsqrt(metal::max(su, 0.0000000000000000000000000000000000001)) : 0.0;
    metal::float3 dp2perp = metal::cross(dp2_ * kp, normal);
    metal::float3 dp1perp = metal::cross(normal, dp1_ * kp);
    float sd = (metal::dot(normal, metal::cross(dp1_, dp2_)) >= 0.0) ? 1.0 : -1.0;
    metal::float3 t = ((dp2perp * (duv1_.x * ku)) + (dp1perp * (duv2_.x * ku))) * sd;
    metal::float3 b = ((dp2perp * (duv1_.y * ku)) + (dp1perp * (duv2_.y * ku))) * -(sd);
    float m = metal::max(metal::dot(t, t), metal::dot(b, b));
    float s = (m > 0.00000000000000000001) ? metal::rsqrt(metal::max(m, 0.00000000000000000001)) : 0.0;
    metal::float3 p = ((t * (s * n.x)) + (b * (s * n.y))) + (normal * n.z);
    float p2_ = metal::dot(p, p);
    return (p2_ > 0.000000000001) ? (p * metal::rsqrt(metal::max(p2_, 0.000000000000000000000000000001))) : normal;
}

struct vs_mainInput {
    metal::float3 vertex_position [[attribute(0)]];
    metal::float3 vertex_normal [[attribute(1)]];
    metal::float2 vertex_uv0_ [[attribute(2)]];
};
struct vs_mainOutput {
    metal::float4 clip_position [[position]];
    metal::float3 world_position [[user(loc0), center_perspective]];
    metal::float3 world_normal [[user(loc1), center_perspective]];
    metal::float2 uv0_ [[user(loc2), center_perspective]];
};
vertex vs_mainOutput vs_main(
  vs_mainInput varyings [[stage_in]]
, constant Frame& frame [[buffer(0)]]
) {
    const auto vertex_position = varyings.vertex_position;
    const auto vertex_normal = varyings.vertex_normal;
    const auto vertex_uv0_ = varyings.vertex_uv0_;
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
    out.uv0_ = vertex_uv0_;
    Varyings _e27 = out;
    const auto _tmp = _e27;
    return vs_mainOutput { _tmp.clip_position, _tmp.world_position, _tmp.world_normal, _tmp.uv0_ };
}


struct fs_mainInput {
    metal::float3 world_position [[user(loc0), center_perspective]];
    metal::float3 world_normal [[user(loc1), center_perspective]];
    metal::float2 uv0_ [[user(loc2), center_perspective]];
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
    const Varyings fragment_ = { clip_position, varyings_1.world_position, varyings_1.world_normal, varyings_1.uv0_ };
    metal::float3 b_position = fragment_.world_position;
    metal::float3 b_normal_raw = fragment_.world_normal;
    metal::float3 b_normal = b_normal_raw * metal::rsqrt(metal::max(metal::dot(b_normal_raw, b_normal_raw), 0.000000000000000000000000000001));
    metal::float2 b_uv0_ = fragment_.uv0_;
    metal::float4 _e11 = frame.camera_position;
    metal::float3 b_view_dir = metal::normalize(_e11.xyz - b_position);
    metal::float4 b_light_dir0_light = frame.lights.inner[0].position;
    metal::float3 b_light_dir0_raw = b_light_dir0_light.xyz - (b_position * b_light_dir0_light.w);
    metal::float3 b_light_dir0_ = b_light_dir0_raw * metal::rsqrt(metal::max(metal::dot(b_light_dir0_raw, b_light_dir0_raw), 0.000000000000000000000000000001));
    metal::float4 _e33 = frame.lights.inner[0].color;
    metal::float3 b_light_color0_ = _e33.xyz;
    metal::float4 _e37 = t0_.sample(t0_sampler, b_uv0_);
    metal::float3 n1_d = (_e37.xyz * 2.0) - metal::float3(1.0, 1.0, 1.0);
    float n1_s = material.n1_strength;
    metal::float3 n1_m = n1_d * metal::float3(n1_s, n1_s, 1.0);
    float n1_m2_ = metal::dot(n1_m, n1_m);
    metal::float3 n1_tangent_normal = ((metal::dot(n1_d, n1_d) >= 0.0001) & (n1_m2_ > 0.000000000001)) ? metal::normalize(n1_m) : metal::float3(0.0, 0.0, 1.0);
    metal::float3 _e65 = metal::dfdx(b_position);
    metal::float3 _e66 = metal::dfdy(b_position);
    metal::float2 _e67 = metal::dfdx(b_uv0_);
    metal::float2 _e68 = metal::dfdy(b_uv0_);
    metal::float3 _e69 = sl_perturb_normal_cotangent(n1_tangent_normal, b_normal, _e65, _e66, _e67, _e68);
    metal::float4 n3_rgba = t1_.sample(t1_sampler, b_uv0_);
    metal::float3 n3_rgb = n3_rgba.xyz;
    float n4_e = material.n4_exponent;
    float n4_ndl0_ = metal::dot(_e69, b_light_dir0_);
    float n4_c0_ = metal::dot(metal::reflect(-(b_light_dir0_), _e69), b_view_dir);
    float n4_s0_ = ((n4_ndl0_ > 0.0) & (n4_c0_ > 0.0)) ? metal::pow(metal::max(n4_c0_, 0.0), n4_e) : 0.0;
    metal::float3 n4_diffuse = n3_rgb * (b_light_color0_ * metal::max(n4_ndl0_, 0.0));
    metal::float3 _e97 = material.n4_specular_color;
    metal::float3 n4_specular = _e97 * (b_light_color0_ * n4_s0_);
    metal::float3 _e102 = material.n4_ambient;
    metal::float3 n4_color = ((_e102 * n3_rgb) + n4_diffuse) + n4_specular;
    return fs_mainOutput { metal::float4(n4_color, 1.0) };
}
