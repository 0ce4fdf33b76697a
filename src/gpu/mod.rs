//! The wgpu renderer (issue 4, item 2). One code path for native and the browser: [`Renderer`] takes
//! a `wgpu::Device` and `Queue` it is given (native: [`native::headless_device`], lavapipe in tests;
//! web: a device made from a canvas) and a target format.
//!
//! Per frame, three passes:
//! 1. G-buffer (compute, `shaders/gbuffer.wgsl`): a primary ray per pixel centre against the scene's
//!    triangles → world point, reflectance, normal of the visible side. Only when the camera, the
//!    size or the geometry changed.
//! 2. Illuminance (compute, one pipeline per method: `common.wgsl` + the method's file +
//!    `illum_main.wgsl`): E in lux per pixel, summed over all luminaires (storage buffer, any
//!    number), added to an accumulator; progressive methods (`mc`, `reference`) add one estimate per
//!    frame with a new random stream, the others are computed once.
//! 3. Display (render, `display.wgsl`): ρE/π, exposure, tone map, sRGB; or false colour of E; or
//!    the signed relative difference against a `reference` accumulator.
//!
//! The intensity profiles are an R32Float 2D texture array on the files' own (C, γ) grids plus a
//! texture of their axes: the lookup is exact (see [`profile`]).
pub mod colormap;
pub mod profile;
pub mod shaders;

/// The wgpu the renderer is built on (the web module makes its device with the same version).
pub use wgpu;

use crate::luminaire::Luminaire;
use crate::scene::{Camera, Scene};
use crate::shading::Method;
use bytemuck::{Pod, Zeroable};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// Pixels per illuminance dispatch (the image goes in bands of rows of about this many pixels).
pub const BAND_PIXELS: u32 = 65536;

/// Vertices per luminaire polygon the GPU accepts (`MAX_VERTS` in common.wgsl).
pub const MAX_VERTS: usize = 32;

/// The pipeline of `specular-reference`'s frames after the first (entry point `spec_ref_more`): under
/// "KEY/more", KEY its first frame's ([`Renderer::pipeline_key`]).
const SPEC_REF_MORE: &str = "more";

/// What the display pass shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    Shaded,
    Illuminance,
    Difference,
    /// `auto`'s choice per pixel (issue 6, "model no more than a scene needs"): over a dim shaded
    /// picture, green for the luminaires a Gauss rule evaluated, red for the near field
    /// (cubature-adaptive), blue for the clipped point, each full at four luminaires; grey where every
    /// luminaire was a point light or culled. Black for a method that is not `auto` / `auto+ltc`.
    Tiers,
    /// The luminance leaving each surface towards the camera (cd/m²: ρE/π, plus the specular term of
    /// the glossy methods) in false colour, 0 to `DisplayParams::lux_scale` cd/m² — what a lighting
    /// designer reads for brightness and glare (the shaded view shows the same luminance tone-mapped).
    Luminance,
}

impl View {
    /// The name [`View::parse`] reads.
    pub fn name(&self) -> &'static str {
        match self {
            View::Shaded => "shaded",
            View::Illuminance => "illuminance",
            View::Difference => "difference",
            View::Tiers => "tiers",
            View::Luminance => "luminance",
        }
    }

    /// Whether the view draws a value on a false-colour scale (illuminance, luminance): the views that
    /// `DisplayParams::log_decades` and `DisplayParams::contours` apply to.
    pub fn has_false_colour(&self) -> bool {
        matches!(self, View::Illuminance | View::Luminance)
    }

    pub fn parse(s: &str) -> Result<View, String> {
        match s {
            "shaded" => Ok(View::Shaded),
            "illuminance" => Ok(View::Illuminance),
            "difference" => Ok(View::Difference),
            "tiers" => Ok(View::Tiers),
            "luminance" => Ok(View::Luminance),
            _ => Err(format!("unknown view '{s}' (expected shaded, illuminance, luminance, difference or tiers)")),
        }
    }
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct FrameU {
    cam_pos: [f32; 4],
    cam_right: [f32; 4],
    cam_up: [f32; 4],
    cam_fwd: [f32; 4],
    size: [u32; 4],
    params: [u32; 4],
    /// Luminaires [x, y) summed by this dispatch (types.wgsl).
    lrange: [u32; 4],
    /// The method's parameters that its pipeline does not fix (shaders::method_word).
    method: [u32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct LumU {
    pos: [f32; 4],
    nadir: [f32; 4],
    c0: [f32; 4],
    c90: [f32; 4],
    grid: [f32; 4],
    info: [u32; 4],
    extra: [f32; 4],
    centroid: [f32; 4],
    /// `auto`'s gauss4 node offsets, gauss5 rule and error model (shaders/auto.wgsl); filled only
    /// while the method is `auto` ([`Renderer::fill_auto`]), zero otherwise.
    gauss_u: [f32; 4],
    gauss_v: [f32; 4],
    /// gauss5's axes ([`crate::shading::auto::gauss5_rule`]); g5_u.w its code.
    g5_u: [f32; 4],
    g5_v: [f32; 4],
    /// `auto`'s model ([`crate::shading::auto::Model`]): word ((side·3 + bin)·4 + τ)·2 + h holds the
    /// cells' 3-bit tier codes, cells 10h … 10h + 9 (bits 3·(cell − 10h)).
    auto_t: [[u32; 4]; 12],
    verts: [[f32; 4]; MAX_VERTS],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct TriU {
    v0: [f32; 4],
    v1: [f32; 4],
    v2: [f32; 4],
    n: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct DisplayU {
    size: [u32; 4],
    a: [f32; 4],
    b: [f32; 4],
    c: [f32; 4],
}

/// Display settings of one draw.
#[derive(Debug, Clone, Copy)]
pub struct DisplayParams {
    pub view: View,
    /// Multiplies the luminance (cd/m²) before the tone map.
    pub exposure: f32,
    /// The top of the false-colour scale: lux in the illuminance view, cd/m² in the luminance view.
    pub lux_scale: f32,
    /// Relative difference shown at full colour (0.1 = ±10 %).
    pub diff_scale: f32,
    /// Denominator floor of the relative difference, lux.
    pub diff_floor_lux: f32,
    /// The illuminance and luminance views' scale: 0 linear (0 to `lux_scale`), d > 0 logarithmic
    /// over d decades (`lux_scale`/10^d to `lux_scale`; colormap::scale_position).
    pub log_decades: f32,
    /// Contour lines in the illuminance and luminance views (colormap::contour_level: tenths of the
    /// linear scale, the 1–2–5 steps of the logarithmic one).
    pub contours: bool,
}

/// The rectangle test of `shading::mc` (in f64, before the vertices are rounded to f32).
fn v4(v: glam::DVec3, w: f32) -> [f32; 4] {
    [v.x as f32, v.y as f32, v.z as f32, w]
}

/// The renderer. Holds GPU resources for one scene at one size.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    target_format: wgpu::TextureFormat,
    illum_bgl: wgpu::BindGroupLayout,
    illum_layout: wgpu::PipelineLayout,
    pipelines: HashMap<String, wgpu::ComputePipeline>,
    gbuf_bgl: wgpu::BindGroupLayout,
    gbuf_pipeline: wgpu::ComputePipeline,
    disp_bgl: wgpu::BindGroupLayout,
    disp_pipeline: wgpu::RenderPipeline,
    frame_buf: wgpu::Buffer,
    disp_buf: wgpu::Buffer,
    lum_buf: wgpu::Buffer,
    /// The first [`shaders::LUMS_UNIFORM_CAP`] records of `lum_buf` again, as a uniform buffer
    /// (binding 12; common.wgsl says why), read by the pipelines of the uniform kind.
    lum_ubo: wgpu::Buffer,
    tri_buf: wgpu::Buffer,
    profile_view: wgpu::TextureView,
    axes_view: wgpu::TextureView,
    gpos: wgpu::Buffer,
    gnrm: wgpu::Buffer,
    accum: wgpu::Buffer,
    ref_accum: wgpu::Buffer,
    /// Specular luminance per pixel (cd/m², Σ over frames), written by `cubature+ltc` (issue 7).
    spec_accum: wgpu::Buffer,
    /// `auto`'s tier counts per pixel (shaders/auto.wgsl `auto_tiers`: luminaires by a Gauss rule in
    /// bits 0–9, by the near field in 10–19, by the clipped point in 20–29), cleared with each frame's
    /// accumulator; the tiers view shows them ([`Renderer::read_auto_tiers`]).
    auto_tiers: wgpu::Buffer,
    /// The luminance view's luminaires per pixel (shaders/luminaire_luminance.wgsl: the cd/m² of the
    /// luminous polygon seen in front of the surface, −1 where none), computed by each draw in that
    /// view, on its layout (illum's 0–6 and 12, the output 9), one pipeline per [`shaders::Kind`].
    lum_seen: wgpu::Buffer,
    lum_seen_bgl: wgpu::BindGroupLayout,
    lum_seen_layout: wgpu::PipelineLayout,
    lum_seen_pipelines: std::cell::RefCell<HashMap<String, wgpu::ComputePipeline>>,
    /// The LTC table (`LtcTable::gpu_words`) and the `cubature+ltc` layout (illum's 0–6 + 7–9).
    ltc_buf: wgpu::Buffer,
    /// False until an LTC table was given ([`Renderer::with_ltc`]).
    ltc_loaded: bool,
    gloss_bgl: wgpu::BindGroupLayout,
    gloss_layout: wgpu::PipelineLayout,
    /// `auto`'s layout (illum's 0–6 + its work lists 7 and indirect sizes 8; shaders/auto.wgsl), the
    /// lists (header + 3 × `auto_cap` items of 16 bytes) and the indirect dispatch sizes.
    auto_bgl: wgpu::BindGroupLayout,
    auto_layout: wgpu::PipelineLayout,
    /// `auto+ltc`'s classify and full-tier passes: bindings 0–7 as auto's, then spec_accum 9, the LTC
    /// table 10, the triangles' materials 11 (shaders::compose_auto_ltc); its args pass uses auto's.
    auto_ltc_bgl: wgpu::BindGroupLayout,
    auto_ltc_layout: wgpu::PipelineLayout,
    auto_work: wgpu::Buffer,
    auto_args: wgpu::Buffer,
    /// Bound at 8 in the list passes, which read `auto_args` as their indirect sizes (a buffer may
    /// not be both storage and indirect in one dispatch).
    auto_args_spare: wgpu::Buffer,
    auto_cap: u32,
    width: u32,
    height: u32,
    n_lums: u32,
    /// The uploaded luminaire records and their luminaires, kept so that `auto`'s fields can be
    /// filled when that method is selected (its per-luminaire model costs a few hundred reference
    /// evaluations, measured on first use).
    lum_data: Vec<LumU>,
    lum_src: Vec<Luminaire>,
    auto_filled: bool,
    /// Whether some luminaire's profile has an axis that is not equidistant: the pipelines are then
    /// composed with the axis search (shaders::compose's `searched`; [`Renderer::pipeline_key`]).
    axes_searched: bool,
    n_tris: u32,
    camera: Camera,
    method: Method,
    frames: u32,
    ref_frames: u32,
    gbuf_dirty: bool,
    seed: u32,
    band_pixels: u32,
    /// When set, every illuminance pass writes its start and end timestamps, pass k into queries
    /// 2k and 2k + 1 ([`Renderer::set_pass_timer`], [`PassTimestamps`]).
    pass_timer: Option<wgpu::QuerySet>,
    /// Illuminance passes timed since the last `accumulate` began ([`Renderer::timed_passes`]).
    timed_passes: std::cell::Cell<u32>,
}

fn storage_entry(binding: u32, vis: wgpu::ShaderStages, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: vis,
        ty: wgpu::BindingType::Buffer { ty: wgpu::BufferBindingType::Storage { read_only }, has_dynamic_offset: false, min_binding_size: None },
        count: None,
    }
}

fn uniform_entry(binding: u32, vis: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: vis,
        ty: wgpu::BindingType::Buffer { ty: wgpu::BufferBindingType::Uniform, has_dynamic_offset: false, min_binding_size: None },
        count: None,
    }
}

/// A non-filterable float texture (profiles and their angle tables are read with `textureLoad`).
fn float_texture_entry(binding: u32, vis: wgpu::ShaderStages, view_dimension: wgpu::TextureViewDimension) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: vis,
        ty: wgpu::BindingType::Texture { sample_type: wgpu::TextureSampleType::Float { filterable: false }, view_dimension, multisampled: false },
        count: None,
    }
}

