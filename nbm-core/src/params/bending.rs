//! The bending subsystem's part of the resolution: stations, the shaft as a beam or a
//! flexibility matrix, the modal damping ratio.

use nalgebra::DMatrix;

use super::ranges::shown;
use super::resolve::{join, Resolver};
use super::spec::{BeamSpec, OneOrList, SupportSpec};
use crate::limits::{self, MAX_NATURAL_FREQUENCY};
use crate::values::{Beam, BendingParams, BendingStation, Shaft, Support, SupportKind};

impl Resolver<'_> {
    /// `Some(None)` without bending; `None` when a bending value is missing or invalid.
    pub(super) fn bending(&mut self) -> Option<Option<BendingParams<Vec<BendingStation>>>> {
        const ELEMENT: &str = "bending (S4)";
        let base = join(&[], &["bending"]);
        let spec = self.spec.bending.as_ref();
        if !self.layout.four_rows {
            if spec.is_some() {
                self.invalid(
                    base,
                    "`bending` is given but DE has 3 rows (no S4 bending); add the S4 row to DE or \
                     remove `bending`"
                        .to_string(),
                );
                return None;
            }
            return Some(None);
        }
        let Some(spec) = spec else {
            self.missing(
                base,
                format!("{ELEMENT}: `bending` is not given, and DE has the S4 row"),
            );
            return None;
        };
        let count = self.layout.bendings.len();
        let stations_path = join(&base, &["stations"]);
        let stations = spec.stations.as_ref();

        let at_path = join(&stations_path, &["at"]);
        let at = match stations.and_then(|s| s.at.as_ref()) {
            None => {
                self.missing(at_path, format!("{ELEMENT}: `stations.at` is not given"));
                None
            }
            Some(at) if at.len() != count => {
                self.invalid(
                    at_path,
                    format!(
                        "{ELEMENT}: `stations.at` lists {} position(s) but DE has {count} bending \
                         station(s) (the S4 row)",
                        at.len()
                    ),
                );
                None
            }
            Some(at) => Some(at.clone()),
        };

        let mass_path = join(&stations_path, &["mass"]);
        let masses = match stations.and_then(|s| s.mass.as_ref()) {
            None => {
                self.missing(
                    mass_path,
                    format!("{ELEMENT}: `stations.mass` is not given"),
                );
                None
            }
            Some(OneOrList::List(list)) if list.is_empty() || list.len() > count => {
                self.invalid(
                    mass_path,
                    format!(
                        "{ELEMENT}: `stations.mass` lists {} mass(es); give one mass for every \
                         station, or a list of 1 to {count} (a short list repeats its last entry)",
                        list.len()
                    ),
                );
                None
            }
            Some(mass) => (0..count)
                .map(|i| mass.entry(i).map(|(m, _)| *m))
                .collect::<Option<Vec<f64>>>(),
        };

        let shaft = match (&spec.beam, &spec.flexibility) {
            (Some(beam), None) => self.beam(beam, &join(&base, &["beam"])),
            (None, Some(alpha)) => self.flexibility(alpha, &join(&base, &["flexibility"]), count),
            (Some(_), Some(_)) => {
                self.invalid(
                    join(&base, &["flexibility"]),
                    format!("{ELEMENT}: both `beam` and `flexibility` are given; give exactly one"),
                );
                None
            }
            (None, None) => {
                self.missing(
                    base.clone(),
                    format!("{ELEMENT}: the shaft is not given (`beam` or `flexibility`)"),
                );
                None
            }
        };

        let (at, masses, shaft) = (at?, masses?, shaft?);
        self.bending_frequencies(&masses, &shaft, &base);
        let stations = at
            .into_iter()
            .zip(masses)
            .map(|(at, mass)| BendingStation { mass, at })
            .collect();
        Some(Some(BendingParams {
            zeta: spec.zeta.unwrap_or(0.0),
            stations,
            shaft,
        }))
    }

    /// The influence coefficient α_ii of each bending station, finite and positive, and its
    /// natural frequency √(1 / (α_ii mb)) at most [`MAX_NATURAL_FREQUENCY`] (docs/model.md,
    /// "Limits"). A beam's coefficients are L³/EI times a factor of order one at most; the scale
    /// L³/EI stands for them, as computing them all is quadratic in the stations (the runtime
    /// does, when it builds the model). Reports the first station that fails, by its coordinate.
    fn bending_frequencies(&mut self, masses: &[f64], shaft: &Shaft, base: &[String]) {
        let (path, coefficient): (Vec<String>, Box<dyn Fn(usize) -> f64>) = match shaft {
            Shaft::Beam(beam) => {
                if !(limits::LENGTH.contains(beam.length)
                    && limits::BENDING_STIFFNESS.contains(beam.ei))
                {
                    return;
                }
                let scale = beam.length.powi(3) / beam.ei;
                (join(base, &["beam", "EI"]), Box::new(move |_| scale))
            }
            Shaft::Flexibility(alpha) => {
                if alpha.iter().any(|&a| !limits::FLEXIBILITY.contains(a)) {
                    return;
                }
                let path = join(base, &["flexibility"]);
                (path, Box::new(move |i| alpha[(i, i)]))
            }
        };
        for (i, &mass) in masses.iter().enumerate() {
            let alpha = coefficient(i);
            let frequency = (1.0 / (alpha * mass)).sqrt();
            let fine = alpha.is_finite() && alpha > 0.0 && frequency <= MAX_NATURAL_FREQUENCY;
            if fine || !limits::MASS.contains(mass) {
                continue;
            }
            let coord = self.layout.bendings.get(i).map_or(0, |b| b.coord);
            let station = format!("{} (bending station {})", self.coordinate(coord), i + 1);
            let path = match shaft {
                Shaft::Flexibility(_) => join(&path, &[&i.to_string(), &i.to_string()]),
                Shaft::Beam(_) => path,
            };
            self.invalid(
                path,
                format!(
                    "{station}: its influence coefficient is {alpha:.2e} m/N and its natural \
                     frequency √(1 / (α mb)) {frequency:.2e} rad/s; the coefficient must be \
                     positive and finite and the frequency at most {} rad/s (docs/model.md, \
                     \"Limits\")",
                    shown(MAX_NATURAL_FREQUENCY)
                ),
            );
            return;
        }
    }

    fn beam(&mut self, beam: &BeamSpec, path: &[String]) -> Option<Shaft> {
        const ELEMENT: &str = "bending (S4) beam";
        let length = self.need(beam.length, join(path, &["length"]), ELEMENT, "length");
        let ei = self.need(beam.ei, join(path, &["EI"]), ELEMENT, "EI");
        let supports_path = join(path, &["supports"]);
        let supports = match &beam.supports {
            None => {
                self.missing(supports_path, format!("{ELEMENT}: `supports` is not given"));
                None
            }
            Some(supports) => {
                let resolved: Vec<_> = supports
                    .iter()
                    .enumerate()
                    .map(|(k, s)| self.support(s, &join(&supports_path, &[&k.to_string()]), k))
                    .collect();
                resolved.into_iter().collect::<Option<Vec<_>>>()
            }
        };
        Some(Shaft::Beam(Beam {
            length: length?,
            ei: ei?,
            supports: supports?,
        }))
    }

    fn support(&mut self, support: &SupportSpec, path: &[String], k: usize) -> Option<Support> {
        let element = format!("bending (S4) beam support {}", k + 1);
        let at = self.need(support.at, join(path, &["at"]), &element, "at");
        let kind_path = join(path, &["kind"]);
        let kind = match support.kind.as_deref() {
            Some("pinned") => Some(SupportKind::Pinned),
            Some("clamped") => Some(SupportKind::Clamped),
            Some(other) => {
                self.invalid(
                    kind_path,
                    format!("{element}: unknown kind `{other}`; the kinds are pinned, clamped"),
                );
                None
            }
            None => {
                self.missing(kind_path, format!("{element}: `kind` is not given"));
                None
            }
        };
        Some(Support {
            at: at?,
            kind: kind?,
        })
    }

    fn flexibility(&mut self, alpha: &[Vec<f64>], path: &[String], count: usize) -> Option<Shaft> {
        if alpha.len() != count {
            self.invalid(
                path.to_vec(),
                format!(
                    "bending (S4): `flexibility` has {} row(s) but must be {count}×{count} (one \
                     row and column per bending station)",
                    alpha.len()
                ),
            );
            return None;
        }
        let mut ok = true;
        for (i, row) in alpha.iter().enumerate() {
            if row.len() != count {
                ok = false;
                self.invalid(
                    join(path, &[&i.to_string()]),
                    format!(
                        "bending (S4): `flexibility` row {i} has {} entries but must have {count} \
                         (the matrix is {count}×{count}, one row and column per bending station)",
                        row.len()
                    ),
                );
            }
        }
        ok.then(|| Shaft::Flexibility(DMatrix::from_row_slice(count, count, &alpha.concat())))
    }
}
