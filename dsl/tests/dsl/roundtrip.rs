//! An instance written as YAML loads back to the same instance (property test).

use super::util::shipped;
use dyad_dsl::{load_file, load_str};
use proptest::prelude::*;

fn families() -> Vec<dyad_dsl::Scenario> {
    let mut v: Vec<_> = shipped().iter().map(|p| load_file(p).unwrap().scenario).collect();
    v.push(load_str("default", dyad_dsl::DEFAULT_SCENARIO).unwrap().scenario);
    v
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
    #[test]
    fn instances_round_trip_through_yaml(seed in any::<u64>(), which in 0usize..64) {
        let fams = families();
        let s = &fams[which % fams.len()];
        let inst = s.instantiate(seed);
        let yaml = inst.to_yaml();
        let back = load_str("instance.yaml", &yaml)
            .unwrap_or_else(|e| panic!("{}\n{yaml}", e.render(false)))
            .scenario
            .nominal();
        prop_assert_eq!(&back, &inst);
        prop_assert_eq!(back.to_yaml(), yaml);
        prop_assert_eq!(back.sha256(), inst.sha256());
    }
}

#[test]
fn explain_output_of_every_shipped_file_is_a_valid_concrete_scenario() {
    for s in families() {
        let inst = s.nominal();
        let again = load_str("x", &inst.to_yaml()).unwrap().scenario;
        assert!(!again.is_family());
        assert_eq!(again.nominal(), inst);
    }
}
