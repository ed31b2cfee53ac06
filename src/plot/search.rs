//! Figures of the Path-planning chapter: the course map with the path each search found, grid
//! mazes with their paths, and the scaling of search cost with grid size.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{PlotError, colour, ensure_parent, padded_range};
use crate::search::{Graph, Trace};

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// Where the course-map figures put each node and edge: the data file's positions, and the
/// padded ranges the axes span. The book's explorers draw their map from this same layout.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MapLayout {
    /// The x range drawn (the positions with a margin).
    pub x: (f64, f64),
    /// The y range drawn.
    pub y: (f64, f64),
    /// Each node's position, by node number.
    pub positions: Vec<(f64, f64)>,
    /// Every edge once, as the data file gives it.
    pub edges: Vec<LayoutEdge>,
    /// Whether the edges are one-way.
    pub directed: bool,
}

/// One edge of a [`MapLayout`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LayoutEdge {
    /// One end.
    pub from: usize,
    /// The other end (the head of a one-way edge).
    pub to: usize,
    /// The cost, with the decimal the figure labels it with.
    #[serde(serialize_with = "crate::fixed::shown::one")]
    pub cost: f64,
}

/// The layout of the map figures; `None` when the graph has no `[position]` table.
pub fn map_layout(graph: &Graph) -> Option<MapLayout> {
    let pos = graph.positions.as_ref()?;
    Some(MapLayout {
        x: padded_range(pos.iter().map(|p| p.0), 0.06),
        y: padded_range(pos.iter().map(|p| p.1), 0.06),
        positions: pos.clone(),
        edges: graph.edges.iter().map(|&(from, to, cost)| LayoutEdge { from, to, cost }).collect(),
        directed: graph.directed,
    })
}

fn err(path: &Path) -> impl Fn(&dyn std::fmt::Display) -> PlotError + '_ {
    move |e| PlotError::new(path, e)
}

/// The map figure of one traced search: one panel, titled by the algorithm, with the path drawn
/// thick and the expanded nodes shaded. Returns false, writing nothing, when the map has no node
/// positions to draw with.
pub fn draw_trace(
    graph: &Graph,
    algorithm: crate::search::Algorithm,
    traced: &Trace,
    path: &Path,
) -> Result<bool, PlotError> {
    draw_graph_paths(graph, &[(algorithm.short(), traced)], algorithm.title(), path)
}

