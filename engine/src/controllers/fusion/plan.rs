//! The SNG feedback plan of an instance: the cover of the plane the object moves in, built
//! once per environment and kept in the run's [`Resources`] (and the store they were given),
//! and the navigation function toward the controller's goal (docs/algorithms.md §1).
//!
//! Configuration space [DECISION: the issue leaves it open]: the object's reference point
//! in the horizontal plane at its starting height; the obstacles grow by the object's planar
//! radius (a disc's radius, a box's half-diagonal), so a ball of the cover keeps the whole
//! object clear at any yaw. The sampling box is the obstacles' bounding box in x and y (a
//! maze's outer walls), whose sides also count as obstacles.
//!
//! For `space: pose` ([`pose_plan`], S0 §V's 6-D transport) the configuration is the
//! object's whole pose in [`PoseSpace`]'s weighted coordinates, sampled over [DECISION: S0
//! gives no ranges] the obstacles' bounding box in x and y, the starting height ±
//! [`POSE_HEIGHT`], roll ±90°, pitch ±[`POSE_PITCH`] and the starting yaw ±[`POSE_YAW`]: a
//! board carried by two people is tilted sideways, hardly pitched, and turned only as the
//! way turns.
//!
//! The cover's random stream is seeded from the SHA-256 of everything the cover depends on
//! (not from the run's seed): every instance of a family in the same environment shares one
//! map, as S0 builds one map per scene, and the map is the same on every machine.

use crate::Resources;
use crate::planning::cache::Source;
use crate::planning::cspace::{PointSpace, PoseSpace};
use crate::planning::sng::{self, Ball, Plan};
use crate::world::obstacle_shapes;
use dyad_dsl::Instance;
use dyad_dsl::model::{Shape, values};
use rand::SeedableRng;
use sha2::{Digest, Sha256};
use std::sync::Arc;

/// Why there is no plan.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanError {
    /// The sampling box is the obstacles' bounding box, and there are no obstacles.
    NoObstacles,
    /// The cover could not be built.
    Cover(sng::SngError),
    /// The goal is not free for the object (its reference point in the plane).
    GoalNotFree {
        /// The goal (x, y), m.
        goal: [f64; 2],
        /// The object's planar radius (m).
        radius: f64,
    },
    /// The goal pose does not fit among the obstacles.
    GoalPoseNotFree {
        /// The goal position, m.
        at: [f64; 3],
    },
}

impl std::fmt::Display for PlanError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PlanError::NoObstacles => f.write_str(
                "the SNG planner samples the obstacles' bounding box, and this scenario has no obstacles: add walls around the workspace",
            ),
            PlanError::Cover(e) => write!(f, "the SNG cover: {e}"),
            PlanError::GoalNotFree { goal, radius } => write!(
                f,
                "the planner's goal ({:.3}, {:.3}) m is not free for the object (radius {radius:.3} m): move the target away from the obstacles",
                goal[0], goal[1]
            ),
            PlanError::GoalPoseNotFree { at } => write!(
                f,
                "the planner's goal pose at ({:.3}, {:.3}, {:.3}) m does not fit among the obstacles: move the target away from them",
                at[0], at[1], at[2]
            ),
        }
    }
}

impl std::error::Error for PlanError {}

/// The planar configuration space of an instance's object.
pub struct Space {
    points: PointSpace,
    /// The object's planar radius (m).
    pub radius: f64,
}

impl Space {
    /// Free distance of the object's reference point at q (m; ≤ 0 in collision).
    pub fn dist(&self, q: &[f64]) -> f64 {
        self.points.dist(q) - self.radius
    }

    /// The sampling box.
    pub fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        (self.points.lo, self.points.hi)
    }
}

/// The object's radius in the plane (m).
pub fn planar_radius(shape: &Shape) -> f64 {
    match shape {
        Shape::Box(v) => {
            let [x, y, _] = values(v);
            0.5 * x.hypot(y)
        }
        Shape::Sphere(r) => r.value(),
        Shape::Cylinder { radius, .. } | Shape::Capsule { radius, .. } => radius.value(),
    }
}

