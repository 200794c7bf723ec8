//! Inverse kinematics for a chain's tip pose: damped least squares on the chain's Jacobian that
//! never leaves the joint limits, with the arm's redundancy pulled toward a rest posture.

use nalgebra::{DMatrix, DVector, Vector6};

use crate::chain::Chain;
use crate::error::IkError;
use crate::Pose;

/// Metres of position error one radian of orientation error counts as when the solver keeps
/// its closest configuration (a tenth: a millimetre is worth about 0.6 degrees).
const ORIENTATION_WEIGHT_M_PER_RAD: f64 = 0.1;

/// Pose error (6-vector norm) from which the step gets the full damping; closer, the damping
/// shrinks in proportion.
const FULL_DAMPING_ERROR: f64 = 0.1;

/// The least share of the damping, however close the target: the step stays damped at a
/// singular pose.
const LEAST_DAMPING_SHARE: f64 = 0.02;

/// Settings of [`solve`]; the defaults reach arm poses to well under a millimetre.
#[derive(Debug, Clone)]
pub struct IkOptions {
    /// Most Jacobian iterations before giving up.
    pub max_iterations: usize,
    /// Damping of the least-squares step (larger is steadier near singularities, slower elsewhere).
    pub damping: f64,
    /// Distance from the target position that counts as reached, metres.
    pub position_tolerance: f64,
    /// Rotation from the target orientation that counts as reached, radians.
    pub orientation_tolerance: f64,
    /// Largest change of any joint in one iteration, rad or m (keeps the linearisation valid).
    pub max_step: f64,
    /// Posture the redundant degree of freedom is pulled toward; `None` is the middle of each range.
    pub rest_posture: Option<Vec<f64>>,
    /// Gain of that pull (per iteration, in the Jacobian's null space, so it never disturbs the tip).
    pub rest_gain: f64,
}

impl Default for IkOptions {
    fn default() -> Self {
        Self {
            max_iterations: 300,
            damping: 0.05,
            position_tolerance: 2e-4,
            orientation_tolerance: 1e-3,
            max_step: 0.2,
            rest_posture: None,
            rest_gain: 0.05,
        }
    }
}

/// A configuration found by [`solve`] and how close it brings the tip to the target.
#[derive(Debug, Clone)]
pub struct IkSolution {
    /// Joint positions, base first, within the limits.
    pub q: Vec<f64>,
    /// The tip pose at `q`, in the chain's base frame.
    pub pose: Pose,
    /// Distance between the tip and the target position, metres.
    pub position_error: f64,
    /// Angle between the tip and the target orientation, radians.
    pub orientation_error: f64,
    /// Iterations used.
    pub iterations: usize,
}

/// The joint positions that put the chain's tip at `target` (in the chain's base frame), starting
/// from `seed`. Every iterate stays within the joint limits: a joint that would cross a limit is
/// held there and the step is solved again with the other joints.
pub fn solve(
    chain: &Chain,
    target: &Pose,
    seed: &[f64],
    options: &IkOptions,
) -> Result<IkSolution, IkError> {
    if !(target.translation.vector.iter().all(|v| v.is_finite())
        && target.rotation.coords.iter().all(|v| v.is_finite()))
    {
        return Err(IkError::TargetNotFinite);
    }
    let limits = chain.limits();
    let n = chain.dof();
    chain.forward(seed)?; // checks the seed's length and finiteness
    let mut q = DVector::from_iterator(n, seed.iter().zip(&limits).map(|(&v, l)| l.clamp(v)));
    let rest = match &options.rest_posture {
        Some(rest) if rest.len() == n => DVector::from_column_slice(rest),
        _ => DVector::from_iterator(n, limits.iter().map(|l| 0.5 * (l.lower + l.upper))),
    };
    let mut best = evaluate(chain, &q, target, 0)?;
    for iteration in 0..options.max_iterations {
        if best.position_error <= options.position_tolerance
            && best.orientation_error <= options.orientation_tolerance
        {
            return Ok(best);
        }
        let (pose, jacobian) = chain.jacobian(q.as_slice())?;
        let error = pose_error(&pose, target);
        let mut step = limited_step(&jacobian, &error, &q, &rest, &limits, options);
        let largest = step.amax();
        if largest > options.max_step {
            step *= options.max_step / largest;
        }
        for (i, l) in limits.iter().enumerate() {
            q[i] = l.clamp(q[i] + step[i]);
        }
        let current = evaluate(chain, &q, target, iteration + 1)?;
        // Keep the closest configuration so far; a damped step can overshoot near the limits.
        if current.position_error + ORIENTATION_WEIGHT_M_PER_RAD * current.orientation_error
            <= best.position_error + ORIENTATION_WEIGHT_M_PER_RAD * best.orientation_error
        {
            best = current;
        } else {
            best.iterations = iteration + 1;
        }
    }
    if best.position_error <= options.position_tolerance
        && best.orientation_error <= options.orientation_tolerance
    {
        return Ok(best);
    }
    Err(IkError::NotConverged { best })
}

