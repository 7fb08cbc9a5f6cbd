//! What a run needs besides its instance, handed in explicitly: the SNG plans (and the
//! store their covers are kept in between processes), the clearance of each plan's own path,
//! and the conflict resolver's classifiers.
//!
//! Everything a [`Resources`] holds is a pure function of its key — a cover of its key text,
//! a plan of its cover and goal, a classifier of its file's bytes — so handing the same
//! value to many runs (the explorer's hundreds, on every thread) cannot change any of them:
//! it only saves rebuilding. A run is a pure function of its instance and the build; the
//! resources are where that function keeps its work. There is no process-wide state in the
//! engine: two runs given two `Resources` share nothing, and the engine reads no file — the
//! covers' [`CoverStore`] is the caller's.

use crate::controllers::resolver::forest::{Forest, ModelError};
use crate::planning::cache::{self, CoverStore, Source};
use crate::planning::sng::{Ball, Plan, SngError};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, MutexGuard};

/// The work runs share (module docs).
#[derive(Default)]
pub struct Resources {
    store: Option<Box<dyn CoverStore>>,
    plans: Mutex<BTreeMap<String, Arc<Plan>>>,
    paths: Mutex<BTreeMap<String, Arc<PlannedPath>>>,
    forests: Mutex<BTreeMap<String, Arc<Forest>>>,
    primitives: Mutex<BTreeMap<String, Arc<crate::teleop::trial::Primitives>>>,
}

impl std::fmt::Debug for Resources {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Resources")
            .field("store", &self.store.is_some())
            .field("plans", &lock(&self.plans).len())
            .field("paths", &lock(&self.paths).len())
            .field("forests", &lock(&self.forests).len())
            .finish()
    }
}

/// A planning controller's own path from the start (no human force, u_h = 0): what
/// `robot.sng.path_clearance` measures and what a trace draws on `/robot/plan`.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedPath {
    /// Its smallest clearance (m).
    pub clearance: f64,
    /// Points along it (m, world), at most [`PlannedPath::POINTS`], the first and last
    /// included.
    pub points: Vec<[f64; 3]>,
}

impl PlannedPath {
    /// Most points kept for drawing (a 20 s path at 1 kHz is 20,000 samples).
    pub const POINTS: usize = 500;

    /// `clearance` and the positions `path` gives, thinned evenly to at most [`Self::POINTS`].
    pub fn new(clearance: f64, path: &[[f64; 3]]) -> PlannedPath {
        let every = path.len().div_ceil(Self::POINTS).max(1);
        let mut points: Vec<[f64; 3]> = path.iter().step_by(every).copied().collect();
        if let Some(last) = path.last()
            && points.last() != Some(last)
        {
            points.push(*last);
        }
        PlannedPath { clearance, points }
    }
}

/// A table's lock. A thread that panicked while holding it left it consistent (every insert
/// is one call), so a poisoned table is used as it is.
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

impl Resources {
    /// Resources that keep their work in memory only.
    pub fn new() -> Resources {
        Resources::default()
    }

    /// Resources whose covers are also kept in `store`, for other processes.
    pub fn with_store(store: Box<dyn CoverStore>) -> Resources {
        Resources {
            store: Some(store),
            ..Resources::default()
        }
    }

    /// The plan known as `plan_key`, else built by `build` from the cover of `cover_key`
    /// (from the store if `sound` accepts it, else `build_cover`); and where the cover came
    /// from.
    pub(crate) fn plan<E>(
        &self,
        plan_key: &str,
        cover_key: &str,
        build_cover: impl FnOnce() -> Result<Vec<Ball>, SngError>,
        sound: &dyn Fn(&[Ball]) -> bool,
        build: impl FnOnce(Vec<Ball>) -> Result<Plan, E>,
        cover_error: impl FnOnce(SngError) -> E,
    ) -> Result<(Arc<Plan>, Source), E> {
        if let Some(p) = lock(&self.plans).get(plan_key) {
            return Ok((p.clone(), Source::Cache));
        }
        // Built outside the lock: two threads may build the same plan, and get the same one.
        let (balls, source) =
            cache::cover(self.store.as_deref(), cover_key, build_cover, sound).map_err(cover_error)?;
        let plan = Arc::new(build(balls)?);
        lock(&self.plans).insert(plan_key.to_string(), plan.clone());
        Ok((plan, source))
    }

    /// The plan's own path known as `key`, else `compute`d and kept (its clearance and the
    /// points a trace draws; exploration builds a planning controller thousands of times).
    pub(crate) fn planned_path(&self, key: &str, compute: impl FnOnce() -> PlannedPath) -> Arc<PlannedPath> {
        if let Some(c) = lock(&self.paths).get(key) {
            return c.clone();
        }
        let c = Arc::new(compute());
        lock(&self.paths).insert(key.to_string(), c.clone());
        c
    }

    /// The teleoperation primitives known as `key` (a scene, its operator and the
    /// demonstrations' seed), else `learn`ed and kept: demonstrating a scene takes seconds,
    /// and every instance of a family with that scene uses the same primitives.
    pub(crate) fn primitives<E>(
        &self,
        key: &str,
        learn: impl FnOnce() -> Result<crate::teleop::trial::Primitives, E>,
    ) -> Result<Arc<crate::teleop::trial::Primitives>, E> {
        if let Some(p) = lock(&self.primitives).get(key) {
            return Ok(p.clone());
        }
        let p = Arc::new(learn()?);
        lock(&self.primitives).insert(key.to_string(), p.clone());
        Ok(p)
    }

    /// The classifier a model file's `bytes` hold, read and checked once.
    pub fn forest(&self, bytes: &[u8]) -> Result<Arc<Forest>, ModelError> {
        let sha: String = Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect();
        if let Some(f) = lock(&self.forests).get(&sha) {
            return Ok(f.clone());
        }
        let f = Arc::new(Forest::from_bytes(bytes)?);
        lock(&self.forests).insert(sha, f.clone());
        Ok(f)
    }
}
