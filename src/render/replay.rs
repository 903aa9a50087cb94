//! Self-contained HTML replays (issue #15): a plan with its colony, a run with its events,
//! and a batch's summary, each one file with the page's script, style and data inline.
//!
//! The page is `assets/replay/` (HTML, CSS, JavaScript: no framework, no network) with the
//! run's data embedded as JSON. The data is decimated where it is dense and never where it
//! is rare: the trajectory keeps at most [`MAX_SAMPLES`] samples (and the last), colony
//! walks are one character per step, and iterations are thinned to `MAX_WALK_STEPS` walk
//! steps in all; every event, replan and collision is kept exactly.

use serde::Serialize;

use crate::error::{Error, Result};
use crate::grid::Grid;
use crate::math::Vec2;
use crate::planner::haco::{NeighbouringArea, Walk};
use crate::planner::{PlanReport, PlanResult};
use crate::runs::batch::{InputSummary, RunRecord};
use crate::runs::job::JobResult;
use crate::sim::Collision;
use crate::world::{Obstacle, RobotSpec, Shape, World};

static PAGE: &str = include_str!("../../assets/replay/replay.html");
static STYLE: &str = include_str!("../../assets/replay/replay.css");
static SCRIPT: &str = include_str!("../../assets/replay/replay.js");

/// Trajectory samples kept at most; a longer run keeps every k-th step (and its last).
pub const MAX_SAMPLES: usize = 6000;
/// Colony walk steps kept at most over all iterations; beyond it, iterations are thinned
/// evenly (the first and the last always kept).
pub(crate) const MAX_WALK_STEPS: usize = 600_000;
/// Blocked-cell runs drawn at most (a 2000 x 2000 map has more; the layer is left out).
const MAX_BLOCKED_RUNS: usize = 200_000;

/// Round to a thousandth: millimetres for maps in metres, and a third of the page's size.
fn q(x: f64) -> f64 {
    if x.is_finite() {
        (x * 1000.0).round() / 1000.0
    } else {
        0.0
    }
}

fn flat(points: &[Vec2]) -> Vec<f64> {
    points.iter().flat_map(|p| [q(p.x), q(p.y)]).collect()
}

/// The world's frame and robot.
#[derive(Serialize)]
struct WorldView {
    name: String,
    origin: [f64; 2],
    width: f64,
    height: f64,
    cell: f64,
    radius: f64,
    safety: f64,
    /// A footprint robot's outline, `[x, y]` corners counter-clockwise in the robot's frame
    /// (x forward, y left): the replay draws the robot as it, turned to its heading. Null for
    /// a round robot (drawn as the disc of `radius`).
    footprint: Option<Vec<[f64; 2]>>,
}

/// One obstacle as it was between `from` and `to` (seconds; `to` null: to the end).
#[derive(Serialize)]
struct ObstacleView {
    name: String,
    /// `polygon` (outline `points`) or `circle` (`center`, `radius`).
    kind: &'static str,
    points: Vec<f64>,
    center: [f64; 2],
    radius: f64,
    from: f64,
    to: Option<f64>,
    /// Not in the map a sensing robot was given (`[[unmapped]]`).
    unmapped: bool,
}

impl ObstacleView {
    fn new(name: String, shape: &Shape, from: f64) -> Self {
        let (kind, points, center, radius) = match shape {
            Shape::Circle { center, radius } => {
                ("circle", Vec::new(), [q(center.x), q(center.y)], q(*radius))
            }
            Shape::Rectangle {
                center,
                size,
                angle_deg,
            } => (
                "polygon",
                flat(&crate::world::rectangle_corners(*center, *size, *angle_deg)),
                [0.0; 2],
                0.0,
            ),
            Shape::Polygon { points } => ("polygon", flat(points), [0.0; 2], 0.0),
        };
        ObstacleView {
            name,
            kind,
            points,
            center,
            radius,
            from,
            to: None,
            unmapped: false,
        }
    }

    fn unmapped(mut self, world: &World, i: usize) -> Self {
        self.unmapped = world.spec.unmapped.contains(&i);
        self
    }
}

