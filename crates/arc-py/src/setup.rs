//! The nested dict of a whole experiment ↔ `biped_dyn::simulation::Setup`.
//!
//! The schema (documented field by field in `python/arcbiped/config.py`, which writes it) has
//! six sections: `robot`, `gait`, `controller` (with `gains`), `uncertainty`, `noise` (a dict
//! or None) and `simulation` (with `integrator`, `timing`, `limits`, `initial`). Reading is
//! strict and starts from `Setup::paper(case)` for the dict's `controller.case` (default
//! `"arc"`): a missing key keeps the paper's value, an unknown key, a wrong type, a wrong
//! length or an out-of-range number raises naming the key path, e.g.
//! `InvalidParameterError("controller.gains.phi: expected a positive number, got -1")`.
//! Range checks here are the simple per-value ones (sign, interval); the core re-validates
//! everything when it builds the objects (positive definiteness, Hurwitz, IK reachability).
//! Writing ([`setup_to_dict`]) gives the full explicit form (every matrix as a nested list).

use arc_core::control::ControlError;
use biped_dyn::gait::GaitError;
use biped_dyn::simulation::{
    ControlTiming, ControllerCase, IntegratorChoice, NoiseSpec, Setup, SetupError,
};
use biped_dyn::{NDOF, NPARAMS, Side};
use nalgebra::DMatrix;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList};

use crate::errors::{ErrorKind, dynamics_kind, new_err};

/// The controller case names, in the order the error messages list them.
const CASES: [&str; 5] = ["io_pd", "ac", "rc", "arc", "computed_torque"];

/// A per-value range requirement.
#[derive(Clone, Copy)]
enum Check {
    Finite,
    Positive,
    NonNegative,
    Negative,
    /// In [0, 1).
    UnitHalfOpen,
}

impl Check {
    fn ok(self, v: f64) -> bool {
        v.is_finite()
            && match self {
                Check::Finite => true,
                Check::Positive => v > 0.0,
                Check::NonNegative => v >= 0.0,
                Check::Negative => v < 0.0,
                Check::UnitHalfOpen => (0.0..1.0).contains(&v),
            }
    }

    fn describe(self) -> &'static str {
        match self {
            Check::Finite => "a finite number",
            Check::Positive => "a positive number",
            Check::NonNegative => "a non-negative number",
            Check::Negative => "a negative number",
            Check::UnitHalfOpen => "a number in [0, 1)",
        }
    }
}

fn repr(value: &Bound<'_, PyAny>) -> String {
    value
        .repr()
        .map_or_else(|_| "<unprintable>".to_owned(), |r| r.to_string())
}

/// One dict of the schema at a key path, with its allowed keys.
struct Section<'py> {
    py: Python<'py>,
    dict: Bound<'py, PyDict>,
    path: String,
}

impl<'py> Section<'py> {
    /// Checks that `value` is a dict whose keys are all strings in `allowed`.
    fn new(value: &Bound<'py, PyAny>, path: &str, allowed: &[&str]) -> PyResult<Self> {
        let py = value.py();
        let dict = value.cast::<PyDict>().map_err(|_| {
            new_err(
                py,
                ErrorKind::InvalidParameter,
                format!(
                    "{}: expected a dict (table), got {}",
                    display_path(path),
                    repr(value)
                ),
            )
        })?;
        for key in dict.keys() {
            let name: String = key.extract().map_err(|_| {
                new_err(
                    py,
                    ErrorKind::InvalidParameter,
                    format!(
                        "{}: keys must be strings, got {}",
                        display_path(path),
                        repr(&key)
                    ),
                )
            })?;
            if !allowed.contains(&name.as_str()) {
                return Err(new_err(
                    py,
                    ErrorKind::InvalidParameter,
                    format!(
                        "{}: unknown key (expected one of: {})",
                        join(path, &name),
                        allowed.join(", ")
                    ),
                ));
            }
        }
        Ok(Self {
            py,
            dict: dict.clone(),
            path: path.to_owned(),
        })
    }

    fn key(&self, key: &str) -> String {
        join(&self.path, key)
    }

    fn err(&self, kind: ErrorKind, key: &str, msg: impl std::fmt::Display) -> PyErr {
        new_err(self.py, kind, format!("{}: {msg}", self.key(key)))
    }

    fn get(&self, key: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.dict.get_item(key)
    }

