//! The certificate's settings and preconditions, read from a JSON-like tree and checked before
//! anything runs (docs/theorem1.md): the sampling and search options, the (ω_c, k_ξ) grids of a
//! gain scan, and the setup's certifiability (the ARC law with uniform compensator gains, which
//! the per-joint 2 × 2 search of Theorem 1 needs). Errors name the offending key by its dotted
//! path (`options.sigma[0]: expected a number > 0, got -1`).

use arc_core::stability::SearchSpace;
use serde::Deserialize;
use serde::de::DeserializeOwned;
use serde_json::Value;

use crate::simulation::key_error::check_range;
use crate::simulation::{ControllerCase, KeyError, KeyProblem, Setup};

use super::check_gains;
use super::mass_bounds::RegionSampling;

/// Sampling and search settings.
#[derive(Clone, Debug, PartialEq)]
pub struct CertificateOptions {
    /// Walking-region sampling for k_m, k_M.
    pub region: RegionSampling,
    /// Points per impact on the nominal → actual segment for the reset-map Jacobians (≥ 1).
    pub segment_points: usize,
    /// The Q_z / σ search.
    pub search: SearchSpace,
}

impl Default for CertificateOptions {
    fn default() -> Self {
        Self {
            region: RegionSampling::default(),
            segment_points: 3,
            search: SearchSpace::default(),
        }
    }
}

/// The options tree: every key optional (missing or null: the default).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct OptionsTree {
    segment_points: Option<usize>,
    stride: Option<usize>,
    perturbations: Option<usize>,
    envelope_factor: Option<f64>,
    seed: Option<u64>,
    sigma: Option<Vec<f64>>,
    ratio: Option<Vec<f64>>,
    coupling: Option<Vec<f64>>,
    scale: Option<Vec<f64>>,
    refine_iterations: Option<usize>,
}

/// `value` as a `T`, a key error at `path` otherwise.
fn deserialize<T: DeserializeOwned>(path: &str, value: &Value) -> Result<T, KeyError> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let inner = e.path().to_string();
        let at = if inner == "." {
            path.to_owned()
        } else {
            format!("{path}.{inner}")
        };
        let message = e.inner().to_string();
        let problem = if message.starts_with("unknown field") {
            KeyProblem::Unknown
        } else if message.starts_with("invalid type") {
            KeyProblem::Type
        } else {
            KeyProblem::Invalid
        };
        KeyError::new(at, problem, message)
    })
}

/// A non-empty list whose every element satisfies `ok`.
fn check_list(
    path: &str,
    values: &[f64],
    ok: fn(f64) -> bool,
    requirement: &str,
) -> Result<(), KeyError> {
    if values.is_empty() {
        return Err(KeyError::new(
            path,
            KeyProblem::Invalid,
            format!("expected a non-empty list of {requirement}, got []"),
        ));
    }
    for (i, &v) in values.iter().enumerate() {
        if !(ok(v) && v.is_finite()) {
            return Err(KeyError::range(format!("{path}[{i}]"), requirement, v));
        }
    }
    Ok(())
}

fn at_least_one(path: &str, value: usize) -> Result<usize, KeyError> {
    if value >= 1 {
        Ok(value)
    } else {
        Err(KeyError::new(
            path,
            KeyProblem::Invalid,
            format!("expected an integer >= 1, got {value}"),
        ))
    }
}

fn positive(v: f64) -> bool {
    v > 0.0
}

fn open_unit(v: f64) -> bool {
    v > -1.0 && v < 1.0
}

impl CertificateOptions {
    /// Reads an options tree (null: every default) and checks every value: `segment_points`,
    /// `stride` ≥ 1; `envelope_factor` ≥ 0; `sigma`, `ratio`, `scale` non-empty lists of
    /// numbers > 0; `coupling` a non-empty list in (−1, 1). Keys are named `options.<key>`.
    ///
    /// # Errors
    /// The key error of the first unknown key, mistyped or out-of-range value.
    pub fn from_tree(tree: &Value) -> Result<Self, KeyError> {
        let t: OptionsTree = if tree.is_null() {
            OptionsTree::default()
        } else {
            deserialize("options", tree)?
        };
        let mut o = Self::default();
        if let Some(v) = t.segment_points {
            o.segment_points = at_least_one("options.segment_points", v)?;
        }
        if let Some(v) = t.stride {
            o.region.stride = at_least_one("options.stride", v)?;
        }
        if let Some(v) = t.perturbations {
            o.region.perturbations = v;
        }
        if let Some(v) = t.envelope_factor {
            check_range(
                "options.envelope_factor",
                v,
                v >= 0.0,
                "a non-negative number",
            )?;
            o.region.envelope_factor = v;
        }
        if let Some(v) = t.seed {
            o.region.seed = v;
        }
        let lists = [
            (
                "sigma",
                t.sigma,
                &mut o.search.sigma,
                positive as fn(f64) -> bool,
                "numbers > 0",
            ),
            (
                "ratio",
                t.ratio,
                &mut o.search.ratio,
                positive,
                "numbers > 0",
            ),
            (
                "coupling",
                t.coupling,
                &mut o.search.coupling,
                open_unit,
                "numbers in (-1, 1)",
            ),
            (
                "scale",
                t.scale,
                &mut o.search.scale,
                positive,
                "numbers > 0",
            ),
        ];
        for (key, value, field, ok, requirement) in lists {
            if let Some(v) = value {
                check_list(&format!("options.{key}"), &v, ok, requirement)?;
                *field = v;
            }
        }
        if let Some(v) = t.refine_iterations {
            o.search.refine_iterations = v;
        }
        Ok(o)
    }
}

