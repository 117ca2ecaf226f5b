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
layout(std140) uniform Frame_block_0Vertex { Frame _group_0_binding_0_vs; };

layout(location = 0) in vec3 _p2vs_location0;
layout(location = 1) in vec3 _p2vs_location1;
smooth out vec3 _vs2fs_location0;

void main() {
    vec3 vertex_position = _p2vs_location0;
    vec3 vertex_normal = _p2vs_location1;
    Varyings out_ = Varyings(vec4(0.0), vec3(0.0));
    mat4x4 _e5 = _group_0_binding_0_vs.model;
    vec4 world_position4_ = (_e5 * vec4(vertex_position, 1.0));
    mat4x4 _e11 = _group_0_binding_0_vs.normal_matrix;
    vec3 world_normal = normalize((_e11 * vec4(vertex_normal, 0.0)).xyz);
    mat4x4 _e20 = _group_0_binding_0_vs.view_proj;
    out_.clip_position = (_e20 * world_position4_);
    out_.world_normal = world_normal;
    Varyings _e23 = out_;
    gl_Position = _e23.clip_position;
    _vs2fs_location0 = _e23.world_normal;
    gl_Position.yz = vec2(-gl_Position.y, gl_Position.z * 2.0 - gl_Position.w);
    return;
}

