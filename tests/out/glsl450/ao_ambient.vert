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
    float n7_strength;
};
struct Varyings {
    vec4 clip_position;
    vec3 world_position;
    vec3 world_normal;
    float occlusion;
};
layout(std140, binding = 0) uniform Frame_block_0Vertex { Frame _group_0_binding_0_vs; };

layout(location = 0) in vec3 _p2vs_location0;
layout(location = 1) in vec3 _p2vs_location1;
layout(location = 2) in float _p2vs_location2;
layout(location = 0) smooth out vec3 _vs2fs_location0;
layout(location = 1) smooth out vec3 _vs2fs_location1;
layout(location = 2) smooth out float _vs2fs_location2;

void main() {
    vec3 vertex_position = _p2vs_location0;
    vec3 vertex_normal = _p2vs_location1;
    float vertex_occlusion = _p2vs_location2;
    Varyings out_ = Varyings(vec4(0.0), vec3(0.0), vec3(0.0), 0.0);
    mat4x4 _e6 = _group_0_binding_0_vs.model;
    vec4 world_position4_ = (_e6 * vec4(vertex_position, 1.0));
    vec3 world_position = world_position4_.xyz;
    mat4x4 _e13 = _group_0_binding_0_vs.normal_matrix;
    vec3 world_normal = normalize((_e13 * vec4(vertex_normal, 0.0)).xyz);
    mat4x4 _e22 = _group_0_binding_0_vs.view_proj;
    out_.clip_position = (_e22 * world_position4_);
    out_.world_position = world_position;
    out_.world_normal = world_normal;
    out_.occlusion = vertex_occlusion;
    Varyings _e27 = out_;
    gl_Position = _e27.clip_position;
    _vs2fs_location0 = _e27.world_position;
    _vs2fs_location1 = _e27.world_normal;
    _vs2fs_location2 = _e27.occlusion;
    gl_Position.yz = vec2(-gl_Position.y, gl_Position.z * 2.0 - gl_Position.w);
    return;
}

