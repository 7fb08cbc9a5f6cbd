//! Free-space distance oracles for the SNG planner, from a scenario's obstacles through
//! parry queries (docs/algorithms.md §1.1 and §1.5, docs/simulation.md §6).
//!
//! - [`PointSpace`]: a point object moving in the horizontal plane at a fixed height (S0's
//!   2-DoF maze): `dist(x, y)` is the signed distance from the point to the nearest obstacle
//!   (negative inside), or to the sampling box's walls, whichever is nearer.
//! - [`PlanarBodySpace`]: a rigid object's planar pose (x, y, θ) in coordinates
//!   (x, y, a_r·θ), a_r the object's largest radius: a pose change of weighted length ℓ
//!   moves no point of the object by more than |Δp| + a_r|Δθ| ≤ √2·ℓ, so the C-space radius is
//!   the workspace clearance divided by √2 (the shrink of LaValle eq. 8.53), and every pose
//!   in a ball of that radius is collision-free.
//! - [`PoseSpace`]: a rigid object's full pose (x, y, z, roll, pitch, yaw) in coordinates
//!   (x, y, z, a_r·roll, a_r·pitch, a_r·yaw) (S0 §V's 6-D case, docs/algorithms.md §1.1's
//!   [DECISION] weight a_r). With R = Rz(yaw)·Ry(pitch)·Rx(roll) and a bi-invariant metric on
//!   rotations, the angle between two orientations is at most |Δroll| + |Δpitch| + |Δyaw|
//!   ≤ √3·|Δθ| (one factor changed at a time), and a rotation by φ moves a point at radius
//!   ρ ≤ a_r by at most ρφ; so a step of weighted length ℓ moves no point by more than
//!   |Δp| + √3·a_r|Δθ| ≤ 2ℓ (Cauchy–Schwarz), and the C-space radius is clearance / 2.

use crate::math::{Pose, Quat, V3};
use crate::world::{ObstacleShape, obstacle_shapes, parry_shape};
use dyad_dsl::Instance;
use rapier3d_f64::parry::query;
use rapier3d_f64::prelude::SharedShape;

fn walls(q: &[f64], lo: [f64; 2], hi: [f64; 2]) -> f64 {
    (q[0] - lo[0]).min(hi[0] - q[0]).min(q[1] - lo[1]).min(hi[1] - q[1])
}

/// A point moving in the plane z = `z` inside the box [lo, hi].
pub struct PointSpace {
    obstacles: Vec<ObstacleShape>,
    /// Height of the plane (m).
    pub z: f64,
    /// Lower corner of the sampling box (m).
    pub lo: [f64; 2],
    /// Upper corner (m).
    pub hi: [f64; 2],
}

impl PointSpace {
    /// The plane at the object's starting height, obstacles from the instance.
    pub fn new(inst: &Instance, lo: [f64; 2], hi: [f64; 2]) -> PointSpace {
        PointSpace {
            obstacles: obstacle_shapes(inst),
            z: inst.object.at[2].value(),
            lo,
            hi,
        }
    }

    /// Signed distance to the nearest obstacle or wall (m).
    pub fn dist(&self, q: &[f64]) -> f64 {
        let p = V3::new(q[0], q[1], self.z);
        let mut best = walls(q, self.lo, self.hi);
        for o in &self.obstacles {
            let proj = o.shape.project_point(&o.pose, p, false);
            let d = (proj.point - p).length();
            best = best.min(if proj.is_inside { -d } else { d });
        }
        best
    }
}

/// A rigid object's planar pose (x, y, a_r·θ) at height `z` inside the box [lo, hi].
pub struct PlanarBodySpace {
    obstacles: Vec<ObstacleShape>,
    shape: (SharedShape, Pose),
    /// Height (m).
    pub z: f64,
    /// The object's largest radius a_r (m): the weight of θ.
    pub radius: f64,
    /// Lower corner of the box for (x, y) (m).
    pub lo: [f64; 2],
    /// Upper corner (m).
    pub hi: [f64; 2],
}

