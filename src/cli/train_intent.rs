//! `dyad train intent-dqn`: train S4's intent detector for a teleoperation scenario's scene —
//! one DQN over the objects' reaches and one over the trays' carries, on the candidates'
//! ProMP paths at the scene's start (`dyad_engine::learning::dqn`, docs/algorithms.md §8.5) —
//! score each against the exact oracle on held-out positions, and write the checksummed
//! intent-networks file that `teleop.guidance.intent` names. The shipped file is
//! `dyad train intent-dqn scenarios/teleop/s4-guided.yaml --out scenarios/teleop/s4.intent`.

use super::Outcome;
use crate::cli::out::{errln, outln};
use dyad_engine::learning::dqn::{Config, agreement, train};
use dyad_engine::teleop::file::IntentFile;
use dyad_engine::teleop::scenario;
use dyad_engine::teleop::trial::start_candidates;
use std::path::PathBuf;

/// Options of `dyad train intent-dqn`.
#[derive(clap::Args, Debug)]
pub struct IntentArgs {
    /// The teleoperation scenario (its nominal scene and primitives).
    pub scenario: PathBuf,
    /// Environment steps per network (ε decays over the first half).
    #[arg(long, default_value_t = 30_000, value_parser = clap::value_parser!(u64).range(100..=10_000_000))]
    pub steps: u64,
    /// Seed of the weights, the episodes and the replay.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The intent-networks file to write.
    #[arg(long, default_value = "s4.intent")]
    pub out: PathBuf,
}

/// Runs `dyad train intent-dqn`.
pub fn run(a: IntentArgs) -> anyhow::Result<Outcome> {
    let Some(inst) = super::train_promp::teleop_instance(&a.scenario, &a.out, "an intent networks file") else {
        return Ok(Outcome::Invalid);
    };
    let Some(t) = inst.teleop.as_deref() else {
        return Ok(Outcome::Invalid);
    };
    // The primitives the scene's guidance would use, whichever mode the file runs in.
    let mut guided = t.clone();
    guided.guidance.mode = dyad_dsl::teleop::GuidanceMode::Guided;
    guided.guidance.intent = None;
    let setup = match scenario::setup(&inst, &guided, &super::context().resources) {
        Ok(s) => s,
        Err(e) => {
            errln!("error: {e}");
            return Ok(Outcome::Invalid);
        }
    };
    let Some(g) = &setup.guided else {
        errln!("error: the scene has no primitives");
        return Ok(Outcome::Invalid);
    };
    let (reach, carry) = start_candidates(&setup, &g.primitives);
    let half = setup.device.workspace / 2.0;
    let (lo, hi) = (setup.mapping.to_remote(-half), setup.mapping.to_remote(half));
    let cfg = Config {
        steps: a.steps as usize,
        seed: a.seed,
        ..Config::default()
    };
    let mut nets = Vec::new();
    let mut rates = [0.0; 2];
    for (i, (what, cands)) in [("reach", &reach), ("carry", &carry)].into_iter().enumerate() {
        errln!(
            "training the {what} network ({} candidates, {} steps)…",
            cands.len(),
            a.steps
        );
        let (net, stats) = match train(cands, lo, hi, &cfg) {
            Ok(x) => x,
            Err(e) => {
                errln!("error: {e}");
                return Ok(Outcome::Invalid);
            }
        };
        let (agree, total) = agreement(&net, cands, lo, hi, 300, a.seed ^ 0x5eed);
        rates[i] = if total == 0 {
            f64::NAN
        } else {
            agree as f64 / total as f64
        };
        outln!(
            "  {what:<6} {} episodes, {} reached a phase point; agrees with the oracle at {agree} of {total} held-out positions ({:.1} %)",
            stats.episodes,
            stats.reached,
            100.0 * rates[i]
        );
        nets.push(net);
    }
    let (objects, trays) = scenario::names(&setup);
    let carry_net = nets.pop();
    let reach_net = nets.pop();
    let (Some(reach), Some(carry)) = (reach_net, carry_net) else {
        return Ok(Outcome::Invalid);
    };
    let file = IntentFile {
        dyad: super::build().version,
        objects,
        trays,
        reach,
        carry,
        agreement: rates,
    };
    dyad_dsl::files::write_atomic(&a.out, &file.to_bytes(), "an intent networks file")?;
    outln!("networks {}", a.out.display());
    Ok(Outcome::Holds)
}