impl Renderer {
    /// Builds the fixed pipelines (G-buffer, display) for `target_format`; method pipelines are
    /// compiled on first use.
    pub fn new(device: wgpu::Device, queue: wgpu::Queue, target_format: wgpu::TextureFormat) -> Renderer {
        Self::with_ltc(device, queue, target_format, Some(crate::shading::ltc::LtcTable::builtin()))
    }

    /// Like [`Renderer::new`], with the LTC table of `cubature+ltc` given (`None`: none yet — the
    /// browser fetches `public/ltc/ggx.bin` when a glossy method is first chosen and hands it over with
    /// [`Renderer::set_ltc_table`]; until then the glossy methods answer an error).
    pub fn with_ltc(device: wgpu::Device, queue: wgpu::Queue, target_format: wgpu::TextureFormat, ltc: Option<&crate::shading::ltc::LtcTable>) -> Renderer {
        let cs = wgpu::ShaderStages::COMPUTE;
        // Bindings 0–6 and 12 are shared by every illuminance pipeline; the glossy ones (issue 7) add 7–9.
        let illum_entries = [
            uniform_entry(0, cs),
            storage_entry(1, cs, true),
            float_texture_entry(2, cs, wgpu::TextureViewDimension::D2Array),
            storage_entry(3, cs, true),
            storage_entry(4, cs, true),
            storage_entry(5, cs, false),
            float_texture_entry(6, cs, wgpu::TextureViewDimension::D2),
            uniform_entry(12, cs),
        ];
        let illum_bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some("illum"), entries: &illum_entries });
        let illum_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor { label: Some("illum"), bind_group_layouts: &[Some(&illum_bgl)], immediate_size: 0 });
        let mut gloss_entries = illum_entries.to_vec();
        gloss_entries.extend([storage_entry(7, cs, true), storage_entry(8, cs, true), storage_entry(9, cs, false)]);
        let gloss_bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some("gloss"), entries: &gloss_entries });
        let gloss_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor { label: Some("gloss"), bind_group_layouts: &[Some(&gloss_bgl)], immediate_size: 0 });
        let mut auto_entries = illum_entries.to_vec();
        auto_entries.extend([storage_entry(7, cs, false), storage_entry(8, cs, false), storage_entry(13, cs, false)]);
        let auto_bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some("auto"), entries: &auto_entries });
        let auto_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor { label: Some("auto"), bind_group_layouts: &[Some(&auto_bgl)], immediate_size: 0 });
        // (binding 8, the indirect sizes, only in its args pass, which runs on auto's layout: WebGPU
        // allows 8 storage buffers a stage)
        let mut auto_ltc_entries = illum_entries.to_vec();
        auto_ltc_entries.extend([storage_entry(7, cs, false), storage_entry(9, cs, false), storage_entry(10, cs, true), storage_entry(11, cs, true)]);
        let mut lum_seen_entries = illum_entries.to_vec();
        lum_seen_entries.push(storage_entry(9, cs, false));
        let lum_seen_bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some("luminaire luminance"), entries: &lum_seen_entries });
        let lum_seen_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor { label: Some("luminaire luminance"), bind_group_layouts: &[Some(&lum_seen_bgl)], immediate_size: 0 });
        let auto_ltc_bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some("auto+ltc"), entries: &auto_ltc_entries });
        let auto_ltc_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor { label: Some("auto+ltc"), bind_group_layouts: &[Some(&auto_ltc_bgl)], immediate_size: 0 });
        let auto_work = Self::make_auto_work(&device, 1);
        let auto_args = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("auto indirect sizes"),
            size: 48,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::INDIRECT,
            mapped_at_creation: false,
        });
        let auto_args_spare = device.create_buffer(&wgpu::BufferDescriptor { label: Some("auto indirect sizes (spare)"), size: 48, usage: wgpu::BufferUsages::STORAGE, mapped_at_creation: false });
        let gbuf_bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("gbuffer"),
            entries: &[uniform_entry(0, cs), storage_entry(1, cs, true), storage_entry(2, cs, false), storage_entry(3, cs, false)],
        });
        let gbuf_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor { label: Some("gbuffer"), bind_group_layouts: &[Some(&gbuf_bgl)], immediate_size: 0 });
        let gbuf_module = device.create_shader_module(wgpu::ShaderModuleDescriptor { label: Some("gbuffer.wgsl"), source: wgpu::ShaderSource::Wgsl(shaders::gbuffer().into()) });
        let gbuf_pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("gbuffer"),
            layout: Some(&gbuf_layout),
            module: &gbuf_module,
            entry_point: Some("gbuffer_main"),
            compilation_options: Default::default(),
            cache: None,
        });
        let fs = wgpu::ShaderStages::FRAGMENT;
        let disp_bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("display"),
            entries: &[uniform_entry(0, fs), storage_entry(1, fs, true), storage_entry(2, fs, true), storage_entry(3, fs, true), storage_entry(4, fs, true), uniform_entry(5, fs), storage_entry(6, fs, true), storage_entry(7, fs, true), storage_entry(8, fs, true)],
        });
        let disp_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor { label: Some("display"), bind_group_layouts: &[Some(&disp_bgl)], immediate_size: 0 });
        let disp_module = device.create_shader_module(wgpu::ShaderModuleDescriptor { label: Some("display.wgsl"), source: wgpu::ShaderSource::Wgsl(shaders::display().into()) });
        let disp_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("display"),
            layout: Some(&disp_layout),
            vertex: wgpu::VertexState { module: &disp_module, entry_point: Some("vs_main"), compilation_options: Default::default(), buffers: &[] },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &disp_module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState { format: target_format, blend: None, write_mask: wgpu::ColorWrites::ALL })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let mk = |label: &str, size: u64, usage: wgpu::BufferUsages| device.create_buffer(&wgpu::BufferDescriptor { label: Some(label), size, usage, mapped_at_creation: false });
        let st = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC;
        let frame_buf = mk("frame", std::mem::size_of::<FrameU>() as u64, wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST);
        let disp_buf = mk("display", std::mem::size_of::<DisplayU>() as u64, wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST);
        let lum_buf = mk("luminaires", std::mem::size_of::<LumU>() as u64, st);
        let lum_ubo = mk("luminaires (uniform)", (shaders::LUMS_UNIFORM_CAP * std::mem::size_of::<LumU>()) as u64, wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST);
        let tri_buf = mk("triangles", std::mem::size_of::<TriU>() as u64, st);
        let (_, profile_view, axes_view) = Self::make_profiles(&device, &queue, &[]);
        let (gpos, gnrm, accum, ref_accum) = Self::make_pixel_buffers(&device, 1, 1);
        let spec_accum = Self::make_word_buffer(&device, "spec_accum", 1, 1);
        let auto_tiers = Self::make_word_buffer(&device, "auto tiers", 1, 1);
        let lum_seen = Self::make_word_buffer(&device, "luminaire luminance", 1, 1);
        let ltc_words = ltc.map(|t| t.gpu_words()).unwrap_or_else(|| vec![0.0; 4]);
        let ltc_buf = mk("ltc table", (ltc_words.len() * 4) as u64, st);
        queue.write_buffer(&ltc_buf, 0, bytemuck::cast_slice(&ltc_words));
        let ltc_loaded = ltc.is_some();
        Renderer {
            device,
            queue,
            target_format,
            illum_bgl,
            illum_layout,
            pipelines: HashMap::new(),
            gbuf_bgl,
            gbuf_pipeline,
            disp_bgl,
            disp_pipeline,
            frame_buf,
            disp_buf,
            lum_buf,
            lum_ubo,
            tri_buf,
            profile_view,
            axes_view,
            gpos,
            gnrm,
            accum,
            ref_accum,
            spec_accum,
            auto_tiers,
            lum_seen,
            lum_seen_bgl,
            lum_seen_layout,
            lum_seen_pipelines: std::cell::RefCell::new(HashMap::new()),
            ltc_buf,
            ltc_loaded,
            gloss_bgl,
            gloss_layout,
            auto_bgl,
            auto_layout,
            auto_ltc_bgl,
            auto_ltc_layout,
            auto_work,
            auto_args,
            auto_args_spare,
            auto_cap: 1,
            width: 1,
            height: 1,
            n_lums: 0,
            lum_data: Vec::new(),
            lum_src: Vec::new(),
            auto_filled: false,
            axes_searched: false,
            n_tris: 0,
            camera: Camera { position: glam::DVec3::new(0.0, 0.0, 1.0), target: glam::DVec3::new(1.0, 0.0, 1.0), up: glam::DVec3::Z, fov_y_deg: 60.0 },
            method: Method::Cubature,
            frames: 0,
            ref_frames: 0,
            gbuf_dirty: true,
            seed: 0x9e37_79b9,
            band_pixels: BAND_PIXELS,
            pass_timer: None,
            timed_passes: std::cell::Cell::new(0),
        }
    }

    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }
    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }
    pub fn target_format(&self) -> wgpu::TextureFormat {
        self.target_format
    }
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }
    pub fn method(&self) -> Method {
        self.method
    }
    /// Frames accumulated for the current method / for the reference.
    pub fn frames(&self) -> (u32, u32) {
        (self.frames, self.ref_frames)
    }

    /// A buffer of one 4-byte word per pixel of a w × h frame (`spec_accum`, `auto_tiers`, `lum_seen`).
    fn make_word_buffer(device: &wgpu::Device, label: &str, w: u32, h: u32) -> wgpu::Buffer {
        let st = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC;
        device.create_buffer(&wgpu::BufferDescriptor { label: Some(label), size: (w as u64) * (h as u64) * 4, usage: st, mapped_at_creation: false })
    }

    /// `auto`'s work lists for `cap` pixels per dispatch (shaders/auto.wgsl `AutoWork`).
    fn make_auto_work(device: &wgpu::Device, cap: u32) -> wgpu::Buffer {
        let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST;
        device.create_buffer(&wgpu::BufferDescriptor { label: Some("auto work lists"), size: 16 + 48 * cap as u64, usage, mapped_at_creation: false })
    }

    fn make_pixel_buffers(device: &wgpu::Device, w: u32, h: u32) -> (wgpu::Buffer, wgpu::Buffer, wgpu::Buffer, wgpu::Buffer) {
        let n = (w as u64) * (h as u64);
        let st = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC;
        let mk = |label: &str, size: u64| device.create_buffer(&wgpu::BufferDescriptor { label: Some(label), size, usage: st, mapped_at_creation: false });
        (mk("gbuf_pos", n * 16), mk("gbuf_nrm", n * 16), mk("accum", n * 4), mk("ref_accum", n * 4))
    }

    /// One layer per distinct photometry (by `Arc` identity); returns each luminaire's layer grid and
    /// the views of the values (2D array) and axes textures (see [`profile`]).
    fn make_profiles(device: &wgpu::Device, queue: &wgpu::Queue, lums: &[Luminaire]) -> (Vec<(u32, profile::LayerGrid)>, wgpu::TextureView, wgpu::TextureView) {
        let mut layers: Vec<profile::ProfileLayer> = Vec::new();
        let mut seen: Vec<*const crate::photometry::Photometry> = Vec::new();
        let mut per_lum = Vec::with_capacity(lums.len());
        for l in lums {
            let ptr = Arc::as_ptr(&l.photometry);
            let idx = match seen.iter().position(|p| *p == ptr) {
                Some(i) => i,
                None => {
                    seen.push(ptr);
                    layers.push(profile::ProfileLayer::from_photometry(&l.photometry));
                    layers.len() - 1
                }
            };
            per_lum.push((idx as u32, layers[idx].grid));
        }
        let w = layers.iter().map(|l| l.grid.nc + 1).max().unwrap_or(1);
        let h = layers.iter().map(|l| l.grid.ng).max().unwrap_or(1);
        let n = layers.len().max(1) as u32;
        let mut data = vec![0f32; (w * h * n) as usize];
        let aw = w.max(h);
        let mut axes = vec![0f32; (aw * 2 * n) as usize];
        for (k, l) in layers.iter().enumerate() {
            let lw = (l.grid.nc + 1) as usize;
            for j in 0..l.grid.ng as usize {
                let dst = k * (w * h) as usize + j * w as usize;
                data[dst..dst + lw].copy_from_slice(&l.values[j * lw..(j + 1) * lw]);
            }
            let r0 = (2 * k) * aw as usize;
            axes[r0..r0 + l.c_axis.len()].copy_from_slice(&l.c_axis);
            let r1 = (2 * k + 1) * aw as usize;
            axes[r1..r1 + l.g_axis.len()].copy_from_slice(&l.g_axis);
        }
        let mk = |label: &str, w: u32, h: u32, layers: u32, bytes: &[f32]| {
            let tex = device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d { width: w, height: h, depth_or_array_layers: layers },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::R32Float,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            });
            queue.write_texture(
                wgpu::TexelCopyTextureInfo { texture: &tex, mip_level: 0, origin: wgpu::Origin3d::ZERO, aspect: wgpu::TextureAspect::All },
                bytemuck::cast_slice(bytes),
                wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(w * 4), rows_per_image: Some(h) },
                wgpu::Extent3d { width: w, height: h, depth_or_array_layers: layers },
            );
            tex
        };
        let values = mk("profiles", w, h, n, &data);
        let axes_tex = mk("profile axes", aw, 2 * n, 1, &axes);
        let view = values.create_view(&wgpu::TextureViewDescriptor { dimension: Some(wgpu::TextureViewDimension::D2Array), ..Default::default() });
        let axes_view = axes_tex.create_view(&wgpu::TextureViewDescriptor { dimension: Some(wgpu::TextureViewDimension::D2), ..Default::default() });
        (per_lum, view, axes_view)
    }

    /// Uploads a whole scene: geometry, luminaires, camera, method. Clears the accumulation. An error
    /// (the luminaires refused: `set_luminaires`) changes nothing.
    pub fn set_scene(&mut self, scene: &Scene) -> Result<(), String> {
        // the luminaires first: they are what can be refused, and a refusal changes nothing
        let lums: Vec<(Luminaire, f64)> = scene.luminaires.iter().map(|l| (l.luminaire.clone(), l.dimming)).collect();
        self.set_luminaires(&lums)?;
        self.set_geometry(scene);
        self.set_camera(scene.camera);
        self.set_method(scene.method);
        Ok(())
    }

    /// Uploads the room's and the boxes' triangles.
    pub fn set_geometry(&mut self, scene: &Scene) {
        // v1.w, v2.w: the triangle's roughness and specular F₀ (issue 7, read by cubature_ltc.wgsl).
        let mats = scene.triangle_materials();
        let tris: Vec<TriU> = scene
            .triangles()
            .iter()
            .zip(&mats)
            .map(|(t, m)| TriU { v0: v4(t.v[0], t.reflectance as f32), v1: v4(t.v[1], m.roughness as f32), v2: v4(t.v[2], m.specular as f32), n: v4(t.normal, 0.0) })
            .collect();
        self.n_tris = tris.len() as u32;
        let bytes: &[u8] = if tris.is_empty() { &[0u8; std::mem::size_of::<TriU>()] } else { bytemuck::cast_slice(&tris) };
        self.tri_buf = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("triangles"),
            size: bytes.len() as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        self.queue.write_buffer(&self.tri_buf, 0, bytes);
        self.gbuf_dirty = true;
        self.reset();
    }

    /// Uploads the luminaires with their dimming factors (any number; ≥ 64 per frame is routine).
    pub fn set_luminaires(&mut self, lums: &[(Luminaire, f64)]) -> Result<(), String> {
        for (i, (l, d)) in lums.iter().enumerate() {
            if l.polygon.len() > MAX_VERTS {
                return Err(format!("luminaires[{i}]: polygon has {} vertices, the GPU takes at most {MAX_VERTS}", l.polygon.len()));
            }
            if !(d.is_finite() && *d >= 0.0) {
                return Err(format!("luminaires[{i}].dimming: expected a finite number ≥ 0"));
            }
        }
        let only: Vec<Luminaire> = lums.iter().map(|(l, _)| l.clone()).collect();
        let mut distinct: Vec<*const crate::photometry::Photometry> = only.iter().map(|l| Arc::as_ptr(&l.photometry)).collect();
        distinct.sort();
        distinct.dedup();
        let lim = self.device.limits();
        // every record is bound at once (storage buffer): a scene of more luminaires than the binding
        // holds is one error, not a validation failure of the device
        let rec = std::mem::size_of::<LumU>() as u64;
        let max_records = lim.max_storage_buffer_binding_size.min(lim.max_buffer_size) / rec;
        if lums.len() as u64 > max_records {
            return Err(format!("{} luminaires; this device holds at most {max_records} ({rec} bytes each)", lums.len()));
        }
        if distinct.len() as u32 > lim.max_texture_array_layers {
            return Err(format!("{} distinct photometries; this device holds at most {} profile layers", distinct.len(), lim.max_texture_array_layers));
        }
        for l in &only {
            let p = &l.photometry;
            // (8192: the axis search in shaders/common.wgsl halves the bracket 13 times)
            let side = lim.max_texture_dimension_2d.min(8192);
            if (p.c_angles.len() + 1) as u32 > side || p.gamma_angles.len() as u32 > side {
                return Err(format!("{}: a {} x {} intensity table exceeds the {side} angles per axis this device and renderer take", p.luminaire, p.c_angles.len(), p.gamma_angles.len()));
            }
        }
        let (grids, view, axes_view) = Self::make_profiles(&self.device, &self.queue, &only);
        // (the γ bracket is taken only for ng > 1)
        self.axes_searched = grids.iter().any(|(_, g)| !(g.c_step > 0.0) || (g.ng > 1 && !(g.g_step > 0.0)));
        let mut data = Vec::with_capacity(lums.len());
        for ((l, d), (layer, g)) in lums.iter().zip(&grids) {
            let mut verts = [[0f32; 4]; MAX_VERTS];
            for (k, v) in l.polygon.iter().enumerate() {
                verts[k] = v4(*v, 1.0);
            }
            data.push(LumU {
                // w: the dimming × the pose's lamp-tilt factor (Luminaire::tilt_factor): every method's
                // value and auto's bound are linear in the intensities, so the factor goes with the dimming
                pos: v4(l.position, (*d * l.tilt_factor) as f32),
                nadir: v4(l.nadir, l.area_m2 as f32),
                // w: the largest intensity towards the lower / upper hemisphere (auto's bound)
                c0: v4(l.c0, l.max_cd_down_up.0 as f32),
                c90: v4(l.c90, l.max_cd_down_up.1 as f32),
                grid: [g.c_start, g.c_step, g.g_start, g.g_step],
                info: [*layer, g.nc, g.ng, l.polygon.len() as u32],
                extra: [g.g_end, l.photometry.max_cd() as f32, l.diameter() as f32, crate::shading::geometry::is_rectangle(&l.polygon) as u32 as f32],
                centroid: v4(l.centroid(), crate::shading::plane_eps(l) as f32),
                gauss_u: [0.0; 4],
                gauss_v: [0.0; 4],
                g5_u: [0.0; 4],
                g5_v: [0.0; 4],
                auto_t: [[0; 4]; 12],
                verts,
            });
        }
        self.n_lums = data.len() as u32;
        let bytes: Vec<u8> = if data.is_empty() { vec![0u8; std::mem::size_of::<LumU>()] } else { bytemuck::cast_slice(&data).to_vec() };
        self.lum_buf = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("luminaires"),
            size: bytes.len() as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        self.queue.write_buffer(&self.lum_buf, 0, &bytes);
        self.lum_data = data;
        self.write_lum_ubo();
        self.lum_src = only;
        self.auto_filled = false;
        if self.method.auto_tolerance().is_some() {
            self.fill_auto();
        }
        self.profile_view = view;
        self.axes_view = axes_view;
        self.reset();
        Ok(())
    }

    pub fn set_camera(&mut self, camera: Camera) {
        self.camera = camera;
        self.gbuf_dirty = true;
        self.reset();
    }

    /// A timestamp query set of [`PASS_TIMER_PAIRS`] pairs (device with `TIMESTAMP_QUERY`;
    /// [`PassTimestamps::set`]): each illuminance pass k of a frame writes its start into query 2k
    /// and its end into 2k + 1; passes past the last pair share it (its start the first one's, its
    /// end the last one's). `None` stops it.
    pub fn set_pass_timer(&mut self, q: Option<wgpu::QuerySet>) {
        self.pass_timer = q;
    }

    /// How many illuminance passes the last `accumulate` (or `accumulate_reference`) timed: what
    /// [`PassTimestamps::submit_readback`] and [`PassTimestamps::mapped_ms`] take. 0 without a pass
    /// timer or when that call had nothing to compute.
    pub fn timed_passes(&self) -> u32 {
        self.timed_passes.get()
    }

    /// The timestamp writes of the next illuminance pass (see [`Renderer::set_pass_timer`]).
    fn pass_timestamps(&self) -> Option<wgpu::ComputePassTimestampWrites<'_>> {
        let q = self.pass_timer.as_ref()?;
        let k = self.timed_passes.get();
        self.timed_passes.set(k.saturating_add(1));
        let i = k.min(PASS_TIMER_PAIRS - 1);
        Some(wgpu::ComputePassTimestampWrites {
            query_set: q,
            beginning_of_pass_write_index: (k < PASS_TIMER_PAIRS).then_some(2 * i),
            end_of_pass_write_index: Some(2 * i + 1),
        })
    }

    pub fn camera(&self) -> Camera {
        self.camera
    }

    pub fn set_method(&mut self, m: Method) {
        if m != self.method {
            self.method = m;
            self.frames = 0;
        }
        if m.auto_tolerance().is_some() && !self.auto_filled {
            self.fill_auto();
        }
    }

    /// Writes `auto`'s per-luminaire fields (gauss4 axes, gauss5 rule, error model; shading::auto) into the
    /// luminaire buffer.
    fn fill_auto(&mut self) {
        for (u, l) in self.lum_data.iter_mut().zip(&self.lum_src) {
            let rules = crate::shading::auto::rules(l);
            let (a, b) = rules.gauss4;
            u.gauss_u = v4(a, crate::shading::auto::circumradius(l) as f32);
            u.gauss_v = v4(b, 0.0);
            let (g5u, g5v, code) = rules.gauss5;
            u.g5_u = v4(g5u, code as f32);
            u.g5_v = v4(g5v, 0.0);
            let m = crate::shading::auto::model(l);
            for side in 0..2 {
                for bin in 0..3 {
                    for tau in 0..4 {
                        // the 51 bits of the cells as two words, 10 cells each (types.wgsl)
                        let bits = m.tiers[side][bin][tau];
                        let w = ((side * 3 + bin) * 4 + tau) * 2;
                        u.auto_t[w / 4][w % 4] = (bits & ((1 << 30) - 1)) as u32;
                        u.auto_t[(w + 1) / 4][(w + 1) % 4] = (bits >> 30) as u32;
                    }
                }
            }
        }
        if !self.lum_data.is_empty() {
            self.queue.write_buffer(&self.lum_buf, 0, bytemuck::cast_slice(&self.lum_data));
            self.write_lum_ubo();
        }
        self.auto_filled = true;
    }

    /// Resizes the pixel buffers (W × H pixels); clears everything.
    /// An error (and nothing changed) when the per-pixel buffers would exceed the device's limits.
    pub fn resize(&mut self, width: u32, height: u32) -> Result<(), String> {
        let (w, h) = (width.max(1), height.max(1));
        if (w, h) == (self.width, self.height) {
            return Ok(());
        }
        let lim = self.device.limits();
        let need = w as u64 * h as u64 * 16;
        let max = (lim.max_storage_buffer_binding_size as u64).min(lim.max_buffer_size);
        if need > max {
            return Err(format!("{w}x{h} pixels need {need} bytes of G-buffer per binding; this device allows {max}"));
        }
        if w > lim.max_texture_dimension_2d || h > lim.max_texture_dimension_2d {
            return Err(format!("{w}x{h} exceeds this device's largest texture side {}", lim.max_texture_dimension_2d));
        }
        let (a, b, c, d) = Self::make_pixel_buffers(&self.device, w, h);
        (self.gpos, self.gnrm, self.accum, self.ref_accum) = (a, b, c, d);
        self.spec_accum = Self::make_word_buffer(&self.device, "spec_accum", w, h);
        self.auto_tiers = Self::make_word_buffer(&self.device, "auto tiers", w, h);
        self.lum_seen = Self::make_word_buffer(&self.device, "luminaire luminance", w, h);
        (self.width, self.height) = (w, h);
        self.gbuf_dirty = true;
        self.reset();
        Ok(())
    }

    /// Pixels per illuminance dispatch (default [`BAND_PIXELS`]; rounded to bands of 8 rows).
    pub fn set_band_pixels(&mut self, n: u32) {
        self.band_pixels = n.max(1);
    }

    /// Forgets the accumulated frames (method and reference).
    pub fn reset(&mut self) {
        self.frames = 0;
        self.ref_frames = 0;
    }

    /// Replaces the LTC table of the glossy methods (see [`Renderer::with_ltc`]).
    pub fn set_ltc_table(&mut self, t: &crate::shading::ltc::LtcTable) {
        let w = t.gpu_words();
        let st = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC;
        self.ltc_buf = self.device.create_buffer(&wgpu::BufferDescriptor { label: Some("ltc table"), size: (w.len() * 4) as u64, usage: st, mapped_at_creation: false });
        self.queue.write_buffer(&self.ltc_buf, 0, bytemuck::cast_slice(&w));
        self.ltc_loaded = true;
        self.frames = 0;
    }

    /// True when the glossy methods have their LTC table.
    pub fn has_ltc_table(&self) -> bool {
        self.ltc_loaded
    }

    /// Compiles the pipeline of method `m` now (it is otherwise compiled on its first frame).
    pub fn prepare(&mut self, m: Method) -> Result<(), String> {
        self.pipeline(m).map(|_| ())
    }

    /// The key of method `m`'s pipelines in `pipelines` for the current luminaires: its label, with
    /// "/equidistant" where no profile needs the axis search and "/luminaires-in-storage" where the
    /// scene has more than [`shaders::LUMS_UNIFORM_CAP`] luminaires (every kind stays compiled once
    /// made).
    fn pipeline_key(&self, m: Method) -> String {
        let k = self.kind();
        format!("{}{}{}", shaders::pipeline_method(m).label(), if k.searched { "" } else { "/equidistant" }, if k.lums_uniform { "" } else { "/luminaires-in-storage" })
    }

    /// The kind of pipeline the current luminaires need (shaders::Kind).
    fn kind(&self) -> shaders::Kind {
        shaders::Kind { searched: self.axes_searched, lums_uniform: self.n_lums as usize <= shaders::LUMS_UNIFORM_CAP }
    }

    fn pipeline(&mut self, m: Method) -> Result<&wgpu::ComputePipeline, String> {
        let key = self.pipeline_key(m);
        let kind = self.kind();
        if m.is_specular() && !self.ltc_loaded {
            return Err(format!("{key}: the LTC table is not loaded (public/ltc/ggx.bin)"));
        }
        if let Method::AutoLtc { tol_permille } = m {
            // its E: auto's own pipelines; its specular passes under key (classify) and "key/entry"
            self.pipeline(Method::Auto { tol_permille })?;
            if !self.pipelines.contains_key(&key) {
                let src = shaders::compose_auto_ltc(kind);
                let module = self.device.create_shader_module(wgpu::ShaderModuleDescriptor { label: Some(&key), source: wgpu::ShaderSource::Wgsl(src.into()) });
                for entry in ["auto_dispatch_args", "auto_ltc_full", "auto_ltc_classify"] {
                    let label = format!("{key}/{entry}");
                    let p = self.compute_pipeline(&label, if entry == "auto_dispatch_args" { &self.auto_layout } else { &self.auto_ltc_layout }, &module, entry);
                    self.pipelines.insert(if entry == "auto_ltc_classify" { key.clone() } else { label }, p);
                }
            }
        }
        if !self.pipelines.contains_key(&key) && m.is_specular() {
            let src = if m == Method::CubatureLtc { shaders::compose_gloss(kind) } else { shaders::compose_spec_reference(kind) };
            let module = self.device.create_shader_module(wgpu::ShaderModuleDescriptor { label: Some(&key), source: wgpu::ShaderSource::Wgsl(src.into()) });
            if m == Method::CubatureLtc {
                let p = self.compute_pipeline(&key, &self.gloss_layout, &module, "gloss_main");
                self.pipelines.insert(key.clone(), p);
            } else {
                // its first frame under key, the later ones (E re-added, not recomputed;
                // specular_reference.wgsl) under "key/more"
                let more_key = format!("{key}/{SPEC_REF_MORE}");
                let first = self.compute_pipeline(&key, &self.gloss_layout, &module, "spec_ref_main");
                let more = self.compute_pipeline(&more_key, &self.gloss_layout, &module, "spec_ref_more");
                self.pipelines.insert(key.clone(), first);
                self.pipelines.insert(more_key, more);
            }
        }
        if !self.pipelines.contains_key(&key) && matches!(m, Method::Auto { .. }) {
            let src = shaders::compose(m, kind)?;
            let module = self.device.create_shader_module(wgpu::ShaderModuleDescriptor { label: Some(&key), source: wgpu::ShaderSource::Wgsl(src.into()) });
            // key → auto_classify; the other entry points under "key/entry"
            for entry in ["auto_dispatch_args", "auto_gauss", "auto_clipped", "auto_near", "auto_classify"] {
                let label = format!("{key}/{entry}");
                let p = self.compute_pipeline(&label, &self.auto_layout, &module, entry);
                self.pipelines.insert(if entry == "auto_classify" { key.clone() } else { label }, p);
            }
        }
        if !self.pipelines.contains_key(&key) {
            let src = shaders::compose(m, kind)?;
            let module = self.device.create_shader_module(wgpu::ShaderModuleDescriptor { label: Some(&key), source: wgpu::ShaderSource::Wgsl(src.into()) });
            let p = self.compute_pipeline(&key, &self.illum_layout, &module, "illum_main");
            self.pipelines.insert(key.clone(), p);
        }
        Ok(&self.pipelines[&key])
    }

    /// The compute pipeline of `entry` in `module` on `layout`, labelled `label`.
    fn compute_pipeline(&self, label: &str, layout: &wgpu::PipelineLayout, module: &wgpu::ShaderModule, entry: &str) -> wgpu::ComputePipeline {
        self.device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(label),
            layout: Some(layout),
            module,
            entry_point: Some(entry),
            compilation_options: Default::default(),
            cache: None,
        })
    }

    fn frame_uniform(&self, frame_index: u32, samples: u32) -> FrameU {
        let (right, up, fwd) = self.camera.basis();
        let t = (0.5 * self.camera.fov_y_deg.to_radians()).tan();
        let aspect = self.width as f64 / self.height as f64;
        FrameU {
            cam_pos: v4(self.camera.position, (t * aspect) as f32),
            cam_right: v4(right, t as f32),
            cam_up: v4(up, 0.0),
            cam_fwd: v4(fwd, 0.0),
            size: [self.width, self.height, self.n_lums, frame_index],
            params: [self.n_tris, samples, self.seed, 0],
            lrange: [0, self.n_lums, 0, 0],
            // (set by the illuminance dispatches for the method they run: shaders::method_word)
            method: [0; 4],
        }
    }

    fn run_gbuffer_if_dirty(&mut self) {
        if !self.gbuf_dirty {
            return;
        }
        let fu = self.frame_uniform(0, 0);
        self.queue.write_buffer(&self.frame_buf, 0, bytemuck::bytes_of(&fu));
        let bg = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("gbuffer"),
            layout: &self.gbuf_bgl,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.frame_buf.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: self.tri_buf.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: self.gpos.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: self.gnrm.as_entire_binding() },
            ],
        });
        let mut enc = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("gbuffer") });
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("gbuffer"), timestamp_writes: None });
            pass.set_pipeline(&self.gbuf_pipeline);
            pass.set_bind_group(0, &bg, &[]);
            pass.dispatch_workgroups(self.width.div_ceil(8), self.height.div_ceil(8), 1);
        }
        self.queue.submit([enc.finish()]);
        self.gbuf_dirty = false;
    }

    /// Computes the current method's illuminance: once for deterministic methods (further calls do
    /// nothing until something changes), `frames` more frames for progressive ones.
    pub fn accumulate(&mut self, frames: u32) -> Result<(), String> {
        self.timed_passes.set(0);
        let m = self.method;
        let done = self.frames;
        let n = self.accumulate_into(m, false, done, frames)?;
        self.frames = n;
        Ok(())
    }

    /// Accumulates `frames` more frames of `reference` for the difference view.
    pub fn accumulate_reference(&mut self, frames: u32) -> Result<(), String> {
        self.timed_passes.set(0);
        let done = self.ref_frames;
        let n = self.accumulate_into(Method::Reference, true, done, frames)?;
        self.ref_frames = n;
        Ok(())
    }

    fn accumulate_into(&mut self, m: Method, reference: bool, done: u32, frames: u32) -> Result<u32, String> {
        if let Method::AutoLtc { tol_permille } = m {
            return self.accumulate_auto_ltc(m, Method::Auto { tol_permille }, done);
        }
        self.accumulate_timed(m, reference, done, frames)
    }

    /// Rows per band: bands of about BAND_PIXELS pixels (whole 8-row workgroups), one submission each
    /// (illum_main.wgsl).
    fn band_rows(&self) -> u32 {
        // (never more rows than the frame has: `auto`'s work lists are sized by the band)
        (self.band_pixels / self.width.max(1)).max(8).div_ceil(8).min(self.height.max(1).div_ceil(8)) * 8
    }

    /// The luminaires in groups of ≤ 32, one bit each in the work lists' masks (`auto`, `auto+ltc`).
    fn luminaire_groups(&self) -> Vec<(u32, u32)> {
        (0..self.n_lums.div_ceil(32).max(1)).map(|g| (32 * g, (32 * g + 32).min(self.n_lums))).collect()
    }

    /// The work lists hold a band's every pixel (`auto`, `auto+ltc`).
    fn ensure_auto_work(&mut self, band: u32) {
        let cap = band * self.width;
        if self.auto_cap < cap {
            self.auto_work = Self::make_auto_work(&self.device, cap);
            self.auto_cap = cap;
        }
    }

    /// Bindings 0–6 and 12 of every illuminance pipeline, the accumulator `target` at 5 (common.wgsl).
    fn illum_entries<'a>(&'a self, target: &'a wgpu::Buffer) -> Vec<wgpu::BindGroupEntry<'a>> {
        vec![
            wgpu::BindGroupEntry { binding: 0, resource: self.frame_buf.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: self.lum_buf.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::TextureView(&self.profile_view) },
            wgpu::BindGroupEntry { binding: 3, resource: self.gpos.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 4, resource: self.gnrm.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 5, resource: target.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 6, resource: wgpu::BindingResource::TextureView(&self.axes_view) },
            wgpu::BindGroupEntry { binding: 12, resource: self.lum_ubo.as_entire_binding() },
        ]
    }

    /// Copies the first [`shaders::LUMS_UNIFORM_CAP`] luminaire records into the uniform buffer.
    fn write_lum_ubo(&self) {
        let n = self.lum_data.len().min(shaders::LUMS_UNIFORM_CAP);
        if n > 0 {
            self.queue.write_buffer(&self.lum_ubo, 0, bytemuck::cast_slice(&self.lum_data[..n]));
        }
    }

    /// `auto+ltc` (deterministic): `auto`'s passes into the accumulator, then per band and group of ≤ 32
    /// luminaires its specular passes (shaders/auto_ltc.wgsl, its execution note) into `spec_accum`:
    /// clear the list, classify, indirect size, the full tier over the list.
    fn accumulate_auto_ltc(&mut self, m: Method, diffuse: Method, done: u32) -> Result<u32, String> {
        if done > 0 {
            return Ok(done);
        }
        self.pipeline(m)?;
        self.accumulate_timed(diffuse, false, 0, 1)?;
        let band = self.band_rows();
        self.ensure_auto_work(band);
        let mut common = self.illum_entries(&self.accum);
        common.push(wgpu::BindGroupEntry { binding: 7, resource: self.auto_work.as_entire_binding() });
        let mut e = common.clone();
        e.extend([
            wgpu::BindGroupEntry { binding: 9, resource: self.spec_accum.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 10, resource: self.ltc_buf.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 11, resource: self.tri_buf.as_entire_binding() },
        ]);
        let bg = self.device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some("auto+ltc"), layout: &self.auto_ltc_bgl, entries: &e });
        let mut e = common;
        e.push(wgpu::BindGroupEntry { binding: 8, resource: self.auto_args.as_entire_binding() });
        e.push(wgpu::BindGroupEntry { binding: 13, resource: self.auto_tiers.as_entire_binding() });
        let bg_args = self.device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some("auto+ltc indirect size"), layout: &self.auto_bgl, entries: &e });
        let key = self.pipeline_key(m);
        let chunks = self.luminaire_groups();
        let mut y0 = 0;
        while y0 < self.height {
            let rows = band.min(self.height - y0);
            for &(l0, l1) in &chunks {
                let mut fu = self.frame_uniform(0, 1);
                fu.params[3] = y0;
                fu.lrange = [l0, l1, 0, 0];
                fu.method = shaders::method_word(m);
                self.queue.write_buffer(&self.frame_buf, 0, bytemuck::bytes_of(&fu));
                let mut enc = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("auto+ltc specular") });
                enc.clear_buffer(&self.auto_work, 0, Some(16));
                {
                    let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("auto+ltc classify"), timestamp_writes: self.pass_timestamps() });
                    pass.set_pipeline(&self.pipelines[&key]);
                    pass.set_bind_group(0, &bg, &[]);
                    pass.dispatch_workgroups(self.width.div_ceil(8), rows.div_ceil(8), 1);
                }
                {
                    let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("auto+ltc indirect size"), timestamp_writes: self.pass_timestamps() });
                    pass.set_pipeline(&self.pipelines[&format!("{key}/auto_dispatch_args")]);
                    pass.set_bind_group(0, &bg_args, &[]);
                    pass.dispatch_workgroups(1, 1, 1);
                }
                {
                    let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("auto+ltc full tier"), timestamp_writes: self.pass_timestamps() });
                    pass.set_pipeline(&self.pipelines[&format!("{key}/auto_ltc_full")]);
                    pass.set_bind_group(0, &bg, &[]);
                    pass.dispatch_workgroups_indirect(&self.auto_args, 0);
                }
                self.queue.submit([enc.finish()]);
            }
            y0 += rows;
        }
        Ok(1)
    }

    /// [`Renderer::accumulate_into`] for every method but `auto+ltc`.
    fn accumulate_timed(&mut self, m: Method, reference: bool, done: u32, frames: u32) -> Result<u32, String> {
        let progressive = shaders::is_progressive(m);
        if !progressive && done > 0 {
            return Ok(done);
        }
        let count = if progressive { frames.max(1) } else { 1 };
        self.pipeline(m)?;
        self.run_gbuffer_if_dirty();
        let target = if reference { &self.ref_accum } else { &self.accum };
        if done == 0 {
            let mut enc = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("clear") });
            enc.clear_buffer(target, 0, None);
            if !reference {
                enc.clear_buffer(&self.spec_accum, 0, None);
                enc.clear_buffer(&self.auto_tiers, 0, None);
            }
            self.queue.submit([enc.finish()]);
        }
        let samples = match m {
            Method::Mc { samples } => samples.max(1),
            _ => 1,
        };
        let gloss = m.is_specular();
        let band = self.band_rows();
        if matches!(m, Method::Auto { .. }) {
            self.ensure_auto_work(band);
        }
        let target = if reference { &self.ref_accum } else { &self.accum };
        let mut entries = self.illum_entries(target);
        if matches!(m, Method::Auto { .. }) {
            entries.push(wgpu::BindGroupEntry { binding: 7, resource: self.auto_work.as_entire_binding() });
            entries.push(wgpu::BindGroupEntry { binding: 8, resource: self.auto_args.as_entire_binding() });
            entries.push(wgpu::BindGroupEntry { binding: 13, resource: self.auto_tiers.as_entire_binding() });
        }
        if gloss {
            entries.push(wgpu::BindGroupEntry { binding: 7, resource: self.ltc_buf.as_entire_binding() });
            entries.push(wgpu::BindGroupEntry { binding: 8, resource: self.tri_buf.as_entire_binding() });
            entries.push(wgpu::BindGroupEntry { binding: 9, resource: self.spec_accum.as_entire_binding() });
        }
        let bg = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("illum"),
            layout: if gloss { &self.gloss_bgl } else if matches!(m, Method::Auto { .. }) { &self.auto_bgl } else { &self.illum_bgl },
            entries: &entries,
        });
        let key = self.pipeline_key(m);
        let pipeline = &self.pipelines[&key];
        let more_key = format!("{key}/{SPEC_REF_MORE}");
        let bg_lists = (matches!(m, Method::Auto { .. })).then(|| {
            let mut e2 = entries.clone();
            for e in e2.iter_mut().filter(|e| e.binding == 8) {
                *e = wgpu::BindGroupEntry { binding: 8, resource: self.auto_args_spare.as_entire_binding() };
            }
            self.device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some("auto lists"), layout: &self.auto_bgl, entries: &e2 })
        });
        // The reference pipelines sum one luminaire per dispatch: lavapipe (gallivm) caps every
        // loop at 65535 iterations per shader invocation, and the reference's quadrature loops,
        // counted over many luminaires, passed it (later luminaires then read 0;
        // examples/gpu_reference_order.rs).
        let chunks: Vec<(u32, u32)> = if matches!(m, Method::Reference | Method::SpecularReference) && self.n_lums > 1 {
            (0..self.n_lums).map(|i| (i, i + 1)).collect()
        } else if matches!(m, Method::Auto { .. }) {
            self.luminaire_groups()
        } else {
            vec![(0, self.n_lums)]
        };
        for f in 0..count {
            let mut y0 = 0;
            while y0 < self.height {
                let rows = band.min(self.height - y0);
                for &(l0, l1) in &chunks {
                    let mut fu = self.frame_uniform(done + f, samples);
                    fu.params[3] = y0;
                    fu.lrange = [l0, l1, 0, 0];
                    fu.method = shaders::method_word(m);
                    self.queue.write_buffer(&self.frame_buf, 0, bytemuck::bytes_of(&fu));
                    let mut enc = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("illum") });
                    if matches!(m, Method::Auto { .. }) {
                        self.encode_auto(&key, &mut enc, &bg, bg_lists.as_ref().unwrap_or(&bg), rows);
                        self.queue.submit([enc.finish()]);
                        continue;
                    }
                    {
                        let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("illum"), timestamp_writes: self.pass_timestamps() });
                        pass.set_pipeline(if m == Method::SpecularReference && done + f > 0 { &self.pipelines[&more_key] } else { pipeline });
                        pass.set_bind_group(0, &bg, &[]);
                        pass.dispatch_workgroups(self.width.div_ceil(8), rows.div_ceil(8), 1);
                    }
                    self.queue.submit([enc.finish()]);
                }
                y0 += rows;
            }
        }
        Ok(done + count)
    }

    /// `auto`'s passes of one band and luminaire group (shaders/auto.wgsl, its execution note): clear
    /// the lists, classify every pixel (the point tier accumulated), turn the lists' lengths into
    /// indirect sizes, then the Gauss rules (gauss4, gauss5), the clipped point and the near field over
    /// their lists only. `bg_lists` binds a spare buffer in place of the indirect sizes.
    fn encode_auto(&self, key: &str, enc: &mut wgpu::CommandEncoder, bg: &wgpu::BindGroup, bg_lists: &wgpu::BindGroup, rows: u32) {
        let pipe = |entry: &str| &self.pipelines[&format!("{key}/{entry}")];
        enc.clear_buffer(&self.auto_work, 0, Some(16));
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("auto classify"), timestamp_writes: self.pass_timestamps() });
            pass.set_pipeline(&self.pipelines[key]);
            pass.set_bind_group(0, bg, &[]);
            pass.dispatch_workgroups(self.width.div_ceil(8), rows.div_ceil(8), 1);
        }
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("auto indirect sizes"), timestamp_writes: self.pass_timestamps() });
            pass.set_pipeline(pipe("auto_dispatch_args"));
            pass.set_bind_group(0, bg, &[]);
            pass.dispatch_workgroups(1, 1, 1);
        }
        for (entry, offset, label) in [("auto_gauss", 0u64, "auto gauss rules"), ("auto_clipped", 32, "auto clipped point"), ("auto_near", 16, "auto near field")] {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some(label), timestamp_writes: self.pass_timestamps() });
            pass.set_pipeline(pipe(entry));
            pass.set_bind_group(0, bg_lists, &[]);
            pass.dispatch_workgroups_indirect(&self.auto_args, offset);
        }
    }

    /// Draws the display pass into `target` (a view of a texture of the renderer's size and
    /// target format). Call [`Renderer::accumulate`] (and for the difference view
    /// [`Renderer::accumulate_reference`]) first.
    pub fn draw(&self, target: &wgpu::TextureView, p: &DisplayParams) {
        self.draw_split(target, p, 0.0);
    }

    /// Like [`Renderer::draw`], but pixels at x ≥ `split_px` (when `split_px` > 0) show the
    /// `reference` accumulator in the same view (the browser's split view "method | reference");
    /// a one-pixel divider is drawn at the split. Accumulate the reference first.
    pub fn draw_split(&self, target: &wgpu::TextureView, p: &DisplayParams, split_px: f32) {
        let mode = match p.view {
            View::Shaded => 0,
            View::Illuminance => 1,
            View::Difference => 2,
            View::Tiers => 3,
            View::Luminance => 4,
        };
        let inv = |n: u32| if n > 0 { 1.0 / n as f32 } else { 0.0 };
        let du = DisplayU {
            size: [self.width, self.height, mode, self.target_format.is_srgb() as u32],
            a: [p.exposure, inv(self.frames), inv(self.ref_frames), p.lux_scale],
            b: [p.diff_scale, p.diff_floor_lux, split_px.max(0.0), p.log_decades.max(0.0)],
            c: [f32::from(u8::from(p.contours)), 0.0, 0.0, 0.0],
        };
        self.queue.write_buffer(&self.disp_buf, 0, bytemuck::bytes_of(&du));
        // the camera and luminaire count of the luminaire markers (shaded view)
        let fu = self.frame_uniform(self.frames, 0);
        self.queue.write_buffer(&self.frame_buf, 0, bytemuck::bytes_of(&fu));
        let bg = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("display"),
            layout: &self.disp_bgl,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.disp_buf.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: self.accum.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: self.ref_accum.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: self.gpos.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 4, resource: self.lum_buf.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 5, resource: self.frame_buf.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 6, resource: self.spec_accum.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 7, resource: self.auto_tiers.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 8, resource: self.lum_seen.as_entire_binding() },
            ],
        });
        let mut enc = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("display") });
        if p.view == View::Luminance {
            self.encode_lum_seen(&mut enc);
        }
        {
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("display"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::BLACK), store: wgpu::StoreOp::Store },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.disp_pipeline);
            pass.set_bind_group(0, &bg, &[]);
            pass.draw(0..3, 0..1);
        }
        self.queue.submit([enc.finish()]);
    }

    /// The luminance view's luminaires (shaders/luminaire_luminance.wgsl) into `lum_seen`, with the
    /// camera of the frame uniform that [`Renderer::draw_split`] wrote; its pipeline made on first use.
    fn encode_lum_seen(&self, enc: &mut wgpu::CommandEncoder) {
        let kind = self.kind();
        let key = format!("{kind:?}");
        let mut pipelines = self.lum_seen_pipelines.borrow_mut();
        let pipeline = pipelines.entry(key).or_insert_with(|| {
            let module = self.device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("luminaire_luminance.wgsl"),
                source: wgpu::ShaderSource::Wgsl(shaders::luminaire_luminance(kind).into()),
            });
            self.compute_pipeline("luminaire luminance", &self.lum_seen_layout, &module, "lum_seen_main")
        });
        let mut entries = self.illum_entries(&self.accum);
        entries.push(wgpu::BindGroupEntry { binding: 9, resource: self.lum_seen.as_entire_binding() });
        let bg = self.device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some("luminaire luminance"), layout: &self.lum_seen_bgl, entries: &entries });
        let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("luminaire luminance"), timestamp_writes: None });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &bg, &[]);
        pass.dispatch_workgroups(self.width.div_ceil(8), self.height.div_ceil(8), 1);
    }

    /// The luminance view's luminaires of the last draw in that view: per pixel (rows from the top)
    /// the cd/m² the luminous polygon seen in front of the surface sends towards the camera, or −1
    /// where none is seen (shaders/luminaire_luminance.wgsl; CPU: `Luminaire::luminance_towards`).
    pub async fn read_luminaire_luminance(&self) -> Result<Vec<f32>, String> {
        let n = (self.width as u64) * (self.height as u64);
        let bytes = self.read_buffer(&self.lum_seen, n * 4).await?;
        Ok(bytemuck::cast_slice::<u8, f32>(&bytes).to_vec())
    }

    async fn read_buffer(&self, src: &wgpu::Buffer, size: u64) -> Result<Vec<u8>, String> {
        map_read(&self.device, &self.stage(src, size)).await
    }

    /// A mappable copy of the first `size` bytes of `src`, queued now.
    fn stage(&self, src: &wgpu::Buffer, size: u64) -> wgpu::Buffer {
        let staging = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut enc = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("readback") });
        enc.copy_buffer_to_buffer(src, 0, &staging, 0, size);
        self.queue.submit([enc.finish()]);
        staging
    }

    /// Starts reading one pixel (x right, y down from the top-left, in pixels of the renderer's
    /// size): the copies are queued now; [`PixelRead::finish`] waits for them without borrowing the
    /// renderer (so the browser can go on rendering meanwhile; [`Renderer::read_pixel`] holds it).
    /// 48 bytes, not the whole frame.
    pub fn read_pixel_detached(&self, x: u32, y: u32) -> Result<PixelRead, String> {
        if x >= self.width || y >= self.height {
            return Err(format!("pixel ({x}, {y}) outside the {}x{} frame", self.width, self.height));
        }
        let i = (y as u64) * (self.width as u64) + x as u64;
        let staging = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("pixel readback"),
            size: 48,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut enc = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("pixel readback") });
        enc.copy_buffer_to_buffer(&self.gpos, i * 16, &staging, 0, 16);
        enc.copy_buffer_to_buffer(&self.gnrm, i * 16, &staging, 16, 16);
        enc.copy_buffer_to_buffer(&self.accum, i * 4, &staging, 32, 4);
        enc.copy_buffer_to_buffer(&self.auto_tiers, i * 4, &staging, 36, 4);
        enc.copy_buffer_to_buffer(&self.spec_accum, i * 4, &staging, 40, 4);
        self.queue.submit([enc.finish()]);
        let inv = if self.frames > 0 { 1.0 / self.frames as f32 } else { 0.0 };
        Ok(PixelRead { device: self.device.clone(), staging, inv })
    }

    /// Starts reading the current method's whole illuminance buffer (see [`PixelRead`]);
    /// [`FrameRead::finish`] returns lux per pixel, rows from the top.
    pub fn read_illuminance_detached(&self) -> FrameRead {
        self.read_mean_detached(&self.accum, self.frames)
    }

    /// [`Renderer::read_illuminance_detached`] for the reference's accumulator
    /// ([`Renderer::accumulate_reference`]).
    pub fn read_reference_detached(&self) -> FrameRead {
        self.read_mean_detached(&self.ref_accum, self.ref_frames)
    }

    fn read_mean_detached(&self, buf: &wgpu::Buffer, frames: u32) -> FrameRead {
        let staging = self.stage(buf, (self.width as u64) * (self.height as u64) * 4);
        let inv = if frames > 0 { 1.0 / frames as f32 } else { 0.0 };
        FrameRead { device: self.device.clone(), staging, inv }
    }

    /// Illuminance (lux) per pixel, row-major from the top row; 0 where no surface is seen.
    pub async fn read_illuminance(&self) -> Result<Vec<f32>, String> {
        self.read_mean(&self.accum, self.frames).await
    }

    /// A per-pixel accumulator divided by its frame count (0 with no frames), row-major from the top.
    async fn read_mean(&self, buf: &wgpu::Buffer, frames: u32) -> Result<Vec<f32>, String> {
        self.read_mean_detached(buf, frames).finish().await
    }

    /// `auto`'s tiers per pixel of the last frame, row-major from the top row: (Gauss rules, near field,
    /// clipped point) — how many luminaires each evaluated there (`shading::auto::Stats`: gauss4 +
    /// gauss5, near, clipped); zeros for the other methods.
    pub async fn read_auto_tiers(&self) -> Result<Vec<[u32; 3]>, String> {
        let n = (self.width as u64) * (self.height as u64);
        let bytes = self.read_buffer(&self.auto_tiers, n * 4).await?;
        Ok(bytemuck::cast_slice::<u8, u32>(&bytes).iter().map(|&t| [t & 1023, (t >> 10) & 1023, (t >> 20) & 1023]).collect())
    }

    /// Specular luminance (cd/m²) per pixel of `cubature+ltc` (0 for the other methods), row-major from
    /// the top row; the shaded view shows ρE/π + this.
    pub async fn read_specular(&self) -> Result<Vec<f32>, String> {
        self.read_mean(&self.spec_accum, self.frames).await
    }

    /// Reference illuminance (lux) per pixel, as accumulated by [`Renderer::accumulate_reference`].
    pub async fn read_reference(&self) -> Result<Vec<f32>, String> {
        self.read_mean(&self.ref_accum, self.ref_frames).await
    }

    /// Runs `f` (e.g. an accumulate, which brings the G-buffer up to date), then reads the G-buffer.
    pub async fn read_gbuffer_after(&mut self, f: &mut dyn FnMut(&mut Renderer) -> Result<(), String>) -> Result<(Vec<[f32; 4]>, Vec<[f32; 4]>), String> {
        f(self)?;
        self.read_gbuffer().await
    }

    /// One pixel (x, y from the top-left): (E in lux of the current method, E of the reference
    /// accumulation or None when it has no frames, the world point or None when no surface is seen).
    /// Reads 36 bytes back: cheap enough for a hover read-out.
    pub async fn read_pixel(&self, x: u32, y: u32) -> Result<(f32, Option<f32>, Option<[f32; 3]>), String> {
        if x >= self.width || y >= self.height {
            return Err(format!("pixel {x},{y} outside the {}x{} image", self.width, self.height));
        }
        let i = (y * self.width + x) as u64;
        let staging = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("pixel readback"),
            size: 32,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut enc = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("pixel readback") });
        enc.copy_buffer_to_buffer(&self.accum, i * 4, &staging, 0, 4);
        enc.copy_buffer_to_buffer(&self.ref_accum, i * 4, &staging, 4, 4);
        enc.copy_buffer_to_buffer(&self.gpos, i * 16, &staging, 16, 16);
        self.queue.submit([enc.finish()]);
        let b = map_read(&self.device, &staging).await?;
        let f: &[f32] = bytemuck::cast_slice(&b);
        let inv = |n: u32| if n > 0 { 1.0 / n as f32 } else { 0.0 };
        let e = f[0] * inv(self.frames);
        let er = (self.ref_frames > 0).then(|| f[1] * inv(self.ref_frames));
        let p = (f[7] >= 0.0).then(|| [f[4], f[5], f[6]]);
        Ok((e, er, p))
    }

    /// The G-buffer: per pixel (world point xyz + reflectance, or w < 0 for no surface; normal).
    pub async fn read_gbuffer(&self) -> Result<(Vec<[f32; 4]>, Vec<[f32; 4]>), String> {
        let n = (self.width * self.height) as u64;
        let p = self.read_buffer(&self.gpos, n * 16).await?;
        let q = self.read_buffer(&self.gnrm, n * 16).await?;
        Ok((bytemuck::cast_slice::<u8, [f32; 4]>(&p).to_vec(), bytemuck::cast_slice::<u8, [f32; 4]>(&q).to_vec()))
    }

    /// Renders the display pass into an offscreen texture of the target format and returns its
    /// pixels, 4 bytes per pixel, rows from the top (the target format must be 4 bytes per texel).
    pub async fn draw_to_rgba8(&self, p: &DisplayParams) -> Result<Vec<u8>, String> {
        self.snapshot_detached(p, 0.0).finish().await
    }

    /// Draws the display pass (as [`Renderer::draw_split`], `split_px` > 0 for the split view) into an
    /// offscreen texture of the renderer's size and queues its copy now; [`Snapshot::finish`] returns
    /// RGBA8 rows from the top without borrowing the renderer (the browser's *picture PNG*).
    pub fn snapshot_detached(&self, p: &DisplayParams, split_px: f32) -> Snapshot {
        let (w, h) = (self.width, self.height);
        let tex = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("offscreen"),
            size: wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: self.target_format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = tex.create_view(&Default::default());
        self.draw_split(&view, p, split_px);
        let row = (w * 4).div_ceil(256) * 256;
        let staging = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("offscreen readback"),
            size: (row * h) as u64,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut enc = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("offscreen copy") });
        enc.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo { texture: &tex, mip_level: 0, origin: wgpu::Origin3d::ZERO, aspect: wgpu::TextureAspect::All },
            wgpu::TexelCopyBufferInfo { buffer: &staging, layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(row), rows_per_image: Some(h) } },
            wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
        );
        self.queue.submit([enc.finish()]);
        let bgra = matches!(self.target_format, wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb);
        Snapshot { device: self.device.clone(), staging, width: w, height: h, row, bgra }
    }
}