impl PlanarBodySpace {
    /// The instance's object among its obstacles.
    pub fn new(inst: &Instance, lo: [f64; 2], hi: [f64; 2]) -> PlanarBodySpace {
        let shape = parry_shape(&inst.object.shape);
        let aabb = shape.0.compute_local_aabb();
        let radius = aabb.half_extents().length();
        PlanarBodySpace {
            obstacles: obstacle_shapes(inst),
            shape,
            z: inst.object.at[2].value(),
            radius,
            lo,
            hi,
        }
    }

    /// The object's world pose at configuration q = (x, y, a_r·θ).
    pub fn pose(&self, q: &[f64]) -> Pose {
        Pose::from_parts(V3::new(q[0], q[1], self.z), Quat::from_rotation_z(q[2] / self.radius)) * self.shape.1
    }

    /// Workspace clearance of the object at q (m; 0 when touching or penetrating — the planner
    /// only needs the sign and the free distance), the walls counting for the reference
    /// point only.
    pub fn clearance(&self, q: &[f64]) -> f64 {
        let pose = self.pose(q);
        let mut best = walls(q, self.lo, self.hi);
        for o in &self.obstacles {
            let d =
                query::distance(&pose, self.shape.0.as_ref(), &o.pose, o.shape.as_ref()).map_or(0.0, |d| d.distance);
            best = best.min(d);
        }
        best
    }

    /// The C-space radius at q: clearance / √2 (no point of the object moves further than
    /// the clearance inside a ball of this radius).
    pub fn dist(&self, q: &[f64]) -> f64 {
        self.clearance(q) / std::f64::consts::SQRT_2
    }
}

/// A rigid object's 6-D pose in weighted coordinates inside the box [lo, hi] (x, y, z,
/// a_r·roll, a_r·pitch, a_r·yaw); the box's x and y sides count as walls for the reference
/// point, its other sides do not bound the balls (a ball reaching past them is still
/// collision-free).
pub struct PoseSpace {
    obstacles: Vec<(ObstacleShape, rapier3d_f64::parry::bounding_volume::Aabb)>,
    shape: (SharedShape, Pose),
    /// The object's largest radius a_r (m): the weight of the angles.
    pub radius: f64,
    /// Lower corner of the sampling box (weighted coordinates).
    pub lo: [f64; 6],
    /// Upper corner.
    pub hi: [f64; 6],
}

impl PoseSpace {
    /// The instance's object among its obstacles; `lo`/`hi` in weighted coordinates.
    pub fn new(inst: &Instance, lo: [f64; 6], hi: [f64; 6]) -> PoseSpace {
        let shape = parry_shape(&inst.object.shape);
        PoseSpace {
            obstacles: obstacle_shapes(inst)
                .into_iter()
                .map(|o| {
                    let b = o.shape.compute_aabb(&o.pose);
                    (o, b)
                })
                .collect(),
            radius: body_radius(&shape),
            shape,
            lo,
            hi,
        }
    }

    /// The object's world pose at q.
    pub fn pose(&self, q: &[f64]) -> Pose {
        let r = self.radius;
        Pose::from_parts(
            V3::new(q[0], q[1], q[2]),
            crate::math::quat_from_rpy([q[3] / r, q[4] / r, q[5] / r]),
        ) * self.shape.1
    }

    /// Workspace clearance of the object at q (m; 0 when touching or penetrating), the x/y
    /// walls of the box counting for the reference point. Obstacles whose bounding box is
    /// farther from the object's bounding sphere than the nearest distance so far are
    /// skipped (that distance bounds theirs from below).
    pub fn clearance(&self, q: &[f64]) -> f64 {
        let pose = self.pose(q);
        let centre = V3::new(q[0], q[1], q[2]);
        let mut best = walls(q, [self.lo[0], self.lo[1]], [self.hi[0], self.hi[1]]);
        for (o, b) in &self.obstacles {
            let outside = (b.mins - centre).max(centre - b.maxs).max(V3::ZERO).length();
            if outside - self.radius >= best {
                continue;
            }
            let d =
                query::distance(&pose, self.shape.0.as_ref(), &o.pose, o.shape.as_ref()).map_or(0.0, |d| d.distance);
            best = best.min(d);
            if best <= 0.0 {
                return 0.0;
            }
        }
        best
    }

