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
    vec4 n1_coefficients[9];
    float n1_scale;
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
    vec3 n1_paper = (b_normal_raw * inversesqrt(max(dot(b_normal_raw, b_normal_raw), 1e-30)));
    vec3 n0_value = _group_1_binding_0_fs.n0_value;
    float n1_x = n1_paper.x;
    float n1_y = n1_paper.y;
    float n1_z = n1_paper.z;
    vec4 _e16 = _group_1_binding_0_fs.n1_coefficients[8];
    vec4 _e27 = _group_1_binding_0_fs.n1_coefficients[6];
    vec4 _e37 = _group_1_binding_0_fs.n1_coefficients[0];
    vec4 _e45 = _group_1_binding_0_fs.n1_coefficients[6];
    vec4 _e53 = _group_1_binding_0_fs.n1_coefficients[4];
    vec4 _e60 = _group_1_binding_0_fs.n1_coefficients[7];
    vec4 _e68 = _group_1_binding_0_fs.n1_coefficients[5];
    vec4 _e79 = _group_1_binding_0_fs.n1_coefficients[3];
    vec4 _e85 = _group_1_binding_0_fs.n1_coefficients[1];
    vec4 _e92 = _group_1_binding_0_fs.n1_coefficients[2];
    vec3 n1_value = (((((((0.429043 * _e16.xyz) * ((n1_x * n1_x) - (n1_y * n1_y))) + ((0.743125 * _e27.xyz) * (n1_z * n1_z))) + (0.886227 * _e37.xyz)) - (0.247708 * _e45.xyz)) + (0.858086 * (((_e53.xyz * (n1_x * n1_y)) + (_e60.xyz * (n1_x * n1_z))) + (_e68.xyz * (n1_y * n1_z))))) + (1.023328 * (((_e79.xyz * n1_x) + (_e85.xyz * n1_y)) + (_e92.xyz * n1_z))));
    float _e101 = _group_1_binding_0_fs.n1_scale;
    vec3 n1_color = (n1_value * _e101);
    vec3 n2_out = (n0_value * n1_color);
    _fs2p_location0 = vec4(n2_out, 1.0);
    return;
}

