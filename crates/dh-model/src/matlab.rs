//! The MATLAB/Robotics Toolbox matrix form of a DH table.

use crate::spec::{JointSpec, RobotSpec};
use crate::{Convention, Location, ModelError, Robot};

impl Robot {
    /// Builds a kinematic robot from the toolbox matrix form: one row `[theta d a alpha sigma]`
    /// per joint, `sigma` 0 for revolute and 1 for prismatic. As in the toolbox, the variable
    /// of the row (θ of a revolute, d of a prismatic joint) is ignored: the joint coordinate
    /// replaces it. The robot has no mass, standard gravity [0, 0, −9.81] and identity
    /// base/tool; change them through [`Robot::to_spec`] if needed.
    ///
    /// ```
    /// use dh_model::{Convention, Robot};
    /// // the seed's 3-link planar arm, links of 1 m
    /// let arm = Robot::from_dh_matrix(&[[0.0, 0.0, 1.0, 0.0, 0.0]; 3], Convention::Standard)?;
    /// assert_eq!(arm.dof(), 3);
    /// # Ok::<(), dh_model::ModelError>(())
    /// ```
    ///
    /// # Errors
    /// [`ModelError::InvalidParameter`] for a `sigma` other than 0 or 1, and the errors of
    /// [`Robot::new`].
    pub fn from_dh_matrix(rows: &[[f64; 5]], convention: Convention) -> Result<Self, ModelError> {
        let joints = rows
            .iter()
            .enumerate()
            .map(|(i, &[theta, d, a, alpha, sigma])| {
                if sigma == 0.0 {
                    Ok(JointSpec::revolute(a, alpha, d))
                } else if sigma == 1.0 {
                    Ok(JointSpec::prismatic(a, alpha, theta))
                } else {
                    Err(ModelError::InvalidParameter {
                        at: Location::Joint(i),
                        field: "sigma",
                        value: sigma,
                        reason: "must be 0 (revolute) or 1 (prismatic)",
                    })
                }
            })
            .collect::<Result<Vec<_>, _>>()?;
        Robot::new(&RobotSpec::new("dh-matrix", convention, joints))
    }
}
