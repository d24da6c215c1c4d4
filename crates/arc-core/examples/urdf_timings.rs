//! Prints the per-call time of arc-core's dynamics on a robot loaded from a URDF as JSON (ns per
//! call, the median over repeated batches of calls on 256 fixed states), the arc-core side of
//! `bench/urdf_native.py` against Pinocchio's C++ (`bench/native/pinocchio_timings.cpp`, the
//! same states). Run in release:
//!
//! `cargo run --release -p arc-core --example urdf_timings URDF fixed|floating [BATCHES CALLS]
//! [--ops OP,...]`
//!
//! The states are `bench_states` of crates/biped-dyn/src/timing.rs drawn for n = ndof
//! coordinates (one LCG stream; state k = [q, q̇, q̇_r, q̈_r], q scaled by 0.6, the others by
//! 1.5), in the robot's q order. Operations:
//!
//! - `rnea`: τ = M q̈ + C q̇ + G ([`rnea_into`], q̈ = q̈_r of the state);
//! - `regressor`: the Slotine–Li (Y, f0) with M q̈_r + C(q, q̇) q̇_r + G = Y β + f0
//!   ([`SelectedRegressor::regressor_into`]) for β = the ten parameters of each body's own link
//!   (the child link of its joint; links merged by fixed joints stay in f0), i.e. Pinocchio's
//!   `computeJointTorqueRegressor` columns for the URDF's joints;
//! - `regressor_full`: the full Slotine–Li regressor Y_π (n × 10·nbodies, every body's ten
//!   parameters, [`full_regressor_into`]);
//! - `mass_matrix` (full symmetric M, [`mass_matrix_into`]) and `forward_dynamics`
//!   ([`forward_dynamics_into`] with τ = q̈_r of the state).
//!
//! Each operation is one non-inlined `op_*` function, so that under callgrind
//! (`--toggle-collect=urdf_timings::op_*`) the instructions per call are its inclusive count
//! divided by its call count, with the setup (URDF parsing, state generation) not collected.

use std::hint::black_box;
use std::io::Write;
use std::time::Instant;

use arc_core::algorithms::{
    forward_dynamics_into, full_regressor_into, mass_matrix_into, rnea_into,
};
use arc_core::spatial::{PARAMS_PER_BODY, Transform};
use arc_core::urdf::{BaseKind, Robot, SelectedRegressor, UncertainParameter};
use arc_core::{DynamicsError, Model, Workspace};
use nalgebra::{DMatrix, DVector};

const DEFAULT_BATCHES: usize = 101;
const DEFAULT_CALLS_PER_BATCH: usize = 2048;
const STATES: usize = 256;

/// One state: q, q̇, q̇_r, q̈_r (each of length n).
type State = [Vec<f64>; 4];

