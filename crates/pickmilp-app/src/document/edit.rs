//! Editing the scene's boxes: adding a box of a kind, duplicating one, deleting one.
//!
//! A new box goes where it keeps the scene valid, if there is such a place, nearest the
//! workspace centre: a click on "Add" should not leave the user with an error to fix.

use glam::DVec3;
use pickmilp::scene::{Buffer, Delivery, EndEffector, Obstacle};
use pickmilp::Scene;

use super::Item;

/// Spacing of the positions tried when placing a new box (m).
const PLACEMENT_STEP_M: f64 = 0.05;

/// What the "Add" menu can add.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NewItem {
    /// A gripper.
    Gripper,
    /// A delivery with its target.
    Delivery,
    /// An obstacle.
    Obstacle,
    /// A buffer zone on the table.
    Buffer,
}

/// Size of a new buffer zone (m): room for one of the bundled scenes' 5 cm boxes with a
/// margin, and a thin slab on the table.
const NEW_BUFFER_SIZE_M: DVec3 = DVec3::new(0.08, 0.08, 0.01);

/// Adds a box of `kind` where it does not make the scene invalid, if there is such a place;
/// returns the new item. Falls back to the workspace centre (then the validator says what is
/// wrong, and the user moves it).
pub fn add(scene: &mut Scene, kind: NewItem) -> Item {
    let n = |prefix: &str, count: usize| format!("{prefix}{}", count + 1);
    let item = match kind {
        NewItem::Gripper => {
            let name = n("gripper ", scene.end_effectors.len());
            let template = scene.end_effectors.first().cloned().unwrap_or(EndEffector {
                name: String::new(),
                size: DVec3::splat(0.04),
                start: DVec3::ZERO,
                max_speed: DVec3::new(0.4, 0.2, 0.2),
            });
            scene.end_effectors.push(EndEffector { name, ..template });
            Item::Gripper(scene.end_effectors.len() - 1)
        }
        NewItem::Delivery => {
            let name = delivery_name(scene);
            let template = scene.deliveries.first().cloned().unwrap_or(Delivery {
                name: String::new(),
                size: DVec3::splat(0.05),
                start: DVec3::ZERO,
                target: DVec3::ZERO,
                margin: DVec3::new(0.0, 0.0, 0.02),
            });
            scene.deliveries.push(Delivery { name, ..template });
            Item::Delivery(scene.deliveries.len() - 1)
        }
        NewItem::Obstacle => {
            let name = n("obstacle ", scene.obstacles.len());
            scene.obstacles.push(Obstacle {
                name,
                center: DVec3::ZERO,
                size: DVec3::new(0.05, 0.05, 0.1),
            });
            Item::Obstacle(scene.obstacles.len() - 1)
        }
        NewItem::Buffer => {
            let name = n("buffer ", scene.buffers.len());
            // As large as the largest delivery's footprint needs, so that every one fits.
            let room = scene.deliveries.iter().fold(NEW_BUFFER_SIZE_M, |s, d| {
                s.max(DVec3::new(d.size.x + 0.03, d.size.y + 0.03, s.z))
            });
            scene.buffers.push(Buffer {
                name,
                center: DVec3::ZERO,
                size: room,
            });
            Item::Buffer(scene.buffers.len() - 1)
        }
    };
    place_free(scene, item);
    if let Item::Delivery(j) = item {
        place_free(scene, Item::Target(j));
    }
    item
}

/// A delivery name not yet used: A, B, … Z, then D27, D28, …
fn delivery_name(scene: &Scene) -> String {
    (b'A'..=b'Z')
        .map(|c| (c as char).to_string())
        .chain((27..).map(|k| format!("D{k}")))
        .find(|name| scene.deliveries.iter().all(|d| &d.name != name))
        .unwrap_or_default()
}

/// Puts `item` at the first grid position (resting on the table for deliveries, targets and
/// obstacles; mid-height for grippers) where the scene validates.
fn place_free(scene: &mut Scene, item: Item) {
    let Some((_, size)) = item.bounds(scene) else {
        return;
    };
    let (min, max) = (scene.workspace.min, scene.workspace.max);
    let z = match item {
        Item::Gripper(_) => (min.z + max.z) * 0.5,
        _ => min.z + size.z * 0.5,
    };
    let centre = (min + max) * 0.5;
    let mut candidates = Vec::new();
    let mut x = min.x + size.x * 0.5;
    while x <= max.x - size.x * 0.5 {
        let mut y = min.y + size.y * 0.5;
        while y <= max.y - size.y * 0.5 {
            candidates.push(DVec3::new(x, y, z));
            y += PLACEMENT_STEP_M;
        }
        x += PLACEMENT_STEP_M;
    }
    // Nearest to the centre first: new boxes appear where the user looks.
    candidates.sort_by(|a, b| {
        let da = (a.truncate() - centre.truncate()).length_squared();
        let db = (b.truncate() - centre.truncate()).length_squared();
        da.total_cmp(&db)
    });
    // A target on a start (its own, or another's) is valid but means "leave it there": a
    // new target goes where no box starts, unless there is no such place.
    let on_a_start = |scene: &Scene, c: DVec3| {
        scene.deliveries.iter().any(|d| {
            let reach = 0.5 * (d.size + size);
            ((d.start - c).abs().truncate())
                .cmplt(reach.truncate())
                .all()
        })
    };
    let is_target = matches!(item, Item::Target(_));
    for pass_on_starts in [false, true] {
        if pass_on_starts && !is_target {
            break;
        }
        for c in &candidates {
            if is_target && !pass_on_starts && on_a_start(scene, *c) {
                continue;
            }
            item.set_center(scene, *c);
            if let Item::Delivery(j) = item {
                // The target moves along while the start is placed, then gets its own place.
                Item::Target(j).set_center(scene, *c);
            }
            if scene.validate().is_ok() {
                return;
            }
        }
    }
    item.set_center(scene, DVec3::new(centre.x, centre.y, z));
}