/// A queued one-pixel readback ([`Renderer::read_pixel_detached`]).
pub struct PixelRead {
    device: wgpu::Device,
    staging: wgpu::Buffer,
    inv: f32,
}

impl PixelRead {
    /// (illuminance in lux, G-buffer point with w = reflectance or w < 0 for no surface, normal).
    pub async fn finish(self) -> Result<(f32, [f32; 4], [f32; 4]), String> {
        self.finish_pixel().await.map(|p| (p.lux, p.point, p.normal))
    }

    /// Everything the picture shows at the pixel ([`Pixel`]).
    pub async fn finish_pixel(self) -> Result<Pixel, String> {
        let raw = map_read(&self.device, &self.staging).await?;
        let f: &[f32] = bytemuck::cast_slice(&raw);
        let t = f[9].to_bits();
        Ok(Pixel {
            lux: f[8] * self.inv,
            point: [f[0], f[1], f[2], f[3]],
            normal: [f[4], f[5], f[6], f[7]],
            tiers: [t & 1023, (t >> 10) & 1023, (t >> 20) & 1023],
            specular_cd_m2: f[10] * self.inv,
        })
    }
}

/// One pixel read back ([`PixelRead::finish_pixel`]).
#[derive(Clone, Copy, Debug)]
pub struct Pixel {
    /// The current method's illuminance (lux, the mean over the accumulated frames).
    pub lux: f32,
    /// The G-buffer's world point, w = the surface's reflectance ρ (w < 0: no surface seen).
    pub point: [f32; 4],
    /// The G-buffer's normal.
    pub normal: [f32; 4],
    /// `auto`'s tiers there: (Gauss rules, near field, clipped point), as [`Renderer::read_auto_tiers`].
    pub tiers: [u32; 3],
    /// The glossy methods' specular luminance towards the camera (cd/m², as [`Renderer::read_specular`]; 0 otherwise).
    pub specular_cd_m2: f32,
}

