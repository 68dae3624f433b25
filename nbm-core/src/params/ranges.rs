//! Every number of a `params` mapping against its range ([`crate::limits`]), where it is
//! written: a default is checked once, not once per element it applies to. The lists whose
//! length the layout does not bound (profile segments, table points, Fourier terms, supports)
//! are checked against their caps here too.

use super::resolve::{join, Path, Resolver};
use super::spec::*;
use crate::limits::{self, Range};

/// A number for messages: plain where that is short, in scientific notation where it is not.
pub(crate) fn shown(value: f64) -> String {
    let magnitude = value.abs();
    if value == 0.0 || !value.is_finite() || (1e-3..1e6).contains(&magnitude) {
        value.to_string()
    } else {
        format!("{value:e}")
    }
}

impl Resolver<'_> {
    /// `value` at `path` (from `params`, its last step the key) against `range`.
    fn in_range(&mut self, value: Option<f64>, path: &[String], range: &Range) {
        let Some(value) = value.filter(|&v| !range.contains(v)) else {
            return;
        };
        let zero = if range.zero && range.min > 0.0 {
            " (or 0 for none)"
        } else {
            ""
        };
        self.invalid(
            path.to_vec(),
            format!(
                "`{}` is {}: {} must lie from {} to {} {}{zero} (docs/model.md, \"Limits\")",
                path.join("."),
                shown(value),
                range.quantity,
                shown(range.min),
                shown(range.max),
                range.unit,
            ),
        );
    }

    fn key(&mut self, base: &[String], key: &str, value: Option<f64>, range: &Range) {
        self.in_range(value, &join(base, &[key]), range);
    }

    /// A list no longer than `cap`; returns whether it is (its entries are checked only then).
    fn capped(&mut self, path: Path, len: usize, cap: usize, what: &str) -> bool {
        if len > cap {
            let name = path.join(".");
            self.invalid(
                path,
                format!(
                    "`{name}` has {len} {what}: at most {cap} are allowed (docs/model.md, \
                     \"Limits\")"
                ),
            );
        }
        len <= cap
    }

    fn entries(&mut self, base: &[String], values: &[f64], range: &Range) {
        for (k, &value) in values.iter().enumerate() {
            self.in_range(Some(value), &join(base, &[&k.to_string()]), range);
        }
    }

    pub(super) fn check_ranges(&mut self) {
        let spec = self.spec;
        if let Some(motor) = &spec.motor {
            let base = join(&[], &["motor"]);
            self.key(&base, "inertia", motor.inertia, &limits::MASS);
            if let Some(drive) = &motor.drive {
                let base = join(&base, &["drive"]);
                self.key(&base, "constant", drive.constant, &limits::FORCE);
                if let Some(linear) = &drive.linear {
                    let base = join(&base, &["linear"]);
                    self.key(&base, "torque", linear.torque, &limits::FORCE);
                    self.key(&base, "speed", linear.speed, &limits::DRIVE);
                    self.key(&base, "slope", linear.slope, &limits::DRIVE);
                }
            }
        }
        if let Some(branch) = &spec.branch {
            self.branch_ranges(branch, &join(&[], &["branch"]));
        }
        for (key, branch) in &spec.branches {
            self.branch_ranges(branch, &join(&[], &["branches", &key.to_string()]));
        }
        if let Some(bending) = &spec.bending {
            self.bending_ranges(bending, &join(&[], &["bending"]));
        }
    }

    fn branch_ranges(&mut self, branch: &BranchSpec, base: &[String]) {
        for (shaft, path) in entries_of(branch.shaft.as_ref(), &join(base, &["shaft"])) {
            self.key(&path, "inertia", shaft.inertia, &limits::MASS);
            self.spring(&path, shaft.stiffness, shaft.zeta, shaft.b);
        }
        for (main, path) in entries_of(branch.main.as_ref(), &join(base, &["main"])) {
            self.key(&path, "mass", main.mass, &limits::MASS);
            self.spring(&path, main.stiffness, main.zeta, main.b);
            if let Some(closing) = &main.closing {
                let path = join(&path, &["closing"]);
                self.spring(&path, closing.stiffness, closing.zeta, closing.b);
                self.key(&path, "force", closing.force, &limits::FORCE);
            }
            if let Some(seat) = &main.seat {
                let path = join(&path, &["seat"]);
                self.spring(&path, seat.stiffness, seat.zeta, seat.b);
                self.key(&path, "position", seat.position, &limits::POSITION);
            }
        }
        let additionals = entries_of(branch.additional.as_ref(), &join(base, &["additional"]));
        for (additional, path) in additionals {
            self.key(&path, "mass", additional.mass, &limits::MASS);
            self.spring(&path, additional.stiffness, additional.zeta, additional.b);
        }
        if let Some(cam) = &branch.cam {
            self.cam_ranges(cam, &join(base, &["cam"]));
        }
    }

    fn spring(
        &mut self,
        base: &[String],
        stiffness: Option<f64>,
        zeta: Option<f64>,
        b: Option<f64>,
    ) {
        self.key(base, "stiffness", stiffness, &limits::STIFFNESS);
        self.key(base, "zeta", zeta, &limits::ZETA);
        self.key(base, "b", b, &limits::DAMPING);
    }

    fn cam_ranges(&mut self, cam: &CamSpec, base: &[String]) {
        self.key(base, "phase", cam.phase, &limits::ANGLE);
        self.key(base, "phase_deg", cam.phase_deg, &limits::ANGLE);
        if let Some(profile) = &cam.profile {
            let path = join(base, &["profile"]);
            if self.capped(
                path.clone(),
                profile.len(),
                limits::MAX_PROFILE_SEGMENTS,
                "profile segments",
            ) {
                for (k, segment) in profile.iter().enumerate() {
                    let path = join(&path, &[&k.to_string()]);
                    if let Some(dwell) = &segment.dwell {
                        let path = join(&path, &["dwell"]);
                        self.key(&path, "angle", dwell.angle, &limits::ANGLE);
                        self.key(&path, "angle_deg", dwell.angle_deg, &limits::ANGLE);
                    }
                    if let Some(rise) = &segment.rise {
                        let path = join(&path, &["rise"]);
                        self.key(&path, "angle", rise.angle, &limits::ANGLE);
                        self.key(&path, "angle_deg", rise.angle_deg, &limits::ANGLE);
                        self.key(&path, "lift", rise.lift, &limits::POSITION);
                    }
                    if let Some(back) = &segment.r#return {
                        let path = join(&path, &["return"]);
                        self.key(&path, "angle", back.angle, &limits::ANGLE);
                        self.key(&path, "angle_deg", back.angle_deg, &limits::ANGLE);
                    }
                }
            }
        }
        if let Some(TableSpec::Samples(table)) = &cam.table {
            let path = join(base, &["table"]);
            if self.capped(
                path.clone(),
                table.len(),
                limits::MAX_TABLE_POINTS,
                "table points",
            ) {
                self.entries(&path, table, &limits::POSITION);
            }
        }
        if let Some(fourier) = &cam.fourier {
            let base = join(base, &["fourier"]);
            self.key(&base, "a0", fourier.a0, &limits::POSITION);
            for (name, terms) in [("a", &fourier.a), ("b", &fourier.b)] {
                let path = join(&base, &[name]);
                let what = "Fourier terms";
                if self.capped(path.clone(), terms.len(), limits::MAX_FOURIER_TERMS, what) {
                    self.entries(&path, terms, &limits::POSITION);
                }
            }
        }
        if let Some(linear) = &cam.linear {
            self.key(
                &join(base, &["linear"]),
                "ratio",
                linear.ratio,
                &limits::RATIO,
            );
        }
    }

    fn bending_ranges(&mut self, bending: &BendingSpec, base: &[String]) {
        self.key(base, "zeta", bending.zeta, &limits::ZETA);
        if let Some(stations) = &bending.stations {
            let base = join(base, &["stations"]);
            if let Some(at) = &stations.at {
                self.entries(&join(&base, &["at"]), at, &limits::POSITION);
            }
            match &stations.mass {
                Some(OneOrList::One(mass)) => self.key(&base, "mass", Some(*mass), &limits::MASS),
                Some(OneOrList::List(masses)) => {
                    self.entries(&join(&base, &["mass"]), masses, &limits::MASS)
                }
                None => {}
            }
        }
        if let Some(beam) = &bending.beam {
            let base = join(base, &["beam"]);
            self.key(&base, "length", beam.length, &limits::LENGTH);
            self.key(&base, "EI", beam.ei, &limits::BENDING_STIFFNESS);
            if let Some(supports) = &beam.supports {
                let path = join(&base, &["supports"]);
                if self.capped(
                    path.clone(),
                    supports.len(),
                    limits::MAX_BEAM_SUPPORTS,
                    "supports",
                ) {
                    for (k, support) in supports.iter().enumerate() {
                        let path = join(&path, &[&k.to_string()]);
                        self.key(&path, "at", support.at, &limits::POSITION);
                    }
                }
            }
        }
        if let Some(rows) = &bending.flexibility {
            let base = join(base, &["flexibility"]);
            for (i, row) in rows.iter().enumerate() {
                self.entries(&join(&base, &[&i.to_string()]), row, &limits::FLEXIBILITY);
            }
        }
    }
}

/// The entries of a chain section with their paths: the one mapping at `base`, or each list
/// entry at `base.k`.
fn entries_of<'s, T>(section: Option<&'s OneOrList<T>>, base: &[String]) -> Vec<(&'s T, Path)> {
    match section {
        None => Vec::new(),
        Some(OneOrList::One(entry)) => vec![(entry, base.to_vec())],
        Some(OneOrList::List(list)) => list
            .iter()
            .enumerate()
            .map(|(k, entry)| (entry, join(base, &[&k.to_string()])))
            .collect(),
    }
}
