//! Figures of the Path-planning chapter: the course map with the path each search found, grid
//! mazes with their paths, and the scaling of search cost with grid size.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{colour, ensure_parent, padded_range, PlotError};
use crate::search::{Graph, Trace};

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

fn err(path: &Path) -> impl Fn(&dyn std::fmt::Display) -> PlotError + '_ {
    move |e| PlotError::new(path, e)
}

/// Draws the map once per trace (small multiples), each panel with that trace's path in colour.
/// Returns `false` (and writes nothing) when the graph has no `[position]` table.
pub fn draw_graph_paths(graph: &Graph, traces: &[(&str, &Trace)], title: &str, path: &Path) -> Result<bool, PlotError> {
    let Some(pos) = &graph.positions else { return Ok(false) };
    ensure_parent(path)?;
    let e = err(path);
    let cols = traces.len().clamp(1, 3);
    let rows = traces.len().div_ceil(cols).max(1);
    let (pw, ph) = (if cols == 1 { 720 } else { 440 }, if cols == 1 { 640 } else { 420 });
    let root = SVGBackend::new(path, (pw * cols as u32, 40 + ph * rows as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let root = root.titled(title, ("sans-serif", 20)).map_err(|x| e(&x))?;
    let areas = root.split_evenly((rows, cols));
    let (x0, x1) = padded_range(pos.iter().map(|p| p.0), 0.06);
    let (y0, y1) = padded_range(pos.iter().map(|p| p.1), 0.06);
    for (i, ((label, trace), area)) in traces.iter().zip(areas.iter()).enumerate() {
        draw_map_panel(graph, pos, trace, label, i, area, (x0, x1), (y0, y1), cols == 1).map_err(|x| e(&x))?;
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
        Some(p) => format!("{label}: {} edges, cost {}", p.len() - 1, crate::fixed::fixed(trace.result.cost, 1)),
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
