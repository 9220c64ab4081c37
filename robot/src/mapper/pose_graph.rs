//! A sliding window of the latest scans' sensor poses, tied together by the odometry between
//! consecutive scans and by each scan's registrations against several earlier ones, and
//! solved together (Gauss-Newton). A registration the later scans contradict shows as a
//! tie whose residual its own information cannot explain; the mapper drops it and solves
//! again, so a wrong match is undone instead of carried to the end of the run.
//!
//! Besides the poses the window estimates one more unknown: the angle between the
//! direction the odometry says the robot travelled and the direction the sensor saw it
//! travel (the sensor's mount yaw), with the odometry's travel turned as the window turns
//! the robot (a turn the odometry missed moves a sensor ahead of the turn's centre
//! sideways). Without it the window explains a sensor that sees itself move a little
//! sideways on every step by bending the heading, scan after scan. While the run's first
//! scan is in the window, the map faces the odometry's start turned by that angle.

use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Matrix6, UnitQuaternion, Vector3, Vector6};

use crate::mapping::Dof;
use crate::mapping::pose_block::{block, mask, mask_matrix};

/// Gauss-Newton iterations per solve: the window starts within millimetres and tenths of a
/// degree of its answer, where two steps already agree to a micrometre.
const ITERATIONS: usize = 4;

/// The information that holds the anchor, m⁻² and rad⁻²: a micrometre (a microradian),
/// next to the ties' millimetres, yet finite, so the normal equations stay one system.
const ANCHOR_INFORMATION: f64 = 1e12;

/// What measured a tie.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum TieKind {
    /// The track odometry (and tilt estimate) between consecutive scans.
    Odometry,
    /// A registration of the later scan onto the earlier one.
    Registration,
}

/// One measurement of where node `to`'s sensor stands seen from node `from`'s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Tie {
    /// The earlier node's scan index.
    pub(super) from: u32,
    /// The later node's scan index.
    pub(super) to: u32,
    /// The measured pose of `to`'s sensor in `from`'s sensor frame.
    pub(super) from_to: Isometry3<f64>,
    /// Its information about `to`'s sensor, map axes, `[x, y, z, rotation]` (zero in the
    /// directions it does not measure).
    pub(super) information: Matrix6<f64>,
    /// What measured it.
    pub(super) kind: TieKind,
    /// An odometry tie's travel, to turn by the heading change the odometry missed.
    pub(super) travel: Option<Travel>,
}

/// How the odometry moved the robot between two scans and where the sensor sat on it at
/// each: the tie's `from_to` is `from_laser⁻¹ base_from_to to_laser`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Travel {
    /// The later base in the earlier one, as the odometry has it.
    pub(super) base_from_to: Isometry3<f64>,
    /// The laser on the robot at the earlier scan.
    pub(super) from_laser: Isometry3<f64>,
    /// ... and at the later one.
    pub(super) to_laser: Isometry3<f64>,
}

impl Travel {
    /// The later sensor in the earlier one's frame, as the odometry has it: the tie's
    /// `from_to`.
    pub(super) fn sensor_from_to(&self) -> Isometry3<f64> {
        self.from_laser.inverse() * self.base_from_to * self.to_laser
    }

    /// Where the later sensor stands in the earlier one's frame had the robot turned by
    /// `missed_rad` more than the odometry says, evenly along the way: the chord of the
    /// travel turns by half of it, and the later sensor with the whole.
    fn sensor_translation(&self, missed_rad: f64) -> Vector3<f64> {
        let half = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.5 * missed_rad);
        let whole = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), missed_rad);
        let base = Isometry3::from_parts(
            (half * self.base_from_to.translation.vector).into(),
            whole * self.base_from_to.rotation,
        );
        (self.from_laser.inverse() * base * self.to_laser)
            .translation
            .vector
    }
}

