// Hand-written equivalent of examples/materials/mirror_equirect.ron: the equirect environment
// looked up with R = reflect(-V, N); gradients taken from fract(u + 0.5) where that is smaller
// (no seam line where u wraps), v kept half a texel off the poles (repeat addressing).
// The frame block (`Light`, `Frame`, `frame`) is core's FRAME_WGSL, prepended by the
// benchmark: the interface has one source.

struct Material {
    scale: vec3<f32>,
}

@group(1) @binding(0) var<uniform> material: Material;
@group(1) @binding(1) var environment: texture_2d<f32>;
@group(1) @binding(2) var environment_sampler: sampler;

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_position: vec3<f32>,
    @location(1) world_normal: vec3<f32>,
}

@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>) -> VsOut {
    var out: VsOut;
    let world = (frame.model * vec4<f32>(position, 1.0)).xyz;
    out.clip = frame.view_proj * vec4<f32>(world, 1.0);
    out.world_position = world;
    out.world_normal = normalize((frame.normal_matrix * vec4<f32>(normal, 0.0)).xyz);
    return out;
}

const INV_TWO_PI: f32 = 0.15915494;
const INV_PI: f32 = 0.31830987;

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    let n = normalize(in.world_normal);
    let v = normalize(frame.camera_position.xyz - in.world_position);
    let r = reflect(-v, n);
    let h = 0.5 / f32(textureDimensions(environment, 0).y);
    let uv = vec2<f32>(
        0.5 + atan2(r.z, r.x) * INV_TWO_PI,
        clamp(0.5 - asin(clamp(r.y, -1.0, 1.0)) * INV_PI, h, 1.0 - h),
    );
    let u2 = fract(uv.x + 0.5);
    let dx = dpdx(uv);
    let dy = dpdy(uv);
    let dx2 = dpdx(u2);
    let dy2 = dpdy(u2);
    // u steps shrink to cos(latitude) of their angle near the poles.
    let cos_lat = sin(3.14159265 * uv.y);
    let gx = vec2<f32>(select(dx.x, dx2, abs(dx2) < abs(dx.x)) * cos_lat, dx.y);
    let gy = vec2<f32>(select(dy.x, dy2, abs(dy2) < abs(dy.x)) * cos_lat, dy.y);
    let c = textureSampleGrad(environment, environment_sampler, uv, gx, gy).rgb * material.scale;
    return vec4<f32>(c, 1.0);
}