/// A path the robot was given, from time `t`.
#[derive(Serialize)]
struct PathView {
    t: f64,
    label: String,
    found: bool,
    length: Option<f64>,
    points: Vec<f64>,
}

/// The trajectory, one array per column.
#[derive(Serialize, Default)]
struct TrackView {
    stride: usize,
    t: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    heading: Vec<f64>,
    v: Vec<f64>,
    omega: Vec<f64>,
    clearance: Vec<f64>,
    /// Distance from the robot centre to the path it was following at that moment.
    error: Vec<f64>,
}

#[derive(Serialize)]
struct EventView {
    t: f64,
    kind: String,
    obstacle: String,
    on_robot: bool,
    blocked_path: bool,
}

/// One ant's walk: its first cell and one character per step (`0`-`8`: (di + 1) * 3 +
/// (dj + 1)).
#[derive(Serialize)]
struct WalkView {
    ant: usize,
    random: bool,
    valid: bool,
    end: String,
    i: usize,
    j: usize,
    steps: String,
}

#[derive(Serialize)]
struct IterationView {
    iteration: usize,
    best_length: Option<f64>,
    iteration_best: Option<f64>,
    valid_ants: usize,
    /// Whether the walks were kept (iterations beyond the budget show only their figures).
    kept: bool,
    walks: Vec<WalkView>,
    /// Index in `walks` of the iteration's best ant, and its adjusted path.
    best: Option<usize>,
    adjusted: Vec<f64>,
}

#[derive(Serialize)]
struct ColonyView {
    area: NeighbouringArea,
    /// Runs of smell-area cells as `x0, y0, x1, y1` quadruples.
    smell: Vec<f64>,
    iterations: Vec<IterationView>,
    moves_used: String,
    /// The best ant over the run: path0 (start to its first cell), path1 (its walk),
    /// path2 (its last cell to the goal), §3.4.
    best_walk: Vec<f64>,
}

#[derive(Serialize)]
struct Data {
    kind: &'static str,
    title: String,
    antnav: &'static str,
    world: WorldView,
    grid: [usize; 2],
    grid_origin: [f64; 2],
    grid_cell: f64,
    obstacles: Vec<ObstacleView>,
    /// Runs of blocked cells as `x0, y0, x1, y1` quadruples (empty when too many).
    blocked: Vec<f64>,
    start: [f64; 2],
    goal: [f64; 2],
    paths: Vec<PathView>,
    events: Vec<EventView>,
    collisions: Vec<Collision>,
    track: Option<TrackView>,
    summary: serde_json::Value,
    colony: Option<ColonyView>,
    /// Moving obstacles: the shape at time 0 and its offset at each track sample.
    movers: Vec<MoverView>,
    /// The robot's sensed map at the end (confirmed cells), `x0, y0, x1, y1` quadruples.
    sensed_cells: Vec<f64>,
    /// What the sensor found, when.
    sensed: Vec<crate::runs::sensing::SensedRecord>,
    /// The collision monitor's stops.
    stops: Vec<crate::runs::scenario::StopRecord>,
}

/// A mover: its shape at time 0 and how far it had moved at each of the track's samples.
#[derive(Serialize)]
struct MoverView {
    shape: ObstacleView,
    dx: Vec<f64>,
    dy: Vec<f64>,
}

/// The world's frame, and the robot planned and driven in it (not necessarily the world
/// file's `[robot]`: `--radius`, `--safety`).
fn world_view(world: &World, robot: &RobotSpec) -> WorldView {
    let s = &world.spec;
    WorldView {
        name: s.name.clone(),
        origin: [q(world.origin.x), q(world.origin.y)],
        width: q(s.width),
        height: q(s.height),
        cell: s.cell,
        radius: robot.radius,
        safety: robot.safety,
        footprint: robot
            .footprint
            .as_ref()
            .map(|fp| fp.outline().iter().map(|p| [q(p.x), q(p.y)]).collect()),
    }
}

/// Row runs of the cells `on` says, as flat rectangles.
fn runs(grid: &Grid, on: impl Fn(usize) -> bool) -> Vec<f64> {
    super::cell_runs(grid, on)
        .into_iter()
        .flat_map(|[(x0, y0), (x1, y1)]| [q(x0), q(y0), q(x1), q(y1)])
        .collect()
}