/// The window: nodes in scan order, the oldest held fixed (the gauge), their ties, and the
/// travel direction's angle.
#[derive(Debug, Clone)]
pub(super) struct PoseGraph {
    /// `(scan index, map_from_laser)`, oldest first.
    nodes: Vec<(u32, Isometry3<f64>)>,
    ties: Vec<Tie>,
    /// The odometry's travel turned by this about the map's z axis is the travel the
    /// sensor sees, rad.
    travel_angle_rad: f64,
    /// The information of the zero-mean prior on `travel_angle_rad`, rad⁻².
    travel_prior: f64,
    /// While the run's first scan is the oldest node: where the odometry put its sensor.
    /// The node stays there but for its heading, which is the start's turned back by the
    /// travel angle (a sensor whose mount is turned sees the travel turned the other way).
    anchor: Option<Isometry3<f64>>,
}

impl PoseGraph {
    /// An empty window whose travel angle has a zero-mean prior of `travel_sigma_rad`.
    pub(super) fn new(travel_sigma_rad: f64) -> Self {
        Self {
            nodes: Vec::new(),
            ties: Vec::new(),
            travel_angle_rad: 0.0,
            travel_prior: 1.0 / (travel_sigma_rad * travel_sigma_rad),
            anchor: None,
        }
    }

    /// Holds the oldest node (the run's first scan, its sensor at `start` by the odometry)
    /// at `start` but for its heading, which is the start's less the travel angle: the map
    /// then faces where the robot did, whatever the sensor's mount yaw, until the first
    /// scan leaves the window.
    pub(super) fn anchor_first(&mut self, start: Isometry3<f64>) {
        self.anchor = Some(start);
    }

    /// The first free node: 0 while the anchor's heading is free, 1 otherwise.
    fn first_free(&self) -> usize {
        usize::from(self.anchor.is_none())
    }

    /// The estimated angle from the odometry's travel to the sensor's, rad.
    pub(super) fn travel_angle_rad(&self) -> f64 {
        self.travel_angle_rad
    }

    /// The nodes, oldest first: scan index and the sensor in the map.
    pub(super) fn nodes(&self) -> &[(u32, Isometry3<f64>)] {
        &self.nodes
    }

    /// The ties, in the order they were added.
    #[cfg(test)]
    pub(super) fn ties(&self) -> &[Tie] {
        &self.ties
    }

    /// The sensor pose of scan `index`, if it is in the window.
    pub(super) fn pose(&self, index: u32) -> Option<Isometry3<f64>> {
        self.position(index).map(|i| self.nodes[i].1)
    }

    /// Adds scan `index` with its sensor at `map_from_laser` (its prior) as the newest node.
    pub(super) fn push_node(&mut self, index: u32, map_from_laser: Isometry3<f64>) {
        self.nodes.push((index, map_from_laser));
    }

    /// Adds a tie between two nodes in the window (ignored if either has left it).
    pub(super) fn add_tie(&mut self, tie: Tie) {
        if self.position(tie.from).is_some() && self.position(tie.to).is_some() {
            self.ties.push(tie);
        }
    }

    /// Drops the oldest nodes (and their ties) until at most `nodes` remain; the new
    /// oldest is held where it stands from then on.
    pub(super) fn keep_latest(&mut self, nodes: usize) {
        while self.nodes.len() > nodes.max(1) {
            let (gone, _) = self.nodes.remove(0);
            self.anchor = None;
            self.ties.retain(|t| t.from != gone && t.to != gone);
        }
    }

    /// The tie's residual at the current poses: where `to`'s sensor stands minus where
    /// `from` and the measurement put it (translation, map axes, m; rotation vector, rad),
    /// and the lever from `from`'s sensor to that predicted position. An odometry tie's
    /// travel is turned by the travel angle first.
    fn residual(&self, tie: &Tie) -> Option<(Vector6<f64>, Vector3<f64>)> {
        let from = self.pose(tie.from)?;
        let to = self.pose(tie.to)?;
        let predicted = from * tie.from_to;
        let mut lever = match &tie.travel {
            Some(travel) => from.rotation * travel.sensor_translation(self.missed_turn(tie)?),
            None => predicted.translation.vector - from.translation.vector,
        };
        if tie.kind == TieKind::Odometry {
            lever = self.turned_by_travel_angle(lever);
        }
        let moved = to.translation.vector - from.translation.vector - lever;
        let turned = (to.rotation * predicted.rotation.inverse()).scaled_axis();
        Some((
            Vector6::new(moved.x, moved.y, moved.z, turned.x, turned.y, turned.z),
            lever,
        ))
    }

