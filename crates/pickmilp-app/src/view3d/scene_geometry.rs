//! What the 3D view draws for a scene: the table and its grid, the obstacles, the deliveries
//! with their ghost targets, the grippers (where the playhead puts them) and the
//! formulation's collision-free regions, as [`Geometry`] for the wgpu renderer.
//!
//! Separate from the drawing primitives ([`super::geometry`]) and from the GPU
//! ([`super::render`]), so that what the user sees is built in one place and can be checked
//! without a GPU.

use glam::DVec3;
use pickmilp::formulation::{Formulation, PairKind};
use pickmilp::Scene;

use super::geometry::{palette, with_alpha, Geometry, Rgba, GHOST_ALPHA};
use super::{Frame, Overlay, ViewOptions, GRID_M};
use crate::document::Item;

/// Spacing of a buffer zone's hatch lines (m).
const HATCH_SPACING_M: f64 = 0.01;
/// Opacity of a buffer zone's box.
const BUFFER_ALPHA: f32 = 0.22;

/// Table grid lines every this many grid steps.
const TABLE_GRID_EVERY: f64 = 5.0;
/// Thickness of the table plate under the workspace (m).
const TABLE_THICKNESS_M: f64 = 0.01;
/// Outline of a box that is not selected.
const OUTLINE: Rgba = [0.1, 0.1, 0.12, 0.9];

/// Everything drawn by wgpu this frame.
pub fn build_geometry(
    scene: &Scene,
    options: &ViewOptions,
    selection: Option<Item>,
    hovered: Option<Item>,
    overlay: &Overlay<'_>,
) -> Geometry {
    let mut g = Geometry::default();
    let look = Look {
        selection,
        hovered,
        overlay,
    };
    table(&mut g, scene);
    buffers(&mut g, scene, &look);
    obstacles(&mut g, scene, &look);
    deliveries(&mut g, scene, &look);
    grippers(&mut g, scene, &look);
    // Regions on: the selected box's (or every pair's); off, only those the Formulation tab
    // points at while a group is hovered, so that its explanation is seen either way.
    if let Some(f) = overlay.formulation {
        let shown = RegionsShown {
            all: options.show_regions && options.all_regions,
            of_selection: options.show_regions,
        };
        regions(&mut g, scene, f, shown, &look);
    }
    g
}

/// How a box looks: selected, hovered, pointed at by a panel or named by a problem.
struct Look<'a> {
    selection: Option<Item>,
    hovered: Option<Item>,
    overlay: &'a Overlay<'a>,
}

impl Look<'_> {
    /// Whether the validator or a "why no plan" reason points at `item`.
    fn is_problem(&self, item: Item) -> bool {
        self.overlay
            .problem
            .as_ref()
            .is_some_and(|(p, _)| *p == item)
            || self.overlay.reason_items.contains(&item)
    }

    /// The fill of `item`: red for a problem, brighter when hovered or highlighted.
    fn emphasis(&self, item: Item, base: Rgba) -> Rgba {
        if self.is_problem(item) {
            palette::PROBLEM
        } else if self.overlay.highlight_items.contains(&item) || self.hovered == Some(item) {
            [
                (base[0] * 1.2).min(1.0),
                (base[1] * 1.2).min(1.0),
                (base[2] * 1.2).min(1.0),
                base[3],
            ]
        } else {
            base
        }
    }

    /// The outline of `item`: the selection's colour, or a dark edge.
    fn outline(&self, item: Item) -> Rgba {
        self.outline_or(item, OUTLINE)
    }

    /// The outline of `item`: the selection's colour, or `base`.
    fn outline_or(&self, item: Item, base: Rgba) -> Rgba {
        if self.selection == Some(item) {
            palette::SELECTED
        } else {
            base
        }
    }

    /// Positions under the playhead, when a current plan is shown.
    fn frame(&self) -> Option<&Frame> {
        self.overlay.frame.as_ref()
    }
}