    /// A sub-dict, if present.
    fn section(&self, key: &str, allowed: &[&str]) -> PyResult<Option<Section<'py>>> {
        match self.get(key)? {
            None => Ok(None),
            Some(v) => Ok(Some(Section::new(&v, &self.key(key), allowed)?)),
        }
    }

    fn number(&self, key: &str, value: &Bound<'py, PyAny>, check: Check) -> PyResult<f64> {
        let bad = || {
            self.err(
                ErrorKind::InvalidParameter,
                key,
                format!("expected {}, got {}", check.describe(), repr(value)),
            )
        };
        if value.is_instance_of::<PyBool>() {
            return Err(bad());
        }
        let v: f64 = value.extract().map_err(|_| bad())?;
        if check.ok(v) { Ok(v) } else { Err(bad()) }
    }

    fn f64(&self, key: &str, check: Check, target: &mut f64) -> PyResult<()> {
        if let Some(v) = self.get(key)? {
            *target = self.number(key, &v, check)?;
        }
        Ok(())
    }

    fn opt_f64(&self, key: &str, check: Check, target: &mut Option<f64>) -> PyResult<()> {
        if let Some(v) = self.get(key)? {
            *target = if v.is_none() {
                None
            } else {
                Some(self.number(key, &v, check)?)
            };
        }
        Ok(())
    }

    fn integer(&self, key: &str, value: &Bound<'py, PyAny>, min: u64) -> PyResult<u64> {
        let bad = || {
            self.err(
                ErrorKind::InvalidParameter,
                key,
                format!("expected an integer >= {min}, got {}", repr(value)),
            )
        };
        if value.is_instance_of::<PyBool>() {
            return Err(bad());
        }
        let v: u64 = value.extract().map_err(|_| bad())?;
        if v >= min { Ok(v) } else { Err(bad()) }
    }

    fn usize(&self, key: &str, min: u64, target: &mut usize) -> PyResult<()> {
        if let Some(v) = self.get(key)? {
            let n = self.integer(key, &v, min)?;
            *target = usize::try_from(n).map_err(|_| {
                self.err(
                    ErrorKind::InvalidParameter,
                    key,
                    format!("{n} is too large"),
                )
            })?;
        }
        Ok(())
    }

    fn bool(&self, key: &str, target: &mut bool) -> PyResult<()> {
        if let Some(v) = self.get(key)? {
            if !v.is_instance_of::<PyBool>() {
                return Err(self.err(
                    ErrorKind::InvalidParameter,
                    key,
                    format!("expected true or false, got {}", repr(&v)),
                ));
            }
            *target = v.extract()?;
        }
        Ok(())
    }

    fn string(&self, key: &str) -> PyResult<Option<String>> {
        match self.get(key)? {
            None => Ok(None),
            Some(v) => v.extract::<String>().map(Some).map_err(|_| {
                self.err(
                    ErrorKind::InvalidParameter,
                    key,
                    format!("expected a string, got {}", repr(&v)),
                )
            }),
        }
    }

    /// A sequence of numbers (not a string).
    fn numbers(&self, key: &str, value: &Bound<'py, PyAny>, check: Check) -> PyResult<Vec<f64>> {
        if value.extract::<String>().is_ok() {
            return Err(self.err(
                ErrorKind::InvalidParameter,
                key,
                format!("expected a list of numbers, got {}", repr(value)),
            ));
        }
        let items: Vec<Bound<'py, PyAny>> = value.extract().map_err(|_| {
            self.err(
                ErrorKind::InvalidParameter,
                key,
                format!("expected a list of numbers, got {}", repr(value)),
            )
        })?;
        items
            .iter()
            .enumerate()
            .map(|(i, item)| self.number(&format!("{key}[{i}]"), item, check))
            .collect()
    }

    fn fixed(
        &self,
        key: &str,
        value: &Bound<'py, PyAny>,
        n: usize,
        check: Check,
    ) -> PyResult<Vec<f64>> {
        let v = self.numbers(key, value, check)?;
        if v.len() == n {
            Ok(v)
        } else {
            Err(self.err(
                ErrorKind::Shape,
                key,
                format!("expected {n} values, got {}", v.len()),
            ))
        }
    }

    /// Exactly `target.len()` numbers.
    fn array(&self, key: &str, check: Check, target: &mut [f64]) -> PyResult<()> {
        if let Some(v) = self.get(key)? {
            target.copy_from_slice(&self.fixed(key, &v, target.len(), check)?);
        }
        Ok(())
    }

    /// A scalar (broadcast to every entry) or exactly `target.len()` numbers.
    fn scalar_or_array(&self, key: &str, check: Check, target: &mut [f64]) -> PyResult<()> {
        if let Some(v) = self.get(key)? {
            if v.extract::<f64>().is_ok() && !v.is_instance_of::<PyBool>() {
                target.fill(self.number(key, &v, check)?);
            } else {
                target.copy_from_slice(&self.fixed(key, &v, target.len(), check)?);
            }
        }
        Ok(())
    }

    fn opt_tuple<const N: usize>(
        &self,
        key: &str,
        checks: [Check; N],
        target: &mut Option<[f64; N]>,
    ) -> PyResult<()> {
        if let Some(v) = self.get(key)? {
            *target = if v.is_none() {
                None
            } else {
                let values = self.fixed(key, &v, N, Check::Finite)?;
                let mut out = [0.0; N];
                for (i, (x, c)) in values.iter().zip(checks).enumerate() {
                    if !c.ok(*x) {
                        return Err(self.err(
                            ErrorKind::InvalidParameter,
                            &format!("{key}[{i}]"),
                            format!("expected {}, got {x}", c.describe()),
                        ));
                    }
                    out[i] = *x;
                }
                Some(out)
            };
        }
        Ok(())
    }

    /// A scalar s (meaning s·I) or an n × n nested list.
    fn matrix(&self, key: &str, n: usize, target: &mut DMatrix<f64>) -> PyResult<()> {
        let Some(v) = self.get(key)? else {
            return Ok(());
        };
        if v.extract::<f64>().is_ok() && !v.is_instance_of::<PyBool>() {
            *target = DMatrix::identity(n, n) * self.number(key, &v, Check::Finite)?;
            return Ok(());
        }
        let shape_err = |got: String| {
            self.err(
                ErrorKind::Shape,
                key,
                format!(
                    "expected a number (times the identity) or a {n}x{n} nested list, got {got}"
                ),
            )
        };
        let rows: Vec<Bound<'py, PyAny>> = v.extract().map_err(|_| shape_err(repr(&v)))?;
        if rows.len() != n {
            return Err(shape_err(format!("{} rows", rows.len())));
        }
        let mut m = DMatrix::zeros(n, n);
        for (i, row) in rows.iter().enumerate() {
            let values = self.numbers(&format!("{key}[{i}]"), row, Check::Finite)?;
            if values.len() != n {
                return Err(shape_err(format!("{} entries in row {i}", values.len())));
            }
            for (j, x) in values.iter().enumerate() {
                m[(i, j)] = *x;
            }
        }
        *target = m;
        Ok(())
    }
}

