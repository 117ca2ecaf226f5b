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
    vec3 n0_sky_color;
    vec3 n0_ground_color;
    vec3 n0_sky_direction;
    vec3 n1_value;
    float n4_strength;
};
struct Varyings {
    vec4 clip_position;
    vec3 world_normal;
    vec2 uv1_;
};
layout(std140, binding = 1) uniform Material_block_0Fragment { Material _group_1_binding_0_fs; };

layout(binding = 2) uniform sampler2D _group_1_binding_1_fs;

layout(location = 0) smooth in vec3 _vs2fs_location0;
layout(location = 1) smooth in vec2 _vs2fs_location1;
layout(location = 0) out vec4 _fs2p_location0;

void main() {
    Varyings fragment = Varyings(gl_FragCoord, _vs2fs_location0, _vs2fs_location1);
    vec3 b_normal_raw = fragment.world_normal;
    vec3 b_normal = (b_normal_raw * inversesqrt(max(dot(b_normal_raw, b_normal_raw), 1e-30)));
    vec2 b_uv1_ = fragment.uv1_;
    vec3 _e10 = _group_1_binding_0_fs.n0_sky_direction;
    float n0_cos = dot(b_normal, _e10);
    float n0_sky_weight = (0.5 + (0.5 * n0_cos));
    vec3 _e18 = _group_1_binding_0_fs.n0_ground_color;
    vec3 _e21 = _group_1_binding_0_fs.n0_sky_color;
    vec3 n0_color = mix(_e18, _e21, n0_sky_weight);
    vec3 n1_value = _group_1_binding_0_fs.n1_value;
    vec3 n2_out = (n0_color * n1_value);
    vec4 _e29 = texture(_group_1_binding_1_fs, vec2(b_uv1_));
    float n4_ao = _e29.x;
    float _e34 = _group_1_binding_0_fs.n4_strength;
    float n4_v = mix(1.0, clamp(n4_ao, 0.0, 1.0), _e34);
    vec3 n4_color = (n2_out * n4_v);
    _fs2p_location0 = vec4(n4_color, 1.0);
    return;
}

