//! wgpu drawing of the 3D view, through an egui paint callback.
//!
//! The view hands over plain lists of coloured triangles and line segments in world
//! coordinates, already sorted back to front: egui's render pass has no depth buffer, and
//! most of what we draw (regions, ghosts of targets) is translucent, for which sorting is what
//! a depth buffer could not do anyway. One pipeline per primitive kind, one shader
//! (`shaders/scene.wgsl`), one vertex buffer that grows as needed.

use std::sync::Arc;

use eframe::egui_wgpu::wgpu::util::DeviceExt as _;
use eframe::egui_wgpu::{self, wgpu};
use glam::Mat4;

/// One vertex: world position (m) and colour (gamma RGBA, straight alpha).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    /// World position (m).
    pub position: [f32; 3],
    /// Gamma-space RGBA in 0..1, straight alpha.
    pub color: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Uniforms {
    clip_from_world: [[f32; 4]; 4],
    flags: [f32; 4],
}

/// Vertices the buffer holds before it is first grown.
const INITIAL_VERTEX_CAPACITY: u64 = 16 * 1024;

/// The GPU objects, created once per render state and kept in egui's callback resources.
pub struct SceneRenderer {
    triangles: wgpu::RenderPipeline,
    lines: wgpu::RenderPipeline,
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    vertices: wgpu::Buffer,
    vertex_capacity: u64,
    triangle_count: u32,
    line_vertex_count: u32,
    srgb_target: bool,
}

impl SceneRenderer {
    /// Creates the pipelines for `render_state` and registers them with its egui renderer.
    pub fn install(render_state: &egui_wgpu::RenderState) {
        let renderer = Self::new(&render_state.device, render_state.target_format);
        render_state
            .renderer
            .write()
            .callback_resources
            .insert(renderer);
    }

    fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("pickmilp scene shader"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shaders/scene.wgsl").into()),
        });
        let (uniforms, layout, bind_group) = uniform_binding(device);
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("pickmilp scene pipeline layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline =
            |topology, label| pipeline(device, &pipeline_layout, &shader, format, topology, label);
        let triangles = pipeline(wgpu::PrimitiveTopology::TriangleList, "pickmilp triangles");
        let lines = pipeline(wgpu::PrimitiveTopology::LineList, "pickmilp lines");
        Self {
            triangles,
            lines,
            uniforms,
            bind_group,
            vertices: vertex_buffer(device, INITIAL_VERTEX_CAPACITY),
            vertex_capacity: INITIAL_VERTEX_CAPACITY,
            triangle_count: 0,
            line_vertex_count: 0,
            srgb_target: format.is_srgb(),
        }
    }
}

/// The uniform buffer (camera and flags), its layout and its bind group.
fn uniform_binding(
    device: &wgpu::Device,
) -> (wgpu::Buffer, wgpu::BindGroupLayout, wgpu::BindGroup) {
    let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("pickmilp scene uniforms"),
        contents: bytemuck::bytes_of(&Uniforms {
            clip_from_world: Mat4::IDENTITY.to_cols_array_2d(),
            flags: [0.0; 4],
        }),
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
    });
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("pickmilp scene bind group layout"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }],
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("pickmilp scene bind group"),
        layout: &layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: uniforms.as_entire_binding(),
        }],
    });
    (uniforms, layout, bind_group)
}

/// The pipeline drawing [`Vertex`] lists as `topology`, blended over what egui drew.
fn pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    shader: &wgpu::ShaderModule,
    format: wgpu::TextureFormat,
    topology: wgpu::PrimitiveTopology,
    label: &str,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some("vs_main"),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<Vertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4],
            })],
            compilation_options: wgpu::PipelineCompilationOptions::default(),
        },
        primitive: wgpu::PrimitiveState {
            topology,
            ..wgpu::PrimitiveState::default()
        },
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: shader,
            entry_point: Some("fs_main"),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
            compilation_options: wgpu::PipelineCompilationOptions::default(),
        }),
        multiview_mask: None,
        cache: None,
    })
}

fn vertex_buffer(device: &wgpu::Device, vertices: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("pickmilp scene vertices"),
        size: vertices * std::mem::size_of::<Vertex>() as u64,
        usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// One frame of the 3D view: what to draw and with which camera.
pub struct SceneCallback {
    /// World to clip space.
    pub clip_from_world: Mat4,
    /// Triangle vertices, three per triangle, back to front.
    pub triangles: Arc<Vec<Vertex>>,
    /// Line vertices, two per segment.
    pub lines: Arc<Vec<Vertex>>,
}

impl egui_wgpu::CallbackTrait for SceneCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen_descriptor: &egui_wgpu::ScreenDescriptor,
        _egui_encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(renderer) = resources.get_mut::<SceneRenderer>() else {
            return Vec::new();
        };
        let needed = (self.triangles.len() + self.lines.len()) as u64;
        if needed > renderer.vertex_capacity {
            renderer.vertex_capacity = needed.next_power_of_two();
            renderer.vertices = vertex_buffer(device, renderer.vertex_capacity);
        }
        let uniforms = Uniforms {
            clip_from_world: self.clip_from_world.to_cols_array_2d(),
            flags: [f32::from(u8::from(renderer.srgb_target)), 0.0, 0.0, 0.0],
        };
        queue.write_buffer(&renderer.uniforms, 0, bytemuck::bytes_of(&uniforms));
        queue.write_buffer(&renderer.vertices, 0, bytemuck::cast_slice(&self.triangles));
        let line_offset = (self.triangles.len() * std::mem::size_of::<Vertex>()) as u64;
        queue.write_buffer(
            &renderer.vertices,
            line_offset,
            bytemuck::cast_slice(&self.lines),
        );
        renderer.triangle_count = self.triangles.len() as u32;
        renderer.line_vertex_count = self.lines.len() as u32;
        Vec::new()
    }

    fn paint(
        &self,
        _info: eframe::egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(renderer) = resources.get::<SceneRenderer>() else {
            return;
        };
        render_pass.set_bind_group(0, &renderer.bind_group, &[]);
        render_pass.set_vertex_buffer(0, renderer.vertices.slice(..));
        if renderer.triangle_count > 0 {
            render_pass.set_pipeline(&renderer.triangles);
            render_pass.draw(0..renderer.triangle_count, 0..1);
        }
        if renderer.line_vertex_count > 0 {
            render_pass.set_pipeline(&renderer.lines);
            let first = renderer.triangle_count;
            render_pass.draw(first..first + renderer.line_vertex_count, 0..1);
        }
    }
}