/// Reads one axis of a gain-scan grid (`omegas`: ω_c in rad/s, `k_xis`: k_ξ): a non-empty list
/// of numbers > 0, named `path` in errors.
///
/// # Errors
/// The key error of a mistyped, empty or non-positive grid.
pub fn read_grid(path: &str, tree: &Value) -> Result<Vec<f64>, KeyError> {
    let values: Vec<f64> = deserialize(path, tree)?;
    check_list(path, &values, positive, "numbers > 0")?;
    Ok(values)
}

/// Checks, before anything runs, that a setup can be certified: the ARC law (Theorem 1 is about
/// it) with A_c, B_c, C_c, D_c, K_ξ scalar multiples of I (the per-joint block of the search)
/// and a finite β_M.
///
/// # Errors
/// `controller.case` for another controller, `controller.gains` for non-uniform gains.
pub fn certifiable(setup: &Setup) -> Result<(), KeyError> {
    let case = setup.controller.case;
    if case != ControllerCase::Arc {
        return Err(KeyError::new(
            "controller.case",
            KeyProblem::Invalid,
            format!(
                "Theorem 1 is about the ARC law (case \"arc\"), got {:?}",
                case.name()
            ),
        ));
    }
    check_gains(&setup.controller.gains).map_err(|e| {
        KeyError::new(
            "controller.gains",
            KeyProblem::Invalid,
            format!("{e} (the certificate needs A_c, B_c, C_c, D_c, K_xi = scalar · I)"),
        )
    })
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use super::*;

    #[test]
    fn null_and_empty_trees_give_the_defaults() {
        let d = CertificateOptions::default();
        assert_eq!(CertificateOptions::from_tree(&Value::Null).unwrap(), d);
        assert_eq!(CertificateOptions::from_tree(&json!({})).unwrap(), d);
        let nulls = json!({"sigma": null, "stride": null});
        assert_eq!(CertificateOptions::from_tree(&nulls).unwrap(), d);
    }

    #[test]
    fn set_keys_reach_their_fields() {
        let o = CertificateOptions::from_tree(&json!({
            "segment_points": 2, "stride": 4, "perturbations": 0, "envelope_factor": 1.5,
            "seed": 7, "sigma": [0.5], "ratio": [2], "coupling": [-0.5, 0.5], "scale": [3.0],
            "refine_iterations": 0
        }))
        .unwrap();
        assert_eq!(o.segment_points, 2);
        assert_eq!(o.region.stride, 4);
        assert_eq!(o.region.perturbations, 0);
        assert_eq!(o.region.envelope_factor, 1.5);
        assert_eq!(o.region.seed, 7);
        assert_eq!(o.search.sigma, vec![0.5]);
        assert_eq!(o.search.ratio, vec![2.0]);
        assert_eq!(o.search.coupling, vec![-0.5, 0.5]);
        assert_eq!(o.search.scale, vec![3.0]);
        assert_eq!(o.search.refine_iterations, 0);
    }

    fn error_of(tree: &Value) -> KeyError {
        CertificateOptions::from_tree(tree).unwrap_err()
    }

    #[test]
    fn bad_options_name_their_key() {
        let e = error_of(&json!({"segment_points": 0}));
        assert_eq!(
            (e.path.as_str(), e.problem),
            ("options.segment_points", KeyProblem::Invalid)
        );
        let e = error_of(&json!({"stride": true}));
        assert_eq!(
            (e.path.as_str(), e.problem),
            ("options.stride", KeyProblem::Type)
        );
        let e = error_of(&json!({"sigma": [1.0, -1.0]}));
        assert_eq!(
            (e.path.as_str(), e.problem),
            ("options.sigma[1]", KeyProblem::Invalid)
        );
        let e = error_of(&json!({"coupling": [1.0]}));
        assert_eq!(e.path, "options.coupling[0]");
        let e = error_of(&json!({"scale": []}));
        assert_eq!(e.path, "options.scale");
        let e = error_of(&json!({"envelope_factor": -0.1}));
        assert_eq!(e.path, "options.envelope_factor");
        let e = error_of(&json!({"perturbations": -1}));
        assert_eq!(e.path, "options.perturbations");
        let e = error_of(&json!({"sigmas": [1.0]}));
        assert_eq!(e.problem, KeyProblem::Unknown);
        assert!(e.to_string().contains("sigmas"), "{e}");
    }

    #[test]
    fn grids_must_be_non_empty_and_positive() {
        assert_eq!(
            read_grid("omegas", &json!([10, 20.5])).unwrap(),
            vec![10.0, 20.5]
        );
        assert_eq!(read_grid("omegas", &json!([])).unwrap_err().path, "omegas");
        assert_eq!(
            read_grid("k_xis", &json!([1.0, 0.0])).unwrap_err().path,
            "k_xis[1]"
        );
        let e = read_grid("k_xis", &json!("40")).unwrap_err();
        assert_eq!((e.path.as_str(), e.problem), ("k_xis", KeyProblem::Type));
    }

    #[test]
    fn only_the_arc_law_with_uniform_gains_is_certifiable() {
        certifiable(&Setup::paper(ControllerCase::Arc)).unwrap();
        let e = certifiable(&Setup::paper(ControllerCase::Robust)).unwrap_err();
        assert_eq!(e.path, "controller.case");
        assert!(e.message.contains("ARC law"), "{e}");
        let mut s = Setup::paper(ControllerCase::Arc);
        s.controller.gains.k_xi[(0, 0)] += 1.0;
        let e = certifiable(&s).unwrap_err();
        assert_eq!(e.path, "controller.gains");
        assert!(e.message.contains("scalar"), "{e}");
    }
}
