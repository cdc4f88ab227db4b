//! The streaming form: states in chunks the caller fills, results handed to the caller chunk
//! by chunk, so that 10⁹ states never need to be held at once.

use crate::quantity::{Input, Quantity, States, Terms, compute};
use crate::{BatchError, BatchModel, fk_jacobian};

/// Which quantities a stream computes (the CLI's `--compute tau,M,T,J,qdd,dtau,dqdd`): a set
/// of the full model's [`Quantities::STREAMED`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Quantities {
    /// τ of the full model ([`Quantity::Torque`], reference key `tau`): needs q, q̇, q̈.
    pub tau: bool,
    /// M of the full model ([`Quantity::MassMatrix`], `M`): needs q.
    pub mass: bool,
    /// The end-effector pose ([`Quantity::Pose`], `T`): needs q.
    pub pose: bool,
    /// The geometric Jacobian ([`Quantity::Jacobian`], `J`): needs q.
    pub jacobian: bool,
    /// Forward dynamics of the full model ([`Quantity::Acceleration`], `qdd_fd`): needs q, q̇, τ.
    pub qdd: bool,
    /// ∂τ/∂q and ∂τ/∂q̇ of the full model ([`Quantity::TorqueDerivatives`], `dtau_dq`,
    /// `dtau_dqd`): needs q, q̇, q̈.
    pub tau_derivatives: bool,
    /// ∂q̈/∂q, ∂q̈/∂q̇ and ∂q̈/∂τ of the full model ([`Quantity::AccelerationDerivatives`],
    /// `dqdd_dq`, `dqdd_dqd`, `dqdd_dtau`): needs q, q̇, τ.
    pub qdd_derivatives: bool,
}

impl Quantities {
    /// The quantities a stream computes, in the order of its results (a table's columns).
    pub const STREAMED: [Quantity; 7] = [
        Quantity::Torque(Terms::Full),
        Quantity::MassMatrix(Terms::Full),
        Quantity::Pose,
        Quantity::Jacobian,
        Quantity::Acceleration(Terms::Full),
        Quantity::TorqueDerivatives(Terms::Full),
        Quantity::AccelerationDerivatives(Terms::Full),
    ];

    /// Their names, as an error lists them.
    pub const NAMES: &'static str = "tau, M, T, J, qdd, dtau, dqdd";

    /// The flags of [`Quantities::STREAMED`], in its order.
    fn flags(&self) -> [bool; 7] {
        let Self { tau, mass, pose, jacobian, qdd, tau_derivatives, qdd_derivatives } = *self;
        [tau, mass, pose, jacobian, qdd, tau_derivatives, qdd_derivatives]
    }

    /// The flag of `quantity`, if a stream computes it.
    fn flag(&mut self, quantity: Quantity) -> Option<&mut bool> {
        let k = Self::STREAMED.iter().position(|&q| q == quantity)?;
        let Self { tau, mass, pose, jacobian, qdd, tau_derivatives, qdd_derivatives } = self;
        [tau, mass, pose, jacobian, qdd, tau_derivatives, qdd_derivatives].into_iter().nth(k)
    }

    /// The quantities of the set, in the order of [`Quantities::STREAMED`].
    pub fn iter(&self) -> impl Iterator<Item = Quantity> + use<> {
        Self::STREAMED.into_iter().zip(self.flags()).filter_map(|(q, on)| on.then_some(q))
    }

    /// Whether the set holds `quantity`.
    #[must_use]
    pub fn contains(&self, quantity: Quantity) -> bool {
        self.iter().any(|q| q == quantity)
    }

    /// Parses a comma-separated list of names (`tau, M, T, J, qdd, dtau, dqdd`; white space
    /// around a name is ignored).
    ///
    /// # Errors
    /// [`BatchError::EmptyQuantity`] for an empty name, [`BatchError::UnknownQuantity`] for a
    /// name that is none of [`Quantities::STREAMED`], [`BatchError::RepeatedQuantity`] for a
    /// name given twice.
    pub fn parse(text: &str) -> Result<Self, BatchError> {
        let mut set = Self::default();
        for name in text.split(',').map(str::trim) {
            if name.is_empty() {
                return Err(BatchError::EmptyQuantity { known: Self::NAMES });
            }
            let unknown = || BatchError::UnknownQuantity { name: name.to_string(), known: Self::NAMES };
            let quantity = Quantity::from_name(name).ok_or_else(unknown)?;
            let flag = set.flag(quantity).ok_or_else(unknown)?;
            if *flag {
                return Err(BatchError::RepeatedQuantity { name: name.to_string() });
            }
            *flag = true;
        }
        Ok(set)
    }

    /// Whether a quantity of the set reads `input`.
    #[must_use]
    pub fn reads(&self, input: Input) -> bool {
        self.iter().any(|q| q.reads(input))
    }

    /// Whether q̇ is read.
    #[must_use]
    pub fn needs_qd(&self) -> bool {
        self.reads(Input::Qd)
    }

    /// Whether q̈ is read.
    #[must_use]
    pub fn needs_qdd(&self) -> bool {
        self.reads(Input::Qdd)
    }

    /// Whether the input torques τ_in are read.
    #[must_use]
    pub fn needs_tau_in(&self) -> bool {
        self.reads(Input::Tau)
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
    let flags = what.flags();
    // one buffer per quantity of [`Quantities::STREAMED`], empty for those not asked for
    let mut bufs: [Vec<f64>; 7] =
        std::array::from_fn(|k| if flags[k] { vec![0.0; cap * Quantities::STREAMED[k].width(n)] } else { Vec::new() });
    let (pose, jacobian) = (2, 3);
    let mut first_row = 0usize;
    loop {
        states.len = 0;
        fill(&mut states)?;
        let rows = states.len;
        if rows == 0 {
            return Ok(first_row);
        }
        let at = |quantity: &'static str| move |e: BatchError| E::from(e.of_quantity(quantity).offset_row(first_row));
        let inputs = States { q: states.q(), qd: states.qd(), qdd: states.qdd(), tau: states.tau() };
        let used = |k: usize| rows * Quantities::STREAMED[k].width(n);
        for (k, quantity) in Quantities::STREAMED.into_iter().enumerate().filter(|&(k, _)| flags[k]) {
            if k == pose && flags[jacobian] {
                // the poses come with the Jacobians
                continue;
            }
            if k == jacobian && flags[pose] {
                let [.., t, j, _, _, _] = &mut bufs;
                let (t, j) = (&mut t[..used(pose)], &mut j[..used(jacobian)]);
                fk_jacobian(m, inputs.q, t, j).map_err(at("T or J"))?;
                continue;
            }
            compute(m, quantity, inputs, &mut bufs[k][..used(k)]).map_err(at(quantity.result_name()))?;
        }
        let part = |k: usize, p: usize| {
            let len = rows * Quantities::STREAMED[k].shape(n).len();
            if flags[k] { &bufs[k][p * len..(p + 1) * len] } else { &[][..] }
        };
        let results = ChunkResults {
            first_row,
            states: &states,
            tau: part(0, 0),
            mass: part(1, 0),
            poses: part(pose, 0),
            jacobian: part(jacobian, 0),
            qdd: part(4, 0),
            dtau_dq: part(5, 0),
            dtau_dqd: part(5, 1),
            dqdd_dq: part(6, 0),
            dqdd_dqd: part(6, 1),
            dqdd_dtau: part(6, 2),
        };
        consume(&results)?;
        first_row += rows;
    }
}
