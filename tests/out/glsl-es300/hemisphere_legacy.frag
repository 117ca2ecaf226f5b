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
    vec3 n0_value;
    vec3 n1_sky_color;
    vec3 n1_ground_color;
    vec3 n1_sky_direction;
};
struct Varyings {
    vec4 clip_position;
    vec3 world_normal;
};
layout(std140) uniform Material_block_0Fragment { Material _group_1_binding_0_fs; };

smooth in vec3 _vs2fs_location0;
layout(location = 0) out vec4 _fs2p_location0;

void main() {
    Varyings fragment = Varyings(gl_FragCoord, _vs2fs_location0);
    vec3 b_normal_raw = fragment.world_normal;
    vec3 b_normal = (b_normal_raw * inversesqrt(max(dot(b_normal_raw, b_normal_raw), 1e-30)));
    vec3 n0_value = _group_1_binding_0_fs.n0_value;
    vec3 _e12 = _group_1_binding_0_fs.n1_sky_direction;
    float n1_cos = dot(b_normal, _e12);
    float n1_sin = sqrt(max((1.0 - (n1_cos * n1_cos)), 0.0));
    float n1_sky_weight = ((n1_cos >= 0.0) ? (1.0 - (0.5 * n1_sin)) : (0.5 * n1_sin));
    vec3 _e31 = _group_1_binding_0_fs.n1_ground_color;
    vec3 _e34 = _group_1_binding_0_fs.n1_sky_color;
    vec3 n1_color = mix(_e31, _e34, n1_sky_weight);
    vec3 n2_out = (n0_value * n1_color);
    _fs2p_location0 = vec4(n2_out, 1.0);
    return;
}

