//! The contact of each cam and the seat of each branch (docs/model.md, "Contact"). The law and
//! whether a branch is seated are the model's structure ([`contact_structure`]); the lash and the
//! seat's spring are values, resolved with the other records.
//!
//! The law is `contact` of the branch's override, else of `branch`, else the default law. A seat
//! is `seat` in the entry of `main` that applies to the branch's last main mass.

use super::ranges::shown;
use super::resolve::{join, named, Layers, Resolver};
use super::spec::{ContactSpec, OneOrList, ParamsSpec, SeatSpec};
use crate::ir::ContactStructure;
use crate::layout::Layout;
use crate::limits::LASH;
use crate::values::{ContactLaw, SeatParams};

impl<'a> Resolver<'a> {
    /// The contact law of the cam of branch `branch` and its lash (m); `None` (reported at the
    /// key) when the mapping names no law or gives a lash that is no length. The messages name
    /// no branch: a default is reported once, for every branch it applies to.
    pub(super) fn contact(&mut self, branch: usize) -> Option<(ContactLaw, f64)> {
        let sources = [
            (
                self.override_of(branch).and_then(|b| b.contact.as_ref()),
                join(&[], &["branches", &branch.to_string(), "contact"]),
            ),
            (
                self.spec.branch.as_ref().and_then(|b| b.contact.as_ref()),
                join(&[], &["branch", "contact"]),
            ),
        ];
        let Some((spec, path)) = sources
            .into_iter()
            .find_map(|(spec, path)| Some((spec?, path)))
        else {
            return Some((ContactLaw::default(), 0.0));
        };
        match spec {
            ContactSpec::Name(name) => named(&ContactLaw::ALL, name, ContactLaw::as_str)
                .map(|law| (law, 0.0))
                .map_err(|names| {
                    self.invalid(
                        path,
                        format!("unknown contact law `{name}`; the contact laws are: {names}"),
                    )
                })
                .ok(),
            ContactSpec::Unilateral(unilateral) => match unilateral.lash {
                None => Some((ContactLaw::Unilateral, 0.0)),
                Some(lash) if LASH.contains(lash) => Some((ContactLaw::Unilateral, lash)),
                Some(lash) => {
                    self.invalid(
                        join(&path, &["unilateral", "lash"]),
                        format!(
                            "the lash is {}; it must be a length from 0 to {} m",
                            shown(lash),
                            shown(LASH.max)
                        ),
                    );
                    None
                }
            },
        }
    }

    /// The `seat` entries that apply to the last main mass of branch `branch`, most specific
    /// first; empty when the branch is not seated (or has no main mass).
    fn seat_layers(&self, branch: usize) -> Layers<'a, SeatSpec> {
        let last = self.layout.branches[branch - 1].mains;
        let mains = self.chain(branch, last.max(1), "main", |b| b.main.as_ref());
        let found = if last == 0 {
            Vec::new()
        } else {
            mains
                .found
                .iter()
                .filter_map(|(main, path)| Some((main.seat.as_ref()?, join(path, &["seat"]))))
                .collect()
        };
        let home = found
            .first()
            .map_or_else(|| join(&mains.home, &["seat"]), |(_, p)| p.clone());
        Layers {
            found,
            home,
            label: "seat.",
        }
    }

    /// The seat of branch `branch`: `None` when it has none, `Some(None)` when its values are
    /// wrong or missing (reported).
    pub(super) fn seat(&mut self, branch: usize) -> Option<Option<SeatParams>> {
        let layers = self.seat_layers(branch);
        if layers.found.is_empty() {
            return None;
        }
        let last = self.layout.branches[branch - 1].mains;
        // The main masses are in branch order, then chain order: a search, not a scan per
        // branch (which would make loading quadratic in the number of branches).
        let mains = &self.layout.mains;
        let at = mains.partition_point(|m| (m.branch, m.index) < (branch, last));
        let coord = mains
            .get(at)
            .filter(|m| m.branch == branch && m.index == last)
            .map_or(0, |m| m.coord);
        let element = format!(
            "seat of {} (branch {branch}, main mass {last})",
            self.coordinate(coord)
        );
        let stiffness = self.required(&layers, &element, "stiffness", |s| s.stiffness);
        let damping = self.damping(&layers, |s| (s.zeta, s.b));
        let position = layers.get(|s| s.position).unwrap_or(0.0);
        let mass = self
            .chain(branch, last, "main", |b| b.main.as_ref())
            .get(|m| m.mass);
        if let (Some(mass), Some(stiffness), Some(damping)) = (mass, stiffness, damping) {
            let path = join(&layers.home, &["stiffness"]);
            self.derived(&element, "seat.", (mass, stiffness, damping), path);
        }
        Some((|| {
            Some(SeatParams {
                stiffness: stiffness?,
                damping: damping?,
                position,
            })
        })())
    }

    /// A seat given in an entry of a `main` list other than the last: it would apply to a main
    /// mass that is no branch's last.
    pub(super) fn check_seats(&mut self) {
        let default = self
            .spec
            .branch
            .as_ref()
            .map(|b| (b, join(&[], &["branch"])));
        let overrides = self
            .spec
            .branches
            .iter()
            .map(|(key, b)| (b, join(&[], &["branches", &key.to_string()])));
        let mut misplaced = Vec::new();
        for (branch, base) in default.into_iter().chain(overrides) {
            let Some(OneOrList::List(list)) = &branch.main else {
                continue;
            };
            for (k, entry) in list.iter().enumerate() {
                if entry.seat.is_some() && k + 1 < list.len() {
                    misplaced.push(join(&base, &["main", &k.to_string(), "seat"]));
                }
            }
        }
        for path in misplaced {
            self.invalid(
                path,
                "a seat stops a branch's last main mass: give it in the last entry of the \
                 `main` list"
                    .to_string(),
            );
        }
    }
}

/// The contact law of every cam of `layout` and whether its branch is seated, in cam order.
/// `None` when a `contact` names no law: [`super::resolve()`] reports that, with every other
/// fault of the mapping.
pub fn contact_structure(spec: &ParamsSpec, layout: &Layout) -> Option<ContactStructure> {
    let mut resolver = Resolver::new(spec, layout, None);
    let laws = layout
        .cams
        .iter()
        .map(|cam| resolver.contact(cam.branch).map(|(law, _)| law))
        .collect::<Option<_>>()?;
    let seated = layout
        .cams
        .iter()
        .map(|cam| !resolver.seat_layers(cam.branch).found.is_empty())
        .collect();
    Some(ContactStructure { laws, seated })
}
