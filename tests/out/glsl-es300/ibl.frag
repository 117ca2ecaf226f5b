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
    vec3 n2_scale;
    vec3 n4_scale;
    float n4_lod;
    float n5_diffuse_percent;
    float n5_specular_percent;
};
struct Varyings {
    vec4 clip_position;
    vec3 world_position;
    vec3 world_normal;
};
layout(std140) uniform Frame_block_0Fragment { Frame _group_0_binding_0_fs; };

layout(std140) uniform Material_block_1Fragment { Material _group_1_binding_0_fs; };

uniform highp samplerCube _group_1_binding_1_fs;

uniform highp samplerCube _group_1_binding_3_fs;

smooth in vec3 _vs2fs_location0;
smooth in vec3 _vs2fs_location1;
layout(location = 0) out vec4 _fs2p_location0;

void main() {
    Varyings fragment = Varyings(gl_FragCoord, _vs2fs_location0, _vs2fs_location1);
    vec3 world_position = fragment.world_position;
    vec3 b_normal_raw = fragment.world_normal;
    vec3 b_normal = (b_normal_raw * inversesqrt(max(dot(b_normal_raw, b_normal_raw), 1e-30)));
    vec4 _e10 = _group_0_binding_0_fs.camera_position;
    vec3 b_view_dir = normalize((_e10.xyz - world_position));
    vec3 n0_value = _group_1_binding_0_fs.n0_value;
    vec4 _e19 = texture(_group_1_binding_1_fs, vec3(b_normal));
    vec3 _e23 = _group_1_binding_0_fs.n2_scale;
    vec3 n2_color = (_e19.xyz * _e23);
    vec3 n4_dir = reflect(-(b_view_dir), b_normal);
    float _e31 = _group_1_binding_0_fs.n4_lod;
    vec4 _e32 = textureLod(_group_1_binding_3_fs, vec3(n4_dir), _e31);
    vec3 _e36 = _group_1_binding_0_fs.n4_scale;
    vec3 n4_color = (_e32.xyz * _e36);
    float _e41 = _group_1_binding_0_fs.n5_diffuse_percent;
    vec3 n5_diffuse_mix = mix(n0_value, (n2_color * n0_value), _e41);
    float _e46 = _group_1_binding_0_fs.n5_specular_percent;
    vec3 n5_color = mix(n5_diffuse_mix, (n4_color + n5_diffuse_mix), _e46);
    _fs2p_location0 = vec4(n5_color, 1.0);
    return;
}

