// The scene pass's linear colour, copied into the output and encoded for its format: what a
// method that draws over the scene starts from.

@group(0) @binding(3) var scene_colour: texture_2d<f32>;

@fragment
fn fs_main(in: FullScreen) -> @location(0) vec4<f32> {
    return output(textureLoad(scene_colour, vec2<i32>(in.clip.xy), 0).rgb, 1.0);
}
