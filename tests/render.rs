//! Pictures: valid SVG, non-blank PNG, and the same bytes every time.

use antnav::planner::HacoConfig;
use antnav::render::{self, Curve, Scene};
use antnav::{Grid, World};
use resvg::{tiny_skia, usvg};

fn plan_picture(paper_layers: bool) -> (String, Vec<u8>) {
    let world = World::from_file(std::path::Path::new("worlds/clutter.toml")).unwrap();
    let grid = Grid::from_world(&world);
    let (s, g) = (world.spec.start, world.spec.goal);
    let result = antnav::Planner::on_grid(&world, &grid, HacoConfig::default())
        .unwrap()
        .run(s, g);
    let colony = result.colony.as_ref().unwrap();
    let mut scene = Scene::new(&world, "clutter test");
    scene.grid = Some(&grid);
    scene.smell = result.smell.as_deref();
    scene.area = Some(&colony.area);
    scene.walks = &colony.last_walks;
    scene.best_walk = colony.best_walk.as_ref();
    scene.path = &result.report.path.points;
    scene.paper_layers = paper_layers;
    let svg = render::scene_svg(&scene).unwrap();
    let png = render::svg_to_png(&svg).unwrap();
    (svg, png)
}

fn assert_valid_svg(svg: &str) {
    let tree = usvg::Tree::from_str(svg, &usvg::Options::default()).expect("parses as SVG");
    let size = tree.size();
    assert!(size.width() > 100.0 && size.height() > 100.0);
}

/// Share of pixels that are not white, and how many distinct colours there are.
fn ink(png: &[u8]) -> (f64, usize) {
    let pix = tiny_skia::Pixmap::decode_png(png).expect("decodes as PNG");
    let data = pix.data();
    let mut colours = std::collections::HashSet::new();
    let mut inked = 0usize;
    for px in data.chunks(4) {
        if px[0] < 250 || px[1] < 250 || px[2] < 250 {
            inked += 1;
        }
        colours.insert([px[0] / 16, px[1] / 16, px[2] / 16]);
    }
    (inked as f64 / (data.len() / 4) as f64, colours.len())
}

#[test]
fn plan_pictures_are_valid_non_blank_and_deterministic() {
    let (svg, png) = plan_picture(false);
    assert_valid_svg(&svg);
    assert!(svg.contains("clutter test"), "the title is in the picture");
    assert!(
        svg.contains("adjusted path") && svg.contains("neighbouring area"),
        "legend present"
    );
    // The paper's own layers only on request (`--layers paper`).
    assert!(
        !svg.contains("smell area") && !svg.contains("path0"),
        "paper layers by default"
    );
    let (paper, _) = plan_picture(true);
    assert_valid_svg(&paper);
    assert!(
        paper.contains("smell area") && paper.contains("best ant: path0"),
        "paper layers missing"
    );
    let (share, colours) = ink(&png);
    assert!(share > 0.2, "only {share} of the pixels are drawn");
    assert!(colours >= 8, "only {colours} colours");
    let (svg2, png2) = plan_picture(false);
    assert_eq!(svg, svg2);
    assert_eq!(png, png2);
}

#[test]
fn convergence_chart_is_valid_and_non_blank() {
    let curves = vec![
        Curve {
            name: "a".into(),
            values: vec![None, Some(500.0), Some(480.0), Some(470.0)],
        },
        Curve {
            name: "b".into(),
            values: vec![Some(490.0), Some(490.0), Some(472.0), Some(472.0)],
        },
    ];
    let svg = render::convergence_svg("test chart", &curves).unwrap();
    assert_valid_svg(&svg);
    assert!(svg.contains("iteration"));
    let png = render::svg_to_png(&svg).unwrap();
    let (share, _) = ink(&png);
    assert!(share > 0.01);
    assert_eq!(png, render::svg_to_png(&svg).unwrap());
}

#[test]
fn a_blank_picture_would_be_caught() {
    // The checker itself: an empty white SVG has no ink.
    let blank = r#"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="200"><rect width="200" height="200" fill="white"/></svg>"#;
    let png = render::svg_to_png(blank).unwrap();
    assert_eq!(ink(&png).0, 0.0);
}

/// The data a replay page embeds.
fn replay_data(html: &str) -> serde_json::Value {
    let start = html.find("id=\"replay-data\">").unwrap() + "id=\"replay-data\">".len();
    let end = start + html[start..].find("</script>").unwrap();
    serde_json::from_str(&html[start..end]).unwrap()
}

#[test]
fn a_replay_has_each_obstacle_as_it_was_between_its_events() {
    // clutter_moves: "crate" added at 0 (before the plan), o3 moved at 12 s.
    let job = antnav::runs::job::run(
        std::path::Path::new("worlds/scenarios/clutter_moves.toml"),
        &antnav::runs::job::JobOptions::default(),
    )
    .unwrap();
    let d = replay_data(&antnav::render::replay::run_page(&job).unwrap());
    let obstacles = d["obstacles"].as_array().unwrap();
    let named = |n: &str| -> Vec<&serde_json::Value> {
        obstacles.iter().filter(|o| o["name"] == n).collect()
    };
    let o3 = named("o3");
    assert_eq!(o3.len(), 2, "{o3:?}");
    assert_eq!(
        (o3[0]["from"].as_f64(), o3[0]["to"].as_f64()),
        (Some(0.0), Some(12.0))
    );
    assert_eq!(
        (o3[1]["from"].as_f64(), o3[1]["to"].as_f64()),
        (Some(12.0), None)
    );
    let place = |o: &serde_json::Value| (o["points"].clone(), o["center"].clone());
    assert_ne!(
        place(o3[0]),
        place(o3[1]),
        "the move changed nothing: {o3:?}"
    );
    // The crate is there from the start, once.
    let c = named("crate");
    assert_eq!(c.len(), 1, "{c:?}");
    assert_eq!(c[0]["from"].as_f64(), Some(0.0));
    // Every other obstacle once, for the whole run.
    let world = antnav::World::from_file(std::path::Path::new("worlds/clutter.toml")).unwrap();
    assert_eq!(obstacles.len(), world.spec.obstacles.len() + 2);
    // The track is the run's, and its tracking error is measured against the path followed.
    let track = &d["track"];
    let n = track["t"].as_array().unwrap().len();
    assert_eq!(n, job.outcome.as_ref().unwrap().trajectory.len());
    let max_err = track["error"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e.as_f64().unwrap())
        .fold(0.0, f64::max);
    let reported = job.outcome.as_ref().unwrap().max_tracking_error as f64;
    assert!(
        (max_err - reported).abs() < 0.01,
        "{max_err} against {reported}"
    );
}
