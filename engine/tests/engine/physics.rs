//! Physics checked against closed forms: the F/T sensor, contact, clearance.

use super::util::res;
use super::util::{col, instance, run, scenario, scenario_for};
use dyad_engine::world::ALLOWED_PENETRATION;

const G: f64 = 9.81;
const M: f64 = 2.5;

#[test]
fn a_held_object_reads_m_g_at_the_wrist() {
    let inst = instance(&scenario(
        "    reaction_delay: 0 s\n    intent:\n      - { at: 0 s, release: true }",
        "    controller: { kind: passive }",
        "",
    ));
    let r = run(&inst);
    assert!(r.end.is_completed());
    let fz = col(&r, "robot.wrench.force.z");
    let fx = col(&r, "robot.wrench.force.x");
    // After the weight's moment has tilted the object onto the wrist's rotational spring.
    for k in (300..r.trace.len()).step_by(97) {
        assert!((fz[k] - M * G).abs() < 0.01 * M * G, "tick {k}: {}", fz[k]);
        assert!(fx[k].abs() < 0.01 * M * G, "tick {k}: {}", fx[k]);
    }
    // About the grasp point the weight acts 0.15 m away (+x): r × F = (0, 0.15 m g, 0), so the
    // robot must apply τ_y = −0.15 m g.
    let ty = col(&r, "robot.wrench.torque.y");
    let last = r.trace.len() - 1;
    let lever = M * G * 0.15;
    assert!((ty[last] + lever).abs() < 0.02 * lever, "{} vs {}", ty[last], -lever);
}

#[test]
fn a_known_human_push_reads_as_its_reaction_while_the_robot_holds() {
    // The robot's admittance gain is tiny: it holds. The human's goal is 1.7 m away with a
    // 20 N force limit, so after the reference has moved the push saturates at exactly 20 N.
    let inst = instance(&scenario(
        "    stiffness: 400 N/m\n    damping: 0\n    max_force: 20 N\n    speed: 2 m/s\n    intent:\n      - { at: 0 s, goal: FAR }",
        "    plant: { mode: admittance, gain: 1e-9 (m/s)/N }\n    controller: { kind: passive }",
        "",
    ));
    let r = run(&inst);
    let (hx, fx, fz) = (
        col(&r, "human.force.x"),
        col(&r, "robot.wrench.force.x"),
        col(&r, "robot.wrench.force.z"),
    );
    let k = r.trace.len() - 1;
    assert!((hx[k] - 20.0).abs() < 1e-3, "the human pushes 20 N: {}", hx[k]);
    assert!(
        (fx[k] + 20.0).abs() < 0.01 * 20.0,
        "wrist reads the push's reaction: {}",
        fx[k]
    );
    assert!((fz[k] - M * G).abs() < 0.01 * M * G);
}

#[test]
fn an_accelerating_grasp_reads_m_a() {
    // Virtual plant without damping, M = 10 kg, driven by the APF's constant 10 N (conic
    // region, the target far away): the gripper accelerates at a = 1 m/s², the 2.5 kg object
    // with it, and the wrist reads m·a = 2.5 N along x.
    let inst = instance(&scenario(
        "    intent:\n      - { at: 0 s, release: true }",
        "    plant: { mode: virtual, mass: 10 kg, damping: 0 }\n    limits: { velocity: 5 m/s, acceleration: 50 m/s^2, workspace: 5 m }\n    controller: { kind: apf, target: FAR, gain: 125 N/m, catchment: 8 cm, start_ramp: 4 cm }",
        "",
    ));
    let r = run(&inst);
    let fx = col(&r, "robot.wrench.force.x");
    let vx = col(&r, "object.vel.x");
    let cmd = col(&r, "robot.command.x");
    // Past the start ramp the APF force is exactly the conic 10 N.
    let k0 = (0..cmd.len())
        .find(|&k| (cmd[k] - 10.0).abs() < 1e-9)
        .expect("reaches the conic region");
    let k1 = k0 + 400;
    assert!(k1 < cmd.len() && (k0..k1).all(|k| (cmd[k] - 10.0).abs() < 1e-9));
    // After the spring's transient (~50 ms), compare on sampled ticks (125 Hz).
    for k in (k0 + 100..k1).step_by(40) {
        let s = k - k % 8;
        assert!((fx[s] - M * 1.0).abs() < 0.01 * M, "tick {s}: {}", fx[s]);
    }
    let a = (vx[k1] - vx[k0 + 100]) / ((k1 - k0 - 100) as f64 * 1e-3);
    assert!((a - 1.0).abs() < 0.01, "object acceleration {a}");
}

#[test]
fn the_wrist_sensor_holds_its_reading_between_samples() {
    let inst = instance(&scenario(
        "    intent:\n      - { at: 0 s, goal: B }",
        "    controller: { kind: passive }",
        "",
    ));
    let r = run(&inst);
    let fx = col(&r, "robot.wrench.force.x");
    for k in 0..800 {
        assert_eq!(
            fx[k].to_bits(),
            fx[k - k % 8].to_bits(),
            "125 Hz at 1 kHz: 8 ticks per sample"
        );
    }
    assert!(
        (1..100).any(|b| fx[8 * b] != fx[8 * (b - 1)]),
        "the reading changes between samples"
    );
}