fn blocked_runs(grid: &Grid) -> Vec<f64> {
    let r = runs(grid, |c| grid.is_blocked(c));
    if r.len() / 4 > MAX_BLOCKED_RUNS {
        Vec::new()
    } else {
        r
    }
}

fn walk_view(grid: &Grid, w: &Walk) -> Option<WalkView> {
    let first = *w.cells.first()?;
    let (i, j) = grid.coords(first);
    let mut steps = String::with_capacity(w.cells.len());
    let mut prev = (i as i64, j as i64);
    for &c in &w.cells[1..] {
        let (ci, cj) = grid.coords(c);
        let (di, dj) = (ci as i64 - prev.0, cj as i64 - prev.1);
        if di.abs() > 1 || dj.abs() > 1 {
            break;
        }
        steps.push(char::from(b'0' + ((di + 1) * 3 + (dj + 1)) as u8));
        prev = (ci as i64, cj as i64);
    }
    Some(WalkView {
        ant: w.ant,
        random: w.random,
        valid: w.adjusted.is_some(),
        end: serde_json::to_value(w.end)
            .ok()
            .and_then(|v| match v {
                serde_json::Value::String(s) => Some(s),
                serde_json::Value::Object(m) => m.keys().next().cloned(),
                _ => None,
            })
            .unwrap_or_default(),
        i,
        j,
        steps,
    })
}

/// Which of `n` iterations of `sizes` walk steps fit the budget: all, or an even thinning
/// that keeps the first and the last.
fn kept_iterations(sizes: &[usize]) -> Vec<bool> {
    let total: usize = sizes.iter().sum();
    let n = sizes.len();
    if total <= MAX_WALK_STEPS || n <= 2 {
        return vec![true; n];
    }
    let mean = total as f64 / n as f64;
    let fit = ((MAX_WALK_STEPS as f64 / mean).floor() as usize).clamp(2, n);
    let mut keep = vec![false; n];
    for k in 0..fit {
        keep[(k * (n - 1)) / (fit - 1).max(1)] = true;
    }
    keep
}

fn colony_view(grid: &Grid, result: &PlanResult, start: Vec2, goal: Vec2) -> Option<ColonyView> {
    let c = result.colony.as_ref()?;
    let history: Vec<&Vec<Walk>> = if c.history.is_empty() {
        // Only the last iteration's walks were kept.
        Vec::new()
    } else {
        c.history.iter().collect()
    };
    let sizes: Vec<usize> = history
        .iter()
        .map(|ws| ws.iter().map(|w| w.cells.len()).sum())
        .collect();
    let keep = kept_iterations(&sizes);
    let n = c.stats.len();
    let iterations = c
        .stats
        .iter()
        .enumerate()
        .map(|(k, s)| {
            // Without the history, only the last iteration has its walks.
            let walks: Option<&Vec<Walk>> = if history.is_empty() {
                (k + 1 == n).then_some(&c.last_walks)
            } else {
                history.get(k).copied().filter(|_| keep[k])
            };
            let (views, best, adjusted) = match walks {
                Some(ws) => {
                    let best = ws
                        .iter()
                        .enumerate()
                        .filter_map(|(i, w)| w.adjusted.as_ref().map(|a| (i, a.1)))
                        .min_by(|a, b| a.1.total_cmp(&b.1))
                        .map(|(i, _)| i);
                    let adjusted = best
                        .and_then(|i| ws[i].adjusted.as_ref())
                        .map(|a| flat(&a.0))
                        .unwrap_or_default();
                    let views: Vec<WalkView> =
                        ws.iter().filter_map(|w| walk_view(grid, w)).collect();
                    // The best index among the views (walks without cells were dropped).
                    let best = best.map(|b| ws[..b].iter().filter(|w| !w.cells.is_empty()).count());
                    (views, best, adjusted)
                }
                None => (Vec::new(), None, Vec::new()),
            };
            IterationView {
                iteration: s.iteration,
                best_length: s.best_length,
                iteration_best: s.iteration_best,
                valid_ants: s.valid_ants,
                kept: walks.is_some(),
                walks: views,
                best,
                adjusted,
            }
        })
        .collect();
    let best_walk = c
        .best_walk
        .as_ref()
        .map(|w| {
            let mut pts = vec![start];
            pts.extend(w.cells.iter().map(|&c| grid.center(c)));
            pts.push(goal);
            flat(&pts)
        })
        .unwrap_or_default();
    Some(ColonyView {
        area: c.area.clone(),
        smell: result
            .smell
            .as_deref()
            .map(|s| runs(grid, |c| s[c]))
            .unwrap_or_default(),
        iterations,
        moves_used: crate::named::Named::name(c.moves_used).to_string(),
        best_walk,
    })
}

