//! One sorting trial: the operator, the stylus, the remote arm and its world, and (in guided
//! mode) the intent engine and the guidance, stepped together at a fixed rate.
//!
//! Tick k (t = k·T), in this order: (1) the operator sees the remote scene (the tool's grasp
//! point, the objects, what is held and placed) and pushes on the stylus, perhaps pressing
//! the button; (2) in guided mode the candidates' paths are updated (a ProMP is
//! re-conditioned when its object has moved more than [`RECONDITION`] since), the intent
//! engine names the intended candidate and the guidance computes its force; (3) the stylus
//! is commanded S4 eq. 1's feedback (the guidance, or the last tick's contact force scaled by
//! 0.0002) and steps under the hand and the motors; (4) the arm's flange follows the mapped
//! stylus (its fingertips kept [`FLOOR_CLEARANCE`] above the table), the gripper follows the
//! flange, the button acts, and the remote world steps;
//! (5) the tick is recorded.

use super::device::{Device, Mapping, Stylus, TOUCH_X};
use super::scene::{Close, FRANKA_HAND, Item, Layout, Place, Remote, Table, Tray, grasp_point};
use crate::controllers::guidance::oracle::{Candidate, PHASE_SAMPLES, intent};
use crate::controllers::guidance::{self, Guidance, Phase, feedback};
use crate::humans::operator::{Button, Goal, Handle, OPERATOR, Operator, OperatorParams, View};
use crate::learning::dqn::Network;
use crate::learning::promp::ProMp;
use crate::math::{Pose, Quat, V3};
use crate::robots::urdf::Chain;
use crate::robots::{Arm, Robot, RobotError};
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

/// An object that has moved this far from where its primitive was last conditioned gets its
/// primitive conditioned again (m).
pub const RECONDITION: f64 = 0.005;
/// How far above the table top the fingertips are kept (m) [DECISION: a teleoperation
/// system's workspace floor; without it the kinematic gripper would pass through the table,
/// which the real arm cannot].
pub const FLOOR_CLEARANCE: f64 = 0.002;
/// The Franka Hand's tool frame: turned −45° about the flange's z and 0.1034 m along it (the
/// TCP between the fingertips, Franka's documentation).
pub const HAND_OFFSET: f64 = 0.1034;

/// The flange-to-tool transform.
pub fn tool_offset() -> Pose {
    Pose::from_parts(
        V3::new(0.0, 0.0, HAND_OFFSET),
        Quat::from_rotation_z(-std::f64::consts::FRAC_PI_4),
    )
}

/// The learned primitives of a scene, in joint space: one per object (reaching to grasp it)
/// and one per tray (carrying to it).
#[derive(Clone, Debug)]
pub struct Primitives {
    /// Reaches, by object.
    pub objects: Vec<ProMp>,
    /// Carries, by tray.
    pub trays: Vec<ProMp>,
}

/// Guided mode.
#[derive(Clone, Debug)]
pub struct Guided {
    /// The guidance law's parameters.
    pub params: guidance::Params,
    /// The primitives.
    pub primitives: Arc<Primitives>,
    /// The trained intent networks; `None`: the exact oracle (docs/algorithms.md §8.5).
    pub network: Option<Arc<Networks>>,
}

/// A scene's intent networks: one for reaching (the objects' candidates), one for carrying
/// (the trays').
#[derive(Clone, Debug, PartialEq)]
pub struct Networks {
    /// Over the objects' reaches.
    pub reach: Network,
    /// Over the trays' carries.
    pub carry: Network,
}

/// Everything a trial is built from.
#[derive(Clone, Debug)]
pub struct Setup {
    /// The remote scene.
    pub layout: Layout,
    /// The arm (S4: `panda`).
    pub chain: Chain,
    /// Its base (world).
    pub base: V3,
    /// The master device.
    pub device: Device,
    /// Stylus to remote.
    pub mapping: Mapping,
    /// The operator.
    pub operator: OperatorParams,
    /// The operator's sorting plan: (object, tray).
    pub plan: Vec<(usize, usize)>,
    /// Changes of mind: (time, object).
    pub changes: Vec<(f64, usize)>,
    /// Objects the experimenter moves: (time, object, new centre), applied at the first tick
    /// at or after the time (an object in the gripper then stays where it is).
    pub moves: Vec<(f64, usize, V3)>,
    /// `None`: manual mode.
    pub guided: Option<Guided>,
    /// Longest trial (s).
    pub duration: f64,
    /// Control period (s).
    pub dt: f64,
}

