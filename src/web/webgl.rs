//! Drawing without WebGPU: the particles as instanced sphere impostors through WebGL2, over
//! the floor, tank edges and obstacles that `crate::render::host` builds.

use crate::app::Sprites;
use crate::render::host;
use crate::sim::{Aabb, Obstacle};
use wasm_bindgen::JsCast;
use web_sys::{
    HtmlCanvasElement, WebGl2RenderingContext as Gl, WebGlBuffer, WebGlProgram, WebGlShader,
    WebGlUniformLocation, WebGlVertexArrayObject,
};

const SPRITE_VERT: &str = include_str!("../../shaders/webgl/sprite.vert");
const SPRITE_FRAG: &str = include_str!("../../shaders/webgl/sprite.frag");
const SOLID_VERT: &str = include_str!("../../shaders/webgl/solid.vert");
const SOLID_FRAG: &str = include_str!("../../shaders/webgl/solid.frag");

struct Program {
    program: WebGlProgram,
    view: Option<WebGlUniformLocation>,
    projection: Option<WebGlUniformLocation>,
    colour: Option<WebGlUniformLocation>,
    light: Option<WebGlUniformLocation>,
    /// The solid's lighting switch.
    lit: Option<WebGlUniformLocation>,
}

fn compile(gl: &Gl, kind: u32, source: &str) -> Result<WebGlShader, String> {
    let shader = gl
        .create_shader(kind)
        .ok_or("WebGL2 made no shader object")?;
    gl.shader_source(&shader, source);
    gl.compile_shader(&shader);
    if gl
        .get_shader_parameter(&shader, Gl::COMPILE_STATUS)
        .as_bool()
        .unwrap_or(false)
    {
        return Ok(shader);
    }
    let log = gl.get_shader_info_log(&shader).unwrap_or_default();
    gl.delete_shader(Some(&shader));
    Err(format!("a WebGL2 shader did not compile: {log}"))
}

impl Program {
    fn new(gl: &Gl, vert: &str, frag: &str) -> Result<Self, String> {
        let v = compile(gl, Gl::VERTEX_SHADER, vert)?;
        let f = compile(gl, Gl::FRAGMENT_SHADER, frag)?;
        let program = gl.create_program().ok_or("WebGL2 made no program")?;
        gl.attach_shader(&program, &v);
        gl.attach_shader(&program, &f);
        gl.link_program(&program);
        gl.delete_shader(Some(&v));
        gl.delete_shader(Some(&f));
        if !gl
            .get_program_parameter(&program, Gl::LINK_STATUS)
            .as_bool()
            .unwrap_or(false)
        {
            let log = gl.get_program_info_log(&program).unwrap_or_default();
            gl.delete_program(Some(&program));
            return Err(format!("a WebGL2 program did not link: {log}"));
        }
        let at = |name: &str| gl.get_uniform_location(&program, name);
        Ok(Self {
            view: at("u_view"),
            projection: at("u_projection"),
            colour: at("u_colour"),
            light: at("u_light"),
            lit: at("u_lit"),
            program,
        })
    }
}

/// What the static geometry was built from, so it is rebuilt only when that changes.
#[derive(PartialEq)]
struct Built {
    container: Aabb,
    obstacles: Vec<Obstacle>,
}

pub struct SpriteRenderer {
    gl: Gl,
    sprite: Program,
    solid: Program,
    sprite_vao: WebGlVertexArrayObject,
    sphere_vao: WebGlVertexArrayObject,
    solid_vao: WebGlVertexArrayObject,
    corners: WebGlBuffer,
    centres: WebGlBuffer,
    /// The sphere obstacles: centre and radius each.
    spheres: WebGlBuffer,
    /// Floor, then boxes, then tank edges, in one buffer.
    geometry: WebGlBuffer,
    counts: [i32; 3],
    sphere_count: i32,
    built: Option<Built>,
    /// Floats the centre buffer holds.
    room: usize,
}

/// `data` into the bound array buffer, replacing what it held.
fn upload(gl: &Gl, data: &[f32], usage: u32) {
    // SAFETY: the view is used at once, before anything can allocate in wasm memory.
    unsafe {
        gl.buffer_data_with_array_buffer_view(
            Gl::ARRAY_BUFFER,
            &js_sys::Float32Array::view(data),
            usage,
        );
    }
}

fn buffer(gl: &Gl) -> Result<WebGlBuffer, String> {
    gl.create_buffer()
        .ok_or_else(|| "WebGL2 made no buffer".into())
}

