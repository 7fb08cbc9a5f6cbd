//! Concrete instances of a scenario family, and their YAML form.
//!
//! [`Scenario::nominal`] fixes every distribution at its nominal value;
//! [`Scenario::instantiate`] draws each from its own seeded stream. A parameter's stream is
//! ChaCha8 seeded with the instance seed mixed with a hash of the parameter's YAML path, so
//! adding a parameter elsewhere in the file does not change the draws of the others.
//! [`Instance::to_yaml`] writes the instance as a scenario file (every default resolved, SI
//! units); loading that file and taking its nominal instance gives the same instance.

use crate::controllers::{ApfParams, Controller, SngParams, ThmmParams};
use crate::model::*;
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

/// A parameter slot the visitor hands out.
pub enum Slot<'a> {
    /// A scalar.
    Num(&'a mut Num),
    /// A target name.
    Name(&'a mut Name),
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
    /// Visits every parameter with its YAML path.
    pub fn visit_params(&mut self, f: &mut dyn FnMut(&str, Slot<'_>)) {
        let mut n = |p: &str, x: &mut Num| f(p, Slot::Num(x));
        n("duration", &mut self.duration);
        n("rate", &mut self.rate);
        vec3(&mut n, "environment.gravity", &mut self.environment.gravity);
        for (i, o) in self.environment.obstacles.iter_mut().enumerate() {
            let p = format!("environment.obstacles[{i}]");
            shape(&mut n, &p, &mut o.shape);
            vec3(&mut n, &format!("{p}.at"), &mut o.at);
            vec3(&mut n, &format!("{p}.rotation"), &mut o.rotation);
        }
        for t in &mut self.environment.targets {
            vec3(&mut n, &format!("environment.targets.{}", t.name), &mut t.at);
        }
        let o = &mut self.object;
        shape(&mut n, "object", &mut o.shape);
        n("object.mass", &mut o.mass);
        vec3(&mut n, "object.at", &mut o.at);
        vec3(&mut n, "object.rotation", &mut o.rotation);
        for (k, g) in &mut o.grasps {
            vec3(&mut n, &format!("object.grasps.{k}"), g);
        }
        let h = &mut self.human;
        if h.grasp.name.is_none() {
            vec3(&mut n, "partners.human.grasp", &mut h.grasp.point);
        }
        n("partners.human.stiffness", &mut h.stiffness);
        n("partners.human.damping", &mut h.damping);
        n("partners.human.reaction_delay", &mut h.reaction_delay);
        n("partners.human.max_force", &mut h.max_force);
        n("partners.human.speed", &mut h.speed);
        n("partners.human.noise.force", &mut h.noise_force);
        n("partners.human.noise.time_constant", &mut h.noise_time);
        let mut names: Vec<(String, &mut Name)> = Vec::new();
        for (i, e) in h.intent.iter_mut().enumerate() {
            let p = format!("partners.human.intent[{i}]");
            match &mut e.trigger {
                Trigger::At(x) => n(&format!("{p}.at"), x),
                Trigger::After(x) => n(&format!("{p}.after"), x),
                Trigger::When { .. } => {}
            }
            match &mut e.action {
                Action::Goal(x) => names.push((format!("{p}.goal"), x)),
                Action::Park(x) => names.push((format!("{p}.park"), x)),
                _ => {}
            }
        }
        let r = &mut self.robot;
        let rp = "partners.robot";
        if r.grasp.name.is_none() {
            vec3(&mut n, &format!("{rp}.grasp"), &mut r.grasp.point);
        }
        vec3(&mut n, &format!("{rp}.base"), &mut r.base);
        match &mut r.plant {
            Plant::Admittance { gain, time_constant } => {
                n(&format!("{rp}.plant.gain"), gain);
                n(&format!("{rp}.plant.time_constant"), time_constant);
            }
            Plant::Virtual { mass, damping } => {
                n(&format!("{rp}.plant.mass"), mass);
                n(&format!("{rp}.plant.damping"), damping);
            }
        }
        n(&format!("{rp}.limits.velocity"), &mut r.limits.velocity);
        n(&format!("{rp}.limits.acceleration"), &mut r.limits.acceleration);
        n(&format!("{rp}.limits.workspace"), &mut r.limits.workspace);
        n(&format!("{rp}.limits.force"), &mut r.limits.force);
        n(&format!("{rp}.sensor_rate"), &mut r.sensor_rate);
        let cp = format!("{rp}.controller");
        let apf = |n: &mut dyn FnMut(&str, &mut Num), a: &mut ApfParams| {
            n(&format!("{cp}.gain"), &mut a.gain);
            n(&format!("{cp}.catchment"), &mut a.catchment);
            n(&format!("{cp}.start_ramp"), &mut a.start_ramp);
        };
        let sng = |n: &mut dyn FnMut(&str, &mut Num), p: &str, s: &mut SngParams| {
            n(&format!("{p}.alpha"), &mut s.alpha);
            n(&format!("{p}.confidence"), &mut s.confidence);
            n(&format!("{p}.speed"), &mut s.speed);
            n(&format!("{p}.gain"), &mut s.gain);
            n(&format!("{p}.max_force"), &mut s.max_force);
            n(&format!("{p}.min_radius"), &mut s.min_radius);
        };
        let thmm = |n: &mut dyn FnMut(&str, &mut Num), p: &str, t: &mut ThmmParams| {
            n(&format!("{p}.states"), &mut t.states);
            n(&format!("{p}.lookahead"), &mut t.lookahead);
            n(&format!("{p}.stiffness"), &mut t.stiffness);
            n(&format!("{p}.damping"), &mut t.damping);
        };
        match &mut r.controller {
            Controller::Passive => {}
            Controller::Apf(a) => {
                apf(&mut n, a);
                if let Some(t) = &mut a.target {
                    names.push((format!("{cp}.target"), t));
                }
            }
            Controller::ConflictResolver(c) => {
                apf(&mut n, &mut c.apf);
                n(&format!("{cp}.window"), &mut c.window);
                n(&format!("{cp}.settle_threshold"), &mut c.settle_threshold);
                n(&format!("{cp}.force_gate"), &mut c.force_gate);
                n(&format!("{cp}.workspace_radius"), &mut c.workspace_radius);
                if let Some(w) = &mut c.workspace_centre {
                    vec3(&mut n, &format!("{cp}.workspace_centre"), w);
                }
                n(&format!("{cp}.fade"), &mut c.fade);
                n(&format!("{cp}.vote_window"), &mut c.vote_window);
                n(&format!("{cp}.vote_hop"), &mut c.vote_hop);
            }
            Controller::Sng(s) => {
                sng(&mut n, &cp, s);
                names.push((format!("{cp}.goal"), &mut s.goal));
            }
            Controller::Thmm(t) => thmm(&mut n, &cp, t),
            Controller::PlanInit(fu) | Controller::Homotopy(fu) | Controller::Mcdm(fu) => {
                sng(&mut n, &format!("{cp}.sng"), &mut fu.sng);
                thmm(&mut n, &format!("{cp}.thmm"), &mut fu.thmm);
                names.push((format!("{cp}.sng.goal"), &mut fu.sng.goal));
            }
        }
        for (i, e) in r.roles.iter_mut().enumerate() {
            n(&format!("{rp}.roles[{i}].at"), &mut e.at);
        }
        for (p, x) in names {
            f(&p, Slot::Name(x));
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

fn vec3(n: &mut dyn FnMut(&str, &mut Num), p: &str, v: &mut Vec3) {
    for (i, x) in v.iter_mut().enumerate() {
        n(&format!("{p}[{i}]"), x);
    }
}

fn shape(n: &mut dyn FnMut(&str, &mut Num), p: &str, s: &mut Shape) {
    match s {
        Shape::Box(v) => vec3(n, &format!("{p}.box"), v),
        Shape::Sphere(r) => n(&format!("{p}.sphere"), r),
        Shape::Cylinder { radius, height } => {
            n(&format!("{p}.cylinder.radius"), radius);
            n(&format!("{p}.cylinder.height"), height);
        }
        Shape::Capsule { radius, height } => {
            n(&format!("{p}.capsule.radius"), radius);
            n(&format!("{p}.capsule.height"), height);
        }
    }
}

// ---- writing an instance back as YAML ----

fn sc(n: &Num) -> Scalar {
    let v = n.value();
    if n.dim == Dim::NONE {
        Scalar::Number(v)
    } else {
        Scalar::Text(format!("{v} {}", n.dim.si_unit()))
    }
}
fn sv(v: &Vec3) -> raw::Vec3 {
    [sc(&v[0]), sc(&v[1]), sc(&v[2])]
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
fn raw_grasp(g: &Grasp) -> raw::RawGrasp {
    match &g.name {
        Some(n) => raw::RawGrasp::Named(n.clone()),
        None => raw::RawGrasp::Point(sv(&g.point)),
    }
}
fn raw_sng(s: &SngParams) -> raw::RawSng {
    raw::RawSng {
        goal: s.goal.value().to_string(),
        // Written only when not the default, so instances of older files keep their bytes.
        space: (s.space != crate::controllers::SngSpace::Plane).then(|| s.space.as_str().to_string()),
        alpha: Some(sc(&s.alpha)),
        confidence: Some(sc(&s.confidence)),
        speed: Some(sc(&s.speed)),
        gain: Some(sc(&s.gain)),
        max_force: Some(sc(&s.max_force)),
        // Written only when set, so instances of older files keep their bytes.
        min_radius: (s.min_radius.param != crate::model::Param::Fixed(0.0)).then(|| sc(&s.min_radius)),
    }
}
fn raw_thmm(t: &ThmmParams) -> raw::RawThmm {
    raw::RawThmm {
        states: Some(sc(&t.states)),
        lookahead: Some(sc(&t.lookahead)),
        stiffness: Some(sc(&t.stiffness)),
        damping: Some(sc(&t.damping)),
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
        let h = &s.human;
        let intent = h
            .intent
            .iter()
            .map(|e| {
                let mut r = raw::RawIntent {
                    at: None,
                    when: None,
                    after: None,
                    goal: None,
                    park: None,
                    release: None,
                    hold: None,
                };
                match &e.trigger {
                    Trigger::At(x) => r.at = Some(sc(x)),
                    Trigger::After(x) => r.after = Some(sc(x)),
                    Trigger::When { source, .. } => r.when = Some(source.clone()),
                }
                match &e.action {
                    Action::Goal(n) => r.goal = Some(n.value().to_string()),
                    Action::Park(n) => r.park = Some(n.value().to_string()),
                    Action::Release => r.release = Some(true),
                    Action::Hold => r.hold = Some(true),
                }
                r
            })
            .collect();
        let human = raw::RawHuman {
            model: "intent-driven".into(),
            grasp: raw_grasp(&h.grasp),
            stiffness: Some(sc(&h.stiffness)),
            damping: Some(sc(&h.damping)),
            reaction_delay: Some(sc(&h.reaction_delay)),
            max_force: Some(sc(&h.max_force)),
            speed: Some(sc(&h.speed)),
            noise: Some(raw::RawNoise {
                force: Some(sc(&h.noise_force)),
                time_constant: Some(sc(&h.noise_time)),
            }),
            intent,
        };
        let r = &s.robot;
        let plant = match &r.plant {
            Plant::Admittance { gain, time_constant } => raw::RawPlant {
                mode: "admittance".into(),
                gain: Some(sc(gain)),
                time_constant: Some(sc(time_constant)),
                mass: None,
                damping: None,
            },
            Plant::Virtual { mass, damping } => raw::RawPlant {
                mode: "virtual".into(),
                gain: None,
                time_constant: None,
                mass: Some(sc(mass)),
                damping: Some(sc(damping)),
            },
        };
        let controller = match &r.controller {
            Controller::Passive => raw::RawController::Passive(raw::RawPassive {}),
            Controller::Apf(a) => raw::RawController::Apf(raw::RawApf {
                target: a.target.as_ref().map(|t| t.value().to_string()).unwrap_or_default(),
                gain: Some(sc(&a.gain)),
                catchment: Some(sc(&a.catchment)),
                start_ramp: Some(sc(&a.start_ramp)),
            }),
            Controller::ConflictResolver(c) => raw::RawController::ConflictResolver(raw::RawResolver {
                gain: Some(sc(&c.apf.gain)),
                catchment: Some(sc(&c.apf.catchment)),
                start_ramp: Some(sc(&c.apf.start_ramp)),
                window: Some(sc(&c.window)),
                settle_threshold: Some(sc(&c.settle_threshold)),
                force_gate: Some(sc(&c.force_gate)),
                workspace_radius: Some(sc(&c.workspace_radius)),
                workspace_centre: c.workspace_centre.as_ref().map(sv),
                fade: Some(sc(&c.fade)),
                vote_window: Some(sc(&c.vote_window)),
                vote_hop: Some(sc(&c.vote_hop)),
                model: c.model.as_ref().map(|m| m.path.clone()),
                model_sha256: c.model.as_ref().map(|m| m.sha256.clone()),
            }),
            Controller::Sng(x) => raw::RawController::Sng(raw_sng(x)),
            Controller::Thmm(t) => raw::RawController::Thmm(raw_thmm(t)),
            Controller::PlanInit(f) | Controller::Homotopy(f) | Controller::Mcdm(f) => {
                let fu = raw::RawFusion {
                    sng: raw_sng(&f.sng),
                    thmm: Some(raw_thmm(&f.thmm)),
                };
                match &r.controller {
                    Controller::PlanInit(_) => raw::RawController::PlanInit(fu),
                    Controller::Homotopy(_) => raw::RawController::Homotopy(fu),
                    _ => raw::RawController::Mcdm(fu),
                }
            }
        };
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
            grasp: raw_grasp(&r.grasp),
            base: Some(sv(&r.base)),
            plant: Some(plant),
            limits: Some(raw::RawLimits {
                velocity: Some(sc(&r.limits.velocity)),
                acceleration: Some(sc(&r.limits.acceleration)),
                workspace: Some(sc(&r.limits.workspace)),
                force: Some(sc(&r.limits.force)),
            }),
            sensor_rate: Some(sc(&r.sensor_rate)),
            controller,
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
            object,
            partners: raw::RawPartners { human, robot },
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
