//! Pictures: the world, the colony, the paths and the run, as SVG (plotters) and PNG (resvg).
//!
//! One drawing path: plotters writes SVG; PNG is that SVG rasterised by resvg. Text uses the
//! DejaVu Sans font shipped in `assets/fonts`, registered with both, so pictures look the
//! same on every machine, with or without system fonts.

use std::sync::{Arc, Once};

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

pub mod replay;

use crate::error::{Error, Result};
use crate::grid::Grid;
use crate::math::{Pose2, Vec2};
use crate::planner::haco::{AreaShape, NeighbouringArea, Walk};
use crate::sim::{Collision, Sample};
use crate::world::{Footprint, RobotSpec, Shape, World, convex_parts};

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

fn err(e: impl std::fmt::Display) -> Error {
    Error::output(format!("cannot draw the picture: {e}"))
}

// A palette that survives printing in grey: dark obstacles, light derived layers, strong
// hues for the results.
const OBSTACLE: RGBColor = RGBColor(70, 70, 70);
const GROWN: RGBColor = RGBColor(190, 190, 190);
const BLOCKED: RGBColor = RGBColor(238, 238, 238);
const SMELL: RGBColor = RGBColor(196, 212, 236);
/// Amber, outlined: told apart from the grey grown obstacles in colour and in grey print.
const AREA: RGBColor = RGBColor(245, 190, 60);
const AREA_EDGE: RGBColor = RGBColor(170, 110, 0);
const WALK_VALID: RGBColor = RGBColor(110, 110, 110);
const WALK_INVALID: RGBColor = RGBColor(185, 185, 185);
const PATH0: RGBColor = RGBColor(0, 150, 136);
const PATH1: RGBColor = RGBColor(230, 120, 0);
const PATH2: RGBColor = RGBColor(170, 0, 160);
const FINAL: RGBColor = RGBColor(20, 70, 200);
const TRACK: RGBColor = RGBColor(0, 120, 60);
const HIT: RGBColor = RGBColor(220, 0, 0);
const MOVER: RGBColor = RGBColor(120, 40, 190);
const UNMAPPED: RGBColor = RGBColor(140, 80, 20);
const SENSED: RGBColor = RGBColor(230, 60, 60);

/// Everything a picture of a plan (and optionally a run) shows.
pub struct Scene<'a> {
    /// The world drawn: its obstacles, and the obstacles grown by `robot`'s radius + safety.
    pub world: &'a World,
    /// The robot planned and driven: its radius + safety grows the obstacles drawn, its
    /// footprint polygon (or, for a round robot, the disc of its radius) is drawn along the
    /// track at each drawn sample's heading, and a plan picture without a track shows the
    /// polygon at the plan's poses. [`Scene::new`] takes the world file's `[robot]`; a plan or
    /// a run for another (`--radius`, `--safety`) sets its own here.
    pub robot: &'a RobotSpec,
    /// The inflated grid, for the blocked cells, the smell area and the walks (none of them is
    /// drawn without it).
    pub grid: Option<&'a Grid>,
    /// The smell area's cells, row-major on `grid`
    /// ([`SmellArea::cells`](crate::planner::SmellArea::cells)).
    pub smell: Option<&'a [bool]>,
    /// The ants' neighbouring area and starting points.
    pub area: Option<&'a NeighbouringArea>,
    /// The ants' walks of the final iteration.
    pub walks: &'a [Walk],
    /// The best ant's walk.
    pub best_walk: Option<&'a Walk>,
    /// The final path, world coordinates (drawn wide and pale under a `track`).
    pub path: &'a [Vec2],
    /// The plan's poses `[x, y, yaw]`, one per point of `path` (the report's `poses`): a
    /// car's headings, backwards where it reverses; empty: the heading rule
    /// ([`poses_of`](crate::world::motion::poses_of)).
    pub poses: &'a [[f64; 3]],
    /// Start (marked A), world coordinates.
    pub start: Vec2,
    /// Goal (marked B), world coordinates.
    pub goal: Vec2,
    /// The robot's trajectory over a run, its footprint and heading drawn at a dozen moments.
    pub track: &'a [Sample],
    /// Collisions of the run, marked where they happened.
    pub collisions: &'a [Collision],
    /// Caption above the picture.
    pub title: String,
    /// Legend text of the path ("adjusted path", "given path").
    pub path_label: String,
    /// Further plans (replans after what-if events), drawn dashed.
    pub other_paths: &'a [(Vec<Vec2>, String)],
    /// The robot's sensed map at the end of a run: cells as `[x0, y0, x1, y1]`.
    pub sensed: &'a [[f64; 4]],
    /// Also draw the paper's own layers (the smell area of §3.3 and the best ant's path0,
    /// path1 and path2 of §3.4): `--layers paper`. Off by default, so a picture shows the
    /// world, the plan and the run.
    pub paper_layers: bool,
}

