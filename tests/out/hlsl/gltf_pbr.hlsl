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
    float n8_strength;
    float3 n11_value;
    float n16_value;
    float n18_value;
    float n22_value;
    int _pad7_0;
    int _pad7_1;
    float3 n27_value;
    int _pad8_0;
    float4 n32_ranges;
    float n32_max_lod;
    int _end_pad_0;
    int _end_pad_1;
    int _end_pad_2;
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
Texture2D<float4> t2_ : register(t5, space1);
static const SamplerState t2_sampler = nagaSamplerHeap[nagaGroup1SamplerIndexArray[6]];
Texture2D<float4> t3_ : register(t7, space1);
static const SamplerState t3_sampler = nagaSamplerHeap[nagaGroup1SamplerIndexArray[8]];
Texture2D<float4> t4_ : register(t9, space1);
static const SamplerState t4_sampler = nagaSamplerHeap[nagaGroup1SamplerIndexArray[10]];
TextureCube<float4> t5_ : register(t11, space1);
static const SamplerState t5_sampler = nagaSamplerHeap[nagaGroup1SamplerIndexArray[12]];
TextureCube<float4> t6_ : register(t13, space1);
static const SamplerState t6_sampler = nagaSamplerHeap[nagaGroup1SamplerIndexArray[14]];
Texture2D<float4> t7_ : register(t15, space1);
static const SamplerState t7_sampler = nagaSamplerHeap[nagaGroup1SamplerIndexArray[16]];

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

uint2 NagaMipDimensions2D(Texture2D<float4> tex, uint mip_level)
{
    uint4 ret;
    tex.GetDimensions(mip_level, ret.x, ret.y, ret.z);
    return ret.xy;
}

