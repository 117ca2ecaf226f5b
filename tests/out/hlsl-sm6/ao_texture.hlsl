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
    float3 n0_sky_color;
    int _pad1_0;
    float3 n0_ground_color;
    int _pad2_0;
    float3 n0_sky_direction;
    int _pad3_0;
    float3 n1_value;
    float n4_strength;
};

struct Varyings {
    float4 clip_position : SV_Position;
    float3 world_normal : LOC0;
    float2 uv1_ : LOC1;
};

cbuffer frame : register(b0) { Frame frame; }
cbuffer material : register(b0, space1) { Material material; }
Texture2D<float4> t0_ : register(t1, space1);
SamplerState nagaSamplerHeap[2048]: register(s0, space0);
SamplerComparisonState nagaComparisonSamplerHeap[2048]: register(s0, space1);
StructuredBuffer<uint> nagaGroup1SamplerIndexArray : register(t1, space255);
static const SamplerState t0_sampler = nagaSamplerHeap[nagaGroup1SamplerIndexArray[2]];

struct VertexOutput_vs_main {
    float3 world_normal : LOC0;
    float2 uv1_ : LOC1;
    float4 clip_position : SV_Position;
};

struct FragmentInput_fs_main {
    float3 world_normal_1 : LOC0;
    float2 uv1_1 : LOC1;
    float4 clip_position_1 : SV_Position;
};

VertexOutput_vs_main vs_main(float3 vertex_position : LOC0, float3 vertex_normal : LOC1, float2 vertex_uv1_ : LOC2)
{
    Varyings out_ = (Varyings)0;

    float4x4 _e6 = frame.model;
    float4 world_position4_ = mul(float4(vertex_position, 1.0), _e6);
    float4x4 _e12 = frame.normal_matrix;
    float3 world_normal_2 = normalize(mul(float4(vertex_normal, 0.0), _e12).xyz);
    float4x4 _e21 = frame.view_proj;
    out_.clip_position = mul(world_position4_, _e21);
    out_.world_normal = world_normal_2;
    out_.uv1_ = vertex_uv1_;
    Varyings _e25 = out_;
    const Varyings varyings = _e25;
    const VertexOutput_vs_main varyings_1 = { varyings.world_normal, varyings.uv1_, varyings.clip_position };
    return varyings_1;
}

float4 fs_main(FragmentInput_fs_main fragmentinput_fs_main) : SV_Target0
{
    Varyings fragment = { fragmentinput_fs_main.clip_position_1, fragmentinput_fs_main.world_normal_1, fragmentinput_fs_main.uv1_1 };
    float3 b_normal_raw = fragment.world_normal;
    float3 b_normal = (b_normal_raw * rsqrt(max(dot(b_normal_raw, b_normal_raw), 1e-30)));
    float2 b_uv1_ = fragment.uv1_;
    float3 _e10 = material.n0_sky_direction;
    float n0_cos = dot(b_normal, _e10);
    float n0_sky_weight = (0.5 + (0.5 * n0_cos));
    float3 _e18 = material.n0_ground_color;
    float3 _e21 = material.n0_sky_color;
    float3 n0_color = lerp(_e18, _e21, n0_sky_weight);
    float3 n1_value = material.n1_value;
    float3 n2_out = (n0_color * n1_value);
    float4 _e29 = t0_.Sample(t0_sampler, b_uv1_);
    float n4_ao = _e29.x;
    float _e34 = material.n4_strength;
    float n4_v = lerp(1.0, saturate(n4_ao), _e34);
    float3 n4_color = (n2_out * n4_v);
    return float4(n4_color, 1.0);
}