/// The table plate, the workspace's bounds and the table grid.
fn table(g: &mut Geometry, scene: &Scene) {
    let (wmin, wmax) = (scene.workspace.min, scene.workspace.max);
    g.floor_box(
        DVec3::new(wmin.x, wmin.y, wmin.z - TABLE_THICKNESS_M),
        DVec3::new(wmax.x, wmax.y, wmin.z),
        palette::TABLE,
    );
    g.box_edges(wmin, wmax, palette::BOUNDS);
    let grid = GRID_M * TABLE_GRID_EVERY;
    let z = wmin.z + 1e-4;
    let grid_color = with_alpha(palette::BOUNDS, 0.25);
    let mut x = (wmin.x / grid).ceil() * grid;
    while x <= wmax.x {
        g.line(
            DVec3::new(x, wmin.y, z),
            DVec3::new(x, wmax.y, z),
            grid_color,
        );
        x += grid;
    }
    let mut y = (wmin.y / grid).ceil() * grid;
    while y <= wmax.y {
        g.line(
            DVec3::new(wmin.x, y, z),
            DVec3::new(wmax.x, y, z),
            grid_color,
        );
        y += grid;
    }
}

/// Each buffer zone: a translucent box with diagonal hatch lines on its floor, where the
/// deliveries it fits may be set down.
fn buffers(g: &mut Geometry, scene: &Scene, look: &Look<'_>) {
    for (k, zone) in scene.buffers.iter().enumerate() {
        let item = Item::Buffer(k);
        let (min, max) = (zone.center - zone.size * 0.5, zone.center + zone.size * 0.5);
        let color = look.emphasis(item, palette::BUFFER);
        g.solid_box(min, max, with_alpha(color, BUFFER_ALPHA));
        g.box_edges(min, max, look.outline_or(item, palette::BUFFER));
        let z = min.z + 1e-4;
        // Lines x − y = c across the footprint, clipped to it.
        let (w, d) = (max.x - min.x, max.y - min.y);
        let mut c = -d + HATCH_SPACING_M;
        while c < w {
            let (x0, y0) = if c >= 0.0 { (c, 0.0) } else { (0.0, -c) };
            let run = (w - x0).min(d - y0);
            g.line(
                DVec3::new(min.x + x0, min.y + y0, z),
                DVec3::new(min.x + x0 + run, min.y + y0 + run, z),
                color,
            );
            c += HATCH_SPACING_M;
        }
    }
}

fn obstacles(g: &mut Geometry, scene: &Scene, look: &Look<'_>) {
    for (k, o) in scene.obstacles.iter().enumerate() {
        let item = Item::Obstacle(k);
        let (min, max) = (o.center - o.size * 0.5, o.center + o.size * 0.5);
        g.solid_box(min, max, look.emphasis(item, palette::OBSTACLE));
        g.box_edges(min, max, look.outline(item));
    }
}

/// Each delivery's ghost target, the line to it, and the delivery where the playhead puts it.
fn deliveries(g: &mut Geometry, scene: &Scene, look: &Look<'_>) {
    for (j, d) in scene.deliveries.iter().enumerate() {
        let h = d.size * 0.5;
        let ghost = look.emphasis(Item::Target(j), with_alpha(palette::DELIVERY, GHOST_ALPHA));
        g.solid_box(d.target - h, d.target + h, with_alpha(ghost, GHOST_ALPHA));
        g.box_edges(
            d.target - h,
            d.target + h,
            look.outline_or(Item::Target(j), palette::DELIVERY),
        );
        let at = look
            .frame()
            .and_then(|f| f.deliveries.get(j).copied())
            .unwrap_or(d.start);
        g.line(at, d.target, with_alpha(palette::DELIVERY, 0.8));
        g.solid_box(
            at - h,
            at + h,
            look.emphasis(Item::Delivery(j), palette::DELIVERY),
        );
        g.box_edges(at - h, at + h, look.outline(Item::Delivery(j)));
    }
}

/// Each gripper where the playhead puts it (at its start without a plan).
fn grippers(g: &mut Geometry, scene: &Scene, look: &Look<'_>) {
    for (i, e) in scene.end_effectors.iter().enumerate() {
        let h = e.size * 0.5;
        let at = look
            .frame()
            .and_then(|f| f.end_effectors.get(i).copied())
            .unwrap_or(e.start);
        g.solid_box(
            at - h,
            at + h,
            look.emphasis(Item::Gripper(i), palette::GRIPPER),
        );
        g.box_edges(at - h, at + h, look.outline(Item::Gripper(i)));
    }
}

