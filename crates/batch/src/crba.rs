//! Joint-space mass matrices of many configurations (composite-rigid-body algorithm): the
//! SIMD kernel of `crba_lanes.rs` where it covers the robot (chains of up to 32 joints, both
//! of the scalar kernel's variants), else the scalar kernel per row.

use rnea_dynamics::{DynamicsWorkspace, Motors, crba};

use crate::crba_lanes::{CrbaLanes, MassOut, crba_lanes_cover};
use crate::drive::{RowCost, drive1};
use crate::lanes::Lanes;
use crate::model::check_len;
use crate::workspaces::motors_variant;
use crate::{BatchError, BatchModel};

/// Mass matrices M(q) of the **full model** (rotor inertias and masses, [`Motors::Model`]:
/// the reference key `M`) by the CRBA (`rnea_dynamics::crba`, Featherstone 2008 ch. 6).
///
/// `q`: N × n; `mass`: N × n², each row the symmetric n × n matrix row-major.
///
/// # Errors
/// [`BatchError::Shape`]/[`BatchError::Length`] for buffers of the wrong size,
/// [`BatchError::Input`] naming the row for a NaN/∞.
pub fn mass_matrix(m: &BatchModel, q: &[f64], mass: &mut [f64]) -> Result<(), BatchError> {
    mass_matrix_with(m, q, mass, Motors::Model)
}

/// Mass matrices of the **rigid links alone** ([`Motors::None`]: the reference key
/// `M_rigid`). Arguments as [`mass_matrix`].
///
/// # Errors
/// As [`mass_matrix`].
pub fn mass_matrix_rigid(m: &BatchModel, q: &[f64], mass: &mut [f64]) -> Result<(), BatchError> {
    mass_matrix_with(m, q, mass, Motors::None)
}

fn mass_matrix_with(m: &BatchModel, q: &[f64], mass: &mut [f64], motors: Motors) -> Result<(), BatchError> {
    let n = m.dof();
    let rows = m.rows("q", q)?;
    check_len("mass", mass, rows, n * n)?;
    let robot = m.robot();
    if m.lanes() != Lanes::PerRow && crba_lanes_cover(robot) {
        return drive1(
            rows,
            RowCost::crba(n),
            mass,
            n * n,
            || m.workspaces().lease(motors_variant(motors), || CrbaLanes::new(robot, motors)),
            |ws, range, out| {
                ws.run(robot, m.lanes(), &q[range.start * n..range.end * n], range.start, MassOut::Rows(out))
            },
        );
    }
    drive1(
        rows,
        RowCost::PER_ROW,
        mass,
        n * n,
        || m.workspaces().lease(0, || DynamicsWorkspace::new(robot)),
        |ws, range, out| {
            for (k, row) in range.enumerate() {
                let mm =
                    crba(robot, ws, &q[row * n..(row + 1) * n], motors).map_err(|e| BatchError::dynamics(row, e))?;
                linalg::mat_to_rows(mm, &mut out[k * n * n..(k + 1) * n * n]);
            }
            Ok(())
        },
    )
}