impl<'a> Scene<'a> {
    /// A scene with just the world, start and goal; fill in the rest as available.
    pub fn new(world: &'a World, title: impl Into<String>) -> Self {
        Scene {
            world,
            robot: &world.spec.robot,
            grid: None,
            smell: None,
            area: None,
            walks: &[],
            best_walk: None,
            path: &[],
            poses: &[],
            start: world.spec.start,
            goal: world.spec.goal,
            track: &[],
            collisions: &[],
            title: title.into(),
            path_label: "adjusted path".into(),
            other_paths: &[],
            sensed: &[],
            paper_layers: false,
        }
    }
}

/// Runs of cells with `on(cell)` per row, as world rectangles: a few hundred shapes where
/// one per cell would be tens of thousands.
fn cell_runs(grid: &Grid, on: impl Fn(usize) -> bool) -> Vec<[(f64, f64); 2]> {
    let mut out = Vec::new();
    let c = grid.cell;
    let o = grid.origin;
    for j in 0..grid.rows {
        let mut i = 0;
        while i < grid.cols {
            if on(grid.id(i, j)) {
                let i0 = i;
                while i < grid.cols && on(grid.id(i, j)) {
                    i += 1;
                }
                out.push([
                    (o.x + i0 as f64 * c, o.y + j as f64 * c),
                    (o.x + i as f64 * c, o.y + (j + 1) as f64 * c),
                ]);
            } else {
                i += 1;
            }
        }
    }
    out
}

fn circle_points(c: Vec2, r: f64, n: usize) -> Vec<(f64, f64)> {
    crate::world::circle_points(c, r, n)
        .into_iter()
        .map(|p| (p.x, p.y))
        .collect()
}

/// An obstacle's outline(s) in world coordinates: polygons, with circles as 64-gons.
fn outlines(shape: &Shape) -> Vec<Vec<Vec2>> {
    match shape {
        Shape::Circle { center, radius } => {
            vec![crate::world::circle_points(*center, *radius, 64)]
        }
        Shape::Rectangle {
            center,
            size,
            angle_deg,
        } => vec![crate::world::rectangle_corners(*center, *size, *angle_deg).to_vec()],
        Shape::Polygon { points } => vec![points.clone()],
    }
}

/// The obstacle grown by `r`, as convex pieces (each convex part's hull with discs at its
/// corners): filled without a stroke, their union is the grown obstacle.
fn grown_pieces(shape: &Shape, r: f64) -> Vec<Vec<(f64, f64)>> {
    if r <= 0.0 {
        return Vec::new();
    }
    let parts: Vec<Vec<Vec2>> = match shape {
        Shape::Circle { center, radius } => {
            return vec![circle_points(*center, radius + r, 72)];
        }
        Shape::Polygon { points } => convex_parts(points).unwrap_or_default(),
        other => outlines(other),
    };
    parts
        .iter()
        .filter_map(|part| {
            let mut pts = Vec::new();
            for v in part {
                pts.extend(
                    circle_points(*v, r, 24)
                        .into_iter()
                        .map(|(x, y)| Vec2::new(x, y)),
                );
            }
            let hull = rapier2d::parry::transformation::convex_hull(&pts);
            (hull.len() >= 3).then(|| hull.iter().map(|p| (p.x, p.y)).collect())
        })
        .collect()
}

fn xy(p: &Vec2) -> (f64, f64) {
    (p.x, p.y)
}

/// Legend entries, drawn in a panel beside the map so they never cover it.
enum Mark {
    Fill(RGBAColor),
    Line(RGBAColor, u32),
    Cross(RGBAColor),
}

/// Plot area size in pixels for a world: 1000 wide, height to scale.
fn plot_size(w: f64, h: f64) -> (u32, u32) {
    let plot_w = 1000.0;
    let plot_h = (plot_w * h / w).clamp(300.0, 1400.0);
    (plot_w as u32, plot_h as u32)
}

