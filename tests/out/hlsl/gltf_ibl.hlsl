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
    float3 n1_value;
    int _pad1_0;
    float3 n5_value;
    int _pad2_0;
    float3 n9_value;
    float n13_strength;
    float3 n14_scale;
    int _pad5_0;
    float3 n16_scale;
    float n16_lod;
    float n17_diffuse_percent;
    float n17_specular_percent;
    float n19_strength;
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
TextureCube<float4> t1_ : register(t3, space1);
static const SamplerState t1_sampler = nagaSamplerHeap[nagaGroup1SamplerIndexArray[4]];
Texture2D<float4> t2_ : register(t5, space1);
static const SamplerState t2_sampler = nagaSamplerHeap[nagaGroup1SamplerIndexArray[6]];
TextureCube<float4> t3_ : register(t7, space1);
static const SamplerState t3_sampler = nagaSamplerHeap[nagaGroup1SamplerIndexArray[8]];
Texture2D<float4> t4_ : register(t9, space1);
static const SamplerState t4_sampler = nagaSamplerHeap[nagaGroup1SamplerIndexArray[10]];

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
    float3 n1_value = material.n1_value;
    float n2_x = b_uv0_.x;
    float n2_y = b_uv0_.y;
    float3 n3_out = float3(n2_x, n2_y, 1.0);
    float n4_out = dot(n1_value, n3_out);
    float3 n5_value = material.n5_value;
    float n6_out = dot(n5_value, n3_out);
    float2 n7_out = float2(n4_out, n6_out);
    float4 n8_rgba = t0_.Sample(t0_sampler, n7_out);
    float3 n8_rgb = n8_rgba.xyz;
    float3 n9_value = material.n9_value;
    float3 n10_out = (n8_rgb * n9_value);
    float4 _e53 = t2_.Sample(t2_sampler, n7_out);
    float3 n13_d = ((_e53.xyz * 2.0) - float3(1.0, 1.0, 1.0));
    float n13_s = material.n13_strength;
    float3 n13_m = (n13_d * float3(n13_s, n13_s, 1.0));
    float n13_m2_ = dot(n13_m, n13_m);
    float3 n13_tangent_normal = (((dot(n13_d, n13_d) >= 0.0001) & (n13_m2_ > 1e-12)) ? normalize(n13_m) : float3(0.0, 0.0, 1.0));
    float3 n13_frame_b = (b_tangent.w * cross(b_normal, b_tangent.xyz));
    float3 n13_frame_p = (((b_tangent.xyz * n13_tangent_normal.x) + (n13_frame_b * n13_tangent_normal.y)) + (b_normal * n13_tangent_normal.z));
    float n13_frame_p2_ = dot(n13_frame_p, n13_frame_p);
    float3 n13_normal = ((n13_frame_p2_ > 1e-12) ? normalize(n13_frame_p) : b_normal);
    float4 _e101 = t1_.Sample(t1_sampler, n13_normal);
    float3 _e105 = material.n14_scale;
    float3 n14_color = (_e101.xyz * _e105);
    float3 n16_dir = reflect(-(b_view_dir), n13_normal);
    float _e113 = material.n16_lod;
    float4 _e114 = t3_.SampleLevel(t3_sampler, n16_dir, _e113);
    float3 _e118 = material.n16_scale;
    float3 n16_color = (_e114.xyz * _e118);
    float _e123 = material.n17_diffuse_percent;
    float3 n17_diffuse_mix = lerp(n10_out, (n14_color * n10_out), _e123);
    float _e128 = material.n17_specular_percent;
    float3 n17_color = lerp(n17_diffuse_mix, (n16_color + n17_diffuse_mix), _e128);
    float4 _e132 = t4_.Sample(t4_sampler, n7_out);
    float n19_ao = _e132.x;
    float _e137 = material.n19_strength;
    float n19_v = lerp(1.0, saturate(n19_ao), _e137);
    float3 n19_color = (n17_color * n19_v);
    return float4(n19_color, 1.0);
}
