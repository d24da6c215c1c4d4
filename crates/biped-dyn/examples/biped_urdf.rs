//! Prints the URDF of the paper's biped: `cargo run -p biped-dyn --example biped_urdf [left|right]`.

use biped_dyn::{BipedParams, Side, to_urdf};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let name = std::env::args().nth(1).unwrap_or_else(|| "left".to_owned());
    let side = Side::from_name(&name)
        .ok_or_else(|| format!("stance side must be left or right, got {name:?}"))?;
    std::io::Write::write_all(
        &mut std::io::stdout(),
        to_urdf(&BipedParams::paper(), side).as_bytes(),
    )?;
    Ok(())
}
