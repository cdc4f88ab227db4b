//! The recorded output of a simulation.

use std::io::Write;

use crate::SimError;

/// Recorded samples of a simulation: time, q, q̇, q̈, τ_act and the energies, every
/// [`record_every`](crate::SimOptions::record_every)-th step plus the final state.
///
/// Units: s, rad or m, rad/s or m/s, rad/s² or m/s², N·m or N, J. Energies: kinetic
/// `½·q̇ᵀ·M(q)·q̇` and potential `−Σ m·gᵀ·p_com` of links and rotors (rnea-dynamics), dissipated
/// = friction work `∫ τ_f·q̇ dt` (plus the kinetic energy removed when a joint sticks), actuator
/// work `∫ τ_act·q̇ dt`. Energy balance: `kinetic + potential + dissipated − actuator_work` is
/// constant to the integrator's accuracy.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    n: usize,
    /// Row-major samples, [`Self::WIDTH_EXTRA`] + 4n values per row:
    /// t, q, q̇, q̈, τ, kinetic, potential, dissipated, actuator work.
    data: Vec<f64>,
}

impl Trajectory {
    /// Values per row besides the 4n joint values: t, kinetic, potential, dissipated, work.
    const WIDTH_EXTRA: usize = 5;

    pub(crate) fn with_capacity(n: usize, rows: usize) -> Self {
        Self { n, data: Vec::with_capacity(rows * (4 * n + Self::WIDTH_EXTRA)) }
    }

    fn width(&self) -> usize {
        4 * self.n + Self::WIDTH_EXTRA
    }

    fn row(&self, k: usize) -> &[f64] {
        let w = self.width();
        &self.data[k * w..(k + 1) * w]
    }

    pub(crate) fn push(&mut self, t: f64, q: &[f64], qd: &[f64], qdd: &[f64], tau: &[f64], energies: [f64; 4]) {
        debug_assert!(self.data.len() < self.data.capacity(), "trajectory sized at setup");
        self.data.push(t);
        self.data.extend_from_slice(q);
        self.data.extend_from_slice(qd);
        self.data.extend_from_slice(qdd);
        self.data.extend_from_slice(tau);
        self.data.extend_from_slice(&energies);
    }

    /// Number of joints n.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.n
    }
    /// Number of samples.
    #[must_use]
    pub fn len(&self) -> usize {
        self.data.len() / self.width()
    }
    /// `true` if nothing was recorded.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
    /// Time of sample k (s).
    ///
    /// # Panics
    /// If `k >= self.len()` (as every accessor of a sample).
    #[must_use]
    pub fn time(&self, k: usize) -> f64 {
        self.row(k)[0]
    }
    /// Joint coordinates of sample k.
    #[must_use]
    pub fn q(&self, k: usize) -> &[f64] {
        &self.row(k)[1..1 + self.n]
    }
    /// Joint velocities of sample k.
    #[must_use]
    pub fn qd(&self, k: usize) -> &[f64] {
        let n = self.n;
        &self.row(k)[1 + n..1 + 2 * n]
    }
    /// Joint accelerations of sample k.
    #[must_use]
    pub fn qdd(&self, k: usize) -> &[f64] {
        let n = self.n;
        &self.row(k)[1 + 2 * n..1 + 3 * n]
    }
    /// Actuation torques of sample k.
    #[must_use]
    pub fn tau(&self, k: usize) -> &[f64] {
        let n = self.n;
        &self.row(k)[1 + 3 * n..1 + 4 * n]
    }
    /// Kinetic energy of sample k (J).
    #[must_use]
    pub fn kinetic(&self, k: usize) -> f64 {
        self.row(k)[1 + 4 * self.n]
    }
    /// Potential energy of sample k (J).
    #[must_use]
    pub fn potential(&self, k: usize) -> f64 {
        self.row(k)[2 + 4 * self.n]
    }
    /// Energy dissipated by friction up to sample k (J, ≥ 0).
    #[must_use]
    pub fn dissipated(&self, k: usize) -> f64 {
        self.row(k)[3 + 4 * self.n]
    }
    /// Work done by the actuation up to sample k (J).
    #[must_use]
    pub fn actuator_work(&self, k: usize) -> f64 {
        self.row(k)[4 + 4 * self.n]
    }
    /// Mechanical energy kinetic + potential of sample k (J).
    #[must_use]
    pub fn total_energy(&self, k: usize) -> f64 {
        self.kinetic(k) + self.potential(k)
    }
    /// The last sample's index.
    ///
    /// # Panics
    /// If the trajectory is empty (never the case for one returned by a simulation).
    #[must_use]
    pub fn last(&self) -> usize {
        self.len() - 1
    }

    /// The CSV header for n joints:
    /// `t,q1,…,qn,qd1,…,qdn,qdd1,…,qddn,tau1,…,taun,kinetic,potential,dissipated`.
    #[must_use]
    pub fn csv_header(n: usize) -> String {
        let mut h = String::from("t");
        for prefix in ["q", "qd", "qdd", "tau"] {
            for i in 1..=n {
                h.push_str(&format!(",{prefix}{i}"));
            }
        }
        h.push_str(",kinetic,potential,dissipated");
        h
    }

    /// Writes the trajectory as CSV: the [`csv_header`](Self::csv_header) line, then one line
    /// per sample, numbers in Rust's shortest round-trip form (exponent notation below 1e-5 and from
    /// 1e16 on).
    ///
    /// # Errors
    /// [`SimError::Io`] if the writer fails.
    pub fn write_csv<W: Write>(&self, mut w: W) -> Result<(), SimError> {
        let io = |e: std::io::Error| SimError::Io(e.to_string());
        writeln!(w, "{}", Self::csv_header(self.n)).map_err(io)?;
        let cols = 4 * self.n + 4;
        for k in 0..self.len() {
            let row = &self.row(k)[..cols];
            for (j, v) in row.iter().enumerate() {
                if j > 0 {
                    w.write_all(b",").map_err(io)?;
                }
                let a = v.abs();
                if a != 0.0 && !(1e-5..1e16).contains(&a) {
                    write!(w, "{v:e}").map_err(io)?;
                } else {
                    write!(w, "{v}").map_err(io)?;
                }
            }
            w.write_all(b"\n").map_err(io)?;
        }
        w.flush().map_err(io)
    }

    /// [`write_csv`](Self::write_csv) into a string.
    #[must_use]
    pub fn to_csv_string(&self) -> String {
        let mut buf = Vec::new();
        self.write_csv(&mut buf).expect("writing to a Vec cannot fail");
        String::from_utf8(buf).expect("CSV is ASCII")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_layout() {
        assert_eq!(Trajectory::csv_header(2), "t,q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2,kinetic,potential,dissipated");
        let mut tr = Trajectory::with_capacity(1, 2);
        tr.push(0.0, &[1.0], &[2.0], &[3.0], &[4.0], [5.0, 6.0, 7.0, 8.0]);
        tr.push(0.5, &[-1.5], &[0.25], &[1e-20], &[0.0], [0.0, -6.0, 7.5, 9.0]);
        assert_eq!(tr.len(), 2);
        assert_eq!(tr.actuator_work(1), 9.0);
        assert_eq!(tr.total_energy(0), 11.0);
        let csv = tr.to_csv_string();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(
            lines,
            ["t,q1,qd1,qdd1,tau1,kinetic,potential,dissipated", "0,1,2,3,4,5,6,7", "0.5,-1.5,0.25,1e-20,0,0,-6,7.5"]
        );
    }
}
