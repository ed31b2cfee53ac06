//! The figures show the pinned answers: each example is run as the book's figure build runs it,
//! its SVG is read back, and what it draws (the path on the map, the nodes shaded as expanded,
//! the path through the maze, the curves and dots of the rotation figures) is decoded from pixel
//! coordinates and compared with the snapshot the page shows next to it.

mod common;

use std::collections::BTreeSet;

use uas::search::Graph;

// ---- reading an SVG written by plotters ----

/// One element: its tag, its attributes, and for `<text>` its content.
#[derive(Debug)]
struct Element {
    tag: String,
    attrs: Vec<(String, String)>,
    text: String,
}

impl Element {
    fn attr(&self, name: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| k == name).map(|(_, v)| v.as_str())
    }
    fn num(&self, name: &str) -> f64 {
        self.attr(name)
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{} has no number {name}", self.tag))
    }
    fn is(&self, tag: &str, attrs: &[(&str, &str)]) -> bool {
        self.tag == tag && attrs.iter().all(|(k, v)| self.attr(k) == Some(v))
    }
    /// The `points` of a polyline, in pixels.
    fn points(&self) -> Vec<(f64, f64)> {
        self.attr("points")
            .unwrap_or("")
            .split_whitespace()
            .map(|p| {
                let (x, y) = p.split_once(',').expect("x,y");
                (x.parse().unwrap(), y.parse().unwrap())
            })
            .collect()
    }
    fn centre(&self) -> (f64, f64) {
        (self.num("cx"), self.num("cy"))
    }
}

/// Every opening element of the document, in order (plotters writes no nesting that matters here).
fn parse_svg(svg: &str) -> Vec<Element> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find('<') {
        rest = &rest[start + 1..];
        if rest.starts_with('/') || rest.starts_with('?') || rest.starts_with('!') {
            continue;
        }
        let end_tag = rest.find(|c: char| c.is_whitespace() || c == '>' || c == '/').unwrap();
        let tag = rest[..end_tag].to_string();
        rest = &rest[end_tag..];
        let mut attrs = Vec::new();
        loop {
            rest = rest.trim_start();
            if rest.starts_with("/>") || rest.starts_with('>') {
                break;
            }
            let eq = rest.find('=').expect("attribute");
            let name = rest[..eq].trim().to_string();
            let value_start = rest[eq..].find('"').unwrap() + eq + 1;
            let value_end = rest[value_start..].find('"').unwrap() + value_start;
            attrs.push((name, rest[value_start..value_end].to_string()));
            rest = &rest[value_end + 1..];
        }
        let close = rest.find('>').unwrap();
        let self_closing = rest.starts_with("/>");
        rest = &rest[close + 1..];
        let text = if tag == "text" && !self_closing {
            rest[..rest.find("</text>").expect("</text>")].trim().to_string()
        } else {
            String::new()
        };
        out.push(Element { tag, attrs, text });
    }
    out
}

/// Runs an example with `--figures` into a scratch folder and reads the SVG back.
fn figure(example: &str, file: &str) -> Vec<Element> {
    let dir = common::scratch_dir(&format!("figure_{example}"));
    let out = common::run_example(example, &["--figures", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{example} failed: {}", String::from_utf8_lossy(&out.stderr));
    let path = dir.join(file);
    parse_svg(&std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())))
}

/// A linear map from pixels to data along one axis, fitted to the chart's own tick labels.
#[derive(Debug, Clone, Copy)]
struct Axis {
    pixel: (f64, f64),
    value: (f64, f64),
}

impl Axis {
    fn value(&self, px: f64) -> f64 {
        self.value.0 + (px - self.pixel.0) * (self.value.1 - self.value.0) / (self.pixel.1 - self.pixel.0)
    }
    /// Data units per pixel.
    fn per_pixel(&self) -> f64 {
        ((self.value.1 - self.value.0) / (self.pixel.1 - self.pixel.0)).abs()
    }
}