/// Draws the map once per trace (small multiples, up to three a row), each panel with that
/// trace's path in its own colour and its expanded nodes shaded. Returns `false` (and writes
/// nothing) when the graph has no `[position]` table.
pub fn draw_graph_paths(
    graph: &Graph,
    traces: &[(&str, &Trace)],
    title: &str,
    path: &Path,
) -> Result<bool, PlotError> {
    let Some(layout) = map_layout(graph) else { return Ok(false) };
    let pos = &layout.positions;
    ensure_parent(path)?;
    let e = err(path);
    let cols = traces.len().clamp(1, 3);
    let rows = traces.len().div_ceil(cols).max(1);
    let (pw, ph) = (if cols == 1 { 720 } else { 440 }, if cols == 1 { 640 } else { 420 });
    let root = SVGBackend::new(path, (pw * cols as u32, 40 + ph * rows as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let root = root.titled(title, ("sans-serif", 20)).map_err(|x| e(&x))?;
    let areas = root.split_evenly((rows, cols));
    let (x0, x1) = super::drawable_range(path, "x", layout.x)?;
    let (y0, y1) = super::drawable_range(path, "y", layout.y)?;
    for (i, ((label, trace), area)) in traces.iter().zip(areas.iter()).enumerate() {
        draw_map_panel(graph, pos, trace, label, i, area, (x0, x1), (y0, y1), cols == 1)
            .map_err(|x| e(&x))?;
    }
    root.present().map_err(|x| e(&x))?;
    Ok(true)
}

#[allow(clippy::too_many_arguments)]
fn draw_map_panel(
    graph: &Graph,
    pos: &[(f64, f64)],
    trace: &Trace,
    label: &str,
    index: usize,
    area: &Area<'_>,
    xr: (f64, f64),
    yr: (f64, f64),
    costs: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    let caption = match &trace.result.path {
        Some(p) => {
            format!("{label}: {} edges, cost {}", p.len() - 1, crate::fixed::fixed(trace.result.cost, 1))
        }
        None => format!("{label}: no path"),
    };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(44)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (assumed layout) [cost units]")
        .y_desc("y (assumed) [cost units]")
        .draw()?;
    let grey = RGBColor(170, 170, 170);
    for &(u, v, c) in &graph.edges {
        chart.draw_series(std::iter::once(PathElement::new([pos[u], pos[v]], grey.stroke_width(1))))?;
        if costs {
            let mid = ((pos[u].0 + pos[v].0) / 2.0, (pos[u].1 + pos[v].1) / 2.0);
            chart.draw_series(std::iter::once(Text::new(
                crate::fixed::fixed(c, 1).to_string(),
                mid,
                ("sans-serif", 11).into_font().color(&RGBColor(110, 110, 110)),
            )))?;
        }
    }
    let c = colour(index);
    let closed: Vec<usize> = trace.expansion_order();
    if let Some(p) = &trace.result.path {
        let pts: Vec<(f64, f64)> = p.iter().map(|&i| pos[i]).collect();
        chart
            .draw_series(std::iter::once(PathElement::new(pts, c.stroke_width(4))))?
            .label("path found")
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], c.stroke_width(4)));
    }
    chart
        .draw_series(closed.iter().take(1).map(|&i| Circle::new(pos[i], 6, c.mix(0.35).filled())))?
        .label("expanded")
        .legend(move |(x, y)| Circle::new((x + 10, y), 5, c.mix(0.35).filled()));
    chart.draw_series(closed.iter().map(|&i| Circle::new(pos[i], 6, c.mix(0.35).filled())))?;
    chart.draw_series(pos.iter().map(|&p| Circle::new(p, 6, BLACK.stroke_width(1))))?;
    chart.draw_series(pos.iter().enumerate().map(|(i, &p)| {
        Text::new(graph.names[i].clone(), (p.0 + 0.25, p.1 + 0.25), ("sans-serif", 12).into_font())
    }))?;
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180))
        .draw()?;
    Ok(())
}

/// The figure of a planner comparison: the maze with its start and goal, and every planner's
/// path but the report's greedy one (it coincides with ours and would hide it).
pub fn draw_maze_comparison(
    grid: &crate::search::Grid,
    comparison: &crate::search::MazeComparison,
    path: &Path,
) -> Result<(), PlotError> {
    use crate::search::Planner;
    let mut grid = grid.clone();
    (grid.start, grid.goal) = (Some(comparison.start), Some(comparison.goal));
    let runs: Vec<(&str, Option<&[usize]>)> = comparison
        .runs
        .iter()
        .filter(|r| r.planner != Planner::ReportGreedy)
        .map(|r| (r.planner.label(), r.path.as_deref()))
        .collect();
    let title = if grid.nz == 1 {
        "2D maze: greedy, A* and the report's A* variant"
    } else {
        "3D maze, corner to corner, layer by layer"
    };
    draw_maze(&grid, &runs, title, path)
}

