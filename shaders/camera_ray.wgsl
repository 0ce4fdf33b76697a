// The primary ray of pixel (x, y) of the frame (row 0 at the top): the look-at pinhole of
// src/scene.rs (Camera::ray) through the pixel's centre, from frame.cam_pos. Shared by the G-buffer,
// the display's luminaire markers and the luminance view's luminaires.
fn camera_ray(x: u32, y: u32) -> vec3f {
    let sx = (2.0 * (f32(x) + 0.5) / f32(frame.size.x) - 1.0) * frame.cam_pos.w;
    let sy = (1.0 - 2.0 * (f32(y) + 0.5) / f32(frame.size.y)) * frame.cam_right.w;
    return normalize(frame.cam_fwd.xyz + frame.cam_right.xyz * sx + frame.cam_up.xyz * sy);
}
