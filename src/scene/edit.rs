//! The scene builder's data model: the items of a scene (water boxes and balls, obstacles,
//! nozzles), the edits a user makes to them, the limits of each field, and undo/redo. Every
//! edit goes through the same checks as an imported file ([`super::share::check`]); the page
//! keeps only the DOM and the drag handles.

use super::limits::{EXTENT, RADIUS};
use super::share;
use super::spec::{BoxSpec, Scene, SphereSpec};
use crate::render::camera::OrbitCamera;
use crate::settings::{named, shortest, Range, SettingError};
use crate::sim::emitter::Emitter;
use crate::sim::Obstacle;
use glam::{Vec2, Vec3};
use serde::Serialize;

named! {
    /// Which list of the scene an item is in.
    pub enum List("item list", default Fluid) {
        Fluid => "fluid",
        FluidSpheres => "fluid_spheres",
        Obstacles => "obstacles",
        Emitters => "emitters",
    }
}

named! {
    /// What the builder can add.
    pub enum NewItem("item kind", default WaterBox) {
        WaterBox => "fluid",
        WaterBall => "fluid_spheres",
        Block => "box",
        Rock => "sphere",
        Nozzle => "emitters",
    }
}

named! {
    /// The three handles of an item: across the floor, up and down, and size.
    pub enum Handle("handle", default Move) {
        Move => "move",
        Lift => "lift",
        Size => "size",
    }
}

/// Most edits undo remembers.
pub const HISTORY: usize = 100;
/// Pixels of drag that double an item's size.
const SIZE_DRAG_PX: f32 = 150.0;
/// Smallest size factor one drag applies.
const MIN_SCALE: f32 = 0.1;

/// One item as the page lists it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Item {
    pub list: &'static str,
    pub index: usize,
    /// "Water box 1", "Rock 2", …
    pub name: String,
    /// Where its handles go, m.
    pub centre: [f32; 3],
    pub fields: Vec<Field>,
}

/// One number of an item, with the range an edit may give it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Field {
    pub label: String,
    pub key: &'static str,
    /// 0, 1 or 2 for a vector's component.
    pub axis: Option<usize>,
    pub value: f64,
    pub min: f64,
    pub max: f64,
}

