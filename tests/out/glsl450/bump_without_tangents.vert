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
    float n1_strength;
    vec3 n4_specular_color;
    float n4_exponent;
    vec3 n4_ambient;
};
struct Varyings {
    vec4 clip_position;
    vec3 world_position;
    vec3 world_normal;
    vec2 uv0_;
};
layout(std140, binding = 0) uniform Frame_block_0Vertex { Frame _group_0_binding_0_vs; };

layout(location = 0) in vec3 _p2vs_location0;
layout(location = 1) in vec3 _p2vs_location1;
layout(location = 2) in vec2 _p2vs_location2;
layout(location = 0) smooth out vec3 _vs2fs_location0;
layout(location = 1) smooth out vec3 _vs2fs_location1;
layout(location = 2) smooth out vec2 _vs2fs_location2;

vec3 sl_perturb_normal_cotangent(vec3 n, vec3 normal, vec3 dp1_, vec3 dp2_, vec2 duv1_, vec2 duv2_) {
    float sp = max(dot(dp1_, dp1_), dot(dp2_, dp2_));
    float su = max(dot(duv1_, duv1_), dot(duv2_, duv2_));
    float kp = ((sp > 1e-37) ? inversesqrt(max(sp, 1e-37)) : 0.0);
    float ku = ((su > 1e-37) ? inversesqrt(max(su, 1e-37)) : 0.0);
    vec3 dp2perp = cross((dp2_ * kp), normal);
    vec3 dp1perp = cross(normal, (dp1_ * kp));
    float sd = ((dot(normal, cross(dp1_, dp2_)) >= 0.0) ? 1.0 : -1.0);
    vec3 t = (((dp2perp * (duv1_.x * ku)) + (dp1perp * (duv2_.x * ku))) * sd);
    vec3 b = (((dp2perp * (duv1_.y * ku)) + (dp1perp * (duv2_.y * ku))) * -(sd));
    float m = max(dot(t, t), dot(b, b));
    float s = ((m > 1e-20) ? inversesqrt(max(m, 1e-20)) : 0.0);
    vec3 p = (((t * (s * n.x)) + (b * (s * n.y))) + (normal * n.z));
    float p2_ = dot(p, p);
    return ((p2_ > 1e-12) ? (p * inversesqrt(max(p2_, 1e-30))) : normal);
}

void main() {
    vec3 vertex_position = _p2vs_location0;
    vec3 vertex_normal = _p2vs_location1;
    vec2 vertex_uv0_ = _p2vs_location2;
    Varyings out_ = Varyings(vec4(0.0), vec3(0.0), vec3(0.0), vec2(0.0));
    mat4x4 _e6 = _group_0_binding_0_vs.model;
    vec4 world_position4_ = (_e6 * vec4(vertex_position, 1.0));
    vec3 world_position = world_position4_.xyz;
    mat4x4 _e13 = _group_0_binding_0_vs.normal_matrix;
    vec3 world_normal = normalize((_e13 * vec4(vertex_normal, 0.0)).xyz);
    mat4x4 _e22 = _group_0_binding_0_vs.view_proj;
    out_.clip_position = (_e22 * world_position4_);
    out_.world_position = world_position;
    out_.world_normal = world_normal;
    out_.uv0_ = vertex_uv0_;
    Varyings _e27 = out_;
    gl_Position = _e27.clip_position;
    _vs2fs_location0 = _e27.world_position;
    _vs2fs_location1 = _e27.world_normal;
    _vs2fs_location2 = _e27.uv0_;
    gl_Position.yz = vec2(-gl_Position.y, gl_Position.z * 2.0 - gl_Position.w);
    return;
}