fn display_path(path: &str) -> &str {
    if path.is_empty() { "setup" } else { path }
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_owned()
    } else if key.starts_with('[') {
        format!("{path}{key}")
    } else {
        format!("{path}.{key}")
    }
}

fn parse_case(py: Python<'_>, setup: &Bound<'_, PyAny>) -> PyResult<ControllerCase> {
    let Ok(dict) = setup.cast::<PyDict>() else {
        return Ok(ControllerCase::Arc);
    };
    let Some(controller) = dict.get_item("controller")? else {
        return Ok(ControllerCase::Arc);
    };
    let Ok(controller) = controller.cast::<PyDict>() else {
        return Ok(ControllerCase::Arc);
    };
    let Some(case) = controller.get_item("case")? else {
        return Ok(ControllerCase::Arc);
    };
    let bad = || {
        new_err(
            py,
            ErrorKind::InvalidParameter,
            format!(
                "controller.case: unknown controller case {} (expected one of: {})",
                repr(&case),
                CASES.join(", ")
            ),
        )
    };
    let name: String = case.extract().map_err(|_| bad())?;
    ControllerCase::from_name(&name).ok_or_else(bad)
}

const TOP_KEYS: [&str; 6] = [
    "robot",
    "gait",
    "controller",
    "uncertainty",
    "noise",
    "simulation",
];
const ROBOT_KEYS: [&str; 11] = [
    "lower_limb_length",
    "upper_limb_length",
    "trunk_length",
    "hip_width",
    "masses",
    "lower_limb_radius",
    "upper_limb_radius",
    "trunk_depth",
    "trunk_width",
    "trunk_com_height",
    "gravity",
];
const GAIT_KEYS: [&str; 16] = [
    "step_period",
    "step_length",
    "step_width",
    "pelvis_height",
    "pelvis_sway",
    "swing_clearance",
    "touchdown_vertical_speed",
    "first_side",
    "bezier_degree",
    "fit_samples",
    "check_samples",
    "min_swing_height",
    "phase_range",
    "mass_floor",
    "guard_arm_fraction",
    "strict_checks",
];
const CONTROLLER_KEYS: [&str; 5] = ["case", "gains", "kp", "kd", "torque_limit"];
const GAIN_KEYS: [&str; 15] = [
    "a_c",
    "b_c",
    "c_c",
    "d_c",
    "k_xi",
    "k_s",
    "phi",
    "eps1",
    "eps2",
    "gamma",
    "beta_min",
    "beta_max",
    "eps_beta",
    "h_f",
    "beta_hat0",
];
const UNCERTAINTY_KEYS: [&str; 3] = ["baseline", "square_wave", "friction"];
const NOISE_KEYS: [&str; 4] = ["seed", "period", "sigma_q", "sigma_qd"];
const SIMULATION_KEYS: [&str; 6] = [
    "steps",
    "integrator",
    "timing",
    "record_period",
    "limits",
    "initial",
];
const LIMIT_KEYS: [&str; 3] = ["min_hip_height", "scuff_depth", "min_step_fraction"];
const INITIAL_KEYS: [&str; 3] = ["start_phase", "position_error", "velocity_error"];

