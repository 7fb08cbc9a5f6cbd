//! How numbers, units and verdicts are printed, shared by the subcommands that print runs.

/// A robustness value as `dyad monitor`'s last line prints it: `inf`, `-inf` or the number.
pub(crate) fn number(v: f64) -> String {
    if v == f64::INFINITY {
        "inf".into()
    } else if v == f64::NEG_INFINITY {
        "-inf".into()
    } else {
        format!("{v}")
    }
}

/// A number for `--json`: itself when finite, else the strings `"inf"`/`"-inf"`.
pub(crate) fn num(v: f64) -> serde_json::Value {
    if v.is_finite() {
        serde_json::json!(v)
    } else {
        serde_json::json!(number(v))
    }
}

/// A verdict for `--json`.
pub(crate) fn verdict_json(kind: &str, v: &dyad_properties::Verdict) -> serde_json::Value {
    serde_json::json!({
        "name": v.name,
        "kind": kind,
        "holds": v.holds,
        "robustness": num(v.robustness),
        "at_s": v.at_s,
        "values": v.values.iter().map(|(k, x)| (k.clone(), num(*x))).collect::<serde_json::Map<_, _>>(),
        "window_cut": v.window_cut,
        "latency_s": v.latency_s.map(num),
    })
}

/// The assumptions then the properties of a report, each with its kind.
pub(crate) fn verdicts(r: &dyad_properties::Report) -> Vec<(&'static str, &dyad_properties::Verdict)> {
    r.assumptions
        .iter()
        .map(|v| ("assumption", v))
        .chain(r.properties.iter().map(|v| ("property", v)))
        .collect()
}

/// A robustness for a table: four decimals when finite.
pub(crate) fn robustness(v: f64) -> String {
    if v.is_finite() { format!("{v:.4}") } else { number(v) }
}

/// The unit of a metric, for printing.
pub(crate) fn unit(k: &str) -> &'static str {
    match k {
        "V_AVE" => "m/s",
        "F_H_AVE" | "u_D" => "N",
        "P_AVE" => "W",
        "TCT" | "completion_time" | "time" => "s",
        "x_RMS" | "path_length" => "m",
        "energy" => "J",
        _ => "",
    }
}
