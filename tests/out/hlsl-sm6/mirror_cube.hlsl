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
    float3 n1_scale;
    int _end_pad_0;
};

struct Varyings {
    float4 clip_position : SV_Position;
    float3 world_position : LOC0;
    float3 world_normal : LOC1;
};

cbuffer frame : register(b0) { Frame frame; }
cbuffer material : register(b0, space1) { Material material; }
TextureCube<float4> t0_ : register(t1, space1);
SamplerState nagaSamplerHeap[2048]: register(s0, space0);
SamplerComparisonState nagaComparisonSamplerHeap[2048]: register(s0, space1);
StructuredBuffer<uint> nagaGroup1SamplerIndexArray : register(t1, space255);
static const SamplerState t0_sampler = nagaSamplerHeap[nagaGroup1SamplerIndexArray[2]];

struct VertexOutput_vs_main {
    float3 world_position : LOC0;
    float3 world_normal : LOC1;
    float4 clip_position : SV_Position;
};

struct FragmentInput_fs_main {
    float3 world_position_1 : LOC0;
    float3 world_normal_1 : LOC1;
    float4 clip_position_1 : SV_Position;
};

VertexOutput_vs_main vs_main(float3 vertex_position : LOC0, float3 vertex_normal : LOC1)
{
    Varyings out_ = (Varyings)0;

    float4x4 _e5 = frame.model;
    float4 world_position4_ = mul(float4(vertex_position, 1.0), _e5);
    float3 world_position_2 = world_position4_.xyz;
    float4x4 _e12 = frame.normal_matrix;
    float3 world_normal_2 = normalize(mul(float4(vertex_normal, 0.0), _e12).xyz);
    float4x4 _e21 = frame.view_proj;
    out_.clip_position = mul(world_position4_, _e21);
    out_.world_position = world_position_2;
    out_.world_normal = world_normal_2;
    Varyings _e25 = out_;
    const Varyings varyings = _e25;
    const VertexOutput_vs_main varyings_1 = { varyings.world_position, varyings.world_normal, varyings.clip_position };
    return varyings_1;
}

float4 fs_main(FragmentInput_fs_main fragmentinput_fs_main) : SV_Target0
{
    Varyings fragment = { fragmentinput_fs_main.clip_position_1, fragmentinput_fs_main.world_position_1, fragmentinput_fs_main.world_normal_1 };
    float3 world_position_3 = fragment.world_position;
    float3 b_normal_raw = fragment.world_normal;
    float3 b_normal = (b_normal_raw * rsqrt(max(dot(b_normal_raw, b_normal_raw), 1e-30)));
    float4 _e10 = frame.camera_position;
    float3 b_view_dir = normalize((_e10.xyz - world_position_3));
    float3 n1_dir = reflect(-(b_view_dir), b_normal);
    float4 _e18 = t0_.Sample(t0_sampler, n1_dir);
    float3 _e22 = material.n1_scale;
    float3 n1_color = (_e18.xyz * _e22);
    return float4(n1_color, 1.0);
}