/// Whether the pair (kind, a, b) is about the selected box.
fn pair_involves(kind: PairKind, a: usize, b: usize, item: Item) -> bool {
    match (kind, item) {
        (PairKind::EeObs, Item::Gripper(i)) | (PairKind::EeDlv, Item::Gripper(i)) => a == i,
        (PairKind::EeEe, Item::Gripper(i)) => a == i || b == i,
        (PairKind::EeObs | PairKind::DlvObs, Item::Obstacle(k)) => b == k,
        (PairKind::DlvObs | PairKind::DlvDlv, Item::Delivery(j) | Item::Target(j)) => a == j,
        (PairKind::EeDlv, Item::Delivery(j) | Item::Target(j)) => b == j,
        _ => false,
    }
}

/// Centre of the pair's second box `b` (where the playhead puts it): the regions are around it.
fn other_center(scene: &Scene, frame: Option<&Frame>, kind: PairKind, b: usize) -> Option<DVec3> {
    Some(match kind {
        PairKind::EeObs | PairKind::DlvObs => scene.obstacles.get(b)?.center,
        PairKind::EeDlv | PairKind::DlvDlv => frame
            .and_then(|fr| fr.deliveries.get(b).copied())
            .or_else(|| scene.deliveries.get(b).map(|d| d.start))?,
        PairKind::EeEe => frame
            .and_then(|fr| fr.end_effectors.get(b).copied())
            .or_else(|| scene.end_effectors.get(b).map(|e| e.start))?,
    })
}

/// The regions of the formulation's pairs: for each pair shown (all of them, those a panel
/// points at, or those of the selected box), its regions in world coordinates around the other
/// box, from [`pickmilp::analysis::regions::Region::world_box`], clipped to the workspace.
/// The smallest relaxation value of a region that is drawn: below it the region's box would
/// be invisible anyway, and leaving it out keeps the view readable.
const MIN_DRAWN_REGION_VALUE: f64 = 0.02;

/// Which pairs' regions are drawn besides those the Formulation tab points at.
#[derive(Clone, Copy)]
struct RegionsShown {
    /// Every pair's.
    all: bool,
    /// The selected box's pairs'.
    of_selection: bool,
}

fn regions(g: &mut Geometry, scene: &Scene, f: &Formulation, shown: RegionsShown, look: &Look<'_>) {
    let (wmin, wmax) = (scene.workspace.min, scene.workspace.max);
    for pair in &f.vars.pairs {
        let shown = shown.all
            || look.overlay.highlight_pairs.contains(&pair.kind)
            || (shown.of_selection
                && look
                    .selection
                    .is_some_and(|s| pair_involves(pair.kind, pair.a, pair.b, s)));
        if !shown {
            continue;
        }
        let Some(center) = other_center(scene, look.frame(), pair.kind, pair.b) else {
            continue;
        };
        // The relaxation's value of each region at the playhead's step, when it is drawn.
        // The relaxation's value of each region at the playhead's step, when it is drawn.
        let relaxed = look
            .overlay
            .relaxed_regions
            .as_ref()
            .map(|values| values.get(&(pair.kind, pair.a, pair.b)));
        for (r, region) in pair.regions.regions.iter().enumerate() {
            let (lo, hi) = region.world_box(center, pair.d_range.0, pair.d_range.1);
            let (lo, hi) = (lo.max(wmin), hi.min(wmax));
            if lo.cmpge(hi).any() {
                continue;
            }
            let mut color = palette::REGION_AXES[region.face.axis()];
            if let Some(values) = relaxed {
                let z = values
                    .and_then(|v| v.get(r).copied())
                    .unwrap_or(0.0)
                    .clamp(0.0, 1.0);
                if z < MIN_DRAWN_REGION_VALUE {
                    continue;
                }
                color[3] *= z as f32;
            }
            g.solid_box(lo, hi, color);
            g.box_edges(lo, hi, with_alpha(color, 0.35));
        }
    }
}
