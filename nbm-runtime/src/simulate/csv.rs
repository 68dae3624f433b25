//! The samples of a run as CSV.

use std::io::{self, Write};

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim};

use super::{normalized_perturbation, perturbation, valves, Sample, Simulation};
use crate::contact::Switch;
use crate::coordinate::Kind;
use crate::integrate::Integrator;
use crate::model::System;

impl<D: Dim, M: System<D> + ?Sized, I: Integrator<D>> Simulation<'_, D, M, I>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// The states as CSV: [`Simulation::states_table`], values in full precision.
    pub fn write_states_csv(&self, out: impl Write) -> io::Result<()> {
        self.states_table().write_csv(out)
    }

    /// The perturbations as CSV: [`Simulation::perturbations_table`], values in full precision.
    pub fn write_perturbations_csv(&self, out: impl Write) -> io::Result<()> {
        self.perturbations_table().write_csv(out)
    }

    /// One row per sample, every column named with its unit (docs/model.md, "Outputs"): `rev`
    /// (the revolution the sample lies in, from 0), `angle_deg` (the motor angle within it,
    /// [0, 360)), `t_s`, every coordinate (`<name>_rad` or `<name>_m`), every rate
    /// (`<name>_dot_rad_s`, `<name>_dot_m_s`), every acceleration from the equations of motion
    /// (`<name>_ddot_rad_s2`, `<name>_ddot_m_s2`), `F<j>_N`, the force each branch's cam
    /// transmits, then `gap<j>_m` for each unilateral contact and `seat_gap<j>_m` for each seat,
    /// the separation (0 in contact), and per branch with a cam the absolute motion of its valve
    /// (its outermost follower mass): `lift<j>_m`, `lift<j>_dot_m_s`, `lift<j>_ddot_m_s2`.
    pub fn states_table(&self) -> SampleTable {
        self.states_table_from(0)
    }

    /// [`Simulation::states_table`] of the samples kept from the run's sample `first` on
    /// ([`Simulation::samples_from`]): a part of the table written as the run goes.
    pub fn states_table_from(&self, first: usize) -> SampleTable {
        let coordinates = self.coordinates();
        let mut header = self.sample_header();
        header.extend(
            coordinates
                .iter()
                .map(|c| format!("{}_{}", c.name, c.unit())),
        );
        header.extend(
            coordinates
                .iter()
                .map(|c| format!("{}_dot_{}_s", c.name, c.unit())),
        );
        header.extend(
            coordinates
                .iter()
                .map(|c| format!("{}_ddot_{}_s2", c.name, c.unit())),
        );
        let branches = self.model().cam_branches();
        header.extend(branches.iter().map(|j| format!("F{j}_N")));
        header.extend(self.model().switches().iter().map(|switch| {
            let j = branches.get(switch.cam()).copied().unwrap_or(0);
            match switch {
                Switch::Contact { .. } => format!("gap{j}_m"),
                Switch::Seat { .. } => format!("seat_gap{j}_m"),
            }
        }));
        let valves = valves(self.model(), coordinates);
        for valve in &valves {
            let j = valve.branch;
            header.extend([
                format!("lift{j}_m"),
                format!("lift{j}_dot_m_s"),
                format!("lift{j}_ddot_m_s2"),
            ]);
        }
        let cams = self.model().cams();
        let rows = self
            .numbered_samples_from(first)
            .map(|(index, sample)| {
                let mut row = self.sample_columns(index, sample);
                row.extend(sample.q.iter());
                row.extend(sample.qd.iter());
                row.extend(sample.qdd.iter());
                row.extend(&sample.contact_forces);
                row.extend(&sample.gaps);
                for valve in &valves {
                    let lift = valve.lift(&cams[valve.cam], &sample.q, &sample.qd, &sample.qdd);
                    row.extend([lift.position, lift.velocity, lift.acceleration]);
                }
                row
            })
            .collect();
        SampleTable { header, rows }
    }

    /// One row per sample, every column named with its unit: `rev,angle_deg,t_s` (as in
    /// [`Simulation::states_table`]), `phi0_dot_rad_s`, then for every coordinate but the motor
    /// its dynamic perturbation (`d_<name>_rad`: `φ_s − φ0` for stations; `d_<name>_m`: the
    /// value for y, z and w) and the perturbation's rate (`d_<name>_dot_rad_s`,
    /// `d_<name>_dot_m_s`), and for followers of a cam with a lift the perturbation divided by
    /// the lift (`<name>_of_lift`).
    pub fn perturbations_table(&self) -> SampleTable {
        self.perturbations_table_from(0)
    }

    /// [`Simulation::perturbations_table`] of the samples kept from the run's sample `first`
    /// on ([`Simulation::samples_from`]).
    pub fn perturbations_table_from(&self, first: usize) -> SampleTable {
        let coordinates = self.coordinates();
        let mut header = self.sample_header();
        header.push("phi0_dot_rad_s".to_string());
        let moving: Vec<usize> = (0..coordinates.len())
            .filter(|&i| coordinates[i].layout.kind != Kind::Motor)
            .collect();
        let lifted: Vec<usize> = moving
            .iter()
            .copied()
            .filter(|&i| coordinates[i].lift.is_some())
            .collect();
        header.extend(moving.iter().map(|&i| {
            let c = &coordinates[i];
            format!("d_{}_{}", c.name, c.unit())
        }));
        header.extend(moving.iter().map(|&i| {
            let c = &coordinates[i];
            format!("d_{}_dot_{}_s", c.name, c.unit())
        }));
        header.extend(
            lifted
                .iter()
                .map(|&i| format!("{}_of_lift", coordinates[i].name)),
        );
        let value = |i, x| perturbation(coordinates, i, x).unwrap_or(f64::NAN);
        let rows = self
            .numbered_samples_from(first)
            .map(|(index, sample)| {
                let mut row = self.sample_columns(index, sample);
                row.push(sample.qd[0]);
                row.extend(moving.iter().map(|&i| value(i, &sample.q)));
                row.extend(moving.iter().map(|&i| value(i, &sample.qd)));
                row.extend(lifted.iter().map(|&i| {
                    normalized_perturbation(coordinates, i, &sample.q).unwrap_or(f64::NAN)
                }));
                row
            })
            .collect();
        SampleTable { header, rows }
    }

    /// The samples kept from the run's sample `first` on, each with its index in the run.
    fn numbered_samples_from(&self, first: usize) -> impl Iterator<Item = (usize, &Sample<D>)> {
        let samples = self.samples_from(first);
        let offset = self.sample_count() - samples.len();
        samples
            .iter()
            .enumerate()
            .map(move |(k, sample)| (offset + k, sample))
    }

    /// The columns that place every sample: its revolution, its angle within it, its time.
    fn sample_header(&self) -> Vec<String> {
        ["rev", "angle_deg", "t_s"].map(String::from).to_vec()
    }

    /// [`Simulation::sample_header`]'s values for the run's sample `index`: sample k lies at
    /// `start_angle + 2π k / S`, so in revolution `k / S` at `360° (k mod S) / S`, exactly.
    fn sample_columns(&self, index: usize, sample: &Sample<D>) -> Vec<f64> {
        let s = self.options().samples_per_revolution;
        vec![
            (index / s) as f64,
            360.0 * (index % s) as f64 / s as f64,
            sample.t,
        ]
    }
}