/// Draws a maze (one panel per layer z) with each planner's path; a triangle marks a move up
/// (▲) or down (▼) between layers.
pub fn draw_maze(
    grid: &crate::search::Grid,
    runs: &[(&str, Option<&[usize]>)],
    title: &str,
    path: &Path,
) -> Result<(), PlotError> {
    ensure_parent(path)?;
    let e = err(path);
    let nz = grid.nz;
    let cols = nz.min(3);
    let rows = nz.div_ceil(cols);
    let cell_px = (560 / grid.nx.max(grid.ny)).clamp(8, 56) as u32;
    let (pw, ph) = (cell_px * grid.nx as u32 + 90, cell_px * grid.ny as u32 + 110);
    let root = SVGBackend::new(path, (pw * cols as u32, 40 + ph * rows as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let root = root.titled(title, ("sans-serif", 20)).map_err(|x| e(&x))?;
    let areas = root.split_evenly((rows, cols));
    for (z, area) in areas.iter().enumerate().take(nz) {
        draw_maze_layer(grid, runs, z, area).map_err(|x| e(&x))?;
    }
    root.present().map_err(|x| e(&x))?;
    Ok(())
}

fn draw_maze_layer(
    grid: &crate::search::Grid,
    runs: &[(&str, Option<&[usize]>)],
    z: usize,
    area: &Area<'_>,
) -> Result<(), Box<dyn std::error::Error>> {
    let caption = if grid.nz == 1 { String::new() } else { format!("layer z = {z}") };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 15))
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(36)
        .build_cartesian_2d(-0.5..grid.nx as f64 - 0.5, -0.5..grid.ny as f64 - 0.5)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(grid.nx.min(12))
        .y_labels(grid.ny.min(12))
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .x_desc("x [cells]")
        .y_desc("y [cells]")
        .draw()?;
    let wall = RGBColor(90, 90, 90);
    chart.draw_series(
        (0..grid.ny)
            .flat_map(|y| (0..grid.nx).map(move |x| (x, y)))
            .filter(|&(x, y)| grid.is_wall([x, y, z]))
            .map(|(x, y)| {
                Rectangle::new(
                    [(x as f64 - 0.5, y as f64 - 0.5), (x as f64 + 0.5, y as f64 + 0.5)],
                    wall.filled(),
                )
            }),
    )?;
    let k = runs.len() as f64;
    for (i, (label, cells)) in runs.iter().enumerate() {
        let Some(cells) = cells else { continue };
        let c = colour(i);
        let off = (i as f64 - (k - 1.0) / 2.0) * 0.12;
        let pts: Vec<[usize; 3]> = cells.iter().map(|&j| grid.cell(j)).collect();
        // Segments of the path that lie in this layer.
        let mut segment: Vec<(f64, f64)> = Vec::new();
        let mut first = true;
        let mut flush = |seg: &mut Vec<(f64, f64)>,
                         chart: &mut ChartContext<
            '_,
            SVGBackend<'_>,
            Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
        >|
         -> Result<(), Box<dyn std::error::Error>> {
            if !seg.is_empty() {
                let s =
                    chart.draw_series(std::iter::once(PathElement::new(seg.clone(), c.stroke_width(3))))?;
                if first {
                    s.label(*label)
                        .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], c.stroke_width(3)));
                    first = false;
                }
                seg.clear();
            }
            Ok(())
        };
        for (n, p) in pts.iter().enumerate() {
            if p[2] == z {
                segment.push((p[0] as f64 + off, p[1] as f64 + off));
            } else {
                flush(&mut segment, &mut chart)?;
            }
            if let Some(q) = pts.get(n + 1) {
                if p[2] == z && q[2] != z {
                    let up = q[2] > z;
                    let (x, y) = (p[0] as f64 + off, p[1] as f64 + off);
                    chart.draw_series(std::iter::once(TriangleMarker::new(
                        (x, y),
                        if up { 7 } else { 5 },
                        c.filled(),
                    )))?;
                }
            }
        }
        flush(&mut segment, &mut chart)?;
    }
    let (s, g) = (grid.start, grid.goal);
    for (mark, cell, colr) in [("S", s, RGBColor(0, 120, 0)), ("G", g, RGBColor(200, 0, 0))] {
        if let Some(c) = cell.filter(|c| c[2] == z) {
            chart.draw_series(std::iter::once(Circle::new((c[0] as f64, c[1] as f64), 7, colr.filled())))?;
            chart.draw_series(std::iter::once(Text::new(
                mark,
                (c[0] as f64 + 0.15, c[1] as f64 + 0.3),
                ("sans-serif", 14).into_font(),
            )))?;
        }
    }
    // The legend goes on the first floor of a 3D maze (all wall there), else on the only layer.
    if z == usize::from(grid.nz > 2) {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(180, 180, 180))
            .draw()?;
    }
    Ok(())
}

