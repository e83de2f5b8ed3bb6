//! Rendering with wgpu: WebGPU where the browser offers an adapter, WebGL2 otherwise (decided
//! once per page, before the canvas hands out a context). Three pipelines: the model surface
//! (`shaders/mesh.wgsl`: lit or flat, part colours or the tracing image as its texture), a 2D
//! overlay (`shaders/overlay.wgsl`) for strokes, pins and trajectories, and flat images
//! (`shaders/image.wgsl`: the background image and the tracing image), all on the GPU.

pub mod overlay;

use glam::Mat4;

/// One model vertex: position (model px), outward normal, colour, texture uv (the tracing
/// image's top-left origin, v down).
pub const MESH_FLOATS: usize = 11;
/// One overlay vertex: clip-space xy and RGBA.
pub const OVERLAY_FLOATS: usize = 6;

/// A render pipeline with our conventions: `vs_main`/`fs_main`, alpha blending, no culling, the
/// shared depth format.
#[allow(clippy::too_many_arguments)]
fn pipeline(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::PipelineLayout,
    shader: &wgpu::ShaderModule,
    buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
    format: wgpu::TextureFormat,
    depth_write: bool,
    depth_compare: wgpu::CompareFunction,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers,
        },
        fragment: Some(wgpu::FragmentState {
            module: shader,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(depth_write),
            depth_compare: Some(depth_compare),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        multiview_mask: None,
        cache: None,
    })
}

/// Yields to the browser's event loop for about `ms` milliseconds (window or worker).
async fn yield_ms(ms: i32) {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        let global = js_sys::global();
        if let Ok(f) = js_sys::Reflect::get(&global, &"setTimeout".into()) {
            if let Ok(f) = wasm_bindgen::JsCast::dyn_into::<js_sys::Function>(f) {
                let _ = f.call2(&global, &resolve, &ms.into());
                return;
            }
        }
        let _ = resolve.call0(&wasm_bindgen::JsValue::NULL);
    });
    let _ = wasm_bindgen_futures::JsFuture::from(promise).await;
}

fn bytes(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|f| f.to_le_bytes()).collect()
}

fn index_bytes(v: &[u32]) -> Vec<u8> {
    v.iter().flat_map(|f| f.to_le_bytes()).collect()
}

/// The GPU side of the page.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    mesh_pipeline: wgpu::RenderPipeline,
    overlay_pipeline: wgpu::RenderPipeline,
    uniforms: wgpu::Buffer,
    /// The mesh's: uniforms, the texture it samples (the tracing image, or a white texel when
    /// there is none) and its sampler; remade when the image changes.
    bind_group: wgpu::BindGroup,
    mesh_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    white: wgpu::TextureView,
    /// Draw the model textured (when an image is set) and lit.
    pub texture: bool,
    pub shading: bool,
    depth: wgpu::TextureView,
    mesh_vertices: Option<wgpu::Buffer>,
    mesh_indices: Option<wgpu::Buffer>,
    index_count: u32,
    overlay: Option<wgpu::Buffer>,
    overlay_count: u32,
    image: Option<ImageLayer>,
    background: Option<ImageLayer>,
    image_pipeline: wgpu::RenderPipeline,
    image_layout: wgpu::BindGroupLayout,
    /// "webgpu" or "webgl2".
    pub backend: &'static str,
    /// Set by the device-lost callback; the page then replaces the canvas and falls back.
    lost: std::sync::Arc<std::sync::atomic::AtomicBool>,
}

/// A traced-over image: its texture, uniforms and where it goes (clip rect) at what opacity.
struct ImageLayer {
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    view: wgpu::TextureView,
    rect: [f32; 4],
    opacity: f32,
}

const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;

fn depth_view(device: &wgpu::Device, w: u32, h: u32) -> wgpu::TextureView {
    device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some("depth"),
            size: wgpu::Extent3d {
                width: w.max(1),
                height: h.max(1),
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        })
        .create_view(&wgpu::TextureViewDescriptor::default())
}

