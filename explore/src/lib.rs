//! Dyad's pipeline and explorer: everything that runs instances and judges them.
//!
//! # Brief overview
//! - [`pipeline`]: simulate an instance on the engine, check it with `dyad-properties`,
//!   summarise it, record it as an MCAP trace; multi-trial sessions; the runner the
//!   explorer uses ([`pipeline::evaluate`]).
//! - The explorer hunts through a scenario family for a run that breaks a property, shrinks
//!   what it finds, and says how hard it looked ([`family::check`]). The family's
//!   distributions become a [`space::Space`] (continuous coordinates in [-1, 1] with 0 at
//!   nominal, discrete indices with 0 at nominal). Every explored instance runs with the
//!   file's `seed`, so the only things that vary are the declared parameters, and an
//!   instance is fully named by its parameter values. Three methods choose the points:
//!   [`sweep`] (the exhaustive product of the discrete dimensions, continuous ones nominal),
//!   [`random`] (proptest strategies built from the distributions, one seeded `TestRunner`
//!   per case, so a counterexample is shrunk by proptest's own value trees) and [`search`]
//!   (robustness-guided falsification: the cross-entropy method with restarts, minimising
//!   the smallest normalised property robustness). Every violated property's first
//!   counterexample is then [`shrink`]ed toward nominal and to simpler schedules. Points are
//!   evaluated in fixed-size batches on a rayon pool ([`explorer`]); what is evaluated and in
//!   which order never depends on the number of threads, so the same seed gives the same
//!   counterexamples whatever `jobs` is.
//! - [`files`] writes counterexamples as folders, [`report`] is the JSON result and
//!   `dyad merge`, [`model`] model-checks the conflict resolver's role machine, [`studies`]
//!   runs the seed papers' evaluation experiments over simulated subjects.
//!
//! ```
//! let loaded = dyad_dsl::load_str("d.yaml", dyad_dsl::DEFAULT_SCENARIO).unwrap();
//! let resources = dyad_engine::Resources::new();
//! let e = dyad_explore::pipeline::evaluate(&loaded.scenario.nominal(), &resources);
//! assert_eq!(e.outcome, dyad_properties::Outcome::Holds);
//! assert_eq!(e.margins.len(), loaded.scenario.properties.len());
//! ```
//!
//! Invariant: the explorer proper (everything but [`pipeline`] and [`model`]) reaches the
//! simulation only through a [`Runner`] — "run this instance and tell me its verdicts" —
//! so it is tested against synthetic runners whose answers are known in closed form.

pub mod check;
pub mod cma;
pub mod config;
pub mod covers;
pub mod demos;
pub mod estimate;
pub mod evaluation;
pub mod explorer;
pub mod family;
pub mod files;
pub mod html;
pub mod methods;
pub mod model;
pub mod pipeline;
pub mod random;
pub mod replay;
pub mod report;
pub mod search;
pub mod shrink;
pub mod space;
pub mod studies;
pub mod sweep;
pub mod tally;

pub use config::{Config, Method, Sampler, Shard};
pub use evaluation::{Evaluation, Margin, Runner};
pub use explorer::{ExploreError, Explorer};
pub use tally::Progress;