/// Reads a setup dict (module doc). `path` prefixes error messages (e.g. `"setups[3]"`).
///
/// # Errors
/// `InvalidParameterError` (unknown key, wrong type, out of range), `ShapeError` (wrong length).
pub fn setup_from_dict(value: &Bound<'_, PyAny>) -> PyResult<Setup> {
    let py = value.py();
    let case = parse_case(py, value)?;
    let mut s = Setup::paper(case);
    let top = Section::new(value, "", &TOP_KEYS)?;

    if let Some(r) = top.section("robot", &ROBOT_KEYS)? {
        let p = &mut s.plant;
        r.f64(
            "lower_limb_length",
            Check::Positive,
            &mut p.lower_limb_length,
        )?;
        r.f64(
            "upper_limb_length",
            Check::Positive,
            &mut p.upper_limb_length,
        )?;
        r.f64("trunk_length", Check::Positive, &mut p.trunk_length)?;
        r.f64("hip_width", Check::Positive, &mut p.hip_width)?;
        r.array("masses", Check::Positive, &mut p.masses)?;
        r.f64(
            "lower_limb_radius",
            Check::Positive,
            &mut p.lower_limb_radius,
        )?;
        r.f64(
            "upper_limb_radius",
            Check::Positive,
            &mut p.upper_limb_radius,
        )?;
        r.f64("trunk_depth", Check::Positive, &mut p.trunk_depth)?;
        r.f64("trunk_width", Check::Positive, &mut p.trunk_width)?;
        r.f64(
            "trunk_com_height",
            Check::NonNegative,
            &mut p.trunk_com_height,
        )?;
        r.f64("gravity", Check::NonNegative, &mut p.gravity)?;
    }

    if let Some(g) = top.section("gait", &GAIT_KEYS)? {
        let spec = &mut s.gait;
        g.f64("step_period", Check::Positive, &mut spec.step_period)?;
        g.f64("step_length", Check::NonNegative, &mut spec.step_length)?;
        g.opt_f64("step_width", Check::NonNegative, &mut spec.step_width)?;
        g.f64("pelvis_height", Check::Positive, &mut spec.pelvis_height)?;
        g.f64("pelvis_sway", Check::Finite, &mut spec.pelvis_sway)?;
        g.f64(
            "swing_clearance",
            Check::Positive,
            &mut spec.swing_clearance,
        )?;
        g.f64(
            "touchdown_vertical_speed",
            Check::Negative,
            &mut spec.touchdown_vertical_speed,
        )?;
        if let Some(name) = g.string("first_side")? {
            s.first_side = Side::from_name(&name).ok_or_else(|| {
                g.err(
                    ErrorKind::InvalidParameter,
                    "first_side",
                    format!("expected 'left' or 'right', got {name:?}"),
                )
            })?;
        }
        let o = &mut s.gait_options;
        g.usize("bezier_degree", 4, &mut o.plan.degree)?;
        g.usize("fit_samples", 2, &mut o.plan.fit_samples)?;
        g.usize("check_samples", 1, &mut o.plan.check_samples)?;
        g.f64(
            "min_swing_height",
            Check::Finite,
            &mut o.plan.min_swing_height,
        )?;
        let mut range = [o.phase_range.min, o.phase_range.max];
        g.array("phase_range", Check::Finite, &mut range)?;
        if range[0] > 0.0 || range[1] < 1.0 {
            return Err(g.err(
                ErrorKind::InvalidParameter,
                "phase_range",
                format!("expected [min <= 0, max >= 1], got {range:?}"),
            ));
        }
        (o.phase_range.min, o.phase_range.max) = (range[0], range[1]);
        g.f64("mass_floor", Check::Positive, &mut o.mass_floor)?;
        g.f64(
            "guard_arm_fraction",
            Check::UnitHalfOpen,
            &mut o.guard_arm_fraction,
        )?;
        g.bool("strict_checks", &mut o.strict_checks)?;
    }

    if let Some(c) = top.section("controller", &CONTROLLER_KEYS)? {
        let spec = &mut s.controller;
        c.f64("kp", Check::Finite, &mut spec.kp)?;
        c.f64("kd", Check::Finite, &mut spec.kd)?;
        c.opt_f64("torque_limit", Check::Positive, &mut spec.torque_limit)?;
        if let Some(k) = c.section("gains", &GAIN_KEYS)? {
            let g = &mut spec.gains;
            k.matrix("a_c", NDOF, &mut g.a_c)?;
            k.matrix("b_c", NDOF, &mut g.b_c)?;
            k.matrix("c_c", NDOF, &mut g.c_c)?;
            k.matrix("d_c", NDOF, &mut g.d_c)?;
            k.matrix("k_xi", NDOF, &mut g.k_xi)?;
            k.matrix("k_s", NDOF, &mut g.k_s)?;
            k.f64("phi", Check::Positive, &mut g.phi)?;
            k.f64("eps1", Check::Positive, &mut g.eps1)?;
            k.f64("eps2", Check::Positive, &mut g.eps2)?;
            k.matrix("gamma", NPARAMS, &mut g.gamma)?;
            k.array("beta_min", Check::Finite, g.beta_min.as_mut_slice())?;
            k.array("beta_max", Check::Finite, g.beta_max.as_mut_slice())?;
            k.scalar_or_array("eps_beta", Check::Positive, g.eps_beta.as_mut_slice())?;
            k.f64("h_f", Check::NonNegative, &mut g.h_f)?;
            k.array("beta_hat0", Check::Finite, g.beta_hat0.as_mut_slice())?;
        }
    }

    if let Some(u) = top.section("uncertainty", &UNCERTAINTY_KEYS)? {
        let spec = &mut s.unmodeled;
        u.bool("baseline", &mut spec.baseline)?;
        let mut sq = spec.square_wave.map(|(a, p)| [a, p]);
        u.opt_tuple("square_wave", [Check::Finite, Check::Positive], &mut sq)?;
        spec.square_wave = sq.map(|[a, p]| (a, p));
        let mut fr = spec.friction.map(|(c, v, b)| [c, v, b]);
        u.opt_tuple(
            "friction",
            [Check::NonNegative, Check::Positive, Check::NonNegative],
            &mut fr,
        )?;
        spec.friction = fr.map(|[c, v, b]| (c, v, b));
    }

    if let Some(v) = top.get("noise")? {
        s.noise = if v.is_none() {
            None
        } else {
            let n = Section::new(&v, "noise", &NOISE_KEYS)?;
            let mut spec = s.noise.unwrap_or(NoiseSpec {
                seed: 0,
                period: 1e-3,
                sigma_q: 0.0,
                sigma_qd: 0.0,
            });
            if let Some(seed) = n.get("seed")? {
                spec.seed = n.integer("seed", &seed, 0)?;
            }
            n.f64("period", Check::Positive, &mut spec.period)?;
            n.f64("sigma_q", Check::NonNegative, &mut spec.sigma_q)?;
            n.f64("sigma_qd", Check::NonNegative, &mut spec.sigma_qd)?;
            Some(spec)
        };
    }

    if let Some(m) = top.section("simulation", &SIMULATION_KEYS)? {
        let cfg = &mut s.simulation;
        m.usize("steps", 1, &mut cfg.steps)?;
        m.f64("record_period", Check::Positive, &mut cfg.record_period)?;
        if let Some(v) = m.get("integrator")? {
            cfg.integrator = parse_integrator(&m.key("integrator"), &v, cfg.integrator)?;
        }
        if let Some(v) = m.get("timing")? {
            cfg.timing = parse_timing(&m.key("timing"), &v, cfg.timing)?;
        }
        if let Some(l) = m.section("limits", &LIMIT_KEYS)? {
            let lim = &mut cfg.limits;
            l.f64("min_hip_height", Check::Finite, &mut lim.min_hip_height)?;
            l.f64("scuff_depth", Check::Positive, &mut lim.scuff_depth)?;
            l.f64(
                "min_step_fraction",
                Check::UnitHalfOpen,
                &mut lim.min_step_fraction,
            )?;
        }
        if let Some(i) = m.section("initial", &INITIAL_KEYS)? {
            let init = &mut cfg.initial;
            i.f64("start_phase", Check::UnitHalfOpen, &mut init.start_phase)?;
            i.scalar_or_array("position_error", Check::Finite, &mut init.position_error)?;
            i.scalar_or_array("velocity_error", Check::Finite, &mut init.velocity_error)?;
        }
    }
    Ok(s)
}

