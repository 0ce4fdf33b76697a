// Entry point of every illuminance pipeline: per pixel, the sum over all luminaires of the selected
// method's E (lux) times the luminaire's dimming, added to the pixel's accumulator (the renderer
// clears it when the scene, camera or method changes and divides by the frame count).

@compute @workgroup_size(8, 8)
fn illum_main(@builtin(global_invocation_id) gid: vec3u) {
    // (bands of rows, so that no single submission runs long: browsers' GPU watchdogs, an interactive UI)
    let pix = surface_pixel(gid);
    if (pix < 0) {
        return;
    }
    let idx = u32(pix);
    let p = gbuf_pos[idx].xyz;
    let n = gbuf_nrm[idx].xyz;
    var rng = pcg(idx ^ pcg(frame.size.w * 9781u + frame.params.z));
    var e = 0.0;
    // (frame.lrange: all luminaires, or one at a time for the reference; src/gpu/mod.rs)
    let lr = lum_range();
    for (var li = lr.x; li < lr.y; li = li + 1u) {
        let v = method_illuminance(li, p, n, &rng);
        // shading::sanitize: a method never contributes NaN, Inf or a negative value.
        if (sane(v)) {
            e = e + v * lums[li].pos.w;
        }
    }
    accum[idx] = accum[idx] + e;
}
