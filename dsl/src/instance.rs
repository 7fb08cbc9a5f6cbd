//! Concrete instances of a scenario family, and their YAML form.
//!
//! [`Scenario::nominal`] fixes every distribution at its nominal value;
//! [`Scenario::instantiate`] draws each from its own seeded stream. A parameter's stream is
//! ChaCha8 seeded with the instance seed mixed with a hash of the parameter's YAML path, so
//! adding a parameter elsewhere in the file does not change the draws of the others.
//! [`Instance::to_yaml`] writes the instance as a scenario file (every default resolved, SI
//! units); loading that file and taking its nominal instance gives the same instance.

use crate::model::*;
pub use crate::params::Slot;
use crate::params::{Block as _, Param as _};
use crate::raw::{self, Scalar};
use crate::units::Dim;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::ops::Deref;

/// A scenario whose every parameter is fixed: what the engine runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Instance {
    scenario: Scenario,
}

impl Deref for Instance {
    type Target = Scenario;
    fn deref(&self) -> &Scenario {
        &self.scenario
    }
}

/// A family parameter: its path and its distribution.
#[derive(Clone, Debug, PartialEq)]
pub enum Site {
    /// A scalar distribution.
    Num {
        /// YAML path, e.g. `partners.human.reaction_delay`.
        path: String,
        /// The distribution.
        dist: Dist,
        /// Its dimension.
        dim: Dim,
    },
    /// A `choice(…)` of names.
    Name {
        /// YAML path.
        path: String,
        /// The names.
        choices: Vec<String>,
    },
}

impl Site {
    /// The YAML path.
    pub fn path(&self) -> &str {
        match self {
            Site::Num { path, .. } | Site::Name { path, .. } => path,
        }
    }
}

/// A value chosen for a family parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A scalar (SI).
    Num(f64),
    /// A name.
    Name(String),
}

/// FNV-1a, 64 bit: a stable hash of a parameter path (no std hasher: its output may change
/// between Rust releases, and instance draws must not).
fn fnv1a(s: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in s.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The random stream of one parameter of one instance.
pub fn param_rng(seed: u64, path: &str) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed ^ fnv1a(path).rotate_left(17))
}

/// Draws from a distribution.
pub fn sample(d: &Dist, rng: &mut impl Rng) -> f64 {
    match d {
        Dist::Uniform { lo, hi } => lo + (hi - lo) * rng.random::<f64>(),
        Dist::Normal { mu, sigma } => {
            let n = rand_distr::Normal::new(*mu, *sigma).ok();
            for _ in 0..1000 {
                let x = match &n {
                    Some(n) => rng.sample(n),
                    None => *mu,
                };
                if (x - mu).abs() <= NORMAL_TRUNCATION * sigma {
                    return x;
                }
            }
            *mu
        }
        Dist::Choice(_) | Dist::Grid { .. } => d.discrete_value(rng.random_range(0..d.discrete_len().max(1))),
    }
}

