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
layout(std140) uniform Frame_block_0Fragment { Frame _group_0_binding_0_fs; };

layout(std140) uniform Material_block_1Fragment { Material _group_1_binding_0_fs; };

uniform highp sampler2D _group_1_binding_1_fs;

uniform highp sampler2D _group_1_binding_3_fs;

uniform highp sampler2D _group_1_binding_5_fs;

smooth in vec2 _vs2fs_location0;
smooth in vec3 _vs2fs_location1;
smooth in vec3 _vs2fs_location2;
layout(location = 0) out vec4 _fs2p_location0;

void main() {
    Varyings fragment = Varyings(gl_FragCoord, _vs2fs_location0, _vs2fs_location1, _vs2fs_location2);
    float n3_z = 0.0;
    float n3_h = 0.0;
    float n3_z_prev = 0.0;
    float n3_h_prev = 0.0;
    int n3_i = 0;
    vec2 n3_marched_uv = vec2(0.0);
    vec2 n3_uv_in = fragment.uv0_;
    vec4 _e6 = _group_0_binding_0_fs.lights[0].color;
    vec3 b_light_color0_ = _e6.xyz;
    vec2 n3_ddx = dFdx(n3_uv_in);
    vec2 n3_ddy = dFdy(n3_uv_in);
    vec3 n3_vn_raw = fragment.n2_view;
    vec3 n3_vn = (n3_vn_raw * inversesqrt(max(dot(n3_vn_raw, n3_vn_raw), 1e-30)));
    vec3 n3_v = vec3(n3_vn.xy, max(n3_vn.z, 0.05));
    int n3_layers = int(floor((mix(32.0, 8.0, min(n3_v.z, 1.0)) + 0.5)));
    vec2 n3_slope = (n3_v.xy / vec2(n3_v.z));
    float _e37 = _group_1_binding_0_fs.n3_scale;
    float _e40 = _group_1_binding_0_fs.n3_bias;
    float n3_top = (_e37 - _e40);
    float _e44 = _group_1_binding_0_fs.n3_scale;
    float n3_dz = (_e44 / float(n3_layers));
    n3_z = n3_top;
    float _e50 = _group_1_binding_0_fs.n3_scale;
    vec4 _e55 = textureGrad(_group_1_binding_3_fs, vec2((n3_uv_in + (n3_slope * n3_top))), n3_ddx, n3_ddy);
    float _e65 = _group_1_binding_0_fs.n3_bias;
    n3_h = ((_e50 * dot(_e55, vec4(1.0, 0.0, 0.0, 0.0))) - _e65);
    float _e68 = n3_z;
    n3_z_prev = _e68;
    float _e70 = n3_h;
    n3_h_prev = _e70;
    while(true) {
        float _e74 = n3_h;
        float _e75 = n3_z;
        int _e77 = n3_i;
        if (((_e74 >= _e75) || (_e77 >= n3_layers))) {
            break;
        }
        float _e80 = n3_z;
        n3_z_prev = _e80;
        float _e81 = n3_h;
        n3_h_prev = _e81;
        int _e82 = n3_i;
        n3_i = (_e82 + 1);
        int _e85 = n3_i;
        n3_z = (n3_top - (float(_e85) * n3_dz));
        float _e91 = _group_1_binding_0_fs.n3_scale;
        float _e94 = n3_z;
        vec4 _e97 = textureGrad(_group_1_binding_3_fs, vec2((n3_uv_in + (n3_slope * _e94))), n3_ddx, n3_ddy);
        float _e107 = _group_1_binding_0_fs.n3_bias;
        n3_h = ((_e91 * dot(_e97, vec4(1.0, 0.0, 0.0, 0.0))) - _e107);
    }
    float _e109 = n3_z;
    n3_marched_uv = (n3_uv_in + (n3_slope * _e109));
    int _e113 = n3_i;
    if ((_e113 != 0)) {
        float _e116 = n3_z_prev;
        float _e117 = n3_h_prev;
        float n3_above = (_e116 - _e117);
        float _e119 = n3_h;
        float _e120 = n3_z;
        float n3_below = max((_e119 - _e120), 0.0);
        float n3_f = (((n3_above + n3_below) > 1e-20) ? (n3_above / (n3_above + n3_below)) : 1.0);
        float _e131 = n3_z_prev;
        float _e132 = n3_z;
        n3_marched_uv = (n3_uv_in + (n3_slope * mix(_e131, _e132, n3_f)));
    }
    vec2 n3_uv = n3_marched_uv;
    vec4 _e139 = texture(_group_1_binding_1_fs, vec2(n3_uv));
    vec3 n4_d = ((_e139.xyz * 2.0) - vec3(1.0, 1.0, 1.0));
    float n4_s = _group_1_binding_0_fs.n4_strength;
    vec3 n4_m = (n4_d * vec3(n4_s, n4_s, 1.0));
    float n4_m2_ = dot(n4_m, n4_m);
    vec3 n4_normal = (((dot(n4_d, n4_d) >= 0.0001) && (n4_m2_ > 1e-12)) ? normalize(n4_m) : vec3(0.0, 0.0, 1.0));
    vec2 _e169 = dFdx(n3_uv_in);
    vec2 _e170 = dFdy(n3_uv_in);
    vec4 n6_rgba = textureGrad(_group_1_binding_5_fs, vec2(n3_uv), _e169, _e170);
    vec3 n6_rgb = n6_rgba.xyz;
    vec3 n7_v_raw = fragment.n2_view;
    vec3 n7_v = (n7_v_raw * inversesqrt(max(dot(n7_v_raw, n7_v_raw), 1e-30)));
    float n7_e = _group_1_binding_0_fs.n7_exponent;
    vec3 n7_l0_raw = fragment.n2_light0_;
    vec3 n7_l0_ = (n7_l0_raw * inversesqrt(max(dot(n7_l0_raw, n7_l0_raw), 1e-30)));
    float n7_ndl0_ = dot(n4_normal, n7_l0_);
    float n7_c0_ = dot(reflect(-(n7_l0_), n4_normal), n7_v);
    float n7_s0_ = (((n7_ndl0_ > 0.0) && (n7_c0_ > 0.0)) ? pow(max(n7_c0_, 0.0), n7_e) : 0.0);
    vec3 n7_diffuse = (n6_rgb * (b_light_color0_ * max(n7_ndl0_, 0.0)));
    vec3 _e208 = _group_1_binding_0_fs.n7_specular_color;
    vec3 n7_specular = (_e208 * (b_light_color0_ * n7_s0_));
    vec3 _e213 = _group_1_binding_0_fs.n7_ambient;
    vec3 n7_color = (((_e213 * n6_rgb) + n7_diffuse) + n7_specular);
    _fs2p_location0 = vec4(n7_color, 1.0);
    return;
}

