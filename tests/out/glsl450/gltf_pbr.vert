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
    vec3 n1_value;
    vec3 n5_value;
    float n8_strength;
    vec3 n11_value;
    float n16_value;
    float n18_value;
    float n22_value;
    vec3 n27_value;
    vec4 n32_ranges;
    float n32_max_lod;
};
struct Varyings {
    vec4 clip_position;
    vec3 world_position;
    vec3 world_normal;
    vec4 world_tangent;
    vec2 uv0_;
};
layout(std140, binding = 0) uniform Frame_block_0Vertex { Frame _group_0_binding_0_vs; };

layout(location = 0) in vec3 _p2vs_location0;
layout(location = 1) in vec3 _p2vs_location1;
layout(location = 2) in vec4 _p2vs_location2;
layout(location = 3) in vec2 _p2vs_location3;
layout(location = 0) smooth out vec3 _vs2fs_location0;
layout(location = 1) smooth out vec3 _vs2fs_location1;
layout(location = 2) smooth out vec4 _vs2fs_location2;
layout(location = 3) smooth out vec2 _vs2fs_location3;

void main() {
    vec3 vertex_position = _p2vs_location0;
    vec3 vertex_normal = _p2vs_location1;
    vec4 vertex_tangent = _p2vs_location2;
    vec2 vertex_uv0_ = _p2vs_location3;
    Varyings out_ = Varyings(vec4(0.0), vec3(0.0), vec3(0.0), vec4(0.0), vec2(0.0));
    mat4x4 _e7 = _group_0_binding_0_vs.model;
    vec4 world_position4_ = (_e7 * vec4(vertex_position, 1.0));
    vec3 world_position = world_position4_.xyz;
    mat4x4 _e14 = _group_0_binding_0_vs.normal_matrix;
    vec3 world_normal = normalize((_e14 * vec4(vertex_normal, 0.0)).xyz);
    mat4x4 _e22 = _group_0_binding_0_vs.model;
    vec3 world_tangent_xyz_raw = (_e22 * vec4(vertex_tangent.xyz, 0.0)).xyz;
    vec3 world_tangent_xyz = (world_tangent_xyz_raw * inversesqrt(max(dot(world_tangent_xyz_raw, world_tangent_xyz_raw), 1e-30)));
    vec4 world_tangent = vec4(world_tangent_xyz, vertex_tangent.w);
    mat4x4 _e38 = _group_0_binding_0_vs.view_proj;
    out_.clip_position = (_e38 * world_position4_);
    out_.world_position = world_position;
    out_.world_normal = world_normal;
    out_.world_tangent = world_tangent;
    out_.uv0_ = vertex_uv0_;
    Varyings _e44 = out_;
    gl_Position = _e44.clip_position;
    _vs2fs_location0 = _e44.world_position;
    _vs2fs_location1 = _e44.world_normal;
    _vs2fs_location2 = _e44.world_tangent;
    _vs2fs_location3 = _e44.uv0_;
    gl_Position.yz = vec2(-gl_Position.y, gl_Position.z * 2.0 - gl_Position.w);
    return;
}

