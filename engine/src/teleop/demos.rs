//! The demonstrations S4's primitives are learned from: an expert operator sorts the scene in
//! manual mode, again and again, with the objects a little displaced each time; every reach
//! to an object and every carry to a tray is cut out of the arm's joint trajectory, and each
//! target's demonstrations become its ProMP (docs/algorithms.md §4).
//!
//! The expert is the scene's operator with perfect perception, no force noise and no yielding
//! [DECISION: S4's demonstrations were recorded by an experienced operator; a demonstrator
//! that misses grasps would teach its misses]. A reach runs from the first tick the expert
//! heads for the object until the gripper closes on it; a carry from the first tick it heads
//! for a tray holding an object until it lets go. Joint positions are taken at
//! [`DEMO_RATE`].

use super::trial::{Primitives, Sample, Setup, TrialError, run};
use crate::humans::operator::OperatorParams;
use crate::learning::promp::{Demonstration, ProMp, ProMpError};
use crate::math::V3;
use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Samples per second kept from a demonstration.
pub const DEMO_RATE: f64 = 100.0;
/// Basis functions per joint (S4 does not say; movement-primitives' default is 10).
pub const BASIS: usize = 10;
/// How far each object is displaced between demonstrations, uniformly per horizontal axis (m)
/// [DECISION: a centimetre, so that the primitives learn how a reach varies with where its
/// object lies].
pub const JITTER: f64 = 0.01;

/// Why demonstrations could not be made or learned from.
#[derive(Clone, Debug, PartialEq)]
pub enum DemoError {
    /// A demonstration trial could not run.
    Trial(TrialError),
    /// A target was never reached in some trial (the expert ran out of time).
    Missing {
        /// Which: `object 2`, `tray 1`.
        what: String,
        /// Demonstrations found of those asked for.
        found: usize,
        /// Asked for.
        wanted: usize,
    },
    /// A primitive could not be learned.
    Learn(String, ProMpError),
}

impl std::fmt::Display for DemoError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DemoError::Trial(e) => write!(f, "a demonstration trial failed: {e}"),
            DemoError::Missing { what, found, wanted } => write!(
                f,
                "the demonstrator reached {what} in {found} of {wanted} trials: lengthen the trial (`duration`)"
            ),
            DemoError::Learn(what, e) => write!(f, "the primitive of {what}: {e}"),
        }
    }
}

impl std::error::Error for DemoError {}

/// Demonstrations by target: `[k]` holds target k's.
pub type Demos = Vec<Vec<Demonstration>>;

/// The expert.
pub fn expert(p: OperatorParams) -> OperatorParams {
    OperatorParams {
        perception: V3::ZERO,
        noise: (0.0, p.noise.1),
        yield_time: f64::INFINITY,
        ..p
    }
}

/// Every object's and tray's demonstrations from `n` expert trials of `setup` (in manual
/// mode), the objects displaced by up to [`JITTER`] in each; `seed` makes them repeatable.
pub fn demonstrate(setup: &Setup, n: usize, seed: u64) -> Result<(Demos, Demos), DemoError> {
    let n_items = setup.layout.items.len();
    let n_trays = setup.layout.trays.len();
    let mut objects = vec![Vec::new(); n_items];
    let mut trays = vec![Vec::new(); n_trays];
    let mut jitter = ChaCha8Rng::seed_from_u64(seed);
    for trial in 0..n {
        let mut s = setup.clone();
        s.guided = None;
        s.changes.clear();
        s.operator = expert(setup.operator);
        for it in &mut s.layout.items {
            it.at.x += jitter.random_range(-JITTER..=JITTER);
            it.at.y += jitter.random_range(-JITTER..=JITTER);
        }
        let run = run(
            &s,
            ChaCha8Rng::seed_from_u64(seed ^ (trial as u64 + 1).wrapping_mul(0x9E37_79B9)),
        )
        .map_err(DemoError::Trial)?;
        for (id, demo) in cut(&run.samples, n_items) {
            if id < n_items {
                objects[id].push(demo);
            } else {
                trays[id - n_items].push(demo);
            }
        }
    }
    for (k, d) in objects.iter().enumerate() {
        if d.len() < n {
            return Err(DemoError::Missing {
                what: format!("object {}", k + 1),
                found: d.len(),
                wanted: n,
            });
        }
    }
    for (j, d) in trays.iter().enumerate() {
        if d.is_empty() {
            return Err(DemoError::Missing {
                what: format!("tray {}", j + 1),
                found: 0,
                wanted: n,
            });
        }
    }
    Ok((objects, trays))
}

