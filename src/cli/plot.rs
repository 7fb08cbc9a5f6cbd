//! `dyad plot TRACE.mcap [--property NAME…] [--signal S…] [--out FILE.svg]`: a recorded run's
//! properties as pictures. Per property, two panels: what it compares over time with its
//! bound (a formula whose body is `expression op constant`, e.g. `always norm(robot.wrench.force)
//! <= 40 N`, plots the expression and the constant; otherwise the signals it reads), and the
//! robustness of its body with zero and the recorded violation time marked. `--signal` adds a
//! panel of chosen signals (a vector's name plots its three components). `--compare TRACE`
//! draws a second run of the same scenario dashed beside the first: `dyad check --out` draws a
//! counterexample's shrunk run against the run that first found it.

use super::Outcome;
use super::figure::{Line, PALETTE, panel, write_svg};
use crate::cli::out::{errln, outln};
use dyad_dsl::formula::ast::{Expr, Formula};
use dyad_properties::stl::robustness::{eval_expr, robustness_and_body};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Options of `dyad plot`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The trace.
    pub trace: PathBuf,
    /// A property or assumption to draw (repeatable; default: the violated ones, or every
    /// property when none is).
    #[arg(long)]
    pub property: Vec<String>,
    /// A signal to draw in a panel of its own (repeatable).
    #[arg(long)]
    pub signal: Vec<String>,
    /// The figure to write (default: the trace's name with `.svg`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// A second run of the same scenario drawn dashed beside the first (e.g. a
    /// counterexample's `found.mcap`, the instance before shrinking, against its `trace.mcap`).
    #[arg(long)]
    pub compare: Option<PathBuf>,
}

/// Most panels' rows a figure holds.
const MAX_ROWS: usize = 8;
/// Most lines one panel draws.
const MAX_LINES: usize = 6;
/// Points per line (the run is thinned to this many).
const MAX_POINTS: usize = 2000;

/// The body under the formula's leading `always` and `eventually` operators.
fn body(f: &Formula) -> &Formula {
    match f {
        Formula::Always(_, b) | Formula::Eventually(_, b) => body(b),
        other => other,
    }
}

/// `expression op constant` (either way round) under the leading temporal operators: the
/// expression and the constant.
fn bound(f: &Formula) -> Option<(&Expr, f64)> {
    match body(f) {
        Formula::Cmp {
            lhs,
            rhs: Expr::Const(c),
            ..
        } => Some((lhs, *c)),
        Formula::Cmp {
            lhs: Expr::Const(c),
            rhs,
            ..
        } => Some((rhs, *c)),
        _ => None,
    }
}

/// At most about [`MAX_POINTS`] points: each bucket of samples keeps its least and its
/// greatest value, in time order, so a one-tick spike (an event, a violation) is not thinned
/// away.
fn thin(t: &[f64], v: &[f64]) -> Vec<(f64, f64)> {
    let n = t.len().min(v.len());
    let stride = (n / (MAX_POINTS / 2)).max(1);
    let mut out = Vec::with_capacity(2 * n / stride + 2);
    let mut k = 0;
    while k < n {
        let end = (k + stride).min(n);
        let finite = (k..end).filter(|&i| v[i].is_finite());
        let (lo, hi) = finite.fold((None, None), |(lo, hi): (Option<usize>, Option<usize>), i| {
            (
                Some(lo.map_or(i, |j| if v[i] < v[j] { i } else { j })),
                Some(hi.map_or(i, |j| if v[i] > v[j] { i } else { j })),
            )
        });
        if let (Some(a), Some(b)) = (lo, hi) {
            let (first, second) = if a <= b { (a, b) } else { (b, a) };
            out.push((t[first], v[first]));
            if second != first {
                out.push((t[second], v[second]));
            }
        }
        k = end;
    }
    out
}

/// Runs `dyad plot`.
pub fn run(a: Args) -> anyhow::Result<Outcome> {
    let out = a.out.clone().unwrap_or_else(|| a.trace.with_extension("svg"));
    let stem = |p: &Path| {
        p.file_stem()
            .map_or_else(String::new, |s| s.to_string_lossy().into_owned())
    };
    let compare = a.compare.as_deref().map(|c| {
        let (first, second) = (stem(&a.trace), stem(c));
        // Two files of one name (from two folders) are told apart by order.
        if first == second {
            (c, ["first".to_string(), "second".to_string()])
        } else {
            (c, [first, second])
        }
    });
    let compare = compare.as_ref().map(|(c, [x, y])| (*c, [x.as_str(), y.as_str()]));
    match draw(&a.trace, compare, &a.property, &a.signal, &out) {
        Ok(_) => {
            outln!("figure {}", out.display());
            Ok(Outcome::Holds)
        }
        Err(e) => {
            errln!("error: {e}");
            Ok(Outcome::Invalid)
        }
    }
}

