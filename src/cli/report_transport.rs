//! `dyad report transport`: S2's demonstrations and three reproduction tests
//! (`dyad_explore::studies::transport`) as the README's tables, each S2 claim decided by a
//! stated rule, and `--plot` draws S2 Fig. 5's panels (the robot's press and the partner's
//! over time, the end effector's and the attractor's path) as one SVG.

use super::Outcome;
use super::figure::{Line, PALETTE};
use crate::cli::out::{errln, out, outln};
use dyad_explore::studies::transport::{self, Series, Study};
use plotters::prelude::*;
use std::path::PathBuf;

/// Options of `dyad report transport`.
#[derive(clap::Args, Debug)]
pub struct TransportArgs {
    /// Folder holding `s2-demo-1` … `s2-demo-5`, `s2-reproduce`, `s2-push-high-low` and
    /// `s2-release` (.yaml).
    #[arg(long, default_value = "scenarios/transport")]
    pub dir: PathBuf,
    /// Also draw the three tests' press and path as an SVG figure at this path.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Print the measures as JSON instead of the tables.
    #[arg(long)]
    pub json: bool,
}

fn cm(m: f64) -> String {
    format!("{:.1}", 100.0 * m)
}

/// The report as Markdown (the README shows this output).
pub fn table(s: &Study) -> String {
    let mut o = String::from(
        "**Demonstrations** (the simulated teacher, `s2-demo-*.yaml`): the press while the load moves\n\n| demo | carry (m) | press mean (N) | least | most |\n|---|---:|---:|---:|---:|\n",
    );
    for d in &s.demos {
        o.push_str(&format!(
            "| {} | {:.2} | {:.2} | {:.2} | {:.2} |\n",
            d.name, d.carry, d.press[0], d.press[1], d.press[2]
        ));
    }
    let [m, sd, cv] = s.nominal_press;
    o.push_str(&format!(
        "\n**Test 1, nominal reproduction** (`s2-reproduce.yaml`, new start and target frames): the press while the load moves {m:.2} ± {sd:.2} N, coefficient of variation {:.1} % (the demonstrations: {:.1}–{:.1} %); the load ends {} cm from the target.\n",
        100.0 * cv,
        100.0 * s.demo_cv[0],
        100.0 * s.demo_cv[1],
        cm(s.nominal_miss)
    ));
    o.push_str(
        "\n**Test 2, pushed high, low, then as demonstrated** (`s2-push-high-low.yaml`): means over each phase's last second\n\n| phase | partner's press (N) | robot's press (N) | end effector behind the attractor (cm) | robot's press / K^P (cm) |\n|---|---:|---:|---:|---:|\n",
    );
    for (i, name) in ["high", "low", "as demonstrated"].iter().enumerate() {
        o.push_str(&format!(
            "| {name} | {:.0} | {:.2} | {} | {} |\n",
            s.phases[i],
            s.phase_press[i],
            cm(s.phase_yield[i]),
            cm(s.phase_press[i] / dyad_engine::learning::tpgmm::demo::STIFFNESS)
        ));
    }
    o.push_str(&format!(
        "\nAcross the squeeze axis, along the carry, the end effector stays within {} cm of the attractor throughout.\n",
        cm(s.carry_deviation)
    ));
    o.push_str(&format!(
        "\n**Test 3, released** (`s2-release.yaml`): the partner lets go at {:.1} s; the end effector moves in by {} cm relative to the attractor (the press had held it {} cm behind), from 1 s later stays within {} cm of the attractor along the squeeze axis (GMR's spread there: up to {} cm), and from 0.5 s after the release presses at most {:.2} N.\n",
        s.release_at,
        cm(s.release_shift),
        cm(s.held_back),
        cm(s.release_deviation),
        cm(s.release_spread),
        s.release_press
    ));
    o.push_str(
        "\n**S2's claims**, each decided by the rule beside it\n\n| S2 says | rule | simulation |\n|---|---|---|\n",
    );
    let claims = [
        (
            "the sensed force remains nearly constant (test 1)",
            "coefficient of variation of the press below 10 %",
            cv < 0.10,
        ),
        (
            "under high force the robot is compliant, with deviations bounded by the gains (test 2)",
            "it yields more than as demonstrated, by no more than the press / K^P + 1 cm",
            s.phase_yield[0] > s.phase_yield[2] && s.phase_yield[0] <= s.phase_press[0] / 500.0 + 0.01,
        ),
        (
            "under low force the robot moves to apply more force (test 2)",
            "the robot presses harder than the partner in the low phase",
            s.phase_press[1] > s.phases[1],
        ),
        (
            "released, it moves forward only within a bound, not indefinitely (test 3)",
            "from 1 s after the release within 1 cm of the attractor along the squeeze axis, pressing less than 2 N",
            s.release_deviation < 0.01 && s.release_press < 2.0,
        ),
    ];
    for (said, rule, holds) in claims {
        o.push_str(&format!(
            "| {said} | {rule} | {} |\n",
            if holds { "holds" } else { "does not hold" }
        ));
    }
    o
}

