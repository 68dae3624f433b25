//! The resolution of a `params` mapping against a model's structure into the parameter records:
//! defaults, per-branch overrides, the short-list rule, `zeta` or `b`, degrees to radians, and
//! every value left unset or contradictory reported at its key (see the module docs of
//! [`crate::params`] for the rules).

use std::collections::{HashMap, HashSet};

use crate::error::{DescriptorError, Site};
use crate::layout::Layout;
use crate::limits::{self, MAX_NATURAL_FREQUENCY};
use crate::values::{
    AdditionalParams, CamParams, ClosingParams, Damping, Drive, Law, MainParams, MotorParams,
    PositionLaw, ResolvedParams, Segment, StationParams,
};

use super::ranges::shown;
use super::spec::*;

/// Why a `params` mapping does not resolve: values left unset (the user may still supply them,
/// e.g. at run time) and values that contradict each other or the layout.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolveError {
    pub missing: Vec<DescriptorError>,
    pub invalid: Vec<DescriptorError>,
}

/// Applies branch defaults, per-branch overrides (keys 1..n, merged over `branch` key by key,
/// deeply), the "a list shorter than a chain repeats its last entry" rule, zeta-or-b, and degrees
/// → radians. Every value that remains unset is a `missing` error naming the element by
/// coordinate name and key; inconsistent values are `invalid`. Sites are
/// [`Site::Params`] paths from `params`; a missing key's path is where it would be written.
///
/// A lift table file (`table: { file }`) cannot be read without the descriptor's folder: it is an
/// error here, and [`resolve_in`] reads it.
pub fn resolve(spec: &ParamsSpec, layout: &Layout) -> Result<ResolvedParams, ResolveError> {
    resolve_in(spec, layout, None)
}

/// [`resolve()`] for a descriptor in `folder`, where its lift table files are read from (None:
/// a descriptor given as text, whose relative lift table files are errors).
pub fn resolve_in(
    spec: &ParamsSpec,
    layout: &Layout,
    folder: Option<&std::path::Path>,
) -> Result<ResolvedParams, ResolveError> {
    let mut r = Resolver::new(spec, layout, folder);
    r.check_ranges();
    r.check_overrides();
    r.check_seats();
    // The contact laws and seats are the model's structure ([`super::contact_structure`]); their
    // values (the lash, the seats' springs) are resolved here with the cams and mains.
    let motor = r.motor();
    let stations: Vec<_> = layout
        .stations
        .iter()
        .map(|s| r.station(s.branch, s.index, s.coord))
        .collect();
    let cams: Vec<_> = layout.cams.iter().map(|c| r.cam(c.branch)).collect();
    let mains: Vec<_> = layout
        .mains
        .iter()
        .map(|m| r.main(m.branch, m.index, m.coord))
        .collect();
    let additionals: Vec<_> = layout
        .additionals
        .iter()
        .map(|a| r.additional(a.branch, a.index, a.coord))
        .collect();
    let seats: Vec<_> = layout
        .cams
        .iter()
        .filter_map(|cam| r.seat(cam.branch))
        .collect();
    let bending = r.bending();

    let resolved = (|| {
        Some(ResolvedParams {
            motor: motor?,
            stations: stations.into_iter().collect::<Option<_>>()?,
            cams: cams.into_iter().collect::<Option<_>>()?,
            mains: mains.into_iter().collect::<Option<_>>()?,
            additionals: additionals.into_iter().collect::<Option<_>>()?,
            seats: seats.into_iter().collect::<Option<_>>()?,
            bending: bending?,
        })
    })();
    match resolved {
        Some(params) if r.missing.is_empty() && r.invalid.is_empty() => Ok(params),
        _ => Err(ResolveError {
            // A default is looked up once per element it applies to: report each problem once.
            missing: dedup(r.missing),
            invalid: dedup(r.invalid),
        }),
    }
}

/// The errors in the order found, each once (a set remembers them: comparing each with all kept
/// would be quadratic in the number of branches).
fn dedup(mut errors: Vec<DescriptorError>) -> Vec<DescriptorError> {
    let mut seen = HashSet::with_capacity(errors.len());
    errors.retain(|error| seen.insert(error.clone()));
    errors
}

/// A key path from `params`.
pub(super) type Path = Vec<String>;

pub(super) fn join(base: &[String], keys: &[&str]) -> Path {
    base.iter()
        .cloned()
        .chain(keys.iter().map(|k| k.to_string()))
        .collect()
}

/// An angle given in radians or degrees.
enum Angle {
    Given(f64),
    Absent,
    /// Both keys were given (already reported).
    Invalid,
}

