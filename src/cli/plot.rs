//! `dyad plot TRACE.mcap [--property NAME…] [--signal S…] [--out FILE.svg]`: a recorded run's
//! properties as pictures. Per property, two panels: what it compares over time with its
//! bound (a formula whose body is `expression op constant`, e.g. `always norm(robot.wrench.force)
//! <= 40 N`, plots the expression and the constant; otherwise the signals it reads), and the
//! robustness of its body with zero and the recorded violation time marked. `--signal` adds a
//! panel of chosen signals (a vector's name plots its three components).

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
}

/// A body's robustness over time and when the trace says it was violated.
type Robustness = (Vec<(f64, f64)>, Option<f64>);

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
    match draw(&a.trace, &a.property, &a.signal, &out) {
        Ok(()) => {
            outln!("figure {}", out.display());
            Ok(Outcome::Holds)
        }
        Err(e) => {
            errln!("error: {e}");
            Ok(Outcome::Invalid)
        }
    }
}

/// Draws the figure of `trace` into `out`: the named properties (none: the violated ones, or
/// every property when none is) and the named signals. The error says what is wrong.
pub(crate) fn draw(trace_path: &Path, properties: &[String], signals: &[String], out: &Path) -> Result<(), String> {
    dyad_dsl::files::writable(out, "a figure").map_err(|e| e.to_string())?;
    let bytes = super::inspect::read(trace_path).map_err(|e| e.to_string())?;
    let rec = dyad_engine::record::read::inspect(&bytes);
    let (names, columns, period) =
        dyad_engine::record::read::signal_columns(&bytes).map_err(|e| format!("{}: {e}", trace_path.display()))?;
    let Some(Ok(loaded)) = dyad_explore::pipeline::attached_instance(&rec) else {
        return Err(format!(
            "{} has no loadable instance.yaml attachment",
            trace_path.display()
        ));
    };
    let sc = loaded.scenario;
    let trace = dyad_trace::Trace::from_columns(dyad_trace::Layout::from_names(names), period, columns);
    let t: Vec<f64> = (0..trace.len()).map(|k| k as f64 * period).collect();
    // What the trace says of each property: holds, and when.
    let mut verdicts = std::collections::BTreeMap::new();
    for m in rec.messages.iter().filter(|m| m.topic == "/verdicts") {
        if let Ok(v) = serde_json::from_slice::<serde_json::Value>(&m.data)
            && let (Some(n), Some(h), Some(at)) = (v["property"].as_str(), v["holds"].as_bool(), v["at_s"].as_f64())
        {
            verdicts.insert(n.to_string(), (h, at));
        }
    }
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
        let violated: Vec<(&str, &Formula)> = all
            .iter()
            .filter(|(n, _)| verdicts.get(*n).is_some_and(|(h, _)| !h))
            .copied()
            .collect();
        if violated.is_empty() {
            sc.properties.iter().map(|p| (p.name.as_str(), &p.formula)).collect()
        } else {
            violated
        }
    };
    // Each row: (title, left panel's lines and levels, right panel's robustness and mark).
    struct Row {
        title: String,
        lines: Vec<Line>,
        levels: Vec<(f64, String)>,
        /// The body's robustness and the recorded violation time.
        rho: Option<Robustness>,
    }
    let mut rows: Vec<Row> = Vec::new();
    for (name, f) in chosen.iter().take(MAX_ROWS) {
        let (lines, levels) = match bound(f) {
            Some((e, c)) => {
                let v = eval_expr(e, &trace).unwrap_or_default();
                (
                    vec![Line {
                        label: "compared value".into(),
                        points: thin(&t, &v),
                        color: PALETTE[0],
                    }],
                    vec![(c, format!("bound {c}"))],
                )
            }
            None => {
                let lines = f
                    .columns()
                    .into_iter()
                    .filter_map(|c| trace.column(&c).map(|v| (c, v.to_vec())))
                    .take(MAX_LINES)
                    .enumerate()
                    .map(|(i, (c, v))| Line {
                        label: c,
                        points: thin(&t, &v),
                        color: PALETTE[i % PALETTE.len()],
                    })
                    .collect();
                (lines, Vec::new())
            }
        };
        let rho = robustness_and_body(f, &trace).ok().map(|(_, b)| {
            let at = verdicts.get(*name).filter(|(h, _)| !h).map(|(_, at)| *at);
            (thin(&t, &b), at)
        });
        rows.push(Row {
            title: format!(
                "{name}: {}",
                if verdicts.get(*name).is_some_and(|(h, _)| !h) {
                    "violated"
                } else {
                    "holds"
                }
            ),
            lines,
            levels,
            rho,
        });
    }
    if !signals.is_empty() {
        let mut lines = Vec::new();
        for s in signals {
            let cols: Vec<String> = if trace.column(s).is_some() {
                vec![s.clone()]
            } else {
                ["x", "y", "z"]
                    .iter()
                    .map(|c| format!("{s}.{c}"))
                    .filter(|c| trace.column(c).is_some())
                    .collect()
            };
            if cols.is_empty() {
                return Err(format!("{} has no signal `{s}`", trace_path.display()));
            }
            for c in cols {
                let v = trace.column(&c).unwrap_or(&[]).to_vec();
                let i = lines.len();
                lines.push(Line {
                    label: c,
                    points: thin(&t, &v),
                    color: PALETTE[i % PALETTE.len()],
                });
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
            if let Some((rho, at)) = &r.rho {
                let marks: Vec<(f64, String)> = at.iter().map(|x| (*x, format!("violated at {x} s"))).collect();
                let line = [Line {
                    label: "robustness of the body".into(),
                    points: rho.clone(),
                    color: PALETTE[3],
                }];
                panel(
                    &areas[2 * i + 1],
                    "robustness",
                    ("t (s)", "ρ"),
                    &line,
                    &[(0.0, "0".into())],
                    &marks,
                )?;
            } else {
                areas[2 * i + 1].fill(&WHITE)?;
            }
        }
        Ok(())
    })
    .map_err(|e| format!("{}: {e}", out.display()))
}