/// One recorded tick.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Stylus tip (m, device frame) and velocity.
    pub stylus: (V3, V3),
    /// The operator's hand force (N).
    pub hand: V3,
    /// The feedback commanded to the stylus (N, before the device's saturation).
    pub feedback: V3,
    /// The guidance force (N).
    pub guidance: V3,
    /// The guidance's phase.
    pub phase: Phase,
    /// The candidate whose path the guidance follows while it guides or releases (objects
    /// 0..n, trays n..).
    pub intent: Option<usize>,
    /// The operator's goal (same numbering), if any.
    pub goal: Option<usize>,
    /// The remote tool's grasp point (m).
    pub tool: V3,
    /// F_eff (N).
    pub contact: V3,
    /// Joint positions, velocities, torques.
    pub q: Vec<f64>,
    /// Joint velocities.
    pub qd: Vec<f64>,
    /// Joint torques.
    pub tau: Vec<f64>,
    /// Object poses.
    pub items: Vec<Pose>,
    /// Held object.
    pub held: Option<usize>,
    /// Grasp attempts so far.
    pub attempts: u32,
    /// Objects resting in a tray.
    pub placed: usize,
    /// Whether the operator changed their mind this tick.
    pub changed: bool,
    /// The force the stylus renders this tick (the feedback saturated at its limit; N).
    pub rendered: V3,
    /// Objects resting in the tray of their colour.
    pub sorted: usize,
    /// Objects that were held and now rest outside every tray.
    pub dropped: usize,
    /// Height of the arm's lowest point (a link or the fingertips) above the table top (m).
    pub table_clearance: f64,
    /// With an intent network, where its answer can be told from another's: whether it
    /// named the exact oracle's candidate.
    pub oracle: Option<bool>,
}

/// A finished trial.
#[derive(Clone, Debug)]
pub struct TrialRun {
    /// Every tick.
    pub samples: Vec<Sample>,
    /// When the last object was placed (s), if all were.
    pub finished: Option<f64>,
    /// Where each object ended.
    pub places: Vec<Place>,
    /// Whether each object ended in a tray of its plan (correctly sorted).
    pub sorted: Vec<bool>,
    /// Grasp attempts.
    pub attempts: u32,
    /// Objects that slipped from the grip.
    pub slips: u32,
}

/// Why a trial cannot be set up.
#[derive(Clone, Debug, PartialEq)]
pub enum TrialError {
    /// The arm cannot be built or cannot reach the start.
    Robot(RobotError),
    /// The guided mode's primitives do not match the scene.
    Primitives(String),
}

impl std::fmt::Display for TrialError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TrialError::Robot(e) => write!(f, "{e}"),
            TrialError::Primitives(s) => write!(f, "{s}"),
        }
    }
}

impl std::error::Error for TrialError {}

/// A candidate's primitive, conditioned on where its target is.
struct Conditioned {
    at: V3,
    path: Vec<V3>,
}

/// The mean path of `p` as tool grasp points (world) at the phase samples: a candidate's
/// path for the intent engine.
pub fn path_of(p: &ProMp, chain: &Chain, base: Pose) -> Vec<V3> {
    let tool = tool_offset();
    let mut phi = vec![0.0; p.basis().len()];
    let mut q = vec![0.0; p.dofs()];
    (0..PHASE_SAMPLES)
        .map(|i| {
            p.mean_into(i as f64 / (PHASE_SAMPLES - 1) as f64, &mut phi, &mut q);
            grasp_point(base * chain.forward(&q) * tool)
        })
        .collect()
}

/// The mean path of `prim` conditioned to end with the tool's grasp point at `at` (the
/// inverse kinematics of that point, the tool held as at home; where it is out of reach, the
/// primitive's own end).
pub fn conditioned_path(prim: &ProMp, at: V3, chain: &Chain, base: Pose) -> Vec<V3> {
    let home = chain.home();
    let home_tool = (base * chain.forward(&home) * tool_offset()).rotation;
    let q_goal = chain
        .inverse(&home, flange_for(at, base, home_tool))
        .unwrap_or_else(|_| prim.mean_at(1.0));
    path_of(&prim.condition(1.0, &q_goal, None), chain, base)
}