/// The x and y axes of a one-panel chart, from its numeric tick labels: y ticks are right-aligned
/// (`text-anchor="end"`), x ticks are centred and share one baseline below the chart.
fn chart_axes(svg: &[Element]) -> (Axis, Axis) {
    let ticks = |anchor: &str| -> Vec<(f64, f64, f64)> {
        svg.iter()
            .filter(|e| e.is("text", &[("text-anchor", anchor)]))
            .filter_map(|e| Some((e.num("x"), e.num("y"), e.text.parse::<f64>().ok()?)))
            .collect()
    };
    // (pixel, value) pairs; the two labels farthest apart fix the map best
    let fit = |mut ticks: Vec<(f64, f64)>| {
        ticks.sort_by(|a, b| a.1.total_cmp(&b.1));
        let (first, last) = (ticks[0], ticks[ticks.len() - 1]);
        assert!(last.1 > first.1, "an axis needs two tick labels");
        Axis { pixel: (first.0, last.0), value: (first.1, last.1) }
    };
    let y_ticks = ticks("end");
    let x_all = ticks("middle");
    // the x ticks: the most common baseline among centred numeric labels
    let base = x_all
        .iter()
        .map(|t| t.1)
        .max_by_key(|&y| x_all.iter().filter(|t| t.1 == y).count())
        .expect("x tick labels");
    let x = fit(x_all.iter().filter(|t| t.1 == base).map(|t| (t.0, t.2)).collect());
    let y = fit(y_ticks.iter().map(|t| (t.1, t.2)).collect());
    (x, y)
}

// ---- the pinned answers ----

fn course() -> Graph {
    Graph::load(uas::cli::bundled_data("course-graph.toml")).expect("bundled map is valid")
}

/// The `path:` line of a trace snapshot, as node names.
fn pinned_path(snapshot: &str) -> Vec<String> {
    let body = common::snapshot_body(snapshot);
    let line = body.lines().find_map(|l| l.strip_prefix("path: ")).expect("a path line");
    line.split(" → ").map(String::from).collect()
}

/// The closed list after the last step of a trace snapshot: the nodes it expanded.
fn pinned_closed(snapshot: &str) -> BTreeSet<String> {
    let body = common::snapshot_body(snapshot);
    let line = body.lines().filter_map(|l| l.trim().strip_prefix("closed: ")).last().expect("a closed list");
    line.split_whitespace().map(|e| e.split('(').next().unwrap().to_string()).collect()
}

// ---- the course map ----

/// What each panel of a course-map figure draws: the path (node names along the thick line) and
/// the nodes shaded as expanded, decoded by matching pixels with the panel's node circles.
fn map_panels(svg: &[Element], graph: &Graph) -> Vec<(Vec<String>, BTreeSet<String>)> {
    let n = graph.names.len();
    let outlines: Vec<(f64, f64)> = svg
        .iter()
        .filter(|e| e.is("circle", &[("r", "6"), ("fill", "none"), ("stroke", "#000000")]))
        .map(Element::centre)
        .collect();
    assert_eq!(outlines.len() % n, 0, "every panel draws every node");
    let panels: Vec<&[(f64, f64)]> = outlines.chunks(n).collect();
    let node_at = |panel: &[(f64, f64)], p: (f64, f64)| panel.iter().position(|&c| c == p);
    let mut paths: Vec<Option<Vec<String>>> = vec![None; panels.len()];
    for line in svg.iter().filter(|e| e.is("polyline", &[("stroke-width", "4")])) {
        let pts = line.points();
        for (k, panel) in panels.iter().enumerate() {
            let nodes: Option<Vec<usize>> = pts.iter().map(|&p| node_at(panel, p)).collect();
            if let Some(nodes) = nodes.filter(|v| v.len() >= 2) {
                assert!(paths[k].is_none(), "panel {k} draws two paths");
                paths[k] = Some(nodes.iter().map(|&i| graph.names[i].clone()).collect());
            }
        }
    }
    let shaded: Vec<(f64, f64)> = svg
        .iter()
        .filter(|e| e.tag == "circle" && e.attr("r") == Some("6") && e.attr("fill") != Some("none"))
        .map(Element::centre)
        .collect();
    panels
        .iter()
        .zip(paths)
        .enumerate()
        .map(|(k, (panel, path))| {
            let expanded =
                shaded.iter().filter_map(|&p| node_at(panel, p)).map(|i| graph.names[i].clone()).collect();
            (path.unwrap_or_else(|| panic!("panel {k} draws no path")), expanded)
        })
        .collect()
}