/// A new vertex array, bound, so the attributes set next are its own.
fn vertex_array(gl: &Gl) -> Result<WebGlVertexArrayObject, String> {
    let vao = gl
        .create_vertex_array()
        .ok_or("WebGL2 made no vertex array")?;
    gl.bind_vertex_array(Some(&vao));
    Ok(vao)
}

/// Attribute `index` on, reading `size` floats at `offset` bytes into every `stride` of the
/// bound array buffer.
fn attribute(gl: &Gl, index: u32, size: i32, stride: i32, offset: i32) {
    gl.enable_vertex_attrib_array(index);
    gl.vertex_attrib_pointer_with_i32(index, size, Gl::FLOAT, false, stride, offset);
}

impl SpriteRenderer {
    /// A WebGL2 context on `canvas`; an error in words where the browser has none.
    pub fn new(canvas: &HtmlCanvasElement) -> Result<Self, String> {
        let gl: Gl = canvas
            .get_context("webgl2")
            .ok()
            .flatten()
            .and_then(|c| c.dyn_into().ok())
            .ok_or("this browser gives the page no WebGL2 context either")?;
        let sprite = Program::new(&gl, SPRITE_VERT, SPRITE_FRAG)?;
        let solid = Program::new(&gl, SOLID_VERT, SOLID_FRAG)?;
        let corners = buffer(&gl)?;
        let centres = buffer(&gl)?;
        let spheres = buffer(&gl)?;
        let geometry = buffer(&gl)?;
        gl.bind_buffer(Gl::ARRAY_BUFFER, Some(&corners));
        let quad: [f32; 8] = [-1.0, -1.0, 1.0, -1.0, -1.0, 1.0, 1.0, 1.0];
        upload(&gl, &quad, Gl::STATIC_DRAW);
        // Both sprite arrays draw the quad per instance: the particles from their centres
        // (their one radius is a constant attribute), the obstacles from centre + radius.
        let sprites = |instances: &WebGlBuffer, stride: i32| {
            let vao = vertex_array(&gl)?;
            gl.bind_buffer(Gl::ARRAY_BUFFER, Some(&corners));
            attribute(&gl, 0, 2, 0, 0);
            gl.bind_buffer(Gl::ARRAY_BUFFER, Some(instances));
            attribute(&gl, 1, 3, stride, 0);
            gl.vertex_attrib_divisor(1, 1);
            if stride > 12 {
                attribute(&gl, 2, 1, stride, 12);
                gl.vertex_attrib_divisor(2, 1);
            }
            Ok::<_, String>(vao)
        };
        let sprite_vao = sprites(&centres, 12)?;
        let sphere_vao = sprites(&spheres, 16)?;
        let solid_vao = vertex_array(&gl)?;
        gl.bind_buffer(Gl::ARRAY_BUFFER, Some(&geometry));
        attribute(&gl, 0, 3, 24, 0);
        attribute(&gl, 1, 3, 24, 12);
        gl.bind_vertex_array(None);
        Ok(Self {
            gl,
            sprite,
            solid,
            sprite_vao,
            sphere_vao,
            solid_vao,
            corners,
            centres,
            spheres,
            geometry,
            counts: [0; 3],
            sphere_count: 0,
            built: None,
            room: 0,
        })
    }

    /// The largest drawing buffer side this context takes.
    pub fn max_texture(&self) -> u32 {
        let gl = &self.gl;
        let get = |p| {
            gl.get_parameter(p)
                .ok()
                .and_then(|v| v.as_f64())
                .unwrap_or(2048.0)
        };
        get(Gl::MAX_TEXTURE_SIZE).min(get(Gl::MAX_RENDERBUFFER_SIZE)) as u32
    }

    fn build(&mut self, container: Aabb, obstacles: &[Obstacle]) {
        let built = Built {
            container,
            obstacles: obstacles.to_vec(),
        };
        if self.built.as_ref() == Some(&built) {
            return;
        }
        let (floor, boxes) = host::solids(container, obstacles);
        // Edges carry a zero normal: they are drawn unlit.
        let edges: Vec<f32> = host::tank_edges(container)
            .chunks_exact(3)
            .flat_map(|p| [p[0], p[1], p[2], 0.0, 0.0, 0.0])
            .collect();
        self.counts = [
            floor.vertex_count() as i32,
            boxes.vertex_count() as i32,
            (edges.len() / 6) as i32,
        ];
        let mut all = floor.vertices;
        all.extend(&boxes.vertices);
        all.extend(&edges);
        let spheres: Vec<f32> = host::spheres(obstacles)
            .into_iter()
            .flat_map(|(c, r)| [c.x, c.y, c.z, r])
            .collect();
        self.sphere_count = (spheres.len() / 4) as i32;
        let gl = &self.gl;
        gl.bind_buffer(Gl::ARRAY_BUFFER, Some(&self.geometry));
        upload(gl, &all, Gl::STATIC_DRAW);
        gl.bind_buffer(Gl::ARRAY_BUFFER, Some(&self.spheres));
        upload(gl, &spheres, Gl::STATIC_DRAW);
        self.built = Some(built);
    }

