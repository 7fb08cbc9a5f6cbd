//! `dyad train tp-gmm`: fit S2's task-parameterised GMM on demonstrations (recorded runs or
//! CSV files, `dyad_explore::demos`), write the versioned model file and its report. The
//! shipped S2 model is this command's output on the five shipped demonstrations:
//! `for k in 1 2 3 4 5; do dyad run scenarios/transport/s2-demo-$k.yaml --record
//! demos/s2-demo-$k.mcap; done; dyad train tp-gmm --demos demos --out
//! scenarios/transport/s2.tpgmm`.

use super::Outcome;
use crate::cli::out::{errln, out, outln};
use dyad_engine::learning::tpgmm::file::ModelFile;
use std::path::PathBuf;

/// Options of `dyad train tp-gmm`.
#[derive(clap::Args, Debug)]
pub struct TpGmmArgs {
    /// Demonstrations: MCAP traces of `demonstrator` runs, or CSV files (docs/algorithms.md §3.5), or
    /// folders of them.
    #[arg(long, num_args = 1.., required = true)]
    pub demos: Vec<PathBuf>,
    /// K, the number of Gaussian components (S2: 5).
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u64).range(1..=100))]
    pub states: u64,
    /// The model file to write.
    #[arg(long, default_value = "s2.tpgmm")]
    pub out: PathBuf,
    /// The report to write (default: the model's name with `.report.json`).
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Print the report as JSON instead of tables.
    #[arg(long)]
    pub json: bool,
}

/// The report: how EM went and the model's components, frame by frame.
#[derive(serde::Serialize)]
struct Report<'a> {
    demos: &'a [dyad_engine::learning::tpgmm::file::DemoInfo],
    states: usize,
    kmeans_iterations: usize,
    em_iterations: usize,
    log_likelihood: &'a [f64],
    frames: &'a [String],
    components: Vec<Component>,
}

#[derive(serde::Serialize)]
struct Component {
    prior: f64,
    /// Per frame: mean (t, x, y, z).
    mean: Vec<Vec<f64>>,
    /// Per frame: covariance, row by row.
    covariance: Vec<Vec<Vec<f64>>>,
}

/// The report as text (the README shows this output).
fn table(m: &ModelFile, kmeans: usize) -> String {
    let mut s = String::new();
    s.push_str(&format!(
        "demonstrations {} ({} samples at 100 Hz), K = {}, k-means {} iterations, EM {} iterations\n",
        m.demos.len(),
        m.demos.iter().map(|d| d.samples).sum::<usize>(),
        m.priors.len(),
        kmeans,
        m.log_likelihood.len()
    ));
    s.push_str("average log-likelihood per iteration:");
    for (i, ll) in m.log_likelihood.iter().enumerate() {
        if i % 8 == 0 {
            s.push_str("\n ");
        }
        s.push_str(&format!(" {ll:.4}"));
    }
    s.push('\n');
    for (j, frame) in m.frames.iter().enumerate() {
        s.push_str(&format!(
            "\n{frame} frame: component means and standard deviations (t in s, x y z in mm)\n"
        ));
        s.push_str(
            "| i | π | t | σ_t | x | y | z | σ_x | σ_y | σ_z |\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
        );
        for i in 0..m.priors.len() {
            let (mu, sg) = (&m.mu[i][j], &m.sigma[i][j]);
            s.push_str(&format!(
                "| {} | {:.3} | {:.2} | {:.2} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} |\n",
                i + 1,
                m.priors[i],
                mu[0],
                sg[0][0].sqrt(),
                1e3 * mu[1],
                1e3 * mu[2],
                1e3 * mu[3],
                1e3 * sg[1][1].sqrt(),
                1e3 * sg[2][2].sqrt(),
                1e3 * sg[3][3].sqrt()
            ));
        }
    }
    s
}

/// Runs `dyad train tp-gmm`.
pub fn run(a: TpGmmArgs) -> anyhow::Result<Outcome> {
    let report_file = a.report.clone().unwrap_or_else(|| super::report_path(&a.out));
    for (path, what) in [(&a.out, "a TP-GMM model"), (&report_file, "a training report")] {
        if let Err(e) = dyad_dsl::files::writable(path, what) {
            errln!("error: {e}");
            return Ok(Outcome::Invalid);
        }
    }
    let paths = match dyad_explore::demos::demo_files(&a.demos) {
        Ok(p) => p,
        Err(e) => {
            errln!("error: {e}");
            return Ok(Outcome::Invalid);
        }
    };
    let trained = match dyad_explore::demos::train(&paths, a.states as usize, &super::build().version) {
        Ok(t) => t,
        Err(e) => {
            errln!("error: {e}");
            return Ok(Outcome::Invalid);
        }
    };
    let m = &trained.file;
    let report = Report {
        demos: &m.demos,
        states: m.priors.len(),
        kmeans_iterations: trained.fit.kmeans_iterations,
        em_iterations: m.log_likelihood.len(),
        log_likelihood: &m.log_likelihood,
        frames: &m.frames,
        components: (0..m.priors.len())
            .map(|i| Component {
                prior: m.priors[i],
                mean: m.mu[i].clone(),
                covariance: m.sigma[i].clone(),
            })
            .collect(),
    };
    dyad_dsl::files::write_atomic(&a.out, &m.to_bytes(), "a TP-GMM model")?;
    dyad_dsl::files::write_atomic(
        &report_file,
        serde_json::to_string_pretty(&report)?.as_bytes(),
        "a training report",
    )?;
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        out!("{}", table(m, trained.fit.kmeans_iterations));
        outln!("\nmodel  {}\nreport {}", a.out.display(), report_file.display());
    }
    Ok(Outcome::Holds)
}
