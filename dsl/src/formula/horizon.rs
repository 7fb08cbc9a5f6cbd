//! How far past an instant a formula looks: its static future horizon.
//!
//! hor(atom) = 0; Boolean connectives take the largest horizon of their operands;
//! `always/eventually/until[a, b]` add b; `next` adds one sample; past operators
//! (`once`, `historically`, `since`, `prev`, `rise`, `fall`) add nothing to the future.
//! Unbounded future operators look "to the end of the run": they count as [`Horizon::End`],
//! which a trace never cuts.
//!
//! It lives with the formulas, not the monitor, because validation needs it too: a property
//! that looks past the end of the run is refused by `dyad validate`, not only by `dyad run`.

use super::Formula;

/// A future horizon.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Horizon {
    /// Bounded look-ahead in seconds (sum of upper bounds along the deepest path).
    pub seconds: f64,
    /// Number of `next` operators along that path (one sample each).
    pub steps: u32,
    /// Whether an unbounded future operator occurs.
    pub to_end: bool,
}

impl Horizon {
    const ZERO: Horizon = Horizon {
        seconds: 0.0,
        steps: 0,
        to_end: false,
    };

    /// The horizon in samples for a sample period.
    pub fn samples(&self, period: f64) -> u64 {
        (self.seconds / period).round() as u64 + self.steps as u64
    }

    fn max(self, o: Horizon) -> Horizon {
        let (a, b) = (
            self.seconds + 1e-9 * self.steps as f64,
            o.seconds + 1e-9 * o.steps as f64,
        );
        let big = if a >= b { self } else { o };
        Horizon {
            to_end: self.to_end || o.to_end,
            ..big
        }
    }
}

/// The future horizon of a formula.
pub fn horizon(f: &Formula) -> Horizon {
    use Formula::*;
    match f {
        Bool(_) | Cmp { .. } | Indicator(_) => Horizon::ZERO,
        Not(a) | Once(_, a) | Historically(_, a) | Rise(a) | Fall(a) | Prev(a) => horizon(a),
        And(a, b) | Or(a, b) | Implies(a, b) | Iff(a, b) | Since(_, a, b) => horizon(a).max(horizon(b)),
        Always(iv, a) | Eventually(iv, a) => extend(iv.map(|i| i.hi), horizon(a)),
        Until(iv, a, b) => extend(iv.map(|i| i.hi), horizon(a).max(horizon(b))),
        Next(a) => {
            let h = horizon(a);
            Horizon {
                steps: h.steps + 1,
                ..h
            }
        }
    }
}

fn extend(hi: Option<f64>, h: Horizon) -> Horizon {
    match hi {
        Some(b) => Horizon {
            seconds: h.seconds + b,
            ..h
        },
        None => Horizon { to_end: true, ..h },
    }
}

/// The first property or assumption whose bounded look-ahead does not fit in a run of
/// `duration` seconds: (name, span, message). A top-level `always` needs its body's horizon
/// to be shorter than the run; any other formula needs its horizon to fit in it.
pub fn horizon_problem<'a>(
    duration: f64,
    props: impl IntoIterator<Item = &'a crate::model::Property>,
) -> Option<(String, crate::source::Span, String)> {
    for p in props {
        let (h, need) = match &p.formula {
            Formula::Always(None, body) => (horizon(body).seconds, "shorter than"),
            f => (horizon(f).seconds, "at most"),
        };
        let too_long = if need == "shorter than" {
            h >= duration
        } else {
            h > duration + 1e-12
        };
        if too_long {
            return Some((
                p.name.clone(),
                p.span,
                format!(
                    "`{}` looks {h} s ahead, which must be {need} the run's {duration} s",
                    p.name
                ),
            ));
        }
    }
    None
}