/// Samples as a table of numbers under a header: what a CSV file of them holds, and what the
/// Python package hands over as a DataFrame.
#[derive(Clone, Debug, PartialEq)]
pub struct SampleTable {
    pub header: Vec<String>,
    /// One row per sample, as many values as the header has names.
    pub rows: Vec<Vec<f64>>,
}

impl SampleTable {
    /// The header line, then one line per row.
    pub fn write_csv(&self, mut out: impl Write) -> io::Result<()> {
        self.write_header(&mut out)?;
        self.write_rows(&mut out)?;
        out.flush()
    }

    /// The header line alone: the start of a CSV written in parts.
    pub fn write_header(&self, mut out: impl Write) -> io::Result<()> {
        writeln!(out, "{}", self.header.join(","))
    }

    /// The rows alone, one line each: a part of a CSV written as the run goes.
    pub fn write_rows(&self, mut out: impl Write) -> io::Result<()> {
        for row in &self.rows {
            write_row(&mut out, row)?;
        }
        Ok(())
    }
}

fn write_row(out: &mut impl Write, values: &[f64]) -> io::Result<()> {
    let mut first = true;
    for value in values {
        if !first {
            out.write_all(b",")?;
        }
        first = false;
        // `{}` prints the shortest representation that reads back to the same f64.
        write!(out, "{value}")?;
    }
    out.write_all(b"\n")
}
