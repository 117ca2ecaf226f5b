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
    float4 world_tangent : LOC2;
    float2 uv0_ : LOC3;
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
    float4 world_tangent : LOC2;
    float2 uv0_ : LOC3;
    float4 clip_position : SV_Position;
};

struct FragmentInput_fs_main {
    float3 world_position_1 : LOC0;
    float3 world_normal_1 : LOC1;
    float4 world_tangent_1 : LOC2;
    float2 uv0_1 : LOC3;
    float4 clip_position_1 : SV_Position;
};

VertexOutput_vs_main vs_main(float3 vertex_position : LOC0, float3 vertex_normal : LOC1, float4 vertex_tangent : LOC2, float2 vertex_uv0_ : LOC3)
{
    Varyings out_ = (Varyings)0;

    float4x4 _e7 = frame.model;
    float4 world_position4_ = mul(float4(vertex_position, 1.0), _e7);
    float3 world_position_2 = world_position4_.xyz;
    float4x4 _e14 = frame.normal_matrix;
    float3 world_normal_2 = normalize(mul(float4(vertex_normal, 0.0), _e14).xyz);
    float4x4 _e22 = frame.model;
    float3 world_tangent_xyz_raw = mul(float4(vertex_tangent.xyz, 0.0), _e22).xyz;
    float3 world_tangent_xyz = (world_tangent_xyz_raw * rsqrt(max(dot(world_tangent_xyz_raw, world_tangent_xyz_raw), 1e-30)));
    float4 world_tangent_2 = float4(world_tangent_xyz, vertex_tangent.w);
    float4x4 _e38 = frame.view_proj;
    out_.clip_position = mul(world_position4_, _e38);
    out_.world_position = world_position_2;
    out_.world_normal = world_normal_2;
    out_.world_tangent = world_tangent_2;
    out_.uv0_ = vertex_uv0_;
    Varyings _e44 = out_;
    const Varyings varyings = _e44;
    const VertexOutput_vs_main varyings_1 = { varyings.world_position, varyings.world_normal, varyings.world_tangent, varyings.uv0_, varyings.clip_position };
    return varyings_1;
}

float4 fs_main(FragmentInput_fs_main fragmentinput_fs_main) : SV_Target0
{
    Varyings fragment = { fragmentinput_fs_main.clip_position_1, fragmentinput_fs_main.world_position_1, fragmentinput_fs_main.world_normal_1, fragmentinput_fs_main.world_tangent_1, fragmentinput_fs_main.uv0_1 };
    float3 world_position_3 = fragment.world_position;
    float3 b_normal_raw = fragment.world_normal;
    float3 b_normal = (b_normal_raw * rsqrt(max(dot(b_normal_raw, b_normal_raw), 1e-30)));
    float3 b_tangent_xyz_raw = fragment.world_tangent.xyz;
    float3 b_tangent_xyz = (b_tangent_xyz_raw * rsqrt(max(dot(b_tangent_xyz_raw, b_tangent_xyz_raw), 1e-30)));
    float4 b_tangent = float4(b_tangent_xyz, ((fragment.world_tangent.w >= 0.0) ? 1.0 : -1.0));
    float2 b_uv0_ = fragment.uv0_;
    float4 _e26 = frame.camera_position;
    float3 b_view_dir = normalize((_e26.xyz - world_position_3));
    float4 b_light_dir0_light = frame.lights[0].position;
    float3 b_light_dir0_raw = (b_light_dir0_light.xyz - (world_position_3 * b_light_dir0_light.w));
    float3 b_light_dir0_ = (b_light_dir0_raw * rsqrt(max(dot(b_light_dir0_raw, b_light_dir0_raw), 1e-30)));
    float4 _e48 = frame.lights[0].color;
    float3 b_light_color0_ = _e48.xyz;
    float4 _e52 = t0_.Sample(t0_sampler, b_uv0_);
    float3 n1_d = ((_e52.xyz * 2.0) - float3(1.0, 1.0, 1.0));
    float n1_s = material.n1_strength;
    float3 n1_m = (n1_d * float3(n1_s, n1_s, 1.0));
    float n1_m2_ = dot(n1_m, n1_m);
    float3 n1_tangent_normal = (((dot(n1_d, n1_d) >= 0.0001) & (n1_m2_ > 1e-12)) ? normalize(n1_m) : float3(0.0, 0.0, 1.0));
    float3 n1_frame_b = (b_tangent.w * cross(b_normal, b_tangent.xyz));
    float3 n1_frame_p = (((b_tangent.xyz * n1_tangent_normal.x) + (n1_frame_b * n1_tangent_normal.y)) + (b_normal * n1_tangent_normal.z));
    float n1_frame_p2_ = dot(n1_frame_p, n1_frame_p);
    float3 n1_normal = ((n1_frame_p2_ > 1e-12) ? normalize(n1_frame_p) : b_normal);
    float4 n3_rgba = t1_.Sample(t1_sampler, b_uv0_);
    float3 n3_rgb = n3_rgba.xyz;
    float n4_e = material.n4_exponent;
    float n4_ndl0_ = dot(n1_normal, b_light_dir0_);
    float n4_c0_ = dot(reflect(-(b_light_dir0_), n1_normal), b_view_dir);
    float n4_s0_ = (((n4_ndl0_ > 0.0) & (n4_c0_ > 0.0)) ? pow(max(n4_c0_, 0.0), n4_e) : 0.0);
    float3 n4_diffuse = (n3_rgb * (b_light_color0_ * max(n4_ndl0_, 0.0)));
    float3 _e125 = material.n4_specular_color;
    float3 n4_specular = (_e125 * (b_light_color0_ * n4_s0_));
    float3 _e130 = material.n4_ambient;
    float3 n4_color = (((_e130 * n3_rgb) + n4_diffuse) + n4_specular);
    return float4(n4_color, 1.0);
}
