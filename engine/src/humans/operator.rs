//! S4's operator: a person who sorts objects into trays by colour through a haptic stylus,
//! watching the remote scene on a screen (docs/human-models.md §9).
//!
//! **Decisions.** The operator alone knows the colours; they sort the objects in their plan's
//! order, each into the first tray of its colour. Each object is a sequence of minimum-jerk
//! segments of the remote tool (Flash & Hogan 1985), planned from where the tool is when the
//! segment starts: approach (to a hover point above the object), descend (to the grasp
//! point), dwell and press "grasp", lift; then carry (above the tray), lower, release (the
//! button again), lift. Targets are *perceived*: each reach draws a fresh error from a normal
//! distribution per axis (a screen shows depth worse than the lateral directions), so a
//! manual grasp can miss. After lifting, an operator who sees the object left behind opens
//! the gripper, looks again and descends again; a dropped object is picked up from where it
//! lies. Segment durations follow the distance at a stated peak speed (T = 1.875·d/v_peak,
//! the minimum-jerk profile's peak), with trial-to-trial log-normal spread.
//!
//! **The hand on the stylus** is an impedance about the planned stylus path x_d:
//! F_hand = K(x_d − x) + D(ẋ_d − ẋ) + noise (an Ornstein–Uhlenbeck force). Under guidance
//! toward the target the operator is heading for, the operator yields: the plan shifts toward
//! where the stylus is led, o ← o + (T/τ_y)(x − x_d − o), x_d ← x_d + o, so a persistent pull
//! moves the plan, not only the stylus [DECISION: an operator who accepts guidance stops
//! resisting it; Abbink, Mulder & Boer 2012 describe haptic shared control as the human
//! relaxing into the guidance they agree with]. Guidance toward anything else is resisted
//! (no yielding), which is what the break rule of docs/algorithms.md §8.5 detects.
//!
//! **A change of mind** (the intent timeline): at a stated time the operator turns to another
//! object, if they are reaching for one and not holding it.

use super::minjerk::MinJerk;
use super::noise::OrnsteinUhlenbeck;
use super::variability::time_factor;
use crate::math::V3;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// The operator's parameters (docs/human-models.md §9 gives their sources).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OperatorParams {
    /// Hand stiffness on the stylus (N/m).
    pub stiffness: f64,
    /// Hand damping (N·s/m).
    pub damping: f64,
    /// Peak speed of the remote tool in a reach (m/s).
    pub peak_speed: f64,
    /// Log-normal spread of segment durations (≈ coefficient of variation).
    pub time_spread: f64,
    /// Perception error σ per remote axis (m): x, y lateral, z depth-like height.
    pub perception: V3,
    /// Hover height above a grasp or place point (m).
    pub hover: f64,
    /// How long the operator waits at a grasp or release before pressing (s).
    pub dwell: f64,
    /// τ_y: how fast the operator yields to guidance they agree with (s; infinite: never).
    pub yield_time: f64,
    /// Force noise σ (N) and its correlation time (s).
    pub noise: (f64, f64),
}

/// The defaults of docs/human-models.md §9.
pub const OPERATOR: OperatorParams = OperatorParams {
    stiffness: 300.0,
    damping: 5.0,
    peak_speed: 0.25,
    time_spread: 0.10,
    perception: V3::new(0.008, 0.008, 0.012),
    hover: 0.08,
    dwell: 0.3,
    yield_time: 0.5,
    noise: (0.05, 0.1),
};

/// What the operator sees of the remote scene this tick.
#[derive(Clone, Copy, Debug)]
pub struct View<'a> {
    /// The remote tool's grasp point (m).
    pub tool: V3,
    /// Each object's centre (m).
    pub items: &'a [V3],
    /// Each object's height (m): where its grasp point is below its top.
    pub heights: &'a [f64],
    /// The held object.
    pub held: Option<usize>,
    /// Objects resting in a tray.
    pub placed: &'a [bool],
    /// Each tray's floor centre (m).
    pub trays: &'a [V3],
    /// Each tray's inner length, width and wall height (m).
    pub tray_sizes: &'a [V3],
}

