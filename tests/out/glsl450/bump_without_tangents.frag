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
layout(std140, binding = 0) uniform Frame_block_0Fragment { Frame _group_0_binding_0_fs; };

layout(std140, binding = 1) uniform Material_block_1Fragment { Material _group_1_binding_0_fs; };

layout(binding = 2) uniform sampler2D _group_1_binding_1_fs;

layout(binding = 4) uniform sampler2D _group_1_binding_3_fs;

layout(location = 0) smooth in vec3 _vs2fs_location0;
layout(location = 1) smooth in vec3 _vs2fs_location1;
layout(location = 2) smooth in vec2 _vs2fs_location2;
layout(location = 0) out vec4 _fs2p_location0;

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
    Varyings fragment = Varyings(gl_FragCoord, _vs2fs_location0, _vs2fs_location1, _vs2fs_location2);
    vec3 b_position = fragment.world_position;
    vec3 b_normal_raw = fragment.world_normal;
    vec3 b_normal = (b_normal_raw * inversesqrt(max(dot(b_normal_raw, b_normal_raw), 1e-30)));
    vec2 b_uv0_ = fragment.uv0_;
    vec4 _e11 = _group_0_binding_0_fs.camera_position;
    vec3 b_view_dir = normalize((_e11.xyz - b_position));
    vec4 b_light_dir0_light = _group_0_binding_0_fs.lights[0].position;
    vec3 b_light_dir0_raw = (b_light_dir0_light.xyz - (b_position * b_light_dir0_light.w));
    vec3 b_light_dir0_ = (b_light_dir0_raw * inversesqrt(max(dot(b_light_dir0_raw, b_light_dir0_raw), 1e-30)));
    vec4 _e33 = _group_0_binding_0_fs.lights[0].color;
    vec3 b_light_color0_ = _e33.xyz;
    vec4 _e37 = texture(_group_1_binding_1_fs, vec2(b_uv0_));
    vec3 n1_d = ((_e37.xyz * 2.0) - vec3(1.0, 1.0, 1.0));
    float n1_s = _group_1_binding_0_fs.n1_strength;
    vec3 n1_m = (n1_d * vec3(n1_s, n1_s, 1.0));
    float n1_m2_ = dot(n1_m, n1_m);
    vec3 n1_tangent_normal = (((dot(n1_d, n1_d) >= 0.0001) && (n1_m2_ > 1e-12)) ? normalize(n1_m) : vec3(0.0, 0.0, 1.0));
    vec3 _e65 = dFdx(b_position);
    vec3 _e66 = dFdy(b_position);
    vec2 _e67 = dFdx(b_uv0_);
    vec2 _e68 = dFdy(b_uv0_);
    vec3 _e69 = sl_perturb_normal_cotangent(n1_tangent_normal, b_normal, _e65, _e66, _e67, _e68);
    vec4 n3_rgba = texture(_group_1_binding_3_fs, vec2(b_uv0_));
    vec3 n3_rgb = n3_rgba.xyz;
    float n4_e = _group_1_binding_0_fs.n4_exponent;
    float n4_ndl0_ = dot(_e69, b_light_dir0_);
    float n4_c0_ = dot(reflect(-(b_light_dir0_), _e69), b_view_dir);
    float n4_s0_ = (((n4_ndl0_ > 0.0) && (n4_c0_ > 0.0)) ? pow(max(n4_c0_, 0.0), n4_e) : 0.0);
    vec3 n4_diffuse = (n3_rgb * (b_light_color0_ * max(n4_ndl0_, 0.0)));
    vec3 _e97 = _group_1_binding_0_fs.n4_specular_color;
    vec3 n4_specular = (_e97 * (b_light_color0_ * n4_s0_));
    vec3 _e102 = _group_1_binding_0_fs.n4_ambient;
    vec3 n4_color = (((_e102 * n3_rgb) + n4_diffuse) + n4_specular);
    _fs2p_location0 = vec4(n4_color, 1.0);
    return;
}