/// Copies `item` (a delivery with its target) next to the original; returns the copy.
pub fn duplicate(scene: &mut Scene, item: Item) -> Option<Item> {
    let copy = match item {
        Item::Gripper(i) => {
            let mut e = scene.end_effectors.get(i)?.clone();
            e.name = format!("{} copy", e.name);
            scene.end_effectors.push(e);
            Item::Gripper(scene.end_effectors.len() - 1)
        }
        Item::Delivery(i) | Item::Target(i) => {
            let mut d = scene.deliveries.get(i)?.clone();
            d.name = delivery_name(scene);
            scene.deliveries.push(d);
            Item::Delivery(scene.deliveries.len() - 1)
        }
        Item::Obstacle(i) => {
            let mut o = scene.obstacles.get(i)?.clone();
            o.name = format!("{} copy", o.name);
            scene.obstacles.push(o);
            Item::Obstacle(scene.obstacles.len() - 1)
        }
        Item::Buffer(i) => {
            let mut o = scene.buffers.get(i)?.clone();
            o.name = format!("{} copy", o.name);
            scene.buffers.push(o);
            Item::Buffer(scene.buffers.len() - 1)
        }
    };
    place_free(scene, copy);
    if let (Item::Delivery(j), Item::Delivery(i) | Item::Target(i)) = (copy, item) {
        // The copy's target keeps the original's offset from its start where that is free
        // (a row of copies keeps its pattern); elsewhere it gets a place of its own.
        let offset = scene.deliveries[i].target - scene.deliveries[i].start;
        let at = scene.deliveries[j].start + offset;
        Item::Target(j).set_center(scene, at);
        if offset.truncate().length() < 1e-9 || scene.validate().is_err() {
            place_free(scene, Item::Target(j));
        }
    }
    Some(copy)
}

/// Removes `item` (a target removes its delivery).
pub fn delete(scene: &mut Scene, item: Item) {
    match item {
        Item::Gripper(i) if i < scene.end_effectors.len() => {
            scene.end_effectors.remove(i);
        }
        Item::Delivery(i) | Item::Target(i) if i < scene.deliveries.len() => {
            scene.deliveries.remove(i);
        }
        Item::Obstacle(i) if i < scene.obstacles.len() => {
            scene.obstacles.remove(i);
        }
        Item::Buffer(i) if i < scene.buffers.len() => {
            scene.buffers.remove(i);
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene() -> Scene {
        pickmilp::scene::presets::default_scene()
    }

    #[test]
    fn added_boxes_keep_the_scene_valid() {
        let mut s = scene();
        for kind in [
            NewItem::Obstacle,
            NewItem::Delivery,
            NewItem::Gripper,
            NewItem::Buffer,
        ] {
            let item = add(&mut s, kind);
            assert!(item.exists(&s));
            assert_eq!(s.validate(), Ok(()), "after adding {kind:?}");
        }
        let copy = duplicate(&mut s, Item::Delivery(0)).expect("exists");
        assert_eq!(s.validate(), Ok(()), "after duplicating into {copy:?}");
    }

    /// Whether delivery `j`'s target box overlaps its own start box in plan view.
    fn target_on_its_start(s: &Scene, j: usize) -> bool {
        let d = &s.deliveries[j];
        (d.target - d.start)
            .abs()
            .truncate()
            .cmplt(d.size.truncate())
            .all()
    }

    #[test]
    fn new_and_duplicated_deliveries_get_a_target_away_from_their_start() {
        let mut s = scene();
        let Item::Delivery(new) = add(&mut s, NewItem::Delivery) else {
            panic!("a delivery");
        };
        assert!(!target_on_its_start(&s, new), "{:?}", s.deliveries[new]);
        let Some(Item::Delivery(copy)) = duplicate(&mut s, Item::Delivery(0)) else {
            panic!("a delivery");
        };
        assert!(!target_on_its_start(&s, copy), "{:?}", s.deliveries[copy]);
        assert_eq!(s.validate(), Ok(()));
        // On an open table the copy keeps the original's start-to-target offset.
        let mut open = scene();
        open.obstacles.clear();
        open.deliveries.truncate(1);
        let d = &mut open.deliveries[0];
        (d.start.x, d.start.y, d.target.x, d.target.y) = (0.1, -0.1, 0.1, 0.1);
        assert_eq!(open.validate(), Ok(()));
        let Some(Item::Delivery(copy)) = duplicate(&mut open, Item::Delivery(0)) else {
            panic!("a delivery");
        };
        let offset = |j: usize| open.deliveries[j].target - open.deliveries[j].start;
        assert!(
            (offset(copy) - offset(0)).length() < 1e-9,
            "{:?}",
            open.deliveries[copy]
        );
        assert_eq!(open.validate(), Ok(()));
    }
}