float4 fs_main(FragmentInput_fs_main fragmentinput_fs_main) : SV_Target0
{
    Varyings fragment = { fragmentinput_fs_main.clip_position_1, fragmentinput_fs_main.world_position_1, fragmentinput_fs_main.world_normal_1, fragmentinput_fs_main.world_tangent_1, fragmentinput_fs_main.uv0_1 };
    float3 b_position = fragment.world_position;
    float3 b_normal_raw = fragment.world_normal;
    float3 b_normal = (b_normal_raw * rsqrt(max(dot(b_normal_raw, b_normal_raw), 1e-30)));
    float3 b_tangent_xyz_raw = fragment.world_tangent.xyz;
    float3 b_tangent_xyz = (b_tangent_xyz_raw * rsqrt(max(dot(b_tangent_xyz_raw, b_tangent_xyz_raw), 1e-30)));
    float4 b_tangent = float4(b_tangent_xyz, ((fragment.world_tangent.w >= 0.0) ? 1.0 : -1.0));
    float2 b_uv0_ = fragment.uv0_;
    float4 _e26 = frame.camera_position;
    float3 b_view_dir = normalize((_e26.xyz - b_position));
    float4 _e34 = frame.lights[0].color;
    float3 b_light_color0_ = _e34.xyz;
    float4 b_light_position0_ = frame.lights[0].position;
    float b_light_range0_ = frame.lights[0].color.w;
    float4 b_light_spot0_ = frame.lights[0].spot;
    float3 n1_value = material.n1_value;
    float n2_x = b_uv0_.x;
    float n2_y = b_uv0_.y;
    float3 n3_out = float3(n2_x, n2_y, 1.0);
    float n4_out = dot(n1_value, n3_out);
    float3 n5_value = material.n5_value;
    float n6_out = dot(n5_value, n3_out);
    float2 n7_out = float2(n4_out, n6_out);
    float4 _e67 = t0_.Sample(t0_sampler, n7_out);
    float3 n8_d = ((_e67.xyz * 2.0) - float3(1.0, 1.0, 1.0));
    float n8_s = material.n8_strength;
    float3 n8_m = (n8_d * float3(n8_s, n8_s, 1.0));
    float n8_m2_ = dot(n8_m, n8_m);
    float3 n8_tangent_normal = (((dot(n8_d, n8_d) >= 0.0001) & (n8_m2_ > 1e-12)) ? normalize(n8_m) : float3(0.0, 0.0, 1.0));
    float3 n8_frame_b = (b_tangent.w * cross(b_normal, b_tangent.xyz));
    float3 n8_frame_p = (((b_tangent.xyz * n8_tangent_normal.x) + (n8_frame_b * n8_tangent_normal.y)) + (b_normal * n8_tangent_normal.z));
    float n8_frame_p2_ = dot(n8_frame_p, n8_frame_p);
    float3 n8_normal = ((n8_frame_p2_ > 1e-12) ? normalize(n8_frame_p) : b_normal);
    float4 n10_rgba = t1_.Sample(t1_sampler, n7_out);
    float3 n10_rgb = n10_rgba.xyz;
    float3 n11_value = material.n11_value;
    float3 n12_out = (n10_rgb * n11_value);
    float4 n14_rgba = t2_.Sample(t2_sampler, n7_out);
    float n15_y = n14_rgba.y;
    float n15_z = n14_rgba.z;
    float n16_value = material.n16_value;
    float n17_out = (n15_z * n16_value);
    float n18_value = material.n18_value;
    float n19_out = (n15_y * n18_value);
    float4 n21_rgba = t3_.Sample(t3_sampler, n7_out);
    float n21_r = n21_rgba.x;
    float n22_value = material.n22_value;
    float n23_out = (1.0 - n22_value);
    float n24_out = lerp(n21_r, 1.0, n23_out);
    float4 n26_rgba = t4_.Sample(t4_sampler, n7_out);
    float3 n26_rgb = n26_rgba.xyz;
    float3 n27_value = material.n27_value;
    float3 n28_out = (n26_rgb * n27_value);
    float3 n32_base = saturate(n12_out);
    float n32_metallic = saturate(n17_out);
    float n32_roughness = saturate(n19_out);
    float n32_nov = max(dot(n8_normal, b_view_dir), 0.0001);
    float3 n32_c_diff = (n32_base * (1.0 - n32_metallic));
    float3 n32_f0_ = lerp(float3(0.04, 0.04, 0.04), n32_base, n32_metallic);
    float n32_r_lights = max(n32_roughness, 0.045);
    float n32_alpha = (n32_r_lights * n32_r_lights);
    float n32_a2_ = (n32_alpha * n32_alpha);
    float n32_one_minus_a2_ = (1.0 - n32_a2_);
    float n32_vis_v = sqrt((((n32_nov * n32_nov) * n32_one_minus_a2_) + n32_a2_));
    float3 n32_to0_ = (b_light_position0_.xyz - (b_position * b_light_position0_.w));
    float n32_d2_0_ = dot(n32_to0_, n32_to0_);
    float3 n32_l0_ = (n32_to0_ * rsqrt(max(n32_d2_0_, 1e-30)));
    float _e189 = material.n32_ranges.x;
    float n32_range0_ = ((b_light_range0_ > 0.0) ? b_light_range0_ : _e189);
    float n32_q0_ = (n32_d2_0_ / max((n32_range0_ * n32_range0_), 1e-30));
    float n32_window0_ = saturate((1.0 - (n32_q0_ * n32_q0_)));
    float n32_falloff0_ = ((b_light_position0_.w > 0.0) ? (((n32_range0_ > 0.0) ? (n32_window0_ * n32_window0_) : 1.0) / max(n32_d2_0_, 0.0001)) : 1.0);
    float n32_cone0_ = saturate(((dot(-(n32_l0_), b_light_spot0_.xyz) + b_light_spot0_.w) + 1.0));
    float n32_attenuation0_ = (n32_falloff0_ * (n32_cone0_ * n32_cone0_));
    float3 n32_h0_raw = (n32_l0_ + b_view_dir);
    float3 n32_h0_ = (n32_h0_raw * rsqrt(max(dot(n32_h0_raw, n32_h0_raw), 1e-30)));
    float n32_nol0_ = max(dot(n8_normal, n32_l0_), 0.0);
    float n32_noh0_ = saturate(dot(n8_normal, n32_h0_));
    float n32_dd0_ = (((n32_noh0_ * n32_noh0_) * (n32_a2_ - 1.0)) + 1.0);
    float n32_spec0_ = ((n32_a2_ / ((3.1415927 * n32_dd0_) * n32_dd0_)) * (0.5 / max(((n32_nol0_ * n32_vis_v) + (n32_nov * sqrt((((n32_nol0_ * n32_nol0_) * n32_one_minus_a2_) + n32_a2_)))), 1e-30)));
    float n32_fc0_ = (1.0 - saturate(dot(b_view_dir, n32_h0_)));
    float n32_fc5_0_ = (((n32_fc0_ * n32_fc0_) * (n32_fc0_ * n32_fc0_)) * n32_fc0_);
    float3 n32_fresnel0_ = (n32_f0_ + ((float3(1.0, 1.0, 1.0) - n32_f0_) * n32_fc5_0_));
    float3 n32_direct = ((((((float3(1.0, 1.0, 1.0) - n32_fresnel0_) * n32_c_diff) * 0.31830987) + (n32_fresnel0_ * n32_spec0_)) * b_light_color0_) * (n32_attenuation0_ * n32_nol0_));
    float4 _e287 = t6_.Sample(t6_sampler, n8_normal);
    float3 n32_irradiance = _e287.xyz;
    float3 n32_reflected = reflect(-(b_view_dir), n8_normal);
    float _e293 = material.n32_max_lod;
    float n32_lod = (n32_roughness * _e293);
    float4 _e297 = t5_.SampleLevel(t5_sampler, n32_reflected, n32_lod);
    float3 n32_prefiltered = _e297.xyz;
    float n32_dfg_size = float(NagaMipDimensions2D(t7_, int(0)).x);
    float4 _e316 = t7_.SampleLevel(t7_sampler, (((float2(n32_nov, n32_roughness) * (n32_dfg_size - 1.0)) + (0.5).xx) / (n32_dfg_size).xx), 0.0);
    float2 n32_dfg = max(_e316.xy, float2(0.0, 0.0));
    float3 n32_indirect = ((((n32_c_diff * n32_irradiance) * 0.31830987) + (n32_prefiltered * ((n32_f0_ * n32_dfg.x) + (n32_dfg.y).xxx))) * saturate(n24_out));
    float3 n32_color = ((n32_direct + n32_indirect) + n28_out);
    return float4(n32_color, 1.0);
}
