//! The paper's study case: a camshaft driving 16 spring-closed followers, each with an additional
//! mass (a valve), on a shaft that twists and bends between nine bearings: 65 degrees of freedom.
//!
//! The model is compiled from `examples/models/camshaft16.yaml` (edit it and rebuild). The
//! example does what the paper's tool was for, in a few seconds:
//!
//! 1. writes the symbolic model (plain text, LaTeX, Mathematica input);
//! 2. linearizes at the rigid rotation and prints the main frequency and the first modes, and how
//!    the frequencies move with the cam angle;
//! 3. runs from the rigid rotation at 600 rpm to the steady state;
//! 4. checks the performance conditions (every follower on its cam, with a margin) and the
//!    speed fluctuation, and the stability of the steady motion (Floquet);
//! 5. writes the samples as CSV and the figures as SVG.
//!
//! Everything goes to `out/camshaft16/`.
//!
//! `cargo run --release --example camshaft16`

use std::error::Error;
use std::f64::consts::TAU;
use std::fs::{self, File};
use std::io::BufWriter;
use std::path::Path;
use std::time::Instant;

use nbm_runtime::analysis::{self, FloquetOptions, Stability};
use nbm_runtime::integrate::{Dopri5, Dopri5Options};
use nbm_runtime::nalgebra::Const;
use nbm_runtime::simulate::{
    degrees_in_revolution, rigid_rotation, Duration, Finish, Requirements, Simulation,
    SimulationOptions,
};
use nbm_runtime::{nbm_model, plot};

nbm_model! { pub struct Camshaft16 = "examples/models/camshaft16.yaml"; }

const RPM: f64 = 600.0;

fn main() -> Result<(), Box<dyn Error>> {
    let clock = Instant::now();
    let model = Camshaft16::new(Camshaft16Params::default())?;
    let out = Path::new("out/camshaft16");
    fs::create_dir_all(out)?;
    println!("16-BM camshaft: N = {} degrees of freedom", Camshaft16::DOF);
    for (file, text) in [
        ("equations.txt", Camshaft16::EQUATIONS_TEXT),
        ("equations.tex", Camshaft16::EQUATIONS_LATEX),
        ("equations.m", Camshaft16::EQUATIONS_MATHEMATICA),
    ] {
        let path = out.join(file);
        fs::write(&path, text)?;
        println!(
            "symbolic model: {} ({:.1} KB)",
            path.display(),
            text.len() as f64 / 1024.0
        );
    }

    // Modes of the linearization at the rigid rotation at 600 rpm, cam angle 0.
    let speed = RPM * TAU / 60.0;
    let start = rigid_rotation(&model, speed);
    let modes = analysis::modes(&model, 0.0, &start.q, &start.qd)?;
    println!(
        "\nmain frequency at 0°: {:.2} Hz ({} drive poles: the shaft turning as a whole against \
         its drive law and the cams' torque)",
        modes.main_frequency().unwrap_or(f64::NAN),
        modes.drive_poles().count()
    );
    println!("{:>4} {:>10} {:>8}  largest in", "mode", "f [Hz]", "zeta");
    for (k, mode) in modes.oscillatory().take(8).enumerate() {
        let largest = (0..Camshaft16::DOF)
            .max_by(|&a, &b| mode.shape[a].norm().total_cmp(&mode.shape[b].norm()))
            .unwrap_or(0);
        println!(
            "{:>4} {:>10.2} {:>8.4}  {}",
            k + 1,
            mode.frequency_hz,
            mode.damping_ratio,
            Camshaft16::COORDINATES[largest]
        );
    }
    let over_revolution = analysis::modes_over_revolution(&model, speed, 72)?;
    let main: Vec<f64> = over_revolution
        .iter()
        .filter_map(|(_, m)| m.main_frequency())
        .collect();
    println!(
        "main frequency over a revolution of frozen cam angles: {:.2} … {:.2} Hz",
        main.iter().copied().fold(f64::INFINITY, f64::min),
        main.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    );

    // The steady state at 600 rpm.
    let integrator = Dopri5::new(
        Const,
        Dopri5Options {
            rtol: 1e-7,
            atol: 1e-10,
            max_steps: usize::MAX,
            ..Default::default()
        },
    )?;
    let options = SimulationOptions {
        duration: Duration::steady_state(),
        samples_per_revolution: 360,
        ..Default::default()
    };
    let mut simulation = Simulation::new(&model, integrator, start, options)?;
    match simulation.run()? {
        Finish::Steady { revolutions, .. } => {
            println!(
                "\nsteady at {RPM} rpm after {revolutions} revolutions from the rigid rotation"
            )
        }
        other => println!("\nno steady state: {other:?}"),
    }
    let summary = simulation.summary();
    println!("{summary}");
    let requirements = Requirements {
        min_contact_force: 50.0,
        max_speed_fluctuation: Some(0.01),
        ..Default::default()
    };
    let violations = summary.violations(&requirements);
    if violations.is_empty() {
        println!(
            "performance conditions met: every contact force above {} N, speed fluctuation {:.2e} ≤ {:.0e}",
            requirements.min_contact_force,
            summary.speed.fluctuation,
            requirements.max_speed_fluctuation.unwrap_or(f64::NAN)
        );
    }
    for violation in &violations {
        println!("NOT MET: {violation}");
    }

    let clock_floquet = Instant::now();
    let floquet = analysis::floquet_of_steady(&simulation, FloquetOptions::default())?;
    let verdict = match floquet.stability {
        Stability::Stable => "stable".to_string(),
        Stability::Unstable => "UNSTABLE".to_string(),
        Stability::NotApplicable { branch, angle, .. } => format!(
            "not applicable: the follower of branch {branch} leaves its cam at {:.1}°",
            degrees_in_revolution(angle)
        ),
        Stability::Grazing { branch, angle } => format!(
            "not applicable: a unilateral element of branch {branch} grazes at {:.1}°",
            degrees_in_revolution(angle)
        ),
    };
    println!(
        "steady motion: Floquet spectral radius {:.4} (trivial multiplier {:.6}): {verdict} ({:.2} s)",
        floquet.spectral_radius,
        floquet.trivial.re,
        clock_floquet.elapsed().as_secs_f64()
    );

    simulation.write_states_csv(BufWriter::new(File::create(out.join("states.csv"))?))?;
    simulation
        .write_perturbations_csv(BufWriter::new(File::create(out.join("perturbations.csv"))?))?;
    plot::branch_figure(&simulation, 1, out.join("branch1.svg"))?;
    plot::branches_figure(&simulation, &[1, 8, 16], out.join("branches.svg"))?;
    plot::frequencies_figure(&over_revolution, 6, out.join("frequencies.svg"))?;
    for figure in ["branch1", "branches", "frequencies"] {
        let svg = std::fs::read_to_string(out.join(format!("{figure}.svg")))?;
        plot::write_png(&svg, out.join(format!("{figure}.png")))?;
    }
    println!(
        "\nwrote states.csv, perturbations.csv, and branch1, branches and frequencies as SVG and PNG to {} in {:.2} s",
        out.display(),
        clock.elapsed().as_secs_f64()
    );
    Ok(())
}