impl Pixel {
    /// The luminance leaving the surface towards the camera, L = ρE/π + the specular term (cd/m²):
    /// what the luminance view shows in false colour (shaders/display.wgsl, mode 4, clamps alike).
    pub fn luminance_cd_m2(&self) -> f32 {
        self.point[3].max(0.0) * self.lux.max(0.0) / std::f32::consts::PI + self.specular_cd_m2.max(0.0)
    }
}

/// A queued picture readback ([`Renderer::snapshot_detached`]).
pub struct Snapshot {
    device: wgpu::Device,
    staging: wgpu::Buffer,
    pub width: u32,
    pub height: u32,
    row: u32,
    bgra: bool,
}

impl Snapshot {
    /// RGBA8, rows from the top, `width` × `height` × 4 bytes.
    pub async fn finish(self) -> Result<Vec<u8>, String> {
        let raw = map_read(&self.device, &self.staging).await?;
        let (w, h, row) = (self.width as usize, self.height as usize, self.row as usize);
        let mut out = Vec::with_capacity(w * h * 4);
        for y in 0..h {
            out.extend_from_slice(&raw[y * row..y * row + w * 4]);
        }
        if self.bgra {
            for px in out.chunks_exact_mut(4) {
                px.swap(0, 2);
            }
        }
        Ok(out)
    }
}