const LEGEND_W: u32 = 290;

/// The map's chart: world coordinates on both axes.
type Chart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;
/// The legend's entries, in drawing order.
type Legend = Vec<(Mark, String)>;

/// The SVG of a plan or a run: the chart, then each layer in turn, then the legend.
pub fn scene_svg(scene: &Scene) -> Result<String> {
    register_font();
    let spec = &scene.world.spec;
    let (w, h) = (spec.width, spec.height);
    let (pw, ph) = plot_size(w, h);
    // Axis titles with the world's unit where it names one.
    let axis = |a: &str| match &scene.world.spec.units {
        Some(u) => format!("{a} ({u})"),
        None => a.to_string(),
    };
    let size = (pw + 80 + LEGEND_W, ph + 110);
    let mut legend: Legend = Vec::new();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (left, right) = root.split_horizontally(pw + 80);
        let mut chart = ChartBuilder::on(&left)
            .caption(&scene.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(62)
            .build_cartesian_2d(
                scene.world.origin.x..scene.world.origin.x + w,
                scene.world.origin.y..scene.world.origin.y + h,
            )
            .map_err(err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(axis("x"))
            .y_desc(axis("y"))
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(err)?;

        light_layers(&mut chart, scene, &mut legend)?;
        obstacle_layers(&mut chart, scene, &mut legend)?;
        dynamic_layer(&mut chart, scene, &mut legend)?;
        colony_layers(&mut chart, scene, &mut legend)?;
        path_layers(&mut chart, scene, &mut legend)?;
        track_layer(&mut chart, scene, &mut legend)?;
        collision_layer(&mut chart, scene, &mut legend)?;
        endpoint_layer(&mut chart, scene, &mut legend)?;
        draw_legend(&right, &legend)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// The light layers under everything: blocked cells, the grown obstacles, the smell area
/// and the neighbouring area.
fn light_layers(chart: &mut Chart, scene: &Scene, legend: &mut Legend) -> Result<()> {
    // Light layers first: blocked cells, the grown obstacles, the smell area.
    // A footprint robot's grid is the disc round it, which a door the robot passes
    // lengthwise blocks: its cells would show the way shut. The grown obstacles below
    // show what the robot's centre can never reach instead.
    if let Some(g) = scene.grid.filter(|_| scene.robot.footprint.is_none()) {
        let runs = cell_runs(g, |c| g.is_blocked(c));
        chart
            .draw_series(runs.iter().map(|r| Rectangle::new(*r, BLOCKED.filled())))
            .map_err(err)?;
        legend.push((
            Mark::Fill(BLOCKED.to_rgba()),
            "blocked cells (inflated grid)".into(),
        ));
    }
    // The obstacles grown by what the robot's centre must keep from them: radius + safety,
    // for a footprint the disc inside it + safety (the planner checks the footprint itself).
    let infl = scene.robot.end_inflation();
    let grown: Vec<Vec<(f64, f64)>> = scene
        .world
        .active_obstacles()
        .flat_map(|(_, o)| grown_pieces(&o.shape, infl))
        .collect();
    if !grown.is_empty() {
        chart
            .draw_series(grown.into_iter().map(|p| Polygon::new(p, GROWN.filled())))
            .map_err(err)?;
        legend.push((
            Mark::Fill(GROWN.to_rgba()),
            match scene.robot.footprint {
                Some(_) => format!("grown by inscribed radius + safety ({infl})"),
                None => format!("grown by radius + safety ({infl})"),
            },
        ));
    }
    if let (Some(g), Some(smell), true) = (scene.grid, scene.smell, scene.paper_layers) {
        let runs = cell_runs(g, |c| smell[c]);
        chart
            .draw_series(
                runs.iter()
                    .map(|r| Rectangle::new(*r, SMELL.mix(0.8).filled())),
            )
            .map_err(err)?;
        legend.push((
            Mark::Fill(SMELL.mix(0.8)),
            "smell area (sees the goal)".into(),
        ));
    }
    if let Some(a) = scene.area {
        let apex = Vec2::new(a.apex[0], a.apex[1]);
        let half = a.opening_deg.to_radians() / 2.0;
        let mut poly = vec![xy(&apex)];
        match a.shape {
            AreaShape::Sector => {
                for k in 0..=32 {
                    let t = a.heading - half + 2.0 * half * k as f64 / 32.0;
                    poly.push((apex.x + a.radius * t.cos(), apex.y + a.radius * t.sin()));
                }
            }
            AreaShape::Triangle => {
                for t in [a.heading - half, a.heading + half] {
                    let r = a.radius / (t - a.heading).cos().max(0.2);
                    poly.push((apex.x + r * t.cos(), apex.y + r * t.sin()));
                }
            }
        }
        let mut edge = poly.clone();
        edge.push(poly[0]);
        chart
            .draw_series(std::iter::once(Polygon::new(poly, AREA.mix(0.45).filled())))
            .map_err(err)?;
        chart
            .draw_series(std::iter::once(PathElement::new(
                edge,
                AREA_EDGE.stroke_width(2),
            )))
            .map_err(err)?;
        legend.push((Mark::Fill(AREA.mix(0.45)), "neighbouring area".into()));
    }
    Ok(())
}

/// The obstacles, and (dashed) those a what-if event removed.
fn obstacle_layers(chart: &mut Chart, scene: &Scene, legend: &mut Legend) -> Result<()> {
    let spec = &scene.world.spec;
    // The obstacles themselves; those missing from a sensing robot's map in brown.
    for (unmapped, colour, name) in [
        (false, OBSTACLE, "obstacles"),
        (true, UNMAPPED, "obstacles not in the robot's map"),
    ] {
        let shapes: Vec<Vec<(f64, f64)>> = scene
            .world
            .active_obstacles()
            .filter(|(i, _)| spec.unmapped.contains(i) == unmapped)
            .flat_map(|(_, o)| outlines(&o.shape))
            .map(|p| p.iter().map(xy).collect())
            .collect();
        if !shapes.is_empty() {
            chart
                .draw_series(shapes.into_iter().map(|p| Polygon::new(p, colour.filled())))
                .map_err(err)?;
            legend.push((Mark::Fill(colour.to_rgba()), name.into()));
        }
    }
    // Their names where the file gives them (a grid map's thousands of cells have none).
    let named: Vec<(Vec2, &str)> = scene
        .world
        .active_obstacles()
        .filter_map(|(i, o)| Some((scene.world.obstacle_center(i), o.name.as_deref()?)))
        .collect();
    if !named.is_empty() && named.len() <= MAX_NAMES {
        let font = ("sans-serif", 12).into_font().color(&WHITE);
        chart
            .draw_series(named.iter().map(|(c, n)| {
                Text::new(
                    n.to_string(),
                    (c.x, c.y),
                    font.clone().pos(Pos::new(HPos::Center, VPos::Center)),
                )
            }))
            .map_err(err)?;
    }
    // Obstacles a what-if event removed: dashed outlines, so the run still makes sense.
    let gone: Vec<Vec<(f64, f64)>> = spec
        .obstacles
        .iter()
        .enumerate()
        .filter(|(i, _)| !scene.world.is_active(*i))
        .flat_map(|(_, o)| outlines(&o.shape))
        .map(|p| {
            let mut v: Vec<(f64, f64)> = p.iter().map(xy).collect();
            v.push(v[0]);
            v
        })
        .collect();
    if !gone.is_empty() {
        for g in gone {
            chart
                .draw_series(std::iter::once(DashedPathElement::new(
                    g,
                    6,
                    4,
                    OBSTACLE.stroke_width(2),
                )))
                .map_err(err)?;
        }
        legend.push((
            Mark::Line(OBSTACLE.to_rgba(), 2),
            "obstacles removed during the run".into(),
        ));
    }
    Ok(())
}

/// Most obstacle names written on a picture; beyond this they would cover the map.
const MAX_NAMES: usize = 60;

/// Movers' tracks over the run with their outlines every few seconds, and the cells the
/// robot's sensor confirmed (issue #16).
fn dynamic_layer(chart: &mut Chart, scene: &Scene, legend: &mut Legend) -> Result<()> {
    if !scene.sensed.is_empty() {
        chart
            .draw_series(
                scene.sensed.iter().map(|c| {
                    Rectangle::new([(c[0], c[1]), (c[2], c[3])], SENSED.mix(0.55).filled())
                }),
            )
            .map_err(err)?;
        legend.push((
            Mark::Fill(SENSED.mix(0.55)),
            "robot's sensed map (confirmed cells)".into(),
        ));
    }
    let movers = &scene.world.spec.movers;
    if movers.is_empty() {
        return Ok(());
    }
    let total = scene.track.last().map_or(20.0, |s| s.t).max(1e-3);
    let every = (total / 12.0).max(1.0);
    for m in movers {
        let c = m.shape.translated(Vec2::ZERO);
        let centre = outlines(&c)
            .first()
            .map(|p| p.iter().copied().sum::<Vec2>() / p.len().max(1) as f64)
            .unwrap_or(Vec2::ZERO);
        let track: Vec<(f64, f64)> = (0..=200)
            .map(|k| {
                let p = centre + m.offset_at(total * k as f64 / 200.0).0;
                (p.x, p.y)
            })
            .collect();
        chart
            .draw_series(std::iter::once(DashedPathElement::new(
                track,
                6,
                4,
                MOVER.stroke_width(2),
            )))
            .map_err(err)?;
        let mut t = 0.0;
        while t <= total + 1e-6 {
            for ring in outlines(&m.shape.translated(m.offset_at(t).0)) {
                let mut v: Vec<(f64, f64)> = ring.iter().map(xy).collect();
                v.push(v[0]);
                chart
                    .draw_series(std::iter::once(PathElement::new(v, MOVER.stroke_width(1))))
                    .map_err(err)?;
            }
            t += every;
        }
    }
    legend.push((
        Mark::Line(MOVER.to_rgba(), 2),
        format!("moving obstacles: track, outline every {every:.1} s"),
    ));
    Ok(())
}

/// The colony: the last iteration's walks (Fig. 8; valid darker) and the best ant's
/// path0, path1 and path2 (§3.4).
fn colony_layers(chart: &mut Chart, scene: &Scene, legend: &mut Legend) -> Result<()> {
    // The final iteration's walks: thin grey snakes (Fig. 8), valid darker.
    if let Some(g) = scene.grid {
        for valid in [false, true] {
            let sel: Vec<&Walk> = scene
                .walks
                .iter()
                .filter(|w| w.adjusted.is_some() == valid)
                .collect();
            if sel.is_empty() {
                continue;
            }
            let colour = if valid { WALK_VALID } else { WALK_INVALID };
            chart
                .draw_series(sel.iter().map(|w| {
                    PathElement::new(
                        w.cells
                            .iter()
                            .map(|&c| xy(&g.center(c)))
                            .collect::<Vec<_>>(),
                        colour.stroke_width(1),
                    )
                }))
                .map_err(err)?;
            let name = if valid {
                "ant walks of the last iteration: valid"
            } else {
                "ant walks of the last iteration: invalid"
            };
            legend.push((Mark::Line(colour.to_rgba(), 1), name.into()));
        }
        // The best ant's three parts (§3.4), on request.
        if let (Some(b), true) = (scene.best_walk, scene.paper_layers) {
            let cells: Vec<(f64, f64)> = b.cells.iter().map(|&c| xy(&g.center(c))).collect();
            if let (Some(first), Some(last)) = (cells.first(), cells.last()) {
                let parts = [
                    (
                        vec![xy(&scene.start), *first],
                        PATH0,
                        "best ant: path0 (nest to its start)",
                    ),
                    (cells.clone(), PATH1, "best ant: path1 (its walk)"),
                    (
                        vec![*last, xy(&scene.goal)],
                        PATH2,
                        "best ant: path2 (smell to food)",
                    ),
                ];
                for (pts, colour, name) in parts {
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            pts,
                            colour.stroke_width(2),
                        )))
                        .map_err(err)?;
                    legend.push((Mark::Line(colour.to_rgba(), 2), name.into()));
                }
            }
        }
    }
    Ok(())
}