/// The reaches and carries of one trial: (candidate id, demonstration). A reach is the run
/// of ticks heading for object k with nothing held, ending where k is first held; a carry the
/// run heading for tray j holding something, ending where it is let go.
pub fn cut(samples: &[Sample], n_items: usize) -> Vec<(usize, Demonstration)> {
    let stride = (1.0 / (DEMO_RATE * samples.get(1).map_or(1.0, |s| s.t - samples[0].t)))
        .round()
        .max(1.0) as usize;
    let mut out = Vec::new();
    let mut i = 0;
    while i < samples.len() {
        let s = &samples[i];
        let Some(id) = s.goal else {
            i += 1;
            continue;
        };
        let carrying = id >= n_items;
        if carrying != s.held.is_some() {
            i += 1;
            continue;
        }
        let start = i;
        while i < samples.len() && samples[i].goal == Some(id) && samples[i].held.is_some() == carrying {
            i += 1;
        }
        let end = i.min(samples.len() - 1);
        let completed = if carrying {
            samples[end].held.is_none()
        } else {
            samples[end].held == Some(id)
        };
        if completed && end > start {
            let picked: Vec<&Sample> = samples[start..=end].iter().step_by(stride).collect();
            let t0 = samples[start].t;
            out.push((
                id,
                Demonstration {
                    t: picked.iter().map(|s| s.t - t0).collect(),
                    q: picked.iter().map(|s| s.q.clone()).collect(),
                },
            ));
        }
    }
    out
}

