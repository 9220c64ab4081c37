//! The rubble pile's own small rapier world, in which its pieces are poured and settle
//! before they are frozen into the scene: stepped on one thread, so deterministic.

use rapier3d::prelude::*;

/// Time step of the settling world, s.
const SETTLE_STEP_S: f64 = 1.0 / 120.0;

/// The pile's own rapier world: the ground, the scene's boxes, and the pieces so far,
/// stepped on one thread.
pub(super) struct SettlingWorld {
    pub(super) bodies: RigidBodySet,
    pub(super) colliders: ColliderSet,
    params: IntegrationParameters,
    pipeline: PhysicsPipeline,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
}

impl SettlingWorld {
    pub(super) fn new(bodies: RigidBodySet, colliders: ColliderSet) -> Self {
        Self {
            bodies,
            colliders,
            params: IntegrationParameters {
                dt: SETTLE_STEP_S as f32,
                ..IntegrationParameters::default()
            },
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
        }
    }

    /// The highest point of any piece so far, m (0 before the first).
    pub(super) fn top_z_m(&self) -> f64 {
        self.colliders
            .iter()
            .filter(|(_, c)| c.parent().is_some())
            .map(|(_, c)| f64::from(c.compute_aabb().maxs.z))
            .fold(0.0, f64::max)
    }

    /// The highest point of the fixed scene (boxes, meshes, height maps; the ground is 0)
    /// over the world-frame rectangle `low..high` (x, y), m: what the first pieces poured
    /// there land on, by bounding boxes.
    pub(super) fn fixed_top_z_m(&self, low: [f64; 2], high: [f64; 2]) -> f64 {
        self.colliders
            .iter()
            .filter(|(_, c)| c.parent().is_none() && c.shape().as_halfspace().is_none())
            .map(|(_, c)| c.compute_aabb())
            .filter(|aabb| {
                f64::from(aabb.mins.x) <= high[0]
                    && f64::from(aabb.maxs.x) >= low[0]
                    && f64::from(aabb.mins.y) <= high[1]
                    && f64::from(aabb.maxs.y) >= low[1]
            })
            .map(|aabb| f64::from(aabb.maxs.z))
            .fold(0.0, f64::max)
    }

    /// Steps for `duration_s`.
    pub(super) fn run(&mut self, duration_s: f64) {
        let steps = (duration_s / SETTLE_STEP_S).round() as usize;
        for _ in 0..steps {
            self.pipeline.step(
                Vector::new(0.0, 0.0, -9.81),
                &self.params,
                &mut self.islands,
                &mut self.broad_phase,
                &mut self.narrow_phase,
                &mut self.bodies,
                &mut self.colliders,
                &mut self.impulse_joints,
                &mut self.multibody_joints,
                &mut self.soft_bodies,
                &mut self.ccd,
                &(),
                &(),
            );
        }
    }
}