/// The final path, and the other paths (replans) dashed.
fn path_layers(chart: &mut Chart, scene: &Scene, legend: &mut Legend) -> Result<()> {
    if scene.path.len() >= 2 {
        // Under a robot track the path is drawn wide and pale, so both stay visible.
        let style = if scene.track.is_empty() {
            FINAL.stroke_width(4)
        } else {
            FINAL.mix(0.45).stroke_width(8)
        };
        chart
            .draw_series(std::iter::once(PathElement::new(
                scene.path.iter().map(xy).collect::<Vec<_>>(),
                style,
            )))
            .map_err(err)?;
        legend.push((
            Mark::Line(style.color, style.stroke_width),
            scene.path_label.clone(),
        ));
    }
    for (k, (pts, name)) in scene.other_paths.iter().enumerate() {
        let colour = [PATH2, PATH1, PATH0][k % 3];
        chart
            .draw_series(std::iter::once(DashedPathElement::new(
                pts.iter().map(xy).collect::<Vec<_>>(),
                8,
                5,
                colour.stroke_width(3),
            )))
            .map_err(err)?;
        legend.push((Mark::Line(colour.to_rgba(), 3), name.clone()));
    }
    plan_footprints(chart, scene, legend)
}

/// `fp`'s corners placed at `c` facing `heading`, world coordinates (the ring left open).
fn footprint_ring(fp: &Footprint, c: Vec2, heading: f64) -> Vec<(f64, f64)> {
    fp.placed(&Pose2::new(c, heading)).iter().map(xy).collect()
}

