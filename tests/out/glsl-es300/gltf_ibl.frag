#version 300 es

precision highp float;
precision highp int;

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
    vec3 n9_value;
    float n13_strength;
    vec3 n14_scale;
    vec3 n16_scale;
    float n16_lod;
    float n17_diffuse_percent;
    float n17_specular_percent;
    float n19_strength;
};
struct Varyings {
    vec4 clip_position;
    vec3 world_position;
    vec3 world_normal;
    vec4 world_tangent;
    vec2 uv0_;
};
layout(std140) uniform Frame_block_0Fragment { Frame _group_0_binding_0_fs; };

layout(std140) uniform Material_block_1Fragment { Material _group_1_binding_0_fs; };

uniform highp sampler2D _group_1_binding_1_fs;

uniform highp samplerCube _group_1_binding_3_fs;

uniform highp sampler2D _group_1_binding_5_fs;

uniform highp samplerCube _group_1_binding_7_fs;

uniform highp sampler2D _group_1_binding_9_fs;

smooth in vec3 _vs2fs_location0;
smooth in vec3 _vs2fs_location1;
smooth in vec4 _vs2fs_location2;
smooth in vec2 _vs2fs_location3;
layout(location = 0) out vec4 _fs2p_location0;

void main() {
    Varyings fragment = Varyings(gl_FragCoord, _vs2fs_location0, _vs2fs_location1, _vs2fs_location2, _vs2fs_location3);
    vec3 world_position = fragment.world_position;
    vec3 b_normal_raw = fragment.world_normal;
    vec3 b_normal = (b_normal_raw * inversesqrt(max(dot(b_normal_raw, b_normal_raw), 1e-30)));
    vec3 b_tangent_xyz_raw = fragment.world_tangent.xyz;
    vec3 b_tangent_xyz = (b_tangent_xyz_raw * inversesqrt(max(dot(b_tangent_xyz_raw, b_tangent_xyz_raw), 1e-30)));
    vec4 b_tangent = vec4(b_tangent_xyz, ((fragment.world_tangent.w >= 0.0) ? 1.0 : -1.0));
    vec2 b_uv0_ = fragment.uv0_;
    vec4 _e26 = _group_0_binding_0_fs.camera_position;
    vec3 b_view_dir = normalize((_e26.xyz - world_position));
    vec3 n1_value = _group_1_binding_0_fs.n1_value;
    float n2_x = b_uv0_.x;
    float n2_y = b_uv0_.y;
    vec3 n3_out = vec3(n2_x, n2_y, 1.0);
    float n4_out = dot(n1_value, n3_out);
    vec3 n5_value = _group_1_binding_0_fs.n5_value;
    float n6_out = dot(n5_value, n3_out);
    vec2 n7_out = vec2(n4_out, n6_out);
    vec4 n8_rgba = texture(_group_1_binding_1_fs, vec2(n7_out));
    vec3 n8_rgb = n8_rgba.xyz;
    vec3 n9_value = _group_1_binding_0_fs.n9_value;
    vec3 n10_out = (n8_rgb * n9_value);
    vec4 _e53 = texture(_group_1_binding_5_fs, vec2(n7_out));
    vec3 n13_d = ((_e53.xyz * 2.0) - vec3(1.0, 1.0, 1.0));
    float n13_s = _group_1_binding_0_fs.n13_strength;
    vec3 n13_m = (n13_d * vec3(n13_s, n13_s, 1.0));
    float n13_m2_ = dot(n13_m, n13_m);
    vec3 n13_tangent_normal = (((dot(n13_d, n13_d) >= 0.0001) && (n13_m2_ > 1e-12)) ? normalize(n13_m) : vec3(0.0, 0.0, 1.0));
    vec3 n13_frame_b = (b_tangent.w * cross(b_normal, b_tangent.xyz));
    vec3 n13_frame_p = (((b_tangent.xyz * n13_tangent_normal.x) + (n13_frame_b * n13_tangent_normal.y)) + (b_normal * n13_tangent_normal.z));
    float n13_frame_p2_ = dot(n13_frame_p, n13_frame_p);
    vec3 n13_normal = ((n13_frame_p2_ > 1e-12) ? normalize(n13_frame_p) : b_normal);
    vec4 _e101 = texture(_group_1_binding_3_fs, vec3(n13_normal));
    vec3 _e105 = _group_1_binding_0_fs.n14_scale;
    vec3 n14_color = (_e101.xyz * _e105);
    vec3 n16_dir = reflect(-(b_view_dir), n13_normal);
    float _e113 = _group_1_binding_0_fs.n16_lod;
    vec4 _e114 = textureLod(_group_1_binding_7_fs, vec3(n16_dir), _e113);
    vec3 _e118 = _group_1_binding_0_fs.n16_scale;
    vec3 n16_color = (_e114.xyz * _e118);
    float _e123 = _group_1_binding_0_fs.n17_diffuse_percent;
    vec3 n17_diffuse_mix = mix(n10_out, (n14_color * n10_out), _e123);
    float _e128 = _group_1_binding_0_fs.n17_specular_percent;
    vec3 n17_color = mix(n17_diffuse_mix, (n16_color + n17_diffuse_mix), _e128);
    vec4 _e132 = texture(_group_1_binding_9_fs, vec2(n7_out));
    float n19_ao = _e132.x;
    float _e137 = _group_1_binding_0_fs.n19_strength;
    float n19_v = mix(1.0, clamp(n19_ao, 0.0, 1.0), _e137);
    vec3 n19_color = (n17_color * n19_v);
    _fs2p_location0 = vec4(n19_color, 1.0);
    return;
}

