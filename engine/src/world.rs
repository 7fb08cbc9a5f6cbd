//! The rapier world: z-up gravity, fixed obstacles, the object as a dynamic body.
//!
//! Parameters (docs/simulation.md §1): rapier 0.36 on f64 with `enhanced-determinism`;
//! gravity set to the instance's (rapier's default is −y); user forces persist until
//! `reset_forces`, so every tick resets and re-applies them; `length_unit` is 0.1 m because
//! the bodies are decimetre-sized, which makes the solver's allowed penetration 0.5 mm.
//! Cylinders and capsules stand along their body's z axis (parry's cylinder stands along y
//! and is rotated).

use crate::math::{Pose, Quat, V3, quat_from_rpy, v3};
use dyad_dsl::Instance;
use dyad_dsl::model::{Shape, values};
use rapier3d_f64::prelude::*;

/// Contact penetration the solver may leave (m), from `length_unit` × 0.005.
pub const ALLOWED_PENETRATION: f64 = 0.1 * 0.005;

/// A shape as parry sees it, with its offset from the body frame.
pub fn parry_shape(s: &Shape) -> (SharedShape, Pose) {
    match s {
        Shape::Box(v) => {
            let [x, y, z] = values(v);
            (SharedShape::cuboid(x / 2.0, y / 2.0, z / 2.0), Pose::IDENTITY)
        }
        Shape::Sphere(r) => (SharedShape::ball(r.value()), Pose::IDENTITY),
        Shape::Cylinder { radius, height } => (
            SharedShape::cylinder(height.value() / 2.0, radius.value()),
            Pose::from_parts(V3::ZERO, Quat::from_rotation_x(std::f64::consts::FRAC_PI_2)),
        ),
        Shape::Capsule { radius, height } => (
            SharedShape::capsule_z(height.value() / 2.0, radius.value()),
            Pose::IDENTITY,
        ),
    }
}

/// A fixed obstacle as the clearance queries see it.
pub struct ObstacleShape {
    /// Name.
    pub name: String,
    /// Shape.
    pub shape: SharedShape,
    /// World pose of the shape.
    pub pose: Pose,
}

/// The instance's obstacles as parry shapes at their world poses (the world's colliders and
/// the planner's free-space oracles are built from the same list).
pub fn obstacle_shapes(inst: &Instance) -> Vec<ObstacleShape> {
    inst.environment
        .obstacles
        .iter()
        .map(|o| {
            let (shape, local) = parry_shape(&o.shape);
            let pose = Pose::from_parts(v3(values(&o.at)), quat_from_rpy(values(&o.rotation))) * local;
            ObstacleShape {
                name: o.name.clone(),
                shape,
                pose,
            }
        })
        .collect()
}

/// The physics world of a run.
pub struct World {
    /// rapier's bundle.
    pub physics: PhysicsWorld,
    /// The object's body.
    pub object: RigidBodyHandle,
    /// The object's collider.
    pub object_collider: ColliderHandle,
    /// The object's shape and its offset in the body frame.
    pub object_shape: (SharedShape, Pose),
    /// The obstacles, for clearance.
    pub obstacles: Vec<ObstacleShape>,
    /// Their world bounding boxes (fixed), which bound the exact queries from below.
    obstacle_boxes: Vec<rapier3d_f64::parry::bounding_volume::Aabb>,
}

/// Distance between two boxes (0 when they overlap): a lower bound of the distance between
/// anything inside them.
fn box_distance(a: &rapier3d_f64::parry::bounding_volume::Aabb, b: &rapier3d_f64::parry::bounding_volume::Aabb) -> f64 {
    let gap = (a.mins - b.maxs).max(b.mins - a.maxs).max(V3::ZERO);
    gap.length()
}

impl World {
    /// Builds the world of an instance at its initial state.
    pub fn new(inst: &Instance, dt: f64) -> World {
        let mut physics = PhysicsWorld::new();
        physics.gravity = v3(values(&inst.environment.gravity));
        physics.integration_parameters.dt = dt;
        physics.integration_parameters.length_unit = 0.1;
        let obstacles = obstacle_shapes(inst);
        for o in &obstacles {
            physics.insert_collider(
                ColliderBuilder::new(o.shape.clone()).position(o.pose).friction(0.5),
                None,
            );
        }
        let ob = &inst.object;
        let body = RigidBodyBuilder::dynamic()
            .pose(Pose::from_parts(
                v3(values(&ob.at)),
                quat_from_rpy(values(&ob.rotation)),
            ))
            .can_sleep(false)
            .build();
        let object_shape = parry_shape(&ob.shape);
        let collider = ColliderBuilder::new(object_shape.0.clone())
            .position(object_shape.1)
            .mass(ob.mass.value())
            .friction(0.5);
        let (object, object_collider) = physics.insert(body, collider);
        let obstacle_boxes = obstacles.iter().map(|o| o.shape.compute_aabb(&o.pose)).collect();
        World {
            physics,
            object,
            object_collider,
            object_shape,
            obstacles,
            obstacle_boxes,
        }
    }

    /// The object's body.
    pub fn body(&self) -> &RigidBody {
        &self.physics.bodies[self.object]
    }

    /// Signed distance from the object to the nearest obstacle (negative = penetration),
    /// `+inf` when there are none. Obstacles whose bounding box is farther than the nearest
    /// distance found so far are skipped (the box distance bounds theirs from below), so
    /// the result is the same as querying every one.
    pub fn clearance(&self) -> f64 {
        let pose = *self.body().position() * self.object_shape.1;
        let shape = self.object_shape.0.as_ref();
        self.clearance_of(shape, &pose, &shape.compute_aabb(&pose), f64::INFINITY)
    }

    /// The smaller of `below` and the signed distance from `shape` at `pose` (world) to the
    /// nearest obstacle, as [`World::clearance`] measures the object's (an arm's links,
    /// `robot.clearance`, pass the smallest so far so that farther links cost one box test).
    /// `own` is a world box containing the shape: the tighter, the more obstacles it skips,
    /// but any containing box gives the same result.
    pub fn clearance_of(
        &self,
        shape: &dyn rapier3d_f64::parry::shape::Shape,
        pose: &Pose,
        own: &rapier3d_f64::parry::bounding_volume::Aabb,
        below: f64,
    ) -> f64 {
        let pose = *pose;
        let own = *own;
        let mut best = below;
        // The box-nearest obstacle first, so the bound prunes the rest.
        let first = (0..self.obstacles.len()).min_by(|a, b| {
            box_distance(&own, &self.obstacle_boxes[*a]).total_cmp(&box_distance(&own, &self.obstacle_boxes[*b]))
        });
        let order = first
            .into_iter()
            .chain((0..self.obstacles.len()).filter(move |i| Some(*i) != first));
        for i in order {
            let (o, b) = (&self.obstacles[i], &self.obstacle_boxes[i]);
            // A box gap bounds the distance from below; overlapping boxes (gap 0) may hide a
            // deeper penetration than the best so far, so they are always queried.
            let gap = box_distance(&own, b);
            if gap > 0.0 && gap >= best {
                continue;
            }
            let d = match rapier3d_f64::parry::query::distance(&pose, shape, &o.pose, o.shape.as_ref()) {
                Ok(d) => d.distance,
                Err(_) => continue,
            };
            let d = if d > 0.0 {
                d
            } else {
                match rapier3d_f64::parry::query::contact(&pose, shape, &o.pose, o.shape.as_ref(), 0.0) {
                    Ok(Some(c)) => c.dist.min(0.0),
                    _ => 0.0,
                }
            };
            best = best.min(d);
        }
        best
    }
}
