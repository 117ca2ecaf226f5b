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
    float n1_strength;
    int _pad1_0;
    int _pad1_1;
    int _pad1_2;
    float3 n4_specular_color;
    float n4_exponent;
    float3 n4_ambient;
    int _end_pad_0;
};

struct Varyings {
    float4 clip_position : SV_Position;
    float3 world_position : LOC0;
    float3 world_normal : LOC1;
    float2 uv0_ : LOC2;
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

struct VertexOutput_vs_main {
    float3 world_position : LOC0;
    float3 world_normal : LOC1;
    float2 uv0_ : LOC2;
    float4 clip_position : SV_Position;
};

struct FragmentInput_fs_main {
    float3 world_position_1 : LOC0;
    float3 world_normal_1 : LOC1;
    float2 uv0_1 : LOC2;
    float4 clip_position_1 : SV_Position;
};

float3 sl_perturb_normal_cotangent(float3 n, float3 normal, float3 dp1_, float3 dp2_, float2 duv1_, float2 duv2_)
{
    float sp = max(dot(dp1_, dp1_), dot(dp2_, dp2_));
    float su = max(dot(duv1_, duv1_), dot(duv2_, duv2_));
    float kp = ((sp > 1e-37) ? rsqrt(max(sp, 1e-37)) : 0.0);
    float ku = ((su > 1e-37) ? rsqrt(max(su, 1e-37)) : 0.0);
    float3 dp2perp = cross((dp2_ * kp), normal);
    float3 dp1perp = cross(normal, (dp1_ * kp));
    float sd = ((dot(normal, cross(dp1_, dp2_)) >= 0.0) ? 1.0 : -1.0);
    float3 t = (((dp2perp * (duv1_.x * ku)) + (dp1perp * (duv2_.x * ku))) * sd);
    float3 b = (((dp2perp * (duv1_.y * ku)) + (dp1perp * (duv2_.y * ku))) * -(sd));
    float m = max(dot(t, t), dot(b, b));
    float s = ((m > 1e-20) ? rsqrt(max(m, 1e-20)) : 0.0);
    float3 p = (((t * (s * n.x)) + (b * (s * n.y))) + (normal * n.z));
    float p2_ = dot(p, p);
    return ((p2_ > 1e-12) ? (p * rsqrt(max(p2_, 1e-30))) : normal);
}

VertexOutput_vs_main vs_main(float3 vertex_position : LOC0, float3 vertex_normal : LOC1, float2 vertex_uv0_ : LOC2)
{
    Varyings out_ = (Varyings)0;

    float4x4 _e6 = frame.model;
    float4 world_position4_ = mul(float4(vertex_position, 1.0), _e6);
    float3 world_position_2 = world_position4_.xyz;
    float4x4 _e13 = frame.normal_matrix;
    float3 world_normal_2 = normalize(mul(float4(vertex_normal, 0.0), _e13).xyz);
    float4x4 _e22 = frame.view_proj;
    out_.clip_position = mul(world_position4_, _e22);
    out_.world_position = world_position_2;
    out_.world_normal = world_normal_2;
    out_.uv0_ = vertex_uv0_;
    Varyings _e27 = out_;
    const Varyings varyings = _e27;
    const VertexOutput_vs_main varyings_1 = { varyings.world_position, varyings.world_normal, varyings.uv0_, varyings.clip_position };
    return varyings_1;
}

float4 fs_main(FragmentInput_fs_main fragmentinput_fs_main) : SV_Target0
{
    Varyings fragment = { fragmentinput_fs_main.clip_position_1, fragmentinput_fs_main.world_position_1, fragmentinput_fs_main.world_normal_1, fragmentinput_fs_main.uv0_1 };
    float3 b_position = fragment.world_position;
    float3 b_normal_raw = fragment.world_normal;
    float3 b_normal = (b_normal_raw * rsqrt(max(dot(b_normal_raw, b_normal_raw), 1e-30)));
    float2 b_uv0_ = fragment.uv0_;
    float4 _e11 = frame.camera_position;
    float3 b_view_dir = normalize((_e11.xyz - b_position));
    float4 b_light_dir0_light = frame.lights[0].position;
    float3 b_light_dir0_raw = (b_light_dir0_light.xyz - (b_position * b_light_dir0_light.w));
    float3 b_light_dir0_ = (b_light_dir0_raw * rsqrt(max(dot(b_light_dir0_raw, b_light_dir0_raw), 1e-30)));
    float4 _e33 = frame.lights[0].color;
    float3 b_light_color0_ = _e33.xyz;
    float4 _e37 = t0_.Sample(t0_sampler, b_uv0_);
    float3 n1_d = ((_e37.xyz * 2.0) - float3(1.0, 1.0, 1.0));
    float n1_s = material.n1_strength;
    float3 n1_m = (n1_d * float3(n1_s, n1_s, 1.0));
    float n1_m2_ = dot(n1_m, n1_m);
    float3 n1_tangent_normal = (((dot(n1_d, n1_d) >= 0.0001) & (n1_m2_ > 1e-12)) ? normalize(n1_m) : float3(0.0, 0.0, 1.0));
    float3 _e65 = ddx(b_position);
    float3 _e66 = ddy(b_position);
    float2 _e67 = ddx(b_uv0_);
    float2 _e68 = ddy(b_uv0_);
    const float3 _e69 = sl_perturb_normal_cotangent(n1_tangent_normal, b_normal, _e65, _e66, _e67, _e68);
    float4 n3_rgba = t1_.Sample(t1_sampler, b_uv0_);
    float3 n3_rgb = n3_rgba.xyz;
    float n4_e = material.n4_exponent;
    float n4_ndl0_ = dot(_e69, b_light_dir0_);
    float n4_c0_ = dot(reflect(-(b_light_dir0_), _e69), b_view_dir);
    float n4_s0_ = (((n4_ndl0_ > 0.0) & (n4_c0_ > 0.0)) ? pow(max(n4_c0_, 0.0), n4_e) : 0.0);
    float3 n4_diffuse = (n3_rgb * (b_light_color0_ * max(n4_ndl0_, 0.0)));
    float3 _e97 = material.n4_specular_color;
    float3 n4_specular = (_e97 * (b_light_color0_ * n4_s0_));
    float3 _e102 = material.n4_ambient;
    float3 n4_color = (((_e102 * n3_rgb) + n4_diffuse) + n4_specular);
    return float4(n4_color, 1.0);
}