/// `bench_states` of crates/biped-dyn/src/timing.rs for `n` coordinates.
fn bench_states(count: usize, n: usize) -> Vec<State> {
    let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = move || {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    (0..count)
        .map(|_| {
            std::array::from_fn(|k| {
                (0..n)
                    .map(|_| next() * if k == 0 { 0.6 } else { 1.5 })
                    .collect()
            })
        })
        .collect()
}

/// The model, its scratch and the outputs of the timed operations.
struct Bench {
    model: Model,
    ws: Workspace,
    regressor: SelectedRegressor,
    vector: Vec<f64>,
    matrix: DMatrix<f64>,
    y: DMatrix<f64>,
    f0: DVector<f64>,
    y_full: DMatrix<f64>,
}

type Operation = fn(&mut Bench, &State) -> Result<f64, DynamicsError>;

#[inline(never)]
fn op_rnea(b: &mut Bench, [q, qd, _, qdd_r]: &State) -> Result<f64, DynamicsError> {
    rnea_into(&b.model, &mut b.ws, q, qd, qdd_r, &mut b.vector)?;
    Ok(b.vector[0])
}

#[inline(never)]
fn op_regressor(b: &mut Bench, [q, qd, qd_r, qdd_r]: &State) -> Result<f64, DynamicsError> {
    b.regressor
        .regressor_into(&b.model, &mut b.ws, q, qd, qd_r, qdd_r, &mut b.y, &mut b.f0)?;
    Ok(b.y[(0, 0)] + b.f0[0])
}

#[inline(never)]
fn op_regressor_full(b: &mut Bench, [q, qd, qd_r, qdd_r]: &State) -> Result<f64, DynamicsError> {
    full_regressor_into(&b.model, &mut b.ws, q, qd, qd_r, qdd_r, &mut b.y_full)?;
    Ok(b.y_full[(0, 0)])
}

#[inline(never)]
fn op_mass_matrix(b: &mut Bench, [q, ..]: &State) -> Result<f64, DynamicsError> {
    mass_matrix_into(&b.model, &mut b.ws, q, &mut b.matrix)?;
    Ok(b.matrix[(0, 0)])
}

#[inline(never)]
fn op_forward_dynamics(b: &mut Bench, [q, qd, _, qdd_r]: &State) -> Result<f64, DynamicsError> {
    forward_dynamics_into(&b.model, &mut b.ws, q, qd, qdd_r, &mut b.vector)?;
    Ok(b.vector[0])
}

const OPERATIONS: [(&str, Operation); 5] = [
    ("rnea", op_rnea),
    ("regressor", op_regressor),
    ("regressor_full", op_regressor_full),
    ("mass_matrix", op_mass_matrix),
    ("forward_dynamics", op_forward_dynamics),
];

/// Each body's own link: the first link fixed to it at the body frame itself.
fn body_links(robot: &Robot) -> Vec<UncertainParameter> {
    let mut seen = vec![false; robot.model().nbodies()];
    robot
        .links()
        .iter()
        .filter_map(|link| {
            let body = link.body?;
            let own = !seen[body] && link.placement == Transform::identity();
            own.then(|| {
                seen[body] = true;
                UncertainParameter::Link(link.name.clone())
            })
        })
        .collect()
}

/// `text` as a JSON string literal.
fn json_string(text: &str) -> String {
    let mut out = String::from("\"");
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut positional = Vec::new();
    let mut only: Option<Vec<String>> = None;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        if arg == "--ops" {
            let list = args.next().ok_or("--ops needs a comma-separated list")?;
            only = Some(list.split(',').map(str::to_owned).collect());
        } else {
            positional.push(arg);
        }
    }
    let [path, base, counts @ ..] = positional.as_slice() else {
        return Err(
            "usage: urdf_timings URDF fixed|floating [BATCHES CALLS] [--ops OP,...]".into(),
        );
    };
    let count = |k: usize, default: usize| -> Result<usize, std::num::ParseIntError> {
        counts
            .get(k)
            .map_or(Ok(default), |c| c.parse::<usize>())
            .map(|c| c.max(1))
    };
    let (batches, calls) = (
        count(0, DEFAULT_BATCHES)?,
        count(1, DEFAULT_CALLS_PER_BATCH)?,
    );
    let unknown = only
        .iter()
        .flatten()
        .find(|n| !OPERATIONS.iter().any(|(op, _)| op == n));
    if let Some(bad) = unknown {
        return Err(format!("unknown operation {bad}").into());
    }

    let robot = Robot::from_urdf(path, base.parse::<BaseKind>()?)?;
    let selection = robot.select_parameters(&body_links(&robot))?;
    let model = robot.model().clone();
    let (n, p, nb) = (model.ndof(), selection.names.len(), model.nbodies());
    let mut bench = Bench {
        ws: Workspace::new(&model),
        regressor: SelectedRegressor::new(&model, &selection),
        vector: vec![0.0; n],
        matrix: DMatrix::zeros(n, n),
        y: DMatrix::zeros(n, p),
        f0: DVector::zeros(n),
        y_full: DMatrix::zeros(n, PARAMS_PER_BODY * nb),
        model,
    };
    let states = bench_states(STATES, n);

    let mut entries = Vec::new();
    for (name, op) in OPERATIONS {
        if only.as_ref().is_some_and(|o| !o.iter().any(|x| x == name)) {
            continue;
        }
        let mut per_call = Vec::with_capacity(batches);
        for batch in 0..=batches {
            let start = Instant::now();
            let mut acc = 0.0;
            for k in 0..calls {
                acc += op(&mut bench, black_box(&states[k % states.len()]))?;
            }
            black_box(acc);
            if batch > 0 {
                per_call.push(start.elapsed().as_nanos() as f64 / calls as f64);
            }
        }
        per_call.sort_by(f64::total_cmp);
        entries.push(format!(
            "    \"{name}\": {:.1}",
            per_call[per_call.len() / 2]
        ));
    }

    // Model description and a value check (τ of state 0) for the comparison script (not
    // through op_rnea, whose calls callgrind counts).
    let [q, qd, _, qdd] = &states[0];
    rnea_into(&bench.model, &mut bench.ws, q, qd, qdd, &mut bench.vector)?;
    let joints: Vec<String> = robot
        .joints()
        .iter()
        .map(|j| json_string(&j.name))
        .collect();
    let tau: Vec<String> = bench.vector.iter().map(|t| format!("{t:e}")).collect();
    let json = format!(
        "{{\n  \"unit\": \"ns per call (median of {batches} batches of {calls})\",\n  \
         \"timings\": {{\n{}\n  }},\n  \"model\": {{\n    \"name\": {},\n    \"ndof\": {n},\n    \
         \"nbodies\": {nb},\n    \"nparams\": {p},\n    \"joints\": [{}],\n    \
         \"rnea_state0\": [{}]\n  }}\n}}\n",
        entries.join(",\n"),
        json_string(robot.name()),
        joints.join(", "),
        tau.join(", ")
    );
    std::io::stdout().write_all(json.as_bytes())?;
    Ok(())
}
