//! Contacts of the arm with the scene, counted from the physics: each time a collider of an
//! arm link and one of the scene begin to touch (rapier's contact points at or inside zero
//! distance), once per touch however long it lasts. What the robot cannot know and a
//! planner must never cause.

use std::collections::BTreeSet;

use crawler_robot::time::Timestamp;
use rapier3d::prelude::{ColliderHandle, NarrowPhase};
use serde::{Deserialize, Serialize};

/// How far apart a touching pair must come for its touch to end, m: more than a held
/// contact's step-to-step jitter about zero distance, well inside rapier's contact
/// prediction distance (20 mm), inside which the points are known.
const RELEASE_GAP_M: f64 = 0.001;

/// One touch of the arm and the scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArmContact {
    /// When it began, s of robot time.
    pub at_s: f64,
    /// The arm's link.
    pub link: String,
    /// The scene's shape (`ground`, a box's, a mesh's or a height map's name).
    pub scene: String,
}

/// Every touch of the arm and the scene so far.
#[derive(Debug, Clone, Default)]
pub(crate) struct ArmContactLog {
    /// The arm's colliders and their links.
    arm: Vec<(ColliderHandle, String)>,
    /// The pairs (arm collider, scene collider, by index) touching after the last step.
    touching: BTreeSet<(u32, u32)>,
    contacts: Vec<ArmContact>,
}

impl ArmContactLog {
    /// A log of the contacts of the colliders `arm` (each with its link's name).
    pub(crate) fn new(arm: Vec<(ColliderHandle, String)>) -> Self {
        Self {
            arm,
            ..Self::default()
        }
    }

    /// Takes in the contacts of the step just taken, at `now`; `scene` names the scene's
    /// colliders.
    pub(crate) fn update(
        &mut self,
        now: Timestamp,
        narrow_phase: &NarrowPhase,
        scene: &[(ColliderHandle, String)],
    ) {
        let mut touching = BTreeSet::new();
        for (arm_handle, link) in &self.arm {
            for pair in narrow_phase.contact_pairs_with(*arm_handle) {
                let other = if pair.collider1 == *arm_handle {
                    pair.collider2
                } else {
                    pair.collider1
                };
                let Some((_, name)) = scene.iter().find(|(handle, _)| *handle == other) else {
                    continue;
                };
                let key = (arm_handle.into_raw_parts().0, other.into_raw_parts().0);
                let was_touching = self.touching.contains(&key);
                // A touch begins at zero distance and ends beyond the release gap: the
                // solver's push-out leaves a held touch a hair apart in some steps.
                let within_m = if was_touching { RELEASE_GAP_M } else { 0.0 };
                let touches = pair.manifolds().iter().any(|manifold| {
                    manifold
                        .points
                        .iter()
                        .any(|point| f64::from(point.dist) <= within_m)
                });
                if !touches {
                    continue;
                }
                if !was_touching {
                    self.contacts.push(ArmContact {
                        at_s: now.as_secs_f64(),
                        link: link.clone(),
                        scene: name.clone(),
                    });
                }
                touching.insert(key);
            }
        }
        self.touching = touching;
    }

    /// Every touch so far, in order.
    pub(crate) fn contacts(&self) -> &[ArmContact] {
        &self.contacts
    }
}