/// S2 Fig. 5 as three columns (the tests) of two panels: press over time, path in the plane.
fn plot(s: &Study, path: &std::path::Path) -> anyhow::Result<()> {
    super::figure::write_svg(path, (1200, 760), |root| {
        let cols = root.split_evenly((2, 3));
        let titles = [
            "test 1: nominal",
            "test 2: pushed high, low, as shown",
            "test 3: released",
        ];
        for (i, series) in s.series.iter().enumerate() {
            let line = |label: &str, v: &[f64], color| Line {
                label: label.to_string(),
                points: series.t.iter().copied().zip(v.iter().copied()).collect(),
                color,
                dashed: false,
            };
            let lines = [
                line("robot's press on the load", &series.press, PALETTE[0]),
                line("partner's force", &series.partner, PALETTE[1]),
            ];
            super::figure::panel(
                &cols[i],
                titles[i],
                ("t (s)", "press (N)"),
                &lines,
                &[(0.0, "0 N".into())],
                &[],
            )?;
            path_panel(&cols[3 + i], series)?;
        }
        Ok(())
    })
    .map(drop)
}

fn path_panel(area: &super::figure::Area, s: &Series) -> anyhow::Result<()> {
    let pts = s.ee.iter().chain(&s.attractor);
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for p in pts {
        x0 = x0.min(p[0]);
        x1 = x1.max(p[0]);
        y0 = y0.min(p[1]);
        y1 = y1.max(p[1]);
    }
    let pad = 0.02;
    let mut c = ChartBuilder::on(area)
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d((x0 - pad)..(x1 + pad), (y0 - pad)..(y1 + pad))?;
    c.configure_mesh().x_desc("x (m)").y_desc("y (m)").draw()?;
    c.draw_series(LineSeries::new(s.ee.iter().map(|p| (p[0], p[1])), &BLUE))?
        .label("end effector")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], BLUE));
    c.draw_series(LineSeries::new(
        s.attractor.iter().map(|p| (p[0], p[1])),
        BLACK.mix(0.6),
    ))?
    .label("attractor ŷ")
    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], BLACK.mix(0.6)));
    c.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// Runs `dyad report transport`.
pub fn run(a: TransportArgs) -> anyhow::Result<Outcome> {
    if !super::figure::can_write(a.plot.as_deref()) {
        return Ok(Outcome::Invalid);
    }
    let study = match transport::run(&a.dir, &super::context().resources) {
        Ok(s) => s,
        Err(e) => {
            errln!("error: {e}");
            return Ok(Outcome::Invalid);
        }
    };
    if let Some(p) = &a.plot {
        plot(&study, p)?;
    }
    if a.json {
        let mut v = serde_json::to_value(&study)?;
        if let Some(o) = v.as_object_mut() {
            o.remove("series");
        }
        outln!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        out!("{}", table(&study));
        if let Some(p) = &a.plot {
            outln!("\nfigure {}", p.display());
        }
    }
    Ok(Outcome::Holds)
}
