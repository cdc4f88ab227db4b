//! The streaming form: states in chunks the caller fills, results handed to the caller chunk
//! by chunk, so that 10⁹ states never need to be held at once.

use rnea_dynamics::RneaOptions;

use crate::fk::POSE_WIDTH;
use crate::{
    BatchError, BatchModel, ForwardDynamicsDerivativesOut, RneaDerivativesOut, fk, fk_jacobian, forward_dynamics,
    forward_dynamics_derivatives, mass_matrix, rnea, rnea_derivatives,
};

/// Which quantities a stream computes (the CLI's `--compute tau,M,T,J,qdd,dtau,dqdd`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Quantities {
    /// τ of the full model ([`rnea`], reference key `tau`): needs q, q̇, q̈.
    pub tau: bool,
    /// M of the full model ([`mass_matrix`], `M`): needs q.
    pub mass: bool,
    /// The end-effector pose ([`fk`], `T`): needs q.
    pub pose: bool,
    /// The geometric Jacobian ([`fk_jacobian`], `J`): needs q.
    pub jacobian: bool,
    /// Forward dynamics of the full model ([`forward_dynamics`], `qdd_fd`): needs q, q̇, τ.
    pub qdd: bool,
    /// ∂τ/∂q and ∂τ/∂q̇ of the full model ([`rnea_derivatives`], `dtau_dq`, `dtau_dqd`): needs
    /// q, q̇, q̈.
    pub tau_derivatives: bool,
    /// ∂q̈/∂q, ∂q̈/∂q̇ and ∂q̈/∂τ of the full model ([`forward_dynamics_derivatives`],
    /// `dqdd_dq`, `dqdd_dqd`, `dqdd_dtau`): needs q, q̇, τ.
    pub qdd_derivatives: bool,
}

impl Quantities {
    /// Whether q̇ is read.
    #[must_use]
    pub fn needs_qd(&self) -> bool {
        self.tau || self.qdd || self.tau_derivatives || self.qdd_derivatives
    }

    /// Whether q̈ is read.
    #[must_use]
    pub fn needs_qdd(&self) -> bool {
        self.tau || self.tau_derivatives
    }

    /// Whether the input torques τ_in are read.
    #[must_use]
    pub fn needs_tau_in(&self) -> bool {
        self.qdd || self.qdd_derivatives
    }
}

/// One chunk of states, row-major (rows × n each), filled by the caller of
/// [`for_each_chunk`]: [`push`](Self::push) appends a row and returns its slices to write.
/// The buffers are allocated once, for the chunk's capacity.
#[derive(Debug)]
pub struct StateChunk {
    n: usize,
    capacity: usize,
    len: usize,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
}

/// The slices of one row of a [`StateChunk`], each of length n and zero on entry; the
/// entries a computation does not read may stay zero.
#[derive(Debug)]
pub struct StateRowMut<'a> {
    /// Joint positions (rad or m).
    pub q: &'a mut [f64],
    /// Joint velocities.
    pub qd: &'a mut [f64],
    /// Joint accelerations.
    pub qdd: &'a mut [f64],
    /// Input torques (link side) for forward dynamics.
    pub tau: &'a mut [f64],
}

impl StateChunk {
    fn new(n: usize, capacity: usize) -> Self {
        let z = || vec![0.0; n * capacity];
        Self { n, capacity, len: 0, q: z(), qd: z(), qdd: z(), tau: z() }
    }

    /// Rows the chunk holds at most.
    #[must_use]
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Rows filled.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no row is filled.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Whether the chunk is full.
    #[must_use]
    pub fn is_full(&self) -> bool {
        self.len == self.capacity
    }

