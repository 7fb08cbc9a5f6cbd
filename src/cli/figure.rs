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
    /// Drawn dashed (a second run beside the first).
    pub dashed: bool,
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
        let drawn = if l.dashed {
            c.draw_series(DashedLineSeries::new(l.points.iter().copied(), 5, 3, color.into()))?
        } else {
            c.draw_series(LineSeries::new(l.points.iter().copied(), color))?
        };
        drawn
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

/// Whether a figure may be written at `path` (none asked for: yes), checked before the work
/// that draws it; the reason is printed when not.
pub fn can_write(path: Option<&std::path::Path>) -> bool {
    match path.map(|p| dyad_dsl::files::writable(p, "a figure")) {
        Some(Err(e)) => {
            crate::cli::out::errln!("error: {e}");
            false
        }
        _ => true,
    }
}

/// Writes an SVG of `size` whose root area `draw` fills, through the bounded writer, and
/// returns its text.
pub fn write_svg(
    path: &std::path::Path,
    size: (u32, u32),
    draw: impl FnOnce(&Area) -> anyhow::Result<()>,
) -> anyhow::Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
    }
    dyad_dsl::files::write_atomic(path, svg.as_bytes(), "a figure")?;
    Ok(svg)
}

/// One series of a grouped bar chart: its label, colour and (mean, error) per group (NaN:
/// no bar).
pub struct Bars {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// (mean, error half-width) per group.
    pub values: Vec<(f64, f64)>,
}

/// A grouped bar chart with error bars (mean ± error), groups along x.
pub fn bars(area: &Area, title: &str, y_desc: &str, groups: &[String], series: &[Bars]) -> anyhow::Result<()> {
    let top = series
        .iter()
        .flat_map(|s| s.values.iter().map(|(m, e)| m + e))
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let bottom = series
        .iter()
        .flat_map(|s| s.values.iter().map(|(m, e)| m - e))
        .filter(|v| v.is_finite())
        .fold(0.0, f64::min);
    let span = (top - bottom).max(1e-9);
    let n = groups.len().max(1);
    let mut c = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(50)
        .build_cartesian_2d(-0.5..(n as f64 - 0.5), (bottom - 0.05 * span)..(top + 0.12 * span))?;
    let labels: Vec<String> = groups.to_vec();
    c.configure_mesh()
        .disable_x_mesh()
        .x_labels(n)
        .x_label_formatter(&|x| {
            let i = x.round();
            if (x - i).abs() < 1e-6 && i >= 0.0 {
                labels.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_desc(y_desc)
        .draw()?;
    let k = series.len().max(1) as f64;
    let width = 0.8 / k;
    for (si, s) in series.iter().enumerate() {
        let color = s.color;
        let offset = -0.4 + width * (si as f64 + 0.5);
        let rects = s
            .values
            .iter()
            .enumerate()
            .filter(|(_, (m, _))| m.is_finite())
            .map(move |(g, (m, _))| {
                let x = g as f64 + offset;
                Rectangle::new([(x - 0.45 * width, 0.0), (x + 0.45 * width, *m)], color.filled())
            });
        c.draw_series(rects)?
            .label(s.label.as_str())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], color.filled()));
        let errs = s
            .values
            .iter()
            .enumerate()
            .filter(|(_, (m, e))| m.is_finite() && e.is_finite())
            .map(move |(g, (m, e))| ErrorBar::new_vertical(g as f64 + offset, m - e, *m, m + e, BLACK.filled(), 6));
        c.draw_series(errs)?;
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}