/// Where one chain element's entries are, most specific first (the branch override, then the
/// default), each with its path; `home` is where a missing key is reported: the most specific
/// entry that exists, or the default's place when there is none.
pub(super) struct Layers<'s, T> {
    pub(super) found: Vec<(&'s T, Path)>,
    pub(super) home: Path,
    /// Prefix of key names in messages (`closing.` for the closing spring).
    pub(super) label: &'static str,
}

impl<'s, T> Layers<'s, T> {
    pub(super) fn get<V>(&self, value: impl Fn(&'s T) -> Option<V>) -> Option<V> {
        self.found.iter().find_map(|&(entry, _)| value(entry))
    }

    fn is_empty(&self) -> bool {
        self.found.is_empty()
    }
}

/// Accessor of one chain section of a branch mapping.
type Section<T> = fn(&BranchSpec) -> Option<&OneOrList<T>>;

pub(super) struct Resolver<'a> {
    pub(super) spec: &'a ParamsSpec,
    pub(super) layout: &'a Layout,
    /// Where lift table files are read from: the descriptor's folder, when it has one.
    pub(super) folder: Option<&'a std::path::Path>,
    /// Each lift table read, by its path in `params` (a default applies to many branches).
    pub(super) lift_tables: HashMap<Path, Option<PositionLaw>>,
    missing: Vec<DescriptorError>,
    invalid: Vec<DescriptorError>,
}