impl Renderer {
    /// Sets up on `canvas`. `force_webgl` skips WebGPU (`?backend=webgl2`).
    pub async fn new(
        canvas: web_sys::HtmlCanvasElement,
        force_webgl: bool,
    ) -> Result<Renderer, String> {
        let (w, h) = (canvas.width().max(1), canvas.height().max(1));
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        let (webgpu, webgl) = (cfg!(feature = "webgpu"), cfg!(feature = "webgl"));
        desc.backends = match (force_webgl || !webgpu, webgl) {
            (true, true) => wgpu::Backends::GL,
            (false, true) => wgpu::Backends::BROWSER_WEBGPU | wgpu::Backends::GL,
            (false, false) => wgpu::Backends::BROWSER_WEBGPU,
            // Asked for before the canvas is touched, so the page can still load the other module.
            (true, false) => {
                return Err(
                    "this page module has no WebGL2 renderer (it is in dist/pkg/page-gl)".into(),
                )
            }
        };
        // With both backends, probes WebGPU without touching the canvas: a canvas that handed
        // out a webgpu context can never give a webgl2 one. A module with one backend has nothing
        // to choose (the page asked for an adapter before loading the WebGPU one), so it spares
        // the probe's extra adapter.
        #[cfg(all(feature = "webgl", feature = "webgpu"))]
        let instance = wgpu::util::new_instance_with_webgpu_detection(desc).await;
        #[cfg(not(all(feature = "webgl", feature = "webgpu")))]
        let instance = wgpu::Instance::new(desc);
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas))
            .map_err(|e| format!("no drawing surface: {e}"))?;
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                compatible_surface: Some(&surface),
                ..Default::default()
            })
            .await
            .map_err(|e| format!("no graphics adapter: {e}"))?;
        let backend = match adapter.get_info().backend {
            wgpu::Backend::BrowserWebGpu => "webgpu",
            _ => "webgl2",
        };
        let limits = wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits());
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("monster-mash"),
                required_limits: limits,
                ..Default::default()
            })
            .await
            .map_err(|e| format!("no graphics device: {e}"))?;
        let lost = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let flag = lost.clone();
        device.set_device_lost_callback(move |_, _| {
            flag.store(true, std::sync::atomic::Ordering::Relaxed);
        });
        let caps = surface.get_capabilities(&adapter);
        // One explicit, non-sRGB format on both backends so colours match.
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| {
                matches!(
                    f,
                    wgpu::TextureFormat::Rgba8Unorm | wgpu::TextureFormat::Bgra8Unorm
                )
            })
            .or_else(|| caps.formats.first().copied())
            .ok_or("the surface supports no format")?;
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: w,
            height: h,
            present_mode: wgpu::PresentMode::Fifo,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(&device, &config);

        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("uniforms"),
            size: 144,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("mesh"),
            entries: &image_layout_entries(),
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let white = texture_view(&device, &queue, 1, 1, &[255; 4]);
        let bind_group = mesh_bind_group(&device, &layout, &uniforms, &white, &sampler);
        let mesh_shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("mesh"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../../../../shaders/mesh.wgsl").into()),
        });
        let overlay_shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("overlay"),
            source: wgpu::ShaderSource::Wgsl(
                include_str!("../../../../shaders/overlay.wgsl").into(),
            ),
        });
        let mesh_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("mesh"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let mesh_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3, 3 => Float32x2];
        let mesh_pipeline = pipeline(
            &device,
            "mesh",
            &mesh_layout,
            &mesh_shader,
            &[Some(wgpu::VertexBufferLayout {
                array_stride: (MESH_FLOATS * 4) as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &mesh_attrs,
            })],
            format,
            true,
            wgpu::CompareFunction::Less,
        );
        let overlay_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("overlay"),
            bind_group_layouts: &[],
            immediate_size: 0,
        });
        let overlay_attrs = wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x4];
        let overlay_pipeline = pipeline(
            &device,
            "overlay",
            &overlay_layout,
            &overlay_shader,
            &[Some(wgpu::VertexBufferLayout {
                array_stride: (OVERLAY_FLOATS * 4) as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &overlay_attrs,
            })],
            format,
            false,
            wgpu::CompareFunction::Always,
        );
        let image_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("image"),
            entries: &image_layout_entries(),
        });
        let image_shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("image"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../../../../shaders/image.wgsl").into()),
        });
        let image_pipeline_layout =
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("image"),
                bind_group_layouts: &[Some(&image_layout)],
                immediate_size: 0,
            });
        let image_pipeline = pipeline(
            &device,
            "image",
            &image_pipeline_layout,
            &image_shader,
            &[],
            format,
            false,
            wgpu::CompareFunction::Always,
        );
        let depth = depth_view(&device, w, h);
        Ok(Renderer {
            image: None,
            background: None,
            mesh_layout: layout,
            sampler,
            white,
            texture: false,
            shading: true,
            image_pipeline,
            image_layout,
            device,
            queue,
            surface,
            config,
            mesh_pipeline,
            overlay_pipeline,
            uniforms,
            bind_group,
            depth,
            mesh_vertices: None,
            mesh_indices: None,
            index_count: 0,
            overlay: None,
            overlay_count: 0,
            backend,
            lost,
        })
    }

    /// Whether the GPU device was lost (driver reset, tab backgrounded too long, `lose_device`).
    pub fn is_lost(&self) -> bool {
        self.lost.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// Destroys the device, as a driver failure would (for tests of the recovery path).
    pub fn lose_device(&self) {
        self.device.destroy();
        self.lost.store(true, std::sync::atomic::Ordering::Relaxed);
    }

    /// Resizes the drawing buffer (device pixels).
    pub fn resize(&mut self, w: u32, h: u32) {
        let (w, h) = (w.max(1), h.max(1));
        if (w, h) == (self.config.width, self.config.height) {
            return;
        }
        self.config.width = w;
        self.config.height = h;
        self.surface.configure(&self.device, &self.config);
        self.depth = depth_view(&self.device, w, h);
    }

    /// Replaces the mesh topology (`indices`) and vertices (`MESH_FLOATS` per vertex).
    pub fn set_mesh(&mut self, vertices: &[f32], indices: &[u32]) {
        if indices.is_empty() {
            self.mesh_vertices = None;
            self.mesh_indices = None;
            self.index_count = 0;
            return;
        }
        let vb = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("mesh vertices"),
            size: (vertices.len() * 4).max(4) as u64,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        self.queue.write_buffer(&vb, 0, &bytes(vertices));
        let ib = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("mesh indices"),
            size: (indices.len() * 4) as u64,
            usage: wgpu::BufferUsages::INDEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        self.queue.write_buffer(&ib, 0, &index_bytes(indices));
        self.mesh_vertices = Some(vb);
        self.mesh_indices = Some(ib);
        self.index_count = indices.len() as u32;
    }

    /// Updates the vertices in place (same count as `set_mesh`).
    pub fn update_mesh(&mut self, vertices: &[f32]) {
        if let Some(vb) = &self.mesh_vertices {
            if (vertices.len() * 4) as u64 == vb.size() {
                self.queue.write_buffer(vb, 0, &bytes(vertices));
            }
        }
    }

    /// Sets (or with `None`, clears) the image to trace over: RGBA8 pixels, `w × h`. It is
    /// also the model's texture.
    pub fn set_image(&mut self, image: Option<(u32, u32, &[u8])>) {
        self.image = image.and_then(|(w, h, rgba)| self.layer(w, h, rgba));
        let view = self.image.as_ref().map_or(&self.white, |i| &i.view);
        self.bind_group = mesh_bind_group(
            &self.device,
            &self.mesh_layout,
            &self.uniforms,
            view,
            &self.sampler,
        );
    }

    /// Sets (or with `None`, clears) the background image: RGBA8 pixels, `w × h`.
    pub fn set_background(&mut self, image: Option<(u32, u32, &[u8])>) {
        self.background = image.and_then(|(w, h, rgba)| self.layer(w, h, rgba));
    }

    /// Where the background goes (clip rect x0, y0, x1, y1); an empty rect hides it.
    pub fn place_background(&mut self, rect: [f32; 4]) {
        if let Some(bg) = &mut self.background {
            bg.rect = rect;
            bg.opacity = if rect[0] == rect[2] { 0.0 } else { 1.0 };
        }
    }

    /// A flat image layer of RGBA8 pixels (`None` for a wrong size or one over the limit).
    fn layer(&self, w: u32, h: u32, rgba: &[u8]) -> Option<ImageLayer> {
        if w == 0 || h == 0 || rgba.len() != (4 * w * h) as usize {
            return None;
        }
        let max = self.device.limits().max_texture_dimension_2d;
        if w > max || h > max {
            return None;
        }
        let view = texture_view(&self.device, &self.queue, w, h, rgba);
        let uniforms = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("image uniforms"),
            size: 32,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("image"),
            layout: &self.image_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniforms.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        });
        Some(ImageLayer {
            uniforms,
            bind_group,
            view,
            rect: [-1.0, 1.0, 1.0, -1.0],
            opacity: 0.5,
        })
    }

    /// Where the image goes (clip rect x0, y0, x1, y1) and how opaque it is (0 hides it).
    pub fn place_image(&mut self, rect: [f32; 4], opacity: f32) {
        if let Some(img) = &mut self.image {
            img.rect = rect;
            img.opacity = opacity;
        }
    }

    /// Replaces the overlay triangles (`OVERLAY_FLOATS` per vertex, clip space).
    pub fn set_overlay(&mut self, vertices: &[f32]) {
        let count = (vertices.len() / OVERLAY_FLOATS) as u32;
        let needed = (vertices.len() * 4) as u64;
        let reuse = self.overlay.as_ref().is_some_and(|b| b.size() >= needed);
        if !reuse && needed > 0 {
            self.overlay = Some(self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("overlay"),
                size: needed.next_power_of_two().max(4096),
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
        }
        if let (Some(b), true) = (&self.overlay, needed > 0) {
            self.queue.write_buffer(b, 0, &bytes(vertices));
        }
        self.overlay_count = count;
    }

    /// Draws a frame: background, the mesh (if `mesh_alpha` > 0) and the overlay.
    pub fn render(
        &mut self,
        clip_from_model: Mat4,
        eye_from_model: Mat4,
        background: [f64; 3],
        mesh_alpha: f32,
    ) -> Result<(), String> {
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f)
            | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
            wgpu::CurrentSurfaceTexture::Lost | wgpu::CurrentSurfaceTexture::Outdated => {
                self.surface.configure(&self.device, &self.config);
                return Ok(());
            }
            _ => return Ok(()),
        };
        let view = frame
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        let encoder = self.encode(
            &view,
            &self.depth,
            clip_from_model,
            eye_from_model,
            [background[0], background[1], background[2], 1.0],
            mesh_alpha,
        );
        self.queue.submit([encoder.finish()]);
        self.queue.present(frame);
        Ok(())
    }

    /// Renders the same frame into an offscreen `w × h` texture and reads it back as RGBA8 rows
    /// (for tests, thumbnails and exports; the surface format's channel order is normalised to
    /// RGBA). `background` is RGBA: alpha 0 gives a transparent background (exports).
    pub async fn render_pixels(
        &mut self,
        clip_from_model: Mat4,
        eye_from_model: Mat4,
        background: [f64; 4],
        mesh_alpha: f32,
        w: u32,
        h: u32,
    ) -> Result<Vec<u8>, String> {
        let (w, h) = (w.max(1), h.max(1));
        let texture = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("offscreen"),
            size: wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: self.config.format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let depth = depth_view(&self.device, w, h);
        let mut encoder = self.encode(
            &view,
            &depth,
            clip_from_model,
            eye_from_model,
            background,
            mesh_alpha,
        );
        let row = (4 * w).div_ceil(256) * 256;
        let buffer = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: (row * h) as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row),
                    rows_per_image: Some(h),
                },
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        self.queue.submit([encoder.finish()]);
        let done = std::rc::Rc::new(std::cell::RefCell::new(None));
        let slot = done.clone();
        let slice = buffer.slice(..);
        slice.map_async(wgpu::MapMode::Read, move |r| {
            *slot.borrow_mut() = Some(r.is_ok());
        });
        // WebGPU resolves the mapping from the browser's event loop; the WebGL2 backend only when
        // polled after its fence signals. Poll and yield until done (bounded: ~5 s).
        for _ in 0..1000 {
            let _ = self.device.poll(wgpu::PollType::Poll);
            if done.borrow().is_some() {
                break;
            }
            yield_ms(5).await;
        }
        if *done.borrow() != Some(true) {
            return Err("the frame could not be mapped for reading".into());
        }
        let bgra = matches!(
            self.config.format,
            wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
        );
        let data = slice
            .get_mapped_range()
            .map_err(|e| format!("the frame could not be read: {e:?}"))?;
        let mut out = Vec::with_capacity((4 * w * h) as usize);
        for y in 0..h as usize {
            let line = &data[y * row as usize..y * row as usize + 4 * w as usize];
            for px in line.chunks_exact(4) {
                if bgra {
                    out.extend_from_slice(&[px[2], px[1], px[0], px[3]]);
                } else {
                    out.extend_from_slice(px);
                }
            }
        }
        drop(data);
        buffer.unmap();
        Ok(out)
    }

    fn encode(
        &self,
        target: &wgpu::TextureView,
        depth: &wgpu::TextureView,
        clip_from_model: Mat4,
        eye_from_model: Mat4,
        background: [f64; 4],
        mesh_alpha: f32,
    ) -> wgpu::CommandEncoder {
        let mut u = Vec::with_capacity(36);
        u.extend_from_slice(&clip_from_model.to_cols_array());
        u.extend_from_slice(&eye_from_model.to_cols_array());
        let textured = self.texture && self.image.is_some();
        u.extend_from_slice(&[
            0.55,
            mesh_alpha,
            if textured { 1.0 } else { 0.0 },
            if self.shading { 1.0 } else { 0.0 },
        ]);
        self.queue.write_buffer(&self.uniforms, 0, &bytes(&u));
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("frame"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: background[0],
                            g: background[1],
                            b: background[2],
                            a: background[3],
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            // Back to front: the background, the tracing image (drawing only), the model, the
            // overlay.
            for img in [&self.background, &self.image]
                .into_iter()
                .flatten()
                .filter(|i| i.opacity > 0.0)
            {
                let mut u = img.rect.to_vec();
                u.extend_from_slice(&[img.opacity, 0.0, 0.0, 0.0]);
                self.queue.write_buffer(&img.uniforms, 0, &bytes(&u));
                pass.set_pipeline(&self.image_pipeline);
                pass.set_bind_group(0, &img.bind_group, &[]);
                pass.draw(0..6, 0..1);
            }
            if let (Some(vb), Some(ib), true) =
                (&self.mesh_vertices, &self.mesh_indices, mesh_alpha > 0.0)
            {
                pass.set_pipeline(&self.mesh_pipeline);
                pass.set_bind_group(0, &self.bind_group, &[]);
                pass.set_vertex_buffer(0, vb.slice(..));
                pass.set_index_buffer(ib.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..self.index_count, 0, 0..1);
            }
            if let (Some(ob), true) = (&self.overlay, self.overlay_count > 0) {
                pass.set_pipeline(&self.overlay_pipeline);
                pass.set_vertex_buffer(0, ob.slice(..));
                pass.draw(0..self.overlay_count, 0..1);
            }
        }
        encoder
    }
}

/// Uniforms, a filterable 2D texture and its sampler: the layout of the mesh and of the images.
fn image_layout_entries() -> [wgpu::BindGroupLayoutEntry; 3] {
    [
        wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        },
        wgpu::BindGroupLayoutEntry {
            binding: 1,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: true },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        },
        wgpu::BindGroupLayoutEntry {
            binding: 2,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
            count: None,
        },
    ]
}

fn mesh_bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    uniforms: &wgpu::Buffer,
    texture: &wgpu::TextureView,
    sampler: &wgpu::Sampler,
) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("mesh"),
        layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: uniforms.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(texture),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: wgpu::BindingResource::Sampler(sampler),
            },
        ],
    })
}

/// An RGBA8 texture of `w × h` pixels (rows top to bottom) holding `rgba`.
fn texture_view(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    w: u32,
    h: u32,
    rgba: &[u8],
) -> wgpu::TextureView {
    let size = wgpu::Extent3d {
        width: w,
        height: h,
        depth_or_array_layers: 1,
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("image"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: &texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        rgba,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(4 * w),
            rows_per_image: Some(h),
        },
        size,
    );
    texture.create_view(&wgpu::TextureViewDescriptor::default())
}