/// The tip pose at `q` and its distance from the target.
fn evaluate(
    chain: &Chain,
    q: &DVector<f64>,
    target: &Pose,
    iterations: usize,
) -> Result<IkSolution, IkError> {
    let pose = chain.forward(q.as_slice())?;
    let error = pose_error(&pose, target);
    Ok(IkSolution {
        q: q.iter().copied().collect(),
        pose,
        position_error: error.fixed_rows::<3>(0).norm(),
        orientation_error: error.fixed_rows::<3>(3).norm(),
        iterations,
    })
}

/// The 6-vector from the tip pose to the target: position difference, then the rotation vector
/// (axis times angle) taking the tip's orientation to the target's, both in the base frame.
fn pose_error(pose: &Pose, target: &Pose) -> Vector6<f64> {
    let dp = target.translation.vector - pose.translation.vector;
    let dr = (target.rotation * pose.rotation.inverse()).scaled_axis();
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// One damped-least-squares step toward `error`, plus the rest-posture pull in the null space,
/// with joints that would cross a limit frozen there (their columns removed) and the rest re-solved.
fn limited_step(
    jacobian: &DMatrix<f64>,
    error: &Vector6<f64>,
    q: &DVector<f64>,
    rest: &DVector<f64>,
    limits: &[crate::JointLimits],
    options: &IkOptions,
) -> DVector<f64> {
    let n = q.len();
    let mut frozen = vec![false; n];
    let error = DVector::from_column_slice(error.as_slice());
    // Full damping far from the target (steady near singularities); less close to it, where the
    // damped step would otherwise stall short of the tolerance and the rest-posture pull would
    // leak through the inexact null space.
    let lambda =
        options.damping * (error.norm() / FULL_DAMPING_ERROR).clamp(LEAST_DAMPING_SHARE, 1.0);
    let lambda2 = lambda * lambda;
    loop {
        let mut j = jacobian.clone();
        for (i, &f) in frozen.iter().enumerate() {
            if f {
                j.column_mut(i).fill(0.0);
            }
        }
        let jt = j.transpose();
        let jjt = &j * &jt + DMatrix::identity(6, 6) * lambda2;
        // J J^T + lambda^2 I is symmetric positive definite for lambda > 0, so Cholesky succeeds;
        // if damping was set to zero and J is singular, take no step rather than panic.
        let Some(cholesky) = jjt.cholesky() else {
            return DVector::zeros(n);
        };
        let pseudo_inverse = &jt * cholesky.inverse();
        let mut step = &pseudo_inverse * &error;
        let null = DMatrix::identity(n, n) - &pseudo_inverse * &j;
        let mut pull = (rest - q) * options.rest_gain;
        for (i, &f) in frozen.iter().enumerate() {
            if f {
                pull[i] = 0.0;
            }
        }
        step += null * pull;
        let mut newly_frozen = false;
        for i in 0..n {
            if frozen[i] {
                step[i] = 0.0;
                continue;
            }
            let next = q[i] + step[i];
            if next < limits[i].lower || next > limits[i].upper {
                frozen[i] = true;
                newly_frozen = true;
            }
        }
        // A frozen joint stays where it is this iteration; the others are solved again without it.
        if !newly_frozen {
            return step;
        }
    }
}