#[test]
fn trace_figures_draw_the_pinned_path_and_expanded_nodes() {
    let graph = course();
    for (example, snapshots) in [
        ("dfs_trace", vec!["dfs_trace", "dfs_trace_highest"]),
        ("bfs_trace", vec!["bfs_trace"]),
        ("dijkstra_trace", vec!["dijkstra_trace"]),
        ("greedy_trace", vec!["greedy_trace"]),
        ("astar_trace", vec!["astar_trace"]),
    ] {
        let panels = map_panels(&figure(example, &format!("{example}.svg")), &graph);
        assert_eq!(panels.len(), snapshots.len(), "{example}: one panel per trace");
        for ((path, expanded), snapshot) in panels.iter().zip(&snapshots) {
            assert_eq!(path, &pinned_path(snapshot), "{example}.svg draws another path than {snapshot}.snap");
            assert_eq!(
                expanded,
                &pinned_closed(snapshot),
                "{example}.svg shades other nodes than {snapshot}.snap expands"
            );
        }
    }
}

#[test]
fn heuristic_check_figure_draws_every_searchs_pinned_path() {
    let graph = course();
    let panels = map_panels(&figure("heuristic_check", "heuristic_check.svg"), &graph);
    // search_summary.snap: one row per algorithm, in the figure's order; expanded, then the path
    let body = common::snapshot_body("search_summary");
    let rows: Vec<(usize, Vec<String>)> = body
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let path_start = l.find(" s0").expect("a path column");
            let cols: Vec<&str> = l[..path_start].split_whitespace().collect();
            let expanded = cols[cols.len() - 5].parse().unwrap();
            (expanded, l[path_start..].split_whitespace().map(String::from).collect())
        })
        .collect();
    assert_eq!(panels.len(), rows.len(), "one panel per row of search_summary.snap");
    // A panel shades each expanded node once; the table counts expansions, and A* with an
    // inconsistent heuristic expands a reopened node again (none on the course map, some on an
    // edited one): shaded nodes + reopenings = expansions.
    let algorithms = uas::search::Algorithm::ALL;
    for (((path, shaded), (pinned_expanded, pinned_path)), a) in panels.iter().zip(&rows).zip(algorithms) {
        assert_eq!(path, pinned_path, "{a:?}: the panel's path is the pinned one");
        let reopened = uas::search::trace(&graph, a).result.reopened;
        assert_eq!(
            shaded.len() + reopened,
            *pinned_expanded,
            "{a:?}: {} nodes shaded, {reopened} reopened; the pinned answer expands {pinned_expanded}",
            shaded.len()
        );
    }
}

// ---- the grid mazes ----

#[test]
fn maze_2d_figure_draws_the_pinned_routes() {
    let svg = figure("maze_2d", "maze_2d.svg");
    let body = common::snapshot_body("maze_2d");
    let cell = |s: &str| -> (i64, i64) {
        let (x, y) = s.trim_matches(|c| c == '(' || c == ')').split_once(',').unwrap();
        (x.parse().unwrap(), y.parse().unwrap())
    };
    // "maze 10 x 10 x 1, start (0,0), goal (3,5)"
    let head = body.lines().next().unwrap();
    let start =
        cell(head.split("start ").nth(1).unwrap().split(',').take(2).collect::<Vec<_>>().join(",").as_str());
    let goal = cell(head.split("goal ").nth(1).unwrap());
    // The S and G marks give the pixel scale of the grid.
    let mark = |colour: &str| {
        svg.iter()
            .find(|e| e.is("circle", &[("r", "7"), ("fill", colour)]))
            .map(Element::centre)
            .expect("S/G mark")
    };
    let (s_px, g_px) = (mark("#007800"), mark("#C80000"));
    let scale =
        ((g_px.0 - s_px.0) / (goal.0 - start.0) as f64, (g_px.1 - s_px.1) / (goal.1 - start.1) as f64);
    let to_cell = |p: (f64, f64)| {
        (
            start.0 + ((p.0 - s_px.0) / scale.0).round() as i64,
            start.1 + ((p.1 - s_px.1) / scale.1).round() as i64,
        )
    };
    // Each drawn planner's path: the first thick line in its colour (its legend sample comes later).
    let mut drawn: Vec<(String, Vec<(i64, i64)>)> = Vec::new();
    for line in svg.iter().filter(|e| e.is("polyline", &[("stroke-width", "3")])) {
        let colour = line.attr("stroke").unwrap().to_string();
        if drawn.iter().all(|(c, _)| *c != colour) {
            drawn.push((colour, line.points().into_iter().map(to_cell).collect()));
        }
    }
    let corners = |cells: &[(i64, i64)]| -> Vec<(i64, i64)> {
        let mut out = vec![cells[0]];
        for w in cells.windows(3) {
            if (w[1].0 - w[0].0, w[1].1 - w[0].1) != (w[2].0 - w[1].0, w[2].1 - w[1].1) {
                out.push(w[1]);
            }
        }
        out.push(*cells.last().unwrap());
        out
    };
    // Every planner but the report's greedy one is drawn, in the order of the table.
    let pinned: Vec<Vec<(i64, i64)>> = body
        .lines()
        .filter(|l| l.contains(" corners: ") && !l.starts_with("report greedy_3d"))
        .map(|l| l.split(" corners: ").nth(1).unwrap().split(" → ").map(cell).collect())
        .collect();
    assert_eq!(drawn.len(), pinned.len(), "one path per planner drawn");
    for ((colour, cells), want) in drawn.iter().zip(&pinned) {
        assert!(
            cells.windows(2).all(|w| (w[0].0 - w[1].0).abs() + (w[0].1 - w[1].1).abs() == 1),
            "{colour}: moves between neighbours"
        );
        assert_eq!(&corners(cells), want, "the path drawn in {colour}");
    }
}