/// How far `fp` reaches ahead of its origin (the heading line's length), at least a little.
fn footprint_front(fp: &Footprint) -> f64 {
    let front = fp.outline().iter().map(|p| p.x).fold(0.0, f64::max);
    front.max(0.25 * fp.circumscribed_radius())
}

/// A footprint robot's outline at the plan's poses (the heading rule of
/// [`poses_of`](crate::world::motion::poses_of), as the plan report's `poses`): at the start,
/// at both headings of every turn in place, and at the goal. A long path of many corners shows
/// it at the start and the goal only; under a run's track, which has the robot's own outlines,
/// none.
fn plan_footprints(chart: &mut Chart, scene: &Scene, legend: &mut Legend) -> Result<()> {
    let Some(fp) = &scene.robot.footprint else {
        return Ok(());
    };
    if scene.path.len() < 2 || !scene.track.is_empty() {
        return Ok(());
    }
    let given = scene.poses.len() == scene.path.len();
    let poses: Vec<crate::world::motion::Pose> = if given {
        scene
            .poses
            .iter()
            .map(|&[x, y, yaw]| crate::world::motion::Pose::new(Vec2::new(x, y), yaw))
            .collect()
    } else {
        crate::world::motion::poses_of(scene.path, None)
    };
    let shown: Vec<&crate::world::motion::Pose> = if poses.len() <= MAX_PLAN_FOOTPRINTS {
        poses.iter().collect()
    } else if given {
        // A car's dense poses: evenly along them, the goal's included.
        let step = poses.len().div_ceil(MAX_PLAN_FOOTPRINTS);
        let mut v: Vec<_> = poses.iter().step_by(step).collect();
        v.extend(poses.last());
        v
    } else {
        poses.first().into_iter().chain(poses.last()).collect()
    };
    let colour = FINAL.mix(0.8);
    chart
        .draw_series(shown.iter().map(|p| {
            let mut ring = footprint_ring(fp, p.at, p.yaw);
            ring.push(ring[0]);
            PathElement::new(ring, colour.stroke_width(1))
        }))
        .map_err(err)?;
    legend.push((
        Mark::Line(colour, 1),
        if shown.len() == poses.len() || given {
            "footprint at the plan's poses".to_string()
        } else {
            "footprint at the start and the goal".to_string()
        },
    ));
    Ok(())
}

