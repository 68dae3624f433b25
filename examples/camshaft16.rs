//! The paper's study case: a camshaft driving 16 spring-closed followers, each with an additional
//! mass (a valve), on a shaft that twists and bends between two bearings: 65 degrees of freedom.
//!
//! The model is compiled from `examples/models/camshaft16.yaml` (edit it and rebuild). The example
//! writes the symbolic model to `out/camshaft16/` as the paper's tool did (plain text, LaTeX and
//! Mathematica input), and evaluates the
//! accelerations at the rigid rotation at the nominal speed.
//!
//! `cargo run --release --example camshaft16`

use std::error::Error;
use std::fs;
use std::path::Path;

use nbm_runtime::nalgebra::SVector;
use nbm_runtime::{nbm_model, Model};

nbm_model! { pub struct Camshaft16 = "examples/models/camshaft16.yaml"; }

fn main() -> Result<(), Box<dyn Error>> {
    let model = Camshaft16::new(Camshaft16Params::default())?;
    println!("16-BM camshaft: N = {} degrees of freedom", Camshaft16::DOF);
    println!("coordinates: {}", Camshaft16::COORDINATES.join(", "));

    let out = Path::new("out/camshaft16");
    fs::create_dir_all(out)?;
    for (file, text) in [
        ("equations.txt", Camshaft16::EQUATIONS_TEXT),
        ("equations.tex", Camshaft16::EQUATIONS_LATEX),
        ("equations.m", Camshaft16::EQUATIONS_MATHEMATICA),
    ] {
        let path = out.join(file);
        fs::write(&path, text)?;
        println!(
            "symbolic model: {} ({} lines, {:.1} KB)",
            path.display(),
            text.lines().count(),
            text.len() as f64 / 1024.0
        );
    }

    // The rigid rotation at the nominal speed of the drive: every shaft station at angle 0 and
    // 600 rpm, every deflection 0.
    let speed = 600.0 * std::f64::consts::TAU / 60.0;
    let mut qd = SVector::<f64, 65>::zeros();
    for (rate, name) in qd.iter_mut().zip(Camshaft16::COORDINATES) {
        if name.starts_with("phi") {
            *rate = speed;
        }
    }
    let q = SVector::<f64, 65>::zeros();
    let mut qdd = SVector::<f64, 65>::zeros();
    model.acceleration(0.0, &q, &qd, &mut qdd);
    println!("\naccelerations at the rigid rotation at 600 rpm, angle 0:");
    println!("{:>8} {:>16}", "q", "q''");
    for (name, &value) in Camshaft16::COORDINATES.iter().zip(qdd.iter()) {
        let value = value + 0.0; // prints -0 as 0
        let unit = if name.starts_with("phi") {
            "rad/s²"
        } else {
            "m/s²"
        };
        println!("{name:>8} {value:>16.6e} {unit}");
    }
    println!("energy: {:.6} J", model.energy(&q, &qd));
    Ok(())
}