    /// How much more the window turns the robot between a tie's two scans than the tie
    /// says, rad (about the map's z axis).
    fn missed_turn(&self, tie: &Tie) -> Option<f64> {
        let from = self.pose(tie.from)?;
        let to = self.pose(tie.to)?;
        let window = (to.rotation * from.rotation.inverse()).scaled_axis().z;
        let measured = (from.rotation * tie.from_to.rotation * from.rotation.inverse())
            .scaled_axis()
            .z;
        Some(window - measured)
    }

    /// How an odometry tie's predicted sensor position moves per radian of missed turn
    /// (map axes), by a central difference.
    fn lever_per_missed_turn(&self, tie: &Tie, travel: &Travel) -> Option<Vector3<f64>> {
        const STEP_RAD: f64 = 1e-6;
        let from = self.pose(tie.from)?;
        let missed = self.missed_turn(tie)?;
        let at = |e: f64| self.turned_by_travel_angle(from.rotation * travel.sensor_translation(e));
        Some((at(missed + STEP_RAD) - at(missed - STEP_RAD)) / (2.0 * STEP_RAD))
    }

    /// `travel` (map axes) as the sensor saw it: turned by the travel angle about the map's
    /// z axis.
    fn turned_by_travel_angle(&self, travel: Vector3<f64>) -> Vector3<f64> {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), self.travel_angle_rad) * travel
    }

    /// The tie's squared Mahalanobis residual under its own information.
    pub(super) fn chi2(&self, tie: &Tie, dof: Dof) -> f64 {
        match self.residual(tie) {
            Some((r, _)) => {
                let r = mask(r, dof);
                r.dot(&(tie.information * r))
            }
            None => f64::NAN,
        }
    }

    /// Solves the window, then, while the registration tie the solution explains worst has
    /// a residual past `max_chi2`, drops it and solves again. A solve that fails leaves the
    /// poses where they were. Gives back the dropped ties with their residuals.
    pub(super) fn solve_dropping(&mut self, dof: Dof, max_chi2: f64) -> Vec<(Tie, f64)> {
        let mut dropped = Vec::new();
        loop {
            let saved = self.clone();
            if self.solve(dof).is_none() {
                *self = saved;
            }
            let worst = self
                .ties
                .iter()
                .enumerate()
                .filter(|(_, t)| t.kind == TieKind::Registration)
                .map(|(i, t)| (i, self.chi2(t, dof)))
                .filter(|(_, chi2)| chi2.is_nan() || *chi2 > max_chi2)
                .max_by(|a, b| a.1.total_cmp(&b.1));
            let Some((i, chi2)) = worst else {
                return dropped;
            };
            dropped.push((self.ties.remove(i), chi2));
        }
    }

    /// Moves every node but the oldest to the poses that best explain all ties; `None` if
    /// the normal equations are singular or not finite.
    fn solve(&mut self, dof: Dof) -> Option<()> {
        for _ in 0..ITERATIONS {
            let (normal, gradient) = self.normal_equations(dof)?;
            let step = normal.cholesky()?.solve(&gradient);
            if !step.iter().all(|c| c.is_finite()) {
                return None;
            }
            self.apply(&step, dof);
        }
        Some(())
    }

    /// The covariance of the newest node's sensor pose relative to the oldest (map axes,
    /// `[x, y, z, rotation]`, zero outside `dof`); `None` if the window has one node or the
    /// normal equations are singular.
    pub(super) fn newest_covariance(&self, dof: Dof) -> Option<Matrix6<f64>> {
        let (normal, _) = self.normal_equations(dof)?;
        let inverse = normal.cholesky()?.inverse();
        let unknowns = dof.unknowns();
        // The newest node's block comes just before the travel angle.
        let offset = inverse.nrows().checked_sub(unknowns.len() + 1)?;
        let mut out = Matrix6::zeros();
        for (a, &i) in unknowns.iter().enumerate() {
            for (b, &j) in unknowns.iter().enumerate() {
                out[(i, j)] = inverse[(offset + a, offset + b)];
            }
        }
        out.iter().all(|c| c.is_finite()).then_some(out)
    }

    fn position(&self, index: u32) -> Option<usize> {
        self.nodes.iter().position(|(i, _)| *i == index)
    }

    /// The Gauss-Newton normal equations over the free nodes' unknowns (`dof`): `J'ΛJ` and
    /// `-J'Λr`. `None` with no free node or a non-finite entry.
    fn normal_equations(&self, dof: Dof) -> Option<(DMatrix<f64>, DVector<f64>)> {
        let unknowns = dof.unknowns();
        let first_free = self.first_free();
        let free = self
            .nodes
            .len()
            .checked_sub(first_free)
            .filter(|&n| n > 0)?;
        // The travel angle is the last unknown, held by its prior.
        let angle = free * unknowns.len();
        let size = angle + 1;
        let mut normal = DMatrix::zeros(size, size);
        let mut gradient = DVector::zeros(size);
        normal[(angle, angle)] = self.travel_prior;
        gradient[angle] = -self.travel_prior * self.travel_angle_rad;
        if let (Some(start), Some((_, first))) = (self.anchor, self.nodes.first()) {
            let moved = first.translation.vector - start.translation.vector;
            let turned = (first.rotation * start.rotation.inverse()).scaled_axis();
            let r = Vector6::new(
                moved.x,
                moved.y,
                moved.z,
                turned.x,
                turned.y,
                turned.z + self.travel_angle_rad,
            );
            let r = mask(r, dof);
            let information = mask_matrix(Matrix6::identity() * ANCHOR_INFORMATION, dof);
            for (k, value) in block_vector(&(information * r), dof).iter().enumerate() {
                gradient[k] -= value;
            }
            let mut view = normal.view_mut((0, 0), (unknowns.len(), unknowns.len()));
            view += &block(&information, dof);
            // Its heading residual moves with the travel angle one for one.
            let yaw = unknowns.iter().position(|&i| i == 5)?;
            normal[(angle, angle)] += ANCHOR_INFORMATION;
            gradient[angle] -= ANCHOR_INFORMATION * r[5];
            normal[(yaw, angle)] += ANCHOR_INFORMATION;
            normal[(angle, yaw)] += ANCHOR_INFORMATION;
        }
        for tie in &self.ties {
            let (r, lever) = self.residual(tie)?;
            let information = mask_matrix(tie.information, dof);
            let r = mask(r, dof);
            // The residual moves with `to` one for one, and against `from` rigidly: its
            // translation turns `to`'s predicted position about `from`'s sensor.
            let mut jacobian_from = -Matrix6::identity();
            jacobian_from
                .fixed_view_mut::<3, 3>(0, 3)
                .copy_from(&skew(&lever));
            let mut jacobian_to = Matrix6::identity();
            if let Some(travel) = &tie.travel {
                // Turning either scan changes the turn the odometry missed, and so the
                // travel's chord and the later sensor's place on the robot.
                let per_turn = self.lever_per_missed_turn(tie, travel)?;
                for row in 0..3 {
                    jacobian_to[(row, 5)] -= per_turn[row];
                    jacobian_from[(row, 5)] += per_turn[row];
                }
            }
            let blocks = [
                (self.position(tie.from)?, jacobian_from),
                (self.position(tie.to)?, jacobian_to),
            ];
            if tie.kind == TieKind::Odometry {
                // Turning the travel moves the predicted position across it.
                let turn = Vector3::z().cross(&lever);
                let column = -mask(Vector6::new(turn.x, turn.y, turn.z, 0.0, 0.0, 0.0), dof);
                let weighted = information * column;
                normal[(angle, angle)] += column.dot(&weighted);
                gradient[angle] -= weighted.dot(&r);
                for &(a, ja) in &blocks {
                    let Some(a) = a.checked_sub(first_free) else {
                        continue;
                    };
                    let cross = block_vector(&(ja.transpose() * weighted), dof);
                    for (k, value) in cross.iter().enumerate() {
                        normal[(a * unknowns.len() + k, angle)] += value;
                        normal[(angle, a * unknowns.len() + k)] += value;
                    }
                }
            }
            for &(a, ja) in &blocks {
                let Some(a) = a.checked_sub(first_free) else {
                    continue;
                };
                let weighted = ja.transpose() * information;
                let g = block_vector(&(weighted * r), dof);
                for (k, value) in g.iter().enumerate() {
                    gradient[a * unknowns.len() + k] -= value;
                }
                for &(b, jb) in &blocks {
                    let Some(b) = b.checked_sub(first_free) else {
                        continue;
                    };
                    let h = block(&(weighted * jb), dof);
                    let (ra, rb) = (a * unknowns.len(), b * unknowns.len());
                    let mut view = normal.view_mut((ra, rb), (unknowns.len(), unknowns.len()));
                    view += &h;
                }
            }
        }
        let finite = normal.iter().chain(gradient.iter()).all(|c| c.is_finite());
        finite.then_some((normal, gradient))
    }

    /// Moves each free node by its share of `step`: the translation added to its sensor's
    /// position, the rotation applied about the sensor; the travel angle by the last entry.
    fn apply(&mut self, step: &DVector<f64>, dof: Dof) {
        let unknowns = dof.unknowns();
        if let Some(turn) = step.as_slice().last() {
            self.travel_angle_rad += turn;
        }
        let first_free = self.first_free();
        for (n, node) in self.nodes.iter_mut().skip(first_free).enumerate() {
            let mut delta = Vector6::zeros();
            for (k, &i) in unknowns.iter().enumerate() {
                delta[i] = step[n * unknowns.len() + k];
            }
            node.1 = moved_about_sensor(&node.1, &delta);
        }
    }
}