/// Where in tray `j` the operator sets object `k` down: of the tray's centre and its four
/// quadrants' centres, the one farthest from every other object already over the tray
/// [DECISION: a person puts a cube beside the ones in a tray, not on them; the first goes to
/// the centre].
pub fn free_spot(view: &View, j: usize, k: usize) -> V3 {
    let (c, size) = (view.trays[j], view.tray_sizes.get(j).copied().unwrap_or(V3::ZERO));
    let inside: Vec<V3> = view
        .items
        .iter()
        .enumerate()
        .filter(|(i, p)| *i != k && (p.x - c.x).abs() <= size.x / 2.0 && (p.y - c.y).abs() <= size.y / 2.0)
        .map(|(_, p)| *p)
        .collect();
    let (qx, qy) = (size.x / 4.0, size.y / 4.0);
    let spots = [
        V3::new(0.0, 0.0, 0.0),
        V3::new(qx, qy, 0.0),
        V3::new(qx, -qy, 0.0),
        V3::new(-qx, qy, 0.0),
        V3::new(-qx, -qy, 0.0),
    ];
    let clearance = |s: &V3| {
        let p = c + *s;
        inside
            .iter()
            .map(|q| (q.x - p.x).hypot(q.y - p.y))
            .fold(f64::INFINITY, f64::min)
    };
    let mut best = spots[0];
    for s in &spots[1..] {
        // Strictly farther only, so an empty tray's spot is its centre.
        if clearance(s) > clearance(&best) {
            best = *s;
        }
    }
    c + best
}

/// The stylus in the operator's hand this tick.
#[derive(Clone, Copy)]
pub struct Handle<'a> {
    /// Tip position (m, device frame).
    pub x: V3,
    /// Tip velocity (m/s).
    pub v: V3,
    /// A remote point's stylus position.
    pub to_stylus: &'a dyn Fn(V3) -> V3,
    /// Metres of remote motion per metre of stylus motion.
    pub scale: f64,
}

/// What the operator does with the button this tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Button {
    /// Close the gripper.
    Close,
    /// Open it.
    Open,
}

/// What the operator is heading for (the ids of `crate::controllers::guidance`: objects
/// 0..n, then trays n..n + m).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Goal {
    /// Object k.
    Object(usize),
    /// Tray j, carrying object k.
    Tray(usize, usize),
    /// Done.
    Idle,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Step {
    Approach,
    Descend,
    Grasp,
    Lift,
    Carry,
    Lower,
    Release,
    Leave,
    Done,
}

/// The simulated operator.
#[derive(Clone, Debug)]
pub struct Operator {
    params: OperatorParams,
    /// Sorting plan: (object, its tray) in order.
    plan: Vec<(usize, usize)>,
    /// Changes of mind: (time, object to turn to).
    changes: Vec<(f64, usize)>,
    next_change: usize,
    current: usize,
    step: Step,
    segment: MinJerk,
    /// The segment's goal (remote, as perceived).
    target: V3,
    until: f64,
    offset: V3,
    noise: OrnsteinUhlenbeck,
    rng: ChaCha8Rng,
    pressed: Option<Button>,
    changed: bool,
    /// Whether the current object was in the gripper, and in a tray, when last seen.
    holding: bool,
    placed: bool,
    dt: f64,
}