fn parse_integrator(
    path: &str,
    value: &Bound<'_, PyAny>,
    base: IntegratorChoice,
) -> PyResult<IntegratorChoice> {
    let py = value.py();
    let probe = Section::new(value, path, &["method", "rtol", "atol", "dt"])?;
    let method = probe.string("method")?;
    let method = match method.as_deref() {
        None => match base {
            IntegratorChoice::Dopri5 { .. } => "dopri5",
            IntegratorChoice::Rk4 { .. } => "rk4",
        },
        Some("dopri5") => "dopri5",
        Some("rk4") => "rk4",
        Some(other) => {
            return Err(probe.err(
                ErrorKind::InvalidParameter,
                "method",
                format!("expected 'dopri5' or 'rk4', got {other:?}"),
            ));
        }
    };
    if method == "dopri5" {
        let sec = Section::new(value, path, &["method", "rtol", "atol"])?;
        let (mut rtol, mut atol) = match base {
            IntegratorChoice::Dopri5 { rtol, atol } => (rtol, atol),
            IntegratorChoice::Rk4 { .. } => (1e-8, 1e-10),
        };
        sec.f64("rtol", Check::Positive, &mut rtol)?;
        sec.f64("atol", Check::Positive, &mut atol)?;
        Ok(IntegratorChoice::Dopri5 { rtol, atol })
    } else {
        let sec = Section::new(value, path, &["method", "dt"])?;
        let mut dt = match base {
            IntegratorChoice::Rk4 { dt } => dt,
            IntegratorChoice::Dopri5 { .. } => f64::NAN,
        };
        sec.f64("dt", Check::Positive, &mut dt)?;
        if dt.is_nan() {
            return Err(new_err(
                py,
                ErrorKind::InvalidParameter,
                format!("{path}.dt: required for method 'rk4' (step in s)"),
            ));
        }
        Ok(IntegratorChoice::Rk4 { dt })
    }
}

