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
    float3 n0_value;
    int _pad1_0;
    float3 n1_sky_color;
    int _pad2_0;
    float3 n1_ground_color;
    int _pad3_0;
    float3 n1_sky_direction;
    int _end_pad_0;
};

struct Varyings {
    float4 clip_position : SV_Position;
    float3 world_normal : LOC0;
};

cbuffer frame : register(b0) { Frame frame; }
cbuffer material : register(b0, space1) { Material material; }

struct VertexOutput_vs_main {
    float3 world_normal : LOC0;
    float4 clip_position : SV_Position;
};

struct FragmentInput_fs_main {
    float3 world_normal_1 : LOC0;
    float4 clip_position_1 : SV_Position;
};

VertexOutput_vs_main vs_main(float3 vertex_position : LOC0, float3 vertex_normal : LOC1)
{
    Varyings out_ = (Varyings)0;

    float4x4 _e5 = frame.model;
    float4 world_position4_ = mul(float4(vertex_position, 1.0), _e5);
    float4x4 _e11 = frame.normal_matrix;
    float3 world_normal_2 = normalize(mul(float4(vertex_normal, 0.0), _e11).xyz);
    float4x4 _e20 = frame.view_proj;
    out_.clip_position = mul(world_position4_, _e20);
    out_.world_normal = world_normal_2;
    Varyings _e23 = out_;
    const Varyings varyings = _e23;
    const VertexOutput_vs_main varyings_1 = { varyings.world_normal, varyings.clip_position };
    return varyings_1;
}

float4 fs_main(FragmentInput_fs_main fragmentinput_fs_main) : SV_Target0
{
    Varyings fragment = { fragmentinput_fs_main.clip_position_1, fragmentinput_fs_main.world_normal_1 };
    float3 b_normal_raw = fragment.world_normal;
    float3 b_normal = (b_normal_raw * rsqrt(max(dot(b_normal_raw, b_normal_raw), 1e-30)));
    float3 n0_value = material.n0_value;
    float3 _e12 = material.n1_sky_direction;
    float n1_cos = dot(b_normal, _e12);
    float n1_sin = sqrt(max((1.0 - (n1_cos * n1_cos)), 0.0));
    float n1_sky_weight = ((n1_cos >= 0.0) ? (1.0 - (0.5 * n1_sin)) : (0.5 * n1_sin));
    float3 _e31 = material.n1_ground_color;
    float3 _e34 = material.n1_sky_color;
    float3 n1_color = lerp(_e31, _e34, n1_sky_weight);
    float3 n2_out = (n0_value * n1_color);
    return float4(n2_out, 1.0);
}
