//! A Foxglove layout for a scenario's traces (`File → Import layout` in Foxglove): the 3-D
//! panel on the scene, plots of the partners' forces and of each property's robustness,
//! a state-transition panel of the robot's role, the classifier's vote and the human's
//! goal, and the log. Opening a counterexample with it shows what matters at once.
//!
//! The layout names only topics and fields this recorder writes (docs/traces.md §4); a
//! robustness plot selects its property's messages with Foxglove's message-path filter
//! (`/robustness{property=="NAME"}.robustness`). The format is Foxglove's exported layout
//! JSON: `configById` (panel id `Type!suffix` → its settings) and `layout`, a binary tree
//! of splits whose leaves are panel ids.

use serde_json::{Value, json};

/// The layout for the traces of `inst` (its assumptions, then its properties).
pub fn for_instance(inst: &dyad_dsl::Instance) -> String {
    let verdicts: Vec<(String, String)> = inst
        .assume
        .iter()
        .map(|p| (p.name.clone(), "assumption".to_string()))
        .chain(inst.properties.iter().map(|p| (p.name.clone(), "property".to_string())))
        .collect();
    foxglove_layout(&verdicts)
}

/// One plotted series: a message path and its legend.
fn path(value: &str, label: &str) -> Value {
    json!({ "value": value, "enabled": true, "timestampMethod": "receiveTime", "label": label })
}

fn plot(title: &str, paths: Vec<Value>) -> Value {
    json!({
        "title": title,
        "paths": paths,
        "showXAxisLabels": true,
        "showYAxisLabels": true,
        "showLegend": true,
        "legendDisplay": "floating",
        "isSynced": true,
        "xAxisVal": "timestamp",
    })
}

/// The layout for traces of a scenario whose properties and assumptions are `verdicts`
/// (name, `property` or `assumption`), as pretty JSON.
pub fn foxglove_layout(verdicts: &[(String, String)]) -> String {
    let axes = ["x", "y", "z"];
    let mut forces = Vec::new();
    for (topic, who) in [("/robot/wrench", "robot"), ("/human/wrench", "human")] {
        for a in axes {
            forces.push(path(&format!("{topic}.force.{a}"), &format!("{who} F{a} (N)")));
        }
    }
    let robustness: Vec<Value> = verdicts
        .iter()
        .map(|(name, kind)| {
            // The name is a scenario's identifier ([A-Za-z0-9_-]); quoted for the filter.
            path(
                &format!("/robustness{{property==\"{name}\"}}.robustness"),
                &format!("{kind} {name}"),
            )
        })
        .collect();
    let layout = json!({
        "configById": {
            "3D!dyad-scene": {
                "followTf": "world",
                "followMode": "follow-pose",
                "scene": { "enableStats": false },
                "topics": {
                    "/scene": { "visible": true },
                    "/robot/meshes": { "visible": true },
                    "/robot/plan": { "visible": true }
                },
                "layers": {
                    "grid": {
                        "visible": true, "frameLocked": true, "label": "Grid",
                        "instanceId": "grid", "layerId": "foxglove.Grid",
                        "size": 4, "divisions": 40, "lineWidth": 1,
                        "color": "#248eff", "position": [0, 0, 0], "rotation": [0, 0, 0], "order": 1
                    }
                }
            },
            "Plot!dyad-forces": plot("forces on the object (N)", forces),
            "Plot!dyad-robustness": plot("robustness of each property's body (below 0: failing)", robustness),
            "StateTransitions!dyad-roles": {
                "paths": [
                    path("/robot/role.role", "robot role"),
                    path("/robot/prediction.label", "classifier vote"),
                    path("/human/intent.goal", "human goal"),
                ],
                "isSynced": true
            },
            "RosOut!dyad-log": { "searchTerms": [], "minLogLevel": 1 }
        },
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": { "speed": 1 },
        "layout": {
            "direction": "row",
            "splitPercentage": 50,
            "first": {
                "direction": "column",
                "splitPercentage": 70,
                "first": "3D!dyad-scene",
                "second": "RosOut!dyad-log"
            },
            "second": {
                "direction": "column",
                "splitPercentage": 36,
                "first": "Plot!dyad-forces",
                "second": {
                    "direction": "column",
                    "splitPercentage": 55,
                    "first": "Plot!dyad-robustness",
                    "second": "StateTransitions!dyad-roles"
                }
            }
        }
    });
    serde_json::to_string_pretty(&layout).unwrap_or_default() + "\n"
}
