//! The `Robot` class: loading (built-in names, robot files, URDF, text), the robot as text
//! (TOML, JSON, URDF; pickling through TOML) and the array methods.

use std::path::PathBuf;

use dh_model::{Convention, RobotArg, UrdfOptions};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::arrays::{Input, Lead, common_lead, out_array, output};
use crate::dispatch::{Model, PAR_CHUNK, zeroed};
use crate::error::{memory_error, model_error, try_filled, value_error};
use crate::threads::{ROWS_PER_BLOCK, in_blocks, pool, run_on};
use crate::{derivatives, ik, simulate};
use batch::{Quantity, Terms};

/// A Python object.
type Any<'py> = Bound<'py, PyAny>;

/// A serial robot arm: a Denavit–Hartenberg table with link inertias, drives (rotors, gear
/// ratios, friction), gravity, base and tool. Immutable; safe to share between threads.
///
/// Array methods take one state as arrays of shape (n,) or many as (N, n) (one state per row)
/// and return arrays whose leading dimension mirrors the input's. SI units: m, rad, s, kg,
/// N, N·m. float64 C-contiguous arrays are read without a copy; anything else is converted
/// once. Batches run with the GIL released.
///
/// ``out`` (of every array method that takes it): a numpy array (float64, C-contiguous,
/// writeable, of the result's shape, sharing no memory with an input) filled in place and
/// returned instead of a new array; anything else is a ``ValueError`` (after an error its
/// content is unspecified).
#[pyclass(frozen, module = "serialink", name = "Robot")]
pub(crate) struct PyRobot {
    model: Model,
}

fn parse_convention(text: &str) -> PyResult<Convention> {
    match text {
        "standard" => Ok(Convention::Standard),
        "modified" => Ok(Convention::Modified),
        other => Err(value_error(format!("convention `{other}`: expected \"standard\" or \"modified\""))),
    }
}

fn urdf_options(tip: Option<String>, root: Option<String>, convention: Option<&str>) -> PyResult<UrdfOptions> {
    let mut o = UrdfOptions { tip, root, ..UrdfOptions::default() };
    if let Some(c) = convention {
        o.convention = parse_convention(c)?;
    }
    Ok(o)
}

impl PyRobot {
    fn wrap(robot: dh_model::Robot) -> PyResult<Self> {
        Ok(Self { model: Model::new(robot).map_err(value_error)? })
    }

    fn robot(&self) -> &dh_model::Robot {
        self.model.robot()
    }

    /// The robot's model (robot and batch model).
    pub(crate) fn model(&self) -> &Model {
        &self.model
    }

    /// `quantity` of the states in `args` (name, array-like; `dof` values per state), into a
    /// new array, or into the caller's `out` (see [`out_array`]), which is returned.
    fn compute<'py>(
        &self,
        py: Python<'py>,
        quantity: Quantity,
        args: &[(&'static str, &Any<'py>)],
        out: Option<&Any<'py>>,
    ) -> PyResult<Any<'py>> {
        let n = self.robot().dof();
        let mut inputs = args.iter().map(|(name, obj)| Input::new(name, obj)).collect::<PyResult<Vec<_>>>()?;
        let lead = common_lead(&mut inputs, n)?;
        let trailing = quantity.shape(n).dims().to_vec();
        let slices: Vec<&[f64]> = inputs.iter().map(Input::values).collect();
        let model = &self.model;
        let width = quantity.width(n);
        // one state: on the calling thread (the GIL released), never through a thread pool,
        // whose hand-off would cost ten times the computation
        let one =
            |dst: &mut [f64]| -> PyResult<()> { Ok(py.detach(|| model.eval(quantity, &slices, Lead::One, dst, 0))?) };
        // a batch block by block, Ctrl-C looked for in between (`in_blocks`); errors name the
        // row of the whole call
        let many = |dst: &mut [f64]| {
            in_blocks(py, lead.rows(), ROWS_PER_BLOCK, |r| {
                let block: Vec<&[f64]> = slices.iter().map(|x| &x[r.start * n..r.end * n]).collect();
                model.eval(quantity, &block, Lead::Many(r.len()), &mut dst[r.start * width..r.end * width], r.start)
            })
        };
        let fill = |dst: &mut [f64]| if lead == Lead::One { one(dst) } else { many(dst) };
        if let Some(obj) = out {
            // borrowed while the inputs are: an `out` that overlaps one of them is refused
            let mut array = out_array(obj, &lead.shape(&trailing))?;
            let dst = array.as_slice_mut().map_err(|e| value_error(format!("out: {e}")))?;
            fill(dst)?;
            return Ok(obj.clone());
        }
        let len = lead.rows().checked_mul(width).ok_or_else(|| memory_error("too many states for one result"))?;
        // a large output zeroed by the pool's threads, a small one here (no hand-off)
        let mut result = if len < PAR_CHUNK {
            try_filled(len, 0.0, "the result")?
        } else {
            let pool = pool()?;
            py.detach(|| run_on(pool.as_deref(), || zeroed(len)))?
        };
        fill(&mut result)?;
        output(py, result, lead, &trailing)
    }
}

