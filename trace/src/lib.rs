//! Dyad's columnar trace: one f64 column per scalar signal, sampled every tick.
//!
//! It lives below both the simulator (`dyad-engine`, which fills it) and the property
//! checker (`dyad-properties`, which reads it), so that checking a run needs no physics:
//! this crate depends on the scenario language alone.
//!
//! A [`Layout`] fixes the columns of a run before it starts: every signal of
//! `dyad_dsl::signals` that the scenario's controller publishes (vectors as `.x .y .z`,
//! enums as their label index), then the derived columns its formulas and `when:`
//! conditions read (`dist(object,B)`, `clearance(object)`). The simulation fills one row per
//! tick into pre-reserved columns, so the inner loop does not allocate.
//!
//! ```
//! let inst = dyad_dsl::load_str("d.yaml", dyad_dsl::DEFAULT_SCENARIO).unwrap().scenario.nominal();
//! let layout = dyad_trace::Layout::for_instance(&inst);
//! let mut trace = dyad_trace::Trace::new(layout.clone(), 0.001, 2);
//! trace.push(&vec![0.0; layout.width()]);
//! assert_eq!(trace.len(), 1);
//! assert!(trace.column("object.pose.x").is_some());
//! ```
//!
//! Invariant: no physics and no property checking: a layout is a function of the instance,
//! a trace is numbers.

pub mod memory;

use dyad_dsl::Instance;
use dyad_dsl::signals::{Body, COMPONENTS, Derived, SIGNALS, SignalKind};
use std::collections::BTreeMap;

/// The columns of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    names: Vec<String>,
    index: BTreeMap<String, usize>,
    /// Labels of the enum columns (`robot.role` → `[follower, proactive]`).
    pub labels: BTreeMap<String, Vec<String>>,
}

impl Layout {
    /// The layout of an instance's run.
    pub fn for_instance(inst: &Instance) -> Layout {
        let teleop = inst.teleop.is_some();
        let kind = if teleop {
            dyad_dsl::signals::TELEOP
        } else {
            inst.robot.controller.kind()
        };
        let mut l = Layout {
            names: Vec::new(),
            index: BTreeMap::new(),
            labels: BTreeMap::new(),
        };
        for s in SIGNALS.iter().filter(|s| s.available_for(kind)) {
            match s.kind {
                SignalKind::Vector => {
                    for c in COMPONENTS {
                        l.push(format!("{}.{c}", s.name));
                    }
                }
                SignalKind::Enum(labels) => {
                    l.push(s.name.to_string());
                    l.labels
                        .insert(s.name.into(), labels.iter().map(|x| x.to_string()).collect());
                }
                SignalKind::TargetEnum => {
                    l.push(s.name.to_string());
                    l.labels
                        .insert(s.name.into(), dyad_dsl::formula::target_labels(&inst.target_names()));
                }
                _ => l.push(s.name.to_string()),
            }
        }
        let joints = if teleop {
            dyad_dsl::model::arm_joints("panda").len()
        } else {
            inst.robot.model.joints()
        };
        for (base, _, _, _) in dyad_dsl::signals::JOINT_SIGNALS {
            for i in 1..=joints {
                l.push(dyad_dsl::signals::joint_column(base, i));
            }
        }
        if teleop {
            // A teleoperation task's formulas name only its signals and the arm's joints.
            return l;
        }
        if inst.robot.model.has_body() {
            for (name, _, _) in dyad_dsl::signals::BODY_SIGNALS {
                l.push(name.to_string());
            }
        }
        if inst.robot.model.drives() {
            for (name, _, _) in dyad_dsl::signals::BASE_SIGNALS {
                l.push(name.to_string());
            }
        }
        l.push(Derived::Clearance(Body::Object).column());
        for d in derived(inst) {
            let name = d.column();
            if !l.index.contains_key(&name) {
                l.push(name);
            }
        }
        l
    }