#[test]
fn clearance_agrees_with_a_hand_computed_box_box_distance() {
    // Object box [0.15, 0.45] in x; wall box centred at x = 0.6 with half-width 0.05:
    // gap 0.55 - 0.45 = 0.10 m.
    let inst = instance(&scenario(
        "    intent:\n      - { at: 0 s, hold: true }",
        "    controller: { kind: passive }",
        "  obstacles:\n    - { name: wall, box: [0.1 m, 2 m, 1 m], at: [0.6, 0, 0.1] }",
    ));
    let r = run(&inst);
    let c = col(&r, "clearance(object)");
    assert!((c[0] - 0.10).abs() < 1e-9, "{}", c[0]);
}

#[test]
fn an_object_pushed_into_a_wall_stops_at_the_wall() {
    // The human heads for a target behind the wall with 50 N; the passive robot follows.
    let inst = instance(&scenario(
        "    max_force: 50 N\n    speed: 0.3 m/s\n    intent:\n      - { at: 0 s, goal: FAR }",
        "    controller: { kind: passive }",
        "  obstacles:\n    - { name: wall, box: [0.1 m, 2 m, 1 m], at: [0.6, 0, 0.1] }",
    ));
    let r = run(&inst);
    assert!(r.end.is_completed(), "{:?}", r.end);
    let c = col(&r, "clearance(object)");
    let min = c.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(min > -2.0 * ALLOWED_PENETRATION, "penetration {min}");
    let x = col(&r, "object.pose.x");
    let last = *x.last().unwrap();
    assert!((last - 0.40).abs() < 2e-3, "the object rests against the wall: {last}");
    assert!(c.last().unwrap().abs() < 2e-3);
    // The robot pushes as hard as it can: the wrist force reaches, and never passes, the
    // 150 N limit.
    let (fx, fy, fz) = (
        col(&r, "robot.wrench.force.x"),
        col(&r, "robot.wrench.force.y"),
        col(&r, "robot.wrench.force.z"),
    );
    let fmax = (0..fx.len())
        .map(|k| (fx[k] * fx[k] + fy[k] * fy[k] + fz[k] * fz[k]).sqrt())
        .fold(0.0, f64::max);
    assert!(fmax <= 150.0 + 1e-9 && fmax > 140.0, "{fmax}");
}

#[test]
fn virtual_admittance_in_the_loop_follows_the_closed_form() {
    // The APF's conic force is constant (10 N) once past the start ramp; with M = 100 kg,
    // D = 400 N s/m the gripper follows M v̇ + D v = F: from t0 with v0,
    // v(t) = F/D + (v0 − F/D) e^{−D (t − t0)/M}.
    let inst = instance(&scenario_for(
        20.0,
        "    intent:\n      - { at: 0 s, release: true }",
        "    plant: { mode: virtual, mass: 100 kg, damping: 400 N*s/m }\n    limits: { workspace: 5 m }\n    controller: { kind: apf, target: FAR }",
        "",
    ));
    let r = run(&inst);
    let v = col(&r, "robot.ee.vel.x");
    let cmd = col(&r, "robot.command.x");
    let k0 = (0..cmd.len())
        .find(|&k| (cmd[k] - 10.0).abs() < 1e-9)
        .expect("reaches the conic region");
    let (f, d, m) = (10.0, 400.0, 100.0);
    let mut checked = 0;
    for k in (k0..cmd.len())
        .step_by(100)
        .filter(|&k| (k0..=k).all(|j| (cmd[j] - f).abs() < 1e-9))
    {
        let t = (k - k0) as f64 * 1e-3;
        // The velocity of tick k is the one produced by the force of tick k − 1.
        let v0 = v[k0];
        let exact = f / d + (v0 - f / d) * (-d * t / m).exp();
        assert!(((v[k] - exact) / exact).abs() < 5e-3, "t0 + {t}: {} vs {exact}", v[k]);
        checked += 1;
    }
    assert!(checked >= 5, "{checked} points checked");
}

#[test]
fn a_diverging_run_ends_with_a_fault_and_keeps_its_trace() {
    // ES1 with a 10 g object and a human gripping with 10⁵ N/m and up to 1000 N: the grip's
    // explicit update is unstable (ω·T ≈ 3), the 10 g object is flung about at more than
    // 50 m/s and the run must stop, not go on.
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/conflict/es1-c1.yaml");
    let text = std::fs::read_to_string(path)
        .unwrap()
        .replace("mass: 2.5 kg", "mass: 10 g")
        .replace(
            "stiffness: uniform(150 N/m, 400 N/m)",
            "stiffness: 100000 N/m\n    damping: 0\n    max_force: 1000 N",
        )
        .replace("speed: uniform(0.08 m/s, 0.15 m/s)", "speed: 2 m/s");
    let inst = instance(&text);
    let r = run(&inst);
    match &r.end {
        dyad_engine::RunEnd::Fault { tick, what, .. } => {
            assert_eq!(r.trace.len() as u64, tick + 1, "the trace runs up to the faulty tick");
            assert!(what.contains("m/s") || what.contains("became"), "{what}");
        }
        other => panic!("expected a fault, got {other:?}"),
    }
}

