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
    float n3_scale;
    float n3_bias;
    float n4_strength;
    vec3 n7_specular_color;
    float n7_exponent;
    vec3 n7_ambient;
};
struct Varyings {
    vec4 clip_position;
    vec2 uv0_;
    vec3 n2_view;
    vec3 n2_light0_;
};
layout(std140, binding = 0) uniform Frame_block_0Vertex { Frame _group_0_binding_0_vs; };

layout(location = 0) in vec3 _p2vs_location0;
layout(location = 1) in vec3 _p2vs_location1;
layout(location = 2) in vec4 _p2vs_location2;
layout(location = 3) in vec2 _p2vs_location3;
layout(location = 0) smooth out vec2 _vs2fs_location0;
layout(location = 1) smooth out vec3 _vs2fs_location1;
layout(location = 2) smooth out vec3 _vs2fs_location2;

void main() {
    vec3 vertex_position = _p2vs_location0;
    vec3 vertex_normal = _p2vs_location1;
    vec4 vertex_tangent = _p2vs_location2;
    vec2 vertex_uv0_ = _p2vs_location3;
    Varyings out_ = Varyings(vec4(0.0), vec2(0.0), vec3(0.0), vec3(0.0));
    mat4x4 _e7 = _group_0_binding_0_vs.model;
    vec4 world_position4_ = (_e7 * vec4(vertex_position, 1.0));
    vec3 b_position = world_position4_.xyz;
    mat4x4 _e14 = _group_0_binding_0_vs.normal_matrix;
    vec3 b_normal = normalize((_e14 * vec4(vertex_normal, 0.0)).xyz);
    mat4x4 _e22 = _group_0_binding_0_vs.model;
    vec3 world_tangent_xyz_raw = (_e22 * vec4(vertex_tangent.xyz, 0.0)).xyz;
    vec3 world_tangent_xyz = (world_tangent_xyz_raw * inversesqrt(max(dot(world_tangent_xyz_raw, world_tangent_xyz_raw), 1e-30)));
    vec4 b_tangent = vec4(world_tangent_xyz, vertex_tangent.w);
    mat4x4 _e38 = _group_0_binding_0_vs.view_proj;
    out_.clip_position = (_e38 * world_position4_);
    vec4 _e42 = _group_0_binding_0_vs.camera_position;
    vec3 b_camera_position = _e42.xyz;
    vec4 b_light_dir0_light = _group_0_binding_0_vs.lights[0].position;
    vec3 b_light_dir0_raw = (b_light_dir0_light.xyz - (b_position * b_light_dir0_light.w));
    vec3 n2_light0_in = (b_light_dir0_raw * inversesqrt(max(dot(b_light_dir0_raw, b_light_dir0_raw), 1e-30)));
    vec3 n2_b = (((b_tangent.w >= 0.0) ? 1.0 : -1.0) * cross(b_normal, b_tangent.xyz));
    vec3 n2_view_in = (b_camera_position - b_position);
    vec3 n2_view = vec3(dot(b_tangent.xyz, n2_view_in), dot(n2_b, n2_view_in), dot(b_normal, n2_view_in));
    vec3 n2_light0_ = vec3(dot(b_tangent.xyz, n2_light0_in), dot(n2_b, n2_light0_in), dot(b_normal, n2_light0_in));
    out_.uv0_ = vertex_uv0_;
    out_.n2_view = n2_view;
    out_.n2_light0_ = n2_light0_;
    Varyings _e81 = out_;
    gl_Position = _e81.clip_position;
    _vs2fs_location0 = _e81.uv0_;
    _vs2fs_location1 = _e81.n2_view;
    _vs2fs_location2 = _e81.n2_light0_;
    gl_Position.yz = vec2(-gl_Position.y, gl_Position.z * 2.0 - gl_Position.w);
    return;
}