    /// Appends a zeroed row and returns it to be written, or `None` if the chunk is full.
    pub fn push(&mut self) -> Option<StateRowMut<'_>> {
        if self.is_full() {
            return None;
        }
        let r = self.len * self.n..(self.len + 1) * self.n;
        self.len += 1;
        let (q, qd, qdd, tau) =
            (&mut self.q[r.clone()], &mut self.qd[r.clone()], &mut self.qdd[r.clone()], &mut self.tau[r]);
        for s in [&mut *q, &mut *qd, &mut *qdd, &mut *tau] {
            s.fill(0.0);
        }
        Some(StateRowMut { q, qd, qdd, tau })
    }

    /// The filled rows of q (len × n).
    #[must_use]
    pub fn q(&self) -> &[f64] {
        &self.q[..self.len * self.n]
    }

    /// The filled rows of q̇.
    #[must_use]
    pub fn qd(&self) -> &[f64] {
        &self.qd[..self.len * self.n]
    }

    /// The filled rows of q̈.
    #[must_use]
    pub fn qdd(&self) -> &[f64] {
        &self.qdd[..self.len * self.n]
    }

    /// The filled rows of τ_in.
    #[must_use]
    pub fn tau(&self) -> &[f64] {
        &self.tau[..self.len * self.n]
    }
}

/// The results of one chunk, handed to the consumer of [`for_each_chunk`]: the chunk's states
/// and a slice per computed quantity (empty for those not asked for), rows as in the states.
#[derive(Debug)]
pub struct ChunkResults<'a> {
    /// Index of the chunk's first row in the stream.
    pub first_row: usize,
    /// The states.
    pub states: &'a StateChunk,
    /// τ, rows × n.
    pub tau: &'a [f64],
    /// M, rows × n².
    pub mass: &'a [f64],
    /// Poses, rows × 16.
    pub poses: &'a [f64],
    /// Jacobians, rows × 6n.
    pub jacobian: &'a [f64],
    /// q̈ of forward dynamics, rows × n.
    pub qdd: &'a [f64],
    /// ∂τ/∂q, rows × n² (row-major n × n per state: row i = τ_i, column j = q_j).
    pub dtau_dq: &'a [f64],
    /// ∂τ/∂q̇, rows × n².
    pub dtau_dqd: &'a [f64],
    /// ∂q̈/∂q, rows × n².
    pub dqdd_dq: &'a [f64],
    /// ∂q̈/∂q̇, rows × n².
    pub dqdd_dqd: &'a [f64],
    /// ∂q̈/∂τ = M⁻¹, rows × n².
    pub dqdd_dtau: &'a [f64],
}

impl ChunkResults<'_> {
    /// Rows in the chunk.
    #[must_use]
    pub fn rows(&self) -> usize {
        self.states.len()
    }
}