impl Scenario {
    /// Visits every parameter with its YAML path: first every number, then every target
    /// name (the order of the family's sites, and so of the explorer's coordinates).
    pub fn visit_params(&mut self, f: &mut dyn FnMut(&str, Slot<'_>)) {
        self.walk(&mut |p, slot| {
            if let Slot::Num(_) = slot {
                f(p, slot)
            }
        });
        self.walk(&mut |p, slot| {
            if let Slot::Name(_) = slot {
                f(p, slot)
            }
        });
    }

    /// Every parameter in file order.
    fn walk(&mut self, f: &mut dyn FnMut(&str, Slot<'_>)) {
        f("duration", Slot::Num(&mut self.duration));
        f("rate", Slot::Num(&mut self.rate));
        self.environment.gravity.visit("environment.gravity", f);
        for (i, o) in self.environment.obstacles.iter_mut().enumerate() {
            let p = format!("environment.obstacles[{i}]");
            shape(f, &p, &mut o.shape);
            o.at.visit(&format!("{p}.at"), f);
            o.rotation.visit(&format!("{p}.rotation"), f);
        }
        for t in &mut self.environment.targets {
            t.at.visit(&format!("environment.targets.{}", t.name), f);
        }
        if let Some(t) = &mut self.teleop {
            // A teleoperation task's placeholders are not parameters (`Scenario::teleop`).
            t.visit("teleop", f);
            return;
        }
        let o = &mut self.object;
        shape(f, "object", &mut o.shape);
        f("object.mass", Slot::Num(&mut o.mass));
        o.at.visit("object.at", f);
        o.rotation.visit("object.rotation", f);
        for (k, g) in &mut o.grasps {
            g.visit(&format!("object.grasps.{k}"), f);
        }
        self.human.visit("partners.human", f);
        let r = &mut self.robot;
        let rp = "partners.robot";
        r.grasp.visit(&format!("{rp}.grasp"), f);
        r.base.visit(&format!("{rp}.base"), f);
        r.plant.visit(&format!("{rp}.plant"), f);
        r.limits.visit(&format!("{rp}.limits"), f);
        f(&format!("{rp}.sensor_rate"), Slot::Num(&mut r.sensor_rate));
        r.controller.visit(&format!("{rp}.controller"), f);
        for (i, e) in r.roles.iter_mut().enumerate() {
            f(&format!("{rp}.roles[{i}].at"), Slot::Num(&mut e.at));
        }
    }

    /// The family's parameters (every distribution), in a fixed order.
    pub fn sites(&self) -> Vec<Site> {
        let mut out = Vec::new();
        let mut copy = self.clone();
        copy.visit_params(&mut |path, slot| match slot {
            Slot::Num(n) => {
                if let Param::Dist(d) = &n.param {
                    out.push(Site::Num {
                        path: path.to_string(),
                        dist: d.clone(),
                        dim: n.dim,
                    });
                }
            }
            Slot::Name(n) => {
                if let NameParam::Choice(c) = &n.param {
                    out.push(Site::Name {
                        path: path.to_string(),
                        choices: c.clone(),
                    });
                }
            }
        });
        out
    }

    /// The ticks of the family's longest run: its largest duration times its largest rate
    /// (a distribution's upper end; NaN when either is unbounded).
    pub fn most_ticks(&self) -> f64 {
        let most = |n: &crate::model::Num| match &n.param {
            crate::model::Param::Fixed(v) => *v,
            crate::model::Param::Dist(d) => d.support().1,
        };
        most(&self.duration) * most(&self.rate)
    }

    /// Whether the scenario has any distribution (is a family).
    pub fn is_family(&self) -> bool {
        !self.sites().is_empty()
    }

    /// The nominal instance: every distribution at its nominal value; seed from the file.
    pub fn nominal(&self) -> Instance {
        self.fix(self.seed, &mut |_, slot| match slot {
            Slot::Num(n) => Value::Num(n.value()),
            Slot::Name(n) => Value::Name(n.value().to_string()),
        })
    }

    /// The values `seed` draws for the family's parameters: each site from its own stream
    /// (ChaCha8 seeded by the seed and the site's path), so a parameter path shared by several
    /// files gets the same value from the same seed in each (a simulated subject).
    pub fn draw(&self, seed: u64) -> BTreeMap<String, Value> {
        self.sites()
            .into_iter()
            .map(|site| {
                let mut rng = param_rng(seed, site.path());
                let v = match &site {
                    Site::Num { dist, .. } => Value::Num(sample(dist, &mut rng)),
                    Site::Name { choices, .. } => Value::Name(choices[rng.random_range(0..choices.len())].clone()),
                };
                (site.path().to_string(), v)
            })
            .collect()
    }

    /// The parameter values of simulated subject `s` (0-based) of a study seeded `seed`: one
    /// [`Scenario::draw`] whose seed mixes the two, so that a subject has the same values in
    /// every scenario that shares a parameter's path — the same person under every
    /// condition of a within-subject study (S0's and S3's), and in S3's training scenarios.
    pub fn draw_subject(&self, seed: u64, s: usize) -> BTreeMap<String, Value> {
        self.draw(seed.wrapping_mul(1_000_003).wrapping_add(s as u64 + 1))
    }

    /// The instance drawn with `seed` (which also seeds the run's random streams).
    pub fn instantiate(&self, seed: u64) -> Instance {
        self.instantiate_with(seed, &self.draw(seed))
    }

    /// The instance with these values for the given paths (others nominal), run with `seed`.
    /// Values for unknown paths are ignored; the explorer builds them from [`Scenario::sites`].
    pub fn instantiate_with(&self, seed: u64, values: &BTreeMap<String, Value>) -> Instance {
        self.fix(seed, &mut |path, slot| match (values.get(path), slot) {
            (Some(Value::Num(v)), Slot::Num(_)) => Value::Num(*v),
            (Some(Value::Name(v)), Slot::Name(_)) => Value::Name(v.clone()),
            (_, Slot::Num(n)) => Value::Num(n.value()),
            (_, Slot::Name(n)) => Value::Name(n.value().to_string()),
        })
    }

    fn fix(&self, seed: u64, choose: &mut dyn FnMut(&str, &Slot<'_>) -> Value) -> Instance {
        let mut s = self.clone();
        s.seed = seed;
        s.visit_params(&mut |path, slot| {
            let v = choose(path, &slot);
            match (slot, v) {
                (Slot::Num(n), Value::Num(v)) => n.param = Param::Fixed(v),
                (Slot::Name(n), Value::Name(v)) => n.param = NameParam::Fixed(v),
                _ => {}
            }
        });
        Instance { scenario: s }
    }
}

fn shape(f: &mut dyn FnMut(&str, Slot<'_>), p: &str, s: &mut Shape) {
    match s {
        Shape::Box(v) => v.visit(&format!("{p}.box"), f),
        Shape::Sphere(r) => f(&format!("{p}.sphere"), Slot::Num(r)),
        Shape::Cylinder { radius, height } => {
            f(&format!("{p}.cylinder.radius"), Slot::Num(radius));
            f(&format!("{p}.cylinder.height"), Slot::Num(height));
        }
        Shape::Capsule { radius, height } => {
            f(&format!("{p}.capsule.radius"), Slot::Num(radius));
            f(&format!("{p}.capsule.height"), Slot::Num(height));
        }
    }
}

// ---- writing an instance back as YAML ----

fn sc(n: &Num) -> Scalar {
    crate::params::kinds::scalar(n)
}
fn sv(v: &Vec3) -> raw::Vec3 {
    crate::params::kinds::vector(v)
}
fn round(radius: &Num, height: &Num) -> raw::RawRound {
    raw::RawRound {
        radius: sc(radius),
        height: sc(height),
    }
}
type RawShape = (
    Option<raw::Vec3>,
    Option<Scalar>,
    Option<raw::RawRound>,
    Option<raw::RawRound>,
);
fn raw_shape(s: &Shape) -> RawShape {
    match s {
        Shape::Box(v) => (Some(sv(v)), None, None, None),
        Shape::Sphere(r) => (None, Some(sc(r)), None, None),
        Shape::Cylinder { radius, height } => (None, None, Some(round(radius, height)), None),
        Shape::Capsule { radius, height } => (None, None, None, Some(round(radius, height))),
    }
}

impl Instance {
    /// The same instance without the human's `i`-th intent event (the explorer's schedule
    /// shrinking); `None` for the first event, which every schedule needs, or an `i` past
    /// the end. Later `after:` events then count from the event before the removed one.
    pub fn without_intent(&self, i: usize) -> Option<Instance> {
        if i == 0 || i >= self.scenario.human.intent.len() {
            return None;
        }
        let mut s = self.scenario.clone();
        s.human.intent.remove(i);
        Some(Instance { scenario: s })
    }

    /// The scenario this instance is.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The instance as a raw scenario (every default written out, SI units).
    pub fn to_raw(&self) -> raw::RawScenario {
        let s = &self.scenario;
        let obstacles = s
            .environment
            .obstacles
            .iter()
            .map(|o| {
                let (box_, sphere, cylinder, capsule) = raw_shape(&o.shape);
                raw::RawObstacle {
                    name: o.name.clone(),
                    box_,
                    sphere,
                    cylinder,
                    capsule,
                    at: sv(&o.at),
                    rotation: Some(sv(&o.rotation)),
                }
            })
            .collect();
        let targets = s
            .environment
            .targets
            .iter()
            .map(|t| (t.name.clone(), sv(&t.at)))
            .collect();
        let (box_, sphere, cylinder, capsule) = raw_shape(&s.object.shape);
        let object = raw::RawObject {
            box_,
            sphere,
            cylinder,
            capsule,
            mass: sc(&s.object.mass),
            at: sv(&s.object.at),
            rotation: Some(sv(&s.object.rotation)),
            grasps: s.object.grasps.iter().map(|(k, v)| (k.clone(), sv(v))).collect(),
        };
        let human = s.human.write_block();
        let r = &s.robot;
        use crate::model::{BASE, LIMITS, ROBOT_GRASP, SENSOR_RATE};
        let robot = raw::RawRobot {
            model: match &r.model {
                RobotModel::Urdf(u) => raw::RawRobotModel::Urdf(raw::RawUrdf {
                    urdf: u.path.clone(),
                    ee_link: u.ee_link.clone(),
                    sha256: Some(u.sha256.clone()),
                    mesh_sha256: (!u.meshes.is_empty())
                        .then(|| u.meshes.iter().map(|m| (m.uri.clone(), m.sha256.clone())).collect()),
                }),
                m => raw::RawRobotModel::Named(m.name().into()),
            },
            grasp: r
                .grasp
                .write(&ROBOT_GRASP)
                .unwrap_or(raw::RawGrasp::Named(String::new())),
            base: r.base.write(&BASE),
            plant: Some(r.plant.write()),
            limits: r.limits.write(&LIMITS),
            sensor_rate: r.sensor_rate.write(&SENSOR_RATE),
            controller: r.controller.write(),
            roles: r
                .roles
                .iter()
                .map(|e| raw::RawRole {
                    at: sc(&e.at),
                    role: crate::signals::ROLES[e.role.index() as usize].into(),
                })
                .collect(),
        };
        let prop = |p: &Property| p.raw.clone();
        raw::RawScenario {
            scenario: s.id.clone(),
            description: s.description.clone(),
            include: Vec::new(),
            duration: sc(&s.duration),
            rate: Some(sc(&s.rate)),
            seed: Some(s.seed),
            trials: (s.trials.count != 1).then_some(s.trials.count),
            training_trials: (s.trials.training != 0).then_some(s.trials.training),
            environment: raw::RawEnvironment {
                gravity: Some(sv(&s.environment.gravity)),
                obstacles,
                targets,
            },
            object: s.teleop.is_none().then_some(object),
            partners: s.teleop.is_none().then_some(raw::RawPartners { human, robot }),
            teleop: s.teleop.as_ref().map(|t| t.write()),
            assume: s.assume.iter().map(prop).collect(),
            properties: s.properties.iter().map(prop).collect(),
        }
    }

    /// The instance as a scenario file.
    pub fn to_yaml(&self) -> String {
        serde_yaml::to_string(&self.to_raw())
            .unwrap_or_else(|e| format!("# internal error writing the instance: {e}\n"))
    }

    /// SHA-256 of [`Instance::to_yaml`], hex.
    pub fn sha256(&self) -> String {
        let digest = Sha256::digest(self.to_yaml().as_bytes());
        digest.iter().map(|b| format!("{b:02x}")).collect()
    }

    /// Number of control ticks the run takes (duration × rate, rounded).
    pub fn ticks(&self) -> u64 {
        (self.duration.value() * self.rate.value()).round() as u64
    }

    /// The control period in integer nanoseconds (the trace clock).
    pub fn dt_ns(&self) -> u64 {
        (1e9 / self.rate.value()).round() as u64
    }
}