/// Most plan poses [`plan_footprints`] draws the footprint at; more, and it draws the start and
/// the goal only.
const MAX_PLAN_FOOTPRINTS: usize = 24;

/// The robot's track, with its footprint and heading every few seconds.
fn track_layer(chart: &mut Chart, scene: &Scene, legend: &mut Legend) -> Result<()> {
    let spec = &scene.world.spec;
    // The robot's track, with its footprint and heading every few seconds.
    if scene.track.len() >= 2 {
        chart
            .draw_series(std::iter::once(PathElement::new(
                scene.track.iter().map(|s| (s.x, s.y)).collect::<Vec<_>>(),
                TRACK.stroke_width(2),
            )))
            .map_err(err)?;
        let r = scene.robot.radius.max(spec.cell * 0.5);
        let total = scene.track.last().map(|s| s.t).unwrap_or(0.0);
        let every = (total / 12.0).max(1.0);
        let mut next = 0.0;
        for s in scene.track {
            if s.t + 1e-6 < next {
                continue;
            }
            next += every;
            let c = Vec2::new(s.x, s.y);
            // A footprint robot's polygon at the sample's pose; a round robot's disc.
            let (mut ring, reach) = match &scene.robot.footprint {
                Some(fp) => (footprint_ring(fp, c, s.heading), footprint_front(fp)),
                None => (circle_points(c, r, 32), r),
            };
            ring.push(ring[0]);
            let nose = c + Vec2::new(s.heading.cos(), s.heading.sin()) * reach;
            chart
                .draw_series([
                    PathElement::new(ring, TRACK.stroke_width(1)),
                    PathElement::new(vec![(c.x, c.y), (nose.x, nose.y)], TRACK.stroke_width(2)),
                ])
                .map_err(err)?;
            // Its time beside it, off the disc.
            chart
                .draw_series([Text::new(
                    format!("{:.0} s", s.t),
                    (c.x + r, c.y + r),
                    ("sans-serif", 11)
                        .into_font()
                        .color(&TRACK)
                        .pos(Pos::new(HPos::Left, VPos::Bottom)),
                )])
                .map_err(err)?;
        }
        legend.push((
            Mark::Line(TRACK.to_rgba(), 2),
            format!("robot track, footprint every {every:.1} s"),
        ));
    }
    Ok(())
}

