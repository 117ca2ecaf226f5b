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
    metal::packed_float3 n5_value;
    float n8_strength;
    metal::packed_float3 n11_value;
    float n16_value;
    float n18_value;
    float n22_value;
    char _pad7[8];
    metal::float3 n27_value;
    metal::float4 n32_ranges;
    float n32_max_lod;
    char _pad10[12];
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
, metal::texture2d<float, metal::access::sample> t2_ [[texture(2)]]
, metal::sampler t2_sampler [[sampler(2)]]
, metal::texture2d<float, metal::access::sample> t3_ [[texture(3)]]
, metal::sampler t3_sampler [[sampler(3)]]
, metal::texture2d<float, metal::access::sample> t4_ [[texture(4)]]
, metal::sampler t4_sampler [[sampler(4)]]
, metal::texturecube<float, metal::access::sample> t5_ [[texture(5)]]
, metal::sampler t5_sampler [[sampler(5)]]
, metal::texturecube<float, metal::access::sample> t6_ [[texture(6)]]
, metal::sampler t6_sampler [[sampler(6)]]
, metal::texture2d<float, metal::access::sample> t7_ [[texture(7)]]
, metal::sampler t7_sampler [[sampler(7)]]
) {
    const Varyings fragment_ = { clip_position, varyings_1.world_position, varyings_1.world_normal, varyings_1.world_tangent, varyings_1.uv0_ };
    metal::float3 b_position = fragment_.world_position;
    metal::float3 b_normal_raw = fragment_.world_normal;
    metal::float3 b_normal = b_normal_raw * metal::rsqrt(metal::max(metal::dot(b_normal_raw, b_normal_raw), 0.000000000000000000000000000001));
    metal::float3 b_tangent_xyz_raw = fragment_.world_tangent.xyz;
    metal::float3 b_tangent_xyz = b_tangent_xyz_raw * metal::rsqrt(metal::max(metal::dot(b_tangent_xyz_raw, b_tangent_xyz_raw), 0.000000000000000000000000000001));
    metal::float4 b_tangent = metal::float4(b_tangent_xyz, (fragment_.world_tangent.w >= 0.0) ? 1.0 : -1.0);
    metal::float2 b_uv0_ = fragment_.uv0_;
    metal::float4 _e26 = frame.camera_position;
    metal::float3 b_view_dir = metal::normalize(_e26.xyz - b_position);
    metal::float4 _e34 = frame.lights.inner[0].color;
    metal::float3 b_light_color0_ = _e34.xyz;
    metal::float4 b_light_position0_ = frame.lights.inner[0].position;
    float b_light_range0_ = frame.lights.inner[0].color.w;
    metal::float4 b_light_spot0_ = frame.lights.inner[0].spot;
    metal::float3 n1_value = material.n1_value;
    float n2_x = fragment_.uv0_.x;
    float n2_y = fragment_.uv0_.y;
    metal::float3 n3_out = metal::float3(n2_x, n2_y, 1.0);
    float n4_out = metal::dot(n1_value, n3_out);
    metal::float3 n5_value = material.n5_value;
    float n6_out = metal::dot(n5_value, n3_out);
    metal::float2 n7_out = metal::float2(n4_out, n6_out);
    metal::float4 _e67 = t0_.sample(t0_sampler, n7_out);
    metal::float3 n8_d = (_e67.xyz * 2.0) - metal::float3(1.0, 1.0, 1.0);
    float n8_s = material.n8_strength;
    metal::float3 n8_m = n8_d * metal::float3(n8_s, n8_s, 1.0);
    float n8_m2_ = metal::dot(n8_m, n8_m);
    metal::float3 n8_tangent_normal = ((metal::dot(n8_d, n8_d) >= 0.0001) & (n8_m2_ > 0.000000000001)) ? metal::normalize(n8_m) : metal::float3(0.0, 0.0, 1.0);
    metal::float3 n8_frame_b = b_tangent.w * metal::cross(b_normal, b_tangent.xyz);
    metal::float3 n8_frame_p = ((b_tangent.xyz * n8_tangent_normal.x) + (n8_frame_b * n8_tangent_normal.y)) + (b_normal * n8_tangent_normal.z);
    float n8_frame_p2_ = metal::dot(n8_frame_p, n8_frame_p);
    metal::float3 n8_normal = (n8_frame_p2_ > 0.000000000001) ? metal::normalize(n8_frame_p) : b_normal;
    metal::float4 n10_rgba = t1_.sample(t1_sampler, n7_out);
    metal::float3 n10_rgb = n10_rgba.xyz;
    metal::float3 n11_value = material.n11_value;
    metal::float3 n12_out = n10_rgb * n11_value;
    metal::float4 n14_rgba = t2_.sample(t2_sampler, n7_out);
    float n15_y = n14_rgba.y;
    float n15_z = n14_rgba.z;
    float n16_value = material.n16_value;
    float n17_out = n15_z * n16_value;
    float n18_value = material.n18_value;
    float n19_out = n15_y * n18_value;
    metal::float4 n21_rgba = t3_.sample(t3_sampler, n7_out);
    float n21_r = n21_rgba.x;
    float n22_value = material.n22_value;
    float n23_out = 1.0 - n22_value;
    float n24_out = metal::mix(n21_r, 1.0, n23_out);
    metal::float4 n26_rgba = t4_.sample(t4_sampler, n7_out);
    metal::float3 n26_rgb = n26_rgba.xyz;
    metal::float3 n27_value = material.n27_value;
    metal::float3 n28_out = n26_rgb * n27_value;
    metal::float3 n32_base = metal::saturate(n12_out);
    float n32_metallic = metal::saturate(n17_out);
    float n32_roughness = metal::saturate(n19_out);
    float n32_nov = metal::max(metal::dot(n8_normal, b_view_dir), 0.0001);
    metal::float3 n32_c_diff = n32_base * (1.0 - n32_metallic);
    metal::float3 n32_f0_ = metal::mix(metal::float3(0.04, 0.04, 0.04), n32_base, n32_metallic);
    float n32_r_lights = metal::max(n32_roughness, 0.045);
    float n32_alpha = n32_r_lights * n32_r_lights;
    float n32_a2_ = n32_alpha * n32_alpha;
    float n32_one_minus_a2_ = 1.0 - n32_a2_;
    float n32_vis_v = metal::sqrt(((n32_nov * n32_nov) * n32_one_minus_a2_) + n32_a2_);
    metal::float3 n32_to0_ = b_light_position0_.xyz - (b_position * b_light_position0_.w);
    float n32_d2_0_ = metal::dot(n32_to0_, n32_to0_);
    metal::float3 n32_l0_ = n32_to0_ * metal::rsqrt(metal::max(n32_d2_0_, 0.000000000000000000000000000001));
    float _e189 = material.n32_ranges.x;
    float n32_range0_ = (b_light_range0_ > 0.0) ? b_light_range0_ : _e189;
    float n32_q0_ = n32_d2_0_ / metal::max(n32_range0_ * n32_range0_, 0.000000000000000000000000000001);
    float n32_window0_ = metal::saturate(1.0 - (n32_q0_ * n32_q0_));
    float n32_falloff0_ = (b_light_position0_.w > 0.0) ? (((n32_range0_ > 0.0) ? (n32_window0_ * n32_window0_) : 1.0) / metal::max(n32_d2_0_, 0.0001)) : 1.0;
    float n32_cone0_ = metal::saturate((metal::dot(-(n32_l0_), b_light_spot0_.xyz) + b_light_spot0_.w) + 1.0);
    float n32_attenuation0_ = n32_falloff0_ * (n32_cone0_ * n32_cone0_);
    metal::float3 n32_h0_raw = n32_l0_ + b_view_dir;
    metal::float3 n32_h0_ = n32_h0_raw * metal::rsqrt(metal::max(metal::dot(n32_h0_raw, n32_h0_raw), 0.000000000000000000000000000001));
    float n32_nol0_ = metal::max(metal::dot(n8_normal, n32_l0_), 0.0);
    float n32_noh0_ = metal::saturate(metal::dot(n8_normal, n32_h0_));
    float n32_dd0_ = ((n32_noh0_ * n32_noh0_) * (n32_a2_ - 1.0)) + 1.0;
    float n32_spec0_ = (n32_a2_ / ((3.1415927 * n32_dd0_) * n32_dd0_)) * (0.5 / metal::max((n32_nol0_ * n32_vis_v) + (n32_nov * metal::sqrt(((n32_nol0_ * n32_nol0_) * n32_one_minus_a2_) + n32_a2_)), 0.000000000000000000000000000001));
    float n32_fc0_ = 1.0 - metal::saturate(metal::dot(b_view_dir, n32_h0_));
    float n32_fc5_0_ = ((n32_fc0_ * n32_fc0_) * (n32_fc0_ * n32_fc0_)) * n32_fc0_;
    metal::float3 n32_fresnel0_ = n32_f0_ + ((metal::float3(1.0, 1.0, 1.0) - n32_f0_) * n32_fc5_0_);
    metal::float3 n32_direct = (((((metal::float3(1.0, 1.0, 1.0) - n32_fresnel0_) * n32_c_diff) * 0.31830987) + (n32_fresnel0_ * n32_spec0_)) * b_light_color0_) * (n32_attenuation0_ * n32_nol0_);
    metal::float4 _e287 = t6_.sample(t6_sampler, n8_normal);
    metal::float3 n32_irradiance = _e287.xyz;
    metal::float3 n32_reflected = metal::reflect(-(b_view_dir), n8_normal);
    float _e293 = material.n32_max_lod;
    float n32_lod = n32_roughness * _e293;
    metal::float4 _e297 = t5_.sample(t5_sampler, n32_reflected, metal::level(n32_lod));
    metal::float3 n32_prefiltered = _e297.xyz;
    float n32_dfg_size = static_cast<float>(metal::uint2(t7_.get_width(0), t7_.get_height(0)).x);
    metal::float4 _e316 = t7_.sample(t7_sampler, ((metal::float2(n32_nov, n32_roughness) * (n32_dfg_size - 1.0)) + metal::float2(0.5)) / metal::float2(n32_dfg_size), metal::level(0.0));
    metal::float2 n32_dfg = metal::max(_e316.xy, metal::float2(0.0, 0.0));
    metal::float3 n32_indirect = (((n32_c_diff * n32_irradiance) * 0.31830987) + (n32_prefiltered * ((n32_f0_ * n32_dfg.x) + metal::float3(n32_dfg.y)))) * metal::saturate(n24_out);
    metal::float3 n32_color = (n32_direct + n32_indirect) + n28_out;
    return fs_mainOutput { metal::float4(n32_color, 1.0) };
}