fn ends(report: &PlanReport, world: &World) -> (Vec2, Vec2) {
    let pts = &report.path.points;
    (
        pts.first().copied().unwrap_or(world.spec.start),
        pts.last().copied().unwrap_or(world.spec.goal),
    )
}

fn first_path(report: &PlanReport) -> PathView {
    PathView {
        t: 0.0,
        label: format!("{} path", report.algo),
        found: report.found,
        length: report.length,
        points: flat(&report.path.points),
    }
}

/// A page's data with the world, the robot and the grid filled in, the rest empty.
fn base(kind: &'static str, title: String, world: &World, robot: &RobotSpec, grid: &Grid) -> Data {
    Data {
        kind,
        title,
        antnav: env!("CARGO_PKG_VERSION"),
        world: world_view(world, robot),
        grid: [grid.cols, grid.rows],
        grid_origin: [q(grid.origin.x), q(grid.origin.y)],
        grid_cell: grid.cell,
        obstacles: Vec::new(),
        blocked: blocked_runs(grid),
        start: [q(world.spec.start.x), q(world.spec.start.y)],
        goal: [q(world.spec.goal.x), q(world.spec.goal.y)],
        paths: Vec::new(),
        events: Vec::new(),
        collisions: Vec::new(),
        track: None,
        summary: serde_json::Value::Null,
        colony: None,
        movers: Vec::new(),
        sensed_cells: Vec::new(),
        sensed: Vec::new(),
        stops: Vec::new(),
    }
}

fn plan_summary(r: &PlanReport) -> serde_json::Value {
    serde_json::json!({
        "algo": r.algo,
        "found": r.found,
        "length": r.length,
        "plan_ms": r.plan_ms,
        "iterations": r.iterations.len(),
        "min_clearance": r.min_clearance,
        "reason": r.reason,
        "notes": r.notes,
        "seed": r.seed,
    })
}

/// The page of one plan: the map, the path, and the colony iteration by iteration (its
/// walks when the plan was made with [`HacoConfig::keep_walks`](crate::planner::HacoConfig::keep_walks),
/// else the last iteration's), for `robot` (the planner's: its radius and safety shown).
pub fn plan_page(
    world: &World,
    robot: &RobotSpec,
    grid: &Grid,
    result: &PlanResult,
) -> Result<String> {
    let r = &result.report;
    let title = match r.length {
        Some(l) => format!("{}: {} path, length {:.2}", world.spec.name, r.algo, l),
        None => format!("{}: no path", world.spec.name),
    };
    let mut d = base("plan", title, world, robot, grid);
    d.obstacles = world
        .active_obstacles()
        .map(|(i, o)| ObstacleView::new(world.label_of(i), &o.shape, 0.0).unmapped(world, i))
        .collect();
    let (s, g) = ends(r, world);
    d.start = [q(s.x), q(s.y)];
    d.goal = [q(g.x), q(g.y)];
    if r.found {
        d.paths.push(first_path(r));
    }
    d.summary = serde_json::json!({ "plan": plan_summary(r) });
    d.colony = colony_view(grid, result, s, g);
    page(&d.title, &d)
}

