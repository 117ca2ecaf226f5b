struct Light {
    float4 position;
    float4 color;
    float4 spot;
};

struct Frame {
    row_major float4x4 view_proj;
    row_major float4x4 view;
    row_major float4x4 model;
    row_major float4x4 normal_matrix;
    float4 camera_position;
    Light lights[4];
};

struct Material {
    float n3_scale;
    float n3_bias;
    float n4_strength;
    int _pad3_0;
    float3 n7_specular_color;
    float n7_exponent;
    float3 n7_ambient;
    int _end_pad_0;
};

struct Varyings {
    float4 clip_position : SV_Position;
    float2 uv0_ : LOC0;
    float3 n2_view : LOC1;
    float3 n2_light0_ : LOC2;
};

cbuffer frame : register(b0) { Frame frame; }
cbuffer material : register(b0, space1) { Material material; }
Texture2D<float4> t0_ : register(t1, space1);
SamplerState nagaSamplerHeap[2048]: register(s0, space0);
SamplerComparisonState nagaComparisonSamplerHeap[2048]: register(s0, space1);
StructuredBuffer<uint> nagaGroup1SamplerIndexArray : register(t1, space255);
static const SamplerState t0_sampler = nagaSamplerHeap[nagaGroup1SamplerIndexArray[2]];
Texture2D<float4> t1_ : register(t3, space1);
static const SamplerState t1_sampler = nagaSamplerHeap[nagaGroup1SamplerIndexArray[4]];
Texture2D<float4> t2_ : register(t5, space1);
static const SamplerState t2_sampler = nagaSamplerHeap[nagaGroup1SamplerIndexArray[6]];

struct VertexOutput_vs_main {
    float2 uv0_ : LOC0;
    float3 n2_view : LOC1;
    float3 n2_light0_ : LOC2;
    float4 clip_position : SV_Position;
};

struct FragmentInput_fs_main {
    float2 uv0_1 : LOC0;
    float3 n2_view_1 : LOC1;
    float3 n2_light0_1 : LOC2;
    float4 clip_position_1 : SV_Position;
};

VertexOutput_vs_main vs_main(float3 vertex_position : LOC0, float3 vertex_normal : LOC1, float4 vertex_tangent : LOC2, float2 vertex_uv0_ : LOC3)
{
    Varyings out_ = (Varyings)0;

    float4x4 _e7 = frame.model;
    float4 world_position4_ = mul(float4(vertex_position, 1.0), _e7);
    float3 b_position = world_position4_.xyz;
    float4x4 _e14 = frame.normal_matrix;
    float3 b_normal = normalize(mul(float4(vertex_normal, 0.0), _e14).xyz);
    float4x4 _e22 = frame.model;
    float3 world_tangent_xyz_raw = mul(float4(vertex_tangent.xyz, 0.0), _e22).xyz;
    float3 world_tangent_xyz = (world_tangent_xyz_raw * rsqrt(max(dot(world_tangent_xyz_raw, world_tangent_xyz_raw), 1e-30)));
    float4 b_tangent = float4(world_tangent_xyz, vertex_tangent.w);
    float4x4 _e38 = frame.view_proj;
    out_.clip_position = mul(world_position4_, _e38);
    float4 _e42 = frame.camera_position;
    float3 b_camera_position = _e42.xyz;
    float4 b_light_dir0_light = frame.lights[0].position;
    float3 b_light_dir0_raw = (b_light_dir0_light.xyz - (b_position * b_light_dir0_light.w));
    float3 n2_light0_in = (b_light_dir0_raw * rsqrt(max(dot(b_light_dir0_raw, b_light_dir0_raw), 1e-30)));
    float3 n2_b = (((b_tangent.w >= 0.0) ? 1.0 : -1.0) * cross(b_normal, b_tangent.xyz));
    float3 n2_view_in = (b_camera_position - b_position);
    float3 n2_view_2 = float3(dot(b_tangent.xyz, n2_view_in), dot(n2_b, n2_view_in), dot(b_normal, n2_view_in));
    float3 n2_light0_2 = float3(dot(b_tangent.xyz, n2_light0_in), dot(n2_b, n2_light0_in), dot(b_normal, n2_light0_in));
    out_.uv0_ = vertex_uv0_;
    out_.n2_view = n2_view_2;
    out_.n2_light0_ = n2_light0_2;
    Varyings _e81 = out_;
    const Varyings varyings = _e81;
    const VertexOutput_vs_main varyings_1 = { varyings.uv0_, varyings.n2_view, varyings.n2_light0_, varyings.clip_position };
    return varyings_1;
}

int naga_f2i32(float value) {
    return int(clamp(value, -2147483600.0, 2147483500.0));
}

