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
    vec3 n1_scale;
};
struct Varyings {
    vec4 clip_position;
    vec3 world_position;
    vec3 world_normal;
};
layout(std140, binding = 0) uniform Frame_block_0Fragment { Frame _group_0_binding_0_fs; };

layout(std140, binding = 1) uniform Material_block_1Fragment { Material _group_1_binding_0_fs; };

layout(binding = 2) uniform samplerCube _group_1_binding_1_fs;

layout(location = 0) smooth in vec3 _vs2fs_location0;
layout(location = 1) smooth in vec3 _vs2fs_location1;
layout(location = 0) out vec4 _fs2p_location0;

void main() {
    Varyings fragment = Varyings(gl_FragCoord, _vs2fs_location0, _vs2fs_location1);
    vec3 world_position = fragment.world_position;
    vec3 b_normal_raw = fragment.world_normal;
    vec3 b_normal = (b_normal_raw * inversesqrt(max(dot(b_normal_raw, b_normal_raw), 1e-30)));
    vec4 _e10 = _group_0_binding_0_fs.camera_position;
    vec3 b_view_dir = normalize((_e10.xyz - world_position));
    vec3 n1_dir = reflect(-(b_view_dir), b_normal);
    vec4 _e18 = texture(_group_1_binding_1_fs, vec3(n1_dir));
    vec3 _e22 = _group_1_binding_0_fs.n1_scale;
    vec3 n1_color = (_e18.xyz * _e22);
    _fs2p_location0 = vec4(n1_color, 1.0);
    return;
}

