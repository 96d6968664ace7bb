//! The scene builder: opening it on the scene's starting layout, edits and drags through the
//! same checks as a file, undo and redo, and playing the result.

use super::AppError;
use super::{App, Edit, EDIT_HEADROOM};
use crate::scene::edit::{drag_change, Builder, Item};
use glam::Vec3;

impl App {
    /// Opens the scene builder on the running scene's starting layout, paused; returns its
    /// items.
    pub fn begin_edit(&mut self) -> Result<Vec<Item>, AppError> {
        self.idle()?;
        let builder = Builder::new(self.scene());
        // The scene's budget bounds a refill; the count can sit below it and grow to it.
        let most = self.sim.particle_count().max(self.settings.particles);
        self.show(
            builder.scene().clone(),
            (f64::from(most) * EDIT_HEADROOM) as usize,
        )?;
        self.paused = true;
        let items = builder.items();
        self.builder = Some(builder);
        Ok(items)
    }

    /// Whether the builder is open.
    pub fn editing(&self) -> bool {
        self.builder.is_some()
    }

    /// The builder's items, and whether undo and redo have anything to step to.
    pub fn edit_state(&self) -> Option<(Vec<Item>, bool, bool)> {
        let b = self.builder.as_ref()?;
        Some((b.items(), b.can_undo(), b.can_redo()))
    }

    /// Applies one builder request and shows the result at once, updating the running
    /// simulation in place; returns what the checks changed, in words.
    pub fn edit(&mut self, edit: Edit) -> Result<Vec<String>, AppError> {
        let aspect_viewport = self.viewport;
        let camera = self.camera;
        let now = self.scene();
        let b = self
            .builder
            .as_mut()
            .ok_or_else(|| AppError::Refused("the scene builder is not open".into()))?;
        // New items go in the tank as the panel has it now.
        b.follow(&now);
        let before = b.clone();
        let refused = |e: crate::scene::edit::EditError| AppError::Refused(e.to_string());
        let changes = match edit {
            Edit::Add(kind) => b.add(kind),
            Edit::Delete(list, index) => b.delete(list, index).map_err(refused)?,
            Edit::Set {
                list,
                index,
                key,
                axis,
                value,
            } => b
                .set_field(list, index, &key, axis, value)
                .map_err(refused)?,
            Edit::Drag {
                list,
                index,
                handle,
                delta,
            } => {
                let at = b
                    .origin(list, index)
                    .ok_or_else(|| {
                        AppError::Refused(format!("there is no item {index} in {list}"))
                    })?
                    .centre;
                let change = drag_change(&camera, aspect_viewport, Vec3::from(at), handle, delta);
                b.drag(list, index, change).map_err(refused)?
            }
            Edit::EndDrag => {
                b.end_drag();
                Vec::new()
            }
            Edit::Undo => {
                b.undo();
                Vec::new()
            }
            Edit::Redo => {
                b.redo();
                Vec::new()
            }
        };
        // The builder owns the items; the tank, parameters and look follow the panel, also
        // after an undo to a scene from before a panel change.
        b.follow(&now);
        if b.scene() == before.scene() {
            return Ok(changes);
        }
        let scene = b.scene().clone();
        let keep = self.sim.capacity() as usize;
        if let Err(e) = self.show(scene, keep) {
            // The simulation still shows the scene before: so must the builder.
            self.builder = Some(before);
            return Err(e);
        }
        Ok(changes)
    }

    /// Closes the builder, keeping the edited scene; `play` runs it.
    pub fn end_edit(&mut self, play: bool) {
        if let Some(mut b) = self.builder.take() {
            b.end_drag();
        }
        self.paused = !play;
    }
}
