//! `apf`: S3 condition C2, the hybrid artificial potential field toward a fixed target
//! (S3 eq. 2; docs/algorithms.md §8.1).
//!
//! With ρ_T = |Q − Q_T|, ρ_S = |Q − Q_S|, l = |Q_S − Q_T| (Q_S: the object position when the
//! trajectory was generated), the first matching case wins:
//! 1. ρ_T ≤ d_t: F = −ξ(Q − Q_T) (quadratic);
//! 2. d_t < ρ_T < l − d_s: F = −d_t ξ (Q − Q_T)/ρ_T (conic, magnitude d_t ξ);
//! 3. otherwise F = −d_t ξ m (Q − Q_T)/ρ_T, m = (d_s − ρ_S)/l + ρ_S/d_s clamped to
//!    [d_s/l, 1] (m = 1 when l ≤ d_s): the start ramp.
//!
//! Planar: positions are taken in the horizontal plane (S3's motions), F has no z part.
//! The role scale s multiplies F: 1 while proactive; after a switch to follower it falls
//! linearly to 0 over T_fade = 0.5 s (docs/algorithms.md §8.1). C2 is proactive throughout unless
//! `roles:` script otherwise.
//!
//! ```
//! use dyad_engine::controllers::apf::hybrid_apf;
//! use dyad_engine::math::V3;
//! // docs/algorithms.md §8.1: Q_S = (0,0), Q_T = (0.5,0), xi = 125, d_t = 0.08, d_s = 0.04.
//! let f = |x: f64| hybrid_apf(V3::new(x, 0.0, 0.0), V3::ZERO, V3::new(0.5, 0.0, 0.0), 125.0, 0.08, 0.04).x;
//! assert!((f(0.0) - 0.8).abs() < 1e-12);
//! assert!((f(0.02) - 5.4).abs() < 1e-12);
//! assert!((f(0.2) - 10.0).abs() < 1e-12);
//! assert!((f(0.47) - 3.75).abs() < 1e-12);
//! ```

use super::{Command, Controller, ControllerError, Observation};
use crate::math::{V3, v3};
use dyad_dsl::Instance;
use dyad_dsl::controllers::ApfParams;
use dyad_dsl::model::{Role, values};
use dyad_trace::Layout;

/// Fade-out time of the attractive force after a switch to follower (s).
pub const FADE: f64 = 0.5;

/// The hybrid APF force at Q (planar), docs/algorithms.md §8.1.
pub fn hybrid_apf(q: V3, q_start: V3, q_target: V3, xi: f64, d_t: f64, d_s: f64) -> V3 {
    let flat = |v: V3| V3::new(v.x, v.y, 0.0);
    let (q, qs, qt) = (flat(q), flat(q_start), flat(q_target));
    let rho_t = (q - qt).length();
    let rho_s = (q - qs).length();
    let l = (qs - qt).length();
    if rho_t <= d_t {
        return -(q - qt) * xi;
    }
    let dir = (q - qt) / rho_t;
    if rho_t < l - d_s {
        return -dir * (d_t * xi);
    }
    let m = if l <= d_s {
        1.0
    } else {
        ((d_s - rho_s) / l + rho_s / d_s).clamp(d_s / l, 1.0)
    };
    -dir * (d_t * xi * m)
}

/// Linear fade of the role scale s toward its role's value.
#[derive(Clone, Copy, Debug)]
pub struct RoleScale {
    /// Current scale in [0, 1].
    pub s: f64,
}

impl RoleScale {
    /// Advances one tick for a role.
    pub fn step(&mut self, role: Role, dt: f64, fade: f64) -> f64 {
        self.s = match role {
            Role::Proactive => 1.0,
            Role::Follower if fade <= 0.0 => 0.0,
            Role::Follower => (self.s - dt / fade).max(0.0),
        };
        self.s
    }
}

/// The fixed-target APF controller.
#[derive(Clone, Debug)]
pub struct Apf {
    target: V3,
    start: Option<V3>,
    xi: f64,
    d_t: f64,
    d_s: f64,
    scale: RoleScale,
    force: V3,
    cols: Option<(usize, usize)>,
}

impl Apf {
    /// The controller of an instance.
    pub fn new(inst: &Instance, p: &ApfParams, layout: &Layout) -> Result<Apf, ControllerError> {
        let name = p.target.value();
        let t = inst
            .environment
            .target(name)
            .ok_or_else(|| ControllerError::UndefinedTarget {
                what: "APF target",
                name: name.to_string(),
            })?;
        Ok(Apf {
            target: v3(values(&t.at)),
            start: None,
            xi: p.gain.value(),
            d_t: p.catchment.value(),
            d_s: p.start_ramp.value(),
            scale: RoleScale { s: 1.0 },
            force: V3::ZERO,
            cols: layout.get("robot.apf.force.x").zip(layout.get("robot.apf.scale")),
        })
    }
}

impl Controller for Apf {
    fn step(&mut self, obs: &Observation) -> Command {
        let start = *self.start.get_or_insert(obs.object);
        let role = obs.scripted.unwrap_or(Role::Proactive);
        let s = self.scale.step(role, obs.dt, FADE);
        self.force = hybrid_apf(obs.object, start, self.target, self.xi, self.d_t, self.d_s) * s;
        Command {
            force: self.force,
            torque: V3::ZERO,
            role,
            has_target: true,
            target: self.target,
            prediction: 0,
        }
    }

    fn publish(&self, row: &mut [f64]) {
        if let Some((f, s)) = self.cols {
            row[f] = self.force.x;
            row[f + 1] = self.force.y;
            row[f + 2] = self.force.z;
            row[s] = self.scale.s;
        }
    }
}
