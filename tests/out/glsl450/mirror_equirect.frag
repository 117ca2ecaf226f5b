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

layout(binding = 2) uniform sampler2D _group_1_binding_1_fs;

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
    float n1_uv_x = (n1_dir.x + ((n1_dir.x < 0.0) ? -1e-30 : 1e-30));
    float n1_uv_h = (0.5 / float(uvec2(textureSize(_group_1_binding_1_fs, 0).xy).y));
    vec2 n1_uv = vec2((0.5 + (atan(n1_dir.z, n1_uv_x) * 0.15915494)), clamp((0.5 - (asin(clamp(n1_dir.y, -1.0, 1.0)) * 0.31830987)), n1_uv_h, (1.0 - n1_uv_h)));
    float n1_texel_u2_ = fract((n1_uv.x + 0.5));
    vec2 n1_texel_dx = dFdx(n1_uv);
    vec2 n1_texel_dy = dFdy(n1_uv);
    float n1_texel_dx2_ = dFdx(n1_texel_u2_);
    float n1_texel_dy2_ = dFdy(n1_texel_u2_);
    float n1_texel_c = sin((3.1415927 * n1_uv.y));
    vec2 n1_texel_gx = vec2((((abs(n1_texel_dx2_) < abs(n1_texel_dx.x)) ? n1_texel_dx2_ : n1_texel_dx.x) * n1_texel_c), n1_texel_dx.y);
    vec2 n1_texel_gy = vec2((((abs(n1_texel_dy2_) < abs(n1_texel_dy.x)) ? n1_texel_dy2_ : n1_texel_dy.x) * n1_texel_c), n1_texel_dy.y);
    vec4 n1_texel = textureGrad(_group_1_binding_1_fs, vec2(n1_uv), n1_texel_gx, n1_texel_gy);
    vec3 _e86 = _group_1_binding_0_fs.n1_scale;
    vec3 n1_color = (n1_texel.xyz * _e86);
    _fs2p_location0 = vec4(n1_color, 1.0);
    return;
}

