//! The recorded output of a simulation.

use std::io::Write;

use crate::SimError;

/// One sample of a run as the simulator records it, borrowed from the simulator (the argument
/// of the callback of [`Simulator::simulate_with`](crate::Simulator::simulate_with)): what one
/// [`Trajectory`] row holds. Units as in [`Trajectory`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<'a> {
    /// Time (s).
    pub t: f64,
    /// Joint coordinates, length n.
    pub q: &'a [f64],
    /// Joint velocities, length n.
    pub qd: &'a [f64],
    /// Joint accelerations, length n.
    pub qdd: &'a [f64],
    /// Actuation torques, length n.
    pub tau: &'a [f64],
    /// Kinetic energy (J).
    pub kinetic: f64,
    /// Potential energy (J).
    pub potential: f64,
    /// Energy dissipated by friction since the start (J).
    pub dissipated: f64,
    /// Work done by the actuation since the start (J).
    pub actuator_work: f64,
}

impl Sample<'_> {
    /// Writes the sample as one CSV line in the layout of [`Trajectory::csv_header`] (the
    /// format of [`Trajectory::write_csv`]).
    ///
    /// # Errors
    /// Those of the writer.
    pub fn write_csv_row<W: Write + ?Sized>(&self, w: &mut W) -> std::io::Result<()> {
        write_csv_number(w, self.t)?;
        for v in [self.q, self.qd, self.qdd, self.tau].into_iter().flatten() {
            w.write_all(b",")?;
            write_csv_number(w, *v)?;
        }
        for v in [self.kinetic, self.potential, self.dissipated] {
            w.write_all(b",")?;
            write_csv_number(w, v)?;
        }
        w.write_all(b"\n")
    }
}

/// One CSV number: Rust's shortest round-trip form, in exponent notation below 1e-5 and from
/// 1e16 on.
fn write_csv_number<W: Write + ?Sized>(w: &mut W, v: f64) -> std::io::Result<()> {
    let a = v.abs();
    if a != 0.0 && !(1e-5..1e16).contains(&a) { write!(w, "{v:e}") } else { write!(w, "{v}") }
}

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
        Self { n, data: Vec::with_capacity(rows * Self::row_values(n)) }
    }

    /// An empty trajectory of an n-joint robot, to be filled with [`push_sample`](Self::push_sample)
    /// (e.g. every k-th sample of [`Simulator::simulate_with`](crate::Simulator::simulate_with)).
    #[must_use]
    pub fn new(n: usize) -> Self {
        Self { n, data: Vec::new() }
    }

    /// Numbers stored per sample of an n-joint robot: 4n + 5.
    #[must_use]
    pub fn row_values(n: usize) -> usize {
        4 * n + Self::WIDTH_EXTRA
    }

    /// Appends a sample (its vectors must have the trajectory's length n).
    ///
    /// # Panics
    /// If a vector of the sample does not have length n.
    pub fn push_sample(&mut self, s: &Sample<'_>) {
        for v in [s.q, s.qd, s.qdd, s.tau] {
            assert_eq!(v.len(), self.n, "sample of another robot");
        }
        self.data.reserve(self.width());
        self.push_row(s.t, s.q, s.qd, s.qdd, s.tau, [s.kinetic, s.potential, s.dissipated, s.actuator_work]);
    }

    /// Sample k.
    ///
    /// # Panics
    /// If `k >= self.len()`.
    #[must_use]
    pub fn sample(&self, k: usize) -> Sample<'_> {
        Sample {
            t: self.time(k),
            q: self.q(k),
            qd: self.qd(k),
            qdd: self.qdd(k),
            tau: self.tau(k),
            kinetic: self.kinetic(k),
            potential: self.potential(k),
            dissipated: self.dissipated(k),
            actuator_work: self.actuator_work(k),
        }
    }

    fn width(&self) -> usize {
        4 * self.n + Self::WIDTH_EXTRA
    }

    fn row(&self, k: usize) -> &[f64] {
        let w = self.width();
        &self.data[k * w..(k + 1) * w]
    }

    fn push_row(&mut self, t: f64, q: &[f64], qd: &[f64], qdd: &[f64], tau: &[f64], energies: [f64; 4]) {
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
        for k in 0..self.len() {
            self.sample(k).write_csv_row(&mut w).map_err(io)?;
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
        tr.push_row(0.0, &[1.0], &[2.0], &[3.0], &[4.0], [5.0, 6.0, 7.0, 8.0]);
        tr.push_row(0.5, &[-1.5], &[0.25], &[1e-20], &[0.0], [0.0, -6.0, 7.5, 9.0]);
        assert_eq!(tr.len(), 2);
        assert_eq!(tr.actuator_work(1), 9.0);
        assert_eq!(tr.total_energy(0), 11.0);
        let csv = tr.to_csv_string();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(
            lines,
            ["t,q1,qd1,qdd1,tau1,kinetic,potential,dissipated", "0,1,2,3,4,5,6,7", "0.5,-1.5,0.25,1e-20,0,0,-6,7.5"]
        );
        // a trajectory rebuilt sample by sample is the same, and writes the same rows
        let mut copy = Trajectory::new(1);
        for k in 0..tr.len() {
            copy.push_sample(&tr.sample(k));
        }
        assert_eq!(copy, tr);
        let mut row = Vec::new();
        tr.sample(1).write_csv_row(&mut row).unwrap();
        assert_eq!(String::from_utf8(row).unwrap(), format!("{}\n", lines[2]));
    }
}