impl Operator {
    /// An operator with a sorting `plan` ((object, tray) pairs, in order) and changes of mind,
    /// starting at rest with the tool at `tool` at time 0; `rng` is the operator's own stream.
    pub fn new(
        params: OperatorParams,
        plan: Vec<(usize, usize)>,
        changes: Vec<(f64, usize)>,
        tool: V3,
        dt: f64,
        rng: ChaCha8Rng,
    ) -> Operator {
        let mut changes = changes;
        changes.sort_by(|a, b| a.0.total_cmp(&b.0));
        Operator {
            noise: OrnsteinUhlenbeck::new(params.noise.0, params.noise.1.max(1e-6), dt),
            params,
            plan,
            changes,
            next_change: 0,
            current: 0,
            step: Step::Approach,
            segment: MinJerk::hold(tool, 0.0),
            target: tool,
            until: 0.0,
            offset: V3::ZERO,
            rng,
            pressed: None,
            changed: false,
            holding: false,
            placed: false,
            dt,
        }
    }

    /// What the operator is heading for now: lifting an object they hold, its tray; leaving
    /// an object resting in its tray, the next object [DECISION: what they move the stylus
    /// toward once the lift or the leave is over, which is what guidance toward it agrees
    /// with].
    pub fn goal(&self) -> Goal {
        match (self.step, self.plan.get(self.current)) {
            (Step::Done, _) | (_, None) => Goal::Idle,
            (Step::Lift, Some(&(k, j))) if self.holding => Goal::Tray(j, k),
            (Step::Approach | Step::Descend | Step::Grasp | Step::Lift, Some(&(k, _))) => Goal::Object(k),
            (Step::Leave, Some(_)) if self.placed => match self.plan.get(self.current + 1) {
                Some(&(k2, _)) => Goal::Object(k2),
                None => Goal::Idle,
            },
            (_, Some(&(k, j))) => Goal::Tray(j, k),
        }
    }

    /// Whether a change of mind fired this tick.
    pub fn changed(&self) -> bool {
        self.changed
    }

    /// Whether every object of the plan has been placed.
    pub fn done(&self) -> bool {
        self.step == Step::Done
    }

    /// The planned remote tool position now (m), with the yielded offset.
    pub fn planned(&self, t: f64) -> V3 {
        self.segment.at(t).0 + self.offset
    }

    fn perceive(&mut self, p: V3) -> V3 {
        let s = self.params.perception;
        let mut e = V3::ZERO;
        for a in 0..3 {
            let xi: f64 = self.rng.sample(StandardNormal);
            e[a] = s[a] * xi;
        }
        p + e
    }

    fn start(&mut self, t: f64, from: V3, to: V3) {
        let d = (to - from).length();
        let nominal = (1.875 * d / self.params.peak_speed.max(1e-6)).max(0.2);
        let duration = nominal * time_factor(&mut self.rng, self.params.time_spread);
        // The new segment starts where the tool is: the yielded offset is spent.
        self.offset = V3::ZERO;
        self.segment = MinJerk::new(from, to, t, duration);
        self.target = to;
        self.until = t + duration;
    }