fn parse_timing(
    path: &str,
    value: &Bound<'_, PyAny>,
    base: ControlTiming,
) -> PyResult<ControlTiming> {
    let py = value.py();
    let probe = Section::new(value, path, &["mode", "control_period"])?;
    let mode = match probe.string("mode")?.as_deref() {
        None => match base {
            ControlTiming::Continuous => "continuous",
            ControlTiming::Sampled { .. } => "sampled",
        },
        Some("continuous") => "continuous",
        Some("sampled") => "sampled",
        Some(other) => {
            return Err(probe.err(
                ErrorKind::InvalidParameter,
                "mode",
                format!("expected 'continuous' or 'sampled', got {other:?}"),
            ));
        }
    };
    if mode == "continuous" {
        Section::new(value, path, &["mode"])?;
        Ok(ControlTiming::Continuous)
    } else {
        let mut period = match base {
            ControlTiming::Sampled { period } => period,
            ControlTiming::Continuous => f64::NAN,
        };
        probe.f64("control_period", Check::Positive, &mut period)?;
        if period.is_nan() {
            return Err(new_err(
                py,
                ErrorKind::InvalidParameter,
                format!("{path}.control_period: required for mode 'sampled' (s)"),
            ));
        }
        Ok(ControlTiming::Sampled { period })
    }
}

fn matrix_list<'py>(py: Python<'py>, m: &DMatrix<f64>) -> PyResult<Bound<'py, PyList>> {
    let rows: Vec<Vec<f64>> = m.row_iter().map(|r| r.iter().copied().collect()).collect();
    PyList::new(py, rows)
}

