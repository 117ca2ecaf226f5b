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
    float n3_scale;
    float n3_bias;
    float n4_strength;
    char _pad3[4];
    metal::packed_float3 n7_specular_color;
    float n7_exponent;
    metal::float3 n7_ambient;
};
struct Varyings {
    metal::float4 clip_position;
    metal::float2 uv0_;
    char _pad2[8];
    metal::float3 n2_view;
    metal::float3 n2_light0_;
};

struct vs_mainInput {
    metal::float3 vertex_position [[attribute(0)]];
    metal::float3 vertex_normal [[attribute(1)]];
    metal::float4 vertex_tangent [[attribute(2)]];
    metal::float2 vertex_uv0_ [[attribute(3)]];
};
struct vs_mainOutput {
    metal::float4 clip_position [[position]];
    metal::float2 uv0_ [[user(loc0), center_perspective]];
    metal::float3 n2_view [[user(loc1), center_perspective]];
    metal::float3 n2_light0_ [[user(loc2), center_perspective]];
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
    metal::float3 b_position = world_position4_.xyz;
    metal::float4x4 _e14 = frame.normal_matrix;
    metal::float3 b_normal = metal::normalize((_e14 * metal::float4(vertex_normal, 0.0)).xyz);
    metal::float4x4 _e22 = frame.model;
    metal::float3 world_tangent_xyz_raw = (_e22 * metal::float4(vertex_tangent.xyz, 0.0)).xyz;
    metal::float3 world_tangent_xyz = world_tangent_xyz_raw * metal::rsqrt(metal::max(metal::dot(world_tangent_xyz_raw, world_tangent_xyz_raw), 0.000000000000000000000000000001));
    metal::float4 b_tangent = metal::float4(world_tangent_xyz, vertex_tangent.w);
    metal::float4x4 _e38 = frame.view_proj;
    out.clip_position = _e38 * world_position4_;
    metal::float4 _e42 = frame.camera_position;
    metal::float3 b_camera_position = _e42.xyz;
    metal::float4 b_light_dir0_light = frame.lights.inner[0].position;
    metal::float3 b_light_dir0_raw = b_light_dir0_light.xyz - (b_position * b_light_dir0_light.w);
    metal::float3 n2_light0_in = b_light_dir0_raw * metal::rsqrt(metal::max(metal::dot(b_light_dir0_raw, b_light_dir0_raw), 0.000000000000000000000000000001));
    metal::float3 n2_b = ((b_tangent.w >= 0.0) ? 1.0 : -1.0) * metal::cross(b_normal, b_tangent.xyz);
    metal::float3 n2_view_in = b_camera_position - b_position;
    metal::float3 n2_view = metal::float3(metal::dot(b_tangent.xyz, n2_view_in), metal::dot(n2_b, n2_view_in), metal::dot(b_normal, n2_view_in));
    metal::float3 n2_light0_ = metal::float3(metal::dot(b_tangent.xyz, n2_light0_in), metal::dot(n2_b, n2_light0_in), metal::dot(b_normal, n2_light0_in));
    out.uv0_ = vertex_uv0_;
    out.n2_view = n2_view;
    out.n2_light0_ = n2_light0_;
    Varyings _e81 = out;
    const auto _tmp = _e81;
    return vs_mainOutput { _tmp.clip_position, _tmp.uv0_, _tmp.n2_view, _tmp.n2_light0_ };
}

int naga_f2i32(float value) {
    return static_cast<int>(metal::clamp(value, -2147483600.0, 2147483500.0));
}


