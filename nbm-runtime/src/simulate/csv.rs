//! The samples of a run as CSV.

use std::io::{self, Write};

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim};

use super::{normalized_perturbation, perturbation, Simulation};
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

    /// One row per sample: `angle_deg,t`, every coordinate, every rate (`<name>_dot`), `F<j>`,
    /// the force each branch's cam transmits (N), then `gap<j>` for each unilateral contact and
    /// `seat_gap<j>` for each seat, the separation (m, 0 in contact).
    pub fn states_table(&self) -> SampleTable {
        self.states_table_from(0)
    }

    /// [`Simulation::states_table`] of the samples kept from the run's sample `first` on
    /// ([`Simulation::samples_from`]): a part of the table written as the run goes.
    pub fn states_table_from(&self, first: usize) -> SampleTable {
        let names: Vec<&str> = self.coordinates().iter().map(|c| c.name.as_str()).collect();
        let mut header = vec!["angle_deg".to_string(), "t".to_string()];
        header.extend(names.iter().map(|n| n.to_string()));
        header.extend(names.iter().map(|n| format!("{n}_dot")));
        let branches = self.model().cam_branches();
        header.extend(branches.iter().map(|j| format!("F{j}")));
        header.extend(self.model().switches().iter().map(|switch| {
            let j = branches.get(switch.cam()).copied().unwrap_or(0);
            match switch {
                Switch::Contact { .. } => format!("gap{j}"),
                Switch::Seat { .. } => format!("seat_gap{j}"),
            }
        }));
        let rows = self
            .samples_from(first)
            .iter()
            .map(|sample| {
                let mut row = vec![sample.angle.to_degrees(), sample.t];
                row.extend(sample.q.iter());
                row.extend(sample.qd.iter());
                row.extend(&sample.contact_forces);
                row.extend(&sample.gaps);
                row
            })
            .collect();
        SampleTable { header, rows }
    }

    /// One row per sample: `angle_deg,t,phi0_dot`, then for every coordinate but the motor its
    /// dynamic perturbation (`d_<name>`: `φ_s − φ0` for stations, the value for y, z and w) and
    /// the perturbation's rate (`d_<name>_dot`), and for followers of a cam with a lift the
    /// perturbation normalized by the lift (`n_<name>`).
    pub fn perturbations_table(&self) -> SampleTable {
        self.perturbations_table_from(0)
    }

    /// [`Simulation::perturbations_table`] of the samples kept from the run's sample `first`
    /// on ([`Simulation::samples_from`]).
    pub fn perturbations_table_from(&self, first: usize) -> SampleTable {
        let coordinates = self.coordinates();
        let mut header = vec![
            "angle_deg".to_string(),
            "t".to_string(),
            "phi0_dot".to_string(),
        ];
        let moving: Vec<usize> = (0..coordinates.len())
            .filter(|&i| coordinates[i].layout.kind != Kind::Motor)
            .collect();
        let lifted: Vec<usize> = moving
            .iter()
            .copied()
            .filter(|&i| coordinates[i].lift.is_some())
            .collect();
        header.extend(moving.iter().map(|&i| format!("d_{}", coordinates[i].name)));
        header.extend(
            moving
                .iter()
                .map(|&i| format!("d_{}_dot", coordinates[i].name)),
        );
        header.extend(lifted.iter().map(|&i| format!("n_{}", coordinates[i].name)));
        let value = |i, x| perturbation(coordinates, i, x).unwrap_or(f64::NAN);
        let rows = self
            .samples_from(first)
            .iter()
            .map(|sample| {
                let mut row = vec![sample.angle.to_degrees(), sample.t, sample.qd[0]];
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