/// Why an edit was refused; nothing changes when one is.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EditError {
    #[error("there is no item {index} in {list}")]
    NoItem { list: &'static str, index: usize },
    #[error("{0} has no field called \"{1}\"")]
    NoField(String, String),
    #[error("{0}")]
    Setting(#[from] SettingError),
}

/// A scene being edited, and its history.
#[derive(Clone, Debug)]
pub struct Builder {
    scene: Scene,
    undo: Vec<Scene>,
    redo: Vec<Scene>,
    /// The scene as it was when the current drag began.
    drag_start: Option<Scene>,
}

fn centre(min: [f32; 3], max: [f32; 3]) -> [f32; 3] {
    std::array::from_fn(|k| 0.5 * (min[k] + max[k]))
}

impl Builder {
    pub fn new(scene: Scene) -> Self {
        Self {
            scene,
            undo: Vec::new(),
            redo: Vec::new(),
            drag_start: None,
        }
    }

    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Takes everything but the items (the tank, parameters, look, camera) from `scene`,
    /// outside history: what the builder owns is its items.
    pub fn follow(&mut self, scene: &Scene) {
        let mine = std::mem::replace(&mut self.scene, scene.clone());
        self.scene.fluid = mine.fluid;
        self.scene.fluid_spheres = mine.fluid_spheres;
        self.scene.obstacles = mine.obstacles;
        self.scene.emitters = mine.emitters;
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Every item, in list order.
    pub fn items(&self) -> Vec<Item> {
        items_of(&self.scene)
    }

    /// The item as it stood when the current drag began (now, if none is under way).
    pub fn origin(&self, list: List, index: usize) -> Option<Item> {
        items_of(self.drag_start.as_ref().unwrap_or(&self.scene))
            .into_iter()
            .find(|i| i.list == list.name() && i.index == index)
    }

    /// Adds an item of `kind` in the middle of the tank.
    pub fn add(&mut self, kind: NewItem) -> Vec<String> {
        let t = self.scene.container;
        let c = centre(t.min, t.max);
        let floor = t.min[1];
        let h = t.max[1] - floor;
        self.edit(|s| match kind {
            NewItem::WaterBox => s.fluid.push(BoxSpec {
                min: [c[0] - 0.1, floor, c[2] - 0.1],
                max: [c[0] + 0.1, floor + 0.2, c[2] + 0.1],
            }),
            NewItem::WaterBall => s.fluid_spheres.push(SphereSpec {
                centre: [c[0], floor + 0.6 * h, c[2]],
                radius: 0.08,
            }),
            NewItem::Block => s.obstacles.push(Obstacle::Box {
                min: Vec3::new(c[0] - 0.05, floor, c[2] - 0.05),
                max: Vec3::new(c[0] + 0.05, floor + 0.1, c[2] + 0.05),
            }),
            NewItem::Rock => s.obstacles.push(Obstacle::Sphere {
                centre: Vec3::new(c[0], floor + 0.05, c[2]),
                radius: 0.07,
            }),
            NewItem::Nozzle => s.emitters.push(Emitter {
                position: [c[0], floor + 0.9 * h, c[2]],
                direction: [0.0, -1.0, 0.0],
                rate: 1500.0,
                speed: 1.5,
                radius: 0.03,
            }),
        })
    }

    pub fn delete(&mut self, list: List, index: usize) -> Result<Vec<String>, EditError> {
        self.item(list, index)?;
        Ok(self.edit(|s| match list {
            List::Fluid => drop(s.fluid.remove(index)),
            List::FluidSpheres => drop(s.fluid_spheres.remove(index)),
            List::Obstacles => drop(s.obstacles.remove(index)),
            List::Emitters => drop(s.emitters.remove(index)),
        }))
    }

    /// Sets one field of an item (`axis` for a vector's component).
    pub fn set_field(
        &mut self,
        list: List,
        index: usize,
        key: &str,
        axis: Option<usize>,
        value: f64,
    ) -> Result<Vec<String>, EditError> {
        let item = self.item(list, index)?;
        let field = item
            .fields
            .iter()
            .find(|f| f.key == key && f.axis == axis)
            .ok_or_else(|| EditError::NoField(item.name.clone(), key.into()))?;
        let v = crate::settings::Value::Number(value).number(key)?;
        let v = v.clamp(field.min, field.max) as f32;
        let mut next = self.scene.clone();
        set(&mut next, list, index, key, axis, v);
        Ok(self.commit(next))
    }

    /// Moves or resizes an item for a drag in progress, from where it stood when the drag
    /// began; history gets one entry when [`Self::end_drag`] ends it.
    pub fn drag(
        &mut self,
        list: List,
        index: usize,
        change: Change,
    ) -> Result<Vec<String>, EditError> {
        self.item(list, index)?;
        let mut next = self
            .drag_start
            .get_or_insert_with(|| self.scene.clone())
            .clone();
        apply(&mut next, list, index, change);
        let checked = share::check(&next);
        self.scene = checked.scene;
        Ok(checked.changes)
    }

    /// Ends a drag: the item stays where it was dragged, as one step of history.
    pub fn end_drag(&mut self) {
        if let Some(start) = self.drag_start.take() {
            if start != self.scene {
                self.remember(start);
            }
        }
    }

    pub fn undo(&mut self) -> bool {
        self.end_drag();
        travel(&mut self.undo, &mut self.redo, &mut self.scene)
    }

    pub fn redo(&mut self) -> bool {
        self.end_drag();
        travel(&mut self.redo, &mut self.undo, &mut self.scene)
    }

    fn item(&self, list: List, index: usize) -> Result<Item, EditError> {
        self.items()
            .into_iter()
            .find(|i| i.list == list.name() && i.index == index)
            .ok_or(EditError::NoItem {
                list: list.name(),
                index,
            })
    }

    fn edit(&mut self, f: impl FnOnce(&mut Scene)) -> Vec<String> {
        let mut next = self.scene.clone();
        f(&mut next);
        self.commit(next)
    }

    /// Checks `next` as an imported file would be, and makes it the scene.
    fn commit(&mut self, next: Scene) -> Vec<String> {
        self.end_drag();
        let checked = share::check(&next);
        let before = std::mem::replace(&mut self.scene, checked.scene);
        if before != self.scene {
            self.remember(before);
        }
        checked.changes
    }

    fn remember(&mut self, before: Scene) {
        self.undo.push(before);
        if self.undo.len() > HISTORY {
            self.undo.remove(0);
        }
        self.redo.clear();
    }
}

/// Moves `scene` to the last of `from`, keeping where it was on `to`.
fn travel(from: &mut Vec<Scene>, to: &mut Vec<Scene>, scene: &mut Scene) -> bool {
    match from.pop() {
        Some(s) => {
            to.push(std::mem::replace(scene, s));
            true
        }
        None => false,
    }
}

/// How a drag changes an item.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Change {
    Move(Vec3),
    Scale(f32),
}

/// The change a drag of `delta` CSS pixels on `handle` of an item at `at` makes, seen by
/// `camera` on a canvas of `viewport` CSS pixels: ✥ moves it across the floor under the
/// finger, ↕ raises or lowers it, ⤢ grows it rightward and shrinks it leftward.
pub fn drag_change(
    camera: &OrbitCamera,
    viewport: Vec2,
    at: Vec3,
    handle: Handle,
    delta: Vec2,
) -> Change {
    let aspect = viewport.x / viewport.y.max(1.0);
    let px = |p: Vec3| {
        camera
            .project(p, aspect)
            .map(|ndc| crate::render::camera::from_ndc(ndc, viewport))
    };
    // Screen pixels per metre along each world axis at the item.
    let step = 0.05;
    let axis = |k: usize| match (px(at), px(at + Vec3::AXES[k] * step)) {
        (Some(a), Some(b)) => (b - a) / step,
        _ => Vec2::ZERO,
    };
    match handle {
        Handle::Move => {
            let (ax, az) = (axis(0), axis(2));
            let det = ax.x * az.y - az.x * ax.y;
            if det.abs() < 1e-6 {
                return Change::Move(Vec3::ZERO);
            }
            let a = (delta.x * az.y - az.x * delta.y) / det;
            let b = (ax.x * delta.y - delta.x * ax.y) / det;
            Change::Move(Vec3::new(a, 0.0, b))
        }
        Handle::Lift => {
            let ay = axis(1);
            let len2 = ay.length_squared();
            if len2 < 1e-6 {
                return Change::Move(Vec3::ZERO);
            }
            Change::Move(Vec3::new(0.0, delta.dot(ay) / len2, 0.0))
        }
        Handle::Size => Change::Scale((1.0 + delta.x / SIZE_DRAG_PX).max(MIN_SCALE)),
    }
}

/// Every item of `s`, in list order.
fn items_of(s: &Scene) -> Vec<Item> {
    let mut out = Vec::new();
    for (i, b) in s.fluid.iter().enumerate() {
        out.push(box_item(List::Fluid, i, format!("Water box {}", i + 1), b));
    }
    for (i, b) in s.fluid_spheres.iter().enumerate() {
        out.push(ball_item(
            List::FluidSpheres,
            i,
            format!("Water ball {}", i + 1),
            b.centre,
            b.radius,
        ));
    }
    for (i, o) in s.obstacles.iter().enumerate() {
        out.push(match *o {
            Obstacle::Box { min, max } => box_item(
                List::Obstacles,
                i,
                format!("Block {}", i + 1),
                &BoxSpec {
                    min: min.to_array(),
                    max: max.to_array(),
                },
            ),
            Obstacle::Sphere { centre, radius } => ball_item(
                List::Obstacles,
                i,
                format!("Rock {}", i + 1),
                centre.to_array(),
                radius,
            ),
        });
    }
    for (i, e) in s.emitters.iter().enumerate() {
        let mut fields = vector("at", "position", e.position, EXTENT);
        fields.extend(vector(
            "dir",
            "direction",
            e.direction,
            Range::new(-1.0, 1.0),
        ));
        fields.push(scalar("rate /s", "rate", e.rate, Emitter::RATE));
        fields.push(scalar("speed m/s", "speed", e.speed, Emitter::SPEED));
        fields.push(scalar("radius m", "radius", e.radius, Emitter::RADIUS));
        out.push(Item {
            list: List::Emitters.name(),
            index: i,
            name: format!("Nozzle {}", i + 1),
            centre: e.position,
            fields,
        });
    }
    out
}

fn vector(label: &str, key: &'static str, v: [f32; 3], range: Range) -> Vec<Field> {
    (0..3)
        .map(|k| Field {
            label: format!("{label} {}", ["x", "y", "z"][k]),
            key,
            axis: Some(k),
            value: shortest(v[k]),
            min: range.min,
            max: range.max,
        })
        .collect()
}

fn scalar(label: &str, key: &'static str, v: f32, range: Range) -> Field {
    Field {
        label: label.into(),
        key,
        axis: None,
        value: shortest(v),
        min: range.min,
        max: range.max,
    }
}

fn box_item(list: List, index: usize, name: String, b: &BoxSpec) -> Item {
    let mut fields = vector("min", "min", b.min, EXTENT);
    fields.extend(vector("max", "max", b.max, EXTENT));
    Item {
        list: list.name(),
        index,
        name,
        centre: centre(b.min, b.max),
        fields,
    }
}

fn ball_item(list: List, index: usize, name: String, c: [f32; 3], radius: f32) -> Item {
    let mut fields = vector("centre", "centre", c, EXTENT);
    fields.push(scalar("radius m", "radius", radius, RADIUS));
    Item {
        list: list.name(),
        index,
        name,
        centre: c,
        fields,
    }
}

/// The item's box, ball or nozzle as mutable parts: (min, max) or (centre, radius).
enum Shape<'a> {
    Box(&'a mut [f32; 3], &'a mut [f32; 3]),
    Ball(&'a mut [f32; 3], &'a mut f32),
    Nozzle(&'a mut Emitter),
}

/// Runs `f` on the item's shape, if there is such an item; obstacles are edited as arrays
/// and written back.
fn with_shape(s: &mut Scene, list: List, index: usize, f: impl FnOnce(Shape<'_>)) {
    match list {
        List::Fluid => {
            if let Some(b) = s.fluid.get_mut(index) {
                f(Shape::Box(&mut b.min, &mut b.max));
            }
        }
        List::FluidSpheres => {
            if let Some(b) = s.fluid_spheres.get_mut(index) {
                f(Shape::Ball(&mut b.centre, &mut b.radius));
            }
        }
        List::Emitters => {
            if let Some(e) = s.emitters.get_mut(index) {
                f(Shape::Nozzle(e));
            }
        }
        List::Obstacles => match s.obstacles.get_mut(index) {
            Some(Obstacle::Box { min, max }) => {
                let (mut a, mut b) = (min.to_array(), max.to_array());
                f(Shape::Box(&mut a, &mut b));
                (*min, *max) = (Vec3::from(a), Vec3::from(b));
            }
            Some(Obstacle::Sphere { centre, radius }) => {
                let mut c = centre.to_array();
                f(Shape::Ball(&mut c, radius));
                *centre = Vec3::from(c);
            }
            None => {}
        },
    }
}

fn set(s: &mut Scene, list: List, index: usize, key: &str, axis: Option<usize>, v: f32) {
    with_shape(s, list, index, |sh| match (sh, key, axis) {
        (Shape::Box(min, _), "min", Some(k)) => min[k] = v,
        (Shape::Box(_, max), "max", Some(k)) => max[k] = v,
        (Shape::Ball(c, _), "centre", Some(k)) => c[k] = v,
        (Shape::Ball(_, r), "radius", None) => *r = v,
        (Shape::Nozzle(e), "position", Some(k)) => e.position[k] = v,
        (Shape::Nozzle(e), "direction", Some(k)) => e.direction[k] = v,
        (Shape::Nozzle(e), "rate", None) => e.rate = v,
        (Shape::Nozzle(e), "speed", None) => e.speed = v,
        (Shape::Nozzle(e), "radius", None) => e.radius = v,
        _ => {}
    });
}

fn apply(s: &mut Scene, list: List, index: usize, change: Change) {
    let add = |p: &mut [f32; 3], d: Vec3| *p = (Vec3::from(*p) + d).to_array();
    with_shape(s, list, index, |sh| match (sh, change) {
        (Shape::Box(min, max), Change::Move(d)) => {
            add(min, d);
            add(max, d);
        }
        (Shape::Ball(c, _), Change::Move(d)) => add(c, d),
        (Shape::Nozzle(e), Change::Move(d)) => add(&mut e.position, d),
        (Shape::Box(min, max), Change::Scale(f)) => {
            let c = Vec3::from(centre(*min, *max));
            *min = (c + (Vec3::from(*min) - c) * f).to_array();
            *max = (c + (Vec3::from(*max) - c) * f).to_array();
        }
        (Shape::Ball(_, r), Change::Scale(f)) => *r *= f,
        (Shape::Nozzle(e), Change::Scale(f)) => e.radius *= f,
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pool() -> Builder {
        Builder::new(super::super::preset("pool").unwrap())
    }

    #[test]
    fn items_are_listed_with_their_fields_and_limits() {
        let mut b = pool();
        b.add(NewItem::Rock);
        b.add(NewItem::Nozzle);
        let items = b.items();
        let names: Vec<_> = items.iter().map(|i| i.name.as_str()).collect();
        assert_eq!(names, ["Water box 1", "Rock 1", "Nozzle 1"]);
        let rock = &items[1];
        let radius = rock.fields.iter().find(|f| f.key == "radius").unwrap();
        assert_eq!((radius.min, radius.max), (RADIUS.min, RADIUS.max));
        let rate = items[2].fields.iter().find(|f| f.key == "rate").unwrap();
        assert_eq!(rate.max, Emitter::RATE.max);
    }

    #[test]
    fn edits_are_checked_like_a_file_and_undo_and_redo_step_through_them() {
        let mut b = pool();
        let start = b.scene().clone();
        b.add(NewItem::WaterBall);
        // A radius beyond the limits is clamped, as an imported file's would be.
        b.set_field(List::FluidSpheres, 0, "radius", None, 1e9)
            .unwrap();
        assert_eq!(b.scene().fluid_spheres[0].radius, RADIUS.max as f32);
        b.set_field(List::FluidSpheres, 0, "radius", None, 0.001)
            .unwrap();
        assert_eq!(b.scene().fluid_spheres[0].radius, RADIUS.min as f32);
        assert!(b
            .set_field(List::FluidSpheres, 0, "radius", None, f64::NAN)
            .is_err());
        assert!(b
            .set_field(List::FluidSpheres, 3, "radius", None, 0.1)
            .is_err());
        assert!(b
            .set_field(List::FluidSpheres, 0, "colour", None, 0.1)
            .is_err());
        assert!(share::within_limits(b.scene()));
        assert!(b.undo() && b.undo() && b.undo());
        assert_eq!(b.scene(), &start);
        assert!(!b.undo());
        assert!(b.redo());
        assert_eq!(b.scene().fluid_spheres.len(), 1);
        b.delete(List::FluidSpheres, 0).unwrap();
        assert!(b.scene().fluid_spheres.is_empty());
        assert!(!b.can_redo(), "a new edit clears redo");
    }

    #[test]
    fn a_drag_is_one_step_of_history_measured_from_where_it_began() {
        let mut b = pool();
        b.add(NewItem::Rock);
        let before = b.scene().clone();
        for i in 1..=5 {
            b.drag(List::Obstacles, 0, Change::Move(Vec3::X * 0.01 * i as f32))
                .unwrap();
        }
        let Obstacle::Sphere { centre, .. } = b.scene().obstacles[0] else {
            panic!("a rock is a sphere");
        };
        let Obstacle::Sphere { centre: was, .. } = before.obstacles[0] else {
            panic!("a rock is a sphere");
        };
        assert!(
            (centre.x - was.x - 0.05).abs() < 1e-6,
            "{centre} from {was}"
        );
        b.end_drag();
        assert!(b.undo());
        assert_eq!(b.scene(), &before);
    }

    #[test]
    fn a_drag_to_the_right_moves_an_item_right_on_screen() {
        let b = pool();
        let tank = b.scene().container.aabb();
        let viewport = Vec2::new(800.0, 600.0);
        let camera = OrbitCamera::framing(tank, 800.0 / 600.0);
        let at = tank.center();
        let Change::Move(d) =
            drag_change(&camera, viewport, at, Handle::Move, Vec2::new(60.0, 0.0))
        else {
            panic!("a move handle moves");
        };
        assert_eq!(d.y, 0.0, "a floor drag keeps the height");
        let screen = |p: Vec3| {
            crate::render::camera::from_ndc(camera.project(p, 800.0 / 600.0).unwrap(), viewport)
        };
        let moved = screen(at + d) - screen(at);
        // Linear in the drag, so a little off under perspective.
        assert!(
            (moved.x - 60.0).abs() < 3.0 && moved.y.abs() < 1.0,
            "{moved}"
        );
        let Change::Move(up) =
            drag_change(&camera, viewport, at, Handle::Lift, Vec2::new(0.0, -40.0))
        else {
            panic!("a lift handle moves");
        };
        assert!(up.y > 0.0 && up.x == 0.0 && up.z == 0.0, "{up}");
        assert_eq!(
            drag_change(&camera, viewport, at, Handle::Size, Vec2::new(-1e4, 0.0)),
            Change::Scale(MIN_SCALE)
        );
    }
}
