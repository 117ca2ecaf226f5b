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
    vec3 n0_sky_color;
    vec3 n0_ground_color;
    vec3 n0_sky_direction;
    vec3 n1_value;
    float n7_strength;
};
struct Varyings {
    vec4 clip_position;
    vec3 world_position;
    vec3 world_normal;
    float occlusion;
};
layout(std140) uniform Frame_block_0Fragment { Frame _group_0_binding_0_fs; };

layout(std140) uniform Material_block_1Fragment { Material _group_1_binding_0_fs; };

smooth in vec3 _vs2fs_location0;
smooth in vec3 _vs2fs_location1;
smooth in float _vs2fs_location2;
layout(location = 0) out vec4 _fs2p_location0;

void main() {
    Varyings fragment = Varyings(gl_FragCoord, _vs2fs_location0, _vs2fs_location1, _vs2fs_location2);
    vec3 world_position = fragment.world_position;
    vec3 b_normal_raw = fragment.world_normal;
    vec3 b_normal = (b_normal_raw * inversesqrt(max(dot(b_normal_raw, b_normal_raw), 1e-30)));
    float n7_ao = fragment.occlusion;
    vec4 b_light_dir0_light = _group_0_binding_0_fs.lights[0].position;
    vec3 b_light_dir0_raw = (b_light_dir0_light.xyz - (world_position * b_light_dir0_light.w));
    vec3 b_light_dir0_ = (b_light_dir0_raw * inversesqrt(max(dot(b_light_dir0_raw, b_light_dir0_raw), 1e-30)));
    vec4 _e27 = _group_0_binding_0_fs.lights[0].color;
    vec3 b_light_color0_ = _e27.xyz;
    vec3 _e31 = _group_1_binding_0_fs.n0_sky_direction;
    float n0_cos = dot(b_normal, _e31);
    float n0_sky_weight = (0.5 + (0.5 * n0_cos));
    vec3 _e39 = _group_1_binding_0_fs.n0_ground_color;
    vec3 _e42 = _group_1_binding_0_fs.n0_sky_color;
    vec3 n0_color = mix(_e39, _e42, n0_sky_weight);
    vec3 n1_value = _group_1_binding_0_fs.n1_value;
    vec3 n2_out = (n0_color * n1_value);
    float n3_out = dot(b_normal, b_light_dir0_);
    float n4_out = max(n3_out, 0.0);
    vec3 n5_out = (b_light_color0_ * n4_out);
    vec3 n6_out = (n5_out * n1_value);
    float _e56 = _group_1_binding_0_fs.n7_strength;
    float n7_v = mix(1.0, clamp(n7_ao, 0.0, 1.0), _e56);
    vec3 n7_color = ((n2_out * n7_v) + n6_out);
    _fs2p_location0 = vec4(n7_color, 1.0);
    return;
}