/// The full explicit dict of a setup (every key, every matrix as a nested list).
///
/// # Errors
/// Only if Python objects cannot be created.
pub fn setup_to_dict<'py>(py: Python<'py>, s: &Setup) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);

    let r = PyDict::new(py);
    let p = &s.plant;
    r.set_item("lower_limb_length", p.lower_limb_length)?;
    r.set_item("upper_limb_length", p.upper_limb_length)?;
    r.set_item("trunk_length", p.trunk_length)?;
    r.set_item("hip_width", p.hip_width)?;
    r.set_item("masses", p.masses.to_vec())?;
    r.set_item("lower_limb_radius", p.lower_limb_radius)?;
    r.set_item("upper_limb_radius", p.upper_limb_radius)?;
    r.set_item("trunk_depth", p.trunk_depth)?;
    r.set_item("trunk_width", p.trunk_width)?;
    r.set_item("trunk_com_height", p.trunk_com_height)?;
    r.set_item("gravity", p.gravity)?;
    out.set_item("robot", r)?;

    let g = PyDict::new(py);
    let spec = &s.gait;
    let o = &s.gait_options;
    g.set_item("step_period", spec.step_period)?;
    g.set_item("step_length", spec.step_length)?;
    g.set_item("step_width", spec.step_width)?;
    g.set_item("pelvis_height", spec.pelvis_height)?;
    g.set_item("pelvis_sway", spec.pelvis_sway)?;
    g.set_item("swing_clearance", spec.swing_clearance)?;
    g.set_item("touchdown_vertical_speed", spec.touchdown_vertical_speed)?;
    g.set_item("first_side", s.first_side.name())?;
    g.set_item("bezier_degree", o.plan.degree)?;
    g.set_item("fit_samples", o.plan.fit_samples)?;
    g.set_item("check_samples", o.plan.check_samples)?;
    g.set_item("min_swing_height", o.plan.min_swing_height)?;
    g.set_item("phase_range", vec![o.phase_range.min, o.phase_range.max])?;
    g.set_item("mass_floor", o.mass_floor)?;
    g.set_item("guard_arm_fraction", o.guard_arm_fraction)?;
    g.set_item("strict_checks", o.strict_checks)?;
    out.set_item("gait", g)?;

    let c = PyDict::new(py);
    let spec = &s.controller;
    c.set_item("case", spec.case.name())?;
    let k = PyDict::new(py);
    let gains = &spec.gains;
    k.set_item("a_c", matrix_list(py, &gains.a_c)?)?;
    k.set_item("b_c", matrix_list(py, &gains.b_c)?)?;
    k.set_item("c_c", matrix_list(py, &gains.c_c)?)?;
    k.set_item("d_c", matrix_list(py, &gains.d_c)?)?;
    k.set_item("k_xi", matrix_list(py, &gains.k_xi)?)?;
    k.set_item("k_s", matrix_list(py, &gains.k_s)?)?;
    k.set_item("phi", gains.phi)?;
    k.set_item("eps1", gains.eps1)?;
    k.set_item("eps2", gains.eps2)?;
    k.set_item("gamma", matrix_list(py, &gains.gamma)?)?;
    k.set_item("beta_min", gains.beta_min.as_slice().to_vec())?;
    k.set_item("beta_max", gains.beta_max.as_slice().to_vec())?;
    k.set_item("eps_beta", gains.eps_beta.as_slice().to_vec())?;
    k.set_item("h_f", gains.h_f)?;
    k.set_item("beta_hat0", gains.beta_hat0.as_slice().to_vec())?;
    c.set_item("gains", k)?;
    c.set_item("kp", spec.kp)?;
    c.set_item("kd", spec.kd)?;
    c.set_item("torque_limit", spec.torque_limit)?;
    out.set_item("controller", c)?;

    let u = PyDict::new(py);
    u.set_item("baseline", s.unmodeled.baseline)?;
    u.set_item(
        "square_wave",
        s.unmodeled.square_wave.map(|(a, p)| vec![a, p]),
    )?;
    u.set_item(
        "friction",
        s.unmodeled.friction.map(|(c, v, b)| vec![c, v, b]),
    )?;
    out.set_item("uncertainty", u)?;

    match s.noise {
        None => out.set_item("noise", py.None())?,
        Some(n) => {
            let d = PyDict::new(py);
            d.set_item("seed", n.seed)?;
            d.set_item("period", n.period)?;
            d.set_item("sigma_q", n.sigma_q)?;
            d.set_item("sigma_qd", n.sigma_qd)?;
            out.set_item("noise", d)?;
        }
    }

    let m = PyDict::new(py);
    let cfg = &s.simulation;
    m.set_item("steps", cfg.steps)?;
    let integ = PyDict::new(py);
    match cfg.integrator {
        IntegratorChoice::Dopri5 { rtol, atol } => {
            integ.set_item("method", "dopri5")?;
            integ.set_item("rtol", rtol)?;
            integ.set_item("atol", atol)?;
        }
        IntegratorChoice::Rk4 { dt } => {
            integ.set_item("method", "rk4")?;
            integ.set_item("dt", dt)?;
        }
    }
    m.set_item("integrator", integ)?;
    let timing = PyDict::new(py);
    match cfg.timing {
        ControlTiming::Continuous => timing.set_item("mode", "continuous")?,
        ControlTiming::Sampled { period } => {
            timing.set_item("mode", "sampled")?;
            timing.set_item("control_period", period)?;
        }
    }
    m.set_item("timing", timing)?;
    m.set_item("record_period", cfg.record_period)?;
    let l = PyDict::new(py);
    l.set_item("min_hip_height", cfg.limits.min_hip_height)?;
    l.set_item("scuff_depth", cfg.limits.scuff_depth)?;
    l.set_item("min_step_fraction", cfg.limits.min_step_fraction)?;
    m.set_item("limits", l)?;
    let i = PyDict::new(py);
    i.set_item("start_phase", cfg.initial.start_phase)?;
    i.set_item("position_error", cfg.initial.position_error.to_vec())?;
    i.set_item("velocity_error", cfg.initial.velocity_error.to_vec())?;
    m.set_item("initial", i)?;
    out.set_item("simulation", m)?;
    Ok(out)
}

