//! The voting buffer (S3 §3.2.1, docs/algorithms.md §8.4): every `hop` raw predictions, the most
//! frequent label of the last `window` is emitted and held until the next emission;
//! nothing is emitted before `window` predictions exist. Ties [DECISION]: the previous
//! emission if it is among the tied labels, else the tied label seen latest in the window.

use super::roles::Vote;
use std::collections::VecDeque;

/// The buffer.
#[derive(Clone, Debug)]
pub struct VotingBuffer {
    window: usize,
    hop: usize,
    recent: VecDeque<Vote>,
    seen: usize,
    last: Option<Vote>,
}

const LABELS: [Vote; 3] = [Vote::Harmony, Vote::Direction, Vote::Parking];

impl VotingBuffer {
    /// A buffer of `window` predictions emitting every `hop` (S3: 20 and 10).
    pub fn new(window: usize, hop: usize) -> VotingBuffer {
        VotingBuffer {
            window: window.max(1),
            hop: hop.max(1),
            recent: VecDeque::with_capacity(window.max(1)),
            seen: 0,
            last: None,
        }
    }

    /// Adds one raw prediction; returns the emission if this prediction completes a hop.
    pub fn push(&mut self, label: Vote) -> Option<Vote> {
        if self.recent.len() == self.window {
            self.recent.pop_front();
        }
        self.recent.push_back(label);
        self.seen += 1;
        if self.seen < self.window || !(self.seen - self.window).is_multiple_of(self.hop) {
            return None;
        }
        let count = |l: Vote| self.recent.iter().filter(|x| **x == l).count();
        let best = LABELS.iter().map(|l| count(*l)).max().unwrap_or(0);
        let tied: Vec<Vote> = LABELS.iter().copied().filter(|l| count(*l) == best).collect();
        let pick = match self.last {
            Some(prev) if tied.contains(&prev) => prev,
            _ => *self.recent.iter().rev().find(|x| tied.contains(x)).unwrap_or(&tied[0]),
        };
        self.last = Some(pick);
        Some(pick)
    }

    /// The label held since the last emission.
    pub fn held(&self) -> Option<Vote> {
        self.last
    }

    /// Forgets everything (a new trial).
    pub fn clear(&mut self) {
        self.recent.clear();
        self.seen = 0;
        self.last = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(spec: &[(usize, Vote)]) -> Vec<(usize, Vote)> {
        let mut b = VotingBuffer::new(20, 10);
        let mut out = Vec::new();
        let mut k = 0;
        for (n, l) in spec {
            for _ in 0..*n {
                k += 1;
                if let Some(e) = b.push(*l) {
                    out.push((k, e));
                }
            }
        }
        out
    }

    // docs/algorithms.md §8.4's sanity examples (labels 1 = WH, 2 = CD, 3 = CP).
    #[test]
    fn the_worked_examples() {
        use Vote::*;
        let got = run(&[
            (12, Harmony),
            (3, Direction),
            (5, Harmony),
            (10, Direction),
            (2, Parking),
            (8, Direction),
        ]);
        assert_eq!(got, vec![(20, Harmony), (30, Direction), (40, Direction)]);
        // A tie with nothing emitted before: the tied label seen latest.
        assert_eq!(run(&[(10, Harmony), (10, Direction)]), vec![(20, Direction)]);
        // A tie that includes the previous emission keeps it.
        let got = run(&[(20, Parking), (10, Harmony), (10, Direction)]);
        assert_eq!(got[1], (30, Parking));
        assert_eq!(got[2], (40, Direction), "10 WH, 10 CD, previous CP not tied: latest");
    }
}