#[pymethods]
impl PyRobot {
    /// Loads a robot: a built-in name (``"puma560"``, ``"panda"``, ``"stanford"``,
    /// ``"planar<N>"``, ``"pendulum1"``, ``"pendulum3"``) or a robot file (``.toml``,
    /// ``.json``, ``.urdf``). As on the command line, an argument with a path separator or one
    /// of these extensions is a file, anything else a built-in name (write ``"./panda"`` for a
    /// file named ``panda``); a file with another extension or none is read by its content
    /// (URDF if it starts with ``<``). ``tip``, ``root`` (link names) and ``convention``
    /// (``"modified"``, the default, or ``"standard"``) choose the chain and DH convention of a
    /// URDF.
    ///
    /// Raises ``serialink.ModelError`` (a ``ValueError``) for a file that cannot be read,
    /// parsed or validated and for an unknown name.
    #[staticmethod]
    #[pyo3(signature = (robot, *, tip=None, root=None, convention=None))]
    fn load(robot: PathBuf, tip: Option<String>, root: Option<String>, convention: Option<String>) -> PyResult<Self> {
        let arg = robot.to_string_lossy().into_owned();
        let parsed = RobotArg::parse(&arg);
        if matches!(parsed, RobotArg::Urdf(_)) {
            let opts = urdf_options(tip, root, convention.as_deref())?;
            return Self::wrap(dh_model::Robot::from_urdf(&robot, &opts).map_err(model_error)?);
        }
        if tip.is_some() || root.is_some() || convention.is_some() {
            return Err(value_error(format!("tip, root and convention apply to URDF files only, not to `{arg}`")));
        }
        let r = if let RobotArg::File(_) = parsed {
            // an error that names the file already is not prefixed with its name again
            dh_model::Robot::from_file(&robot).map_err(|e| {
                let text = e.to_string();
                model_error(if text.contains(&arg) { text } else { format!("{arg}: {text}") })
            })?
        } else {
            dh_model::Robot::builtin(&arg).map_err(model_error)?
        };
        Self::wrap(r)
    }