/// Streams states through the batch kernels: `fill` gets an emptied [`StateChunk`] of
/// `chunk_rows` rows (at least 1) and pushes up to that many states; the quantities `what` of
/// the filled rows are computed (all cores, SIMD, as the batch functions) and handed to
/// `consume`; this repeats until `fill` leaves the chunk empty. Memory is O(chunk_rows), the
/// buffers allocated once. Returns the number of rows streamed.
///
/// # Errors
/// The first error of `fill` or `consume`, or of a batch kernel (converted with
/// `E: From<BatchError>`, its row counted from the start of the stream).
pub fn for_each_chunk<E, F, C>(
    m: &BatchModel,
    what: Quantities,
    chunk_rows: usize,
    mut fill: F,
    mut consume: C,
) -> Result<usize, E>
where
    E: From<BatchError>,
    F: FnMut(&mut StateChunk) -> Result<(), E>,
    C: FnMut(&ChunkResults<'_>) -> Result<(), E>,
{
    let n = m.dof();
    let cap = chunk_rows.max(1);
    let mut states = StateChunk::new(n, cap);
    let buf = |on: bool, width: usize| if on { vec![0.0; cap * width] } else { Vec::new() };
    let mut tau = buf(what.tau, n);
    let mut mass = buf(what.mass, n * n);
    let mut poses = buf(what.pose || what.jacobian, POSE_WIDTH);
    let mut jac = buf(what.jacobian, 6 * n);
    let mut qdd = buf(what.qdd, n);
    let (dt, dq) = (what.tau_derivatives, what.qdd_derivatives);
    let mut dtau = [buf(dt, n * n), buf(dt, n * n)];
    let mut dqdd = [buf(dq, n * n), buf(dq, n * n), buf(dq, n * n)];
    // the derivatives' own τ or q̈ and Coulomb-kink flags, not handed on
    let mut scratch = buf(dt || dq, n);
    let mut kink = vec![false; if dt || dq { cap * n } else { 0 }];
    let mut first_row = 0usize;
    loop {
        states.len = 0;
        fill(&mut states)?;
        let rows = states.len;
        if rows == 0 {
            return Ok(first_row);
        }
        let at = |quantity: &'static str| move |e: BatchError| E::from(e.of_quantity(quantity).offset_row(first_row));
        let (q, qd, qdd_in, tau_in) = (states.q(), states.qd(), states.qdd(), states.tau());
        let cut = |v: &[f64], w: usize| 0..if v.is_empty() { 0 } else { rows * w };
        let (rt, rm, rp, rj, rq) =
            (cut(&tau, n), cut(&mass, n * n), cut(&poses, POSE_WIDTH), cut(&jac, 6 * n), cut(&qdd, n));
        if what.tau {
            rnea(m, q, qd, qdd_in, &mut tau[rt.clone()]).map_err(at("tau"))?;
        }
        if what.mass {
            mass_matrix(m, q, &mut mass[rm.clone()]).map_err(at("M"))?;
        }
        if what.jacobian {
            fk_jacobian(m, q, &mut poses[rp.clone()], &mut jac[rj.clone()]).map_err(at("T or J"))?;
        } else if what.pose {
            fk(m, q, &mut poses[rp.clone()]).map_err(at("T"))?;
        }
        if what.qdd {
            forward_dynamics(m, q, qd, tau_in, &mut qdd[rq.clone()]).map_err(at("qdd_fd"))?;
        }
        if dt || dq {
            let rd = 0..rows * n * n;
            let (sv, sk) = (&mut scratch[..rows * n], &mut kink[..rows * n]);
            if dt {
                let [a, b] = &mut dtau;
                let (a, b) = (&mut a[rd.clone()], &mut b[rd.clone()]);
                let out = RneaDerivativesOut { tau: sv, dtau_dq: a, dtau_dqd: b, coulomb_kink: sk };
                rnea_derivatives(m, q, qd, qdd_in, RneaOptions::FULL, out).map_err(at("dtau"))?;
            }
            if dq {
                let [a, b, c] = &mut dqdd;
                let (a, b, c) = (&mut a[rd.clone()], &mut b[rd.clone()], &mut c[rd]);
                let out =
                    ForwardDynamicsDerivativesOut { qdd: sv, dqdd_dq: a, dqdd_dqd: b, dqdd_dtau: c, coulomb_kink: sk };
                forward_dynamics_derivatives(m, q, qd, tau_in, RneaOptions::FULL, out).map_err(at("dqdd"))?;
            }
        }
        let results = ChunkResults {
            first_row,
            states: &states,
            tau: &tau[rt],
            mass: &mass[rm],
            poses: if what.pose { &poses[rp] } else { &[] },
            jacobian: &jac[rj],
            qdd: &qdd[rq],
            dtau_dq: &dtau[0][cut(&dtau[0], n * n)],
            dtau_dqd: &dtau[1][cut(&dtau[1], n * n)],
            dqdd_dq: &dqdd[0][cut(&dqdd[0], n * n)],
            dqdd_dqd: &dqdd[1][cut(&dqdd[1], n * n)],
            dqdd_dtau: &dqdd[2][cut(&dqdd[2], n * n)],
        };
        consume(&results)?;
        first_row += rows;
    }
}
