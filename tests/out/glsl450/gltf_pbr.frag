#version 450 core
struct Light {
    vec4 position;
    vec4 color;
    vec4 spot;
};
struct Frame {
    mat4x4 view_proj;
    mat4x4 view;
    mat4x4 model;
    mat4x4 normal_matrix;
    vec4 camera_position;
    Light lights[4];
};
struct Material {
    vec3 n1_value;
    vec3 n5_value;
    float n8_strength;
    vec3 n11_value;
    float n16_value;
    float n18_value;
    float n22_value;
    vec3 n27_value;
    vec4 n32_ranges;
    float n32_max_lod;
};
struct Varyings {
    vec4 clip_position;
    vec3 world_position;
    vec3 world_normal;
    vec4 world_tangent;
    vec2 uv0_;
};
layout(std140, binding = 0) uniform Frame_block_0Fragment { Frame _group_0_binding_0_fs; };

layout(std140, binding = 1) uniform Material_block_1Fragment { Material _group_1_binding_0_fs; };

layout(binding = 2) uniform sampler2D _group_1_binding_1_fs;

layout(binding = 4) uniform sampler2D _group_1_binding_3_fs;

layout(binding = 6) uniform sampler2D _group_1_binding_5_fs;

layout(binding = 8) uniform sampler2D _group_1_binding_7_fs;

layout(binding = 10) uniform sampler2D _group_1_binding_9_fs;

layout(binding = 12) uniform samplerCube _group_1_binding_11_fs;

layout(binding = 14) uniform samplerCube _group_1_binding_13_fs;

layout(binding = 16) uniform sampler2D _group_1_binding_15_fs;

layout(location = 0) smooth in vec3 _vs2fs_location0;
layout(location = 1) smooth in vec3 _vs2fs_location1;
layout(location = 2) smooth in vec4 _vs2fs_location2;
layout(location = 3) smooth in vec2 _vs2fs_location3;
layout(location = 0) out vec4 _fs2p_location0;