#[test]
fn an_object_that_starts_inside_an_obstacle_is_refused_before_running() {
    let inst = instance(&scenario(
        "    intent:\n      - { at: 0 s, hold: true }",
        "    controller: { kind: passive }",
        "  obstacles:\n    - { name: post, box: [0.1 m, 0.1 m, 1 m], at: [0.3, 0, 0.1] }",
    ));
    let e = dyad_engine::Sim::new(&inst, res()).err().expect("refused");
    assert!(e.message().contains("inside an obstacle"), "{e}");
    assert_eq!(e.kind(), dyad_dsl::ErrorKind::Placement);
}

/// The shipped UR5 ES2 run (`scenarios/conflict/es2-c2-ur5.yaml`, nominal), its tick (s) and
/// the wrist sensor's period (ticks).
fn ur5_es2() -> (dyad_engine::RunResult, f64, usize) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenarios/conflict/es2-c2-ur5.yaml");
    let inst = dyad_dsl::load_file(std::path::Path::new(path))
        .unwrap()
        .scenario
        .nominal();
    let r = run(&inst);
    assert!(r.end.is_completed());
    let period = dyad_engine::sensors::SampleHold::period_for(inst.robot.sensor_rate.value(), inst.rate.value());
    (r, 1.0 / inst.rate.value(), period as usize)
}

/// The wrist reading is what a sensor between the flange and the object measures: Newton's
/// law on everything distal to it. On the UR5 carrying the box through ES2 (no contact, the
/// object at least 4 cm from every obstacle), at each tick the sensor samples,
/// m (v_{k+1} − v_k)/T = F_wrist + F_human + m g for the object's centre of mass — with
/// v read off the trace, not taken from the coupling. rapier's integrator is symplectic
/// Euler, so the balance holds to rounding.
#[test]
fn the_wrist_reading_is_newton_euler_on_the_held_object() {
    let (r, dt, period) = ur5_es2();
    let clearance = col(&r, "clearance(object)");
    let mut checked = 0;
    let mut worst: f64 = 0.0;
    for axis in ["x", "y", "z"] {
        let v = col(&r, &format!("object.vel.{axis}"));
        let fw = col(&r, &format!("robot.wrench.force.{axis}"));
        let fh = col(&r, &format!("human.force.{axis}"));
        let g = if axis == "z" { -G } else { 0.0 };
        for k in (0..r.trace.len() - 1).step_by(period) {
            assert!(clearance[k] > 0.01, "no contact at tick {k}");
            let residual = M * (v[k + 1] - v[k]) / dt - (fw[k] + fh[k] + M * g);
            worst = worst.max(residual.abs());
            checked += 1;
        }
    }
    assert!(checked > 3000, "{checked}");
    assert!(worst < 1e-6, "largest Newton residual {worst} N");
}

/// The torque half of the same balance, about the object's centre of mass: the wrist's
/// torque about the grasp point plus the moments of the wrist force (at the grasp, 0.15 m
/// behind the centre) and the human's force (at its hand, 0.15 m ahead) gives I ω̇, with I
/// the box's inertia (m (b² + c²)/12 …, 0.30 × 0.25 × 0.10 m) turned into the world by the
/// object's orientation and ω̇ by difference of the trace's angular velocities.
#[test]
fn the_wrist_torque_balances_the_held_object_s_rotation() {
    use dyad_engine::math::V3;
    let (r, dt, period) = ur5_es2();
    let v3 = |name: &str, k: usize| {
        let a = r.trace.vector(name, k).unwrap();
        V3::new(a[0], a[1], a[2])
    };
    let (a, b, c) = (0.30, 0.25, 0.10);
    let principal = V3::new(
        M * (b * b + c * c) / 12.0,
        M * (a * a + c * c) / 12.0,
        M * (a * a + b * b) / 12.0,
    );
    let (mut worst, mut scale): (f64, f64) = (0.0, 0.0);
    for k in (0..r.trace.len() - 1).step_by(period) {
        let rot = dyad_engine::math::quat_from_rpy(r.trace.vector("object.rpy", k).unwrap());
        let com = v3("object.pose", k);
        let grasp = com + rot * V3::new(-0.15, 0.0, 0.0);
        let hand = v3("human.hand", k);
        let moment = v3("robot.wrench.torque", k)
            + (grasp - com).cross(v3("robot.wrench.force", k))
            + (hand - com).cross(v3("human.force", k));
        let alpha = (v3("object.angvel", k + 1) - v3("object.angvel", k)) / dt;
        let body_alpha = rot.inverse() * alpha;
        let i_alpha = rot * (principal * body_alpha);
        worst = worst.max((moment - i_alpha).length());
        scale = scale.max(moment.length());
    }
    assert!(scale > 0.1, "the object is turned: largest moment {scale} N·m");
    assert!(
        worst < 1e-4 * scale,
        "largest moment residual {worst} N·m of {scale} N·m"
    );
}
