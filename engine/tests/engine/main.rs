//! Integration tests of the engine: physics against closed forms, determinism, the intent
//! timeline, and every shipped scenario.

mod arm;
mod determinism;
mod dual;
mod humans;
mod meshes;
mod physics;
mod record;
mod resolver;
mod robots;
mod s0;
mod s2;
mod scenarios;
mod timeline;
mod tpgmm;
mod util;