/// A queued whole-frame illuminance readback ([`Renderer::read_illuminance_detached`]).
pub struct FrameRead {
    device: wgpu::Device,
    staging: wgpu::Buffer,
    inv: f32,
}

impl FrameRead {
    pub async fn finish(self) -> Result<Vec<f32>, String> {
        let raw = map_read(&self.device, &self.staging).await?;
        Ok(bytemuck::cast_slice::<u8, f32>(&raw).iter().map(|v| v * self.inv).collect())
    }
}

/// A one-shot future for `map_async`'s callback (works on native, where `poll` drives it, and on
/// the web, where the browser does).
struct Shared {
    result: Option<Result<(), String>>,
    waker: Option<std::task::Waker>,
}

struct MapFuture(Arc<Mutex<Shared>>);

impl std::future::Future for MapFuture {
    type Output = Result<(), String>;
    fn poll(self: std::pin::Pin<&mut Self>, cx: &mut std::task::Context<'_>) -> std::task::Poll<Self::Output> {
        let mut s = self.0.lock().unwrap_or_else(|e| e.into_inner());
        match s.result.take() {
            Some(r) => std::task::Poll::Ready(r),
            None => {
                s.waker = Some(cx.waker().clone());
                std::task::Poll::Pending
            }
        }
    }
}

