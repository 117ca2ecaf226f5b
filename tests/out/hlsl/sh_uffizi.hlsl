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
    float4 n1_coefficients[9];
    float n1_scale;
    int _end_pad_0;
    int _end_pad_1;
    int _end_pad_2;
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
    float3 n1_paper = (b_normal_raw * rsqrt(max(dot(b_normal_raw, b_normal_raw), 1e-30)));
    float3 n0_value = material.n0_value;
    float n1_x = n1_paper.x;
    float n1_y = n1_paper.y;
    float n1_z = n1_paper.z;
    float4 _e16 = material.n1_coefficients[8];
    float4 _e27 = material.n1_coefficients[6];
    float4 _e37 = material.n1_coefficients[0];
    float4 _e45 = material.n1_coefficients[6];
    float4 _e53 = material.n1_coefficients[4];
    float4 _e60 = material.n1_coefficients[7];
    float4 _e68 = material.n1_coefficients[5];
    float4 _e79 = material.n1_coefficients[3];
    float4 _e85 = material.n1_coefficients[1];
    float4 _e92 = material.n1_coefficients[2];
    float3 n1_value = (((((((0.429043 * _e16.xyz) * ((n1_x * n1_x) - (n1_y * n1_y))) + ((0.743125 * _e27.xyz) * (n1_z * n1_z))) + (0.886227 * _e37.xyz)) - (0.247708 * _e45.xyz)) + (0.858086 * (((_e53.xyz * (n1_x * n1_y)) + (_e60.xyz * (n1_x * n1_z))) + (_e68.xyz * (n1_y * n1_z))))) + (1.023328 * (((_e79.xyz * n1_x) + (_e85.xyz * n1_y)) + (_e92.xyz * n1_z))));
    float _e101 = material.n1_scale;
    float3 n1_color = (n1_value * _e101);
    float3 n2_out = (n0_value * n1_color);
    return float4(n2_out, 1.0);
}