/// The obstacles' bounding box in x and y, the planners' sampling box, or why there is none.
fn obstacles_box(inst: &Instance) -> Result<([f64; 2], [f64; 2]), PlanError> {
    let shapes = obstacle_shapes(inst);
    if shapes.is_empty() {
        return Err(PlanError::NoObstacles);
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for o in &shapes {
        let b = o.shape.compute_aabb(&o.pose);
        lo = [lo[0].min(b.mins.x), lo[1].min(b.mins.y)];
        hi = [hi[0].max(b.maxs.x), hi[1].max(b.maxs.y)];
    }
    Ok((lo, hi))
}

/// The space of an instance, or why there is none (no obstacles to bound it).
pub fn space(inst: &Instance) -> Result<Space, PlanError> {
    let (lo, hi) = obstacles_box(inst)?;
    Ok(Space {
        points: PointSpace::new(inst, lo, hi),
        radius: planar_radius(&inst.object.shape),
    })
}

/// Everything the cover depends on, as text (the cache key).
pub fn key(inst: &Instance, space: &Space, alpha: f64, pc: f64) -> String {
    let f = |x: f64| ryu::Buffer::new().format(x).to_string();
    let mut k = format!(
        "planar-point\nz {}\nradius {}\nbox {} {} {} {}\nalpha {}\npc {}\n",
        f(space.points.z),
        f(space.radius),
        f(space.points.lo[0]),
        f(space.points.lo[1]),
        f(space.points.hi[0]),
        f(space.points.hi[1]),
        f(alpha),
        f(pc)
    );
    obstacles_key(inst, &mut k);
    k
}

fn obstacles_key(inst: &Instance, k: &mut String) {
    let f = fmt;
    for o in obstacle_shapes(inst) {
        let (t, r) = (o.pose.translation, o.pose.rotation);
        k.push_str(&format!(
            "obstacle {:?} at {} {} {} rot {} {} {} {}\n",
            o.shape.shape_type(),
            f(t.x),
            f(t.y),
            f(t.z),
            f(r.w),
            f(r.x),
            f(r.y),
            f(r.z)
        ));
        let b = o.shape.compute_local_aabb();
        k.push_str(&format!(
            "  local box {} {} {}\n",
            f(b.half_extents().x),
            f(b.half_extents().y),
            f(b.half_extents().z)
        ));
    }
}

/// Builds the cover of `space` (no cache).
pub fn build_cover(space: &Space, key: &str, alpha: f64, pc: f64) -> Result<Vec<Ball>, sng::SngError> {
    let (lo, hi) = space.bounds();
    build(&|q| space.dist(q), &lo, &hi, key, alpha, pc, sng::Radius::ANY)
}

fn build(
    dist: &(dyn Fn(&[f64]) -> f64 + Sync),
    lo: &[f64],
    hi: &[f64],
    key: &str,
    alpha: f64,
    pc: f64,
    radius: sng::Radius,
) -> Result<Vec<Ball>, sng::SngError> {
    let digest = Sha256::digest(key.as_bytes());
    let seed = u64::from_le_bytes(digest[..8].try_into().unwrap_or([0; 8]));
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    sng::cover_parallel(dist, lo, hi, alpha, pc, radius, &mut rng)
}

fn fmt(x: f64) -> String {
    ryu::Buffer::new().format(x).to_string()
}

/// A plan, where its cover came from, and the key that names it (its cover's key and its
/// goal: everything the plan depends on).
#[derive(Clone, Debug)]
pub struct Planned {
    /// The plan.
    pub plan: Arc<Plan>,
    /// Where its cover came from.
    pub source: Source,
    /// Its key.
    pub key: String,
}

/// The plan for `key` toward `goal`, from the run's resources (module docs).
fn plan_for(
    resources: &Resources,
    key: &str,
    goal: &[f64],
    dist: &(dyn Fn(&[f64]) -> f64 + Sync),
    build_cover: &dyn Fn() -> Result<Vec<Ball>, sng::SngError>,
    goal_error: &dyn Fn() -> PlanError,
) -> Result<Planned, PlanError> {
    let mut plan_key = format!("{key}goal");
    for g in goal {
        plan_key.push(' ');
        plan_key.push_str(&fmt(*g));
    }
    // A stored cover is checked ball by ball: of the space's dimension, and no larger than
    // the clearance at its centre (a ball's radius is that clearance, capped).
    let dim = goal.len();
    let sound = |balls: &[Ball]| balls.iter().all(|b| b.c.len() == dim && b.r > 0.0 && b.r <= dist(&b.c));
    let (plan, source) = resources.plan(
        &plan_key,
        key,
        build_cover,
        &sound,
        |balls| {
            Plan::new(balls, goal, dist).map_err(|e| match e {
                sng::SngError::GoalInObstacle => goal_error(),
                e => PlanError::Cover(e),
            })
        },
        PlanError::Cover,
    )?;
    Ok(Planned {
        plan,
        source,
        key: plan_key,
    })
}

/// The plan toward `goal` (x, y), from the run's resources (else built); and where the
/// cover came from.
pub fn plan(inst: &Instance, goal: [f64; 2], alpha: f64, pc: f64, resources: &Resources) -> Result<Planned, PlanError> {
    let space = space(inst)?;
    let key = key(inst, &space, alpha, pc);
    plan_for(
        resources,
        &key,
        &goal,
        &|q| space.dist(q),
        &|| build_cover(&space, &key, alpha, pc),
        &|| PlanError::GoalNotFree {
            goal,
            radius: space.radius,
        },
    )
}

/// Half the height range a 6-D plan samples around the object's starting height (m).
pub const POSE_HEIGHT: f64 = 0.05;
/// Largest pitch a 6-D plan samples (rad; 5°).
pub const POSE_PITCH: f64 = 5.0 * std::f64::consts::PI / 180.0;
/// Largest turn from the starting yaw a 6-D plan samples (rad; 10°).
pub const POSE_YAW: f64 = 10.0 * std::f64::consts::PI / 180.0;

/// The 6-D pose space of an instance's object (module docs: the sampling box).
pub fn pose_space(inst: &Instance) -> Result<PoseSpace, PlanError> {
    let (lo, hi) = obstacles_box(inst)?;
    let at = values(&inst.object.at);
    let rpy = values(&inst.object.rotation);
    let r = crate::planning::cspace::body_radius(&crate::world::parry_shape(&inst.object.shape));
    let half = std::f64::consts::FRAC_PI_2;
    Ok(PoseSpace::new(
        inst,
        [
            lo[0],
            lo[1],
            at[2] - POSE_HEIGHT,
            -half * r,
            -POSE_PITCH * r,
            (rpy[2] - POSE_YAW) * r,
        ],
        [
            hi[0],
            hi[1],
            at[2] + POSE_HEIGHT,
            half * r,
            POSE_PITCH * r,
            (rpy[2] + POSE_YAW) * r,
        ],
    ))
}

/// Everything a 6-D cover depends on, as text (the cache key).
pub fn pose_key(inst: &Instance, space: &PoseSpace, alpha: f64, pc: f64, r_min: f64) -> String {
    let mut k = format!("pose-6d\nradius {}\nbox", fmt(space.radius));
    for x in space.lo.iter().chain(&space.hi) {
        k.push(' ');
        k.push_str(&fmt(*x));
    }
    let (shape, _) = crate::world::parry_shape(&inst.object.shape);
    let b = shape.compute_local_aabb();
    k.push_str(&format!(
        "\nobject {:?} {} {} {}\nalpha {}\npc {}\nr_min {}\n",
        shape.shape_type(),
        fmt(b.half_extents().x),
        fmt(b.half_extents().y),
        fmt(b.half_extents().z),
        fmt(alpha),
        fmt(pc),
        fmt(r_min)
    ));
    obstacles_key(inst, &mut k);
    k
}

/// Builds the 6-D cover of `space` (no cache), its balls no smaller than `r_min`.
pub fn build_pose_cover(
    space: &PoseSpace,
    key: &str,
    alpha: f64,
    pc: f64,
    r_min: f64,
) -> Result<Vec<Ball>, sng::SngError> {
    let radius = sng::Radius {
        min: r_min,
        max: f64::INFINITY,
    };
    build(&|q| space.dist(q), &space.lo, &space.hi, key, alpha, pc, radius)
}

/// The 6-D plan toward `goal` (weighted coordinates), as [`plan`] does for the plane.
pub fn pose_plan(
    inst: &Instance,
    space: &PoseSpace,
    goal: [f64; 6],
    alpha: f64,
    pc: f64,
    r_min: f64,
    resources: &Resources,
) -> Result<Planned, PlanError> {
    let key = pose_key(inst, space, alpha, pc, r_min);
    plan_for(
        resources,
        &key,
        &goal,
        &|q| space.dist(q),
        &|| build_pose_cover(space, &key, alpha, pc, r_min),
        &|| PlanError::GoalPoseNotFree {
            at: [goal[0], goal[1], goal[2]],
        },
    )
}

/// The smallest clearance of the object along a planar path at its starting height and
/// orientation (m; 0 when a step between two points sweeps into an obstacle): the distance
/// at every point (parry `distance`) and a shape cast along every step (parry
/// `cast_shapes`, docs/simulation.md §6), so nothing between the samples is missed. This is
/// S0's "collision-free SNG path" check, run on the path k(x) drives the object along with
/// u_h = 0.
pub fn path_clearance(inst: &Instance, path: &[[f64; 2]]) -> f64 {
    use crate::math::{Pose, V3, quat_from_rpy, v3};
    use rapier3d_f64::parry::query::{self, ShapeCastOptions};
    let (shape, local) = crate::world::parry_shape(&inst.object.shape);
    let z = values(&inst.object.at)[2];
    let rot = quat_from_rpy(values(&inst.object.rotation));
    let obstacles = obstacle_shapes(inst);
    let pose = |p: [f64; 2]| Pose::from_parts(v3([p[0], p[1], z]), rot) * local;
    let mut best = f64::INFINITY;
    for (k, p) in path.iter().enumerate() {
        let at = pose(*p);
        for o in &obstacles {
            let d = query::distance(&at, shape.as_ref(), &o.pose, o.shape.as_ref()).map_or(0.0, |d| d.distance);
            best = best.min(d);
            if let Some(q) = path.get(k + 1) {
                let step = V3::new(q[0] - p[0], q[1] - p[1], 0.0);
                let hit = query::cast_shapes(
                    &at,
                    step,
                    shape.as_ref(),
                    &o.pose,
                    V3::ZERO,
                    o.shape.as_ref(),
                    ShapeCastOptions::with_max_time_of_impact(1.0),
                );
                if matches!(hit, Ok(Some(_))) {
                    best = best.min(0.0);
                }
            }
        }
    }
    best
}