/// `pose` moved by `delta` (`[x, y, z, rotation]`, map axes): the translation added to its
/// sensor's position, the rotation applied about the sensor.
pub(super) fn moved_about_sensor(pose: &Isometry3<f64>, delta: &Vector6<f64>) -> Isometry3<f64> {
    let turn = UnitQuaternion::from_scaled_axis(Vector3::new(delta[3], delta[4], delta[5]));
    Isometry3::from_parts(
        (pose.translation.vector + delta.fixed_rows::<3>(0)).into(),
        turn * pose.rotation,
    )
}

/// The rows of `v` that `dof` estimates.
fn block_vector(v: &Vector6<f64>, dof: Dof) -> Vec<f64> {
    dof.unknowns().iter().map(|&i| v[i]).collect()
}

/// The matrix of `v ×`.
fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

#[cfg(test)]
mod tests {
    use nalgebra::{Translation3, Vector6};

    use super::*;

    fn planar(x: f64, y: f64, z: f64, yaw_deg: f64) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(0.0, 0.0, yaw_deg.to_radians()),
        )
    }

    fn information(position_mm: f64, yaw_deg: f64) -> Matrix6<f64> {
        let (p, y) = (
            1.0 / (position_mm * 1e-3).powi(2),
            1.0 / yaw_deg.to_radians().powi(2),
        );
        Matrix6::from_diagonal(&Vector6::new(p, p, 0.0, 0.0, 0.0, y))
    }

    /// A drive of five scans 0.4 m apart, turning 3 deg a scan.
    fn drive() -> Vec<Isometry3<f64>> {
        (0..5)
            .map(|i| planar(0.4 * i as f64, 0.01 * i as f64, 0.3, 3.0 * i as f64))
            .collect()
    }

    /// A window over `truth`: the nodes started off it (but the first), an odometry tie
    /// between consecutive scans whose travel is turned by `travel_deg` from the true one,
    /// and exact registrations from each scan to the three before it.
    fn window(truth: &[Isometry3<f64>], travel_deg: f64) -> PoseGraph {
        // A prior on the travel angle far wider than the angle, so the ties alone decide.
        let mut graph = PoseGraph::new(1e3f64.to_radians());
        for (i, pose) in truth.iter().enumerate() {
            let wrong = planar(0.02 * i as f64, -0.015 * i as f64, 0.0, -1.5 * i as f64) * pose;
            graph.push_node(i as u32, if i == 0 { *pose } else { wrong });
        }
        for to in 1..truth.len() as u32 {
            let (a, b) = (truth[to as usize - 1], truth[to as usize]);
            // The sensor saw itself travel `travel_deg` to the left of where the odometry
            // says it went.
            let turn = UnitQuaternion::from_euler_angles(0.0, 0.0, -travel_deg.to_radians());
            let travel = turn * (b.translation.vector - a.translation.vector);
            let odometry = Isometry3::from_parts(
                Translation3::from(a.rotation.inverse() * travel),
                a.rotation.inverse() * b.rotation,
            );
            graph.add_tie(Tie {
                from: to - 1,
                to,
                from_to: odometry,
                information: information(2.0, 0.8),
                kind: TieKind::Odometry,
                travel: None,
            });
            for from in to.saturating_sub(3)..to {
                graph.add_tie(Tie {
                    from,
                    to,
                    from_to: truth[from as usize].inverse() * truth[to as usize],
                    information: information(2.0, 0.2),
                    kind: TieKind::Registration,
                    travel: None,
                });
            }
        }
        graph
    }

    fn assert_on(graph: &PoseGraph, truth: &[Isometry3<f64>], tolerance_m: f64) {
        for (i, pose) in truth.iter().enumerate() {
            let solved = graph
                .pose(i as u32)
                .unwrap_or_else(|| panic!("node {i} gone"));
            let off_m = (solved.translation.vector - pose.translation.vector).norm();
            let off_deg = solved.rotation.angle_to(&pose.rotation).to_degrees();
            assert!(
                off_m < tolerance_m && off_deg < tolerance_m * 1e2,
                "node {i}: {off_m:e} m, {off_deg:e} deg off"
            );
        }
    }

    /// Ties measured exactly between true poses pull every node from a wrong start back
    /// onto them, however long the lever between the tied nodes; a sensor that sees the
    /// travel 0.6 deg off the odometry's gets that angle, not a bent heading.
    #[test]
    fn exact_ties_restore_the_true_poses_and_the_travel_angle() {
        let truth = drive();
        let mut graph = window(&truth, 0.6);
        assert!(graph.solve_dropping(Dof::Planar, 16.27).is_empty());
        assert_on(&graph, &truth, 1e-9);
        let travel_deg = graph.travel_angle_rad().to_degrees();
        assert!(
            (travel_deg - 0.6).abs() < 1e-6,
            "travel angle {travel_deg} deg"
        );
        for tie in graph.ties() {
            assert!(graph.chi2(tie, Dof::Planar) < 1e-9);
        }
    }

    /// One registration 3 deg and 4 cm off among exact ones: the window drops it, and only
    /// it, and the poses come out exact.
    #[test]
    fn a_registration_the_others_contradict_is_dropped() {
        let truth = drive();
        let mut graph = window(&truth, 0.0);
        let wrong = Isometry3::from_parts(
            Translation3::new(0.0, 0.04, 0.0),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 3f64.to_radians()),
        );
        let tie = graph
            .ties
            .iter_mut()
            .find(|t| t.kind == TieKind::Registration && t.from == 1 && t.to == 3)
            .unwrap_or_else(|| panic!("no tie 1 -> 3"));
        tie.from_to *= wrong;
        let dropped = graph.solve_dropping(Dof::Planar, 16.27);
        let pairs: Vec<(u32, u32)> = dropped.iter().map(|(t, _)| (t.from, t.to)).collect();
        assert_eq!(pairs, vec![(1, 3)], "dropped {dropped:?}");
        assert!(dropped[0].1 > 16.27);
        assert_on(&graph, &truth, 1e-9);
    }

    /// A sensor mounted 0.5 deg off in yaw on a robot driving straight: the odometry's
    /// nominal sensor says it travelled straight ahead, the registrations between the true
    /// sensors say it travelled 0.5 deg to its right. Anchored on the first scan's
    /// odometry pose, the window finds the mount's yaw as the travel angle and turns the
    /// whole map, the first scan included, onto the truth.
    #[test]
    fn the_anchor_turns_the_map_by_the_mount_yaw_the_travel_angle_finds() {
        let mount = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.5f64.to_radians());
        let base: Vec<Isometry3<f64>> = (0..5)
            .map(|i| planar(0.4 * i as f64, 0.0, 0.3, 0.0))
            .collect();
        let truth: Vec<Isometry3<f64>> = base
            .iter()
            .map(|b| b * Isometry3::from_parts(Translation3::identity(), mount))
            .collect();
        let mut graph = PoseGraph::new(1e3f64.to_radians());
        graph.push_node(0, base[0]);
        graph.anchor_first(base[0]);
        for i in 1..5u32 {
            let wrong = planar(0.01, -0.02, 0.0, -0.8) * base[i as usize];
            graph.push_node(i, wrong);
            graph.add_tie(Tie {
                from: i - 1,
                to: i,
                from_to: base[i as usize - 1].inverse() * base[i as usize],
                information: information(2.0, 0.8),
                kind: TieKind::Odometry,
                travel: None,
            });
            for from in i.saturating_sub(3)..i {
                graph.add_tie(Tie {
                    from,
                    to: i,
                    from_to: truth[from as usize].inverse() * truth[i as usize],
                    information: information(2.0, 0.2),
                    kind: TieKind::Registration,
                    travel: None,
                });
            }
        }
        assert!(graph.solve_dropping(Dof::Planar, 16.27).is_empty());
        let travel_deg = graph.travel_angle_rad().to_degrees();
        assert!(
            (travel_deg + 0.5).abs() < 1e-4,
            "travel angle {travel_deg} deg"
        );
        assert_on(&graph, &truth, 1e-6);
    }

    /// A robot turning 2 deg on each 0.4 m step whose odometry says it drove straight, its
    /// sensor 0.2 m ahead of the base: the registrations hold the headings, and the
    /// odometry ties, taking only their distance from the tracks, put every sensor where it
    /// stood (a tie that kept the odometry's straight chord would pull them off it).
    #[test]
    fn an_odometry_tie_follows_the_turn_the_window_finds() {
        let laser = Isometry3::translation(0.2, 0.0, 0.3);
        let turn = 2f64.to_radians();
        // Constant curvature: each step an arc of 0.4 m turning by `turn`.
        let radius = 0.4 / turn;
        let base: Vec<Isometry3<f64>> = (0..5)
            .map(|i| {
                let heading = turn * i as f64;
                planar(
                    radius * heading.sin(),
                    radius * (1.0 - heading.cos()),
                    0.0,
                    heading.to_degrees(),
                )
            })
            .collect();
        let truth: Vec<Isometry3<f64>> = base.iter().map(|b| b * laser).collect();
        let straight = Isometry3::translation(0.4, 0.0, 0.0);
        let mut graph = PoseGraph::new(1e-3f64.to_radians());
        for (i, pose) in truth.iter().enumerate() {
            let start = if i == 0 {
                *pose
            } else {
                planar(0.01, 0.01, 0.0, 0.5) * pose
            };
            graph.push_node(i as u32, start);
        }
        for to in 1..5u32 {
            let travel = Travel {
                base_from_to: straight,
                from_laser: laser,
                to_laser: laser,
            };
            assert!(
                (travel.sensor_translation(0.0)
                    - (laser.inverse() * straight * laser).translation.vector)
                    .norm()
                    < 1e-12
            );
            graph.add_tie(Tie {
                from: to - 1,
                to,
                from_to: laser.inverse() * straight * laser,
                information: information(2.0, 5.0),
                kind: TieKind::Odometry,
                travel: Some(travel),
            });
            graph.add_tie(Tie {
                from: to - 1,
                to,
                from_to: truth[to as usize - 1].inverse() * truth[to as usize],
                information: Matrix6::from_diagonal(&Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 1e8)),
                kind: TieKind::Registration,
                travel: None,
            });
        }
        assert!(graph.solve_dropping(Dof::Planar, 16.27).is_empty());
        // The arc's chord is 0.4 m less a fraction of a millimetre: the tracks' distance
        // is the arc's, which the chord model keeps to within that.
        assert_on(&graph, &truth, 1e-4);
    }
}
