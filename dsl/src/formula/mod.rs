//! Temporal formulas: the typed AST ([`ast`]), the names they may use ([`vocabulary`]), their
//! lowering from the grammar with unit checks ([`lower`]), how they print ([`display`]), and
//! the compiled form the engine and the monitor evaluate ([`compiled`]).
//!
//! Properties, assumptions and `when:` conditions are Signal Temporal Logic formulas over the
//! signals of [`crate::signals`]. Lowering resolves every name against a [`Vocabulary`]
//! (signals, targets, bodies), checks dimensions (a force is never compared with a length;
//! bare numbers take the unit of the other side) and turns enum comparisons such as
//! `robot.role == follower` into 0/1 indicators thresholded at 0.5 (docs/scenario-format.md,
//! "Properties").
//!
//! Quantities that need geometry (`dist(object, B)`, `clearance(object)`) are typed
//! [`Derived`] signals, published as *derived columns* named by their canonical text; the
//! engine computes them because it knows the instance's geometry. The monitor only ever
//! reads columns.
//!
//! A formula is bounded when it is parsed: at most [`MAX_NODES`] nodes, nested at most
//! [`MAX_DEPTH`] deep, so nothing that walks it can run out of stack or time.
//!
//! ```
//! use dyad_dsl::formula::{parse_formula, Formula, ScenarioVocabulary};
//! let vocab = ScenarioVocabulary::for_controller("passive", &["B"], &[]);
//! let f = parse_formula("always norm(robot.wrench.force) <= 40 N", &vocab).unwrap();
//! assert!(matches!(f, Formula::Always(None, _)));
//! assert_eq!(f.to_string(), "always (norm(robot.wrench.force) <= 40)");
//! ```

pub mod ast;
pub mod compiled;
mod display;
pub mod horizon;
mod lower;
pub mod vocabulary;

pub use crate::signals::Derived;
pub use ast::{CmpOp, Expr, Formula, Interval, cmp_robustness, iff};
pub use compiled::{Compiled, Node};
pub use horizon::{Horizon, horizon};
pub use lower::{MAX_DEPTH, MAX_NODES, parse_formula};
pub use vocabulary::{NameInfo, ScenarioVocabulary, Vocabulary, target_labels};