void main() {
    Varyings fragment = Varyings(gl_FragCoord, _vs2fs_location0, _vs2fs_location1, _vs2fs_location2, _vs2fs_location3);
    vec3 b_position = fragment.world_position;
    vec3 b_normal_raw = fragment.world_normal;
    vec3 b_normal = (b_normal_raw * inversesqrt(max(dot(b_normal_raw, b_normal_raw), 1e-30)));
    vec3 b_tangent_xyz_raw = fragment.world_tangent.xyz;
    vec3 b_tangent_xyz = (b_tangent_xyz_raw * inversesqrt(max(dot(b_tangent_xyz_raw, b_tangent_xyz_raw), 1e-30)));
    vec4 b_tangent = vec4(b_tangent_xyz, ((fragment.world_tangent.w >= 0.0) ? 1.0 : -1.0));
    vec2 b_uv0_ = fragment.uv0_;
    vec4 _e26 = _group_0_binding_0_fs.camera_position;
    vec3 b_view_dir = normalize((_e26.xyz - b_position));
    vec4 _e34 = _group_0_binding_0_fs.lights[0].color;
    vec3 b_light_color0_ = _e34.xyz;
    vec4 b_light_position0_ = _group_0_binding_0_fs.lights[0].position;
    float b_light_range0_ = _group_0_binding_0_fs.lights[0].color.w;
    vec4 b_light_spot0_ = _group_0_binding_0_fs.lights[0].spot;
    vec3 n1_value = _group_1_binding_0_fs.n1_value;
    float n2_x = b_uv0_.x;
    float n2_y = b_uv0_.y;
    vec3 n3_out = vec3(n2_x, n2_y, 1.0);
    float n4_out = dot(n1_value, n3_out);
    vec3 n5_value = _group_1_binding_0_fs.n5_value;
    float n6_out = dot(n5_value, n3_out);
    vec2 n7_out = vec2(n4_out, n6_out);
    vec4 _e67 = texture(_group_1_binding_1_fs, vec2(n7_out));
    vec3 n8_d = ((_e67.xyz * 2.0) - vec3(1.0, 1.0, 1.0));
    float n8_s = _group_1_binding_0_fs.n8_strength;
    vec3 n8_m = (n8_d * vec3(n8_s, n8_s, 1.0));
    float n8_m2_ = dot(n8_m, n8_m);
    vec3 n8_tangent_normal = (((dot(n8_d, n8_d) >= 0.0001) && (n8_m2_ > 1e-12)) ? normalize(n8_m) : vec3(0.0, 0.0, 1.0));
    vec3 n8_frame_b = (b_tangent.w * cross(b_normal, b_tangent.xyz));
    vec3 n8_frame_p = (((b_tangent.xyz * n8_tangent_normal.x) + (n8_frame_b * n8_tangent_normal.y)) + (b_normal * n8_tangent_normal.z));
    float n8_frame_p2_ = dot(n8_frame_p, n8_frame_p);
    vec3 n8_normal = ((n8_frame_p2_ > 1e-12) ? normalize(n8_frame_p) : b_normal);
    vec4 n10_rgba = texture(_group_1_binding_3_fs, vec2(n7_out));
    vec3 n10_rgb = n10_rgba.xyz;
    vec3 n11_value = _group_1_binding_0_fs.n11_value;
    vec3 n12_out = (n10_rgb * n11_value);
    vec4 n14_rgba = texture(_group_1_binding_5_fs, vec2(n7_out));
    float n15_y = n14_rgba.y;
    float n15_z = n14_rgba.z;
    float n16_value = _group_1_binding_0_fs.n16_value;
    float n17_out = (n15_z * n16_value);
    float n18_value = _group_1_binding_0_fs.n18_value;
    float n19_out = (n15_y * n18_value);
    vec4 n21_rgba = texture(_group_1_binding_7_fs, vec2(n7_out));
    float n21_r = n21_rgba.x;
    float n22_value = _group_1_binding_0_fs.n22_value;
    float n23_out = (1.0 - n22_value);
    float n24_out = mix(n21_r, 1.0, n23_out);
    vec4 n26_rgba = texture(_group_1_binding_9_fs, vec2(n7_out));
    vec3 n26_rgb = n26_rgba.xyz;
    vec3 n27_value = _group_1_binding_0_fs.n27_value;
    vec3 n28_out = (n26_rgb * n27_value);
    vec3 n32_base = clamp(n12_out, vec3(0.0), vec3(1.0));
    float n32_metallic = clamp(n17_out, 0.0, 1.0);
    float n32_roughness = clamp(n19_out, 0.0, 1.0);
    float n32_nov = max(dot(n8_normal, b_view_dir), 0.0001);
    vec3 n32_c_diff = (n32_base * (1.0 - n32_metallic));
    vec3 n32_f0_ = mix(vec3(0.04, 0.04, 0.04), n32_base, n32_metallic);
    float n32_r_lights = max(n32_roughness, 0.045);
    float n32_alpha = (n32_r_lights * n32_r_lights);
    float n32_a2_ = (n32_alpha * n32_alpha);
    float n32_one_minus_a2_ = (1.0 - n32_a2_);
    float n32_vis_v = sqrt((((n32_nov * n32_nov) * n32_one_minus_a2_) + n32_a2_));
    vec3 n32_to0_ = (b_light_position0_.xyz - (b_position * b_light_position0_.w));
    float n32_d2_0_ = dot(n32_to0_, n32_to0_);
    vec3 n32_l0_ = (n32_to0_ * inversesqrt(max(n32_d2_0_, 1e-30)));
    float _e189 = _group_1_binding_0_fs.n32_ranges.x;
    float n32_range0_ = ((b_light_range0_ > 0.0) ? b_light_range0_ : _e189);
    float n32_q0_ = (n32_d2_0_ / max((n32_range0_ * n32_range0_), 1e-30));
    float n32_window0_ = clamp((1.0 - (n32_q0_ * n32_q0_)), 0.0, 1.0);
    float n32_falloff0_ = ((b_light_position0_.w > 0.0) ? (((n32_range0_ > 0.0) ? (n32_window0_ * n32_window0_) : 1.0) / max(n32_d2_0_, 0.0001)) : 1.0);
    float n32_cone0_ = clamp(((dot(-(n32_l0_), b_light_spot0_.xyz) + b_light_spot0_.w) + 1.0), 0.0, 1.0);
    float n32_attenuation0_ = (n32_falloff0_ * (n32_cone0_ * n32_cone0_));
    vec3 n32_h0_raw = (n32_l0_ + b_view_dir);
    vec3 n32_h0_ = (n32_h0_raw * inversesqrt(max(dot(n32_h0_raw, n32_h0_raw), 1e-30)));
    float n32_nol0_ = max(dot(n8_normal, n32_l0_), 0.0);
    float n32_noh0_ = clamp(dot(n8_normal, n32_h0_), 0.0, 1.0);
    float n32_dd0_ = (((n32_noh0_ * n32_noh0_) * (n32_a2_ - 1.0)) + 1.0);
    float n32_spec0_ = ((n32_a2_ / ((3.1415927 * n32_dd0_) * n32_dd0_)) * (0.5 / max(((n32_nol0_ * n32_vis_v) + (n32_nov * sqrt((((n32_nol0_ * n32_nol0_) * n32_one_minus_a2_) + n32_a2_)))), 1e-30)));
    float n32_fc0_ = (1.0 - clamp(dot(b_view_dir, n32_h0_), 0.0, 1.0));
    float n32_fc5_0_ = (((n32_fc0_ * n32_fc0_) * (n32_fc0_ * n32_fc0_)) * n32_fc0_);
    vec3 n32_fresnel0_ = (n32_f0_ + ((vec3(1.0, 1.0, 1.0) - n32_f0_) * n32_fc5_0_));
    vec3 n32_direct = ((((((vec3(1.0, 1.0, 1.0) - n32_fresnel0_) * n32_c_diff) * 0.31830987) + (n32_fresnel0_ * n32_spec0_)) * b_light_color0_) * (n32_attenuation0_ * n32_nol0_));
    vec4 _e287 = texture(_group_1_binding_13_fs, vec3(n8_normal));
    vec3 n32_irradiance = _e287.xyz;
    vec3 n32_reflected = reflect(-(b_view_dir), n8_normal);
    float _e293 = _group_1_binding_0_fs.n32_max_lod;
    float n32_lod = (n32_roughness * _e293);
    vec4 _e297 = textureLod(_group_1_binding_11_fs, vec3(n32_reflected), n32_lod);
    vec3 n32_prefiltered = _e297.xyz;
    float n32_dfg_size = float(uvec2(textureSize(_group_1_binding_15_fs, 0).xy).x);
    vec4 _e316 = textureLod(_group_1_binding_15_fs, vec2((((vec2(n32_nov, n32_roughness) * (n32_dfg_size - 1.0)) + vec2(0.5)) / vec2(n32_dfg_size))), 0.0);
    vec2 n32_dfg = max(_e316.xy, vec2(0.0, 0.0));
    vec3 n32_indirect = ((((n32_c_diff * n32_irradiance) * 0.31830987) + (n32_prefiltered * ((n32_f0_ * n32_dfg.x) + vec3(n32_dfg.y)))) * clamp(n24_out, 0.0, 1.0));
    vec3 n32_color = ((n32_direct + n32_indirect) + n28_out);
    _fs2p_location0 = vec4(n32_color, 1.0);
    return;
}