async fn map_read(device: &wgpu::Device, buf: &wgpu::Buffer) -> Result<Vec<u8>, String> {
    let shared = Arc::new(Mutex::new(Shared { result: None, waker: None }));
    let s2 = shared.clone();
    buf.slice(..).map_async(wgpu::MapMode::Read, move |r| {
        let mut s = s2.lock().unwrap_or_else(|e| e.into_inner());
        s.result = Some(r.map_err(|e| format!("buffer map failed: {e}")));
        if let Some(w) = s.waker.take() {
            w.wake();
        }
    });
    #[cfg(not(target_arch = "wasm32"))]
    device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| format!("device poll failed: {e}"))?;
    #[cfg(target_arch = "wasm32")]
    let _ = device;
    MapFuture(shared).await?;
    let data = buf.slice(..).get_mapped_range().map_err(|e| format!("mapped range: {e:?}"))?.to_vec();
    buf.unmap();
    Ok(data)
}

/// Timestamp pairs of [`PassTimestamps`]: a frame's first 1023 illuminance passes are timed each on
/// its own, the rest together in the last pair. `auto` at 1920×1080 has 5 passes in each of 27 bands.
pub const PASS_TIMER_PAIRS: u32 = 1024;

/// Timestamp queries of the illuminance passes ([`Renderer::set_pass_timer`] takes `set`): the query
/// set (pass k's start in query 2k, its end in 2k + 1) and the buffers to resolve and read them back.
/// A frame's GPU time is the sum over its passes of end − start: the shading work, not the gaps
/// between the submissions of its bands (on a fast GPU a band's work can take less time than
/// submitting it, so first start to last end would time the CPU). `polylight bench` waits for the
/// reading; the page's stats line does not (src/web.rs).
pub struct PassTimestamps {
    pub set: wgpu::QuerySet,
    pub resolve: wgpu::Buffer,
    /// Map it (read) after [`PassTimestamps::submit_readback`], then [`PassTimestamps::mapped_ms`].
    pub read: wgpu::Buffer,
}