    /// A robot from the text of a TOML robot file. Raises ``serialink.ModelError``.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        Self::wrap(dh_model::Robot::from_toml_str(text).map_err(model_error)?)
    }

    /// A robot from the text of a JSON robot file (the reference-data format included).
    /// Raises ``serialink.ModelError``.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        Self::wrap(dh_model::Robot::from_json_str(text).map_err(model_error)?)
    }

    /// A robot from URDF text: the chain ``root`` → ``tip`` (defaults: the tree's root, its
    /// single leaf) as an exact DH table in ``convention`` (``"modified"`` by default).
    /// Raises ``serialink.ModelError``.
    #[staticmethod]
    #[pyo3(signature = (text, *, tip=None, root=None, convention=None))]
    fn from_urdf_string(
        text: &str,
        tip: Option<String>,
        root: Option<String>,
        convention: Option<String>,
    ) -> PyResult<Self> {
        let opts = urdf_options(tip, root, convention.as_deref())?;
        Self::wrap(dh_model::Robot::from_urdf_str(text, &opts).map_err(model_error)?)
    }

    /// The robot as the text of a TOML robot file (``Robot.from_toml`` reads it back unchanged).
    fn to_toml(&self) -> String {
        self.robot().to_spec().to_toml_string()
    }

    /// The robot as the text of a JSON robot file.
    fn to_json(&self) -> String {
        self.robot().to_spec().to_json_string()
    }

    /// The robot as URDF text (``Robot.from_urdf_string`` reads it back with the same
    /// kinematics and dynamics).
    fn to_urdf(&self) -> String {
        self.robot().to_urdf()
    }

    /// Pickling: a robot travels as its TOML text.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let ctor = py.get_type::<PyRobot>().getattr("from_toml")?;
        PyTuple::new(py, [ctor, PyTuple::new(py, [self.to_toml()])?.into_any()])
    }

    fn __repr__(&self) -> String {
        let c = match self.robot().convention() {
            Convention::Standard => "standard",
            Convention::Modified => "modified",
        };
        format!("Robot({:?}, dof={}, convention={c:?})", self.robot().name(), self.robot().dof())
    }

    /// Robots are equal when they are the same robot by value: the same text of their TOML
    /// robot file (``to_toml``), whatever they were loaded from.
    fn __eq__(&self, other: &Self) -> bool {
        std::ptr::eq(self, other) || self.to_toml() == other.to_toml()
    }

    /// A hash of the TOML text, consistent with ``==``.
    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.to_toml().hash(&mut h);
        h.finish()
    }

    /// The robot's name.
    #[getter]
    fn name(&self) -> String {
        self.robot().name().to_string()
    }

    /// The number of joints n.
    #[getter]
    fn dof(&self) -> usize {
        self.robot().dof()
    }

    /// The DH convention: ``"standard"`` or ``"modified"``.
    #[getter]
    fn convention(&self) -> &'static str {
        match self.robot().convention() {
            Convention::Standard => "standard",
            Convention::Modified => "modified",
        }
    }

    /// The joint names, base to tip.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.robot().joints().iter().map(|j| j.name().to_string()).collect()
    }

    /// Gravitational acceleration in the base frame (m/s², shape (3,)).
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.robot().gravity().to_array().to_vec())
    }

    /// Joint limits, shape (n, 2): [min, max] of q per joint (rad or m), -inf/inf where a
    /// joint has none.
    #[getter]
    fn qlim<'py>(&self, py: Python<'py>) -> PyResult<Any<'py>> {
        let v: Vec<f64> =
            self.robot().joints().iter().flat_map(|j| j.qlim().unwrap_or([f64::NEG_INFINITY, f64::INFINITY])).collect();
        output(py, v, crate::arrays::Lead::Many(self.robot().dof()), &[2])
    }

    /// End-effector (tool-frame) pose in the base frame: q (n,) or (N, n) → (4, 4) or
    /// (N, 4, 4). Raises ``ValueError`` for a wrong shape or a NaN/inf.
    /// ``out``: an optional array to fill in place and return (see the class's ``out`` rule).
    #[pyo3(signature = (q, *, out=None))]
    fn fk<'py>(&self, py: Python<'py>, q: &Any<'py>, out: Option<&Any<'py>>) -> PyResult<Any<'py>> {
        self.compute(py, Quantity::Pose, &[("q", q)], out)
    }

    /// Geometric Jacobian of the tool-frame origin in the base frame, rows vx vy vz wx wy wz:
    /// q (n,) or (N, n) → (6, n) or (N, 6, n).
    /// ``out``: an optional array to fill in place and return (see the class's ``out`` rule).
    #[pyo3(signature = (q, *, out=None))]
    fn jacobian<'py>(&self, py: Python<'py>, q: &Any<'py>, out: Option<&Any<'py>>) -> PyResult<Any<'py>> {
        self.compute(py, Quantity::Jacobian, &[("q", q)], out)
    }

    /// Inverse dynamics by recursive Newton–Euler: joint torques (N·m or N) for q (rad or m),
    /// qd, qdd, each (n,) or (N, n); an (n,) or (1, n) argument beside (N, n) ones is used for
    /// every state, as numpy broadcasts. ``rigid=False`` (the default): everything the robot
    /// models (links, rotors, and the friction of its drives: a URDF's
    /// ``<dynamics damping friction>`` adds viscous damping·qd and Coulomb friction·sign(qd);
    /// reference key ``tau``); ``rigid=True``: the links alone (``tau_rigid``), what
    /// Pinocchio's ``rnea`` computes from the same URDF.
    /// ``out``: an optional array to fill in place and return (see the class's ``out`` rule).
    #[pyo3(signature = (q, qd, qdd, *, rigid=false, out=None))]
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: &Any<'py>,
        qd: &Any<'py>,
        qdd: &Any<'py>,
        rigid: bool,
        out: Option<&Any<'py>>,
    ) -> PyResult<Any<'py>> {
        self.compute(py, Quantity::Torque(Terms::of(rigid)), &[("q", q), ("qd", qd), ("qdd", qdd)], out)
    }

    /// Gravity torques g(q) = tau(q, 0, 0) without friction, rotor masses included: q (n,)
    /// or (N, n) → same shape.
    /// ``out``: an optional array to fill in place and return (see the class's ``out`` rule).
    #[pyo3(signature = (q, *, out=None))]
    fn gravity_torques<'py>(&self, py: Python<'py>, q: &Any<'py>, out: Option<&Any<'py>>) -> PyResult<Any<'py>> {
        self.compute(py, Quantity::Gravity, &[("q", q)], out)
    }

    /// Bias torques tau(q, qd, 0) = C(q, qd)·qd + g(q) (+ friction unless ``rigid``): what
    /// ``rnea`` gives with zero acceleration.
    /// ``out``: an optional array to fill in place and return (see the class's ``out`` rule).
    #[pyo3(signature = (q, qd, *, rigid=false, out=None))]
    fn bias<'py>(
        &self,
        py: Python<'py>,
        q: &Any<'py>,
        qd: &Any<'py>,
        rigid: bool,
        out: Option<&Any<'py>>,
    ) -> PyResult<Any<'py>> {
        self.compute(py, Quantity::Bias(Terms::of(rigid)), &[("q", q), ("qd", qd)], out)
    }

    /// Joint-space inertia matrix M(q) by the composite-rigid-body algorithm: q (n,) or
    /// (N, n) → (n, n) or (N, n, n); rotors included unless ``rigid``.
    /// ``out``: an optional array to fill in place and return (see the class's ``out`` rule).
    #[pyo3(signature = (q, *, rigid=false, out=None))]
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Any<'py>,
        rigid: bool,
        out: Option<&Any<'py>>,
    ) -> PyResult<Any<'py>> {
        self.compute(py, Quantity::MassMatrix(Terms::of(rigid)), &[("q", q)], out)
    }

    /// Forward dynamics: the joint accelerations qdd with rnea(q, qd, qdd) = tau (ABA where
    /// it applies, CRBA + Cholesky otherwise). q, qd, tau (n,) or (N, n); ``rigid`` as in
    /// ``rnea``.
    /// ``out``: an optional array to fill in place and return (see the class's ``out`` rule).
    #[pyo3(signature = (q, qd, tau, *, rigid=false, out=None))]
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Any<'py>,
        qd: &Any<'py>,
        tau: &Any<'py>,
        rigid: bool,
        out: Option<&Any<'py>>,
    ) -> PyResult<Any<'py>> {
        self.compute(py, Quantity::Acceleration(Terms::of(rigid)), &[("q", q), ("qd", qd), ("tau", tau)], out)
    }

    /// Analytic derivatives of the inverse dynamics at (q, qd, qdd): a dict with ``tau``
    /// (…, n), ``dtau_dq`` and ``dtau_dqd`` (…, n, n; row i = tau_i, column j = q_j) and
    /// ``coulomb_kink`` (…, n) bool (joints at qd_i = 0 with Coulomb friction, where
    /// ``dtau_dqd`` holds the one-sided value). ``rigid`` as in ``rnea``.
    #[pyo3(signature = (q, qd, qdd, *, rigid=false))]
    fn derivatives<'py>(
        &self,
        py: Python<'py>,
        q: &Any<'py>,
        qd: &Any<'py>,
        qdd: &Any<'py>,
        rigid: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        derivatives::inverse(py, self.model(), [q, qd, qdd], Terms::of(rigid))
    }

    /// Analytic derivatives of the forward dynamics at (q, qd, tau): a dict with ``qdd``
    /// (…, n), ``dqdd_dq``, ``dqdd_dqd``, ``dqdd_dtau`` (= M⁻¹) (…, n, n) and ``coulomb_kink``.
    #[pyo3(signature = (q, qd, tau, *, rigid=false))]
    fn forward_dynamics_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: &Any<'py>,
        qd: &Any<'py>,
        tau: &Any<'py>,
        rigid: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        derivatives::forward(py, self.model(), [q, qd, tau], Terms::of(rigid))
    }

    /// Inverse kinematics of end-effector poses: ``targets`` (4, 4) or (N, 4, 4) homogeneous
    /// transforms in the base frame, ``q0`` start configurations (n,) (used for every target)
    /// or (N, n) (default: zeros; N starts for one target are N solves). ``preset``:
    /// ``"precise"`` (the default: Levenberg–Marquardt with joint limits and random restarts,
    /// converged when the position error is below 1e-9 m and the orientation error below
    /// 1e-9 rad), ``"fast"`` (the same to 1e-6 m / 1e-6 rad) or ``"seed"`` (the seed's damped
    /// least squares, converged when the norm of the whole task error, m and rad mixed, is
    /// below 0.5: a loose rule, an error of tens of centimetres counts as converged).
    /// Returns an ``IkResult`` that unpacks as ``(q, converged, error)``: the solutions
    /// (…, n), whether each met the preset's tolerance (bool), and each remaining task-error
    /// norm (m and rad); its ``tolerance`` (a dict) and ``preset`` say which rule ran.
    #[pyo3(signature = (targets, q0=None, *, preset="precise"))]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        targets: &Any<'py>,
        q0: Option<&Any<'py>>,
        preset: &str,
    ) -> PyResult<ik::IkResult> {
        ik::solve(py, &self.model, targets, q0, preset)
    }

    /// Simulates the arm from (q0, qd0) for ``duration`` seconds under a constant joint
    /// torque ``tau`` (default zero): integrator ``"rk4"`` (default), ``"dopri5"``,
    /// ``"semi_implicit_euler"`` or ``"euler"``, step ``dt`` (s), every ``record_every``-th
    /// step recorded (the first and the last always). Friction with stick–slip unless
    /// ``stick_slip=False``; ``rigid`` as in ``rnea``. Returns a dict of arrays: ``t`` (K,),
    /// ``q``, ``qd``, ``qdd``, ``tau`` (K, n), and the energies ``kinetic``, ``potential``,
    /// ``dissipated``, ``actuator_work`` (K,) in J. Raises ``RuntimeError`` if the state
    /// becomes non-finite; Ctrl-C stops the run within a few tens of milliseconds
    /// (``KeyboardInterrupt``).
    #[pyo3(signature = (q0, qd0=None, *, duration, dt=1e-3, integrator="rk4", record_every=1, tau=None, rigid=false, stick_slip=true))]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        q0: &Any<'py>,
        qd0: Option<&Any<'py>>,
        duration: f64,
        dt: f64,
        integrator: &str,
        record_every: usize,
        tau: Option<&Any<'py>>,
        rigid: bool,
        stick_slip: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let run = simulate::Run { duration, dt, integrator, record_every, rigid, stick_slip };
        simulate::simulate(py, self.robot(), q0, qd0, tau, &run)
    }
}