/// The obstacles over a run: those present at its start, then each event's change.
fn obstacle_timeline(
    world: &World,
    initial: &[(usize, Obstacle)],
    job: &JobResult,
) -> Vec<ObstacleView> {
    let mut out: Vec<(usize, ObstacleView)> = initial
        .iter()
        .map(|(i, o)| {
            let v = ObstacleView::new(world.label_of(*i), &o.shape, 0.0).unmapped(world, *i);
            (*i, v)
        })
        .collect();
    for e in &job.events {
        let Some(i) = e.index else { continue };
        let open = out
            .iter_mut()
            .rev()
            .find(|(k, v)| *k == i && v.to.is_none());
        if e.kind == "add" && open.is_some() {
            // Applied before the first plan: already among the initial obstacles.
            continue;
        }
        if let Some((_, v)) = open {
            v.to = Some(e.t);
        }
        if let Some(shape) = &e.shape {
            out.push((i, ObstacleView::new(world.label_of(i), shape, e.t)));
        }
    }
    // A version that lasted no time (an event at t = 0 before the first plan) is dropped.
    out.into_iter()
        .map(|(_, v)| v)
        .filter(|v| v.to.is_none_or(|to| to > v.from))
        .collect()
}

/// The page of a run: the map with its obstacles over time, the plan and every replan, the
/// robot along its track, collisions, synced plots, and the first plan's colony.
pub fn run_page(job: &JobResult) -> Result<String> {
    let world = &job.world;
    let r = &job.plan;
    let mut title = format!("{}: {} path", world.spec.name, r.algo);
    if let Some(l) = r.length {
        title.push_str(&format!(", length {l:.2}"));
    }
    let mut d = base("run", String::new(), world, &job.robot, &job.grid);
    d.obstacles = obstacle_timeline(world, &job.initial, job);
    let (s, g) = ends(r, world);
    d.start = [q(s.x), q(s.y)];
    d.goal = [q(g.x), q(g.y)];
    if r.found {
        d.paths.push(first_path(r));
    }
    for rp in &job.replans {
        d.paths.push(PathView {
            t: rp.t,
            label: format!("replan at {:.2} s ({})", rp.t, rp.trigger),
            found: rp.found,
            length: rp.length,
            points: flat(&rp.path),
        });
    }
    d.events = job
        .events
        .iter()
        .map(|e| EventView {
            t: e.t,
            kind: e.kind.clone(),
            obstacle: e.obstacle.clone(),
            on_robot: e.on_robot,
            blocked_path: e.blocked_path,
        })
        .collect();
    let mut run = serde_json::Value::Null;
    if let Some(o) = &job.outcome {
        title.push_str(&format!(
            "; run {} in {:.1} s, {} collision{}",
            o.end_reason.name(),
            o.time_s,
            o.collisions.len(),
            if o.collisions.len() == 1 { "" } else { "s" }
        ));
        d.collisions = o.collisions.clone();
        let track = track_view(&o.trajectory, &d.paths);
        d.movers = world
            .spec
            .movers
            .iter()
            .enumerate()
            .map(|(k, m)| {
                let name = m.name.clone().unwrap_or_else(|| format!("mover #{k}"));
                let (dx, dy) = track
                    .t
                    .iter()
                    .map(|&t| {
                        let o = m.offset_at(t).0;
                        (q(o.x), q(o.y))
                    })
                    .unzip();
                MoverView {
                    shape: ObstacleView::new(name, &m.shape, 0.0),
                    dx,
                    dy,
                }
            })
            .collect();
        d.track = Some(track);
        run = serde_json::json!({
            "end_reason": o.end_reason.name(),
            "reached_goal": o.reached_goal,
            "time_s": o.time_s,
            "distance": o.distance,
            "steps": o.steps,
            "collisions": o.collisions.len(),
            "min_clearance": o.min_clearance,
            "max_tracking_error": o.max_tracking_error,
        });
    }
    d.title = title;
    d.summary = serde_json::json!({
        "plan": plan_summary(r),
        "run": run,
        "robot": job.drive,
        "controller": job.controller,
    });
    if let Some(first) = &job.first {
        d.colony = colony_view(&job.grid, first, s, g);
    }
    d.sensed_cells = job
        .sensed_cells
        .iter()
        .flat_map(|c| c.iter().map(|v| q(*v)))
        .collect();
    d.sensed = job.sensed.clone();
    d.stops = job.stops.clone();
    page(&d.title, &d)
}