impl PassTimestamps {
    /// On a device with `TIMESTAMP_QUERY`.
    pub fn new(device: &wgpu::Device) -> PassTimestamps {
        let n = 2 * PASS_TIMER_PAIRS;
        let set = device.create_query_set(&wgpu::QuerySetDescriptor { label: Some("pass timer"), ty: wgpu::QueryType::Timestamp, count: n });
        let resolve = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("pass timer (resolved)"),
            size: 8 * n as u64,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let read = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("pass timer (read back)"),
            size: 8 * n as u64,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        PassTimestamps { set, resolve, read }
    }

    /// Pairs written by `passes` timed passes ([`Renderer::timed_passes`]).
    fn pairs(passes: u32) -> u32 {
        passes.min(PASS_TIMER_PAIRS)
    }

    /// Resolves the queries that `passes` timed passes wrote into `read` (submitted); nothing for 0.
    pub fn submit_readback(&self, device: &wgpu::Device, queue: &wgpu::Queue, passes: u32) {
        let q = 2 * Self::pairs(passes);
        if q == 0 {
            return;
        }
        let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("pass timer read-back") });
        enc.resolve_query_set(&self.set, 0..q, &self.resolve, 0);
        enc.copy_buffer_to_buffer(&self.resolve, 0, &self.read, 0, 8 * q as u64);
        queue.submit([enc.finish()]);
    }

    /// From the mapped `read` buffer (unmapped after; not touched for 0 passes): Σ over the `passes` timed passes of
    /// (end − start) ticks × the queue's period, ms; `None` when the mapping cannot be read, no pass
    /// was timed, a pass ends before it starts (a reading out of order) or every pass took 0 ticks.
    pub fn mapped_ms(&self, queue: &wgpu::Queue, passes: u32) -> Option<f64> {
        let n = Self::pairs(passes) as usize;
        if n == 0 {
            return None; // nothing was resolved or mapped
        }
        let ticks: Option<u64> = self.read.slice(..).get_mapped_range().ok().and_then(|data| {
            let v: &[u64] = bytemuck::cast_slice(&data);
            v[..2 * n].chunks_exact(2).try_fold(0u64, |sum, p| p[1].checked_sub(p[0]).map(|d| sum.saturating_add(d)))
        });
        self.read.unmap();
        let ticks = ticks.filter(|&t| t > 0)?;
        Some(ticks as f64 * queue.get_timestamp_period() as f64 * 1e-6)
    }

    /// Native, blocking: resolves, maps and reads the `passes` timed passes' queries at once
    /// ([`PassTimestamps::submit_readback`], then [`PassTimestamps::mapped_ms`]); `Ok(None)` for 0
    /// passes (nothing mapped) or a reading `mapped_ms` refuses. `polylight bench` and the tests.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn read_ms(&self, device: &wgpu::Device, queue: &wgpu::Queue, passes: u32) -> Result<Option<f64>, String> {
        if Self::pairs(passes) == 0 {
            return Ok(None);
        }
        self.submit_readback(device, queue, passes);
        self.read.slice(..).map_async(wgpu::MapMode::Read, |_| {});
        device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| format!("poll: {e}"))?;
        Ok(self.mapped_ms(queue, passes))
    }
}

