//! Which box is which: [`Item`] names a box of the scene by its kind and index, for the
//! selection, the 3D view's picking and dragging, and the messages that point at a box.
//!
//! An index, not a reference: the scene is edited (and replaced by undo) under the selection,
//! so the app checks [`Item::exists`] instead of holding on to a box that may be gone.

use glam::DVec3;
use pickmilp::plan::ObjectRef;
use pickmilp::Scene;
use serde::{Deserialize, Serialize};

/// A box of the scene the user can select and move.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Item {
    /// A gripper (its start position).
    Gripper(usize),
    /// A delivery (its start position).
    Delivery(usize),
    /// A delivery's target (the ghost box).
    Target(usize),
    /// An obstacle.
    Obstacle(usize),
    /// A buffer zone, where a delivery may be set down on its way.
    Buffer(usize),
}

impl Item {
    /// The kind in words, for the inspector.
    pub fn kind_label(self) -> &'static str {
        match self {
            Item::Gripper(_) => "gripper",
            Item::Delivery(_) => "delivery",
            Item::Target(_) => "target",
            Item::Obstacle(_) => "obstacle",
            Item::Buffer(_) => "buffer zone",
        }
    }

    /// Whether the item still exists in `scene`.
    pub fn exists(self, scene: &Scene) -> bool {
        match self {
            Item::Gripper(i) => i < scene.end_effectors.len(),
            Item::Delivery(i) | Item::Target(i) => i < scene.deliveries.len(),
            Item::Obstacle(i) => i < scene.obstacles.len(),
            Item::Buffer(i) => i < scene.buffers.len(),
        }
    }

    /// Every item of `scene`, in drawing order.
    pub fn all(scene: &Scene) -> Vec<Item> {
        let mut items: Vec<Item> = (0..scene.buffers.len()).map(Item::Buffer).collect();
        items.extend((0..scene.obstacles.len()).map(Item::Obstacle));
        for j in 0..scene.deliveries.len() {
            items.push(Item::Target(j));
            items.push(Item::Delivery(j));
        }
        items.extend((0..scene.end_effectors.len()).map(Item::Gripper));
        items
    }

    /// The item a validation error's field path (such as `deliveries[1].target`) is about.
    pub fn from_field(field: &str) -> Option<Item> {
        let (list, rest) = field.split_once('[')?;
        let (index, rest) = rest.split_once(']')?;
        let index: usize = index.parse().ok()?;
        Some(match list {
            "end_effectors" => Item::Gripper(index),
            "deliveries" if rest.starts_with(".target") => Item::Target(index),
            "deliveries" => Item::Delivery(index),
            "obstacles" => Item::Obstacle(index),
            "buffers" => Item::Buffer(index),
            _ => return None,
        })
    }

    /// The box a "why no plan" reason names.
    pub fn from_object(object: ObjectRef) -> Item {
        match object {
            ObjectRef::EndEffector(i) => Item::Gripper(i),
            ObjectRef::Delivery(j) => Item::Delivery(j),
            ObjectRef::Obstacle(k) => Item::Obstacle(k),
        }
    }

    /// The item's name as the scene spells it (a target is named after its delivery).
    pub fn name(self, scene: &Scene) -> String {
        match self {
            Item::Gripper(i) => scene.end_effectors.get(i).map(|e| e.name.clone()),
            Item::Delivery(i) => scene.deliveries.get(i).map(|d| d.name.clone()),
            Item::Target(i) => scene
                .deliveries
                .get(i)
                .map(|d| format!("{} target", d.name)),
            Item::Obstacle(i) => scene.obstacles.get(i).map(|o| o.name.clone()),
            Item::Buffer(i) => scene.buffers.get(i).map(|o| o.name.clone()),
        }
        .unwrap_or_default()
    }

    /// Centre and full size of the item's box (m), if it exists.
    pub fn bounds(self, scene: &Scene) -> Option<(DVec3, DVec3)> {
        Some(match self {
            Item::Gripper(i) => scene.end_effectors.get(i).map(|e| (e.start, e.size))?,
            Item::Delivery(i) => scene.deliveries.get(i).map(|d| (d.start, d.size))?,
            Item::Target(i) => scene.deliveries.get(i).map(|d| (d.target, d.size))?,
            Item::Obstacle(i) => scene.obstacles.get(i).map(|o| (o.center, o.size))?,
            Item::Buffer(i) => scene.buffers.get(i).map(|o| (o.center, o.size))?,
        })
    }

    /// Moves the item's centre to `center` (m).
    pub fn set_center(self, scene: &mut Scene, center: DVec3) {
        match self {
            Item::Gripper(i) => {
                if let Some(e) = scene.end_effectors.get_mut(i) {
                    e.start = center;
                }
            }
            Item::Delivery(i) => {
                if let Some(d) = scene.deliveries.get_mut(i) {
                    d.start = center;
                }
            }
            Item::Target(i) => {
                if let Some(d) = scene.deliveries.get_mut(i) {
                    d.target = center;
                }
            }
            Item::Obstacle(i) => {
                if let Some(o) = scene.obstacles.get_mut(i) {
                    o.center = center;
                }
            }
            Item::Buffer(i) => {
                if let Some(o) = scene.buffers.get_mut(i) {
                    o.center = center;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_paths_name_items() {
        assert_eq!(
            Item::from_field("deliveries[1].size"),
            Some(Item::Delivery(1))
        );
        assert_eq!(
            Item::from_field("deliveries[0].target"),
            Some(Item::Target(0))
        );
        assert_eq!(
            Item::from_field("obstacles[2].center"),
            Some(Item::Obstacle(2))
        );
        assert_eq!(Item::from_field("end_effectors[0]"), Some(Item::Gripper(0)));
        assert_eq!(Item::from_field("buffers[1].center"), Some(Item::Buffer(1)));
        assert_eq!(Item::from_field("planning.steps"), None);
    }
}