    /// The C-space radius at q: clearance / 2.
    pub fn dist(&self, q: &[f64]) -> f64 {
        self.clearance(q) / 2.0
    }

    /// An upper bound on how far any point of the object moves between q and p (m): the
    /// bound of the module docs, |Δp| + a_r(|Δroll| + |Δpitch| + |Δyaw|).
    pub fn sweep(&self, q: &[f64], p: &[f64]) -> f64 {
        let dp = ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) + (q[2] - p[2]).powi(2)).sqrt();
        dp + (3..6).map(|k| (q[k] - p[k]).abs()).sum::<f64>()
    }
}

/// The largest distance from the body frame's origin to a point of the shape (m), from its
/// local bounding box.
pub fn body_radius(shape: &(SharedShape, Pose)) -> f64 {
    let b = shape.0.compute_aabb(&shape.1);
    let far = b.mins.abs().max(b.maxs.abs());
    far.length()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planning::sng::{Plan, cover};
    use rand::{Rng, SeedableRng};

    fn inst(obstacles: &str, object: &str) -> Instance {
        let text = dyad_dsl::DEFAULT_SCENARIO
            .replace(
                "    - { name: table, box: [1.2 m, 1.4 m, 0.05 m], at: [0.35 m, 0, -0.025 m] }",
                obstacles,
            )
            .replace(
                "object: { box: [0.30 m, 0.25 m, 0.10 m], mass: 2.5 kg, at: [0.30 m, 0, 0.10 m] }",
                object,
            );
        dyad_dsl::load_str("t.yaml", &text).unwrap().scenario.nominal()
    }

    #[test]
    fn point_distances_by_hand() {
        // A 1 × 2 × 1 m box centred at (2, 0, 0.5); the point moves at z = 0.5.
        let i = inst(
            "    - { name: wall, box: [1 m, 2 m, 1 m], at: [2 m, 0, 0.5 m] }",
            "object: { box: [0.1 m, 0.1 m, 0.1 m], mass: 1 kg, at: [0, 0, 0.5 m] }",
        );
        let s = PointSpace::new(&i, [-5.0, -5.0], [5.0, 5.0]);
        assert!((s.dist(&[0.0, 0.0]) - 1.5).abs() < 1e-12); // to the face x = 1.5
        assert!((s.dist(&[0.0, 4.5]) - 0.5).abs() < 1e-12); // the wall y = 5 is nearer than the box
        assert!((s.dist(&[0.5, 2.0]) - 2f64.sqrt()).abs() < 1e-12); // to the corner (1.5, 1)
        assert!((s.dist(&[2.0, 0.0]) + 0.5).abs() < 1e-12); // inside: −0.5 to the nearest face
    }

    #[test]
    fn every_pose_in_a_planar_ball_is_collision_free() {
        // A 0.6 × 0.2 m board among two posts.
        let i = inst(
            "    - { name: a, box: [0.2 m, 0.2 m, 1 m], at: [0, 0.6 m, 0.5 m] }\n    - { name: b, box: [0.2 m, 0.2 m, 1 m], at: [0, -0.6 m, 0.5 m] }",
            "object: { box: [0.6 m, 0.2 m, 0.1 m], mass: 1 kg, at: [-1 m, 0, 0.5 m] }",
        );
        let s = PlanarBodySpace::new(&i, [-2.0, -2.0], [2.0, 2.0]);
        assert!((s.radius - (0.3f64.powi(2) + 0.1f64.powi(2) + 0.05f64.powi(2)).sqrt()).abs() < 1e-12);
        // At θ = 0 at (−1, 0) the board's end (x = −0.7) is 0.6 m from the posts' faces (x = −0.1)
        // in x and 0.4 m in y: the clearance is the corner distance.
        let expect = (0.6f64.powi(2) + 0.4f64.powi(2)).sqrt();
        assert!(
            (s.clearance(&[-1.0, 0.0, 0.0]) - expect).abs() < 1e-9,
            "{}",
            s.clearance(&[-1.0, 0.0, 0.0])
        );
        let d = |q: &[f64]| s.dist(q);
        let r = s.radius;
        let pi = std::f64::consts::PI;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let balls = cover(
            &d,
            &[-2.0, -2.0, -pi * r],
            &[2.0, 2.0, pi * r],
            0.9,
            0.9,
            crate::planning::sng::Radius::ANY,
            &mut rng,
        )
        .unwrap();
        assert!(!balls.is_empty());
        for b in balls.iter().take(200) {
            for _ in 0..20 {
                // A random configuration strictly inside the ball.
                let mut v: Vec<f64> = (0..3).map(|_| rng.random::<f64>() * 2.0 - 1.0).collect();
                let n = v.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-12);
                let scale = b.r * 0.999 * rng.random::<f64>() / n;
                for (k, x) in v.iter_mut().enumerate() {
                    *x = b.c[k] + *x * scale;
                }
                assert!(s.clearance(&v) > 0.0, "pose {v:?} inside ball {b:?} collides");
            }
        }
        // And the plan from the start reaches a pose past the posts.
        assert!(Plan::new(balls, &[1.0, 0.0, 0.0], &d).is_ok());
    }

    #[test]
    fn every_pose_in_a_6d_ball_is_collision_free() {
        // A 0.5 × 1.0 m board in front of a wall with a 0.8 m door: sampled poses inside the
        // cover's balls never touch the wall, and a pose in the doorway is free only tilted.
        let i = inst(
            "    - { name: s, box: [0.15 m, 2 m, 2.5 m], at: [0, -1.4 m, 1.25 m] }\n    - { name: n, box: [0.15 m, 2 m, 2.5 m], at: [0, 1.4 m, 1.25 m] }",
            "object: { box: [0.5 m, 1 m, 0.02 m], mass: 1 kg, at: [-1 m, 0, 1 m] }",
        );
        let r0 = (0.25f64.powi(2) + 0.5f64.powi(2) + 0.01f64.powi(2)).sqrt();
        let half = std::f64::consts::FRAC_PI_2 * r0;
        let s = PoseSpace::new(
            &i,
            [-2.0, -2.0, 0.9, -half, -0.2, -0.5],
            [2.0, 2.0, 1.1, half, 0.2, 0.5],
        );
        assert!((s.radius - r0).abs() < 1e-12);
        // Level in the doorway the 1 m side meets the jambs (0.4 m from the centre): collides;
        // rolled 60° its half-width is 0.5·cos 60° + 0.01·sin 60° = 0.2587 m: clear by
        // 0.4 − 0.2587 = 0.1413 m.
        assert_eq!(s.clearance(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]), 0.0);
        let tilted = s.clearance(&[0.0, 0.0, 1.0, r0 * 60f64.to_radians(), 0.0, 0.0]);
        let expect = 0.4 - 0.5 * 60f64.to_radians().cos() - 0.01 * 60f64.to_radians().sin();
        assert!((tilted - expect).abs() < 1e-9, "{tilted} vs {expect}");
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let d = |q: &[f64]| s.dist(q);
        let balls = crate::planning::sng::cover_parallel(
            &d,
            &s.lo,
            &s.hi,
            0.8,
            0.8,
            crate::planning::sng::Radius::ANY,
            &mut rng,
        )
        .unwrap();
        assert!(balls.len() > 100);
        for b in balls.iter().take(400) {
            for _ in 0..10 {
                let mut v: Vec<f64> = (0..6).map(|_| rng.random::<f64>() * 2.0 - 1.0).collect();
                let n = v.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-12);
                let scale = b.r * 0.999 * rng.random::<f64>() / n;
                for (k, x) in v.iter_mut().enumerate() {
                    *x = b.c[k] + *x * scale;
                }
                assert!(s.clearance(&v) > 0.0, "pose {v:?} inside ball {b:?} collides");
                // The sweep bound: no point moved further than the clearance allows.
                assert!(s.sweep(&b.c, &v) <= 2.0 * b.r + 1e-12);
            }
        }
    }
}
