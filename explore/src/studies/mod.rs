//! The seed papers' evaluation studies in simulation, over simulated subjects:
//! [`conflict`] is S3's (conditions C1–C3 × scenarios ES1–ES3), [`maze`] is S0's (conditions
//! a–e over repeated trials), [`teleop`] is S4's (operators × manual and guided mode × three
//! trials). `dyad report` prints them.
//!
//! Who the subjects are is the study's choice ([`with_partner`]): `person`
//! (docs/human-models.md) by default, or v1's `intent-driven`, whatever the files name. Under
//! `person` a `conflict-resolver` without its own model runs the classifier trained on
//! `person` subjects (`engine/models/conflict-classifier-person.rf`), as S3's robot ran the
//! forest trained on its own subjects.

pub mod claims;
pub mod conflict;
pub mod maze;
pub mod teleop;
pub mod transport;

use dyad_dsl::controllers::Controller;
use dyad_dsl::files::ModelFile;
use dyad_dsl::model::{HumanModel, Scenario};
use dyad_engine::controllers::resolver::model::{BUILTIN_PERSON, BUILTIN_PERSON_PATH};

/// The family with `partner` as its simulated subjects (and, for `person`, the resolver's
/// `person`-trained classifier unless the file names its own).
pub fn with_partner(sc: &Scenario, partner: HumanModel) -> Scenario {
    let mut s = sc.with_human_model(partner);
    if partner == HumanModel::Person
        && let Controller::ConflictResolver(p) = &mut s.robot.controller
        && p.model.is_none()
    {
        p.model = Some(ModelFile {
            path: BUILTIN_PERSON_PATH.to_string(),
            bytes: BUILTIN_PERSON.into(),
            sha256: dyad_dsl::files::sha256_hex(BUILTIN_PERSON),
        });
    }
    s
}