    /// A layout of the given column names (CSV input, tests).
    pub fn from_names(names: impl IntoIterator<Item = String>) -> Layout {
        let mut l = Layout {
            names: Vec::new(),
            index: BTreeMap::new(),
            labels: BTreeMap::new(),
        };
        for n in names {
            l.push(n);
        }
        l
    }

    fn push(&mut self, name: String) {
        self.index.insert(name.clone(), self.names.len());
        self.names.push(name);
    }

    /// Column index of a name.
    pub fn get(&self, name: &str) -> Option<usize> {
        self.index.get(name).copied()
    }

    /// Column names, in order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.names.len()
    }
}

/// Every derived quantity (`dist(…)`, `clearance(…)`) the instance's formulas and
/// conditions read, in the order of their column names.
pub fn derived(inst: &Instance) -> Vec<Derived> {
    let mut out = BTreeMap::new();
    let mut add = |f: &dyad_dsl::formula::Formula| {
        for d in f.derived() {
            out.insert(d.column(), d);
        }
    };
    for p in inst.assume.iter().chain(&inst.properties) {
        add(&p.formula);
    }
    // A `person` may take any of its routes, so their conditions are columns too; v1's
    // partner ignores routes, and its layout (so its traces) stays what it was.
    let routes: &[dyad_dsl::model::Route] = match inst.human.model {
        dyad_dsl::model::HumanModel::Person => &inst.human.routes,
        dyad_dsl::model::HumanModel::IntentDriven => &[],
    };
    for e in inst.human.intent.iter().chain(routes.iter().flat_map(|r| &r.intent)) {
        if let dyad_dsl::model::Trigger::When { formula, .. } = &e.trigger {
            add(formula);
        }
    }
    out.into_values().collect()
}

/// A recorded run: columns of equal length, sampled at `dt`.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    /// Sample period (s).
    pub dt: f64,
    /// The columns' names and labels.
    pub layout: Layout,
    columns: Vec<Vec<f64>>,
}

impl Trace {
    /// An empty trace with room for `capacity` samples.
    pub fn new(layout: Layout, dt: f64, capacity: usize) -> Trace {
        let columns = (0..layout.width()).map(|_| Vec::with_capacity(capacity)).collect();
        Trace { dt, layout, columns }
    }

    /// A trace from whole columns (they must have equal lengths).
    pub fn from_columns(layout: Layout, dt: f64, columns: Vec<Vec<f64>>) -> Trace {
        Trace { dt, layout, columns }
    }

    /// Appends one sample (one value per column, in layout order).
    pub fn push(&mut self, row: &[f64]) {
        for (c, v) in self.columns.iter_mut().zip(row) {
            c.push(*v);
        }
    }

    /// A copy of the first `n` samples.
    pub fn prefix(&self, n: usize) -> Trace {
        let columns = self.columns.iter().map(|c| c[..n.min(c.len())].to_vec()).collect();
        Trace {
            dt: self.dt,
            layout: self.layout.clone(),
            columns,
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// Whether the trace has no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The column of a signal.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.layout.get(name).map(|i| self.columns[i].as_slice())
    }

    /// The column at an index.
    pub fn column_at(&self, i: usize) -> &[f64] {
        &self.columns[i]
    }

    /// The value of a column at a sample.
    pub fn value(&self, name: &str, k: usize) -> Option<f64> {
        self.column(name).and_then(|c| c.get(k).copied())
    }

    /// A 3-vector signal at a sample.
    pub fn vector(&self, name: &str, k: usize) -> Option<[f64; 3]> {
        Some([
            self.value(&format!("{name}.x"), k)?,
            self.value(&format!("{name}.y"), k)?,
            self.value(&format!("{name}.z"), k)?,
        ])
    }

    /// The label of an enum column at a sample.
    pub fn label(&self, name: &str, k: usize) -> Option<&str> {
        let i = self.value(name, k)? as usize;
        self.layout.labels.get(name)?.get(i).map(String::as_str)
    }
}
