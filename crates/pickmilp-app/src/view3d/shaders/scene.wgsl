// The 3D view's only shader: flat-coloured triangles and lines in world space (z up, metres).
// Colours arrive in gamma space with straight alpha; egui's pass blends premultiplied, so the
// fragment premultiplies. When the target is an sRGB format, gamma is undone first.

struct Uniforms {
    clip_from_world: mat4x4<f32>,
    // x: 1 when the target format is sRGB (the hardware encodes), else 0.
    flags: vec4<f32>,
};

@group(0) @binding(0) var<uniform> uniforms: Uniforms;

struct VertexOut {
    @builtin(position) position: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(1) color: vec4<f32>) -> VertexOut {
    var out: VertexOut;
    out.position = uniforms.clip_from_world * vec4<f32>(position, 1.0);
    out.color = color;
    return out;
}

fn linear_from_gamma(c: vec3<f32>) -> vec3<f32> {
    let cutoff = c < vec3<f32>(0.04045);
    let lower = c / vec3<f32>(12.92);
    let higher = pow((c + vec3<f32>(0.055)) / vec3<f32>(1.055), vec3<f32>(2.4));
    return select(higher, lower, cutoff);
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    var rgb = in.color.rgb;
    if (uniforms.flags.x > 0.5) {
        rgb = linear_from_gamma(rgb);
    }
    return vec4<f32>(rgb * in.color.a, in.color.a);
}