/// The exception class of a gait error.
#[must_use]
pub fn gait_kind(err: &GaitError) -> ErrorKind {
    match err {
        GaitError::Dimension { .. } => ErrorKind::Shape,
        GaitError::NonFiniteInput { .. } => ErrorKind::NonFinite,
        GaitError::Dynamics(inner) => dynamics_kind(inner),
        // an unrealisable gait (IK, plan checks, reset map) is a bad parameter choice too
        _ => ErrorKind::InvalidParameter,
    }
}

fn control_kind(err: &ControlError) -> ErrorKind {
    match err {
        ControlError::Dynamics(inner) => dynamics_kind(inner),
        ControlError::InvalidGain { .. } | ControlError::InvalidSetting { .. } => {
            ErrorKind::InvalidParameter
        }
        _ => ErrorKind::Arc,
    }
}

/// The exception class of a setup error.
#[must_use]
pub fn setup_kind(err: &SetupError) -> ErrorKind {
    match err {
        SetupError::Robot(e) => dynamics_kind(e),
        SetupError::Gait(e) => gait_kind(e),
        SetupError::Control(e) => control_kind(e),
        SetupError::Simulation(_) => ErrorKind::InvalidParameter,
    }
}

/// Maps a setup error to its Python exception; `prefix` names the setup (e.g. `"setups[2]: "`).
#[must_use]
pub fn setup_err(py: Python<'_>, err: &SetupError, prefix: &str) -> PyErr {
    new_err(py, setup_kind(err), format!("{prefix}{err}"))
}

/// The paper's Section V setup for a controller case, as the full explicit dict
/// (`Setup::paper` in Rust).
///
/// :param case: ``"io_pd"``, ``"ac"``, ``"rc"``, ``"arc"`` or ``"computed_torque"``.
/// :raises InvalidParameterError: for an unknown case.
#[pyfunction]
#[pyo3(signature = (case = "arc"))]
pub fn paper_setup<'py>(py: Python<'py>, case: &str) -> PyResult<Bound<'py, PyDict>> {
    let case = ControllerCase::from_name(case).ok_or_else(|| {
        new_err(
            py,
            ErrorKind::InvalidParameter,
            format!(
                "case: unknown controller case {case:?} (expected one of: {})",
                CASES.join(", ")
            ),
        )
    })?;
    setup_to_dict(py, &Setup::paper(case))
}

/// Reads a setup dict strictly (missing keys take the paper's values for its case) and
/// returns the full explicit dict. Builds nothing (no gait planning, no gain checks beyond the
/// per-value ranges).
///
/// :param setup: a (possibly partial) setup dict.
/// :raises InvalidParameterError: unknown key, wrong type, value out of range.
/// :raises ShapeError: wrong length of a list or matrix.
#[pyfunction]
pub fn normalize_setup<'py>(setup: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let s = setup_from_dict(setup)?;
    setup_to_dict(setup.py(), &s)
}