impl<'a> Resolver<'a> {
    pub(super) fn new(
        spec: &'a ParamsSpec,
        layout: &'a Layout,
        folder: Option<&'a std::path::Path>,
    ) -> Resolver<'a> {
        Resolver {
            spec,
            layout,
            folder,
            lift_tables: HashMap::new(),
            missing: Vec::new(),
            invalid: Vec::new(),
        }
    }

    pub(super) fn missing(&mut self, path: Path, message: String) {
        self.missing
            .push(DescriptorError::new(Site::Params(path), message));
    }

    pub(super) fn invalid(&mut self, path: Path, message: String) {
        self.invalid
            .push(DescriptorError::new(Site::Params(path), message));
    }

    /// A value that has no default: reported missing at `path` when unset.
    pub(super) fn need(
        &mut self,
        value: Option<f64>,
        path: Path,
        element: &str,
        key: &str,
    ) -> Option<f64> {
        if value.is_none() {
            self.missing(path, format!("{element}: `{key}` is not given"));
        }
        value
    }

    /// The override of branch `branch`, if any.
    pub(super) fn override_of(&self, branch: usize) -> Option<&'a BranchSpec> {
        i64::try_from(branch)
            .ok()
            .and_then(|key| self.spec.branches.get(&key))
    }

    /// The entries of chain element `index` (1-based) of `branch` in section `name`.
    pub(super) fn chain<T>(
        &self,
        branch: usize,
        index: usize,
        name: &str,
        section: Section<T>,
    ) -> Layers<'a, T> {
        let default_path = join(&[], &["branch", name]);
        let sources = [
            (
                self.override_of(branch),
                join(&[], &["branches", &branch.to_string(), name]),
            ),
            (self.spec.branch.as_ref(), default_path.clone()),
        ];
        let found: Vec<(&'a T, Path)> = sources
            .into_iter()
            .filter_map(|(spec, path)| {
                let (entry, k) = section(spec?)?.entry(index - 1)?;
                let path = match k {
                    Some(k) => join(&path, &[&k.to_string()]),
                    None => path,
                };
                Some((entry, path))
            })
            .collect();
        let home = found.first().map_or(default_path, |(_, p)| p.clone());
        Layers {
            found,
            home,
            label: "",
        }
    }

    pub(super) fn required<T>(
        &mut self,
        layers: &Layers<'a, T>,
        element: &str,
        key: &str,
        value: impl Fn(&'a T) -> Option<f64>,
    ) -> Option<f64> {
        let found = layers.get(value);
        let label = format!("{}{key}", layers.label);
        self.need(found, join(&layers.home, &[key]), element, &label)
    }

    /// ζ or b from the most specific entry giving either; undamped when none does. A conflict
    /// is reported once for the entry, not per element it applies to, so the message names no
    /// element.
    pub(super) fn damping<T>(
        &mut self,
        layers: &Layers<'a, T>,
        pair: impl Fn(&'a T) -> (Option<f64>, Option<f64>),
    ) -> Option<Damping> {
        for (entry, path) in &layers.found {
            match pair(*entry) {
                (Some(zeta), None) => return Some(Damping::Zeta(zeta)),
                (None, Some(b)) => return Some(Damping::Coefficient(b)),
                (Some(_), Some(_)) => {
                    self.invalid(
                        join(path, &["b"]),
                        format!(
                            "both `{0}zeta` and `{0}b` are given; give one (the \
                             damping factor ζ, or the coefficient b itself)",
                            layers.label
                        ),
                    );
                    return None;
                }
                (None, None) => {}
            }
        }
        Some(Damping::Zeta(0.0))
    }

    /// What a spring of stiffness `stiffness` on the inertia `inertia` implies (docs/model.md,
    /// "Limits"): its natural frequency √(k/m) at most [`MAX_NATURAL_FREQUENCY`], and a damping
    /// b = 2ζ√(mk) from ζ that is finite, and positive where ζ and k are. Checked only for values
    /// in their ranges (the others are reported as such). `key` names the spring's keys
    /// (`closing.` for the closing spring), `path` is where its stiffness is written.
    pub(super) fn derived(
        &mut self,
        element: &str,
        key: &str,
        (inertia, stiffness, damping): (f64, f64, Damping),
        path: Path,
    ) {
        let zeta = match damping {
            Damping::Zeta(zeta) => zeta,
            Damping::Coefficient(_) => 0.0,
        };
        if !(limits::MASS.contains(inertia)
            && limits::STIFFNESS.contains(stiffness)
            && limits::ZETA.contains(zeta))
        {
            return;
        }
        let frequency = (stiffness / inertia).sqrt();
        if !(frequency.is_finite() && frequency <= MAX_NATURAL_FREQUENCY) {
            self.invalid(
                path.clone(),
                format!(
                    "{element}: its natural frequency √({key}stiffness / mass) is \
                     {frequency:.2e} rad/s ({key}stiffness {}, mass or inertia {}); it must be \
                     at most {} rad/s (docs/model.md, \"Limits\")",
                    shown(stiffness),
                    shown(inertia),
                    shown(MAX_NATURAL_FREQUENCY)
                ),
            );
        }
        let b = 2.0 * zeta * (inertia * stiffness).sqrt();
        if !b.is_finite() || (zeta > 0.0 && stiffness > 0.0 && b <= 0.0) {
            self.invalid(
                path,
                format!(
                    "{element}: the damping 2 {key}zeta √(mass {key}stiffness) is {}; it must be \
                     finite and positive",
                    shown(b)
                ),
            );
        }
    }

    /// `key` in radians or `key_deg` in degrees, not both (a conflict names no element, as in
    /// [`Self::damping`]).
    fn angle(
        &mut self,
        radians: Option<f64>,
        degrees: Option<f64>,
        path: &[String],
        key: &str,
    ) -> Angle {
        match (radians, degrees) {
            (Some(a), None) => Angle::Given(a),
            (None, Some(a)) => Angle::Given(a.to_radians()),
            (None, None) => Angle::Absent,
            (Some(_), Some(_)) => {
                self.invalid(
                    join(path, &[&format!("{key}_deg")]),
                    format!(
                        "both `{key}` (radians) and `{key}_deg` (degrees) are given; \
                         give one"
                    ),
                );
                Angle::Invalid
            }
        }
    }

    /// Override keys and lists that cannot apply: branch numbers out of range, sections for
    /// elements the branch does not have, lists longer than their chain, empty lists.
    fn check_overrides(&mut self) {
        let n = self.layout.branch_count();
        if let Some(default) = &self.spec.branch {
            let base = join(&[], &["branch"]);
            self.check_list(default.shaft.as_ref(), &base, "shaft", None);
            self.check_list(default.main.as_ref(), &base, "main", None);
            self.check_list(default.additional.as_ref(), &base, "additional", None);
        }
        for (&key, over) in &self.spec.branches {
            let base = join(&[], &["branches", &key.to_string()]);
            let branch = usize::try_from(key)
                .ok()
                .filter(|j| (1..=n).contains(j))
                .map(|j| (j, self.layout.branches[j - 1]));
            let Some((j, b)) = branch else {
                self.invalid(
                    base,
                    format!(
                        "branch key {key}: `branches` are numbered 1 to {n}, one per DE branch \
                         column"
                    ),
                );
                continue;
            };
            let sections = [
                ("shaft", over.shaft.is_some(), b.stations, 0, "S1 station"),
                ("main", over.main.is_some(), b.mains, 1, "main mass"),
                (
                    "additional",
                    over.additional.is_some(),
                    b.additionals,
                    2,
                    "additional mass",
                ),
                (
                    "cam",
                    over.cam.is_some(),
                    b.mains,
                    1,
                    "main mass, hence no cam",
                ),
                (
                    "contact",
                    over.contact.is_some(),
                    b.mains,
                    1,
                    "main mass, hence no cam",
                ),
            ];
            for (name, given, count, row, what) in sections {
                if given && count == 0 {
                    self.invalid(
                        join(&base, &[name]),
                        format!(
                            "branch {j} has no {what} (DE[{row}][{j}] = 0), so `{name}` cannot \
                             apply to it"
                        ),
                    );
                }
            }
            self.check_list(
                over.shaft.as_ref(),
                &base,
                "shaft",
                Some((j, b.stations, 0)),
            );
            self.check_list(over.main.as_ref(), &base, "main", Some((j, b.mains, 1)));
            self.check_list(
                over.additional.as_ref(),
                &base,
                "additional",
                Some((j, b.additionals, 2)),
            );
        }
    }

    /// An empty list gives no entry; an override's list must not be longer than its chain (a
    /// default's may: it applies to chains of every length).
    fn check_list<T>(
        &mut self,
        list: Option<&OneOrList<T>>,
        base: &[String],
        name: &str,
        chain: Option<(usize, usize, usize)>,
    ) {
        let Some(OneOrList::List(list)) = list else {
            return;
        };
        if list.is_empty() {
            self.invalid(
                join(base, &[name]),
                format!(
                    "`{name}` is an empty list: give a mapping for every element, or a list with \
                     one entry per element (a short list repeats its last entry)"
                ),
            );
        } else if let Some((j, count, row)) = chain {
            if count > 0 && list.len() > count {
                self.invalid(
                    join(base, &[name, &count.to_string()]),
                    format!(
                        "`{name}` lists {} entries but the chain of branch {j} has {count} \
                         (DE[{row}][{j}] = {count}): an override gives at most one entry per \
                         element",
                        list.len()
                    ),
                );
            }
        }
    }

    fn motor(&mut self) -> Option<MotorParams> {
        const ELEMENT: &str = "phi0 (motor)";
        let motor = self.spec.motor.as_ref();
        let inertia = self.need(
            motor.and_then(|m| m.inertia),
            join(&[], &["motor", "inertia"]),
            ELEMENT,
            "inertia",
        );
        let drive_path = join(&[], &["motor", "drive"]);
        let drive = match motor.and_then(|m| m.drive.as_ref()) {
            Some(DriveSpec {
                constant: Some(torque),
                linear: None,
            }) => Some(Drive::Constant(*torque)),
            Some(DriveSpec {
                constant: None,
                linear: Some(linear),
            }) => {
                let path = join(&drive_path, &["linear"]);
                let key = |r: &mut Self, value: Option<f64>, name: &str| {
                    r.need(
                        value,
                        join(&path, &[name]),
                        ELEMENT,
                        &format!("drive.linear.{name}"),
                    )
                };
                let torque = key(self, linear.torque, "torque");
                let speed = key(self, linear.speed, "speed");
                let slope = key(self, linear.slope, "slope");
                Some(Drive::Linear {
                    torque: torque?,
                    speed: speed?,
                    slope: slope?,
                })
            }
            Some(DriveSpec {
                constant: Some(_),
                linear: Some(_),
            }) => {
                self.invalid(
                    join(&drive_path, &["linear"]),
                    format!(
                        "{ELEMENT}: `drive` gives both `constant` and `linear`; give exactly one"
                    ),
                );
                None
            }
            _ => {
                self.missing(
                    drive_path,
                    format!(
                        "{ELEMENT}: `drive` is not given (`constant: M` or `linear: {{ torque, \
                         speed, slope }}`)"
                    ),
                );
                None
            }
        };
        Some(MotorParams {
            inertia: inertia?,
            drive: drive?,
        })
    }

    pub(super) fn coordinate(&self, coord: usize) -> &str {
        self.layout
            .coordinates
            .get(coord)
            .map_or("?", String::as_str)
    }

    fn station(&mut self, branch: usize, index: usize, coord: usize) -> Option<StationParams> {
        let element = format!(
            "{} (branch {branch}, station {index})",
            self.coordinate(coord)
        );
        let layers = self.chain(branch, index, "shaft", |b| b.shaft.as_ref());
        let inertia = self.required(&layers, &element, "inertia", |s| s.inertia);
        let stiffness = self.required(&layers, &element, "stiffness", |s| s.stiffness);
        let damping = self.damping(&layers, |s| (s.zeta, s.b));
        let (inertia, stiffness, damping) = (inertia?, stiffness?, damping?);
        let path = join(&layers.home, &["stiffness"]);
        self.derived(&element, "", (inertia, stiffness, damping), path);
        Some(StationParams {
            inertia,
            stiffness,
            damping,
        })
    }

    fn main(&mut self, branch: usize, index: usize, coord: usize) -> Option<MainParams> {
        let element = format!(
            "{} (branch {branch}, main mass {index})",
            self.coordinate(coord)
        );
        let layers = self.chain(branch, index, "main", |b| b.main.as_ref());
        let mass = self.required(&layers, &element, "mass", |m| m.mass);
        let stiffness = self.required(&layers, &element, "stiffness", |m| m.stiffness);
        let damping = self.damping(&layers, |m| (m.zeta, m.b));

        // The closing spring merges key by key across the same entries.
        let found: Vec<(&ClosingSpec, Path)> = layers
            .found
            .iter()
            .filter_map(|(m, path)| Some((m.closing.as_ref()?, join(path, &["closing"]))))
            .collect();
        let home = found
            .first()
            .map_or_else(|| join(&layers.home, &["closing"]), |(_, p)| p.clone());
        let closing = Layers {
            found,
            home,
            label: "closing.",
        };
        let closing = if closing.is_empty() {
            Some(ClosingParams {
                stiffness: 0.0,
                damping: Damping::Zeta(0.0),
                force: 0.0,
            })
        } else {
            let stiffness = self.required(&closing, &element, "stiffness", |c| c.stiffness);
            let damping = self.damping(&closing, |c| (c.zeta, c.b));
            let force = closing.get(|c| c.force).unwrap_or(0.0);
            if let (Some(mass), Some(stiffness), Some(damping)) = (mass, stiffness, damping) {
                let path = join(&closing.home, &["stiffness"]);
                self.derived(&element, "closing.", (mass, stiffness, damping), path);
            }
            Some(ClosingParams {
                stiffness: stiffness?,
                damping: damping?,
                force,
            })
        };
        let (mass, stiffness, damping) = (mass?, stiffness?, damping?);
        let path = join(&layers.home, &["stiffness"]);
        self.derived(&element, "", (mass, stiffness, damping), path);
        Some(MainParams {
            mass,
            stiffness,
            damping,
            closing: closing?,
        })
    }

    fn additional(
        &mut self,
        branch: usize,
        index: usize,
        coord: usize,
    ) -> Option<AdditionalParams> {
        let element = format!(
            "{} (branch {branch}, additional mass {index})",
            self.coordinate(coord)
        );
        let layers = self.chain(branch, index, "additional", |b| b.additional.as_ref());
        let mass = self.required(&layers, &element, "mass", |a| a.mass);
        let stiffness = self.required(&layers, &element, "stiffness", |a| a.stiffness);
        let damping = self.damping(&layers, |a| (a.zeta, a.b));
        let (mass, stiffness, damping) = (mass?, stiffness?, damping?);
        let path = join(&layers.home, &["stiffness"]);
        self.derived(&element, "", (mass, stiffness, damping), path);
        Some(AdditionalParams {
            mass,
            stiffness,
            damping,
        })
    }

    fn cam(&mut self, branch: usize) -> Option<CamParams> {
        let default_path = join(&[], &["branch", "cam"]);
        let sources = [
            (
                self.override_of(branch).and_then(|b| b.cam.as_ref()),
                join(&[], &["branches", &branch.to_string(), "cam"]),
            ),
            (
                self.spec.branch.as_ref().and_then(|b| b.cam.as_ref()),
                default_path.clone(),
            ),
        ];
        let found: Vec<(&CamSpec, Path)> = sources
            .into_iter()
            .filter_map(|(cam, path)| Some((cam?, path)))
            .collect();
        let element = format!("cam of branch {branch}");

        let position = match found.iter().find(|(cam, _)| !laws_of(cam).is_empty()) {
            Some((cam, path)) => self.position(cam, path),
            None => {
                let home = found.first().map_or(default_path, |(_, p)| p.clone());
                self.missing(
                    home,
                    format!(
                        "{element}: no position function is given (one of `profile`, `table`, \
                         `fourier`, `linear`)"
                    ),
                );
                None
            }
        };
        let phase = match found
            .iter()
            .find(|(cam, _)| cam.phase.is_some() || cam.phase_deg.is_some())
        {
            Some((cam, path)) => self.angle(cam.phase, cam.phase_deg, path, "phase"),
            None => Angle::Given(0.0),
        };
        let phase = match phase {
            Angle::Given(phase) => Some(phase),
            Angle::Absent | Angle::Invalid => None,
        };
        let lash = self.contact(branch).map(|(_, lash)| lash);
        Some(CamParams {
            position: position?,
            phase: phase?,
            lash: lash?,
        })
    }

    /// The position function of a cam mapping that names at least one.
    fn position(&mut self, cam: &CamSpec, path: &[String]) -> Option<PositionLaw> {
        let laws = laws_of(cam);
        if let [first, second, ..] = laws[..] {
            self.invalid(
                join(path, &[second]),
                format!(
                    "cam: `{first}` and `{second}` are both given; a cam has exactly one position \
                     function (`profile`, `table`, `fourier` or `linear`)"
                ),
            );
            return None;
        }
        if let Some(profile) = &cam.profile {
            let segments: Vec<_> = profile
                .iter()
                .enumerate()
                .map(|(k, s)| self.segment(s, &join(path, &["profile", &k.to_string()]), k))
                .collect();
            return segments
                .into_iter()
                .collect::<Option<_>>()
                .map(PositionLaw::Profile);
        }
        match &cam.table {
            Some(TableSpec::Samples(samples)) => return Some(PositionLaw::Table(samples.clone())),
            Some(TableSpec::File(file)) => return self.lift_table(file, &join(path, &["table"])),
            None => {}
        }
        if let Some(fourier) = &cam.fourier {
            return Some(PositionLaw::Fourier {
                a0: fourier.a0.unwrap_or(0.0),
                a: fourier.a.clone(),
                b: fourier.b.clone(),
            });
        }
        let linear = cam.linear.as_ref()?;
        let ratio = self.need(
            linear.ratio,
            join(path, &["linear", "ratio"]),
            "linear cam",
            "ratio",
        );
        Some(PositionLaw::Linear { ratio: ratio? })
    }

    fn segment(&mut self, segment: &SegmentSpec, path: &Path, k: usize) -> Option<Segment> {
        let label = format!("cam profile segment {}", k + 1);
        let kinds: Vec<&str> = [
            ("dwell", segment.dwell.is_some()),
            ("rise", segment.rise.is_some()),
            ("return", segment.r#return.is_some()),
        ]
        .into_iter()
        .filter_map(|(name, given)| given.then_some(name))
        .collect();
        if kinds.len() != 1 {
            self.invalid(
                path.clone(),
                format!(
                    "{label} gives {}; a segment is exactly one of `dwell`, `rise`, `return`",
                    if kinds.is_empty() {
                        "none".to_string()
                    } else {
                        kinds.join(" and ")
                    }
                ),
            );
            return None;
        }
        let element = format!("{label} ({})", kinds[0]);
        let path = join(path, &[kinds[0]]);
        let angle = |r: &mut Self, radians, degrees| match r.angle(radians, degrees, &path, "angle")
        {
            Angle::Given(a) => Some(a),
            Angle::Absent => {
                r.missing(
                    join(&path, &["angle_deg"]),
                    format!("{element}: `angle` (or `angle_deg`) is not given"),
                );
                None
            }
            Angle::Invalid => None,
        };
        if let Some(dwell) = &segment.dwell {
            let angle = angle(self, dwell.angle, dwell.angle_deg)?;
            Some(Segment::Dwell { angle })
        } else if let Some(rise) = &segment.rise {
            let law = self.law(rise.law.as_deref(), &path, &element);
            let angle = angle(self, rise.angle, rise.angle_deg);
            let lift = self.need(rise.lift, join(&path, &["lift"]), &element, "lift");
            Some(Segment::Rise {
                law: law?,
                angle: angle?,
                lift: lift?,
            })
        } else {
            let back = segment.r#return.as_ref()?;
            let law = self.law(back.law.as_deref(), &path, &element);
            let angle = angle(self, back.angle, back.angle_deg);
            Some(Segment::Return {
                law: law?,
                angle: angle?,
            })
        }
    }

    fn law(&mut self, name: Option<&str>, path: &[String], element: &str) -> Option<Law> {
        let path = join(path, &["law"]);
        let Some(name) = name else {
            self.missing(path, format!("{element}: `law` is not given"));
            return None;
        };
        named(&Law::ALL, name, Law::as_str)
            .map_err(|names| {
                self.invalid(
                    path,
                    format!("{element}: unknown law `{name}`; the laws are {names}"),
                )
            })
            .ok()
    }
}

/// The one of `all` whose descriptor name is `name`, or every name, comma-separated, for the
/// message.
pub(super) fn named<T: Copy>(
    all: &[T],
    name: &str,
    as_str: fn(T) -> &'static str,
) -> Result<T, String> {
    all.iter()
        .copied()
        .find(|&item| as_str(item) == name)
        .ok_or_else(|| {
            all.iter()
                .map(|&item| as_str(item))
                .collect::<Vec<_>>()
                .join(", ")
        })
}

/// The position functions a cam mapping names, in schema order.
fn laws_of(cam: &CamSpec) -> Vec<&'static str> {
    [
        ("profile", cam.profile.is_some()),
        ("table", cam.table.is_some()),
        ("fourier", cam.fourier.is_some()),
        ("linear", cam.linear.is_some()),
    ]
    .into_iter()
    .filter_map(|(name, given)| given.then_some(name))
    .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::validate::validate;
    use crate::values::BendingStation;

    fn layout(de: &[&[i64]]) -> Layout {
        let de: Vec<Vec<i64>> = de.iter().map(|r| r.to_vec()).collect();
        validate(&de, None).unwrap()
    }

    /// Branch 1: a station, a cam, three main masses and one additional mass; branch 2: the same
    /// with one main mass.
    fn two_branches() -> Layout {
        layout(&[&[1, 1, 1], &[0, 3, 1], &[0, 1, 1]])
    }

    fn main_mass(mass: f64) -> MainSpec {
        MainSpec {
            mass: Some(mass),
            stiffness: Some(3.0e6),
            ..MainSpec::default()
        }
    }

    fn linear_cam(ratio: f64) -> CamSpec {
        CamSpec {
            linear: Some(LinearCamSpec { ratio: Some(ratio) }),
            ..CamSpec::default()
        }
    }

    /// Complete for [`two_branches`].
    fn complete() -> ParamsSpec {
        ParamsSpec {
            motor: Some(MotorSpec {
                inertia: Some(0.5),
                drive: Some(DriveSpec {
                    constant: Some(10.0),
                    linear: None,
                }),
            }),
            branch: Some(BranchSpec {
                shaft: Some(OneOrList::One(ShaftSpec {
                    inertia: Some(2.0e-3),
                    stiffness: Some(5.0e4),
                    ..ShaftSpec::default()
                })),
                cam: Some(linear_cam(0.5)),
                main: Some(OneOrList::List(vec![main_mass(0.3), main_mass(0.2)])),
                additional: Some(OneOrList::One(AdditionalSpec {
                    mass: Some(0.1),
                    stiffness: Some(1.0e7),
                    ..AdditionalSpec::default()
                })),
                ..BranchSpec::default()
            }),
            ..ParamsSpec::default()
        }
    }

    fn site(path: &[&str]) -> Site {
        Site::Params(path.iter().map(|s| s.to_string()).collect())
    }

    fn sites(errors: &[DescriptorError]) -> Vec<Site> {
        errors.iter().map(|e| e.site.clone()).collect()
    }

    #[test]
    fn a_short_list_repeats_its_last_entry_and_damping_defaults_to_none() {
        let resolved = resolve(&complete(), &two_branches()).unwrap();
        let masses: Vec<f64> = resolved.mains.iter().map(|m| m.mass).collect();
        assert_eq!(masses, [0.3, 0.2, 0.2, 0.3]);
        assert_eq!(resolved.mains[0].damping, Damping::Zeta(0.0));
        assert_eq!(
            resolved.mains[0].closing,
            ClosingParams {
                stiffness: 0.0,
                damping: Damping::Zeta(0.0),
                force: 0.0
            }
        );
        assert_eq!(resolved.cams[1].phase, 0.0);
        assert_eq!(resolved.bending, None);
    }

    #[test]
    fn overrides_merge_key_by_key_over_the_expanded_default() {
        let mut spec = complete();
        let default_main = spec.branch.as_mut().unwrap().main.as_mut().unwrap();
        if let OneOrList::List(list) = default_main {
            list[0].zeta = Some(0.05);
            list[1].closing = Some(ClosingSpec {
                stiffness: Some(2.0e4),
                zeta: Some(0.02),
                force: Some(300.0),
                b: None,
            });
        }
        let override_main = MainSpec {
            b: Some(7.0),
            closing: Some(ClosingSpec {
                force: Some(100.0),
                ..ClosingSpec::default()
            }),
            ..MainSpec::default()
        };
        spec.branches.insert(
            1,
            BranchSpec {
                main: Some(OneOrList::List(vec![MainSpec::default(), override_main])),
                cam: Some(CamSpec {
                    phase_deg: Some(90.0),
                    ..CamSpec::default()
                }),
                ..BranchSpec::default()
            },
        );
        spec.branches.insert(
            2,
            BranchSpec {
                cam: Some(linear_cam(2.0)),
                ..BranchSpec::default()
            },
        );
        let resolved = resolve(&spec, &two_branches()).unwrap();
        let main = &resolved.mains;
        assert_eq!(main[0].damping, Damping::Zeta(0.05));
        // The override's `b` replaces the default's damping, its closing force only the force.
        for m in &main[1..3] {
            assert_eq!(m.mass, 0.2);
            assert_eq!(m.damping, Damping::Coefficient(7.0));
            assert_eq!(m.closing.stiffness, 2.0e4);
            assert_eq!(m.closing.damping, Damping::Zeta(0.02));
            assert_eq!(m.closing.force, 100.0);
        }
        assert_eq!(main[3].closing.force, 0.0);
        // A phase keeps the default's law; a law replaces it.
        assert_eq!(
            resolved.cams[0].position,
            PositionLaw::Linear { ratio: 0.5 }
        );
        assert!((resolved.cams[0].phase - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(
            resolved.cams[1].position,
            PositionLaw::Linear { ratio: 2.0 }
        );
    }

    #[test]
    fn unset_values_are_missing_and_name_the_element() {
        let mut spec = complete();
        if let Some(OneOrList::List(list)) = &mut spec.branch.as_mut().unwrap().main {
            list[1].mass = None;
        }
        spec.motor = None;
        let error = resolve(&spec, &two_branches()).unwrap_err();
        assert!(error.invalid.is_empty());
        let messages: Vec<&str> = error.missing.iter().map(|e| e.message.as_str()).collect();
        assert_eq!(
            messages,
            [
                "phi0 (motor): `inertia` is not given",
                "phi0 (motor): `drive` is not given (`constant: M` or `linear: { torque, speed, \
                 slope }`)",
                "y1.2 (branch 1, main mass 2): `mass` is not given",
                "y1.3 (branch 1, main mass 3): `mass` is not given",
            ]
        );
        assert_eq!(
            sites(&error.missing),
            [
                site(&["motor", "inertia"]),
                site(&["motor", "drive"]),
                site(&["branch", "main", "1", "mass"]),
                site(&["branch", "main", "1", "mass"]),
            ]
        );
    }

    #[test]
    fn contradictions_are_invalid() {
        let mut spec = complete();
        if let Some(OneOrList::One(shaft)) = &mut spec.branch.as_mut().unwrap().shaft {
            shaft.zeta = Some(0.1);
            shaft.b = Some(3.0);
        }
        spec.branches.insert(0, BranchSpec::default());
        spec.branches.insert(3, BranchSpec::default());
        spec.bending = Some(BendingSpec::default());
        let error = resolve(&spec, &two_branches()).unwrap_err();
        assert!(error.missing.is_empty(), "{:?}", error.missing);
        assert_eq!(
            sites(&error.invalid),
            [
                site(&["branches", "0"]),
                site(&["branches", "3"]),
                site(&["branch", "shaft", "b"]),
                site(&["bending"]),
            ]
        );
        assert!(error.invalid[0]
            .message
            .contains("`branches` are numbered 1 to 2"));
        assert!(error.invalid[2]
            .message
            .starts_with("both `zeta` and `b` are given"));
        assert!(error.invalid[3].message.contains("DE has 3 rows"));
    }

    #[test]
    fn overrides_for_elements_a_branch_lacks_are_invalid() {
        let layout = layout(&[&[1, 1, 1], &[0, 1, 0], &[0, 0, 0]]);
        let mut spec = complete();
        spec.branches.insert(
            2,
            BranchSpec {
                cam: Some(linear_cam(1.0)),
                main: Some(OneOrList::One(main_mass(1.0))),
                ..BranchSpec::default()
            },
        );
        spec.branches.insert(
            1,
            BranchSpec {
                main: Some(OneOrList::List(vec![main_mass(1.0), main_mass(2.0)])),
                ..BranchSpec::default()
            },
        );
        let error = resolve(&spec, &layout).unwrap_err();
        assert_eq!(
            sites(&error.invalid),
            [
                site(&["branches", "1", "main", "1"]),
                site(&["branches", "2", "main"]),
                site(&["branches", "2", "cam"]),
            ]
        );
        assert!(error.invalid[0]
            .message
            .contains("lists 2 entries but the chain of branch 1 has 1 (DE[1][1] = 1)"));
        assert!(error.invalid[2]
            .message
            .starts_with("branch 2 has no main mass, hence no cam"));
    }

    #[test]
    fn bending_values_follow_the_bending_stations() {
        let layout = layout(&[&[1, 1, 1], &[0, 1, 1], &[0, 0, 0], &[0, 1, 1]]);
        let mut spec = complete();
        let missing = resolve(&spec, &layout).unwrap_err();
        assert_eq!(sites(&missing.missing), [site(&["bending"])]);

        spec.bending = Some(BendingSpec {
            zeta: Some(0.02),
            stations: Some(BendingStationsSpec {
                at: Some(vec![0.5, 1.0]),
                mass: Some(OneOrList::List(vec![1.0])),
            }),
            beam: None,
            flexibility: Some(vec![vec![1e-6, 0.0], vec![0.0, 1e-6]]),
        });
        let bending = resolve(&spec, &layout).unwrap().bending.unwrap();
        assert_eq!(
            bending.stations,
            [
                BendingStation { mass: 1.0, at: 0.5 },
                BendingStation { mass: 1.0, at: 1.0 }
            ]
        );

        let stations = spec.bending.as_mut().unwrap();
        stations.stations.as_mut().unwrap().at = Some(vec![0.5]);
        stations.flexibility = Some(vec![vec![1e-6], vec![0.0, 1e-6]]);
        let error = resolve(&spec, &layout).unwrap_err();
        assert_eq!(
            sites(&error.invalid),
            [
                site(&["bending", "stations", "at"]),
                site(&["bending", "flexibility", "0"]),
            ]
        );
    }
}
