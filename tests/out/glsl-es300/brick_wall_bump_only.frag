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
    float n1_strength;
    vec3 n4_specular_color;
    float n4_exponent;
    vec3 n4_ambient;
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

uniform highp sampler2D _group_1_binding_3_fs;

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
    vec4 b_light_dir0_light = _group_0_binding_0_fs.lights[0].position;
    vec3 b_light_dir0_raw = (b_light_dir0_light.xyz - (world_position * b_light_dir0_light.w));
    vec3 b_light_dir0_ = (b_light_dir0_raw * inversesqrt(max(dot(b_light_dir0_raw, b_light_dir0_raw), 1e-30)));
    vec4 _e48 = _group_0_binding_0_fs.lights[0].color;
    vec3 b_light_color0_ = _e48.xyz;
    vec4 _e52 = texture(_group_1_binding_1_fs, vec2(b_uv0_));
    vec3 n1_d = ((_e52.xyz * 2.0) - vec3(1.0, 1.0, 1.0));
    float n1_s = _group_1_binding_0_fs.n1_strength;
    vec3 n1_m = (n1_d * vec3(n1_s, n1_s, 1.0));
    float n1_m2_ = dot(n1_m, n1_m);
    vec3 n1_tangent_normal = (((dot(n1_d, n1_d) >= 0.0001) && (n1_m2_ > 1e-12)) ? normalize(n1_m) : vec3(0.0, 0.0, 1.0));
    vec3 n1_frame_b = (b_tangent.w * cross(b_normal, b_tangent.xyz));
    vec3 n1_frame_p = (((b_tangent.xyz * n1_tangent_normal.x) + (n1_frame_b * n1_tangent_normal.y)) + (b_normal * n1_tangent_normal.z));
    float n1_frame_p2_ = dot(n1_frame_p, n1_frame_p);
    vec3 n1_normal = ((n1_frame_p2_ > 1e-12) ? normalize(n1_frame_p) : b_normal);
    vec4 n3_rgba = texture(_group_1_binding_3_fs, vec2(b_uv0_));
    vec3 n3_rgb = n3_rgba.xyz;
    float n4_e = _group_1_binding_0_fs.n4_exponent;
    float n4_ndl0_ = dot(n1_normal, b_light_dir0_);
    float n4_c0_ = dot(reflect(-(b_light_dir0_), n1_normal), b_view_dir);
    float n4_s0_ = (((n4_ndl0_ > 0.0) && (n4_c0_ > 0.0)) ? pow(max(n4_c0_, 0.0), n4_e) : 0.0);
    vec3 n4_diffuse = (n3_rgb * (b_light_color0_ * max(n4_ndl0_, 0.0)));
    vec3 _e125 = _group_1_binding_0_fs.n4_specular_color;
    vec3 n4_specular = (_e125 * (b_light_color0_ * n4_s0_));
    vec3 _e130 = _group_1_binding_0_fs.n4_ambient;
    vec3 n4_color = (((_e130 * n3_rgb) + n4_diffuse) + n4_specular);
    _fs2p_location0 = vec4(n4_color, 1.0);
    return;
}