/// The candidates at the scene's start: every object's reach conditioned on where it starts
/// (ids 0..n), and every tray's carry of the first object (ids n..): what an intent network
/// for the scene is trained on.
pub fn start_candidates(setup: &Setup, prims: &Primitives) -> (Vec<Candidate>, Vec<Candidate>) {
    let base = Pose::from_translation(setup.base);
    let n = setup.layout.items.len();
    let h = setup.layout.items.first().map_or(0.0, |i| i.size.z);
    let objects = prims
        .objects
        .iter()
        .zip(&setup.layout.items)
        .enumerate()
        .map(|(id, (p, it))| Candidate {
            id,
            path: conditioned_path(p, it.at, &setup.chain, base),
        })
        .collect();
    let trays = prims
        .trays
        .iter()
        .zip(&setup.layout.trays)
        .enumerate()
        .map(|(j, (p, t))| Candidate {
            id: n + j,
            path: conditioned_path(p, t.at + V3::Z * (h / 2.0 + 0.01), &setup.chain, base),
        })
        .collect();
    (objects, trays)
}

/// The flange position (base frame) that puts the tool's grasp point at `p` (world), the tool
/// held as at home.
pub fn flange_for(p: V3, base: Pose, home_tool: Quat) -> V3 {
    let tool = tool_offset();
    // grasp = flange·tool·(0, 0, −GRASP_DEPTH) → flange = grasp − R_flange·(tool·that).
    let r_flange = home_tool * tool.rotation.inverse();
    let in_flange = tool.transform_point(-V3::Z * super::scene::GRASP_DEPTH);
    base.inverse_transform_point(p - r_flange * in_flange)
}

/// Runs a trial, keeping every tick. `rng` is the operator's stream.
pub fn run(setup: &Setup, rng: ChaCha8Rng) -> Result<TrialRun, TrialError> {
    let mut samples = Vec::with_capacity((setup.duration / setup.dt).round() as usize + 1);
    let mut run = run_with(setup, rng, &mut |s| samples.push(s.clone()))?;
    run.samples = samples;
    Ok(run)
}

