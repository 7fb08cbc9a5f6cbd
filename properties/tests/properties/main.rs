//! Tests of the property checker: RTAMT's vectors, hand-worked traces, a brute-force
//! evaluator under proptest, verdicts and templates.

mod brute;
mod hand;
mod proptests;
mod rtamt;
mod util;
mod verdicts;