// ---- the rotations figures ----

fn pinned_json(name: &str) -> serde_json::Value {
    serde_json::from_str(&common::snapshot_body(&format!("{name}.json"))).expect("pinned JSON")
}

/// The series of an x–y figure, in data units: one per colour, in the palette's order.
fn xy_series(svg: &[Element], dotted: bool) -> Vec<Vec<(f64, f64)>> {
    let (x, y) = chart_axes(svg);
    let to_data = |p: (f64, f64)| (x.value(p.0), y.value(p.1));
    uas::plot::PALETTE
        .iter()
        .map(|c| format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2))
        .map(|hex| {
            if dotted {
                svg.iter()
                    .filter(|e| e.is("circle", &[("r", "3"), ("fill", hex.as_str())]))
                    .map(|e| to_data(e.centre()))
                    .collect()
            } else {
                svg.iter()
                    .filter(|e| e.is("polyline", &[("stroke", hex.as_str()), ("stroke-width", "2")]))
                    .map(Element::points)
                    .max_by_key(Vec::len) // the curve, not its legend sample
                    .map(|pts| pts.into_iter().map(to_data).collect())
                    .unwrap_or_default()
            }
        })
        .take_while(|s: &Vec<(f64, f64)>| !s.is_empty())
        .collect()
}

#[test]
fn euler_rates_figure_passes_through_the_pinned_sweep() {
    let svg = figure("euler_rates", "euler_rates.svg");
    let (x, y) = chart_axes(&svg);
    let curves = xy_series(&svg, false);
    assert_eq!(curves.len(), 3, "roll, pitch and yaw rate");
    let pinned = pinned_json("euler_rates");
    let mut checked = 0;
    for point in pinned["sweep"].as_array().unwrap() {
        let theta = point["theta"].as_f64().unwrap().to_degrees();
        let Some(rates) = point["euler_rates"].as_array() else { continue }; // none at 90°
        let rates: Vec<f64> = rates.iter().map(|v| v.as_f64().unwrap()).collect();
        for (curve, want) in curves.iter().zip(&rates) {
            let (first, last) = (curve[0].0, curve[curve.len() - 1].0);
            if theta < first - 1e-9 || theta > last + 2.0 * x.per_pixel() {
                continue; // the figure stops short of the singular pitch
            }
            let nearest =
                curve.iter().min_by(|a, b| (a.0 - theta).abs().total_cmp(&(b.0 - theta).abs())).unwrap();
            assert!((nearest.0 - theta).abs() <= 2.0 * x.per_pixel());
            assert!(
                (nearest.1 - want).abs() <= 2.0 * y.per_pixel(),
                "at pitch {theta}° the figure shows {} where {want} is pinned",
                nearest.1
            );
            checked += 1;
        }
    }
    assert!(checked >= 9, "the sweep has at least three pitches inside the figure");
}

#[test]
fn gimbal_lock_figure_dots_lie_on_the_pinned_lines() {
    let svg = figure("gimbal_lock", "gimbal_lock.svg");
    let (x, y) = chart_axes(&svg);
    let series = xy_series(&svg, true);
    let pinned = pinned_json("gimbal_lock");
    // one series per locked case but the identity, in the data file's order
    let lines: Vec<(f64, f64)> = pinned["cases"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["axis_angle"]["case"] != "Identity")
        .filter_map(|c| {
            let lock = c["inverse"]["lock"].as_object()?;
            Some((lock["sign"].as_f64().unwrap(), lock["combination"].as_f64().unwrap().to_degrees()))
        })
        .collect();
    assert_eq!(series.len(), lines.len());
    let tolerance = 2.0 * (x.per_pixel() + y.per_pixel());
    for (dots, (sign, combination)) in series.iter().zip(&lines) {
        assert!(dots.len() >= 36, "a whole line of pairs, not a few points");
        for &(psi, phi) in dots {
            let off = (psi + sign * phi - combination).rem_euclid(360.0);
            assert!(
                off.min(360.0 - off) <= tolerance,
                "(ψ, φ) = ({psi}, {phi}) is off ψ {sign:+} φ = {combination}"
            );
        }
    }
}