/// A recorded run as the figure needs it: its scenario, columns, clock and what its
/// `/verdicts` say (property → holds, time).
struct Run {
    scenario: dyad_dsl::model::Scenario,
    trace: dyad_trace::Trace,
    t: Vec<f64>,
    verdicts: std::collections::BTreeMap<String, (bool, f64)>,
}

impl Run {
    fn read(path: &Path) -> Result<Run, String> {
        let bytes = super::inspect::read(path).map_err(|e| e.to_string())?;
        let rec = dyad_engine::record::read::inspect(&bytes);
        let (names, columns, period) =
            dyad_engine::record::read::signal_columns(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
        let Some(Ok(loaded)) = dyad_explore::pipeline::attached_instance(&rec) else {
            return Err(format!("{} has no loadable instance.yaml attachment", path.display()));
        };
        let trace = dyad_trace::Trace::from_columns(dyad_trace::Layout::from_names(names), period, columns);
        let t: Vec<f64> = (0..trace.len()).map(|k| k as f64 * period).collect();
        let mut verdicts = std::collections::BTreeMap::new();
        for m in rec.messages.iter().filter(|m| m.topic == "/verdicts") {
            if let Ok(v) = m.json()
                && let (Some(n), Some(h), Some(at)) = (v["property"].as_str(), v["holds"].as_bool(), v["at_s"].as_f64())
            {
                verdicts.insert(n.to_string(), (h, at));
            }
        }
        Ok(Run {
            scenario: loaded.scenario,
            trace,
            t,
            verdicts,
        })
    }

    fn violated(&self, name: &str) -> bool {
        self.verdicts.get(name).is_some_and(|(h, _)| !h)
    }

    /// When the run violated `name`, if it did.
    fn violated_at(&self, name: &str) -> Option<f64> {
        self.verdicts.get(name).filter(|(h, _)| !h).map(|(_, at)| *at)
    }
}

/// A robustness panel: its lines and its violation marks (time, label).
type RobustnessPanel = (Vec<Line>, Vec<(f64, String)>);

/// Each row of the figure: a title, the left panel's lines and levels, the right panel's
/// robustness lines and violation marks (none: no right panel).
struct Row {
    title: String,
    lines: Vec<Line>,
    levels: Vec<(f64, String)>,
    rho: Option<RobustnessPanel>,
}

/// The left panel's lines of a property on one run: its compared value (a bound formula) or
/// the signals it reads; `tag` prefixes the labels, `dashed` marks the second run.
fn property_lines(f: &Formula, run: &Run, tag: &str, dashed: bool) -> Vec<Line> {
    // The second run's lines take the palette from its fifth colour on.
    let first = if dashed { 4 } else { 0 };
    match bound(f) {
        Some((e, _)) => match eval_expr(e, &run.trace) {
            Ok(v) if !v.is_empty() => vec![Line {
                label: format!("{tag}compared value"),
                points: thin(&run.t, &v),
                color: PALETTE[first],
                dashed,
            }],
            _ => Vec::new(),
        },
        None => f
            .columns()
            .into_iter()
            .filter_map(|c| run.trace.column(&c).map(|v| (c, v.to_vec())))
            .take(MAX_LINES / 2)
            .enumerate()
            .map(|(i, (c, v))| Line {
                label: format!("{tag}{c}"),
                points: thin(&run.t, &v),
                color: PALETTE[(first + i) % PALETTE.len()],
                dashed,
            })
            .collect(),
    }
}

/// Draws the figure of `trace` into `out`, with `compare` (another run of the same scenario,
/// e.g. a counterexample as first found before shrinking, and the two runs' labels) drawn
/// dashed beside it: the named
/// properties (none: the violated ones, or every property when none is) and the named
/// signals. Returns the SVG text; the error says what is wrong.
pub(crate) fn draw(
    trace_path: &Path,
    compare: Option<(&Path, [&str; 2])>,
    properties: &[String],
    signals: &[String],
    out: &Path,
) -> Result<String, String> {
    dyad_dsl::files::writable(out, "a figure").map_err(|e| e.to_string())?;
    let run = Run::read(trace_path)?;
    let other = compare.map(|(c, _)| Run::read(c)).transpose()?;
    if let (Some(o), Some((c, _))) = (&other, compare)
        && o.scenario.id != run.scenario.id
    {
        return Err(format!(
            "{} is a run of `{}`, {} of `{}`: compare runs of one scenario",
            c.display(),
            o.scenario.id,
            trace_path.display(),
            run.scenario.id
        ));
    }
    let (tag, other_tag) = match compare {
        Some((_, [a, b])) => (format!("{a}: "), format!("{b}: ")),
        None => (String::new(), String::new()),
    };
    let (tag, other_tag) = (tag.as_str(), other_tag.as_str());
    let sc = &run.scenario;
    let all: Vec<(&str, &Formula)> = sc
        .assume
        .iter()
        .chain(&sc.properties)
        .map(|p| (p.name.as_str(), &p.formula))
        .collect();
    let chosen: Vec<(&str, &Formula)> = if !properties.is_empty() {
        let mut v = Vec::new();
        for name in properties {
            match all.iter().find(|(n, _)| n == name) {
                Some(p) => v.push(*p),
                None => {
                    let known: Vec<&str> = all.iter().map(|(n, _)| *n).collect();
                    return Err(format!(
                        "{} has no property `{name}` (it has {})",
                        trace_path.display(),
                        known.join(", ")
                    ));
                }
            }
        }
        v
    } else {
        let violated: Vec<(&str, &Formula)> = all.iter().filter(|(n, _)| run.violated(n)).copied().collect();
        if violated.is_empty() {
            sc.properties.iter().map(|p| (p.name.as_str(), &p.formula)).collect()
        } else {
            violated
        }
    };
    let mut rows: Vec<Row> = Vec::new();
    for (name, f) in chosen.iter().take(MAX_ROWS) {
        let mut lines = property_lines(f, &run, tag, false);
        let levels = bound(f).map(|(_, c)| (c, format!("bound {c}"))).into_iter().collect();
        let mut rho_lines = Vec::new();
        let mut marks = Vec::new();
        let runs = std::iter::once((&run, tag, false)).chain(other.iter().map(|o| (o, other_tag, true)));
        for (r, tg, dashed) in runs {
            if dashed {
                lines.extend(property_lines(f, r, tg, true));
            }
            if let Ok((_, b)) = robustness_and_body(f, &r.trace) {
                rho_lines.push(Line {
                    label: format!("{tg}robustness of the body"),
                    points: thin(&r.t, &b),
                    color: PALETTE[if dashed { 4 } else { 3 }],
                    dashed,
                });
            }
            if let Some(at) = r.violated_at(name) {
                marks.push((at, format!("{tg}violated at {at} s")));
            }
        }
        let word = |r: &Run| if r.violated(name) { "violated" } else { "holds" };
        let title = match &other {
            Some(o) => format!("{name}: {tag}{}, {other_tag}{}", word(&run), word(o)),
            None => format!("{name}: {}", word(&run)),
        };
        rows.push(Row {
            title,
            lines,
            levels,
            rho: (!rho_lines.is_empty()).then_some((rho_lines, marks)),
        });
    }
    if !signals.is_empty() {
        let mut lines = Vec::new();
        let runs = std::iter::once((&run, tag, false)).chain(other.iter().map(|o| (o, other_tag, true)));
        for (r, tg, dashed) in runs {
            for s in signals {
                let cols: Vec<String> = if r.trace.column(s).is_some() {
                    vec![s.clone()]
                } else {
                    ["x", "y", "z"]
                        .iter()
                        .map(|c| format!("{s}.{c}"))
                        .filter(|c| r.trace.column(c).is_some())
                        .collect()
                };
                if cols.is_empty() && !dashed {
                    return Err(format!("{} has no signal `{s}`", trace_path.display()));
                }
                for (i, c) in cols.into_iter().enumerate() {
                    let v = r.trace.column(&c).unwrap_or(&[]).to_vec();
                    lines.push(Line {
                        label: format!("{tg}{c}"),
                        points: thin(&r.t, &v),
                        color: PALETTE[(i + if dashed { 4 } else { 0 }) % PALETTE.len()],
                        dashed,
                    });
                }
            }
        }
        rows.push(Row {
            title: "signals".into(),
            lines: lines.into_iter().take(MAX_LINES).collect(),
            levels: Vec::new(),
            rho: None,
        });
    }
    if rows.is_empty() {
        return Err(format!(
            "{} has nothing to plot (no properties; name signals with --signal)",
            trace_path.display()
        ));
    }
    let n = rows.len();
    write_svg(out, (1200, 300 * n as u32), |root| {
        let areas = root.split_evenly((n, 2));
        for (i, r) in rows.iter().enumerate() {
            panel(
                &areas[2 * i],
                &r.title,
                ("t (s)", "value (SI)"),
                &r.lines,
                &r.levels,
                &[],
            )?;
            if let Some((rho, marks)) = &r.rho {
                panel(
                    &areas[2 * i + 1],
                    "robustness",
                    ("t (s)", "ρ"),
                    rho,
                    &[(0.0, "0".into())],
                    marks,
                )?;
            } else {
                areas[2 * i + 1].fill(&WHITE)?;
            }
        }
        Ok(())
    })
    .map_err(|e| format!("{}: {e}", out.display()))
}
