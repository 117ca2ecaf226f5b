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
    float n7_strength;
};

struct Varyings {
    float4 clip_position : SV_Position;
    float3 world_position : LOC0;
    float3 world_normal : LOC1;
    float occlusion : LOC2;
};

cbuffer frame : register(b0) { Frame frame; }
cbuffer material : register(b0, space1) { Material material; }

struct VertexOutput_vs_main {
    float3 world_position : LOC0;
    float3 world_normal : LOC1;
    float occlusion : LOC2;
    float4 clip_position : SV_Position;
};

struct FragmentInput_fs_main {
    float3 world_position_1 : LOC0;
    float3 world_normal_1 : LOC1;
    float occlusion_1 : LOC2;
    float4 clip_position_1 : SV_Position;
};

VertexOutput_vs_main vs_main(float3 vertex_position : LOC0, float3 vertex_normal : LOC1, float vertex_occlusion : LOC2)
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
    out_.occlusion = vertex_occlusion;
    Varyings _e27 = out_;
    const Varyings varyings = _e27;
    const VertexOutput_vs_main varyings_1 = { varyings.world_position, varyings.world_normal, varyings.occlusion, varyings.clip_position };
    return varyings_1;
}

float4 fs_main(FragmentInput_fs_main fragmentinput_fs_main) : SV_Target0
{
    Varyings fragment = { fragmentinput_fs_main.clip_position_1, fragmentinput_fs_main.world_position_1, fragmentinput_fs_main.world_normal_1, fragmentinput_fs_main.occlusion_1 };
    float3 world_position_3 = fragment.world_position;
    float3 b_normal_raw = fragment.world_normal;
    float3 b_normal = (b_normal_raw * rsqrt(max(dot(b_normal_raw, b_normal_raw), 1e-30)));
    float n7_ao = fragment.occlusion;
    float4 b_light_dir0_light = frame.lights[0].position;
    float3 b_light_dir0_raw = (b_light_dir0_light.xyz - (world_position_3 * b_light_dir0_light.w));
    float3 b_light_dir0_ = (b_light_dir0_raw * rsqrt(max(dot(b_light_dir0_raw, b_light_dir0_raw), 1e-30)));
    float4 _e27 = frame.lights[0].color;
    float3 b_light_color0_ = _e27.xyz;
    float3 _e31 = material.n0_sky_direction;
    float n0_cos = dot(b_normal, _e31);
    float n0_sky_weight = (0.5 + (0.5 * n0_cos));
    float3 _e39 = material.n0_ground_color;
    float3 _e42 = material.n0_sky_color;
    float3 n0_color = lerp(_e39, _e42, n0_sky_weight);
    float3 n1_value = material.n1_value;
    float3 n2_out = (n0_color * n1_value);
    float n3_out = dot(b_normal, b_light_dir0_);
    float n4_out = max(n3_out, 0.0);
    float3 n5_out = (b_light_color0_ * n4_out);
    float3 n6_out = (n5_out * n1_value);
    float _e56 = material.n7_strength;
    float n7_v = lerp(1.0, saturate(n7_ao), _e56);
    float3 n7_color = ((n2_out * n7_v) + n6_out);
    return float4(n7_color, 1.0);
}