    /// Moves on to the next segment when this one is over, setting the button press of this
    /// tick (`pressed`) when the step ends with one.
    fn advance(&mut self, t: f64, view: &View) {
        self.pressed = None;
        let Some(&(k, j)) = self.plan.get(self.current) else {
            self.step = Step::Done;
            return;
        };
        self.holding = view.held == Some(k);
        self.placed = view.placed.get(k) == Some(&true);
        if t < self.until {
            return;
        }
        let hover = V3::Z * self.params.hover;
        let here = view.tool;
        let grasp_point = |view: &View, k: usize| view.items[k];
        match self.step {
            Step::Approach => {
                // Arrived above the object: look again and descend onto it.
                let to = self.perceive(grasp_point(view, k));
                self.step = Step::Descend;
                self.start(t, here, to);
            }
            Step::Descend => {
                self.step = Step::Grasp;
                self.until = t + self.params.dwell;
            }
            Step::Grasp => {
                self.pressed = Some(Button::Close);
                self.step = Step::Lift;
                self.start(t, here, here + hover);
            }
            Step::Lift => {
                if view.held == Some(k) {
                    let to = self.perceive(free_spot(view, j, k)) + hover;
                    self.step = Step::Carry;
                    self.start(t, here, to);
                } else {
                    // The object stayed behind: open, look again, go back down.
                    self.pressed = Some(Button::Open);
                    let to = self.perceive(grasp_point(view, k)) + hover;
                    self.step = Step::Approach;
                    self.start(t, here, to);
                }
            }
            Step::Carry => {
                let floor = view.trays[j].z;
                let half = view.heights[k] / 2.0;
                // Lower until the object's bottom is a centimetre above the tray's floor.
                let to = V3::new(here.x, here.y, floor + half + 0.01);
                self.step = Step::Lower;
                self.start(t, here, to);
            }
            Step::Lower => {
                self.step = Step::Release;
                self.until = t + self.params.dwell;
            }
            Step::Release => {
                self.pressed = Some(Button::Open);
                self.step = Step::Leave;
                self.start(t, here, here + hover);
            }
            Step::Leave => {
                if view.placed[k] || view.held == Some(k) {
                    // Placed — or, should the release not have freed it, still in the
                    // gripper: either way the operator moves on to the next object;
                    // `remote.sorted` and `remote.dropped` show what became of this one.
                    self.current += 1;
                } else {
                    // Dropped short of the tray: pick it up again where it lies.
                }
                match self.plan.get(self.current) {
                    Some(&(k2, _)) => {
                        let to = self.perceive(grasp_point(view, k2)) + hover;
                        self.step = Step::Approach;
                        self.start(t, here, to);
                    }
                    None => {
                        self.step = Step::Done;
                        self.segment = MinJerk::hold(here, t);
                        self.offset = V3::ZERO;
                    }
                }
            }
            Step::Done => {}
        }
    }

    /// A change of mind due now turns a reach to another unplaced object.
    fn change_mind(&mut self, t: f64, view: &View) {
        self.changed = false;
        while let Some(&(at, k)) = self.changes.get(self.next_change) {
            if at > t {
                break;
            }
            self.next_change += 1;
            let reaching = matches!(self.step, Step::Approach | Step::Descend | Step::Grasp);
            let Some(pos) = self.plan.iter().position(|(o, _)| *o == k) else {
                continue;
            };
            if !reaching || view.held.is_some() || pos <= self.current || view.placed.get(k) == Some(&true) {
                continue;
            }
            // Bring the new object forward in the plan and head for it (a change to the
            // object already being reached, or one placed or passed, changes nothing).
            let entry = self.plan.remove(pos);
            self.plan.insert(self.current, entry);
            let to = self.perceive(view.items[k]) + V3::Z * self.params.hover;
            self.step = Step::Approach;
            self.start(t, view.tool, to);
            self.changed = true;
        }
    }

    /// One tick at time `t`: the hand force on the stylus (N, stylus frame) and a button
    /// press; `agreeing` says the guidance now pulls toward this operator's own goal.
    pub fn step(&mut self, t: f64, stylus: &Handle, view: &View, agreeing: bool) -> (V3, Option<Button>) {
        let (x, v, scale) = (stylus.x, stylus.v, stylus.scale);
        let to_stylus = stylus.to_stylus;
        self.change_mind(t, view);
        self.advance(t, view);
        let (p, pv) = self.segment.at(t);
        let dt_yield = if self.params.yield_time.is_finite() && self.params.yield_time > 0.0 {
            1.0 / self.params.yield_time
        } else {
            0.0
        };
        if agreeing && dt_yield > 0.0 && self.step != Step::Done {
            // Remote-frame offset toward where the stylus is (one tick of the yield).
            let led = (x - to_stylus(p + self.offset)) * scale;
            self.offset += led * (dt_yield * self.dt).min(1.0);
        }
        let xd = to_stylus(p + self.offset);
        let vd = pv / scale;
        let k = self.params.stiffness;
        let d = self.params.damping;
        let noise = self.noise.step(&mut self.rng);
        ((xd - x) * k + (vd - v) * d + noise, self.pressed)
    }
}
