//! How the command line draws its figures (plotters' SVG backend): a panel of lines over time
//! with optional level lines (a property's bound, zero robustness) and event markers (a
//! violation's time). `dyad plot` and `dyad report transport --plot` use it.

use plotters::prelude::*;

/// The drawing area of one panel.
pub type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// A named line: its points and colour.
pub struct Line {
    /// Legend text.
    pub label: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: RGBColor,
}

/// The palette lines take in order.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// A panel: `lines` over x, dashed horizontal `levels` (value, label), vertical `marks` (x,
/// label). The y range covers the lines and the levels.
pub fn panel(
    area: &Area,
    title: &str,
    (x_desc, y_desc): (&str, &str),
    lines: &[Line],
    levels: &[(f64, String)],
    marks: &[(f64, String)],
) -> anyhow::Result<()> {
    let xs = lines.iter().flat_map(|l| l.points.iter().map(|p| p.0));
    let (x0, x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    let ys = lines
        .iter()
        .flat_map(|l| l.points.iter().map(|p| p.1))
        .chain(levels.iter().map(|l| l.0))
        .filter(|y| y.is_finite());
    let (y0, y1) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| (a.min(y), b.max(y)));
    let (x0, x1) = if x0.is_finite() && x1 > x0 {
        (x0, x1)
    } else {
        (0.0, 1.0)
    };
    let (y0, y1) = if y0.is_finite() && y1 > y0 {
        let pad = 0.08 * (y1 - y0);
        (y0 - pad, y1 + pad)
    } else if y0.is_finite() {
        (y0 - 1.0, y0 + 1.0)
    } else {
        (0.0, 1.0)
    };
    let mut c = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(50)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    c.configure_mesh().x_desc(x_desc).y_desc(y_desc).draw()?;
    for l in lines {
        let color = l.color;
        c.draw_series(LineSeries::new(l.points.iter().copied(), color))?
            .label(l.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color));
    }
    for (y, label) in levels {
        let style = BLACK.mix(0.7);
        c.draw_series(DashedLineSeries::new(vec![(x0, *y), (x1, *y)], 6, 4, style.into()))?
            .label(label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], style));
    }
    for (x, label) in marks {
        let style = RED.mix(0.8);
        c.draw_series(LineSeries::new(vec![(*x, y0), (*x, y1)], style))?
            .label(label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y - 6), (x, y + 6)], style));
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// Writes an SVG of `size` whose root area `draw` fills, through the bounded writer.
pub fn write_svg(
    path: &std::path::Path,
    size: (u32, u32),
    draw: impl FnOnce(&Area) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
    }
    dyad_dsl::files::write_atomic(path, svg.as_bytes(), "a figure")?;
    Ok(())
}