    fn upload_centres(&mut self, centres: &[f32]) {
        let gl = &self.gl;
        gl.bind_buffer(Gl::ARRAY_BUFFER, Some(&self.centres));
        if centres.len() > self.room {
            self.room = centres.len().next_power_of_two();
            gl.buffer_data_with_i32(Gl::ARRAY_BUFFER, (4 * self.room) as i32, Gl::DYNAMIC_DRAW);
        }
        // SAFETY: the view is used at once, before anything can allocate in wasm memory.
        unsafe {
            gl.buffer_sub_data_with_i32_and_array_buffer_view(
                Gl::ARRAY_BUFFER,
                0,
                &js_sys::Float32Array::view(centres),
            );
        }
    }

    /// One frame into the canvas's drawing buffer of `size` pixels.
    pub fn draw(&mut self, size: (u32, u32), frame: &Sprites<'_>) {
        self.build(frame.container, frame.obstacles);
        let view = frame.view.to_cols_array();
        let projection = frame.projection.to_cols_array();
        let light = host::view_light(frame.view);
        let [r, g, b] = host::background();
        let gl = self.gl.clone();
        gl.viewport(0, 0, size.0 as i32, size.1 as i32);
        gl.clear_color(r, g, b, 1.0);
        gl.enable(Gl::DEPTH_TEST);
        gl.depth_func(Gl::LEQUAL);
        gl.clear(Gl::COLOR_BUFFER_BIT | Gl::DEPTH_BUFFER_BIT);

        let p = &self.solid;
        gl.use_program(Some(&p.program));
        gl.uniform_matrix4fv_with_f32_array(p.view.as_ref(), false, &view);
        gl.uniform_matrix4fv_with_f32_array(p.projection.as_ref(), false, &projection);
        gl.uniform3fv_with_f32_array(p.light.as_ref(), &light);
        gl.bind_vertex_array(Some(&self.solid_vao));
        let [floor, boxes, edges] = self.counts;
        gl.uniform1f(p.lit.as_ref(), 1.0);
        gl.uniform3fv_with_f32_array(p.colour.as_ref(), &host::FLOOR);
        gl.draw_arrays(Gl::TRIANGLES, 0, floor);
        gl.uniform3fv_with_f32_array(p.colour.as_ref(), &host::SOLID);
        gl.draw_arrays(Gl::TRIANGLES, floor, boxes);
        gl.uniform1f(p.lit.as_ref(), 0.0);
        gl.uniform3fv_with_f32_array(p.colour.as_ref(), &host::EDGES);
        gl.draw_arrays(Gl::LINES, floor + boxes, edges);

        let p = &self.sprite;
        gl.use_program(Some(&p.program));
        gl.uniform_matrix4fv_with_f32_array(p.view.as_ref(), false, &view);
        gl.uniform_matrix4fv_with_f32_array(p.projection.as_ref(), false, &projection);
        gl.uniform3fv_with_f32_array(p.light.as_ref(), &light);
        let colour = p.colour.clone();
        gl.bind_vertex_array(Some(&self.sphere_vao));
        gl.uniform3fv_with_f32_array(colour.as_ref(), &host::SOLID);
        gl.draw_arrays_instanced(Gl::TRIANGLE_STRIP, 0, 4, self.sphere_count);
        gl.bind_vertex_array(Some(&self.sprite_vao));
        self.upload_centres(bytemuck::cast_slice(frame.positions));
        gl.vertex_attrib1f(2, frame.radius);
        gl.uniform3fv_with_f32_array(colour.as_ref(), &host::WATER);
        gl.draw_arrays_instanced(Gl::TRIANGLE_STRIP, 0, 4, frame.positions.len() as i32);
        gl.bind_vertex_array(None);
    }
}

impl Drop for SpriteRenderer {
    fn drop(&mut self) {
        let gl = &self.gl;
        for b in [&self.corners, &self.centres, &self.spheres, &self.geometry] {
            gl.delete_buffer(Some(b));
        }
        gl.delete_vertex_array(Some(&self.sprite_vao));
        gl.delete_vertex_array(Some(&self.sphere_vao));
        gl.delete_vertex_array(Some(&self.solid_vao));
        gl.delete_program(Some(&self.sprite.program));
        gl.delete_program(Some(&self.solid.program));
    }
}