struct fs_mainInput {
    metal::float2 uv0_ [[user(loc0), center_perspective]];
    metal::float3 n2_view [[user(loc1), center_perspective]];
    metal::float3 n2_light0_ [[user(loc2), center_perspective]];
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
) {
    const Varyings fragment_ = { clip_position, varyings_1.uv0_, {}, varyings_1.n2_view, varyings_1.n2_light0_ };
    float n3_z = {};
    float n3_h = {};
    float n3_z_prev = {};
    float n3_h_prev = {};
    int n3_i = 0;
    metal::float2 n3_marched_uv = {};
    metal::float2 n3_uv_in = fragment_.uv0_;
    metal::float4 _e6 = frame.lights.inner[0].color;
    metal::float3 b_light_color0_ = _e6.xyz;
    metal::float2 n3_ddx = metal::dfdx(n3_uv_in);
    metal::float2 n3_ddy = metal::dfdy(n3_uv_in);
    metal::float3 n3_vn_raw = fragment_.n2_view;
    metal::float3 n3_vn = n3_vn_raw * metal::rsqrt(metal::max(metal::dot(n3_vn_raw, n3_vn_raw), 0.000000000000000000000000000001));
    metal::float3 n3_v = metal::float3(n3_vn.xy, metal::max(n3_vn.z, 0.05));
    int n3_layers = naga_f2i32(metal::floor(metal::mix(32.0, 8.0, metal::min(n3_v.z, 1.0)) + 0.5));
    metal::float2 n3_slope = n3_v.xy / metal::float2(n3_v.z);
    float _e37 = material.n3_scale;
    float _e40 = material.n3_bias;
    float n3_top = _e37 - _e40;
    float _e44 = material.n3_scale;
    float n3_dz = _e44 / static_cast<float>(n3_layers);
    n3_z = n3_top;
    float _e50 = material.n3_scale;
    metal::float4 _e55 = t1_.sample(t1_sampler, n3_uv_in + (n3_slope * n3_top), metal::gradient2d(n3_ddx, n3_ddy));
    float _e65 = material.n3_bias;
    n3_h = (_e50 * metal::dot(_e55, metal::float4(1.0, 0.0, 0.0, 0.0))) - _e65;
    float _e68 = n3_z;
    n3_z_prev = _e68;
    float _e70 = n3_h;
    n3_h_prev = _e70;
    uint2 loop_bound = uint2(4294967295u);
    while(true) {
        if (metal::all(loop_bound == uint2(0u))) { break; }
        loop_bound -= uint2(loop_bound.y == 0u, 1u);
        float _e74 = n3_h;
        float _e75 = n3_z;
        int _e77 = n3_i;
        if ((_e74 >= _e75) | (_e77 >= n3_layers)) {
            break;
        }
        float _e80 = n3_z;
        n3_z_prev = _e80;
        float _e81 = n3_h;
        n3_h_prev = _e81;
        int _e82 = n3_i;
        n3_i = as_type<int>(as_type<uint>(_e82) + as_type<uint>(1));
        int _e85 = n3_i;
        n3_z = n3_top - (static_cast<float>(_e85) * n3_dz);
        float _e91 = material.n3_scale;
        float _e94 = n3_z;
        metal::float4 _e97 = t1_.sample(t1_sampler, n3_uv_in + (n3_slope * _e94), metal::gradient2d(n3_ddx, n3_ddy));
        float _e107 = material.n3_bias;
        n3_h = (_e91 * metal::dot(_e97, metal::float4(1.0, 0.0, 0.0, 0.0))) - _e107;
    }
    float _e109 = n3_z;
    n3_marched_uv = n3_uv_in + (n3_slope * _e109);
    int _e113 = n3_i;
    if (_e113 != 0) {
        float _e116 = n3_z_prev;
        float _e117 = n3_h_prev;
        float n3_above = _e116 - _e117;
        float _e119 = n3_h;
        float _e120 = n3_z;
        float n3_below = metal::max(_e119 - _e120, 0.0);
        float n3_f = ((n3_above + n3_below) > 0.00000000000000000001) ? (n3_above / (n3_above + n3_below)) : 1.0;
        float _e131 = n3_z_prev;
        float _e132 = n3_z;
        n3_marched_uv = n3_uv_in + (n3_slope * metal::mix(_e131, _e132, n3_f));
    }
    metal::float2 n3_uv = n3_marched_uv;
    metal::float4 _e139 = t0_.sample(t0_sampler, n3_uv);
    metal::float3 n4_d = (_e139.xyz * 2.0) - metal::float3(1.0, 1.0, 1.0);
    float n4_s = material.n4_strength;
    metal::float3 n4_m = n4_d * metal::float3(n4_s, n4_s, 1.0);
    float n4_m2_ = metal::dot(n4_m, n4_m);
    metal::float3 n4_normal = ((metal::dot(n4_d, n4_d) >= 0.0001) & (n4_m2_ > 0.000000000001)) ? metal::normalize(n4_m) : metal::float3(0.0, 0.0, 1.0);
    metal::float2 _e169 = metal::dfdx(n3_uv_in);
    metal::float2 _e170 = metal::dfdy(n3_uv_in);
    metal::float4 n6_rgba = t2_.sample(t2_sampler, n3_uv, metal::gradient2d(_e169, _e170));
    metal::float3 n6_rgb = n6_rgba.xyz;
    metal::float3 n7_v_raw = fragment_.n2_view;
    metal::float3 n7_v = n7_v_raw * metal::rsqrt(metal::max(metal::dot(n7_v_raw, n7_v_raw), 0.000000000000000000000000000001));
    float n7_e = material.n7_exponent;
    metal::float3 n7_l0_raw = fragment_.n2_light0_;
    metal::float3 n7_l0_ = n7_l0_raw * metal::rsqrt(metal::max(metal::dot(n7_l0_raw, n7_l0_raw), 0.000000000000000000000000000001));
    float n7_ndl0_ = metal::dot(n4_normal, n7_l0_);
    float n7_c0_ = metal::dot(metal::reflect(-(n7_l0_), n4_normal), n7_v);
    float n7_s0_ = ((n7_ndl0_ > 0.0) & (n7_c0_ > 0.0)) ? metal::pow(metal::max(n7_c0_, 0.0), n7_e) : 0.0;
    metal::float3 n7_diffuse = n6_rgb * (b_light_color0_ * metal::max(n7_ndl0_, 0.0));
    metal::float3 _e208 = material.n7_specular_color;
    metal::float3 n7_specular = _e208 * (b_light_color0_ * n7_s0_);
    metal::float3 _e213 = material.n7_ambient;
    metal::float3 n7_color = ((_e213 * n6_rgb) + n7_diffuse) + n7_specular;
    return fs_mainOutput { metal::float4(n7_color, 1.0) };
}