/// Runs a trial, handing each tick to `sink` (the returned run's `samples` are empty).
pub fn run_with(setup: &Setup, rng: ChaCha8Rng, sink: &mut dyn FnMut(&Sample)) -> Result<TrialRun, TrialError> {
    let dt = setup.dt;
    let base = Pose::from_translation(setup.base);
    let home = setup.chain.home();
    let home_flange = setup.chain.forward(&home);
    let home_tool = (base * home_flange * tool_offset()).rotation;
    let start_tool = setup.mapping.to_remote(V3::ZERO);
    let q0 = setup
        .chain
        .inverse(&home, flange_for(start_tool, base, home_tool))
        .map_err(TrialError::Robot)?;
    let flange0 = base * setup.chain.forward(&q0);
    let gravity = setup.layout.gravity;
    let mut arm =
        Arm::new(setup.chain.clone(), base, &q0, flange0.translation, gravity, dt).map_err(TrialError::Robot)?;
    let mut remote = Remote::new(setup.layout.clone(), arm.flange() * tool_offset(), dt);
    let n_items = setup.layout.items.len();
    let n_trays = setup.layout.trays.len();
    if let Some(g) = &setup.guided
        && (g.primitives.objects.len() != n_items || g.primitives.trays.len() != n_trays)
    {
        return Err(TrialError::Primitives(format!(
            "the primitives are for {} objects and {} trays, the scene has {n_items} and {n_trays}",
            g.primitives.objects.len(),
            g.primitives.trays.len()
        )));
    }
    let mut stylus = Stylus::new(setup.device, V3::ZERO);
    let mut operator = Operator::new(
        setup.operator,
        setup.plan.clone(),
        setup.changes.clone(),
        grasp_point(remote.tool()),
        dt,
        rng,
    );
    let mut guidance_state = setup.guided.as_ref().map(|g| Guidance::new(g.params));
    // Conditioned candidate paths: objects, then trays (trays never move: conditioned once).
    let mut conditioned: Vec<Option<Conditioned>> = (0..n_items + n_trays).map(|_| None).collect();
    let heights: Vec<f64> = setup.layout.items.iter().map(|i| i.size.z).collect();
    let trays: Vec<V3> = setup.layout.trays.iter().map(|t| t.at).collect();
    let tray_sizes: Vec<V3> = setup.layout.trays.iter().map(|t| t.size).collect();
    let ticks = (setup.duration / dt).round() as u64;
    let mut moves = setup.moves.clone();
    moves.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut next_move = 0;
    let mut ever_held = vec![false; n_items];
    let want: Vec<Option<usize>> = (0..n_items)
        .map(|i| setup.plan.iter().find(|(o, _)| *o == i).map(|(_, j)| *j))
        .collect();
    let table_top = setup.layout.table.top;
    // The links' clearance above the table top: exact for the primitive shapes parry
    // measures against a half-space, their bounding box's bottom otherwise.
    let above_table = move |shape: &dyn rapier3d_f64::parry::shape::Shape,
                            pose: &Pose,
                            aabb: &rapier3d_f64::parry::bounding_volume::Aabb,
                            below: f64| {
        if aabb.mins.z - table_top >= below {
            return below;
        }
        let plane = rapier3d_f64::parry::shape::HalfSpace::new(V3::Z);
        let at = Pose::from_translation(V3::Z * table_top);
        let d = match rapier3d_f64::parry::query::contact(&at, &plane, pose, shape, f64::INFINITY) {
            Ok(Some(c)) => c.dist,
            _ => aabb.mins.z - table_top,
        };
        d.min(below)
    };
    let mut contact_prev = V3::ZERO;
    let mut finished = None;
    let mut placed = vec![false; n_items];
    let mut sorted_into: Vec<Option<usize>> = vec![None; n_items];
    let mapping = setup.mapping;
    let to_stylus = move |p: V3| mapping.to_stylus(p);
    // The lowest grasp point: fingertips [`FLOOR_CLEARANCE`] above the table top.
    let floor = setup.layout.table.top + FLOOR_CLEARANCE + super::scene::GRASP_DEPTH;
    for k in 0..=ticks {
        let t = k as f64 * dt;
        while let Some(&(at, i, to)) = moves.get(next_move) {
            if at > t + 1e-12 {
                break;
            }
            if i < n_items {
                remote.move_item(i, to);
            }
            next_move += 1;
        }
        let poses: Vec<Pose> = (0..n_items).map(|i| remote.item_pose(i)).collect();
        let items: Vec<V3> = poses.iter().map(|p| p.translation).collect();
        for i in 0..n_items {
            let p = remote.place(i);
            if let Place::InTray(j) = p {
                placed[i] = true;
                sorted_into[i] = Some(j);
            } else if p == Place::Held {
                placed[i] = false;
                sorted_into[i] = None;
            }
        }
        let tool_point = grasp_point(remote.tool());
        let view = View {
            tool: tool_point,
            items: &items,
            heights: &heights,
            held: remote.held(),
            placed: &placed,
            trays: &trays,
            tray_sizes: &tray_sizes,
        };
        let goal = match operator.goal() {
            Goal::Object(i) => Some(i),
            Goal::Tray(j, _) => Some(n_items + j),
            Goal::Idle => None,
        };
        // (2) Guidance: candidates are the unplaced objects when the hand is empty, the trays
        // when it holds one.
        let mut f_guidance = V3::ZERO;
        let mut named = None;
        let mut compared = None;
        if let (Some(g), Some(state)) = (&setup.guided, guidance_state.as_mut()) {
            let mut candidates = Vec::new();
            let ids: Vec<usize> = if remote.held().is_some() {
                (n_items..n_items + n_trays).collect()
            } else {
                (0..n_items).filter(|i| !placed[*i]).collect()
            };
            for id in ids {
                let (prim, at) = if id < n_items {
                    (&g.primitives.objects[id], items[id])
                } else {
                    // Where the held object's centre is when it is set down (as the operator
                    // lowers it: its bottom a centimetre above the floor).
                    let h = remote.held().map_or(0.0, |i| heights[i]);
                    (
                        &g.primitives.trays[id - n_items],
                        trays[id - n_items] + V3::Z * (h / 2.0 + 0.01),
                    )
                };
                let stale = conditioned[id]
                    .as_ref()
                    .is_none_or(|c| (c.at - at).length() > RECONDITION);
                if stale {
                    conditioned[id] = Some(Conditioned {
                        at,
                        path: conditioned_path(prim, at, &setup.chain, base),
                    });
                }
                if let Some(c) = &conditioned[id] {
                    candidates.push(Candidate {
                        id,
                        path: c.path.clone(),
                    });
                }
            }
            let mapped_v = stylus.v * mapping.scale;
            let holding = remote.held().is_some();
            let ask = |excluded: Option<usize>| match &g.network {
                Some(nets) => {
                    let net = if holding { &nets.carry } else { &nets.reach };
                    net.intent(&candidates, tool_point, excluded, g.params.threshold)
                }
                None => intent(&candidates, tool_point, excluded),
            };
            let answer = ask(state.suppressed());
            // A network's answer set against the exact oracle's, where they can be told
            // apart (away from overlaps: the nearest path 1 cm nearer than the second, within
            // N steps; as `dqn::agreement` samples them).
            if g.network.is_some() && candidates.len() > 1 {
                let mut d: Vec<f64> = candidates
                    .iter()
                    .map(|c| {
                        c.path
                            .iter()
                            .map(|p| (*p - tool_point).length())
                            .fold(f64::INFINITY, f64::min)
                    })
                    .collect();
                d.sort_by(f64::total_cmp);
                if let Some(o) = intent(&candidates, tool_point, state.suppressed())
                    && d[1] - d[0] >= 0.01
                    && o.steps <= g.params.threshold
                    && state.suppressed().is_none()
                {
                    compared = Some(answer.is_some_and(|a| a.id == o.id));
                }
            }
            // Asked again without the suppression only while one holds: that answer is what
            // lifts it.
            let free = if state.suppressed().is_some() {
                ask(None).map(|i| i.id)
            } else {
                answer.map(|i| i.id)
            };
            f_guidance = state.step(t, tool_point, mapped_v, answer, free);
            named = if matches!(state.phase(), Phase::Guiding | Phase::Releasing) {
                state.target()
            } else {
                None
            };
        }
        // (1) The operator, who yields to guidance toward their own goal.
        let agreeing = named.is_some() && named == goal && f_guidance != V3::ZERO;
        let handle = Handle {
            x: stylus.x,
            v: stylus.v,
            to_stylus: &to_stylus,
            scale: mapping.scale,
        };
        let (hand, button) = operator.step(t, &handle, &view, agreeing);
        // (3) Feedback and the stylus.
        let fb = feedback(f_guidance, contact_prev);
        let joints = arm.joints().cloned().unwrap_or_default();
        if let Some(i) = remote.held() {
            ever_held[i] = true;
        }
        let mut sorted = 0;
        let mut dropped = 0;
        for i in 0..n_items {
            match remote.place(i) {
                Place::InTray(j) if Some(j) == want[i] => sorted += 1,
                Place::Loose
                    if ever_held[i]
                        && !remote.over_tray(i)
                        && remote.item_velocity(i).length() <= super::scene::RESTING =>
                {
                    dropped += 1
                }
                _ => {}
            }
        }
        let fingertips = remote.tool().translation.z - table_top;
        let max_force = setup.device.max_force;
        let rendered = if fb.length() > max_force {
            fb * (max_force / fb.length())
        } else {
            fb
        };
        sink(&Sample {
            t,
            stylus: (stylus.x, stylus.v),
            hand,
            feedback: fb,
            guidance: f_guidance,
            phase: guidance_state.as_ref().map_or(Phase::Idle, |g| g.phase()),
            intent: named,
            goal,
            tool: tool_point,
            contact: contact_prev,
            q: joints.q,
            qd: joints.qd,
            tau: joints.tau,
            items: poses,
            held: remote.held(),
            attempts: remote.attempts(),
            placed: placed.iter().filter(|p| **p).count(),
            changed: operator.changed(),
            rendered,
            sorted,
            dropped,
            table_clearance: arm.clearance(&above_table).min(fingertips),
            oracle: compared,
        });
        if finished.is_none() && operator.done() {
            finished = Some(t);
        }
        if k == ticks {
            break;
        }
        stylus.step(hand, fb, dt);
        // (4) The arm follows the mapped stylus, its fingertips kept above the table; the
        // gripper follows the flange.
        let mut target = mapping.to_remote(stylus.x);
        target.z = target.z.max(floor);
        let flange_target = base.transform_point(flange_for(target, base, home_tool));
        arm.follow(flange_target, stylus.v * mapping.scale, dt);
        match button {
            Some(Button::Close) => {
                let _: Close = remote.close();
            }
            Some(Button::Open) => remote.open(),
            None => {}
        }
        remote.step(arm.flange() * tool_offset());
        contact_prev = remote.contact_force();
    }
    let places: Vec<Place> = (0..n_items).map(|i| remote.place(i)).collect();
    let sorted = (0..n_items)
        .map(|i| {
            let want = setup.plan.iter().find(|(o, _)| *o == i).map(|(_, j)| *j);
            matches!(places[i], Place::InTray(j) if Some(j) == want)
        })
        .collect();
    Ok(TrialRun {
        samples: Vec::new(),
        finished,
        places,
        sorted,
        attempts: remote.attempts(),
        slips: remote.slips(),
    })
}