/// A cross at each collision.
fn collision_layer(chart: &mut Chart, scene: &Scene, legend: &mut Legend) -> Result<()> {
    let spec = &scene.world.spec;
    if !scene.collisions.is_empty() {
        let k = spec.width.max(spec.height) / 120.0;
        chart
            .draw_series(scene.collisions.iter().flat_map(|c| {
                [
                    PathElement::new(
                        vec![(c.x - k, c.y - k), (c.x + k, c.y + k)],
                        HIT.stroke_width(3),
                    ),
                    PathElement::new(
                        vec![(c.x - k, c.y + k), (c.x + k, c.y - k)],
                        HIT.stroke_width(3),
                    ),
                ]
            }))
            .map_err(err)?;
        legend.push((
            Mark::Cross(HIT.to_rgba()),
            format!("collisions ({})", scene.collisions.len()),
        ));
    }
    Ok(())
}

/// Start A and goal B.
fn endpoint_layer(chart: &mut Chart, scene: &Scene, legend: &mut Legend) -> Result<()> {
    // Start A and goal B.
    let label = ("sans-serif", 18).into_font().color(&BLACK);
    for (p, name, colour) in [(scene.start, "A", PATH0), (scene.goal, "B", HIT)] {
        chart
            .draw_series([EmptyElement::at((p.x, p.y)) + Circle::new((0, 0), 6, colour.filled())])
            .map_err(err)?;
        chart
            .draw_series([Text::new(
                name,
                (p.x, p.y),
                label.clone().pos(Pos::new(HPos::Left, VPos::Bottom)),
            )])
            .map_err(err)?;
    }
    legend.push((Mark::Fill(PATH0.to_rgba()), "A: start (nest)".into()));
    legend.push((Mark::Fill(HIT.to_rgba()), "B: goal (food)".into()));
    Ok(())
}

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[(Mark, String)],
) -> Result<()> {
    let font = ("sans-serif", 14).into_font().color(&BLACK);
    let (x0, mut y) = (10i32, 50i32);
    for (mark, text) in entries {
        match mark {
            Mark::Fill(c) => area
                .draw(&Rectangle::new([(x0, y - 6), (x0 + 18, y + 6)], c.filled()))
                .map_err(err)?,
            Mark::Line(c, w) => area
                .draw(&PathElement::new(
                    vec![(x0, y), (x0 + 18, y)],
                    c.stroke_width(*w),
                ))
                .map_err(err)?,
            Mark::Cross(c) => {
                area.draw(&PathElement::new(
                    vec![(x0 + 3, y - 6), (x0 + 15, y + 6)],
                    c.stroke_width(3),
                ))
                .map_err(err)?;
                area.draw(&PathElement::new(
                    vec![(x0 + 3, y + 6), (x0 + 15, y - 6)],
                    c.stroke_width(3),
                ))
                .map_err(err)?;
            }
        }
        area.draw(&Text::new(
            text.as_str(),
            (x0 + 26, y),
            font.clone().pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(err)?;
        y += 24;
    }
    Ok(())
}

/// One line of a convergence chart: a name and the best length per iteration.
pub struct Curve {
    /// Legend text of the curve.
    pub name: String,
    /// Best length so far per iteration, world units; null where there is none yet.
    pub values: Vec<Option<f64>>,
}

/// Best length per iteration for several runs or variants on one chart (Figs. 9-10).
pub fn convergence_svg(title: &str, curves: &[Curve]) -> Result<String> {
    register_font();
    let n = curves
        .iter()
        .map(|c| c.values.len())
        .max()
        .unwrap_or(1)
        .max(2);
    let vals: Vec<f64> = curves
        .iter()
        .flat_map(|c| c.values.iter().flatten().copied())
        .collect();
    let (lo, hi) = if vals.is_empty() {
        (0.0, 1.0)
    } else {
        let lo = vals.iter().cloned().fold(f64::MAX, f64::min);
        let hi = vals.iter().cloned().fold(f64::MIN, f64::max);
        let pad = ((hi - lo) * 0.1).max(lo.abs() * 0.005).max(1e-3);
        (lo - pad, hi + pad)
    };
    let palette = [FINAL, PATH1, PATH2, TRACK, HIT, PATH0, OBSTACLE];
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(42)
            .y_label_area_size(64)
            .build_cartesian_2d(1f64..n as f64, lo..hi)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("iteration")
            .y_desc("best path length so far")
            .label_style(("sans-serif", 13))
            .light_line_style(BLACK.mix(0.06))
            .draw()
            .map_err(err)?;
        for (k, c) in curves.iter().enumerate() {
            let colour = palette[k % palette.len()];
            let pts: Vec<(f64, f64)> = c
                .values
                .iter()
                .enumerate()
                .filter_map(|(i, v)| v.map(|v| ((i + 1) as f64, v)))
                .collect();
            chart
                .draw_series(LineSeries::new(pts, colour.stroke_width(2)))
                .map_err(err)?
                .label(c.name.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], colour.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font(("sans-serif", 14))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// Rasterise an SVG (from this module) to PNG bytes with resvg and the shipped font.
pub fn svg_to_png(svg: &str) -> Result<Vec<u8>> {
    use resvg::{tiny_skia, usvg};
    let mut opt = usvg::Options::default();
    let mut db = usvg::fontdb::Database::new();
    db.load_font_data(FONT.to_vec());
    db.set_sans_serif_family("DejaVu Sans");
    opt.fontdb = Arc::new(db);
    opt.font_family = "DejaVu Sans".into();
    let tree = usvg::Tree::from_str(svg, &opt).map_err(err)?;
    let size = tree.size().to_int_size();
    let mut pixmap =
        tiny_skia::Pixmap::new(size.width(), size.height()).ok_or_else(|| err("empty picture"))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(err)
}

/// Write the SVG and/or its PNG, each whole or not at all.
pub fn write_pictures(
    svg: &str,
    svg_path: Option<&std::path::Path>,
    png_path: Option<&std::path::Path>,
) -> Result<()> {
    if let Some(p) = svg_path {
        crate::output::write_atomic(p, svg.as_bytes())?;
    }
    if let Some(p) = png_path {
        crate::output::write_atomic(p, &svg_to_png(svg)?)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every light layer's colour, as drawn over white, is told apart from every other's
    /// (the grown obstacles and the neighbouring area were nearly the same grey once).
    #[test]
    fn legend_fills_are_distinguishable() {
        let on_white = |c: RGBColor, a: f64| -> [f64; 3] {
            [c.0, c.1, c.2].map(|v| 255.0 - a * (255.0 - v as f64))
        };
        let fills = [
            ("obstacles", on_white(OBSTACLE, 1.0)),
            ("grown", on_white(GROWN, 1.0)),
            ("blocked", on_white(BLOCKED, 1.0)),
            ("smell", on_white(SMELL, 0.8)),
            ("area", on_white(AREA, 0.45)),
            ("unmapped", on_white(UNMAPPED, 1.0)),
            ("sensed", on_white(SENSED, 0.55)),
        ];
        for (i, (a, ca)) in fills.iter().enumerate() {
            for (b, cb) in &fills[i + 1..] {
                let d = (0..3).map(|k| (ca[k] - cb[k]).powi(2)).sum::<f64>().sqrt();
                assert!(d >= 30.0, "{a} and {b} are {d:.0} apart");
            }
        }
    }
}