#[test]
fn euler_quaternion_figure_peaks_where_the_pinned_table_says() {
    let svg = figure("euler_quaternion", "euler_quaternion.svg");
    let (x, y) = chart_axes(&svg);
    let curves = xy_series(&svg, false);
    // "  roll only: (a, 0, 0)          126.870° at a = -180.0°", one line per curve
    let body = common::snapshot_body("euler_quaternion");
    let pinned: Vec<(f64, f64)> = body
        .lines()
        .skip_while(|l| !l.starts_with("Largest error"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .map(|l| {
            let (head, at) = l.rsplit_once("° at a = ").unwrap();
            let value = head.rsplit(' ').next().unwrap().parse().unwrap();
            (at.trim_end_matches('°').parse().unwrap(), value)
        })
        .collect();
    assert_eq!(curves.len(), pinned.len(), "one curve per line of the table");
    for (curve, &(at, value)) in curves.iter().zip(&pinned) {
        let peak =
            curve.iter().copied().fold((0.0, f64::NEG_INFINITY), |b, p| if p.1 > b.1 + 1e-9 { p } else { b });
        assert!((peak.1 - value).abs() <= 2.0 * y.per_pixel(), "peak {} drawn, {value} pinned", peak.1);
        assert!((peak.0 - at).abs() <= 2.0 * x.per_pixel(), "peak at {} drawn, at {at} pinned", peak.0);
    }
}

#[test]
fn maze_3d_figure_draws_the_pinned_routes_layer_by_layer() {
    let svg = figure("maze_3d", "maze_3d.svg");
    let body = common::snapshot_body("maze_3d");
    let cell = |s: &str| -> [i64; 3] {
        let v: Vec<i64> =
            s.trim_matches(|c| c == '(' || c == ')').split(',').map(|x| x.parse().unwrap()).collect();
        [v[0], v[1], v[2]]
    };
    // "maze 7 x 7 x 5, start (0,0,0), goal (6,6,4)"
    let head = body.lines().next().unwrap();
    let dims: Vec<i64> = head
        .trim_start_matches("maze ")
        .split(',')
        .next()
        .unwrap()
        .split(" x ")
        .map(|v| v.parse().unwrap())
        .collect();
    let start = cell(head.split("start ").nth(1).unwrap().split(", goal").next().unwrap());
    let goal = cell(head.split("goal ").nth(1).unwrap());
    // One panel per layer, three to a row, below a 40-pixel title, all the same size.
    let root = svg.iter().find(|e| e.tag == "svg").unwrap();
    let cols = dims[2].min(3);
    let rows = (dims[2] + cols - 1) / cols;
    let (w, h) = (root.num("width") / cols as f64, (root.num("height") - 40.0) / rows as f64);
    let panel_of = |z: i64| ((z % cols) as f64 * w, 40.0 + (z / cols) as f64 * h);
    let mark = |colour: &str| {
        svg.iter()
            .find(|e| e.is("circle", &[("r", "7"), ("fill", colour)]))
            .map(Element::centre)
            .expect("S/G mark")
    };
    // S and G, each moved back into the first panel, give the pixel scale of a layer.
    let (s_px, g_px) = (mark("#007800"), mark("#C80000"));
    let (s_off, g_off) = (panel_of(start[2]), panel_of(goal[2]));
    let s0 = (s_px.0 - s_off.0, s_px.1 - s_off.1 + 40.0);
    let g0 = (g_px.0 - g_off.0, g_px.1 - g_off.1 + 40.0);
    let scale = ((g0.0 - s0.0) / (goal[0] - start[0]) as f64, (g0.1 - s0.1) / (goal[1] - start[1]) as f64);
    let to_cell = |p: (f64, f64)| -> [i64; 3] {
        let (col, row) = ((p.0 / w).floor(), ((p.1 - 40.0) / h).floor());
        let z = row as i64 * cols + col as i64;
        let (x, y) = (p.0 - col * w, p.1 - row * h);
        [
            start[0] + ((x - s0.0) / scale.0).round() as i64,
            start[1] + ((y - s0.1) / scale.1).round() as i64,
            z,
        ]
    };
    // Each planner's path is drawn one layer after the other, in its own colour; the legend's
    // 20-pixel samples are not part of it.
    let mut drawn: Vec<(String, Vec<[i64; 3]>)> = Vec::new();
    for line in svg.iter().filter(|e| e.is("polyline", &[("stroke-width", "3")])) {
        let pts = line.points();
        if pts.len() == 2 && pts[0].1 == pts[1].1 && (pts[1].0 - pts[0].0 - 20.0).abs() < 0.5 {
            continue;
        }
        let colour = line.attr("stroke").unwrap().to_string();
        let cells = pts.into_iter().map(to_cell);
        match drawn.iter_mut().find(|(c, _)| *c == colour) {
            Some((_, path)) => path.extend(cells),
            None => drawn.push((colour, cells.collect())),
        }
    }
    let corners = |cells: &[[i64; 3]]| -> Vec<[i64; 3]> {
        let step = |a: [i64; 3], b: [i64; 3]| [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let mut out = vec![cells[0]];
        for k in 1..cells.len() - 1 {
            if step(cells[k - 1], cells[k]) != step(cells[k], cells[k + 1]) {
                out.push(cells[k]);
            }
        }
        out.push(cells[cells.len() - 1]);
        out
    };
    let pinned: Vec<Vec<[i64; 3]>> = body
        .lines()
        .filter(|l| l.contains(" corners: ") && !l.starts_with("report greedy_3d"))
        .map(|l| l.split(" corners: ").nth(1).unwrap().split(" → ").map(cell).collect())
        .collect();
    assert_eq!(drawn.len(), pinned.len(), "one path per planner drawn");
    for ((colour, cells), want) in drawn.iter().zip(&pinned) {
        for pair in cells.windows(2) {
            let d: i64 = (0..3).map(|i| (pair[0][i] - pair[1][i]).abs()).sum();
            assert_eq!(d, 1, "{colour}: {:?} to {:?} is not one move", pair[0], pair[1]);
        }
        assert_eq!(&corners(cells), want, "the path drawn in {colour}");
    }
}

/// Runs `draw` on its own thread and fails if it has not returned within 10 s: a chart primitive
/// handed an overflowing range must refuse it, not loop (issue 16, defect 2).
fn returns_promptly<T: Send + 'static>(what: &str, draw: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || tx.send(draw()).ok());
    rx.recv_timeout(std::time::Duration::from_secs(10)).unwrap_or_else(|_| panic!("{what}: still drawing after 10 s"))
}

#[test]
fn chart_primitives_refuse_ranges_they_cannot_draw() {
    use uas::plot::{Series, TimeSeriesFigure, XyFigure, draw_loglog};
    let dir = common::scratch_dir("undrawable_ranges");
    for (name, points) in [
        ("overflow", vec![(0.0, -1e308), (1.0, 1e308)]),
        ("huge", vec![(0.0, 1e300), (1.0, 2e300)]),
        ("x_overflow", vec![(-1e308, 0.0), (1e308, 1.0)]),
    ] {
        let path = dir.join(format!("xy_{name}.svg"));
        let figure = XyFigure::new("t", "x", "y", vec![Series::line("s", points.clone())]);
        let shown = path.display().to_string();
        let result = returns_promptly(name, move || figure.write_svg(&path));
        let e = result.expect_err("an undrawable range is an error");
        assert!(e.to_string().contains(&shown) && e.to_string().contains("axis"), "{e}");
        let path = dir.join(format!("ts_{name}.svg"));
        let figure = TimeSeriesFigure::new("t", "t [s]").panel("y", vec![Series::line("s", points.clone())]);
        assert!(returns_promptly(name, move || figure.write_svg(&path)).is_err());
        let path = dir.join(format!("log_{name}.svg"));
        let panels = vec![("y".to_string(), vec![("s".to_string(), points.iter().map(|p| (p.0.abs() + 1.0, p.1.abs())).collect())])];
        assert!(returns_promptly(name, move || draw_loglog("t", "x", &panels, &path)).is_err());
    }
    // A figure with ordinary values still draws.
    let path = dir.join("fine.svg");
    XyFigure::new("t", "x", "y", vec![Series::line("s", vec![(0.0, 1.0), (1.0, 2.0)])]).write_svg(&path).unwrap();
}