/// Native device creation (headless; Mesa lavapipe in the tests).
#[cfg(not(target_arch = "wasm32"))]
pub mod native {
    /// Creates a headless device with WebGPU's default limits; returns it with the adapter's
    /// description ("name (backend, device type, driver)"). An error when no adapter is found.
    pub fn headless_device() -> Result<(wgpu::Device, wgpu::Queue, String), String> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            ..Default::default()
        }))
        .map_err(|e| format!("no GPU adapter found (install mesa-vulkan-drivers for lavapipe): {e}"))?;
        let info = adapter.get_info();
        let desc = format!("{} ({:?}, {:?}, {} {})", info.name, info.backend, info.device_type, info.driver, info.driver_info);
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("polylight"),
            required_features: wgpu::Features::empty(),
            // WebGPU's defaults (what the browser gets), with the adapter's larger buffers for big images.
            required_limits: wgpu::Limits {
                max_storage_buffer_binding_size: adapter.limits().max_storage_buffer_binding_size,
                max_buffer_size: adapter.limits().max_buffer_size,
                ..wgpu::Limits::default().using_resolution(adapter.limits())
            },
            ..Default::default()
        }))
        .map_err(|e| format!("cannot create a device on {desc}: {e}"))?;
        Ok((device, queue, desc))
    }

    /// Like [`headless_device`] with the optional `features` the adapter has turned on (the bench asks
    /// for `TIMESTAMP_QUERY`); returns the features granted too.
    pub fn headless_device_with(features: wgpu::Features) -> Result<(wgpu::Device, wgpu::Queue, String, wgpu::Features), String> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            ..Default::default()
        }))
        .map_err(|e| format!("no GPU adapter found (install mesa-vulkan-drivers for lavapipe): {e}"))?;
        let info = adapter.get_info();
        let desc = format!("{} ({:?}, {:?}, {} {})", info.name, info.backend, info.device_type, info.driver, info.driver_info);
        let granted = adapter.features() & features;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("polylight"),
            required_features: granted,
            required_limits: wgpu::Limits::default().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|e| format!("cannot create a device on {desc}: {e}"))?;
        Ok((device, queue, desc, granted))
    }

    /// A renderer on a headless device rendering to Rgba8Unorm (sRGB encoded in the shader).
    pub fn headless_renderer() -> Result<(super::Renderer, String), String> {
        let (d, q, desc) = headless_device()?;
        Ok((super::Renderer::new(d, q, wgpu::TextureFormat::Rgba8Unorm), desc))
    }
}