fn polyline(points: &[f64]) -> Vec<Vec2> {
    points
        .chunks_exact(2)
        .map(|c| Vec2::new(c[0], c[1]))
        .collect()
}

/// The trajectory decimated to [`MAX_SAMPLES`], with the tracking error against the path in
/// force at each sample's time.
fn track_view(samples: &[crate::sim::Sample], paths: &[PathView]) -> TrackView {
    let stride = samples.len().div_ceil(MAX_SAMPLES).max(1);
    let mut keep: Vec<usize> = (0..samples.len()).step_by(stride).collect();
    if let Some(last) = samples.len().checked_sub(1)
        && keep.last() != Some(&last)
    {
        keep.push(last);
    }
    let lines: Vec<(f64, Vec<Vec2>)> = paths
        .iter()
        .filter(|p| p.found && p.points.len() >= 4)
        .map(|p| (p.t, polyline(&p.points)))
        .collect();
    let mut tv = TrackView {
        stride,
        ..TrackView::default()
    };
    for k in keep {
        let s = &samples[k];
        let path = lines.iter().rev().find(|(t, _)| *t <= s.t + 1e-6);
        let err = path.map_or(0.0, |(_, pts)| {
            crate::sim::distance_to_polyline(Vec2::new(s.x, s.y), pts)
        });
        tv.t.push((s.t * 1e4).round() / 1e4);
        tv.x.push(q(s.x));
        tv.y.push(q(s.y));
        tv.heading.push(q(s.heading));
        tv.v.push(q(s.v));
        tv.omega.push(q(s.omega));
        tv.clearance.push(q(s.clearance.min(1e6)));
        tv.error.push(q(err));
    }
    tv
}

#[derive(Serialize)]
struct BatchData<'a> {
    kind: &'static str,
    title: String,
    antnav: &'static str,
    summary: &'a [InputSummary],
    records: &'a [RunRecord],
}

/// The page of a batch: per input its success rate, collisions and the histograms of
/// length and plan time; every run in a sortable table, the worst first.
pub fn batch_page(title: &str, records: &[RunRecord], summary: &[InputSummary]) -> Result<String> {
    page(
        title,
        &BatchData {
            kind: "batch",
            title: title.to_string(),
            antnav: env!("CARGO_PKG_VERSION"),
            summary,
            records,
        },
    )
}

/// Escape text for the page's `<title>`.
fn escape_html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The page with `data` embedded: JSON in a `<script type="application/json">`, with `<`
/// escaped so no string in it can close the element.
fn page(title: &str, data: &impl Serialize) -> Result<String> {
    let json = serde_json::to_string(data)
        .map_err(|e| Error::output(format!("cannot encode the replay's data: {e}")))?
        .replace('<', "\\u003c");
    Ok(PAGE
        .replace("{{TITLE}}", &escape_html(title))
        .replace("{{STYLE}}", STYLE)
        .replace("{{SCRIPT}}", &SCRIPT.replace("</script", "<\\/script"))
        .replace("{{DATA}}", &json))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_the_first_and_last_and_fits_the_budget() {
        let sizes = vec![MAX_WALK_STEPS / 10; 100];
        let keep = kept_iterations(&sizes);
        assert!(keep[0] && keep[99]);
        let kept: usize = sizes
            .iter()
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(s, _)| s)
            .sum();
        assert!(kept <= MAX_WALK_STEPS, "{kept}");
        assert!(keep.iter().filter(|k| **k).count() >= 9);
        assert!(kept_iterations(&[5, 5, 5]).iter().all(|k| *k));
    }

    #[test]
    fn data_cannot_close_the_script_element() {
        let d = BatchData {
            kind: "batch",
            title: "</script><b>".into(),
            antnav: "0",
            summary: &[],
            records: &[],
        };
        let html = page(&d.title, &d).unwrap();
        let data_start = html.find("id=\"replay-data\"").unwrap();
        let rest = &html[data_start..];
        let end = rest.find("</script>").unwrap();
        assert!(!rest[..end].contains("</"), "{}", &rest[..end]);
        assert!(html.contains("<title>&lt;/script&gt;&lt;b&gt;</title>"));
    }
}