float4 fs_main(FragmentInput_fs_main fragmentinput_fs_main) : SV_Target0
{
    Varyings fragment = { fragmentinput_fs_main.clip_position_1, fragmentinput_fs_main.uv0_1, fragmentinput_fs_main.n2_view_1, fragmentinput_fs_main.n2_light0_1 };
    float n3_z = (float)0;
    float n3_h = (float)0;
    float n3_z_prev = (float)0;
    float n3_h_prev = (float)0;
    int n3_i = int(0);
    float2 n3_marched_uv = (float2)0;

    float2 n3_uv_in = fragment.uv0_;
    float4 _e6 = frame.lights[0].color;
    float3 b_light_color0_ = _e6.xyz;
    float2 n3_ddx = ddx(n3_uv_in);
    float2 n3_ddy = ddy(n3_uv_in);
    float3 n3_vn_raw = fragment.n2_view;
    float3 n3_vn = (n3_vn_raw * rsqrt(max(dot(n3_vn_raw, n3_vn_raw), 1e-30)));
    float3 n3_v = float3(n3_vn.xy, max(n3_vn.z, 0.05));
    int n3_layers = naga_f2i32(floor((lerp(32.0, 8.0, min(n3_v.z, 1.0)) + 0.5)));
    float2 n3_slope = (n3_v.xy / (n3_v.z).xx);
    float _e37 = material.n3_scale;
    float _e40 = material.n3_bias;
    float n3_top = (_e37 - _e40);
    float _e44 = material.n3_scale;
    float n3_dz = (_e44 / float(n3_layers));
    n3_z = n3_top;
    float _e50 = material.n3_scale;
    float4 _e55 = t1_.SampleGrad(t1_sampler, (n3_uv_in + (n3_slope * n3_top)), n3_ddx, n3_ddy);
    float _e65 = material.n3_bias;
    n3_h = ((_e50 * dot(_e55, float4(1.0, 0.0, 0.0, 0.0))) - _e65);
    float _e68 = n3_z;
    n3_z_prev = _e68;
    float _e70 = n3_h;
    n3_h_prev = _e70;
    uint2 loop_bound = uint2(4294967295u, 4294967295u);
    while(true) {
        if (all(loop_bound == uint2(0u, 0u))) { break; }
        loop_bound -= uint2(loop_bound.y == 0u, 1u);
        float _e74 = n3_h;
        float _e75 = n3_z;
        int _e77 = n3_i;
        if (((_e74 >= _e75) | (_e77 >= n3_layers))) {
            break;
        }
        float _e80 = n3_z;
        n3_z_prev = _e80;
        float _e81 = n3_h;
        n3_h_prev = _e81;
        int _e82 = n3_i;
        n3_i = asint(asuint(_e82) + asuint(int(1)));
        int _e85 = n3_i;
        n3_z = (n3_top - (float(_e85) * n3_dz));
        float _e91 = material.n3_scale;
        float _e94 = n3_z;
        float4 _e97 = t1_.SampleGrad(t1_sampler, (n3_uv_in + (n3_slope * _e94)), n3_ddx, n3_ddy);
        float _e107 = material.n3_bias;
        n3_h = ((_e91 * dot(_e97, float4(1.0, 0.0, 0.0, 0.0))) - _e107);
    }
    float _e109 = n3_z;
    n3_marched_uv = (n3_uv_in + (n3_slope * _e109));
    int _e113 = n3_i;
    if ((_e113 != int(0))) {
        float _e116 = n3_z_prev;
        float _e117 = n3_h_prev;
        float n3_above = (_e116 - _e117);
        float _e119 = n3_h;
        float _e120 = n3_z;
        float n3_below = max((_e119 - _e120), 0.0);
        float n3_f = (((n3_above + n3_below) > 1e-20) ? (n3_above / (n3_above + n3_below)) : 1.0);
        float _e131 = n3_z_prev;
        float _e132 = n3_z;
        n3_marched_uv = (n3_uv_in + (n3_slope * lerp(_e131, _e132, n3_f)));
    }
    float2 n3_uv = n3_marched_uv;
    float4 _e139 = t0_.Sample(t0_sampler, n3_uv);
    float3 n4_d = ((_e139.xyz * 2.0) - float3(1.0, 1.0, 1.0));
    float n4_s = material.n4_strength;
    float3 n4_m = (n4_d * float3(n4_s, n4_s, 1.0));
    float n4_m2_ = dot(n4_m, n4_m);
    float3 n4_normal = (((dot(n4_d, n4_d) >= 0.0001) & (n4_m2_ > 1e-12)) ? normalize(n4_m) : float3(0.0, 0.0, 1.0));
    float2 _e169 = ddx(n3_uv_in);
    float2 _e170 = ddy(n3_uv_in);
    float4 n6_rgba = t2_.SampleGrad(t2_sampler, n3_uv, _e169, _e170);
    float3 n6_rgb = n6_rgba.xyz;
    float3 n7_v_raw = fragment.n2_view;
    float3 n7_v = (n7_v_raw * rsqrt(max(dot(n7_v_raw, n7_v_raw), 1e-30)));
    float n7_e = material.n7_exponent;
    float3 n7_l0_raw = fragment.n2_light0_;
    float3 n7_l0_ = (n7_l0_raw * rsqrt(max(dot(n7_l0_raw, n7_l0_raw), 1e-30)));
    float n7_ndl0_ = dot(n4_normal, n7_l0_);
    float n7_c0_ = dot(reflect(-(n7_l0_), n4_normal), n7_v);
    float n7_s0_ = (((n7_ndl0_ > 0.0) & (n7_c0_ > 0.0)) ? pow(max(n7_c0_, 0.0), n7_e) : 0.0);
    float3 n7_diffuse = (n6_rgb * (b_light_color0_ * max(n7_ndl0_, 0.0)));
    float3 _e208 = material.n7_specular_color;
    float3 n7_specular = (_e208 * (b_light_color0_ * n7_s0_));
    float3 _e213 = material.n7_ambient;
    float3 n7_color = (((_e213 * n6_rgb) + n7_diffuse) + n7_specular);
    return float4(n7_color, 1.0);
}