/// The primitives learned from the demonstrations.
pub fn learn(
    objects: &[Vec<Demonstration>],
    trays: &[Vec<Demonstration>],
    dofs: usize,
) -> Result<Primitives, DemoError> {
    let one = |what: String, d: &[Demonstration]| ProMp::learn(d, dofs, BASIS).map_err(|e| DemoError::Learn(what, e));
    Ok(Primitives {
        objects: objects
            .iter()
            .enumerate()
            .map(|(k, d)| one(format!("object {}", k + 1), d))
            .collect::<Result<_, _>>()?,
        trays: trays
            .iter()
            .enumerate()
            .map(|(j, d)| one(format!("tray {}", j + 1), d))
            .collect::<Result<_, _>>()?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controllers::guidance;
    use crate::math::Pose;
    use crate::teleop::trial::tests::setup;
    use crate::teleop::trial::{Guided, path_of, run, tool_offset};
    use std::sync::Arc;

    #[test]
    fn demonstrations_cover_every_target_and_guided_trials_sort_the_scene() {
        let s = setup(20.0);
        let (objects, trays) = demonstrate(&s, 3, 11).unwrap();
        assert_eq!(objects.iter().map(Vec::len).collect::<Vec<_>>(), vec![3, 3]);
        assert!(
            trays.iter().all(|d| d.len() >= 3),
            "{:?}",
            trays.iter().map(Vec::len).collect::<Vec<_>>()
        );
        // Each demonstration is a reach at 100 Hz ending where the gripper closed.
        for d in objects.iter().flatten() {
            assert!(d.t.len() > 100 && (d.t[1] - d.t[0] - 0.01).abs() < 1e-9);
        }
        let prims = learn(&objects, &trays, 7).unwrap();
        // The mean reach ends at its object (the expert grasps at the centre; jitter ±1 cm).
        let base = Pose::from_translation(s.base);
        for (k, p) in prims.objects.iter().enumerate() {
            let end = *path_of(p, &s.chain, base).last().unwrap();
            let at = s.layout.items[k].at;
            assert!(
                (end - at).length() < 0.01,
                "object {k}: mean reach ends at {end}, object at {at}"
            );
        }
        // Conditioned on an object moved 5 cm, the reach ends there, to the few millimetres
        // three demonstrations allow: Σ_w has rank 2, so conditioning can move the mean only
        // within the demonstrations' span (docs/algorithms.md §4).
        let moved = s.layout.items[0].at + V3::new(0.0, -0.05, 0.0);
        let q_goal = s
            .chain
            .inverse(
                &s.chain.home(),
                super::super::trial::flange_for(
                    moved,
                    base,
                    (base * s.chain.forward(&s.chain.home()) * tool_offset()).rotation,
                ),
            )
            .unwrap();
        let c = prims.objects[0].condition(1.0, &q_goal, None);
        let end = *path_of(&c, &s.chain, base).last().unwrap();
        assert!((end - moved).length() < 5e-3, "{end} vs {moved}");
        // Guidance leads the first grasp onto its object: the operator's perception error
        // (σ 8–12 mm per axis) is what a manual grasp lands with; the guided one lands within
        // 5 mm, and the object is placed in its tray.
        let mut g = s.clone();
        g.guided = Some(Guided {
            params: guidance::Params::default(),
            primitives: Arc::new(prims),
            network: None,
        });
        let first_close = |r: &crate::teleop::trial::TrialRun| {
            let w = r.samples.windows(2).find(|w| w[1].attempts > w[0].attempts).unwrap();
            (w[0].tool - w[0].items[0].translation).length()
        };
        let (mut manual, mut guided) = (0.0, 0.0);
        for seed in 0..3 {
            let m = run(&s, ChaCha8Rng::seed_from_u64(seed)).unwrap();
            let r = run(&g, ChaCha8Rng::seed_from_u64(seed)).unwrap();
            assert!(
                first_close(&r) < 0.005,
                "seed {seed}: guided first grasp {} m off",
                first_close(&r)
            );
            assert!(r.sorted[0], "seed {seed}: {:?}", r.places);
            assert!(r.samples.iter().any(|x| x.guidance != V3::ZERO));
            manual += first_close(&m);
            guided += first_close(&r);
        }
        assert!(guided < manual, "guided {guided} manual {manual}");
    }

    #[test]
    fn a_change_of_mind_is_not_held_against_by_the_guidance() {
        // The operator sets off for object 0 and at 0.8 s turns to object 1: from then on the
        // guidance may pull toward object 0 for at most the break time (plus a tick). Measured
        // (seeds 0–2): 0.269, 0.276 and 0.298 s — twice the intent moved on by itself as the
        // operator moved away, once the break fired.
        let mut s = setup(8.0);
        let (objects, trays) = demonstrate(&setup(20.0), 3, 11).unwrap();
        s.guided = Some(Guided {
            params: guidance::Params::default(),
            primitives: Arc::new(learn(&objects, &trays, 7).unwrap()),
            network: None,
        });
        s.changes = vec![(0.8, 1)];
        for seed in 0..3 {
            let r = run(&s, ChaCha8Rng::seed_from_u64(seed)).unwrap();
            let turn = r
                .samples
                .iter()
                .find(|x| x.changed)
                .expect("the operator changed their mind")
                .t;
            let held_against = r
                .samples
                .iter()
                .filter(|x| x.t > turn && x.goal == Some(1) && x.intent == Some(0) && x.guidance != V3::ZERO)
                .map(|x| x.t)
                .fold(turn, f64::max);
            assert!(
                held_against - turn <= guidance::BREAK_TIME + s.dt + 1e-9,
                "seed {seed}: guided toward the old object until {:.3} s after the change",
                held_against - turn
            );
            // And the operator gets the new object.
            assert!(r.samples.iter().any(|x| x.held == Some(1)), "seed {seed}");
        }
    }

    /// The DQN in the loop, one network for the reaches and one for the carries, trained on
    /// the scene's start candidates over the stylus workspace's image: the first grasp lands
    /// within 5 mm (measured 3.0 and 2.1 mm, both objects sorted in 3 and 4 attempts). Before
    /// the rollout took the *nearest* phase point within a step (it took the first along the
    /// path), it landed 3.3–3.9 cm off and sorted nothing.
    #[test]
    fn a_trained_intent_network_guides_the_sorting() {
        use crate::learning::dqn::{Config, train};
        use crate::teleop::trial::{Networks, start_candidates};
        let s = setup(20.0);
        let (objects, trays) = demonstrate(&s, 3, 11).unwrap();
        let prims = learn(&objects, &trays, 7).unwrap();
        let (reach, carry) = start_candidates(&s, &prims);
        let half = s.device.workspace / 2.0;
        let (lo, hi) = (s.mapping.to_remote(-half), s.mapping.to_remote(half));
        let cfg = Config {
            seed: 2,
            ..Config::default()
        };
        let nets = Networks {
            reach: train(&reach, lo, hi, &cfg).unwrap().0,
            carry: train(&carry, lo, hi, &cfg).unwrap().0,
        };
        let mut g = s.clone();
        g.guided = Some(Guided {
            params: guidance::Params::default(),
            primitives: Arc::new(prims),
            network: Some(Arc::new(nets)),
        });
        for seed in 0..2 {
            let r = run(&g, ChaCha8Rng::seed_from_u64(seed)).unwrap();
            let w = r.samples.windows(2).find(|w| w[1].attempts > w[0].attempts).unwrap();
            let off = (w[0].tool - w[0].items[0].translation).length();
            assert!(off < 0.005, "seed {seed}: the first grasp {off} m off");
            assert!(r.sorted[0], "seed {seed}: {:?}", r.places);
            assert!(r.samples.iter().any(|x| x.guidance != V3::ZERO));
        }
    }
}