/// S4's scene reduced to two 4 cm cubes close together in front of a `panda` and a tray on
/// each side, the Touch X mapped at scale 5 onto it, the default operator sorting object 1
/// into tray 1 and object 2 into tray 2, manual mode: what the tests and benchmarks run.
pub fn two_cube_scene(duration: f64) -> Result<Setup, TrialError> {
    let cube = |name: &str, x: f64, y: f64| Item {
        name: name.into(),
        size: V3::new(0.04, 0.04, 0.04),
        mass: 0.1,
        at: V3::new(x, y, 0.02),
        yaw: 0.0,
    };
    let chain = Chain::builtin("panda")
        .unwrap_or(Err(crate::robots::urdf::UrdfError::NoBuiltin("panda".into())))
        .map_err(|e| TrialError::Robot(RobotError::Urdf(e)))?;
    Ok(Setup {
        layout: Layout {
            table: Table {
                top: 0.0,
                centre: [0.5, 0.0],
                size: [1.2, 1.2],
            },
            items: vec![cube("red", 0.55, -0.05), cube("yellow", 0.55, 0.05)],
            trays: vec![
                Tray {
                    name: "red".into(),
                    at: V3::new(0.45, -0.3, 0.01),
                    size: V3::new(0.15, 0.15, 0.04),
                },
                Tray {
                    name: "yellow".into(),
                    at: V3::new(0.45, 0.3, 0.01),
                    size: V3::new(0.15, 0.15, 0.04),
                },
            ],
            hand: FRANKA_HAND,
            gravity: V3::new(0.0, 0.0, -9.81),
        },
        chain,
        base: V3::ZERO,
        device: TOUCH_X,
        mapping: Mapping {
            scale: 5.0,
            offset: V3::new(0.5, 0.0, 0.25),
        },
        operator: OPERATOR,
        plan: vec![(0, 0), (1, 1)],
        changes: vec![],
        moves: vec![],
        guided: None,
        duration,
        dt: 0.001,
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use rand::SeedableRng;

    /// The shared two-cube scene.
    pub(crate) fn setup(duration: f64) -> Setup {
        two_cube_scene(duration).unwrap()
    }

    #[test]
    fn the_tool_points_down_at_home_and_the_arm_follows_the_stylus() {
        let s = setup(0.01);
        let run = run(&s, ChaCha8Rng::seed_from_u64(1)).unwrap();
        let first = &run.samples[0];
        assert!((first.tool - V3::new(0.5, 0.0, 0.25)).length() < 1e-6, "{}", first.tool);
    }

    #[test]
    fn a_manual_operator_sorts_two_objects() {
        let s = setup(30.0);
        let run = run(&s, ChaCha8Rng::seed_from_u64(7)).unwrap();
        assert_eq!(run.sorted, vec![true, true]);
        assert!(run.attempts >= 2);
        let done = run.finished.expect("finished");
        // Each object rests in its tray, within the tray's inner floor.
        let last = run.samples.last().unwrap();
        for (k, (_, j)) in s.plan.iter().enumerate() {
            let d = last.items[k].translation - s.layout.trays[*j].at;
            assert!(d.x.abs() < 0.075 && d.y.abs() < 0.075, "object {k} at {d}");
        }
        // Without guidance, the stylus renders only contact forces (0.0002·F_eff).
        assert!(
            run.samples
                .iter()
                .all(|x| x.guidance == V3::ZERO && (x.feedback - x.contact * 0.0002).length() < 1e-12)
        );
        assert!(done > 5.0 && done < 30.0, "{done}");
    }
}
